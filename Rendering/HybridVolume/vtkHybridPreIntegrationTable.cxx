#include "vtkHybridPreIntegrationTable.h"

#include "vtkHybridTransferFunctionTable.h"
#include "vtkObjectFactory.h"
#include "vtkSMPTools.h"

#include <algorithm>
#include <cmath>

vtkStandardNewMacro(vtkHybridPreIntegrationTable);

vtkHybridPreIntegrationTable::vtkHybridPreIntegrationTable() = default;
vtkHybridPreIntegrationTable::~vtkHybridPreIntegrationTable() = default;

namespace
{
// An entry of opacity 1: its sigma is vtkHybridTransferFunctionTable::SigmaLimit.
bool IsOpaque(float sigma)
{
  return sigma >= 0.5f * vtkHybridTransferFunctionTable::SigmaLimit;
}
}

//------------------------------------------------------------------------------
bool vtkHybridPreIntegrationTable::Update(vtkHybridTransferFunctionTable* table, double stepLength)
{
  const int n = table->GetSize();
  if (!(stepLength > 0.0) || !std::isfinite(stepLength))
  {
    stepLength = 1.0;
  }
  if (table->GetMTime() == this->SourceTime && this->SourceSize == this->Size &&
    std::fabs(stepLength - this->SourceStep) <= 1e-9 * stepLength &&
    static_cast<int>(this->Points.size()) == 4 * n && !this->Table.empty())
  {
    return false;
  }
  this->SourceTime = table->GetMTime();
  this->SourceSize = this->Size;
  this->SourceStep = stepLength;
  this->StepLength = stepLength;
  this->Points.assign(table->GetTable(), table->GetTable() + 4 * n);
  const float* p = this->Points.data();

  // Per interval [k, k + 1] of the point table: opaque, or the exact integrals of the linearly
  // interpolated sigma and color * sigma.
  this->Opaque.assign(n, 0);
  this->Prefixes.assign(n, Prefix());
  for (int k = 0; k + 1 < n; ++k)
  {
    const bool opaque = IsOpaque(p[4 * k + 3]) || IsOpaque(p[4 * k + 7]);
    this->Opaque[k] = opaque ? 1 : 0;
    Prefix next = this->Prefixes[k];
    if (opaque)
    {
      next.O += 1.0;
    }
    else
    {
      const double s0 = p[4 * k + 3], s1 = p[4 * k + 7];
      next.S += 0.5 * (s0 + s1);
      for (int c = 0; c < 3; ++c)
      {
        const double c0 = p[4 * k + c], c1 = p[4 * k + 4 + c];
        next.K[c] += c0 * s0 + 0.5 * (c0 * (s1 - s0) + s0 * (c1 - c0)) + (c1 - c0) * (s1 - s0) / 3.0;
      }
    }
    this->Prefixes[k + 1] = next;
  }
  this->NextOpaque.assign(n, -1);
  this->PreviousOpaque.assign(n, -1);
  for (int k = n - 2, next = -1; k >= 0; --k)
  {
    next = this->Opaque[k] ? k : next;
    this->NextOpaque[k] = next;
  }
  for (int k = 0, previous = -1; k + 1 < n; ++k)
  {
    previous = this->Opaque[k] ? k : previous;
    this->PreviousOpaque[k] = previous;
  }

  const int m = this->Size;
  const double step = static_cast<double>(n - 1) / (m - 1);
  this->Scale = static_cast<float>((m - 1) / static_cast<double>(n - 1));
  this->Widening = static_cast<int>(std::ceil(step)) + 1;
  this->Table.resize(4 * static_cast<size_t>(m) * m);
  vtkSMPTools::For(0, m, [&](vtkIdType b, vtkIdType e) {
    for (vtkIdType j = b; j < e; ++j)
    {
      for (int i = 0; i < m; ++i)
      {
        double v[4];
        this->Average(i * step, static_cast<double>(j) * step, v);
        float* out = &this->Table[4 * (static_cast<size_t>(j) * m + i)];
        for (int c = 0; c < 4; ++c)
        {
          out[c] = static_cast<float>(v[c]);
        }
      }
    }
  });
  this->Modified();
  this->BuildTime = this->GetMTime();
  return true;
}

//------------------------------------------------------------------------------
vtkHybridPreIntegrationTable::Prefix vtkHybridPreIntegrationTable::PrefixAt(double u) const
{
  const int n = static_cast<int>(this->Points.size() / 4);
  u = std::min(std::max(u, 0.0), static_cast<double>(n - 1));
  const int k = std::min(static_cast<int>(std::floor(u)), n - 2);
  const double f = u - k;
  Prefix r = this->Prefixes[k];
  if (this->Opaque[k])
  {
    r.O += f;
    return r;
  }
  const float* p = this->Points.data();
  const double s0 = p[4 * k + 3], ds = p[4 * k + 7] - s0;
  r.S += s0 * f + 0.5 * ds * f * f;
  for (int c = 0; c < 3; ++c)
  {
    const double c0 = p[4 * k + c], dc = p[4 * k + 4 + c] - c0;
    r.K[c] += c0 * s0 * f + 0.5 * (c0 * ds + s0 * dc) * f * f + dc * ds * f * f * f / 3.0;
  }
  return r;
}

//------------------------------------------------------------------------------
void vtkHybridPreIntegrationTable::PointAt(double u, double v[4]) const
{
  const int n = static_cast<int>(this->Points.size() / 4);
  u = std::min(std::max(u, 0.0), static_cast<double>(n - 1));
  const int k = std::min(static_cast<int>(std::floor(u)), n - 2);
  const double f = u - k;
  const float* p = this->Points.data();
  for (int c = 0; c < 4; ++c)
  {
    v[c] = p[4 * k + c] + f * (p[4 * k + 4 + c] - p[4 * k + c]);
  }
  v[3] = std::min(v[3], static_cast<double>(vtkHybridTransferFunctionTable::SigmaLimit));
}

//------------------------------------------------------------------------------
double vtkHybridPreIntegrationTable::OpaqueEntry(double uFront, double uBack) const
{
  // Where a ray going from uFront to uBack first meets an opaque interval.
  const int n = static_cast<int>(this->Points.size() / 4);
  const int k = std::min(static_cast<int>(std::floor(uFront)), n - 2);
  if (this->Opaque[k])
  {
    return uFront;
  }
  if (uBack > uFront)
  {
    const int m = this->NextOpaque[k];
    return m < 0 ? uFront : std::min(static_cast<double>(m), uBack);
  }
  const int m = this->PreviousOpaque[k];
  return m < 0 ? uFront : std::max(static_cast<double>(m + 1), uBack);
}

//------------------------------------------------------------------------------
void vtkHybridPreIntegrationTable::Average(double uFront, double uBack, double v[4]) const
{
  const int n = static_cast<int>(this->Points.size() / 4);
  if (n < 2)
  {
    v[0] = v[1] = v[2] = v[3] = 0.0;
    return;
  }
  const double lo = std::min(uFront, uBack), hi = std::max(uFront, uBack);
  const double du = hi - lo;
  if (!(du > 1e-9))
  {
    this->PointAt(uFront, v); // the limit of the average: the value at the scalar
    return;
  }
  const double limit = vtkHybridTransferFunctionTable::SigmaLimit;
  const Prefix a = this->PrefixAt(lo), b = this->PrefixAt(hi);
  const double dO = b.O - a.O;
  // The part of the step before it meets opacity 1 (all of it when it never does).
  const double end = dO > 0.0 ? this->OpaqueEntry(uFront, uBack) : uBack;
  const Prefix e = this->PrefixAt(end);
  const Prefix& f0 = uFront < uBack ? a : b;
  const double tauFinite = this->StepLength * std::fabs(e.S - f0.S) / du;
  v[3] = dO > 0.0 ? std::min(limit, (b.S - a.S + limit * dO) / du) : std::max(0.0, (b.S - a.S) / du);

  // Front to back over sub-intervals of [uFront, end], each with its exact optical depth (for
  // the nominal step length) and extinction-weighted color: what the step emits.
  const int parts = std::max(1, std::min(16, static_cast<int>(std::ceil(4.0 * tauFinite))));
  double rgb[3] = { 0.0, 0.0, 0.0 };
  double transmitted = 1.0;
  Prefix p = f0;
  for (int k = 1; k <= parts; ++k)
  {
    const Prefix q = this->PrefixAt(uFront + (end - uFront) * k / parts);
    const double dS = std::fabs(q.S - p.S);
    const double tau = this->StepLength * dS / du;
    if (dS > 0.0)
    {
      const double alpha = -std::expm1(-tau);
      for (int c = 0; c < 3; ++c)
      {
        rgb[c] += transmitted * alpha * std::fabs(q.K[c] - p.K[c]) / dS;
      }
      transmitted *= std::exp(-tau);
    }
    p = q;
  }
  double opacity = -std::expm1(-tauFinite);
  if (dO > 0.0)
  {
    double entry[4];
    this->PointAt(end, entry);
    for (int c = 0; c < 3; ++c)
    {
      rgb[c] += transmitted * entry[c]; // what is left of the ray ends in the opaque material
    }
    opacity = 1.0;
  }
  if (opacity > 1e-300)
  {
    for (int c = 0; c < 3; ++c)
    {
      v[c] = rgb[c] / opacity;
    }
  }
  else
  {
    double mid[4];
    this->PointAt(0.5 * (lo + hi), mid);
    std::copy(mid, mid + 3, v);
  }
  for (int c = 0; c < 3; ++c)
  {
    v[c] = std::min(std::max(v[c], 0.0), 1.0);
  }
}

//------------------------------------------------------------------------------
void vtkHybridPreIntegrationTable::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "Size: " << this->Size << "\n";
  os << indent << "Scale: " << this->Scale << "\n";
  os << indent << "Widening: " << this->Widening << "\n";
  os << indent << "StepLength: " << this->StepLength << "\n";
}
