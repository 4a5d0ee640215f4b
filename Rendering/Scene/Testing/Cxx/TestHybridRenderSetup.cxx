// TestHybridRenderSetup: mappers by name with their sampling (explicit and from a scene), the
// reference integrator of a scene, and the window (skipped, exit 125, where no OpenGL window
// works, after every other check has passed).

#include "vtkHybridRenderSetup.h"
#include "hybridSceneTestData.h"

#include "vtkCamera.h"
#include "vtkFixedPointVolumeRayCastMapper.h"
#include "vtkGPUVolumeRayCastMapper.h"
#include "vtkHybridReferenceIntegrator.h"
#include "vtkHybridRenderWindowFactory.h"
#include "vtkHybridScene.h"
#include "vtkHybridVolumeRayCastMapper.h"
#include "vtkRenderWindow.h"
#include "vtkVolumeProperty.h"

#include <cmath>
#include <string>

namespace
{
template <class T>
vtkSmartPointer<T> Take(vtkVolumeMapper* mapper)
{
  return vtkSmartPointer<T>(T::SafeDownCast(vtkSmartPointer<vtkVolumeMapper>::Take(mapper)));
}

void TestNames()
{
  CHECK(std::string(vtkHybridRenderSetup::GetMapperNames()) == "hybrid, vtk-gpu, vtk-cpu, reference");
  CHECK(std::string(vtkHybridRenderSetup::GetDefaultMapperName()) == "hybrid");
  for (const char* name : { "hybrid", "vtk-gpu", "vtk-cpu", "reference" })
  {
    CHECK(vtkHybridRenderSetup::IsMapperName(name));
  }
  for (const char* name : { "Hybrid", "gpu", "", "hybrid " })
  {
    CHECK(!vtkHybridRenderSetup::IsMapperName(name));
  }
  CHECK(!vtkHybridRenderSetup::IsMapperName(nullptr));
}

// Each mapper's adaptation is turned off and its sampling is the one asked for, whatever it
// was before (ConfigureSampling on mappers set to other values first).
void TestSampling()
{
  auto hybrid = Take<vtkHybridVolumeRayCastMapper>(vtkHybridRenderSetup::NewMapper("hybrid", 0.125, 7, true));
  CHECK(hybrid != nullptr);
  if (hybrid)
  {
    CHECK(hybrid->GetSampleDistance() == 0.125 && hybrid->GetSlabSteps() == 7);
    CHECK(hybrid->GetUseJittering() && !hybrid->GetAutoBalance() && !hybrid->GetAutoAdjustSampleDistances());
    hybrid->AutoBalanceOn();
    hybrid->AutoAdjustSampleDistancesOn();
    vtkHybridRenderSetup::ConfigureSampling(hybrid, 2.0, 3, false);
    CHECK(hybrid->GetSampleDistance() == 2.0 && hybrid->GetSlabSteps() == 3);
    CHECK(!hybrid->GetUseJittering() && !hybrid->GetAutoBalance() && !hybrid->GetAutoAdjustSampleDistances());
  }

  auto gpu = Take<vtkGPUVolumeRayCastMapper>(vtkHybridRenderSetup::NewMapper("vtk-gpu", 0.25, 7, true));
  CHECK(gpu != nullptr);
  if (gpu)
  {
    CHECK(gpu->GetSampleDistance() == 0.25f && gpu->GetUseJittering() == 1);
    CHECK(gpu->GetAutoAdjustSampleDistances() == 0 && gpu->GetLockSampleDistanceToInputSpacing() == 0);
    CHECK(gpu->GetImageSampleDistance() == 1.0f);
    gpu->AutoAdjustSampleDistancesOn();
    gpu->LockSampleDistanceToInputSpacingOn();
    gpu->SetImageSampleDistance(2.0f);
    vtkHybridRenderSetup::ConfigureSampling(gpu, 0.5, 7, false);
    CHECK(gpu->GetSampleDistance() == 0.5f && gpu->GetUseJittering() == 0);
    CHECK(gpu->GetAutoAdjustSampleDistances() == 0 && gpu->GetLockSampleDistanceToInputSpacing() == 0);
    CHECK(gpu->GetImageSampleDistance() == 1.0f);
  }

  auto cpu = Take<vtkFixedPointVolumeRayCastMapper>(vtkHybridRenderSetup::NewMapper("vtk-cpu", 0.75, 7, true));
  CHECK(cpu != nullptr);
  if (cpu)
  {
    CHECK(cpu->GetSampleDistance() == 0.75f && cpu->GetInteractiveSampleDistance() == 0.75f);
    CHECK(cpu->GetAutoAdjustSampleDistances() == 0 && cpu->GetLockSampleDistanceToInputSpacing() == 0);
    CHECK(cpu->GetImageSampleDistance() == 1.0f && cpu->GetMinimumImageSampleDistance() == 1.0f &&
      cpu->GetMaximumImageSampleDistance() == 1.0f);
  }

  CHECK(vtkHybridRenderSetup::NewMapper("reference", 0.5, 16, false) == nullptr);
  CHECK(vtkHybridRenderSetup::NewMapper("fast", 0.5, 16, false) == nullptr);
  CHECK(vtkHybridRenderSetup::NewMapper(nullptr, 0.5, 16, false) == nullptr);
  vtkHybridRenderSetup::ConfigureSampling(nullptr, 0.5, 16, false); // nothing to configure
  vtkHybridRenderSetup::ConfigureImageSampling(nullptr, 2.0);
  // Below 1 (or not a number) is a ray per pixel.
  if (gpu)
  {
    vtkHybridRenderSetup::ConfigureImageSampling(gpu, 0.25);
    CHECK(gpu->GetImageSampleDistance() == 1.0f);
    vtkHybridRenderSetup::ConfigureImageSampling(gpu, std::nan(""));
    CHECK(gpu->GetImageSampleDistance() == 1.0f);
  }
}

// From a scene: the scene's sampling, input and blend mode, on every mapper; the reference
// integrator sees the same scene.
void TestFromScene(const std::string& dir)
{
  vtkNew<vtkHybridScene> scene;
  const std::string json = R"({"volume": {"file": "sphere.vti"}, "blend_mode": "mip",
    "image": {"width": 40, "height": 30, "background": [0.1, 0.2, 0.3]},
    "sampling": {"sample_distance": 0.375, "slab_steps": 5, "jitter": true,
                 "image_sample_distance": 3}})";
  if (!scene->LoadString(json.c_str(), dir.c_str()))
  {
    std::cerr << "scene: " << scene->GetErrorMessage() << "\n";
    ++Failures;
    return;
  }
  CHECK(vtkHybridRenderSetup::NewMapper("hybrid", nullptr) == nullptr);
  for (const char* name : { "hybrid", "vtk-gpu", "vtk-cpu" })
  {
    auto mapper = vtkSmartPointer<vtkVolumeMapper>::Take(vtkHybridRenderSetup::NewMapper(name, scene));
    CHECK(mapper != nullptr);
    if (!mapper)
    {
      continue;
    }
    CHECK(mapper->GetInput() == scene->GetVolumeData());
    CHECK(mapper->GetBlendMode() == vtkVolumeMapper::MAXIMUM_INTENSITY_BLEND);
    if (auto* hybrid = vtkHybridVolumeRayCastMapper::SafeDownCast(mapper))
    {
      CHECK(hybrid->GetSampleDistance() == 0.375 && hybrid->GetSlabSteps() == 5 && hybrid->GetUseJittering());
      CHECK(hybrid->GetImageSampleDistance() == 3.0);
    }
    else if (auto* gpu = vtkGPUVolumeRayCastMapper::SafeDownCast(mapper))
    {
      CHECK(gpu->GetSampleDistance() == 0.375f && gpu->GetUseJittering() == 1);
      CHECK(gpu->GetImageSampleDistance() == 3.0f);
    }
    else if (auto* cpu = vtkFixedPointVolumeRayCastMapper::SafeDownCast(mapper))
    {
      CHECK(cpu->GetSampleDistance() == 0.375f);
      CHECK(cpu->GetImageSampleDistance() == 3.0f && cpu->GetMinimumImageSampleDistance() == 3.0f &&
        cpu->GetMaximumImageSampleDistance() == 3.0f);
    }
    else
    {
      std::cerr << name << ": unexpected class " << mapper->GetClassName() << "\n";
      ++Failures;
    }
  }
  // vtkHybridScene::ConfigureMapper leaves the hybrid mapper's N and AutoBalance to the program.
  {
    vtkNew<vtkHybridVolumeRayCastMapper> hybrid;
    hybrid->SetSlabSteps(9);
    hybrid->AutoBalanceOn();
    scene->ConfigureMapper(hybrid);
    CHECK(hybrid->GetSlabSteps() == 9 && hybrid->GetAutoBalance());
  }

  auto reference = vtkSmartPointer<vtkHybridReferenceIntegrator>::Take(
    vtkHybridRenderSetup::NewReferenceIntegrator(scene, nullptr));
  CHECK(reference != nullptr);
  if (reference)
  {
    CHECK(reference->GetInput() == scene->GetVolumeData());
    CHECK(reference->GetVolumeProperty() == scene->GetVolumeProperty());
    CHECK(reference->GetVolumeMatrix() == scene->GetVolumeMatrix());
    CHECK(reference->GetSize()[0] == 40 && reference->GetSize()[1] == 30);
    CHECK(Near(reference->GetBackground()[2], 0.3));
    CHECK(reference->GetBlendMode() == vtkVolumeMapper::MAXIMUM_INTENSITY_BLEND);
    CHECK(reference->GetSampleDistance() == 0.375);
    vtkCamera* camera = reference->GetCamera();
    CHECK(camera != nullptr);
    if (camera)
    {
      for (int i = 0; i < 3; ++i)
      {
        CHECK(Near(camera->GetPosition()[i], scene->GetCameraPosition()[i]));
        CHECK(Near(camera->GetFocalPoint()[i], scene->GetCameraFocalPoint()[i]));
      }
    }
    CHECK(reference->Render() == 1);
    int dims[3];
    reference->GetOutput()->GetDimensions(dims);
    CHECK(dims[0] == 40 && dims[1] == 30);
  }
  vtkNew<vtkCamera> own;
  reference = vtkSmartPointer<vtkHybridReferenceIntegrator>::Take(
    vtkHybridRenderSetup::NewReferenceIntegrator(scene, own));
  CHECK(reference && reference->GetCamera() == own.Get());
  vtkNew<vtkHybridScene> empty;
  CHECK(vtkHybridRenderSetup::NewReferenceIntegrator(empty, nullptr) == nullptr);
  CHECK(vtkHybridRenderSetup::NewReferenceIntegrator(nullptr, nullptr) == nullptr);
}

// Returns false when no window backend works here.
bool TestWindow()
{
  CHECK(vtkHybridRenderSetup::NewRenderWindow("wayland", 10, 10) == nullptr);
  CHECK(*vtkHybridRenderWindowFactory::GetLastError() != '\0');
  auto window = vtkSmartPointer<vtkRenderWindow>::Take(vtkHybridRenderSetup::NewRenderWindow(nullptr, 40, 30));
  if (!window)
  {
    std::cout << "SKIP: no OpenGL window: " << vtkHybridRenderWindowFactory::GetLastError() << "\n";
    return false;
  }
  CHECK(window->GetSize()[0] == 40 && window->GetSize()[1] == 30);
  CHECK(window->GetAlphaBitPlanes() == 1);
  CHECK(window->GetMultiSamples() == 0);
  CHECK(window->GetOffScreenRendering() == 1);
  CHECK(*vtkHybridRenderWindowFactory::GetLastBackend() != '\0');
  auto same = vtkSmartPointer<vtkRenderWindow>::Take(vtkHybridRenderSetup::NewRenderWindow(
    vtkHybridRenderWindowFactory::GetLastBackendName(), 8, 4));
  CHECK(same && same->GetSize()[0] == 8 && same->GetSize()[1] == 4);
  return true;
}
} // namespace

int main()
{
  const std::string dir = TestDirectory("TestHybridRenderSetup");
  WriteVTI(MakeSphere(), dir + "/sphere.vti");
  TestNames();
  TestSampling();
  TestFromScene(dir);
  const bool windowed = TestWindow();
  if (Failures)
  {
    std::cerr << Failures << " check(s) failed\n";
    return EXIT_FAILURE;
  }
  if (!windowed)
  {
    return 125;
  }
  std::cout << "TestHybridRenderSetup: all checks passed\n";
  return EXIT_SUCCESS;
}
