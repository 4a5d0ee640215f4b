#include "vtkHybridImageFormats.h"

#include "vtkDataArray.h"
#include "vtkImageData.h"
#include "vtkObjectFactory.h"
#include "vtkPointData.h"
#include "vtkSmartPointer.h"

#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <cctype>
#include <cstdlib>
#include <map>
#include <set>
#include <sstream>
#include <unistd.h>

vtkStandardNewMacro(vtkHybridImageFormats);

namespace
{
// Formats that are no picture file: "null" writes nothing, "term" prints to the terminal,
// "zfile" holds one depth channel.
const std::set<std::string> NotPictures = { "null", "term", "zfile" };

struct FormatInfo
{
  std::string Name;
  bool Float = false;
  bool Alpha = false;
};

std::string LowerExtension(const char* fileName)
{
  const std::string name = fileName ? fileName : "";
  const size_t slash = name.find_last_of('/');
  const size_t dot = name.find_last_of('.');
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash) ||
    dot + 1 == name.size())
  {
    return std::string();
  }
  std::string ext = name.substr(dot);
  std::transform(ext.begin(), ext.end(), ext.begin(),
    [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext;
}

// Every writable extension (".exr") and what its format keeps, asked of OpenImageIO once.
const std::map<std::string, FormatInfo>& Writable()
{
  static const std::map<std::string, FormatInfo> formats = [] {
    std::map<std::string, FormatInfo> result;
    std::string list;
    OIIO::getattribute("extension_list", list); // "openexr:exr,sxr;tiff:tif,tiff;..."
    std::stringstream formatsText(list);
    std::string entry;
    while (std::getline(formatsText, entry, ';'))
    {
      const size_t colon = entry.find(':');
      if (colon == std::string::npos)
      {
        continue;
      }
      std::stringstream extensions(entry.substr(colon + 1));
      std::string ext;
      while (std::getline(extensions, ext, ','))
      {
        auto output = OIIO::ImageOutput::create("x." + ext);
        if (!output)
        {
          (void)OIIO::geterror();
          continue;
        }
        FormatInfo info;
        info.Name = output->format_name();
        if (NotPictures.count(info.Name))
        {
          continue;
        }
        info.Float = info.Name == "openexr" || info.Name == "tiff" || info.Name == "hdr" ||
          info.Name == "fits";
        info.Alpha = output->supports("alpha") != 0 && info.Name != "gif";
        result["." + ext] = info;
      }
    }
    return result;
  }();
  return formats;
}

const FormatInfo* Lookup(const char* fileName)
{
  const auto it = Writable().find(LowerExtension(fileName));
  return it == Writable().end() ? nullptr : &it->second;
}
} // namespace

//------------------------------------------------------------------------------
std::string vtkHybridImageFormats::GetWritableExtensions()
{
  std::string text;
  for (const auto& format : Writable())
  {
    text += (text.empty() ? "" : ", ") + format.first;
  }
  return text;
}

//------------------------------------------------------------------------------
std::string vtkHybridImageFormats::CheckImageFileName(const char* fileName)
{
  const std::string name = fileName ? fileName : "";
  if (name.empty())
  {
    return "no image file name given";
  }
  const std::string ext = LowerExtension(fileName);
  if (ext.empty())
  {
    return "the image file name " + name +
      " has no extension to choose a format from (use one of " + GetWritableExtensions() + ")";
  }
  if (!Lookup(fileName))
  {
    return "no image format writes \"" + ext + "\" files here (use one of " +
      GetWritableExtensions() + ")";
  }
  return std::string();
}

//------------------------------------------------------------------------------
std::string vtkHybridImageFormats::CheckAnimationFileName(const char* fileName)
{
  const std::string ext = LowerExtension(fileName);
  if (ext == ".gif")
  {
    return Lookup(fileName) ? std::string()
                            : std::string("this OpenImageIO has no GIF writer; use .mp4 (ffmpeg)");
  }
  if (ext == ".mp4")
  {
    return FindProgram("ffmpeg").empty()
      ? std::string(".mp4 needs the ffmpeg program, which is not on PATH (Debian: apt-get install "
                    "ffmpeg); or write an animated .gif")
      : std::string();
  }
  return "an animation is written as .gif (OpenImageIO) or .mp4 (ffmpeg), not \"" +
    (ext.empty() ? std::string("(no extension)") : ext) + "\"";
}

//------------------------------------------------------------------------------
std::string vtkHybridImageFormats::GetFormatName(const char* fileName)
{
  const FormatInfo* info = Lookup(fileName);
  return info ? info->Name : std::string();
}

//------------------------------------------------------------------------------
bool vtkHybridImageFormats::KeepsFloat(const char* fileName)
{
  const FormatInfo* info = Lookup(fileName);
  return info && info->Float;
}

//------------------------------------------------------------------------------
bool vtkHybridImageFormats::KeepsAlpha(const char* fileName)
{
  const FormatInfo* info = Lookup(fileName);
  return info && info->Alpha;
}

//------------------------------------------------------------------------------
vtkImageData* vtkHybridImageFormats::NewImageForFile(vtkImageData* rgba, const char* fileName)
{
  vtkDataArray* in = rgba ? rgba->GetPointData()->GetScalars() : nullptr;
  if (!in || in->GetNumberOfComponents() != 4)
  {
    return nullptr;
  }
  if (KeepsAlpha(fileName))
  {
    rgba->Register(nullptr);
    return rgba;
  }
  vtkImageData* rgb = vtkImageData::New();
  rgb->CopyStructure(rgba);
  vtkSmartPointer<vtkDataArray> out = vtkSmartPointer<vtkDataArray>::Take(in->NewInstance());
  out->SetName(in->GetName());
  out->SetNumberOfComponents(3);
  out->SetNumberOfTuples(in->GetNumberOfTuples());
  for (vtkIdType i = 0; i < in->GetNumberOfTuples(); ++i)
  {
    for (int c = 0; c < 3; ++c)
    {
      out->SetComponent(i, c, in->GetComponent(i, c));
    }
  }
  rgb->GetPointData()->SetScalars(out);
  return rgb;
}

//------------------------------------------------------------------------------
std::string vtkHybridImageFormats::FindProgram(const char* name)
{
  const std::string program = name ? name : "";
  const char* path = std::getenv("PATH");
  if (program.empty() || !path)
  {
    return std::string();
  }
  std::stringstream dirs(path);
  std::string dir;
  while (std::getline(dirs, dir, ':'))
  {
    const std::string candidate = (dir.empty() ? std::string(".") : dir) + "/" + program;
    if (::access(candidate.c_str(), X_OK) == 0)
    {
      return candidate;
    }
  }
  return std::string();
}

//------------------------------------------------------------------------------
void vtkHybridImageFormats::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "WritableExtensions: " << GetWritableExtensions() << "\n";
}
