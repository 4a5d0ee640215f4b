/**
 * @class   vtkHybridPreIntegrationTable
 * @brief   Pre-integrated transfer functions (Engel, Kraus, Ertl 2001): per pair of scalars at
 *          the two ends of a step, the extinction and color averaged over the scalars between.
 *
 * A step whose scalar runs linearly from s_f to s_b has optical depth ds * sigma_avg with
 * sigma_avg = (1 / (u_b - u_f)) * integral of sigma(u) du over [u_f, u_b] (u: the point table's
 * texel coordinate), exactly, whatever the step length ds. Its color is what the step emits,
 * front to back with the attenuation inside the step, divided by its opacity: integrated over
 * sub-intervals of the scalar range (each with its exact optical depth and
 * extinction-weighted color) for the nominal step length StepLength, so a step that enters an
 * opaque material shows the material it crossed first. Point sampling instead takes sigma at
 * one scalar per step and misses whatever the transfer function does between samples:
 * pre-integration keeps thin features and sharp transfer functions at coarse steps, so the
 * same error costs fewer samples. Steps whose two scalars are within one table cell read the
 * point table at their midpoint instead (the shaders decide; see GetScale()).
 *
 * The table is built from vtkHybridTransferFunctionTable's point table (the values the point
 * sampling shaders read, linearly interpolated), in double precision and without prefix-sum
 * cancellation: entries of opacity 1 (vtkHybridTransferFunctionTable::SigmaLimit) are counted
 * as lengths of their own, so a step that touches them saturates and one that does not keeps
 * full precision. Size x Size RGBA floats: row = back scalar, column = front scalar, for
 * bilinear filtering by the GPU.
 */
#ifndef vtkHybridPreIntegrationTable_h
#define vtkHybridPreIntegrationTable_h

#include "hybridvrRenderingHybridVolumeModule.h" // for export macro
#include "vtkObject.h"

#include <cstdint> // for uint8_t
#include <vector>  // for std::vector

class vtkHybridTransferFunctionTable;

class HYBRIDVRRENDERINGHYBRIDVOLUME_EXPORT vtkHybridPreIntegrationTable : public vtkObject
{
public:
  static vtkHybridPreIntegrationTable* New();
  vtkTypeMacro(vtkHybridPreIntegrationTable, vtkObject);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  ///@{
  /// Entries per axis. Default 512 (4 MB of floats).
  vtkSetClampMacro(Size, int, 2, 4096);
  vtkGetMacro(Size, int);
  ///@}

  /**
   * Rebuild from the point table when it, Size or the nominal step length (world units: the
   * frame's sample distance) changed. Returns true when rebuilt.
   */
  bool Update(vtkHybridTransferFunctionTable* table, double stepLength);

  /// Size * Size RGBA floats (r, g, b, sigma_avg), row-major, row = back scalar.
  const float* GetTable() const { return this->Table.data(); }

  /// Grid coordinate per point-table texel: g = u * GetScale().
  float GetScale() const { return this->Scale; }

  /**
   * Point-table texels by which a bilinear look-up can reach beyond a step's scalar interval
   * (one grid cell, rounded up, plus one): what conservative bounds must widen by.
   */
  int GetWidening() const { return this->Widening; }

  /// Time of the last rebuild (the texture is re-uploaded after it).
  vtkMTimeType GetBuildTime() const { return this->BuildTime; }

  /**
   * The step from point-table texel coordinate uFront to uBack (either order) as the table
   * stores it at grid points: r, g, b (emitted color over opacity) and sigma_avg. For tests and
   * CPU checks.
   */
  void Average(double uFront, double uBack, double rgbSigma[4]) const;

protected:
  vtkHybridPreIntegrationTable();
  ~vtkHybridPreIntegrationTable() override;

  struct Prefix
  {
    double S = 0, K[3] = { 0, 0, 0 }, O = 0; // integrals of sigma, color * sigma, opaque length
  };
  Prefix PrefixAt(double u) const;
  void PointAt(double u, double rgbSigma[4]) const;
  double OpaqueEntry(double uFront, double uBack) const;

  int Size = 512;
  double StepLength = 1.0;
  std::vector<float> Table;
  std::vector<float> Points;       // copy of the point table (r, g, b, sigma)
  std::vector<uint8_t> Opaque;     // per interval [k, k + 1]: touches an opacity-1 entry
  std::vector<Prefix> Prefixes;    // at integer texels
  std::vector<int> NextOpaque;     // smallest opaque interval >= k (-1: none)
  std::vector<int> PreviousOpaque; // largest opaque interval <= k (-1: none)
  float Scale = 1.0f;
  int Widening = 1;
  vtkMTimeType SourceTime = 0;
  int SourceSize = 0;
  double SourceStep = 0.0;
  vtkMTimeType BuildTime = 0;

private:
  vtkHybridPreIntegrationTable(const vtkHybridPreIntegrationTable&) = delete;
  void operator=(const vtkHybridPreIntegrationTable&) = delete;
};

#endif
