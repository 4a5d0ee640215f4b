/**
 * @class vtkHybridImageRegression
 * @brief The project's image regression check: a test image against a PNG baseline.
 *
 * Every image test of hybridvr calls Run() (or its shortcuts CompareToBaseline() in C++ and
 * hybridvr.testing.compare_to_baseline() in Python). It lives in HybridVR::TestingRendering,
 * the test-only module on top of HybridVR::IOOIIO: the comparison itself (metrics, diff image,
 * blank test) is vtkOIIOImageCompare's. Run(image, "TestName", tolerance) does, in this order:
 *
 * 1. Writes the image as 8-bit PNG to <TemporaryDirectory>/TestName.png (always, so a person
 *    can look at it) and reads it back: the comparison sees exactly what the PNG holds, the
 *    same quantisation as the baseline.
 * 2. Fails when that image is blank (vtkOIIOImageCompare::IsBlank(): every pixel has the same
 *    colour, alpha ignored, so a black image with varying alpha is blank too), unless
 *    blankExpected.
 * 3. Looks for <BaselineDirectory>/TestName.png. When missing, fails with a message saying
 *    where the test image is, unless UpdateBaselines is on: then the baseline is written
 *    (from the same PNG) and Run() passes, saying so in the report.
 * 4. Compares with vtkOIIOImageCompare, writes <TemporaryDirectory>/TestName.diff.png and
 *    passes when RMSE <= rmseTolerance (RMSE in normalised units, 1/255 = one 8-bit step).
 *    A size or channel mismatch, or RMSE above the tolerance, fails; with UpdateBaselines on
 *    the baseline is replaced instead and Run() passes, saying so. A baseline that already
 *    matches is never rewritten.
 *
 * The report (GetReport()) always names the files and, when a comparison was made, gives
 * every metric (RMSE per channel, max abs error, PSNR, pixels above Threshold). Print it
 * when Run() returns 0. Baseline names may contain '/' for subfolders (created as needed);
 * a trailing ".png" is ignored; absolute names and ".." are refused.
 *
 * Defaults come from the environment the tests get from ctest when the object is created:
 * BaselineDirectory = $HYBRIDVR_BASELINE_DIR, TemporaryDirectory = $HYBRIDVR_TEMP_DIR (if
 * unset, the system's temporary directory), UpdateBaselines = ($HYBRIDVR_UPDATE_BASELINES
 * == "1").
 *
 * @code
 * vtkNew<vtkHybridImageRegression> regression;
 * if (!regression->Run(image, "TestHybridComposite", 0.01))
 * {
 *   std::cerr << regression->GetReport() << "\n";
 *   return EXIT_FAILURE;
 * }
 * @endcode
 *
 * @sa vtkOIIOImageCompare vtkOIIOImageReader vtkOIIOImageWriter
 */

#ifndef vtkHybridImageRegression_h
#define vtkHybridImageRegression_h

#include "hybridvrTestingRenderingModule.h" // for export macro
#include "vtkObject.h"

#include <string> // for std::string

class vtkImageData;
class vtkOIIOImageCompare;

class HYBRIDVRTESTINGRENDERING_EXPORT vtkHybridImageRegression : public vtkObject
{
public:
  static vtkHybridImageRegression* New();
  vtkTypeMacro(vtkHybridImageRegression, vtkObject);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  ///@{
  /** Folder of the baseline PNGs. Default: $HYBRIDVR_BASELINE_DIR (nullptr when unset). */
  vtkSetStringMacro(BaselineDirectory);
  vtkGetStringMacro(BaselineDirectory);
  ///@}

  ///@{
  /**
   * Folder for the test and diff images. Default: $HYBRIDVR_TEMP_DIR (nullptr when unset;
   * Run() then uses the system's temporary directory).
   */
  vtkSetStringMacro(TemporaryDirectory);
  vtkGetStringMacro(TemporaryDirectory);
  ///@}

  ///@{
  /**
   * Write missing or failing baselines instead of failing.
   * Default: true when $HYBRIDVR_UPDATE_BASELINES is "1".
   */
  vtkSetMacro(UpdateBaselines, bool);
  vtkGetMacro(UpdateBaselines, bool);
  vtkBooleanMacro(UpdateBaselines, bool);
  ///@}

  ///@{
  /** Per-pixel threshold for the "pixels above threshold" count. Default: 1/255. */
  vtkSetMacro(Threshold, double);
  vtkGetMacro(Threshold, double);
  ///@}

  /**
   * Runs the check described in the class documentation. Returns 1 on pass (including a
   * baseline written in update mode), 0 on failure; GetReport() says why.
   */
  int Run(vtkImageData* image, const char* baselineName, double rmseTolerance,
    bool blankExpected = false);

  /** Readable account of the last Run(): verdict, files, metrics. */
  const char* GetReport() const { return this->Report.c_str(); }

  /** True when the last Run() wrote the baseline (update mode). */
  bool GetBaselineWritten() const { return this->BaselineWritten; }

  ///@{
  /** Files of the last Run() ("" when not reached). */
  std::string GetBaselineFile() const { return this->BaselineFile; }
  std::string GetTestImageFile() const { return this->TestImageFile; }
  std::string GetDiffImageFile() const { return this->DiffImageFile; }
  ///@}

  /** The comparison of the last Run(), for its metrics (valid when one was made). */
  vtkOIIOImageCompare* GetComparison();

#if !defined(__VTK_WRAP__)
  ///@{
  /**
   * The check in one call, with the folders and update mode from the environment: returns
   * Run()'s verdict; `report` (may be null) receives GetReport(). Print it on failure.
   * blankExpected = false rejects an image whose pixels all have the same colour.
   */
  static int CompareToBaseline(
    vtkImageData* image, const char* baselineName, double rmseTolerance, std::string* report);
  static int CompareToBaseline(vtkImageData* image, const char* baselineName,
    double rmseTolerance, std::string* report, bool blankExpected);
  ///@}
#endif

protected:
  vtkHybridImageRegression();
  ~vtkHybridImageRegression() override;

  int Finish(bool passed, const std::string& verdict);

  char* BaselineDirectory = nullptr;
  char* TemporaryDirectory = nullptr;
  bool UpdateBaselines = false;
  double Threshold;
  std::string Report;
  bool BaselineWritten = false;
  std::string BaselineFile;
  std::string TestImageFile;
  std::string DiffImageFile;
  std::string Details;
  std::string Name;
  vtkOIIOImageCompare* Comparison;

private:
  vtkHybridImageRegression(const vtkHybridImageRegression&) = delete;
  void operator=(const vtkHybridImageRegression&) = delete;
};

#endif
