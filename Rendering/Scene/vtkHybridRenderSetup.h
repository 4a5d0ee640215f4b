/**
 * @class   vtkHybridRenderSetup
 * @brief   what every hybridvr program does before its first frame: a mapper by name, its
 *          sampling, the reference integrator, the window
 *
 * vtkHybridRenderSetup gathers the set-up that the hybridvr program, the benchmark and the
 * stability driver share, so that each program says what it renders, not how a mapper is made:
 *
 * @code{.cpp}
 * vtkSmartPointer<vtkVolumeMapper> mapper =
 *   vtkSmartPointer<vtkVolumeMapper>::Take(vtkHybridRenderSetup::NewMapper("hybrid", scene));
 * vtkSmartPointer<vtkRenderWindow> window = vtkSmartPointer<vtkRenderWindow>::Take(
 *   vtkHybridRenderSetup::NewRenderWindow(nullptr, scene->GetImageWidth(), scene->GetImageHeight()));
 * if (!window)
 * {
 *   std::cerr << vtkHybridRenderWindowFactory::GetLastError() << "\n";
 * }
 * @endcode
 *
 * Mapper names: "hybrid" (vtkHybridVolumeRayCastMapper), "vtk-gpu" (vtkGPUVolumeRayCastMapper),
 * "vtk-cpu" (vtkFixedPointVolumeRayCastMapper), "reference" (vtkHybridReferenceIntegrator, which
 * is no vtkVolumeMapper: see NewReferenceIntegrator()). Every method is static.
 *
 * @sa vtkHybridScene vtkHybridRenderWindowFactory vtkHybridOutputWindow
 */

#ifndef vtkHybridRenderSetup_h
#define vtkHybridRenderSetup_h

#include "hybridvrRenderingSceneModule.h" // For export macro
#include "vtkObject.h"
#include "vtkWrappingHints.h" // For VTK_NEWINSTANCE

class vtkCamera;
class vtkHybridReferenceIntegrator;
class vtkHybridScene;
class vtkRenderWindow;
class vtkVolumeMapper;

class HYBRIDVRRENDERINGSCENE_EXPORT vtkHybridRenderSetup : public vtkObject
{
public:
  static vtkHybridRenderSetup* New();
  vtkTypeMacro(vtkHybridRenderSetup, vtkObject);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  ///@{
  /**
   * The mapper names, comma separated ("hybrid, vtk-gpu, vtk-cpu, reference"), whether `name`
   * is one of them (exact spelling), and the default ("hybrid").
   */
  static const char* GetMapperNames();
  static bool IsMapperName(const char* name);
  static const char* GetDefaultMapperName();
  ///@}

  /**
   * A new mapper of that name with its sampling set (ConfigureSampling), or nullptr for
   * "reference" (not a vtkVolumeMapper) and for an unknown name. The caller owns the result.
   */
  VTK_NEWINSTANCE
  static vtkVolumeMapper* NewMapper(
    const char* name, double sampleDistance, int slabSteps, bool jitter);

  /**
   * The same with the scene's sampling (sample_distance, slab_steps, jitter), then the scene's
   * input and blend mode (vtkHybridScene::ConfigureMapper).
   */
  VTK_NEWINSTANCE
  static vtkVolumeMapper* NewMapper(const char* name, vtkHybridScene* scene);

  /**
   * Sampling of the three mappers, with their own adaptation turned off so that every frame
   * samples as asked:
   * - vtkHybridVolumeRayCastMapper: SampleDistance, SlabSteps (N), UseJittering = jitter,
   *   AutoAdjustSampleDistances off, AutoBalance off;
   * - vtkGPUVolumeRayCastMapper: SampleDistance, UseJittering = jitter, ImageSampleDistance 1,
   *   AutoAdjustSampleDistances off, LockSampleDistanceToInputSpacing off;
   * - vtkFixedPointVolumeRayCastMapper: SampleDistance and InteractiveSampleDistance (world
   *   units in that mapper), ImageSampleDistance 1 (and its minimum and maximum),
   *   AutoAdjustSampleDistances off, LockSampleDistanceToInputSpacing off.
   * slabSteps is the hybrid mapper's only; jitter is ignored by the fixed-point mapper. Other
   * mappers are left as they are.
   */
  static void ConfigureSampling(
    vtkVolumeMapper* mapper, double sampleDistance, int slabSteps, bool jitter);

  /**
   * Rays every `imageSampleDistance` pixels (fewer rays than pixels, interpolated), fixed:
   * ImageSampleDistance of the hybrid mapper and vtkGPUVolumeRayCastMapper, and of
   * vtkFixedPointVolumeRayCastMapper with its minimum and maximum (so that it does not adapt
   * it). Values below 1 are taken as 1. Other mappers are left as they are.
   */
  static void ConfigureImageSampling(vtkVolumeMapper* mapper, double imageSampleDistance);

  /**
   * A new reference integrator for the scene seen by `camera` (the scene's camera when nullptr:
   * vtkHybridScene::ConfigureCamera): input, volume property, volume matrix, image size,
   * background, blend mode and sample distance of the scene. nullptr when the scene holds no
   * volume. The caller owns the result.
   */
  VTK_NEWINSTANCE
  static vtkHybridReferenceIntegrator* NewReferenceIntegrator(
    vtkHybridScene* scene, vtkCamera* camera);

  /**
   * A new working offscreen window of that backend (vtkHybridRenderWindowFactory; nullptr or ""
   * = its default: $HYBRIDVR_WINDOW, else "auto") of width x height pixels, with alpha bit
   * planes and without multisampling (exact pixel values). nullptr when no backend works:
   * vtkHybridRenderWindowFactory::GetLastError() says why, and its GetLast*() describe the
   * window after a success. The caller owns the result.
   */
  VTK_NEWINSTANCE
  static vtkRenderWindow* NewRenderWindow(const char* backend, int width, int height);

protected:
  vtkHybridRenderSetup() = default;
  ~vtkHybridRenderSetup() override = default;

private:
  vtkHybridRenderSetup(const vtkHybridRenderSetup&) = delete;
  void operator=(const vtkHybridRenderSetup&) = delete;
};

#endif
