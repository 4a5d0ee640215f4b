/**
 * @class   vtkHybridVolumeRayCastMapper
 * @brief   Hybrid CPU/GPU volume ray casting (Hong, Qiu, Kaufman, "Hybrid Volumetric
 *          Ray-Casting") as a drop-in vtkVolumeMapper.
 *
 * Each frame is split into four steps:
 * 1. ray determination on the CPU (vtkHybridRayGenerator): per-pixel rays clipped by the
 *    volume box, cropping, clipping planes, the near plane and opaque geometry, with empty space
 *    skipped over a macro-cell grid (vtkHybridMacroCellGrid): each ray becomes a list of
 *    non-empty segments;
 * 2. the slab pass on the GPU: every ray takes its first SlabSteps steps over its segments
 *    (crossing the empty gaps between them for free);
 * 3. hole prediction on the CPU while the GPU renders the slabs (vtkHybridHolePredictor):
 *    conservative, so it can never cost accuracy;
 * 4. hole filling on the GPU: the rays with steps left resume where the slab stopped, with the
 *    same integration code, as a viewport pass over the tiles with holes or as GL_POINTS.
 * The image is cut into tiles of TileSize pixels (vtkHybridTileScheduler): as soon as a tile's
 * rays exist they are uploaded and its slab drawn, while the CPU goes on with the next tile and
 * predicts the previous tile's holes. All OpenGL work lives in vtkHybridRayCastPasses.
 *
 * Stages that pay only on some machines and scenes (hole prediction; tiling; compositing a
 * one-pass frame's rays on the CPU instead of in the slab pass, vtkHybridCPUCompositor) are
 * chosen per frame by measurement (AdaptiveStages, vtkHybridStageGovernor): each frame's real cost, CPU
 * and GPU together, is read back from GPU timer queries without waiting, and the cheaper
 * choice is kept, re-checked now and then. Steps can be integrated with pre-integrated
 * transfer functions (PreIntegration, vtkHybridPreIntegrationTable), which keeps sharp transfer
 * functions accurate at coarse steps.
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
#include <vector> // for std::vector

class vtkHybridCPUCompositor;
class vtkHybridHolePredictor;
class vtkHybridMacroCellGrid;
class vtkHybridPreIntegrationTable;
class vtkHybridRayCastPasses;
class vtkHybridRayGenerator;
class vtkHybridScalarVolume;
class vtkHybridRayGridGovernor;
class vtkHybridStageGovernor;
class vtkHybridTileScheduler;
class vtkHybridTransferFunctionTable;
class vtkOpenGLRenderWindow;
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
   * N: steps every ray takes in the slab pass before hole filling takes over. Default 128.
   * With AutoBalance on, the mapper adapts it from frame to frame.
   */
  vtkSetClampMacro(SlabSteps, int, 1, 1 << 20);
  vtkGetMacro(SlabSteps, int);
  ///@}

  ///@{
  /**
   * Edge of the square image tiles, in pixels. Default 64. With AdaptiveStages on, the mapper
   * may render the volume's screen rectangle as one tile instead, when tiling measurably does
   * not pay; on a software rasterizer (no CPU/GPU overlap to win) it always does.
   */
  vtkSetClampMacro(TileSize, int, 8, 4096);
  vtkGetMacro(TileSize, int);
  ///@}

  ///@{
  /**
   * Decide per frame, from measured frame costs, whether the rays are split at SlabSteps (a
   * slab pass, then hole filling) or done in one pass, and whether hole prediction, tiling and
   * span trimming run (see vtkHybridStageGovernor): each is kept only while it makes frames
   * cheaper. Where the GL renderer is a software rasterizer (Mesa's llvmpipe), on the CPU's
   * own cores, the split (and with it hole prediction) and tiling, which exist to overlap CPU
   * and GPU work, are left out without being explored (statistics reason
   * "software_rasterizer"). Off: the rays are split at SlabSteps, and each stage runs whenever
   * it applies (HolePrediction, TileSize). Default on.
   */
  vtkSetMacro(AdaptiveStages, bool);
  vtkGetMacro(AdaptiveStages, bool);
  vtkBooleanMacro(AdaptiveStages, bool);
  ///@}

  ///@{
  /**
   * Integrate composite steps with pre-integrated transfer functions: each step reads the
   * scalar at both of its ends and takes the extinction and color averaged over the scalars in
   * between (vtkHybridPreIntegrationTable), instead of one point sample. Exact for a scalar
   * that varies linearly within a step, so sharp transfer functions (opaque iso-surfaces) keep
   * their accuracy at coarse steps; on detailed data sampled coarser than its voxels it
   * smooths what lies between two samples (peaks come out fainter), where point sampling stays
   * unbiased. Jittering does not apply while it is on; nearest interpolation and blend modes
   * other than composite always sample points. Default off.
   */
  vtkSetMacro(PreIntegration, bool);
  vtkGetMacro(PreIntegration, bool);
  vtkBooleanMacro(PreIntegration, bool);
  ///@}

  /// Whether and how the composite pass filters the rays' image (composite blend).
  enum ReconstructionFilterModes
  {
    RECONSTRUCTION_FILTER_OFF = 0,       ///< each pixel shows its own ray
    RECONSTRUCTION_FILTER_AUTOMATIC = 1, ///< weight from the sample distance (see below)
    RECONSTRUCTION_FILTER_FIXED = 2      ///< weight ReconstructionFilterWeight
  };

  ///@{
  /**
   * Reconstruction filter of the composite image. Sampled coarser than its voxels, a volume's
   * rays miss or hit thin structure by chance, and the error of the image is mostly noise from
   * pixel to pixel; a pixel filtered over its 3x3 neighbourhood, weights the tensor product of
   * (w, 1 - 2w, w), is closer to the exact image, at the price of a blur of under a pixel.
   * AUTOMATIC takes w = 0.25 min(1, max(0, (r - 2) / 3)), r the sample distance over the
   * smallest voxel spacing: no filter up to two voxels, 1/12 at 3, 1/6 at 4, 0.25 from 5 up
   * (Documentation/numerics.md, "Reconstruction filter", has the measurements); FIXED takes
   * ReconstructionFilterWeight. While the filter is on, the first sample of each ray is
   * jittered as with UseJittering (unless pre-integration is on), so that the nine rays it
   * averages sample at different phases. Composite blend only; the frame statistics report the
   * weight used. A filtered frame always writes the ray state and runs the composite pass, which on a
   * software rasterizer costs up to 45 % of a coarse frame (numerics.md has the numbers).
   * Default RECONSTRUCTION_FILTER_OFF: the mapper shows its rays as VTK's mappers do.
   */
  vtkSetClampMacro(
    ReconstructionFilter, int, RECONSTRUCTION_FILTER_OFF, RECONSTRUCTION_FILTER_FIXED);
  vtkGetMacro(ReconstructionFilter, int);
  void SetReconstructionFilterToOff() { this->SetReconstructionFilter(RECONSTRUCTION_FILTER_OFF); }
  void SetReconstructionFilterToAutomatic()
  {
    this->SetReconstructionFilter(RECONSTRUCTION_FILTER_AUTOMATIC);
  }
  void SetReconstructionFilterToFixed()
  {
    this->SetReconstructionFilter(RECONSTRUCTION_FILTER_FIXED);
  }
  ///@}

  ///@{
  /**
   * The weight w of RECONSTRUCTION_FILTER_FIXED, in [0, 1/3] (1/3: a 3x3 box). Default 0.25.
   */
  vtkSetClampMacro(ReconstructionFilterWeight, double, 0.0, 1.0 / 3.0);
  vtkGetMacro(ReconstructionFilterWeight, double);
  ///@}

  /**
   * The filter weight w that ReconstructionFilter gives for a sample distance of
   * `voxels` voxels (0: no filter).
   */
  double ComputeReconstructionFilterWeight(double voxels) const;

  ///@{
  /**
   * Distance between rays in pixels, as vtkGPUVolumeRayCastMapper and
   * vtkFixedPointVolumeRayCastMapper have it: rays are cast on a grid of ceil(W / d) x
   * ceil(H / d) points spread over the W x H viewport, and the composite pass shows each pixel
   * as the bilinear interpolation of the four rays around its centre (premultiplied colour and
   * opacity). d = 2 casts a quarter of the rays: at coarse sample distances, where an image's
   * error is mostly the rays' sampling noise, the interpolation's smoothing can lower the error
   * against the exact image while the frame costs about half (Documentation/numerics.md,
   * "Image sample distance", has the measurements); at fine ones it blurs edges by up to d
   * pixels. The opaque geometry's depth clips each ray where the pixel under the ray's centre
   * has it, so along a geometry's silhouette the interpolated image can bleed by up to d
   * pixels. Every frame with d > 1 writes the ray state and runs the composite pass. Clamped to
   * [1, 32]; default 1 (a ray per pixel).
   */
  vtkSetClampMacro(ImageSampleDistance, double, 1.0, 32.0);
  vtkGetMacro(ImageSampleDistance, double);
  ///@}

  ///@{
  /**
   * Vary the image sample distance from frame to frame so that a frame fits the render time
   * VTK allots to the volume (vtkProp::GetAllocatedRenderTime), as vtkGPUVolumeRayCastMapper
   * does with its AutoAdjustSampleDistances: while an interactor style turns the volume (the
   * render window's DesiredUpdateRate, 15 frames a second by default) the rays thin out to
   * what the frame rate allows, between MinimumImageSampleDistance and
   * MaximumImageSampleDistance; a frame allotted a second or more (a still render) gets the
   * minimum. ImageSampleDistance is ignored while this is on. The distances and the rule are
   * vtkHybridRayGridGovernor's; the frame statistics say which distance a frame used
   * ("image_sample_distance"). Default off.
   */
  vtkSetMacro(AutoAdjustImageSampleDistances, bool);
  vtkGetMacro(AutoAdjustImageSampleDistances, bool);
  vtkBooleanMacro(AutoAdjustImageSampleDistances, bool);
  ///@}

  ///@{
  /**
   * The finest and the coarsest image sample distance of AutoAdjustImageSampleDistances,
   * clamped to [1, 32]. Defaults 1 and 10 (vtkGPUVolumeRayCastMapper's).
   */
  vtkSetClampMacro(MinimumImageSampleDistance, double, 1.0, 32.0);
  vtkGetMacro(MinimumImageSampleDistance, double);
  vtkSetClampMacro(MaximumImageSampleDistance, double, 1.0, 32.0);
  vtkGetMacro(MaximumImageSampleDistance, double);
  ///@}

  ///@{
  /**
   * Safety limits on the work of one frame: steps of one ray (at most 2^24, where float
   * counts stay exact) and steps of all rays together. When a frame would exceed one, its
   * sample distance is raised for that frame with a warning (a tiny SampleDistance must not
   * hang the application). Defaults 2^24 and 2^32.
   */
  vtkSetClampMacro(MaximumSamplesPerRay, double, 1.0, 16777216.0);
  vtkGetMacro(MaximumSamplesPerRay, double);
  vtkSetClampMacro(MaximumSamplesPerFrame, double, 1.0, 1e15);
  vtkGetMacro(MaximumSamplesPerFrame, double);
  ///@}

  ///@{
  /**
   * Adapt SlabSteps between frames (hill-climbing on the measured frame cost, GPU included,
   * within [1, 4096]). Default off.
   */
  vtkSetMacro(AutoBalance, bool);
  vtkGetMacro(AutoBalance, bool);
  vtkBooleanMacro(AutoBalance, bool);
  ///@}

  ///@{
  /**
   * Distance between samples along a ray, in world units. Default 1.0. A value that is not a
   * positive finite number is refused with an error (the distance stays as it was); values
   * above 1e30 are clamped.
   */
  void SetSampleDistance(double distance);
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
   * the mapper leaves it out when no ray can saturate within SlabSteps samples, with gradient
   * opacity, and (AdaptiveStages) while it measurably costs more than it saves.
   */
  vtkSetMacro(HolePrediction, bool);
  vtkGetMacro(HolePrediction, bool);
  vtkBooleanMacro(HolePrediction, bool);
  ///@}

  /// Who may composite a one-pass frame's rays (see CPUCompositing).
  enum CPUCompositingModes
  {
    CPU_COMPOSITING_OFF = 0,       ///< always the GPU's slab pass
    CPU_COMPOSITING_AUTOMATIC = 1, ///< the CPU while it measurably costs less (AdaptiveStages)
    CPU_COMPOSITING_ALWAYS = 2     ///< the CPU wherever it applies (testing, comparisons)
  };

  ///@{
  /**
   * Where the GPU is a software rasterizer on the CPU's own cores (Mesa's llvmpipe), frames
   * with few rays (ImageSampleDistance > 1) cost less when the CPU composites their rays
   * itself (vtkHybridCPUCompositor: the same rays, steps and arithmetic as the slab pass) and
   * the composite pass only draws the colours. Applies to one-pass frames (no split at N) in
   * composite blend without shading, gradient opacity or pre-integration that go through the
   * composite pass (ImageSampleDistance > 1 or the reconstruction filter), and not with
   * VerifyPrediction. CPU_COMPOSITING_AUTOMATIC (the default) leaves the choice to the stage
   * governor (knob "cpu_compositing", measured like the other stages; AdaptiveStages off means
   * the slab is split at N, so it never applies); CPU_COMPOSITING_OFF never, _ALWAYS wherever
   * it applies (the split at N then follows the governor or AdaptiveStages as usual).
   */
  vtkSetClampMacro(CPUCompositing, int, CPU_COMPOSITING_OFF, CPU_COMPOSITING_ALWAYS);
  vtkGetMacro(CPUCompositing, int);
  void SetCPUCompositingToOff() { this->SetCPUCompositing(CPU_COMPOSITING_OFF); }
  void SetCPUCompositingToAutomatic() { this->SetCPUCompositing(CPU_COMPOSITING_AUTOMATIC); }
  void SetCPUCompositingToAlways() { this->SetCPUCompositing(CPU_COMPOSITING_ALWAYS); }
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

  /// Statistics of the last frame as one JSON object (see vtkHybridFrameStatistics).
  std::string GetFrameStatisticsJSON() const;

  /// Pass names for GetShaderSource.
  enum ShaderPasses
  {
    SLAB_PASS = 0,
    HOLE_PASS = 1,
    COMPOSITE_PASS = 2
  };
  /**
   * The fragment shader source of a pass as the mapper last compiled it ("" before): what a
   * scene leaves out is absent from this text.
   */
  std::string GetShaderSource(int pass) const;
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

  struct Frame;
  bool RenderFrame(vtkRenderer* ren, vtkVolume* vol);
  // The frame's stages, in order.
  bool ValidateInputs(Frame& f);
  bool ComputeGeometry(Frame& f);
  void LimitSamples(Frame& f);
  void ClassifyEmptySpace(Frame& f);
  bool CaptureDepth(Frame& f);
  void ConfigureRays(Frame& f);
  void ChooseStages(Frame& f);
  bool PrepareGPU(Frame& f);
  bool CastRays(Frame& f);
  bool FillHoles(Frame& f);
  void VerifyHoles(Frame& f);
  bool CompositeFrame(Frame& f);
  void FinishFrame(Frame& f);

  bool BuildCropping(vtkImageData* input, double cut[6]) const;
  void BuildPlanes(std::vector<double>& planes) const;
  bool ScreenRect(vtkRenderer* ren, vtkVolume* vol, int w, int h, int rect[4]) const;
  void ReportFrameCosts(vtkOpenGLRenderWindow* win);
  /// Frame `frame`'s cost is no measure of its choices (it compiled shaders or copied data):
  /// neither governor learns from it.
  void DiscardFrameCost(long long frame);
  void Balance(long long frame, double ms);

  int SlabSteps = 128;
  int TileSize = 64;
  bool AdaptiveStages = true;
  bool PreIntegration = false;
  int ReconstructionFilter = RECONSTRUCTION_FILTER_OFF;
  double ReconstructionFilterWeight = 0.25;
  double ImageSampleDistance = 1.0;
  bool AutoAdjustImageSampleDistances = false;
  double MinimumImageSampleDistance = 1.0;
  double MaximumImageSampleDistance = 10.0;
  double MaximumSamplesPerRay = 16777216.0;
  double MaximumSamplesPerFrame = 4294967296.0;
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
  int CPUCompositing = CPU_COMPOSITING_AUTOMATIC;

  vtkNew<vtkHybridScalarVolume> Volume;
  vtkNew<vtkHybridTransferFunctionTable> Table;
  vtkNew<vtkHybridMacroCellGrid> Grid;
  vtkNew<vtkHybridRayGenerator> Generator;
  vtkNew<vtkHybridHolePredictor> Predictor;
  vtkNew<vtkHybridCPUCompositor> CPUCompositor;
  vtkNew<vtkHybridRayCastPasses> Passes;
  vtkNew<vtkHybridPreIntegrationTable> PreIntegrationTable;
  vtkNew<vtkHybridTileScheduler> Scheduler;
  vtkNew<vtkHybridStageGovernor> Governor;
  vtkNew<vtkHybridRayGridGovernor> RayGrid; // AutoAdjustImageSampleDistances
  int PredictionKnob = -1;
  int TilingKnob = -1;
  int TrimmingKnob = -1;
  int SplitKnob = -1;
  int CPUKnob = -1;

  vtkHybridFrameStatistics Statistics;
  std::string LastError;
  vtkMTimeType ClassifiedTableTime = 0;
  vtkMTimeType ClassifiedGridTime = 0;
  int ClassifiedMode = -1;
  long long FrameCount = 0;
  std::string SceneKey; // what, when it changes, makes the governor explore again
  std::string RendererName; // the GL renderer (set at the first frame)
  bool SoftwareRenderer = false; // RendererName runs on the CPU's own cores (llvmpipe, ...)
  std::string LastLimitWarning;

  // AutoBalance state: the hill climb steps on the measured cost of frames rendered with the
  // current N (costs arrive frames later).
  double BalanceLastMs = -1.0;
  double BalanceFactor = 1.5;
  long long BalanceFirstFrame = 0; // first frame rendered with the current SlabSteps

private:
  vtkHybridVolumeRayCastMapper(const vtkHybridVolumeRayCastMapper&) = delete;
  void operator=(const vtkHybridVolumeRayCastMapper&) = delete;
};

#endif
