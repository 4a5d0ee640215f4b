#include "vtkHybridHolePredictor.h"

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
  if (!this->Volume || !this->Table || n == 0)
  {
    return 0;
  }
  // A relative margin on top of the bound absorbs float rounding of the optical depth sums.
  const double target = this->TerminationDepth * (1.0 + 1e-4) + 1e-6;
  const bool linear = this->LinearInterpolation;
  const bool both = this->PreIntegration;
  const int widen = this->PreIntegration ? this->TableWidening : 0;
  std::atomic<vtkIdType> saturated(0);
  vtkSMPTools::For(0, n, [&](vtkIdType b, vtkIdType e) {
    vtkIdType local = 0;
    for (vtkIdType h = b; h < e; ++h)
    {
      const vtkHybridHoleRay& hole = tile.Holes[h];
      const size_t pix =
        static_cast<size_t>(hole.Y - tile.Y0) * tile.Width + static_cast<size_t>(hole.X - tile.X0);
      const int32_t* index = &tile.Index[vtkHybridRayTile::IndexComponents * pix];
      // The slab's steps: every segment before the hole's, then Skip steps of it.
      double tau = 0.0;
      for (int sg = index[0]; sg <= hole.Segment && tau < target; ++sg)
      {
        const float* seg = &tile.Segments[vtkHybridRayTile::SegmentFloats * static_cast<size_t>(sg)];
        const int steps = sg < hole.Segment ? static_cast<int>(seg[3]) : hole.Skip;
        const double ds = seg[7];
        float loPrev = 0.0f, hiPrev = 0.0f;
        if (both)
        {
          this->Volume->ValueBounds(seg, linear, loPrev, hiPrev);
        }
        for (int k = 0; k < steps; ++k)
        {
          // The GPU's sample positions, in float as it computes them.
          const float fk = static_cast<float>(both ? k + 1 : k);
          const float q[3] = { seg[0] + fk * seg[4], seg[1] + fk * seg[5], seg[2] + fk * seg[6] };
          float lo, hi;
          this->Volume->ValueBounds(q, linear, lo, hi);
          if (both)
          {
            // A pre-integrated step averages sigma between its two end scalars.
            tau += this->Table->MinSigma(std::min(lo, loPrev), std::max(hi, hiPrev), widen) * ds;
            loPrev = lo;
            hiPrev = hi;
          }
          else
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
}
