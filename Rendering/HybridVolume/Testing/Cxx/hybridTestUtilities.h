// Shared by the mapper's C++ tests: synthetic volumes, a headless scene, float read-back.
#ifndef hybridTestUtilities_h
#define hybridTestUtilities_h

#include "vtkCamera.h"
#include "vtkColorTransferFunction.h"
#include "vtkFloatArray.h"
#include "vtkHybridRenderWindowFactory.h"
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

#include "vtkAutoInit.h"
VTK_MODULE_INIT(vtkRenderingOpenGL2);
VTK_MODULE_INIT(vtkRenderingVolumeOpenGL2);

#include <cmath>
#include <cstdio>
#include <functional>
#include <vector>

namespace hybridtest
{
/// A float volume of n^3 voxels whose value is f(x, y, z) with x, y, z in [-1, 1].
inline vtkSmartPointer<vtkImageData> MakeVolume(
  int nx, int ny, int nz, const std::function<double(double, double, double)>& f, int type = VTK_FLOAT)
{
  auto img = vtkSmartPointer<vtkImageData>::New();
  img->SetDimensions(nx, ny, nz);
  img->SetSpacing(1.0, 1.0, 1.0);
  img->AllocateScalars(type, 1);
  vtkDataArray* s = img->GetPointData()->GetScalars();
  vtkIdType id = 0;
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i)
        s->SetComponent(id++, 0,
          f(nx > 1 ? 2.0 * i / (nx - 1) - 1.0 : 0.0, ny > 1 ? 2.0 * j / (ny - 1) - 1.0 : 0.0,
            nz > 1 ? 2.0 * k / (nz - 1) - 1.0 : 0.0));
  return img;
}

/// A renderer in a headless window (EGL or GLX), w x h, alpha planes on, black background alpha 0.
struct Scene
{
  vtkSmartPointer<vtkRenderWindow> Window;
  vtkNew<vtkRenderer> Renderer;
  vtkNew<vtkVolume> Volume;
  vtkNew<vtkVolumeProperty> Property;
  vtkNew<vtkColorTransferFunction> Color;
  vtkNew<vtkPiecewiseFunction> Opacity;

  bool Init(int w, int h)
  {
    this->Window = vtkSmartPointer<vtkRenderWindow>::Take(
      vtkHybridRenderWindowFactory::CreateRenderWindow(nullptr));
    if (!this->Window)
    {
      std::printf("SKIP: no headless OpenGL window: %s\n", vtkHybridRenderWindowFactory::GetLastError());
      return false;
    }
    this->Window->SetSize(w, h);
    this->Window->SetAlphaBitPlanes(1);
    this->Window->SetMultiSamples(0);
    this->Window->AddRenderer(this->Renderer);
    this->Renderer->SetBackground(0, 0, 0);
    this->Renderer->SetBackgroundAlpha(0.0);
    this->Property->SetColor(this->Color);
    this->Property->SetScalarOpacity(this->Opacity);
    this->Property->SetInterpolationTypeToLinear();
    this->Volume->SetProperty(this->Property);
    this->Renderer->AddVolume(this->Volume);
    return true;
  }

  void LookFrom(double x, double y, double z, double angle = 30.0)
  {
    vtkCamera* cam = this->Renderer->GetActiveCamera();
    cam->SetFocalPoint(0, 0, 0);
    cam->SetPosition(x, y, z);
    cam->SetViewUp(0, 0, 1);
    cam->SetViewAngle(angle);
    this->Renderer->ResetCameraClippingRange();
  }

  /// Render with `mapper` and return float RGBA (row 0 bottom).
  std::vector<float> Render(vtkVolumeMapper* mapper)
  {
    this->Volume->SetMapper(mapper);
    this->Renderer->ResetCameraClippingRange();
    this->Window->Render();
    int* size = this->Window->GetSize();
    vtkNew<vtkFloatArray> px;
    this->Window->GetRGBAPixelData(0, 0, size[0] - 1, size[1] - 1, 0, px);
    return std::vector<float>(px->GetPointer(0), px->GetPointer(0) + 4 * size[0] * size[1]);
  }
};

inline double RMSE(const std::vector<float>& a, const std::vector<float>& b, int channel = -1)
{
  double s = 0.0;
  size_t n = 0;
  for (size_t i = 0; i < a.size() && i < b.size(); ++i)
  {
    if (channel >= 0 && static_cast<int>(i % 4) != channel)
      continue;
    s += (a[i] - b[i]) * (a[i] - b[i]);
    ++n;
  }
  return n ? std::sqrt(s / n) : 0.0;
}

inline double MaxAbs(const std::vector<float>& a, const std::vector<float>& b)
{
  double m = 0.0;
  for (size_t i = 0; i < a.size() && i < b.size(); ++i)
    m = std::max(m, static_cast<double>(std::fabs(a[i] - b[i])));
  return m;
}

inline double Coverage(const std::vector<float>& a, float threshold = 0.02f)
{
  size_t c = 0;
  for (size_t i = 3; i < a.size(); i += 4)
    c += a[i] > threshold ? 1 : 0;
  return 4.0 * c / a.size();
}

inline bool AllFinite(const std::vector<float>& a)
{
  for (float v : a)
    if (!std::isfinite(v))
      return false;
  return true;
}
}

#endif
