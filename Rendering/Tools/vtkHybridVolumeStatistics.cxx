#include "vtkHybridVolumeStatistics.h"

#include "vtkDataArray.h"
#include "vtkImageData.h"
#include "vtkObjectFactory.h"
#include "vtkPiecewiseFunction.h"
#include "vtkPointData.h"

#include <algorithm>
#include <cmath>
#include <limits>

vtkStandardNewMacro(vtkHybridVolumeStatistics);

namespace
{
constexpr int FineBins = 16384;
constexpr double NaN = std::numeric_limits<double>::quiet_NaN();

// The bin of a finite value in `bins` equal bins over [lo, hi] (the maximum in the last bin).
inline size_t BinOf(double v, double lo, double hi, size_t bins)
{
  if (!(hi > lo))
  {
    return 0;
  }
  const double t = (v - lo) / (hi - lo) * static_cast<double>(bins);
  return std::min(bins - 1, static_cast<size_t>(std::max(0.0, t)));
}

// Every voxel's value as a double, for any scalar type.
template <typename T, typename F>
void ForEachValue(const T* values, vtkIdType n, F&& f)
{
  for (vtkIdType i = 0; i < n; ++i)
  {
    f(static_cast<double>(values[i]));
  }
}

template <typename F>
void ForEachValue(vtkDataArray* array, F&& f)
{
  const vtkIdType n = array->GetNumberOfTuples();
  switch (array->GetDataType())
  {
    vtkTemplateMacro(ForEachValue(static_cast<const VTK_TT*>(array->GetVoidPointer(0)), n, f));
    default:
      for (vtkIdType i = 0; i < n; ++i)
      {
        f(array->GetComponent(i, 0));
      }
  }
}
} // namespace

//------------------------------------------------------------------------------
vtkHybridVolumeStatistics::vtkHybridVolumeStatistics()
  : NumberOfBins(32)
{
  this->Reset();
}

//------------------------------------------------------------------------------
vtkHybridVolumeStatistics::~vtkHybridVolumeStatistics() = default;

//------------------------------------------------------------------------------
void vtkHybridVolumeStatistics::SetInputData(vtkImageData* image)
{
  if (this->Input != image)
  {
    this->Input = image;
    this->Reset();
    this->Modified();
  }
}

//------------------------------------------------------------------------------
vtkImageData* vtkHybridVolumeStatistics::GetInput()
{
  return this->Input;
}

//------------------------------------------------------------------------------
bool vtkHybridVolumeStatistics::Fail(const std::string& message)
{
  this->ErrorMessage = message;
  return false;
}

//------------------------------------------------------------------------------
void vtkHybridVolumeStatistics::Reset()
{
  this->ScalarType = 0;
  this->ScalarTypeName.clear();
  this->ArrayName.clear();
  this->NumberOfVoxels = 0;
  this->NumberOfNonFiniteVoxels = 0;
  this->Minimum = this->Maximum = this->Mean = this->StandardDeviation = NaN;
  this->Histogram.clear();
  this->FineHistogram.clear();
  this->IntegerPercentiles = false;
}

//------------------------------------------------------------------------------
int vtkHybridVolumeStatistics::Update()
{
  this->Reset();
  this->ErrorMessage.clear();
  if (this->NumberOfBins < 1 || this->NumberOfBins > 65536)
  {
    return this->Fail("the histogram needs between 1 and 65536 bins, got " +
      std::to_string(this->NumberOfBins));
  }
  vtkDataArray* scalars = this->Input ? this->Input->GetPointData()->GetScalars() : nullptr;
  if (!this->Input)
  {
    return this->Fail("no volume given (SetInputData)");
  }
  if (!scalars)
  {
    return this->Fail("the volume has no point scalars");
  }
  if (scalars->GetNumberOfComponents() != 1)
  {
    return this->Fail("the volume's scalars have " +
      std::to_string(scalars->GetNumberOfComponents()) + " components; one is supported");
  }
  if (scalars->GetNumberOfTuples() == 0)
  {
    return this->Fail("the volume has no voxels");
  }
  this->ScalarType = scalars->GetDataType();
  this->ScalarTypeName = scalars->GetDataTypeAsString();
  this->ArrayName = scalars->GetName() ? scalars->GetName() : "";
  this->NumberOfVoxels = scalars->GetNumberOfTuples();

  // Pass 1: range, mean and variance (Welford), non-finite count.
  double lo = std::numeric_limits<double>::infinity(), hi = -lo, mean = 0.0, m2 = 0.0;
  long long finite = 0;
  ForEachValue(scalars, [&](double v) {
    if (!std::isfinite(v))
    {
      return;
    }
    ++finite;
    lo = std::min(lo, v);
    hi = std::max(hi, v);
    const double d = v - mean;
    mean += d / static_cast<double>(finite);
    m2 += d * (v - mean);
  });
  this->NumberOfNonFiniteVoxels = this->NumberOfVoxels - finite;
  if (finite == 0)
  {
    return this->Fail("the volume has no finite voxel (all " + std::to_string(this->NumberOfVoxels) +
      " are NaN or infinite)");
  }
  this->Minimum = lo;
  this->Maximum = hi;
  this->Mean = mean;
  this->StandardDeviation = std::sqrt(m2 / static_cast<double>(finite));

  // Pass 2: the histogram and the fine one for percentiles (one bin per value for integers
  // of a range up to 2^20 values: their percentiles are values of the volume).
  const size_t bins = static_cast<size_t>(this->NumberOfBins);
  const bool integers = scalars->GetDataType() != VTK_FLOAT && scalars->GetDataType() != VTK_DOUBLE;
  this->IntegerPercentiles = integers && hi - lo < 1048576.0;
  const size_t fine = this->IntegerPercentiles ? static_cast<size_t>(hi - lo) + 1 : FineBins;
  this->Histogram.assign(bins, 0);
  this->FineHistogram.assign(fine, 0);
  ForEachValue(scalars, [&](double v) {
    if (std::isfinite(v))
    {
      ++this->Histogram[BinOf(v, lo, hi, bins)];
      ++this->FineHistogram[this->IntegerPercentiles ? static_cast<size_t>(v - lo)
                                                     : BinOf(v, lo, hi, fine)];
    }
  });
  return 1;
}

//------------------------------------------------------------------------------
double vtkHybridVolumeStatistics::GetPercentile(double percent)
{
  if (this->FineHistogram.empty() || !(percent >= 0.0 && percent <= 100.0))
  {
    return NaN;
  }
  const long long finite = this->NumberOfVoxels - this->NumberOfNonFiniteVoxels;
  if (!(this->Maximum > this->Minimum))
  {
    return this->Minimum;
  }
  const double target = percent / 100.0 * static_cast<double>(finite);
  const size_t fine = this->FineHistogram.size();
  const double width = (this->Maximum - this->Minimum) / static_cast<double>(fine);
  double below = 0.0;
  for (size_t b = 0; b < fine; ++b)
  {
    const double count = static_cast<double>(this->FineHistogram[b]);
    if (count > 0.0 && below + count >= target)
    {
      if (this->IntegerPercentiles)
      {
        return this->Minimum + static_cast<double>(b);
      }
      const double t = std::min(1.0, std::max(0.0, (target - below) / count));
      return this->Minimum + (static_cast<double>(b) + t) * width;
    }
    below += count;
  }
  return this->Maximum;
}

//------------------------------------------------------------------------------
long long vtkHybridVolumeStatistics::GetHistogramCount(int bin)
{
  return bin >= 0 && bin < this->GetNumberOfHistogramBins() ? this->Histogram[bin] : 0;
}

//------------------------------------------------------------------------------
double vtkHybridVolumeStatistics::GetHistogramBinLow(int bin)
{
  const int n = this->GetNumberOfHistogramBins();
  if (bin < 0 || bin >= n)
  {
    return NaN;
  }
  return this->Minimum + (this->Maximum - this->Minimum) * bin / n;
}

//------------------------------------------------------------------------------
double vtkHybridVolumeStatistics::GetHistogramBinHigh(int bin)
{
  const int n = this->GetNumberOfHistogramBins();
  if (bin < 0 || bin >= n)
  {
    return NaN;
  }
  return bin == n - 1 ? this->Maximum
                      : this->Minimum + (this->Maximum - this->Minimum) * (bin + 1) / n;
}

//------------------------------------------------------------------------------
double vtkHybridVolumeStatistics::ComputeEmptyFraction(vtkPiecewiseFunction* opacity)
{
  this->ErrorMessage.clear();
  if (!opacity)
  {
    this->Fail("no opacity function given");
    return -1.0;
  }
  if (this->Histogram.empty() && !this->Update())
  {
    return -1.0;
  }
  vtkDataArray* scalars = this->Input->GetPointData()->GetScalars();
  const double lo = this->Minimum, hi = this->Maximum;
  const int type = scalars->GetDataType();
  const bool small = type == VTK_CHAR || type == VTK_SIGNED_CHAR || type == VTK_UNSIGNED_CHAR ||
    type == VTK_SHORT || type == VTK_UNSIGNED_SHORT;
  long long empty = 0;
  if (small)
  {
    // One evaluation per value of the type.
    const long long first = static_cast<long long>(lo);
    std::vector<unsigned char> isEmpty(static_cast<size_t>(hi - lo) + 1);
    for (size_t k = 0; k < isEmpty.size(); ++k)
    {
      isEmpty[k] = opacity->GetValue(static_cast<double>(first + static_cast<long long>(k))) <= 0.0;
    }
    ForEachValue(scalars, [&](double v) { empty += isEmpty[static_cast<size_t>(v - first)]; });
  }
  else
  {
    ForEachValue(scalars, [&](double v) {
      const double s = std::isfinite(v) ? v : (v > 0 ? hi : lo);
      empty += opacity->GetValue(s) <= 0.0;
    });
  }
  return static_cast<double>(empty) / static_cast<double>(this->NumberOfVoxels);
}

//------------------------------------------------------------------------------
void vtkHybridVolumeStatistics::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "Input: " << this->Input.GetPointer() << "\n";
  os << indent << "NumberOfBins: " << this->NumberOfBins << "\n";
  os << indent << "ScalarTypeName: " << this->ScalarTypeName << "\n";
  os << indent << "NumberOfVoxels: " << this->NumberOfVoxels << "\n";
  os << indent << "NumberOfNonFiniteVoxels: " << this->NumberOfNonFiniteVoxels << "\n";
  os << indent << "Minimum: " << this->Minimum << "\n";
  os << indent << "Maximum: " << this->Maximum << "\n";
  os << indent << "Mean: " << this->Mean << "\n";
  os << indent << "StandardDeviation: " << this->StandardDeviation << "\n";
  os << indent << "ErrorMessage: " << this->ErrorMessage << "\n";
}
