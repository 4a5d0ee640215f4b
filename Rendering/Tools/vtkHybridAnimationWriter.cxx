#include "vtkHybridAnimationWriter.h"

#include "vtkDataArray.h"
#include "vtkHybridImageFormats.h"
#include "vtkImageData.h"
#include "vtkObjectFactory.h"
#include "vtkPointData.h"

#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <fcntl.h>
#include <fstream>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

vtkStandardNewMacro(vtkHybridAnimationWriter);

namespace
{
std::atomic<unsigned> TemporaryCounter{ 0 };

std::string FolderOf(const std::string& path)
{
  const size_t slash = path.find_last_of('/');
  return slash == std::string::npos ? std::string(".")
                                    : (slash == 0 ? std::string("/") : path.substr(0, slash));
}

std::string BaseName(const std::string& path)
{
  const size_t slash = path.find_last_of('/');
  return slash == std::string::npos ? path : path.substr(slash + 1);
}

// A hidden name beside the target, with its extension (formats are chosen by extension).
std::string TemporaryName(const std::string& path)
{
  return FolderOf(path) + "/.hybridvr-" + std::to_string(::getpid()) + "-" +
    std::to_string(TemporaryCounter++) + "-" + BaseName(path);
}

std::string LastLine(std::string text)
{
  while (!text.empty() && (text.back() == '\n' || text.back() == '\r' || text.back() == ' '))
  {
    text.pop_back();
  }
  const size_t newline = text.find_last_of('\n');
  return newline == std::string::npos ? text : text.substr(newline + 1);
}
} // namespace

//------------------------------------------------------------------------------
vtkHybridAnimationWriter::vtkHybridAnimationWriter()
  : FileName(nullptr)
  , FramesPerSecond(10.0)
  , Width(0)
  , Height(0)
{
}

//------------------------------------------------------------------------------
vtkHybridAnimationWriter::~vtkHybridAnimationWriter()
{
  this->SetFileName(nullptr);
}

//------------------------------------------------------------------------------
bool vtkHybridAnimationWriter::Fail(const std::string& message)
{
  this->ErrorMessage = message;
  return false;
}

//------------------------------------------------------------------------------
void vtkHybridAnimationWriter::RemoveAllFrames()
{
  this->Frames.clear();
  this->Width = this->Height = 0;
}

//------------------------------------------------------------------------------
int vtkHybridAnimationWriter::AddFrame(vtkImageData* image)
{
  this->ErrorMessage.clear();
  vtkDataArray* scalars = image ? image->GetPointData()->GetScalars() : nullptr;
  if (!scalars || (scalars->GetNumberOfComponents() != 3 && scalars->GetNumberOfComponents() != 4))
  {
    return this->Fail("an animation frame needs an image with RGB or RGBA point scalars");
  }
  int dims[3];
  image->GetDimensions(dims);
  if (dims[2] != 1 || dims[0] < 1 || dims[1] < 1)
  {
    return this->Fail("an animation frame must be one 2D image, got " + std::to_string(dims[0]) +
      "x" + std::to_string(dims[1]) + "x" + std::to_string(dims[2]));
  }
  if (!this->Frames.empty() && (dims[0] != this->Width || dims[1] != this->Height))
  {
    return this->Fail("frame " + std::to_string(this->Frames.size() + 1) + " is " +
      std::to_string(dims[0]) + "x" + std::to_string(dims[1]) + ", the first was " +
      std::to_string(this->Width) + "x" + std::to_string(this->Height));
  }
  const bool bytes = scalars->GetDataType() == VTK_UNSIGNED_CHAR;
  std::vector<unsigned char> rgb(static_cast<size_t>(dims[0]) * dims[1] * 3);
  for (int y = 0; y < dims[1]; ++y)
  {
    unsigned char* row = rgb.data() + static_cast<size_t>(dims[1] - 1 - y) * dims[0] * 3;
    for (int x = 0; x < dims[0]; ++x)
    {
      const vtkIdType id = static_cast<vtkIdType>(y) * dims[0] + x;
      for (int c = 0; c < 3; ++c)
      {
        const double v = scalars->GetComponent(id, c);
        const double n = bytes ? v : (v > 0.0 ? std::min(1.0, v) : 0.0) * 255.0; // NaN -> 0
        row[3 * x + c] = static_cast<unsigned char>(std::lround(std::max(0.0, std::min(255.0, n))));
      }
    }
  }
  this->Width = dims[0];
  this->Height = dims[1];
  this->Frames.push_back(std::move(rgb));
  return 1;
}

//------------------------------------------------------------------------------
bool vtkHybridAnimationWriter::WriteGIF(const std::string& path)
{
  auto output = OIIO::ImageOutput::create(path);
  if (!output)
  {
    return this->Fail("OpenImageIO has no GIF writer: " + OIIO::geterror());
  }
  OIIO::ImageSpec spec(this->Width, this->Height, 3, OIIO::TypeDesc::UINT8);
  spec.attribute("FramesPerSecond", static_cast<float>(this->FramesPerSecond));
  spec.attribute("Software", "hybridvr");
  std::vector<OIIO::ImageSpec> specs(this->Frames.size(), spec);
  if (!output->open(path, static_cast<int>(specs.size()), specs.data()))
  {
    return this->Fail("OpenImageIO (gif): " + output->geterror());
  }
  for (size_t i = 0; i < this->Frames.size(); ++i)
  {
    if (i > 0 && !output->open(path, spec, OIIO::ImageOutput::AppendSubimage))
    {
      output->close();
      return this->Fail("OpenImageIO (gif): " + output->geterror());
    }
    if (!output->write_image(OIIO::TypeDesc::UINT8, this->Frames[i].data()))
    {
      output->close();
      return this->Fail("OpenImageIO (gif), frame " + std::to_string(i + 1) + ": " + output->geterror());
    }
  }
  if (!output->close())
  {
    return this->Fail("OpenImageIO (gif): " + output->geterror());
  }
  return true;
}

//------------------------------------------------------------------------------
bool vtkHybridAnimationWriter::WriteMP4(const std::string& path)
{
  const std::string ffmpeg = vtkHybridImageFormats::FindProgram("ffmpeg");
  if (ffmpeg.empty())
  {
    return this->Fail(vtkHybridImageFormats::CheckAnimationFileName(path.c_str()));
  }
  const std::string log = path + ".log";
  const std::string size = std::to_string(this->Width) + "x" + std::to_string(this->Height);
  const std::string rate = std::to_string(this->FramesPerSecond);
  std::vector<std::string> args = { ffmpeg, "-hide_banner", "-nostdin", "-loglevel", "error", "-y",
    "-f", "rawvideo", "-pix_fmt", "rgb24", "-s", size, "-framerate", rate, "-i", "pipe:0", "-vf",
    "pad=ceil(iw/2)*2:ceil(ih/2)*2", "-pix_fmt", "yuv420p", "-f", "mp4", path };
  // -nostdin only stops ffmpeg reading keys from the terminal; frames still come on pipe:0.
  int pipeFds[2];
  if (::pipe(pipeFds) != 0)
  {
    return this->Fail(std::string("cannot start ffmpeg: ") + std::strerror(errno));
  }
  const pid_t pid = ::fork();
  if (pid < 0)
  {
    ::close(pipeFds[0]);
    ::close(pipeFds[1]);
    return this->Fail(std::string("cannot start ffmpeg: ") + std::strerror(errno));
  }
  if (pid == 0)
  {
    ::dup2(pipeFds[0], STDIN_FILENO);
    ::close(pipeFds[0]);
    ::close(pipeFds[1]);
    const int logFd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0600);
    if (logFd >= 0)
    {
      ::dup2(logFd, STDOUT_FILENO);
      ::dup2(logFd, STDERR_FILENO);
      ::close(logFd);
    }
    std::vector<char*> argv;
    for (std::string& a : args)
    {
      argv.push_back(&a[0]);
    }
    argv.push_back(nullptr);
    ::execv(ffmpeg.c_str(), argv.data());
    ::_exit(127);
  }
  ::close(pipeFds[0]);
  // A dead encoder must not kill this process with SIGPIPE.
  struct sigaction ignore = {}, previous = {};
  ignore.sa_handler = SIG_IGN;
  ::sigaction(SIGPIPE, &ignore, &previous);
  bool written = true;
  for (const auto& frame : this->Frames)
  {
    size_t done = 0;
    while (written && done < frame.size())
    {
      const ssize_t n = ::write(pipeFds[1], frame.data() + done, frame.size() - done);
      if (n < 0 && errno == EINTR)
      {
        continue;
      }
      written = n > 0;
      done += n > 0 ? static_cast<size_t>(n) : 0;
    }
  }
  ::close(pipeFds[1]);
  ::sigaction(SIGPIPE, &previous, nullptr);
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR)
  {
  }
  std::ifstream logFile(log);
  const std::string text((std::istreambuf_iterator<char>(logFile)), std::istreambuf_iterator<char>());
  ::unlink(log.c_str());
  if (!written || !WIFEXITED(status) || WEXITSTATUS(status) != 0)
  {
    const std::string why = LastLine(text);
    return this->Fail("ffmpeg failed" +
      (WIFEXITED(status) ? " (exit status " + std::to_string(WEXITSTATUS(status)) + ")" : std::string()) +
      (why.empty() ? std::string() : ": " + why));
  }
  return true;
}

//------------------------------------------------------------------------------
int vtkHybridAnimationWriter::Write()
{
  this->ErrorMessage.clear();
  const std::string path = this->FileName ? this->FileName : "";
  if (path.empty())
  {
    return this->Fail("no animation file name given (SetFileName)");
  }
  const std::string format = vtkHybridImageFormats::CheckAnimationFileName(path.c_str());
  if (!format.empty())
  {
    return this->Fail("cannot write " + path + ": " + format);
  }
  if (!(this->FramesPerSecond > 0.0 && this->FramesPerSecond <= 100.0))
  {
    return this->Fail("cannot write " + path + ": frames per second must be in (0, 100], got " +
      std::to_string(this->FramesPerSecond));
  }
  if (this->Frames.empty())
  {
    return this->Fail("cannot write " + path + ": no frames were added");
  }
  struct stat folder;
  const std::string dir = FolderOf(path);
  if (::stat(dir.c_str(), &folder) != 0 || !S_ISDIR(folder.st_mode))
  {
    return this->Fail("cannot write " + path + ": the folder " + dir + " does not exist");
  }
  if (::access(dir.c_str(), W_OK) != 0)
  {
    return this->Fail("cannot write " + path + ": the folder " + dir + " is not writable");
  }
  const std::string temporary = TemporaryName(path);
  const bool gif = vtkHybridImageFormats::GetFormatName(path.c_str()) == "gif";
  const bool ok = gif ? this->WriteGIF(temporary) : this->WriteMP4(temporary);
  if (!ok)
  {
    ::unlink(temporary.c_str());
    this->ErrorMessage = "cannot write " + path + ": " + this->ErrorMessage;
    return 0;
  }
  if (std::rename(temporary.c_str(), path.c_str()) != 0)
  {
    const std::string why = std::strerror(errno);
    ::unlink(temporary.c_str());
    return this->Fail("cannot write " + path + ": " + why);
  }
  return 1;
}

//------------------------------------------------------------------------------
void vtkHybridAnimationWriter::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "FileName: " << (this->FileName ? this->FileName : "(none)") << "\n";
  os << indent << "FramesPerSecond: " << this->FramesPerSecond << "\n";
  os << indent << "NumberOfFrames: " << this->Frames.size() << "\n";
  os << indent << "ErrorMessage: " << this->ErrorMessage << "\n";
}
