/**
 * @class   vtkHybridVolumeStatistics
 * @brief   what a volume is: voxel count, scalar type, range, mean, percentiles, histogram, and
 *          the fraction of empty space under a transfer function
 *
 * vtkHybridVolumeStatistics has one job: summarize the active point scalars of a vtkImageData
 * (one component) for a person choosing a transfer function (`hybridvr info`,
 * `hybridvr.simple.Info()`). Non-finite voxels are counted and left out of the range, mean,
 * percentiles and histogram.
 *
 * @code{.cpp}
 * vtkNew<vtkHybridVolumeStatistics> stats;
 * stats->SetInputData(image);
 * stats->SetNumberOfBins(16);
 * if (!stats->Update()) { std::cerr << stats->GetErrorMessage() << "\n"; }
 * double empty = stats->ComputeEmptyFraction(property->GetScalarOpacity());
 * @endcode
 *
 * The histogram has NumberOfBins equal bins over [minimum, maximum] (bin i holds the values in
 * [low_i, high_i), the last bin includes the maximum; a constant volume has all its voxels in
 * bin 0). Percentiles of integer scalars are values of the volume (one bin per value, for
 * ranges up to 2^20 values); those of float scalars come from a histogram of 16384 bins, linear
 * within a bin (exact to 1/16384 of the range).
 *
 * Empty space: the fraction of voxels whose scalar opacity is 0, evaluated per voxel (for 8- and
 * 16-bit scalars once per value), with non-finite voxels taken as the mappers take them (NaN and
 * -Inf at the lowest finite value, +Inf at the highest).
 *
 * @sa vtkHybridTransferFunction
 */

#ifndef vtkHybridVolumeStatistics_h
#define vtkHybridVolumeStatistics_h

#include "hybridvrRenderingToolsModule.h" // For export macro
#include "vtkObject.h"
#include "vtkSmartPointer.h" // For ivars

#include <string> // For ivars
#include <vector> // For ivars

class vtkImageData;
class vtkPiecewiseFunction;

class HYBRIDVRRENDERINGTOOLS_EXPORT vtkHybridVolumeStatistics : public vtkObject
{
public:
  static vtkHybridVolumeStatistics* New();
  vtkTypeMacro(vtkHybridVolumeStatistics, vtkObject);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  ///@{
  /**
   * The volume (its active point scalars, one component). Default: none.
   */
  void SetInputData(vtkImageData* image);
  vtkImageData* GetInput();
  ///@}

  ///@{
  /**
   * Bins of the histogram, in [1, 65536]. Default: 32. Update() refuses other values.
   */
  vtkSetMacro(NumberOfBins, int);
  vtkGetMacro(NumberOfBins, int);
  ///@}

  /**
   * Compute everything. Return 1 on success, else 0 with GetErrorMessage() (no input, no point
   * scalars, several components, no voxels, no finite voxel, bins out of range).
   */
  int Update();

  /**
   * One line naming the problem of the last failed call; "" after a success.
   */
  const char* GetErrorMessage() { return this->ErrorMessage.c_str(); }

  ///@{
  /**
   * The scalars of the last Update(): type (VTK constant and name, e.g. "unsigned char"),
   * array name, voxels, voxels that are NaN or infinite.
   */
  int GetScalarType() { return this->ScalarType; }
  const char* GetScalarTypeName() { return this->ScalarTypeName.c_str(); }
  const char* GetArrayName() { return this->ArrayName.c_str(); }
  long long GetNumberOfVoxels() { return this->NumberOfVoxels; }
  long long GetNumberOfNonFiniteVoxels() { return this->NumberOfNonFiniteVoxels; }
  ///@}

  ///@{
  /**
   * Range, mean and standard deviation of the finite voxels.
   */
  double GetMinimum() { return this->Minimum; }
  double GetMaximum() { return this->Maximum; }
  double GetMean() { return this->Mean; }
  double GetStandardDeviation() { return this->StandardDeviation; }
  ///@}

  /**
   * The value below which `percent` % of the finite voxels lie, percent in [0, 100]; NaN
   * before a successful Update() or for a percent outside [0, 100].
   */
  double GetPercentile(double percent);

  ///@{
  /**
   * The histogram of the last Update(): count and bounds of bin i (0 and NaN out of range).
   */
  int GetNumberOfHistogramBins() { return static_cast<int>(this->Histogram.size()); }
  long long GetHistogramCount(int bin);
  double GetHistogramBinLow(int bin);
  double GetHistogramBinHigh(int bin);
  ///@}

  /**
   * The fraction in [0, 1] of voxels whose opacity is 0 (see the class description); -1 with
   * GetErrorMessage() when there is no input or no opacity function.
   */
  double ComputeEmptyFraction(vtkPiecewiseFunction* opacity);

protected:
  vtkHybridVolumeStatistics();
  ~vtkHybridVolumeStatistics() override;

  bool Fail(const std::string& message);
  void Reset();

  vtkSmartPointer<vtkImageData> Input;
  int NumberOfBins;
  std::string ErrorMessage;
  int ScalarType;
  std::string ScalarTypeName;
  std::string ArrayName;
  long long NumberOfVoxels;
  long long NumberOfNonFiniteVoxels;
  double Minimum;
  double Maximum;
  double Mean;
  double StandardDeviation;
  std::vector<long long> Histogram;
  std::vector<long long> FineHistogram;
  bool IntegerPercentiles;

private:
  vtkHybridVolumeStatistics(const vtkHybridVolumeStatistics&) = delete;
  void operator=(const vtkHybridVolumeStatistics&) = delete;
};

#endif
