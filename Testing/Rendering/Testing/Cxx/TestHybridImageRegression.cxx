// Tests vtkHybridImageRegression, the regression check of every image test: blank rejection,
// missing baseline, update mode, tolerance, bad names, the static shortcut with the folders from
// the environment, and the project's real baseline folder.
#include "TestOIIOHelpers.h"

#include "vtkHybridImageRegression.h"
#include "vtkOIIOImageCompare.h"

#include <cstdlib>

namespace fs = std::filesystem;

namespace
{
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
    OIIO_CHECK(vtkHybridImageRegression::CompareToBaseline(image, "Gradient", 0.0, &report) == 1, report);
    OIIO_CHECK(report.find("PASS") != std::string::npos, report);
    OIIO_CHECK(vtkHybridImageRegression::CompareToBaseline(image, "NoSuchBaseline", 0.0, &report) == 0,
      "missing baseline passed");
    auto black =
      oiiotest::MakeFloatImage(32, 32, 3, [](int, int, int) { return 0.f; });
    OIIO_CHECK(vtkHybridImageRegression::CompareToBaseline(black, "Gradient", 1.0, &report) == 0 &&
        report.find("blank") != std::string::npos,
      "static blank: " << report);
    setenv("HYBRIDVR_UPDATE_BASELINES", "1", 1);
    OIIO_CHECK(vtkHybridImageRegression::CompareToBaseline(image, "Sub/Folder/Gradient", 0.0, &report) == 1,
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

// The committed baseline Testing/Data/Baseline/TestHybridImageRegression.png, through ctest's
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
  const int ok =
    vtkHybridImageRegression::CompareToBaseline(image, "TestHybridImageRegression", 0.0, &report);
  std::cout << report << "\n";
  OIIO_CHECK(ok == 1, "project baseline");
}
}

int TestHybridImageRegression(int, char*[])
{
  const fs::path dir = oiiotest::FreshDirectory("TestHybridImageRegression");
  TestRegression(dir);
  TestProjectBaseline();
  return oiiotest::Finish("TestHybridImageRegression");
}

int main(int argc, char* argv[])
{
  return TestHybridImageRegression(argc, argv);
}
