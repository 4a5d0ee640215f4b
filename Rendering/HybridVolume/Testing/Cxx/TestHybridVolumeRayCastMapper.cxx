// Feature tests of vtkHybridVolumeRayCastMapper against vtkGPUVolumeRayCastMapper.
// Each case renders the same scene with both mappers (same sample distance) in a headless
// window and checks: the image is not blank, every value is finite, the RMSE against VTK's
// mapper is under the case's tolerance, and the frame statistics name what ran.
// Usage: TestHybridVolumeRayCastMapper <case>
#include "hybridTestUtilities.h"

#include "vtkActor.h"
#include "vtkCallbackCommand.h"
#include "vtkCommand.h"
#include "vtkFloatArray.h"
#include "vtkGPUVolumeRayCastMapper.h"
#include "vtkHybridRayCastPasses.h"
#include "vtkHybridVolumeRayCastMapper.h"
#include "vtkMatrix4x4.h"
#include "vtkOpenGLRenderWindow.h"
#include "vtkPlane.h"
#include "vtkPlaneCollection.h"
#include "vtkPointData.h"
#include "vtkPolyDataMapper.h"
#include "vtkSphereSource.h"
#include "vtkTestErrorObserver.h"
#include "vtkTransform.h"
#include "vtk_glew.h"

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <functional>
#include <iostream>
#include <map>
#include <string>

using namespace hybridtest;

namespace
{
int Failures = 0;
void Check(bool ok, const std::string& what)
{
  std::cout << (ok ? "  ok: " : "  FAILED: ") << what << "\n";
  Failures += ok ? 0 : 1;
}

// True when the statistics' "passes" list names `pass`.
bool RanPass(const std::string& json, const std::string& pass)
{
  const size_t b = json.find("\"passes\": [");
  const size_t e = json.find(']', b);
  return b != std::string::npos && json.substr(b, e - b).find("\"" + pass + "\"") != std::string::npos;
}

// Whether optional stage `stage` (the statistics' "stages") ran: 1 or 0, -1 when it did not
// apply (or is not listed).
int StageRan(const std::string& json, const std::string& stage)
{
  const std::string key = "\"" + stage + "\": {\"eligible\": true, \"ran\": ";
  const size_t at = json.find(key);
  return at == std::string::npos ? -1 : json.compare(at + key.size(), 4, "true") == 0 ? 1 : 0;
}

// The statistics' reason for optional stage `stage` ("" when it is not listed).
std::string StageReason(const std::string& json, const std::string& stage)
{
  const size_t at = json.find("\"" + stage + "\": {");
  const size_t r = at == std::string::npos ? at : json.find("\"reason\": \"", at);
  return r == std::string::npos ? std::string()
                                : json.substr(r + 11, json.find('"', r + 11) - r - 11);
}

// VerifyPrediction counts, in composite mode, the rays predicted saturated that the slab did
// not saturate: there must be none, and the count must have been made (-1 means "not counted",
// which must not pass for "none").
void CheckNoMissedHoles(vtkHybridVolumeRayCastMapper* m, const std::string& what)
{
  if (m->GetBlendMode() != vtkVolumeMapper::COMPOSITE_BLEND)
  {
    return; // VerifyPrediction applies to composite only
  }
  const long long missed = m->GetNumberOfMissedHoles();
  Check(m->GetVerifyPrediction() && missed == 0 && m->GetNumberOfFalseHoles() >= 0,
    what + ": no missed holes (missed " + std::to_string(missed) + ", false holes " +
      std::to_string(m->GetNumberOfFalseHoles()) + ")");
}

// Sphere-like density, 0 outside radius 0.8 (empty space around it), centred in the volume.
vtkSmartPointer<vtkImageData> Blob(int n = 40, int type = VTK_FLOAT, double scale = 1.0, double shift = 0.0)
{
  auto img = MakeVolume(n, n, n, [&](double x, double y, double z) {
    const double r = std::sqrt(x * x + y * y + 1.3 * z * z);
    const double v = r < 0.8 ? (1.0 - r) * (1.0 + 0.3 * std::sin(6.0 * x)) : 0.0;
    return shift + scale * v;
  }, type);
  img->SetOrigin(-(n - 1) / 2.0, -(n - 1) / 2.0, -(n - 1) / 2.0);
  return img;
}

// An opaque sphere in front of the Blob's centre, seen from Case's camera.
vtkSmartPointer<vtkActor> OpaqueSphere()
{
  vtkNew<vtkSphereSource> sphere;
  sphere->SetCenter(5, -5, 0);
  sphere->SetRadius(8);
  sphere->SetThetaResolution(32);
  sphere->SetPhiResolution(32);
  sphere->Update();
  vtkNew<vtkPolyDataMapper> pm;
  pm->SetInputData(sphere->GetOutput());
  auto actor = vtkSmartPointer<vtkActor>::New();
  actor->SetMapper(pm);
  return actor;
}

// A number of the mapper's frame statistics (-1 when the key is not there).
double StatisticNumber(vtkHybridVolumeRayCastMapper* m, const std::string& key)
{
  const std::string j = m->GetFrameStatisticsJSON();
  const size_t at = j.find("\"" + key + "\": ");
  return at == std::string::npos ? -1.0 : std::atof(j.c_str() + at + key.size() + 4);
}

// Renders up to `tries` frames with `m` until one's statistics are `wanted` (the governor may
// explore other stages in some frames); that frame's image, or an empty one.
std::vector<float> RenderUntil(Scene& scene, vtkHybridVolumeRayCastMapper* m, int tries,
  const std::function<bool(const std::string&)>& wanted)
{
  for (int k = 0; k < tries; ++k)
  {
    std::vector<float> img = scene.Render(m);
    if (wanted(m->GetFrameStatisticsJSON()))
    {
      return img;
    }
  }
  return std::vector<float>();
}

struct Case
{
  Scene S;
  vtkNew<vtkGPUVolumeRayCastMapper> Gpu;
  vtkNew<vtkHybridVolumeRayCastMapper> Hybrid;
  double SampleDistance = 0.5;
  bool Init(vtkImageData* img, double lo, double hi, double amax, int size = 96)
  {
    if (!this->S.Init(size, size))
      return false;
    this->S.Color->AddRGBPoint(lo, 0.2, 0.3, 1.0);
    this->S.Color->AddRGBPoint(0.5 * (lo + hi), 1.0, 0.4, 0.2);
    this->S.Color->AddRGBPoint(hi, 1.0, 1.0, 0.7);
    this->S.Opacity->AddPoint(lo, 0.0);
    this->S.Opacity->AddPoint(lo + 0.1 * (hi - lo), 0.0);
    this->S.Opacity->AddPoint(hi, amax);
    for (vtkVolumeMapper* m : { static_cast<vtkVolumeMapper*>(this->Gpu.Get()),
           static_cast<vtkVolumeMapper*>(this->Hybrid.Get()) })
      m->SetInputData(img);
    this->Gpu->AutoAdjustSampleDistancesOff();
    this->Gpu->SetSampleDistance(this->SampleDistance);
    this->Hybrid->SetSampleDistance(this->SampleDistance);
    this->Hybrid->SetVerifyPrediction(true);
    // Deterministic stages: every applicable stage runs (the governor has its own test).
    this->Hybrid->AdaptiveStagesOff();
    this->S.LookFrom(30, -110, 40);
    return true;
  }
  // Renders both; checks image sanity and the RMSE bound. Returns the hybrid image.
  std::vector<float> Compare(double tolerance, const char* what, double minCoverage = 0.02)
  {
    std::vector<float> a = this->S.Render(this->Gpu);
    std::vector<float> b = this->S.Render(this->Hybrid);
    b = this->S.Render(this->Hybrid); // second frame: steady state
    const double rmse = RMSE(a, b);
    std::cout << what << ": rmse " << rmse << " max " << MaxAbs(a, b) << " coverage vtk "
              << Coverage(a) << " hybrid " << Coverage(b) << "\n";
    Check(AllFinite(b), std::string(what) + ": finite");
    Check(Coverage(b) >= minCoverage, std::string(what) + ": not blank");
    Check(rmse <= tolerance, std::string(what) + ": rmse <= " + std::to_string(tolerance));
    CheckNoMissedHoles(this->Hybrid, what);
    return b;
  }
};

int Composite(bool nearest, bool points = false)
{
  Case c;
  if (!c.Init(Blob(), 0.0, 1.3, 0.4))
    return 125;
  if (points)
    c.Hybrid->SetHoleFillModeToPoints();
  if (nearest)
    c.S.Property->SetInterpolationTypeToNearest();
  c.Hybrid->SetSlabSteps(8); // rays longer than the slab: holes
  c.Compare(0.01, nearest ? "composite nearest" : (points ? "composite, hole points" : "composite linear"));
  const std::string j = c.Hybrid->GetFrameStatisticsJSON();
  Check(j.find(points ? "\"hole_points\"" : "\"hole_pixels\"") != std::string::npos,
    "hole fill mode named");
  std::cout << j << "\n";
  Check(j.find(nearest ? "\"nearest\"" : "\"linear\"") != std::string::npos, "interpolation named");
  Check(j.find("\"shading\"") == std::string::npos, "no shading code without shading");
  Check(j.find("\"gradient") == std::string::npos, "no gradient code without gradient features");
  Check(j.find("empty_space_skipping") != std::string::npos, "empty-space skipping ran");
  Check(c.Hybrid->GetNumberOfSkippedSamples() > 0, "samples were skipped");
  Check(RanPass(j, "slab"), "slab pass ran");
  Check(RanPass(j, "hole_filling"), "hole pass ran");
  // Opacity 0.4 per unit: 8 steps of 0.5 cannot saturate a ray, so no prediction runs.
  Check(!RanPass(j, "hole_prediction") && j.find("\"cannot_saturate\"") != std::string::npos,
    "no prediction when no ray can saturate within the slab");
  // The slab covers every ray: neither holes nor their pass.
  c.Hybrid->SetSlabSteps(100000);
  c.Compare(0.01, "composite, one pass");
  const std::string j2 = c.Hybrid->GetFrameStatisticsJSON();
  Check(!RanPass(j2, "hole_filling") && c.Hybrid->GetNumberOfHoleRays() == 0,
    "no hole pass when the slab covers every ray");
  {
    // The image above equals VTK's with the slab pass drawn over the packets with rays only.
    const vtkHybridFrameStatistics& st = c.Hybrid->GetFrameStatistics();
    Check(st.SlabPixels >= st.Rays && st.Rays > 0 &&
        st.SlabPixels < static_cast<long long>(st.RayWidth) * st.RayHeight && st.SlabRectangles >= 1,
      "the slab pass rasterized the rectangles around the packets with rays (" +
        std::to_string(st.SlabPixels) + " of " + std::to_string(st.RayWidth * st.RayHeight) +
        " pixels, " + std::to_string(st.Rays) + " rays, " + std::to_string(st.SlabRectangles) +
        " rectangles)");
  }
  Check(j2.find("\"volume_texture\": \"float32\"") != std::string::npos,
    "float scalars: a float texture");
  if (!nearest && !points)
  {
    // Two small balls at opposite corners of the volume, one tile for the volume's screen
    // rectangle: the slab pass rasterizes bands around the balls (within a tenth of their rays'
    // pixels), not the tile between them (half as many pixels again).
    auto balls = MakeVolume(40, 40, 40, [](double x, double y, double z) {
      const double a = std::sqrt((x + 0.6) * (x + 0.6) + (y + 0.6) * (y + 0.6) + (z + 0.6) * (z + 0.6));
      const double b = std::sqrt((x - 0.6) * (x - 0.6) + (y - 0.6) * (y - 0.6) + (z - 0.6) * (z - 0.6));
      return std::max(0.0, 1.0 - 3.0 * std::min(a, b));
    });
    balls->SetOrigin(-19.5, -19.5, -19.5);
    Case b;
    if (!b.Init(balls, 0.0, 1.0, 0.6))
      return 125;
    b.Hybrid->SetSlabSteps(100000);
    b.Hybrid->SetTileSize(4096);
    b.Compare(0.01, "two balls, one tile", 0.005);
    const vtkHybridFrameStatistics& st = b.Hybrid->GetFrameStatistics();
    Check(st.TilesDrawn == 1 && st.SlabRectangles >= 2 && st.SlabPixels >= st.Rays &&
        st.SlabPixels <= st.Rays + st.Rays / 10,
      "two balls: the slab pass rasterized " + std::to_string(st.SlabRectangles) +
        " rectangles around them, " + std::to_string(st.SlabPixels) + " pixels for " +
        std::to_string(st.Rays) + " rays of " + std::to_string(st.RayWidth * st.RayHeight));
  }
  if (nearest)
  {
    // 8-bit scalars sampled unfiltered go as an 8-bit texture (rows of an odd number of bytes):
    // the same image as VTK's mapper, and as the hybrid mapper's own with the volume's values in
    // a float texture (the same scalars as float: linear texture formats, same picture).
    auto bytes = MakeVolume(41, 37, 23, [](double x, double y, double z) {
      const double r = std::sqrt(x * x + y * y + 1.3 * z * z);
      return r < 0.8 ? std::floor(150.0 * (1.0 - r) * (1.0 + 0.3 * std::sin(6.0 * x))) : 0.0;
    }, VTK_UNSIGNED_CHAR);
    bytes->SetOrigin(-20, -18, -11);
    bytes->SetSpacing(1.0, 1.0, 1.6);
    Case u;
    if (!u.Init(bytes, 0.0, 200.0, 0.4, 64))
      return 125;
    u.S.Property->SetInterpolationTypeToNearest();
    const std::vector<float> b8 = u.Compare(0.012, "8-bit scalars, nearest");
    const std::string j8 = u.Hybrid->GetFrameStatisticsJSON();
    Check(j8.find("\"volume_texture\": \"unorm8\"") != std::string::npos, "an 8-bit texture");
    auto floats = vtkSmartPointer<vtkImageData>::New();
    floats->DeepCopy(bytes);
    vtkNew<vtkFloatArray> values;
    values->DeepCopy(bytes->GetPointData()->GetScalars());
    floats->GetPointData()->SetScalars(values);
    u.Hybrid->SetInputData(floats);
    u.S.Render(u.Hybrid);
    const std::vector<float> bf = u.S.Render(u.Hybrid);
    Check(u.Hybrid->GetFrameStatisticsJSON().find("\"volume_texture\": \"unorm8\"") ==
          std::string::npos && MaxAbs(b8, bf) < 1.5 / 255.0,
      "the same picture as the float scalars' (max |d| " + std::to_string(MaxAbs(b8, bf)) + ")");
    // Interpolated, 8-bit scalars do not go as 8 bits.
    u.Hybrid->SetInputData(bytes);
    u.S.Property->SetInterpolationTypeToLinear();
    u.S.Render(u.Hybrid);
    Check(u.Hybrid->GetFrameStatisticsJSON().find("\"volume_texture\": \"unorm8\"") ==
        std::string::npos,
      "linear interpolation: not an 8-bit texture");
  }
  return 0;
}

int Blend(int mode, const char* name, double tolerance = 0.01)
{
  Case c;
  // MinIP needs rays whose minimum is inside the object: invert the blob.
  const bool inverted = mode == vtkVolumeMapper::MINIMUM_INTENSITY_BLEND;
  auto img = inverted ? Blob(40, VTK_FLOAT, -1.0, 1.3) : Blob();
  if (!c.Init(img, 0.0, 1.3, 0.8))
    return 125;
  if (inverted)
  {
    c.S.Opacity->RemoveAllPoints();
    c.S.Opacity->AddPoint(0.0, 0.8);
    c.S.Opacity->AddPoint(1.2, 0.0);
  }
  c.Gpu->SetBlendMode(mode);
  c.Hybrid->SetBlendMode(mode);
  c.Compare(tolerance, name);
  const std::string j = c.Hybrid->GetFrameStatisticsJSON();
  Check(j.find(std::string("\"") + name + "\"") != std::string::npos, "blend mode named");
  Check(j.find("early_termination") == std::string::npos, "no early termination outside composite");
  Check(!RanPass(j, "hole_prediction"), "no prediction outside composite");
  return 0;
}

int Shading(bool gradientOpacity)
{
  Case c;
  if (!c.Init(Blob(), 0.0, 1.3, 0.6))
    return 125;
  c.S.Property->ShadeOn();
  c.S.Property->SetAmbient(0.2);
  c.S.Property->SetDiffuse(0.7);
  c.S.Property->SetSpecular(0.3);
  c.S.Property->SetSpecularPower(20);
  vtkNew<vtkPiecewiseFunction> go;
  if (gradientOpacity)
  {
    go->AddPoint(0.0, 0.0);
    go->AddPoint(0.05, 1.0);
    c.S.Property->SetGradientOpacity(go);
  }
  c.Compare(0.03, gradientOpacity ? "shading + gradient opacity" : "shading");
  const std::string j = c.Hybrid->GetFrameStatisticsJSON();
  Check(j.find("\"shading\"") != std::string::npos, "shading named");
  Check((j.find("\"gradient_opacity\"") != std::string::npos) == gradientOpacity,
    "gradient opacity named exactly when on");
  return 0;
}

int ScalarTypes()
{
  const int types[] = { VTK_CHAR, VTK_SIGNED_CHAR, VTK_UNSIGNED_CHAR, VTK_SHORT, VTK_UNSIGNED_SHORT,
    VTK_INT, VTK_UNSIGNED_INT, VTK_FLOAT, VTK_DOUBLE };
  std::vector<float> unsignedChar;
  for (int type : types)
  {
    Case c;
    const double scale = (type == VTK_FLOAT || type == VTK_DOUBLE) ? 1e30 : 90.0;
    const double shift = (type == VTK_SHORT || type == VTK_INT || type == VTK_SIGNED_CHAR) ? -40.0 : 0.0;
    if (!c.Init(Blob(40, type, scale, shift), shift, shift + 1.3 * scale, 0.4, 64))
      return 125;
    const std::string name = std::string("scalar type ") + vtkImageScalarTypeNameMacro(type);
    if (type == VTK_CHAR)
    {
      // vtkGPUVolumeRayCastMapper (VTK 9.1) draws nothing for VTK_CHAR volumes; compare with
      // the same values stored as unsigned char instead.
      std::vector<float> vtkImage = c.S.Render(c.Gpu);
      std::cout << name << ": vtkGPUVolumeRayCastMapper coverage " << Coverage(vtkImage)
                << " (VTK 9.1 renders char volumes blank)\n";
      Case u;
      u.Init(Blob(40, VTK_UNSIGNED_CHAR, scale, shift), shift, shift + 1.3 * scale, 0.4, 64);
      unsignedChar = u.S.Render(u.Gpu);
      std::vector<float> b = c.S.Render(c.Hybrid);
      std::cout << name << ": rmse vs unsigned char " << RMSE(unsignedChar, b) << "\n";
      Check(Coverage(b) > 0.02 && RMSE(unsignedChar, b) < 0.012, name + " matches unsigned char");
      continue;
    }
    c.Compare(0.012, name.c_str());
  }
  return 0;
}

int Projection(bool parallel, bool inside)
{
  Case c;
  if (!c.Init(Blob(), 0.0, 1.3, inside ? 0.1 : 0.4))
    return 125;
  vtkCamera* cam = c.S.Renderer->GetActiveCamera();
  if (parallel)
  {
    cam->ParallelProjectionOn();
    cam->SetParallelScale(25);
  }
  if (inside)
  {
    cam->SetFocalPoint(0, 10, 0);
    cam->SetPosition(0, -5, 2);
    cam->SetViewAngle(60);
  }
  c.Compare(0.012, parallel ? "parallel projection" : (inside ? "camera inside" : "perspective"));
  return 0;
}

int CropClip(bool cropping)
{
  Case c;
  if (!c.Init(Blob(), 0.0, 1.3, 0.5))
    return 125;
  if (cropping)
  {
    for (vtkVolumeMapper* m : { static_cast<vtkVolumeMapper*>(c.Gpu.Get()),
           static_cast<vtkVolumeMapper*>(c.Hybrid.Get()) })
    {
      m->CroppingOn();
      m->SetCroppingRegionPlanes(-20, 5, -20, 20, -3, 20);
      m->SetCroppingRegionFlagsToSubVolume();
    }
  }
  else
  {
    vtkNew<vtkPlane> plane;
    plane->SetOrigin(0, 0, 0);
    plane->SetNormal(1, 0.3, 0.2);
    vtkNew<vtkPlaneCollection> planes;
    planes->AddItem(plane);
    c.Gpu->SetClippingPlanes(planes);
    c.Hybrid->SetClippingPlanes(planes);
  }
  c.Compare(0.012, cropping ? "cropping" : "clipping plane");
  const std::string j = c.Hybrid->GetFrameStatisticsJSON();
  Check(j.find(cropping ? "\"cropping\"" : "\"clipping_planes\"") != std::string::npos,
    "feature named");
  return 0;
}

int Geometry()
{
  Case c;
  if (!c.Init(Blob(), 0.0, 1.3, 0.3))
    return 125;
  vtkSmartPointer<vtkActor> actor = OpaqueSphere();
  c.S.Renderer->AddActor(actor);
  c.Compare(0.015, "opaque geometry");
  Check(c.Hybrid->GetFrameStatisticsJSON().find("opaque_depth") != std::string::npos,
    "depth clipping named");
  // A multisampled window (VTK's default) keeps its depth in a multisample buffer.
  c.S.Window->SetMultiSamples(4);
  c.Compare(0.015, "opaque geometry, multisampled window");
  // Without geometry there is no depth read-back.
  c.S.Renderer->RemoveActor(actor);
  c.S.Render(c.Hybrid);
  Check(c.Hybrid->GetFrameStatisticsJSON().find("opaque_depth") == std::string::npos,
    "no depth work without geometry");
  return 0;
}

int Transforms()
{
  Case c;
  auto img = Blob(32);
  img->SetSpacing(1.5, 0.8, 1.2);
  img->SetOrigin(-20, -10, -15);
  if (!c.Init(img, 0.0, 1.3, 0.4))
    return 125;
  c.S.Volume->SetPosition(3, -2, 1);
  c.S.Volume->SetOrientation(10, 25, -15);
  c.S.Volume->SetScale(1.2, 1.0, 0.9);
  vtkNew<vtkTransform> user;
  user->Translate(1, 2, 0);
  c.S.Volume->SetUserTransform(user);
  c.Compare(0.015, "spacing, origin, position, orientation, scale, user matrix");
  return 0;
}

int MultiAndResize()
{
  Case c;
  if (!c.Init(Blob(), 0.0, 1.3, 0.4))
    return 125;
  // Second volume beside the first, each with its own mapper instance.
  vtkNew<vtkHybridVolumeRayCastMapper> hyb2;
  vtkNew<vtkGPUVolumeRayCastMapper> gpu2;
  auto img2 = Blob(24);
  hyb2->SetInputData(img2);
  hyb2->SetSampleDistance(0.5);
  gpu2->SetInputData(img2);
  gpu2->AutoAdjustSampleDistancesOff();
  gpu2->SetSampleDistance(0.5);
  vtkNew<vtkVolume> v2;
  v2->SetProperty(c.S.Property);
  v2->SetPosition(30, 0, 10);
  c.S.Renderer->AddVolume(v2);
  v2->SetMapper(gpu2);
  std::vector<float> a = c.S.Render(c.Gpu);
  v2->SetMapper(hyb2);
  std::vector<float> b = c.S.Render(c.Hybrid);
  std::cout << "two volumes: rmse " << RMSE(a, b) << "\n";
  Check(RMSE(a, b) < 0.015 && Coverage(b) > 0.02, "two volumes");
  // Resize, release, render again.
  c.S.Window->SetSize(120, 80);
  v2->SetMapper(gpu2);
  a = c.S.Render(c.Gpu);
  v2->SetMapper(hyb2);
  b = c.S.Render(c.Hybrid);
  std::cout << "resized: rmse " << RMSE(a, b) << "\n";
  Check(b.size() == 4u * 120 * 80 && RMSE(a, b) < 0.015, "window resize");
  c.Hybrid->ReleaseGraphicsResources(c.S.Window);
  hyb2->ReleaseGraphicsResources(c.S.Window);
  std::vector<float> d = c.S.Render(c.Hybrid);
  Check(RMSE(b, d) < 1e-6, "ReleaseGraphicsResources then render again");
  return 0;
}

int Extremes()
{
  Case c;
  if (!c.Init(Blob(), 0.0, 1.3, 1.0))
    return 125;
  // Opacity 1 where visible (stiff), very few and very many slab steps.
  c.S.Opacity->RemoveAllPoints();
  c.S.Opacity->AddPoint(0.0, 0.0);
  c.S.Opacity->AddPoint(0.2, 0.0);
  c.S.Opacity->AddPoint(0.21, 1.0);
  // (The step at 0.2 makes edge pixels depend on where exactly samples fall: VTK samples from
  // the box entry, the hybrid mapper at step midpoints.)
  for (int n : { 1, 4, 32, 1000000 })
  {
    c.Hybrid->SetSlabSteps(n);
    c.Compare(0.02, ("opacity 1, SlabSteps " + std::to_string(n)).c_str());
    if (n == 32)
    {
      const vtkHybridFrameStatistics& st = c.Hybrid->GetFrameStatistics();
      std::cout << "  predicted saturated " << st.PredictedSaturated << " of "
                << st.HoleCandidates << " candidates, false holes " << st.FalseHoles << "\n";
      Check(st.PredictedSaturated > st.HoleCandidates / 4,
        "the CPU proves most opaque rays saturated after 32 samples");
    }
  }
  // Without empty-space skipping every ray is one segment: N covering it leaves no holes.
  c.Hybrid->EmptySpaceSkippingOff();
  c.Compare(0.02, "opacity 1, SlabSteps 1000000, no skipping");
  const std::string j = c.Hybrid->GetFrameStatisticsJSON();
  Check(!RanPass(j, "hole_filling") && !RanPass(j, "hole_prediction"),
    "no hole pass and no prediction when N covers every ray");
  Check(j.find("empty_space_skipping") == std::string::npos, "no macro-cell work when off");
  c.Hybrid->EmptySpaceSkippingOn();
  // All transparent: nothing runs, nothing is drawn.
  c.S.Opacity->RemoveAllPoints();
  c.S.Opacity->AddPoint(0.0, 0.0);
  c.S.Opacity->AddPoint(1.3, 0.0);
  std::vector<float> b = c.S.Render(c.Hybrid);
  Check(Coverage(b, 0.0f) == 0.0 && AllFinite(b), "all-transparent transfer function draws nothing");
  Check(c.Hybrid->GetFrameStatisticsJSON().find("\"passes\": []") != std::string::npos,
    "no pass for an all-transparent transfer function");
  return 0;
}

int Balance()
{
  Case c;
  if (!c.Init(Blob(), 0.0, 1.3, 0.4, 64))
    return 125;
  std::vector<float> ref = c.S.Render(c.Gpu);
  // AutoBalance climbs on measured frame costs (GPU timer queries, read frames later): a cost
  // of a frame rendered with the current N moves N on, in the same direction if it is lower
  // than the cost that made the last move, back if it is higher. Frame costs on a shared machine
  // are noise, so the test makes two of them certain: after N has moved twice at 64^2 pixels,
  // the window grows to 224^2 (12x the pixels): the first move caused by the cost of such a
  // frame must turn N back; then 64^2 again: the first move caused by the cost of a small frame
  // must keep N's direction. Which frame's cost arrived with each render is in the statistics
  // (MeasuredFrame, GPUFrameMs), the size of that frame in the test's own log.
  c.Hybrid->SynchronizeStagesOn();
  c.Hybrid->SetSlabSteps(64);
  c.S.Render(c.Hybrid);
  Check(c.Hybrid->GetSlabSteps() == 64, "SlabSteps stays without AutoBalance");
  c.Hybrid->AutoBalanceOn();
  struct Move
  {
    int Direction;  // +1 / -1
    int Size;       // pixels a side of the frame whose cost made the move (-1: not logged)
    double Cost;    // that cost (ms)
  };
  std::vector<Move> moves;
  std::map<long long, int> sizeOfFrame;
  auto renderUntil = [&](int size, const std::function<bool()>& done, const char* phase) {
    c.S.Window->SetSize(size, size);
    for (int f = 0; f < 30 && !done(); ++f)
    {
      const int before = c.Hybrid->GetSlabSteps();
      std::vector<float> b = c.S.Render(c.Hybrid);
      const vtkHybridFrameStatistics& st = c.Hybrid->GetFrameStatistics();
      sizeOfFrame[st.FrameId] = size;
      const int after = c.Hybrid->GetSlabSteps();
      const auto measured = sizeOfFrame.find(st.MeasuredFrame);
      std::cout << "  " << phase << ": frame " << st.FrameId << " (" << size << "^2), N "
                << before << " -> " << after << ", cost of frame " << st.MeasuredFrame << " "
                << st.GPUFrameMs << " ms\n";
      if (after != before)
      {
        moves.push_back({ after > before ? 1 : -1,
          measured != sizeOfFrame.end() ? measured->second : -1, st.GPUFrameMs });
      }
      if (size == 64)
      {
        Check(RMSE(ref, b) < 0.01, std::string(phase) + " frame " + std::to_string(st.FrameId) +
            " (N " + std::to_string(before) + ") matches");
      }
    }
  };
  renderUntil(64, [&] { return moves.size() >= 2; }, "small");
  Check(moves.size() >= 2, "AutoBalance moves N, frame after frame");
  const size_t beforeLarge = moves.size();
  auto movedBy = [&](int size, size_t from) {
    for (size_t m = from; m < moves.size(); ++m)
      if (moves[m].Size == size)
        return m;
    return moves.size();
  };
  renderUntil(224, [&] { return movedBy(224, beforeLarge) < moves.size(); }, "large");
  const size_t large = movedBy(224, beforeLarge);
  Check(large < moves.size(), "the cost of a large frame moves N");
  if (large < moves.size() && large > 0)
  {
    Check(moves[large].Cost > 2.0 * moves[large - 1].Cost,
      "a large frame costs more than a small one: the premise of the next check");
    Check(moves[large].Direction == -moves[large - 1].Direction,
      "after a dearer frame AutoBalance turns N back");
  }
  const size_t afterLarge = moves.size();
  renderUntil(64, [&] { return movedBy(64, afterLarge) < moves.size(); }, "small again");
  const size_t small = movedBy(64, afterLarge);
  Check(small < moves.size(), "the cost of a small frame moves N again");
  if (small < moves.size() && small > 0)
  {
    Check(moves[small].Cost < 0.5 * moves[small - 1].Cost,
      "a small frame costs less than a large one: the premise of the next check");
    Check(moves[small].Direction == moves[small - 1].Direction,
      "after a cheaper frame AutoBalance keeps N's direction");
  }
  c.Hybrid->SynchronizeStagesOff();
  c.S.Window->SetSize(64, 64);
  // Jittering (point sampling only): noise instead of banding, same image on average, finite,
  // named.
  c.Hybrid->AutoBalanceOff();
  c.Hybrid->PreIntegrationOff();
  c.Hybrid->UseJitteringOn();
  std::vector<float> jittered = c.S.Render(c.Hybrid);
  c.Hybrid->UseJitteringOff();
  Check(AllFinite(jittered) && RMSE(ref, jittered) < 0.01, "jittered image matches");
  c.Hybrid->UseJitteringOn();
  c.S.Render(c.Hybrid);
  Check(c.Hybrid->GetFrameStatisticsJSON().find("\"jittering\"") != std::string::npos,
    "jittering named");
  c.Hybrid->UseJitteringOff();
  // AutoAdjustSampleDistances: half the smallest world spacing.
  c.Hybrid->AutoBalanceOff();
  c.Hybrid->AutoAdjustSampleDistancesOn();
  c.S.Volume->SetScale(2.0, 1.0, 1.0);
  c.S.Render(c.Hybrid);
  const std::string j = c.Hybrid->GetFrameStatisticsJSON();
  Check(j.find("\"sample_distance\": 0.5,") != std::string::npos,
    "AutoAdjustSampleDistances gives half the smallest world spacing");
  return 0;
}

// Hole prediction adds, per sample, the smallest extinction of the transfer function over the
// whole interval of values any interpolation around the sample can give: with a non-monotonic
// function that is not the extinction at the interval's ends. Voxels alternate 0, 1 along x and
// rays run along +x through the voxel boundaries (samples at x = k + 0.5: linear interpolation
// gives 0.5 there, the voxels around are 0 and 1), in front of an opaque back. "dip" (opaque
// at 0 and 1, transparent at 0.5): the rays cross the alternating voxels and end at the back; a
// bound from the interval's ends would call them saturated after the slab and lose the back.
// "peak" (transparent at 0 and 1, opaque at 0.5): opaque rays, so macro cells whose min and
// max are both transparent must still count as visible. Then random voxels under a transfer function with
// several peaks and dips, in perspective. VerifyPrediction must count no missed hole, and the
// image with prediction on must not lose what the image with prediction off shows: a wrong
// "saturated" drops the rest of a ray, so no pixel may come out more transparent with it. (The
// two images need not be equal: without prediction the mapper trims spans to each ray's own
// macro cells, which shifts sample positions; in the aligned cases they agree to 2/255.)
int PredictionNonMonotonic()
{
  Case c;
  const int nx = 33, ny = 24, nz = 24;
  // The upper half in y is constant 1. The lower half alternates for x < 24 and is constant 1
  // behind: a ray there must reach the back, whatever the alternating part does.
  auto alternating = MakeVolume(nx, ny, nz, [&](double x, double y, double) {
    const int i = static_cast<int>(std::lround((x + 1.0) * 0.5 * (nx - 1)));
    return (y > 0.0 || i >= 24) ? 1.0 : static_cast<double>(i % 2);
  });
  if (!c.Init(alternating, 0.0, 1.0, 1.0, 48))
    return 125;
  c.S.Color->RemoveAllPoints();
  c.S.Color->AddRGBPoint(0.0, 1.0, 0.3, 0.2);
  c.S.Color->AddRGBPoint(0.5, 0.2, 1.0, 0.3);
  c.S.Color->AddRGBPoint(1.0, 0.3, 0.2, 1.0);
  vtkCamera* cam = c.S.Renderer->GetActiveCamera();
  cam->ParallelProjectionOn();
  cam->SetParallelScale(14);
  cam->SetFocalPoint(0, 11.5, 11.5);
  cam->SetPosition(-60, 11.5, 11.5);
  cam->SetViewUp(0, 0, 1);
  c.Hybrid->SetSampleDistance(1.0); // one voxel: every sample on a voxel boundary
  c.Hybrid->SetSlabSteps(4);
  auto renderBoth = [&](const std::string& what) {
    c.Hybrid->HolePredictionOff();
    std::vector<float> unpredicted = c.S.Render(c.Hybrid);
    c.Hybrid->HolePredictionOn();
    c.S.Render(c.Hybrid);
    std::vector<float> predicted = c.S.Render(c.Hybrid);
    const vtkHybridFrameStatistics& st = c.Hybrid->GetFrameStatistics();
    std::cout << what << ": predicted saturated " << st.PredictedSaturated << " of "
              << st.HoleCandidates << ", max |prediction on - off| "
              << MaxAbs(predicted, unpredicted) << ", coverage " << Coverage(predicted) << "\n";
    CheckNoMissedHoles(c.Hybrid, what);
    int lost = 0;
    for (size_t i = 3; i < predicted.size(); i += 4)
    {
      lost += predicted[i] < unpredicted[i] - 0.05f ? 1 : 0;
    }
    Check(lost == 0, what + ": prediction makes no pixel more transparent (" +
        std::to_string(lost) + " do)");
    return std::make_pair(predicted, MaxAbs(predicted, unpredicted));
  };
  // The camera looks along +x with z up: world y grows to the left of the image. Pixel (12, 24)
  // sees the constant half (y > 11.5), pixel (36, 24) the alternating one.
  auto alphaAt = [&](const std::vector<float>& img, int x, int y) {
    return img[4 * (static_cast<size_t>(y) * 48 + x) + 3];
  };
  // Dip: the alternating voxels are transparent between voxels, constant 1 is opaque: both halves
  // end opaque, the lower one only after the alternating part (a wrong "saturated" after the
  // slab's 4 samples leaves those pixels empty).
  c.S.Opacity->RemoveAllPoints();
  c.S.Opacity->AddPoint(0.0, 1.0);
  c.S.Opacity->AddPoint(0.2, 1.0);
  c.S.Opacity->AddPoint(0.3, 0.0);
  c.S.Opacity->AddPoint(0.7, 0.0);
  c.S.Opacity->AddPoint(0.8, 1.0);
  c.S.Opacity->AddPoint(1.0, 1.0);
  auto dipResult = renderBoth("dip");
  const std::vector<float>& dip = dipResult.first;
  Check(dipResult.second <= 0.02, "dip: prediction on and off agree");
  Check(alphaAt(dip, 36, 24) > 0.99 && alphaAt(dip, 12, 24) > 0.99,
    "dip: rays through the alternating voxels reach the opaque back (alpha " +
      std::to_string(alphaAt(dip, 36, 24)) + "), constant 1 opaque (" +
      std::to_string(alphaAt(dip, 12, 24)) + ")");
  Check(c.Hybrid->GetFrameStatistics().PredictedSaturated > 0,
    "dip: the CPU proves the constant half saturated (the check is not vacuous)");
  // Peak: the alternating voxels are opaque between voxels, constant 1 is transparent.
  c.S.Opacity->RemoveAllPoints();
  c.S.Opacity->AddPoint(0.0, 0.0);
  c.S.Opacity->AddPoint(0.3, 0.0);
  c.S.Opacity->AddPoint(0.4, 1.0);
  c.S.Opacity->AddPoint(0.6, 1.0);
  c.S.Opacity->AddPoint(0.7, 0.0);
  c.S.Opacity->AddPoint(1.0, 0.0);
  // (No ray can be proved saturated here: every interval of values reaches a transparent end.)
  auto peakResult = renderBoth("peak");
  const std::vector<float>& peak = peakResult.first;
  Check(peakResult.second <= 0.02, "peak: prediction on and off agree");
  Check(alphaAt(peak, 36, 24) > 0.99 && alphaAt(peak, 12, 24) < 0.01,
    "peak: alternating voxels opaque between voxels (alpha " + std::to_string(alphaAt(peak, 36, 24)) +
      "), constant 1 transparent (" + std::to_string(alphaAt(peak, 12, 24)) + ")");

  // Random voxels in [0.1, 1) inside a ball (0 outside), an opacity alternating between 1 and 0.5
  // every 0.1, perspective, the default sample distance of the case. SlabSteps 32 (16 world
  // units) lets the CPU prove central rays saturated with its bound of 0.5 per unit distance.
  uint32_t state = 12345u;
  auto random = MakeVolume(40, 40, 40, [&](double x, double y, double z) {
    state = state * 1664525u + 1013904223u;
    const double r2 = x * x + y * y + z * z;
    return r2 < 0.8 ? 0.1 + 0.9 * (state >> 8) * (1.0 / 16777216.0) : 0.0;
  });
  random->SetOrigin(-19.5, -19.5, -19.5);
  c.Hybrid->SetInputData(random);
  c.S.Opacity->RemoveAllPoints();
  for (int k = 0; k <= 10; ++k)
  {
    c.S.Opacity->AddPoint(0.1 * k, k == 0 ? 0.0 : (k % 2 ? 1.0 : 0.5));
  }
  cam->ParallelProjectionOff();
  c.S.LookFrom(30, -110, 40);
  c.Hybrid->SetSampleDistance(0.5);
  c.Hybrid->SetSlabSteps(32);
  for (bool linear : { true, false })
  {
    if (linear)
      c.S.Property->SetInterpolationTypeToLinear();
    else
      c.S.Property->SetInterpolationTypeToNearest();
    const std::string what = std::string("random voxels, oscillating opacity, ") +
      (linear ? "linear" : "nearest");
    std::vector<float> img = renderBoth(what).first;
    Check(c.Hybrid->GetFrameStatistics().PredictedSaturated > 0 && Coverage(img) > 0.05,
      what + ": some rays proved saturated, image not blank");
  }
  return 0;
}

// Nearest interpolation with samples exactly on voxel boundaries. The GPU computes the sample
// positions and the texel of (x + 0.5) / dims in float, so at x = k + 0.5 it may read either
// voxel, and the CPU's prediction must count both there (a prediction from floor(x + 0.5) alone
// has no slack: such a bound failed this test). A volume opaque for
// x >= m, rays along +x with samples at x = 0.5, 1.5, ...: with SlabSteps m the slab's last
// sample is x = m - 0.5, on the boundary, so the ray must not be predicted saturated (else, when
// the GPU read voxel m - 1, the slab ends transparent, the ray gets no hole work and its pixel
// stays empty: a missed hole); with SlabSteps m + 1 the sample x = m + 0.5 lies between two
// opaque voxels, so the ray can be predicted saturated, and is (the check is not vacuous).
// Every (dims, m) is tried; every image must be opaque and no hole missed.
int NearestBoundaries()
{
  Case c;
  auto first = MakeVolume(8, 8, 8, [](double, double, double) { return 0.0; });
  if (!c.Init(first, 0.0, 1.0, 1.0, 16))
    return 125;
  c.S.Property->SetInterpolationTypeToNearest();
  c.S.Opacity->RemoveAllPoints();
  c.S.Opacity->AddPoint(0.0, 0.0);
  c.S.Opacity->AddPoint(0.5, 0.0);
  c.S.Opacity->AddPoint(0.51, 1.0);
  c.S.Opacity->AddPoint(1.0, 1.0);
  vtkCamera* cam = c.S.Renderer->GetActiveCamera();
  cam->ParallelProjectionOn();
  cam->SetParallelScale(3.0);
  cam->SetFocalPoint(0, 3.5, 3.5);
  cam->SetPosition(-60, 3.5, 3.5);
  cam->SetViewUp(0, 0, 1);
  c.Hybrid->SetSampleDistance(1.0);
  c.Hybrid->EmptySpaceSkippingOff(); // one segment from x = 0: samples at x = k + 0.5
  int tried = 0, wrong = 0, predictedPastBoundary = 0;
  for (int nx : { 9, 17, 24, 31, 50, 64, 97 })
  {
    // The mapper widens the volume's box by a sliver; clipping planes at the first and the last
    // voxel centre make each ray exactly nx - 1 voxels long again, from x = 0.
    vtkNew<vtkPlane> front, back;
    front->SetOrigin(0, 0, 0);
    front->SetNormal(1, 0, 0);
    back->SetOrigin(nx - 1, 0, 0);
    back->SetNormal(-1, 0, 0);
    vtkNew<vtkPlaneCollection> planes;
    planes->AddItem(front);
    planes->AddItem(back);
    c.Hybrid->SetClippingPlanes(planes);
    for (int m = 1; m + 1 < nx; ++m)
    {
      auto img = vtkSmartPointer<vtkImageData>::New();
      img->SetDimensions(nx, 8, 8);
      img->AllocateScalars(VTK_FLOAT, 1);
      float* v = static_cast<float*>(img->GetScalarPointer());
      for (int k = 0; k < 8; ++k)
        for (int j = 0; j < 8; ++j)
          for (int i = 0; i < nx; ++i)
            *v++ = i >= m ? 1.0f : 0.0f;
      c.Hybrid->SetInputData(img);
      for (int n : { m, m + 1 })
      {
        c.Hybrid->SetSlabSteps(n);
        std::vector<float> px = c.S.Render(c.Hybrid);
        double minAlpha = 1.0;
        for (size_t p = 3; p < px.size(); p += 4)
          minAlpha = std::min(minAlpha, static_cast<double>(px[p]));
        const vtkHybridFrameStatistics& st = c.Hybrid->GetFrameStatistics();
        ++tried;
        predictedPastBoundary += n == m + 1 && st.PredictedSaturated > 0 ? 1 : 0;
        if (!(minAlpha > 0.99) || st.MissedHoles != 0)
        {
          ++wrong;
          std::cout << "  wrong: dims " << nx << ", opaque from x = " << m << ", SlabSteps " << n
                    << ": min alpha " << minAlpha << ", predicted saturated "
                    << st.PredictedSaturated << ", missed holes " << st.MissedHoles << "\n";
        }
      }
    }
  }
  std::cout << "nearest on voxel boundaries: " << wrong << " of " << tried
            << " frames wrong; predicted saturated in " << predictedPastBoundary << " of "
            << tried / 2 << " frames with SlabSteps m + 1\n";
  Check(predictedPastBoundary > tried / 4,
    "the CPU proves rays saturated one sample past the boundary (the check is not vacuous)");
  Check(wrong == 0, "nearest on voxel boundaries: opaque image, no missed hole in every case");
  return 0;
}

int BadInput()
{
  Scene s;
  if (!s.Init(48, 48))
    return 125;
  s.Opacity->AddPoint(0, 0);
  s.Opacity->AddPoint(1, 0.5);
  s.Color->AddRGBPoint(0, 1, 1, 1);
  vtkNew<vtkHybridVolumeRayCastMapper> m;
  m->SetSampleDistance(0.5);
  s.LookFrom(0, -100, 0);
  auto expectError = [&](vtkImageData* img, const char* what) {
    m->SetInputData(img);
    vtkNew<vtkTest::ErrorObserver> obs;
    const unsigned long tag = m->AddObserver(vtkCommand::ErrorEvent, obs);
    std::vector<float> px = s.Render(m);
    m->RemoveObserver(tag);
    Check(!m->GetLastError().empty(), std::string(what) + ": " + m->GetLastError());
    Check(AllFinite(px), std::string(what) + ": no garbage drawn");
  };
  vtkNew<vtkImageData> empty;
  expectError(empty, "empty image data");
  vtkNew<vtkImageData> noScalars;
  noScalars->SetDimensions(4, 4, 4);
  expectError(noScalars, "no scalars");
  vtkNew<vtkImageData> multi;
  multi->SetDimensions(4, 4, 4);
  multi->AllocateScalars(VTK_FLOAT, 3);
  expectError(multi, "multi-component");
  // Larger than GL_MAX_3D_TEXTURE_SIZE along one axis (llvmpipe: 2048; 16384 exceeds any GPU's).
  auto wide = MakeVolume(16385, 2, 2, [](double x, double, double) { return x; });
  expectError(wide, "dimension above GL_MAX_3D_TEXTURE_SIZE");
  auto allNaN = MakeVolume(4, 4, 4, [](double, double, double) { return std::nan(""); });
  expectError(allNaN, "no finite voxel");
  // NaN and Inf voxels among finite ones: documented handling, finite image.
  auto nan = Blob(32);
  auto* arr = nan->GetPointData()->GetScalars();
  for (vtkIdType i = 0; i < arr->GetNumberOfTuples(); i += 7)
    arr->SetComponent(i, 0, i % 2 ? std::nan("") : (i % 3 ? 1.0 / 0.0 : -1.0 / 0.0));
  m->SetInputData(nan);
  std::vector<float> px = s.Render(m);
  Check(m->GetLastError().empty() && AllFinite(px), "NaN/Inf voxels render finite");
  // And the next valid render works.
  m->SetInputData(Blob(32));
  px = s.Render(m);
  Check(m->GetLastError().empty() && Coverage(px) > 0.02, "valid render after bad input");
  return 0;
}
}


// One mapper rendered in two windows in turn (w1, w2, w1): each window gets the image, the
// resources follow the context (released in the one, rebuilt in the other).
int Windows()
{
  Scene a, b;
  if (!a.Init(64, 64) || !b.Init(64, 64))
    return 125;
  for (Scene* s : { &a, &b })
  {
    s->Color->AddRGBPoint(0.0, 0.2, 0.3, 1.0);
    s->Color->AddRGBPoint(1.3, 1.0, 1.0, 0.7);
    s->Opacity->AddPoint(0.0, 0.0);
    s->Opacity->AddPoint(0.1, 0.0);
    s->Opacity->AddPoint(1.3, 0.5);
    s->LookFrom(30, -110, 40);
  }
  vtkNew<vtkHybridVolumeRayCastMapper> m;
  m->SetInputData(Blob());
  m->SetSampleDistance(0.5);
  const std::vector<float> first = a.Render(m);
  const std::vector<float> other = b.Render(m);
  b.Volume->SetMapper(nullptr);
  const std::vector<float> again = a.Render(m);
  std::cout << "w1 coverage " << Coverage(first) << ", w2 " << Coverage(other) << ", w1 again "
            << Coverage(again) << ", w1 vs w1 rmse " << RMSE(first, again) << "\n";
  Check(Coverage(first) > 0.05 && Coverage(other) > 0.05, "both windows get the image");
  Check(Coverage(again) > 0.05 && RMSE(first, again) < 1e-3, "the first window again: same image");
  Check(m->GetLastError().empty() && m->GetNumberOfRays() > 0, "no error, rays cast");
  return 0;
}

// An OpenGL error the application left pending when the mapper runs (another actor's bad call,
// never read back) is not the mapper's: the frame renders as without it. The mapper's own
// errors are checked at its pass boundaries; one left pending by someone else would otherwise
// fail the first check of the frame and leave the volume out of the image.
int PendingGLError()
{
  Case c;
  if (!c.Init(Blob(), 0.0, 1.3, 0.5, 64))
    return 125;
  Scene& s = c.S;
  vtkHybridVolumeRayCastMapper* m = c.Hybrid;
  const std::vector<float> clean = s.Render(m);
  // The renderer's start: after VTK's own set-up of the frame, before any prop renders.
  vtkNew<vtkCallbackCommand> bad;
  bad->SetCallback([](vtkObject*, unsigned long, void*, void*) {
    glEnable(0x7fff); // GL_INVALID_ENUM, left for someone else to read
  });
  s.Renderer->AddObserver(vtkCommand::StartEvent, bad);
  const std::vector<float> img = s.Render(m);
  s.Renderer->RemoveObserver(bad);
  const std::vector<float> after = s.Render(m);
  std::cout << "coverage clean " << Coverage(clean) << ", with a pending error " << Coverage(img)
            << ", rmse " << RMSE(clean, img) << ", error \"" << m->GetLastError() << "\"\n";
  Check(Coverage(clean) > 0.05, "the volume is drawn");
  Check(RMSE(clean, img) < 1e-6, "with an application's error pending: the same image");
  Check(RMSE(clean, after) < 1e-6 && m->GetLastError().empty(), "no error, the next frame too");

  // An error raised inside a frame's error scope is the mapper's: the check fails and names
  // it, with the driver's message where the context has KHR_debug, and the scope leaves the
  // debug output as it found it (off).
  auto* win = vtkOpenGLRenderWindow::SafeDownCast(s.Window);
  win->MakeCurrent();
  vtkNew<vtkHybridRayCastPasses> passes;
  const bool hadDebugOutput = glIsEnabled(GL_DEBUG_OUTPUT) == GL_TRUE;
  passes->BeginErrorScope(win);
  const bool debugLog = glIsEnabled(GL_DEBUG_OUTPUT) == GL_TRUE;
  const bool cleanCheck = passes->CheckGLErrors("test pass");
  glEnable(0x7fff);
  const bool failedCheck = !passes->CheckGLErrors("test pass");
  const std::string error = passes->GetError();
  passes->EndErrorScope(win);
  std::cout << "error: " << error << "\n";
  const std::string version = reinterpret_cast<const char*>(glGetString(GL_VERSION));
  Check(cleanCheck && failedCheck && error.find("test pass") != std::string::npos &&
      error.find("GL_INVALID_ENUM") != std::string::npos,
    "an error inside the scope fails the check, named");
  if (GLEW_KHR_debug || GLEW_VERSION_4_3)
  {
    Check(debugLog && error.find("the driver: ") != std::string::npos,
      "KHR_debug (" + version + "): the driver's message is quoted");
  }
  else
  {
    std::cout << "  (no KHR_debug in " << version << ": no driver message to quote)\n";
  }
  Check(!hadDebugOutput && glIsEnabled(GL_DEBUG_OUTPUT) == GL_FALSE,
    "the debug output is off again after the scope");
  return 0;
}

// Limits and bad settings: a sample distance that is not a positive finite number is refused
// (with an error) and changes nothing; a tiny one is raised to the per-ray and per-frame
// sample limits with a warning instead of hanging.
int Limits()
{
  Case c;
  if (!c.Init(Blob(), 0.0, 1.3, 0.4, 48))
    return 125;
  vtkNew<vtkTest::ErrorObserver> obs;
  c.Hybrid->AddObserver(vtkCommand::ErrorEvent, obs);
  c.Hybrid->AddObserver(vtkCommand::WarningEvent, obs);
  for (double bad : { std::nan(""), -1.0, 0.0, 1.0 / 0.0 })
  {
    obs->Clear();
    c.Hybrid->SetSampleDistance(bad);
    Check(c.Hybrid->GetSampleDistance() == 0.5 && obs->GetError(),
      "SampleDistance(" + std::to_string(bad) + ") refused with an error");
  }
  c.Hybrid->SetSampleDistance(1e-9);
  c.Hybrid->SetMaximumSamplesPerFrame(2e6);
  obs->Clear();
  const auto t0 = std::chrono::steady_clock::now();
  std::vector<float> img = c.S.Render(c.Hybrid);
  const double seconds =
    std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const vtkHybridFrameStatistics& st = c.Hybrid->GetFrameStatistics();
  std::cout << "sample distance 1e-9: frame " << seconds << " s, used " << st.SampleDistance
            << ", steps " << st.SlabSamples + st.HoleSamples << "\n";
  Check(obs->GetWarning() && st.SampleDistance > 1e-9, "a tiny sample distance is raised, with a warning");
  Check(st.SlabSamples + st.HoleSamples <= 4e6 && seconds < 30.0, "the frame stays within the limit");
  Check(Coverage(img) > 0.02 && AllFinite(img), "and still renders the volume");
  // A very narrow view (far below float resolution across the viewport): the magnified point
  // fills the view; never a silently black frame.
  c.Hybrid->SetSampleDistance(0.5);
  c.S.LookFrom(30, -110, 40, 1e-7);
  img = c.S.Render(c.Hybrid);
  Check(c.Hybrid->GetNumberOfRays() > 0 && Coverage(img) > 0.5 && AllFinite(img),
    "view angle 1e-7 degrees: rays cast, the view is filled");
  return 0;
}

// What a scene leaves out is absent from the shader source the mapper compiled.
int ShaderSource()
{
  Case c;
  if (!c.Init(Blob(), 0.0, 1.3, 0.4))
    return 125;
  c.Hybrid->SetSlabSteps(8); // holes: the hole pass is composed too
  c.Compare(0.01, "plain");
  auto has = [&](int pass, const char* text) {
    return c.Hybrid->GetShaderSource(pass).find(text) != std::string::npos;
  };
  const int slab = vtkHybridVolumeRayCastMapper::SLAB_PASS;
  const int hole = vtkHybridVolumeRayCastMapper::HOLE_PASS;
  Check(!c.Hybrid->GetShaderSource(slab).empty() && !c.Hybrid->GetShaderSource(hole).empty(),
    "sources of the slab and hole passes are there");
  for (const char* absent : { "#define HYBRID_SHADING", "hybridShade(", "#define HYBRID_GRADIENT",
         "hybridGradient(", "#define HYBRID_PLANES", "clipPlanes", "#define HYBRID_DEPTH",
         "depthTex", "#define HYBRID_CROPPING", "hybridCropped(", "#define HYBRID_PREINTEGRATED",
         "preintTex", "#define HYBRID_JITTER", "#define HYBRID_COMPENSATED", "#define HYBRID_UNROLL" })
  {
    Check(!has(slab, absent) && !has(hole, absent), std::string("no ") + absent);
  }
  // Turned on, each is there.
  c.S.Property->ShadeOn();
  vtkNew<vtkPlane> plane;
  plane->SetOrigin(0, 0, 0);
  plane->SetNormal(1, 0, 0.2);
  vtkNew<vtkPlaneCollection> planes;
  planes->AddItem(plane);
  c.Hybrid->SetClippingPlanes(planes);
  c.Hybrid->CroppingOn();
  c.Hybrid->SetCroppingRegionPlanes(-10, 10, -10, 10, -10, 10);
  c.Hybrid->SetCroppingRegionFlagsToSubVolume();
  c.S.Render(c.Hybrid);
  for (const char* present : { "#define HYBRID_SHADING", "hybridShade(", "#define HYBRID_PLANES 1",
         "#define HYBRID_CROPPING", "hybridCropped(" })
  {
    Check(has(slab, present), std::string("with the feature: ") + present);
  }
  Check(c.Hybrid->GetLastError().empty(), "renders with them");
  return 0;
}

// Pre-integration is exact for a scalar that varies linearly along the ray: a ramp at steps of
// 16 voxels matches steps of a quarter voxel; point sampling at 16 voxels does not.
int PreIntegration()
{
  Scene s;
  if (!s.Init(32, 32))
    return 125;
  auto ramp = MakeVolume(64, 8, 8, [](double x, double, double) { return 127.0 * (x + 1.0); });
  ramp->SetOrigin(-31.5, -3.5, -3.5);
  s.Color->AddRGBPoint(0, 0, 0, 0);
  s.Color->AddRGBPoint(80, 0.9, 0.3, 0.1);
  s.Color->AddRGBPoint(160, 0.2, 0.9, 0.3);
  s.Color->AddRGBPoint(254, 1, 1, 1);
  s.Opacity->AddPoint(0, 0);
  s.Opacity->AddPoint(120, 0.02);
  s.Opacity->AddPoint(130, 0.9); // a sharp step between two samples of 16 voxels
  s.Opacity->AddPoint(140, 0.02);
  s.Opacity->AddPoint(254, 0.05);
  vtkCamera* cam = s.Renderer->GetActiveCamera();
  cam->ParallelProjectionOn();
  cam->SetFocalPoint(0, 0, 0);
  cam->SetPosition(-200, 0, 0);
  cam->SetViewUp(0, 0, 1);
  cam->SetParallelScale(2);
  auto render = [&](bool pre, double sd) {
    vtkNew<vtkHybridVolumeRayCastMapper> m;
    m->SetInputData(ramp);
    m->SetPreIntegration(pre);
    m->SetSampleDistance(sd);
    return s.Render(m);
  };
  const std::vector<float> fine = render(false, 0.25);
  const std::vector<float> pre = render(true, 16.0);
  const std::vector<float> point = render(false, 16.0);
  std::cout << "ramp: pre-integrated at 16 voxels rmse " << RMSE(fine, pre)
            << ", point sampled " << RMSE(fine, point) << " (against a quarter voxel)\n";
  Check(Coverage(fine) > 0.5, "the ramp is visible");
  Check(RMSE(fine, pre) < 0.01, "pre-integration at 16 voxels matches fine sampling");
  Check(RMSE(fine, point) > 3.0 * RMSE(fine, pre), "point sampling at 16 voxels does not");
  return 0;
}

// The reconstruction filter: the composite pass's image is the separable (w, 1 - 2w, w) filter
// of the unfiltered one (computed here on the CPU, edges clamped), it is composed in only when
// its weight is positive, AUTOMATIC follows the sample distance in voxels, other blend modes are
// never filtered, and at a coarse jittered sample distance it brings the image closer to a fine
// one.
std::vector<float> Filtered(const std::vector<float>& img, int w, int h, double weight)
{
  const double k[3] = { weight, 1.0 - 2.0 * weight, weight };
  std::vector<float> out(img.size(), 0.0f);
  for (int y = 0; y < h; ++y)
  {
    for (int x = 0; x < w; ++x)
    {
      for (int c = 0; c < 4; ++c)
      {
        double sum = 0.0;
        for (int dy = -1; dy <= 1; ++dy)
        {
          for (int dx = -1; dx <= 1; ++dx)
          {
            const int xx = std::min(std::max(x + dx, 0), w - 1);
            const int yy = std::min(std::max(y + dy, 0), h - 1);
            sum += k[dx + 1] * k[dy + 1] * img[4 * (static_cast<size_t>(yy) * w + xx) + c];
          }
        }
        out[4 * (static_cast<size_t>(y) * w + x) + c] = static_cast<float>(sum);
      }
    }
  }
  return out;
}

int ReconstructionFilter()
{
  Case c;
  if (!c.Init(Blob(), 0.0, 1.3, 0.9, 64))
    return 125;
  vtkHybridVolumeRayCastMapper* m = c.Hybrid;
  m->SetVerifyPrediction(false);
  const int n = 64;
  auto weightOf = [&]() { return StatisticNumber(m, "reconstruction_filter_weight"); };
  auto composed = [&]() {
    return m->GetShaderSource(vtkHybridVolumeRayCastMapper::COMPOSITE_PASS).find(
             "#define HYBRID_FILTER") != std::string::npos;
  };
  Check(m->GetReconstructionFilter() == vtkHybridVolumeRayCastMapper::RECONSTRUCTION_FILTER_OFF,
    "OFF by default");
  m->SetSampleDistance(10.0);
  c.S.Render(m);
  Check(weightOf() == 0.0 && !composed() && RanPass(m->GetFrameStatisticsJSON(), "direct"),
    "by default no filter, even at 10 voxels");
  m->SetReconstructionFilterToAutomatic();
  // Automatic: no filter at half a voxel (the direct path stays), 1/6 at 4, 0.25 at 10.
  m->SetSampleDistance(0.5);
  c.S.Render(m);
  Check(weightOf() == 0.0 && RanPass(m->GetFrameStatisticsJSON(), "direct"),
    "automatic at 0.5 voxel: no filter, tiles blended straight into the window");
  m->SetSampleDistance(4.0);
  c.S.Render(m);
  Check(std::fabs(weightOf() - 1.0 / 6.0) < 1e-9 && composed() &&
      RanPass(m->GetFrameStatisticsJSON(), "composite"),
    "automatic at 4 voxels: weight 1/6 (" + std::to_string(weightOf()) + "), composed in");
  m->SetSampleDistance(10.0);
  c.S.Render(m);
  Check(std::fabs(weightOf() - 0.25) < 1e-9, "automatic at 10 voxels: weight 0.25");
  Check(std::fabs(m->ComputeReconstructionFilterWeight(std::nan("")) - 0.0) < 1e-12 &&
      std::fabs(m->ComputeReconstructionFilterWeight(2.0)) < 1e-12 &&
      std::fabs(m->ComputeReconstructionFilterWeight(3.0) - 0.25 / 3.0) < 1e-12,
    "automatic: no filter up to two voxels or for a non-finite distance, 1/12 at 3");

  // The filter jitters the rays' first samples, also without UseJittering.
  auto jittered = [&]() {
    return m->GetShaderSource(vtkHybridVolumeRayCastMapper::SLAB_PASS).find(
             "#define HYBRID_JITTER") != std::string::npos;
  };
  Check(!m->GetUseJittering() && jittered(), "filtered frames are jittered");

  // Fixed weight against the CPU's filter of the unfiltered image (the same jittered samples),
  // holes included.
  m->SetSampleDistance(3.0);
  m->SetSlabSteps(4);
  m->SetReconstructionFilterToOff();
  c.S.Render(m);
  Check(!jittered(), "unfiltered frames are not jittered unless UseJittering");
  m->UseJitteringOn();
  const std::vector<float> off = c.S.Render(m);
  Check(weightOf() == 0.0 && !composed(), "off: weight 0, no filter code");
  m->SetReconstructionFilterToFixed();
  m->SetReconstructionFilterWeight(0.25);
  const std::vector<float> on = c.S.Render(m);
  const std::vector<float> expected = Filtered(off, n, n, 0.25);
  std::cout << "fixed 0.25: max |gpu - cpu filter| " << MaxAbs(on, expected) << ", rmse to unfiltered "
            << RMSE(on, off) << "\n";
  Check(weightOf() == 0.25 && composed() && RanPass(m->GetFrameStatisticsJSON(), "hole_filling"),
    "fixed: weight 0.25, composed in, with a hole pass");
  Check(MaxAbs(on, expected) < 2.5 / 255.0, "the filtered image is the filter of the unfiltered one");
  Check(RMSE(on, off) > 1e-3, "the filter changed the image");
  m->SetReconstructionFilterWeight(1.0);
  Check(std::fabs(m->GetReconstructionFilterWeight() - 1.0 / 3.0) < 1e-12, "the weight is clamped to 1/3");

  m->UseJitteringOff();
  // Closer to the exact image at a coarse distance, on a volume with detail finer than the
  // step along every ray (a ball of waves two voxels long); unfiltered with and without
  // jittering, which alone does not help.
  const int waves = 48;
  auto ball = MakeVolume(waves, waves, waves, [&](double x, double y, double z) {
    const double r = std::sqrt(x * x + y * y + z * z);
    const double voxels = 0.5 * (waves - 1) * (x + y + z);
    return r < 0.9 ? 0.5 + 0.5 * std::sin(3.1 * voxels) : 0.0;
  });
  ball->SetOrigin(-(waves - 1) / 2.0, -(waves - 1) / 2.0, -(waves - 1) / 2.0);
  m->SetInputData(ball);
  c.S.Opacity->RemoveAllPoints();
  c.S.Opacity->AddPoint(0.0, 0.0);
  c.S.Opacity->AddPoint(1.0, 0.15);
  m->SetSlabSteps(128);
  m->SetReconstructionFilterToOff();
  m->SetSampleDistance(0.25);
  const std::vector<float> fine = c.S.Render(m);
  m->SetSampleDistance(8.0);
  const std::vector<float> coarse = c.S.Render(m);
  m->UseJitteringOn();
  const std::vector<float> coarseJittered = c.S.Render(m);
  m->UseJitteringOff();
  m->SetReconstructionFilterToAutomatic();
  const std::vector<float> coarseFiltered = c.S.Render(m);
  const double unfiltered = std::min(RMSE(coarse, fine), RMSE(coarseJittered, fine));
  std::cout << "8 voxels: rmse to 0.25 voxel " << RMSE(coarse, fine) << " unfiltered, "
            << RMSE(coarseJittered, fine) << " unfiltered jittered, " << RMSE(coarseFiltered, fine)
            << " filtered (automatic)\n";
  Check(RMSE(coarseFiltered, fine) < 0.8 * unfiltered,
    "the automatic filter lowers the coarse image's error by a fifth or more");

  // Other blend modes are not filtered.
  m->SetBlendModeToMaximumIntensity();
  m->SetReconstructionFilterToFixed();
  c.S.Render(m);
  Check(weightOf() == 0.0 && !composed() && m->GetLastError().empty(), "MIP: never filtered");
  return 0;
}

// AutoAdjustImageSampleDistances: the ray grid follows the render time VTK allots to the
// volume (the render window's DesiredUpdateRate): a ray per pixel for a still render, fewer
// rays while an interactor would be turning the volume, a ray per pixel again after it.
int AutoImageSampleDistance()
{
  Case c;
  if (!c.Init(Blob(), 0.0, 1.3, 0.9, 64))
    return 125;
  vtkHybridVolumeRayCastMapper* m = c.Hybrid;
  m->SetVerifyPrediction(false);
  auto number = [&](const char* key) { return StatisticNumber(m, key); };
  Check(!m->GetAutoAdjustImageSampleDistances() && m->GetMinimumImageSampleDistance() == 1.0 &&
      m->GetMaximumImageSampleDistance() == 10.0,
    "off by default, distances 1 to 10");
  m->SetMaximumImageSampleDistance(100.0);
  Check(m->GetMaximumImageSampleDistance() == 32.0, "the maximum is clamped to 32");
  m->SetMaximumImageSampleDistance(4.0);
  m->AutoAdjustImageSampleDistancesOn();
  c.S.Window->SetDesiredUpdateRate(0.0001); // VTK's still rate: 10^4 s allotted
  std::vector<float> img;
  for (int i = 0; i < 4; ++i)
  {
    img = c.S.Render(m);
  }
  Check(number("ray_width") == 64 && number("image_sample_distance") == 1.0 && Coverage(img) > 0.05,
    "still render: a ray per pixel, not blank");
  // 10^6 frames a second: a microsecond allotted, which no frame fits. Once the first frame's
  // cost has come back (timer queries, a frame or two late), the grid is the coarsest.
  c.S.Window->SetDesiredUpdateRate(1e6);
  bool coarse = false;
  for (int i = 0; i < 8 && !coarse; ++i)
  {
    img = c.S.Render(m);
    coarse = number("image_sample_distance") == 4.0;
  }
  Check(coarse && number("ray_width") == 16 && number("ray_height") == 16,
    "a microsecond allotted: the coarsest grid, 16x16 rays (" +
      std::to_string(number("ray_width")) + ")");
  Check(AllFinite(img) && Coverage(img) > 0.05 && m->GetLastError().empty(),
    "the coarse frame is rendered, not blank");
  Check(m->GetImageSampleDistance() == 1.0, "ImageSampleDistance itself is untouched");
  c.S.Window->SetDesiredUpdateRate(0.0001);
  img = c.S.Render(m);
  Check(number("ray_width") == 64 && number("image_sample_distance") == 1.0,
    "the interaction ends: the next frame has a ray per pixel again");
  m->AutoAdjustImageSampleDistancesOff();
  c.S.Window->SetDesiredUpdateRate(1e6);
  for (int i = 0; i < 4; ++i)
  {
    img = c.S.Render(m);
  }
  Check(number("ray_width") == 64 && number("image_sample_distance") == 1.0,
    "off: ImageSampleDistance (1), whatever the allotted time");
  return 0;
}

// ImageSampleDistance: rays on a coarser grid than the pixels, each pixel the bilinear
// interpolation of the four rays around its centre. A W x H frame at d = 2 casts exactly the
// rays of a W/2 x H/2 frame of the same camera (the same NDC ray centres), so its image is the
// CPU's bilinear upsampling of that frame's image (edges clamped, premultiplied colour).
std::vector<float> Upsampled(const std::vector<float>& img, int w, int h, int W, int H)
{
  std::vector<float> out(static_cast<size_t>(W) * H * 4, 0.0f);
  auto at = [&](int x, int y, int c) {
    x = std::min(std::max(x, 0), w - 1);
    y = std::min(std::max(y, 0), h - 1);
    return static_cast<double>(img[4 * (static_cast<size_t>(y) * w + x) + c]);
  };
  for (int Y = 0; Y < H; ++Y)
  {
    const double ry = (Y + 0.5) * h / H - 0.5;
    const int y0 = static_cast<int>(std::floor(ry));
    const double ty = ry - y0;
    for (int X = 0; X < W; ++X)
    {
      const double rx = (X + 0.5) * w / W - 0.5;
      const int x0 = static_cast<int>(std::floor(rx));
      const double tx = rx - x0;
      for (int c = 0; c < 4; ++c)
      {
        const double lo = at(x0, y0, c) * (1 - tx) + at(x0 + 1, y0, c) * tx;
        const double hi = at(x0, y0 + 1, c) * (1 - tx) + at(x0 + 1, y0 + 1, c) * tx;
        out[4 * (static_cast<size_t>(Y) * W + X) + c] = static_cast<float>(lo * (1 - ty) + hi * ty);
      }
    }
  }
  return out;
}

int ImageSampleDistance()
{
  Case c;
  if (!c.Init(Blob(), 0.0, 1.3, 0.9, 64))
    return 125;
  vtkHybridVolumeRayCastMapper* m = c.Hybrid;
  m->SetVerifyPrediction(false);
  auto number = [&](const char* key) { return StatisticNumber(m, key); };
  auto upsampling = [&]() {
    return m->GetShaderSource(vtkHybridVolumeRayCastMapper::COMPOSITE_PASS).find(
             "#define HYBRID_UPSAMPLE") != std::string::npos &&
      m->GetFrameStatisticsJSON().find("\"image_upsampling\"") != std::string::npos;
  };
  Check(m->GetImageSampleDistance() == 1.0, "1 by default");
  m->SetImageSampleDistance(0.5);
  Check(m->GetImageSampleDistance() == 1.0, "clamped to 1 from below");
  m->SetImageSampleDistance(100.0);
  Check(m->GetImageSampleDistance() == 32.0, "clamped to 32 from above");
  m->SetImageSampleDistance(1.0);
  const std::vector<float> full = c.S.Render(m);
  Check(number("ray_width") == 64 && number("ray_height") == 64 &&
      RanPass(m->GetFrameStatisticsJSON(), "direct"),
    "d = 1: a ray per pixel, tiles blended straight into the window");

  // One pass and with a hole pass (N = 4), composite and MIP, and with the reconstruction
  // filter (its 3x3 neighbourhood taken on the ray grid): the 64x64 frame at d = 2 against the
  // upsampled 32x32 frame.
  struct Variant
  {
    const char* Name;
    int Steps;
    int Blend;
    bool Filter;
  };
  const Variant variants[] = { { "one pass", 128, vtkVolumeMapper::COMPOSITE_BLEND, false },
    { "hole pass", 4, vtkVolumeMapper::COMPOSITE_BLEND, false },
    { "MIP", 128, vtkVolumeMapper::MAXIMUM_INTENSITY_BLEND, false },
    { "reconstruction filter", 128, vtkVolumeMapper::COMPOSITE_BLEND, true } };
  m->SetSampleDistance(2.0);
  for (const Variant& v : variants)
  {
    m->SetSlabSteps(v.Steps);
    m->SetBlendMode(v.Blend);
    m->SetReconstructionFilter(v.Filter ? vtkHybridVolumeRayCastMapper::RECONSTRUCTION_FILTER_FIXED
                                        : vtkHybridVolumeRayCastMapper::RECONSTRUCTION_FILTER_OFF);
    m->SetImageSampleDistance(1.0);
    c.S.Window->SetSize(32, 32);
    const std::vector<float> small = c.S.Render(m);
    c.S.Window->SetSize(64, 64);
    m->SetImageSampleDistance(2.0);
    const std::vector<float> big = c.S.Render(m);
    const std::vector<float> expected = Upsampled(small, 32, 32, 64, 64);
    const std::string what = std::string(v.Name) + ", d = 2";
    std::cout << what << ": max |gpu - cpu upsampling| " << MaxAbs(big, expected) << ", coverage "
              << Coverage(big) << "\n";
    Check(m->GetLastError().empty() && AllFinite(big) && Coverage(big) > 0.05,
      what + ": rendered, not blank");
    Check(number("ray_width") == 32 && number("ray_height") == 32 && upsampling() &&
        RanPass(m->GetFrameStatisticsJSON(), "composite"),
      what + ": a 32x32 ray grid, upsampled in the composite pass");
    if (v.Steps <= 4)
    {
      Check(RanPass(m->GetFrameStatisticsJSON(), "hole_filling"), what + ": hole filling ran");
    }
    Check(MaxAbs(big, expected) < 2.5 / 255.0, what + ": the upsampled image of the ray grid");
  }
  m->SetBlendModeToComposite();
  m->SetReconstructionFilterToOff();
  m->SetSlabSteps(128);

  // A one-pass frame (the split at N off, as the governor leaves it on a software rasterizer)
  // has its tiles write their final colours into the state, and the composite pass
  // interpolates (one linear-filtered fetch) or filters those: the same images.
  m->AdaptiveStagesOn();
  // A resolved one-pass frame; with trim 0 or 1, one that trimmed its spans or not (the
  // governor explores that; trimmed spans take other sample positions, and with jitter other
  // samples).
  auto resolvedFrame = [&](int trim = -1) {
    return RenderUntil(c.S, m, 24, [&](const std::string& j) {
      return j.find("\"resolved_state\"") != std::string::npos &&
        (trim < 0 || (StageRan(j, "span_trimming") == 1) == (trim == 1));
    });
  };
  m->SetImageSampleDistance(1.0);
  c.S.Window->SetSize(32, 32);
  const std::vector<float> small = c.S.Render(m);
  c.S.Window->SetSize(64, 64);
  m->SetImageSampleDistance(2.0);
  const std::vector<float> resolved = resolvedFrame();
  Check(!resolved.empty() && RanPass(m->GetFrameStatisticsJSON(), "composite") &&
      !RanPass(m->GetFrameStatisticsJSON(), "hole_filling"),
    "one pass at d = 2: resolved into the state, composited");
  Check(!resolved.empty() && MaxAbs(resolved, Upsampled(small, 32, 32, 64, 64)) < 2.5 / 255.0,
    "one pass at d = 2: the upsampled image of the ray grid (max |d| " +
      std::to_string(resolved.empty() ? -1.0 : MaxAbs(resolved, Upsampled(small, 32, 32, 64, 64))) +
      ")");
  m->SetImageSampleDistance(1.0);
  m->UseJitteringOn(); // the filter jitters; the unfiltered reference must take the same samples
  const std::vector<float> unfiltered = c.S.Render(m);
  const int unfilteredTrim = StageRan(m->GetFrameStatisticsJSON(), "span_trimming") == 1 ? 1 : 0;
  m->SetReconstructionFilterToFixed();
  m->SetReconstructionFilterWeight(0.25);
  const std::vector<float> filtered = resolvedFrame(unfilteredTrim);
  Check(!filtered.empty() && MaxAbs(filtered, Filtered(unfiltered, 64, 64, 0.25)) < 2.5 / 255.0,
    "one pass, filtered: the filter of the unfiltered image");
  m->UseJitteringOff();
  m->SetReconstructionFilterToOff();
  m->AdaptiveStagesOff();

  // Grids that do not divide the viewport: ceil(W / d) x ceil(H / d) rays.
  c.S.Window->SetSize(63, 47);
  m->SetImageSampleDistance(2.0);
  std::vector<float> odd = c.S.Render(m);
  Check(number("ray_width") == 32 && number("ray_height") == 24 && AllFinite(odd) &&
      Coverage(odd) > 0.05,
    "63x47 at d = 2: a 32x24 ray grid, rendered");
  m->SetImageSampleDistance(2.5);
  odd = c.S.Render(m);
  Check(number("ray_width") == 26 && number("ray_height") == 19 && AllFinite(odd) &&
      Coverage(odd) > 0.05,
    "63x47 at d = 2.5: a 26x19 ray grid, rendered");

  // Opaque geometry in front: each ray is clipped at the depth of the pixel under its centre;
  // away from the silhouette the image is the full-resolution one.
  c.S.Window->SetSize(64, 64);
  vtkSmartPointer<vtkActor> actor = OpaqueSphere();
  c.S.Renderer->AddActor(actor);
  m->SetImageSampleDistance(1.0);
  const std::vector<float> geometry1 = c.S.Render(m);
  m->SetImageSampleDistance(2.0);
  const std::vector<float> geometry2 = c.S.Render(m);
  c.S.Renderer->RemoveActor(actor);
  const std::vector<float> none2 = c.S.Render(m);
  std::cout << "opaque geometry: rmse d = 2 against d = 1 " << RMSE(geometry2, geometry1)
            << ", without geometry " << RMSE(none2, full) << "\n";
  Check(m->GetLastError().empty() && RMSE(geometry2, geometry1) < 0.03 &&
      RMSE(geometry2, geometry1) > 0.0,
    "opaque geometry at d = 2: close to d = 1");
  Check(RMSE(geometry2, none2) > 0.02, "the geometry is in the picture");
  return 0;
}

// A frame composited on the CPU (vtkHybridCPUCompositor) is the frame of the GPU's slab pass:
// the same rays, steps and arithmetic, whatever the scalar type, interpolation, cropping,
// clipping, opaque geometry or jitter; frames it does not apply to keep the slab pass.
int CPUCompositing()
{
  Case c;
  if (!c.Init(Blob(), 0.0, 1.3, 0.9, 64))
    return 125;
  vtkHybridVolumeRayCastMapper* m = c.Hybrid;
  m->SetVerifyPrediction(false);
  Check(m->GetCPUCompositing() == vtkHybridVolumeRayCastMapper::CPU_COMPOSITING_AUTOMATIC,
    "automatic by default");
  m->SetCPUCompositing(7);
  Check(m->GetCPUCompositing() == vtkHybridVolumeRayCastMapper::CPU_COMPOSITING_ALWAYS,
    "clamped to the modes");
  // One-pass frames: the governor's start (no split at N), explorations aside.
  m->AdaptiveStagesOn();
  m->SetSampleDistance(1.5);
  m->SetImageSampleDistance(2.0);
  // Whether the frame trimmed its spans (the governor explores that too; trimmed spans take
  // other sample positions).
  auto trimmed = [&]() { return StageRan(m->GetFrameStatisticsJSON(), "span_trimming") == 1; };
  // A frame that ran the wanted pass (the governor may explore a split for a few frames) and,
  // with trim 0 or 1, trimmed its spans or not.
  auto frameWith = [&](const char* pass, int trim = -1) {
    return RenderUntil(c.S, m, 24, [&](const std::string& j) {
      return RanPass(j, pass) && (trim < 0 || trimmed() == (trim == 1));
    });
  };
  auto stageReason = [&]() { return StageReason(m->GetFrameStatisticsJSON(), "cpu_compositing"); };
  auto compare = [&](const std::string& what) {
    m->SetCPUCompositingToOff();
    const std::vector<float> gpu = frameWith("slab");
    const int trim = trimmed() ? 1 : 0;
    m->SetCPUCompositingToAlways();
    const std::vector<float> cpu = frameWith("cpu_compositing", trim);
    const double samples = StatisticNumber(m, "cpu_samples");
    const std::string reason = stageReason();
    const double d = gpu.empty() || cpu.empty() ? 1.0 : MaxAbs(gpu, cpu);
    std::cout << what << ": max |cpu - gpu| " << d << ", rmse "
              << (gpu.empty() || cpu.empty() ? -1.0 : RMSE(gpu, cpu)) << ", coverage "
              << (cpu.empty() ? 0.0 : Coverage(cpu)) << ", cpu samples " << samples << "\n";
    Check(!gpu.empty() && !cpu.empty() && m->GetLastError().empty(),
      what + ": frames with the slab pass and with CPU compositing");
    Check(!cpu.empty() && AllFinite(cpu) && Coverage(cpu) > 0.05, what + ": not blank");
    Check(samples > 0.0 && reason == "always_on", what + ": the statistics say so");
    // (Read from the window's 8-bit channels: equal up to a rounding of one unit.)
    Check(d < 1.5 / 255.0, what + ": the GPU's image");
    return cpu;
  };
  const std::vector<float> linear = compare("float scalars, linear");
  const int linearTrim = trimmed() ? 1 : 0;
  c.S.Property->SetInterpolationTypeToNearest();
  compare("float scalars, nearest");
  c.S.Property->SetInterpolationTypeToLinear();
  // 8- and 16-bit scalars go to the CPU's bricked copy as integers; odd sizes end bricks early.
  for (int type : { VTK_UNSIGNED_CHAR, VTK_SHORT })
  {
    auto img = MakeVolume(41, 37, 23, [](double x, double y, double z) {
      const double r = std::sqrt(x * x + y * y + z * z);
      return r < 0.9 ? 200.0 * (1.0 - r) * (1.0 + 0.3 * std::sin(5.0 * x)) : 0.0;
    }, type);
    img->SetOrigin(-20, -18, -11);
    m->SetInputData(img);
    const std::string name = type == VTK_UNSIGNED_CHAR ? "8-bit" : "16-bit";
    compare(name + " scalars, 41x37x23, linear");
    c.S.Property->SetInterpolationTypeToNearest();
    compare(name + " scalars, 41x37x23, nearest");
    c.S.Property->SetInterpolationTypeToLinear();
  }
  m->SetInputData(c.Gpu->GetInput());
  m->CroppingOn();
  m->SetCroppingRegionPlanes(-20, 5, -20, 20, -3, 20);
  m->SetCroppingRegionFlagsToSubVolume();
  compare("cropping");
  m->CroppingOff();
  vtkNew<vtkPlane> plane;
  plane->SetOrigin(0, 0, 0);
  plane->SetNormal(1, 0.3, 0.2);
  vtkNew<vtkPlaneCollection> planes;
  planes->AddItem(plane);
  m->SetClippingPlanes(planes);
  compare("clipping plane");
  m->RemoveAllClippingPlanes();
  vtkSmartPointer<vtkActor> actor = OpaqueSphere();
  c.S.Renderer->AddActor(actor);
  compare("opaque geometry");
  c.S.Renderer->RemoveActor(actor);
  m->UseJitteringOn();
  compare("jittered");
  m->UseJitteringOff();
  // With the reconstruction filter at a ray per pixel.
  m->SetImageSampleDistance(1.0);
  m->SetReconstructionFilterToFixed();
  compare("reconstruction filter, a ray per pixel");
  m->SetReconstructionFilterToOff();
  m->SetImageSampleDistance(2.0);
  const std::vector<float> again = frameWith("cpu_compositing", linearTrim);
  Check(!again.empty() && MaxAbs(again, linear) == 0.0, "the same frame again: the same image");

  // Where it does not apply: a ray per pixel without the filter (no composite pass), shading,
  // MIP; and CPU_COMPOSITING_OFF.
  m->SetImageSampleDistance(1.0);
  c.S.Render(m);
  Check(!RanPass(m->GetFrameStatisticsJSON(), "cpu_compositing") && stageReason() == "does_not_apply",
    "a ray per pixel: does not apply");
  m->SetImageSampleDistance(2.0);
  c.S.Property->ShadeOn();
  c.S.Render(m);
  Check(!RanPass(m->GetFrameStatisticsJSON(), "cpu_compositing") && stageReason() == "does_not_apply",
    "shading: does not apply");
  c.S.Property->ShadeOff();
  m->SetBlendModeToMaximumIntensity();
  c.S.Render(m);
  Check(!RanPass(m->GetFrameStatisticsJSON(), "cpu_compositing") && stageReason() == "does_not_apply",
    "MIP: does not apply");
  m->SetBlendModeToComposite();
  m->SetCPUCompositingToOff();
  bool never = true;
  for (int k = 0; k < 8; ++k)
  {
    c.S.Render(m);
    never = never && !RanPass(m->GetFrameStatisticsJSON(), "cpu_compositing");
  }
  Check(never && stageReason() == "does_not_apply", "off: never");
  return 0;
}

// The stage governor's starting arms follow the GL renderer (each is measured later): on a
// software rasterizer span trimming starts off and CPU compositing on, on a GPU the reverse;
// on a software rasterizer the stages that overlap CPU and GPU work are left out.
int InitialChoices()
{
  Case c;
  if (!c.Init(Blob(), 0.0, 1.3, 0.9, 64))
    return 125;
  vtkHybridVolumeRayCastMapper* m = c.Hybrid;
  m->SetVerifyPrediction(false);
  m->AdaptiveStagesOn();
  c.S.Render(m);
  const char* gl = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
  const bool software = vtkHybridRayCastPasses::IsSoftwareRenderer(gl ? gl : "");
  std::cout << "GL renderer " << (gl ? gl : "(none)") << (software ? ": software\n" : "\n");
  auto ran = [&](const char* stage) { return StageRan(m->GetFrameStatisticsJSON(), stage); };
  auto reason = [&](const char* stage) { return StageReason(m->GetFrameStatisticsJSON(), stage); };
  const int trim = ran("span_trimming");
  Check(trim >= 0, "a ray per pixel: span trimming applies");
  Check(trim == 1, "half a voxel a step: span trimming starts on");
  Check(reason("span_trimming") == "not_measured", "before any measurement the reason says so");
  {
    // Coarse steps: on a software rasterizer trimming's DDA costs more than the steps it saves.
    Case coarse;
    coarse.SampleDistance = 4.0;
    if (!coarse.Init(Blob(), 0.0, 1.3, 0.9, 64))
      return 125;
    coarse.Hybrid->SetVerifyPrediction(false);
    coarse.Hybrid->AdaptiveStagesOn();
    coarse.S.Render(coarse.Hybrid);
    Check(StageRan(coarse.Hybrid->GetFrameStatisticsJSON(), "span_trimming") == (software ? 0 : 1),
      "4 voxels a step: span trimming starts off on a software rasterizer, on elsewhere");
  }
  // The first frame compiles its shaders (the governor ignores its cost); the same frame again
  // compiles none.
  Check(StatisticNumber(m, "shaders_compiled") >= 1, "the first frame compiled its shaders");
  c.S.Render(m);
  Check(StatisticNumber(m, "shaders_compiled") == 0, "the same frame again compiles none");
  // Back to a variant compiled before (the passes drop slab programs of other features, the
  // context keeps them): nothing new is compiled.
  c.S.Property->ShadeOn();
  c.S.Render(m);
  Check(StatisticNumber(m, "shaders_compiled") >= 1, "shading: a new variant");
  c.S.Property->ShadeOff();
  c.S.Render(m);
  Check(StatisticNumber(m, "shaders_compiled") == 0, "a variant compiled before is not counted again");
  m->SetImageSampleDistance(2.0);
  c.S.Render(m);
  const int cpu = ran("cpu_compositing");
  Check(cpu >= 0, "a ray every 2 pixels: CPU compositing applies");
  Check(cpu == (software ? 1 : 0), "CPU compositing starts on on a software rasterizer, off elsewhere");
  // The overlap stages (the split at N, with it hole prediction, and tiling) are left out on a
  // software rasterizer, never explored; elsewhere the governor measures them.
  m->SetImageSampleDistance(1.0);
  m->SetTileSize(16);
  bool leftOut = true, neverRan = true;
  for (int k = 0; k < 30; ++k)
  {
    c.S.Render(m);
    for (const char* stage : { "tiling", "slab_split" })
    {
      leftOut = leftOut && reason(stage) == "software_rasterizer";
      neverRan = neverRan && ran(stage) == 0;
    }
    neverRan = neverRan && !RanPass(m->GetFrameStatisticsJSON(), "hole_filling") &&
      !RanPass(m->GetFrameStatisticsJSON(), "hole_prediction");
  }
  if (software)
  {
    Check(leftOut && neverRan, "software rasterizer: split, prediction and tiling left out");
  }
  else
  {
    Check(reason("tiling") != "software_rasterizer" && reason("slab_split") != "software_rasterizer",
      "GPU: split and tiling measured");
  }
  return 0;
}

int main(int argc, char* argv[])
{
  const std::string which = argc > 1 ? argv[1] : "composite";
  int rc = 0;
  if (which == "composite") rc = Composite(false);
  else if (which == "nearest") rc = Composite(true);
  else if (which == "points") rc = Composite(false, true);
  else if (which == "windows") rc = Windows();
  else if (which == "pending-gl-error") rc = PendingGLError();
  else if (which == "limits") rc = Limits();
  else if (which == "shader-source") rc = ShaderSource();
  else if (which == "preintegration") rc = PreIntegration();
  else if (which == "reconstruction-filter") rc = ReconstructionFilter();
  else if (which == "image-sample-distance") rc = ImageSampleDistance();
  else if (which == "auto-image-sample-distance") rc = AutoImageSampleDistance();
  else if (which == "cpu-compositing") rc = CPUCompositing();
  else if (which == "initial-choices") rc = InitialChoices();
  else if (which == "mip") rc = Blend(vtkVolumeMapper::MAXIMUM_INTENSITY_BLEND, "mip");
  else if (which == "minip") rc = Blend(vtkVolumeMapper::MINIMUM_INTENSITY_BLEND, "minip");
  // Average IP depends on the sample count (VTK averages opacity-weighted samples); the hybrid
  // mapper's steps are L / ceil(L / d) <= d, so a slightly looser bound.
  else if (which == "average") rc = Blend(vtkVolumeMapper::AVERAGE_INTENSITY_BLEND, "average", 0.02);
  else if (which == "additive") rc = Blend(vtkVolumeMapper::ADDITIVE_BLEND, "additive");
  else if (which == "shading") rc = Shading(false);
  else if (which == "gradient-opacity") rc = Shading(true);
  else if (which == "scalar-types") rc = ScalarTypes();
  else if (which == "parallel") rc = Projection(true, false);
  else if (which == "inside") rc = Projection(false, true);
  else if (which == "cropping") rc = CropClip(true);
  else if (which == "clipping") rc = CropClip(false);
  else if (which == "geometry") rc = Geometry();
  else if (which == "transforms") rc = Transforms();
  else if (which == "multi-resize") rc = MultiAndResize();
  else if (which == "extremes") rc = Extremes();
  else if (which == "bad-input") rc = BadInput();
  else if (which == "balance") rc = Balance();
  else if (which == "prediction-nonmonotonic") rc = PredictionNonMonotonic();
  else if (which == "nearest-boundaries") rc = NearestBoundaries();
  else
  {
    std::cerr << "unknown case " << which << "\n";
    return 2;
  }
  if (rc == 125)
    return 125;
  std::cout << (Failures ? "FAILED" : "passed") << " (" << Failures << " failures)\n";
  return Failures ? 1 : rc;
}
