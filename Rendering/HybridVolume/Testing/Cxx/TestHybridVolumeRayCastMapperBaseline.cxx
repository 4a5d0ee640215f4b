// Regression test on a real volume: the brainsmall MRI head (VolPack's classic test volume,
// Debian libvolpack1-dev, prepared into $HYBRIDVR_DATA_DIR by Utilities/prepare_data.py),
// rendered by the hybrid mapper in a headless window and compared with the stored baseline
// through the project's OpenImageIO regression helper; the same scene through
// vtkGPUVolumeRayCastMapper must agree within a stated RMSE (and, in composite mode, VTK's image
// is checked against its own baseline too).
// Usage: TestHybridVolumeRayCastMapperBaseline [composite|shaded|mip]
#include "hybridTestUtilities.h"

#include "vtkGPUVolumeRayCastMapper.h"
#include "vtkHybridImageRegression.h"
#include "vtkHybridVolumeRayCastMapper.h"
#include "vtkHybridWindowCapture.h"
#include "vtkXMLImageDataReader.h"
#include "vtksys/SystemTools.hxx"

#include <cstdlib>
#include <iostream>
#include <string>

int main(int argc, char* argv[])
{
  const std::string mode = argc > 1 ? argv[1] : "composite";
  const char* dataDir = std::getenv("HYBRIDVR_DATA_DIR");
  const std::string file = std::string(dataDir ? dataDir : "data") + "/brainsmall.vti";
  if (!vtksys::SystemTools::FileExists(file))
  {
    std::cout << "SKIP: " << file << " is missing (run Utilities/prepare_data.py)\n";
    return 125;
  }
  vtkNew<vtkXMLImageDataReader> reader;
  reader->SetFileName(file.c_str());
  reader->Update();

  hybridtest::Scene s;
  if (!s.Init(128, 128))
    return 125;
  s.Color->AddRGBPoint(0, 0.0, 0.0, 0.0);
  s.Color->AddRGBPoint(60, 0.7, 0.35, 0.25);
  s.Color->AddRGBPoint(120, 1.0, 0.85, 0.7);
  s.Color->AddRGBPoint(255, 1.0, 1.0, 1.0);
  s.Opacity->AddPoint(0, 0.0);
  s.Opacity->AddPoint(40, 0.0);
  s.Opacity->AddPoint(90, mode == "mip" ? 0.6 : 0.15);
  s.Opacity->AddPoint(255, mode == "mip" ? 1.0 : 0.8);
  if (mode == "shaded")
  {
    s.Property->ShadeOn();
    s.Property->SetAmbient(0.3);
    s.Property->SetDiffuse(0.7);
    s.Property->SetSpecular(0.2);
  }
  vtkCamera* cam = s.Renderer->GetActiveCamera();
  cam->SetFocalPoint(64, 64, 42);
  cam->SetPosition(64 + 80, 64 - 260, 42 + 120);
  cam->SetViewUp(0, 0, 1);
  cam->SetViewAngle(30);

  vtkNew<vtkHybridVolumeRayCastMapper> hybrid;
  hybrid->SetInputConnection(reader->GetOutputPort());
  hybrid->SetSampleDistance(0.5);
  hybrid->SetVerifyPrediction(true);
  vtkNew<vtkGPUVolumeRayCastMapper> gpu;
  gpu->SetInputConnection(reader->GetOutputPort());
  gpu->AutoAdjustSampleDistancesOff();
  gpu->SetSampleDistance(0.5);
  if (mode == "mip")
  {
    hybrid->SetBlendModeToMaximumIntensity();
    gpu->SetBlendModeToMaximumIntensity();
  }

  std::vector<float> ref = s.Render(gpu);
  vtkNew<vtkHybridWindowCapture> capture;
  capture->SetRenderWindow(s.Window);
  capture->SetShouldRender(false);
  capture->SetReadFrontBuffer(false);
  int failures = 0;
  // vtkGPUVolumeRayCastMapper's own image of the real volume through the headless window,
  // against its stored baseline (the foundation's regression test).
  if (mode == "composite")
  {
    vtkNew<vtkHybridImageRegression> vtkRegression;
    const int vtkOk = capture->Capture() &&
      vtkRegression->Run(capture->GetOutput(), "vtkGPUVolumeRayCastMapper_brainsmall", 0.01);
    std::cout << vtkRegression->GetReport() << "\n";
    failures += vtkOk ? 0 : 1;
  }
  s.Render(hybrid);
  std::vector<float> img = s.Render(hybrid);
  const double rmse = hybridtest::RMSE(ref, img);
  std::cout << hybrid->GetFrameStatisticsJSON() << "\n";
  std::cout << "RMSE vs vtkGPUVolumeRayCastMapper: " << rmse << "\n";

  if (!capture->Capture())
  {
    std::cout << "FAILED: capture: " << capture->GetErrorMessage() << "\n";
    return 1;
  }
  vtkNew<vtkHybridImageRegression> regression;
  const int ok = regression->Run(
    capture->GetOutput(), ("TestHybridVolumeRayCastMapper_brainsmall_" + mode).c_str(), 0.01);
  std::cout << regression->GetReport() << "\n";
  failures += ok ? 0 : 1;
  if (!(rmse < 0.02))
  {
    std::cout << "FAILED: differs from vtkGPUVolumeRayCastMapper by RMSE " << rmse << "\n";
    ++failures;
  }
  if (hybrid->GetNumberOfMissedHoles() > 0)
  {
    std::cout << "FAILED: " << hybrid->GetNumberOfMissedHoles() << " missed holes\n";
    ++failures;
  }
  std::cout << (failures ? "FAILED" : "passed") << "\n";
  return failures ? 1 : 0;
}
