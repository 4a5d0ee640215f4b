#include "vtkHybridVolumeReader.h"

#include "vtkAlgorithm.h"
#include "vtkCommand.h"
#include "vtkDICOMImageReader.h"
#include "vtkErrorCode.h"
#include "vtkExecutive.h"
#include "vtkHybridOutputWindow.h"
#include "vtkHybridSceneStrings.h"
#include "vtkImageData.h"
#include "vtkMetaImageReader.h"
#include "vtkNIFTIImageReader.h"
#include "vtkNew.h"
#include "vtkNrrdReader.h"
#include "vtkObjectFactory.h"
#include "vtkStructuredPointsReader.h"
#include "vtkXMLImageDataReader.h"

#include <cmath>
#include <filesystem>
#include <iostream>
#include <sstream>
#include <stdexcept>
#include <vector>

vtkStandardNewMacro(vtkHybridVolumeReader);

namespace
{
namespace fs = std::filesystem;
using vtkHybridSceneStrings::EndsWith;
using vtkHybridSceneStrings::Lower;

// Why a file of a known format cannot be read: Read() puts "cannot read volume PATH: " in front.
struct Unreadable : public std::runtime_error
{
  using std::runtime_error::runtime_error;
};

//------------------------------------------------------------------------------
// Collects the errors that VTK's readers (and their executives and parsers) report, so that
// they become the message instead of text on the terminal.
class vtkHybridVolumeReaderErrors : public vtkCommand
{
public:
  static vtkHybridVolumeReaderErrors* New() { return new vtkHybridVolumeReaderErrors; }

  void Execute(vtkObject* caller, unsigned long event, void* callData) override
  {
    if (event != vtkCommand::ErrorEvent)
    {
      return; // warnings are dropped
    }
    const std::string text =
      vtkHybridOutputWindow::CleanVTKMessage(callData ? static_cast<const char*>(callData) : "");
    if (text.empty())
    {
      return;
    }
    // The executive's "returned failure for request" says nothing the reader did not.
    if (vtkExecutive::SafeDownCast(caller) ||
      text.find("returned failure for request") != std::string::npos)
    {
      this->PipelineErrors.push_back(text);
    }
    else
    {
      this->Errors.push_back(text);
    }
  }

  bool Any() const { return !this->Errors.empty() || !this->PipelineErrors.empty(); }

  std::string First() const
  {
    if (!this->Errors.empty())
    {
      return this->Errors.front();
    }
    return this->PipelineErrors.empty() ? std::string() : this->PipelineErrors.front();
  }

  void Observe(vtkObject* object)
  {
    if (object)
    {
      object->AddObserver(vtkCommand::ErrorEvent, this);
      object->AddObserver(vtkCommand::WarningEvent, this);
    }
  }

private:
  std::vector<std::string> Errors;
  std::vector<std::string> PipelineErrors;
};

// Some readers' libraries (MetaIO, the DICOM parser) report problems on std::cerr only, and
// then return garbage without an error: while a volume is read, std::cerr goes to a buffer and
// whatever lands there is treated as the reader's error.
class ScopedCerrCapture
{
public:
  ScopedCerrCapture()
    : Saved(std::cerr.rdbuf(this->Buffer.rdbuf()))
  {
  }
  ~ScopedCerrCapture() { std::cerr.rdbuf(this->Saved); }
  std::string FirstLine() const
  {
    std::istringstream lines(this->Buffer.str());
    std::string line;
    while (std::getline(lines, line))
    {
      line = vtkHybridOutputWindow::OneLine(line);
      if (!line.empty())
      {
        return line;
      }
    }
    return std::string();
  }

private:
  std::ostringstream Buffer;
  std::streambuf* Saved;
  ScopedCerrCapture(const ScopedCerrCapture&) = delete;
  void operator=(const ScopedCerrCapture&) = delete;
};

//------------------------------------------------------------------------------
// One function per format: the VTK reader of that format, set up for `path`, or Unreadable
// with the reason the file is not of that format.
vtkSmartPointer<vtkAlgorithm> OpenXMLImage(const std::string& path, vtkHybridVolumeReaderErrors* errors)
{
  auto reader = vtkSmartPointer<vtkXMLImageDataReader>::New();
  errors->Observe(reader);
  reader->SetReaderErrorObserver(errors);
  reader->SetParserErrorObserver(errors);
  if (!reader->CanReadFile(path.c_str()))
  {
    throw Unreadable("not a VTK XML image data file");
  }
  reader->SetFileName(path.c_str());
  return reader;
}

// MetaImage, NIfTI, NRRD: the reader's CanReadFile() says whether the file is one.
template <class Reader>
vtkSmartPointer<vtkAlgorithm> OpenIfReadable(
  const std::string& path, vtkHybridVolumeReaderErrors* errors, const char* notThisFormat)
{
  auto reader = vtkSmartPointer<Reader>::New();
  errors->Observe(reader);
  if (!reader->CanReadFile(path.c_str()))
  {
    throw Unreadable(notThisFormat);
  }
  reader->SetFileName(path.c_str());
  return reader;
}

vtkSmartPointer<vtkAlgorithm> OpenMetaImage(const std::string& path, vtkHybridVolumeReaderErrors* errors)
{
  return OpenIfReadable<vtkMetaImageReader>(path, errors, "not a MetaImage file");
}

vtkSmartPointer<vtkAlgorithm> OpenNIfTI(const std::string& path, vtkHybridVolumeReaderErrors* errors)
{
  return OpenIfReadable<vtkNIFTIImageReader>(path, errors, "not a NIfTI file");
}

vtkSmartPointer<vtkAlgorithm> OpenNrrd(const std::string& path, vtkHybridVolumeReaderErrors* errors)
{
  return OpenIfReadable<vtkNrrdReader>(path, errors, "not a NRRD file");
}

vtkSmartPointer<vtkAlgorithm> OpenStructuredPoints(
  const std::string& path, vtkHybridVolumeReaderErrors* errors)
{
  auto reader = vtkSmartPointer<vtkStructuredPointsReader>::New();
  errors->Observe(reader);
  reader->SetFileName(path.c_str());
  if (!reader->IsFileStructuredPoints())
  {
    throw Unreadable(
      errors->Any() ? errors->First() : std::string("not a legacy VTK structured points file"));
  }
  return reader;
}

vtkSmartPointer<vtkAlgorithm> OpenDICOMSeries(const std::string& path, vtkHybridVolumeReaderErrors* errors)
{
  std::error_code ec;
  size_t files = 0;
  for (const auto& entry : fs::directory_iterator(path, ec))
  {
    files += entry.is_regular_file(ec) ? 1 : 0;
  }
  if (files == 0)
  {
    throw Unreadable("the folder holds no files (a folder volume must be one DICOM series)");
  }
  auto reader = vtkSmartPointer<vtkDICOMImageReader>::New();
  errors->Observe(reader);
  reader->SetDirectoryName(path.c_str());
  return reader;
}

void NIfTIRescale(vtkAlgorithm* reader, double& slope, double& intercept)
{
  auto* nifti = static_cast<vtkNIFTIImageReader*>(reader);
  slope = nifti->GetRescaleSlope();
  intercept = nifti->GetRescaleIntercept();
}

void DICOMRescale(vtkAlgorithm* reader, double& slope, double& intercept)
{
  auto* dicom = static_cast<vtkDICOMImageReader*>(reader);
  slope = dicom->GetRescaleSlope();
  intercept = dicom->GetRescaleOffset();
}

struct VolumeFormat
{
  const char* Name;
  std::vector<const char*> Suffixes; // lower case; none: a folder
  vtkSmartPointer<vtkAlgorithm> (*Open)(const std::string&, vtkHybridVolumeReaderErrors*);
  void (*Rescale)(vtkAlgorithm*, double&, double&); // nullptr: the format has no rescaling
  bool IsSeries; // DICOM: errors read "not a readable DICOM series (...)"; std::cerr is ignored
};

const std::vector<VolumeFormat>& Formats()
{
  static const std::vector<VolumeFormat> formats = {
    { "VTK XML image data", { ".vti" }, OpenXMLImage, nullptr, false },
    { "MetaImage", { ".mhd", ".mha" }, OpenMetaImage, nullptr, false },
    { "NIfTI", { ".nii", ".nii.gz" }, OpenNIfTI, NIfTIRescale, false },
    { "NRRD", { ".nrrd", ".nhdr" }, OpenNrrd, nullptr, false },
    { "legacy VTK structured points", { ".vtk" }, OpenStructuredPoints, nullptr, false },
    { "DICOM series", {}, OpenDICOMSeries, DICOMRescale, true },
  };
  return formats;
}

const VolumeFormat* FindFormat(const std::string& path, bool isDirectory)
{
  const std::string name = Lower(fs::path(path).filename().string());
  for (const VolumeFormat& format : Formats())
  {
    if (isDirectory)
    {
      if (format.Suffixes.empty())
      {
        return &format;
      }
      continue;
    }
    for (const char* suffix : format.Suffixes)
    {
      if (EndsWith(name, suffix))
      {
        return &format;
      }
    }
  }
  return nullptr;
}

// Reads a file of a known format; Unreadable with the reason when it cannot.
vtkSmartPointer<vtkImageData> ReadFormat(
  const VolumeFormat& format, const std::string& path, double& slope, double& intercept)
{
  ScopedCerrCapture cerrText;
  vtkNew<vtkHybridVolumeReaderErrors> errors;
  vtkSmartPointer<vtkAlgorithm> reader = format.Open(path, errors);
  errors->Observe(reader->GetExecutive());
  reader->Update();

  if (errors->Any())
  {
    throw Unreadable(format.IsSeries ? "not a readable DICOM series (" + errors->First() + ")"
                                     : errors->First());
  }
  // The DICOM parser also prints harmless remarks about real-world files: only VTK's errors
  // count there.
  const std::string printed = cerrText.FirstLine();
  if (!printed.empty() && !format.IsSeries)
  {
    throw Unreadable(printed);
  }
  if (reader->GetErrorCode() != vtkErrorCode::NoError)
  {
    throw Unreadable(vtkErrorCode::GetStringFromErrorCode(reader->GetErrorCode()));
  }
  vtkImageData* image = vtkImageData::SafeDownCast(reader->GetOutputDataObject(0));
  if (!image || image->GetNumberOfPoints() <= 0)
  {
    throw Unreadable("the file holds no voxels");
  }
  slope = 1.0;
  intercept = 0.0;
  if (format.Rescale)
  {
    format.Rescale(reader, slope, intercept);
  }
  if (slope == 0.0 || !std::isfinite(slope) || !std::isfinite(intercept))
  {
    // NIfTI: scl_slope 0 means "no scaling".
    slope = 1.0;
    intercept = 0.0;
  }
  return image;
}
} // namespace

//------------------------------------------------------------------------------
vtkHybridVolumeReader::vtkHybridVolumeReader()
  : FileName(nullptr)
  , RescaleSlope(1.0)
  , RescaleIntercept(0.0)
{
}

//------------------------------------------------------------------------------
vtkHybridVolumeReader::~vtkHybridVolumeReader()
{
  this->SetFileName(nullptr);
}

//------------------------------------------------------------------------------
const char* vtkHybridVolumeReader::GetSupportedFormats()
{
  return "supported: .vti, .mhd, .mha, .nii, .nii.gz, .nrrd, .nhdr, .vtk, or a folder of DICOM "
         "files";
}

//------------------------------------------------------------------------------
int vtkHybridVolumeReader::Read()
{
  this->Output = nullptr;
  this->RescaleSlope = 1.0;
  this->RescaleIntercept = 0.0;
  this->FormatName.clear();
  this->ErrorMessage.clear();
  this->Modified();

  const std::string given = this->FileName ? this->FileName : "";
  std::string path = given;
  while (path.size() > 1 && path.back() == '/')
  {
    path.pop_back();
  }
  auto fail = [this](const std::string& message) {
    this->Output = nullptr;
    this->RescaleSlope = 1.0;
    this->RescaleIntercept = 0.0;
    this->ErrorMessage = vtkHybridOutputWindow::OneLine(message);
    return 0;
  };
  std::error_code ec;
  if (given.empty())
  {
    return fail("no volume file given");
  }
  if (!fs::exists(given, ec))
  {
    return fail("volume file not found: " + path);
  }
  const VolumeFormat* format = FindFormat(path, fs::is_directory(given, ec));
  if (!format)
  {
    return fail("unsupported volume format: " + path + " (" +
      vtkHybridVolumeReader::GetSupportedFormats() + ")");
  }
  this->FormatName = format->Name;
  try
  {
    this->Output = ReadFormat(*format, path, this->RescaleSlope, this->RescaleIntercept);
  }
  catch (const std::exception& e) // Unreadable, and what a reader throws (std::bad_alloc)
  {
    return fail("cannot read volume " + path + ": " + e.what());
  }
  return 1;
}

//------------------------------------------------------------------------------
vtkImageData* vtkHybridVolumeReader::GetOutput()
{
  return this->Output;
}

//------------------------------------------------------------------------------
void vtkHybridVolumeReader::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "FileName: " << (this->FileName ? this->FileName : "(none)") << "\n";
  os << indent << "FormatName: " << this->FormatName << "\n";
  os << indent << "Output: " << this->Output.Get() << "\n";
  os << indent << "RescaleSlope: " << this->RescaleSlope << "\n";
  os << indent << "RescaleIntercept: " << this->RescaleIntercept << "\n";
  os << indent << "ErrorMessage: " << this->ErrorMessage << "\n";
}
