// Tests vtkOIIOImageCompare: exact metrics for known differences, errors, diff image, blank images.
// (The regression check built on it is tested in Testing/Rendering/Testing.)
#include "TestOIIOHelpers.h"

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
  OIIO_CHECK(vtkOIIOImageCompare::IsBlank(black), "black is blank");
  auto alphaOnly =
    oiiotest::MakeFloatImage(8, 8, 4, [](int x, int, int c) { return c == 3 ? x / 7.f : 0.f; });
  OIIO_CHECK(vtkOIIOImageCompare::IsBlank(alphaOnly), "varying alpha alone is blank");
  auto onePixel = oiiotest::MakeFloatImage(
    8, 8, 3, [](int x, int y, int c) { return (x == 5 && y == 6 && c == 2) ? 0.5f : 0.2f; });
  OIIO_CHECK(!vtkOIIOImageCompare::IsBlank(onePixel), "one different pixel is not blank");
  OIIO_CHECK(vtkOIIOImageCompare::IsBlank(nullptr), "null is blank");
}
}

int TestOIIOImageCompare(int, char*[])
{
  TestKnownMetrics();
  TestCompareErrors();
  const fs::path dir = oiiotest::FreshDirectory("TestOIIOImageCompare");
  TestCompareFiles(dir);
  TestBlank();
  return oiiotest::Finish("TestOIIOImageCompare");
}

int main(int argc, char* argv[])
{
  return TestOIIOImageCompare(argc, argv);
}
