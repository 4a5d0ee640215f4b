// Tests of vtkHybridReferenceIntegrator against closed-form solutions.
//
// Usage: TestHybridReferenceIntegrator <case>, case in TransferFunctions, ConstantBox,
// ConstantBoxOblique, Ramp, TwoLayers, Convergence, Stiff, Blend, Camera, Timing, all.
//
// The exact values are computed here independently of the integrator: pinhole rays built
// from the camera's position / focal point / view up / view angle (not from its matrices),
// chords by a slab test in the box frame obtained with vtkTransform, optical depths in closed
// form (integral of -ln(1 - a0 - k s)), emission by integration by parts.

#include "vtkHybridReferenceIntegrator.h"

#include "vtkCamera.h"
#include "vtkColorTransferFunction.h"
#include "vtkDataArray.h"
#include "vtkDoubleArray.h"
#include "vtkGPUVolumeRayCastMapper.h"
#include "vtkFloatArray.h"
#include "vtkImageData.h"
#include "vtkMath.h"
#include "vtkMatrix3x3.h"
#include "vtkMatrix4x4.h"
#include "vtkNew.h"
#include "vtkPiecewiseFunction.h"
#include "vtkPointData.h"
#include "vtkRenderer.h"
#include "vtkSMPTools.h"
#include "vtkSmartPointer.h"
#include "vtkTransform.h"
#include "vtkUnsignedShortArray.h"
#include "vtkVolume.h"
#include "vtkVolumeMapper.h"
#include "vtkVolumeProperty.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <functional>
#include <limits>
#include <random>
#include <string>
#include <vector>

namespace
{
int Failures = 0;

void Check(bool ok, const std::string& what)
{
  if (!ok)
  {
    ++Failures;
    std::printf("FAIL: %s\n", what.c_str());
  }
}

using V3 = std::array<double, 3>;
V3 Add(const V3& a, const V3& b)
{
  return { a[0] + b[0], a[1] + b[1], a[2] + b[2] };
}
V3 Sub(const V3& a, const V3& b)
{
  return { a[0] - b[0], a[1] - b[1], a[2] - b[2] };
}
V3 Mul(const V3& a, double s)
{
  return { a[0] * s, a[1] * s, a[2] * s };
}
double Dot(const V3& a, const V3& b)
{
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}
V3 Cross(const V3& a, const V3& b)
{
  return { a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0] };
}
V3 Normalize(const V3& a)
{
  return Mul(a, 1.0 / std::sqrt(Dot(a, a)));
}

//------------------------------------------------------------------------------
vtkSmartPointer<vtkImageData> MakeVolume(const int dims[3], const double spacing[3],
  const double origin[3], const std::function<double(int, int, int)>& f)
{
  auto img = vtkSmartPointer<vtkImageData>::New();
  img->SetDimensions(dims[0], dims[1], dims[2]);
  img->SetSpacing(spacing[0], spacing[1], spacing[2]);
  img->SetOrigin(origin[0], origin[1], origin[2]);
  vtkNew<vtkDoubleArray> a;
  a->SetName("s");
  a->SetNumberOfTuples(static_cast<vtkIdType>(dims[0]) * dims[1] * dims[2]);
  vtkIdType n = 0;
  for (int k = 0; k < dims[2]; ++k)
  {
    for (int j = 0; j < dims[1]; ++j)
    {
      for (int i = 0; i < dims[0]; ++i)
      {
        a->SetValue(n++, f(i, j, k));
      }
    }
  }
  img->GetPointData()->SetScalars(a);
  return img;
}

struct TF
{
  std::vector<std::array<double, 2>> Opacity;
  std::vector<std::array<double, 4>> Color;
};

vtkSmartPointer<vtkVolumeProperty> MakeProperty(const TF& tf, double unit, bool nearest)
{
  auto prop = vtkSmartPointer<vtkVolumeProperty>::New();
  vtkNew<vtkPiecewiseFunction> o;
  for (const auto& p : tf.Opacity)
  {
    o->AddPoint(p[0], p[1]);
  }
  vtkNew<vtkColorTransferFunction> c;
  for (const auto& p : tf.Color)
  {
    c->AddRGBPoint(p[0], p[1], p[2], p[3]);
  }
  prop->SetScalarOpacity(o);
  prop->SetColor(c);
  prop->SetScalarOpacityUnitDistance(unit);
  prop->SetInterpolationType(nearest ? VTK_NEAREST_INTERPOLATION : VTK_LINEAR_INTERPOLATION);
  return prop;
}

//------------------------------------------------------------------------------
// Independent pinhole / parallel ray of pixel (i, j), j = 0 at the bottom.
struct Ray
{
  V3 O;
  V3 D;
  double TMin;
  double TMax;
};

Ray PixelRay(vtkCamera* cam, int w, int h, int i, int j)
{
  V3 pos, focal, up;
  cam->GetPosition(pos.data());
  cam->GetFocalPoint(focal.data());
  cam->GetViewUp(up.data());
  const V3 f = Normalize(Sub(focal, pos));
  const V3 r = Normalize(Cross(f, up));
  const V3 u = Cross(r, f);
  const double x = 2.0 * (i + 0.5) / w - 1.0;
  const double y = 2.0 * (j + 0.5) / h - 1.0;
  const double aspect = static_cast<double>(w) / h;
  double range[2];
  cam->GetClippingRange(range);
  Ray ray;
  if (cam->GetParallelProjection())
  {
    const double s = cam->GetParallelScale();
    ray.O = Add(pos, Add(Mul(r, x * s * aspect), Mul(u, y * s)));
    ray.D = f;
    ray.TMin = range[0];
    ray.TMax = range[1];
  }
  else
  {
    const double th = std::tan(vtkMath::RadiansFromDegrees(cam->GetViewAngle()) / 2.0);
    ray.O = pos;
    ray.D = Normalize(Add(f, Add(Mul(r, x * th * aspect), Mul(u, y * th))));
    ray.TMin = range[0] / Dot(ray.D, f);
    ray.TMax = range[1] / Dot(ray.D, f);
  }
  return ray;
}

// The ray in the frame of a box: toBox maps world points to box coordinates (affine, so
// the world parameter t is kept). Returns the chord [t0, t1] in [TMin, TMax] (false: none).
bool Chord(const Ray& ray, vtkTransform* toBox, const V3& lo, const V3& hi, double& t0,
  double& t1, V3* boxO = nullptr, V3* boxD = nullptr)
{
  V3 o, d;
  toBox->TransformPoint(ray.O.data(), o.data());
  toBox->TransformVector(ray.D.data(), d.data());
  t0 = ray.TMin;
  t1 = ray.TMax;
  for (int a = 0; a < 3; ++a)
  {
    if (d[a] != 0.0)
    {
      double ta = (lo[a] - o[a]) / d[a], tb = (hi[a] - o[a]) / d[a];
      if (ta > tb)
      {
        std::swap(ta, tb);
      }
      t0 = std::max(t0, ta);
      t1 = std::min(t1, tb);
    }
    else if (o[a] < lo[a] || o[a] > hi[a])
    {
      return false;
    }
  }
  if (boxO)
  {
    *boxO = o;
    *boxD = d;
  }
  return t1 > t0;
}

vtkSmartPointer<vtkTransform> IdentityTransform()
{
  return vtkSmartPointer<vtkTransform>::New();
}

//------------------------------------------------------------------------------
struct Image
{
  int W = 0, H = 0;
  std::vector<double> RGBA;
  std::vector<double> Error;
  const double* Pixel(int i, int j) const { return &this->RGBA[4 * (j * this->W + i)]; }
};

bool Render(vtkHybridReferenceIntegrator* ri, Image& out)
{
  ri->SetOutputScalarTypeToDouble();
  if (!ri->Render())
  {
    return false;
  }
  vtkImageData* img = ri->GetOutput();
  int dims[3];
  img->GetDimensions(dims);
  out.W = dims[0];
  out.H = dims[1];
  vtkDataArray* a = img->GetPointData()->GetScalars();
  vtkDataArray* e = ri->GetErrorImage()->GetPointData()->GetScalars();
  const vtkIdType n = a->GetNumberOfTuples();
  out.RGBA.resize(4 * n);
  out.Error.resize(n);
  for (vtkIdType p = 0; p < n; ++p)
  {
    a->GetTuple(p, &out.RGBA[4 * p]);
    out.Error[p] = e->GetTuple1(p);
  }
  return true;
}

vtkSmartPointer<vtkHybridReferenceIntegrator> MakeIntegrator(
  vtkImageData* img, vtkVolumeProperty* prop, vtkCamera* cam, int w, int h)
{
  auto ri = vtkSmartPointer<vtkHybridReferenceIntegrator>::New();
  ri->SetInputData(img);
  ri->SetVolumeProperty(prop);
  ri->SetCamera(cam);
  ri->SetSize(w, h);
  return ri;
}

vtkSmartPointer<vtkCamera> MakeCamera(const V3& pos, const V3& focal, const V3& up,
  double angle = 30.0, double nearPlane = 0.01, double farPlane = 1000.0)
{
  auto cam = vtkSmartPointer<vtkCamera>::New();
  cam->SetPosition(pos.data());
  cam->SetFocalPoint(focal.data());
  cam->SetViewUp(up.data());
  cam->SetViewAngle(angle);
  cam->SetClippingRange(nearPlane, farPlane);
  return cam;
}

// Compare an image with exact(i, j, rgba) (returns false for pixels to skip).
double MaxError(const Image& img, const std::function<bool(int, int, double*)>& exact,
  int* compared = nullptr)
{
  double worst = 0.0;
  int count = 0;
  for (int j = 0; j < img.H; ++j)
  {
    for (int i = 0; i < img.W; ++i)
    {
      double ex[4];
      if (!exact(i, j, ex))
      {
        continue;
      }
      ++count;
      const double* px = img.Pixel(i, j);
      for (int c = 0; c < 4; ++c)
      {
        if (!std::isfinite(px[c]))
        {
          worst = std::numeric_limits<double>::infinity();
        }
        worst = std::max(worst, std::fabs(px[c] - ex[c]));
      }
    }
  }
  if (compared)
  {
    *compared = count;
  }
  return worst;
}

//------------------------------------------------------------------------------
// Piecewise-linear opacity a(s) (clamped outside its nodes), its closed-form
// G(s) = integral_{s_first}^{s} -ln(1 - a(z)) dz, and a piecewise-linear color.
struct LinearTF
{
  std::vector<double> X, A;
  std::vector<double> CX;
  std::vector<V3> C;

  double Opacity(double s) const
  {
    if (s <= X.front())
      return A.front();
    if (s >= X.back())
      return A.back();
    size_t k = std::upper_bound(X.begin(), X.end(), s) - X.begin();
    const double w = (s - X[k - 1]) / (X[k] - X[k - 1]);
    return (1 - w) * A[k - 1] + w * A[k];
  }
  V3 Color(double s) const
  {
    if (s <= CX.front())
      return C.front();
    if (s >= CX.back())
      return C.back();
    size_t k = std::upper_bound(CX.begin(), CX.end(), s) - CX.begin();
    const double w = (s - CX[k - 1]) / (CX[k] - CX[k - 1]);
    return Add(Mul(C[k - 1], 1 - w), Mul(C[k], w));
  }
  V3 ColorSlope(double s) const // dc/ds
  {
    if (s <= CX.front() || s >= CX.back())
      return { 0, 0, 0 };
    size_t k = std::upper_bound(CX.begin(), CX.end(), s) - CX.begin();
    return Mul(Sub(C[k], C[k - 1]), 1.0 / (CX[k] - CX[k - 1]));
  }
  // integral of -ln(B) over one linear piece B(z) = B0 + m (z - z0), from z0 to z1.
  static double PieceIntegral(double b0, double b1, double z0, double z1)
  {
    auto f = [](double b) { return b > 0.0 ? b * std::log(b) - b : 0.0; };
    if (std::fabs(b1 - b0) < 1e-14 * (std::fabs(b0) + 1e-300))
    {
      return -std::log(b0) * (z1 - z0);
    }
    const double m = (b1 - b0) / (z1 - z0);
    return -(f(b1) - f(b0)) / m;
  }
  // Signed integral from sa to sb of -ln(1 - a).
  double G(double sa, double sb) const
  {
    if (sb < sa)
      return -G(sb, sa);
    std::vector<double> cuts = { sa };
    for (double x : X)
      if (x > sa && x < sb)
        cuts.push_back(x);
    cuts.push_back(sb);
    double sum = 0.0;
    for (size_t q = 0; q + 1 < cuts.size(); ++q)
    {
      sum += PieceIntegral(1.0 - Opacity(cuts[q]), 1.0 - Opacity(cuts[q + 1]), cuts[q], cuts[q + 1]);
    }
    return sum;
  }
  TF ToTF() const
  {
    TF tf;
    for (size_t i = 0; i < X.size(); ++i)
      tf.Opacity.push_back({ X[i], A[i] });
    for (size_t i = 0; i < CX.size(); ++i)
      tf.Color.push_back({ CX[i], C[i][0], C[i][1], C[i][2] });
    return tf;
  }
};

// Gauss-Legendre 8 points on [a, b].
double Gauss8(const std::function<double(double)>& f, double a, double b)
{
  static const double x[4] = { 0.1834346424956498, 0.5255324099163290, 0.7966664774136267,
    0.9602898564975363 };
  static const double w[4] = { 0.3626837833783620, 0.3137066458778873, 0.2223810344533745,
    0.1012285362903763 };
  const double m = 0.5 * (a + b), r = 0.5 * (b - a);
  double s = 0.0;
  for (int i = 0; i < 4; ++i)
  {
    s += w[i] * (f(m - r * x[i]) + f(m + r * x[i]));
  }
  return s * r;
}

// Exact composite for a ray where s(t) = s0 + g (t - t0), t in [t0, t1], unit distance u,
// background bg: A(t) = 1 - exp(-tau(t)) in closed form; C = c(t1) A(t1) - int A c' dt.
void ExactLinearRay(const LinearTF& tf, double s0, double g, double t0, double t1, double u,
  const V3& bg, double out[4])
{
  const double len = t1 - t0;
  auto tau = [&](double t) {
    const double dt = t - t0;
    if (std::fabs(g) * len < 1e-13)
      return -std::log(1.0 - tf.Opacity(s0)) * dt / u;
    return tf.G(s0, s0 + g * dt) / (g * u);
  };
  const double A1 = -std::expm1(-tau(t1));
  const V3 c1 = tf.Color(s0 + g * len);
  // int_{t0}^{t1} A(t) c'(t) dt with c'(t) = dc/ds g, split at color nodes.
  std::vector<double> cuts = { t0 };
  if (std::fabs(g) * len >= 1e-13)
  {
    for (double x : tf.CX)
    {
      const double t = t0 + (x - s0) / g;
      if (t > t0 && t < t1)
        cuts.push_back(t);
    }
    for (double x : tf.X)
    {
      const double t = t0 + (x - s0) / g;
      if (t > t0 && t < t1)
        cuts.push_back(t);
    }
  }
  cuts.push_back(t1);
  std::sort(cuts.begin(), cuts.end());
  double corr[3] = { 0, 0, 0 };
  for (size_t q = 0; q + 1 < cuts.size(); ++q)
  {
    const double a = cuts[q], b = cuts[q + 1];
    if (b <= a)
      continue;
    const V3 slope = Mul(tf.ColorSlope(s0 + g * (0.5 * (a + b) - t0)), g);
    if (slope[0] == 0 && slope[1] == 0 && slope[2] == 0)
      continue;
    const int panels = 64;
    for (int p = 0; p < panels; ++p)
    {
      const double pa = a + (b - a) * p / panels, pb = a + (b - a) * (p + 1) / panels;
      const double iA = Gauss8([&](double t) { return -std::expm1(-tau(t)); }, pa, pb);
      for (int c = 0; c < 3; ++c)
        corr[c] += iA * slope[c];
    }
  }
  for (int c = 0; c < 3; ++c)
  {
    out[c] = c1[c] * A1 - corr[c] + (1.0 - A1) * bg[c];
  }
  out[3] = A1;
}

//==============================================================================
int TestTransferFunctions()
{
  // A 2x2x2 constant volume seen along z through its center with a parallel camera: chord
  // 1 = unit distance, so A = a(s) and RGB = c(s) a(s) exactly.
  const int dims[3] = { 2, 2, 2 };
  const double sp[3] = { 1, 1, 1 }, org[3] = { 0, 0, 0 };
  auto cam = MakeCamera({ 0.5, 0.5, 10 }, { 0.5, 0.5, 0 }, { 0, 1, 0 });
  cam->ParallelProjectionOn();
  cam->SetParallelScale(0.25);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> uni(-0.5, 1.5);
  double worst = 0.0;
  int count = 0;
  for (int variant = 0; variant < 6; ++variant)
  {
    vtkNew<vtkPiecewiseFunction> o;
    vtkNew<vtkColorTransferFunction> c;
    vtkNew<vtkPiecewiseFunction> gray;
    o->AddPoint(0.0, 0.1, 0.5, 0.0);
    o->AddPoint(0.3, 0.7, variant >= 1 ? 0.3 : 0.5, variant >= 2 ? 0.4 : 0.0);
    o->AddPoint(0.6, 0.2, 0.5, variant >= 3 ? 1.0 : 0.0);
    o->AddPoint(0.8, 1.0, 0.5, 0.0);
    o->AddPoint(1.0, 0.5);
    o->SetClamping(variant % 2 == 0);
    c->AddRGBPoint(0.0, 1, 0, 0, 0.5, 0.0);
    c->AddRGBPoint(0.4, 0, 1, 0.5, variant >= 2 ? 0.7 : 0.5, variant >= 2 ? 0.6 : 0.0);
    c->AddRGBPoint(1.0, 0.2, 0.3, 1);
    c->SetClamping(variant != 1);
    if (variant == 4)
    {
      c->SetColorSpaceToHSV(); // evaluated through GetColor()
    }
    gray->AddPoint(0.0, 0.2);
    gray->AddPoint(0.5, 0.9, 0.4, 0.2);
    gray->AddPoint(1.0, 0.4);
    vtkNew<vtkVolumeProperty> prop;
    prop->SetScalarOpacity(o);
    if (variant == 5)
    {
      prop->SetColor(gray);
    }
    else
    {
      prop->SetColor(c);
    }
    prop->SetScalarOpacityUnitDistance(1.0);
    std::vector<double> values = { 0.0, 0.3, 0.6, 0.8, 1.0, 0.15, 0.42, 0.75, -0.2, 1.3 };
    for (int r = 0; r < 40; ++r)
    {
      values.push_back(uni(rng));
    }
    for (double s : values)
    {
      auto img = MakeVolume(dims, sp, org, [s](int, int, int) { return s; });
      auto ri = MakeIntegrator(img, prop, cam, 1, 1);
      Image out;
      Check(Render(ri, out), "TransferFunctions: render");
      double a = std::min(std::max(o->GetValue(s), 0.0), 1.0);
      double rgb[3];
      if (variant == 5)
      {
        rgb[0] = rgb[1] = rgb[2] = gray->GetValue(s);
      }
      else
      {
        c->GetColor(s, rgb);
      }
      const double* px = out.Pixel(0, 0);
      double e = std::fabs(px[3] - a);
      for (int k = 0; k < 3; ++k)
      {
        e = std::max(e, std::fabs(px[k] - rgb[k] * a));
      }
      if (e > 1e-12)
      {
        std::printf("  variant %d s=%.17g: got (%g %g %g %g) expected (%g %g %g %g)\n", variant, s,
          px[0], px[1], px[2], px[3], rgb[0] * a, rgb[1] * a, rgb[2] * a, a);
      }
      worst = std::max(worst, e);
      ++count;
    }
  }
  std::printf("TransferFunctions: %d evaluations vs GetValue/GetColor, max |error| = %.3g\n", count,
    worst);
  Check(worst < 1e-12, "TransferFunctions: analytic evaluation matches VTK");
  return 0;
}

//==============================================================================
// Constant medium: C = c (1 - exp(-sigma L)) + exp(-sigma L) bg.
void ConstantExact(double L, double a, double u, const V3& c, const V3& bg, double out[4])
{
  const double A = (a >= 1.0) ? (L > 0 ? 1.0 : 0.0) : -std::expm1(std::log1p(-a) * L / u);
  for (int k = 0; k < 3; ++k)
  {
    out[k] = c[k] * A + (1.0 - A) * bg[k];
  }
  out[3] = A;
}

int TestConstantBox()
{
  const int dims[3] = { 17, 13, 9 };
  const double sp[3] = { 0.5, 0.75, 1.25 }, org[3] = { -3, 2, 1 };
  const V3 lo = { -3, 2, 1 }, hi = { -3 + 16 * 0.5, 2 + 12 * 0.75, 1 + 8 * 1.25 };
  const double a = 0.4, u = 1.7;
  const V3 col = { 0.9, 0.6, 0.3 }, bg = { 0.1, 0.2, 0.3 };
  TF tf;
  tf.Opacity = { { 0, a }, { 1, a } };
  tf.Color = { { 0, col[0], col[1], col[2] }, { 1, col[0], col[1], col[2] } };
  auto img = MakeVolume(dims, sp, org, [](int, int, int) { return 0.5; });
  auto box = IdentityTransform();
  for (int variant = 0; variant < 4; ++variant)
  {
    const bool nearest = variant & 1;
    const bool parallel = variant & 2;
    auto prop = MakeProperty(tf, u, nearest);
    auto cam = MakeCamera({ 14, -9, 22 }, { 1, 6.5, 6 }, { 0, 0, 1 }, 35.0, 0.5, 200.0);
    if (parallel)
    {
      cam->ParallelProjectionOn();
      cam->SetParallelScale(9.0);
    }
    const int w = 48, h = 40;
    auto ri = MakeIntegrator(img, prop, cam, w, h);
    ri->SetBackground(bg.data());
    Image out;
    Check(Render(ri, out), "ConstantBox: render");
    int n = 0;
    const double err = MaxError(
      out,
      [&](int i, int j, double* ex) {
        const Ray ray = PixelRay(cam, w, h, i, j);
        double t0, t1;
        const double L = Chord(ray, box, lo, hi, t0, t1) ? t1 - t0 : 0.0;
        ConstantExact(L, a, u, col, bg, ex);
        return true;
      },
      &n);
    std::printf("ConstantBox (%s, %s): %d pixels, %lld rays hit, max |error| = %.3g, "
                "max estimated = %.3g, %.2f ms\n",
      nearest ? "nearest" : "linear", parallel ? "parallel" : "perspective", n,
      static_cast<long long>(ri->GetNumberOfRays()), err, ri->GetMaxEstimatedError(),
      ri->GetRenderTimeMs());
    Check(ri->GetNumberOfRays() > w * h / 4, "ConstantBox: the box covers the view");
    Check(err < 1e-10, "ConstantBox: exact chord composite");
  }
  return 0;
}

//==============================================================================
int TestConstantBoxOblique()
{
  // Non-zero extent start, anisotropic spacing, a direction matrix, a rotated + translated
  // volume matrix; and a camera inside the volume (rays start on the near plane).
  auto img = vtkSmartPointer<vtkImageData>::New();
  img->SetExtent(2, 12, -3, 5, 4, 10);
  img->SetSpacing(0.8, 1.1, 0.6);
  img->SetOrigin(1.0, -2.0, 0.5);
  vtkNew<vtkMatrix3x3> dir;
  {
    vtkNew<vtkTransform> r;
    r->RotateWXYZ(25.0, 0.2, 1.0, 0.3);
    for (int i = 0; i < 3; ++i)
      for (int k = 0; k < 3; ++k)
        dir->SetElement(i, k, r->GetMatrix()->GetElement(i, k));
  }
  img->SetDirectionMatrix(dir);
  vtkNew<vtkFloatArray> arr;
  arr->SetNumberOfTuples(11 * 9 * 7);
  arr->Fill(3.0);
  img->GetPointData()->SetScalars(arr);

  vtkNew<vtkTransform> volume;
  volume->Translate(4.0, -1.0, 2.0);
  volume->RotateWXYZ(40.0, 1.0, 2.0, 3.0);
  vtkNew<vtkMatrix4x4> volumeMatrix;
  volumeMatrix->DeepCopy(volume->GetMatrix());

  // world-from-index with vtkTransform: V * T(origin) * R(dir) * S(spacing).
  vtkNew<vtkTransform> indexToWorld;
  indexToWorld->PostMultiply();
  indexToWorld->Identity();
  indexToWorld->Scale(0.8, 1.1, 0.6);
  {
    vtkNew<vtkMatrix4x4> d4;
    for (int i = 0; i < 3; ++i)
      for (int k = 0; k < 3; ++k)
        d4->SetElement(i, k, dir->GetElement(i, k));
    indexToWorld->Concatenate(d4);
  }
  indexToWorld->Translate(1.0, -2.0, 0.5);
  indexToWorld->Concatenate(volumeMatrix);
  auto toIndex = vtkSmartPointer<vtkTransform>::New();
  toIndex->SetMatrix(indexToWorld->GetMatrix());
  toIndex->Inverse();
  const V3 lo = { 2, -3, 4 }, hi = { 12, 5, 10 };

  double center[3] = { 7, 1, 7 }, centerW[3];
  indexToWorld->TransformPoint(center, centerW);
  const double a = 0.25, u = 0.9;
  const V3 col = { 0.3, 0.8, 0.5 }, bg = { 0.0, 0.0, 0.2 };
  TF tf;
  tf.Opacity = { { 0, a }, { 10, a } };
  tf.Color = { { 0, col[0], col[1], col[2] }, { 10, col[0], col[1], col[2] } };
  auto prop = MakeProperty(tf, u, false);
  for (int variant = 0; variant < 2; ++variant)
  {
    vtkSmartPointer<vtkCamera> cam;
    if (variant == 0)
    {
      cam = MakeCamera({ centerW[0] + 20, centerW[1] - 25, centerW[2] + 12 },
        { centerW[0], centerW[1], centerW[2] }, { 0, 0, 1 }, 30.0, 1.0, 300.0);
    }
    else
    {
      // Inside: position at the box center, looking along a skew direction.
      cam = MakeCamera({ centerW[0], centerW[1], centerW[2] },
        { centerW[0] + 1, centerW[1] + 0.3, centerW[2] - 0.2 }, { 0, 0, 1 }, 60.0, 0.7, 300.0);
    }
    const int w = 40, h = 36;
    auto ri = MakeIntegrator(img, prop, cam, w, h);
    ri->SetVolumeMatrix(volumeMatrix);
    ri->SetBackground(bg.data());
    Image out;
    Check(Render(ri, out), "ConstantBoxOblique: render");
    const double err = MaxError(out, [&](int i, int j, double* ex) {
      const Ray ray = PixelRay(cam, w, h, i, j);
      double t0, t1;
      const double L = Chord(ray, toIndex, lo, hi, t0, t1) ? t1 - t0 : 0.0;
      ConstantExact(L, a, u, col, bg, ex);
      return true;
    });
    std::printf("ConstantBoxOblique (%s): rays hit %lld / %d, max |error| = %.3g\n",
      variant ? "camera inside" : "outside", static_cast<long long>(ri->GetNumberOfRays()), w * h,
      err);
    Check(err < 1e-10, "ConstantBoxOblique: exact chord composite");
    if (variant == 1)
    {
      Check(ri->GetNumberOfRays() == w * h, "ConstantBoxOblique: inside, every ray hits");
    }
  }
  return 0;
}

//==============================================================================
// Field s = x (world), opacity and color piecewise linear in s.
struct RampScene
{
  int Dims[3] = { 21, 6, 5 };
  double Spacing[3] = { 1.0, 1.0, 1.0 };
  double U = 2.0;
  LinearTF TFs;
  V3 Bg = { 0.05, 0.1, 0.15 };
  vtkSmartPointer<vtkImageData> Image;
  vtkSmartPointer<vtkCamera> Camera;
  V3 Lo, Hi;

  void Build()
  {
    const double org[3] = { 0, 0, 0 };
    const double sx = this->Spacing[0];
    this->Image = MakeVolume(this->Dims, this->Spacing, org, [sx](int i, int, int) { return i * sx; });
    this->Lo = { 0, 0, 0 };
    this->Hi = { (Dims[0] - 1) * Spacing[0], (Dims[1] - 1) * Spacing[1], (Dims[2] - 1) * Spacing[2] };
    this->Camera = MakeCamera({ 28, -14, 9 }, { 10, 2.5, 2 }, { 0, 0, 1 }, 28.0, 0.1, 500.0);
  }

  bool Exact(int w, int h, int i, int j, double ex[4]) const
  {
    const Ray ray = PixelRay(this->Camera, w, h, i, j);
    double t0, t1;
    auto box = IdentityTransform();
    if (!Chord(ray, box, this->Lo, this->Hi, t0, t1))
    {
      ex[0] = Bg[0];
      ex[1] = Bg[1];
      ex[2] = Bg[2];
      ex[3] = 0.0;
      return true;
    }
    const double s0 = ray.O[0] + t0 * ray.D[0];
    ExactLinearRay(this->TFs, s0, ray.D[0], t0, t1, this->U, this->Bg, ex);
    return true;
  }
};

int TestRamp()
{
  struct Variant
  {
    const char* Name;
    LinearTF TFs;
  };
  std::vector<Variant> variants;
  {
    LinearTF t;
    t.X = { 0, 20 };
    t.A = { 0.05, 0.6 };
    t.CX = { 0, 20 };
    t.C = { { 0.7, 0.7, 0.7 }, { 0.7, 0.7, 0.7 } };
    variants.push_back({ "linear opacity, constant color", t });
    t.C = { { 1.0, 0.2, 0.0 }, { 0.0, 0.4, 1.0 } };
    variants.push_back({ "linear opacity, linear color", t });
    t.X = { 0, 7, 20 };
    t.A = { 0.0, 0.5, 1.0 };
    t.CX = { 0, 12, 20 };
    t.C = { { 1.0, 1.0, 0.0 }, { 0.0, 1.0, 1.0 }, { 1.0, 0.0, 1.0 } };
    variants.push_back({ "opacity reaching 1 at the far face (log singularity)", t });
    t.X = { 0, 10, 20 };
    t.A = { 0.2, 1.0, 0.3 };
    variants.push_back({ "opacity touching 1 inside (integrable singularity)", t });
  }
  const double tol = 1e-6;
  for (const Variant& v : variants)
  {
    RampScene scene;
    scene.TFs = v.TFs;
    scene.Build();
    auto prop = MakeProperty(v.TFs.ToTF(), scene.U, false);
    const int w = 40, h = 30;
    auto ri = MakeIntegrator(scene.Image, prop, scene.Camera, w, h);
    ri->SetBackground(scene.Bg.data());
    ri->SetTolerance(tol);
    Image out;
    Check(Render(ri, out), "Ramp: render");
    const double err =
      MaxError(out, [&](int i, int j, double* ex) { return scene.Exact(w, h, i, j, ex); });
    std::printf("Ramp (%s): tolerance %.0e, max |error| = %.3g, max estimated = %.3g, "
                "%lld evaluations, %lld unconverged, %.1f ms\n",
      v.Name, tol, err, ri->GetMaxEstimatedError(), static_cast<long long>(ri->GetNumberOfEvaluations()),
      static_cast<long long>(ri->GetNumberOfUnconvergedRays()), ri->GetRenderTimeMs());
    Check(err <= tol, std::string("Ramp: within tolerance: ") + v.Name);
    Check(ri->GetMaxEstimatedError() <= tol, std::string("Ramp: estimate within tolerance: ") + v.Name);
    Check(ri->GetNumberOfRays() > 0, "Ramp: rays hit");
  }
  return 0;
}

//==============================================================================
int TestTwoLayers()
{
  // Nearest interpolation: value 0 for i <= 7, 1 for i >= 8, boundary at x = 7.5.
  const int dims[3] = { 16, 7, 6 };
  const double sp[3] = { 1, 1, 1 }, org[3] = { 0, 0, 0 };
  auto img = MakeVolume(dims, sp, org, [](int i, int, int) { return i <= 7 ? 0.0 : 1.0; });
  const double a1 = 0.3, a2 = 0.8, u = 1.5;
  const V3 c1 = { 1.0, 0.1, 0.1 }, c2 = { 0.1, 0.2, 1.0 }, bg = { 0.2, 0.2, 0.2 };
  TF tf;
  tf.Opacity = { { 0, a1 }, { 1, a2 } };
  tf.Color = { { 0, c1[0], c1[1], c1[2] }, { 1, c2[0], c2[1], c2[2] } };
  auto prop = MakeProperty(tf, u, true);
  const V3 lo = { 0, 0, 0 }, hi = { 15, 6, 5 };
  for (int side = 0; side < 2; ++side)
  {
    auto cam = side == 0 ? MakeCamera({ -12, -10, 8 }, { 7.5, 3, 2.5 }, { 0, 0, 1 })
                         : MakeCamera({ 30, 14, -6 }, { 7.5, 3, 2.5 }, { 0, 0, 1 });
    const int w = 36, h = 30;
    auto ri = MakeIntegrator(img, prop, cam, w, h);
    ri->SetBackground(bg.data());
    Image out;
    Check(Render(ri, out), "TwoLayers: render");
    auto box = IdentityTransform();
    const double err = MaxError(out, [&](int i, int j, double* ex) {
      const Ray ray = PixelRay(cam, w, h, i, j);
      double t0, t1;
      if (!Chord(ray, box, lo, hi, t0, t1))
      {
        ConstantExact(0, a1, u, c1, bg, ex);
        return true;
      }
      // Split at x = 7.5.
      double tm = (ray.D[0] != 0) ? (7.5 - ray.O[0]) / ray.D[0] : -1.0;
      const double xa = ray.O[0] + ray.D[0] * t0;
      double L1, L2; // in traversal order: first, second
      V3 cf, cb;
      double af, ab;
      const bool startLow = xa < 7.5 || (xa == 7.5 && ray.D[0] < 0);
      if (tm > t0 && tm < t1)
      {
        L1 = tm - t0;
        L2 = t1 - tm;
      }
      else
      {
        L1 = t1 - t0;
        L2 = 0.0;
      }
      if (startLow)
      {
        cf = c1, af = a1, cb = c2, ab = a2;
      }
      else
      {
        cf = c2, af = a2, cb = c1, ab = a1;
      }
      const double A1 = -std::expm1(std::log1p(-af) * L1 / u);
      const double A2 = -std::expm1(std::log1p(-ab) * L2 / u);
      for (int k = 0; k < 3; ++k)
      {
        ex[k] = cf[k] * A1 + (1 - A1) * (cb[k] * A2 + (1 - A2) * bg[k]);
      }
      ex[3] = 1 - (1 - A1) * (1 - A2);
      return true;
    });
    std::printf("TwoLayers (view %d): max |error| = %.3g\n", side, err);
    Check(err < 1e-10, "TwoLayers: exact front-to-back composition");
  }
  return 0;
}

//==============================================================================
void SelfConvergence()
{
  // Self-convergence where refinement matters: a smooth field through a narrow opacity peak
  // and a step to a = 1; each tolerance must hold against a 1e-11 solution.
  const int n = 24;
  const int dims[3] = { n, n, n };
  const double sp[3] = { 1, 1, 1 }, org[3] = { 0, 0, 0 };
  auto img = MakeVolume(dims, sp, org, [n](int i, int j, int k) {
    const double x = (i - n / 2.0) / n, y = (j - n / 2.0) / n, z = (k - n / 2.0) / n;
    return 1000.0 * std::exp(-(x * x + 1.5 * y * y + 0.7 * z * z) / 0.05) +
      100.0 * std::sin(7 * x + 3 * z);
  });
  TF tf;
  tf.Opacity = { { -200, 0 }, { 290, 0 }, { 300, 0.97 }, { 310, 0 }, { 700, 0.0 },
    { 710, 1.0 }, { 1200, 1.0 } };
  tf.Color = { { -200, 0, 0, 1 }, { 300, 1, 0.5, 0 }, { 700, 0, 1, 0 }, { 1200, 1, 1, 1 } };
  auto prop = MakeProperty(tf, 0.5, false);
  auto cam = MakeCamera({ 40, -25, 30 }, { 11.5, 11.5, 11.5 }, { 0, 0, 1 }, 30.0, 0.5, 500.0);
  const int w = 24, h = 24;
  auto ri = MakeIntegrator(img, prop, cam, w, h);
  ri->SetBackground(0.3, 0.3, 0.3);
  ri->SetTolerance(1e-11);
  Image ref;
  Check(Render(ri, ref), "Convergence: self reference");
  std::printf("  self-convergence (narrow peak + step to a = 1), reference at 1e-11: %lld "
              "evaluations, max estimated %.2e\n",
    static_cast<long long>(ri->GetNumberOfEvaluations()), ri->GetMaxEstimatedError());
  for (double tol : { 1e-2, 1e-3, 1e-4, 1e-6, 1e-8 })
  {
    ri->SetTolerance(tol);
    Image out;
    Check(Render(ri, out), "Convergence: self render");
    double err = 0.0;
    for (size_t q = 0; q < out.RGBA.size(); ++q)
    {
      err = std::max(err, std::fabs(out.RGBA[q] - ref.RGBA[q]));
    }
    std::printf("  tolerance %.0e: max |error| = %.3e, max estimated = %.3e, %lld evaluations\n",
      tol, err, ri->GetMaxEstimatedError(), static_cast<long long>(ri->GetNumberOfEvaluations()));
    Check(err <= tol, "Convergence: self-convergence within tolerance");
    Check(ri->GetMaxEstimatedError() <= tol, "Convergence: self estimate within tolerance");
  }
}

int TestConvergence()
{
  RampScene scene;
  scene.TFs.X = { 0, 20 };
  scene.TFs.A = { 0.05, 0.6 };
  scene.TFs.CX = { 0, 20 };
  scene.TFs.C = { { 1.0, 0.2, 0.0 }, { 0.0, 0.4, 1.0 } };
  scene.Build();
  auto prop = MakeProperty(scene.TFs.ToTF(), scene.U, false);
  const int w = 9, h = 7;
  auto ri = MakeIntegrator(scene.Image, prop, scene.Camera, w, h);
  ri->SetBackground(scene.Bg.data());
  std::vector<double> hs, errs;
  const int ci = w / 2, cj = h / 2;
  double exc[4];
  scene.Exact(w, h, ci, cj, exc);
  std::printf("Convergence of fixed-step compositing (center pixel, exact A = %.9f):\n", exc[3]);
  for (int level = 0; level < 7; ++level)
  {
    const double step = 1.0 / (1 << level);
    ri->SetFixedStep(step);
    Image out;
    Check(Render(ri, out), "Convergence: render");
    const double* px = out.Pixel(ci, cj);
    double e = 0.0;
    for (int k = 0; k < 4; ++k)
    {
      e = std::max(e, std::fabs(px[k] - exc[k]));
    }
    const double all =
      MaxError(out, [&](int i, int j, double* ex) { return scene.Exact(w, h, i, j, ex); });
    hs.push_back(step);
    errs.push_back(e);
    if (level == 0)
    {
      std::printf("  h = %-9.6g center error = %.4e  (all pixels: %.4e)\n", step, e, all);
    }
    else
    {
      std::printf("  h = %-9.6g center error = %.4e  (all pixels: %.4e)  observed order %.3f\n",
        step, e, all, std::log2(errs[level - 1] / e));
    }
  }
  // Least-squares slope of log(err) against log(h).
  double mx = 0, my = 0;
  const int n = static_cast<int>(hs.size());
  for (int i = 0; i < n; ++i)
  {
    mx += std::log(hs[i]) / n;
    my += std::log(errs[i]) / n;
  }
  double sxy = 0, sxx = 0;
  for (int i = 0; i < n; ++i)
  {
    sxy += (std::log(hs[i]) - mx) * (std::log(errs[i]) - my);
    sxx += (std::log(hs[i]) - mx) * (std::log(hs[i]) - mx);
  }
  const double order = sxy / sxx;
  std::printf("  fitted order of the discrete (VTK-style) compositing: %.3f (expected ~1)\n", order);
  Check(order > 0.7 && order < 1.4, "Convergence: fixed-step order ~ 1");
  Check(errs.back() < errs.front(), "Convergence: error decreases");

  ri->SetFixedStep(0.0);
  for (double tol : { 1e-3, 1e-5, 1e-7, 1e-9 })
  {
    ri->SetTolerance(tol);
    Image out;
    Check(Render(ri, out), "Convergence: adaptive render");
    const double err =
      MaxError(out, [&](int i, int j, double* ex) { return scene.Exact(w, h, i, j, ex); });
    std::printf("  adaptive, tolerance %.0e: max |error| = %.3e, max estimated = %.3e, "
                "%lld evaluations\n",
      tol, err, ri->GetMaxEstimatedError(), static_cast<long long>(ri->GetNumberOfEvaluations()));
    Check(err <= tol, "Convergence: adaptive within tolerance");
    Check(ri->GetMaxEstimatedError() <= tol, "Convergence: estimate within tolerance");
  }
  SelfConvergence();
  return 0;
}

//==============================================================================
bool AllFinite(const Image& img)
{
  for (double v : img.RGBA)
  {
    if (!std::isfinite(v))
      return false;
  }
  return true;
}

int TestStiff()
{
  const V3 col = { 0.25, 0.5, 0.75 }, bg = { 0.9, 0.9, 0.9 };
  // a = 1 everywhere: C = c, A = 1 exactly, adaptive and fixed-step.
  {
    const int dims[3] = { 6, 6, 6 };
    const double sp[3] = { 1, 1, 1 }, org[3] = { 0, 0, 0 };
    auto img = MakeVolume(dims, sp, org, [](int, int, int) { return 0.5; });
    TF tf;
    tf.Opacity = { { 0, 1.0 }, { 1, 1.0 } };
    tf.Color = { { 0, col[0], col[1], col[2] }, { 1, col[0], col[1], col[2] } };
    auto prop = MakeProperty(tf, 1.0, false);
    auto cam = MakeCamera({ 2.5, 2.5, 20 }, { 2.5, 2.5, 2.5 }, { 0, 1, 0 });
    cam->ParallelProjectionOn();
    cam->SetParallelScale(1.5);
    for (double step : { 0.0, 0.3 })
    {
      auto ri = MakeIntegrator(img, prop, cam, 8, 8);
      ri->SetBackground(bg.data());
      ri->SetFixedStep(step);
      Image out;
      Check(Render(ri, out), "Stiff: a=1 render");
      bool exact = AllFinite(out);
      for (int p = 0; p < 64; ++p)
      {
        exact = exact && out.RGBA[4 * p] == col[0] && out.RGBA[4 * p + 1] == col[1] &&
          out.RGBA[4 * p + 2] == col[2] && out.RGBA[4 * p + 3] == 1.0;
      }
      std::printf("Stiff: a = 1 box (%s): first pixel (%g %g %g %g)%s\n",
        step > 0 ? "fixed step" : "adaptive", out.RGBA[0], out.RGBA[1], out.RGBA[2], out.RGBA[3],
        exact ? " exact" : " NOT exact");
      Check(exact, "Stiff: a = 1 gives C = c, A = 1 exactly");
    }
  }
  // a = 1e-6, u = 1, a path of 1e6 world units (spacing 1e4): A = 1 - (1 - a)^L.
  {
    const int dims[3] = { 3, 3, 101 };
    const double sp[3] = { 1e4, 1e4, 1e4 }, org[3] = { 0, 0, 0 };
    auto img = MakeVolume(dims, sp, org, [](int, int, int) { return 0.5; });
    const double a = 1e-6;
    TF tf;
    tf.Opacity = { { 0, a }, { 1, a } };
    tf.Color = { { 0, col[0], col[1], col[2] }, { 1, col[0], col[1], col[2] } };
    auto prop = MakeProperty(tf, 1.0, false);
    auto cam = MakeCamera({ 1e4, 1e4, 2e6 }, { 1e4, 1e4, 0 }, { 0, 1, 0 }, 30.0, 1.0, 1e7);
    cam->ParallelProjectionOn();
    cam->SetParallelScale(100.0);
    const double L = 1e6;
    const double exactA = -std::expm1(L * std::log1p(-a));
    for (double step : { 0.0, 1.0 })
    {
      auto ri = MakeIntegrator(img, prop, cam, 2, 2);
      ri->SetBackground(bg.data());
      ri->SetFixedStep(step);
      Image out;
      Check(Render(ri, out), "Stiff: tiny opacity render");
      double rel = 0.0;
      for (int p = 0; p < 4; ++p)
      {
        rel = std::max(rel, std::fabs(out.RGBA[4 * p + 3] - exactA) / exactA);
        rel = std::max(rel, std::fabs(out.RGBA[4 * p] - (col[0] * exactA + (1 - exactA) * bg[0])) /
            (col[0] * exactA + (1 - exactA) * bg[0]));
      }
      std::printf("Stiff: a = 1e-6 over L = 1e6 (%s, %lld samples): A = %.15f, exact %.15f, "
                  "relative error %.3g\n",
        step > 0 ? "fixed step 1" : "adaptive", static_cast<long long>(ri->GetNumberOfEvaluations()),
        out.RGBA[3], exactA, rel);
      Check(rel < 1e-9, "Stiff: tiny opacity over a long path, relative error < 1e-9");
    }
  }
  // Huge and tiny spacing: the same constant box scaled by 1e-8 and 1e8.
  for (double scale : { 1e-8, 1e8 })
  {
    const int dims[3] = { 5, 5, 5 };
    const double sp[3] = { scale, scale, scale }, org[3] = { 0, 0, 0 };
    auto img = MakeVolume(dims, sp, org, [](int, int, int) { return 0.5; });
    TF tf;
    tf.Opacity = { { 0, 0.5 }, { 1, 0.5 } };
    tf.Color = { { 0, col[0], col[1], col[2] }, { 1, col[0], col[1], col[2] } };
    auto prop = MakeProperty(tf, 2.0 * scale, false);
    auto cam = MakeCamera({ 2 * scale, 2 * scale, 40 * scale }, { 2 * scale, 2 * scale, 0 },
      { 0, 1, 0 }, 30.0, scale, 100 * scale);
    cam->ParallelProjectionOn();
    cam->SetParallelScale(scale);
    auto ri = MakeIntegrator(img, prop, cam, 3, 3);
    Image out;
    Check(Render(ri, out), "Stiff: scaled render");
    double ex[4];
    ConstantExact(4.0 * scale, 0.5, 2.0 * scale, col, { 0, 0, 0 }, ex);
    const double err = MaxError(out, [&](int, int, double* e) {
      std::copy(ex, ex + 4, e);
      return true;
    });
    std::printf("Stiff: spacing %.0e: max |error| = %.3g\n", scale, err);
    Check(err < 1e-12, "Stiff: huge/tiny spacing exact");
  }
  // NaN / Inf voxels and values near the float limits: finite output in every mode.
  {
    const int dims[3] = { 12, 12, 12 };
    const double sp[3] = { 1, 1, 1 }, org[3] = { 0, 0, 0 };
    std::mt19937 rng(3);
    std::uniform_real_distribution<double> uni(0.0, 1.0);
    auto img = MakeVolume(dims, sp, org, [&](int, int, int) {
      const double r = uni(rng);
      if (r < 0.05)
        return std::numeric_limits<double>::quiet_NaN();
      if (r < 0.08)
        return std::numeric_limits<double>::infinity();
      if (r < 0.11)
        return -std::numeric_limits<double>::infinity();
      if (r < 0.14)
        return 3.0e38;
      return uni(rng);
    });
    TF tf;
    tf.Opacity = { { 0, 0.0 }, { 0.5, 0.9 }, { 1, 1.0 } };
    tf.Color = { { 0, 1, 0, 0 }, { 1, 0, 0, 1 } };
    auto cam = MakeCamera({ 20, -15, 18 }, { 5.5, 5.5, 5.5 }, { 0, 0, 1 });
    bool finite = true;
    for (int nearest = 0; nearest < 2; ++nearest)
    {
      auto prop = MakeProperty(tf, 1.0, nearest != 0);
      for (int mode : { vtkVolumeMapper::COMPOSITE_BLEND, vtkVolumeMapper::MAXIMUM_INTENSITY_BLEND,
             vtkVolumeMapper::MINIMUM_INTENSITY_BLEND, vtkVolumeMapper::AVERAGE_INTENSITY_BLEND,
             vtkVolumeMapper::ADDITIVE_BLEND })
      {
        for (double step : { 0.0, 0.37 })
        {
          auto ri = MakeIntegrator(img, prop, cam, 16, 16);
          ri->SetBlendMode(mode);
          ri->SetFixedStep(step);
          Image out;
          Check(Render(ri, out), "Stiff: NaN volume render");
          finite = finite && AllFinite(out);
          for (double e : out.Error)
          {
            finite = finite && std::isfinite(e);
          }
        }
      }
    }
    std::printf("Stiff: NaN/Inf/3e38 voxels, 5 blend modes x 2 interpolations x 2 methods: %s\n",
      finite ? "finite output" : "NON-FINITE output");
    Check(finite, "Stiff: NaN voxels give finite output");
    // All-NaN volume: the background.
    auto nan = MakeVolume(dims, sp, org, [](int, int, int) { return std::nan(""); });
    auto ri = MakeIntegrator(nan, MakeProperty(tf, 1.0, false), cam, 8, 8);
    ri->SetBackground(0.3, 0.4, 0.5);
    Image out;
    Check(Render(ri, out), "Stiff: all-NaN render");
    bool bgOnly = true;
    for (int p = 0; p < 64; ++p)
    {
      bgOnly = bgOnly && out.RGBA[4 * p] == 0.3 && out.RGBA[4 * p + 1] == 0.4 &&
        out.RGBA[4 * p + 2] == 0.5 && out.RGBA[4 * p + 3] == 0.0;
    }
    Check(bgOnly, "Stiff: all-NaN volume shows the background");
  }
  // One-voxel-thick volume and a zero-length (grazing) view: background, no NaN.
  {
    const int dims[3] = { 8, 8, 1 };
    const double sp[3] = { 1, 1, 1 }, org[3] = { 0, 0, 0 };
    auto img = MakeVolume(dims, sp, org, [](int i, int j, int) { return 0.1 * (i + j); });
    TF tf;
    tf.Opacity = { { 0, 0.5 }, { 1, 0.5 } };
    tf.Color = { { 0, 1, 1, 1 }, { 1, 1, 1, 1 } };
    auto cam = MakeCamera({ 3.5, 3.5, 10 }, { 3.5, 3.5, 0 }, { 0, 1, 0 });
    auto ri = MakeIntegrator(img, MakeProperty(tf, 1.0, false), cam, 8, 8);
    Image out;
    Check(Render(ri, out), "Stiff: thin render");
    Check(AllFinite(out) && out.RGBA[3] == 0.0, "Stiff: one-voxel-thick volume is background");
    std::printf("Stiff: 8x8x1 volume: alpha %g (background)\n", out.RGBA[3]);
  }
  return 0;
}

//==============================================================================
int TestBlend()
{
  const V3 bg = { 0.1, 0.2, 0.3 };
  // MIP / MinIP on s = x y (bilinear: trilinear interpolation is exact), s(t) quadratic.
  {
    const int dims[3] = { 9, 9, 5 };
    const double sp[3] = { 1, 1, 1 }, org[3] = { 0, 0, 0 };
    auto img = MakeVolume(dims, sp, org, [](int i, int j, int) { return double(i * j); });
    TF tf;
    tf.Opacity = { { 0, 0.1 }, { 64, 0.9 } };
    tf.Color = { { 0, 0, 0, 1 }, { 64, 1, 0, 0 } };
    auto prop = MakeProperty(tf, 1.0, false);
    auto cam = MakeCamera({ 18, -6, 9 }, { 4, 4, 2 }, { 0, 0, 1 });
    const V3 lo = { 0, 0, 0 }, hi = { 8, 8, 4 };
    auto box = IdentityTransform();
    for (int mode : { vtkVolumeMapper::MAXIMUM_INTENSITY_BLEND,
           vtkVolumeMapper::MINIMUM_INTENSITY_BLEND })
    {
      const bool isMax = mode == vtkVolumeMapper::MAXIMUM_INTENSITY_BLEND;
      const int w = 30, h = 24;
      auto ri = MakeIntegrator(img, prop, cam, w, h);
      ri->SetBackground(bg.data());
      ri->SetBlendMode(mode);
      Image out;
      Check(Render(ri, out), "Blend: MIP render");
      const double err = MaxError(out, [&](int i, int j, double* ex) {
        const Ray ray = PixelRay(cam, w, h, i, j);
        double t0, t1;
        if (!Chord(ray, box, lo, hi, t0, t1))
        {
          ex[0] = bg[0], ex[1] = bg[1], ex[2] = bg[2], ex[3] = 0;
          return true;
        }
        auto sAt = [&](double t) {
          return (ray.O[0] + t * ray.D[0]) * (ray.O[1] + t * ray.D[1]);
        };
        // s(t) = (x0 + dx t)(y0 + dy t): vertex at t* = -(x0 dy + y0 dx) / (2 dx dy).
        double best = sAt(t0);
        auto consider = [&](double t) {
          const double v = sAt(t);
          best = isMax ? std::max(best, v) : std::min(best, v);
        };
        consider(t1);
        if (ray.D[0] * ray.D[1] != 0)
        {
          const double ts = -(ray.O[0] * ray.D[1] + ray.O[1] * ray.D[0]) / (2 * ray.D[0] * ray.D[1]);
          if (ts > t0 && ts < t1)
            consider(ts);
        }
        const double a = prop->GetScalarOpacity()->GetValue(best);
        double rgb[3];
        prop->GetRGBTransferFunction()->GetColor(best, rgb);
        for (int k = 0; k < 3; ++k)
          ex[k] = rgb[k] * a + (1 - a) * bg[k];
        ex[3] = a;
        return true;
      });
      std::printf("Blend %s: max |error| = %.3g\n", isMax ? "MIP" : "MinIP", err);
      Check(err < 1e-10, "Blend: MIP/MinIP exact extreme of the trilinear field");
    }
  }
  // Average and additive on s = x in [0, 20]: sn = s / 20, constant opacity a0.
  {
    const int dims[3] = { 21, 6, 5 };
    const double sp[3] = { 1, 1, 1 }, org[3] = { 0, 0, 0 };
    auto img = MakeVolume(dims, sp, org, [](int i, int, int) { return double(i); });
    const double a0 = 0.02;
    TF tf;
    tf.Opacity = { { 0, a0 }, { 20, a0 } };
    tf.Color = { { 0, 1, 1, 1 }, { 20, 1, 1, 1 } };
    auto prop = MakeProperty(tf, 1.0, false);
    auto cam = MakeCamera({ 28, -14, 9 }, { 10, 2.5, 2 }, { 0, 0, 1 }, 28.0);
    const V3 lo = { 0, 0, 0 }, hi = { 20, 5, 4 };
    auto box = IdentityTransform();
    const int w = 30, h = 20;
    const double range[2] = { 5.0, 15.0 };
    const double sampleDistance = 0.5;
    for (int mode : { vtkVolumeMapper::AVERAGE_INTENSITY_BLEND, vtkVolumeMapper::ADDITIVE_BLEND })
    {
      const bool avg = mode == vtkVolumeMapper::AVERAGE_INTENSITY_BLEND;
      auto ri = MakeIntegrator(img, prop, cam, w, h);
      ri->SetBackground(bg.data());
      ri->SetBlendMode(mode);
      ri->SetTolerance(1e-7);
      ri->SetSampleDistance(sampleDistance);
      if (avg)
      {
        ri->SetAverageIPScalarRange(range[0], range[1]);
      }
      Image out;
      Check(Render(ri, out), "Blend: average/additive render");
      auto exact = [&](int i, int j, double* ex) {
        const Ray ray = PixelRay(cam, w, h, i, j);
        double t0, t1;
        ex[0] = bg[0], ex[1] = bg[1], ex[2] = bg[2], ex[3] = 0;
        if (!Chord(ray, box, lo, hi, t0, t1))
          return true;
        double xa = ray.O[0] + t0 * ray.D[0], xb = ray.O[0] + t1 * ray.D[0];
        double v;
        if (avg)
        {
          // In-range part of [min(xa,xb), max(xa,xb)] and the mean of sn there.
          double p = std::max(std::min(xa, xb), range[0]), q = std::min(std::max(xa, xb), range[1]);
          if (std::fabs(xb - xa) < 1e-12)
          {
            if (xa < range[0] || xa > range[1])
              return true;
            v = a0 * xa / 20.0;
          }
          else
          {
            if (q <= p)
              return true;
            v = a0 * 0.5 * (p + q) / 20.0;
          }
        }
        else
        {
          v = a0 * 0.5 * (xa + xb) / 20.0 * (t1 - t0) / sampleDistance;
        }
        v = std::min(std::max(v, 0.0), 1.0);
        ex[0] = ex[1] = ex[2] = v;
        ex[3] = 1.0;
        return true;
      };
      const double err = MaxError(out, exact);
      std::printf("Blend %s: max |error| = %.3g (max estimated %.3g)\n", avg ? "average" : "additive",
        err, ri->GetMaxEstimatedError());
      Check(err < 1e-7, "Blend: average/additive exact for a linear field");
      // Fixed step approaches the same values (VTK's per-sample sums).
      ri->SetFixedStep(avg ? 0.01 : sampleDistance / 64);
      Check(Render(ri, out), "Blend: fixed-step render");
      if (avg)
      {
        const double ferr = MaxError(out, exact);
        std::printf("Blend average, fixed step 0.01: max |difference to exact| = %.3g\n", ferr);
        Check(ferr < 2e-3, "Blend: fixed-step average converges");
      }
    }
  }
  return 0;
}

//==============================================================================
int TestCamera()
{
  const int dims[3] = { 11, 11, 11 };
  const double sp[3] = { 1, 1, 1 }, org[3] = { 0, 0, 0 };
  auto img = MakeVolume(dims, sp, org, [](int, int, int) { return 1.0; });
  const double a = 0.3, u = 1.0;
  const V3 col = { 1, 1, 1 }, bg = { 0, 0, 0 };
  TF tf;
  tf.Opacity = { { 0, a }, { 2, a } };
  tf.Color = { { 0, 1, 1, 1 }, { 2, 1, 1, 1 } };
  auto prop = MakeProperty(tf, u, false);
  const V3 lo = { 0, 0, 0 }, hi = { 10, 10, 10 };
  auto box = IdentityTransform();
  // Far plane cutting the box: with and without ClipToFarPlane; non-square image.
  auto cam = MakeCamera({ 5, -12, 13 }, { 5, 5, 5 }, { 0, 0, 1 }, 40.0, 5.0, 24.0);
  std::vector<double> alphas[2];
  for (int clip = 0; clip < 2; ++clip)
  {
    const int w = 33, h = 21;
    auto ri = MakeIntegrator(img, prop, cam, w, h);
    ri->SetClipToFarPlane(clip);
    Image out;
    Check(Render(ri, out), "Camera: render");
    const double err = MaxError(out, [&](int i, int j, double* ex) {
      Ray ray = PixelRay(cam, w, h, i, j);
      if (!clip)
        ray.TMax = 1e30;
      double t0, t1;
      const double L = Chord(ray, box, lo, hi, t0, t1) ? t1 - t0 : 0.0;
      ConstantExact(L, a, u, col, bg, ex);
      return true;
    });
    std::printf("Camera: far plane %s, 33x21: max |error| = %.3g\n", clip ? "clipping" : "ignored",
      err);
    Check(err < 1e-10, "Camera: near/far clipping and aspect");
    for (int p = 0; p < w * h; ++p)
    {
      alphas[clip].push_back(out.RGBA[4 * p + 3]);
    }
  }
  int cut = 0;
  for (size_t p = 0; p < alphas[0].size(); ++p)
  {
    cut += alphas[1][p] < alphas[0][p] - 1e-3 ? 1 : 0;
  }
  std::printf("Camera: the far plane shortens %d rays\n", cut);
  Check(cut > 20, "Camera: the far plane cuts the volume in this view");
  // RenderFromVolume pulls the same scene from vtkRenderer / vtkVolume / mapper.
  {
    vtkNew<vtkRenderer> ren;
    ren->SetBackground(0.2, 0.1, 0.0);
    ren->SetActiveCamera(cam);
    vtkNew<vtkGPUVolumeRayCastMapper> mapper;
    mapper->SetInputData(img);
    mapper->SetBlendModeToAdditive();
    mapper->SetSampleDistance(0.25);
    vtkNew<vtkVolume> vol;
    vol->SetMapper(mapper);
    vol->SetProperty(prop);
    vol->SetPosition(0.5, -0.25, 0.0);
    vtkNew<vtkHybridReferenceIntegrator> r1;
    r1->SetOutputScalarTypeToDouble();
    Check(r1->RenderFromVolume(ren, vol, 20, 16) == 1, "Camera: RenderFromVolume");
    auto r2 = MakeIntegrator(img, prop, cam, 20, 16);
    r2->SetVolumeMatrix(vol->GetMatrix());
    r2->SetBackground(0.2, 0.1, 0.0);
    r2->SetBlendMode(vtkVolumeMapper::ADDITIVE_BLEND);
    r2->SetSampleDistance(0.25);
    Image o2;
    Check(Render(r2, o2), "Camera: explicit render");
    vtkDataArray* d1 = r1->GetOutput()->GetPointData()->GetScalars();
    bool same = d1 && d1->GetNumberOfTuples() == 20 * 16;
    for (vtkIdType p = 0; same && p < 20 * 16; ++p)
    {
      for (int c = 0; c < 4; ++c)
      {
        same = same && d1->GetComponent(p, c) == o2.RGBA[4 * p + c];
      }
    }
    std::printf("Camera: RenderFromVolume (%s) equals the explicit set-up: %s\n",
      mapper->GetClassName(), same ? "yes" : "no");
    Check(same, "Camera: RenderFromVolume equals the explicit set-up");
  }
  // Bad input: a clear error (printed) and an empty output.
  {
    std::printf("Camera: the next errors are expected:\n");
    vtkNew<vtkHybridReferenceIntegrator> ri;
    Check(ri->Render() == 0, "Camera: no input refused");
    Check(ri->GetOutput()->GetNumberOfPoints() == 0, "Camera: no output after an error");
    auto r2 = MakeIntegrator(img, prop, cam, 4, 4);
    r2->SetBlendMode(vtkVolumeMapper::ISOSURFACE_BLEND);
    Check(r2->Render() == 0, "Camera: unsupported blend mode refused");
    r2->SetBlendMode(vtkVolumeMapper::COMPOSITE_BLEND);
    r2->SetTolerance(-1);
    Check(r2->Render() == 0, "Camera: negative tolerance refused");
    r2->SetTolerance(1e-4);
    Check(r2->Render() == 1 && r2->GetOutput()->GetNumberOfPoints() == 16, "Camera: valid again");
  }
  return 0;
}

//==============================================================================
int TestTiming()
{
  // 128^3 smooth field (three blobs and a wave), 128x128, composite, default tolerance.
  const int n = 128;
  auto img = vtkSmartPointer<vtkImageData>::New();
  img->SetDimensions(n, n, n);
  img->SetSpacing(1, 1, 1);
  vtkNew<vtkUnsignedShortArray> arr;
  arr->SetNumberOfTuples(static_cast<vtkIdType>(n) * n * n);
  vtkIdType id = 0;
  for (int k = 0; k < n; ++k)
  {
    for (int j = 0; j < n; ++j)
    {
      for (int i = 0; i < n; ++i)
      {
        const double x = (i - 64.0) / 64.0, y = (j - 64.0) / 64.0, z = (k - 64.0) / 64.0;
        double v = 1500.0 * std::exp(-((x - 0.3) * (x - 0.3) + y * y + z * z) / 0.08) +
          1000.0 * std::exp(-((x + 0.4) * (x + 0.4) + (y - 0.3) * (y - 0.3) + z * z) / 0.05) +
          800.0 * std::exp(-(x * x + (y + 0.4) * (y + 0.4) + (z - 0.2) * (z - 0.2)) / 0.1) +
          200.0 * (1.0 + std::sin(6.0 * x) * std::cos(5.0 * y) * std::sin(4.0 * z));
        arr->SetValue(id++, static_cast<unsigned short>(v));
      }
    }
  }
  img->GetPointData()->SetScalars(arr);
  TF tf;
  tf.Opacity = { { 0, 0.0 }, { 300, 0.0 }, { 500, 0.02 }, { 1000, 0.1 }, { 1600, 0.6 } };
  tf.Color = { { 0, 0, 0, 0 }, { 400, 0.8, 0.3, 0.1 }, { 900, 1.0, 0.9, 0.6 }, { 1600, 1, 1, 1 } };
  auto prop = MakeProperty(tf, 1.0, false);
  auto cam = MakeCamera({ 300, -160, 220 }, { 63.5, 63.5, 63.5 }, { 0, 0, 1 }, 30.0, 1.0, 2000.0);
  auto ri = MakeIntegrator(img, prop, cam, 128, 128);
  Check(ri->Render() == 1, "Timing: render");
  std::printf("Timing: 128^3 unsigned short, 128x128, composite, tolerance %.0e: %.0f ms, %d "
              "threads (%s), %lld rays, %lld cells, %lld evaluations, max estimated error %.3g, "
              "unconverged %lld\n",
    ri->GetTolerance(), ri->GetRenderTimeMs(), vtkSMPTools::GetEstimatedNumberOfThreads(),
    vtkSMPTools::GetBackend(), static_cast<long long>(ri->GetNumberOfRays()),
    static_cast<long long>(ri->GetNumberOfCells()),
    static_cast<long long>(ri->GetNumberOfEvaluations()), ri->GetMaxEstimatedError(),
    static_cast<long long>(ri->GetNumberOfUnconvergedRays()));
  Check(ri->GetMaxEstimatedError() <= ri->GetTolerance(), "Timing: estimate within tolerance");
  Check(ri->GetRenderTimeMs() < 60000.0, "Timing: a 128^3 volume at 128x128 in seconds");
  ri->SetFixedStep(0.5);
  Check(ri->Render() == 1, "Timing: fixed-step render");
  std::printf("Timing: same scene, fixed step 0.5: %.0f ms, %lld samples\n", ri->GetRenderTimeMs(),
    static_cast<long long>(ri->GetNumberOfEvaluations()));
  return 0;
}
} // anonymous namespace

//------------------------------------------------------------------------------
int main(int argc, char* argv[])
{
  const std::string which = argc > 1 ? argv[1] : "all";
  struct Case
  {
    const char* Name;
    int (*Run)();
  };
  const Case cases[] = { { "TransferFunctions", TestTransferFunctions },
    { "ConstantBox", TestConstantBox }, { "ConstantBoxOblique", TestConstantBoxOblique },
    { "Ramp", TestRamp }, { "TwoLayers", TestTwoLayers }, { "Convergence", TestConvergence },
    { "Stiff", TestStiff }, { "Blend", TestBlend }, { "Camera", TestCamera },
    { "Timing", TestTiming } };
  bool found = false;
  for (const Case& c : cases)
  {
    if (which == "all" || which == c.Name)
    {
      found = true;
      c.Run();
    }
  }
  if (!found)
  {
    std::printf("unknown case '%s'\n", which.c_str());
    return 2;
  }
  std::printf("%s: %d failure(s)\n", which.c_str(), Failures);
  return Failures == 0 ? 0 : 1;
}
