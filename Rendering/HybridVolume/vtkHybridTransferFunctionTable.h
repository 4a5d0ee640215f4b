/**
 * @class   vtkHybridTransferFunctionTable
 * @brief   Transfer functions sampled into the one table that both the CPU and the GPU read.
 *
 * The table holds, for `Size` scalars spread evenly over the transfer functions' range, the color
 * (r, g, b) and the extinction coefficient sigma = -ln(1 - a) / u per world unit, where a is the
 * scalar opacity and u the ScalarOpacityUnitDistance (VTK's convention, Documentation/numerics.md, "The model").
 * Opacity 1 gives a large finite sigma (SigmaLimit) so that no NaN or Inf ever enters a shader.
 *
 * The GPU reads the nearest entry (a GL_NEAREST fetch at the texel coordinate the shaders use);
 * the CPU look-up `SigmaAt` picks the same entry (up to the rounding of the coordinate at an
 * entry boundary, which `MinSigma`'s floor-to-ceil range covers), so hole prediction sees the
 * values the GPU sees. `MinSigma`
 * answers "the smallest sigma anywhere in a scalar interval" in O(1) (sparse table), and
 * `IsRangeVisible` answers "is any opacity non-zero in a scalar interval" in O(1) (prefix
 * count): the macro-cell grid and the conservative hole prediction rely on them.
 *
 * Scalars are given normalized: sn = (s - DataRange[0]) / (DataRange[1] - DataRange[0]).
 */
#ifndef vtkHybridTransferFunctionTable_h
#define vtkHybridTransferFunctionTable_h

#include "hybridvrRenderingHybridVolumeModule.h" // for export macro
#include "vtkObject.h"

#include <algorithm> // for std::min
#include <cmath>     // for std::floor
#include <vector>    // for std::vector

class vtkVolumeProperty;

class HYBRIDVRRENDERINGHYBRIDVOLUME_EXPORT vtkHybridTransferFunctionTable : public vtkObject
{
public:
  static vtkHybridTransferFunctionTable* New();
  vtkTypeMacro(vtkHybridTransferFunctionTable, vtkObject);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  /// The largest extinction stored (opacity 1). Any step longer than ~1e-18 saturates with it.
  static constexpr float SigmaLimit = 1.0e20f;

  ///@{
  /**
   * Number of table entries. Default 4096.
   */
  vtkSetClampMacro(Size, int, 2, 65536);
  vtkGetMacro(Size, int);
  ///@}

  /**
   * Sample the property's component-0 transfer functions. `dataRange` is the range the volume's
   * scalars were normalized with. Returns true when the table changed (caller re-uploads).
   */
  bool Update(vtkVolumeProperty* property, const double dataRange[2]);

  /// RGBA floats, Size entries: r, g, b, sigma (per world unit).
  const float* GetTable() const { return this->Table.data(); }

  ///@{
  /**
   * Normalized scalar to texel coordinate: u = sn * Scale + Bias, clamped to [0, Size - 1].
   * A GL texture of width Size samples it at (u + 0.5) / Size.
   */
  float GetScale() const { return this->Scale; }
  float GetBias() const { return this->Bias; }
  ///@}

  /// The scalar range the table spans (the transfer functions' range).
  const double* GetTableRange() const { return this->TableRange; }

  /// ScalarOpacityUnitDistance the table was built with.
  double GetUnitDistance() const { return this->UnitDistance; }

  /// Texel coordinate of a normalized scalar (clamped).
  float TexelCoordinate(float sn) const
  {
    float u = sn * this->Scale + this->Bias;
    u = u < 0.0f ? 0.0f : u;
    return u > static_cast<float>(this->Size - 1) ? static_cast<float>(this->Size - 1) : u;
  }

  /// The entry (r, g, b, sigma) of a normalized scalar: the nearest, as a GL_NEAREST fetch
  /// picks it.
  const float* EntryAt(float sn) const
  {
    // (TexelCoordinate is clamped to [0, Size - 1]: truncation is floor there.)
    const int i = std::min(static_cast<int>(this->TexelCoordinate(sn) + 0.5f), this->Size - 1);
    return &this->Table[4 * static_cast<size_t>(i)];
  }

  /// sigma at a normalized scalar (of the nearest entry).
  float SigmaAt(float sn) const { return this->EntryAt(sn)[3]; }

  /**
   * The smallest sigma that any look-up of a scalar in [snMin, snMax] can return (nearest or
   * linearly filtered: entries floor(u(snMin)) to ceil(u(snMax)) are considered); with
   * `widen` > 0 the interval is widened by that many table texels on each side.
   */
  float MinSigma(float snMin, float snMax, int widen = 0) const;

  /// True when some scalar in [snMin, snMax] has non-zero opacity.
  bool IsRangeVisible(float snMin, float snMax) const;

  /// The largest extinction in the table (per world unit).
  float GetMaxSigma() const { return this->MaxSigma; }

  /// True when some entry has zero opacity (empty-space skipping can pay off).
  bool HasTransparentRange() const { return this->TransparentEntries > 0; }
  /// True when every entry has zero opacity (nothing to draw).
  bool IsFullyTransparent() const { return this->TransparentEntries == this->Size; }

  ///@{
  /**
   * Normalized scalar range over which the opacity is non-zero (empty when fully transparent).
   * MIP can skip blocks whose max is below VisibleMin; MinIP those whose min is above VisibleMax.
   */
  float GetVisibleMin() const { return this->VisibleMin; }
  float GetVisibleMax() const { return this->VisibleMax; }
  ///@}

protected:
  vtkHybridTransferFunctionTable();
  ~vtkHybridTransferFunctionTable() override;

  void BuildQueries();
  void EntryRange(float snMin, float snMax, int& i0, int& i1, int widen = 0) const;

  int Size = 4096;
  std::vector<float> Table;
  std::vector<int> VisiblePrefix;            // count of non-zero entries before i
  std::vector<std::vector<float>> SparseMin; // SparseMin[k][i] = min sigma over [i, i + 2^k)
  float Scale = 1.0f;
  float Bias = 0.0f;
  double TableRange[2] = { 0.0, 1.0 };
  double DataRange[2] = { 0.0, 1.0 };
  double UnitDistance = 1.0;
  int TransparentEntries = 0;
  float MaxSigma = 0.0f;
  float VisibleMin = 1.0f;
  float VisibleMax = 0.0f;
  vtkMTimeType PropertyTime = 0;
  vtkVolumeProperty* LastProperty = nullptr;

private:
  vtkHybridTransferFunctionTable(const vtkHybridTransferFunctionTable&) = delete;
  void operator=(const vtkHybridTransferFunctionTable&) = delete;
};

#endif
