/**
 * @class   vtkHybridRayCastPasses
 * @brief   Steps 2 and 4 of the hybrid frame on the GPU, and the final composite.
 *
 * Owns every OpenGL resource of the mapper and releases each in ReleaseGraphicsResources:
 * the volume's 3D texture, the transfer-function table, the per-pixel entry and direction
 * textures (updated per tile with sub-image uploads), the slab and hole state textures with
 * their framebuffers, the hole segment buffer texture, the hole points' buffer and the three
 * programs (slab, hole filling, composite). All calls happen on the context's thread.
 */
#ifndef vtkHybridRayCastPasses_h
#define vtkHybridRayCastPasses_h

#include "hybridvrRenderingHybridVolumeModule.h" // for export macro
#include "vtkHybridShaderComposer.h"             // for vtkHybridShaderFeatures
#include "vtkNew.h"                              // for vtkNew
#include "vtkObject.h"
#include "vtkSmartPointer.h" // for vtkSmartPointer

#include <memory> // for std::unique_ptr
#include <string> // for std::string
#include <vector> // for std::vector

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

class HYBRIDVRRENDERINGHYBRIDVOLUME_EXPORT vtkHybridRayCastPasses : public vtkObject
{
public:
  static vtkHybridRayCastPasses* New();
  vtkTypeMacro(vtkHybridRayCastPasses, vtkObject);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  /// Upload the scalars as a float 3D texture (when they changed). False: see GetError().
  bool UploadVolume(vtkOpenGLRenderWindow* win, const vtkHybridScalarVolume* volume, bool linear);
  /// Upload the transfer-function table (when it changed).
  bool UploadTable(vtkOpenGLRenderWindow* win, vtkHybridTransferFunctionTable* table);

  /// Size the state textures to the viewport and clear the slab state.
  bool BeginFrame(vtkOpenGLRenderWindow* win, int width, int height,
    const vtkHybridShaderFeatures& features, float terminationDepth);
  /**
   * Upload one tile's rays and draw its slab pass (scissored to the tile). `slot`: the tile's
   * number in this frame; every slot has textures of its own, so that uploading tile i + 1
   * never waits for the GPU to finish reading tile i (what one shared texture would force).
   */
  void DrawSlab(vtkOpenGLRenderWindow* win, const vtkHybridRayTile& tile, int slot, int tileSize);
  /**
   * Draw the hole filling. `points`: 4 floats a hole (x, y, first segment, count);
   * `segments`: 8 floats a segment. `pixels`: as viewport passes over `rects` (x0, y0, x1, y1
   * each: the tiles that have holes) reading a per-pixel hole index texture; else as GL_POINTS.
   */
  void DrawHoles(vtkOpenGLRenderWindow* win, const std::vector<float>& points,
    const std::vector<float>& segments, bool pixels, const std::vector<int>& rects,
    int unroll);
  /**
   * Composite the rays' state over the current framebuffer in rect = (x0, y0, x1, y1) of the
   * viewport; `holes`: add the hole-filling state (the frame had a hole pass).
   */
  bool Composite(
    vtkOpenGLRenderWindow* win, const int viewportOrigin[2], const int rect[4], bool holes);

  /// Read back the slab state (4 floats a pixel, row 0 at the bottom): for verification.
  std::vector<float> ReadSlabState(vtkOpenGLRenderWindow* win);

  ///@{
  /// Average-IP range in data units (used with AVERAGE_INTENSITY_BLEND).
  void SetAverageRange(double lo, double hi, const double dataRange[2]);
  ///@}

  /// Shading / gradient-opacity values for this frame (used when those features are on).
  void SetShading(vtkOpenGLRenderWindow* win, const vtkHybridShadingParameters& p);

  void ReleaseGraphicsResources(vtkWindow* win);
  const std::string& GetError() const { return this->Error; }
  /// Maximum 3D texture size of the context (0 before the first upload).
  int GetMaximum3DTextureSize() const { return this->Max3DSize; }

protected:
  vtkHybridRayCastPasses();
  ~vtkHybridRayCastPasses() override;

  bool ReadyPrograms(vtkOpenGLRenderWindow* win);
  void SetIntegrationUniforms(vtkShaderProgram* program);
  void DeactivateIntegrationTextures();

  vtkNew<vtkTextureObject> VolumeTexture;
  vtkNew<vtkTextureObject> TableTexture;
  vtkNew<vtkTextureObject> GradientTableTexture;
  std::vector<vtkSmartPointer<vtkTextureObject>> TileTextures; // entry, direction per slot
  vtkNew<vtkTextureObject> SlabTexture;
  vtkNew<vtkTextureObject> HoleTexture;
  vtkNew<vtkTextureObject> SegmentTexture;
  vtkNew<vtkOpenGLBufferObject> SegmentBuffer;
  vtkNew<vtkOpenGLBufferObject> PointBuffer;
  vtkNew<vtkOpenGLVertexArrayObject> PointArray;
  vtkNew<vtkOpenGLFramebufferObject> SlabFramebuffer;
  vtkNew<vtkOpenGLFramebufferObject> HoleFramebuffer;
  std::unique_ptr<vtkOpenGLQuadHelper> SlabQuad;
  std::unique_ptr<vtkOpenGLQuadHelper> HoleQuad;
  vtkNew<vtkTextureObject> HoleIndexTexture;
  std::vector<float> HoleIndex;
  std::unique_ptr<vtkOpenGLQuadHelper> CompositeQuad[2]; // without / with the hole state
  vtkShaderProgram* PointArrayProgram = nullptr; // the program PointArray is bound to (cache-owned)

  vtkHybridShaderFeatures Features;
  vtkHybridShaderFeatures HoleQuadFeatures;
  vtkHybridShadingParameters Shading;
  std::vector<float> UploadedGradientTable;
  bool ProgramsReady = false;
  vtkHybridShaderFeatures ProgramFeatures;
  int Width = 0, Height = 0;
  int Dims[3] = { 0, 0, 0 };
  float TableMap[2] = { 1.0f, 0.0f };
  float TableSize = 1.0f;
  float UnitDistance = 1.0f;
  float TerminationDepth = 6.2146f;
  float AverageMap[2] = { 1.0f, 0.0f };
  float AverageRange[2] = { -1e30f, 1e30f };
  bool VolumeLinear = true;
  vtkMTimeType VolumeTime = 0;
  vtkMTimeType TableTime = 0;
  int Max3DSize = 0;
  std::string Error;

private:
  vtkHybridRayCastPasses(const vtkHybridRayCastPasses&) = delete;
  void operator=(const vtkHybridRayCastPasses&) = delete;
};

#endif
