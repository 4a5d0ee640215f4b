#include "vtkHybridVolumeObjectFactory.h"

#include "vtkHybridGPUVolumeRayCastMapper.h"
#include "vtkObjectFactoryCollection.h"
#include "vtkSmartPointer.h"
#include "vtkVersionMacros.h"

#include <string>
#include <vector>

vtkStandardNewMacro(vtkHybridVolumeObjectFactory);

VTK_CREATE_CREATE_FUNCTION(vtkHybridGPUVolumeRayCastMapper);

namespace
{
const char* const OverriddenClass = "vtkGPUVolumeRayCastMapper";

std::vector<vtkSmartPointer<vtkObjectFactory>> AllFactories()
{
  std::vector<vtkSmartPointer<vtkObjectFactory>> factories;
  vtkObjectFactoryCollection* all = vtkObjectFactory::GetRegisteredFactories();
  vtkCollectionSimpleIterator it;
  all->InitTraversal(it);
  while (vtkObjectFactory* f = all->GetNextObjectFactory(it))
  {
    factories.emplace_back(f);
  }
  return factories;
}
}

//------------------------------------------------------------------------------
vtkHybridVolumeObjectFactory::vtkHybridVolumeObjectFactory()
{
  this->RegisterOverride(OverriddenClass, "vtkHybridGPUVolumeRayCastMapper",
    "hybrid CPU/GPU volume ray casting (hybridvr), VTK's OpenGL mapper as fallback", 1,
    vtkObjectFactoryCreatevtkHybridGPUVolumeRayCastMapper);
}

//------------------------------------------------------------------------------
const char* vtkHybridVolumeObjectFactory::GetVTKSourceVersion()
{
  return VTK_SOURCE_VERSION;
}

//------------------------------------------------------------------------------
const char* vtkHybridVolumeObjectFactory::GetDescription()
{
  return "hybridvr: vtkGPUVolumeRayCastMapper::New() gives vtkHybridGPUVolumeRayCastMapper";
}

//------------------------------------------------------------------------------
void vtkHybridVolumeObjectFactory::TakePrecedence()
{
  for (vtkObjectFactory* f : AllFactories())
  {
    if (f != this && !f->IsA("vtkHybridVolumeObjectFactory") &&
      f->HasOverride(OverriddenClass))
    {
      f->Disable(OverriddenClass);
    }
  }
}

//------------------------------------------------------------------------------
bool vtkHybridVolumeObjectFactory::IsInstalled()
{
  for (vtkObjectFactory* f : AllFactories())
  {
    if (f->IsA("vtkHybridVolumeObjectFactory"))
    {
      return true;
    }
  }
  return false;
}

//------------------------------------------------------------------------------
bool vtkHybridVolumeObjectFactory::Install()
{
  for (vtkObjectFactory* f : AllFactories())
  {
    if (auto* mine = vtkHybridVolumeObjectFactory::SafeDownCast(f))
    {
      mine->TakePrecedence(); // factories registered since then
      return true;
    }
  }
  vtkNew<vtkHybridVolumeObjectFactory> factory;
  factory->TakePrecedence();
  vtkObjectFactory::RegisterFactory(factory);
  return vtkHybridVolumeObjectFactory::IsInstalled();
}

//------------------------------------------------------------------------------
void vtkHybridVolumeObjectFactory::Uninstall()
{
  for (vtkObjectFactory* f : AllFactories())
  {
    if (f->IsA("vtkHybridVolumeObjectFactory"))
    {
      vtkObjectFactory::UnRegisterFactory(f);
    }
  }
  for (vtkObjectFactory* f : AllFactories())
  {
    for (int i = 0; i < f->GetNumberOfOverrides(); ++i)
    {
      if (std::string(f->GetClassOverrideName(i)) == OverriddenClass)
      {
        f->SetEnableFlag(1, OverriddenClass, f->GetClassOverrideWithName(i));
      }
    }
  }
}

//------------------------------------------------------------------------------
void vtkHybridVolumeObjectFactory::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
}
