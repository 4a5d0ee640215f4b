/**
 * @class   vtkHybridScene
 * @brief   a hybridvr scene file (JSON) loaded into the VTK objects that render it
 *
 * vtkHybridScene holds a loaded scene: the volume (vtkImageData), its vtkVolumeProperty and
 * volume matrix, the camera (defaults resolved against the volume), the image size and
 * background, and the sampling settings of the mappers; and it puts them on VTK's objects
 * (ConfigureCamera, ConfigureRenderer, ConfigureMapper, NewVolume). It renders nothing itself.
 * Loading is done by its parts: vtkHybridSceneParser checks the JSON text and applies the
 * defaults, vtkHybridVolumeReader reads the volume file with the VTK reader of its format.
 *
 * @code{.json}
 * {
 *   "volume": {"file": "head.vti", "array": null},
 *   "transfer_function": {"color": [[s, r, g, b], ...], "opacity": [[s, a], ...],
 *                         "gradient_opacity": [[g, a], ...], "unit_distance": 1.0,
 *                         "interpolation": "linear"},
 *   "blend_mode": "composite",
 *   "shading": {"enabled": false, "ambient": 0.1, "diffuse": 0.7, "specular": 0.2,
 *               "specular_power": 10},
 *   "camera": {"position": [x, y, z], "focal_point": [x, y, z], "view_up": [0, 0, 1],
 *              "view_angle": 30, "parallel_projection": false, "parallel_scale": 1.0},
 *   "image": {"width": 512, "height": 512, "background": [0, 0, 0]},
 *   "sampling": {"sample_distance": 0.5, "slab_steps": 16, "jitter": false},
 *   "volume_matrix": null
 * }
 * @endcode
 *
 * Rules (every one of them is checked; a violation makes Load*() return 0 with a one-line
 * GetErrorMessage() that names the key, the expected value and what was found; the full table
 * is in Rendering/Scene/README.md):
 *
 * - Only "volume.file" is required; every other key may be left out and takes the default shown
 *   above. Unknown keys and duplicate keys are errors. `null` is accepted where the default is
 *   null ("volume.array", "volume_matrix").
 * - "volume.file" is relative to the scene file's folder (LoadString: to its baseDir, or the
 *   current directory). Formats, by name: `.vti` (VTK XML image), `.mhd`/`.mha` (MetaImage),
 *   `.nii`/`.nii.gz` (NIfTI), `.nrrd`/`.nhdr` (NRRD), `.vtk` (legacy structured points), and a
 *   folder holding one DICOM series.
 * - "volume.array": the point-data array to render; null = the file's active scalars (else its
 *   first point array). It must exist and have one component ("multi-component volumes are not
 *   supported yet"). The volume returned by GetVolumeData() holds only that array, as its active
 *   point scalars.
 * - World coordinates are VTK's: voxel (i, j, k) sits at origin + (i, j, k) * spacing, then
 *   "volume_matrix" (row-major 4x4: 16 numbers or 4 rows of 4, affine, invertible). An image whose
 *   file carries a direction matrix (VTK >= 9 XML images) is returned with an identity direction
 *   and its direction folded into GetVolumeMatrix(), so that every mapper sees the same thing.
 * - NIfTI: the qform/sform matrices are ignored: voxel (i, j, k) of the file is at
 *   (i, j, k) * pixdim with origin 0 (vtkNIFTIImageReader's image; slices are in the order that
 *   reader gives when qfac = -1). scl_slope/scl_inter, when not (1, 0), are applied (float data).
 *   DICOM: the series as vtkDICOMImageReader gives it (origin from ImagePositionPatient); a
 *   rescale slope/intercept other than (1, 0) is applied.
 * - "transfer_function": points strictly increasing in scalar; colors and opacities in [0, 1].
 *   "color" left out: a gray ramp, black at the data's minimum to white at its maximum;
 *   "opacity" left out: a ramp from 0 at the minimum to 1 at the maximum; "gradient_opacity"
 *   left out: none (the property gets no gradient opacity function). "unit_distance" > 0 is the
 *   vtkVolumeProperty ScalarOpacityUnitDistance (world units).
 * - "blend_mode": composite, mip, minip, average, additive (vtkVolumeMapper::*_BLEND).
 *   "interpolation": linear, nearest.
 * - "shading": ambient, diffuse, specular in [0, 1], specular_power in [0, 128].
 * - "camera": view_angle in [1e-8, 179] degrees (vertical; vtkCamera's range), parallel_scale in
 *   [1e-18, 1e18], position and focal_point coordinates in [-1e18, 1e18] (so that squared
 *   distances stay finite in float32), at least 1e-18 apart; view_up is normalized.
 *   "focal_point" left out: the center of the volume's world bounds. "position" left out: the
 *   camera looks at the focal point from -y (from +z when view_up is along y) at the distance at
 *   which vtkRenderer::ResetCamera() would put it for this view angle and the image's aspect
 *   ratio (the bounding sphere fits the view). "parallel_scale" left out: 1.0 when "position" is
 *   given, else the ResetCamera() value (bounding sphere radius, divided by the aspect ratio
 *   when the image is taller than wide). view_up must not be parallel to the view direction.
 * - "image": width and height integers in [1, 16384], at most 2^26 pixels (8192 x 8192);
 *   background RGB in [0, 1].
 * - "sampling": sample_distance > 0 in world units, at least the volume's world diagonal / 2^24
 *   (GetMaximumSamplesPerRay()); slab_steps integer >= 1 (N of the hybrid
 *   mapper, ignored by the others); jitter: true or false.
 *
 * Error messages start with the scene's name (the path given to LoadFile, or "scene" for
 * LoadString), e.g. `scene.json: "camera.view_angle" must be a number in (0, 180), got "abc"`,
 * `scene.json: unknown key "transfer_function.colour" (did you mean "color"?)`,
 * `scene.json: volume file not found: /x/head.vti`,
 * `scene.json: cannot read volume /x/bad.vti: <the reader's reason>`.
 *
 * A failed Load*() leaves the object empty (GetVolumeData() returns nullptr); a successful one
 * replaces everything loaded before.
 *
 * @sa vtkHybridSceneParser vtkHybridVolumeReader vtkHybridRenderSetup vtkVolumeProperty
 */

#ifndef vtkHybridScene_h
#define vtkHybridScene_h

#include "hybridvrRenderingSceneModule.h" // For export macro
#include "vtkObject.h"
#include "vtkSmartPointer.h" // For ivars
#include "vtkWrappingHints.h" // For VTK_NEWINSTANCE

#include <string> // For ivars

class vtkCamera;
class vtkImageData;
class vtkMatrix4x4;
class vtkRenderer;
class vtkVolume;
class vtkVolumeMapper;
class vtkVolumeProperty;

class HYBRIDVRRENDERINGSCENE_EXPORT vtkHybridScene : public vtkObject
{
public:
  static vtkHybridScene* New();
  vtkTypeMacro(vtkHybridScene, vtkObject);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  ///@{
  /**
   * vtkHybridOutputWindow::OneLine() and vtkHybridOutputWindow::CleanVTKMessage(), kept here
   * for the programs that call them through the scene.
   */
  static std::string OneLine(std::string text);
  static std::string CleanVTKMessage(const std::string& raw);
  ///@}

  ///@{
  /**
   * Load a scene from a file, or from a JSON string whose relative paths are relative to
   * baseDir (nullptr: the current directory). Return 1 on success, else 0 and
   * GetErrorMessage() says why in one line. The volume file is read here.
   */
  int LoadFile(const char* path);
  int LoadString(const char* json, const char* baseDir);
  ///@}

  /**
   * One line naming the problem of the last failed Load*(); "" after a success.
   */
  const char* GetErrorMessage() { return this->ErrorMessage.c_str(); }

  /**
   * Whether the last Load*() succeeded.
   */
  bool IsLoaded() { return this->VolumeData != nullptr; }

  ///@{
  /**
   * The scene's name as used in error messages ("scene" for LoadString), and the volume file
   * (absolute, normalized) and array name that were read.
   */
  const char* GetSceneName() { return this->SceneName.c_str(); }
  const char* GetVolumeFileName() { return this->VolumeFileName.c_str(); }
  const char* GetArrayName() { return this->ArrayName.c_str(); }
  ///@}

  /**
   * The volume: single-component point scalars (the chosen array, active), identity direction.
   * nullptr until a Load*() succeeded.
   */
  vtkImageData* GetVolumeData();

  /**
   * Color, scalar opacity and (if given) gradient opacity functions, ScalarOpacityUnitDistance,
   * interpolation, shading and its coefficients. nullptr until a Load*() succeeded.
   */
  vtkVolumeProperty* GetVolumeProperty();

  /**
   * The row-major "volume_matrix" (with the file's direction matrix folded in, if any), or
   * nullptr when the volume sits at its VTK coordinates.
   */
  vtkMatrix4x4* GetVolumeMatrix();

  ///@{
  /**
   * Blend mode as a vtkVolumeMapper constant (default COMPOSITE_BLEND) and as the scene's name
   * for it ("composite", "mip", "minip", "average", "additive").
   */
  int GetBlendMode() { return this->BlendMode; }
  const char* GetBlendModeName();
  static const char* GetBlendModeName(int blendMode);
  ///@}

  ///@{
  /**
   * Image size in pixels (default 512 x 512) and background RGB (default 0, 0, 0).
   */
  int GetImageWidth() { return this->ImageWidth; }
  int GetImageHeight() { return this->ImageHeight; }
  vtkGetVector3Macro(Background, double);
  ///@}

  /**
   * The most samples a ray may take across the volume (2^24, the hybrid mapper's
   * MaximumSamplesPerRay, where float step counts stay exact): a "sample_distance" smaller than
   * the volume's world diagonal / 2^24 is refused by Load*(), for every mapper.
   */
  static double GetMaximumSamplesPerRay();

  ///@{
  /**
   * Sampling: sample distance in world units (default 0.5), the hybrid mapper's slab steps N
   * (default 16), jittering of the ray start (default false), the image sample distance
   * (pixels between rays, every mapper's ImageSampleDistance; default 1, a ray per pixel).
   */
  double GetSampleDistance() { return this->SampleDistance; }
  int GetSlabSteps() { return this->SlabSteps; }
  bool GetJitter() { return this->Jitter; }
  double GetImageSampleDistance() { return this->ImageSampleDistance; }
  ///@}

  ///@{
  /**
   * The camera that ConfigureCamera() sets (defaults already resolved against the volume).
   */
  vtkGetVector3Macro(CameraPosition, double);
  vtkGetVector3Macro(CameraFocalPoint, double);
  vtkGetVector3Macro(CameraViewUp, double);
  double GetCameraViewAngle() { return this->CameraViewAngle; }
  bool GetCameraParallelProjection() { return this->CameraParallelProjection; }
  double GetCameraParallelScale() { return this->CameraParallelScale; }
  ///@}

  /**
   * World bounds of the volume (volume matrix applied): xmin, xmax, ymin, ymax, zmin, zmax.
   */
  void GetWorldBounds(double bounds[6]);

  /**
   * Set position, focal point, view up, view angle, projection and parallel scale of the
   * camera, and a clipping range that holds the whole volume (as
   * vtkRenderer::ResetCameraClippingRange would for the volume alone).
   */
  void ConfigureCamera(vtkCamera* camera);

  /**
   * Background color, background alpha 0 (so that the window's alpha is the volume's
   * accumulated opacity) and the camera (ConfigureCamera on the renderer's active camera).
   */
  void ConfigureRenderer(vtkRenderer* renderer);

  /**
   * Input data and blend mode of any vtkVolumeMapper. For vtkGPUVolumeRayCastMapper and
   * vtkFixedPointVolumeRayCastMapper also the scene's sampling
   * (vtkHybridRenderSetup::ConfigureSampling: AutoAdjustSampleDistances off, SampleDistance,
   * ...; UseJittering = jitter on the GPU mapper; then ConfigureImageSampling with the scene's
   * image sample distance). Other mappers (the hybrid mapper) get input and blend mode only:
   * their sampling (N, AutoBalance, ...) is the program's choice;
   * vtkHybridRenderSetup::NewMapper(name, scene) sets it from the scene.
   */
  void ConfigureMapper(vtkVolumeMapper* mapper);

  /**
   * Whether a mapper can render this scene's blend mode (vtkFixedPointVolumeRayCastMapper has
   * no "average" blend; every other mapper is assumed to render all five).
   */
  bool SupportsBlendMode(vtkVolumeMapper* mapper);

  /**
   * A new vtkVolume with the mapper (ConfigureMapper applied), the property and the volume
   * matrix as user matrix. The caller owns the result.
   */
  VTK_NEWINSTANCE vtkVolume* NewVolume(vtkVolumeMapper* mapper);

protected:
  vtkHybridScene();
  ~vtkHybridScene() override;

  int Load(const std::string& text, const std::string& baseDir);
  void Clear();

  std::string ErrorMessage;
  std::string SceneName;
  std::string VolumeFileName;
  std::string ArrayName;
  vtkSmartPointer<vtkImageData> VolumeData;
  vtkSmartPointer<vtkVolumeProperty> VolumeProperty;
  vtkSmartPointer<vtkMatrix4x4> VolumeMatrix;
  int BlendMode;
  int ImageWidth;
  int ImageHeight;
  double Background[3];
  double SampleDistance;
  int SlabSteps;
  bool Jitter;
  double ImageSampleDistance;
  double CameraPosition[3];
  double CameraFocalPoint[3];
  double CameraViewUp[3];
  double CameraViewAngle;
  bool CameraParallelProjection;
  double CameraParallelScale;

private:
  vtkHybridScene(const vtkHybridScene&) = delete;
  void operator=(const vtkHybridScene&) = delete;
};

#endif
