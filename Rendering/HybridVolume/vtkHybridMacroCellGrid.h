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
  /// BlockSize as a length in index space.
  double GetBlockLength() const { return this->BlockSize; }
  vtkIdType GetNumberOfBlocks() const { return this->Empty.size(); }
  vtkIdType GetNumberOfNonEmptyBlocks() const { return this->NonEmpty; }
  bool IsEmpty(int i, int j, int k) const
  {
    return this->Empty[(static_cast<size_t>(k) * this->GridDims[1] + j) * this->GridDims[0] + i] != 0;
  }
  vtkMTimeType GetRangesTime() const { return this->RangesTime; }

  /// The exact empty flags (1: empty), x fastest, GetGridDimensions() blocks.
  const std::vector<uint8_t>& GetEmptyFlags() const { return this->Empty; }
  /// Time of the last Classify (the GPU's occupancy texture follows it).
  vtkMTimeType GetClassifyTime() const { return this->ClassifyTime; }

  /**
   * Append to `segments` (pairs t0, t1) the parts of [tIn, tOut] of the ray q(t) = q0 + t * dq
   * (index space) that cross non-empty blocks, front to back, adjacent blocks merged.
   */
  void Traverse(const double q0[3], const double dq[3], double tIn, double tOut,
    std::vector<double>& segments) const;

  /**
   * Like Traverse, over the grid dilated by one block (a block counts as non-empty when it or
   * one of its 26 neighbours is): the segments cover the non-empty parts of every ray q'(t)
   * that stays within BlockSize (in each index-space axis) of q(t) at every t. One traversal
   * then serves a whole packet of neighbouring rays.
   */
  void TraverseDilated(const double q0[3], const double dq[3], double tIn, double tOut,
    std::vector<double>& segments) const;

  /**
   * Walk the exact blocks from t toward tEnd (either direction) for at most maxBlocks blocks
   * and return where the first non-empty block begins (tEnd when every block up to it is
   * empty; where the walk stopped when it ran out of blocks). Trims the ends of a segment found
   * on the dilated grid back to the ray's own non-empty blocks. invDq: 1 / dq per axis (any
   * value where dq is 0).
   */
  double SkipEmpty(const double q0[3], const double dq[3], const double invDq[3], double t,
    double tEnd, int maxBlocks) const;

protected:
  vtkHybridMacroCellGrid();
  void ComputeDistances();
  ~vtkHybridMacroCellGrid() override;

  // A block grid with its jump distances: the exact one, and the dilated one (one block of
  // empty ring around the volume, then dilated).
  struct Layer
  {
    int Dims[3] = { 0, 0, 0 };
    int Offset = 0; // index of the volume's block 0 in this layer, negated
    std::vector<uint8_t> Empty;
    std::vector<uint8_t> ToNonEmpty; // empty blocks: to the nearest non-empty (Chebyshev, <= 255)
    std::vector<uint8_t> ToEmpty;    // non-empty blocks: to the nearest empty
    void ComputeDistances();
  };
  void TraverseLayer(const Layer& layer, const double q0[3], const double dq[3], double tIn,
    double tOut, std::vector<double>& segments) const;
  Layer Exact;
  Layer Dilated;

  int BlockSize = 8;
  int GridDims[3] = { 0, 0, 0 };
  int VolumeDims[3] = { 0, 0, 0 };
  std::vector<float> Min, Max;
  std::vector<uint8_t> Empty;
  vtkIdType NonEmpty = 0;
  vtkMTimeType RangesTime = 0;
  vtkMTimeType ClassifyTime = 0;
  vtkMTimeType SourceTime = 0;
  int SourceBlockSize = 0;

private:
  vtkHybridMacroCellGrid(const vtkHybridMacroCellGrid&) = delete;
  void operator=(const vtkHybridMacroCellGrid&) = delete;
};

#endif
