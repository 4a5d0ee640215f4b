// vtkHybridVolumeStatistics: range, mean, percentiles and histogram of known volumes, non-finite
// voxels, the empty fraction (8-bit table and float paths), and every refused input.
#include "hybridSceneTestCheck.h"
#include "vtkDoubleArray.h"
#include "vtkFloatArray.h"
#include "vtkHybridVolumeStatistics.h"
#include "vtkImageData.h"
#include "vtkNew.h"
#include "vtkPiecewiseFunction.h"
#include "vtkPointData.h"
#include "vtkUnsignedCharArray.h"

#include <cstdlib>
#include <limits>
#include <string>

namespace
{
template <typename Array>
vtkSmartPointer<vtkImageData> Volume(int n, double (*value)(vtkIdType), int components = 1)
{
  auto image = vtkSmartPointer<vtkImageData>::New();
  image->SetDimensions(n, n, n);
  vtkNew<Array> values;
  values->SetName("v");
  values->SetNumberOfComponents(components);
  values->SetNumberOfTuples(static_cast<vtkIdType>(n) * n * n);
  for (vtkIdType i = 0; i < values->GetNumberOfTuples(); ++i)
  {
    for (int c = 0; c < components; ++c)
    {
      values->SetComponent(i, c, value(i));
    }
  }
  image->GetPointData()->SetScalars(values);
  return image;
}

void TestKnownVolume()
{
  // 10^3 voxels of value i % 100 (0..99, ten of each): mean 49.5, median 49.
  auto image = Volume<vtkUnsignedCharArray>(10, [](vtkIdType i) { return double(i % 100); });
  vtkNew<vtkHybridVolumeStatistics> stats;
  stats->SetInputData(image);
  stats->SetNumberOfBins(10);
  CHECK(stats->Update() == 1);
  CHECK(std::string(stats->GetScalarTypeName()) == "unsigned char");
  CHECK(std::string(stats->GetArrayName()) == "v");
  CHECK(stats->GetNumberOfVoxels() == 1000);
  CHECK(stats->GetNumberOfNonFiniteVoxels() == 0);
  CHECK(stats->GetMinimum() == 0.0 && stats->GetMaximum() == 99.0);
  CHECK(Near(stats->GetMean(), 49.5));
  CHECK(Near(stats->GetStandardDeviation(), 28.86607, 1e-6));
  CHECK(stats->GetPercentile(0) == 0.0);
  CHECK(stats->GetPercentile(50) == 49.0);   // integer percentiles are values of the volume
  CHECK(stats->GetPercentile(100) == 99.0);
  CHECK(std::isnan(stats->GetPercentile(101)));
  CHECK(std::isnan(stats->GetPercentile(-1)));
  CHECK(stats->GetNumberOfHistogramBins() == 10);
  long long total = 0;
  for (int b = 0; b < 10; ++b)
  {
    total += stats->GetHistogramCount(b);
  }
  CHECK(total == 1000);
  CHECK(stats->GetHistogramBinLow(0) == 0.0 && stats->GetHistogramBinHigh(9) == 99.0);
  CHECK(Near(stats->GetHistogramBinHigh(0), 9.9));
  CHECK(stats->GetHistogramCount(0) == 100); // 0..9
  CHECK(stats->GetHistogramCount(10) == 0 && std::isnan(stats->GetHistogramBinLow(-1)));

  // Empty space: opacity 0 up to 20, then a ramp: 21 values of 100 are empty.
  vtkNew<vtkPiecewiseFunction> opacity;
  opacity->AddPoint(0, 0);
  opacity->AddPoint(20, 0);
  opacity->AddPoint(99, 1);
  CHECK(Near(stats->ComputeEmptyFraction(opacity), 0.21));
  CHECK(stats->ComputeEmptyFraction(nullptr) == -1.0);
  CHECK(std::string(stats->GetErrorMessage()) == "no opacity function given");
}

void TestFloatsAndNonFinite()
{
  // Float values 0, 0.5, 1, ... with every 10th voxel NaN and voxel 1 +Inf.
  auto image = Volume<vtkFloatArray>(5, [](vtkIdType i) {
    return i % 10 == 0 ? std::numeric_limits<double>::quiet_NaN()
      : i == 1         ? std::numeric_limits<double>::infinity()
                       : 0.5 * double(i % 7);
  });
  vtkNew<vtkHybridVolumeStatistics> stats;
  stats->SetInputData(image);
  CHECK(stats->Update() == 1);
  CHECK(stats->GetNumberOfNonFiniteVoxels() == 13 + 1);
  CHECK(stats->GetMinimum() == 0.0 && stats->GetMaximum() == 3.0);
  CHECK(std::isfinite(stats->GetMean()));
  const double median = stats->GetPercentile(50);
  CHECK(median >= 1.0 && median <= 2.0);
  // NaN voxels count as the lowest value (empty here), +Inf as the highest (not empty).
  vtkNew<vtkPiecewiseFunction> opacity;
  opacity->AddPoint(0.0, 0.0);
  opacity->AddPoint(0.1, 1.0);
  long long zeros = 0;
  for (vtkIdType i = 0; i < 125; ++i)
  {
    zeros += (i % 10 == 0) || (i != 1 && i % 7 == 0);
  }
  CHECK(Near(stats->ComputeEmptyFraction(opacity), zeros / 125.0));

  // A constant volume: every voxel in bin 0.
  auto constant = Volume<vtkDoubleArray>(4, [](vtkIdType) { return 7.0; });
  stats->SetInputData(constant);
  stats->SetNumberOfBins(4);
  CHECK(stats->Update() == 1);
  CHECK(stats->GetHistogramCount(0) == 64 && stats->GetPercentile(30) == 7.0);
}

void TestRefused()
{
  vtkNew<vtkHybridVolumeStatistics> stats;
  CHECK(stats->Update() == 0);
  CHECK(std::string(stats->GetErrorMessage()) == "no volume given (SetInputData)");
  vtkNew<vtkImageData> empty;
  stats->SetInputData(empty);
  CHECK(stats->Update() == 0);
  CHECK(std::string(stats->GetErrorMessage()) == "the volume has no point scalars");
  stats->SetInputData(Volume<vtkFloatArray>(3, [](vtkIdType) { return 1.0; }, 3));
  CHECK(stats->Update() == 0);
  CHECK(std::string(stats->GetErrorMessage()).find("3 components") != std::string::npos);
  stats->SetInputData(Volume<vtkFloatArray>(3, [](vtkIdType) {
    return std::numeric_limits<double>::quiet_NaN();
  }));
  CHECK(stats->Update() == 0);
  CHECK(std::string(stats->GetErrorMessage()).find("no finite voxel") != std::string::npos);
  stats->SetInputData(Volume<vtkFloatArray>(3, [](vtkIdType) { return 1.0; }));
  for (int bins : { 0, -5, 70000 })
  {
    stats->SetNumberOfBins(bins);
    CHECK(stats->Update() == 0);
    CHECK(std::string(stats->GetErrorMessage()).find("between 1 and 65536 bins") != std::string::npos);
  }
  CHECK(std::isnan(stats->GetPercentile(50))); // nothing computed
  stats->SetNumberOfBins(8);
  CHECK(stats->Update() == 1); // the same object works again
}
} // namespace

int main()
{
  TestKnownVolume();
  TestFloatsAndNonFinite();
  TestRefused();
  return Failures == 0 ? EXIT_SUCCESS : EXIT_FAILURE;
}
