/**
 * @class   vtkHybridScalarVolume
 * @brief   The volume's scalars as the GPU sees them: float, normalized, finite.
 *
 * Converts component 0 of the input's point scalars (any VTK scalar type) to float
 * sn = (s - Range[0]) / (Range[1] - Range[0]). The same array is uploaded as the 3D texture and
 * read by the CPU (macro cells, hole prediction), so both sides interpolate identical values.
 *
 * Non-finite voxels: NaN and -Inf become the lowest finite value, +Inf the highest (documented
 * in the README's numerical notes); a volume with no finite value is rejected. A constant volume
 * gets a unit-width range so that normalization never divides by zero; ranges near the float
 * limits or 1e-30 wide are normalized in double precision.
 */
#ifndef vtkHybridScalarVolume_h
#define vtkHybridScalarVolume_h

#include "hybridvrRenderingHybridVolumeModule.h" // for export macro
#include "vtkObject.h"

#include <algorithm> // for std::min
#include <cmath>     // for std::floor
#include <cstdint>   // for uint8_t, uint16_t
#include <string>    // for std::string
#include <vector>    // for std::vector

class vtkDataArray;
class vtkImageData;

class HYBRIDVRRENDERINGHYBRIDVOLUME_EXPORT vtkHybridScalarVolume : public vtkObject
{
public:
  static vtkHybridScalarVolume* New();
  vtkTypeMacro(vtkHybridScalarVolume, vtkObject);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  /**
   * Convert the scalars of `image` (component 0 of the active point scalars, or of the array
   * selected by name when `arrayName` is set). Returns false with `GetError()` on bad input.
   * Does nothing when the image and its scalars did not change since the last call.
   */
  bool Update(vtkImageData* image, const char* arrayName = nullptr);

  const std::string& GetError() const { return this->Error; }
  const int* GetDimensions() const { return this->Dimensions; }
  const double* GetRange() const { return this->Range; }
  const float* GetData() const { return this->Data.data(); }
  /// Number of non-finite voxels that were replaced.
  vtkIdType GetNumberOfNonFiniteVoxels() const { return this->NonFinite; }
  ///@{
  /**
   * What the GPU gets: GetGPUData() holds GetGPUType() voxels (VTK_UNSIGNED_SHORT for 8- and
   * 16-bit scalars, as normalized integers; VTK_UNSIGNED_CHAR for 8-bit scalars with
   * GPUNearest, and for large label volumes with GPUFloat (LabelBytesVoxels); else the floats
   * of GetData()); a fetched value v in [0, 1] is the normalized scalar
   * v * GetGPUScale() + GetGPUBias().
   */
  const void* GetGPUData() const;
  int GetGPUType() const { return this->GPUType; }
  /// The VTK scalar type of the input's scalars (of the last Update).
  int GetInputType() const { return this->InputType; }
  ///@}

  ///@{
  /**
   * Send every scalar type to the GPU as the 32-bit floats of GetData() (twice the memory of
   * the normalized 16-bit integers of 8- and 16-bit scalars). Default false. Software
   * rasterizers filter float textures faster than normalized integers (Mesa's llvmpipe: about
   * 7 % of a frame); the mapper turns this on there. A change takes effect at the next Update.
   */
  vtkSetMacro(GPUFloat, bool);
  vtkGetMacro(GPUFloat, bool);
  ///@}

  ///@{
  /**
   * The volume is sampled with nearest interpolation: 8-bit scalars go to the GPU as normalized
   * 8-bit integers (VTK_UNSIGNED_CHAR; GPUFloat aside). Unfiltered, a fetch returns the stored
   * byte exactly, so nothing is lost, and the texture takes a quarter of the floats' memory
   * (on a software rasterizer a coarse step's fetch is a cache miss, and a smaller texture
   * misses less). Interpolated, 8-bit textures may be filtered in 8-bit arithmetic, hence
   * nearest only. Default false; the mapper sets it from the volume property's interpolation.
   * A change takes effect at the next Update (8-bit scalars only).
   */
  vtkSetMacro(GPUNearest, bool);
  vtkGetMacro(GPUNearest, bool);
  ///@}

  ///@{
  /**
   * With GPUFloat, 8-bit scalars of 63 levels or fewer (label maps, segmentations: the range
   * spans at most 63 data units) in a volume of at least this many voxels go to the GPU as
   * 8-bit integers scaled by k = floor(255 / levels) (4 or more): (s - Range[0]) * k, every
   * voxel exact, a quarter of the floats' memory. Interpolated in 8-bit arithmetic (llvmpipe)
   * a value moves by at most 1/255 of the bytes' range, 1/k of a data unit (1/8 for labels 0 to
   * 29): the frog's tissues (32 million voxels) at 4 voxels a step rendered 20 % faster for
   * 0.2-0.8 % more error against the exact integral, at 1 voxel as fast. A small volume keeps the
   * floats: its fetches hit the cache anyway and llvmpipe filters 8-bit texels slower (the
   * same labels at 1.8 million voxels rendered 25-40 % slower as bytes). Default 16777216
   * (a 64 MiB float texture); 0 for every size. A change takes effect at the next Update.
   */
  vtkSetClampMacro(LabelBytesVoxels, vtkIdType, 0, VTK_ID_MAX);
  vtkGetMacro(LabelBytesVoxels, vtkIdType);
  ///@}

  ///@{
  double GetGPUScale() const { return this->GPUScale; }
  double GetGPUBias() const { return this->GPUBias; }
  ///@}

  /// Time of the last conversion (the 3D texture and macro cells rebuild after it).
  vtkMTimeType GetBuildTime() const { return this->BuildTime; }

  float At(int i, int j, int k) const
  {
    return this->Data[(static_cast<size_t>(k) * this->Dimensions[1] + j) * this->Dimensions[0] + i];
  }

  /**
   * The interval of values any interpolation at index-space point q can return: min and max of
   * the (up to) 8 voxels around q for linear interpolation, the nearest voxel for nearest. Any
   * convex weighting (whatever the GPU's filter precision) stays inside it.
   */
  void ValueBounds(const float q[3], bool linear, float& lo, float& hi, float tolerance = 0.0f) const
  {
    // Every voxel any position within `tolerance` (per axis) of q may read.
    int i0[3], i1[3];
    for (int a = 0; a < 3; ++a)
    {
      const int last = this->Dimensions[a] - 1;
      const float x0 = std::min(std::max(q[a] - tolerance, 0.0f), static_cast<float>(last));
      const float x1 = std::min(std::max(q[a] + tolerance, 0.0f), static_cast<float>(last));
      if (linear)
      {
        i0[a] = static_cast<int>(std::floor(x0));
        i1[a] = std::min(static_cast<int>(std::floor(x1)) + 1, last);
      }
      else
      {
        i0[a] = std::min(static_cast<int>(std::floor(x0 + 0.5f)), last);
        i1[a] = std::min(static_cast<int>(std::floor(x1 + 0.5f)), last);
      }
    }
    lo = hi = this->At(i0[0], i0[1], i0[2]);
    for (int k = i0[2]; k <= i1[2]; ++k)
    {
      for (int j = i0[1]; j <= i1[1]; ++j)
      {
        for (int i = i0[0]; i <= i1[0]; ++i)
        {
          const float v = this->At(i, j, k);
          lo = v < lo ? v : lo;
          hi = v > hi ? v : hi;
        }
      }
    }
  }

protected:
  vtkHybridScalarVolume();
  ~vtkHybridScalarVolume() override;

  void BuildGPUData(vtkDataArray* scalars);

  std::vector<float> Data;
  std::vector<uint16_t> GPUData16;
  std::vector<uint8_t> GPUData8;
  int GPUType = VTK_FLOAT;
  int InputType = VTK_FLOAT;
  bool GPUFloat = false;
  bool GPUFloatBuilt = false; // GPUFloat when the GPU data were last built
  bool GPUNearest = false;
  bool GPUNearestBuilt = false; // GPUNearest when the GPU data were last built
  vtkIdType LabelBytesVoxels = 16777216;
  vtkIdType LabelBytesVoxelsBuilt = 16777216; // LabelBytesVoxels when the GPU data were built
  bool Input8Bit = false;       // the input's scalars are 8-bit integers
  double GPUScale = 1.0;
  double GPUBias = 0.0;
  int Dimensions[3] = { 0, 0, 0 };
  double Range[2] = { 0.0, 1.0 };
  vtkIdType NonFinite = 0;
  std::string Error;
  vtkMTimeType InputTime = 0;
  vtkImageData* LastInput = nullptr;
  std::string LastArray;
  vtkMTimeType BuildTime = 0;

private:
  vtkHybridScalarVolume(const vtkHybridScalarVolume&) = delete;
  void operator=(const vtkHybridScalarVolume&) = delete;
};

#endif
