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
  this->Modified();
  this->ClassifyTime = this->GetMTime();
  return this->NonEmpty;
}

//------------------------------------------------------------------------------
void vtkHybridMacroCellGrid::Layer::ComputeDistances()
{
  // Chebyshev (chessboard) distance in blocks to the nearest block of the other kind (for an
  // empty block the nearest non-empty one, and the reverse), capped at 255: two raster passes
  // over the 26-neighbourhood give it exactly. Blocks outside the layer count as neither.
  const int* g = this->Dims;
  auto at = [g](int i, int j, int k) {
    return (static_cast<size_t>(k) * g[1] + j) * g[0] + i;
  };
  for (int kind = 0; kind < 2; ++kind)
  {
    std::vector<uint8_t>& distance = kind == 0 ? this->ToNonEmpty : this->ToEmpty;
    distance.resize(this->Empty.size());
    for (size_t id = 0; id < this->Empty.size(); ++id)
    {
      const bool target = kind == 0 ? this->Empty[id] == 0 : this->Empty[id] != 0;
      distance[id] = target ? 0 : 255;
    }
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
}

//------------------------------------------------------------------------------
void vtkHybridMacroCellGrid::ComputeDistances()
{
  // The exact layer is the classification itself.
  Layer& exact = this->Exact;
  std::copy(this->GridDims, this->GridDims + 3, exact.Dims);
  exact.Offset = 0;
  exact.Empty = this->Empty;
  exact.ComputeDistances();

  // The dilated layer has a ring of one block around the grid; a block of it is empty when it
  // and its 26 neighbours are (outside the grid everything is empty).
  Layer& dilated = this->Dilated;
  const int* g = this->GridDims;
  for (int a = 0; a < 3; ++a)
  {
    dilated.Dims[a] = g[a] + 2;
  }
  dilated.Offset = -1;
  const int* d = dilated.Dims;
  dilated.Empty.assign(static_cast<size_t>(d[0]) * d[1] * d[2], 1);
  for (int k = 0; k < g[2]; ++k)
  {
    for (int j = 0; j < g[1]; ++j)
    {
      for (int i = 0; i < g[0]; ++i)
      {
        if (this->Empty[(static_cast<size_t>(k) * g[1] + j) * g[0] + i])
        {
          continue;
        }
        // Block (i, j, k) is (i + 1, j + 1, k + 1) in the dilated layer: mark its 27.
        for (int dk = 0; dk < 3; ++dk)
        {
          for (int dj = 0; dj < 3; ++dj)
          {
            for (int di = 0; di < 3; ++di)
            {
              dilated.Empty[(static_cast<size_t>(k + dk) * d[1] + j + dj) * d[0] + i + di] = 0;
            }
          }
        }
      }
    }
  }
  dilated.ComputeDistances();
}

//------------------------------------------------------------------------------
void vtkHybridMacroCellGrid::Traverse(const double q0[3], const double dq[3], double tIn,
  double tOut, std::vector<double>& segments) const
{
  this->TraverseLayer(this->Exact, q0, dq, tIn, tOut, segments);
}

//------------------------------------------------------------------------------
void vtkHybridMacroCellGrid::TraverseDilated(const double q0[3], const double dq[3], double tIn,
  double tOut, std::vector<double>& segments) const
{
  // Only the part of the ray inside the dilated layer can be non-empty.
  const double bs = this->BlockSize;
  for (int a = 0; a < 3; ++a)
  {
    const double lo = -bs, hi = (this->GridDims[a] + 1) * bs;
    if (dq[a] == 0.0)
    {
      if (q0[a] < lo || q0[a] > hi)
      {
        return;
      }
      continue;
    }
    double ta = (lo - q0[a]) / dq[a], tb = (hi - q0[a]) / dq[a];
    if (ta > tb)
    {
      std::swap(ta, tb);
    }
    tIn = std::max(tIn, ta);
    tOut = std::min(tOut, tb);
  }
  this->TraverseLayer(this->Dilated, q0, dq, tIn, tOut, segments);
}

//------------------------------------------------------------------------------
double vtkHybridMacroCellGrid::SkipEmpty(const double q0[3], const double dq[3],
  const double invDq[3], double t, double tEnd, int maxBlocks) const
{
  // A plain DDA over the exact blocks from t toward tEnd (either direction).
  const Layer& layer = this->Exact;
  const int* g = layer.Dims;
  const double bs = this->BlockSize;
  const double invBs = 1.0 / bs;
  const bool forward = tEnd >= t;
  const double span = forward ? tEnd - t : t - tEnd;
  if (!(span > 0.0) || layer.Empty.empty())
  {
    return t;
  }
  const double nudge = forward ? 1e-9 * span : -1e-9 * span;
  const double inf = std::numeric_limits<double>::infinity();
  int cell[3], step[3];
  double tMax[3], tDelta[3];
  long long id = 0;
  const long long stride[3] = { 1, g[0], static_cast<long long>(g[0]) * g[1] };
  for (int a = 0; a < 3; ++a)
  {
    const double p = q0[a] + t * dq[a];
    const int c = static_cast<int>(std::floor((p + nudge * dq[a]) * invBs));
    if (c < 0 || c >= g[a])
    {
      return t; // outside the grid: nothing known, keep the span
    }
    cell[a] = c;
    id += c * stride[a];
    const double d = forward ? dq[a] : -dq[a];
    const double inv = forward ? invDq[a] : -invDq[a];
    step[a] = d > 0.0 ? 1 : (d < 0.0 ? -1 : 0);
    // Distance (in |t|) from t to the block's exit face along this axis.
    tMax[a] = step[a] > 0 ? ((c + 1) * bs - p) * inv : step[a] < 0 ? (c * bs - p) * inv : inf;
    tDelta[a] = step[a] != 0 ? bs * std::fabs(inv) : inf;
  }
  const uint8_t* empty = layer.Empty.data();
  double travelled = 0.0;
  for (int k = 0; k < maxBlocks; ++k)
  {
    if (!empty[id])
    {
      return forward ? t + travelled : t - travelled;
    }
    const int a = tMax[0] < tMax[1] ? (tMax[0] < tMax[2] ? 0 : 2) : (tMax[1] < tMax[2] ? 1 : 2);
    travelled = tMax[a];
    cell[a] += step[a];
    if (travelled >= span || cell[a] < 0 || cell[a] >= g[a])
    {
      return tEnd; // empty to the end, or beyond the grid
    }
    id += step[a] * stride[a];
    tMax[a] += tDelta[a];
  }
  return forward ? t + travelled : t - travelled;
}

//------------------------------------------------------------------------------
void vtkHybridMacroCellGrid::TraverseLayer(const Layer& layer, const double q0[3],
  const double dq[3], double tIn, double tOut, std::vector<double>& segments) const
{
  if (!(tOut > tIn) || layer.Empty.empty())
  {
    return;
  }
  const double bs = this->BlockSize;
  const double invBs = 1.0 / bs;
  const int* g = layer.Dims;
  const double origin = layer.Offset * bs; // index-space position of the layer's block 0
  const long long stride[3] = { 1, g[0], static_cast<long long>(g[0]) * g[1] };
  const double nudge = 1e-9 * (tOut - tIn);
  const double inf = std::numeric_limits<double>::infinity();
  double p0[3], invD[3], tDelta[3];
  int step[3];
  for (int a = 0; a < 3; ++a)
  {
    p0[a] = q0[a] - origin;
    step[a] = dq[a] > 0.0 ? 1 : (dq[a] < 0.0 ? -1 : 0);
    invD[a] = step[a] != 0 ? 1.0 / dq[a] : 0.0;
    tDelta[a] = step[a] != 0 ? bs * std::fabs(invD[a]) : inf;
  }
  int cell[3];
  double tMax[3];
  long long id = 0;
  // Start the 3D DDA at t (in the cell the ray is in just after t). False: outside the layer.
  auto enter = [&](double t) {
    id = 0;
    for (int a = 0; a < 3; ++a)
    {
      const double p = p0[a] + (t + nudge) * dq[a];
      int c = static_cast<int>(std::floor(p * invBs));
      if (t > tIn && (c < 0 || c >= g[a]))
      {
        return false;
      }
      c = std::min(std::max(c, 0), g[a] - 1);
      cell[a] = c;
      id += c * stride[a];
      tMax[a] = step[a] > 0 ? ((c + 1) * bs - p0[a]) * invD[a]
        : step[a] < 0       ? (c * bs - p0[a]) * invD[a]
                            : inf;
    }
    return true;
  };
  enter(tIn);
  const uint8_t* emptyFlags = layer.Empty.data();
  const uint8_t* toNonEmpty = layer.ToNonEmpty.data();
  const uint8_t* toEmpty = layer.ToEmpty.data();
  double t = tIn;
  bool open = false;
  double segStart = 0.0;
  while (t < tOut)
  {
    const bool empty = emptyFlags[id] != 0;
    if (empty == open)
    {
      // A transition: a segment starts at t, or ends at t.
      if (open)
      {
        segments.push_back(segStart);
        segments.push_back(t);
      }
      else
      {
        segStart = t;
      }
      open = !open;
    }
    const int reach = empty ? toNonEmpty[id] : toEmpty[id];
    const int a = tMax[0] < tMax[1] ? (tMax[0] < tMax[2] ? 0 : 2) : (tMax[1] < tMax[2] ? 1 : 2);
    if (reach >= 2)
    {
      // Every block within Chebyshev distance reach - 1 is of the same kind (empty, or
      // non-empty): jump to where the ray leaves that cube of blocks. An open segment stays
      // open across a non-empty cube; blocks outside the layer end the ray at tOut anyway.
      const int r = reach - 1;
      double tExit = inf;
      for (int b = 0; b < 3; ++b)
      {
        if (step[b] != 0)
        {
          const int face = step[b] > 0 ? cell[b] + r + 1 : cell[b] - r;
          tExit = std::min(tExit, (face * bs - p0[b]) * invD[b]);
        }
      }
      if (tExit > tMax[a])
      {
        t = std::min(tExit, tOut);
        if (t >= tOut || !enter(t))
        {
          break;
        }
        continue;
      }
    }
    t = tMax[a];
    if (t >= tOut)
    {
      break;
    }
    cell[a] += step[a];
    if (cell[a] < 0 || cell[a] >= g[a])
    {
      break;
    }
    id += step[a] * stride[a];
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
