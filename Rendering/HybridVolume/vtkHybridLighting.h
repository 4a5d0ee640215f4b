/**
 * @class   vtkHybridLighting
 * @brief   The shading and gradient-opacity parameters of a frame: the renderer's lights in
 *          view space, the property's coefficients, the gradient transforms of the volume, and
 *          the gradient-opacity table.
 *
 * Headlights and scene lights are directional (positional and spot lights are treated as
 * directional, up to 8 lights). Gradients are central differences of the normalized scalar in
 * index space; they transform with the inverse transpose of the volume's index-to-world
 * matrix.
 */
#ifndef vtkHybridLighting_h
#define vtkHybridLighting_h

#include "hybridvrRenderingHybridVolumeModule.h" // for export macro
#include "vtkHybridRayCastPasses.h"              // for vtkHybridShadingParameters

class vtkMatrix4x4;
class vtkRenderer;
class vtkVolumeProperty;

class HYBRIDVRRENDERINGHYBRIDVOLUME_EXPORT vtkHybridLighting
{
public:
  /// Gradient opacity that can change the image: on, and not the constant 1 that
  /// vtkVolumeProperty creates as soon as anyone asks for the function.
  static bool HasGradientOpacity(vtkVolumeProperty* property);

  /**
   * Fill `shading` for a volume whose index-to-world matrix is `indexToWorld` and whose
   * scalars were normalized over `range`.
   */
  static void Compute(vtkRenderer* ren, vtkVolumeProperty* property, vtkMatrix4x4* indexToWorld,
    const double range[2], vtkHybridShadingParameters& shading);
};

#endif
