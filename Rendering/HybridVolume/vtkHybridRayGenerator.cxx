#include "vtkHybridRayGenerator.h"

#include "vtkHybridMacroCellGrid.h"
#include "vtkObjectFactory.h"
#include "vtkSMPThreadLocal.h"
#include "vtkSMPTools.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <atomic>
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

// One ray of a packet, clipped: index-space origin and direction per world unit, the world
// length of the near-far segment, and its non-empty box intervals (pairs of t, front to back).
struct vtkHybridRayGenerator::PacketRay
{
  bool Valid = false;
  double Q0[3], DQ[3], Far = 1.0;
  double Box[16]; // up to 8 intervals after merging; more fall back to per-ray traversal
  int Intervals = 0;
  bool Overflow = false;
};

// Per-thread scratch space (no allocation per pixel).
struct vtkHybridRayGenerator::RayScratch
{
  std::vector<double> Intervals, Merged, Spans, PacketSpans;
  std::vector<std::pair<double, double>> Pairs;
  std::vector<PacketRay> Rays;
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
  const int p = this->Grid ? std::max(1, this->PacketSize) : 1;
  const int packetRows = (tile.Height + p - 1) / p;
  vtkSMPThreadLocal<RayScratch> scratch;
  this->PacketsTraversed = 0;
  this->PacketsRefused = 0;
  std::atomic<long long> traversed(0), refused(0);
  vtkSMPTools::For(0, packetRows, [&](vtkIdType b, vtkIdType e) {
    RayScratch& local = scratch.Local();
    long long t = 0, r = 0;
    for (vtkIdType pr = b; pr < e; ++pr)
    {
      const int row0 = static_cast<int>(pr) * p;
      const int rows = std::min(p, tile.Height - row0);
      for (int k = 0; k < rows; ++k)
      {
        this->Rows[row0 + k].Clear();
      }
      for (int col0 = 0; col0 < tile.Width; col0 += p)
      {
        const int cols = std::min(p, tile.Width - col0);
        const int how = this->GeneratePacket(tile, row0, rows, col0, cols, local);
        t += how == 1 ? 1 : 0;
        r += how == 2 ? 1 : 0;
      }
    }
    traversed += t;
    refused += r;
  });
  this->PacketsTraversed = traversed;
  this->PacketsRefused = refused;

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
bool vtkHybridRayGenerator::RayThrough(
  double px, double py, double pn[3], double dir[3], double& far) const
{
  const double nx = 2.0 * (px + 0.5) / this->Width - 1.0;
  const double ny = 2.0 * (py + 0.5) / this->Height - 1.0;
  const double ndcNear[4] = { nx, ny, -1.0, 1.0 }, ndcFar[4] = { nx, ny, 1.0, 1.0 };
  double hn[4], hf[4];
  Transform(this->NDCToWorld, ndcNear, hn);
  Transform(this->NDCToWorld, ndcFar, hf);
  if (hn[3] == 0.0 || hf[3] == 0.0)
  {
    return false;
  }
  double len2 = 0.0;
  for (int a = 0; a < 3; ++a)
  {
    pn[a] = hn[a] / hn[3];
    dir[a] = hf[a] / hf[3] - pn[a];
    len2 += dir[a] * dir[a];
  }
  far = std::sqrt(len2);
  if (!(far > 0.0) || !std::isfinite(far))
  {
    return false;
  }
  for (int a = 0; a < 3; ++a)
  {
    dir[a] /= far;
  }
  return true;
}

//------------------------------------------------------------------------------
void vtkHybridRayGenerator::ToIndex(const double pn[3], const double dir[3], double q0[3],
  double dq[3]) const
{
  const double pn1[4] = { pn[0], pn[1], pn[2], 1.0 }, dir0[4] = { dir[0], dir[1], dir[2], 0.0 };
  double q[4], d[4];
  Transform(this->WorldToIndex, pn1, q);
  Transform(this->WorldToIndex, dir0, d);
  for (int a = 0; a < 3; ++a)
  {
    q0[a] = q[a];
    dq[a] = d[a];
  }
}

//------------------------------------------------------------------------------
bool vtkHybridRayGenerator::ClipRay(int px, int py, double q0[3], double dq[3], double& tMin,
  double& tMax, double& far) const
{
  double pn[3], dir[3];
  if (!this->RayThrough(px, py, pn, dir, far))
  {
    return false;
  }
  tMin = 0.0;
  tMax = far;

  // Opaque geometry.
  if (this->Depth)
  {
    const float z = this->Depth[static_cast<size_t>(py) * this->Width + px];
    if (z < 1.0f)
    {
      const double nx = 2.0 * (px + 0.5) / this->Width - 1.0;
      const double ny = 2.0 * (py + 0.5) / this->Height - 1.0;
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
  this->ToIndex(pn, dir, q0, dq);
  return true;
}

//------------------------------------------------------------------------------
bool vtkHybridRayGenerator::BoxIntervals(const double q0[3], const double dq[3], double tMin,
  double tMax, RayScratch& scratch, std::vector<double>& out) const
{
  std::vector<double>& intervals = scratch.Intervals;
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
  out.clear();
  if (intervals.size() <= 2)
  {
    out = intervals;
    return !out.empty();
  }
  // Union of the box intervals (cropping regions), front to back.
  scratch.Pairs.clear();
  for (size_t i = 0; i < intervals.size(); i += 2)
  {
    scratch.Pairs.emplace_back(intervals[i], intervals[i + 1]);
  }
  std::sort(scratch.Pairs.begin(), scratch.Pairs.end());
  for (const auto& v : scratch.Pairs)
  {
    if (!out.empty() && v.first <= out.back())
    {
      out.back() = std::max(out.back(), v.second);
    }
    else
    {
      out.push_back(v.first);
      out.push_back(v.second);
    }
  }
  return true;
}

//------------------------------------------------------------------------------
int vtkHybridRayGenerator::GeneratePacket(
  vtkHybridRayTile& tile, int row0, int rows, int col0, int cols, RayScratch& scratch)
{
  // Clip every ray of the packet.
  std::vector<PacketRay>& rays = scratch.Rays;
  rays.resize(static_cast<size_t>(rows) * cols);
  double lambdaLo = std::numeric_limits<double>::infinity(), lambdaHi = 0.0;
  bool any = false, overflow = false;
  for (int r = 0; r < rows; ++r)
  {
    for (int c = 0; c < cols; ++c)
    {
      PacketRay& ray = rays[static_cast<size_t>(r) * cols + c];
      ray.Valid = false;
      ray.Overflow = false;
      double tMin, tMax;
      if (!this->ClipRay(tile.X0 + col0 + c, tile.Y0 + row0 + r, ray.Q0, ray.DQ, tMin, tMax,
            ray.Far) ||
        !this->BoxIntervals(ray.Q0, ray.DQ, tMin, tMax, scratch, scratch.Merged))
      {
        continue;
      }
      ray.Valid = true;
      any = true;
      ray.Intervals = static_cast<int>(scratch.Merged.size() / 2);
      ray.Overflow = ray.Intervals > 8;
      overflow = overflow || ray.Overflow;
      for (int k = 0; k < std::min(ray.Intervals, 8) * 2; ++k)
      {
        ray.Box[k] = scratch.Merged[k];
      }
      lambdaLo = std::min(lambdaLo, scratch.Merged.front() / ray.Far);
      lambdaHi = std::max(lambdaHi, scratch.Merged.back() / ray.Far);
    }
  }
  if (!any)
  {
    return 0;
  }

  // One traversal for the packet: the ray through its center, on the dilated grid, in the
  // near-far parameter lambda (every ray's point at lambda is affine in its pixel position, so
  // the corner rays bound how far any ray of the packet strays from the center ray).
  bool shared = false;
  const bool packet = this->Grid && (rows > 1 || cols > 1) && !overflow;
  if (packet)
  {
    double pn[3], dir[3], far, qc[3], dc[3];
    if (this->RayThrough(tile.X0 + col0 + 0.5 * (cols - 1), tile.Y0 + row0 + 0.5 * (rows - 1),
          pn, dir, far))
    {
      this->ToIndex(pn, dir, qc, dc);
      double dC[3] = { dc[0] * far, dc[1] * far, dc[2] * far };
      double spread0 = 0.0, spread1 = 0.0;
      for (int corner = 0; corner < 4; ++corner)
      {
        const int cx = corner & 1 ? cols - 1 : 0, cy = corner & 2 ? rows - 1 : 0;
        double cpn[3], cdir[3], cfar, cq[3], cd[3];
        if (!this->RayThrough(tile.X0 + col0 + cx, tile.Y0 + row0 + cy, cpn, cdir, cfar))
        {
          spread0 = std::numeric_limits<double>::infinity();
          break;
        }
        this->ToIndex(cpn, cdir, cq, cd);
        for (int a = 0; a < 3; ++a)
        {
          spread0 = std::max(spread0, std::fabs(cq[a] - qc[a]));
          spread1 = std::max(spread1, std::fabs(cd[a] * cfar - dC[a]));
        }
      }
      // Affine in the pixel position: the corners bound every ray; a small margin covers the
      // rounding of the transforms.
      const double spread = (spread0 + lambdaHi * spread1) * (1.0 + 1e-6) + 1e-9;
      if (spread <= this->Grid->GetBlockLength())
      {
        scratch.PacketSpans.clear();
        this->Grid->TraverseDilated(qc, dC, lambdaLo, lambdaHi, scratch.PacketSpans);
        shared = true;
      }
    }
  }

  // Every ray: its segments (the packet's spans intersected with its box intervals, or its own
  // traversal), then its steps.
  std::vector<double>& spans = scratch.Spans;
  for (int r = 0; r < rows; ++r)
  {
    for (int c = 0; c < cols; ++c)
    {
      const PacketRay& ray = rays[static_cast<size_t>(r) * cols + c];
      if (!ray.Valid)
      {
        continue;
      }
      RowOutput& out = this->Rows[row0 + r];
      spans.clear();
      const double invDq[3] = { ray.DQ[0] != 0.0 ? 1.0 / ray.DQ[0] : 0.0,
        ray.DQ[1] != 0.0 ? 1.0 / ray.DQ[1] : 0.0, ray.DQ[2] != 0.0 ? 1.0 / ray.DQ[2] : 0.0 };
      for (int k = 0; k < std::min(ray.Intervals, 8); ++k)
      {
        const double a = ray.Box[2 * k], b = ray.Box[2 * k + 1];
        out.BoxSamples += std::ceil((b - a) / this->SampleDistance);
        if (shared)
        {
          const std::vector<double>& ps = scratch.PacketSpans;
          for (size_t s = 0; s < ps.size(); s += 2)
          {
            double lo = std::max(a, ps[s] * ray.Far), hi = std::min(b, ps[s + 1] * ray.Far);
            if (hi > lo)
            {
              // The dilated grid adds up to a block at each end: trim to this ray's blocks.
              lo = this->Grid->SkipEmpty(ray.Q0, ray.DQ, invDq, lo, hi, 3);
              if (hi > lo)
              {
                hi = this->Grid->SkipEmpty(ray.Q0, ray.DQ, invDq, hi, lo, 3);
              }
            }
            if (hi > lo)
            {
              spans.push_back(lo);
              spans.push_back(hi);
            }
          }
        }
        else if (this->Grid)
        {
          this->Grid->Traverse(ray.Q0, ray.DQ, a, b, spans);
        }
        else
        {
          spans.push_back(a);
          spans.push_back(b);
        }
      }
      this->EmitRay(tile, row0 + r, col0 + c, ray.Q0, ray.DQ, spans, out);
    }
  }
  return shared ? 1 : (packet ? 2 : 0);
}

//------------------------------------------------------------------------------
void vtkHybridRayGenerator::EmitRay(vtkHybridRayTile& tile, int row, int col, const double q0[3],
  const double dq[3], const std::vector<double>& spans, RowOutput& out) const
{
  // Steps of each segment; the first SlabSteps of the ray feed the slab, the rest the holes.
  const int px = tile.X0 + col, py = tile.Y0 + row;
  const double d = this->SampleDistance;
  const double slabSteps = this->SlabSteps;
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
    return;
  }
  int32_t* index =
    &tile.Index[vtkHybridRayTile::IndexComponents * (static_cast<size_t>(row) * tile.Width + col)];
  index[0] = first; // row-local until the rows are concatenated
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
  os << indent << "PacketSize: " << this->PacketSize << "\n";
}
