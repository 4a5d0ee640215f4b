/**
 * @class   vtkHybridHolePredictor
 * @brief   Step 3 of the hybrid frame: which rays are still unsaturated after the slab pass.
 *
 * Runs on the CPU while the GPU renders the slabs, and errs in one direction only. For each
 * hole candidate it builds the ray as the slab shader does (vtkHybridRayGenerator::PixelSegments,
 * in double precision) and walks its first SlabSteps steps, adding per step the smallest
 * extinction that any interpolation of the voxels near the sample can give
 * (vtkHybridScalarVolume::ValueBounds over every cell within PositionTolerance of the sample,
 * so the GPU's float positions are covered, then vtkHybridTransferFunctionTable::MinSigma;
 * with pre-integration over the scalar bounds of both ends of the step, widened by the
 * pre-integration table's cell): a lower bound of the optical depth the GPU accumulates,
 * whatever its filtering precision. A ray is predicted saturated only when that
 * bound reaches the termination depth; every other candidate stays a hole, and the hole-filling
 * shader reads the slab's real opacity first, so a wrong "hole" costs one texture read and a
 * wrong "saturated" cannot happen (up to float rounding of sample positions, which the
 * mapper's VerifyPrediction mode counts).
 */
#ifndef vtkHybridHolePredictor_h
#define vtkHybridHolePredictor_h

#include "hybridvrRenderingHybridVolumeModule.h" // for export macro
#include "vtkHybridRayTile.h"                    // for vtkHybridRayTile
#include "vtkObject.h"

class vtkHybridRayGenerator;
class vtkHybridScalarVolume;
class vtkHybridTransferFunctionTable;

class HYBRIDVRRENDERINGHYBRIDVOLUME_EXPORT vtkHybridHolePredictor : public vtkObject
{
public:
  static vtkHybridHolePredictor* New();
  vtkTypeMacro(vtkHybridHolePredictor, vtkObject);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  void SetVolume(const vtkHybridScalarVolume* v) { this->Volume = v; }
  void SetTable(const vtkHybridTransferFunctionTable* t) { this->Table = t; }
  /// The generator that built the rays (their positions and steps).
  void SetGenerator(const vtkHybridRayGenerator* g) { this->Generator = g; }

  ///@{
  /// Steps of the slab pass (N). Default 128.
  vtkSetMacro(SlabSteps, int);
  vtkGetMacro(SlabSteps, int);
  ///@}
  ///@{
  /// Index-space distance within which the GPU's sample positions lie. Default 1e-3.
  vtkSetMacro(PositionTolerance, float);
  vtkGetMacro(PositionTolerance, float);
  ///@}

  ///@{
  /// Optical depth at which a ray counts as saturated (the shaders' termination depth).
  vtkSetMacro(TerminationDepth, double);
  vtkGetMacro(TerminationDepth, double);
  ///@}
  ///@{
  /// Linear (true) or nearest (false) interpolation, as the GPU samples. Default true.
  vtkSetMacro(LinearInterpolation, bool);
  vtkGetMacro(LinearInterpolation, bool);
  ///@}

  ///@{
  /**
   * The slab integrates pre-integrated steps (both ends of each step). `TableWidening`: point
   * table texels by which the pre-integration table's bilinear filtering can reach beyond a
   * step's scalar interval. Default off, 0.
   */
  vtkSetMacro(PreIntegration, bool);
  vtkGetMacro(PreIntegration, bool);
  vtkSetMacro(TableWidening, int);
  vtkGetMacro(TableWidening, int);
  ///@}

  /**
   * Fill tile.PredictedSaturated (one flag per hole). Returns the number of holes that were
   * predicted saturated. Parallel over holes (vtkSMPTools).
   */
  vtkIdType Predict(vtkHybridRayTile& tile) const;

protected:
  vtkHybridHolePredictor();
  ~vtkHybridHolePredictor() override;

  const vtkHybridScalarVolume* Volume = nullptr;
  const vtkHybridTransferFunctionTable* Table = nullptr;
  const vtkHybridRayGenerator* Generator = nullptr;
  int SlabSteps = 128;
  float PositionTolerance = 1e-3f;
  double TerminationDepth = 6.2146080984221914; // -ln(1 - 0.998)
  bool LinearInterpolation = true;
  bool PreIntegration = false;
  int TableWidening = 0;

private:
  vtkHybridHolePredictor(const vtkHybridHolePredictor&) = delete;
  void operator=(const vtkHybridHolePredictor&) = delete;
};

#endif
