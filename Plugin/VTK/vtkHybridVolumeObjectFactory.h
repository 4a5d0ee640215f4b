/**
 * @class   vtkHybridVolumeObjectFactory
 * @brief   Object factory that makes vtkGPUVolumeRayCastMapper::New() return a
 *          vtkHybridGPUVolumeRayCastMapper (hybrid ray casting, VTK's mapper as fallback).
 *
 * Two ways to switch an existing program, neither touching its rendering code:
 *
 * - at start, with no code at all: put the directory of the plugin library
 *   (libhybridvrVTKPlugin.so, built into lib/hybridvr-vtk-plugin/) in the environment variable
 *   VTK_AUTOLOAD_PATH. VTK loads it the first time it creates an object through a factory;
 * - explicitly: Install(), from C++ (linking HybridVR::PluginVTK) or Python
 *   (`hybridvr.vtkHybridVolumeObjectFactory.Install()`).
 *
 * VTK asks registered factories in the order they were registered and takes the first answer,
 * so a factory registered after VTK's OpenGL one would never be asked. Whichever way it comes
 * in, this factory therefore turns off the vtkGPUVolumeRayCastMapper override of every factory
 * registered before it (TakePrecedence()); Uninstall() removes it and turns them on again.
 * vtkSmartVolumeMapper and ParaView's vtkMultiBlockVolumeMapper create their GPU mapper through
 * vtkGPUVolumeRayCastMapper::New(), so they switch too.
 *
 * @code{.cpp}
 * vtkHybridVolumeObjectFactory::Install();
 * vtkSmartPointer<vtkGPUVolumeRayCastMapper> m = vtkSmartPointer<vtkGPUVolumeRayCastMapper>::New();
 * // m->GetClassName() == "vtkHybridGPUVolumeRayCastMapper"
 * @endcode
 *
 * @sa vtkHybridGPUVolumeRayCastMapper
 */
#ifndef vtkHybridVolumeObjectFactory_h
#define vtkHybridVolumeObjectFactory_h

#include "hybridvrPluginVTKModule.h" // for export macro
#include "vtkObjectFactory.h"

class HYBRIDVRPLUGINVTK_EXPORT vtkHybridVolumeObjectFactory : public vtkObjectFactory
{
public:
  static vtkHybridVolumeObjectFactory* New();
  vtkTypeMacro(vtkHybridVolumeObjectFactory, vtkObjectFactory);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  const char* GetVTKSourceVersion() override;
  const char* GetDescription() override;

  /**
   * Registers a factory of this class unless one is registered already, and gives it
   * precedence. Returns true when the override is active afterwards.
   */
  static bool Install();

  /// Unregisters every factory of this class and turns the other overrides on again.
  static void Uninstall();

  /// True when a factory of this class is registered.
  static bool IsInstalled();

  /**
   * Turns off the vtkGPUVolumeRayCastMapper override of every registered factory other than
   * this one (VTK's own included), so that this one answers whatever its place in the list.
   */
  void TakePrecedence();

protected:
  vtkHybridVolumeObjectFactory();
  ~vtkHybridVolumeObjectFactory() override = default;

private:
  vtkHybridVolumeObjectFactory(const vtkHybridVolumeObjectFactory&) = delete;
  void operator=(const vtkHybridVolumeObjectFactory&) = delete;
};

#endif
