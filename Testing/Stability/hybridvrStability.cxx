// hybridvr-stability: one case of the stability suite ("Error against run time", deliverable 3)
// rendered by one mapper, in a process of its own so that a crash or a hang of one mapper on
// one case cannot take the suite down.
//
//   hybridvr-stability --case NAME --mapper hybrid|vtk-gpu|vtk-cpu|reference --out result.json
//                      [--reference-image ref.exr] [--write-image out.exr] [--timeout SECONDS]
//   hybridvr-stability --list         case names, one per line
//   hybridvr-stability --describe     case, expected image, stated bound and why (Markdown rows)
//
// Every case builds a small scene, renders it with the mapper into a float32 framebuffer
// (vtkFramebufferPass, so that NaN, Inf and values below 1/255 are seen as they are; the window's
// 8-bit image is captured too, with vtkHybridWindowCapture) and compares the float image with
// vtkOIIOImageCompare to the case's expected image: the reference integrator
// (vtkHybridReferenceIntegrator, the continuous emission-absorption model), a closed-form
// image, or the background. Each case states its bound (see --describe and CaseSpec::Why).
// The mapper (with the case's sampling), the window and the message collection come from
// vtkHybridRenderSetup and vtkHybridOutputWindow, as in the hybridvr program.
//
// Exit status: 0 the case passed (hybrid, reference) or was recorded (VTK's mappers, whose
// outcome never fails the suite); 1 the hybrid mapper (or the reference's finiteness) failed
// the case; 2 usage error; 124 the watchdog (--timeout) fired; 125 no OpenGL window (SKIP).
// The JSON written to --out says what happened in every case (also when the watchdog fires).

#include "vtkCamera.h"
#include "vtkColorTransferFunction.h"
#include "vtkFloatArray.h"
#include "vtkFramebufferPass.h"
#include "vtkHybridOutputWindow.h"
#include "vtkHybridReferenceIntegrator.h"
#include "vtkHybridRenderSetup.h"
#include "vtkHybridRenderWindowFactory.h"
#include "vtkHybridVolumeRayCastMapper.h"
#include "vtkHybridWindowCapture.h"
#include "vtkImageData.h"
#include "vtkNew.h"
#include "vtkOIIOImageCompare.h"
#include "vtkOIIOImageReader.h"
#include "vtkOIIOImageWriter.h"
#include "vtkOpenGLRenderWindow.h"
#include "vtkOpenGLRenderer.h"
#include "vtkPiecewiseFunction.h"
#include "vtkPixelBufferObject.h"
#include "vtkPointData.h"
#include "vtkRenderStepsPass.h"
#include "vtkRenderWindow.h"
#include "vtkSmartPointer.h"
#include "vtkTextureObject.h"
#include "vtkVolume.h"
#include "vtkVolumeProperty.h"

#include "vtkAutoInit.h"
VTK_MODULE_INIT(vtkRenderingOpenGL2);
VTK_MODULE_INIT(vtkRenderingVolumeOpenGL2);

#include <nlohmann/json.hpp>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <functional>
#include <iostream>
#include <limits>
#include <mutex>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

using Json = nlohmann::ordered_json;

namespace
{
//------------------------------------------------------------------------------
// Case description.
enum class Expect
{
  Reference,  // the reference integrator's image of the same scene (adaptive, Tolerance 1e-4)
  Analytic,   // a constant closed-form RGBA on every pixel
  Background, // nothing visible: RGBA = (0, 0, 0, 0) everywhere
};

struct CaseSpec
{
  // Scene.
  vtkSmartPointer<vtkImageData> Volume;
  vtkNew<vtkVolumeProperty> Property;
  vtkNew<vtkColorTransferFunction> Color;
  vtkNew<vtkPiecewiseFunction> Opacity;
  std::function<void(vtkCamera*)> Camera;
  int Width = 64;
  int Height = 64;
  double SampleDistance = 0.25;
  int SlabSteps = 32;

  // What the image is compared with, and the bound the hybrid mapper must meet.
  Expect Expected = Expect::Reference;
  double AnalyticRGBA[4] = { 0, 0, 0, 0 };
  double MaxRMSE = -1.0;        // RMSE over all pixels and channels (normalized units)
  double MaxAbs = -1.0;         // largest |d| over all samples
  double MaxAlphaAbs = -1.0;    // largest |d| of the alpha channel
  double MaxRelative = -1.0;    // largest |d| / expected per channel (analytic cases)
  double MaxSlabStepsAbs = -1.0; // hybrid only: largest |d| against the same scene at N = 32
  bool ErrorAllowed = false;    // a clear error message (and nothing drawn) is an accepted outcome
  std::string Why;              // why that bound
  std::string Summary;          // one line: what the case is

  // The reference may integrate another property (constant-shading: the ambient-only colors)
  // or another volume (nan-inf-voxels: the hybrid mapper's convention, a second metric).
  std::function<void(vtkVolumeProperty*, vtkColorTransferFunction*)> ReferenceColor;
  vtkSmartPointer<vtkImageData> ConventionVolume;
  double MaxConventionRMSE = -1.0;
};

//------------------------------------------------------------------------------
// Volumes. Field functions take x, y, z in [-1, 1] across the volume.
vtkSmartPointer<vtkImageData> MakeVolume(int nx, int ny, int nz, double spacing,
  const std::function<double(double, double, double)>& f, int type = VTK_FLOAT)
{
  auto img = vtkSmartPointer<vtkImageData>::New();
  img->SetDimensions(nx, ny, nz);
  img->SetSpacing(spacing, spacing, spacing);
  img->SetOrigin(-0.5 * (nx - 1) * spacing, -0.5 * (ny - 1) * spacing, -0.5 * (nz - 1) * spacing);
  img->AllocateScalars(type, 1);
  vtkDataArray* s = img->GetPointData()->GetScalars();
  vtkIdType id = 0;
  for (int k = 0; k < nz; ++k)
  {
    for (int j = 0; j < ny; ++j)
    {
      for (int i = 0; i < nx; ++i)
      {
        const double x = nx > 1 ? 2.0 * i / (nx - 1) - 1.0 : 0.0;
        const double y = ny > 1 ? 2.0 * j / (ny - 1) - 1.0 : 0.0;
        const double z = nz > 1 ? 2.0 * k / (nz - 1) - 1.0 : 0.0;
        s->SetComponent(id++, 0, f(x, y, z));
      }
    }
  }
  return img;
}

// Smooth, non-zero on every face (no empty space): values in about [0.05, 0.95].
double Smooth(double x, double y, double z)
{
  return 0.5 + 0.25 * std::sin(2.1 * x + 0.3) * std::cos(1.7 * y) + 0.2 * z;
}

// Density blob inside radius 0.8, 0 outside (empty space to skip): values in [0, ~1.2].
double Blob(double x, double y, double z)
{
  const double r = std::sqrt(x * x + y * y + 1.3 * z * z);
  return r < 0.8 ? (1.0 - r) * (1.0 + 0.3 * std::sin(6.0 * x)) : 0.0;
}

// The usual transfer functions over [lo, hi]: a color ramp, opacity 0 over the lowest tenth,
// then a ramp to amax per unit distance u.
void RampTransfer(CaseSpec& c, double lo, double hi, double amax, double u = 1.0)
{
  c.Color->RemoveAllPoints();
  c.Color->AddRGBPoint(lo, 0.2, 0.3, 1.0);
  c.Color->AddRGBPoint(lo + 0.5 * (hi - lo), 1.0, 0.4, 0.2);
  c.Color->AddRGBPoint(hi, 1.0, 1.0, 0.7);
  c.Opacity->RemoveAllPoints();
  c.Opacity->AddPoint(lo, 0.0);
  c.Opacity->AddPoint(lo + 0.1 * (hi - lo), 0.0);
  c.Opacity->AddPoint(hi, amax);
  c.Property->SetScalarOpacityUnitDistance(u);
}

// Camera looking at the origin from direction (dx, dy, dz) at distance `dist`.
std::function<void(vtkCamera*)> LookFrom(double dx, double dy, double dz, double dist, double angle = 30.0)
{
  return [=](vtkCamera* cam) {
    const double n = std::sqrt(dx * dx + dy * dy + dz * dz);
    cam->SetFocalPoint(0, 0, 0);
    cam->SetPosition(dist * dx / n, dist * dy / n, dist * dz / n);
    cam->SetViewUp(0, 0, 1);
    cam->SetViewAngle(angle);
  };
}

const char* kNominalWhy =
  "RMSE 0.002 is half an 8-bit step (a difference that cannot show on average in 8-bit output), "
  "max 0.02 five steps for the worst pixel (box edges, where the clipped ray length is most "
  "sensitive); the hybrid mapper's own discretization at d <= 0.25 voxel (midpoint samples, "
  "O(d^2) optical depth, 4096-entry table) is ~1e-4";

void NominalBound(CaseSpec& c)
{
  c.MaxRMSE = 0.002;
  c.MaxAbs = 0.02;
  c.Why = kNominalWhy;
}

// The nominal scene: 24^3 blob, perspective, 64x64, d = 0.25 voxel, scaled by `scale`.
void Nominal(CaseSpec& c, double scale = 1.0, int n = 24)
{
  c.Volume = MakeVolume(n, n, n, scale, Blob);
  RampTransfer(c, 0.0, 1.2, 0.5, scale);
  c.Camera = LookFrom(0.3, -1.0, 0.4, 3.0 * n * scale);
  c.SampleDistance = 0.25 * scale;
  NominalBound(c);
}

//------------------------------------------------------------------------------
// The cases. Each returns false for an unknown name.
using CaseBuilder = std::function<void(CaseSpec&)>;

struct CaseEntry
{
  const char* Name;
  CaseBuilder Build;
};

const std::vector<CaseEntry>& Cases()
{
  static const std::vector<CaseEntry> cases = {
    { "opacity-one",
      [](CaseSpec& c) {
        c.Summary = "opacity 1 for every scalar (sigma infinite): every ray saturates on entry";
        c.Volume = MakeVolume(24, 24, 24, 1.0, Smooth);
        RampTransfer(c, 0.0, 1.0, 1.0);
        c.Opacity->RemoveAllPoints();
        c.Opacity->AddPoint(0.0, 1.0);
        c.Opacity->AddPoint(1.0, 1.0);
        c.Camera = LookFrom(0.3, -1.0, 0.4, 72.0);
        c.MaxRMSE = 0.01;
        c.MaxAlphaAbs = 1e-3;
        c.Why = "RMSE: the first sample sits half a step inside the box, where the color differs "
                "from the entry color by < 0.01; alpha is exactly 1 on every ray that meets the box "
                "and 0 elsewhere (pixel-center rays are the same for both)";
      } },
    { "tiny-opacity-long-ray",
      [](CaseSpec& c) {
        c.Summary = "opacity 1e-6 per unit, d = 1e-3, rays of length 1000: 1e6 steps per ray";
        // 2x2x2 voxels of spacing 1000: the box spans [-500, 500]^3; a parallel view along -z
        // narrower than the box gives every ray the same length L = 1000.
        c.Volume = MakeVolume(2, 2, 2, 1000.0, [](double, double, double) { return 1.0; });
        c.Color->AddRGBPoint(0.0, 1.0, 0.5, 0.25);
        c.Color->AddRGBPoint(2.0, 1.0, 0.5, 0.25);
        c.Opacity->AddPoint(0.0, 1e-6);
        c.Opacity->AddPoint(2.0, 1e-6);
        c.Property->SetScalarOpacityUnitDistance(1.0);
        c.Camera = [](vtkCamera* cam) {
          cam->SetFocalPoint(0, 0, 0);
          cam->SetPosition(0, 0, 2000);
          cam->SetViewUp(0, 1, 0);
          cam->ParallelProjectionOn();
          cam->SetParallelScale(100);
        };
        c.Width = c.Height = 4;
        c.SampleDistance = 1e-3;
        c.Expected = Expect::Analytic;
        const double a = -std::expm1(-1000.0 * -std::log1p(-1e-6));
        const double rgb[3] = { 1.0, 0.5, 0.25 };
        for (int k = 0; k < 3; ++k)
        {
          c.AnalyticRGBA[k] = rgb[k] * a; // constant color: C = c (1 - exp(-tau))
        }
        c.AnalyticRGBA[3] = a;
        c.MaxRelative = 1e-3;
        c.Why = "relative error 1e-3 on A = 1 - exp(-L * -ln(1 - 1e-6)) = 9.995e-4 and on RGB: float32 "
                "1 - exp(-x) at x = 1e-3 alone costs up to ~1.2e-4 relative; a mapper that "
                "composites 1 - (1 - 1e-6)^(d/u) per step in float32 gets 0 (100% error)";
      } },
    { "spacing-1e-6",
      [](CaseSpec& c) {
        c.Summary = "the nominal scene with spacing 1e-6 (camera, d and unit distance scaled too)";
        Nominal(c, 1e-6);
        c.Why = std::string(kNominalWhy) + "; the scene is the nominal one scaled by 1e-6 (sample "
                                           "and unit distances too): same image, same bound";
      } },
    { "spacing-1e6",
      [](CaseSpec& c) {
        c.Summary = "the nominal scene with spacing 1e6 (camera, d and unit distance scaled too)";
        Nominal(c, 1e6);
        c.Why = std::string(kNominalWhy) + "; the scene is the nominal one scaled by 1e6 (sample "
                                           "and unit distances too): same image, same bound";
      } },
    { "range-float-limits",
      [](CaseSpec& c) {
        c.Summary = "float scalars in [-3e38, 3e38] (transfer functions over the same range)";
        c.Volume = MakeVolume(24, 24, 24, 1.0,
          [](double x, double y, double z) { return 3e38 * (2.0 * Smooth(x, y, z) - 1.0); });
        RampTransfer(c, -3e38, 3e38, 0.3);
        c.Camera = LookFrom(0.3, -1.0, 0.4, 72.0);
        NominalBound(c);
      } },
    { "range-negative",
      [](CaseSpec& c) {
        c.Summary = "negative scalars in [-3000, -1000] (short)";
        c.Volume = MakeVolume(24, 24, 24, 1.0,
          [](double x, double y, double z) { return -3000.0 + 2000.0 * Blob(x, y, z) / 1.2; },
          VTK_SHORT);
        RampTransfer(c, -3000.0, -1000.0, 0.5);
        c.Camera = LookFrom(0.3, -1.0, 0.4, 72.0);
        NominalBound(c);
      } },
    { "range-width-1e-30",
      [](CaseSpec& c) {
        c.Summary = "float scalars in [1e-30, 2e-30] (range width 1e-30)";
        c.Volume = MakeVolume(24, 24, 24, 1.0,
          [](double x, double y, double z) { return 1e-30 * (1.0 + Blob(x, y, z) / 1.2); });
        RampTransfer(c, 1e-30, 2e-30, 0.5);
        c.Camera = LookFrom(0.3, -1.0, 0.4, 72.0);
        NominalBound(c);
      } },
    { "nan-inf-voxels",
      [](CaseSpec& c) {
        c.Summary = "the nominal scene with 24 NaN, 12 +Inf and 12 -Inf voxels (inside and outside the blob)";
        Nominal(c);
        auto sanitized = vtkSmartPointer<vtkImageData>::New();
        sanitized->DeepCopy(c.Volume);
        vtkDataArray* raw = c.Volume->GetPointData()->GetScalars();
        vtkDataArray* san = sanitized->GetPointData()->GetScalars();
        double range[2];
        raw->GetRange(range);
        const vtkIdType n = raw->GetNumberOfTuples();
        for (int i = 0; i < 48; ++i)
        {
          const vtkIdType id = (static_cast<vtkIdType>(i) * 7919 + 1234) % n;
          const int kind = i % 4; // 0, 1: NaN; 2: +Inf; 3: -Inf
          const double inf = std::numeric_limits<double>::infinity();
          raw->SetComponent(id, 0, kind < 2 ? std::nan("") : (kind == 2 ? inf : -inf));
          san->SetComponent(id, 0, kind == 2 ? range[1] : range[0]);
        }
        c.ConventionVolume = sanitized;
        c.Why = "finite image; the reference is the model every mapper is measured against, NaN "
                "and Inf included, so the nominal bound. Recorded, not checked ('conv'): the "
                "RMSE against the reference of the volume with the hybrid mapper's documented "
                "replacement (NaN, -Inf -> range minimum, +Inf -> maximum), which tells a "
                "convention difference (reference: NaN empties its cells, +-Inf acts as +-1e300) "
                "from an integration error";
      } },
    { "volume-1x1x1",
      [](CaseSpec& c) {
        c.Summary = "a single voxel";
        c.Volume = MakeVolume(1, 1, 1, 1.0, [](double, double, double) { return 1.0; });
        RampTransfer(c, 0.0, 1.0, 0.9);
        c.Camera = LookFrom(0.3, -1.0, 0.4, 5.0);
        c.Expected = Expect::Background;
        c.MaxAbs = 0.0;
        c.ErrorAllowed = true;
        c.Why = "no thickness along any axis: nothing to integrate (the reference's convention), "
                "exactly the background; a clear error message is accepted";
      } },
    { "volume-1xNxM",
      [](CaseSpec& c) {
        c.Summary = "a 1x16x12 slice seen obliquely";
        c.Volume = MakeVolume(1, 16, 12, 1.0, Smooth);
        RampTransfer(c, 0.0, 1.0, 0.9);
        c.Camera = LookFrom(1.0, -0.6, 0.4, 50.0);
        c.Expected = Expect::Background;
        c.MaxAbs = 0.0;
        c.ErrorAllowed = true;
        c.Why = "zero thickness along x: every ray meets the slice over zero length (the "
                "reference's convention), exactly the background; a clear error message is accepted";
      } },
    { "volume-2x2x2",
      [](CaseSpec& c) {
        c.Summary = "one trilinear cell of 2x2x2 voxels filling the view";
        c.Volume = MakeVolume(2, 2, 2, 1.0,
          [](double x, double y, double z) { return 0.5 + 0.3 * x - 0.25 * y + 0.2 * z + 0.15 * x * y * z; });
        RampTransfer(c, 0.0, 1.0, 0.9);
        c.Camera = LookFrom(0.3, -1.0, 0.4, 3.0);
        c.SampleDistance = 0.01;
        NominalBound(c);
      } },
    { "volume-larger-than-view",
      [](CaseSpec& c) {
        c.Summary = "48^3 volume, camera 2 voxels off a face with a 10 degree view: the box projects far beyond the viewport";
        c.Volume = MakeVolume(48, 48, 48, 1.0, Smooth);
        RampTransfer(c, 0.0, 1.0, 0.1);
        c.Camera = [](vtkCamera* cam) {
          cam->SetFocalPoint(1.0, 0.0, 0.5);
          cam->SetPosition(1.0, -25.5, 0.5);
          cam->SetViewUp(0, 0, 1);
          cam->SetViewAngle(10.0);
        };
        NominalBound(c);
      } },
    { "camera-inside",
      [](CaseSpec& c) {
        c.Summary = "camera inside the volume (60 degree view)";
        Nominal(c);
        RampTransfer(c, 0.0, 1.2, 0.1);
        c.Camera = [](vtkCamera* cam) {
          cam->SetFocalPoint(0, 6, 0);
          cam->SetPosition(0, -3, 1);
          cam->SetViewUp(0, 0, 1);
          cam->SetViewAngle(60.0);
        };
      } },
    { "camera-on-boundary",
      [](CaseSpec& c) {
        c.Summary = "camera exactly on the face y = ymin of the box, looking in";
        c.Volume = MakeVolume(24, 24, 24, 1.0, Smooth);
        RampTransfer(c, 0.0, 1.0, 0.1);
        c.Camera = [](vtkCamera* cam) {
          cam->SetFocalPoint(0.5, 0.0, 0.5);
          cam->SetPosition(0.5, -11.5, 0.5);
          cam->SetViewUp(0, 0, 1);
          cam->SetViewAngle(60.0);
        };
        NominalBound(c);
      } },
    { "grazing-face",
      [](CaseSpec& c) {
        c.Summary = "camera in the plane of the face z = zmax (65x65: the middle row lies in the face, its neighbours graze it)";
        c.Width = c.Height = 65;
        c.Volume = MakeVolume(24, 24, 24, 1.0, Smooth);
        RampTransfer(c, 0.0, 1.0, 0.3);
        c.Camera = [](vtkCamera* cam) {
          cam->SetFocalPoint(0.0, 0.0, 11.5);
          cam->SetPosition(20.0, -60.0, 11.5);
          cam->SetViewUp(0, 0, 1);
          cam->SetViewAngle(30.0);
        };
        NominalBound(c);
      } },
    { "parallel",
      [](CaseSpec& c) {
        c.Summary = "the nominal scene in parallel projection";
        Nominal(c);
        auto look = c.Camera;
        c.Camera = [look](vtkCamera* cam) {
          look(cam);
          cam->ParallelProjectionOn();
          cam->SetParallelScale(15.0);
        };
      } },
    { "image-1x1",
      [](CaseSpec& c) {
        c.Summary = "the nominal scene in a 1x1 image";
        Nominal(c);
        c.Width = c.Height = 1;
        c.MaxRMSE = -1.0;
        c.MaxAbs = 0.02;
        c.Why = "the nominal bound for the worst pixel, on the one pixel";
      } },
    { "image-4096",
      [](CaseSpec& c) {
        c.Summary = "4096x4096 image of a 2x2x2 constant volume covering the view (parallel, along -z)";
        c.Volume = MakeVolume(2, 2, 2, 1.0, [](double, double, double) { return 1.0; });
        c.Color->AddRGBPoint(0.0, 0.9, 0.6, 0.3);
        c.Color->AddRGBPoint(2.0, 0.9, 0.6, 0.3);
        c.Opacity->AddPoint(0.0, 0.6);
        c.Opacity->AddPoint(2.0, 0.6);
        c.Property->SetScalarOpacityUnitDistance(1.0);
        c.Camera = [](vtkCamera* cam) {
          cam->SetFocalPoint(0, 0, 0);
          cam->SetPosition(0, 0, 5);
          cam->SetViewUp(0, 1, 0);
          cam->ParallelProjectionOn();
          cam->SetParallelScale(0.4);
        };
        c.Width = c.Height = 4096;
        c.SampleDistance = 0.1;
        c.Expected = Expect::Analytic;
        const double a = 0.6; // L = 1 = unit distance: A = a exactly
        const double rgb[3] = { 0.9, 0.6, 0.3 };
        for (int k = 0; k < 3; ++k)
        {
          c.AnalyticRGBA[k] = rgb[k] * a;
        }
        c.AnalyticRGBA[3] = a;
        c.MaxAbs = 1e-4;
        c.Why = "every ray crosses the cell over L = u = 1 with constant sigma and color: A = 0.6 and "
                "RGB = 0.6 c exactly for any step count; float32 rounding stays below 1e-5, 1e-4 "
                "on every one of the 16.7 million pixels leaves no room for a dropped tile or row";
      } },
    { "slab-steps-1",
      [](CaseSpec& c) {
        c.Summary = "the nominal scene with SlabSteps 1: nearly all samples in hole filling";
        Nominal(c);
        c.SlabSteps = 1;
        c.MaxSlabStepsAbs = 1e-4;
        c.Why = std::string(kNominalWhy) + "; and within 1e-4 (float rounding of the sample "
                                           "positions) of the same scene at SlabSteps 32 (hybrid only)";
      } },
    { "slab-steps-huge",
      [](CaseSpec& c) {
        c.Summary = "the nominal scene with SlabSteps 2^20, more than any ray: no hole filling";
        Nominal(c);
        c.SlabSteps = 1 << 20;
        c.MaxSlabStepsAbs = 1e-4;
        c.Why = std::string(kNominalWhy) + "; and within 1e-4 (float rounding of the sample "
                                           "positions) of the same scene at SlabSteps 32 (hybrid only)";
      } },
    { "all-transparent",
      [](CaseSpec& c) {
        c.Summary = "opacity 0 for every scalar";
        Nominal(c);
        c.Opacity->RemoveAllPoints();
        c.Opacity->AddPoint(0.0, 0.0);
        c.Opacity->AddPoint(1.2, 0.0);
        c.Expected = Expect::Background;
        c.MaxRMSE = -1.0;
        c.MaxAbs = 0.0;
        c.Why = "nothing is visible: exactly the background";
      } },
    { "constant-shading",
      [](CaseSpec& c) {
        c.Summary = "a constant field (zero gradient) with shading on (ambient 0.3, diffuse 0.6, specular 0.4)";
        c.Volume = MakeVolume(16, 16, 16, 1.0, [](double, double, double) { return 0.5; });
        RampTransfer(c, 0.0, 1.0, 0.2);
        c.Property->ShadeOn();
        c.Property->SetAmbient(0.3);
        c.Property->SetDiffuse(0.6);
        c.Property->SetSpecular(0.4);
        c.Property->SetSpecularPower(10.0);
        c.Camera = LookFrom(0.3, -1.0, 0.4, 48.0);
        c.ReferenceColor = [](vtkVolumeProperty* p, vtkColorTransferFunction* ctf) {
          // Zero gradient: no normal, so no diffuse or specular term; ambient only.
          ctf->RemoveAllPoints();
          double rgb[3];
          p->GetRGBTransferFunction(0)->GetColor(0.5, rgb);
          ctf->AddRGBPoint(0.0, 0.3 * rgb[0], 0.3 * rgb[1], 0.3 * rgb[2]);
          ctf->AddRGBPoint(1.0, 0.3 * rgb[0], 0.3 * rgb[1], 0.3 * rgb[2]);
        };
        NominalBound(c);
        c.Why = "no NaN from normalizing a zero gradient; a zero gradient has no normal, so the "
                "expected color is the ambient term alone: the reference with colors x Ambient "
                "(the reference does not shade); the nominal bound";
      } },
  };
  return cases;
}

bool BuildCase(const std::string& name, CaseSpec& c)
{
  for (const CaseEntry& e : Cases())
  {
    if (name == e.Name)
    {
      c.Property->SetColor(c.Color);
      c.Property->SetScalarOpacity(c.Opacity);
      c.Property->SetInterpolationTypeToLinear();
      e.Build(c);
      return true;
    }
  }
  return false;
}

std::string BoundText(const CaseSpec& c)
{
  std::ostringstream s;
  const char* sep = "";
  auto add = [&](const char* what, double v) {
    if (v >= 0.0)
    {
      s << sep << what << " <= " << v;
      sep = ", ";
    }
  };
  add("RMSE", c.MaxRMSE);
  add("max", c.MaxAbs);
  add("max alpha", c.MaxAlphaAbs);
  add("relative", c.MaxRelative);
  add("RMSE vs hybrid convention", c.MaxConventionRMSE);
  add("max vs N=32", c.MaxSlabStepsAbs);
  if (c.ErrorAllowed)
  {
    s << sep << "or a clear error";
  }
  return s.str();
}

const char* ExpectName(Expect e)
{
  return e == Expect::Reference ? "reference" : (e == Expect::Analytic ? "analytic" : "background");
}

//------------------------------------------------------------------------------
// Result file and watchdog.
std::mutex ResultMutex;
Json Result;
std::string OutFile;
std::atomic<const char*> Phase{ "start" };

void WriteResult()
{
  std::lock_guard<std::mutex> lock(ResultMutex);
  if (OutFile.empty())
  {
    return;
  }
  const std::string tmp = OutFile + ".tmp";
  {
    std::ofstream f(tmp);
    f << Result.dump(2) << "\n";
  }
  std::rename(tmp.c_str(), OutFile.c_str());
}

void SetResult(const std::string& key, const Json& value)
{
  std::lock_guard<std::mutex> lock(ResultMutex);
  Result[key] = value;
}

// Records the phase in the result file, so that a crash or a hang says where it happened.
void SetPhase(const char* phase)
{
  Phase = phase;
  SetResult("phase", phase);
  WriteResult();
}

void StartWatchdog(double seconds)
{
  if (!(seconds > 0.0))
  {
    return;
  }
  std::thread([seconds]() {
    std::this_thread::sleep_for(std::chrono::duration<double>(seconds));
    const std::string phase = Phase.load();
    {
      std::lock_guard<std::mutex> lock(ResultMutex);
      Result["status"] = "timeout";
      Result["message"] = "did not finish within " + std::to_string(static_cast<int>(seconds)) +
        " s (phase: " + phase + ")";
    }
    WriteResult();
    std::fprintf(stderr, "hybridvr-stability: timeout after %g s in phase '%s'\n", seconds, phase.c_str());
    std::fflush(stderr);
    std::_Exit(124);
  }).detach();
}

double NowMs()
{
  using namespace std::chrono;
  return duration<double, std::milli>(steady_clock::now().time_since_epoch()).count();
}

//------------------------------------------------------------------------------
// Images.
vtkSmartPointer<vtkImageData> NewRGBA(int w, int h)
{
  auto img = vtkSmartPointer<vtkImageData>::New();
  img->SetDimensions(w, h, 1);
  vtkNew<vtkFloatArray> a;
  a->SetName("RGBA");
  a->SetNumberOfComponents(4);
  a->SetNumberOfTuples(static_cast<vtkIdType>(w) * h);
  img->GetPointData()->SetScalars(a);
  return img;
}

vtkSmartPointer<vtkImageData> ConstantImage(int w, int h, const double rgba[4])
{
  auto img = NewRGBA(w, h);
  float* p = vtkFloatArray::SafeDownCast(img->GetPointData()->GetScalars())->GetPointer(0);
  const size_t n = static_cast<size_t>(w) * h;
  for (size_t i = 0; i < n; ++i)
  {
    for (int k = 0; k < 4; ++k)
    {
      p[4 * i + k] = static_cast<float>(rgba[k]);
    }
  }
  return img;
}

// Non-finite samples of the image's first array.
void CountNonFinite(vtkImageData* img, long long& nan, long long& inf)
{
  nan = inf = 0;
  vtkDataArray* a = img->GetPointData()->GetScalars();
  if (!a)
  {
    return;
  }
  const vtkIdType n = a->GetNumberOfTuples() * a->GetNumberOfComponents();
  if (auto* f = vtkFloatArray::SafeDownCast(a))
  {
    const float* p = f->GetPointer(0);
    for (vtkIdType i = 0; i < n; ++i)
    {
      nan += std::isnan(p[i]) ? 1 : 0;
      inf += std::isinf(p[i]) ? 1 : 0;
    }
    return;
  }
  for (vtkIdType i = 0; i < n; ++i)
  {
    const double v = a->GetComponent(i / a->GetNumberOfComponents(), i % a->GetNumberOfComponents());
    nan += std::isnan(v) ? 1 : 0;
    inf += std::isinf(v) ? 1 : 0;
  }
}

// Largest |value| / |expected| - 1 per channel against a constant expected RGBA (0 where both 0).
double MaxRelativeError(vtkOIIOImageCompare* cmp, const double expected[4])
{
  double worst = 0.0;
  for (int k = 0; k < 4; ++k)
  {
    const double e = cmp->GetChannelMaxAbsError(k);
    if (std::isnan(e))
    {
      return std::numeric_limits<double>::quiet_NaN();
    }
    worst = std::max(worst, expected[k] != 0.0 ? e / std::fabs(expected[k]) : (e > 0.0 ? 1e300 : 0.0));
  }
  return worst;
}

// Fraction of the pixels with alpha above one 8-bit step (is anything drawn?).
double Coverage(vtkImageData* img)
{
  vtkDataArray* a = img->GetPointData()->GetScalars();
  if (!a || a->GetNumberOfComponents() < 4 || a->GetNumberOfTuples() == 0)
  {
    return 0.0;
  }
  vtkIdType n = 0;
  for (vtkIdType i = 0; i < a->GetNumberOfTuples(); ++i)
  {
    n += a->GetComponent(i, 3) > 1.0 / 255.0 ? 1 : 0;
  }
  return static_cast<double>(n) / a->GetNumberOfTuples();
}

Json Metrics(vtkOIIOImageCompare* cmp)
{
  Json m;
  m["rmse"] = cmp->GetRMSE();
  m["max_abs"] = cmp->GetMaxAbsError();
  m["alpha_max_abs"] = cmp->GetChannelMaxAbsError(3);
  m["alpha_rmse"] = cmp->GetChannelRMSE(3);
  m["pixels_above_1_255"] = static_cast<long long>(cmp->GetNumberOfPixelsAboveThreshold());
  return m;
}

// Reads the float color texture of a vtkFramebufferPass (row 0 at the bottom).
vtkSmartPointer<vtkImageData> ReadFloatTexture(vtkTextureObject* tex, int w, int h, std::string& err)
{
  if (!tex || !tex->GetHandle() || static_cast<int>(tex->GetWidth()) != w ||
    static_cast<int>(tex->GetHeight()) != h)
  {
    err = "the float framebuffer has no texture of the viewport's size";
    return nullptr;
  }
  vtkPixelBufferObject* pbo = tex->Download();
  if (!pbo)
  {
    err = "could not download the float framebuffer";
    return nullptr;
  }
  auto img = NewRGBA(w, h);
  float* p = vtkFloatArray::SafeDownCast(img->GetPointData()->GetScalars())->GetPointer(0);
  unsigned int dims[2] = { static_cast<unsigned int>(w), static_cast<unsigned int>(h) };
  vtkIdType inc[2] = { 0, 0 };
  const bool ok = pbo->Download2D(VTK_FLOAT, p, dims, 4, inc);
  pbo->Delete();
  if (!ok)
  {
    err = "could not read the float framebuffer";
    return nullptr;
  }
  return img;
}

//------------------------------------------------------------------------------
struct Options
{
  std::string Case, Mapper, Out, ReferenceImage, WriteImage;
  double Timeout = 55.0;
  int SlabSteps = 0; // > 0: override the case's SlabSteps (diagnosis)
};

int Usage(const char* msg)
{
  std::cerr << "hybridvr-stability: " << msg << "\n"
            << "usage: hybridvr-stability --case NAME --mapper hybrid|vtk-gpu|vtk-cpu|reference "
               "--out RESULT.json [--reference-image REF.exr] [--write-image OUT.exr] "
               "[--timeout SECONDS] [--slab-steps N]\n"
               "       hybridvr-stability --list | --describe\n";
  return 2;
}

// Integrates the reference image of the scene (the volume must have a mapper holding the input).
vtkSmartPointer<vtkImageData> IntegrateReference(vtkRenderer* ren, vtkVolume* vol, int w, int h,
  Json& info, std::string& err)
{
  vtkNew<vtkHybridReferenceIntegrator> ref;
  const double t0 = NowMs();
  if (!ref->RenderFromVolume(ren, vol, w, h))
  {
    err = "the reference integrator refused the scene";
    return nullptr;
  }
  info["ms"] = NowMs() - t0;
  info["max_estimated_error"] = ref->GetMaxEstimatedError();
  info["unconverged_rays"] = static_cast<long long>(ref->GetNumberOfUnconvergedRays());
  info["rays"] = static_cast<long long>(ref->GetNumberOfRays());
  auto out = vtkSmartPointer<vtkImageData>::New();
  out->DeepCopy(ref->GetOutput());
  return out;
}

//------------------------------------------------------------------------------
// The steps of one run. Each writes what it learns into the result (see WriteResult).

// A case's scene: the renderer (shared by the mapper and the reference), the volume, the mapper.
struct CaseScene
{
  vtkNew<vtkRenderer> Renderer;
  vtkNew<vtkVolume> Volume;
  vtkSmartPointer<vtkVolumeMapper> Mapper;
  vtkHybridVolumeRayCastMapper* Hybrid = nullptr; // the mapper, when it is the hybrid one
};

// The mapper comes from vtkHybridRenderSetup with the case's sampling; for the reference a
// hybrid mapper only holds the input (it is never rendered).
void BuildScene(CaseSpec& spec, const std::string& mapperName, CaseScene& scene)
{
  vtkRenderer* ren = scene.Renderer;
  ren->SetBackground(0, 0, 0);
  ren->SetBackgroundAlpha(0.0);
  scene.Volume->SetProperty(spec.Property);
  ren->AddVolume(scene.Volume);
  spec.Camera(ren->GetActiveCamera());
  const bool isReference = mapperName == "reference";
  scene.Mapper = vtkSmartPointer<vtkVolumeMapper>::Take(vtkHybridRenderSetup::NewMapper(
    isReference ? "hybrid" : mapperName.c_str(), spec.SampleDistance, spec.SlabSteps, false));
  if (auto* hybrid = vtkHybridVolumeRayCastMapper::SafeDownCast(scene.Mapper))
  {
    hybrid->SetVerifyPrediction(true); // counts missed holes (checked in Evaluate)
    scene.Hybrid = isReference ? nullptr : hybrid;
  }
  scene.Mapper->SetInputData(spec.Volume);
  scene.Volume->SetMapper(scene.Mapper);
  ren->ResetCameraClippingRange();
}

// The reference integrator's image of the scene, with the case's reference colors if it has
// any (kept on the property when `keepColor`).
vtkSmartPointer<vtkImageData> IntegrateCase(
  CaseSpec& spec, CaseScene& scene, bool keepColor, Json& info, std::string& err)
{
  vtkSmartPointer<vtkColorTransferFunction> saved;
  vtkNew<vtkColorTransferFunction> refColor;
  if (spec.ReferenceColor)
  {
    spec.ReferenceColor(spec.Property, refColor);
    saved = spec.Property->GetRGBTransferFunction(0);
    spec.Property->SetColor(refColor);
  }
  vtkSmartPointer<vtkImageData> image =
    IntegrateReference(scene.Renderer, scene.Volume, spec.Width, spec.Height, info, err);
  if (saved && !keepColor)
  {
    spec.Property->SetColor(saved);
  }
  return image;
}

// What the image is compared with: a closed form, the background, a given reference image,
// or the reference integrator's image (none when the mapper is the reference itself).
vtkSmartPointer<vtkImageData> ExpectedImage(CaseSpec& spec, const Options& opt,
  CaseScene& scene, Json& refInfo, std::string& err)
{
  SetPhase("expected image");
  const bool isReference = opt.Mapper == "reference";
  if (spec.Expected == Expect::Analytic)
  {
    return ConstantImage(spec.Width, spec.Height, spec.AnalyticRGBA);
  }
  if (spec.Expected == Expect::Background)
  {
    const double zero[4] = { 0, 0, 0, 0 };
    return ConstantImage(spec.Width, spec.Height, zero);
  }
  if (isReference)
  {
    return nullptr;
  }
  if (!opt.ReferenceImage.empty())
  {
    vtkNew<vtkOIIOImageReader> reader;
    reader->SetFileName(opt.ReferenceImage.c_str());
    reader->Update();
    if (*reader->GetErrorMessage())
    {
      err = std::string("cannot read the reference image: ") + reader->GetErrorMessage();
      return nullptr;
    }
    refInfo["file"] = opt.ReferenceImage;
    return reader->GetOutput();
  }
  SetPhase("reference integration");
  return IntegrateCase(spec, scene, false, refInfo, err);
}

// What the mapper drew: the float image, the window's 8-bit image, and what the mapper said.
struct Rendered
{
  vtkSmartPointer<vtkImageData> Image;
  vtkSmartPointer<vtkImageData> Window8;
  vtkSmartPointer<vtkImageData> SlabSteps32; // hybrid, when the case compares with N = 32
  Json Info;
  bool MapperError = false;
  std::string MapperMessage;
};

// Renders the case into a float32 framebuffer (vtkFramebufferPass, so that NaN, Inf and values
// below 1/255 are seen as they are). Returns 0, 125 when no window works (SKIP), or 1 with
// `err` when the float image cannot be read.
int RenderCase(CaseSpec& spec, CaseScene& scene, Rendered& r, std::string& err)
{
  SetPhase("window");
  vtkSmartPointer<vtkRenderWindow> window = vtkSmartPointer<vtkRenderWindow>::Take(
    vtkHybridRenderSetup::NewRenderWindow(nullptr, spec.Width, spec.Height));
  if (!window)
  {
    err = vtkHybridRenderWindowFactory::GetLastError();
    return 125;
  }
  window->AddRenderer(scene.Renderer);
  SetResult("window", vtkHybridRenderWindowFactory::GetLastBackendName());
  SetResult("gl_renderer", vtkHybridRenderWindowFactory::GetLastRenderer());

  vtkNew<vtkRenderStepsPass> steps;
  vtkNew<vtkFramebufferPass> fbPass;
  fbPass->SetDelegatePass(steps);
  fbPass->SetColorFormat(vtkTextureObject::Float32);
  // The depth format must match the window's 32-bit depth buffer: vtkGPUVolumeRayCastMapper
  // blits the depth and draws nothing when the formats differ (measured with VTK 9.1).
  fbPass->SetDepthFormat(vtkTextureObject::Fixed32);
  vtkOpenGLRenderer::SafeDownCast(scene.Renderer)->SetPass(fbPass);

  SetPhase("render");
  const double t0 = NowMs();
  window->Render();
  r.Info["frame_ms"] = NowMs() - t0;
  SetPhase("capture");
  r.Image = ReadFloatTexture(fbPass->GetColorTexture(), spec.Width, spec.Height, err);
  if (!r.Image)
  {
    return 1;
  }
  // The window's own (8-bit) image, as a user would read it.
  vtkNew<vtkHybridWindowCapture> capture;
  capture->SetRenderWindow(window);
  capture->ShouldRenderOff();
  if (capture->Capture())
  {
    r.Window8 = capture->GetOutput();
  }
  else
  {
    r.Info["window_capture_error"] = capture->GetErrorMessage();
  }
  if (vtkHybridVolumeRayCastMapper* hybrid = scene.Hybrid)
  {
    r.MapperError = !hybrid->GetLastError().empty();
    r.MapperMessage = hybrid->GetLastError();
    r.Info["stats"] = Json::parse(hybrid->GetFrameStatisticsJSON(), nullptr, false);
    r.Info["missed_holes"] = hybrid->GetNumberOfMissedHoles();
    r.Info["false_holes"] = hybrid->GetNumberOfFalseHoles();
    if (spec.MaxSlabStepsAbs >= 0.0)
    {
      SetPhase("render (SlabSteps 32)");
      hybrid->SetSlabSteps(32);
      window->Render();
      std::string e2;
      r.SlabSteps32 = ReadFloatTexture(fbPass->GetColorTexture(), spec.Width, spec.Height, e2);
      hybrid->SetSlabSteps(spec.SlabSteps);
    }
  }
  SetPhase("release");
  vtkOpenGLRenderer::SafeDownCast(scene.Renderer)->SetPass(nullptr);
  fbPass->ReleaseGraphicsResources(window);
  scene.Renderer->RemoveAllViewProps();
  scene.Mapper->ReleaseGraphicsResources(window);
  return 0;
}

// The checks of the case's bound on the rendered image.
struct Evaluation
{
  Json Out;
  Json Checks = Json::array();
  bool Pass = true;
  bool Finite = false;

  bool Check(const std::string& what, double value, double bound)
  {
    const bool ok = value <= bound; // NaN fails
    this->Checks.push_back({ { "check", what }, { "value", value }, { "bound", bound }, { "ok", ok } });
    this->Pass = this->Pass && ok;
    return ok;
  }
};

void CheckAgainstExpected(const CaseSpec& spec, vtkImageData* image, vtkImageData* expected,
  vtkOIIOImageCompare* cmp, Evaluation& e)
{
  if (!cmp->CompareImages(image, expected))
  {
    e.Out["compare_error"] = cmp->GetErrorMessage();
    e.Pass = false;
    return;
  }
  e.Out["metrics"] = Metrics(cmp);
  if (spec.MaxRMSE >= 0.0)
  {
    e.Check("RMSE", cmp->GetRMSE(), spec.MaxRMSE);
  }
  if (spec.MaxAbs >= 0.0)
  {
    e.Check("max |d|", cmp->GetMaxAbsError(), spec.MaxAbs);
  }
  if (spec.MaxAlphaAbs >= 0.0)
  {
    e.Check("max |d alpha|", cmp->GetChannelMaxAbsError(3), spec.MaxAlphaAbs);
  }
  if (spec.MaxRelative >= 0.0)
  {
    const double rel = MaxRelativeError(cmp, spec.AnalyticRGBA);
    e.Out["metrics"]["max_relative"] = rel;
    e.Check("max relative error", rel, spec.MaxRelative);
  }
}

// The hybrid mapper's own checks: no missed hole, the N = 32 image, the NaN/Inf convention.
void CheckHybrid(CaseSpec& spec, CaseScene& scene, const Rendered& r, vtkOIIOImageCompare* cmp,
  Evaluation& e)
{
  const long long missed = r.Info.value("missed_holes", 0LL);
  e.Check("missed holes", static_cast<double>(missed), 0.0);
  if (spec.MaxSlabStepsAbs >= 0.0)
  {
    if (!r.SlabSteps32 || !cmp->CompareImages(r.Image, r.SlabSteps32))
    {
      e.Checks.push_back({ { "check", "SlabSteps 32 image" }, { "ok", false } });
      e.Pass = false;
    }
    else
    {
      e.Out["metrics"]["max_abs_vs_slab_steps_32"] = cmp->GetMaxAbsError();
      e.Check("max |d| vs SlabSteps 32", cmp->GetMaxAbsError(), spec.MaxSlabStepsAbs);
    }
  }
  if (spec.ConventionVolume)
  {
    // The same scene integrated on the volume with the hybrid mapper's replacement applied.
    SetPhase("reference integration (convention)");
    vtkNew<vtkHybridVolumeRayCastMapper> holder;
    holder->SetInputData(spec.ConventionVolume);
    vtkNew<vtkVolume> vol2;
    vol2->SetProperty(spec.Property);
    vol2->SetMapper(holder);
    scene.Renderer->AddVolume(vol2);
    Json info;
    std::string e2;
    auto conv = IntegrateReference(scene.Renderer, vol2, spec.Width, spec.Height, info, e2);
    if (conv && cmp->CompareImages(r.Image, conv))
    {
      e.Out["metrics"]["rmse_vs_hybrid_convention"] = cmp->GetRMSE();
      e.Out["metrics"]["max_abs_vs_hybrid_convention"] = cmp->GetMaxAbsError();
      if (spec.MaxConventionRMSE >= 0.0)
      {
        e.Check("RMSE vs reference of the hybrid convention", cmp->GetRMSE(), spec.MaxConventionRMSE);
      }
    }
  }
}

// The 8-bit window image against the float one (clamped to [0, 1]): the blit is sane.
void CompareWindowImage(const Rendered& r, Evaluation& e)
{
  vtkNew<vtkOIIOImageCompare> c8;
  auto clamped = vtkSmartPointer<vtkImageData>::New();
  clamped->DeepCopy(r.Image);
  vtkFloatArray* a = vtkFloatArray::SafeDownCast(clamped->GetPointData()->GetScalars());
  for (vtkIdType i = 0; i < a->GetNumberOfValues(); ++i)
  {
    const float v = a->GetValue(i);
    a->SetValue(i, std::isnan(v) ? 0.0f : std::min(1.0f, std::max(0.0f, v)));
  }
  if (c8->CompareImages(r.Window8, clamped))
  {
    e.Out["window_8bit_max_abs"] = c8->GetMaxAbsError();
  }
}

Evaluation Evaluate(CaseSpec& spec, const Options& opt, CaseScene& scene, const Rendered& r,
  vtkImageData* expected)
{
  SetPhase("evaluate");
  const bool isReference = opt.Mapper == "reference";
  Evaluation e;
  long long nan = 0, inf = 0;
  if (r.Image)
  {
    CountNonFinite(r.Image, nan, inf);
    e.Out["nan"] = nan;
    e.Out["inf"] = inf;
  }
  e.Finite = r.Image && nan == 0 && inf == 0;
  if (r.Image)
  {
    e.Out["coverage"] = Coverage(r.Image);
  }
  if (expected)
  {
    e.Out["expected_coverage"] = Coverage(expected);
  }
  e.Out["finite"] = e.Finite;
  e.Pass = e.Pass && e.Finite;
  if (r.MapperError && spec.ErrorAllowed && e.Finite)
  {
    // A clear error: the message names the problem; nothing (finite) drawn is then checked below.
    e.Out["accepted_error"] = r.MapperMessage;
  }
  else if (r.MapperError)
  {
    e.Pass = false;
  }

  vtkNew<vtkOIIOImageCompare> cmp;
  if (expected && !isReference)
  {
    long long enan = 0, einf = 0;
    CountNonFinite(expected, enan, einf);
    e.Out["expected_finite"] = enan == 0 && einf == 0;
    if (enan || einf)
    {
      // Not the mapper's fault, but the case cannot be judged: say so.
      e.Check("expected image non-finite samples (reference bug)", static_cast<double>(enan + einf), 0.0);
    }
  }
  if (r.Image && expected && !(isReference && spec.Expected == Expect::Reference))
  {
    CheckAgainstExpected(spec, r.Image, expected, cmp, e);
  }
  if (scene.Hybrid && r.Image)
  {
    CheckHybrid(spec, scene, r, cmp, e);
  }
  if (r.Image && r.Window8)
  {
    CompareWindowImage(r, e);
  }
  return e;
}

void WriteCaseImage(const Options& opt, vtkImageData* image, Evaluation& e)
{
  if (opt.WriteImage.empty() || !image)
  {
    return;
  }
  vtkNew<vtkOIIOImageWriter> writer;
  writer->SetInputData(image);
  writer->SetFileName(opt.WriteImage.c_str());
  writer->SetPixelTypeToFloat32();
  writer->SetAttribute("hybridvr:case", opt.Case.c_str());
  writer->SetAttribute("hybridvr:mapper", opt.Mapper.c_str());
  if (!writer->Write())
  {
    e.Out["write_error"] = writer->GetErrorMessage();
  }
}

// The first lines of VTK's messages, for the result.
std::string FirstLines(const std::string& log, int count)
{
  std::string lines;
  std::istringstream ls(log);
  std::string line;
  int n = 0;
  while (std::getline(ls, line) && n < count)
  {
    if (line.find_first_not_of(" \t\r") == std::string::npos)
    {
      continue;
    }
    lines += (n ? "\n" : "") + line;
    ++n;
  }
  return lines;
}

// The verdict: only the hybrid mapper's outcome (and the reference's finiteness) can fail;
// `Pass` says whether the image met the case's bound; VTK's mappers are only recorded.
int Finish(const Options& opt, const CaseSpec& spec, Evaluation& e, Rendered& r,
  const Json& refInfo, vtkHybridOutputWindow* messages)
{
  const std::string log = messages->GetText();
  std::string message = r.MapperMessage;
  std::string status;
  bool failed = false;
  if (opt.Mapper == "hybrid")
  {
    failed = !e.Pass;
    status = e.Pass ? "pass" : "fail";
  }
  else if (opt.Mapper == "reference")
  {
    failed = !(e.Finite || (r.MapperError && spec.ErrorAllowed));
    status = failed ? "fail" : "pass";
  }
  else
  {
    status = "recorded";
    if (messages->GetNumberOfErrors() > 0 && message.empty())
    {
      message = "VTK error: " + std::string(messages->GetFirstError());
      if (message.size() > 140)
      {
        message = message.substr(0, 137) + "...";
      }
    }
  }
  if (!log.empty())
  {
    r.Info["vtk_messages"] = FirstLines(log, 6);
  }
  {
    std::lock_guard<std::mutex> lock(ResultMutex);
    Result["status"] = status;
    Result["phase"] = "done";
    Result["within_bound"] = e.Pass;
    Result["mapper_error"] = r.MapperError;
    Result["message"] = message;
    Result["output"] = e.Out;
    Result["checks"] = e.Checks;
    Result["reference"] = refInfo;
    Result["mapper_info"] = r.Info;
  }
  WriteResult();

  std::cout << opt.Case << " / " << opt.Mapper << ": " << status << ", "
            << (e.Pass ? "within" : "OUTSIDE") << " the bound (" << BoundText(spec) << ")\n";
  std::cout << "  " << e.Out.dump() << "\n";
  for (const Json& c : e.Checks)
  {
    std::cout << "  " << (c.value("ok", false) ? "ok" : "FAILED") << ": " << c.dump() << "\n";
  }
  if (!message.empty())
  {
    std::cout << "  mapper error: " << message << "\n";
  }
  if (!log.empty())
  {
    std::cerr << log << "\n";
  }
  return failed ? 1 : 0;
}

// An error before anything could be judged (the expected image, the float framebuffer).
int Abort(const std::string& status, const std::string& message, bool counts)
{
  SetResult("status", status);
  SetResult("message", message);
  WriteResult();
  std::cerr << "hybridvr-stability: " << message << "\n";
  return counts ? 1 : 0;
}

int Run(const Options& opt)
{
  CaseSpec spec;
  if (!BuildCase(opt.Case, spec))
  {
    return Usage(("unknown case '" + opt.Case + "' (see --list)").c_str());
  }
  if (opt.SlabSteps > 0)
  {
    spec.SlabSteps = opt.SlabSteps;
  }
  if (!vtkHybridRenderSetup::IsMapperName(opt.Mapper.c_str()))
  {
    return Usage(("unknown mapper '" + opt.Mapper + "'").c_str());
  }
  const bool isHybrid = opt.Mapper == "hybrid";
  SetResult("case", opt.Case);
  SetResult("mapper", opt.Mapper);
  SetResult("status", "running");
  SetResult("expected", ExpectName(spec.Expected));
  SetResult("bound", BoundText(spec));
  SetResult("width", spec.Width);
  SetResult("height", spec.Height);
  WriteResult();
  StartWatchdog(opt.Timeout);

  // VTK's errors and warnings are collected, reported in the result and echoed at the end.
  vtkNew<vtkHybridOutputWindow> messages;
  messages->Install();

  CaseScene scene;
  BuildScene(spec, opt.Mapper, scene);
  Json refInfo;
  std::string err;
  vtkSmartPointer<vtkImageData> expected = ExpectedImage(spec, opt, scene, refInfo, err);
  if (!err.empty())
  {
    return Abort("error", err, isHybrid);
  }

  Rendered r;
  if (opt.Mapper == "reference")
  {
    SetPhase("reference integration");
    r.Image = IntegrateCase(spec, scene, true, r.Info, err);
    r.MapperError = !r.Image;
    r.MapperMessage = err;
    if (r.Image)
    {
      r.Info["frame_ms"] = r.Info["ms"];
    }
  }
  else
  {
    const int rendered = RenderCase(spec, scene, r, err);
    if (rendered == 125)
    {
      SetResult("status", "skip");
      SetResult("message", "no headless OpenGL window: " + err);
      WriteResult();
      std::cout << "SKIP: no headless OpenGL window: " << err << "\n";
      return 125;
    }
    if (rendered != 0)
    {
      return Abort("error", err, isHybrid);
    }
  }

  Evaluation e = Evaluate(spec, opt, scene, r, expected);
  WriteCaseImage(opt, r.Image, e);
  return Finish(opt, spec, e, r, refInfo, messages);
}

void ListCases()
{
  for (const CaseEntry& e : Cases())
  {
    std::cout << e.Name << "\n";
  }
}

void DescribeCases()
{
  std::cout << Json({ { "nominal_why", kNominalWhy } }).dump() << "\n";
  for (const CaseEntry& e : Cases())
  {
    CaseSpec c;
    BuildCase(e.Name, c);
    if (c.Why.compare(0, std::strlen(kNominalWhy), kNominalWhy) == 0)
    {
      c.Why = "the nominal bound" + c.Why.substr(std::strlen(kNominalWhy));
    }
    Json d = { { "case", e.Name }, { "summary", c.Summary }, { "expected", ExpectName(c.Expected) },
      { "bound", BoundText(c) }, { "why", c.Why }, { "width", c.Width }, { "height", c.Height },
      { "sample_distance", c.SampleDistance }, { "slab_steps", c.SlabSteps } };
    std::cout << d.dump() << "\n";
  }
}

// The command line, in order: --list and --describe answer at once; else `opt` is filled.
enum class Command
{
  Run,
  List,
  Describe,
  Bad, // `bad` names the argument
};

Command ParseOptions(int argc, char* argv[], Options& opt, std::string& bad)
{
  for (int i = 1; i < argc; ++i)
  {
    const std::string a = argv[i];
    auto value = [&](std::string& dst) {
      if (i + 1 >= argc)
      {
        return false;
      }
      dst = argv[++i];
      return true;
    };
    std::string v;
    if (a == "--list")
    {
      return Command::List;
    }
    else if (a == "--describe")
    {
      return Command::Describe;
    }
    else if (a == "--case" && value(v))
    {
      opt.Case = v;
    }
    else if (a == "--mapper" && value(v))
    {
      opt.Mapper = v;
    }
    else if (a == "--out" && value(v))
    {
      opt.Out = v;
    }
    else if (a == "--reference-image" && value(v))
    {
      opt.ReferenceImage = v;
    }
    else if (a == "--write-image" && value(v))
    {
      opt.WriteImage = v;
    }
    else if (a == "--slab-steps" && value(v))
    {
      opt.SlabSteps = std::atoi(v.c_str());
    }
    else if (a == "--timeout" && value(v))
    {
      opt.Timeout = std::atof(v.c_str());
    }
    else
    {
      bad = a;
      return Command::Bad;
    }
  }
  return Command::Run;
}
} // namespace

int main(int argc, char* argv[])
{
  Options opt;
  std::string bad;
  switch (ParseOptions(argc, argv, opt, bad))
  {
    case Command::List:
      ListCases();
      return 0;
    case Command::Describe:
      DescribeCases();
      return 0;
    case Command::Bad:
      return Usage(("bad argument '" + bad + "'").c_str());
    case Command::Run:
      break;
  }
  if (opt.Case.empty() || opt.Mapper.empty())
  {
    return Usage("--case and --mapper are required");
  }
  OutFile = opt.Out;
  return Run(opt);
}
