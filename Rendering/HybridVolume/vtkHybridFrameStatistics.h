/**
 * @class   vtkHybridFrameStatistics
 * @brief   What one hybrid frame did: per-stage times, rays, holes, samples, features, passes.
 *
 * `ToJSON()` writes the keys of Documentation/conventions.md, "Statistics" (stages_ms, rays,
 * hole_rays, gpu_samples, skipped_samples, shader_features, passes) plus the mapper's own
 * (slab_steps, tiles, ...).
 * Stage times are CPU wall-clock milliseconds of each step as the mapper issues it; GPU passes
 * run asynchronously, so "slab" and "hole_filling" are submission times unless
 * SynchronizeStages is on in the mapper (then each GPU pass is waited for). What a frame
 * really cost, CPU and GPU together, is "gpu_frame_ms": the span from the start of a frame to
 * the GPU's completion of its last command, measured by timer queries and known a frame or
 * two later ("measured_frame" names which frame it was).
 *
 * "stages" says, for every optional stage the mapper may leave out, whether it ran, why, and
 * what it measurably cost and saved: hole prediction and tiling are decided per frame by
 * vtkHybridStageGovernor from the frame costs of recent frames with and without them.
 */
#ifndef vtkHybridFrameStatistics_h
#define vtkHybridFrameStatistics_h

#include "hybridvrRenderingHybridVolumeModule.h" // for export macro

#include <limits> // for quiet_NaN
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
  double CPUCompositingMs = 0.0; ///< the CPU compositor's rays and their upload (in SlabMs too)
  double SynchronizeMs = 0.0; ///< SynchronizeStages: time spent waiting for the GPU
  long long FrameId = 0;     ///< frames rendered by this mapper, this one included
  double GPUFrameMs = -1.0;  ///< real cost of frame MeasuredFrame (-1: none measured yet)
  long long MeasuredFrame = -1;
  long long Rays = 0;
  long long HoleCandidates = 0;  ///< rays with samples left after the slab
  long long HoleRays = 0;        ///< candidates drawn by the hole pass
  long long PredictedSaturated = 0;
  long long FalseHoles = -1;     ///< VerifyPrediction: drawn but already saturated (-1: not checked)
  long long MissedHoles = -1;    ///< VerifyPrediction: predicted saturated but not (must be 0)
  double SlabSamples = 0.0;
  double CPUSamples = 0.0; ///< samples the CPU compositor took
  double HoleSamples = 0.0;      ///< upper bound: early termination takes fewer
  double SkippedSamples = 0.0;
  int Tiles = 0;
  int TilesDrawn = 0;
  int TileSize = 0;      ///< tile edge used (0: one tile for the volume's screen rectangle)
  int GPUIdleTiles = 0;  ///< tiles whose predecessor the GPU had finished before they came
  long long Packets = 0;        ///< ray packets with non-empty space (one traversal each)
  long long RefusedPackets = 0; ///< packets too wide for one traversal (not skipped)
  long long SlabPixels = 0;     ///< pixels the slab pass rasterized (packets with rays)
  int SlabRectangles = 0;       ///< rectangles they made
  long long Spans = 0;          ///< non-empty spans of all packets (each costs every ray a set-up)
  double LongestRay = 0; ///< most steps of any ray
  int ShadersCompiled = 0; ///< fragment shaders new to the context compiled in this frame
  int SlabSteps = 0;     ///< the mapper's SlabSteps (N)
  int SlabStepsUsed = 0; ///< this frame's N (MaximumSamplesPerRay: one pass, no split)
  double SampleDistance = 0.0;
  double ReconstructionFilterWeight = 0.0; ///< the composite's filter weight w (0: no filter)
  int Width = 0, Height = 0;       ///< the viewport
  int RayWidth = 0, RayHeight = 0; ///< the ray grid (smaller with ImageSampleDistance > 1)
  double ImageSampleDistance = 1.0; ///< pixels between rays in this frame
  double AllocatedMs = 0.0; ///< the render time VTK allotted the volume (vtkProp), in ms
  std::string VolumeTexture;       ///< the 3D texture's format: float32, unorm16 or unorm8
  std::vector<std::string> ShaderFeatures;
  std::vector<std::string> Passes;
  std::vector<std::string> CPUFeatures; ///< CPU work that ran (empty-space skipping, ...)
  /// Why hole prediction was left out ("" when it ran or does not apply): "disabled",
  /// "cannot_saturate" (N samples cannot reach the termination depth), "no_holes",
  /// "gradient_opacity", "costs_more_than_it_saves" (the governor measured it).
  std::string PredictionSkipped;

  /// An optional stage of this frame, for the statistics.
  struct Stage
  {
    std::string Name;
    bool Eligible = false;  ///< the stage applies to this frame
    bool Ran = false;       ///< it ran
    bool Exploring = false; ///< this frame measures it (governor exploration)
    double CostMs = -1.0;   ///< its own CPU time this frame (-1: not separable)
    double GainMs = std::numeric_limits<double>::quiet_NaN(); ///< measured frame cost on - off
    int Explorations = 0;
    std::string Reason;     ///< why it ran or not
  };
  std::vector<Stage> Stages;

  /// One JSON object.
  std::string ToJSON() const;
};

#endif
