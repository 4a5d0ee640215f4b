/**
 * @class   vtkHybridVolumeCompatibility
 * @brief   Says whether vtkHybridVolumeRayCastMapper can render what a
 *          vtkGPUVolumeRayCastMapper was asked to render, and if not, why.
 *
 * One job: look at a GPU mapper's settings and input, the volume's property and the renderer,
 * before anything is drawn, and name the first thing the hybrid mapper does not do. An empty
 * string means the hybrid mapper can render the frame. vtkHybridGPUVolumeRayCastMapper asks
 * it every frame and lets VTK's own mapper render whatever is named.
 *
 * What the hybrid mapper does not do (each is one reason):
 * - several inputs or a vtkMultiVolume;
 * - an input that is not vtkImageData (vtkRectilinearGrid);
 * - cell scalars, field data, scalars with more than one component, scalars that cannot be
 *   found again by name;
 * - a mask (MaskInput: binary masks and label maps);
 * - blend modes other than composite, MIP, MinIP, average and additive (isosurface, slice);
 * - 2D transfer functions, cubic interpolation, a component weight other than 1,
 *   UseClippedVoxelIntensity with clipping planes;
 * - shading lit by a positional or spot light (the hybrid mapper treats lights as directional);
 * - custom shader code or replacements on the volume (vtkShaderProperty);
 * - RenderToImage, UseDepthPass, FinalColorWindow/Level other than 1/0.5;
 * - a render pass that changes the volume's shaders (vtkOpenGLRenderPass keys on the volume:
 *   dual depth peeling of volumes among translucent geometry), hardware selection (picking);
 * - volumetric scattering (VTK 9.2's VolumetricScatteringBlending > 0).
 * Settings the hybrid mapper follows or that have no effect on its picture
 * (ImageSampleDistance, MaxMemoryInBytes, ReportProgress, partitions) are not reasons.
 *
 * @code{.py}
 * from hybridvr import vtkHybridVolumeCompatibility
 * why = vtkHybridVolumeCompatibility.Check(gpu_mapper, renderer, volume)  # "" = hybrid can
 * @endcode
 *
 * @sa vtkHybridGPUVolumeRayCastMapper
 */
#ifndef vtkHybridVolumeCompatibility_h
#define vtkHybridVolumeCompatibility_h

#include "hybridvrPluginVTKModule.h" // for export macro
#include "vtkObject.h"

#include <string> // for std::string

class vtkDataArray;
class vtkGPUVolumeRayCastMapper;
class vtkRenderer;
class vtkVolume;

class HYBRIDVRPLUGINVTK_EXPORT vtkHybridVolumeCompatibility : public vtkObject
{
public:
  static vtkHybridVolumeCompatibility* New();
  vtkTypeMacro(vtkHybridVolumeCompatibility, vtkObject);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  /**
   * The first reason why the hybrid mapper cannot render `volume` as `mapper` is set up to, in
   * `renderer`; "" when it can. The mapper's input must be up to date (as it is inside
   * Render). A null argument is a reason.
   */
  static std::string Check(
    vtkGPUVolumeRayCastMapper* mapper, vtkRenderer* renderer, vtkVolume* volume);

  /**
   * The point array the mapper renders (its ScalarMode, ArrayAccessMode, ArrayId, ArrayName
   * applied to its input), or nullptr when there is none or it is cell or field data.
   */
  static vtkDataArray* FindPointScalars(vtkGPUVolumeRayCastMapper* mapper);

protected:
  vtkHybridVolumeCompatibility() = default;
  ~vtkHybridVolumeCompatibility() override = default;

private:
  vtkHybridVolumeCompatibility(const vtkHybridVolumeCompatibility&) = delete;
  void operator=(const vtkHybridVolumeCompatibility&) = delete;
};

#endif
