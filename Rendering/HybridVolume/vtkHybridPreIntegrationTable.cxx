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
bool vtkHybridPreIntegrationTable::Update(vtkHybridTransferFunctionTable* table)
{
  const int n = table->GetSize();
  if (table->GetMTime() == this->SourceTime && this->SourceSize == this->Size &&
    static_cast<int>(this->Points.size()) == 4 * n && !this->Table.empty())
  {
    return false;
  }
  this->SourceTime = table->GetMTime();
  this->SourceSize = this->Size;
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
  const Prefix a = this->PrefixAt(lo), b = this->PrefixAt(hi);
  const double dS = b.S - a.S, dO = b.O - a.O;
  const double limit = vtkHybridTransferFunctionTable::SigmaLimit;
  if (dO > 0.0)
  {
    // Part of the interval has opacity 1: the step saturates there; its color is the
    // color where the ray meets that part.
    this->PointAt(this->OpaqueEntry(uFront, uBack), v);
    v[3] = std::min(limit, (dS + limit * dO) / du);
  }
  else
  {
    v[3] = std::max(0.0, dS / du);
    if (dS > 0.0)
    {
      for (int c = 0; c < 3; ++c)
      {
        v[c] = (b.K[c] - a.K[c]) / dS;
      }
    }
    else
    {
      double mid[4];
      this->PointAt(0.5 * (lo + hi), mid);
      std::copy(mid, mid + 3, v);
    }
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
}
