// Example: a fly-through inside a volume, as in virtual colonoscopy. The camera moves along the
// centerline of a tube (a synthetic "colon" with folds), looking ahead, and the frames become an
// animated GIF (or MP4 where ffmpeg is installed) and, optionally, PNG files.
//
//   FlyThrough [--frames N] [--size N] [--frames-dir DIR] OUT.gif|OUT.mp4
//
// With a CT of your own: read it (vtkHybridScene::LoadString or any VTK reader), give the
// centerline points, and use a preset (vtkHybridTransferFunction "ct-soft-tissue").
#include "vtkAutoInit.h"
VTK_MODULE_INIT(vtkRenderingOpenGL2);
VTK_MODULE_INIT(vtkRenderingVolumeOpenGL2);

#include "vtkCamera.h"
#include "vtkColorTransferFunction.h"
#include "vtkFloatArray.h"
#include "vtkHybridAnimationWriter.h"
#include "vtkHybridRenderSetup.h"
#include "vtkHybridRenderWindowFactory.h"
#include "vtkHybridVolumeRayCastMapper.h"
#include "vtkHybridWindowCapture.h"
#include "vtkImageData.h"
#include "vtkNew.h"
#include "vtkOIIOImageWriter.h"
#include "vtkPiecewiseFunction.h"
#include "vtkPointData.h"
#include "vtkRenderWindow.h"
#include "vtkRenderer.h"
#include "vtkSmartPointer.h"
#include "vtkVolume.h"
#include "vtkVolumeProperty.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <string>

namespace
{
const double Pi = 3.14159265358979;
const int Length = 128, Width = 48; // voxels along x, and across (y, z)

// The centerline of the tube at x (world = voxel coordinates, spacing 1).
void Center(double x, double c[3])
{
  c[0] = x;
  c[1] = 0.5 * (Width - 1) + 6.0 * std::sin(2.0 * Pi * x / Length);
  c[2] = 0.5 * (Width - 1) + 4.0 * std::sin(4.0 * Pi * x / Length);
}

// A tube wall of radius ~12 voxels with folds every 16 voxels: 1 on the wall, 0 inside and out.
vtkSmartPointer<vtkImageData> MakeColon()
{
  auto image = vtkSmartPointer<vtkImageData>::New();
  image->SetDimensions(Length, Width, Width);
  vtkNew<vtkFloatArray> values;
  values->SetName("density");
  values->SetNumberOfTuples(static_cast<vtkIdType>(Length) * Width * Width);
  vtkIdType id = 0;
  for (int k = 0; k < Width; ++k)
  {
    for (int j = 0; j < Width; ++j)
    {
      for (int i = 0; i < Length; ++i, ++id)
      {
        double c[3];
        Center(i, c);
        const double r = std::hypot(j - c[1], k - c[2]);
        const double radius = 12.0 * (1.0 - 0.15 * std::cos(2.0 * Pi * i / 16.0));
        values->SetValue(id, static_cast<float>(std::exp(-std::pow((r - radius) / 2.0, 2.0))));
      }
    }
  }
  image->GetPointData()->SetScalars(values);
  return image;
}
} // namespace

int main(int argc, char* argv[])
{
  int frames = 24, size = 192;
  std::string output, framesDir;
  for (int i = 1; i < argc; ++i)
  {
    const std::string arg = argv[i];
    if ((arg == "--frames" || arg == "--size" || arg == "--frames-dir") && i + 1 < argc)
    {
      const std::string value = argv[++i];
      arg == "--frames-dir" ? (void)(framesDir = value)
                            : (void)((arg == "--frames" ? frames : size) = std::atoi(value.c_str()));
    }
    else
    {
      output = arg;
    }
  }
  if (output.empty() || frames < 2 || size < 16)
  {
    std::cerr << "usage: FlyThrough [--frames N>=2] [--size N>=16] [--frames-dir DIR] OUT.gif|OUT.mp4\n";
    return 2;
  }

  // The volume and a transfer function that shows the wall, seen from inside.
  vtkNew<vtkColorTransferFunction> color;
  color->AddRGBPoint(0.0, 0.6, 0.25, 0.2);
  color->AddRGBPoint(1.0, 1.0, 0.75, 0.65);
  vtkNew<vtkPiecewiseFunction> opacity;
  opacity->AddPoint(0.0, 0.0);
  opacity->AddPoint(0.25, 0.0);
  opacity->AddPoint(0.6, 0.5);
  opacity->AddPoint(1.0, 0.9);
  vtkNew<vtkVolumeProperty> property;
  property->SetColor(color);
  property->SetScalarOpacity(opacity);
  property->SetInterpolationTypeToLinear();
  property->ShadeOn();
  vtkNew<vtkHybridVolumeRayCastMapper> mapper;
  mapper->SetInputData(MakeColon());
  mapper->SetSampleDistance(0.5);
  mapper->SetSlabSteps(32);
  vtkNew<vtkVolume> volume;
  volume->SetMapper(mapper);
  volume->SetProperty(property);

  auto window = vtkSmartPointer<vtkRenderWindow>::Take(
    vtkHybridRenderSetup::NewRenderWindow(nullptr, size, size));
  if (!window)
  {
    std::cerr << vtkHybridRenderWindowFactory::GetLastError() << "\n";
    return 1;
  }
  vtkNew<vtkRenderer> renderer;
  renderer->SetBackground(0.0, 0.0, 0.0);
  renderer->SetNearClippingPlaneTolerance(0.001); // the camera is inside the volume
  renderer->AddVolume(volume);
  window->AddRenderer(renderer);
  vtkCamera* camera = renderer->GetActiveCamera();
  camera->SetViewAngle(70.0);

  // The camera along the centerline, looking 8 voxels ahead.
  vtkNew<vtkHybridAnimationWriter> animation;
  animation->SetFileName(output.c_str());
  animation->SetFramesPerSecond(12);
  vtkNew<vtkHybridWindowCapture> capture;
  capture->SetRenderWindow(window);
  capture->ShouldRenderOff();
  for (int f = 0; f < frames; ++f)
  {
    const double x = 6.0 + (Length - 22.0) * f / (frames - 1);
    double position[3], ahead[3];
    Center(x, position);
    Center(x + 8.0, ahead);
    camera->SetPosition(position);
    camera->SetFocalPoint(ahead);
    camera->SetViewUp(0.0, 0.0, 1.0);
    renderer->ResetCameraClippingRange();
    window->Render();
    if (!capture->Capture() || !animation->AddFrame(capture->GetOutput()))
    {
      std::cerr << "frame " << f << ": " << capture->GetErrorMessage() << animation->GetErrorMessage() << "\n";
      return 1;
    }
    if (!framesDir.empty())
    {
      char name[64];
      std::snprintf(name, sizeof(name), "/frame_%03d.png", f);
      vtkNew<vtkOIIOImageWriter> writer;
      writer->SetInputConnection(capture->GetOutputPort());
      writer->SetFileName((framesDir + name).c_str());
      if (!writer->Write())
      {
        std::cerr << writer->GetErrorMessage() << "\n";
        return 1;
      }
    }
  }
  if (!animation->Write())
  {
    std::cerr << animation->GetErrorMessage() << "\n";
    return 1;
  }
  std::cout << "wrote " << output << " (" << frames << " frames)\n" << mapper->GetFrameStatisticsJSON() << "\n";
  return 0;
}
