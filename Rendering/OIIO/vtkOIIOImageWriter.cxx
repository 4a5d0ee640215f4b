#include "vtkOIIOImageWriter.h"

#include "vtkImageData.h"
#include "vtkInformation.h"
#include "vtkInformationVector.h"
#include "vtkObjectFactory.h"
#include "vtkOIIOImageUtilities.h"
#include "vtkStreamingDemandDrivenPipeline.h"

#include <OpenImageIO/imageio.h>

#include <atomic>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <system_error>
#include <vector>

#include <fcntl.h>  // open
#include <unistd.h> // getpid, close

namespace fs = std::filesystem;

vtkStandardNewMacro(vtkOIIOImageWriter);

//------------------------------------------------------------------------------
class vtkOIIOImageWriter::vtkInternals
{
public:
  enum class Kind
  {
    String,
    Int,
    Double
  };
  struct Attribute
  {
    std::string Name;
    Kind Type = Kind::String;
    std::string Text;
    int IntValue = 0;
    double DoubleValue = 0.0;

    std::string AsText() const
    {
      switch (this->Type)
      {
        case Kind::Int:
          return std::to_string(this->IntValue);
        case Kind::Double:
          return hybridvr_oiio::FormatDouble(this->DoubleValue);
        default:
          return this->Text;
      }
    }
  };
  std::vector<Attribute> Attributes;

  Attribute* Find(const std::string& name)
  {
    for (auto& attribute : this->Attributes)
    {
      if (attribute.Name == name)
      {
        return &attribute;
      }
    }
    return nullptr;
  }

  Attribute& FindOrAdd(const std::string& name)
  {
    if (Attribute* found = this->Find(name))
    {
      return *found;
    }
    this->Attributes.emplace_back();
    this->Attributes.back().Name = name;
    return this->Attributes.back();
  }
};

namespace
{
// Removes a file when it goes out of scope unless released.
class TemporaryFile
{
public:
  explicit TemporaryFile(fs::path path)
    : Path(std::move(path))
  {
  }
  ~TemporaryFile()
  {
    if (!this->Path.empty())
    {
      std::error_code ec;
      fs::remove(this->Path, ec);
    }
  }
  void Release() { this->Path.clear(); }
  const fs::path& Get() const { return this->Path; }

private:
  fs::path Path;
};

std::atomic<unsigned> TemporaryCounter{ 0 };

// Formats that keep floating point samples get float32 in Automatic mode.
bool KeepsFloat(const std::string& formatName)
{
  return formatName == "openexr" || formatName == "tiff" || formatName == "hdr" ||
    formatName == "fits";
}

std::string OIIOError(OIIO::ImageOutput* output)
{
  std::string message = output ? output->geterror() : std::string();
  if (message.empty())
  {
    message = OIIO::geterror();
  }
  while (!message.empty() && (message.back() == '\n' || message.back() == ' '))
  {
    message.pop_back();
  }
  return message.empty() ? std::string("unknown OpenImageIO error") : message;
}
}

//------------------------------------------------------------------------------
vtkOIIOImageWriter::vtkOIIOImageWriter()
  : Internals(new vtkInternals)
{
  this->SetNumberOfInputPorts(1);
  this->SetNumberOfOutputPorts(0);
}

//------------------------------------------------------------------------------
vtkOIIOImageWriter::~vtkOIIOImageWriter()
{
  this->SetFileName(nullptr);
}

//------------------------------------------------------------------------------
void vtkOIIOImageWriter::SetAttribute(const char* name, const char* value)
{
  if (!name || !*name)
  {
    vtkErrorMacro("SetAttribute: the attribute name is empty");
    return;
  }
  if (!value)
  {
    this->RemoveAttribute(name);
    return;
  }
  auto& attribute = this->Internals->FindOrAdd(name);
  attribute.Type = vtkInternals::Kind::String;
  attribute.Text = value;
  this->Modified();
}

//------------------------------------------------------------------------------
void vtkOIIOImageWriter::SetAttribute(const char* name, int value)
{
  if (!name || !*name)
  {
    vtkErrorMacro("SetAttribute: the attribute name is empty");
    return;
  }
  auto& attribute = this->Internals->FindOrAdd(name);
  attribute.Type = vtkInternals::Kind::Int;
  attribute.IntValue = value;
  this->Modified();
}

//------------------------------------------------------------------------------
void vtkOIIOImageWriter::SetAttribute(const char* name, double value)
{
  if (!name || !*name)
  {
    vtkErrorMacro("SetAttribute: the attribute name is empty");
    return;
  }
  auto& attribute = this->Internals->FindOrAdd(name);
  attribute.Type = vtkInternals::Kind::Double;
  attribute.DoubleValue = value;
  this->Modified();
}

//------------------------------------------------------------------------------
void vtkOIIOImageWriter::RemoveAttribute(const char* name)
{
  if (!name)
  {
    return;
  }
  auto& list = this->Internals->Attributes;
  for (auto it = list.begin(); it != list.end(); ++it)
  {
    if (it->Name == name)
    {
      list.erase(it);
      this->Modified();
      return;
    }
  }
}

//------------------------------------------------------------------------------
void vtkOIIOImageWriter::RemoveAllAttributes()
{
  if (!this->Internals->Attributes.empty())
  {
    this->Internals->Attributes.clear();
    this->Modified();
  }
}

//------------------------------------------------------------------------------
int vtkOIIOImageWriter::GetNumberOfAttributes() const
{
  return static_cast<int>(this->Internals->Attributes.size());
}

//------------------------------------------------------------------------------
std::string vtkOIIOImageWriter::GetAttributeName(int i) const
{
  if (i < 0 || i >= this->GetNumberOfAttributes())
  {
    return std::string();
  }
  return this->Internals->Attributes[i].Name;
}

//------------------------------------------------------------------------------
std::string vtkOIIOImageWriter::GetAttributeValue(const char* name) const
{
  if (!name)
  {
    return std::string();
  }
  const auto* found = this->Internals->Find(name);
  return found ? found->AsText() : std::string();
}

//------------------------------------------------------------------------------
bool vtkOIIOImageWriter::CanWriteFile(const char* fileName)
{
  return fileName && *fileName && hybridvr_oiio::HasWritableExtension(fileName);
}

//------------------------------------------------------------------------------
int vtkOIIOImageWriter::FillInputPortInformation(int port, vtkInformation* info)
{
  if (port == 0)
  {
    info->Set(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkImageData");
    return 1;
  }
  return 0;
}

//------------------------------------------------------------------------------
int vtkOIIOImageWriter::RequestInformation(
  vtkInformation*, vtkInformationVector**, vtkInformationVector*)
{
  return 1;
}

//------------------------------------------------------------------------------
int vtkOIIOImageWriter::RequestUpdateExtent(
  vtkInformation*, vtkInformationVector** inputVector, vtkInformationVector*)
{
  // Always ask for the whole image.
  vtkInformation* inInfo = inputVector[0]->GetInformationObject(0);
  if (inInfo && inInfo->Has(vtkStreamingDemandDrivenPipeline::WHOLE_EXTENT()))
  {
    inInfo->Set(vtkStreamingDemandDrivenPipeline::UPDATE_EXTENT(),
      inInfo->Get(vtkStreamingDemandDrivenPipeline::WHOLE_EXTENT()), 6);
  }
  return 1;
}

//------------------------------------------------------------------------------
int vtkOIIOImageWriter::RequestData(
  vtkInformation*, vtkInformationVector** inputVector, vtkInformationVector*)
{
  this->Executed = true;
  vtkImageData* input = vtkImageData::GetData(inputVector[0], 0);
  this->Succeeded = this->WriteImage(input);
  // Errors are reported by WriteImage; returning 1 keeps the executive from adding a
  // second, less readable message.
  return 1;
}

//------------------------------------------------------------------------------
int vtkOIIOImageWriter::Write()
{
  this->ErrorMessage.clear();
  this->Executed = false;
  this->Succeeded = false;
  if (!this->FileName || !*this->FileName)
  {
    return this->Fail("no file name set");
  }
  if (this->GetNumberOfInputConnections(0) < 1)
  {
    return this->Fail(std::string("cannot write '") + this->FileName + "': no input connected");
  }
  // Always write, even when nothing changed.
  this->Modified();
  this->UpdateWholeExtent();
  if (!this->Executed)
  {
    if (this->ErrorMessage.empty())
    {
      this->Fail(std::string("cannot write '") + this->FileName +
        "': the input pipeline did not produce an image");
    }
    return 0;
  }
  return this->Succeeded ? 1 : 0;
}

//------------------------------------------------------------------------------
bool vtkOIIOImageWriter::Fail(const std::string& message)
{
  this->ErrorMessage = message;
  vtkErrorMacro(<< message);
  return false;
}

//------------------------------------------------------------------------------
bool vtkOIIOImageWriter::WriteImage(vtkImageData* input)
{
  const std::string fileName = this->FileName ? this->FileName : "";
  const std::string prefix = "cannot write '" + fileName + "': ";

  // 1. The input.
  hybridvr_oiio::FloatImage image;
  std::string error;
  if (!hybridvr_oiio::ToFloatImage(input, image, error))
  {
    return this->Fail(prefix + error);
  }

  // 2. The format, from the extension.
  const std::string extension = hybridvr_oiio::LowerExtension(fileName);
  if (extension.empty())
  {
    return this->Fail(prefix + "the file name has no extension to choose a format from");
  }
  auto output = OIIO::ImageOutput::create(fileName);
  if (!output)
  {
    (void)OIIO::geterror();
    return this->Fail(prefix + "no OpenImageIO plugin writes '" + extension + "' files");
  }
  const std::string formatName = output->format_name();

  // 3. The directory.
  const fs::path target(fileName);
  fs::path directory = target.parent_path();
  if (directory.empty())
  {
    directory = ".";
  }
  std::error_code ec;
  if (!fs::is_directory(directory, ec))
  {
    return this->Fail(prefix + "the directory '" + directory.string() + "' does not exist");
  }
  if (fs::is_directory(target, ec))
  {
    return this->Fail(prefix + "a directory of that name exists");
  }

  // 4. The pixel type.
  OIIO::TypeDesc fileType = OIIO::TypeDesc::UINT8;
  switch (this->PixelType)
  {
    case UInt8:
      fileType = OIIO::TypeDesc::UINT8;
      break;
    case UInt16:
      fileType = OIIO::TypeDesc::UINT16;
      break;
    case Float32:
      fileType = OIIO::TypeDesc::FLOAT;
      break;
    default:
      fileType = KeepsFloat(formatName) ? OIIO::TypeDesc::FLOAT : OIIO::TypeDesc::UINT8;
  }

  // 5. The specification: size, channels, metadata.
  const int w = image.Width;
  const int h = image.Height;
  const int nc = image.Channels;
  OIIO::ImageSpec spec(w, h, nc, fileType);
  spec.channelnames.clear();
  switch (nc)
  {
    case 1:
      spec.channelnames = { "Y" };
      spec.alpha_channel = -1;
      break;
    case 2:
      spec.channelnames = { "Y", "A" };
      spec.alpha_channel = 1;
      break;
    case 3:
      spec.channelnames = { "R", "G", "B" };
      spec.alpha_channel = -1;
      break;
    default:
      spec.channelnames = { "R", "G", "B", "A" };
      spec.alpha_channel = 3;
  }
  if (spec.alpha_channel >= 0)
  {
    // Write alpha and colour as they are (no division of colour by alpha for PNG).
    spec.attribute("oiio:UnassociatedAlpha", 1);
  }
  spec.attribute("Software", "hybridvr");
  const bool typedMetadata = output->supports("arbitrary_metadata") != 0;
  bool callerDescription = false;
  std::string packed = hybridvr_oiio::PackedMetadataHeader;
  for (const auto& attribute : this->Internals->Attributes)
  {
    if (attribute.Name == "ImageDescription")
    {
      callerDescription = true;
    }
    packed += "\n" + attribute.Name + "=" + hybridvr_oiio::EscapeMetadataValue(attribute.AsText());
    if (typedMetadata && attribute.Type == vtkInternals::Kind::Int)
    {
      spec.attribute(attribute.Name, attribute.IntValue);
    }
    else if (typedMetadata && attribute.Type == vtkInternals::Kind::Double)
    {
      spec.attribute(attribute.Name, OIIO::TypeDesc::DOUBLE, &attribute.DoubleValue);
    }
    else
    {
      spec.attribute(attribute.Name, attribute.AsText());
    }
  }
  if (!typedMetadata && !callerDescription && !this->Internals->Attributes.empty())
  {
    spec.attribute("ImageDescription", packed);
  }

  // 6. The pixels, flipped so that row 0 of the file is the top of the view.
  const size_t rowSamples = static_cast<size_t>(w) * nc;
  const size_t count = rowSamples * h;
  // OpenImageIO 2.4's HEIF writer copies each scanline with the length of its own padded plane
  // row, which can be longer than the scanline: on the last row it reads past the end of the
  // buffer it was given (AddressSanitizer: heap-buffer-overflow in HeifOutput::write_scanline,
  // a 40-pixel RGBA8 image read 96 bytes beyond). Spare memory after the last row keeps those
  // reads inside the buffer; they only fill the plane's padding.
  const size_t slack = formatName == "heif" ? rowSamples + 4096 : 0;
  std::vector<float> floatPixels;
  std::vector<unsigned char> bytePixels;
  std::vector<unsigned short> shortPixels;
  const void* pixels = nullptr;
  OIIO::TypeDesc memoryType = OIIO::TypeDesc::FLOAT;
  auto quantize = [](float v, double maxValue) -> double {
    if (!(v > 0.0f)) // also NaN
    {
      return 0.0;
    }
    if (v >= 1.0f)
    {
      return maxValue;
    }
    return std::floor(static_cast<double>(v) * maxValue + 0.5);
  };
  if (fileType == OIIO::TypeDesc::UINT8)
  {
    bytePixels.resize(count + slack);
    for (int y = 0; y < h; ++y)
    {
      const float* src = image.Pixels.data() + static_cast<size_t>(h - 1 - y) * rowSamples;
      unsigned char* dst = bytePixels.data() + static_cast<size_t>(y) * rowSamples;
      for (size_t i = 0; i < rowSamples; ++i)
      {
        dst[i] = static_cast<unsigned char>(quantize(src[i], 255.0));
      }
    }
    pixels = bytePixels.data();
    memoryType = OIIO::TypeDesc::UINT8;
  }
  else if (fileType == OIIO::TypeDesc::UINT16)
  {
    shortPixels.resize(count + slack);
    for (int y = 0; y < h; ++y)
    {
      const float* src = image.Pixels.data() + static_cast<size_t>(h - 1 - y) * rowSamples;
      unsigned short* dst = shortPixels.data() + static_cast<size_t>(y) * rowSamples;
      for (size_t i = 0; i < rowSamples; ++i)
      {
        dst[i] = static_cast<unsigned short>(quantize(src[i], 65535.0));
      }
    }
    pixels = shortPixels.data();
    memoryType = OIIO::TypeDesc::UINT16;
  }
  else
  {
    floatPixels.resize(count + slack);
    for (int y = 0; y < h; ++y)
    {
      std::copy_n(image.Pixels.data() + static_cast<size_t>(h - 1 - y) * rowSamples, rowSamples,
        floatPixels.data() + static_cast<size_t>(y) * rowSamples);
    }
    pixels = floatPixels.data();
    memoryType = OIIO::TypeDesc::FLOAT;
  }

  // 7. Write a temporary file next to the target, then rename it onto the target.
  const std::string hiddenName = "." + target.filename().string() + ".tmp-" +
    std::to_string(static_cast<long>(::getpid())) + "-" + std::to_string(TemporaryCounter++) +
    extension;
  const fs::path temporaryPath = directory / hiddenName;
  // Create the temporary file first: an unwritable directory is told apart from a format
  // that refuses the image, and O_EXCL guarantees the name is ours.
  const int fd = ::open(temporaryPath.c_str(), O_WRONLY | O_CREAT | O_EXCL, 0666);
  if (fd < 0)
  {
    const int err = errno;
    return this->Fail(prefix + "cannot create a file in the directory '" + directory.string() +
      "': " + std::strerror(err));
  }
  ::close(fd);
  TemporaryFile temporary(temporaryPath);
  if (!output->open(temporary.Get().string(), spec))
  {
    return this->Fail(prefix + "OpenImageIO (" + formatName + "): " + OIIOError(output.get()));
  }
  if (!output->write_image(memoryType, pixels))
  {
    const std::string reason = OIIOError(output.get());
    output->close();
    return this->Fail(prefix + "OpenImageIO (" + formatName + "): " + reason);
  }
  if (!output->close())
  {
    return this->Fail(prefix + "OpenImageIO (" + formatName + "): " + OIIOError(output.get()));
  }
  output.reset();
  fs::rename(temporary.Get(), target, ec);
  if (ec)
  {
    return this->Fail(prefix + "renaming the temporary file failed: " + ec.message());
  }
  temporary.Release();
  return true;
}

//------------------------------------------------------------------------------
void vtkOIIOImageWriter::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "FileName: " << (this->FileName ? this->FileName : "(none)") << "\n";
  os << indent << "PixelType: " << this->PixelType << "\n";
  os << indent << "ErrorMessage: " << this->ErrorMessage << "\n";
  os << indent << "Executed: " << this->Executed << "\n";
  os << indent << "Succeeded: " << this->Succeeded << "\n";
  os << indent << "Attributes: " << this->Internals->Attributes.size() << "\n";
  for (const auto& attribute : this->Internals->Attributes)
  {
    os << indent.GetNextIndent() << attribute.Name << " = " << attribute.AsText() << "\n";
  }
}
