#include "vtkOIIOImageReader.h"

#include "vtkDataObject.h"
#include "vtkErrorCode.h"
#include "vtkFloatArray.h"
#include "vtkImageData.h"
#include "vtkInformation.h"
#include "vtkInformationVector.h"
#include "vtkNew.h"
#include "vtkObjectFactory.h"
#include "vtkOIIOImageUtilities.h"
#include "vtkPointData.h"
#include "vtkStreamingDemandDrivenPipeline.h"

#include <OpenImageIO/imageio.h>

#include <filesystem>
#include <sstream>
#include <utility>
#include <vector>

vtkStandardNewMacro(vtkOIIOImageReader);

//------------------------------------------------------------------------------
class vtkOIIOImageReader::vtkInternals
{
public:
  std::vector<std::pair<std::string, std::string>> Attributes;
  std::vector<std::string> ChannelNames;
  std::string FormatName;
  std::string FileDataType;

  void Clear()
  {
    this->Attributes.clear();
    this->ChannelNames.clear();
    this->FormatName.clear();
    this->FileDataType.clear();
  }

  const std::string* Find(const std::string& name) const
  {
    for (const auto& attribute : this->Attributes)
    {
      if (attribute.first == name)
      {
        return &attribute.second;
      }
    }
    return nullptr;
  }
};

namespace
{
std::string CleanError(std::string message)
{
  while (!message.empty() && (message.back() == '\n' || message.back() == ' '))
  {
    message.pop_back();
  }
  return message;
}

// Opens a file without premultiplying colour by alpha.
std::unique_ptr<OIIO::ImageInput> OpenInput(const std::string& fileName, std::string& error)
{
  OIIO::ImageSpec config;
  config.attribute("oiio:UnassociatedAlpha", 1);
  auto input = OIIO::ImageInput::open(fileName, &config);
  if (!input)
  {
    error = CleanError(OIIO::geterror());
    if (error.empty())
    {
      error = "OpenImageIO cannot open it";
    }
  }
  return input;
}
}

//------------------------------------------------------------------------------
vtkOIIOImageReader::vtkOIIOImageReader()
  : Internals(new vtkInternals)
{
  this->SetNumberOfInputPorts(0);
  this->SetNumberOfOutputPorts(1);
}

//------------------------------------------------------------------------------
vtkOIIOImageReader::~vtkOIIOImageReader()
{
  this->SetFileName(nullptr);
}

//------------------------------------------------------------------------------
bool vtkOIIOImageReader::CanReadFile(const char* fileName)
{
  if (!fileName || !*fileName || !std::filesystem::is_regular_file(fileName))
  {
    return false;
  }
  std::string error;
  auto input = OpenInput(fileName, error);
  return input != nullptr;
}

//------------------------------------------------------------------------------
std::string vtkOIIOImageReader::GetChannelName(int channel) const
{
  const auto& names = this->Internals->ChannelNames;
  return channel >= 0 && channel < static_cast<int>(names.size()) ? names[channel]
                                                                   : std::string();
}

//------------------------------------------------------------------------------
std::string vtkOIIOImageReader::GetFormatName() const
{
  return this->Internals->FormatName;
}

//------------------------------------------------------------------------------
std::string vtkOIIOImageReader::GetFileDataType() const
{
  return this->Internals->FileDataType;
}

//------------------------------------------------------------------------------
int vtkOIIOImageReader::GetNumberOfAttributes() const
{
  return static_cast<int>(this->Internals->Attributes.size());
}

//------------------------------------------------------------------------------
std::string vtkOIIOImageReader::GetAttributeName(int i) const
{
  const auto& list = this->Internals->Attributes;
  return i >= 0 && i < static_cast<int>(list.size()) ? list[i].first : std::string();
}

//------------------------------------------------------------------------------
std::string vtkOIIOImageReader::GetAttribute(const char* name) const
{
  const std::string* value = name ? this->Internals->Find(name) : nullptr;
  return value ? *value : std::string();
}

//------------------------------------------------------------------------------
bool vtkOIIOImageReader::HasAttribute(const char* name) const
{
  return name && this->Internals->Find(name) != nullptr;
}

//------------------------------------------------------------------------------
void vtkOIIOImageReader::Fail(const std::string& message, unsigned long errorCode)
{
  this->ErrorMessage = message;
  this->SetErrorCode(errorCode);
  vtkErrorMacro(<< message);
}

//------------------------------------------------------------------------------
bool vtkOIIOImageReader::ReadHeader()
{
  this->ErrorMessage.clear();
  this->SetErrorCode(vtkErrorCode::NoError);
  this->Internals->Clear();
  this->Width = this->Height = this->NumberOfChannels = 0;

  if (!this->FileName || !*this->FileName)
  {
    this->Fail("no file name set", vtkErrorCode::NoFileNameError);
    return false;
  }
  const std::string fileName = this->FileName;
  std::error_code ec;
  if (!std::filesystem::exists(fileName, ec))
  {
    this->Fail("cannot read '" + fileName + "': the file does not exist",
      vtkErrorCode::FileNotFoundError);
    return false;
  }
  if (!std::filesystem::is_regular_file(fileName, ec))
  {
    this->Fail("cannot read '" + fileName + "': not a regular file",
      vtkErrorCode::CannotOpenFileError);
    return false;
  }
  std::string error;
  auto input = OpenInput(fileName, error);
  if (!input)
  {
    this->Fail("cannot read '" + fileName + "': " + error, vtkErrorCode::UnrecognizedFileTypeError);
    return false;
  }
  const OIIO::ImageSpec& spec = input->spec();
  if (spec.width <= 0 || spec.height <= 0 || spec.nchannels <= 0 || spec.depth > 1)
  {
    this->Fail("cannot read '" + fileName + "': not a 2D image (" + std::to_string(spec.width) +
        "x" + std::to_string(spec.height) + "x" + std::to_string(spec.depth) + ", " +
        std::to_string(spec.nchannels) + " channels)",
      vtkErrorCode::FileFormatError);
    return false;
  }
  this->Width = spec.width;
  this->Height = spec.height;
  this->NumberOfChannels = spec.nchannels;
  this->Internals->FormatName = input->format_name();
  this->Internals->FileDataType = spec.format.c_str();
  for (const auto& name : spec.channelnames)
  {
    this->Internals->ChannelNames.push_back(name);
  }
  std::string packed;
  for (const auto& param : spec.extra_attribs)
  {
    const std::string name = param.name().string();
    const std::string value = param.get_string();
    this->Internals->Attributes.emplace_back(name, value);
    if (name == "ImageDescription")
    {
      packed = value;
    }
  }
  // Unpack the description vtkOIIOImageWriter writes for formats without arbitrary metadata.
  const std::string header = hybridvr_oiio::PackedMetadataHeader;
  if (packed.compare(0, header.size(), header) == 0)
  {
    std::istringstream lines(packed.substr(header.size()));
    std::string line;
    while (std::getline(lines, line))
    {
      const size_t eq = line.find('=');
      if (eq == std::string::npos || eq == 0)
      {
        continue;
      }
      const std::string name = line.substr(0, eq);
      if (!this->Internals->Find(name))
      {
        this->Internals->Attributes.emplace_back(
          name, hybridvr_oiio::UnescapeMetadataValue(line.substr(eq + 1)));
      }
    }
  }
  input->close();
  return true;
}

//------------------------------------------------------------------------------
int vtkOIIOImageReader::RequestInformation(
  vtkInformation*, vtkInformationVector**, vtkInformationVector* outputVector)
{
  vtkInformation* outInfo = outputVector->GetInformationObject(0);
  int extent[6] = { 0, -1, 0, -1, 0, 0 };
  int channels = 1;
  if (this->ReadHeader())
  {
    extent[1] = this->Width - 1;
    extent[3] = this->Height - 1;
    channels = this->NumberOfChannels;
  }
  outInfo->Set(vtkStreamingDemandDrivenPipeline::WHOLE_EXTENT(), extent, 6);
  double spacing[3] = { 1.0, 1.0, 1.0 };
  double origin[3] = { 0.0, 0.0, 0.0 };
  outInfo->Set(vtkDataObject::SPACING(), spacing, 3);
  outInfo->Set(vtkDataObject::ORIGIN(), origin, 3);
  vtkDataObject::SetPointDataActiveScalarInfo(outInfo, VTK_FLOAT, channels);
  // Errors were reported; returning 1 avoids a second, unreadable message from the executive.
  return 1;
}

//------------------------------------------------------------------------------
int vtkOIIOImageReader::RequestData(
  vtkInformation*, vtkInformationVector**, vtkInformationVector* outputVector)
{
  vtkImageData* output = vtkImageData::GetData(outputVector, 0);
  if (!output)
  {
    return 0;
  }
  output->Initialize();
  if (!this->ErrorMessage.empty() || this->Width <= 0)
  {
    return 1;
  }
  const std::string fileName = this->FileName;
  std::string error;
  auto input = OpenInput(fileName, error);
  if (!input)
  {
    this->Fail("cannot read '" + fileName + "': " + error, vtkErrorCode::CannotOpenFileError);
    return 1;
  }
  const OIIO::ImageSpec& spec = input->spec();
  if (spec.width != this->Width || spec.height != this->Height ||
    spec.nchannels != this->NumberOfChannels)
  {
    this->Fail("cannot read '" + fileName + "': the file changed while it was being read",
      vtkErrorCode::FileFormatError);
    return 1;
  }
  const int w = this->Width;
  const int h = this->Height;
  const int nc = this->NumberOfChannels;
  const size_t rowSamples = static_cast<size_t>(w) * nc;
  std::vector<float> top(rowSamples * h);
  if (!input->read_image(0, 0, 0, nc, OIIO::TypeDesc::FLOAT, top.data()))
  {
    this->Fail("cannot read '" + fileName + "': " + CleanError(input->geterror()),
      vtkErrorCode::PrematureEndOfFileError);
    return 1;
  }
  input->close();

  output->SetExtent(0, w - 1, 0, h - 1, 0, 0);
  output->SetSpacing(1.0, 1.0, 1.0);
  output->SetOrigin(0.0, 0.0, 0.0);
  vtkNew<vtkFloatArray> pixels;
  pixels->SetName("Pixels");
  pixels->SetNumberOfComponents(nc);
  pixels->SetNumberOfTuples(static_cast<vtkIdType>(w) * h);
  float* dst = pixels->GetPointer(0);
  for (int y = 0; y < h; ++y)
  {
    // File row y (from the top) is VTK row h-1-y (from the bottom).
    std::copy_n(top.data() + static_cast<size_t>(y) * rowSamples, rowSamples,
      dst + static_cast<size_t>(h - 1 - y) * rowSamples);
  }
  output->GetPointData()->SetScalars(pixels);
  return 1;
}

//------------------------------------------------------------------------------
void vtkOIIOImageReader::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "FileName: " << (this->FileName ? this->FileName : "(none)") << "\n";
  os << indent << "ErrorMessage: " << this->ErrorMessage << "\n";
  os << indent << "Width: " << this->Width << "\n";
  os << indent << "Height: " << this->Height << "\n";
  os << indent << "NumberOfChannels: " << this->NumberOfChannels << "\n";
  os << indent << "FormatName: " << this->Internals->FormatName << "\n";
  os << indent << "FileDataType: " << this->Internals->FileDataType << "\n";
  os << indent << "Attributes: " << this->Internals->Attributes.size() << "\n";
  for (const auto& attribute : this->Internals->Attributes)
  {
    os << indent.GetNextIndent() << attribute.first << " = " << attribute.second << "\n";
  }
}
