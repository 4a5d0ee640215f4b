#include "vtkHybridImageRegression.h"

#include "vtkImageData.h"
#include "vtkNew.h"
#include "vtkOIIOImageCompare.h"
#include "vtkOIIOImageReader.h"
#include "vtkOIIOImageUtilities.h"
#include "vtkOIIOImageWriter.h"
#include "vtkObjectFactory.h"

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

// Writes image as PNG; returns "" or the writer's error.
std::string WritePNG(vtkImageData* image, const std::string& fileName, const std::string& name)
{
  vtkNew<vtkOIIOImageWriter> writer;
  hybridvr_oiio::SilenceErrors(writer);
  writer->SetInputData(image);
  writer->SetFileName(fileName.c_str());
  writer->SetPixelTypeToUInt8();
  writer->SetAttribute("hybridvr:baseline", name.c_str());
  return writer->Write() ? std::string() : std::string(writer->GetErrorMessage());
}

std::string Describe(const hybridvr_oiio::FloatImage& image, int pixel)
{
  std::ostringstream s;
  s << "(";
  for (int c = 0; c < image.Channels; ++c)
  {
    s << (c ? ", " : "") << image.Pixels[static_cast<size_t>(pixel) * image.Channels + c];
  }
  s << ")";
  return s.str();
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
  hybridvr_oiio::SilenceErrors(this->Comparison);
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
bool vtkHybridImageRegression::IsBlank(vtkImageData* image)
{
  hybridvr_oiio::FloatImage pixels;
  std::string error;
  if (!hybridvr_oiio::ToFloatImage(image, pixels, error))
  {
    return true;
  }
  const int nc = pixels.Channels;
  const int colours = (nc == 2 || nc == 4) ? nc - 1 : nc;
  const size_t count = static_cast<size_t>(pixels.Width) * pixels.Height;
  for (size_t p = 1; p < count; ++p)
  {
    for (int c = 0; c < colours; ++c)
    {
      if (!(pixels.Pixels[p * nc + c] == pixels.Pixels[c]))
      {
        return false;
      }
    }
  }
  return true;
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
  if (name.size() > 4 && hybridvr_oiio::LowerExtension(name) == ".png")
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

  // The image.
  hybridvr_oiio::FloatImage pixels;
  std::string error;
  if (!hybridvr_oiio::ToFloatImage(image, pixels, error))
  {
    return this->Finish(false, "unusable test image: " + error);
  }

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
    return this->Finish(false, "could not write the test image: " + error);
  }
  vtkNew<vtkOIIOImageReader> testReader;
  hybridvr_oiio::SilenceErrors(testReader);
  testReader->SetFileName(this->TestImageFile.c_str());
  testReader->Update();
  if (*testReader->GetErrorMessage())
  {
    return this->Finish(
      false, std::string("could not read the test image back: ") + testReader->GetErrorMessage());
  }
  vtkImageData* quantized = testReader->GetOutput();

  // 2. Blank images prove nothing.
  if (!blankExpected && vtkHybridImageRegression::IsBlank(quantized))
  {
    hybridvr_oiio::FloatImage seen;
    hybridvr_oiio::ToFloatImage(quantized, seen, error);
    return this->Finish(false,
      "the image is blank: every pixel has the colour " + Describe(seen, 0) +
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
  hybridvr_oiio::SilenceErrors(baselineReader);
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
