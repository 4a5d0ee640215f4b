#include "vtkHybridCPUCompositor.h"

#include "vtkHybridBrickedScalars.h"
#include "vtkHybridRayGenerator.h"
#include "vtkHybridScalarVolume.h"
#include "vtkHybridTransferFunctionTable.h"
#include "vtkObjectFactory.h"
#include "vtkSMPTools.h"

#include <algorithm>
#include <atomic>
#include <cmath>

vtkStandardNewMacro(vtkHybridCPUCompositor);

vtkHybridCPUCompositor::vtkHybridCPUCompositor() = default;
vtkHybridCPUCompositor::~vtkHybridCPUCompositor() = default;

namespace
{
// What a ray accumulates: premultiplied colour and optical depth (sums in double).
struct RaySums
{
  double R = 0.0, G = 0.0, B = 0.0, Tau = 0.0;
};

// 1 - exp(-x) for x > 0 without cancellation and without a call of expm1 per sample (a
// quarter of the compositor's time in a profile): below 1/4 its Taylor series to x^7 (the
// next term is below 2e-9 of the value), above it 1 - exp(-x) (the difference keeps 15
// digits there).
inline double Alpha(double x)
{
  if (x < 0.25)
  {
    return x *
      (1.0 -
        x *
          (1.0 / 2 -
            x * (1.0 / 6 - x * (1.0 / 24 - x * (1.0 / 120 - x * (1.0 / 720 - x * (1.0 / 5040)))))));
  }
  return 1.0 - std::exp(-x);
}

// One ray's segments (vtkHybridRayGenerator::PixelSegments) composited front to back into
// `sums`; returns the samples taken. Instantiated per voxel type, interpolation and cropping,
// so that the per-sample loop has no dispatch: sample k of a segment at start + k step (in
// float, as the shader's texture coordinates), the nearest table entry, alpha = 1 - exp(-x)
// without cancellation (Alpha), stop at the termination depth.
template <typename T, bool Linear, bool Crop>
double MarchRay(const vtkHybridBrickedScalars* sampler, const T* voxels,
  const vtkHybridTransferFunctionTable* table, const vtkHybridRayGenerator* gen,
  const std::vector<float>& segments, double maxSteps, double termination, RaySums& sums)
{
  double samples = 0.0, transmittance = 1.0, left = maxSteps;
  for (size_t sg = 0; sg + 7 < segments.size() && left > 0.0 && sums.Tau < termination; sg += 8)
  {
    const float* seg = &segments[sg];
    const int n = static_cast<int>(std::min(static_cast<double>(seg[3]), left));
    left -= n;
    const double ds = seg[7];
    for (int k = 0; k < n; ++k)
    {
      ++samples;
      const float fk = static_cast<float>(k);
      const float q[3] = { seg[0] + fk * seg[4], seg[1] + fk * seg[5], seg[2] + fk * seg[6] };
      if (Crop && !gen->InsideCropping(q))
      {
        continue;
      }
      const float s = Linear ? sampler->LinearOf(voxels, q) : sampler->NearestOf(voxels, q);
      const float* tf = table->EntryAt(s);
      const double xs = tf[3] * ds;
      if (xs > 0.0)
      {
        const double alpha = Alpha(xs);
        const double w = transmittance * alpha;
        sums.R += w * tf[0];
        sums.G += w * tf[1];
        sums.B += w * tf[2];
        transmittance *= 1.0 - alpha;
        sums.Tau += xs;
        if (sums.Tau >= termination)
        {
          return samples;
        }
      }
    }
  }
  return samples;
}

// MarchRay for the interpolation and cropping of this frame.
template <typename T>
double MarchRayOf(bool linear, bool crop, const vtkHybridBrickedScalars* sampler, const T* voxels,
  const vtkHybridTransferFunctionTable* table, const vtkHybridRayGenerator* gen,
  const std::vector<float>& segments, double maxSteps, double termination, RaySums& sums)
{
  if (linear)
  {
    return crop
      ? MarchRay<T, true, true>(sampler, voxels, table, gen, segments, maxSteps, termination, sums)
      : MarchRay<T, true, false>(sampler, voxels, table, gen, segments, maxSteps, termination, sums);
  }
  return crop
    ? MarchRay<T, false, true>(sampler, voxels, table, gen, segments, maxSteps, termination, sums)
    : MarchRay<T, false, false>(sampler, voxels, table, gen, segments, maxSteps, termination, sums);
}
}

//------------------------------------------------------------------------------
bool vtkHybridCPUCompositor::Update()
{
  return this->Scalars->Update(this->Volume);
}

//------------------------------------------------------------------------------
double vtkHybridCPUCompositor::Composite(const vtkHybridRayTile& tile, std::vector<float>& rgba) const
{
  rgba.assign(4 * static_cast<size_t>(tile.Width) * tile.Height, 0.0f);
  if (!this->Volume || !this->Table || !this->Generator || this->Scalars->GetBytesPerVoxel() == 0)
  {
    return 0.0;
  }
  const vtkHybridBrickedScalars* sampler = this->Scalars;
  const vtkHybridTransferFunctionTable* table = this->Table;
  const vtkHybridRayGenerator* gen = this->Generator;
  const bool linear = this->LinearInterpolation;
  const bool crop = gen->GetCroppingEnabled();
  const double termination = this->TerminationDepth;
  const double maxSteps = this->MaximumSteps;
  std::atomic<double> total(0.0);
  // Rays in blocks of Block x Block (a thread a row of blocks at a time): rays of a block
  // sample voxels near each other's at every depth, so a block's rays share cache lines in
  // both directions, where row after row the ray above was a whole row of rays ago.
  constexpr int Block = 8;
  const int blockRows = (tile.Height + Block - 1) / Block;
  vtkSMPTools::For(0, blockRows, [&](vtkIdType b, vtkIdType e) {
    std::vector<float> segments;
    double samples = 0.0;
    for (vtkIdType by = b; by < e; ++by)
    {
      const int y0 = static_cast<int>(by) * Block, y1 = std::min(y0 + Block, tile.Height);
      for (int x0 = 0; x0 < tile.Width; x0 += Block)
      {
        const int x1 = std::min(x0 + Block, tile.Width);
        for (int y = y0; y < y1; ++y)
        {
          const int j = y / tile.PacketSize;
          for (int x = x0; x < x1; ++x)
          {
            const int i = x / tile.PacketSize;
            if (tile.Index[vtkHybridRayTile::IndexComponents * (static_cast<size_t>(j) * tile.PacketsX + i) + 1] <= 0)
            {
              continue; // the packet meets nothing
            }
            segments.clear();
            gen->PixelSegments(tile, tile.X0 + x, tile.Y0 + y, segments);
            RaySums sums;
            sampler->WithVoxels([&](const auto* voxels) {
              samples += MarchRayOf(
                linear, crop, sampler, voxels, table, gen, segments, maxSteps, termination, sums);
              return 0.0f;
            });
            if (sums.Tau > 0.0)
            {
              float* out = &rgba[4 * (static_cast<size_t>(y) * tile.Width + x)];
              out[0] = static_cast<float>(sums.R);
              out[1] = static_cast<float>(sums.G);
              out[2] = static_cast<float>(sums.B);
              out[3] = static_cast<float>(-std::expm1(-sums.Tau));
            }
          }
        }
      }
    }
    double expected = total.load();
    while (!total.compare_exchange_weak(expected, expected + samples))
    {
    }
  });
  return total.load();
}

//------------------------------------------------------------------------------
void vtkHybridCPUCompositor::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "TerminationDepth: " << this->TerminationDepth << "\n";
  os << indent << "LinearInterpolation: " << this->LinearInterpolation << "\n";
  os << indent << "MaximumSteps: " << this->MaximumSteps << "\n";
}
