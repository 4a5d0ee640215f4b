#include "vtkHybridMacroCellGrid.h"

#include "vtkHybridScalarVolume.h"
#include "vtkHybridTransferFunctionTable.h"
#include "vtkObjectFactory.h"
#include "vtkSMPTools.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>

vtkStandardNewMacro(vtkHybridMacroCellGrid);

vtkHybridMacroCellGrid::vtkHybridMacroCellGrid() = default;
vtkHybridMacroCellGrid::~vtkHybridMacroCellGrid() = default;

//------------------------------------------------------------------------------
void vtkHybridMacroCellGrid::UpdateRanges(vtkHybridScalarVolume* volume)
{
  if (volume->GetBuildTime() == this->SourceTime && this->SourceBlockSize == this->BlockSize &&
    !this->Min.empty())
  {
    return;
  }
  const int* dims = volume->GetDimensions();
  const int bs = this->BlockSize;
  for (int a = 0; a < 3; ++a)
  {
    this->VolumeDims[a] = dims[a];
    this->GridDims[a] = std::max(1, (dims[a] - 1 + bs - 1) / bs);
  }
  const size_t n = static_cast<size_t>(this->GridDims[0]) * this->GridDims[1] * this->GridDims[2];
  this->Min.assign(n, 0.0f);
  this->Max.assign(n, 0.0f);
  this->Empty.assign(n, 0);
  const int* g = this->GridDims;
  vtkSMPTools::For(0, static_cast<vtkIdType>(n), [&](vtkIdType b, vtkIdType e) {
    for (vtkIdType id = b; id < e; ++id)
    {
      const int bi = static_cast<int>(id % g[0]);
      const int bj = static_cast<int>((id / g[0]) % g[1]);
      const int bk = static_cast<int>(id / (static_cast<vtkIdType>(g[0]) * g[1]));
      const int i0 = bi * bs, j0 = bj * bs, k0 = bk * bs;
      const int i1 = std::min(i0 + bs, dims[0] - 1);
      const int j1 = std::min(j0 + bs, dims[1] - 1);
      const int k1 = std::min(k0 + bs, dims[2] - 1);
      float lo = std::numeric_limits<float>::max(), hi = -lo;
      for (int k = k0; k <= k1; ++k)
      {
        for (int j = j0; j <= j1; ++j)
        {
          for (int i = i0; i <= i1; ++i)
          {
            const float v = volume->At(i, j, k);
            lo = v < lo ? v : lo;
            hi = v > hi ? v : hi;
          }
        }
      }
      this->Min[id] = lo;
      this->Max[id] = hi;
    }
  });
  this->SourceTime = volume->GetBuildTime();
  this->SourceBlockSize = bs;
  this->Modified();
  this->RangesTime = this->GetMTime();
}

//------------------------------------------------------------------------------
vtkIdType vtkHybridMacroCellGrid::Classify(vtkHybridTransferFunctionTable* table, int mode)
{
  const vtkIdType n = static_cast<vtkIdType>(this->Empty.size());
  std::atomic<vtkIdType> nonEmpty(0);
  const float vmin = table->GetVisibleMin();
  const float vmax = table->GetVisibleMax();
  vtkSMPTools::For(0, n, [&](vtkIdType b, vtkIdType e) {
    vtkIdType local = 0;
    for (vtkIdType id = b; id < e; ++id)
    {
      bool visible;
      switch (mode)
      {
        case MAXIMUM:
          visible = vmin <= vmax && this->Max[id] >= vmin;
          break;
        case MINIMUM:
          visible = vmin <= vmax && this->Min[id] <= vmax;
          break;
        default:
          visible = table->IsRangeVisible(this->Min[id], this->Max[id]);
      }
      this->Empty[id] = visible ? 0 : 1;
      local += visible ? 1 : 0;
    }
    nonEmpty += local;
  });
  this->NonEmpty = nonEmpty;
  return this->NonEmpty;
}

//------------------------------------------------------------------------------
void vtkHybridMacroCellGrid::Traverse(const double q0[3], const double dq[3], double tIn,
  double tOut, std::vector<double>& segments) const
{
  if (!(tOut > tIn) || this->Empty.empty())
  {
    return;
  }
  const double bs = this->BlockSize;
  int cell[3], step[3];
  double tMax[3], tDelta[3];
  const double tMid = tIn + 1e-9 * (tOut - tIn);
  for (int a = 0; a < 3; ++a)
  {
    const double p = q0[a] + tMid * dq[a];
    int c = static_cast<int>(std::floor(p / bs));
    c = std::min(std::max(c, 0), this->GridDims[a] - 1);
    cell[a] = c;
    if (dq[a] > 0.0)
    {
      step[a] = 1;
      tMax[a] = ((c + 1) * bs - q0[a]) / dq[a];
      tDelta[a] = bs / dq[a];
    }
    else if (dq[a] < 0.0)
    {
      step[a] = -1;
      tMax[a] = (c * bs - q0[a]) / dq[a];
      tDelta[a] = -bs / dq[a];
    }
    else
    {
      step[a] = 0;
      tMax[a] = std::numeric_limits<double>::infinity();
      tDelta[a] = std::numeric_limits<double>::infinity();
    }
  }
  double t = tIn;
  bool open = false;
  double segStart = 0.0;
  while (t < tOut)
  {
    const int a = tMax[0] < tMax[1] ? (tMax[0] < tMax[2] ? 0 : 2) : (tMax[1] < tMax[2] ? 1 : 2);
    const double tNext = std::min(tMax[a], tOut);
    const bool empty = this->IsEmpty(cell[0], cell[1], cell[2]);
    if (!empty && !open)
    {
      open = true;
      segStart = t;
    }
    else if (empty && open)
    {
      open = false;
      segments.push_back(segStart);
      segments.push_back(t);
    }
    t = tNext;
    if (t >= tOut)
    {
      break;
    }
    cell[a] += step[a];
    if (cell[a] < 0 || cell[a] >= this->GridDims[a])
    {
      break;
    }
    tMax[a] += tDelta[a];
  }
  if (open)
  {
    segments.push_back(segStart);
    segments.push_back(std::min(t, tOut));
  }
}

//------------------------------------------------------------------------------
void vtkHybridMacroCellGrid::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "BlockSize: " << this->BlockSize << "\n";
  os << indent << "GridDims: " << this->GridDims[0] << " " << this->GridDims[1] << " "
     << this->GridDims[2] << "\n";
  os << indent << "NonEmpty: " << this->NonEmpty << " of " << this->Empty.size() << "\n";
}
