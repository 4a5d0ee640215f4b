#include "vtkHybridRayGenerator.h"

#include "vtkHybridMacroCellGrid.h"
#include "vtkObjectFactory.h"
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
  std::vector<vtkHybridHoleRay> Holes;
  std::vector<float> Segments;
  vtkIdType Rays = 0;
  double SlabSamples = 0, PlannedSamples = 0, BoxSamples = 0;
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
void vtkHybridRayGenerator::Generate(vtkHybridRayTile& tile) const
{
  const size_t pixels = static_cast<size_t>(tile.Width) * tile.Height;
  tile.Entry.assign(4 * pixels, 0.0f);
  tile.Direction.assign(4 * pixels, 0.0f);
  tile.Holes.clear();
  tile.Segments.clear();
  tile.PredictedSaturated.clear();
  std::vector<RowOutput> rows(tile.Height);
  vtkSMPTools::For(0, tile.Height, [&](vtkIdType b, vtkIdType e) {
    for (vtkIdType r = b; r < e; ++r)
    {
      this->GenerateRow(tile, static_cast<int>(r), rows[r]);
    }
  });
  tile.Rays = 0;
  tile.SlabSamples = tile.PlannedSamples = tile.BoxSamples = 0;
  for (RowOutput& row : rows)
  {
    const int base = static_cast<int>(tile.Segments.size() / 8);
    for (vtkHybridHoleRay h : row.Holes)
    {
      h.FirstSegment += base;
      tile.Holes.push_back(h);
    }
    tile.Segments.insert(tile.Segments.end(), row.Segments.begin(), row.Segments.end());
    tile.Rays += row.Rays;
    tile.SlabSamples += row.SlabSamples;
    tile.PlannedSamples += row.PlannedSamples;
    tile.BoxSamples += row.BoxSamples;
  }
}

//------------------------------------------------------------------------------
void vtkHybridRayGenerator::GenerateRow(vtkHybridRayTile& tile, int row, RowOutput& out) const
{
  const int py = tile.Y0 + row;
  const double d = this->SampleDistance;
  std::vector<double> intervals, merged, segments;
  std::vector<std::pair<double, double>> pairs;
  for (int col = 0; col < tile.Width; ++col)
  {
    const int px = tile.X0 + col;
    const double offset = this->Jitter ? PixelHash(px, py) : 0.5;
    const double nx = 2.0 * (px + 0.5) / this->Width - 1.0;
    const double ny = 2.0 * (py + 0.5) / this->Height - 1.0;
    double ndcNear[4] = { nx, ny, -1.0, 1.0 }, ndcFar[4] = { nx, ny, 1.0, 1.0 };
    double pn[4], pf[4];
    Transform(this->NDCToWorld, ndcNear, pn);
    Transform(this->NDCToWorld, ndcFar, pf);
    if (pn[3] == 0.0 || pf[3] == 0.0)
    {
      continue;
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
      continue;
    }
    for (double& c : dir)
    {
      c /= far;
    }
    double tMin = 0.0, tMax = far;

    // Opaque geometry.
    if (this->Depth)
    {
      const float z = this->Depth[static_cast<size_t>(py) * this->Width + px];
      if (z < 1.0f)
      {
        double ndc[4] = { nx, ny, 2.0 * z - 1.0, 1.0 }, p[4];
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
    bool clipped = false;
    for (size_t p = 0; p + 3 < this->Planes.size() && !clipped; p += 4)
    {
      const double* pl = &this->Planes[p];
      const double s0 = pl[0] * pn[0] + pl[1] * pn[1] + pl[2] * pn[2] + pl[3];
      const double ds = pl[0] * dir[0] + pl[1] * dir[1] + pl[2] * dir[2];
      if (ds == 0.0)
      {
        clipped = s0 < 0.0;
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
      clipped = !(tMax > tMin);
    }
    if (clipped || !(tMax > tMin))
    {
      continue;
    }

    // Index space.
    double q0[4], dq[4];
    double pn1[4] = { pn[0], pn[1], pn[2], 1.0 }, dir0[4] = { dir[0], dir[1], dir[2], 0.0 };
    Transform(this->WorldToIndex, pn1, q0);
    Transform(this->WorldToIndex, dir0, dq);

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
    merged.clear();
    if (intervals.size() == 2)
    {
      merged = intervals;
    }
    else
    {
      pairs.clear();
      for (size_t i = 0; i < intervals.size(); i += 2)
      {
        pairs.emplace_back(intervals[i], intervals[i + 1]);
      }
      std::sort(pairs.begin(), pairs.end());
      for (const auto& v : pairs)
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
    }
    segments.clear();
    for (size_t i = 0; i < merged.size(); i += 2)
    {
      out.BoxSamples += std::ceil((merged[i + 1] - merged[i]) / d);
      if (this->Grid)
      {
        this->Grid->Traverse(q0, dq, merged[i], merged[i + 1], segments);
      }
      else
      {
        segments.push_back(merged[i]);
        segments.push_back(merged[i + 1]);
      }
    }

    // Samples of each segment; the first feeds the slab, the rest become hole work.
    float* entry = &tile.Entry[4 * (static_cast<size_t>(row) * tile.Width + col)];
    float* direction = &tile.Direction[4 * (static_cast<size_t>(row) * tile.Width + col)];
    bool first = true;
    vtkHybridHoleRay hole;
    hole.X = px;
    hole.Y = py;
    hole.FirstSegment = static_cast<int>(out.Segments.size() / 8);
    for (size_t i = 0; i < segments.size(); i += 2)
    {
      const double L = segments[i + 1] - segments[i];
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
      const double t = segments[i] + offset * ds;
      double q[3], step[3];
      for (int a = 0; a < 3; ++a)
      {
        q[a] = q0[a] + t * dq[a];
        step[a] = dq[a] * ds;
      }
      out.PlannedSamples += n;
      double rest = n, skip = 0;
      if (first)
      {
        first = false;
        const double slab = std::min<double>(this->SlabSteps, n);
        for (int a = 0; a < 3; ++a)
        {
          entry[a] = static_cast<float>(q[a]);
          direction[a] = static_cast<float>(step[a]);
        }
        entry[3] = static_cast<float>(slab);
        direction[3] = static_cast<float>(ds);
        out.SlabSamples += slab;
        ++out.Rays;
        rest = n - slab;
        skip = slab;
      }
      if (rest > 0)
      {
        out.Segments.insert(out.Segments.end(),
          { static_cast<float>(q[0] + skip * step[0]), static_cast<float>(q[1] + skip * step[1]),
            static_cast<float>(q[2] + skip * step[2]), static_cast<float>(rest),
            static_cast<float>(step[0]), static_cast<float>(step[1]), static_cast<float>(step[2]),
            static_cast<float>(ds) });
        ++hole.NumberOfSegments;
        hole.RemainingSamples += rest;
      }
    }
    if (hole.NumberOfSegments > 0)
    {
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
}
