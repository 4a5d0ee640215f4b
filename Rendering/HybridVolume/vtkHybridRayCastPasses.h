/**
 * @class   vtkHybridRayCastPasses
 * @brief   Every OpenGL call of the hybrid mapper: steps 2 and 4 of the frame on the GPU, the
 *          final composite, the read-backs, fences and the frame timer.
 *
 * Owns every OpenGL resource of the mapper and releases each in ReleaseGraphicsResources: the
 * volume's 3D texture, the transfer-function tables (point and pre-integrated), the gradient
 * opacity table, the per-tile ray index textures and segment buffer textures (one slot per tile
 * of a frame, so uploading tile i + 1 never waits for the GPU to finish reading tile i), the
 * slab and hole state textures with their framebuffers, the hole points' buffer, fences, timer
 * queries and the programs (slab, hole filling, composite). All calls happen on the context's
 * thread. The resources belong to one context: rendering in another window releases them in
 * the old one (when it still exists) and rebuilds them in the new one.
 *
 * Errors: every resource creation is checked, GPU limits (3D texture size, texture size,
 * texture buffer size) are checked before allocating, and GL errors are checked at every pass
 * boundary; a failure sets GetError() (naming the pass or limit) and the pass returns false.
 */
#ifndef vtkHybridRayCastPasses_h
#define vtkHybridRayCastPasses_h

#include "hybridvrRenderingHybridVolumeModule.h" // for export macro
#include "vtkHybridFrameTimer.h"                 // for vtkHybridFrameTimer::Measurement
#include "vtkHybridShaderComposer.h"             // for vtkHybridShaderFeatures
#include "vtkHybridTileCover.h"                  // for vtkHybridTileCover
#include "vtkNew.h"                              // for vtkNew
#include "vtkObject.h"
#include "vtkSmartPointer.h" // for vtkSmartPointer
#include "vtkWeakPointer.h"  // for vtkWeakPointer

#include <memory> // for std::unique_ptr
#include <string> // for std::string
#include <unordered_set> // for std::unordered_set
#include <utility> // for std::pair
#include <vector> // for std::vector

class vtkHybridPreIntegrationTable;
class vtkHybridScalarVolume;
class vtkHybridTransferFunctionTable;
class vtkOpenGLBufferObject;
class vtkOpenGLFramebufferObject;
class vtkOpenGLQuadHelper;
class vtkOpenGLRenderWindow;
class vtkOpenGLVertexArrayObject;
class vtkShaderProgram;
class vtkTextureObject;
class vtkWindow;
struct vtkHybridRayTile;

/// Uniform values of the shading and gradient-opacity features (matrices column-major).
struct vtkHybridShadingParameters
{
  float GradientToWorld[9] = { 1, 0, 0, 0, 1, 0, 0, 0, 1 };
  float GradientToView[9] = { 1, 0, 0, 0, 1, 0, 0, 0, 1 };
  float IndexToView[9] = { 1, 0, 0, 0, 1, 0, 0, 0, 1 };
  float Ambient = 0.1f, Diffuse = 0.7f, Specular = 0.2f, SpecularPower = 10.0f;
  float LightAmbient[3] = { 1, 1, 1 };
  int LightCount = 0;
  int TwoSided = 1;
  float LightDirection[24] = {};
  float LightDiffuse[24] = {};
  float LightSpecular[24] = {};
  std::vector<float> GradientTable; ///< opacity factor over gradient magnitude
  float GradientTableMap[2] = { 1, 0 };
};

/// What the GPU needs to build each pixel's ray (see hybridRay.glsl).
struct vtkHybridRayParameters
{
  float NDCToIndex[16] = {};   ///< column-major
  float IndexToWorld[9] = {};  ///< linear part, column-major
  float BoxMin[3] = { 0, 0, 0 };
  float BoxMax[3] = { 0, 0, 0 };
  float SampleDistance = 1.0f;
  std::vector<float> Planes;   ///< 4 floats a plane (index space: n.q + d >= 0 kept)
  float CropLo[3] = { 0, 0, 0 };
  float CropHi[3] = { 0, 0, 0 };
  int CropRegions = 0;
  const float* Depth = nullptr; ///< viewport-sized window depth, or nullptr
};

/// One hole-filling draw: a tile's slot and rectangle, and its range of hole points.
struct vtkHybridHoleDraw
{
  int Slot = 0;
  int Rect[4] = { 0, 0, 0, 0 }; ///< x0, y0, x1, y1 in the viewport
  int FirstPoint = 0;           ///< point mode: first point of this tile in the points buffer
  int Points = 0;               ///< point mode: its number of points
};

class HYBRIDVRRENDERINGHYBRIDVOLUME_EXPORT vtkHybridRayCastPasses : public vtkObject
{
public:
  static vtkHybridRayCastPasses* New();
  vtkTypeMacro(vtkHybridRayCastPasses, vtkObject);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  /// Pass names for GetShaderSource.
  enum Pass
  {
    SLAB = 0,
    HOLE = 1,
    COMPOSITE = 2
  };

  /// Upload the scalars as a float 3D texture (when they changed). False: see GetError().
  bool UploadVolume(vtkOpenGLRenderWindow* win, const vtkHybridScalarVolume* volume, bool linear);
  /// Upload the transfer-function table (when it changed).
  bool UploadTable(vtkOpenGLRenderWindow* win, vtkHybridTransferFunctionTable* table);
  /// Upload the pre-integrated table (when it changed); used with features.PreIntegration.
  bool UploadPreIntegrationTable(vtkOpenGLRenderWindow* win, vtkHybridPreIntegrationTable* table);

  /**
   * Start a frame: programs for `features`, the state textures sized to the viewport and
   * cleared, the frame timer started. `slabSteps`: N.
   */
  bool BeginFrame(vtkOpenGLRenderWindow* win, int width, int height,
    const vtkHybridShaderFeatures& features, float terminationDepth, int slabSteps,
    long long frameId);
  /**
   * Upload one tile's rays into slot `slot` and draw its slab pass (scissored to the tile),
   * then flush and fence, so the GPU starts on it while the CPU goes on. `direct` (composite
   * only, for a tile without hole candidates): the rays are whole in this pass and blend
   * straight into the window's framebuffer at viewportOrigin; no state, no composite.
   */
  bool DrawSlab(vtkOpenGLRenderWindow* win, const vtkHybridRayTile& tile, int slot, bool direct,
    const int viewportOrigin[2]);
  /**
   * Write final premultiplied colours and opacities computed elsewhere (the CPU: see
   * vtkHybridCPUCompositor) for the rays of `tile` into the state texture, as a resolved slab
   * pass of the tile would (SetResolvedState must be on). `rgba`: tile.Width x tile.Height
   * pixels of 4 floats, row 0 at the bottom.
   */
  bool WriteResolvedTile(
    vtkOpenGLRenderWindow* win, const vtkHybridRayTile& tile, const std::vector<float>& rgba);
  /// Whether some tile of this frame went through the ray state (needs the composite pass).
  bool GetStateUsed() const { return this->StateUsed; }
  /// The slab program variants this frame used (direct, unrolled, compensated, ...).
  /**
   * The features of the last composite program drawn (its Filter, Upsample, Resolved and Holes
   * say what the composite pass did; default features before the first).
   */
  const vtkHybridShaderFeatures& GetCompositeFeaturesUsed() const
  {
    static const vtkHybridShaderFeatures none;
    return this->CompositeUsed >= 0 ? this->CompositeFeatures[this->CompositeUsed] : none;
  }
  const std::vector<vtkHybridShaderFeatures>& GetSlabFeaturesUsed() const
  {
    return this->SlabFeaturesUsed;
  }
  ///@{
  /// This frame's slab pass: the pixels it rasterized (bands around the packets with rays, or
  /// whole tiles: vtkHybridTileCover) and the rectangles they made.
  long long GetSlabPixels() const { return this->SlabPixels; }
  int GetSlabRectangles() const { return this->SlabRectangles; }
  ///@}
  /// True when the GPU has finished the slab of `slot` (never waits).
  bool IsSlabFinished(int slot);
  /**
   * Draw the hole filling of the given tiles. `pixels`: as viewport passes over each tile;
   * else as GL_POINTS, `points` holding 2 floats (pixel x, y) a hole. `unroll`: for the
   * longest hole (see vtkHybridShaderComposer::UnrollFor); `compensated`: some ray is longer
   * than vtkHybridShaderComposer::CompactSteps.
   */
  bool DrawHoles(vtkOpenGLRenderWindow* win, const std::vector<vtkHybridHoleDraw>& draws,
    const std::vector<float>& points, bool pixels, int unroll, bool compensated);
  /**
   * Composite the rays' state over the current framebuffer, for the rays of rect = (x0, y0,
   * x1, y1) of the ray grid (the size given to BeginFrame); `holes`: add the hole-filling state
   * (the frame had a hole pass). `filterWeight` > 0 (composite blend, at most 1/3): each ray's
   * colour is the reconstruction filter of the 3x3 rays around it, weights the tensor product
   * of (w, 1 - 2w, w), and the pass covers rect widened by one ray. `viewportSize`: the
   * viewport's pixels; when the ray grid is coarser (ImageSampleDistance), each pixel is the
   * bilinear interpolation of the four rays around its centre, and the pass covers the pixels
   * of rect widened by one ray.
   */
  bool Composite(vtkOpenGLRenderWindow* win, const int viewportOrigin[2],
    const int viewportSize[2], const int rect[4], bool holes, float filterWeight = 0.0f);

  /**
   * This frame's direct tiles (DrawSlab's `direct`) write their final premultiplied colour and
   * opacity into the state texture instead of blending into the window, and the composite pass
   * reads those colours: no 1 - exp(-tau) per tap, and a coarser ray grid is interpolated by
   * one linear-filtered fetch. For frames whose every tile is direct (one pass, no hole) that
   * still need the composite pass (reconstruction filter, ImageSampleDistance > 1). Set before
   * the frame's slab passes; BeginFrame resets it.
   */
  void SetResolvedState(bool resolved) { this->Resolved = resolved; }
  bool GetResolvedState() const { return this->Resolved; }
  /// The frame's last command has been issued (stops the frame timer).
  void EndFrame(vtkOpenGLRenderWindow* win);

  /// Frames whose cost (start to GPU completion) is known by now; never waits.
  std::vector<vtkHybridFrameTimer::Measurement> PollFrameTimes(vtkOpenGLRenderWindow* win);
  /// Wait for the GPU (SynchronizeStages).
  void Finish(vtkOpenGLRenderWindow* win);
  /// Flush queued commands to the GPU.
  void Flush(vtkOpenGLRenderWindow* win);

  /**
   * Depth of the opaque geometry drawn so far in the viewport (x0, y0, w, h), row 0 at the
   * bottom, 0..1; a multisampled target is resolved first.
   */
  bool ReadDepth(vtkOpenGLRenderWindow* win, int x0, int y0, int w, int h, std::vector<float>& depth);
  /// Read back the slab state (4 floats a pixel, row 0 at the bottom): for verification.
  std::vector<float> ReadSlabState(vtkOpenGLRenderWindow* win);

  ///@{
  /// Average-IP range in data units (used with AVERAGE_INTENSITY_BLEND).
  void SetAverageRange(double lo, double hi, const double dataRange[2]);
  ///@}

  /// The rays of this frame (after BeginFrame; uploads the depth texture when given).
  bool SetRays(vtkOpenGLRenderWindow* win, const vtkHybridRayParameters& rays);

  /**
   * The exact macro-cell grid for span trimming (features.Trim): empty flags (1: empty),
   * x fastest, uploaded when `time` changed.
   */
  bool UploadOccupancy(vtkOpenGLRenderWindow* win, const int dims[3], double blockSize,
    const std::vector<uint8_t>& empty, vtkMTimeType time);

  /// Shading / gradient-opacity values for this frame (used when those features are on).
  bool SetShading(vtkOpenGLRenderWindow* win, const vtkHybridShadingParameters& p);

  /**
   * The error checks of one frame. BeginErrorScope reads and drops the OpenGL errors pending
   * when the frame begins (raised by someone else: the errors of the frame's own GL calls are
   * checked at its pass boundaries, before the frame ends; they would otherwise fail the frame's
   * first check) and returns how many there were. Where the context has KHR_debug and the
   * application has not turned its debug output on, it turns it on for the frame, so that a
   * failed check quotes the driver's own message; EndErrorScope turns it off again.
   */
  int BeginErrorScope(vtkOpenGLRenderWindow* win);
  void EndErrorScope(vtkOpenGLRenderWindow* win);

  /**
   * False, with GetError() naming `where`, the errors and (inside an error scope, with
   * KHR_debug) the driver's messages, when an OpenGL error is pending; every pass ends with it.
   */
  bool CheckGLErrors(const char* where);

  /// GL_VENDOR, GL_RENDERER and GL_VERSION of the context (the machine the stages run on).
  std::string GetRendererName(vtkOpenGLRenderWindow* win);

  /// Whether the context renders on the CPU (Mesa's llvmpipe or softpipe, SwiftShader).
  static bool IsSoftwareRenderer(const std::string& rendererName);

  /// The fragment shader source of `pass` as last compiled ("" before).
  const std::string& GetShaderSource(int pass) const;

  /**
   * How many fragment shaders with a source not used before in this context the passes have
   * had compiled (slab, hole filling, composite). A frame that raised it paid a compile (on
   * llvmpipe several milliseconds, at the first draw): its cost says nothing about its stages.
   */
  int GetNumberOfProgramsBuilt() const { return this->ProgramsBuilt; }

  void ReleaseGraphicsResources(vtkWindow* win);
  const std::string& GetError() const { return this->Error; }
  /// Maximum 3D texture size of the context (0 before the first upload).
  int GetMaximum3DTextureSize() const { return this->Max3DSize; }

protected:
  vtkHybridRayCastPasses();
  ~vtkHybridRayCastPasses() override;

  bool UseContext(vtkOpenGLRenderWindow* win);
  vtkOpenGLQuadHelper* ReadySlabProgram(vtkOpenGLRenderWindow* win, const vtkHybridShaderFeatures& f);
  bool UseState(vtkOpenGLRenderWindow* win);
  vtkShaderProgram* ReadyHoleProgram(
    vtkOpenGLRenderWindow* win, bool pixels, int unroll, bool compensated);
  void SetIntegrationUniforms(vtkShaderProgram* program);
  void SetRayUniforms(vtkShaderProgram* program, const vtkHybridRayTile* tile, int slot);
  void DeactivateIntegrationTextures();
  bool UploadTile(vtkOpenGLRenderWindow* win, const vtkHybridRayTile& tile, int slot);

  struct TileSlot;
  std::vector<std::unique_ptr<TileSlot>> Slots;
  // Objects whose context was destroyed without releasing them: their handles are meaningless
  // in any other context, so they are kept here, never deleted through GL (VTK's buffer
  // objects delete their handle in the destructor).
  std::vector<std::unique_ptr<TileSlot>> AbandonedSlots;
  std::vector<vtkSmartPointer<vtkObject>> Abandoned;
  bool HasResources = false;
  void AbandonGraphicsResources();

  vtkWeakPointer<vtkOpenGLRenderWindow> Context;
  vtkNew<vtkTextureObject> VolumeTexture;
  vtkNew<vtkTextureObject> TableTexture;
  vtkNew<vtkTextureObject> PreIntegrationTexture;
  vtkNew<vtkTextureObject> GradientTableTexture;
  vtkNew<vtkTextureObject> DepthTexture;
  vtkNew<vtkTextureObject> OccupancyTexture;
  int OccupancyDims[3] = { 0, 0, 0 };
  float BlockSize = 8.0f;
  vtkMTimeType OccupancyTime = 0;
  vtkHybridRayParameters Rays;
  vtkNew<vtkTextureObject> SlabTexture;
  vtkNew<vtkTextureObject> HoleTexture;
  vtkSmartPointer<vtkOpenGLBufferObject> PointBuffer;
  vtkSmartPointer<vtkOpenGLVertexArrayObject> PointArray;
  vtkNew<vtkOpenGLFramebufferObject> SlabFramebuffer;
  vtkNew<vtkOpenGLFramebufferObject> HoleFramebuffer;
  vtkNew<vtkHybridFrameTimer> Timer;
  std::vector<std::pair<vtkHybridShaderFeatures, std::unique_ptr<vtkOpenGLQuadHelper>>> SlabPrograms;
  std::vector<vtkHybridShaderFeatures> SlabFeaturesUsed; // this frame's slab variants
  bool StateUsed = false; // this frame cleared and wrote the ray state
  bool Resolved = false;  // the direct tiles resolve into the state (SetResolvedState)
  std::unique_ptr<vtkOpenGLQuadHelper> HoleQuad;
  // Composite programs: without / with the hole state, without / with the filter, each for
  // the features it was composed for.
  std::unique_ptr<vtkOpenGLQuadHelper> CompositeQuad[16];
  vtkHybridShaderFeatures CompositeFeatures[16];
  std::string CompositeSources[16];
  int CompositeUsed = -1; // the last frame's composite program (its source for GetShaderSource)
  vtkShaderProgram* PointArrayProgram = nullptr; // the program PointArray is bound to (cache-owned)
  // The slab pass's geometry: the rectangles around a tile's packets with rays.
  void DrawCover(vtkOpenGLQuadHelper* quad, const vtkHybridRayTile& tile);
  vtkHybridTileCover Cover;
  long long SlabPixels = 0;
  int SlabRectangles = 0;
  std::vector<float> CoverVertices;
  vtkSmartPointer<vtkOpenGLBufferObject> CoverBuffer;
  vtkSmartPointer<vtkOpenGLVertexArrayObject> CoverArray;
  vtkShaderProgram* CoverArrayProgram = nullptr; // the program CoverArray is bound to (cache-owned)
  std::string Sources[2]; // of the slab and hole programs last composed
  // Hashes of the fragment sources compiled in this context (GetNumberOfProgramsBuilt).
  std::unordered_set<size_t> BuiltSources;
  int ProgramsBuilt = 0;
  void NoteProgram(const std::string& fragmentSource);

  vtkHybridShaderFeatures Features;
  vtkHybridShaderFeatures HoleFeatures;
  vtkHybridShadingParameters Shading;
  std::vector<float> UploadedGradientTable;

  int Width = 0, Height = 0;
  int SlabSteps = 32;
  int Dims[3] = { 0, 0, 0 };
  float VolumeMap[2] = { 1.0f, 0.0f }; // fetched value -> normalized scalar
  float TableMap[2] = { 1.0f, 0.0f };
  float TableSize = 1.0f;
  float UnitDistance = 1.0f;
  float PreIntegrationScale = 1.0f;
  float PreIntegrationSize = 1.0f;
  float TerminationDepth = 6.2146f;
  float AverageMap[2] = { 1.0f, 0.0f };
  float AverageRange[2] = { -1e30f, 1e30f };
  bool VolumeLinear = true;
  vtkMTimeType VolumeTime = 0;
  vtkMTimeType TableTime = 0;
  vtkMTimeType PreIntegrationTime = 0;
  int Max3DSize = 0;
  int MaxTextureSize = 0;
  int MaxTextureBufferSize = 0;
  bool HasDebugLog = false;     // the context has KHR_debug (or GL 4.3)
  bool DebugOutputOurs = false; // the current error scope turned GL_DEBUG_OUTPUT on
  std::string Error;

private:
  vtkHybridRayCastPasses(const vtkHybridRayCastPasses&) = delete;
  void operator=(const vtkHybridRayCastPasses&) = delete;
};

#endif
