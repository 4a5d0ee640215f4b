/**
 * @class   vtkHybridFrameStatistics
 * @brief   What one hybrid frame did: per-stage times, rays, holes, samples, features, passes.
 *
 * `ToJSON()` writes the keys of DESIGN.md section 4 (stages_ms, rays, hole_rays, gpu_samples,
 * skipped_samples, shader_features, passes) plus the mapper's own (slab_steps, tiles, ...).
 * Stage times are CPU wall-clock milliseconds of each step as the mapper issues it; GPU passes
 * run asynchronously, so "slab" and "hole_filling" are submission times unless
 * SynchronizeStages is on in the mapper (then each GPU pass is waited for).
 */
#ifndef vtkHybridFrameStatistics_h
#define vtkHybridFrameStatistics_h

#include "hybridvrRenderingHybridVolumeModule.h" // for export macro

#include <string> // for std::string
#include <vector> // for std::vector

struct HYBRIDVRRENDERINGHYBRIDVOLUME_EXPORT vtkHybridFrameStatistics
{
  double FrameMs = 0.0;
  double RayDeterminationMs = 0.0;
  double UploadMs = 0.0;
  double SlabMs = 0.0;
  double HolePredictionMs = 0.0;
  double HoleFillingMs = 0.0;
  double CompositeMs = 0.0;
  double GPUSlabMs = -1.0; ///< GPU timer query of the previous frame's slab pass (-1: none)
  double GPUHoleMs = -1.0; ///< likewise for hole filling
  long long Rays = 0;
  long long HoleCandidates = 0;  ///< rays with samples left after the slab
  long long HoleRays = 0;        ///< candidates drawn by the hole pass
  long long PredictedSaturated = 0;
  long long FalseHoles = -1;     ///< VerifyPrediction: drawn but already saturated (-1: not checked)
  long long MissedHoles = -1;    ///< VerifyPrediction: predicted saturated but not (must be 0)
  double SlabSamples = 0.0;
  double HoleSamples = 0.0;      ///< upper bound: early termination takes fewer
  double SkippedSamples = 0.0;
  int Tiles = 0;
  int TilesDrawn = 0;
  int SlabSteps = 0;
  double SampleDistance = 0.0;
  int Width = 0, Height = 0;
  std::vector<std::string> ShaderFeatures;
  std::vector<std::string> Passes;
  std::vector<std::string> CPUFeatures; ///< CPU work that ran (empty-space skipping, ...)
  /// Why hole prediction was left out ("" when it ran or does not apply): "cannot_saturate"
  /// (N samples cannot reach the termination depth), "spared_nothing_last_frame" (same scene).
  std::string PredictionSkipped;

  /// One JSON object.
  std::string ToJSON() const;
};

#endif
