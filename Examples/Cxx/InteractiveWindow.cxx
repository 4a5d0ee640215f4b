// Example: vtkHybridVolumeRayCastMapper in a window on the screen, with VTK's trackball camera
// (left drag turns, right drag zooms, middle drag pans, q quits). It needs an X display; run it
// under `xvfb-run -a` for a virtual one.
//
//   InteractiveWindow [VOLUME] [--frames N] [--screenshot OUT.png]
//
// VOLUME: any format a scene file takes (default: VTK's Wavelet source). --frames N renders N
// frames turning the camera a full circle and exits (no interaction); --screenshot saves the
// last frame.
#include "vtkAutoInit.h"
VTK_MODULE_INIT(vtkInteractionStyle);
VTK_MODULE_INIT(vtkRenderingOpenGL2);
VTK_MODULE_INIT(vtkRenderingUI);
VTK_MODULE_INIT(vtkRenderingVolumeOpenGL2);

#include "vtkCamera.h"
#include "vtkHybridRenderWindowFactory.h"
#include "vtkHybridScene.h"
#include "vtkHybridTransferFunction.h"
#include "vtkHybridVolumeRayCastMapper.h"
#include "vtkHybridVolumeStatistics.h"
#include "vtkHybridWindowCapture.h"
#include "vtkImageData.h"
#include "vtkInteractorStyleTrackballCamera.h"
#include "vtkNew.h"
#include "vtkOIIOImageWriter.h"
#include "vtkRTAnalyticSource.h"
#include "vtkRenderWindow.h"
#include "vtkRenderWindowInteractor.h"
#include "vtkRenderer.h"
#include "vtkSmartPointer.h"
#include "vtkVolume.h"
#include "vtkVolumeProperty.h"

#include <cstdlib>
#include <iostream>
#include <string>

int main(int argc, char* argv[])
{
  std::string input, screenshot;
  int frames = 0;
  for (int i = 1; i < argc; ++i)
  {
    const std::string arg = argv[i];
    if (arg == "--frames" && i + 1 < argc)
    {
      frames = std::atoi(argv[++i]);
    }
    else if (arg == "--screenshot" && i + 1 < argc)
    {
      screenshot = argv[++i];
    }
    else
    {
      input = arg;
    }
  }

  // Is there a screen? VTK's X window ends the process when it cannot open the display.
  {
    auto probe = vtkSmartPointer<vtkRenderWindow>::Take(
      vtkHybridRenderWindowFactory::CreateRenderWindow("glx"));
    if (!probe)
    {
      std::cerr << "an interactive window needs an X display ("
                << vtkHybridRenderWindowFactory::GetLastError()
                << "); run under xvfb-run -a for a virtual one\n";
      return 1;
    }
  }

  // The volume (a scene of defaults around it) and the mri preset over its range.
  vtkNew<vtkHybridScene> scene;
  vtkNew<vtkHybridVolumeRayCastMapper> mapper;
  vtkNew<vtkVolume> volume;
  if (input.empty())
  {
    vtkNew<vtkRTAnalyticSource> wavelet;
    wavelet->SetWholeExtent(-40, 40, -40, 40, -40, 40);
    mapper->SetInputConnection(wavelet->GetOutputPort());
    wavelet->Update();
    vtkNew<vtkHybridVolumeStatistics> stats;
    stats->SetInputData(wavelet->GetOutput());
    vtkNew<vtkHybridTransferFunction> tf;
    vtkNew<vtkVolumeProperty> property;
    if (!stats->Update() || !tf->SetPreset("mri", stats) || !tf->Apply(property))
    {
      std::cerr << stats->GetErrorMessage() << tf->GetErrorMessage() << "\n";
      return 1;
    }
    volume->SetMapper(mapper);
    volume->SetProperty(property);
  }
  else
  {
    const std::string json = "{\"volume\": {\"file\": \"" + input + "\"}}";
    if (!scene->LoadString(json.c_str(), nullptr))
    {
      std::cerr << scene->GetErrorMessage() << "\n";
      return 1;
    }
    vtkNew<vtkHybridVolumeStatistics> stats;
    stats->SetInputData(scene->GetVolumeData());
    vtkNew<vtkHybridTransferFunction> tf;
    if (!stats->Update() || !tf->SetPreset("mri", stats) || !tf->Apply(scene->GetVolumeProperty()))
    {
      std::cerr << stats->GetErrorMessage() << tf->GetErrorMessage() << "\n";
      return 1;
    }
    mapper->SetInputData(scene->GetVolumeData());
    volume->SetMapper(mapper);
    volume->SetProperty(scene->GetVolumeProperty());
  }
  mapper->AutoBalanceOn(); // N follows the measured frame cost while the user turns the volume
  // While the trackball turns the volume (the interactor asks for 15 frames a second), the rays
  // thin out to what that allows; a still frame casts a ray per pixel again.
  mapper->AutoAdjustImageSampleDistancesOn();

  vtkNew<vtkRenderer> renderer;
  renderer->SetBackground(0.1, 0.1, 0.15);
  renderer->AddVolume(volume);
  vtkNew<vtkRenderWindow> window; // VTK's window on the screen (X)
  window->SetSize(400, 400);
  window->SetWindowName("hybridvr");
  window->AddRenderer(renderer);
  vtkNew<vtkRenderWindowInteractor> interactor;
  interactor->SetRenderWindow(window);
  vtkNew<vtkInteractorStyleTrackballCamera> style;
  interactor->SetInteractorStyle(style);
  renderer->ResetCamera();
  interactor->Initialize();
  window->Render();
  if (frames > 0)
  {
    for (int f = 0; f < frames; ++f)
    {
      renderer->GetActiveCamera()->Azimuth(360.0 / frames);
      renderer->ResetCameraClippingRange();
      window->Render();
    }
    std::cout << "rendered " << frames << " frames on " << vtkHybridRenderWindowFactory::GetLastDescription() << "\n";
  }
  else
  {
    interactor->Start();
  }
  if (!screenshot.empty())
  {
    vtkNew<vtkHybridWindowCapture> capture;
    capture->SetRenderWindow(window);
    vtkNew<vtkOIIOImageWriter> writer;
    writer->SetInputConnection(capture->GetOutputPort());
    writer->SetFileName(screenshot.c_str());
    if (!writer->Write())
    {
      std::cerr << writer->GetErrorMessage() << "\n";
      return 1;
    }
    std::cout << "wrote " << screenshot << "\n";
  }
  return 0;
}
