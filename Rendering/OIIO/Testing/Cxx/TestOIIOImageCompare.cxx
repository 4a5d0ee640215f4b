// Tests vtkOIIOImageCompare (exact metrics for known differences, errors, diff image) and
// vtkHybridImageRegression / vtkOIIOImageCompare::CompareToBaseline (blank rejection, missing
// baseline, update mode, tolerance, the project's real baseline folder).
#include "TestOIIOHelpers.h"

#include "vtkHybridImageRegression.h"
#include "vtkOIIOImageCompare.h"
#include "vtkOIIOImageReader.h"
#include "vtkOIIOImageWriter.h"

#include "vtkUnsignedCharArray.h"

#include <cstdlib>
#include <limits>

namespace fs = std::filesystem;
using oiiotest::ErrorCatcher;

namespace
{
// 4x4 RGBA, every sample 0.5, except two samples that differ by exactly representable amounts.
float Reference(int, int, int)
{
  return 0.5f;
}
float Changed(int x, int y, int c)
{
  if (x == 1 && y == 2 && c == 0)
  {
    return 0.75f; // +0.25 in R
  }
  if (x == 3 && y == 3 && c == 1)
  {
    return 0.375f; // -0.125 in G
  }
  return 0.5f;
}

// A smooth pattern for the regression tests: not blank, and a known 8-bit quantisation.
float Gradient(int x, int y, int c)
{
  switch (c)
  {
    case 0:
      return x / 31.0f;
    case 1:
      return y / 31.0f;
    case 2:
      return 0.5f;
    default:
      return 1.0f;
  }
}

void TestKnownMetrics()
{
  auto reference = oiiotest::MakeFloatImage(4, 4, 4, Reference);
  auto image = oiiotest::MakeFloatImage(4, 4, 4, Changed);
  vtkNew<vtkOIIOImageCompare> compare;
  OIIO_CHECK(compare->CompareImages(image, reference) == 1, compare->GetErrorMessage());

  // Squared differences: 0.25^2 + 0.125^2 = 0.078125 over 16 pixels x 4 channels.
  const double mse = 0.078125 / 64.0;
  OIIO_CHECK_NEAR(compare->GetRMSE(), std::sqrt(mse), 1e-15, "RMSE");
  OIIO_CHECK_NEAR(compare->GetMaxAbsError(), 0.25, 0.0, "max abs error");
  OIIO_CHECK_NEAR(compare->GetPSNR(), -10.0 * std::log10(mse), 1e-12, "PSNR");
  OIIO_CHECK_NEAR(compare->GetPSNR(), 29.1339, 1e-4, "PSNR value");
  OIIO_CHECK_NEAR(compare->GetChannelRMSE(0), std::sqrt(0.0625 / 16.0), 1e-15, "RMSE R");
  OIIO_CHECK_NEAR(compare->GetChannelRMSE(1), std::sqrt(0.015625 / 16.0), 1e-15, "RMSE G");
  OIIO_CHECK_NEAR(compare->GetChannelRMSE(2), 0.0, 0.0, "RMSE B");
  OIIO_CHECK_NEAR(compare->GetChannelRMSE(3), 0.0, 0.0, "RMSE A");
  OIIO_CHECK_NEAR(compare->GetChannelMaxAbsError(0), 0.25, 0.0, "max R");
  OIIO_CHECK_NEAR(compare->GetChannelMaxAbsError(1), 0.125, 0.0, "max G");
  OIIO_CHECK(std::isnan(compare->GetChannelRMSE(4)), "channel out of range");
  OIIO_CHECK(compare->GetNumberOfPixelsAboveThreshold() == 2, "pixels above 1/255");
  OIIO_CHECK(compare->GetNumberOfPixels() == 16 && compare->GetNumberOfChannels() == 4, "counts");
  compare->SetThreshold(0.2);
  compare->CompareImages(image, reference);
  OIIO_CHECK(compare->GetNumberOfPixelsAboveThreshold() == 1, "pixels above 0.2");
  OIIO_CHECK(compare->GetSummary().find("RMSE=0.0349386") == 0, compare->GetSummary());

  // The diff image: opaque RGB, min(1, scale * |d|), alpha folded into the colours.
  compare->SetDiffScale(2.0);
  compare->CompareImages(image, reference);
  vtkImageData* diff = compare->GetDiffImage();
  OIIO_CHECK(diff && diff->GetPointData()->GetScalars()->GetNumberOfComponents() == 3, "diff RGB");
  if (diff)
  {
    OIIO_CHECK_NEAR(oiiotest::Sample(diff, 1, 2, 0), 0.5, 1e-7, "diff R at (1,2)");
    OIIO_CHECK_NEAR(oiiotest::Sample(diff, 1, 2, 1), 0.0, 0.0, "diff G at (1,2)");
    OIIO_CHECK_NEAR(oiiotest::Sample(diff, 3, 3, 1), 0.25, 1e-7, "diff G at (3,3)");
    OIIO_CHECK_NEAR(oiiotest::Sample(diff, 0, 0, 0), 0.0, 0.0, "diff elsewhere");
  }
  compare->SetDiffScale(10.0);
  compare->CompareImages(image, reference);
  OIIO_CHECK_NEAR(oiiotest::Sample(compare->GetDiffImage(), 1, 2, 0), 1.0, 0.0, "diff clamped");
  const fs::path dir = oiiotest::FreshDirectory("TestOIIOImageCompare");
  OIIO_CHECK(compare->WriteDiffImage((dir / "diff.png").string().c_str()) == 1,
    "WriteDiffImage: " << compare->GetErrorMessage());
  OIIO_CHECK(fs::is_regular_file(dir / "diff.png"), "diff.png missing");

  // Identical images: 0, +inf.
  compare->CompareImages(reference, reference);
  OIIO_CHECK(compare->GetRMSE() == 0.0 && compare->GetMaxAbsError() == 0.0, "identical");
  OIIO_CHECK(std::isinf(compare->GetPSNR()) && compare->GetPSNR() > 0, "identical PSNR");

  // unsigned char 255 is 1.0: a uchar image equals its float counterpart.
  vtkNew<vtkImageData> bytes;
  bytes->SetDimensions(4, 4, 1);
  vtkNew<vtkUnsignedCharArray> byteArray;
  byteArray->SetNumberOfComponents(4);
  byteArray->SetNumberOfTuples(16);
  byteArray->FillValue(255);
  bytes->GetPointData()->SetScalars(byteArray);
  auto ones = oiiotest::MakeFloatImage(4, 4, 4, [](int, int, int) { return 1.0f; });
  OIIO_CHECK(compare->CompareImages(bytes, ones) == 1 && compare->GetRMSE() == 0.0,
    "uchar 255 vs float 1.0: RMSE " << compare->GetRMSE());
  OIIO_CHECK(compare->CompareImages(bytes, reference) == 1 &&
      std::fabs(compare->GetRMSE() - 0.5) < 1e-7,
    "uchar 255 vs float 0.5: RMSE " << compare->GetRMSE());

  // NaN never hides a difference.
  auto withNaN = oiiotest::MakeFloatImage(4, 4, 4, [](int x, int y, int c) {
    return (x == 0 && y == 0 && c == 0) ? std::numeric_limits<float>::quiet_NaN() : 0.5f;
  });
  compare->CompareImages(withNaN, reference);
  OIIO_CHECK_NEAR(compare->GetMaxAbsError(), 1.0, 0.0, "NaN counts as 1");
}

void TestCompareErrors()
{
  vtkNew<vtkOIIOImageCompare> compare;
  ErrorCatcher errors(compare);
  auto a = oiiotest::MakeFloatImage(4, 4, 4, Reference);
  auto wider = oiiotest::MakeFloatImage(5, 4, 4, Reference);
  auto rgb = oiiotest::MakeFloatImage(4, 4, 3, Reference);

  OIIO_CHECK(compare->CompareImages(a, wider) == 0, "size mismatch accepted");
  const std::string message = compare->GetErrorMessage();
  OIIO_CHECK(message.find("4x4") != std::string::npos && message.find("5x4") != std::string::npos,
    "size mismatch message: " << message);
  OIIO_CHECK(errors.Count == 1, "size mismatch: vtkErrorMacro");
  OIIO_CHECK(std::isnan(compare->GetRMSE()), "metrics after an error");
  OIIO_CHECK(compare->GetDiffImage() == nullptr, "diff image after an error");

  OIIO_CHECK(compare->CompareImages(a, rgb) == 0, "channel mismatch accepted");
  OIIO_CHECK(std::string(compare->GetErrorMessage()).find("4 channels but the reference has 3") !=
      std::string::npos,
    "channel mismatch message: " << compare->GetErrorMessage());

  OIIO_CHECK(compare->CompareImages(a, nullptr) == 0, "null reference accepted");
  OIIO_CHECK(compare->CompareFiles("/nonexistent/a.png", "/nonexistent/b.png") == 0,
    "missing files accepted");
  OIIO_CHECK(std::string(compare->GetErrorMessage()).find("does not exist") != std::string::npos,
    "missing file message: " << compare->GetErrorMessage());
}

void TestCompareFiles(const fs::path& dir)
{
  auto reference = oiiotest::MakeFloatImage(4, 4, 4, Reference);
  auto image = oiiotest::MakeFloatImage(4, 4, 4, Changed);
  for (const auto& item : { std::make_pair("a.exr", image), std::make_pair("b.exr", reference) })
  {
    vtkNew<vtkOIIOImageWriter> writer;
    writer->SetInputData(item.second);
    writer->SetFileName((dir / item.first).string().c_str());
    OIIO_CHECK(writer->Write() == 1, writer->GetErrorMessage());
  }
  vtkNew<vtkOIIOImageCompare> compare;
  OIIO_CHECK(compare->CompareFiles((dir / "a.exr").string().c_str(),
               (dir / "b.exr").string().c_str()) == 1,
    compare->GetErrorMessage());
  OIIO_CHECK_NEAR(compare->GetRMSE(), std::sqrt(0.078125 / 64.0), 1e-15, "file RMSE");
}

void TestBlank()
{
  auto black = oiiotest::MakeFloatImage(8, 8, 4, [](int, int, int c) { return c == 3 ? 1.f : 0.f; });
  OIIO_CHECK(vtkHybridImageRegression::IsBlank(black), "black is blank");
  OIIO_CHECK(vtkOIIOImageCompare::IsBlank(black), "black is blank (compare)");
  auto alphaOnly =
    oiiotest::MakeFloatImage(8, 8, 4, [](int x, int, int c) { return c == 3 ? x / 7.f : 0.f; });
  OIIO_CHECK(vtkHybridImageRegression::IsBlank(alphaOnly), "varying alpha alone is blank");
  auto onePixel = oiiotest::MakeFloatImage(
    8, 8, 3, [](int x, int y, int c) { return (x == 5 && y == 6 && c == 2) ? 0.5f : 0.2f; });
  OIIO_CHECK(!vtkHybridImageRegression::IsBlank(onePixel), "one different pixel is not blank");
  OIIO_CHECK(vtkHybridImageRegression::IsBlank(nullptr), "null is blank");
}

void TestRegression(const fs::path& dir)
{
  const fs::path baselines = dir / "baselines";
  const fs::path temp = dir / "temp";
  fs::create_directories(baselines);
  fs::create_directories(temp);
  auto configure = [&](vtkHybridImageRegression* regression) {
    regression->SetBaselineDirectory(baselines.string().c_str());
    regression->SetTemporaryDirectory(temp.string().c_str());
    regression->UpdateBaselinesOff();
  };
  auto image = oiiotest::MakeFloatImage(32, 32, 4, Gradient);

  // Blank: rejected before anything else, even without a baseline.
  {
    vtkNew<vtkHybridImageRegression> regression;
    configure(regression);
    auto black =
      oiiotest::MakeFloatImage(32, 32, 4, [](int, int, int c) { return c == 3 ? 1.f : 0.f; });
    OIIO_CHECK(regression->Run(black, "Blank", 0.01) == 0, "blank image passed");
    OIIO_CHECK(std::string(regression->GetReport()).find("blank") != std::string::npos,
      "blank report: " << regression->GetReport());
    OIIO_CHECK(fs::is_regular_file(temp / "Blank.png"), "blank test image not written");
    // With blankExpected the blank check is skipped (and then the baseline is missing).
    OIIO_CHECK(regression->Run(black, "Blank", 0.01, true) == 0, "no baseline, still passed");
    OIIO_CHECK(std::string(regression->GetReport()).find("missing") != std::string::npos,
      "blankExpected report: " << regression->GetReport());
    // Tiny float noise on black is still blank in 8 bits.
    auto noisy = oiiotest::MakeFloatImage(
      32, 32, 4, [](int x, int, int c) { return c == 3 ? 1.f : 1e-5f * static_cast<float>(x); });
    OIIO_CHECK(regression->Run(noisy, "Noisy", 0.01) == 0, "near-black image passed");
    OIIO_CHECK(std::string(regression->GetReport()).find("blank") != std::string::npos,
      "near-black report: " << regression->GetReport());
  }

  // Missing baseline: fails, says where the test image is, writes no baseline.
  {
    vtkNew<vtkHybridImageRegression> regression;
    configure(regression);
    OIIO_CHECK(regression->Run(image, "Gradient", 0.001) == 0, "missing baseline passed");
    const std::string report = regression->GetReport();
    OIIO_CHECK(report.find("baseline is missing") != std::string::npos &&
        report.find("HYBRIDVR_UPDATE_BASELINES=1") != std::string::npos &&
        report.find((temp / "Gradient.png").string()) != std::string::npos,
      "missing baseline report: " << report);
    OIIO_CHECK(!fs::exists(baselines / "Gradient.png"), "baseline written without update mode");
    OIIO_CHECK(fs::is_regular_file(temp / "Gradient.png"), "test image not written");
    OIIO_CHECK(!regression->GetBaselineWritten(), "BaselineWritten");
  }

  // Update mode writes it and passes, saying so.
  {
    vtkNew<vtkHybridImageRegression> regression;
    configure(regression);
    regression->UpdateBaselinesOn();
    OIIO_CHECK(regression->Run(image, "Gradient.png", 0.001) == 1, regression->GetReport());
    OIIO_CHECK(regression->GetBaselineWritten(), "BaselineWritten after update");
    OIIO_CHECK(std::string(regression->GetReport()).find("baseline was written") !=
        std::string::npos,
      "update report: " << regression->GetReport());
    OIIO_CHECK(fs::is_regular_file(baselines / "Gradient.png"), "baseline not written");
  }

  // Same image: passes with RMSE 0; the diff image is written.
  {
    vtkNew<vtkHybridImageRegression> regression;
    configure(regression);
    OIIO_CHECK(regression->Run(image, "Gradient", 0.0) == 1, regression->GetReport());
    OIIO_CHECK(regression->GetComparison()->GetRMSE() == 0.0, regression->GetReport());
    OIIO_CHECK(fs::is_regular_file(temp / "Gradient.diff.png"), "diff image not written");
    OIIO_CHECK(!regression->GetBaselineWritten(), "a matching baseline was rewritten");
  }

  // A changed image: fails over the tolerance, with the metrics in the report.
  {
    auto changed = oiiotest::MakeFloatImage(32, 32, 4, [](int x, int y, int c) {
      return (x < 8 && y < 8 && c == 0) ? 1.0f : Gradient(x, y, c);
    });
    vtkNew<vtkHybridImageRegression> regression;
    configure(regression);
    OIIO_CHECK(regression->Run(changed, "Gradient", 0.01) == 0, "changed image passed");
    const std::string report = regression->GetReport();
    OIIO_CHECK(report.find("FAIL") != std::string::npos && report.find("RMSE=") != std::string::npos &&
        report.find("PSNR=") != std::string::npos && report.find("above the tolerance") != std::string::npos,
      "tolerance report: " << report);
    OIIO_CHECK(regression->GetComparison()->GetNumberOfPixelsAboveThreshold() > 0, "count");
    // ... and passes with a generous tolerance.
    OIIO_CHECK(regression->Run(changed, "Gradient", 0.5) == 1, regression->GetReport());
  }

  // A different size: fails with a clear message.
  {
    auto small = oiiotest::MakeFloatImage(16, 32, 4, Gradient);
    vtkNew<vtkHybridImageRegression> regression;
    configure(regression);
    OIIO_CHECK(regression->Run(small, "Gradient", 0.5) == 0, "size mismatch passed");
    OIIO_CHECK(std::string(regression->GetReport()).find("16x32") != std::string::npos,
      "size report: " << regression->GetReport());
  }

  // Bad names.
  {
    vtkNew<vtkHybridImageRegression> regression;
    configure(regression);
    OIIO_CHECK(regression->Run(image, "../Escape", 0.5) == 0, "'..' accepted");
    OIIO_CHECK(regression->Run(image, "/abs/Name", 0.5) == 0, "absolute name accepted");
    OIIO_CHECK(regression->Run(image, "", 0.5) == 0, "empty name accepted");
    OIIO_CHECK(regression->Run(nullptr, "Null", 0.5) == 0, "null image accepted");
  }

  // The static shortcut takes its folders from the environment.
  {
    const char* oldBase = std::getenv("HYBRIDVR_BASELINE_DIR");
    const char* oldTemp = std::getenv("HYBRIDVR_TEMP_DIR");
    const std::string savedBase = oldBase ? oldBase : "";
    const std::string savedTemp = oldTemp ? oldTemp : "";
    const char* oldUpdate = std::getenv("HYBRIDVR_UPDATE_BASELINES");
    const std::string savedUpdate = oldUpdate ? oldUpdate : "";
    setenv("HYBRIDVR_BASELINE_DIR", baselines.string().c_str(), 1);
    setenv("HYBRIDVR_TEMP_DIR", temp.string().c_str(), 1);
    unsetenv("HYBRIDVR_UPDATE_BASELINES");
    std::string report;
    OIIO_CHECK(vtkOIIOImageCompare::CompareToBaseline(image, "Gradient", 0.0, &report) == 1, report);
    OIIO_CHECK(report.find("PASS") != std::string::npos, report);
    OIIO_CHECK(vtkOIIOImageCompare::CompareToBaseline(image, "NoSuchBaseline", 0.0, &report) == 0,
      "missing baseline passed");
    auto black =
      oiiotest::MakeFloatImage(32, 32, 3, [](int, int, int) { return 0.f; });
    OIIO_CHECK(vtkOIIOImageCompare::CompareToBaseline(black, "Gradient", 1.0, &report) == 0 &&
        report.find("blank") != std::string::npos,
      "static blank: " << report);
    setenv("HYBRIDVR_UPDATE_BASELINES", "1", 1);
    OIIO_CHECK(vtkOIIOImageCompare::CompareToBaseline(image, "Sub/Folder/Gradient", 0.0, &report) == 1,
      report);
    OIIO_CHECK(fs::is_regular_file(baselines / "Sub" / "Folder" / "Gradient.png"), "subfolder baseline");
    unsetenv("HYBRIDVR_UPDATE_BASELINES");
    if (!savedUpdate.empty())
    {
      setenv("HYBRIDVR_UPDATE_BASELINES", savedUpdate.c_str(), 1);
    }
    if (oldBase)
    {
      setenv("HYBRIDVR_BASELINE_DIR", savedBase.c_str(), 1);
    }
    else
    {
      unsetenv("HYBRIDVR_BASELINE_DIR");
    }
    if (oldTemp)
    {
      setenv("HYBRIDVR_TEMP_DIR", savedTemp.c_str(), 1);
    }
    else
    {
      unsetenv("HYBRIDVR_TEMP_DIR");
    }
  }
}

// The committed baseline Testing/Data/Baseline/TestOIIOImageCompare.png, through ctest's
// environment: the path every image test of the project takes.
void TestProjectBaseline()
{
  if (!std::getenv("HYBRIDVR_BASELINE_DIR"))
  {
    std::cout << "HYBRIDVR_BASELINE_DIR not set: project baseline not checked\n";
    return;
  }
  auto image = oiiotest::MakeFloatImage(32, 32, 4, Gradient);
  std::string report;
  const int ok = vtkOIIOImageCompare::CompareToBaseline(image, "TestOIIOImageCompare", 0.0, &report);
  std::cout << report << "\n";
  OIIO_CHECK(ok == 1, "project baseline");
}
}

int TestOIIOImageCompare(int, char*[])
{
  TestKnownMetrics();
  TestCompareErrors();
  const fs::path dir = oiiotest::FreshDirectory("TestOIIOImageCompare");
  TestCompareFiles(dir);
  TestBlank();
  TestRegression(dir);
  TestProjectBaseline();
  return oiiotest::Finish("TestOIIOImageCompare");
}

int main(int argc, char* argv[])
{
  return TestOIIOImageCompare(argc, argv);
}
