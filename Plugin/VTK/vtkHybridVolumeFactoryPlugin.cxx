// The loadable side of the hybridvr object factory: the two C functions VTK looks for in every
// shared library of $VTK_AUTOLOAD_PATH. VTK
// registers the factory vtkLoad() returns after the factories registered so far, so the
// factory first takes precedence over them (see vtkHybridVolumeObjectFactory).
#include "vtkHybridVolumeObjectFactory.h"
#include "vtkVersionMacros.h"

extern "C" VTK_FACTORY_INTERFACE_EXPORT const char* vtkGetFactoryVersion()
{
  return VTK_SOURCE_VERSION;
}

extern "C" VTK_FACTORY_INTERFACE_EXPORT vtkObjectFactory* vtkLoad()
{
  vtkHybridVolumeObjectFactory* factory = vtkHybridVolumeObjectFactory::New();
  factory->TakePrecedence();
  return factory;
}
