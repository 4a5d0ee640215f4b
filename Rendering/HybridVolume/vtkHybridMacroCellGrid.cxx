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
  this->ComputeDistances();
  return this->NonEmpty;
}

//------------------------------------------------------------------------------
void vtkHybridMacroCellGrid::ChamferDistance(bool toEmpty, std::vector<uint8_t>& distance) const
{
  // Chebyshev (chessboard) distance in blocks to the nearest target block (a non-empty block,
  // or an empty one when `toEmpty`), capped at 255: two raster passes over the
  // 26-neighbourhood give it exactly. Blocks outside the grid are never targets.
  const int* g = this->GridDims;
  distance.resize(this->Empty.size());
  for (size_t id = 0; id < this->Empty.size(); ++id)
  {
    const bool target = toEmpty ? this->Empty[id] != 0 : this->Empty[id] == 0;
    distance[id] = target ? 0 : 255;
  }
  auto at = [g](int i, int j, int k) {
    return (static_cast<size_t>(k) * g[1] + j) * g[0] + i;
  };
  for (int pass = 0; pass < 2; ++pass)
  {
    const int s = pass == 0 ? 1 : -1;
    for (int kk = 0; kk < g[2]; ++kk)
    {
      const int k = pass == 0 ? kk : g[2] - 1 - kk;
      for (int jj = 0; jj < g[1]; ++jj)
      {
        const int j = pass == 0 ? jj : g[1] - 1 - jj;
        for (int ii = 0; ii < g[0]; ++ii)
        {
          const int i = pass == 0 ? ii : g[0] - 1 - ii;
          uint8_t& d = distance[at(i, j, k)];
          if (d == 0)
          {
            continue;
          }
          // The 13 neighbours already visited in this pass's scan order.
          for (int dk = -1; dk <= 0; ++dk)
          {
            for (int dj = -1; dj <= 1; ++dj)
            {
              for (int di = -1; di <= 1; ++di)
              {
                if (dk == 0 && (dj > 0 || (dj == 0 && di >= 0)))
                {
                  continue;
                }
                const int ni = i + s * di, nj = j + s * dj, nk = k + s * dk;
                if (ni < 0 || nj < 0 || nk < 0 || ni >= g[0] || nj >= g[1] || nk >= g[2])
                {
                  continue;
                }
                const int nd = distance[at(ni, nj, nk)] + 1;
                d = static_cast<uint8_t>(std::min<int>(d, std::min(nd, 255)));
              }
            }
          }
        }
      }
    }
  }
}

//------------------------------------------------------------------------------
void vtkHybridMacroCellGrid::ComputeDistances()
{
  this->ChamferDistance(false, this->Distance);
  this->ChamferDistance(true, this->FullDistance);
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
  const double nudge = 1e-9 * (tOut - tIn);
  int cell[3], step[3];
  double tMax[3], tDelta[3];
  // Start the 3D DDA at t (in the cell the ray is in just after t). False: outside the grid.
  auto enter = [&](double t) {
    for (int a = 0; a < 3; ++a)
    {
      const double p = q0[a] + (t + nudge) * dq[a];
      int c = static_cast<int>(std::floor(p / bs));
      if (t > tIn && (c < 0 || c >= this->GridDims[a]))
      {
        return false;
      }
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
    return true;
  };
  enter(tIn);
  double t = tIn;
  bool open = false;
  double segStart = 0.0;
  while (t < tOut)
  {
    const int a = tMax[0] < tMax[1] ? (tMax[0] < tMax[2] ? 0 : 2) : (tMax[1] < tMax[2] ? 1 : 2);
    const double tNext = std::min(tMax[a], tOut);
    const size_t id =
      (static_cast<size_t>(cell[2]) * this->GridDims[1] + cell[1]) * this->GridDims[0] + cell[0];
    const bool empty = this->Empty[id] != 0;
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
    const int reach = empty ? this->Distance[id] : this->FullDistance[id];
    if (reach >= 2)
    {
      // Every block within Chebyshev distance reach - 1 is of the same kind (empty, or
      // non-empty): jump to where the ray leaves that cube of blocks. An open segment stays
      // open across a non-empty cube; blocks outside the grid end the ray at tOut anyway.
      const int r = reach - 1;
      double tExit = std::numeric_limits<double>::infinity();
      for (int b = 0; b < 3; ++b)
      {
        if (dq[b] > 0.0)
        {
          tExit = std::min(tExit, ((cell[b] + r + 1) * bs - q0[b]) / dq[b]);
        }
        else if (dq[b] < 0.0)
        {
          tExit = std::min(tExit, ((cell[b] - r) * bs - q0[b]) / dq[b]);
        }
      }
      if (tExit > tNext)
      {
        t = std::min(tExit, tOut);
        if (t >= tOut || !enter(t))
        {
          break;
        }
        continue;
      }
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
