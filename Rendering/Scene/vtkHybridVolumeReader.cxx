#include "vtkHybridVolumeReader.h"

#include "vtkAbstractArray.h"
#include "vtkAlgorithm.h"
#include "vtkByteSwap.h"
#include "vtkCommand.h"
#include "vtkDataArray.h"
#include "vtkDataReader.h"
#include "vtkDICOMImageReader.h"
#include "vtkErrorCode.h"
#include "vtkExecutive.h"
#include "vtkHybridOutputWindow.h"
#include "vtkHybridSceneFiles.h"
#include "vtkHybridSceneStrings.h"
#include "vtkImageData.h"
#include "vtkInformation.h"
#include "vtkInformationVector.h"
#include "vtkMetaImageReader.h"
#include "vtkNIFTIImageReader.h"
#include "vtkNew.h"
#include "vtkNrrdReader.h"
#include "vtkObjectFactory.h"
#include "vtkStreamingDemandDrivenPipeline.h"
#include "vtkStructuredPoints.h"
#include "vtkStructuredPointsReader.h"
#include "vtkXMLImageDataReader.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <iterator>
#include <new>
#include <sstream>
#include <stdexcept>
#include <sys/resource.h>
#include <unistd.h>
#include <vector>
#include <zlib.h>

vtkStandardNewMacro(vtkHybridVolumeReader);

namespace
{
namespace fs = std::filesystem;
using vtkHybridSceneFiles::Bytes;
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

  // The latest of the reader's own errors ("" when none).
  std::string Last() const { return this->Errors.empty() ? std::string() : this->Errors.back(); }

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
  // vtkDICOMImageReader opens every file of the folder: a FIFO there would block it, a device
  // would read without end.
  std::error_code ec;
  size_t files = 0;
  for (const auto& entry : fs::directory_iterator(path, ec))
  {
    std::string what;
    const auto kind = vtkHybridSceneFiles::Classify(entry.path().string(), what);
    if (kind == vtkHybridSceneFiles::Kind::Other)
    {
      throw Unreadable("the folder holds " + entry.path().filename().string() +
        ", which is not a regular file (" + what + ")");
    }
    files += kind == vtkHybridSceneFiles::Kind::Regular ? 1 : 0;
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

//------------------------------------------------------------------------------
// Checks before a reader opens anything: the files a header names, and the size it declares.

// Refuses a data file that is missing or not a regular file (`what`: how the message names
// it). Missing ones too: vtkNrrdReader reads through a null stream when a file of a
// "pattern min max step" list is absent (found by the fuzzer).
void RequireRegular(const std::string& file, const std::string& what)
{
  std::string kind;
  switch (vtkHybridSceneFiles::Classify(file, kind))
  {
    case vtkHybridSceneFiles::Kind::Missing:
      throw Unreadable(what + " does not exist");
    case vtkHybridSceneFiles::Kind::Other:
      throw Unreadable(what + " is not a regular file (" + kind + ")");
    case vtkHybridSceneFiles::Kind::Folder:
      throw Unreadable(what + " is a folder, not a file");
    case vtkHybridSceneFiles::Kind::Regular:
      break;
  }
}

std::string Trim(const std::string& text)
{
  const size_t first = text.find_first_not_of(" \t\r\n");
  if (first == std::string::npos)
  {
    return std::string();
  }
  return text.substr(first, text.find_last_not_of(" \t\r\n") - first + 1);
}

std::vector<std::string> Words(const std::string& text)
{
  std::istringstream in(text);
  std::vector<std::string> words;
  std::string word;
  while (in >> word)
  {
    words.push_back(word);
  }
  return words;
}

bool IsInteger(const std::string& text, long long& value)
{
  if (text.empty() || text.size() > 18)
  {
    return false;
  }
  size_t i = (text[0] == '-' || text[0] == '+') ? 1 : 0;
  if (i == text.size())
  {
    return false;
  }
  for (size_t j = i; j < text.size(); ++j)
  {
    if (!std::isdigit(static_cast<unsigned char>(text[j])))
    {
      return false;
    }
  }
  value = std::stoll(text);
  return true;
}

// One name of a "pattern min max step" list (NRRD, MetaImage): the pattern's one %d (with an
// optional 0 flag and width) replaced by `number`. The pattern comes from the file: it is
// expanded here, never given to printf. False when it is not such a pattern.
bool ExpandPattern(const std::string& pattern, long long number, std::string& name)
{
  const size_t percent = pattern.find('%');
  if (percent == std::string::npos || pattern.find('%', percent + 1) != std::string::npos)
  {
    return false;
  }
  size_t i = percent + 1;
  const bool zero = i < pattern.size() && pattern[i] == '0';
  i += zero ? 1 : 0;
  size_t width = 0;
  while (i < pattern.size() && std::isdigit(static_cast<unsigned char>(pattern[i])) && width < 10)
  {
    width = width * 10 + static_cast<size_t>(pattern[i] - '0');
    ++i;
  }
  if (i >= pattern.size() || pattern[i] != 'd' || width >= 10)
  {
    return false;
  }
  std::string digits = std::to_string(number < 0 ? -number : number);
  if (digits.size() + (number < 0 ? 1 : 0) < width)
  {
    digits.insert(0, width - digits.size() - (number < 0 ? 1 : 0), zero ? '0' : ' ');
  }
  name = pattern.substr(0, percent) + (number < 0 ? "-" : "") + digits + pattern.substr(i + 1);
  return true;
}

// MetaImage: the files named by "ElementDataFile = VALUE" ("name", "LIST" + the lines after
// it, or "pattern min max step"), relative to `folder`. A value with a '%' must be a pattern
// this check can expand (one %d, width < 10, step >= 1, at most 4096 files): MetaIO prints the
// pattern with sprintf.
std::vector<std::string> DataFileNames(const std::string& value,
  const std::vector<std::string>& following, const fs::path& folder, const char* inlineName)
{
  std::vector<std::string> names;
  const std::vector<std::string> words = Words(value);
  if (words.empty() || (inlineName && words[0] == inlineName))
  {
    return names;
  }
  if (words[0] == "LIST")
  {
    for (const std::string& line : following)
    {
      if (!Trim(line).empty())
      {
        names.push_back(Trim(line));
      }
    }
  }
  else
  {
    long long first = 0, last = 0, step = 0;
    std::string name;
    if (value.find('%') == std::string::npos)
    {
      names.push_back(Trim(value));
    }
    else if (words.size() >= 4 && IsInteger(words[1], first) && IsInteger(words[2], last) &&
      IsInteger(words[3], step) && std::abs(first) <= VTK_INT_MAX / 2 &&
      std::abs(last) <= VTK_INT_MAX / 2 && step >= 1 && step <= VTK_INT_MAX / 2 &&
      ExpandPattern(words[0], first, name) && name.size() <= words[0].size() + 10 &&
      (last < first || (last - first) / step < 4096))
    {
      for (long long n = first; n <= last; n += step)
      {
        ExpandPattern(words[0], n, name);
        names.push_back(name);
      }
    }
    else
    {
      throw Unreadable("its data file pattern \"" + Trim(value).substr(0, 60) +
        "\" is not supported (one %d of width < 10, integers min max step, step >= 1, at most "
        "4096 files)");
    }
  }
  for (std::string& name : names)
  {
    fs::path file(name);
    name = (file.is_relative() ? folder / file : file).string();
  }
  return names;
}

// The first `most` bytes of a (regular) file, as lines.
std::vector<std::string> HeaderLines(const std::string& path, size_t most)
{
  std::ifstream in(path, std::ios::binary);
  std::string text(most, '\0');
  in.read(&text[0], static_cast<std::streamsize>(most));
  text.resize(static_cast<size_t>(std::max<std::streamsize>(in.gcount(), 0)));
  std::vector<std::string> lines;
  std::istringstream all(text);
  std::string line;
  while (std::getline(all, line))
  {
    lines.push_back(line);
  }
  return lines;
}

void RequireRegularFiles(const std::vector<std::string>& files)
{
  for (const std::string& file : files)
  {
    RequireRegular(file, "its data file " + file);
  }
}

// NRRD. vtkNrrdReader (VTK 9.1) parses its header in ways that hang or crash on a hostile
// file, so the header is checked first, read as it reads it: the first 4 MiB as a C string, up to
// the first empty line, "field: description" lines. Refused (each found by the fuzzer or by
// reading vtkNrrdReader):
// - a NUL byte in the header, or a header that does not end with a newline: its getline() loop
//   never ends on a last line without one;
// - no "sizes", or "sizes" before "dimension" (or with another count): it reads dimSizes[0] of
//   an empty vector, and the data through a null stream;
// - a "dimension" or "space dimension" outside [1, 16] (it resizes vectors to it);
// - an empty "data file" (it reads word 0 of none), a "pattern min max step" other than one %d
//   with a width below 10, a step below 1 or more than 4096 files (it runs snprintf on the
//   pattern into a buffer 20 bytes longer, and loops forever on step 0);
// - a data file it would open that is missing or not a regular file, names taken as it takes
//   them (a LIST line is not trimmed).
void CheckNrrdHeader(const std::string& path)
{
  std::string text;
  {
    std::ifstream in(path, std::ios::binary);
    text.resize(0x400000 - 1);
    in.read(&text[0], static_cast<std::streamsize>(text.size()));
    text.resize(static_cast<size_t>(std::max<std::streamsize>(in.gcount(), 0)));
  }
  if (text.rfind("NRRD", 0) != 0)
  {
    return; // CanReadFile() says why
  }
  size_t end = std::string::npos; // the header's end, after its empty line
  for (size_t nl = text.find('\n', 1); nl != std::string::npos; nl = text.find('\n', nl + 1))
  {
    if (nl + 1 < text.size() && text[nl + 1] == '\n')
    {
      end = nl + 2;
      break;
    }
    if (nl + 2 < text.size() && text[nl + 1] == '\r' && text[nl + 2] == '\n')
    {
      end = nl + 3;
      break;
    }
  }
  const std::string header = text.substr(0, end);
  const size_t nul = header.find('\0');
  if (nul != std::string::npos)
  {
    throw Unreadable("its NRRD header holds a NUL byte (at byte " + std::to_string(nul) + ")");
  }
  if (header.empty() || header.back() != '\n')
  {
    throw Unreadable("its NRRD header does not end with a newline");
  }
  std::vector<std::string> lines;
  {
    std::istringstream all(header);
    std::string line;
    while (std::getline(all, line))
    {
      lines.push_back(line);
    }
  }
  const fs::path folder = fs::path(path).parent_path();
  auto resolve = [&folder](const std::string& name) {
    const fs::path file(name);
    return (file.is_relative() ? folder / file : file).string();
  };
  long long dimensions = 0;
  bool hasSizes = false;
  long long firstSize = 0, numberOfSizes = 0;
  std::string sizesText;
  bool firstSpacingZero = false; // "spacings" 0 or "space directions" none on the first axis
  std::vector<std::string> dataFiles;
  auto dimensionField = [](const std::string& field, const std::string& description) {
    long long value = 0;
    const std::vector<std::string> words = Words(description);
    if (words.size() != 1 || !IsInteger(words[0], value) || value < 1 || value > 16)
    {
      throw Unreadable("its NRRD header's \"" + field + "\" must be an integer in [1, 16], got \"" +
        description.substr(0, 40) + "\"");
    }
    return value;
  };
  for (size_t i = 1; i < lines.size() && !lines[i].empty(); ++i)
  {
    const std::string& line = lines[i];
    const size_t delimiter = line.find(": ");
    if (line[0] == '#' || delimiter == std::string::npos)
    {
      continue;
    }
    const std::string field = line.substr(0, delimiter);
    const std::string description = Trim(line.substr(delimiter + 2));
    if (field == "dimension" || field == "space dimension")
    {
      dimensions = dimensionField(field, description);
    }
    else if (field == "space")
    {
      dimensions = 3;
    }
    else if (field == "sizes" || field == "spacings")
    {
      if (dimensions < 1)
      {
        throw Unreadable("its NRRD header gives \"" + field + "\" before \"dimension\"");
      }
    }
    if (field == "sizes")
    {
      const std::vector<std::string> sizes = Words(description);
      long long size = 0;
      bool good = static_cast<long long>(sizes.size()) == dimensions;
      for (size_t k = 0; good && k < sizes.size(); ++k)
      {
        good = IsInteger(sizes[k], size) && size >= 1 && size <= VTK_INT_MAX;
      }
      if (!good)
      {
        throw Unreadable("its NRRD header's \"sizes\" must be " + std::to_string(dimensions) +
          " integers in [1, 2147483647] (\"dimension\" is " + std::to_string(dimensions) + ")");
      }
      hasSizes = true;
      numberOfSizes = static_cast<long long>(sizes.size());
      IsInteger(sizes[0], firstSize);
      sizesText = description.substr(0, 60);
    }
    else if (field == "spacings" || field == "space directions")
    {
      const std::vector<std::string> words = Words(description);
      double first = 1.0;
      firstSpacingZero = !words.empty() &&
        (words[0] == "none" ||
          (field == "spacings" && std::sscanf(words[0].c_str(), "%lf", &first) == 1 &&
            first == 0.0));
    }
    else if (field == "data file" || field == "datafile")
    {
      const std::vector<std::string> words = Words(description);
      if (words.empty())
      {
        throw Unreadable("its NRRD header's \"" + field + "\" is empty");
      }
      if (words[0] == "LIST")
      {
        for (size_t j = i + 1; j < lines.size() && !lines[j].empty(); ++j)
        {
          dataFiles.push_back(resolve(lines[j]));
        }
        break; // the list ends the header
      }
      if (words.size() >= 4)
      {
        long long first = 0, last = 0, step = 0;
        std::string name;
        if (!IsInteger(words[1], first) || !IsInteger(words[2], last) ||
          !IsInteger(words[3], step) || std::abs(first) > VTK_INT_MAX / 2 ||
          std::abs(last) > VTK_INT_MAX / 2 || step < 1 || step > VTK_INT_MAX / 2 ||
          !ExpandPattern(words[0], first, name) || name.size() > words[0].size() + 10 ||
          (last >= first && (last - first) / step >= 4096))
        {
          throw Unreadable("its NRRD data file pattern \"" + description.substr(0, 60) +
            "\" is not supported (one %d of width < 10, integers min max step, step >= 1, at most "
            "4096 files)");
        }
        for (long long n = first; n <= last; n += step)
        {
          ExpandPattern(words[0], n, name);
          dataFiles.push_back(resolve(name));
        }
      }
      else
      {
        dataFiles.push_back(resolve(description));
      }
    }
  }
  if (!hasSizes)
  {
    throw Unreadable("its NRRD header has no \"sizes\" field");
  }
  // vtkNrrdReader takes the first axis as the components when there are more than 3 axes, when
  // it is at most 9 long or has no spacing; what is left must be an image of 2 or 3 axes (on one
  // axis it reads through a null stream: a crash, found by the fuzzer).
  const bool componentAxis = numberOfSizes > 3 || firstSize <= 9 || firstSpacingZero;
  if (numberOfSizes - (componentAxis ? 1 : 0) < 2)
  {
    throw Unreadable("its NRRD image has too few axes for VTK's reader: sizes \"" + sizesText +
      "\" leave fewer than 2 image axes (2 or 3 are needed" +
      (componentAxis ? "; the first axis, at most 9 long or without spacing, is read as the "
                       "components)"
                     : ")"));
  }
  RequireRegularFiles(dataFiles);
  // Several data files (a LIST, a pattern, or "data file" given more than once) are read as the
  // slices of a 3-axis image: on an image of 2 axes vtkNrrdReader reads through a null stream (a
  // crash, found by the fuzzer).
  const long long imageAxes = numberOfSizes - (componentAxis ? 1 : 0);
  if (dataFiles.size() > 1 && imageAxes < 3)
  {
    throw Unreadable("its NRRD header names " + std::to_string(dataFiles.size()) +
      " data files for an image of " + std::to_string(imageAxes) + " axes (sizes \"" + sizesText +
      "\"" + (componentAxis ? ", the first axis read as the components" : "") +
      "): VTK's reader takes several files only as the slices of an image of 3 axes");
  }
}

// MetaImage: "ElementDataFile = VALUE", the header's last line (LOCAL: the data follow in this
// file; LIST: the lines after it name the files).
std::vector<std::string> MetaImageDataFiles(const std::string& path)
{
  const std::vector<std::string> lines = HeaderLines(path, 1 << 20);
  for (size_t i = 0; i < lines.size(); ++i)
  {
    const std::string line = Trim(lines[i]);
    const size_t eq = line.find('=');
    if (eq == std::string::npos || Trim(line.substr(0, eq)) != "ElementDataFile")
    {
      continue;
    }
    std::vector<std::string> following(lines.begin() + static_cast<long>(i) + 1, lines.end());
    return DataFileNames(
      line.substr(eq + 1), following, fs::path(path).parent_path(), "LOCAL");
  }
  return {};
}

// MetaImage: MetaIO reads as many values for a field as "NDims" says (NDims^2 for
// TransformMatrix): an NDims of 10^50 kept vtkMetaImageReader's information pass busy for ever
// (found by the fuzzer). NDims must be in [1, 10] (MetaIO's own maximum), DimSize that many
// integers in [1, 2^31 - 1], ElementNumberOfChannels in [1, 1024], field names shorter than
// 255 characters, CompressedDataSize at most what the files hold; and the files that the header
// names must be regular files.
void CheckMetaImageHeader(const std::string& path)
{
  long long dimensions = 0;
  long long compressedBytes = 0;
  for (const std::string& raw : HeaderLines(path, 1 << 20))
  {
    const std::string line = Trim(raw);
    // MetaIO copies a field's name into 255 bytes with strcpy (found by the fuzzer: a buffer
    // overflow, caught by _FORTIFY_SOURCE).
    const size_t name = std::min(line.find('='), line.find(':'));
    if (std::min(name, line.size()) >= 255)
    {
      throw Unreadable("its MetaImage header has a field name of " +
        std::to_string(std::min(name, line.size())) + " characters (MetaIO takes at most 254)");
    }
    const size_t eq = line.find('=');
    if (eq == std::string::npos)
    {
      continue;
    }
    const std::string key = Trim(line.substr(0, eq));
    const std::vector<std::string> words = Words(line.substr(eq + 1));
    long long value = 0;
    if (key == "NDims")
    {
      if (words.size() != 1 || !IsInteger(words[0], value) || value < 1 || value > 10)
      {
        throw Unreadable("its MetaImage header's NDims must be an integer in [1, 10], got \"" +
          Trim(line.substr(eq + 1)).substr(0, 40) + "\"");
      }
      dimensions = value;
    }
    else if (key == "DimSize")
    {
      bool good = dimensions > 0 && static_cast<long long>(words.size()) == dimensions;
      for (size_t i = 0; good && i < words.size(); ++i)
      {
        good = IsInteger(words[i], value) && value >= 1 && value <= VTK_INT_MAX;
      }
      if (!good)
      {
        throw Unreadable("its MetaImage header's DimSize must follow NDims with NDims integers in "
                         "[1, 2147483647], got \"" + Trim(line.substr(eq + 1)).substr(0, 40) + "\"");
      }
    }
    else if (key == "ElementNumberOfChannels")
    {
      if (words.size() != 1 || !IsInteger(words[0], value) || value < 1 || value > 1024)
      {
        throw Unreadable("its MetaImage header's ElementNumberOfChannels must be an integer in "
                         "[1, 1024], got \"" + Trim(line.substr(eq + 1)).substr(0, 40) + "\"");
      }
    }
    else if (key == "CompressedDataSize")
    {
      // MetaIO allocates that many bytes for the compressed data before reading them.
      if (words.size() != 1 || !IsInteger(words[0], value) || value < 0)
      {
        throw Unreadable("its MetaImage header's CompressedDataSize must be an integer >= 0, "
                         "got \"" + Trim(line.substr(eq + 1)).substr(0, 40) + "\"");
      }
      compressedBytes = value;
    }
    else if (key == "ElementDataFile")
    {
      break; // the header's last line; binary data may follow (.mha)
    }
  }
  const std::vector<std::string> dataFiles = MetaImageDataFiles(path);
  RequireRegularFiles(dataFiles);
  long long available = vtkHybridSceneFiles::Size(path);
  for (const std::string& file : dataFiles)
  {
    available += std::max(vtkHybridSceneFiles::Size(file), 0LL);
  }
  if (compressedBytes > available)
  {
    throw Unreadable("its MetaImage header's CompressedDataSize (" +
      std::to_string(compressedBytes) + " bytes) is more than its files hold (" +
      std::to_string(available) + " bytes)");
  }
}

// NIfTI-1 (348-byte header) and NIfTI-2 (540 bytes), either byte order, plain or gzip: the
// header's dimensions and data type must be sound before vtkNIFTIImageReader sees them (its
// information pass reads out of bounds on dim[0] = 0: found by the fuzzer).
template <class T>
T FromBytes(const unsigned char* bytes, bool swap)
{
  unsigned char copy[sizeof(T)];
  for (size_t i = 0; i < sizeof(T); ++i)
  {
    copy[i] = bytes[swap ? sizeof(T) - 1 - i : i];
  }
  T value;
  std::memcpy(&value, copy, sizeof(T));
  return value;
}

void CheckNIfTIHeader(const std::string& path)
{
  unsigned char header[540] = { 0 };
  gzFile file = ::gzopen(path.c_str(), "rb");
  if (!file)
  {
    return; // the reader says why
  }
  const int got = ::gzread(file, header, sizeof(header));
  ::gzclose(file);
  if (got < 348)
  {
    throw Unreadable("its NIfTI header is cut short (" + std::to_string(std::max(got, 0)) +
      " of at least 348 bytes)");
  }
  // NIfTI-2 by its magic or its size; the byte order from dim[0] (as the standard says), and
  // sizeof_hdr must agree with both. A file with neither a NIfTI magic nor a NIfTI size is left
  // to CanReadFile(). (A magic with a wrong size crashed vtkNIFTIImageReader: found by the
  // fuzzer.)
  const int32_t size = FromBytes<int32_t>(header, false);
  const int32_t swappedSize = FromBytes<int32_t>(header, true);
  const bool magic1 = std::memcmp(header + 344, "n+1", 4) == 0 || std::memcmp(header + 344, "ni1", 4) == 0;
  const bool magic2 = std::memcmp(header + 4, "n+2", 4) == 0 || std::memcmp(header + 4, "ni2", 4) == 0;
  auto isSize = [](int32_t n) { return n == 348 || n == 540; };
  if (!magic1 && !magic2 && !isSize(size) && !isSize(swappedSize))
  {
    return;
  }
  const int32_t version = (magic2 || size == 540 || swappedSize == 540) ? 540 : 348;
  if (version == 540 && got < 540)
  {
    throw Unreadable("its NIfTI-2 header is cut short (" + std::to_string(got) + " of 540 bytes)");
  }
  auto dimension = [&](int i, bool swapped) -> long long {
    return version == 348 ? FromBytes<int16_t>(header + 40 + 2 * i, swapped)
                          : FromBytes<int64_t>(header + 16 + 8 * i, swapped);
  };
  bool swap = false;
  if (dimension(0, false) < 1 || dimension(0, false) > 7)
  {
    swap = true;
    if (dimension(0, true) < 1 || dimension(0, true) > 7)
    {
      throw Unreadable("its NIfTI header's dim[0] (the number of dimensions) must be in [1, 7], "
                       "got " + std::to_string(dimension(0, false)));
    }
  }
  if (FromBytes<int32_t>(header, swap) != version)
  {
    throw Unreadable("its NIfTI header's sizeof_hdr is " +
      std::to_string(FromBytes<int32_t>(header, swap)) + ", not " + std::to_string(version));
  }
  long long dims[8];
  for (int i = 0; i < 8; ++i)
  {
    dims[i] = dimension(i, swap);
  }
  for (int i = 1; i <= dims[0]; ++i)
  {
    if (dims[i] < 1 || dims[i] > VTK_INT_MAX)
    {
      throw Unreadable("its NIfTI header's dim[" + std::to_string(i) + "] must be in [1, " +
        std::to_string(VTK_INT_MAX) + "], got " + std::to_string(dims[i]));
    }
  }
  // vtkNIFTIImageReader indexes a table with the datatype (an unknown one reads out of bounds:
  // found by the fuzzer).
  const int datatype = version == 348 ? FromBytes<int16_t>(header + 70, swap)
                                      : FromBytes<int16_t>(header + 12, swap);
  static const int known[] = { 1, 2, 4, 8, 16, 32, 64, 128, 256, 512, 768, 1024, 1280, 1536, 1792,
    2048, 2304 };
  if (std::find(std::begin(known), std::end(known), datatype) == std::end(known))
  {
    throw Unreadable(
      "its NIfTI header's datatype " + std::to_string(datatype) + " is not a NIfTI data type");
  }
  const double offset = version == 348 ? FromBytes<float>(header + 108, swap)
                                       : static_cast<double>(FromBytes<int64_t>(header + 168, swap));
  if (!std::isfinite(offset) || offset < 0.0)
  {
    throw Unreadable("its NIfTI header's vox_offset must be a number >= 0");
  }
}

// Legacy VTK: vtkStructuredPointsReader (VTK 9.1) allocates what the counts of a block say before
// it reads the block's data, and those counts come after the header, between the data (a FIELD
// array line "name 1000000 1000000 float" in a 300-byte file asks for 4 TB: found by the fuzzer).
// VTK matches its keywords and types by their lower-cased start, so a count may hide in any
// spelling (a FIELD array of type "int16" reads as int, "field f 2000000000" is 16 GB of array
// pointers), and in a second SCALARS block (the information pass declares only the first one's
// components, so the volume size limit does not see the second). It also crashes or leaks on
// some blocks that do not read: the dataset's own field data (a word starting with "field"
// before POINT_DATA) is then a null pointer it calls Delete() on (SEGV in ReadMeshSimple; found
// by the fuzzer: "SPACING 0.5 1 2field" reads as the spacing 0.5 1 2 and the keyword "field",
// whose array "2" has "POINT_DATA" where its tuples belong); it leaks a lookup table whose
// colors do not read, and the array of a SCALARS, VECTORS, NORMALS, TENSORS,
// TEXTURE_COORDINATES or GLOBAL_IDS block whose type is not numbers (string, variant). And it
// reads a section that follows another (CELL_DATA after POINT_DATA, or the reverse) by a call
// inside the other's: when the inner one stops at a block it cannot read, the outer one goes on
// reading keywords from there.
//
// So the file is read first as VTK's reader reads it, with VTK's own parser (ReadString, Read,
// ReadArray of a reader of its own): the keywords after DATASET STRUCTURED_POINTS, then the
// attribute sections as vtkDataReader::ReadPointData and ReadCellData read them, each keyword by
// its lower-cased start, each block by the words its helper reads, in that order, its arrays by
// ReadArray. Every count VTK allocates from (components, values, arrays, colors, the length of
// each binary string) is bounded by the file's size first: a value takes at least one byte (one
// bit in a bit array), so a block may declare at most 8 x the file's bytes. A block that VTK
// would not read is refused, with what it lacks: VTK would report an error, crash or leak on it.
// Run after the information pass and the volume size limit (it allocates each array once).
class LegacyWalk
{
public:
  explicit LegacyWalk(const std::string& path)
    : FileBytes(std::max(vtkHybridSceneFiles::Size(path), 0LL))
    , Bound(8.0 * static_cast<double>(this->FileBytes))
  {
    this->Errors->Observe(this->Reader); // VTK's messages collected, not printed
    this->Reader->SetFileName(path.c_str());
  }
  ~LegacyWalk() { this->Reader->CloseVTKFile(); } // OpenVTKFile sets the global locale

  void Run(const std::string& path)
  {
    vtkDataReader* reader = this->Reader;
    if (!reader->OpenVTKFile(path.c_str()) || !reader->ReadHeader(path.c_str()) ||
      !this->Next() || !this->Is("dataset") || !this->Next() || !this->Is("structured_points"))
    {
      return; // VTK's reader says what is wrong
    }
    // The reader's output, for its numbers of points and cells, which POINT_DATA and CELL_DATA
    // must repeat.
    vtkNew<vtkStructuredPoints> geometry;
    vtkIdType points = geometry->GetNumberOfPoints(), cells = 0;
    bool dimensions = false;
    while (this->Next())
    {
      int read = 1;
      if (this->Is("field"))
      {
        this->Field("its field data (" + Quoted(this->Given) + " after DATASET STRUCTURED_POINTS)");
      }
      else if (this->Is("extent") && !dimensions)
      {
        int extent[6];
        for (int i = 0; i < 6 && read; ++i)
        {
          read = reader->Read(extent + i);
        }
        if (read)
        {
          geometry->SetExtent(extent);
          points = geometry->GetNumberOfPoints();
          cells = geometry->GetNumberOfCells();
        }
        dimensions = true;
      }
      else if (this->Is("dimensions"))
      {
        int dims[3];
        for (int i = 0; i < 3 && read; ++i)
        {
          read = reader->Read(dims + i);
        }
        if (read)
        {
          // VTK's product of the three, wrapped as the machine wraps it.
          points = static_cast<vtkIdType>(static_cast<vtkTypeUInt64>(dims[0]) *
            static_cast<vtkTypeUInt64>(dims[1]) * static_cast<vtkTypeUInt64>(dims[2]));
          geometry->SetDimensions(dims);
          cells = geometry->GetNumberOfCells();
        }
        dimensions = true;
      }
      else if (this->Is("aspect_ratio") || this->Is("spacing") || this->Is("origin"))
      {
        double values[3];
        for (int i = 0; i < 3 && read; ++i)
        {
          read = reader->Read(values + i);
        }
      }
      else if (this->Is("point_data") || this->Is("cell_data"))
      {
        const bool pointData = this->Is("point_data");
        vtkIdType count = 0;
        if (reader->Read(&count) && count == (pointData ? points : cells))
        {
          this->Sections(pointData, count);
        }
        return; // else VTK's reader says that the count does not read or match
      }
      else
      {
        return; // a keyword VTK's reader refuses
      }
      if (!read)
      {
        return; // values VTK's reader refuses
      }
    }
  }

private:
  // VTK reads a section inside the one before (a recursion): sections beyond this many are
  // refused. VTK's writer writes two (CELL_DATA, then POINT_DATA).
  static constexpr int MaximumSections = 64;

  vtkNew<vtkStructuredPointsReader> Reader;
  vtkNew<vtkHybridVolumeReaderErrors> Errors;
  const long long FileBytes;
  const double Bound;    // at most this many values in a block
  char Word[256];        // the last keyword read, lower-cased (VTK's: at most 255 characters)
  std::string Given;     // that keyword as the file spells it
  std::string LastBlock; // the last block a section read, for messages

  static std::string Quoted(const std::string& text)
  {
    return vtkHybridSceneStrings::Quote(text.size() > 60 ? text.substr(0, 60) + "..." : text);
  }

  bool Next()
  {
    if (!this->Reader->ReadString(this->Word))
    {
      return false;
    }
    this->Given = this->Word;
    this->Reader->LowerCase(this->Word);
    return true;
  }

  bool Is(const char* keyword) const
  {
    return std::strncmp(this->Word, keyword, std::strlen(keyword)) == 0; // VTK's: a prefix
  }

  bool Binary() const { return this->Reader->GetFileType() == VTK_BINARY; }

  // Refuses a count of `count` `unit` of `each` values each that is negative or more than the
  // file can hold.
  void Require(const std::string& what, double count, const char* unit, double each = 1.0) const
  {
    if (count >= 0.0 && count * each <= this->Bound)
    {
      return;
    }
    char text[64];
    std::snprintf(text, sizeof(text), "%.0f", count);
    throw Unreadable(what + " declares " + text + " " + unit +
      (count < 0.0 ? std::string()
                   : ", more than a file of " + Bytes(static_cast<double>(this->FileBytes)) +
            " can hold"));
  }

  // One array, read by VTK's ReadArray once its counts are bounded. `numbers`: the block keeps
  // only numbers (a vtkDataArray; VTK leaks any other array there).
  void Array(const std::string& what, const char* type, vtkIdType tuples, vtkIdType components,
    bool numbers)
  {
    if (tuples < 0 || components < 0)
    {
      throw Unreadable(what + " declares a negative count");
    }
    this->Require(what, static_cast<double>(tuples) * static_cast<double>(components), "values");
    this->Require(what, static_cast<double>(components), "components"); // of 0 tuples
    const std::string lower = Lower(type);
    if (this->Binary() &&
      (lower.rfind("string", 0) == 0 || lower.rfind("utf8_string", 0) == 0))
    {
      this->RequireStringLengths(what, lower[0] == 'u', tuples * components);
    }
    vtkAbstractArray* data = this->Reader->ReadArray(type, tuples, components);
    if (!data)
    {
      const std::string why = this->Errors->Last(); // ReadArray's, just before it gave up
      throw Unreadable(what + " of type " + Quoted(type) + " does not read" +
        (why.empty() ? std::string() : " (" + why + ")"));
    }
    const bool kept = !numbers || vtkDataArray::SafeDownCast(data);
    data->Delete();
    if (!kept)
    {
      throw Unreadable(what + " is of type " + Quoted(type) + ", not numbers");
    }
  }

  // A binary string array: each string's length comes before it (1, 2, 4 or 8 bytes, the top two
  // bits of the first byte say which, big endian, VTK's way: the 8 bytes of a utf8_string are
  // swapped as 4), and ReadArray allocates that length before it reads the string. Each one must
  // be within the file; the stream goes back to where ReadArray starts.
  void RequireStringLengths(const std::string& what, bool utf8, vtkIdType values)
  {
    std::istream* in = this->Reader->GetIStream();
    const std::istream::pos_type start = in->tellg();
    char line[256];
    in->getline(line, 256); // ReadArray's: the end of the header line
    for (vtkIdType i = 0; i < values && *in && in->peek() != EOF; ++i)
    {
      const int header = static_cast<unsigned char>(in->peek()) >> 6;
      vtkTypeUInt64 length = 0;
      if (header == 3)
      {
        length = static_cast<unsigned char>(in->get()) & 0x3f;
      }
      else if (header == 2)
      {
        vtkTypeUInt16 bytes = 0;
        in->read(reinterpret_cast<char*>(&bytes), 2);
        vtkByteSwap::Swap2BE(&bytes);
        length = bytes & 0x3fff;
      }
      else if (header == 1)
      {
        vtkTypeUInt32 bytes = 0;
        in->read(reinterpret_cast<char*>(&bytes), 4);
        vtkByteSwap::Swap4BE(&bytes);
        length = bytes & 0x3fffffff;
      }
      else
      {
        in->read(reinterpret_cast<char*>(&length), 8);
        utf8 ? vtkByteSwap::Swap4BE(&length) : vtkByteSwap::Swap8BE(&length);
      }
      if (!*in)
      {
        // VTK would take the bytes its read did not fill as they are.
        throw Unreadable(what + " ends inside the length of its string " + std::to_string(i));
      }
      const double left = static_cast<double>(this->FileBytes) - static_cast<double>(in->tellg());
      if (static_cast<double>(length) > left)
      {
        char text[64];
        std::snprintf(text, sizeof(text), "%.0f", static_cast<double>(length));
        throw Unreadable(what + ": its string " + std::to_string(i) + " declares " + text +
          " bytes, more than the rest of the file");
      }
      in->ignore(static_cast<std::streamsize>(length));
    }
    in->clear();
    in->seekg(start);
  }

  // Field data, as vtkDataReader::ReadFieldData reads it.
  void Field(const std::string& what)
  {
    vtkDataReader* reader = this->Reader;
    char name[256];
    int arrays = 0;
    if (!reader->ReadString(name) || !reader->Read(&arrays))
    {
      throw Unreadable(what + " does not start with a name and a number of arrays");
    }
    this->Require(what, arrays, "arrays");
    for (int i = 0; i < arrays; ++i)
    {
      char arrayName[256], type[256];
      if (!reader->ReadString(arrayName))
      {
        throw Unreadable(what + " ends after " + std::to_string(i) + " of its " +
          std::to_string(arrays) + " arrays");
      }
      if (std::strcmp(arrayName, "NULL_ARRAY") == 0)
      {
        continue;
      }
      const std::string array = what + ": its array " + Quoted(arrayName);
      vtkIdType components = 0, tuples = 0;
      if (!reader->Read(&components) || !reader->Read(&tuples) || !reader->ReadString(type))
      {
        throw Unreadable(
          array + " is not followed by its numbers of components and tuples and its type");
      }
      this->Array(array, type, tuples, components, false);
    }
  }

  // A lookup table, as vtkDataReader::ReadLutData reads it: 4 values a color. Returns its label.
  std::string LookupTable(const std::string& block, const std::string& in)
  {
    vtkDataReader* reader = this->Reader;
    char name[256];
    int colors = 0;
    if (!reader->ReadString(name) || !reader->Read(&colors))
    {
      throw Unreadable(block + in + " does not start with a name and a number of colors");
    }
    const std::string table = block + " " + Quoted(name) + in;
    this->Require(table, colors, "colors", 4.0);
    bool read = true;
    if (this->Binary())
    {
      std::istream* stream = reader->GetIStream();
      char line[256];
      stream->getline(line, 256);
      std::vector<char> rgba(4 * static_cast<size_t>(colors));
      stream->read(rgba.data(), static_cast<std::streamsize>(rgba.size()));
      read = !stream->eof();
    }
    else
    {
      float value;
      for (int i = 0; i < 4 * colors && read; ++i)
      {
        read = reader->Read(&value);
      }
    }
    if (!read)
    {
      throw Unreadable(table + " holds fewer than its " + std::to_string(colors) + " colors");
    }
    return block + " " + Quoted(name);
  }

  // The attribute sections, from the first one's first keyword: `count` points or cells. VTK
  // reads the other section inside this one, from where this one stands, so a keyword of the
  // other section switches to it.
  void Sections(bool pointData, vtkIdType count)
  {
    vtkDataReader* reader = this->Reader;
    for (int sections = 1;; ++sections)
    {
      const std::string section = pointData ? "POINT_DATA" : "CELL_DATA";
      const std::string in = " in " + section;
      if (count < 0)
      {
        throw Unreadable("its " + section + " declares " + std::to_string(count) +
          (pointData ? " points" : " cells"));
      }
      if (sections > MaximumSections)
      {
        throw Unreadable("its POINT_DATA and CELL_DATA sections follow each other more than " +
          std::to_string(MaximumSections) + " times");
      }
      this->LastBlock.clear();
      bool switched = false;
      while (!switched && this->Next())
      {
        const std::string block = "its " + Quoted(this->Given) + " block";
        std::string label = block; // with the block's name once read
        char name[256], type[256];
        auto header = [&](const char* words) {
          return Unreadable(block + in + " does not start with " + words);
        };
        if (this->Is("scalars"))
        {
          char key[256];
          if (!reader->ReadString(name) || !reader->ReadString(type) || !reader->ReadString(key))
          {
            throw header("a name, a type and LOOKUP_TABLE with a name");
          }
          int components = 1;
          if (std::strcmp(reader->LowerCase(key), "lookup_table") != 0)
          {
            components = std::atoi(key); // VTK's: "3x" is 3
            if (components < 1 || !reader->ReadString(key))
            {
              throw header("a name, a type, a number of components and LOOKUP_TABLE with a name");
            }
          }
          if (std::strcmp(reader->LowerCase(key), "lookup_table") != 0 ||
            !reader->ReadString(key))
          {
            throw header("a name, a type and LOOKUP_TABLE with a name");
          }
          label = block + " " + Quoted(name);
          this->Array(label + in, type, count, components, true);
        }
        else if (this->Is("vectors") || this->Is("normals") || this->Is("tensors") ||
          this->Is("global_ids") || this->Is("pedigree_ids") ||
          (pointData && this->Is("edge_flags")))
        {
          if (!reader->ReadString(name) || !reader->ReadString(type))
          {
            throw header("a name and a type");
          }
          int components = 1;
          if (this->Is("vectors") || this->Is("normals"))
          {
            components = 3;
          }
          else if (this->Is("tensors"))
          {
            components = this->Is("tensors6") ? 6 : 9; // symmetric, or 3 x 3
          }
          label = block + " " + Quoted(name);
          this->Array(label + in, type, count, components,
            !this->Is("pedigree_ids") && !this->Is("edge_flags"));
        }
        else if (this->Is("texture_coordinates"))
        {
          int dimension = 0;
          if (!reader->ReadString(name) || !reader->Read(&dimension) ||
            !reader->ReadString(type))
          {
            throw header("a name, a dimension and a type");
          }
          label = block + " " + Quoted(name);
          if (dimension < 1 || dimension > 3)
          {
            throw Unreadable(label + in + " has the dimension " + std::to_string(dimension) +
              ", not 1, 2 or 3");
          }
          this->Array(label + in, type, count, dimension, true);
        }
        else if (this->Is("color_scalars"))
        {
          int components = 0;
          if (!reader->ReadString(name) || !reader->Read(&components))
          {
            throw header("a name and a number of components");
          }
          // Bytes in a binary file, floats in an ASCII one (copied into bytes).
          char bytes[] = "unsigned_char", floats[] = "float";
          label = block + " " + Quoted(name);
          this->Array(label + in, this->Binary() ? bytes : floats, count, components, true);
        }
        else if (this->Is("lookup_table"))
        {
          label = this->LookupTable(block, in);
        }
        else if (this->Is("field"))
        {
          label = "its field data (" + Quoted(this->Given) + in + ")";
          this->Field(label);
        }
        else if (this->Is(pointData ? "cell_data" : "point_data"))
        {
          if (!reader->Read(&count))
          {
            throw Unreadable("its " + Quoted(this->Given) + in + " is not followed by a number of " +
              (pointData ? "cells" : "points"));
          }
          pointData = !pointData;
          switched = true;
        }
        else
        {
          throw Unreadable("its " + section + " holds " + Quoted(this->Given) +
            (this->LastBlock.empty() ? std::string() : " after " + this->LastBlock) +
            ", where an attribute belongs");
        }
        this->LastBlock = label;
      }
      if (!switched)
      {
        return; // the end of the file
      }
    }
  }
};

void CheckLegacyData(const std::string& path, double)
{
  LegacyWalk(path).Run(path);
}

// VTK XML: a binary or appended array starts with a header of sizes (one word: the bytes;
// compressed: blocks, block size, last block size, then each block's compressed size), and
// vtkXMLDataParser allocates what those words say before it reads a byte (a header claiming
// 2^32 blocks asked for 16 GiB). Each word is checked: the data must fit what the extent
// declares uncompressed (`maximum`), and the file compressed.
std::string Base64Decode(const std::string& text, size_t most)
{
  auto value = [](char c) -> int {
    if (c >= 'A' && c <= 'Z')
      return c - 'A';
    if (c >= 'a' && c <= 'z')
      return c - 'a' + 26;
    if (c >= '0' && c <= '9')
      return c - '0' + 52;
    return c == '+' ? 62 : c == '/' ? 63 : -1;
  };
  std::string out;
  unsigned bits = 0;
  int count = 0;
  for (const char c : text)
  {
    const int v = value(c);
    if (v < 0)
    {
      if (c == '=')
        break;
      continue; // whitespace
    }
    bits = (bits << 6) | static_cast<unsigned>(v);
    count += 6;
    if (count >= 8)
    {
      count -= 8;
      out += static_cast<char>((bits >> count) & 0xff);
      if (out.size() >= most)
        break;
    }
  }
  return out;
}

std::string XMLAttribute(const std::string& tag, const std::string& name)
{
  const std::string key = " " + name + "=\"";
  size_t at = tag.find(key);
  if (at == std::string::npos)
  {
    at = tag.find("\t" + name + "=\"");
  }
  if (at == std::string::npos)
  {
    return std::string();
  }
  const size_t start = at + key.size();
  const size_t end = tag.find('"', start);
  return end == std::string::npos ? std::string() : tag.substr(start, end - start);
}

// The header words of one array from `bytes` (little endian, as VTK writes by default; a
// big-endian file is checked the same way with its words swapped). Returns the bytes of data
// the header announces (uncompressed), -1 when `bytes` is too short to hold that word.
double CheckXMLArrayHeader(const std::string& bytes, size_t wordSize, bool compressed,
  bool bigEndian, double fileBytes, double maximum, const std::string& name)
{
  auto word = [&](size_t i, bool& present) -> double {
    present = (i + 1) * wordSize <= bytes.size();
    if (!present)
      return 0.0;
    unsigned long long v = 0;
    for (size_t b = 0; b < wordSize; ++b)
    {
      const unsigned char c = static_cast<unsigned char>(bytes[i * wordSize + (bigEndian ? b : wordSize - 1 - b)]);
      v = (v << 8) | c;
    }
    return static_cast<double>(v);
  };
  bool present = false;
  auto refuse = [&](const std::string& what) {
    throw Unreadable("its array \"" + name.substr(0, 40) + "\" has a binary header " + what);
  };
  if (!compressed)
  {
    const double size = word(0, present);
    if (present && size > std::min(fileBytes, maximum))
    {
      refuse("of " + Bytes(size) + ", more than the file holds or its extent declares");
    }
    return present ? size : -1.0;
  }
  const double blocks = word(0, present);
  if (!present)
    return -1.0;
  const double blockSize = word(1, present);
  const double lastSize = word(2, present);
  const bool sizesPresent = present;
  if (blocks > fileBytes)
  {
    refuse("of " + std::to_string(static_cast<long long>(std::min(blocks, 9e18))) +
      " compressed blocks, more than the file's bytes");
  }
  const double total = blocks > 0 ? (blocks - 1) * blockSize + (lastSize > 0 ? lastSize : blockSize) : 0;
  // A block is decompressed into a buffer of the block size (VTK writes 32 KiB blocks); the
  // whole array must fit what the extent declares.
  const double blockLimit = std::max(maximum, 1024.0 * 1024);
  if (total > maximum)
  {
    refuse("of " + Bytes(total) + " uncompressed, more than its extent declares (" +
      Bytes(maximum) + ")");
  }
  if (blockSize > blockLimit || lastSize > blockLimit)
  {
    refuse("with compressed blocks of " + Bytes(std::max(blockSize, lastSize)) +
      " uncompressed, more than " + Bytes(blockLimit));
  }
  for (size_t i = 0; i < static_cast<size_t>(blocks) && i < 4096; ++i)
  {
    const double compressedSize = word(3 + i, present);
    if (present && compressedSize > fileBytes)
    {
      refuse("with a compressed block of " + Bytes(compressedSize) + ", more than the file's " +
        Bytes(fileBytes));
    }
  }
  return sizesPresent ? total : -1.0;
}

// Bytes per value of an XML array's type, 0 for a type whose size is not fixed (String, Bit).
double XMLTypeBytes(const std::string& type)
{
  if (type == "Int8" || type == "UInt8")
    return 1;
  if (type == "Int16" || type == "UInt16")
    return 2;
  if (type == "Int32" || type == "UInt32" || type == "Float32")
    return 4;
  if (type == "Int64" || type == "UInt64" || type == "Float64")
    return 8;
  return 0;
}

// The values an ASCII array holds: its whitespace-separated words up to the next tag.
double XMLAsciiValues(const std::string& structure, size_t close)
{
  const size_t end = std::min(structure.find('<', close), structure.size());
  double values = 0;
  bool inWord = false;
  for (size_t i = close + 1; i < end; ++i)
  {
    const bool space = std::isspace(static_cast<unsigned char>(structure[i])) != 0;
    values += (!space && !inWord) ? 1 : 0;
    inWord = !space;
  }
  return values;
}

void CheckXMLHeaders(const std::string& path, double declaredBytes)
{
  const double fileBytes = static_cast<double>(vtkHybridSceneFiles::Size(path));
  std::string text;
  {
    std::ifstream in(path, std::ios::binary);
    text.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  }
  const size_t appended = text.find("<AppendedData");
  const std::string structure = text.substr(0, appended);
  const size_t fileTag = structure.find("<VTKFile");
  if (fileTag == std::string::npos)
  {
    return; // CanReadFile() says why
  }
  const std::string vtkFile = structure.substr(fileTag, structure.find('>', fileTag) - fileTag);
  const size_t wordSize = XMLAttribute(vtkFile, "header_type") == "UInt64" ? 8 : 4;
  const bool compressed = !XMLAttribute(vtkFile, "compressor").empty();
  const bool bigEndian = XMLAttribute(vtkFile, "byte_order") == "BigEndian";
  // Where the appended data start: after the '_' that follows <AppendedData ...>.
  size_t data = std::string::npos;
  bool base64 = true;
  if (appended != std::string::npos)
  {
    const size_t close = text.find('>', appended);
    const std::string tag = text.substr(appended, close == std::string::npos ? 0 : close - appended);
    base64 = XMLAttribute(tag, "encoding") != "raw";
    data = close == std::string::npos ? std::string::npos : text.find('_', close);
    data = data == std::string::npos ? data : data + 1;
  }
  const size_t headerBytes = (compressed ? 3 + 4096 : 1) * wordSize;
  for (size_t at = structure.find("<DataArray"); at != std::string::npos;
       at = structure.find("<DataArray", at + 1))
  {
    const size_t close = structure.find('>', at);
    if (close == std::string::npos)
      break;
    const std::string tag = structure.substr(at, close - at);
    const std::string format = XMLAttribute(tag, "format");
    const std::string name = XMLAttribute(tag, "Name");
    // The values its piece needs: the piece's points (or cells) x the array's components.
    double needed = -1.0;
    {
      const size_t piece = structure.rfind("<Piece", at);
      const size_t points = structure.rfind("<PointData", at);
      const size_t cells = structure.rfind("<CellData", at);
      const bool isCells =
        cells != std::string::npos && (points == std::string::npos || cells > points);
      std::vector<std::string> words;
      if (piece != std::string::npos)
      {
        const std::string pieceTag = structure.substr(piece, structure.find('>', piece) - piece);
        words = Words(XMLAttribute(pieceTag, "Extent"));
      }
      long long extent[6] = { 0 };
      bool good = words.size() == 6;
      for (size_t i = 0; good && i < 6; ++i)
      {
        good = IsInteger(words[i], extent[i]);
      }
      long long components = 1;
      const std::string componentsText = XMLAttribute(tag, "NumberOfComponents");
      good = good &&
        (componentsText.empty() || (IsInteger(componentsText, components) && components >= 1));
      for (int i = 0; good && i < 3; ++i)
      {
        good = extent[2 * i + 1] >= extent[2 * i];
      }
      if (good)
      {
        needed = static_cast<double>(components);
        for (int i = 0; i < 3; ++i)
        {
          const double points1 = static_cast<double>(extent[2 * i + 1] - extent[2 * i]) + 1.0;
          needed *= isCells ? std::max(1.0, points1 - 1.0) : points1;
        }
      }
    }
    const double valueBytes = XMLTypeBytes(XMLAttribute(tag, "type"));
    // vtkXMLStructuredDataReader (VTK 9.1) leaks two array iterators, and the arrays they hold,
    // when an array of a piece smaller than the extent it reads holds fewer values than the
    // piece needs (found by the fuzzer): such an array is refused here, as it could not be read.
    auto requireValues = [&](double have, const char* unit, double perValue) {
      if (needed >= 0.0 && perValue > 0.0 && have >= 0.0 && have < needed * perValue)
      {
        std::ostringstream message;
        message.precision(15);
        message << "its array \"" << name.substr(0, 40) << "\" holds " << have << " " << unit
                << ", fewer than the " << needed * perValue << " its piece's extent needs";
        throw Unreadable(message.str());
      }
    };
    if (format == "ascii" && tag.back() != '/')
    {
      requireValues(XMLAsciiValues(structure, close), "values", valueBytes > 0.0 ? 1.0 : 0.0);
      continue;
    }
    std::string header;
    if (format == "binary" && tag.back() != '/')
    {
      const size_t end = structure.find('<', close);
      header = Base64Decode(structure.substr(close + 1,
        std::min(end == std::string::npos ? structure.size() : end, close + 1 + 4 * headerBytes) - close - 1),
        headerBytes);
    }
    else if (format == "appended" && data != std::string::npos)
    {
      long long offset = 0;
      if (!IsInteger(XMLAttribute(tag, "offset"), offset) || offset < 0)
      {
        throw Unreadable("its array \"" + name.substr(0, 40) + "\" has a bad appended offset");
      }
      if (static_cast<double>(offset) > fileBytes)
      {
        throw Unreadable("its array \"" + name.substr(0, 40) + "\" has an appended offset past the "
                         "end of the file");
      }
      const std::string bytes = text.substr(data + static_cast<size_t>(offset), 4 * headerBytes);
      header = base64 ? Base64Decode(bytes, headerBytes) : bytes;
    }
    else
    {
      continue;
    }
    requireValues(CheckXMLArrayHeader(header, wordSize, compressed, bigEndian, fileBytes,
                    declaredBytes, name), "bytes", valueBytes);
  }
}

// Half of what this process may allocate; `reason` says which bound it is.
double MemoryBound(std::string& reason)
{
  const long pages = ::sysconf(_SC_PHYS_PAGES);
  const long pageSize = ::sysconf(_SC_PAGE_SIZE);
  double memory = (pages > 0 && pageSize > 0) ? static_cast<double>(pages) * pageSize
                                              : 4.0 * 1024 * 1024 * 1024;
  reason = "half of this machine's memory";
  for (int resource : { RLIMIT_AS, RLIMIT_DATA })
  {
    struct rlimit limit;
    if (::getrlimit(resource, &limit) == 0 && limit.rlim_cur != RLIM_INFINITY &&
      static_cast<double>(limit.rlim_cur) < memory)
    {
      memory = static_cast<double>(limit.rlim_cur);
      reason = "half of this process's memory limit";
    }
  }
  return 0.5 * memory;
}

// Bytes per voxel of the arrays an information vector (POINT_DATA_VECTOR, CELL_DATA_VECTOR)
// announces.
double ArrayBytes(vtkInformationVector* arrays)
{
  double bytes = 0.0;
  for (int i = 0; arrays && i < arrays->GetNumberOfInformationObjects(); ++i)
  {
    vtkInformation* array = arrays->GetInformationObject(i);
    const int type = array->Has(vtkDataObject::FIELD_ARRAY_TYPE())
      ? array->Get(vtkDataObject::FIELD_ARRAY_TYPE())
      : VTK_DOUBLE;
    const int components = array->Has(vtkDataObject::FIELD_NUMBER_OF_COMPONENTS())
      ? array->Get(vtkDataObject::FIELD_NUMBER_OF_COMPONENTS())
      : 1;
    const int size = vtkAbstractArray::GetDataTypeSize(type);
    bytes += static_cast<double>(std::max(components, 1)) * (size > 0 ? size : 8);
  }
  return bytes;
}

// The size the reader's information pass announces (extent x arrays), against the limit:
// Unreadable before the reader allocates anything. Returns that size (-1: not announced).
double CheckDeclaredSize(vtkAlgorithm* reader, vtkTypeInt64 maximum, bool defaultMaximum)
{
  vtkInformation* info = reader->GetOutputInformation(0);
  if (!info || !info->Has(vtkStreamingDemandDrivenPipeline::WHOLE_EXTENT()))
  {
    return -1.0;
  }
  int extent[6];
  info->Get(vtkStreamingDemandDrivenPipeline::WHOLE_EXTENT(), extent);
  double dims[3];
  double voxels = 1.0, cells = 1.0;
  for (int i = 0; i < 3; ++i)
  {
    dims[i] = std::max(0.0, static_cast<double>(extent[2 * i + 1]) - extent[2 * i] + 1.0);
    voxels *= dims[i];
    cells *= std::max(1.0, dims[i] - 1.0);
  }
  double perVoxel = ArrayBytes(info->Get(vtkDataObject::POINT_DATA_VECTOR()));
  if (perVoxel == 0.0)
  {
    const int size = vtkAbstractArray::GetDataTypeSize(vtkImageData::GetScalarType(info));
    perVoxel = std::max(1, vtkImageData::GetNumberOfScalarComponents(info)) * (size > 0 ? size : 8);
  }
  const double perCell = ArrayBytes(info->Get(vtkDataObject::CELL_DATA_VECTOR()));
  const double bytes = voxels * perVoxel + (voxels > 0.0 ? cells * perCell : 0.0);
  if (bytes <= static_cast<double>(maximum))
  {
    // Within the limit, the memory must still be there: VTK's image readers corrupt the heap
    // when their allocation fails (a double free after "Unable to allocate"), so the
    // allocation is tried here first (address space only: the pages are never touched).
    void* probe = bytes > 0.0 ? std::malloc(static_cast<size_t>(bytes)) : nullptr;
    if (bytes > 0.0 && !probe)
    {
      throw Unreadable("not enough memory to read it: its arrays need " + Bytes(bytes));
    }
    std::free(probe);
    return bytes;
  }
  std::string reason = "MaximumVolumeBytes";
  if (defaultMaximum)
  {
    MemoryBound(reason);
  }
  std::ostringstream message;
  message.precision(15);
  message << "its " << dims[0] << " x " << dims[1] << " x " << dims[2] << " voxels of "
          << perVoxel << (perVoxel == 1.0 ? " byte" : " bytes")
          << (perCell > 0.0 ? " (and cell arrays)" : "") << " need " << Bytes(bytes)
          << ", more than the volume size limit of " << Bytes(static_cast<double>(maximum))
          << " (" << reason << ")";
  throw Unreadable(message.str());
}

struct VolumeFormat
{
  const char* Name;
  std::vector<const char*> Suffixes; // lower case; none: a folder
  vtkSmartPointer<vtkAlgorithm> (*Open)(const std::string&, vtkHybridVolumeReaderErrors*);
  void (*Rescale)(vtkAlgorithm*, double&, double&); // nullptr: the format has no rescaling
  void (*CheckHeader)(const std::string&); // Unreadable before the reader opens the file
  // Unreadable before the reader reads the data, after the size limit (the bytes the extent
  // declares, or the limit when it declares none).
  void (*CheckData)(const std::string&, double);
  bool IsSeries; // DICOM: errors read "not a readable DICOM series (...)"; std::cerr is ignored
};

const std::vector<VolumeFormat>& Formats()
{
  static const std::vector<VolumeFormat> formats = {
    { "VTK XML image data", { ".vti" }, OpenXMLImage, nullptr, nullptr, CheckXMLHeaders, false },
    { "MetaImage", { ".mhd", ".mha" }, OpenMetaImage, nullptr, CheckMetaImageHeader, nullptr, false },
    { "NIfTI", { ".nii", ".nii.gz" }, OpenNIfTI, NIfTIRescale, CheckNIfTIHeader, nullptr, false },
    { "NRRD", { ".nrrd", ".nhdr" }, OpenNrrd, nullptr, CheckNrrdHeader, nullptr, false },
    { "legacy VTK structured points", { ".vtk" }, OpenStructuredPoints, nullptr, nullptr, CheckLegacyData, false },
    { "DICOM series", {}, OpenDICOMSeries, DICOMRescale, nullptr, nullptr, true },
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
// The reader's errors so far, and what its library printed, as Unreadable.
void ThrowIfReaderFailed(const VolumeFormat& format, vtkHybridVolumeReaderErrors* errors,
  const ScopedCerrCapture& cerrText)
{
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
}

vtkSmartPointer<vtkImageData> ReadFormat(const VolumeFormat& format, const std::string& path,
  vtkTypeInt64 maximumBytes, double& slope, double& intercept)
{
  if (format.CheckHeader)
  {
    format.CheckHeader(path);
  }
  ScopedCerrCapture cerrText;
  vtkNew<vtkHybridVolumeReaderErrors> errors;
  vtkSmartPointer<vtkAlgorithm> reader = format.Open(path, errors);

  errors->Observe(reader->GetExecutive());
  // The header first (no voxel is allocated): the size it declares must fit the limit.
  reader->UpdateInformation();
  ThrowIfReaderFailed(format, errors, cerrText);
  const double declared = CheckDeclaredSize(
    reader, maximumBytes, maximumBytes == vtkHybridVolumeReader::GetDefaultMaximumVolumeBytes());
  if (format.CheckData)
  {
    // XML: the arrays' own headers, at most what the extent declares; legacy: the blocks' counts.
    format.CheckData(path, declared >= 0.0 ? declared : static_cast<double>(maximumBytes));
  }
  try
  {
    reader->Update();
  }
  catch (const std::bad_alloc&)
  {
    throw Unreadable("out of memory while reading it (the volume size limit is " +
      Bytes(static_cast<double>(maximumBytes)) + ")");
  }
  ThrowIfReaderFailed(format, errors, cerrText);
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
  , MaximumVolumeBytes(vtkHybridVolumeReader::GetDefaultMaximumVolumeBytes())
{
}

//------------------------------------------------------------------------------
vtkHybridVolumeReader::~vtkHybridVolumeReader()
{
  this->SetFileName(nullptr);
}

//------------------------------------------------------------------------------
vtkTypeInt64 vtkHybridVolumeReader::GetDefaultMaximumVolumeBytes()
{
  std::string reason;
  return static_cast<vtkTypeInt64>(MemoryBound(reason));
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
  if (given.empty())
  {
    return fail("no volume file given");
  }
  // What the path is, from stat() alone: a device or a FIFO is never opened.
  std::string kind;
  const vtkHybridSceneFiles::Kind what = vtkHybridSceneFiles::Classify(given, kind);
  if (what == vtkHybridSceneFiles::Kind::Missing)
  {
    return fail("volume file not found: " + path);
  }
  if (what == vtkHybridSceneFiles::Kind::Other)
  {
    return fail("cannot read volume " + path + ": not a regular file (" + kind + ")");
  }
  const VolumeFormat* format = FindFormat(path, what == vtkHybridSceneFiles::Kind::Folder);
  if (!format)
  {
    return fail("unsupported volume format: " + path + " (" +
      vtkHybridVolumeReader::GetSupportedFormats() + ")");
  }
  this->FormatName = format->Name;
  try
  {
    this->Output = ReadFormat(
      *format, path, this->MaximumVolumeBytes, this->RescaleSlope, this->RescaleIntercept);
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
  os << indent << "MaximumVolumeBytes: " << this->MaximumVolumeBytes << "\n";
  os << indent << "ErrorMessage: " << this->ErrorMessage << "\n";
}
