#include "vtkHybridImageRegression.h"

#include "vtkCallbackCommand.h"
#include "vtkCommand.h"
#include "vtkDataArray.h"
#include "vtkImageData.h"
#include "vtkNew.h"
#include "vtkOIIOImageCompare.h"
#include "vtkOIIOImageReader.h"
#include "vtkOIIOImageWriter.h"
#include "vtkObjectFactory.h"
#include "vtkPointData.h"

#include <algorithm>
#include <cctype>
#include <cstdlib>
#include <filesystem>
#include <sstream>

namespace fs = std::filesystem;

vtkStandardNewMacro(vtkHybridImageRegression);

namespace
{
const char* GetEnvironment(const char* name)
{
  const char* value = std::getenv(name);
  return value && *value ? value : nullptr;
}

// The helper objects' errors end up in the report: not printed as well.
void SilenceErrors(vtkObject* object)
{
  vtkNew<vtkCallbackCommand> ignore;
  object->AddObserver(vtkCommand::ErrorEvent, ignore);
  object->AddObserver(vtkCommand::WarningEvent, ignore);
}

// Writes image as PNG; returns "" or the writer's error.
std::string WritePNG(vtkImageData* image, const std::string& fileName, const std::string& name)
{
  if (!image)
  {
    return "no image";
  }
  vtkNew<vtkOIIOImageWriter> writer;
  SilenceErrors(writer);
  writer->SetInputData(image);
  writer->SetFileName(fileName.c_str());
  writer->SetPixelTypeToUInt8();
  writer->SetAttribute("hybridvr:baseline", name.c_str());
  return writer->Write() ? std::string() : std::string(writer->GetErrorMessage());
}

// The first pixel of an image read back from PNG, normalised (8-bit 255 = 1).
std::string DescribeFirstPixel(vtkImageData* image)
{
  vtkDataArray* scalars = image->GetPointData()->GetScalars();
  if (!scalars || scalars->GetNumberOfTuples() < 1)
  {
    return "(none)";
  }
  const double scale = scalars->GetDataType() == VTK_UNSIGNED_CHAR ? 1.0 / 255.0 : 1.0;
  std::ostringstream s;
  s << "(";
  for (int c = 0; c < scalars->GetNumberOfComponents(); ++c)
  {
    s << (c ? ", " : "") << scale * scalars->GetComponent(0, c);
  }
  s << ")";
  return s.str();
}

std::string LowerExtension(const std::string& name)
{
  std::string extension = fs::path(name).extension().string();
  std::transform(extension.begin(), extension.end(), extension.begin(),
    [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return extension;
}
}

//------------------------------------------------------------------------------
vtkHybridImageRegression::vtkHybridImageRegression()
  : Threshold(1.0 / 255.0)
  , Comparison(vtkOIIOImageCompare::New())
{
  this->SetBaselineDirectory(GetEnvironment("HYBRIDVR_BASELINE_DIR"));
  this->SetTemporaryDirectory(GetEnvironment("HYBRIDVR_TEMP_DIR"));
  const char* update = GetEnvironment("HYBRIDVR_UPDATE_BASELINES");
  this->UpdateBaselines = update && std::string(update) == "1";
  SilenceErrors(this->Comparison);
}

//------------------------------------------------------------------------------
vtkHybridImageRegression::~vtkHybridImageRegression()
{
  this->SetBaselineDirectory(nullptr);
  this->SetTemporaryDirectory(nullptr);
  this->Comparison->Delete();
}

//------------------------------------------------------------------------------
vtkOIIOImageCompare* vtkHybridImageRegression::GetComparison()
{
  return this->Comparison;
}

//------------------------------------------------------------------------------
int vtkHybridImageRegression::Finish(bool passed, const std::string& verdict)
{
  std::ostringstream s;
  s << "image regression '" << this->Name << "': " << (passed ? "PASS" : "FAIL") << ": "
    << verdict;
  if (!this->TestImageFile.empty())
  {
    s << "\n  test image: " << this->TestImageFile;
  }
  if (!this->BaselineFile.empty())
  {
    s << "\n  baseline:   " << this->BaselineFile;
  }
  if (!this->DiffImageFile.empty())
  {
    s << "\n  diff image: " << this->DiffImageFile;
  }
  if (!this->Details.empty())
  {
    s << "\n  " << this->Details;
  }
  this->Report = s.str();
  return passed ? 1 : 0;
}

//------------------------------------------------------------------------------
int vtkHybridImageRegression::Run(
  vtkImageData* image, const char* baselineName, double rmseTolerance, bool blankExpected)
{
  this->Report.clear();
  this->Details.clear();
  this->BaselineWritten = false;
  this->BaselineFile.clear();
  this->TestImageFile.clear();
  this->DiffImageFile.clear();
  this->Name = baselineName ? baselineName : "";
  this->Comparison->SetThreshold(this->Threshold);

  // The name.
  std::string name = this->Name;
  if (name.size() > 4 && LowerExtension(name) == ".png")
  {
    name.resize(name.size() - 4);
  }
  const fs::path relative(name);
  bool badName = name.empty() || relative.is_absolute();
  for (const auto& part : relative)
  {
    badName = badName || part == "..";
  }
  if (badName)
  {
    return this->Finish(false,
      "bad baseline name '" + this->Name + "': give a relative name such as \"TestHybridMip\"");
  }
  this->Name = name;

  std::string error;
  // 1. Write the test image where a person can see it, and read back what the PNG holds.
  fs::path tempDir;
  if (this->TemporaryDirectory && *this->TemporaryDirectory)
  {
    tempDir = this->TemporaryDirectory;
  }
  else
  {
    std::error_code ec;
    tempDir = fs::temp_directory_path(ec);
    if (ec)
    {
      tempDir = ".";
    }
  }
  const fs::path testFile = tempDir / (name + ".png");
  const fs::path diffFile = tempDir / (name + ".diff.png");
  {
    std::error_code ec;
    fs::create_directories(testFile.parent_path(), ec);
  }
  this->TestImageFile = testFile.string();
  error = WritePNG(image, this->TestImageFile, name);
  if (!error.empty())
  {
    return this->Finish(false, "unusable test image: could not write it: " + error);
  }
  vtkNew<vtkOIIOImageReader> testReader;
  SilenceErrors(testReader);
  testReader->SetFileName(this->TestImageFile.c_str());
  testReader->Update();
  if (*testReader->GetErrorMessage())
  {
    return this->Finish(
      false, std::string("could not read the test image back: ") + testReader->GetErrorMessage());
  }
  vtkImageData* quantized = testReader->GetOutput();

  // 2. Blank images prove nothing.
  if (!blankExpected && vtkOIIOImageCompare::IsBlank(quantized))
  {
    return this->Finish(false,
      "the image is blank: every pixel has the colour " + DescribeFirstPixel(quantized) +
        " (8-bit, normalised); if that is what the test expects, pass blankExpected = true");
  }

  // 3. The baseline.
  if (!this->BaselineDirectory || !*this->BaselineDirectory)
  {
    return this->Finish(false,
      "no baseline directory: HYBRIDVR_BASELINE_DIR is not set (run the test through ctest)");
  }
  const fs::path baselineFile = fs::path(this->BaselineDirectory) / (name + ".png");
  this->BaselineFile = baselineFile.string();
  auto writeBaseline = [&](const std::string& why) -> int {
    std::error_code ec;
    fs::create_directories(baselineFile.parent_path(), ec);
    const std::string writeError = WritePNG(quantized, this->BaselineFile, name);
    if (!writeError.empty())
    {
      return this->Finish(false, why + "; writing the baseline failed: " + writeError);
    }
    this->BaselineWritten = true;
    return this->Finish(true,
      why + "; HYBRIDVR_UPDATE_BASELINES=1: the baseline was written from the test image "
            "(check it, then commit it)");
  };
  std::error_code ec;
  if (!fs::is_regular_file(baselineFile, ec))
  {
    if (this->UpdateBaselines)
    {
      return writeBaseline("the baseline did not exist");
    }
    return this->Finish(false,
      "the baseline is missing; look at the test image and, if it is right, rerun with "
      "HYBRIDVR_UPDATE_BASELINES=1 to make it the baseline");
  }

  // 4. Compare.
  vtkNew<vtkOIIOImageReader> baselineReader;
  SilenceErrors(baselineReader);
  baselineReader->SetFileName(this->BaselineFile.c_str());
  baselineReader->Update();
  if (*baselineReader->GetErrorMessage())
  {
    const std::string why =
      std::string("the baseline cannot be read: ") + baselineReader->GetErrorMessage();
    return this->UpdateBaselines ? writeBaseline(why) : this->Finish(false, why);
  }
  if (!this->Comparison->CompareImages(quantized, baselineReader->GetOutput()))
  {
    const std::string why = this->Comparison->GetErrorMessage();
    return this->UpdateBaselines ? writeBaseline(why) : this->Finish(false, why);
  }
  if (this->Comparison->WriteDiffImage(diffFile.string().c_str()))
  {
    this->DiffImageFile = diffFile.string();
  }
  std::ostringstream tolerance;
  tolerance << rmseTolerance;
  this->Details = this->Comparison->GetSummary() + "\n  tolerance:  RMSE <= " + tolerance.str();
  const double rmse = this->Comparison->GetRMSE();
  if (!(rmse <= rmseTolerance))
  {
    std::ostringstream why;
    why << "RMSE " << rmse << " is above the tolerance " << rmseTolerance;
    return this->UpdateBaselines ? writeBaseline(why.str()) : this->Finish(false, why.str());
  }
  std::ostringstream why;
  why << "RMSE " << rmse << " <= " << rmseTolerance;
  return this->Finish(true, why.str());
}

//------------------------------------------------------------------------------
int vtkHybridImageRegression::CompareToBaseline(
  vtkImageData* image, const char* baselineName, double rmseTolerance, std::string* report)
{
  return vtkHybridImageRegression::CompareToBaseline(
    image, baselineName, rmseTolerance, report, false);
}

//------------------------------------------------------------------------------
int vtkHybridImageRegression::CompareToBaseline(vtkImageData* image, const char* baselineName,
  double rmseTolerance, std::string* report, bool blankExpected)
{
  vtkNew<vtkHybridImageRegression> regression;
  const int ok = regression->Run(image, baselineName, rmseTolerance, blankExpected);
  if (report)
  {
    *report = regression->GetReport();
  }
  return ok;
}

//------------------------------------------------------------------------------
void vtkHybridImageRegression::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "BaselineDirectory: "
     << (this->BaselineDirectory ? this->BaselineDirectory : "(none)") << "\n";
  os << indent << "TemporaryDirectory: "
     << (this->TemporaryDirectory ? this->TemporaryDirectory : "(none)") << "\n";
  os << indent << "UpdateBaselines: " << this->UpdateBaselines << "\n";
  os << indent << "Threshold: " << this->Threshold << "\n";
  os << indent << "Name: " << this->Name << "\n";
  os << indent << "BaselineWritten: " << this->BaselineWritten << "\n";
  os << indent << "BaselineFile: " << this->BaselineFile << "\n";
  os << indent << "TestImageFile: " << this->TestImageFile << "\n";
  os << indent << "DiffImageFile: " << this->DiffImageFile << "\n";
  os << indent << "Details: " << this->Details << "\n";
  os << indent << "Report: " << this->Report << "\n";
  os << indent << "Comparison:\n";
  this->Comparison->PrintSelf(os, indent.GetNextIndent());
}
