/**
 * @class   vtkHybridBrickedScalars
 * @brief   The CPU's copy of the normalized scalars, laid out for samples scattered along rays.
 *
 * vtkHybridCPUCompositor samples rays several voxels apart with steps several voxels long;
 * in the slice-by-slice layout of vtkHybridScalarVolume a trilinear sample then reads four
 * cache lines a row or a slice apart, each a likely miss, on pages of their own. Here the
 * volume is cut into bricks of BrickCells^3 cells, each stored with the voxels of its far
 * faces (an apron of one voxel shared with the next brick, the volume's last voxel repeated
 * where it ends), so that the eight voxels of any trilinear sample lie in one brick, a few
 * adjacent cache lines. Voxels are kept as small as exactness allows: 8- and 16-bit integer
 * scalars as their offset from the range's minimum (one or two bytes, exact), other types as
 * the 32-bit normalized floats. The storage asks for transparent huge pages (Linux), so that
 * scattered samples do not miss the TLB as well.
 *
 * Sampling follows the GPU's texture: index-space point q (voxel centres at integers) is
 * clamped to the voxel centres' box, then interpolated trilinearly or rounded to the nearest
 * voxel; the result is the normalized scalar (of vtkHybridScalarVolume's range).
 */
#ifndef vtkHybridBrickedScalars_h
#define vtkHybridBrickedScalars_h

#include "hybridvrRenderingHybridVolumeModule.h" // for export macro
#include "vtkObject.h"

#include <algorithm> // for std::min
#include <cstdint>   // for uint8_t, uint16_t
#include <vector>    // for std::vector

class vtkHybridScalarVolume;

class HYBRIDVRRENDERINGHYBRIDVOLUME_EXPORT vtkHybridBrickedScalars : public vtkObject
{
public:
  static vtkHybridBrickedScalars* New();
  vtkTypeMacro(vtkHybridBrickedScalars, vtkObject);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  /// Cells along a brick's edge (its voxels: BrickCells + 1 along each axis).
  static constexpr int BrickCells = 8;

  /**
   * Copy `volume`'s scalars (nothing happens when they did not change since the last call):
   * 8- and 16-bit integer inputs exactly as integers, everything else as floats. Returns true
   * when it copied.
   */
  bool Update(const vtkHybridScalarVolume* volume);

  /// Bytes a voxel takes (1, 2 or 4); 0 before the first Update.
  int GetBytesPerVoxel() const { return this->Bytes; }
  /// Memory of the copy in bytes.
  size_t GetMemorySize() const { return this->Storage.size(); }

  /// The normalized scalar at index-space point q, interpolated trilinearly.
  float Linear(const double q[3]) const
  {
    const float qf[3] = { static_cast<float>(q[0]), static_cast<float>(q[1]),
      static_cast<float>(q[2]) };
    return this->WithVoxels([&](const auto* v) { return this->LinearOf(v, qf); });
  }
  /// The normalized scalar of the voxel nearest to index-space point q.
  float Nearest(const double q[3]) const
  {
    const float qf[3] = { static_cast<float>(q[0]), static_cast<float>(q[1]),
      static_cast<float>(q[2]) };
    return this->WithVoxels([&](const auto* v) { return this->NearestOf(v, qf); });
  }

  /**
   * f(the voxels as the type they are stored in: const uint8_t*, const uint16_t* or const
   * float*), for loops that sample many points: they call LinearOf or NearestOf with that
   * pointer and pay the type's dispatch once, not per sample. Returns f's float.
   */
  template <typename F>
  float WithVoxels(F&& f) const
  {
    switch (this->Bytes)
    {
      case 1:
        return f(static_cast<const uint8_t*>(this->Voxels));
      case 2:
        return f(static_cast<const uint16_t*>(this->Voxels));
      default:
        return f(static_cast<const float*>(this->Voxels));
    }
  }

  /// Linear() with the voxels of WithVoxels.
  template <typename T>
  float LinearOf(const T* v, const float q[3]) const
  {
    int i[3], b[3];
    float t[3];
    for (int a = 0; a < 3; ++a)
    {
      const float c = std::min(std::max(q[a], 0.0f), this->Last[a]);
      i[a] = std::min(static_cast<int>(c), this->LastCell[a]);
      t[a] = c - static_cast<float>(i[a]);
      b[a] = i[a] / BrickCells;
    }
    const T* p = v + this->Offset(i, b);
    const float a00 = p[0] + t[0] * (float(p[1]) - float(p[0]));
    const float a10 = p[Edge] + t[0] * (float(p[Edge + 1]) - float(p[Edge]));
    const float a01 = p[Edge * Edge] + t[0] * (float(p[Edge * Edge + 1]) - float(p[Edge * Edge]));
    const float a11 = p[Edge * Edge + Edge] +
      t[0] * (float(p[Edge * Edge + Edge + 1]) - float(p[Edge * Edge + Edge]));
    const float b0 = a00 + t[1] * (a10 - a00);
    const float b1 = a01 + t[1] * (a11 - a01);
    return (b0 + t[2] * (b1 - b0)) * this->Scale;
  }

  /// Nearest() with the voxels of WithVoxels.
  template <typename T>
  float NearestOf(const T* v, const float q[3]) const
  {
    int i[3], b[3];
    for (int a = 0; a < 3; ++a)
    {
      const float c = std::min(std::max(q[a], 0.0f), this->Last[a]);
      i[a] = static_cast<int>(c + 0.5f);
      b[a] = std::min(i[a] / BrickCells, this->Bricks[a] - 1);
    }
    return static_cast<float>(v[this->Offset(i, b)]) * this->Scale;
  }

protected:
  vtkHybridBrickedScalars();
  ~vtkHybridBrickedScalars() override;

  static constexpr int Edge = BrickCells + 1; // voxels along a brick's edge
  static constexpr size_t BrickVoxels = static_cast<size_t>(Edge) * Edge * Edge;

  // The brick and the offset within it of the voxel with integer coordinates i (each in
  // [0, Dims - 1]); the cell of a linear sample starts at most BrickCells - 1 into its brick.
  size_t Offset(const int i[3], const int b[3]) const
  {
    const size_t brick =
      (static_cast<size_t>(b[2]) * this->Bricks[1] + b[1]) * this->Bricks[0] + b[0];
    return brick * BrickVoxels + (i[0] - BrickCells * b[0]) +
      Edge * ((i[1] - BrickCells * b[1]) + Edge * (i[2] - BrickCells * b[2]));
  }

  std::vector<uint8_t> Storage; // bricks, each BrickVoxels voxels of Bytes bytes
  const void* Voxels = nullptr;
  int Bytes = 0;
  int Dims[3] = { 0, 0, 0 };
  int Bricks[3] = { 0, 0, 0 };
  float Last[3] = { 0, 0, 0 };  // the last voxel's index per axis
  int LastCell[3] = { 0, 0, 0 }; // the last cell a linear sample may start in per axis
  float Scale = 1.0f;           // stored value -> normalized scalar
  vtkMTimeType BuiltFrom = 0;   // the scalar volume's BuildTime copied
  const vtkHybridScalarVolume* BuiltVolume = nullptr;

private:
  vtkHybridBrickedScalars(const vtkHybridBrickedScalars&) = delete;
  void operator=(const vtkHybridBrickedScalars&) = delete;
};

#endif
