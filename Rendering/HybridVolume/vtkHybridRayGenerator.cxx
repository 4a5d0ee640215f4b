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

// Per-thread scratch of Generate and ListHoles (no allocation per packet).
struct vtkHybridRayGenerator::Scratch
{
  std::vector<double> Spans;
  std::vector<float> Segments;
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
void vtkHybridRayGenerator::SetVolumeBox(const double box[6])
{
  std::copy(box, box + 6, this->VolumeBox);
}
void vtkHybridRayGenerator::SetCropping(bool enabled, const double planes[6], int regions)
{
  this->CroppingEnabled = enabled;
  for (int a = 0; a < 3; ++a)
  {
    this->CroppingPlanes[2 * a] = std::min(planes[2 * a], planes[2 * a + 1]);
    this->CroppingPlanes[2 * a + 1] = std::max(planes[2 * a], planes[2 * a + 1]);
  }
  this->CroppingRegions = regions;
}

//------------------------------------------------------------------------------
bool vtkHybridRayGenerator::InsideCropping(const float q[3]) const
{
  if (!this->CroppingEnabled)
  {
    return true;
  }
  int region = 0;
  for (int a = 2; a >= 0; --a)
  {
    const int r = q[a] < this->CroppingPlanes[2 * a] ? 0 : (q[a] > this->CroppingPlanes[2 * a + 1] ? 2 : 1);
    region = 3 * region + r;
  }
  return (this->CroppingRegions >> region) & 1;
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
void vtkHybridRayGenerator::ToIndex(
  const double pn[3], const double dir[3], double far, double qn[3], double dq[3]) const
{
  // qn: the near point in index space; dq: the index-space change per unit of lambda.
  const double pn1[4] = { pn[0], pn[1], pn[2], 1.0 };
  const double d0[4] = { dir[0] * far, dir[1] * far, dir[2] * far, 0.0 };
  double q[4], d[4];
  Transform(this->WorldToIndex, pn1, q);
  Transform(this->WorldToIndex, d0, d);
  for (int a = 0; a < 3; ++a)
  {
    qn[a] = q[a];
    dq[a] = d[a];
  }
}

//------------------------------------------------------------------------------
void vtkHybridRayGenerator::SetPacketSize(int size)
{
  int p = 1;
  while (2 * p <= std::min(size, 8))
  {
    p *= 2;
  }
  if (p != this->PacketSize)
  {
    this->PacketSize = p;
    this->Modified();
  }
}

//------------------------------------------------------------------------------
int vtkHybridRayGenerator::ChoosePacketSize(const int rect[4]) const
{
  if (!this->Grid)
  {
    return 8; // nothing to traverse: any size serves
  }
  const double bs = this->Grid->GetBlockLength();
  // The deepest lambda any ray reaches inside the box, from the box's corners seen along the
  // ray through the rectangle's center.
  double pn[3], dir[3], far;
  if (!this->RayThrough(0.5 * (rect[0] + rect[2]), 0.5 * (rect[1] + rect[3]), pn, dir, far))
  {
    return 1;
  }
  // Index -> world for the box corners.
  double lambdaMax = 0.0;
  {
    // Invert the affine world -> index map on the fly for 8 points (3x3 solve).
    const double* m = this->WorldToIndex;
    const double a[9] = { m[0], m[1], m[2], m[4], m[5], m[6], m[8], m[9], m[10] };
    const double det = a[0] * (a[4] * a[8] - a[5] * a[7]) - a[1] * (a[3] * a[8] - a[5] * a[6]) +
      a[2] * (a[3] * a[7] - a[4] * a[6]);
    if (!(std::fabs(det) > 0.0))
    {
      return 1;
    }
    for (int c = 0; c < 8; ++c)
    {
      const double q[3] = { this->VolumeBox[c & 1 ? 1 : 0] - m[3],
        this->VolumeBox[c & 2 ? 3 : 2] - m[7], this->VolumeBox[c & 4 ? 5 : 4] - m[11] };
      // Cramer's rule.
      double w[3];
      for (int k = 0; k < 3; ++k)
      {
        double b[9];
        std::copy(a, a + 9, b);
        for (int r = 0; r < 3; ++r)
        {
          b[3 * r + k] = q[r];
        }
        w[k] = (b[0] * (b[4] * b[8] - b[5] * b[7]) - b[1] * (b[3] * b[8] - b[5] * b[6]) +
                 b[2] * (b[3] * b[7] - b[4] * b[6])) /
          det;
      }
      const double t = ((w[0] - pn[0]) * dir[0] + (w[1] - pn[1]) * dir[1] + (w[2] - pn[2]) * dir[2]) / far;
      lambdaMax = std::max(lambdaMax, std::min(1.0, t));
    }
  }
  // The spread of a P x P packet at the rectangle's corners and center.
  const double probes[5][2] = { { 0.5 * (rect[0] + rect[2]), 0.5 * (rect[1] + rect[3]) },
    { double(rect[0]), double(rect[1]) }, { double(rect[2] - 8), double(rect[1]) },
    { double(rect[0]), double(rect[3] - 8) }, { double(rect[2] - 8), double(rect[3] - 8) } };
  for (int p = 8; p > 1; p /= 2)
  {
    bool fits = true;
    for (const auto& probe : probes)
    {
      double cpn[3], cdir[3], cfar, qc[3], dc[3];
      if (!this->RayThrough(probe[0] + 0.5 * (p - 1), probe[1] + 0.5 * (p - 1), cpn, cdir, cfar))
      {
        fits = false;
        break;
      }
      this->ToIndex(cpn, cdir, cfar, qc, dc);
      double spread = 0.0;
      for (int corner = 0; corner < 4 && fits; ++corner)
      {
        double kpn[3], kdir[3], kfar, q[3], d[3];
        if (!this->RayThrough(probe[0] + (corner & 1 ? p - 1 : 0),
              probe[1] + (corner & 2 ? p - 1 : 0), kpn, kdir, kfar))
        {
          fits = false;
          break;
        }
        this->ToIndex(kpn, kdir, kfar, q, d);
        for (int a = 0; a < 3; ++a)
        {
          spread = std::max(spread, std::fabs(q[a] - qc[a]) + lambdaMax * std::fabs(d[a] - dc[a]));
        }
      }
      // Leave room: the packets' actual depth ranges differ from the probes'.
      fits = fits && spread <= 0.75 * bs;
      if (!fits)
      {
        break;
      }
    }
    if (fits)
    {
      return p;
    }
  }
  return 1;
}

//------------------------------------------------------------------------------
void vtkHybridRayGenerator::Generate(vtkHybridRayTile& tile) const
{
  const int p = this->PacketSize;
  tile.PacketSize = p;
  tile.PacketsX = (tile.Width + p - 1) / p;
  tile.PacketsY = (tile.Height + p - 1) / p;
  tile.Index.assign(vtkHybridRayTile::IndexComponents * static_cast<size_t>(tile.PacketsX) * tile.PacketsY, 0);
  tile.Spans.clear();
  tile.Holes.clear();
  tile.HolesExact = false;
  tile.PredictedSaturated.clear();

  // Packet rows in parallel, each into a buffer of its own; then concatenated.
  std::vector<vtkHybridRayTile> rows(tile.PacketsY);
  vtkSMPThreadLocal<Scratch> scratch;
  vtkSMPTools::For(0, tile.PacketsY, [&](vtkIdType b, vtkIdType e) {
    Scratch& local = scratch.Local();
    for (vtkIdType j = b; j < e; ++j)
    {
      vtkHybridRayTile& row = rows[j];
      row.X0 = tile.X0;
      row.Y0 = tile.Y0;
      row.Width = tile.Width;
      row.Height = tile.Height;
      row.PacketSize = p;
      row.PacketsX = tile.PacketsX;
      row.PacketsY = tile.PacketsY;
      for (int i = 0; i < tile.PacketsX; ++i)
      {
        // Writes the packet's index entry into the tile (disjoint per packet) and its spans
        // into the row.
        this->GeneratePacket(row, i, static_cast<int>(j), local);
        int32_t* out = &tile.Index[vtkHybridRayTile::IndexComponents * (static_cast<size_t>(j) * tile.PacketsX + i)];
        const int32_t* in = &row.Index[vtkHybridRayTile::IndexComponents * static_cast<size_t>(i)];
        std::copy(in, in + vtkHybridRayTile::IndexComponents, out);
      }
    }
  });
  tile.Rays = tile.Packets = tile.RefusedPackets = tile.HoleCandidates = 0;
  tile.SlabSamples = tile.PlannedSamples = tile.BoxSamples = tile.LongestRay = 0;
  for (int j = 0; j < tile.PacketsY; ++j)
  {
    const vtkHybridRayTile& row = rows[j];
    const int base = static_cast<int>(tile.Spans.size() / 2);
    for (int i = 0; i < tile.PacketsX; ++i)
    {
      int32_t* index = &tile.Index[vtkHybridRayTile::IndexComponents * (static_cast<size_t>(j) * tile.PacketsX + i)];
      if (index[1] > 0)
      {
        index[0] += base;
      }
    }
    tile.Spans.insert(tile.Spans.end(), row.Spans.begin(), row.Spans.end());
    tile.Rays += row.Rays;
    tile.Packets += row.Packets;
    tile.RefusedPackets += row.RefusedPackets;
    tile.HoleCandidates += row.HoleCandidates;
    tile.SlabSamples += row.SlabSamples;
    tile.PlannedSamples += row.PlannedSamples;
    tile.BoxSamples += row.BoxSamples;
    tile.LongestRay = std::max(tile.LongestRay, row.LongestRay);
  }
}

//------------------------------------------------------------------------------
void vtkHybridRayGenerator::GeneratePacket(
  vtkHybridRayTile& row, int i, int j, Scratch& scratch) const
{
  // `row` collects the spans of packet row j; its Index holds one entry per packet of the row.
  if (row.Index.empty())
  {
    row.Index.assign(vtkHybridRayTile::IndexComponents * static_cast<size_t>(row.PacketsX), 0);
  }
  int32_t* index = &row.Index[vtkHybridRayTile::IndexComponents * static_cast<size_t>(i)];
  const int p = row.PacketSize;
  const int x0 = row.X0 + i * p, y0 = row.Y0 + j * p;
  const int cols = std::min(p, row.X0 + row.Width - x0);
  const int rows = std::min(p, row.Y0 + row.Height - y0);
  const bool single = cols == 1 && rows == 1;
  const double bs = this->Grid ? this->Grid->GetBlockLength() : 0.0;
  double pn[3], dir[3], far, qc[3], dc[3];
  if (!this->RayThrough(x0 + 0.5 * (cols - 1), y0 + 0.5 * (rows - 1), pn, dir, far))
  {
    return;
  }
  this->ToIndex(pn, dir, far, qc, dc);
  // The corner rays: how far the packet's rays stray from the center one (at lambda, by at
  // most spread0 + lambda * spread1 in every index axis: their points are affine in the pixel).
  const int corners = single ? 1 : 4;
  double cq[4][3], cd[4][3];
  bool valid[4] = { false, false, false, false };
  double spread0 = 0.0, spread1 = 0.0, farMax = far;
  for (int corner = 0; corner < corners; ++corner)
  {
    double kfar = far;
    if (single)
    {
      std::copy(qc, qc + 3, cq[corner]);
      std::copy(dc, dc + 3, cd[corner]);
    }
    else
    {
      double kpn[3], kdir[3];
      if (!this->RayThrough(x0 + (corner & 1 ? cols - 1 : 0), y0 + (corner & 2 ? rows - 1 : 0),
            kpn, kdir, kfar))
      {
        spread0 = std::numeric_limits<double>::infinity();
        continue;
      }
      this->ToIndex(kpn, kdir, kfar, cq[corner], cd[corner]);
    }
    valid[corner] = true;
    farMax = std::max(farMax, kfar);
    for (int a = 0; a < 3; ++a)
    {
      spread0 = std::max(spread0, std::fabs(cq[corner][a] - qc[a]));
      spread1 = std::max(spread1, std::fabs(cd[corner][a] - dc[a]));
    }
  }
  // The packet's depth: its corner rays clipped to the volume box grown so that no ray of the
  // packet can meet the volume outside that depth (any ray's point is within twice the spread
  // of a corner's; with the dilated grid, two blocks: see vtkHybridMacroCellGrid), plus a
  // sliver for the GPU's float rounding.
  const double spread = spread0 + spread1;
  const double grow = single ? 1e-3
    : (this->Grid && spread <= bs)  ? std::max(2.0 * bs, 2.0 * spread) + 1e-3
                                    : 2.0 * spread + 1e-3;
  const double box[6] = { this->VolumeBox[0] - grow, this->VolumeBox[1] + grow,
    this->VolumeBox[2] - grow, this->VolumeBox[3] + grow, this->VolumeBox[4] - grow,
    this->VolumeBox[5] + grow };
  double lambdaLo = std::numeric_limits<double>::infinity(), lambdaHi = -lambdaLo;
  for (int corner = 0; corner < corners; ++corner)
  {
    double t0 = 0.0, t1 = 1.0;
    if (valid[corner] && ClipBox(cq[corner], cd[corner], box, t0, t1))
    {
      lambdaLo = std::min(lambdaLo, t0);
      lambdaHi = std::max(lambdaHi, t1);
    }
  }
  if (!std::isfinite(spread0))
  {
    lambdaLo = 0.0; // a corner ray could not be built: the whole depth
    lambdaHi = 1.0;
  }
  if (!(lambdaHi > lambdaLo))
  {
    return; // no ray of the packet meets the (grown) box
  }
  farMax *= 1.0 + 1e-6;

  // One traversal for the packet.
  std::vector<double>& spans = scratch.Spans;
  spans.clear();
  bool refused = false;
  if (!this->Grid)
  {
    spans.push_back(lambdaLo);
    spans.push_back(lambdaHi);
  }
  else if (single)
  {
    this->Grid->Traverse(qc, dc, lambdaLo, lambdaHi, spans);
  }
  else if ((spread0 + lambdaHi * spread1) * (1.0 + 1e-6) + 1e-9 <= bs)
  {
    this->Grid->TraverseDilated(qc, dc, lambdaLo, lambdaHi, spans);
  }
  else
  {
    refused = true; // the packet's rays part too far for one traversal: no skipping here
    spans.push_back(lambdaLo);
    spans.push_back(lambdaHi);
  }
  if (spans.empty())
  {
    return;
  }
  // An upper bound of the steps of any ray of the packet: each span at the packet's longest
  // near-far distance, plus one for rounding.
  const double d = this->SampleDistance;
  double bound = 0.0;
  for (size_t k = 0; k < spans.size(); k += 2)
  {
    bound += std::ceil((spans[k + 1] - spans[k]) * farMax / d) + 1.0;
  }
  // Spans are stored relative to the packet's reference lambda (its entry, as a float): the
  // GPU measures lengths from there, without the cancellation of two nearby absolute lambdas.
  // (In units of 2^-24: exact as an integer and as a float, on both sides; GLSL 1.50 has no
  // intBitsToFloat.)
  const int32_t referenceUnits =
    static_cast<int32_t>(std::llround(std::min(std::max(lambdaLo, 0.0), 1.0) * 16777216.0));
  const double reference = referenceUnits / 16777216.0;
  index[0] = static_cast<int32_t>(row.Spans.size() / 2); // row-local until concatenated
  index[1] = static_cast<int32_t>(spans.size() / 2);
  index[2] = static_cast<int32_t>(std::min(bound, 2147483647.0));
  index[3] = referenceUnits;
  for (double v : spans)
  {
    row.Spans.push_back(static_cast<float>(v - reference));
  }
  const double pixels = static_cast<double>(cols) * rows;
  row.Rays += static_cast<vtkIdType>(pixels);
  ++row.Packets;
  row.RefusedPackets += refused ? 1 : 0;
  (void)refused;
  row.PlannedSamples += bound * pixels;
  row.SlabSamples += std::min(bound, static_cast<double>(this->SlabSteps)) * pixels;
  row.BoxSamples += std::ceil((lambdaHi - lambdaLo) * farMax / d) * pixels;
  row.LongestRay = std::max(row.LongestRay, bound);
  if (bound > this->SlabSteps)
  {
    row.HoleCandidates += static_cast<vtkIdType>(pixels);
  }
}

//------------------------------------------------------------------------------
bool vtkHybridRayGenerator::PixelRange(int px, int py, double reference, double qn[3],
  double dq[3], double& far, double& lo, double& hi) const
{
  // What hybridRay.glsl does for a pixel, in double: lambda measured from `reference` (qn is
  // the ray's point there).
  double pn[3], dir[3];
  if (!this->RayThrough(px, py, pn, dir, far))
  {
    return false;
  }
  for (int a = 0; a < 3; ++a)
  {
    pn[a] += reference * far * dir[a];
  }
  this->ToIndex(pn, dir, far, qn, dq);
  lo = -reference;
  hi = 1.0 - reference;
  if (!ClipBox(qn, dq, this->VolumeBox, lo, hi))
  {
    return false;
  }
  for (size_t k = 0; k + 3 < this->Planes.size(); k += 4)
  {
    const double* pl = &this->Planes[k];
    const double s0 = pl[0] * pn[0] + pl[1] * pn[1] + pl[2] * pn[2] + pl[3];
    const double ds = (pl[0] * dir[0] + pl[1] * dir[1] + pl[2] * dir[2]) * far;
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
      lo = std::max(lo, t);
    }
    else
    {
      hi = std::min(hi, t);
    }
  }
  if (this->Depth)
  {
    const float z = this->Depth[static_cast<size_t>(py) * this->Width + px];
    if (z < 1.0f)
    {
      const double nx = 2.0 * (px + 0.5) / this->Width - 1.0;
      const double ny = 2.0 * (py + 0.5) / this->Height - 1.0;
      const double ndc[4] = { nx, ny, 2.0 * z - 1.0, 1.0 };
      double h[4];
      Transform(this->NDCToWorld, ndc, h);
      if (h[3] != 0.0)
      {
        double t = 0.0;
        for (int a = 0; a < 3; ++a)
        {
          t += (h[a] / h[3] - pn[a]) * dir[a];
        }
        hi = std::min(hi, t / far);
      }
    }
  }
  return hi > lo;
}

//------------------------------------------------------------------------------
double vtkHybridRayGenerator::PixelSegments(
  const vtkHybridRayTile& tile, int px, int py, std::vector<float>& segments) const
{
  const int p = tile.PacketSize;
  const int i = (px - tile.X0) / p, j = (py - tile.Y0) / p;
  if (i < 0 || j < 0 || i >= tile.PacketsX || j >= tile.PacketsY)
  {
    return 0.0;
  }
  const int32_t* index = &tile.Index[vtkHybridRayTile::IndexComponents * (static_cast<size_t>(j) * tile.PacketsX + i)];
  double qn[3], dq[3], far, lo, hi;
  const double reference = index[3] / 16777216.0;
  if (index[1] <= 0 || !this->PixelRange(px, py, reference, qn, dq, far, lo, hi))
  {
    return 0.0;
  }
  const double d = this->SampleDistance;
  const double offset = this->PreIntegration ? 0.0 : (this->Jitter ? PixelHash(px, py) : 0.5);
  const bool trim = this->Trim && this->Grid;
  const double invDq[3] = { dq[0] != 0.0 ? 1.0 / dq[0] : 0.0, dq[1] != 0.0 ? 1.0 / dq[1] : 0.0,
    dq[2] != 0.0 ? 1.0 / dq[2] : 0.0 };
  double total = 0.0;
  for (int k = 0; k < index[1]; ++k)
  {
    double a = std::max(lo, static_cast<double>(tile.Spans[2 * (index[0] + k)]));
    double b = std::min(hi, static_cast<double>(tile.Spans[2 * (index[0] + k) + 1]));
    if (trim && b > a)
    {
      a = this->Grid->SkipEmpty(qn, dq, invDq, a, b, 3);
      if (b > a)
      {
        b = this->Grid->SkipEmpty(qn, dq, invDq, b, a, 3);
      }
    }
    const double L = (b - a) * far;
    if (!(L > 0.0))
    {
      continue;
    }
    const double n = std::max(1.0, std::ceil(L / d - 1e-6));
    const double dl = (b - a) / n;
    const double t = a + offset * dl;
    segments.insert(segments.end(),
      { static_cast<float>(qn[0] + t * dq[0]), static_cast<float>(qn[1] + t * dq[1]),
        static_cast<float>(qn[2] + t * dq[2]), static_cast<float>(n),
        static_cast<float>(dq[0] * dl), static_cast<float>(dq[1] * dl),
        static_cast<float>(dq[2] * dl), static_cast<float>(dl * far) });
    total += n;
  }
  return total;
}

//------------------------------------------------------------------------------
void vtkHybridRayGenerator::ListHoles(vtkHybridRayTile& tile) const
{
  std::vector<std::vector<vtkHybridHoleRay>> rows(tile.PacketsY);
  vtkSMPThreadLocal<Scratch> scratch;
  const double n = this->SlabSteps;
  vtkSMPTools::For(0, tile.PacketsY, [&](vtkIdType b, vtkIdType e) {
    Scratch& local = scratch.Local();
    for (vtkIdType j = b; j < e; ++j)
    {
      for (int i = 0; i < tile.PacketsX; ++i)
      {
        const int32_t* index = &tile.Index[vtkHybridRayTile::IndexComponents * (static_cast<size_t>(j) * tile.PacketsX + i)];
        if (index[1] <= 0 || index[2] <= n)
        {
          continue;
        }
        const int p = tile.PacketSize;
        for (int y = tile.Y0 + static_cast<int>(j) * p; y < std::min(tile.Y0 + (static_cast<int>(j) + 1) * p, tile.Y0 + tile.Height); ++y)
        {
          for (int x = tile.X0 + i * p; x < std::min(tile.X0 + (i + 1) * p, tile.X0 + tile.Width); ++x)
          {
            local.Segments.clear();
            const double total = this->PixelSegments(tile, x, y, local.Segments);
            // The GPU's step counts may differ by one a span (float rounding): a margin.
            const double spans = static_cast<double>(local.Segments.size() / 8);
            if (total + spans + 1.0 > n)
            {
              vtkHybridHoleRay hole;
              hole.X = x;
              hole.Y = y;
              hole.RemainingSamples = std::max(0.0, total - n);
              rows[j].push_back(hole);
            }
          }
        }
      }
    }
  });
  tile.Holes.clear();
  for (const auto& row : rows)
  {
    tile.Holes.insert(tile.Holes.end(), row.begin(), row.end());
  }
  tile.PredictedSaturated.assign(tile.Holes.size(), 0);
  tile.HolesExact = true;
}

//------------------------------------------------------------------------------
void vtkHybridRayGenerator::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "Viewport: " << this->Width << " x " << this->Height << "\n";
  os << indent << "SampleDistance: " << this->SampleDistance << "\n";
  os << indent << "SlabSteps: " << this->SlabSteps << "\n";
  os << indent << "Planes: " << this->Planes.size() / 4 << "\n";
  os << indent << "Cropping: " << this->CroppingEnabled << "\n";
  os << indent << "Jitter: " << this->Jitter << "\n";
  os << indent << "PreIntegration: " << this->PreIntegration << "\n";
  os << indent << "PacketSize: " << this->PacketSize << "\n";
  os << indent << "Trim: " << this->Trim << "\n";
}
