#include "vtkHybridReferenceTransferFunctions.h"

#include "vtkColorTransferFunction.h"
#include "vtkPiecewiseFunction.h"

#include <algorithm>
#include <cmath>
#include <cstring>

namespace
{
// The interval formula shared by vtkPiecewiseFunction and vtkColorTransferFunction (RGB):
// a midpoint-shifted parameter, then piecewise constant (sharpness > 0.99), linear
// (sharpness < 0.01) or a Hermite curve compressed by the sharpness.
struct IntervalShape
{
  double S;  // shifted parameter in [0, 1]
  double SC; // 1 - S, computed without cancellation where possible
};

IntervalShape ShiftByMidpoint(double x, double x1, double x2, double midpoint)
{
  midpoint = std::min(std::max(midpoint, 0.00001), 0.99999);
  const double w = x2 - x1;
  const double s = (x - x1) / w;
  const double sc = (x2 - x) / w;
  IntervalShape r;
  if (s < midpoint)
  {
    r.S = 0.5 * s / midpoint;
    r.SC = 1.0 - r.S;
  }
  else
  {
    r.S = 0.5 + 0.5 * (s - midpoint) / (1.0 - midpoint);
    r.SC = 0.5 * sc / (1.0 - midpoint);
  }
  return r;
}
}

//------------------------------------------------------------------------------
int vtkHybridReferenceTransferFunctions::Function::Interval(double x) const
{
  // First node with X >= x, as the "while (x > X[idx]) ++idx" search of VTK.
  return static_cast<int>(std::lower_bound(this->X.begin(), this->X.end(), x) - this->X.begin());
}

//------------------------------------------------------------------------------
void vtkHybridReferenceTransferFunctions::Function::Evaluate(
  int interval, double x, double* out, double* complement) const
{
  const int n = static_cast<int>(this->X.size());
  const int nc = this->Channels;
  if (n == 0)
  {
    for (int c = 0; c < nc; ++c)
    {
      out[c] = 0.0;
    }
    if (complement)
    {
      *complement = 1.0;
    }
    return;
  }
  const double* y = nullptr;
  if (interval >= n)
  {
    y = this->Clamping ? &this->Y[(n - 1) * nc] : nullptr;
  }
  else if (interval <= 0)
  {
    y = (this->Clamping || this->FirstNodeInclusive) ? &this->Y[0] : nullptr;
    if (this->FirstNodeInclusive && !this->Clamping && x < this->X[0])
    {
      y = nullptr;
    }
  }
  else
  {
    const int i1 = interval - 1;
    const int i2 = interval;
    const double* y1 = &this->Y[i1 * nc];
    const double* y2 = &this->Y[i2 * nc];
    const double sharpness = this->Sharpness[i1];
    const IntervalShape sh = ShiftByMidpoint(x, this->X[i1], this->X[i2], this->Midpoint[i1]);
    if (sharpness > 0.99)
    {
      y = (sh.S < 0.5) ? y1 : y2;
    }
    else if (sharpness < 0.01)
    {
      for (int c = 0; c < nc; ++c)
      {
        out[c] = sh.SC * y1[c] + sh.S * y2[c];
      }
      if (complement)
      {
        *complement = sh.SC * (1.0 - y1[0]) + sh.S * (1.0 - y2[0]);
      }
      return;
    }
    else
    {
      double s = sh.S;
      if (s < 0.5)
      {
        s = 0.5 * std::pow(s * 2.0, 1.0 + 10.0 * sharpness);
      }
      else if (s > 0.5)
      {
        s = 1.0 - 0.5 * std::pow((1.0 - s) * 2.0, 1.0 + 10.0 * sharpness);
      }
      const double ss = s * s;
      const double sss = ss * s;
      const double h1 = 2 * sss - 3 * ss + 1;
      const double h2 = -2 * sss + 3 * ss;
      const double h3 = sss - 2 * ss + s;
      const double h4 = sss - ss;
      for (int c = 0; c < nc; ++c)
      {
        const double t = (1.0 - sharpness) * (y2[c] - y1[c]);
        double v = h1 * y1[c] + h2 * y2[c] + h3 * t + h4 * t;
        const double lo = std::min(y1[c], y2[c]);
        const double hi = std::max(y1[c], y2[c]);
        v = std::min(std::max(v, lo), hi);
        if (this->FirstNodeInclusive) // color functions clamp the Hermite path to [0, 1]
        {
          v = std::min(std::max(v, 0.0), 1.0);
        }
        out[c] = v;
      }
      if (complement)
      {
        *complement = 1.0 - out[0];
      }
      return;
    }
  }
  for (int c = 0; c < nc; ++c)
  {
    out[c] = y ? y[c] : 0.0;
  }
  if (complement)
  {
    *complement = 1.0 - out[0];
  }
}

//------------------------------------------------------------------------------
void vtkHybridReferenceTransferFunctions::CopyPiecewise(vtkPiecewiseFunction* f, Function& out)
{
  out = Function();
  out.Channels = 1;
  out.Clamping = f->GetClamping() != 0;
  out.FirstNodeInclusive = false;
  const int n = f->GetSize();
  for (int i = 0; i < n; ++i)
  {
    double v[4];
    f->GetNodeValue(i, v);
    out.X.push_back(v[0]);
    out.Y.push_back(v[1]);
    out.Midpoint.push_back(v[2]);
    out.Sharpness.push_back(v[3]);
  }
}

//------------------------------------------------------------------------------
void vtkHybridReferenceTransferFunctions::AddFunctionBreakpoints(const Function& f)
{
  const size_t n = f.X.size();
  for (size_t i = 0; i < n; ++i)
  {
    this->Breakpoints.push_back(f.X[i]);
    if (i + 1 < n && f.X[i + 1] > f.X[i])
    {
      const double m = std::min(std::max(f.Midpoint[i], 0.00001), 0.99999);
      if (f.Sharpness[i] >= 0.01 || m != 0.5)
      {
        this->Breakpoints.push_back(f.X[i] + m * (f.X[i + 1] - f.X[i]));
        if (f.X[i] > 0.0) // a log-scale function has its midpoint in log space
        {
          const double l1 = std::log10(f.X[i]);
          const double l2 = std::log10(f.X[i + 1]);
          this->Breakpoints.push_back(std::pow(10.0, l1 + m * (l2 - l1)));
        }
      }
    }
  }
}

//------------------------------------------------------------------------------
void vtkHybridReferenceTransferFunctions::AddBreakpoint(double x)
{
  if (std::isfinite(x))
  {
    this->Breakpoints.push_back(x);
    std::sort(this->Breakpoints.begin(), this->Breakpoints.end());
    this->Breakpoints.erase(
      std::unique(this->Breakpoints.begin(), this->Breakpoints.end()), this->Breakpoints.end());
  }
}

//------------------------------------------------------------------------------
bool vtkHybridReferenceTransferFunctions::Initialize(vtkPiecewiseFunction* opacity,
  vtkColorTransferFunction* color, vtkPiecewiseFunction* gray, std::string* error)
{
  this->Breakpoints.clear();
  this->OpacityObject = opacity;
  this->ColorObject = color;
  this->GrayObject = color ? nullptr : gray;
  if (!opacity)
  {
    if (error)
    {
      *error = "the volume property has no scalar opacity function";
    }
    return false;
  }
  if (!color && !gray)
  {
    if (error)
    {
      *error = "the volume property has no color transfer function";
    }
    return false;
  }

  // Opacity.
  CopyPiecewise(opacity, this->OpacityFunction);
  this->OpacityFallback = opacity->GetUseLogScale();
  for (size_t i = 0; i < this->OpacityFunction.X.size(); ++i)
  {
    if (!std::isfinite(this->OpacityFunction.X[i]) || !std::isfinite(this->OpacityFunction.Y[i]))
    {
      if (error)
      {
        *error = "the scalar opacity function has a non-finite node";
      }
      return false;
    }
  }

  // Color.
  this->ColorFallback = false;
  if (color)
  {
    Function& f = this->ColorFunction;
    f = Function();
    f.Channels = 3;
    f.Clamping = color->GetClamping() != 0;
    f.FirstNodeInclusive = true;
    const int n = color->GetSize();
    for (int i = 0; i < n; ++i)
    {
      double v[6];
      color->GetNodeValue(i, v);
      f.X.push_back(v[0]);
      f.Y.push_back(v[1]);
      f.Y.push_back(v[2]);
      f.Y.push_back(v[3]);
      f.Midpoint.push_back(v[4]);
      f.Sharpness.push_back(v[5]);
    }
    this->ColorFallback = std::strcmp(color->GetClassName(), "vtkColorTransferFunction") != 0 ||
      color->GetColorSpace() != VTK_CTF_RGB || color->GetScale() != VTK_CTF_LINEAR ||
      color->GetUseAboveRangeColor() || color->GetUseBelowRangeColor();
    if (this->ColorFallback)
    {
      color->Build(); // lookup tables of subclasses are built here, not in the threads
    }
  }
  else
  {
    CopyPiecewise(gray, this->ColorFunction);
    this->ColorFallback = gray->GetUseLogScale();
  }

  this->MaximumColor = 0.0;
  for (double v : this->ColorFunction.Y)
  {
    if (!std::isfinite(v))
    {
      if (error)
      {
        *error = "the color transfer function has a non-finite node";
      }
      return false;
    }
    this->MaximumColor = std::max(this->MaximumColor, std::fabs(v));
  }
  if (this->ColorFallback)
  {
    this->MaximumColor = std::max(this->MaximumColor, 1.0);
  }

  this->AddFunctionBreakpoints(this->OpacityFunction);
  this->AddFunctionBreakpoints(this->ColorFunction);
  std::sort(this->Breakpoints.begin(), this->Breakpoints.end());
  this->Breakpoints.erase(
    std::unique(this->Breakpoints.begin(), this->Breakpoints.end()), this->Breakpoints.end());

  // Zero-opacity intervals: between nodes the value lies between the two node values
  // (linear, Hermite clamped, step, and log scale alike).
  const Function& o = this->OpacityFunction;
  const int n = static_cast<int>(o.X.size());
  this->ZeroInterval.assign(n + 1, 1);
  if (n > 0)
  {
    this->ZeroInterval[0] = (o.Clamping && o.Y[0] > 0.0) ? 0 : 1;
    this->ZeroInterval[n] = (o.Clamping && o.Y[n - 1] > 0.0) ? 0 : 1;
    for (int i = 1; i < n; ++i)
    {
      this->ZeroInterval[i] = (o.Y[i - 1] > 0.0 || o.Y[i] > 0.0) ? 0 : 1;
    }
  }
  this->NonZeroPrefix.assign(n + 2, 0);
  for (int i = 0; i <= n; ++i)
  {
    this->NonZeroPrefix[i + 1] = this->NonZeroPrefix[i] + (this->ZeroInterval[i] ? 0 : 1);
  }
  return true;
}

//------------------------------------------------------------------------------
int vtkHybridReferenceTransferFunctions::OpacityInterval(double x) const
{
  return this->OpacityFunction.Interval(x);
}

//------------------------------------------------------------------------------
int vtkHybridReferenceTransferFunctions::ColorInterval(double x) const
{
  return this->ColorFunction.Interval(x);
}

//------------------------------------------------------------------------------
void vtkHybridReferenceTransferFunctions::Opacity(
  int interval, double x, double& a, double& b) const
{
  if (this->OpacityFallback)
  {
    a = this->OpacityObject->GetValue(x);
    b = 1.0 - a;
  }
  else
  {
    this->OpacityFunction.Evaluate(interval, x, &a, &b);
  }
  if (!(a > 0.0)) // also NaN
  {
    a = 0.0;
    b = 1.0;
  }
  else if (!(b > 0.0)) // the complement decides saturation: it is the accurate one
  {
    a = 1.0;
    b = 0.0;
  }
  else
  {
    a = std::min(a, 1.0);
    b = std::min(b, 1.0);
  }
}

//------------------------------------------------------------------------------
void vtkHybridReferenceTransferFunctions::Color(int interval, double x, double rgb[3]) const
{
  if (this->ColorFallback)
  {
    if (this->ColorObject)
    {
      this->ColorObject->GetColor(x, rgb);
    }
    else
    {
      rgb[0] = rgb[1] = rgb[2] = this->GrayObject->GetValue(x);
    }
    return;
  }
  if (this->ColorFunction.Channels == 3)
  {
    this->ColorFunction.Evaluate(interval, x, rgb, nullptr);
  }
  else
  {
    this->ColorFunction.Evaluate(interval, x, rgb, nullptr);
    rgb[1] = rgb[2] = rgb[0];
  }
}

//------------------------------------------------------------------------------
bool vtkHybridReferenceTransferFunctions::OpacityIsZeroOn(double lo, double hi) const
{
  const int i0 = this->OpacityInterval(lo);
  const int i1 = this->OpacityInterval(hi);
  // Intervals i0..i1 are all touched (an interval boundary node value is covered by
  // its neighbours' flags since a node shared by two zero intervals is zero).
  return this->NonZeroPrefix[i1 + 1] - this->NonZeroPrefix[i0] == 0;
}
