#include "vtkHybridHolePredictor.h"

#include "vtkHybridScalarVolume.h"
#include "vtkHybridTransferFunctionTable.h"
#include "vtkObjectFactory.h"
#include "vtkSMPTools.h"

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
  std::atomic<vtkIdType> saturated(0);
  vtkSMPTools::For(0, n, [&](vtkIdType b, vtkIdType e) {
    vtkIdType local = 0;
    for (vtkIdType h = b; h < e; ++h)
    {
      const vtkHybridHoleRay& hole = tile.Holes[h];
      const size_t pix =
        static_cast<size_t>(hole.Y - tile.Y0) * tile.Width + static_cast<size_t>(hole.X - tile.X0);
      const float* entry = &tile.Entry[4 * pix];
      const float* dir = &tile.Direction[4 * pix];
      const int steps = static_cast<int>(entry[3]);
      const double ds = dir[3];
      double tau = 0.0;
      for (int k = 0; k < steps; ++k)
      {
        const float fk = static_cast<float>(k);
        const float q[3] = { entry[0] + fk * dir[0], entry[1] + fk * dir[1],
          entry[2] + fk * dir[2] };
        float lo, hi;
        this->Volume->ValueBounds(q, this->LinearInterpolation, lo, hi);
        tau += this->Table->MinSigma(lo, hi) * ds;
        if (tau >= target)
        {
          break;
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
}
