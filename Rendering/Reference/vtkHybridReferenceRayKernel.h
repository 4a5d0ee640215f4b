/**
 * @file   vtkHybridReferenceRayKernel.h
 * @brief  private ray kernel of vtkHybridReferenceIntegrator (not installed, not wrapped)
 *
 * One templated kernel per scalar type: cell traversal of a ray in index space, the cubic
 * scalar of a cell segment, monotone pieces cut at transfer-function breakpoints, and the
 * integration of each piece (adaptive Gauss-Legendre collocation for the composite blend,
 * adaptive Gauss-Legendre for average/additive, exact extrema for MIP/MinIP), or the
 * fixed-step discrete model. RunKernel() spreads the pixels over vtkSMPTools.
 * vtkHybridReferenceIntegrator.h documents the model and the error bound.
 */

#ifndef vtkHybridReferenceRayKernel_h
#define vtkHybridReferenceRayKernel_h

#include "vtkHybridReferenceTransferFunctions.h"

#include "vtkMath.h"
#include "vtkSMPThreadLocal.h"
#include "vtkSMPTools.h"
#include "vtkType.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

namespace vtkHybridReferenceDetail
{
//==============================================================================
// 4-point Gauss-Legendre rule on [0, 1] and its collocation matrix
// A[i][j] = integral_0^{x_i} L_j(y) dy (L_j: Lagrange basis on the nodes), so that
// tau(x_i) = h sum_j A[i][j] f(x_j) is the Gauss collocation (implicit Runge-Kutta, order 8
// at the panel end) of tau' = f.
constexpr int NG = 4;
struct GaussRule
{
  double X[NG];
  double W[NG];
  double A[NG][NG];
  GaussRule()
  {
    const double x1 = 0.8611363115940526, x2 = 0.3399810435848563;
    const double w1 = 0.3478548451374538, w2 = 0.6521451548625461;
    const double xs[NG] = { -x1, -x2, x2, x1 };
    const double ws[NG] = { w1, w2, w2, w1 };
    for (int i = 0; i < NG; ++i)
    {
      this->X[i] = 0.5 * (1.0 + xs[i]);
      this->W[i] = 0.5 * ws[i];
    }
    for (int i = 0; i < NG; ++i)
    {
      for (int j = 0; j < NG; ++j)
      {
        // L_j is a cubic: the 4-point rule on [0, x_i] integrates it exactly.
        double sum = 0.0;
        for (int k = 0; k < NG; ++k)
        {
          const double y = this->X[i] * this->X[k];
          double l = 1.0;
          for (int m = 0; m < NG; ++m)
          {
            if (m != j)
            {
              l *= (y - this->X[m]) / (this->X[j] - this->X[m]);
            }
          }
          sum += this->W[k] * l;
        }
        this->A[i][j] = this->X[i] * sum;
      }
    }
  }
};
inline const GaussRule& Gauss()
{
  static const GaussRule rule;
  return rule;
}

enum class Blend
{
  Composite,
  Maximum,
  Minimum,
  Average,
  Additive
};

// Values beyond this are clamped (Inf included): sums of 8 of them stay finite.
constexpr double ValueLimit = 1e300;
// A piece end where 1 - a falls below this is treated as a (log) singularity.
constexpr double SingularComplement = 1e-3;
// Bisections of one piece beyond which every remaining panel is accepted (and the ray
// counted as unconverged): bounds the work where rounding or overflow prevents convergence.
constexpr int MaximumBisectionsPerPiece = 4096;
// Differences below this (relative to the values compared) are rounding, not truncation.
constexpr double RoundingFloor = 64.0 * std::numeric_limits<double>::epsilon();

//==============================================================================
// Everything a ray needs, shared read-only by the threads.
struct Setup
{
  int Dims[3];          // points per axis
  vtkIdType Inc[3];     // value increments per axis (components included)
  const vtkHybridReferenceTransferFunctions* TF;
  Blend Mode;
  bool Nearest;
  double UnitDistance;
  double Tolerance;
  double FixedStep;
  double FixedStepOffset;
  double SampleDistance;
  double AverageRange[2];
  double ScalarMin;
  double ScalarInvWidth;
  double ErrorWeight; // max(1, max color, max background)
  int MaximumLevel;
  bool ClipFar;
  double Background[3];
  double WorldFromNDC[16];
  double IndexFromWorld[16];
  int Width;
  int Height;
};

struct Counters
{
  vtkIdType Evaluations = 0;
  vtkIdType Rays = 0;
  vtkIdType Cells = 0;
  vtkIdType Unconverged = 0;
  double MaxError = 0.0;
};

// Optical depth and emission of a stretch of ray, emission relative to a unit
// transmittance in front of it.
struct Layer
{
  double Tau;
  double E[3];
};

inline Layer Compose(const Layer& front, const Layer& back)
{
  Layer r;
  r.Tau = front.Tau + back.Tau;
  const double t = std::exp(-front.Tau);
  for (int c = 0; c < 3; ++c)
  {
    r.E[c] = front.E[c] + t * back.E[c];
  }
  return r;
}

// -ln(1 - a) from the pair (a, b = 1 - a): log1p(-a) where a is small (b carries no digits
// of a then), log(b) where a is close to 1 (b is the accurate one). Finite for b > 0.
inline double Extinction(double a, double b)
{
  if (a < 0.5)
  {
    return -std::log1p(-a);
  }
  return -std::log(std::max(b, std::numeric_limits<double>::min()));
}

// Compensated (Kahan) sum, for the fixed-step mode's millions of tiny terms.
struct KahanSum
{
  double Sum = 0.0;
  double Carry = 0.0;
  void Add(double x)
  {
    const double y = x - this->Carry;
    const double t = this->Sum + y;
    this->Carry = (t - this->Sum) - y;
    this->Sum = t;
  }
};

// Per-ray accumulators.
struct RayState
{
  double Tau = 0.0;
  double C[3] = { 0.0, 0.0, 0.0 };
  bool Saturated = false;
  bool Stop = false;
  bool Unconverged = false;
  double Error = 0.0;
  // MIP / MinIP
  bool Any = false;
  double Extreme = 0.0;
  // Average / additive
  double Num = 0.0;
  double Den = 0.0;
  // Budget of the current piece: allowed error per unit of the piece parameter.
  double Density = 0.0;
  double RayLength = 1.0;
};

// A cubic s(x) = k0 + k1 x + k2 x^2 + k3 x^3 on x in [0, 1] (one cell segment).
struct Cubic
{
  double K[4];
  double operator()(double x) const { return ((this->K[3] * x + this->K[2]) * x + this->K[1]) * x + this->K[0]; }
  double Derivative(double x) const { return (3.0 * this->K[3] * x + 2.0 * this->K[2]) * x + this->K[1]; }
  bool IsConstant() const { return this->K[1] == 0.0 && this->K[2] == 0.0 && this->K[3] == 0.0; }
};

// Roots of s' in (0, 1), sorted; returns their number (0..2).
inline int CriticalPoints(const Cubic& s, double roots[2])
{
  const double a = 3.0 * s.K[3], b = 2.0 * s.K[2], c = s.K[1];
  int n = 0;
  double r[2];
  const double scale = std::fabs(a) + std::fabs(b) + std::fabs(c);
  if (scale == 0.0)
  {
    return 0;
  }
  if (std::fabs(a) <= 1e-14 * scale)
  {
    if (b != 0.0)
    {
      r[n++] = -c / b;
    }
  }
  else
  {
    const double disc = b * b - 4.0 * a * c;
    if (disc >= 0.0)
    {
      const double sq = std::sqrt(disc);
      const double q = -0.5 * (b + (b >= 0.0 ? sq : -sq));
      if (q != 0.0)
      {
        r[n++] = q / a;
        r[n++] = c / q;
      }
      else
      {
        r[n++] = 0.0; // b == 0 and c == 0: double root at 0
      }
    }
  }
  int m = 0;
  for (int i = 0; i < n; ++i)
  {
    if (r[i] > 1e-12 && r[i] < 1.0 - 1e-12)
    {
      roots[m++] = r[i];
    }
  }
  if (m == 2 && roots[0] > roots[1])
  {
    std::swap(roots[0], roots[1]);
  }
  if (m == 2 && roots[0] == roots[1])
  {
    m = 1;
  }
  return m;
}

// Solve s(x) = v on [lo, hi] where s is monotone and s(lo) - v, s(hi) - v differ in sign.
inline double SolveMonotone(const Cubic& s, double v, double lo, double hi)
{
  double flo = s(lo) - v;
  double x = 0.5 * (lo + hi);
  for (int it = 0; it < 200; ++it)
  {
    const double fx = s(x) - v;
    if (fx == 0.0)
    {
      return x;
    }
    if ((fx < 0.0) == (flo < 0.0))
    {
      lo = x;
      flo = fx;
    }
    else
    {
      hi = x;
    }
    if (hi - lo <= 4.0 * std::numeric_limits<double>::epsilon() * std::max(1.0, std::fabs(x)))
    {
      break;
    }
    const double d = s.Derivative(x);
    double xn = (d != 0.0) ? x - fx / d : 0.5 * (lo + hi);
    if (!(xn > lo && xn < hi))
    {
      xn = 0.5 * (lo + hi);
    }
    x = xn;
  }
  return x;
}

//==============================================================================
// The ray kernel for one scalar type.
template <typename T>
class Kernel
{
public:
  Kernel(const Setup& setup, const T* data)
    : S(setup)
    , Data(data)
  {
  }

  void RenderPixel(int i, int j, double* rgba, double* error, Counters& counters,
    std::vector<double>& scratch) const;

private:
  const Setup& S;
  const T* Data;

  double Voxel(int i, int j, int k) const
  {
    double v = static_cast<double>(
      this->Data[i * this->S.Inc[0] + j * this->S.Inc[1] + k * this->S.Inc[2]]);
    if (v > ValueLimit)
    {
      v = ValueLimit;
    }
    else if (v < -ValueLimit)
    {
      v = -ValueLimit;
    }
    return v; // NaN stays NaN
  }

  double Sample(const double p[3]) const;
  template <typename F>
  void Traverse(const double p0[3], const double d[3], double t0, double t1, F&& segment) const;
  bool SegmentCubic(const int c[3], const double p0[3], const double d[3], double ta, double tb,
    Cubic& s, double& lo, double& hi) const;

  // Adaptive mode.
  void IntegrateAdaptive(const double p0[3], const double d[3], double t0, double t1,
    RayState& st, Counters& counters, std::vector<double>& scratch) const;
  void Piece(const Cubic& s, double xa, double xb, double segLength, RayState& st,
    Counters& counters) const;
  void CompositePiece(const Cubic& s, double xa, double xb, double length, double sm,
    RayState& st, Counters& counters) const;
  void ScalarPiece(const Cubic& s, double xa, double xb, double length, double sm,
    RayState& st, Counters& counters) const;

  // Fixed-step mode.
  void IntegrateFixed(const double p0[3], const double d[3], double t0, double t1,
    RayState& st, Counters& counters) const;

  void Finish(bool hit, const RayState& st, double* rgba, double* error) const;
};

//------------------------------------------------------------------------------
template <typename T>
double Kernel<T>::Sample(const double p[3]) const
{
  const int* n = this->S.Dims;
  double q[3];
  for (int a = 0; a < 3; ++a)
  {
    q[a] = std::min(std::max(p[a], 0.0), static_cast<double>(n[a] - 1));
  }
  if (this->S.Nearest)
  {
    int idx[3];
    for (int a = 0; a < 3; ++a)
    {
      idx[a] = std::min(static_cast<int>(std::floor(q[a] + 0.5)), n[a] - 1);
    }
    return this->Voxel(idx[0], idx[1], idx[2]);
  }
  int c[3];
  double f[3];
  for (int a = 0; a < 3; ++a)
  {
    c[a] = std::min(static_cast<int>(std::floor(q[a])), n[a] - 2);
    f[a] = q[a] - c[a];
  }
  double v = 0.0;
  for (int k = 0; k < 2; ++k)
  {
    for (int jj = 0; jj < 2; ++jj)
    {
      for (int ii = 0; ii < 2; ++ii)
      {
        const double w = (ii ? f[0] : 1.0 - f[0]) * (jj ? f[1] : 1.0 - f[1]) * (k ? f[2] : 1.0 - f[2]);
        const double x = this->Voxel(c[0] + ii, c[1] + jj, c[2] + k);
        if (std::isnan(x))
        {
          return x;
        }
        v += w * x;
      }
    }
  }
  return v;
}

//------------------------------------------------------------------------------
// Walk the cells (linear: between voxel centers; nearest: voxel regions) met by
// p0 + t d, t in [t0, t1]; call segment(cell, ta, tb) in order; it returns false to stop.
template <typename T>
template <typename F>
void Kernel<T>::Traverse(
  const double p0[3], const double d[3], double t0, double t1, F&& segment) const
{
  const double off = this->S.Nearest ? -0.5 : 0.0;
  int ncell[3], c[3], step[3];
  double tnext[3], inv[3];
  for (int a = 0; a < 3; ++a)
  {
    ncell[a] = this->S.Nearest ? this->S.Dims[a] : this->S.Dims[a] - 1;
    const double ps = p0[a] + t0 * d[a] - off;
    double fl = std::floor(ps);
    if (d[a] < 0.0 && ps == fl)
    {
      fl -= 1.0;
    }
    c[a] = static_cast<int>(std::min(std::max(fl, 0.0), static_cast<double>(ncell[a] - 1)));
    if (d[a] > 0.0)
    {
      step[a] = 1;
      inv[a] = 1.0 / d[a];
      tnext[a] = (c[a] + 1 + off - p0[a]) * inv[a];
    }
    else if (d[a] < 0.0)
    {
      step[a] = -1;
      inv[a] = 1.0 / d[a];
      tnext[a] = (c[a] + off - p0[a]) * inv[a];
    }
    else
    {
      step[a] = 0;
      inv[a] = 0.0;
      tnext[a] = std::numeric_limits<double>::infinity();
    }
  }
  double t = t0;
  for (;;)
  {
    double tn = std::min(std::min(tnext[0], tnext[1]), std::min(tnext[2], t1));
    if (tn < t)
    {
      tn = t;
    }
    if (tn > t && !segment(c, t, tn))
    {
      return;
    }
    if (tn >= t1)
    {
      return;
    }
    for (int a = 0; a < 3; ++a)
    {
      if (tnext[a] <= tn)
      {
        c[a] += step[a];
        if (c[a] < 0 || c[a] >= ncell[a])
        {
          return;
        }
        tnext[a] = (c[a] + (step[a] > 0 ? 1 : 0) + off - p0[a]) * inv[a];
      }
    }
    t = tn;
  }
}

//------------------------------------------------------------------------------
// The scalar along [ta, tb] inside cell c as a cubic in x in [0, 1]; lo/hi bound it (corner
// range). Returns false where the cell has a NaN corner (empty).
template <typename T>
bool Kernel<T>::SegmentCubic(const int c[3], const double p0[3], const double d[3], double ta,
  double tb, Cubic& s, double& lo, double& hi) const
{
  if (this->S.Nearest)
  {
    const double v = this->Voxel(c[0], c[1], c[2]);
    if (std::isnan(v))
    {
      return false;
    }
    s.K[0] = v;
    s.K[1] = s.K[2] = s.K[3] = 0.0;
    lo = hi = v;
    return true;
  }
  double f[8];
  lo = std::numeric_limits<double>::infinity();
  hi = -lo;
  for (int k = 0, n = 0; k < 2; ++k)
  {
    for (int jj = 0; jj < 2; ++jj)
    {
      for (int ii = 0; ii < 2; ++ii, ++n)
      {
        const double v = this->Voxel(c[0] + ii, c[1] + jj, c[2] + k);
        if (std::isnan(v))
        {
          return false;
        }
        f[n] = v;
        lo = std::min(lo, v);
        hi = std::max(hi, v);
      }
    }
  }
  // f[n], n = ii + 2 jj + 4 k.
  const double c0 = f[0];
  const double cx = f[1] - f[0];
  const double cy = f[2] - f[0];
  const double cz = f[4] - f[0];
  const double cxy = f[3] - f[1] - f[2] + f[0];
  const double cxz = f[5] - f[1] - f[4] + f[0];
  const double cyz = f[6] - f[2] - f[4] + f[0];
  const double cxyz = f[7] - f[3] - f[5] - f[6] + f[1] + f[2] + f[4] - f[0];
  double u0[3], du[3];
  for (int a = 0; a < 3; ++a)
  {
    const double ua = std::min(std::max(p0[a] + ta * d[a] - c[a], 0.0), 1.0);
    const double ub = std::min(std::max(p0[a] + tb * d[a] - c[a], 0.0), 1.0);
    u0[a] = ua;
    du[a] = ub - ua;
  }
  const double u = u0[0], v = u0[1], w = u0[2];
  const double a = du[0], b = du[1], e = du[2];
  s.K[0] = c0 + cx * u + cy * v + cz * w + cxy * u * v + cxz * u * w + cyz * v * w + cxyz * u * v * w;
  s.K[1] = cx * a + cy * b + cz * e + cxy * (u * b + v * a) + cxz * (u * e + w * a) +
    cyz * (v * e + w * b) + cxyz * (u * v * e + u * w * b + v * w * a);
  s.K[2] = cxy * a * b + cxz * a * e + cyz * b * e + cxyz * (u * b * e + v * a * e + w * a * b);
  s.K[3] = cxyz * a * b * e;
  return true;
}

//------------------------------------------------------------------------------
template <typename T>
void Kernel<T>::IntegrateAdaptive(const double p0[3], const double d[3], double t0, double t1,
  RayState& st, Counters& counters, std::vector<double>& scratch) const
{
  const vtkHybridReferenceTransferFunctions& tf = *this->S.TF;
  const std::vector<double>& bp = tf.GetBreakpoints();
  const Blend mode = this->S.Mode;
  st.RayLength = t1 - t0;
  auto segment = [&](const int c[3], double ta, double tb) -> bool {
    ++counters.Cells;
    Cubic s;
    double lo, hi;
    if (!this->SegmentCubic(c, p0, d, ta, tb, s, lo, hi))
    {
      return true; // NaN cell: empty
    }
    if (mode == Blend::Maximum || mode == Blend::Minimum)
    {
      const bool isMax = mode == Blend::Maximum;
      if (st.Any && (isMax ? hi <= st.Extreme : lo >= st.Extreme))
      {
        return true; // the corner range cannot improve the extreme
      }
      double roots[2];
      const int nr = CriticalPoints(s, roots);
      double cand[4] = { s(0.0), s(1.0), 0.0, 0.0 };
      for (int r = 0; r < nr; ++r)
      {
        cand[2 + r] = s(roots[r]);
      }
      counters.Evaluations += 2 + nr;
      for (int r = 0; r < 2 + nr; ++r)
      {
        if (!st.Any || (isMax ? cand[r] > st.Extreme : cand[r] < st.Extreme))
        {
          st.Extreme = cand[r];
          st.Any = true;
        }
      }
      return true;
    }
    if (mode != Blend::Average && tf.OpacityIsZeroOn(lo, hi))
    {
      return true; // transparent cell
    }
    const double segLength = tb - ta;
    if (s.IsConstant())
    {
      this->Piece(s, 0.0, 1.0, segLength, st, counters);
      return !st.Stop;
    }
    // Monotone intervals, then breakpoint crossings inside each.
    double roots[2];
    const int nr = CriticalPoints(s, roots);
    double ends[4];
    int ne = 0;
    ends[ne++] = 0.0;
    for (int r = 0; r < nr; ++r)
    {
      ends[ne++] = roots[r];
    }
    ends[ne++] = 1.0;
    for (int m = 0; m + 1 < ne && !st.Stop; ++m)
    {
      const double xa = ends[m], xb = ends[m + 1];
      const double sa = s(xa), sb = s(xb);
      const double smin = std::min(sa, sb), smax = std::max(sa, sb);
      auto first = std::upper_bound(bp.begin(), bp.end(), smin);
      auto last = std::lower_bound(first, bp.end(), smax);
      scratch.clear();
      scratch.push_back(xa);
      if (first != last)
      {
        const size_t count = static_cast<size_t>(last - first);
        for (size_t q = 0; q < count; ++q)
        {
          const double v = (sb >= sa) ? *(first + q) : *(last - 1 - q);
          scratch.push_back(SolveMonotone(s, v, scratch.back(), xb));
        }
      }
      scratch.push_back(xb);
      for (size_t q = 0; q + 1 < scratch.size() && !st.Stop; ++q)
      {
        if (scratch[q + 1] > scratch[q])
        {
          this->Piece(s, scratch[q], scratch[q + 1], segLength, st, counters);
        }
      }
    }
    return !st.Stop;
  };
  this->Traverse(p0, d, t0, t1, segment);
}

//------------------------------------------------------------------------------
template <typename T>
void Kernel<T>::Piece(const Cubic& s, double xa, double xb, double segLength, RayState& st,
  Counters& counters) const
{
  const double sm = s(0.5 * (xa + xb));
  ++counters.Evaluations;
  const double length = (xb - xa) * segLength;
  if (this->S.Mode == Blend::Composite)
  {
    this->CompositePiece(s, xa, xb, length, sm, st, counters);
  }
  else
  {
    this->ScalarPiece(s, xa, xb, length, sm, st, counters);
  }
}

//------------------------------------------------------------------------------
// Emission-absorption over one smooth piece.
template <typename T>
void Kernel<T>::CompositePiece(const Cubic& s, double xa, double xb, double length, double sm,
  RayState& st, Counters& counters) const
{
  const vtkHybridReferenceTransferFunctions& tf = *this->S.TF;
  const int io = tf.OpacityInterval(sm);
  if (tf.OpacityIntervalIsZero(io))
  {
    return;
  }
  const int ic = tf.ColorInterval(sm);
  const double u = this->S.UnitDistance;
  double a, b;
  tf.Opacity(io, sm, a, b);
  if (b <= 0.0)
  {
    // a == 1 on the whole piece: sigma is infinite, the ray saturates at its start.
    double rgb[3];
    tf.Color(ic, s(xa), rgb);
    counters.Evaluations += 2;
    const double tr = std::exp(-st.Tau);
    for (int c = 0; c < 3; ++c)
    {
      st.C[c] += tr * rgb[c];
    }
    st.Saturated = true;
    st.Stop = true;
    return;
  }
  const double weight = this->S.ErrorWeight;
  if (s.IsConstant() || xb == xa)
  {
    // Constant sigma and color: closed form.
    double rgb[3];
    tf.Color(ic, sm, rgb);
    const double tau = Extinction(a, b) / u * length;
    const double alpha = -std::expm1(-tau);
    const double tr = std::exp(-st.Tau);
    for (int c = 0; c < 3; ++c)
    {
      st.C[c] += tr * alpha * rgb[c];
    }
    st.Tau += tau;
  }
  else
  {
    // Change of variable x(y) = xa + (xb - xa) phi(y) with phi' = 0 at an end where
    // 1 - a -> 0 (the integrand -ln(1 - a) phi' is then bounded and smooth enough).
    double ba, bb, dummy;
    tf.Opacity(io, s(xa), dummy, ba);
    tf.Opacity(io, s(xb), dummy, bb);
    counters.Evaluations += 2;
    const bool singA = ba < SingularComplement;
    const bool singB = bb < SingularComplement;
    const GaussRule& g = Gauss();
    auto phi = [singA, singB](double y, double& dphi) -> double {
      if (singA && singB)
      {
        const double y2 = y * y;
        dphi = 30.0 * y2 * (1.0 - y) * (1.0 - y);
        return y2 * y * (10.0 - 15.0 * y + 6.0 * y2);
      }
      if (singA)
      {
        dphi = 3.0 * y * y;
        return y * y * y;
      }
      if (singB)
      {
        const double z = 1.0 - y;
        dphi = 3.0 * z * z;
        return 1.0 - z * z * z;
      }
      dphi = 1.0;
      return y;
    };
    const double dx = xb - xa;
    auto panel = [&](double y0, double y1) -> Layer {
      const double h = y1 - y0;
      double f[NG], col[NG][3];
      for (int i = 0; i < NG; ++i)
      {
        double dphi;
        const double x = xa + dx * phi(y0 + h * g.X[i], dphi);
        const double sv = s(x);
        double ai, bi;
        tf.Opacity(io, sv, ai, bi);
        f[i] = Extinction(ai, bi) / u * length * dphi;
        tf.Color(ic, sv, col[i]);
      }
      counters.Evaluations += NG;
      Layer r;
      double tau = 0.0, cbar[3] = { 0.0, 0.0, 0.0 };
      for (int i = 0; i < NG; ++i)
      {
        tau += g.W[i] * f[i];
        for (int c = 0; c < 3; ++c)
        {
          cbar[c] += g.W[i] * col[i][c];
        }
      }
      r.Tau = h * tau;
      const double alpha = -std::expm1(-r.Tau);
      for (int c = 0; c < 3; ++c)
      {
        r.E[c] = cbar[c] * alpha;
      }
      for (int i = 0; i < NG; ++i)
      {
        double ti = 0.0;
        for (int j = 0; j < NG; ++j)
        {
          ti += g.A[i][j] * f[j];
        }
        const double wfe = h * g.W[i] * f[i] * std::exp(-h * ti);
        for (int c = 0; c < 3; ++c)
        {
          r.E[c] += wfe * (col[i][c] - cbar[c]);
        }
      }
      return r;
    };
    // Share of the ray's error budget: proportional to the piece's length, spread
    // uniformly over the integration variable y.
    st.Density = 0.5 * this->S.Tolerance * length / st.RayLength;
    const int maxLevel = this->S.MaximumLevel;
    // Front-to-back recursive bisection.
    struct Frame
    {
      double Y0, Y1;
      Layer Whole;
      int Level;
    };
    Frame stack[64];
    int top = 0;
    int bisections = 0;
    stack[top++] = { 0.0, 1.0, panel(0.0, 1.0), 0 };
    while (top > 0 && !st.Stop)
    {
      const Frame fr = stack[--top];
      ++bisections;
      const double ym = 0.5 * (fr.Y0 + fr.Y1);
      const Layer left = panel(fr.Y0, ym);
      const Layer right = panel(ym, fr.Y1);
      const Layer both = Compose(left, right);
      double de = 0.0;
      for (int c = 0; c < 3; ++c)
      {
        de = std::max(de, std::fabs(both.E[c] - fr.Whole.E[c]));
      }
      const double da = std::fabs(std::exp(-both.Tau) - std::exp(-fr.Whole.Tau));
      const double tr = std::exp(-st.Tau);
      const double err = tr * (de + weight * da);
      const double allowed = std::max(st.Density * (fr.Y1 - fr.Y0), RoundingFloor * tr * weight);
      if (err <= allowed || fr.Level + 1 >= maxLevel || top + 2 > 64 ||
        bisections >= MaximumBisectionsPerPiece)
      {
        if (!(err <= allowed))
        {
          st.Unconverged = true;
        }
        for (int c = 0; c < 3; ++c)
        {
          st.C[c] += tr * both.E[c];
        }
        st.Tau += both.Tau;
        st.Error += err;
        if (std::exp(-st.Tau) * weight <= 0.01 * this->S.Tolerance)
        {
          st.Stop = true;
        }
      }
      else
      {
        // Right half first on the stack so that the left one is processed first.
        stack[top++] = { ym, fr.Y1, right, fr.Level + 1 };
        stack[top++] = { fr.Y0, ym, left, fr.Level + 1 };
      }
    }
  }
  // Early termination: the rest can change no channel by more than Tolerance / 100.
  const double tr = std::exp(-st.Tau);
  if (tr * weight <= 0.01 * this->S.Tolerance)
  {
    st.Error += tr * weight;
    st.Stop = true;
  }
}

//------------------------------------------------------------------------------
// Average / additive: integral of a(s) sn(s) over one smooth piece (and the in-range
// length for the average).
template <typename T>
void Kernel<T>::ScalarPiece(const Cubic& s, double xa, double xb, double length, double sm,
  RayState& st, Counters& counters) const
{
  const vtkHybridReferenceTransferFunctions& tf = *this->S.TF;
  const bool average = this->S.Mode == Blend::Average;
  if (average)
  {
    if (!(sm >= this->S.AverageRange[0] && sm <= this->S.AverageRange[1]))
    {
      return;
    }
    st.Den += length;
  }
  const int io = tf.OpacityInterval(sm);
  if (tf.OpacityIntervalIsZero(io))
  {
    return;
  }
  const double s0 = this->S.ScalarMin, sw = this->S.ScalarInvWidth;
  auto integrand = [&](double sv) {
    double a, b;
    tf.Opacity(io, sv, a, b);
    return a * (sv - s0) * sw;
  };
  if (s.IsConstant() || xb == xa)
  {
    st.Num += integrand(sm) * length;
    return;
  }
  const GaussRule& g = Gauss();
  const double dx = xb - xa;
  auto panel = [&](double y0, double y1) {
    double r = 0.0;
    for (int i = 0; i < NG; ++i)
    {
      r += g.W[i] * integrand(s(xa + dx * (y0 + (y1 - y0) * g.X[i])));
    }
    counters.Evaluations += NG;
    return r * (y1 - y0) * length;
  };
  // Budget: the average's error is the numerator's over the in-range length, the additive
  // value's is the numerator's over SampleDistance.
  const double density = average
    ? 0.5 * this->S.Tolerance * length
    : 0.5 * this->S.Tolerance * this->S.SampleDistance * length / st.RayLength;
  struct Frame
  {
    double Y0, Y1, Whole;
    int Level;
  };
  Frame stack[64];
  int top = 0;
  int bisections = 0;
  stack[top++] = { 0.0, 1.0, panel(0.0, 1.0), 0 };
  while (top > 0)
  {
    const Frame fr = stack[--top];
    ++bisections;
    const double ym = 0.5 * (fr.Y0 + fr.Y1);
    const double left = panel(fr.Y0, ym);
    const double right = panel(ym, fr.Y1);
    const double err = std::fabs(left + right - fr.Whole);
    const double allowed = std::max(density * (fr.Y1 - fr.Y0),
      RoundingFloor * (std::fabs(left) + std::fabs(right) + std::fabs(fr.Whole)));
    if (err <= allowed || fr.Level + 1 >= this->S.MaximumLevel || top + 2 > 64 ||
      bisections >= MaximumBisectionsPerPiece)
    {
      if (!(err <= allowed))
      {
        st.Unconverged = true;
      }
      st.Num += left + right;
      st.Error += err;
    }
    else
    {
      stack[top++] = { ym, fr.Y1, right, fr.Level + 1 };
      stack[top++] = { fr.Y0, ym, left, fr.Level + 1 };
    }
  }
}

//------------------------------------------------------------------------------
template <typename T>
void Kernel<T>::IntegrateFixed(const double p0[3], const double d[3], double t0, double t1,
  RayState& st, Counters& counters) const
{
  const vtkHybridReferenceTransferFunctions& tf = *this->S.TF;
  const double h = this->S.FixedStep;
  const double ratio = h / this->S.UnitDistance;
  KahanSum tauSum, colorSum[3];
  for (vtkIdType k = 0;; ++k)
  {
    const double t = t0 + (static_cast<double>(k) + this->S.FixedStepOffset) * h;
    if (!(t < t1))
    {
      break;
    }
    const double p[3] = { p0[0] + t * d[0], p0[1] + t * d[1], p0[2] + t * d[2] };
    const double sv = this->Sample(p);
    ++counters.Evaluations;
    if (std::isnan(sv))
    {
      continue;
    }
    switch (this->S.Mode)
    {
      case Blend::Composite:
      {
        double a, b;
        const int io = tf.OpacityInterval(sv);
        tf.Opacity(io, sv, a, b);
        if (a <= 0.0)
        {
          break;
        }
        // alpha = 1 - (1 - a)^(h/u) = -expm1((h/u) ln(1 - a)); optical depth accumulates.
        const double tau =
          (b > 0.0) ? ratio * Extinction(a, b) : std::numeric_limits<double>::infinity();
        const double alpha = -std::expm1(-tau);
        double rgb[3];
        tf.Color(tf.ColorInterval(sv), sv, rgb);
        const double tr = std::exp(-tauSum.Sum);
        for (int c = 0; c < 3; ++c)
        {
          colorSum[c].Add(tr * alpha * rgb[c]);
        }
        tauSum.Add(tau);
        if (std::isinf(tauSum.Sum))
        {
          st.Saturated = true;
        }
        break;
      }
      case Blend::Maximum:
        if (!st.Any || sv > st.Extreme)
        {
          st.Extreme = sv;
          st.Any = true;
        }
        break;
      case Blend::Minimum:
        if (!st.Any || sv < st.Extreme)
        {
          st.Extreme = sv;
          st.Any = true;
        }
        break;
      case Blend::Average:
      case Blend::Additive:
      {
        if (this->S.Mode == Blend::Average)
        {
          if (!(sv >= this->S.AverageRange[0] && sv <= this->S.AverageRange[1]))
          {
            break;
          }
          st.Den += 1.0;
        }
        double a, b;
        tf.Opacity(tf.OpacityInterval(sv), sv, a, b);
        st.Num += a * (sv - this->S.ScalarMin) * this->S.ScalarInvWidth;
        break;
      }
    }
    if (st.Saturated)
    {
      break;
    }
  }
  if (this->S.Mode == Blend::Composite)
  {
    st.Tau = tauSum.Sum;
    for (int c = 0; c < 3; ++c)
    {
      st.C[c] = colorSum[c].Sum;
    }
  }
}

//------------------------------------------------------------------------------
template <typename T>
void Kernel<T>::Finish(bool hit, const RayState& st, double* rgba, double* error) const
{
  const double* bg = this->S.Background;
  double out[4] = { bg[0], bg[1], bg[2], 0.0 };
  double err = st.Error;
  const vtkHybridReferenceTransferFunctions& tf = *this->S.TF;
  if (hit)
  {
    switch (this->S.Mode)
    {
      case Blend::Composite:
      {
        const double tr = st.Saturated ? 0.0 : std::exp(-st.Tau);
        for (int c = 0; c < 3; ++c)
        {
          out[c] = st.C[c] + tr * bg[c];
        }
        out[3] = st.Saturated ? 1.0 : -std::expm1(-st.Tau);
        break;
      }
      case Blend::Maximum:
      case Blend::Minimum:
        if (st.Any)
        {
          double a, b, rgb[3];
          tf.Opacity(tf.OpacityInterval(st.Extreme), st.Extreme, a, b);
          tf.Color(tf.ColorInterval(st.Extreme), st.Extreme, rgb);
          for (int c = 0; c < 3; ++c)
          {
            out[c] = rgb[c] * a + (1.0 - a) * bg[c];
          }
          out[3] = a;
        }
        break;
      case Blend::Average:
        if (st.Den > 0.0)
        {
          const double v = std::min(std::max(st.Num / st.Den, 0.0), 1.0);
          out[0] = out[1] = out[2] = v;
          out[3] = 1.0;
          err = this->S.FixedStep > 0.0 ? 0.0 : st.Error / st.Den;
        }
        break;
      case Blend::Additive:
      {
        const double dist = this->S.FixedStep > 0.0 ? 1.0 : this->S.SampleDistance;
        const double v = std::min(std::max(st.Num / dist, 0.0), 1.0);
        out[0] = out[1] = out[2] = v;
        out[3] = 1.0;
        err = this->S.FixedStep > 0.0 ? 0.0 : st.Error / dist;
        break;
      }
    }
  }
  bool finite = true;
  for (int c = 0; c < 4; ++c)
  {
    finite = finite && std::isfinite(out[c]);
  }
  if (!finite) // last resort: never write NaN; flag the pixel by an infinite error
  {
    out[0] = bg[0];
    out[1] = bg[1];
    out[2] = bg[2];
    out[3] = 0.0;
    err = std::numeric_limits<double>::infinity();
  }
  for (int c = 0; c < 4; ++c)
  {
    rgba[c] = out[c];
  }
  *error = this->S.FixedStep > 0.0 ? 0.0 : err;
}

//------------------------------------------------------------------------------
inline void Transform(const double m[16], const double p[4], double out[4])
{
  for (int r = 0; r < 4; ++r)
  {
    out[r] = m[4 * r] * p[0] + m[4 * r + 1] * p[1] + m[4 * r + 2] * p[2] + m[4 * r + 3] * p[3];
  }
}

template <typename T>
void Kernel<T>::RenderPixel(int i, int j, double* rgba, double* error, Counters& counters,
  std::vector<double>& scratch) const
{
  RayState st;
  bool hit = false;
  // Pixel center in normalized device coordinates; near and far plane points.
  const double x = 2.0 * (i + 0.5) / this->S.Width - 1.0;
  const double y = 2.0 * (j + 0.5) / this->S.Height - 1.0;
  const double ndcNear[4] = { x, y, -1.0, 1.0 };
  const double ndcFar[4] = { x, y, 1.0, 1.0 };
  double wn[4], wf[4];
  Transform(this->S.WorldFromNDC, ndcNear, wn);
  Transform(this->S.WorldFromNDC, ndcFar, wf);
  double len = 0.0;
  bool ok = wn[3] != 0.0 && wf[3] != 0.0;
  if (ok)
  {
    for (int a = 0; a < 3; ++a)
    {
      wn[a] /= wn[3];
      wf[a] /= wf[3];
    }
    wn[3] = wf[3] = 1.0;
    len = std::sqrt(vtkMath::Distance2BetweenPoints(wn, wf));
    ok = len > 0.0 && std::isfinite(len);
  }
  if (ok)
  {
    double p0[4], p1[4];
    Transform(this->S.IndexFromWorld, wn, p0);
    Transform(this->S.IndexFromWorld, wf, p1);
    double d[3];
    for (int a = 0; a < 3; ++a)
    {
      d[a] = (p1[a] - p0[a]) / len; // index units per world unit
    }
    double t0 = 0.0;
    double t1 = this->S.ClipFar ? len : std::numeric_limits<double>::infinity();
    for (int a = 0; a < 3 && t0 < t1; ++a)
    {
      const double hi = this->S.Dims[a] - 1;
      if (d[a] != 0.0)
      {
        double ta = (0.0 - p0[a]) / d[a];
        double tb = (hi - p0[a]) / d[a];
        if (ta > tb)
        {
          std::swap(ta, tb);
        }
        t0 = std::max(t0, ta);
        t1 = std::min(t1, tb);
      }
      else if (p0[a] < 0.0 || p0[a] > hi)
      {
        t1 = t0;
      }
    }
    if (t1 > t0 && std::isfinite(t1))
    {
      hit = true;
      ++counters.Rays;
      if (this->S.FixedStep > 0.0)
      {
        this->IntegrateFixed(p0, d, t0, t1, st, counters);
      }
      else
      {
        this->IntegrateAdaptive(p0, d, t0, t1, st, counters, scratch);
      }
    }
  }
  this->Finish(hit, st, rgba, error);
  if (st.Unconverged)
  {
    ++counters.Unconverged;
  }
  counters.MaxError = std::max(counters.MaxError, static_cast<double>(*error));
}

//------------------------------------------------------------------------------
template <typename T>
struct RenderFunctor
{
  Kernel<T> K;
  const Setup& S;
  double* RGBA;
  double* Error;
  vtkSMPThreadLocal<Counters> LocalCounters;
  vtkSMPThreadLocal<std::vector<double>> Scratch;

  RenderFunctor(const Setup& s, const T* data, double* rgba, double* error)
    : K(s, data)
    , S(s)
    , RGBA(rgba)
    , Error(error)
  {
  }

  void operator()(vtkIdType begin, vtkIdType end)
  {
    Counters& counters = this->LocalCounters.Local();
    std::vector<double>& scratch = this->Scratch.Local();
    for (vtkIdType p = begin; p < end; ++p)
    {
      const int i = static_cast<int>(p % this->S.Width);
      const int j = static_cast<int>(p / this->S.Width);
      this->K.RenderPixel(i, j, this->RGBA + 4 * p, this->Error + p, counters, scratch);
    }
  }
};

template <typename T>
void RunKernel(const Setup& s, const T* data, double* rgba, double* error, Counters& total)
{
  RenderFunctor<T> functor(s, data, rgba, error);
  const vtkIdType n = static_cast<vtkIdType>(s.Width) * s.Height;
  vtkSMPTools::For(0, n, 16, functor);
  for (const Counters& c : functor.LocalCounters)
  {
    total.Evaluations += c.Evaluations;
    total.Rays += c.Rays;
    total.Cells += c.Cells;
    total.Unconverged += c.Unconverged;
    total.MaxError = std::max(total.MaxError, c.MaxError);
  }
}
} // namespace vtkHybridReferenceDetail

#endif
// VTK-HeaderTest-Exclude: vtkHybridReferenceRayKernel.h
