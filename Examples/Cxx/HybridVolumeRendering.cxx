// Example: render a volume with vtkHybridVolumeRayCastMapper, headless, to an image file.
//
//   HybridVolumeRendering [VOLUME.vti|.nii|.nii.gz|.mhd] [OUT.png]
//
// Without a volume it renders VTK's Wavelet source. The pipeline is the one of
// vtkGPUVolumeRayCastMapper: only the mapper's line differs.
#include "vtkAutoInit.h"
VTK_MODULE_INIT(vtkRenderingOpenGL2);
VTK_MODULE_INIT(vtkRenderingVolumeOpenGL2);

#include "vtkCamera.h"
#include "vtkColorTransferFunction.h"
#include "vtkHybridRenderWindowFactory.h"
#include "vtkHybridVolumeRayCastMapper.h"
#include "vtkHybridWindowCapture.h"
#include "vtkImageData.h"
#include "vtkMetaImageReader.h"
#include "vtkNIFTIImageReader.h"
#include "vtkNew.h"
#include "vtkOIIOImageWriter.h"
#include "vtkPiecewiseFunction.h"
#include "vtkRTAnalyticSource.h"
#include "vtkRenderWindow.h"
#include "vtkRenderer.h"
#include "vtkSmartPointer.h"
#include "vtkVolume.h"
#include "vtkVolumeProperty.h"
#include "vtkXMLImageDataReader.h"

#include <iostream>
#include <string>

int main(int argc, char* argv[])
{
  const std::string input = argc > 1 ? argv[1] : "";
  const std::string output = argc > 2 ? argv[2] : "hybrid_volume.png";

  // 1. The volume.
  vtkSmartPointer<vtkAlgorithm> source;
  auto endsWith = [&](const char* e) {
    const std::string s(e);
    return input.size() >= s.size() && input.compare(input.size() - s.size(), s.size(), s) == 0;
  };
  if (input.empty())
  {
    auto wavelet = vtkSmartPointer<vtkRTAnalyticSource>::New();
    wavelet->SetWholeExtent(-40, 40, -40, 40, -40, 40);
    source = wavelet;
  }
  else if (endsWith(".vti"))
  {
    auto r = vtkSmartPointer<vtkXMLImageDataReader>::New();
    r->SetFileName(input.c_str());
    source = r;
  }
  else if (endsWith(".nii") || endsWith(".nii.gz"))
  {
    auto r = vtkSmartPointer<vtkNIFTIImageReader>::New();
    r->SetFileName(input.c_str());
    source = r;
  }
  else
  {
    auto r = vtkSmartPointer<vtkMetaImageReader>::New();
    r->SetFileName(input.c_str());
    source = r;
  }
  source->Update();
  vtkImageData* image = vtkImageData::SafeDownCast(source->GetOutputDataObject(0));
  if (!image || image->GetNumberOfPoints() == 0)
  {
    std::cerr << "cannot read " << input << "\n";
    return 1;
  }
  double range[2];
  image->GetScalarRange(range);

  // 2. Transfer functions: transparent below 30 % of the range, then a color ramp.
  vtkNew<vtkColorTransferFunction> color;
  color->AddRGBPoint(range[0], 0.1, 0.2, 0.6);
  color->AddRGBPoint(range[0] + 0.6 * (range[1] - range[0]), 0.9, 0.5, 0.3);
  color->AddRGBPoint(range[1], 1.0, 1.0, 0.9);
  vtkNew<vtkPiecewiseFunction> opacity;
  opacity->AddPoint(range[0], 0.0);
  opacity->AddPoint(range[0] + 0.3 * (range[1] - range[0]), 0.0);
  opacity->AddPoint(range[1], 0.6);
  vtkNew<vtkVolumeProperty> property;
  property->SetColor(color);
  property->SetScalarOpacity(opacity);
  property->SetInterpolationTypeToLinear();
  property->ShadeOn();

  // 3. The mapper: this is the one line that differs from vtkGPUVolumeRayCastMapper.
  vtkNew<vtkHybridVolumeRayCastMapper> mapper;
  mapper->SetInputConnection(source->GetOutputPort());
  mapper->SetSampleDistance(0.5);
  mapper->SetSlabSteps(32);

  vtkNew<vtkVolume> volume;
  volume->SetMapper(mapper);
  volume->SetProperty(property);

  // 4. A headless window (EGL without a display, GLX with one).
  auto window = vtkSmartPointer<vtkRenderWindow>::Take(
    vtkHybridRenderWindowFactory::CreateRenderWindow(nullptr));
  if (!window)
  {
    std::cerr << vtkHybridRenderWindowFactory::GetLastError() << "\n";
    return 1;
  }
  window->SetSize(256, 256);
  window->SetMultiSamples(0);
  window->SetAlphaBitPlanes(1);
  vtkNew<vtkRenderer> renderer;
  renderer->SetBackground(0.1, 0.1, 0.15);
  renderer->SetBackgroundAlpha(0.0);
  renderer->AddVolume(volume);
  window->AddRenderer(renderer);
  renderer->ResetCamera();
  renderer->GetActiveCamera()->Azimuth(30);
  renderer->GetActiveCamera()->Elevation(20);
  renderer->ResetCameraClippingRange();
  window->Render();

  // 5. The image through OpenImageIO, with the frame's statistics as metadata.
  vtkNew<vtkHybridWindowCapture> capture;
  capture->SetRenderWindow(window);
  vtkNew<vtkOIIOImageWriter> writer;
  writer->SetFileName(output.c_str());
  writer->SetInputConnection(capture->GetOutputPort());
  writer->SetAttribute("hybridvr:mapper", "hybrid");
  writer->SetAttribute("hybridvr:statistics", mapper->GetFrameStatisticsJSON().c_str());
  if (!writer->Write())
  {
    std::cerr << writer->GetErrorMessage() << "\n";
    return 1;
  }
  std::cout << "wrote " << output << " (" << vtkHybridRenderWindowFactory::GetLastBackend()
            << ")\n"
            << mapper->GetFrameStatisticsJSON() << "\n";
  return 0;
}
