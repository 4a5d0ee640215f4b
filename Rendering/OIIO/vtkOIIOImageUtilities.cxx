#include "vtkOIIOImageUtilities.h"

#include "vtkCallbackCommand.h"
#include "vtkCommand.h"
#include "vtkDataArray.h"
#include "vtkFloatArray.h"
#include "vtkImageData.h"
#include "vtkNew.h"
#include "vtkObject.h"
#include "vtkPointData.h"
#include "vtkType.h"

#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <filesystem>
#include <sstream>

namespace hybridvr_oiio
{

namespace
{
template <typename T>
void CopyScaled(const T* src, size_t count, double scale, float* dst)
{
  for (size_t i = 0; i < count; ++i)
  {
    dst[i] = static_cast<float>(static_cast<double>(src[i]) * scale);
  }
}
}

//------------------------------------------------------------------------------
bool ToFloatImage(vtkImageData* image, FloatImage& out, std::string& error)
{
  out = FloatImage();
  if (!image)
  {
    error = "no input image";
    return false;
  }
  int dims[3];
  image->GetDimensions(dims);
  if (dims[0] <= 0 || dims[1] <= 0 || dims[2] <= 0 || image->GetNumberOfPoints() == 0)
  {
    error = "the input image is empty";
    return false;
  }
  if (dims[2] != 1)
  {
    error = "the input image has " + std::to_string(dims[2]) +
      " slices; only 2D images (one slice) are supported";
    return false;
  }
  vtkDataArray* scalars = image->GetPointData() ? image->GetPointData()->GetScalars() : nullptr;
  if (!scalars)
  {
    error = "the input image has no point scalars";
    return false;
  }
  const int nc = scalars->GetNumberOfComponents();
  if (nc < 1 || nc > 4)
  {
    error = "the input scalars have " + std::to_string(nc) + " components; 1 to 4 are supported";
    return false;
  }
  const vtkIdType npts = static_cast<vtkIdType>(dims[0]) * dims[1];
  if (scalars->GetNumberOfTuples() < npts)
  {
    error = "the input scalars have fewer tuples than the image has points";
    return false;
  }
  out.Width = dims[0];
  out.Height = dims[1];
  out.Channels = nc;
  const size_t count = static_cast<size_t>(npts) * nc;
  out.Pixels.resize(count);
  switch (scalars->GetDataType())
  {
    case VTK_UNSIGNED_CHAR:
      CopyScaled(static_cast<const unsigned char*>(scalars->GetVoidPointer(0)), count, 1.0 / 255.0,
        out.Pixels.data());
      break;
    case VTK_FLOAT:
      std::copy_n(static_cast<const float*>(scalars->GetVoidPointer(0)), count, out.Pixels.data());
      break;
    case VTK_DOUBLE:
      CopyScaled(
        static_cast<const double*>(scalars->GetVoidPointer(0)), count, 1.0, out.Pixels.data());
      break;
    default:
      error = std::string("the input scalars are of type ") + scalars->GetDataTypeAsString() +
        "; unsigned char, float and double are supported";
      out = FloatImage();
      return false;
  }
  return true;
}

//------------------------------------------------------------------------------
vtkSmartPointer<vtkImageData> ToImageData(const FloatImage& image, const char* arrayName)
{
  auto data = vtkSmartPointer<vtkImageData>::New();
  data->SetExtent(0, image.Width - 1, 0, image.Height - 1, 0, 0);
  data->SetSpacing(1.0, 1.0, 1.0);
  data->SetOrigin(0.0, 0.0, 0.0);
  vtkNew<vtkFloatArray> array;
  array->SetName(arrayName);
  array->SetNumberOfComponents(image.Channels);
  array->SetNumberOfTuples(static_cast<vtkIdType>(image.Width) * image.Height);
  std::copy(image.Pixels.begin(), image.Pixels.end(), array->GetPointer(0));
  data->GetPointData()->SetScalars(array);
  return data;
}

//------------------------------------------------------------------------------
void SilenceErrors(vtkObject* object)
{
  if (!object)
  {
    return;
  }
  vtkNew<vtkCallbackCommand> ignore;
  ignore->SetCallback([](vtkObject*, unsigned long, void*, void*) {});
  object->AddObserver(vtkCommand::ErrorEvent, ignore);
  object->AddObserver(vtkCommand::WarningEvent, ignore);
}

//------------------------------------------------------------------------------
std::string FormatDouble(double value)
{
  char buffer[64];
  auto result = std::to_chars(buffer, buffer + sizeof(buffer), value);
  if (result.ec != std::errc())
  {
    std::ostringstream stream;
    stream.precision(17);
    stream << value;
    return stream.str();
  }
  return std::string(buffer, result.ptr);
}

//------------------------------------------------------------------------------
std::string LowerExtension(const std::string& fileName)
{
  std::string ext = std::filesystem::path(fileName).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
    [](unsigned char ch) { return static_cast<char>(std::tolower(ch)); });
  return ext;
}

//------------------------------------------------------------------------------
bool HasWritableExtension(const std::string& fileName)
{
  if (LowerExtension(fileName).empty())
  {
    return false;
  }
  auto output = OIIO::ImageOutput::create(fileName);
  // create() may leave a message behind when it fails; drop it so it is not reported later.
  (void)OIIO::geterror();
  return output != nullptr;
}

//------------------------------------------------------------------------------
std::string EscapeMetadataValue(const std::string& value)
{
  std::string escaped;
  escaped.reserve(value.size());
  for (char ch : value)
  {
    switch (ch)
    {
      case '\\':
        escaped += "\\\\";
        break;
      case '\n':
        escaped += "\\n";
        break;
      case '\r':
        escaped += "\\r";
        break;
      default:
        escaped += ch;
    }
  }
  return escaped;
}

//------------------------------------------------------------------------------
std::string UnescapeMetadataValue(const std::string& value)
{
  std::string plain;
  plain.reserve(value.size());
  for (size_t i = 0; i < value.size(); ++i)
  {
    if (value[i] == '\\' && i + 1 < value.size())
    {
      const char next = value[++i];
      plain += next == 'n' ? '\n' : (next == 'r' ? '\r' : next);
    }
    else
    {
      plain += value[i];
    }
  }
  return plain;
}

} // namespace hybridvr_oiio
