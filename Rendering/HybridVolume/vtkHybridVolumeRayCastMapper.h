/**
 * @class   vtkHybridVolumeRayCastMapper
 * @brief   Hybrid CPU/GPU volume ray casting (Hong, Qiu, Kaufman, "Hybrid Volumetric
 *          Ray-Casting") as a drop-in vtkVolumeMapper.
 *
 * Each frame is split into four steps:
 * 1. ray determination on the CPU (vtkHybridRayGenerator): per-pixel rays clipped by the
 *    volume box, cropping, clipping planes, the near plane and opaque geometry, with empty space
 *    skipped over a macro-cell grid (vtkHybridMacroCellGrid);
 * 2. the slab pass on the GPU: every ray advances SlabSteps samples from its entry point;
 * 3. hole prediction on the CPU while the GPU renders the slabs (vtkHybridHolePredictor):
 *    conservative, so it can never cost accuracy;
 * 4. hole filling on the GPU: GL_POINTS at the hole pixels resume the rays over their remaining
 *    non-empty segments, with the same integration code as the slab pass.
 * The image is cut into tiles of TileSize pixels: as soon as a tile's rays exist they are
 * uploaded and its slab drawn, while the CPU goes on with the next tile and predicts the
 * previous tile's holes. All OpenGL work lives in vtkHybridRayCastPasses.
 *
 * Usage is that of vtkGPUVolumeRayCastMapper: input vtkImageData (one-component point scalars
 * of any type), a vtkVolume with a vtkVolumeProperty. Blend modes: composite, MIP, MinIP,
 * average, additive; shading (Blinn-Phong with the renderer's lights, headlights and scene
 * lights as directional lights) and gradient opacity in composite mode.
 *
 * Per-frame statistics: GetFrameStatisticsJSON() (C++ and Python).
 */
#ifndef vtkHybridVolumeRayCastMapper_h
#define vtkHybridVolumeRayCastMapper_h

#include "hybridvrRenderingHybridVolumeModule.h" // for export macro
#include "vtkHybridFrameStatistics.h"            // for vtkHybridFrameStatistics
#include "vtkNew.h"                              // for vtkNew
#include "vtkVolumeMapper.h"

#include <string> // for std::string

class vtkHybridHolePredictor;
class vtkHybridMacroCellGrid;
class vtkHybridRayCastPasses;
class vtkHybridRayGenerator;
class vtkHybridScalarVolume;
class vtkHybridTransferFunctionTable;
class vtkOpenGLRenderTimer;
class vtkMatrix4x4;
class vtkVolumeProperty;
struct vtkHybridShadingParameters;

class HYBRIDVRRENDERINGHYBRIDVOLUME_EXPORT vtkHybridVolumeRayCastMapper : public vtkVolumeMapper
{
public:
  static vtkHybridVolumeRayCastMapper* New();
  vtkTypeMacro(vtkHybridVolumeRayCastMapper, vtkVolumeMapper);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  ///@{
  /**
   * N: samples every ray takes in the slab pass before hole filling takes over. Default 32.
   * With AutoBalance on, the mapper adapts it from frame to frame.
   */
  vtkSetClampMacro(SlabSteps, int, 1, 1 << 20);
  vtkGetMacro(SlabSteps, int);
  ///@}

  ///@{
  /// Edge of the square image tiles, in pixels. Default 64.
  vtkSetClampMacro(TileSize, int, 8, 4096);
  vtkGetMacro(TileSize, int);
  ///@}

  ///@{
  /**
   * Adapt SlabSteps between frames (hill-climbing on the measured frame time, within
   * [1, 4096]). Default off.
   */
  vtkSetMacro(AutoBalance, bool);
  vtkGetMacro(AutoBalance, bool);
  vtkBooleanMacro(AutoBalance, bool);
  ///@}

  ///@{
  /// Distance between samples along a ray, in world units. Default 1.0.
  vtkSetClampMacro(SampleDistance, double, 1e-30, 1e30);
  vtkGetMacro(SampleDistance, double);
  ///@}

  ///@{
  /**
   * When on, the sample distance is half the smallest voxel spacing in world units (the
   * volume's scale included) and SampleDistance is ignored. Default off.
   */
  vtkSetMacro(AutoAdjustSampleDistances, bool);
  vtkGetMacro(AutoAdjustSampleDistances, bool);
  vtkBooleanMacro(AutoAdjustSampleDistances, bool);
  ///@}

  ///@{
  /**
   * Accumulated opacity at which a ray stops (early ray termination). Default 0.998
   * (vtkGPUVolumeRayCastMapper stops at 1 - 1/255 = 0.996).
   */
  vtkSetClampMacro(OpacityThreshold, double, 0.0, 1.0);
  vtkGetMacro(OpacityThreshold, double);
  ///@}

  ///@{
  /**
   * Offset each ray's samples by a fixed per-pixel fraction of a step (as
   * vtkGPUVolumeRayCastMapper::UseJittering does with a noise texture): trades banding
   * (wood-grain rings) for fine noise. Default off.
   */
  vtkSetMacro(UseJittering, bool);
  vtkGetMacro(UseJittering, bool);
  vtkBooleanMacro(UseJittering, bool);
  ///@}

  ///@{
  /// Voxels per macro-cell edge for empty-space skipping. Default 8.
  vtkSetClampMacro(MacroCellSize, int, 1, 256);
  vtkGetMacro(MacroCellSize, int);
  ///@}

  ///@{
  /// Skip empty space with the macro-cell grid. Default on.
  vtkSetMacro(EmptySpaceSkipping, bool);
  vtkGetMacro(EmptySpaceSkipping, bool);
  vtkBooleanMacro(EmptySpaceSkipping, bool);
  ///@}

  ///@{
  /**
   * Predict on the CPU, while the GPU renders the slabs, which rays the slab pass saturates,
   * so that they get no hole work: no point (HOLE_FILL_POINTS), and no hole draw for a tile
   * whose rays all saturate, no hole pass at all when every ray does (HOLE_FILL_PIXELS).
   * Off: every ray with samples left is a hole and the GPU checks. Default on. Even when on,
   * the mapper leaves it out when no ray can saturate within SlabSteps samples, and for a
   * frame of an unchanged scene (camera, volume, property, data) whose last prediction spared
   * under 1 % of the holes.
   */
  vtkSetMacro(HolePrediction, bool);
  vtkGetMacro(HolePrediction, bool);
  vtkBooleanMacro(HolePrediction, bool);
  ///@}

  /// How the hole-filling pass reaches the hole rays.
  enum HoleFillModes
  {
    HOLE_FILL_POINTS = 0, ///< one GL_POINT per hole ray (the seed paper's way)
    HOLE_FILL_PIXELS = 1  ///< a viewport pass over the drawn tiles; non-holes discard at once
  };

  ///@{
  /**
   * HOLE_FILL_POINTS or HOLE_FILL_PIXELS. Points cost per hole ray only, but rasterizers shade
   * pixels in blocks (2x2 on GPUs, 4x4 and wider on llvmpipe), so isolated points waste most of
   * each block; pixels keep neighbouring holes in one block. Default HOLE_FILL_PIXELS (see the
   * benchmark).
   */
  vtkSetClampMacro(HoleFillMode, int, HOLE_FILL_POINTS, HOLE_FILL_PIXELS);
  vtkGetMacro(HoleFillMode, int);
  void SetHoleFillModeToPoints() { this->SetHoleFillMode(HOLE_FILL_POINTS); }
  void SetHoleFillModeToPixels() { this->SetHoleFillMode(HOLE_FILL_PIXELS); }
  ///@}

  ///@{
  /**
   * Debugging: read the slab state back each frame and count wrong predictions (FalseHoles,
   * MissedHoles in the statistics). Slow. Default off.
   */
  vtkSetMacro(VerifyPrediction, bool);
  vtkGetMacro(VerifyPrediction, bool);
  vtkBooleanMacro(VerifyPrediction, bool);
  ///@}

  ///@{
  /**
   * Wait for each GPU pass (glFinish) so that the stage times are real GPU times. Costs the
   * CPU/GPU overlap. Default off.
   */
  vtkSetMacro(SynchronizeStages, bool);
  vtkGetMacro(SynchronizeStages, bool);
  vtkBooleanMacro(SynchronizeStages, bool);
  ///@}

  /// Statistics of the last frame as one JSON object (DESIGN.md section 4 keys).
  std::string GetFrameStatisticsJSON() const;
  /// Error of the last frame that failed ("" when it rendered).
  std::string GetLastError() const { return this->LastError; }

  ///@{
  /// Counters of the last frame.
  long long GetNumberOfRays() const { return this->Statistics.Rays; }
  long long GetNumberOfHoleRays() const { return this->Statistics.HoleRays; }
  long long GetNumberOfMissedHoles() const { return this->Statistics.MissedHoles; }
  long long GetNumberOfFalseHoles() const { return this->Statistics.FalseHoles; }
  double GetNumberOfGPUSamples() const
  {
    return this->Statistics.SlabSamples + this->Statistics.HoleSamples;
  }
  double GetNumberOfSkippedSamples() const { return this->Statistics.SkippedSamples; }
  double GetLastFrameMilliseconds() const { return this->Statistics.FrameMs; }
  ///@}

  /// The statistics of the last frame (C++).
  const vtkHybridFrameStatistics& GetFrameStatistics() const { return this->Statistics; }

  void Render(vtkRenderer* ren, vtkVolume* vol) override;
  void ReleaseGraphicsResources(vtkWindow* win) override;

protected:
  vtkHybridVolumeRayCastMapper();
  ~vtkHybridVolumeRayCastMapper() override;

  bool RenderFrame(vtkRenderer* ren, vtkVolume* vol);
  void BuildBoxes(vtkImageData* input, std::vector<double>& boxes) const;
  void BuildPlanes(std::vector<double>& planes) const;
  bool ScreenRect(vtkRenderer* ren, vtkVolume* vol, int w, int h, int rect[4]) const;
  void Balance();
  void ComputeShading(vtkRenderer* ren, vtkVolumeProperty* property, vtkMatrix4x4* indexToWorld,
    vtkHybridShadingParameters& shading) const;

  int SlabSteps = 32;
  int TileSize = 64;
  bool AutoBalance = false;
  double SampleDistance = 1.0;
  bool AutoAdjustSampleDistances = false;
  double OpacityThreshold = 0.998;
  int MacroCellSize = 8;
  bool UseJittering = false;
  bool EmptySpaceSkipping = true;
  bool HolePrediction = true;
  bool VerifyPrediction = false;
  bool SynchronizeStages = false;
  int HoleFillMode = HOLE_FILL_PIXELS;

  vtkNew<vtkHybridScalarVolume> Volume;
  vtkNew<vtkHybridTransferFunctionTable> Table;
  vtkNew<vtkHybridMacroCellGrid> Grid;
  vtkNew<vtkHybridRayGenerator> Generator;
  vtkNew<vtkHybridHolePredictor> Predictor;
  vtkNew<vtkHybridRayCastPasses> Passes;
  vtkOpenGLRenderTimer* SlabTimer = nullptr;
  vtkOpenGLRenderTimer* HoleTimer = nullptr;

  vtkHybridFrameStatistics Statistics;
  std::string LastError;
  vtkMTimeType ClassifiedTableTime = 0;
  vtkMTimeType ClassifiedGridTime = 0;
  int ClassifiedMode = -1;

  // Hole prediction that found (almost) nothing is not repeated for an unchanged scene.
  bool PredictionPaysOff = true;
  vtkMTimeType PredictionSceneTime = 0;

  // AutoBalance state.
  double BalanceLastMs = -1.0;
  double BalanceFactor = 1.5;

private:
  vtkHybridVolumeRayCastMapper(const vtkHybridVolumeRayCastMapper&) = delete;
  void operator=(const vtkHybridVolumeRayCastMapper&) = delete;
};

#endif
