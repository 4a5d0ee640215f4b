#include "vtkHybridTransferFunctionTable.h"

#include "vtkColorTransferFunction.h"
#include "vtkObjectFactory.h"
#include "vtkPiecewiseFunction.h"
#include "vtkVolumeProperty.h"

#include <cmath>

vtkStandardNewMacro(vtkHybridTransferFunctionTable);

vtkHybridTransferFunctionTable::vtkHybridTransferFunctionTable() = default;
vtkHybridTransferFunctionTable::~vtkHybridTransferFunctionTable() = default;

//------------------------------------------------------------------------------
bool vtkHybridTransferFunctionTable::Update(vtkVolumeProperty* property, const double dataRange[2])
{
  if (!property)
  {
    return false;
  }
  vtkPiecewiseFunction* opacity = property->GetScalarOpacity(0);
  vtkColorTransferFunction* color =
    property->GetColorChannels(0) == 3 ? property->GetRGBTransferFunction(0) : nullptr;
  vtkPiecewiseFunction* gray =
    property->GetColorChannels(0) == 1 ? property->GetGrayTransferFunction(0) : nullptr;

  vtkMTimeType t = property->GetMTime();
  t = std::max(t, opacity->GetMTime());
  t = std::max(t, color ? color->GetMTime() : (gray ? gray->GetMTime() : 0));
  if (t == this->PropertyTime && property == this->LastProperty &&
    static_cast<int>(this->Table.size()) == 4 * this->Size && dataRange[0] == this->DataRange[0] &&
    dataRange[1] == this->DataRange[1])
  {
    return false;
  }
  this->PropertyTime = t;
  this->LastProperty = property;
  this->DataRange[0] = dataRange[0];
  this->DataRange[1] = dataRange[1];

  // The table spans the union of the functions' ranges; outside it the end values hold,
  // as vtkPiecewiseFunction and vtkColorTransferFunction clamp.
  double r[2];
  opacity->GetRange(r);
  double lo = r[0], hi = r[1];
  if (color)
  {
    color->GetRange(r);
    lo = std::min(lo, r[0]);
    hi = std::max(hi, r[1]);
  }
  else if (gray)
  {
    gray->GetRange(r);
    lo = std::min(lo, r[0]);
    hi = std::max(hi, r[1]);
  }
  if (!(hi > lo))
  {
    lo = std::min(lo, dataRange[0]);
    hi = std::max(hi, dataRange[1]);
    if (!(hi > lo))
    {
      hi = lo + 1.0;
    }
  }
  this->TableRange[0] = lo;
  this->TableRange[1] = hi;
  this->UnitDistance = property->GetScalarOpacityUnitDistance(0);
  if (!(this->UnitDistance > 0.0))
  {
    this->UnitDistance = 1.0;
  }

  const int n = this->Size;
  this->Table.assign(4 * n, 0.0f);
  for (int i = 0; i < n; ++i)
  {
    const double s = lo + (hi - lo) * i / (n - 1);
    double rgb[3] = { 1.0, 1.0, 1.0 };
    if (color)
    {
      color->GetColor(s, rgb);
    }
    else if (gray)
    {
      rgb[0] = rgb[1] = rgb[2] = gray->GetValue(s);
    }
    double a = opacity->GetValue(s);
    a = std::isfinite(a) ? std::min(std::max(a, 0.0), 1.0) : 0.0;
    double sigma = a >= 1.0 ? SigmaLimit : -std::log1p(-a) / this->UnitDistance;
    sigma = std::min(sigma, static_cast<double>(SigmaLimit));
    for (int c = 0; c < 3; ++c)
    {
      this->Table[4 * i + c] = static_cast<float>(std::min(std::max(rgb[c], 0.0), 1.0));
    }
    this->Table[4 * i + 3] = static_cast<float>(sigma);
  }

  // u = (s - lo) / (hi - lo) * (n - 1), s = d0 + sn * (d1 - d0)
  const double width = dataRange[1] - dataRange[0];
  const double k = (n - 1) / (hi - lo);
  this->Scale = static_cast<float>(width * k);
  this->Bias = static_cast<float>((dataRange[0] - lo) * k);
  this->BuildQueries();
  this->Modified();
  return true;
}

//------------------------------------------------------------------------------
void vtkHybridTransferFunctionTable::BuildQueries()
{
  const int n = this->Size;
  this->VisiblePrefix.assign(n + 1, 0);
  this->TransparentEntries = 0;
  this->MaxSigma = 0.0f;
  int firstVisible = -1, lastVisible = -1;
  for (int i = 0; i < n; ++i)
  {
    this->MaxSigma = std::max(this->MaxSigma, this->Table[4 * i + 3]);
    const bool visible = this->Table[4 * i + 3] > 0.0f;
    this->VisiblePrefix[i + 1] = this->VisiblePrefix[i] + (visible ? 1 : 0);
    if (visible)
    {
      firstVisible = firstVisible < 0 ? i : firstVisible;
      lastVisible = i;
    }
    else
    {
      ++this->TransparentEntries;
    }
  }
  // Normalized scalar of a texel coordinate: sn = (u - Bias) / Scale. Entries next to the
  // visible ones are included: a look-up rounds to them (and a linear one would blend them).
  auto toScalar = [this](double u) {
    return this->Scale != 0.0f ? static_cast<float>((u - this->Bias) / this->Scale) : 0.0f;
  };
  if (firstVisible < 0)
  {
    this->VisibleMin = 1.0f;
    this->VisibleMax = 0.0f;
  }
  else
  {
    float a = firstVisible == 0 ? -1e30f : toScalar(firstVisible - 1);
    float b = lastVisible == n - 1 ? 1e30f : toScalar(lastVisible + 1);
    if (this->Scale < 0.0f)
    {
      std::swap(a, b);
    }
    this->VisibleMin = a;
    this->VisibleMax = b;
  }

  // Sparse table for range-minimum queries of sigma.
  this->SparseMin.clear();
  std::vector<float> level(n);
  for (int i = 0; i < n; ++i)
  {
    level[i] = this->Table[4 * i + 3];
  }
  this->SparseMin.push_back(level);
  for (int k = 1; (1 << k) <= n; ++k)
  {
    const std::vector<float>& prev = this->SparseMin.back();
    std::vector<float> next(n - (1 << k) + 1);
    for (size_t i = 0; i < next.size(); ++i)
    {
      next[i] = std::min(prev[i], prev[i + (1 << (k - 1))]);
    }
    this->SparseMin.push_back(std::move(next));
  }
}

//------------------------------------------------------------------------------
void vtkHybridTransferFunctionTable::EntryRange(
  float snMin, float snMax, int& i0, int& i1, int widen) const
{
  float u0 = this->TexelCoordinate(snMin);
  float u1 = this->TexelCoordinate(snMax);
  if (u0 > u1)
  {
    std::swap(u0, u1);
  }
  i0 = std::max(static_cast<int>(std::floor(u0)) - widen, 0);
  i1 = std::min(static_cast<int>(std::ceil(u1)) + widen, this->Size - 1);
}

//------------------------------------------------------------------------------
float vtkHybridTransferFunctionTable::MinSigma(float snMin, float snMax, int widen) const
{
  if (this->SparseMin.empty())
  {
    return 0.0f;
  }
  int i0, i1;
  this->EntryRange(snMin, snMax, i0, i1, widen);
  const int len = i1 - i0 + 1;
  int k = 0;
  while ((2 << k) <= len)
  {
    ++k;
  }
  const std::vector<float>& level = this->SparseMin[k];
  return std::min(level[i0], level[i1 - (1 << k) + 1]);
}

//------------------------------------------------------------------------------
bool vtkHybridTransferFunctionTable::IsRangeVisible(float snMin, float snMax) const
{
  if (this->VisiblePrefix.empty())
  {
    return true;
  }
  int i0, i1;
  this->EntryRange(snMin, snMax, i0, i1);
  return this->VisiblePrefix[i1 + 1] - this->VisiblePrefix[i0] > 0;
}

//------------------------------------------------------------------------------
void vtkHybridTransferFunctionTable::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "Size: " << this->Size << "\n";
  os << indent << "TableRange: " << this->TableRange[0] << " " << this->TableRange[1] << "\n";
  os << indent << "UnitDistance: " << this->UnitDistance << "\n";
  os << indent << "TransparentEntries: " << this->TransparentEntries << "\n";
}
