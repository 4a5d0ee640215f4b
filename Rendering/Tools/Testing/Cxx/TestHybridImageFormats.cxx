// vtkHybridImageFormats and vtkHybridAnimationWriter: every writable format writes a float RGBA
// image that reads back (float formats keep 0.001, formats without alpha get RGB); names that
// no format writes are refused with a message that lists the writable ones; animations: a GIF
// of the frames, MP4 where ffmpeg is installed (else a clear error), every refused input, and
// no file after a failure.
#include "hybridSceneTestCheck.h"
#include "vtkFloatArray.h"
#include "vtkHybridAnimationWriter.h"
#include "vtkHybridImageFormats.h"
#include "vtkImageData.h"
#include "vtkNew.h"
#include "vtkOIIOImageWriter.h"
#include "vtkPointData.h"
#include "vtkSmartPointer.h"

#include <OpenImageIO/imageio.h>

#include <cstdlib>
#include <filesystem>
#include <sstream>
#include <string>

namespace
{
namespace fs = std::filesystem;

bool Contains(const std::string& text, const std::string& part)
{
  return text.find(part) != std::string::npos;
}

// A w x h float RGBA gradient with alpha 0.001 in its first pixel (row 0 = bottom).
vtkSmartPointer<vtkImageData> Image(int w, int h, float shift = 0.0f)
{
  auto image = vtkSmartPointer<vtkImageData>::New();
  image->SetDimensions(w, h, 1);
  vtkNew<vtkFloatArray> rgba;
  rgba->SetNumberOfComponents(4);
  rgba->SetNumberOfTuples(static_cast<vtkIdType>(w) * h);
  for (vtkIdType i = 0; i < rgba->GetNumberOfTuples(); ++i)
  {
    const float t = static_cast<float>(i) / static_cast<float>(w * h);
    const float px[4] = { t, 1.0f - t, shift, i == 0 ? 0.001f : 0.5f + 0.5f * t };
    rgba->SetTypedTuple(i, px);
  }
  image->GetPointData()->SetScalars(rgba);
  return image;
}

std::string Folder()
{
  const char* temp = std::getenv("HYBRIDVR_TEMP_DIR");
  const fs::path folder = fs::path(temp ? temp : "/tmp") / "TestHybridImageFormats";
  fs::remove_all(folder);
  fs::create_directories(folder);
  return folder.string();
}

void TestEveryFormat(const std::string& folder)
{
  const std::string list = vtkHybridImageFormats::GetWritableExtensions();
  for (const char* ext : { ".exr", ".tif", ".png", ".jpg", ".gif", ".hdr", ".bmp", ".webp" })
  {
    CHECK(Contains(list, ext));
  }
  CHECK(!Contains(list, ".zfile") && !Contains(list, ".null") && !Contains(list, ".term"));
  std::stringstream extensions(list);
  std::string ext;
  int formats = 0;
  while (std::getline(extensions, ext, ','))
  {
    ext.erase(0, ext.find_first_not_of(' '));
    const std::string path = folder + "/image" + ext;
    CHECK(vtkHybridImageFormats::CheckImageFileName(path.c_str()).empty());
    auto image = vtkSmartPointer<vtkImageData>::Take(
      vtkHybridImageFormats::NewImageForFile(Image(64, 48), path.c_str()));
    vtkNew<vtkOIIOImageWriter> writer;
    writer->SetInputData(image);
    writer->SetFileName(path.c_str());
    const bool written = writer->Write() == 1;
    CHECK(written);
    if (!written)
    {
      std::cerr << "  " << ext << ": " << writer->GetErrorMessage() << "\n";
      continue;
    }
    auto in = OIIO::ImageInput::open(path);
    CHECK(in != nullptr);
    if (!in)
    {
      std::cerr << "  " << ext << ": cannot read back: " << OIIO::geterror() << "\n";
      continue;
    }
    const OIIO::ImageSpec& spec = in->spec();
    const bool alpha = vtkHybridImageFormats::KeepsAlpha(path.c_str());
    CHECK(spec.width == 64 && spec.height == 48);
    CHECK(spec.nchannels == (alpha ? 4 : 3) || (!alpha && spec.nchannels == 4 && ext == ".gif"));
    if (vtkHybridImageFormats::KeepsFloat(path.c_str()) && alpha)
    {
      // The first pixel of VTK's bottom row is the file's bottom-left: alpha 0.001 survives.
      std::vector<float> pixels(static_cast<size_t>(64) * 48 * 4);
      CHECK(in->read_image(0, 0, 0, 4, OIIO::TypeDesc::FLOAT, pixels.data()));
      const float a = pixels[(static_cast<size_t>(47) * 64) * 4 + 3];
      CHECK(std::fabs(a - 0.001f) < 1e-6f);
    }
    in->close();
    ++formats;
  }
  CHECK(formats >= 20);
  std::cout << formats << " formats written and read back\n";

  CHECK(vtkHybridImageFormats::KeepsFloat("a.EXR") && vtkHybridImageFormats::KeepsFloat("a.tiff"));
  CHECK(!vtkHybridImageFormats::KeepsFloat("a.png") && !vtkHybridImageFormats::KeepsAlpha("a.jpg"));
  CHECK(vtkHybridImageFormats::KeepsAlpha("a.png") && !vtkHybridImageFormats::KeepsAlpha("a.gif"));
  CHECK(vtkHybridImageFormats::GetFormatName("x/y.jpeg") == "jpeg");
  CHECK(Contains(vtkHybridImageFormats::CheckImageFileName("a.psd"), "no image format writes \".psd\" files here (use one of .avif"));
  CHECK(Contains(vtkHybridImageFormats::CheckImageFileName("dir.d/name"), "has no extension"));
  CHECK(Contains(vtkHybridImageFormats::CheckImageFileName("a.zfile"), "no image format writes"));
  CHECK(Contains(vtkHybridImageFormats::CheckImageFileName(""), "no image file name"));
  CHECK(vtkHybridImageFormats::NewImageForFile(nullptr, "a.png") == nullptr);
  CHECK(!vtkHybridImageFormats::FindProgram("sh").empty());
  CHECK(vtkHybridImageFormats::FindProgram("no-such-program-here").empty());
}

void TestAnimation(const std::string& folder)
{
  const std::string gif = folder + "/movie.gif";
  vtkNew<vtkHybridAnimationWriter> movie;
  movie->SetFileName(gif.c_str());
  CHECK(movie->Write() == 0);
  CHECK(Contains(movie->GetErrorMessage(), "no frames were added"));
  for (int f = 0; f < 3; ++f)
  {
    CHECK(movie->AddFrame(Image(40, 30, 0.3f * f)) == 1);
  }
  CHECK(movie->AddFrame(Image(41, 30)) == 0);
  CHECK(Contains(movie->GetErrorMessage(), "frame 4 is 41x30, the first was 40x30"));
  CHECK(movie->AddFrame(nullptr) == 0);
  movie->SetFramesPerSecond(0);
  CHECK(movie->Write() == 0);
  CHECK(Contains(movie->GetErrorMessage(), "frames per second must be in (0, 100]"));
  CHECK(!fs::exists(gif));
  movie->SetFramesPerSecond(5);
  CHECK(movie->Write() == 1);
  auto in = OIIO::ImageInput::open(gif);
  CHECK(in != nullptr);
  if (in)
  {
    CHECK(in->spec().width == 40 && in->spec().height == 30);
    int subimages = 0;
    while (in->seek_subimage(subimages, 0))
    {
      ++subimages;
    }
    CHECK(subimages == 3);
    in->close();
  }
  // Refused names and folders: no file appears.
  for (const std::string bad : { folder + "/movie.avi", folder + "/missing/movie.gif", std::string("") })
  {
    movie->SetFileName(bad.c_str());
    CHECK(movie->Write() == 0);
    CHECK(!bad.empty() ? !fs::exists(bad) : true);
  }
  movie->SetFileName((folder + "/movie.avi").c_str());
  movie->Write();
  CHECK(Contains(movie->GetErrorMessage(), "an animation is written as .gif (OpenImageIO) or .mp4 (ffmpeg)"));
  movie->SetFileName((folder + "/missing/movie.gif").c_str());
  movie->Write();
  CHECK(Contains(movie->GetErrorMessage(), "does not exist"));

  // MP4: written where ffmpeg is installed, else refused saying what to install.
  const std::string mp4 = folder + "/movie.mp4";
  movie->SetFileName(mp4.c_str());
  const bool ffmpeg = !vtkHybridImageFormats::FindProgram("ffmpeg").empty();
  CHECK(movie->Write() == (ffmpeg ? 1 : 0));
  CHECK(fs::exists(mp4) == ffmpeg);
  if (!ffmpeg)
  {
    CHECK(Contains(movie->GetErrorMessage(), "apt-get install ffmpeg"));
    std::cout << "ffmpeg is not installed: MP4 refused as it should be\n";
  }
  // No temporary file is left in the folder.
  for (const auto& entry : fs::directory_iterator(folder))
  {
    CHECK(entry.path().filename().string().rfind(".hybridvr-", 0) != 0);
  }
}
} // namespace

int main()
{
  const std::string folder = Folder();
  TestEveryFormat(folder);
  TestAnimation(folder);
  return Failures == 0 ? EXIT_SUCCESS : EXIT_FAILURE;
}
