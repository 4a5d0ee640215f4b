#include "vtkHybridRenderSetup.h"

#include "vtkCamera.h"
#include "vtkFixedPointVolumeRayCastMapper.h"
#include "vtkGPUVolumeRayCastMapper.h"
#include "vtkHybridReferenceIntegrator.h"
#include "vtkHybridRenderWindowFactory.h"
#include "vtkHybridScene.h"
#include "vtkHybridVolumeRayCastMapper.h"
#include "vtkNew.h"
#include "vtkObjectFactory.h"
#include "vtkRenderWindow.h"

#include <cstring>

vtkStandardNewMacro(vtkHybridRenderSetup);

namespace
{
const char* const MapperNames[] = { "hybrid", "vtk-gpu", "vtk-cpu", "reference" };
}

//------------------------------------------------------------------------------
const char* vtkHybridRenderSetup::GetMapperNames()
{
  return "hybrid, vtk-gpu, vtk-cpu, reference";
}

//------------------------------------------------------------------------------
bool vtkHybridRenderSetup::IsMapperName(const char* name)
{
  for (const char* known : MapperNames)
  {
    if (name && std::strcmp(name, known) == 0)
    {
      return true;
    }
  }
  return false;
}

//------------------------------------------------------------------------------
const char* vtkHybridRenderSetup::GetDefaultMapperName()
{
  return "hybrid";
}

//------------------------------------------------------------------------------
vtkVolumeMapper* vtkHybridRenderSetup::NewMapper(
  const char* name, double sampleDistance, int slabSteps, bool jitter)
{
  const std::string n = name ? name : "";
  vtkVolumeMapper* mapper = nullptr;
  if (n == "hybrid")
  {
    mapper = vtkHybridVolumeRayCastMapper::New();
  }
  else if (n == "vtk-gpu")
  {
    mapper = vtkGPUVolumeRayCastMapper::New();
  }
  else if (n == "vtk-cpu")
  {
    mapper = vtkFixedPointVolumeRayCastMapper::New();
  }
  vtkHybridRenderSetup::ConfigureSampling(mapper, sampleDistance, slabSteps, jitter);
  return mapper;
}

//------------------------------------------------------------------------------
vtkVolumeMapper* vtkHybridRenderSetup::NewMapper(const char* name, vtkHybridScene* scene)
{
  if (!scene)
  {
    return nullptr;
  }
  vtkVolumeMapper* mapper = vtkHybridRenderSetup::NewMapper(
    name, scene->GetSampleDistance(), scene->GetSlabSteps(), scene->GetJitter());
  scene->ConfigureMapper(mapper);
  vtkHybridRenderSetup::ConfigureImageSampling(mapper, scene->GetImageSampleDistance());
  return mapper;
}

//------------------------------------------------------------------------------
void vtkHybridRenderSetup::ConfigureImageSampling(
  vtkVolumeMapper* mapper, double imageSampleDistance)
{
  const double d = imageSampleDistance >= 1.0 ? imageSampleDistance : 1.0; // also NaN
  if (auto* hybrid = vtkHybridVolumeRayCastMapper::SafeDownCast(mapper))
  {
    hybrid->SetImageSampleDistance(d);
  }
  else if (auto* gpu = vtkGPUVolumeRayCastMapper::SafeDownCast(mapper))
  {
    gpu->SetImageSampleDistance(static_cast<float>(d));
  }
  else if (auto* cpu = vtkFixedPointVolumeRayCastMapper::SafeDownCast(mapper))
  {
    cpu->SetImageSampleDistance(static_cast<float>(d));
    cpu->SetMinimumImageSampleDistance(static_cast<float>(d));
    cpu->SetMaximumImageSampleDistance(static_cast<float>(d));
  }
}

//------------------------------------------------------------------------------
void vtkHybridRenderSetup::ConfigureSampling(
  vtkVolumeMapper* mapper, double sampleDistance, int slabSteps, bool jitter)
{
  if (auto* hybrid = vtkHybridVolumeRayCastMapper::SafeDownCast(mapper))
  {
    hybrid->SetSlabSteps(slabSteps);
    hybrid->SetSampleDistance(sampleDistance);
    hybrid->SetAutoAdjustSampleDistances(false);
    hybrid->SetAutoBalance(false); // N is the one asked for
    hybrid->SetUseJittering(jitter);
  }
  else if (auto* gpu = vtkGPUVolumeRayCastMapper::SafeDownCast(mapper))
  {
    gpu->SetAutoAdjustSampleDistances(0);
    gpu->SetLockSampleDistanceToInputSpacing(0);
    gpu->SetSampleDistance(static_cast<float>(sampleDistance));
    gpu->SetImageSampleDistance(1.0f);
    gpu->SetUseJittering(jitter ? 1 : 0);
  }
  else if (auto* cpu = vtkFixedPointVolumeRayCastMapper::SafeDownCast(mapper))
  {
    cpu->SetAutoAdjustSampleDistances(0);
    cpu->SetLockSampleDistanceToInputSpacing(0);
    cpu->SetSampleDistance(static_cast<float>(sampleDistance));
    cpu->SetInteractiveSampleDistance(static_cast<float>(sampleDistance));
    cpu->SetImageSampleDistance(1.0f);
    cpu->SetMinimumImageSampleDistance(1.0f);
    cpu->SetMaximumImageSampleDistance(1.0f);
  }
}

//------------------------------------------------------------------------------
vtkHybridReferenceIntegrator* vtkHybridRenderSetup::NewReferenceIntegrator(
  vtkHybridScene* scene, vtkCamera* camera)
{
  if (!scene || !scene->GetVolumeData())
  {
    return nullptr;
  }
  vtkNew<vtkCamera> sceneCamera;
  if (!camera)
  {
    scene->ConfigureCamera(sceneCamera);
    camera = sceneCamera;
  }
  vtkHybridReferenceIntegrator* reference = vtkHybridReferenceIntegrator::New();
  reference->SetInputData(scene->GetVolumeData());
  reference->SetVolumeProperty(scene->GetVolumeProperty());
  reference->SetVolumeMatrix(scene->GetVolumeMatrix());
  reference->SetCamera(camera);
  reference->SetSize(scene->GetImageWidth(), scene->GetImageHeight());
  reference->SetBackground(scene->GetBackground());
  reference->SetBlendMode(scene->GetBlendMode());
  reference->SetSampleDistance(scene->GetSampleDistance());
  return reference;
}

//------------------------------------------------------------------------------
vtkRenderWindow* vtkHybridRenderSetup::NewRenderWindow(const char* backend, int width, int height)
{
  vtkRenderWindow* window =
    vtkHybridRenderWindowFactory::CreateRenderWindow(backend && *backend ? backend : nullptr);
  if (window)
  {
    window->SetSize(width, height);
    window->SetAlphaBitPlanes(1);
    window->SetMultiSamples(0);
  }
  return window;
}

//------------------------------------------------------------------------------
void vtkHybridRenderSetup::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "MapperNames: " << vtkHybridRenderSetup::GetMapperNames() << "\n";
  os << indent << "DefaultMapperName: " << vtkHybridRenderSetup::GetDefaultMapperName() << "\n";
}
