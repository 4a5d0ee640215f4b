// Example: a VTK volume-rendering pipeline that switches from vtkGPUVolumeRayCastMapper to
// vtkHybridVolumeRayCastMapper by changing one line, rendered headless to an image file.
//
//   MapperSwap [VOLUME.vti|.nii|.nii.gz|.mhd|.mha] [--output OUT.png] [--vtk-gpu]
//
// Without a volume it renders VTK's Wavelet source. --vtk-gpu renders the same
// pipeline with vtkGPUVolumeRayCastMapper, for comparison. Prints the frame statistics.
#include "vtkAutoInit.h"
VTK_MODULE_INIT(vtkRenderingOpenGL2);
VTK_MODULE_INIT(vtkRenderingVolumeOpenGL2);

#include "vtkCamera.h"
#include "vtkColorTransferFunction.h"
#include "vtkGPUVolumeRayCastMapper.h"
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

namespace
{
bool EndsWith(const std::string& s, const std::string& tail)
{
  return s.size() >= tail.size() && s.compare(s.size() - tail.size(), tail.size(), tail) == 0;
}

// The volume: VTK's reader for the file's format, or the Wavelet source.
vtkSmartPointer<vtkAlgorithm> NewSource(const std::string& input)
{
  if (input.empty())
  {
    auto wavelet = vtkSmartPointer<vtkRTAnalyticSource>::New();
    wavelet->SetWholeExtent(-40, 40, -40, 40, -40, 40);
    return wavelet;
  }
  if (EndsWith(input, ".vti"))
  {
    auto reader = vtkSmartPointer<vtkXMLImageDataReader>::New();
    reader->SetFileName(input.c_str());
    return reader;
  }
  if (EndsWith(input, ".nii") || EndsWith(input, ".nii.gz"))
  {
    auto reader = vtkSmartPointer<vtkNIFTIImageReader>::New();
    reader->SetFileName(input.c_str());
    return reader;
  }
  auto reader = vtkSmartPointer<vtkMetaImageReader>::New();
  reader->SetFileName(input.c_str());
  return reader;
}
} // namespace

int main(int argc, char* argv[])
{
  std::string input, output = "mapper_swap.png";
  bool vtkGPU = false;
  for (int i = 1; i < argc; ++i)
  {
    const std::string arg = argv[i];
    if (arg == "--output" && i + 1 < argc)
    {
      output = argv[++i];
    }
    else if (arg == "--vtk-gpu")
    {
      vtkGPU = true;
    }
    else
    {
      input = arg;
    }
  }

  // 1. The volume.
  vtkSmartPointer<vtkAlgorithm> source = NewSource(input);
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

  // 3. The mapper. This is the one line that differs from a vtkGPUVolumeRayCastMapper
  //    pipeline: vtkNew<vtkGPUVolumeRayCastMapper> mapper;
  vtkSmartPointer<vtkVolumeMapper> mapper;
  if (vtkGPU)
  {
    mapper = vtkSmartPointer<vtkGPUVolumeRayCastMapper>::New();
  }
  else
  {
    auto hybrid = vtkSmartPointer<vtkHybridVolumeRayCastMapper>::New();
    hybrid->SetSampleDistance(0.5);
    hybrid->SetSlabSteps(32); // N: samples per ray in the first GPU pass (or AutoBalanceOn())
    mapper = hybrid;
  }
  mapper->SetInputConnection(source->GetOutputPort());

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
  writer->SetAttribute("hybridvr:mapper", mapper->GetClassName());
  auto* hybrid = vtkHybridVolumeRayCastMapper::SafeDownCast(mapper);
  if (hybrid)
  {
    writer->SetAttribute("hybridvr:statistics", hybrid->GetFrameStatisticsJSON().c_str());
  }
  if (!writer->Write())
  {
    std::cerr << writer->GetErrorMessage() << "\n";
    return 1;
  }
  std::cout << "wrote " << output << " (" << mapper->GetClassName() << ", "
            << vtkHybridRenderWindowFactory::GetLastBackend() << ")\n";
  if (hybrid)
  {
    std::cout << hybrid->GetFrameStatisticsJSON() << "\n";
  }
  return 0;
}
