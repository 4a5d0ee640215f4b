#include "vtkHybridRayGenerator.h"

#include "vtkHybridMacroCellGrid.h"
#include "vtkObjectFactory.h"
#include "vtkSMPThreadLocal.h"
#include "vtkSMPTools.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

vtkStandardNewMacro(vtkHybridRayGenerator);

namespace
{
void Transform(const double m[16], const double in[4], double out[4])
{
  for (int r = 0; r < 4; ++r)
  {
    out[r] = m[4 * r] * in[0] + m[4 * r + 1] * in[1] + m[4 * r + 2] * in[2] + m[4 * r + 3] * in[3];
  }
}

// A fixed pseudo-random number in [0, 1) for a pixel (integer hash, no state).
double PixelHash(int x, int y)
{
  uint32_t h = static_cast<uint32_t>(x) * 0x8da6b343u ^ static_cast<uint32_t>(y) * 0xd8163841u;
  h ^= h >> 15;
  h *= 0x2c1b3c6du;
  h ^= h >> 12;
  h *= 0x297a2d39u;
  h ^= h >> 15;
  return (h >> 8) * (1.0 / 16777216.0);
}

// Clip [t0, t1] of p(t) = o + t d by the box; returns false when nothing is left.
bool ClipBox(const double o[3], const double d[3], const double* box, double& t0, double& t1)
{
  for (int a = 0; a < 3; ++a)
  {
    const double lo = box[2 * a], hi = box[2 * a + 1];
    if (d[a] == 0.0)
    {
      if (o[a] < lo || o[a] > hi)
      {
        return false;
      }
      continue;
    }
    double ta = (lo - o[a]) / d[a];
    double tb = (hi - o[a]) / d[a];
    if (ta > tb)
    {
      std::swap(ta, tb);
    }
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
  }
  return t1 > t0;
}
}

struct vtkHybridRayGenerator::RowOutput
{
  std::vector<float> Segments; // the row's segments (tile-local indices are fixed up later)
  std::vector<vtkHybridHoleRay> Holes;
  vtkIdType Rays = 0;
  double SlabSamples = 0, PlannedSamples = 0, BoxSamples = 0, LongestRay = 0, LongestHole = 0;
  void Clear()
  {
    this->Segments.clear();
    this->Holes.clear();
    this->Rays = 0;
    this->SlabSamples = this->PlannedSamples = this->BoxSamples = 0;
    this->LongestRay = this->LongestHole = 0;
  }
};

// Per-thread scratch space of one ray (no allocation per pixel).
struct vtkHybridRayGenerator::RayScratch
{
  std::vector<double> Intervals, Merged, Spans;
  std::vector<std::pair<double, double>> Pairs;
};

vtkHybridRayGenerator::vtkHybridRayGenerator()
{
  for (int i = 0; i < 16; ++i)
  {
    this->NDCToWorld[i] = this->WorldToIndex[i] = (i % 5 == 0) ? 1.0 : 0.0;
  }
}
vtkHybridRayGenerator::~vtkHybridRayGenerator() = default;

void vtkHybridRayGenerator::SetNDCToWorld(const double m[16])
{
  std::copy(m, m + 16, this->NDCToWorld);
}
void vtkHybridRayGenerator::SetWorldToIndex(const double m[16])
{
  std::copy(m, m + 16, this->WorldToIndex);
}

//------------------------------------------------------------------------------
void vtkHybridRayGenerator::Generate(vtkHybridRayTile& tile)
{
  const size_t pixels = static_cast<size_t>(tile.Width) * tile.Height;
  tile.Index.assign(vtkHybridRayTile::IndexComponents * pixels, 0);
  tile.Holes.clear();
  tile.PredictedSaturated.clear();
  if (this->Rows.size() < static_cast<size_t>(tile.Height))
  {
    this->Rows.resize(tile.Height);
  }
  vtkSMPThreadLocal<RayScratch> scratch;
  vtkSMPTools::For(0, tile.Height, [&](vtkIdType b, vtkIdType e) {
    RayScratch& local = scratch.Local();
    for (vtkIdType r = b; r < e; ++r)
    {
      this->Rows[r].Clear();
      this->GenerateRow(tile, static_cast<int>(r), this->Rows[r], local);
    }
  });

  // Concatenate the rows: segment offsets first, then the copies and index fix-ups in parallel.
  std::vector<size_t> offset(tile.Height + 1, 0);
  tile.Rays = 0;
  tile.SlabSamples = tile.PlannedSamples = tile.BoxSamples = 0;
  tile.LongestRay = tile.LongestHole = 0;
  size_t holes = 0;
  for (int r = 0; r < tile.Height; ++r)
  {
    const RowOutput& row = this->Rows[r];
    offset[r + 1] = offset[r] + row.Segments.size() / vtkHybridRayTile::SegmentFloats;
    holes += row.Holes.size();
    tile.Rays += row.Rays;
    tile.SlabSamples += row.SlabSamples;
    tile.PlannedSamples += row.PlannedSamples;
    tile.BoxSamples += row.BoxSamples;
    tile.LongestRay = std::max(tile.LongestRay, row.LongestRay);
    tile.LongestHole = std::max(tile.LongestHole, row.LongestHole);
  }
  tile.Segments.resize(offset[tile.Height] * vtkHybridRayTile::SegmentFloats);
  vtkSMPTools::For(0, tile.Height, [&](vtkIdType b, vtkIdType e) {
    for (vtkIdType r = b; r < e; ++r)
    {
      RowOutput& row = this->Rows[r];
      std::copy(row.Segments.begin(), row.Segments.end(),
        tile.Segments.begin() + offset[r] * vtkHybridRayTile::SegmentFloats);
      const int base = static_cast<int>(offset[r]);
      int32_t* index = &tile.Index[vtkHybridRayTile::IndexComponents * static_cast<size_t>(r) * tile.Width];
      for (int c = 0; c < tile.Width; ++c)
      {
        if (index[vtkHybridRayTile::IndexComponents * c + 1] > 0)
        {
          index[vtkHybridRayTile::IndexComponents * c] += base;
        }
      }
      for (vtkHybridHoleRay& h : row.Holes)
      {
        h.Segment += base;
      }
    }
  });
  tile.Holes.reserve(holes);
  for (int r = 0; r < tile.Height; ++r)
  {
    tile.Holes.insert(tile.Holes.end(), this->Rows[r].Holes.begin(), this->Rows[r].Holes.end());
  }
}

//------------------------------------------------------------------------------
bool vtkHybridRayGenerator::ClipRay(
  int px, int py, double q0[3], double dq[3], double& tMin, double& tMax) const
{
  const double nx = 2.0 * (px + 0.5) / this->Width - 1.0;
  const double ny = 2.0 * (py + 0.5) / this->Height - 1.0;
  const double ndcNear[4] = { nx, ny, -1.0, 1.0 }, ndcFar[4] = { nx, ny, 1.0, 1.0 };
  double pn[4], pf[4];
  Transform(this->NDCToWorld, ndcNear, pn);
  Transform(this->NDCToWorld, ndcFar, pf);
  if (pn[3] == 0.0 || pf[3] == 0.0)
  {
    return false;
  }
  double dir[3], len2 = 0.0;
  for (int a = 0; a < 3; ++a)
  {
    pn[a] /= pn[3];
    pf[a] /= pf[3];
    dir[a] = pf[a] - pn[a];
    len2 += dir[a] * dir[a];
  }
  const double far = std::sqrt(len2);
  if (!(far > 0.0) || !std::isfinite(far))
  {
    return false;
  }
  for (double& c : dir)
  {
    c /= far;
  }
  tMin = 0.0;
  tMax = far;

  // Opaque geometry.
  if (this->Depth)
  {
    const float z = this->Depth[static_cast<size_t>(py) * this->Width + px];
    if (z < 1.0f)
    {
      const double ndc[4] = { nx, ny, 2.0 * z - 1.0, 1.0 };
      double p[4];
      Transform(this->NDCToWorld, ndc, p);
      if (p[3] != 0.0)
      {
        double t = 0.0;
        for (int a = 0; a < 3; ++a)
        {
          t += (p[a] / p[3] - pn[a]) * dir[a];
        }
        tMax = std::min(tMax, t);
      }
    }
  }
  // Clipping planes (world space).
  for (size_t p = 0; p + 3 < this->Planes.size(); p += 4)
  {
    const double* pl = &this->Planes[p];
    const double s0 = pl[0] * pn[0] + pl[1] * pn[1] + pl[2] * pn[2] + pl[3];
    const double ds = pl[0] * dir[0] + pl[1] * dir[1] + pl[2] * dir[2];
    if (ds == 0.0)
    {
      if (s0 < 0.0)
      {
        return false;
      }
      continue;
    }
    const double t = -s0 / ds;
    if (ds > 0.0)
    {
      tMin = std::max(tMin, t);
    }
    else
    {
      tMax = std::min(tMax, t);
    }
    if (!(tMax > tMin))
    {
      return false;
    }
  }
  if (!(tMax > tMin))
  {
    return false;
  }
  // Index space.
  const double pn1[4] = { pn[0], pn[1], pn[2], 1.0 }, dir0[4] = { dir[0], dir[1], dir[2], 0.0 };
  double q[4], d[4];
  Transform(this->WorldToIndex, pn1, q);
  Transform(this->WorldToIndex, dir0, d);
  for (int a = 0; a < 3; ++a)
  {
    q0[a] = q[a];
    dq[a] = d[a];
  }
  return true;
}

//------------------------------------------------------------------------------
void vtkHybridRayGenerator::GenerateRow(
  vtkHybridRayTile& tile, int row, RowOutput& out, RayScratch& scratch) const
{
  const int py = tile.Y0 + row;
  const double d = this->SampleDistance;
  const double slabSteps = this->SlabSteps;
  std::vector<double>& intervals = scratch.Intervals;
  std::vector<double>& merged = scratch.Merged;
  std::vector<double>& spans = scratch.Spans;
  for (int col = 0; col < tile.Width; ++col)
  {
    const int px = tile.X0 + col;
    double q0[3], dq[3], tMin, tMax;
    if (!this->ClipRay(px, py, q0, dq, tMin, tMax))
    {
      continue;
    }
    intervals.clear();
    for (size_t b = 0; b + 5 < this->Boxes.size(); b += 6)
    {
      double t0 = tMin, t1 = tMax;
      if (ClipBox(q0, dq, &this->Boxes[b], t0, t1))
      {
        intervals.push_back(t0);
        intervals.push_back(t1);
      }
    }
    if (intervals.empty())
    {
      continue;
    }
    // Union of the box intervals, front to back (one box: nothing to merge).
    const std::vector<double>* boxSpans = &intervals;
    if (intervals.size() > 2)
    {
      merged.clear();
      scratch.Pairs.clear();
      for (size_t i = 0; i < intervals.size(); i += 2)
      {
        scratch.Pairs.emplace_back(intervals[i], intervals[i + 1]);
      }
      std::sort(scratch.Pairs.begin(), scratch.Pairs.end());
      for (const auto& v : scratch.Pairs)
      {
        if (!merged.empty() && v.first <= merged.back())
        {
          merged.back() = std::max(merged.back(), v.second);
        }
        else
        {
          merged.push_back(v.first);
          merged.push_back(v.second);
        }
      }
      boxSpans = &merged;
    }
    spans.clear();
    for (size_t i = 0; i < boxSpans->size(); i += 2)
    {
      const double a = (*boxSpans)[i], b = (*boxSpans)[i + 1];
      out.BoxSamples += std::ceil((b - a) / d);
      if (this->Grid)
      {
        this->Grid->Traverse(q0, dq, a, b, spans);
      }
      else
      {
        spans.push_back(a);
        spans.push_back(b);
      }
    }

    // Steps of each segment; the first SlabSteps of the ray feed the slab, the rest the holes.
    const double offset = this->PreIntegration ? 0.0 : (this->Jitter ? PixelHash(px, py) : 0.5);
    const int first = static_cast<int>(out.Segments.size() / vtkHybridRayTile::SegmentFloats);
    int count = 0;
    double total = 0.0;
    vtkHybridHoleRay hole;
    bool isHole = false;
    for (size_t i = 0; i < spans.size(); i += 2)
    {
      const double L = spans[i + 1] - spans[i];
      if (!(L > 0.0))
      {
        continue;
      }
      const double n = std::max(1.0, std::ceil(L / d - 1e-9));
      if (n > 16777216.0)
      {
        continue; // beyond float-exact counts: the caller limits the sample distance
      }
      const double ds = L / n;
      const double t = spans[i] + offset * ds;
      out.Segments.insert(out.Segments.end(),
        { static_cast<float>(q0[0] + t * dq[0]), static_cast<float>(q0[1] + t * dq[1]),
          static_cast<float>(q0[2] + t * dq[2]), static_cast<float>(n),
          static_cast<float>(dq[0] * ds), static_cast<float>(dq[1] * ds),
          static_cast<float>(dq[2] * ds), static_cast<float>(ds) });
      if (!isHole && total + n > slabSteps)
      {
        isHole = true;
        hole.Segment = first + count;
        hole.Skip = static_cast<int>(slabSteps - total);
      }
      ++count;
      total += n;
    }
    if (count == 0)
    {
      continue;
    }
    int32_t* index =
      &tile.Index[vtkHybridRayTile::IndexComponents * (static_cast<size_t>(row) * tile.Width + col)];
    index[0] = first; // tile-local after the rows are concatenated
    index[1] = count;
    index[2] = static_cast<int32_t>(std::min(total, 2147483647.0));
    ++out.Rays;
    out.PlannedSamples += total;
    out.SlabSamples += std::min(total, slabSteps);
    out.LongestRay = std::max(out.LongestRay, total);
    if (isHole)
    {
      hole.X = px;
      hole.Y = py;
      hole.RemainingSamples = total - slabSteps;
      out.LongestHole = std::max(out.LongestHole, hole.RemainingSamples);
      out.Holes.push_back(hole);
    }
  }
}

//------------------------------------------------------------------------------
void vtkHybridRayGenerator::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "Viewport: " << this->Width << " x " << this->Height << "\n";
  os << indent << "SampleDistance: " << this->SampleDistance << "\n";
  os << indent << "SlabSteps: " << this->SlabSteps << "\n";
  os << indent << "Boxes: " << this->Boxes.size() / 6 << "\n";
  os << indent << "Planes: " << this->Planes.size() / 4 << "\n";
  os << indent << "Jitter: " << this->Jitter << "\n";
  os << indent << "PreIntegration: " << this->PreIntegration << "\n";
}
