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
// 1 - exp(-x) without cancellation for small x (what the shaders' hybridAlpha does with a series,
// GLSL having no expm1).
double Alpha(double x)
{
  return -std::expm1(-x);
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
  const double termination = this->TerminationDepth;
  const double maxSteps = this->MaximumSteps;
  std::atomic<double> total(0.0);
  vtkSMPTools::For(0, tile.Height, [&](vtkIdType b, vtkIdType e) {
    std::vector<float> segments;
    double samples = 0.0;
    for (vtkIdType y = b; y < e; ++y)
    {
      const int py = tile.Y0 + static_cast<int>(y);
      const int j = static_cast<int>(y) / tile.PacketSize;
      for (int x = 0; x < tile.Width; ++x)
      {
        const int i = x / tile.PacketSize;
        if (tile.Index[vtkHybridRayTile::IndexComponents * (static_cast<size_t>(j) * tile.PacketsX + i) + 1] <= 0)
        {
          continue; // the packet meets nothing
        }
        segments.clear();
        gen->PixelSegments(tile, tile.X0 + x, py, segments);
        double r = 0.0, g = 0.0, bl = 0.0, tau = 0.0, transmittance = 1.0;
        double left = maxSteps;
        for (size_t sg = 0; sg + 7 < segments.size() && left > 0.0 && tau < termination; sg += 8)
        {
          const float* seg = &segments[sg];
          const int n = static_cast<int>(std::min(static_cast<double>(seg[3]), left));
          left -= n;
          const double ds = seg[7];
          for (int k = 0; k < n; ++k)
          {
            ++samples;
            const double q[3] = { seg[0] + static_cast<double>(k) * seg[4],
              seg[1] + static_cast<double>(k) * seg[5], seg[2] + static_cast<double>(k) * seg[6] };
            const float qf[3] = { static_cast<float>(q[0]), static_cast<float>(q[1]),
              static_cast<float>(q[2]) };
            if (!gen->InsideCropping(qf))
            {
              continue;
            }
            const float s = linear ? sampler->Linear(q) : sampler->Nearest(q);
            const float* tf = table->EntryAt(s);
            const double xs = tf[3] * ds;
            if (xs > 0.0)
            {
              const double alpha = Alpha(xs);
              const double w = transmittance * alpha;
              r += w * tf[0];
              g += w * tf[1];
              bl += w * tf[2];
              transmittance *= 1.0 - alpha;
              tau += xs;
              if (tau >= termination)
              {
                break;
              }
            }
          }
        }
        if (tau > 0.0)
        {
          float* out = &rgba[4 * (static_cast<size_t>(y) * tile.Width + x)];
          out[0] = static_cast<float>(r);
          out[1] = static_cast<float>(g);
          out[2] = static_cast<float>(bl);
          out[3] = static_cast<float>(Alpha(tau));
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
