#include "vtkHybridHolePredictor.h"

#include "vtkHybridRayGenerator.h"
#include "vtkHybridScalarVolume.h"
#include "vtkHybridTransferFunctionTable.h"
#include "vtkObjectFactory.h"
#include "vtkSMPTools.h"

#include <algorithm>
#include <atomic>

vtkStandardNewMacro(vtkHybridHolePredictor);

vtkHybridHolePredictor::vtkHybridHolePredictor() = default;
vtkHybridHolePredictor::~vtkHybridHolePredictor() = default;

//------------------------------------------------------------------------------
vtkIdType vtkHybridHolePredictor::Predict(vtkHybridRayTile& tile) const
{
  const vtkIdType n = static_cast<vtkIdType>(tile.Holes.size());
  tile.PredictedSaturated.assign(n, 0);
  if (!this->Volume || !this->Table || !this->Generator || n == 0)
  {
    return 0;
  }
  // A relative margin on top of the bound absorbs float rounding of the optical depth sums.
  const double target = this->TerminationDepth * (1.0 + 1e-4) + 1e-6;
  const bool linear = this->LinearInterpolation;
  const bool both = this->PreIntegration;
  const int widen = this->PreIntegration ? this->TableWidening : 0;
  const int budget = this->SlabSteps;
  const vtkHybridRayGenerator* gen = this->Generator;
  std::atomic<vtkIdType> saturated(0);
  vtkSMPTools::For(0, n, [&](vtkIdType b, vtkIdType e) {
    vtkIdType local = 0;
    std::vector<float> segments;
    for (vtkIdType h = b; h < e; ++h)
    {
      const vtkHybridHoleRay& hole = tile.Holes[h];
      segments.clear();
      gen->PixelSegments(tile, hole.X, hole.Y, segments);
      // The slab's first `budget` steps, at the positions the CPU computes for this ray; the
      // GPU's float positions differ by rounding, which the widened bounds cover.
      double tau = 0.0;
      int left = budget;
      for (size_t sg = 0; sg + 7 < segments.size() && left > 0 && tau < target; sg += 8)
      {
        const float* seg = &segments[sg];
        const int steps = std::min(left, static_cast<int>(seg[3]));
        left -= steps;
        const double ds = seg[7];
        float loPrev = 0.0f, hiPrev = 0.0f;
        if (both)
        {
          this->Volume->ValueBounds(seg, linear, loPrev, hiPrev, this->PositionTolerance);
        }
        for (int k = 0; k < steps; ++k)
        {
          const float fk = static_cast<float>(both ? k + 1 : k);
          const float q[3] = { seg[0] + fk * seg[4], seg[1] + fk * seg[5], seg[2] + fk * seg[6] };
          float lo, hi;
          this->Volume->ValueBounds(q, linear, lo, hi, this->PositionTolerance);
          const bool inside = gen->InsideCropping(q);
          if (both)
          {
            // A pre-integrated step averages sigma between its two end scalars.
            if (inside)
            {
              tau += this->Table->MinSigma(std::min(lo, loPrev), std::max(hi, hiPrev), widen) * ds;
            }
            loPrev = lo;
            hiPrev = hi;
          }
          else if (inside)
          {
            tau += this->Table->MinSigma(lo, hi) * ds;
          }
          if (tau >= target)
          {
            break;
          }
        }
      }
      if (tau >= target)
      {
        tile.PredictedSaturated[h] = 1;
        ++local;
      }
    }
    saturated += local;
  });
  return saturated;
}

//------------------------------------------------------------------------------
void vtkHybridHolePredictor::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "TerminationDepth: " << this->TerminationDepth << "\n";
  os << indent << "LinearInterpolation: " << this->LinearInterpolation << "\n";
  os << indent << "PreIntegration: " << this->PreIntegration << "\n";
  os << indent << "TableWidening: " << this->TableWidening << "\n";
  os << indent << "SlabSteps: " << this->SlabSteps << "\n";
  os << indent << "PositionTolerance: " << this->PositionTolerance << "\n";
}
