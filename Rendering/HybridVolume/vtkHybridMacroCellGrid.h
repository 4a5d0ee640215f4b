/**
 * @class   vtkHybridMacroCellGrid
 * @brief   Min/max per block of voxels, its "empty under this transfer function" flags, and the
 *          3D DDA that turns a ray into its non-empty segments.
 *
 * Block b along an axis covers index-space [b * BlockSize, (b + 1) * BlockSize]; its min and max
 * include the voxels on both faces, so any (trilinear or nearest) sample inside the block lies in
 * [min, max]. `UpdateRanges` runs when the scalars change, `Classify` when the transfer function
 * (or the blend mode) changes; both are parallel (vtkSMPTools). Classify also computes each
 * empty block's Chebyshev distance (in blocks) to the nearest non-empty one, and each
 * non-empty block's distance to the nearest empty one, so that Traverse jumps over a whole
 * empty neighbourhood, or through a whole solid one, at once instead of stepping block by
 * block: its cost follows the number of empty/non-empty transitions along the ray.
 */
#ifndef vtkHybridMacroCellGrid_h
#define vtkHybridMacroCellGrid_h

#include "hybridvrRenderingHybridVolumeModule.h" // for export macro
#include "vtkObject.h"

#include <cstdint> // for uint8_t
#include <vector>  // for std::vector

class vtkHybridScalarVolume;
class vtkHybridTransferFunctionTable;

class HYBRIDVRRENDERINGHYBRIDVOLUME_EXPORT vtkHybridMacroCellGrid : public vtkObject
{
public:
  static vtkHybridMacroCellGrid* New();
  vtkTypeMacro(vtkHybridMacroCellGrid, vtkObject);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  /// How a block is judged empty.
  enum ClassifyMode
  {
    OPACITY = 0, ///< composite / additive: no sample in the block has non-zero opacity
    MAXIMUM = 1, ///< MIP: the block's max is below every visible scalar
    MINIMUM = 2  ///< MinIP: the block's min is above every visible scalar
  };

  ///@{
  /// Voxels per block edge. Default 8.
  vtkSetClampMacro(BlockSize, int, 1, 256);
  vtkGetMacro(BlockSize, int);
  ///@}

  /// Recompute min/max per block (when the scalars or the block size changed).
  void UpdateRanges(vtkHybridScalarVolume* volume);

  /// Recompute the empty flags. Returns the number of non-empty blocks.
  vtkIdType Classify(vtkHybridTransferFunctionTable* table, int mode);

  const int* GetGridDimensions() const { return this->GridDims; }
  vtkIdType GetNumberOfBlocks() const { return this->Empty.size(); }
  vtkIdType GetNumberOfNonEmptyBlocks() const { return this->NonEmpty; }
  bool IsEmpty(int i, int j, int k) const
  {
    return this->Empty[(static_cast<size_t>(k) * this->GridDims[1] + j) * this->GridDims[0] + i] != 0;
  }
  vtkMTimeType GetRangesTime() const { return this->RangesTime; }

  /**
   * Append to `segments` (pairs t0, t1) the parts of [tIn, tOut] of the ray q(t) = q0 + t * dq
   * (index space) that cross non-empty blocks, front to back, adjacent blocks merged.
   */
  void Traverse(const double q0[3], const double dq[3], double tIn, double tOut,
    std::vector<double>& segments) const;

protected:
  vtkHybridMacroCellGrid();
  void ComputeDistances();
  void ChamferDistance(bool toEmpty, std::vector<uint8_t>& distance) const;
  ~vtkHybridMacroCellGrid() override;

  int BlockSize = 8;
  int GridDims[3] = { 0, 0, 0 };
  int VolumeDims[3] = { 0, 0, 0 };
  std::vector<float> Min, Max;
  std::vector<uint8_t> Empty;
  std::vector<uint8_t> Distance;     // empty blocks: to the nearest non-empty one (Chebyshev, <= 255)
  std::vector<uint8_t> FullDistance; // non-empty blocks: to the nearest empty one (<= 255)
  vtkIdType NonEmpty = 0;
  vtkMTimeType RangesTime = 0;
  vtkMTimeType SourceTime = 0;
  int SourceBlockSize = 0;

private:
  vtkHybridMacroCellGrid(const vtkHybridMacroCellGrid&) = delete;
  void operator=(const vtkHybridMacroCellGrid&) = delete;
};

#endif
