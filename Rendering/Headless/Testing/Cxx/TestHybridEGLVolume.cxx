// vtkGPUVolumeRayCastMapper in a vtkHybridEGLRenderWindow: a 32^3 Wavelet rendered at 64 x 64.
// Checks that the image is a plausible volume rendering (coverage, empty corners, the center's
// opacity and color), that it agrees with VTK's CPU ray caster, and that the mapper renders
// again after the window was finalized.
#include "vtkCamera.h"
#include "vtkColorTransferFunction.h"
#include "vtkFixedPointVolumeRayCastMapper.h"
#include "vtkFloatArray.h"
#include "vtkGPUVolumeRayCastMapper.h"
#include "vtkHybridEGLRenderWindow.h"
#include "vtkImageData.h"
#include "vtkNew.h"
#include "vtkPiecewiseFunction.h"
#include "vtkRTAnalyticSource.h"
#include "vtkRenderer.h"
#include "vtkVolume.h"
#include "vtkVolumeProperty.h"

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

namespace
{
struct ImageStats
{
  std::vector<float> RGBA;
  int Width = 0;
  int Height = 0;
  double Coverage = 0.0; // fraction of pixels with alpha > 0.02
  double MeanAlpha = 0.0;

  const float* Pixel(int x, int y) const
  {
    return this->RGBA.data() + 4 * (static_cast<size_t>(y) * this->Width + x);
  }
};

bool Read(vtkRenderWindow* window, ImageStats& stats)
{
  stats.Width = window->GetSize()[0];
  stats.Height = window->GetSize()[1];
  vtkNew<vtkFloatArray> rgba;
  if (!window->GetRGBAPixelData(0, 0, stats.Width - 1, stats.Height - 1, 0, rgba) ||
    rgba->GetNumberOfTuples() != static_cast<vtkIdType>(stats.Width) * stats.Height)
  {
    return false;
  }
  stats.RGBA.assign(rgba->GetPointer(0), rgba->GetPointer(0) + 4 * rgba->GetNumberOfTuples());
  size_t covered = 0;
  double sum = 0.0;
  const size_t n = static_cast<size_t>(stats.Width) * stats.Height;
  for (size_t i = 0; i < n; ++i)
  {
    const float a = stats.RGBA[4 * i + 3];
    sum += a;
    covered += a > 0.02f ? 1 : 0;
  }
  stats.Coverage = static_cast<double>(covered) / n;
  stats.MeanAlpha = sum / n;
  return true;
}

bool Plausible(const ImageStats& stats, const char* what)
{
  const float* center = stats.Pixel(stats.Width / 2, stats.Height / 2);
  const float* corner = stats.Pixel(0, 0);
  std::printf("%s: coverage %.3f, mean alpha %.4f, center (%.4f, %.4f, %.4f, %.4f), corner alpha "
              "%.4f\n",
    what, stats.Coverage, stats.MeanAlpha, center[0], center[1], center[2], center[3], corner[3]);
  bool ok = true;
  if (stats.Coverage < 0.25 || stats.Coverage > 0.95)
  {
    std::fprintf(stderr, "FAIL: %s: coverage %.3f is outside [0.25, 0.95]\n", what, stats.Coverage);
    ok = false;
  }
  if (center[3] < 0.2f || center[3] > 1.0f + 1e-3f)
  {
    std::fprintf(stderr, "FAIL: %s: center alpha %.4f is outside [0.2, 1]\n", what, center[3]);
    ok = false;
  }
  // Premultiplied color from a transfer function whose colors all have some red and blue.
  if (center[0] <= 0.02f || center[2] <= 0.02f || center[0] > center[3] + 0.02f)
  {
    std::fprintf(stderr, "FAIL: %s: center color is implausible\n", what);
    ok = false;
  }
  if (corner[3] > 0.01f)
  {
    std::fprintf(stderr, "FAIL: %s: corner alpha %.4f, expected empty background\n", what,
      corner[3]);
    ok = false;
  }
  return ok;
}

double MeanAbsoluteDifference(const ImageStats& a, const ImageStats& b)
{
  double sum = 0.0;
  for (size_t i = 0; i < a.RGBA.size(); ++i)
  {
    sum += std::fabs(a.RGBA[i] - b.RGBA[i]);
  }
  return sum / a.RGBA.size();
}
}

int main(int, char*[])
{
  vtkNew<vtkRTAnalyticSource> wavelet;
  wavelet->SetWholeExtent(-16, 15, -16, 15, -16, 15);
  wavelet->Update();
  double range[2];
  wavelet->GetOutput()->GetScalarRange(range);
  std::printf("wavelet 32^3, scalar range [%g, %g]\n", range[0], range[1]);

  vtkNew<vtkColorTransferFunction> color;
  color->AddRGBPoint(range[0], 0.2, 0.2, 1.0);
  color->AddRGBPoint(0.5 * (range[0] + range[1]), 1.0, 1.0, 1.0);
  color->AddRGBPoint(range[1], 1.0, 0.2, 0.2);
  vtkNew<vtkPiecewiseFunction> opacity;
  opacity->AddPoint(range[0], 0.0);
  opacity->AddPoint(range[1], 0.6);
  vtkNew<vtkVolumeProperty> property;
  property->SetColor(color);
  property->SetScalarOpacity(opacity);
  property->SetScalarOpacityUnitDistance(4.0);
  property->SetInterpolationTypeToLinear();
  property->ShadeOff();

  vtkNew<vtkGPUVolumeRayCastMapper> gpuMapper;
  gpuMapper->SetInputConnection(wavelet->GetOutputPort());
  gpuMapper->AutoAdjustSampleDistancesOff();
  gpuMapper->SetSampleDistance(0.25);
  vtkNew<vtkVolume> volume;
  volume->SetMapper(gpuMapper);
  volume->SetProperty(property);

  vtkNew<vtkRenderer> renderer;
  renderer->AddVolume(volume);
  renderer->SetBackground(0.0, 0.0, 0.0);
  renderer->SetBackgroundAlpha(0.0);

  vtkNew<vtkHybridEGLRenderWindow> window;
  window->SetSize(64, 64);
  window->SetMultiSamples(0);
  window->AddRenderer(renderer);
  window->Initialize();
  if (!window->HasValidContext())
  {
    std::printf("SKIP: no EGL platform works here: %s\n", window->GetInitializationError());
    return 125;
  }
  std::printf("EGL: %s, %s\n", window->GetActivePlatformAsString(),
    window->GetActiveDeviceDescription());

  if (!gpuMapper->IsRenderSupported(window, property))
  {
    std::fprintf(stderr, "FAIL: vtkGPUVolumeRayCastMapper says rendering is not supported\n");
    return 1;
  }

  vtkCamera* camera = renderer->GetActiveCamera();
  camera->SetPosition(0.0, 0.0, 1.0);
  camera->SetFocalPoint(0.0, 0.0, 0.0);
  camera->SetViewUp(0.0, 1.0, 0.0);
  camera->Azimuth(30.0);
  camera->Elevation(20.0);
  renderer->ResetCamera();
  camera->Zoom(1.3);
  renderer->ResetCameraClippingRange();

  window->Render();
  ImageStats gpu;
  if (!Read(window, gpu) || !Plausible(gpu, "GPU mapper"))
  {
    return 1;
  }

  // VTK's CPU ray caster on the same scene: a loose agreement check.
  vtkNew<vtkFixedPointVolumeRayCastMapper> cpuMapper;
  cpuMapper->SetInputConnection(wavelet->GetOutputPort());
  cpuMapper->AutoAdjustSampleDistancesOff();
  cpuMapper->SetSampleDistance(0.25);
  cpuMapper->SetInteractiveSampleDistance(0.25);
  cpuMapper->SetImageSampleDistance(1.0);
  cpuMapper->SetMaximumImageSampleDistance(1.0);
  volume->SetMapper(cpuMapper);
  window->Render();
  ImageStats cpu;
  if (!Read(window, cpu) || !Plausible(cpu, "CPU mapper"))
  {
    return 1;
  }
  const double difference = MeanAbsoluteDifference(gpu, cpu);
  std::printf("mean |GPU - CPU| over RGBA: %.4f\n", difference);
  if (difference > 0.05)
  {
    std::fprintf(stderr, "FAIL: GPU and CPU images differ by %.4f on average\n", difference);
    return 1;
  }

  // The GPU mapper again, after the window lost and re-created its context.
  volume->SetMapper(gpuMapper);
  window->Finalize();
  window->Render();
  ImageStats again;
  if (!Read(window, again) || !Plausible(again, "GPU mapper after Finalize"))
  {
    return 1;
  }
  const double repeat = MeanAbsoluteDifference(gpu, again);
  std::printf("mean |first - again|: %.6f\n", repeat);
  if (repeat > 1e-3)
  {
    std::fprintf(stderr, "FAIL: the GPU image changed after re-initialization (%.6f)\n", repeat);
    return 1;
  }

  std::printf("PASS\n");
  return 0;
}
