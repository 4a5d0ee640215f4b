// vtkHybridFloatCapture: a scene whose exact alpha is 0.001 (a constant volume seen along
// parallel rays) reads back as ~0.001 from the float target with the hybrid mapper, and as a
// float value (no multiple of 1/255) with vtkGPUVolumeRayCastMapper and
// vtkFixedPointVolumeRayCastMapper, while the window's 8-bit framebuffer has 0 or 1/255;
// the renderer gets its own pass back; every refused call. Needs an OpenGL window (SKIP, 125).
#include "hybridSceneTestCheck.h"
#include "vtkCamera.h"
#include "vtkColorTransferFunction.h"
#include "vtkFloatArray.h"
#include "vtkHybridFloatCapture.h"
#include "vtkHybridRenderSetup.h"
#include "vtkHybridRenderWindowFactory.h"
#include "vtkHybridWindowCapture.h"
#include "vtkImageData.h"
#include "vtkNew.h"
#include "vtkPiecewiseFunction.h"
#include "vtkPointData.h"
#include "vtkRenderWindow.h"
#include "vtkRenderer.h"
#include "vtkSmartPointer.h"
#include "vtkVolume.h"
#include "vtkVolumeMapper.h"
#include "vtkVolumeProperty.h"

#include <cmath>
#include <cstdlib>
#include <string>

namespace
{
const int Size = 32;

// Alpha at the center pixel of a capture (float RGBA, row 0 = bottom).
double CenterAlpha(vtkImageData* image)
{
  auto* rgba = vtkFloatArray::SafeDownCast(image->GetPointData()->GetScalars());
  return rgba ? rgba->GetComponent((Size / 2) * Size + Size / 2, 3) : -1.0;
}

bool IsEightBitStep(double v)
{
  return std::fabs(v * 255.0 - std::round(v * 255.0)) < 0.02;
}

int RenderMapper(const char* name, vtkImageData* volumeData, vtkVolumeProperty* property)
{
  auto window = vtkSmartPointer<vtkRenderWindow>::Take(
    vtkHybridRenderSetup::NewRenderWindow(nullptr, Size, Size));
  if (!window)
  {
    std::cout << "SKIP: " << vtkHybridRenderWindowFactory::GetLastError() << "\n";
    return 125;
  }
  auto mapper = vtkSmartPointer<vtkVolumeMapper>::Take(vtkHybridRenderSetup::NewMapper(name, 0.5, 16, false));
  mapper->SetInputData(volumeData);
  vtkNew<vtkVolume> volume;
  volume->SetMapper(mapper);
  volume->SetProperty(property);
  vtkNew<vtkRenderer> renderer;
  renderer->SetBackgroundAlpha(0.0);
  renderer->AddVolume(volume);
  window->AddRenderer(renderer);
  vtkCamera* camera = renderer->GetActiveCamera();
  camera->ParallelProjectionOn();
  camera->SetParallelScale(12);
  camera->SetFocalPoint(7.5, 7.5, 7.5);
  camera->SetPosition(7.5, 7.5, 100);
  camera->SetViewUp(0, 1, 0);
  renderer->ResetCameraClippingRange();

  vtkNew<vtkHybridFloatCapture> capture;
  CHECK(capture->Capture() == 0);
  CHECK(std::string(capture->GetErrorMessage()) == "no renderer to capture (SetRenderer)");
  CHECK(capture->SetRenderer(renderer) == 1);
  CHECK(capture->GetRenderer() == renderer);
  CHECK(renderer->GetPass() != nullptr);
  CHECK(capture->Capture() == 0); // nothing drawn yet
  CHECK(std::string(capture->GetErrorMessage()).find("has not drawn a frame") != std::string::npos);
  window->Render();
  CHECK(capture->Capture() == 1);
  const double floatAlpha = CenterAlpha(capture->GetOutput());
  vtkNew<vtkHybridWindowCapture> eightBit;
  eightBit->SetRenderWindow(window);
  eightBit->ShouldRenderOff();
  CHECK(eightBit->Capture() == 1);
  const double windowAlpha = CenterAlpha(eightBit->GetOutput());
  std::cout << name << ": float alpha " << floatAlpha << ", window alpha " << windowAlpha << "\n";
  CHECK(IsEightBitStep(windowAlpha));
  if (std::string(name) == "hybrid")
  {
    CHECK(std::fabs(floatAlpha - 0.001) < 2e-5);
  }
  else
  {
    CHECK(floatAlpha > 0.0002 && floatAlpha < 0.004 && !IsEightBitStep(floatAlpha));
  }

  // A resized window must be rendered again before its float image is read.
  window->SetSize(Size + 4, Size);
  CHECK(capture->Capture() == 0);
  CHECK(std::string(capture->GetErrorMessage()).find("does not match the renderer's viewport") != std::string::npos);
  window->SetSize(Size, Size);
  // Letting go of the renderer gives it its own pass back.
  CHECK(capture->SetRenderer(nullptr) == 1);
  CHECK(renderer->GetPass() == nullptr);
  CHECK(capture->Capture() == 0);
  window->Render(); // still renders without the float target
  return 0;
}
} // namespace

int main()
{
  // 16^3 voxels of 1.0 along z: 15 world units; per-unit opacity so that 1 - (1 - a)^15 = 0.001.
  vtkNew<vtkImageData> data;
  data->SetDimensions(16, 16, 16);
  vtkNew<vtkFloatArray> ones;
  ones->SetNumberOfTuples(16 * 16 * 16);
  ones->FillValue(1.0f);
  data->GetPointData()->SetScalars(ones);
  const double a = 1.0 - std::pow(0.999, 1.0 / 15.0);
  vtkNew<vtkColorTransferFunction> color;
  color->AddRGBPoint(0, 1, 1, 1);
  color->AddRGBPoint(2, 1, 1, 1);
  vtkNew<vtkPiecewiseFunction> opacity;
  opacity->AddPoint(0, a);
  opacity->AddPoint(2, a);
  vtkNew<vtkVolumeProperty> property;
  property->SetColor(color);
  property->SetScalarOpacity(opacity);
  property->SetInterpolationTypeToLinear();
  for (const char* name : { "hybrid", "vtk-gpu", "vtk-cpu" })
  {
    if (RenderMapper(name, data, property) == 125)
    {
      return 125;
    }
  }
  return Failures == 0 ? EXIT_SUCCESS : EXIT_FAILURE;
}
