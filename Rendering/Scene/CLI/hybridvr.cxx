// hybridvr: render a scene file (format: Rendering/Scene/README.md) to an image, with statistics;
// an orbit around it as an image sequence and an animation; what a volume is; the benchmark.
//
//   hybridvr render SCENE.json --output OUT.EXT
//                   [--mapper hybrid|vtk-gpu|vtk-cpu|reference] [--stats STATS.json]
//                   [--window auto|egl|glx|osmesa] [--verbose]
//   hybridvr orbit SCENE.json --output FRAMES.EXT [--frames N] [--degrees D] [--elevation E]
//                  [--animation OUT.gif|OUT.mp4] [--fps F] [--quiet] [render's options]
//   hybridvr info VOLUME|SCENE.json [--array NAME] [--bins N] [--preset NAME | --opacity S:A,...]
//                 [--json]
//   hybridvr bench [benchmark.py's options]
//   hybridvr --help | COMMAND --help | --version
//
// OUT.EXT: any format OpenImageIO writes (vtkHybridImageFormats). Formats that keep float
// (.exr, .tif, .hdr, .fits) get the renderer's float values: the renderer draws into a float32
// target (vtkHybridFloatCapture), not the window's 8-bit framebuffer.
//
// Exit status: 0 on success, 2 for a bad command line, 1 for anything else that goes wrong
// (scene, volume, window, rendering, writing). On failure exactly one line goes to stderr,
// "hybridvr: error: ...", and neither the image nor the statistics file is created: both are
// written under temporary names in their target folders and renamed at the very end.
//
// While it works, the program keeps VTK's and the OpenGL drivers' chatter off the terminal
// (VTK's messages are collected by a vtkHybridOutputWindow; the process's stderr points to
// /dev/null); --verbose lets everything through. The mapper, the reference integrator and the
// window come from vtkHybridRenderSetup, as in the benchmark and the stability driver.

#include "vtkCamera.h"
#include "vtkFloatArray.h"
#include "vtkHybridOutputWindow.h"
#include "vtkHybridReferenceIntegrator.h"
#include "vtkHybridRenderSetup.h"
#include "vtkHybridRenderWindowFactory.h"
#include "vtkHybridScene.h"
#include "vtkHybridVolumeRayCastMapper.h"
#include "vtkImageData.h"
#include "vtkNew.h"
#include "vtkPointData.h"
#include "vtkRenderWindow.h"
#include "vtkRenderer.h"
#include "vtkSmartPointer.h"
#include "vtkVersion.h"
#include "vtkVolume.h"
#include "vtkVolumeMapper.h"

#ifdef HYBRIDVR_HAVE_OIIO
#include "vtkHybridAnimationWriter.h"
#include "vtkHybridFloatCapture.h"
#include "vtkHybridImageFormats.h"
#include "vtkHybridWindowCapture.h"
#include "vtkOIIOImageWriter.h"
#endif
#include "vtkHybridTransferFunction.h"
#include "vtkHybridVolumeStatistics.h"
#include "vtkPiecewiseFunction.h"
#include "vtkVolumeProperty.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <dirent.h>
#include <exception>
#include <fcntl.h>
#include <functional>
#include <iomanip>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <new>
#include <sstream>
#include <stdexcept>
#include <string>
#include <sys/stat.h>
#include <sstream>
#include <unistd.h>
#include <vector>

#ifndef HYBRIDVR_VERSION
#define HYBRIDVR_VERSION "unknown"
#endif

namespace
{
namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;

const char* const Usage =
  "usage: hybridvr render SCENE.json --output OUT.EXT\n"
  "                       [--mapper hybrid|vtk-gpu|vtk-cpu|reference] [--stats STATS.json]\n"
  "                       [--window auto|egl|glx|osmesa] [--verbose]\n"
  "       hybridvr orbit SCENE.json --output FRAMES.EXT [--frames N] [--degrees D]\n"
  "                      [--elevation E] [--animation OUT.gif|OUT.mp4] [--fps F] [--quiet]\n"
  "                      [--mapper ...] [--stats STATS.json] [--window ...] [--verbose]\n"
  "       hybridvr info VOLUME|SCENE.json [--array NAME] [--bins N]\n"
  "                     [--preset NAME | --opacity S:A,S:A,...] [--json]\n"
  "       hybridvr bench [benchmark options]\n"
  "       hybridvr --help | COMMAND --help | --version\n";

const char* const Help =
  "\n"
  "Renders the volume of a scene file (JSON: volume, transfer_function, blend_mode, shading,\n"
  "camera, image, sampling, volume_matrix) into an image: RGB = the volume over the scene's\n"
  "background, A = accumulated opacity, row 0 = top of the view. OUT.EXT is any format\n"
  "OpenImageIO writes: .exr, .tif/.tiff, .hdr and .fits keep the renderer's float32 values (it\n"
  "draws into a float target), the others (.png, .jpg, .webp, ...) are 8-bit; formats without\n"
  "an alpha channel (.jpg, .gif, .ppm, .hdr, ...) get RGB only.\n"
  "\n"
  "commands (each has --help): render, orbit (frames around the volume and an animation),\n"
  "info (what a volume is), bench (the benchmark)\n"
  "\n"
  "render's options:\n"
  "  -o, --output FILE   the image to write (.png, .exr, .tif, .jpg, ...); required\n"
  "  --mapper NAME       hybrid (vtkHybridVolumeRayCastMapper), vtk-gpu\n"
  "                      (vtkGPUVolumeRayCastMapper), vtk-cpu (vtkFixedPointVolumeRayCastMapper),\n"
  "                      reference (vtkHybridReferenceIntegrator, CPU, no window); default: "
  "hybrid\n"
  "  --stats FILE        also write the frame statistics as JSON\n"
  "  --window NAME       OpenGL window backend: auto (GLX when an X display answers, else EGL),\n"
  "                      egl, egl-device, egl-surfaceless, glx, osmesa; default: $HYBRIDVR_WINDOW,\n"
  "                      else auto\n"
  "  -v, --verbose       let VTK's and the drivers' messages through to stderr\n"
  "  -h, --help          this help\n"
  "  --version           the versions of hybridvr and VTK\n"
  "\n"
  "Exit status: 0 success, 2 bad command line, 1 any other error (one line on stderr, and no\n"
  "output or statistics file is created).\n";

//------------------------------------------------------------------------------
struct UsageError : public std::runtime_error
{
  using std::runtime_error::runtime_error;
};
struct RunError : public std::runtime_error
{
  using std::runtime_error::runtime_error;
};

// Where the final line goes: the real stderr, even while fd 2 points to /dev/null.
int ErrorFd = STDERR_FILENO;

// Temporary files to remove if the process dies (async-signal-safe unlink in the handler).
char TempImagePath[4096] = "";
char TempStatsPath[4096] = "";
char TempFolderPath[4096] = ""; // orbit's hidden folder of finished frames
const char* Stage = "starting";

// While the files are written, SIGINT and SIGTERM only set PendingSignal: the image writer
// keeps temporary files of its own that only it knows, so it is let finish, and WriteFiles()
// then removes what was written and dies of the signal (ThrowIfInterrupted).
volatile std::sig_atomic_t Writing = 0;
volatile std::sig_atomic_t PendingSignal = 0;

void WriteAll(int fd, const char* text)
{
  size_t left = std::strlen(text);
  while (left > 0)
  {
    const ssize_t n = ::write(fd, text, left);
    if (n <= 0)
    {
      return;
    }
    text += n;
    left -= static_cast<size_t>(n);
  }
}

// Removes a folder of plain files (orbit's frames) with system calls only (open, getdents64,
// unlinkat, rmdir: no opendir, which allocates), so that the signal handler can call it too: a
// signal that interrupts malloc must not find the handler waiting on malloc's lock. Entries
// are read in passes until a pass finds none left, since removing entries while reading the
// directory may move the others.
void RemoveFolder(const char* path)
{
  const int fd = ::open(path, O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd >= 0)
  {
    alignas(8) char buffer[4096];
    bool removed = true;
    for (int pass = 0; removed && pass < 64; ++pass)
    {
      removed = false;
      ::lseek(fd, 0, SEEK_SET);
      ssize_t n = 0;
      while ((n = ::getdents64(fd, buffer, sizeof(buffer))) > 0)
      {
        for (ssize_t at = 0; at < n;)
        {
          const auto* entry = reinterpret_cast<const struct dirent64*>(buffer + at);
          at += entry->d_reclen;
          if (std::strcmp(entry->d_name, ".") != 0 && std::strcmp(entry->d_name, "..") != 0 &&
            ::unlinkat(fd, entry->d_name, 0) == 0)
          {
            removed = true;
          }
        }
      }
    }
    ::close(fd);
  }
  ::rmdir(path);
}

// Dies of `sig` as if it had not been caught (the conventional status: a shell shows 128 + sig,
// 130 for SIGINT and 143 for SIGTERM). Async-signal-safe.
[[noreturn]] void DieOfSignal(int sig)
{
  std::signal(sig, SIG_DFL);
  sigset_t set;
  sigemptyset(&set);
  sigaddset(&set, sig);
  ::sigprocmask(SIG_UNBLOCK, &set, nullptr);
  ::raise(sig);
  ::_exit(128 + sig);
}

extern "C" void hybridvrSignalHandler(int sig)
{
  if ((sig == SIGINT || sig == SIGTERM) && Writing)
  {
    PendingSignal = sig;
    return;
  }
  if (TempImagePath[0])
  {
    ::unlink(TempImagePath);
  }
  if (TempStatsPath[0])
  {
    ::unlink(TempStatsPath);
  }
  if (TempFolderPath[0])
  {
    RemoveFolder(TempFolderPath);
  }
  WriteAll(ErrorFd, "hybridvr: error: ");
  WriteAll(ErrorFd, sig == SIGINT || sig == SIGTERM ? "interrupted" : "crashed");
  WriteAll(ErrorFd, " while ");
  WriteAll(ErrorFd, Stage);
  const char* name = sig == SIGSEGV ? " (segmentation fault)\n"
    : sig == SIGABRT               ? " (abort)\n"
    : sig == SIGBUS                ? " (bus error)\n"
    : sig == SIGFPE                ? " (floating point exception)\n"
    : sig == SIGILL                ? " (illegal instruction)\n"
                                   : "\n";
  WriteAll(ErrorFd, name);
  if (sig == SIGINT || sig == SIGTERM)
  {
    DieOfSignal(sig);
  }
  ::_exit(1);
}

std::string OneLine(const std::string& text)
{
  return vtkHybridOutputWindow::OneLine(text);
}

//------------------------------------------------------------------------------
struct Options
{
  std::string Scene;
  std::string Output;
  std::string Stats;
  std::string Mapper;
  std::string Window; // empty: the factory's default ($HYBRIDVR_WINDOW, else auto)
  bool Verbose = false;
};

const char* const OrbitUsage =
  "usage: hybridvr orbit SCENE.json --output FRAMES.EXT [--frames N] [--degrees D]\n"
  "                      [--elevation E] [--animation OUT.gif|OUT.mp4] [--fps F] [--quiet]\n"
  "                      [--mapper hybrid|vtk-gpu|vtk-cpu] [--stats STATS.json]\n"
  "                      [--window auto|egl|glx|osmesa] [--verbose]\n";

const char* const OrbitHelp =
  "\n"
  "Renders the scene's volume from --frames camera positions on a circle around the view-up\n"
  "axis through the focal point (a turntable: each frame turns the camera by --degrees /\n"
  "--frames), in one window, and writes them as an image sequence and, with --animation, as\n"
  "one animated file. Progress goes to stderr. On failure nothing is written (frames are\n"
  "kept in a hidden folder beside the output until all are done).\n"
  "\n"
  "options (and render's: --mapper hybrid|vtk-gpu|vtk-cpu, --stats, --window, --verbose):\n"
  "  -o, --output FILE   the frames: FILE with _0000, _0001, ... before its extension, or a\n"
  "                      printf pattern with %d or %04d (frames/f%03d.png); any format\n"
  "                      OpenImageIO writes; required\n"
  "  --frames N          number of frames, 1 to 100000; default 36\n"
  "  --degrees D         the angle the orbit covers, -3600 to 3600; default 360\n"
  "  --elevation E       lift the camera by E degrees first, -89 to 89; default 0\n"
  "  --animation FILE    also write the frames as FILE: .gif (OpenImageIO) or .mp4 (needs the\n"
  "                      ffmpeg program: Debian's ffmpeg package)\n"
  "  --fps F             frames per second of the animation, in (0, 100]; default 12\n"
  "  -q, --quiet         no progress lines\n"
  "  --stats FILE        the statistics of every frame as JSON ({\"frames\": [...]})\n"
  "\n"
  "Exit status: 0 success, 2 bad command line, 1 any other error.\n";

const char* const InfoUsage =
  "usage: hybridvr info VOLUME|SCENE.json [--array NAME] [--bins N]\n"
  "                     [--preset NAME | --opacity S:A,S:A,...] [--json] [--verbose]\n";

const char* const InfoHelp =
  "\n"
  "Says what a volume is, as the mappers see it (the scene's array, rescaling applied):\n"
  "dimensions, spacing, origin, world bounds, scalar type, range, mean, percentiles, a\n"
  "histogram, and the fraction of empty space (voxels whose opacity is 0) under a transfer\n"
  "function: the scene's (for SCENE.json), a preset, points, or the scene format's default ramp.\n"
  "VOLUME: any format a scene file takes (.vti, .mhd, .mha, .nii, .nii.gz, .nrrd, .nhdr, .vtk,\n"
  "a DICOM folder).\n"
  "\n"
  "options:\n"
  "  --array NAME        the point array of VOLUME (default: its active scalars)\n"
  "  --bins N            histogram bins, 1 to 1024; default 16\n"
  "  --preset NAME       the transfer function of a preset: ct-bone, ct-soft-tissue, mri,\n"
  "                      label-map\n"
  "  --opacity S:A,...   opacity points, scalars increasing, opacities in [0, 1]\n"
  "  --json              print JSON instead of text\n"
  "  -v, --verbose       let VTK's and the readers' messages through to stderr\n"
  "\n"
  "Exit status: 0 success, 2 bad command line, 1 any other error.\n";

const char* const BenchHelp =
  "\n"
  "hybridvr bench runs the benchmark of a hybridvr source checkout,\n"
  "Testing/Benchmark/benchmark.py, with /usr/bin/python3, --build set to the folder above this\n"
  "program (unless given) and every other option passed on as it is; its exit status is the\n"
  "benchmark's. $HYBRIDVR_BENCHMARK_SCRIPT names another benchmark.py. The benchmark's own\n"
  "options follow.\n"
  "\n";

std::string Lower(std::string text)
{
  std::transform(text.begin(), text.end(), text.begin(),
    [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return text;
}

std::string Extension(const std::string& path)
{
  return Lower(fs::path(path).extension().string());
}

// Every format OpenImageIO writes (vtkHybridImageFormats), else a UsageError.
void CheckImageFormat(const std::string& path)
{
#ifdef HYBRIDVR_HAVE_OIIO
  const std::string problem = vtkHybridImageFormats::CheckImageFileName(path.c_str());
#else
  const std::string problem = "this build has no image output (HybridVR::IOOIIO was not built)";
#endif
  if (!problem.empty())
  {
    const std::string ext = Extension(path);
    throw UsageError("unsupported output format \"" + (ext.empty() ? std::string("(none)") : ext) +
      "\" for " + path + ": " + problem);
  }
}

Options ParseRender(const std::vector<std::string>& args)
{
  Options options;
  options.Mapper = vtkHybridRenderSetup::GetDefaultMapperName();
  bool mapperGiven = false, outputGiven = false, statsGiven = false, windowGiven = false;
  for (size_t i = 0; i < args.size(); ++i)
  {
    std::string arg = args[i];
    std::string value;
    bool hasInlineValue = false;
    if (arg.rfind("--", 0) == 0)
    {
      const size_t eq = arg.find('=');
      if (eq != std::string::npos)
      {
        value = arg.substr(eq + 1);
        arg = arg.substr(0, eq);
        hasInlineValue = true;
      }
    }
    auto takeValue = [&](const char* name, bool& given) {
      if (given)
      {
        throw UsageError(std::string(name) + " given twice");
      }
      given = true;
      if (hasInlineValue)
      {
        if (value.empty())
        {
          throw UsageError(std::string(name) + " needs a value");
        }
        return value;
      }
      if (i + 1 >= args.size() || args[i + 1].empty() ||
        (args[i + 1][0] == '-' && args[i + 1].size() > 1))
      {
        throw UsageError(std::string(name) + " needs a value");
      }
      return args[++i];
    };
    if (arg == "-o" || arg == "--output")
    {
      options.Output = takeValue("--output", outputGiven);
    }
    else if (arg == "--stats")
    {
      options.Stats = takeValue("--stats", statsGiven);
    }
    else if (arg == "--mapper")
    {
      options.Mapper = takeValue("--mapper", mapperGiven);
    }
    else if (arg == "--window")
    {
      options.Window = takeValue("--window", windowGiven);
    }
    else if ((arg == "-v" || arg == "--verbose") && !hasInlineValue)
    {
      options.Verbose = true;
    }
    else if (arg.size() > 1 && arg[0] == '-')
    {
      throw UsageError("unknown option " + args[i]);
    }
    else if (options.Scene.empty())
    {
      options.Scene = arg;
    }
    else
    {
      throw UsageError("more than one scene file given (" + options.Scene + ", " + arg + ")");
    }
  }
  if (options.Scene.empty())
  {
    throw UsageError("no scene file given");
  }
  if (options.Output.empty())
  {
    throw UsageError("--output is required");
  }
  if (!vtkHybridRenderSetup::IsMapperName(options.Mapper.c_str()))
  {
    throw UsageError("unknown mapper \"" + options.Mapper + "\"; choose one of " +
      vtkHybridRenderSetup::GetMapperNames());
  }
  if (windowGiven && !vtkHybridRenderWindowFactory::IsBackendName(options.Window.c_str()))
  {
    throw UsageError("unknown window backend \"" + options.Window + "\"; choose one of " +
      vtkHybridRenderWindowFactory::GetBackendNames());
  }
  CheckImageFormat(options.Output);
  if (!options.Stats.empty())
  {
    std::error_code ec;
    const fs::path a = fs::absolute(options.Output, ec).lexically_normal();
    const fs::path b = fs::absolute(options.Stats, ec).lexically_normal();
    if (a == b)
    {
      throw UsageError("--output and --stats name the same file");
    }
  }
  return options;
}

//------------------------------------------------------------------------------
// The temporary name of a file: hidden, in the same folder (so that rename() is atomic), with
// the same extension (OpenImageIO picks the format by extension).
std::string TempName(const std::string& path)
{
  const fs::path p = fs::absolute(fs::path(path));
  return (p.parent_path() / (".hybridvr-" + std::to_string(::getpid()) + "-" + p.filename().string()))
    .string();
}

// The folder must exist and take a new file: try one.
void CheckWritable(const std::string& path, const char* what)
{
  std::error_code ec;
  const fs::path p = fs::absolute(fs::path(path), ec);
  const fs::path dir = p.parent_path();
  if (fs::is_directory(p, ec))
  {
    throw RunError(std::string(what) + " " + path + " is a folder");
  }
  // The file is replaced by rename(): a device (/dev/null, as root) or a FIFO would be replaced
  // by a regular file. Only regular files are written over.
  struct stat existing;
  if (::stat(p.c_str(), &existing) == 0 && !S_ISREG(existing.st_mode))
  {
    throw RunError(std::string(what) + " " + path + " is not a regular file (" +
      (S_ISCHR(existing.st_mode)    ? "a character device"
        : S_ISBLK(existing.st_mode) ? "a block device"
        : S_ISFIFO(existing.st_mode) ? "a FIFO"
        : S_ISSOCK(existing.st_mode) ? "a socket"
                                     : "not a file") +
      "); hybridvr writes regular files only");
  }
  if (!fs::exists(dir, ec))
  {
    throw RunError(std::string(what) + " folder does not exist: " + dir.string());
  }
  if (!fs::is_directory(dir, ec))
  {
    throw RunError(std::string(what) + " folder is not a folder: " + dir.string());
  }
  const std::string probe = (dir / (".hybridvr-" + std::to_string(::getpid()) + "-probe")).string();
  const int fd = ::open(probe.c_str(), O_WRONLY | O_CREAT | O_EXCL, 0600);
  if (fd < 0)
  {
    throw RunError(std::string("cannot write to the ") + what + " folder " + dir.string() + ": " +
      std::strerror(errno));
  }
  ::close(fd);
  ::unlink(probe.c_str());
}

Json CameraJson(vtkCamera* camera)
{
  Json j;
  auto vec = [](const double* v) { return Json::array({ v[0], v[1], v[2] }); };
  j["position"] = vec(camera->GetPosition());
  j["focal_point"] = vec(camera->GetFocalPoint());
  j["view_up"] = vec(camera->GetViewUp());
  j["view_angle"] = camera->GetViewAngle();
  j["parallel_projection"] = camera->GetParallelProjection() != 0;
  j["parallel_scale"] = camera->GetParallelScale();
  j["clipping_range"] = Json::array({ camera->GetClippingRange()[0], camera->GetClippingRange()[1] });
  return j;
}

//------------------------------------------------------------------------------
// What the window runs on, for the image's attributes and the statistics.
struct WindowInfo
{
  std::string Backend;     // "egl", "glx", "osmesa"
  std::string Description; // what it runs on
  std::string Renderer;    // GL_RENDERER
};

//------------------------------------------------------------------------------
struct Frame
{
  vtkSmartPointer<vtkImageData> Image; // float RGBA, row 0 at the bottom
  double FrameMs = 0.0;
  double WarmupMs = 0.0;
  Json Statistics;                     // the mapper's own (hybrid), merged into the stats file
  long long Rays = 0;
  Json CameraUsed;
};

double MillisecondsSince(std::chrono::steady_clock::time_point start)
{
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
}

void ThrowIfVTKErrors(vtkHybridOutputWindow* messages, const std::string& what)
{
  if (messages->GetNumberOfErrors() > 0)
  {
    throw RunError(what + ": " + messages->GetFirstError());
  }
}

Frame RenderReference(vtkHybridScene* scene, vtkHybridOutputWindow* messages)
{
  Frame frame;
  vtkSmartPointer<vtkHybridReferenceIntegrator> reference =
    vtkSmartPointer<vtkHybridReferenceIntegrator>::Take(
      vtkHybridRenderSetup::NewReferenceIntegrator(scene, nullptr));
  Stage = "rendering (reference)";
  const auto start = std::chrono::steady_clock::now();
  const int ok = reference->Render();
  frame.FrameMs = MillisecondsSince(start);
  if (!ok)
  {
    throw RunError("the reference integrator failed" +
      (messages->GetNumberOfErrors() ? ": " + std::string(messages->GetFirstError()) : std::string()));
  }
  ThrowIfVTKErrors(messages, "the reference integrator failed");
  frame.Image = reference->GetOutput();
  frame.Rays = static_cast<long long>(reference->GetNumberOfRays());
  frame.CameraUsed = CameraJson(reference->GetCamera());
  frame.Statistics["reference"] = { { "max_estimated_error", reference->GetMaxEstimatedError() },
    { "unconverged_rays", static_cast<long long>(reference->GetNumberOfUnconvergedRays()) },
    { "evaluations", static_cast<long long>(reference->GetNumberOfEvaluations()) } };
  return frame;
}

// What renders the frames of one window: orbit renders many frames with one View.
struct View
{
  vtkSmartPointer<vtkVolumeMapper> Mapper;
  vtkSmartPointer<vtkRenderWindow> Window;
  vtkSmartPointer<vtkRenderer> Renderer;
  vtkSmartPointer<vtkVolume> Volume;
#ifdef HYBRIDVR_HAVE_OIIO
  vtkSmartPointer<vtkHybridFloatCapture> FloatCapture; // outputs that keep float: float32 target
#endif
};

// The mapper, the window, the renderer and the volume of the scene; for an output format that
// keeps float, the renderer draws into a float32 target.
View OpenView(vtkHybridScene* scene, const Options& options, vtkHybridOutputWindow* messages,
  WindowInfo& info)
{
  View view;
  view.Mapper = vtkSmartPointer<vtkVolumeMapper>::Take(
    vtkHybridRenderSetup::NewMapper(options.Mapper.c_str(), scene));
  if (!view.Mapper)
  {
    throw RunError("mapper \"" + options.Mapper + "\" is not available in this build");
  }
  if (!scene->SupportsBlendMode(view.Mapper))
  {
    throw RunError(std::string("the ") + options.Mapper + " mapper cannot render blend_mode \"" +
      scene->GetBlendModeName() + "\"");
  }

  Stage = "creating the OpenGL window";
  view.Window = vtkSmartPointer<vtkRenderWindow>::Take(vtkHybridRenderSetup::NewRenderWindow(
    options.Window.c_str(), scene->GetImageWidth(), scene->GetImageHeight()));
  if (!view.Window)
  {
    throw RunError(OneLine(vtkHybridRenderWindowFactory::GetLastError()));
  }
  info.Backend = vtkHybridRenderWindowFactory::GetLastBackend();
  info.Description = vtkHybridRenderWindowFactory::GetLastDescription();
  info.Renderer = vtkHybridRenderWindowFactory::GetLastRenderer();
  messages->ClearErrors(); // backends that failed before one worked are not our error
  view.Renderer = vtkSmartPointer<vtkRenderer>::New();
  view.Window->AddRenderer(view.Renderer);
  view.Volume = vtkSmartPointer<vtkVolume>::Take(scene->NewVolume(view.Mapper));
  view.Renderer->AddVolume(view.Volume);
  scene->ConfigureRenderer(view.Renderer);
#ifdef HYBRIDVR_HAVE_OIIO
  if (vtkHybridImageFormats::KeepsFloat(options.Output.c_str()))
  {
    view.FloatCapture = vtkSmartPointer<vtkHybridFloatCapture>::New();
    if (!view.FloatCapture->SetRenderer(view.Renderer))
    {
      throw RunError(view.FloatCapture->GetErrorMessage());
    }
  }
#endif
  return view;
}

// The image of the frame just rendered: the float target where there is one, else the window.
vtkSmartPointer<vtkImageData> ReadBack(View& view)
{
  Stage = "reading the image back";
  auto image = vtkSmartPointer<vtkImageData>::New();
#ifdef HYBRIDVR_HAVE_OIIO
  if (view.FloatCapture)
  {
    if (!view.FloatCapture->Capture())
    {
      throw RunError(std::string("cannot read the image back: ") + view.FloatCapture->GetErrorMessage());
    }
    image->DeepCopy(view.FloatCapture->GetOutput());
    return image;
  }
  vtkNew<vtkHybridWindowCapture> capture;
  capture->SetRenderWindow(view.Window);
  capture->SetShouldRender(false); // the timed frame is the one to keep
  if (!capture->Capture())
  {
    throw RunError(std::string("cannot read the image back: ") + capture->GetErrorMessage());
  }
  image->DeepCopy(capture->GetOutput());
#else
  const int w = view.Window->GetSize()[0], h = view.Window->GetSize()[1];
  vtkNew<vtkFloatArray> rgba;
  rgba->SetName("RGBA");
  rgba->SetNumberOfComponents(4);
  rgba->SetNumberOfTuples(static_cast<vtkIdType>(w) * h);
  view.Window->GetRGBAPixelData(0, 0, w - 1, h - 1, 1, rgba);
  image->SetDimensions(w, h, 1);
  image->GetPointData()->SetScalars(rgba);
#endif
  return image;
}

// Renders and waits for the GL to finish; returns the milliseconds it took.
double RenderAndWait(View& view, vtkHybridOutputWindow* messages, const Options& options)
{
  const auto start = std::chrono::steady_clock::now();
  view.Window->Render();
  view.Window->WaitForCompletion();
  const double ms = MillisecondsSince(start);
  ThrowIfVTKErrors(messages, "rendering failed (" + options.Mapper + ")");
  return ms;
}

// One timed frame of the view: the image, the time, the mapper's statistics, the camera.
Frame RenderViewFrame(View& view, const Options& options, vtkHybridOutputWindow* messages)
{
  Frame frame;
  Stage = "rendering (timed frame)";
  frame.FrameMs = RenderAndWait(view, messages, options);
  if (auto* hybrid = vtkHybridVolumeRayCastMapper::SafeDownCast(view.Mapper))
  {
    if (!hybrid->GetLastError().empty())
    {
      throw RunError("rendering failed (hybrid): " + OneLine(hybrid->GetLastError()));
    }
    try
    {
      frame.Statistics = Json::parse(hybrid->GetFrameStatisticsJSON());
    }
    catch (const Json::exception& e)
    {
      throw RunError(std::string("the hybrid mapper's statistics are not JSON: ") + e.what());
    }
  }
  frame.CameraUsed = CameraJson(view.Renderer->GetActiveCamera());
  frame.Image = ReadBack(view);
  ThrowIfVTKErrors(messages, "cannot read the image back");
  return frame;
}

Frame RenderWithWindow(vtkHybridScene* scene, const Options& options,
  vtkHybridOutputWindow* messages, WindowInfo& info)
{
  View view = OpenView(scene, options, messages, info);
  Stage = "rendering (warm-up frame)";
  const double warmupMs = RenderAndWait(view, messages, options);
  Frame frame = RenderViewFrame(view, options, messages);
  frame.WarmupMs = warmupMs;
  return frame;
}

double SampleDistanceUsed(vtkHybridScene* scene, const Frame& frame);

//------------------------------------------------------------------------------
Json Statistics(const Options& options, vtkHybridScene* scene, const WindowInfo& info,
  const Frame& frame)
{
  Json stats;
  stats["mapper"] = options.Mapper;
  stats["window"] = options.Mapper == "reference" ? std::string("none") : info.Backend;
  stats["gl_renderer"] = info.Renderer;
  stats["width"] = scene->GetImageWidth();
  stats["height"] = scene->GetImageHeight();
  stats["frame_ms"] = frame.FrameMs;
  stats["stages_ms"] = { { "ray_determination", 0.0 }, { "upload", 0.0 }, { "slab", 0.0 },
    { "hole_prediction", 0.0 }, { "hole_filling", 0.0 }, { "composite", 0.0 } };
  stats["rays"] = frame.Rays;
  stats["hole_rays"] = 0;
  stats["gpu_samples"] = 0;
  stats["skipped_samples"] = 0;
  stats["shader_features"] = Json::array();
  stats["passes"] = Json::array();
  // The hybrid mapper's own statistics: its counters and stages replace the zeros, its extra
  // keys are added; the frame time stays the one measured here (whole Render() call).
  if (frame.Statistics.is_object())
  {
    for (auto it = frame.Statistics.begin(); it != frame.Statistics.end(); ++it)
    {
      const std::string& key = it.key();
      if (key == "stages_ms" && it->is_object())
      {
        for (auto s = it->begin(); s != it->end(); ++s)
        {
          stats["stages_ms"][s.key()] = *s;
        }
      }
      else if (key == "frame_ms")
      {
        stats["mapper_frame_ms"] = *it;
      }
      else if (key == "mapper" || key == "window" || key == "gl_renderer" || key == "width" ||
        key == "height")
      {
        continue;
      }
      else
      {
        stats[key] = *it;
      }
    }
  }
  stats["warmup_ms"] = frame.WarmupMs;
  stats["window_description"] = info.Description;
  stats["scene"] = fs::absolute(options.Scene).lexically_normal().string();
  stats["volume"] = scene->GetVolumeFileName();
  stats["array"] = scene->GetArrayName();
  stats["blend_mode"] = scene->GetBlendModeName();
  stats["sample_distance"] = scene->GetSampleDistance();
  stats["sample_distance_used"] = SampleDistanceUsed(scene, frame);
  stats["slab_steps"] = stats.contains("slab_steps") ? stats["slab_steps"] : Json(scene->GetSlabSteps());
  stats["image_sample_distance"] = scene->GetImageSampleDistance();
  stats["camera"] = frame.CameraUsed;
  stats["hybridvr_version"] = HYBRIDVR_VERSION;
  stats["vtk_version"] = vtkVersion::GetVTKVersion();
  return stats;
}

void WriteImage(const Frame& frame, const std::string& path, const Options& options,
  const WindowInfo& info, const Json& camera)
{
#ifdef HYBRIDVR_HAVE_OIIO
  vtkNew<vtkOIIOImageWriter> writer;
  // Formats without an alpha channel get RGB, the volume over the background.
  const vtkSmartPointer<vtkImageData> image = vtkSmartPointer<vtkImageData>::Take(
    vtkHybridImageFormats::NewImageForFile(frame.Image, options.Output.c_str()));
  writer->SetInputData(image ? image.GetPointer() : frame.Image.GetPointer());
  writer->SetFileName(path.c_str());
  writer->SetAttribute("hybridvr:camera", camera.dump().c_str());
  writer->SetAttribute("hybridvr:mapper", options.Mapper.c_str());
  writer->SetAttribute(
    "hybridvr:window", options.Mapper == "reference" ? "none" : info.Backend.c_str());
  writer->SetAttribute("hybridvr:frame_ms", frame.FrameMs);
  writer->SetAttribute("hybridvr:gl_renderer", info.Renderer.c_str());
  writer->SetAttribute("hybridvr:version", HYBRIDVR_VERSION);
  if (!writer->Write())
  {
    throw RunError("cannot write " + options.Output + ": " + OneLine(writer->GetErrorMessage()));
  }
#else
  (void)frame;
  (void)path;
  (void)info;
  (void)camera;
  throw RunError("cannot write " + options.Output +
    ": this build has no image output (HybridVR::IOOIIO was not built)");
#endif
}

// Everything that can be checked before any work: the output folders, the output format.
void CheckOutputs(const Options& options)
{
  Stage = "checking the output";
  CheckWritable(options.Output, "output");
  if (!options.Stats.empty())
  {
    CheckWritable(options.Stats, "statistics");
  }
#ifdef HYBRIDVR_HAVE_OIIO
  if (!vtkOIIOImageWriter::CanWriteFile(options.Output.c_str()))
  {
    throw UsageError("OpenImageIO cannot write " + Extension(options.Output) + " files here");
  }
#endif
}

// A JSON file under its temporary name (see WriteFiles); returns that name.
std::string WriteTemporaryJson(const std::string& path, const Json& json)
{
  const std::string temporary = TempName(path);
  std::snprintf(TempStatsPath, sizeof(TempStatsPath), "%s", temporary.c_str());
  std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
  out << json.dump(2) << "\n";
  out.close();
  if (!out)
  {
    throw RunError("cannot write " + path + ": " + std::strerror(errno));
  }
  return temporary;
}

// The scene of the command line, loaded (VTK's messages of the readers are in its message).
void LoadScene(vtkHybridScene* scene, const Options& options, vtkHybridOutputWindow* messages)
{
  Stage = "loading the scene";
  if (!scene->LoadFile(options.Scene.c_str()))
  {
    throw RunError(scene->GetErrorMessage());
  }
  messages->ClearErrors(); // what the readers said is in the scene's message already
}

void RemoveTemporaries();

// A SIGINT or SIGTERM that came while the files were written: remove them, say so, die of it.
void ThrowIfInterrupted()
{
  const int sig = PendingSignal;
  if (!sig)
  {
    return;
  }
  RemoveTemporaries();
  WriteAll(ErrorFd, "hybridvr: error: interrupted while ");
  WriteAll(ErrorFd, Stage);
  WriteAll(ErrorFd, "\n");
  DieOfSignal(sig);
}

// While it lives, SIGINT and SIGTERM wait for ThrowIfInterrupted() (see PendingSignal).
class ScopedDeferSignals
{
public:
  ScopedDeferSignals() { Writing = 1; }
  ~ScopedDeferSignals()
  {
    Writing = 0;
    if (PendingSignal && !std::uncaught_exceptions())
    {
      ThrowIfInterrupted();
    }
  }
  ScopedDeferSignals(const ScopedDeferSignals&) = delete;
  void operator=(const ScopedDeferSignals&) = delete;
};

// The files: temporary names first (removed by the signal handler if the process dies),
// renamed when both are complete.
void WriteFiles(
  const Options& options, vtkHybridScene* scene, const WindowInfo& info, const Frame& frame)
{
  ScopedDeferSignals deferred;
  Stage = "writing the image";
  const std::string tempImage = TempName(options.Output);
  std::snprintf(TempImagePath, sizeof(TempImagePath), "%s", tempImage.c_str());
  WriteImage(frame, tempImage, options, info, frame.CameraUsed);
  ThrowIfInterrupted();
  std::string tempStats;
  if (!options.Stats.empty())
  {
    Stage = "writing the statistics";
    tempStats = WriteTemporaryJson(options.Stats, Statistics(options, scene, info, frame));
  }
  ThrowIfInterrupted();
  Stage = "renaming the files";
  if (std::rename(tempImage.c_str(), options.Output.c_str()) != 0)
  {
    throw RunError("cannot write " + options.Output + ": " + std::strerror(errno));
  }
  TempImagePath[0] = '\0';
  if (!tempStats.empty())
  {
    if (std::rename(tempStats.c_str(), options.Stats.c_str()) != 0)
    {
      const std::string why = std::strerror(errno);
      ::unlink(options.Output.c_str());
      throw RunError("cannot write " + options.Stats + ": " + why);
    }
    TempStatsPath[0] = '\0';
  }
}

// The sample distance a frame used, where the mapper says (the hybrid mapper raises it for a
// frame that would take more than its MaximumSamplesPerFrame); the scene's otherwise.
double SampleDistanceUsed(vtkHybridScene* scene, const Frame& frame)
{
  const auto it = frame.Statistics.find("sample_distance");
  if (frame.Statistics.is_object() && it != frame.Statistics.end() && it->is_number())
  {
    return it->get<double>();
  }
  return scene->GetSampleDistance();
}

// One line on stderr when the frame was sampled more coarsely than the scene asked: the image
// is written, but the user is told what it used.
void WarnIfSamplingRaised(vtkHybridScene* scene, const Frame& frame)
{
  const double wanted = scene->GetSampleDistance();
  const double used = SampleDistanceUsed(scene, frame);
  if (used > wanted * (1.0 + 1e-9))
  {
    std::ostringstream line;
    line.precision(6);
    line << "hybridvr: warning: \"sampling.sample_distance\" " << wanted
         << " would take more samples than the mapper's limit per frame "
            "(MaximumSamplesPerFrame); the frame used "
         << used << "\n";
    WriteAll(ErrorFd, line.str().c_str());
  }
}

// hybridvr render: check, load, render one frame, write. Throws on failure.
void Render(const Options& options)
{
  CheckOutputs(options);
  vtkNew<vtkHybridOutputWindow> messages; // VTK's messages are collected, not printed
  messages->SetVerbose(options.Verbose);
  messages->Install();

  vtkNew<vtkHybridScene> scene;
  LoadScene(scene, options, messages);

  WindowInfo info;
  const Frame frame = options.Mapper == "reference" ? RenderReference(scene, messages)
                                                    : RenderWithWindow(scene, options, messages, info);
  if (!frame.Image || frame.Image->GetNumberOfPoints() <= 0)
  {
    throw RunError("rendering produced no image");
  }
  WarnIfSamplingRaised(scene, frame);
  WriteFiles(options, scene, info, frame);
  messages->Uninstall();
}

void RemoveTemporaries()
{
  if (TempImagePath[0])
  {
    ::unlink(TempImagePath);
    TempImagePath[0] = '\0';
  }
  if (TempStatsPath[0])
  {
    ::unlink(TempStatsPath);
    TempStatsPath[0] = '\0';
  }
  if (TempFolderPath[0])
  {
    RemoveFolder(TempFolderPath);
    TempFolderPath[0] = '\0';
  }
}

void PrintError(const std::string& message)
{
  const std::string line = "hybridvr: error: " + OneLine(message) + "\n";
  WriteAll(ErrorFd, line.c_str());
}

// The command line before any work: -1 to go on with `options`, else the exit status (help,
// version and usage errors are answered here).
int ParseCommandLine(std::vector<std::string> args, Options& options)
{
  if (args.empty())
  {
    PrintError("no command given; usage: hybridvr render SCENE.json --output OUT.png [options] "
               "(see hybridvr --help)");
    return 2;
  }
  if (args[0] == "-h" || args[0] == "--help" || args[0] == "help")
  {
    std::cout << Usage << Help;
    return 0;
  }
  if (args[0] == "--version")
  {
    std::cout << "hybridvr " << HYBRIDVR_VERSION << " (VTK " << vtkVersion::GetVTKVersion() << ")\n";
    return 0;
  }
  if (args[0] != "render")
  {
    PrintError("unknown command \"" + args[0] + "\" (the commands are render, orbit, info and "
      "bench; see hybridvr --help)");
    return 2;
  }
  args.erase(args.begin());
  if (std::find(args.begin(), args.end(), "--help") != args.end() ||
    std::find(args.begin(), args.end(), "-h") != args.end())
  {
    std::cout << Usage << Help;
    return 0;
  }
  try
  {
    options = ParseRender(args);
  }
  catch (const UsageError& e)
  {
    PrintError(std::string(e.what()) + " (see hybridvr --help)");
    return 2;
  }
  return -1;
}

// While it lives, stderr is /dev/null (the drivers and VTK write there directly) and the final
// line goes to the real stderr (ErrorFd); nothing changes when `verbose`.
class ScopedQuietStderr
{
public:
  explicit ScopedQuietStderr(bool verbose)
  {
    if (verbose)
    {
      return;
    }
    this->Saved = ::dup(STDERR_FILENO);
    const int devnull = ::open("/dev/null", O_WRONLY);
    if (this->Saved >= 0 && devnull >= 0)
    {
      ::fflush(stderr);
      ::dup2(devnull, STDERR_FILENO);
      ErrorFd = this->Saved;
    }
    if (devnull >= 0)
    {
      ::close(devnull);
    }
  }
  ~ScopedQuietStderr()
  {
    std::cerr.flush();
    if (this->Saved >= 0)
    {
      ::fflush(stderr);
      ::dup2(this->Saved, STDERR_FILENO);
      ::close(this->Saved);
      ErrorFd = STDERR_FILENO;
    }
  }

private:
  int Saved = -1;
  ScopedQuietStderr(const ScopedQuietStderr&) = delete;
  void operator=(const ScopedQuietStderr&) = delete;
};

// Run a command's work, and turn any failure into the one line on stderr and the exit status.
int RunAndReport(const std::function<void()>& work)
{
  int status = 0;
  try
  {
    work();
  }
  catch (const UsageError& e)
  {
    RemoveTemporaries();
    PrintError(std::string(e.what()) + " (see hybridvr --help)");
    status = 2;
  }
  catch (const std::bad_alloc&)
  {
    RemoveTemporaries();
    PrintError(std::string("out of memory while ") + Stage);
    status = 1;
  }
  catch (const std::exception& e)
  {
    RemoveTemporaries();
    PrintError(e.what());
    status = 1;
  }
  if (PendingSignal)
  {
    DieOfSignal(PendingSignal); // a signal deferred while writing, then the write failed
  }
  vtkOutputWindow::SetInstance(nullptr);
  return status;
}

int RenderAndReport(const Options& options)
{
  return RunAndReport([&] { Render(options); });
}

void InstallSignalHandlers()
{
  for (int sig : { SIGSEGV, SIGBUS, SIGFPE, SIGILL, SIGABRT, SIGINT, SIGTERM })
  {
    std::signal(sig, hybridvrSignalHandler);
  }
}

//==============================================================================
// The commands beside render: orbit, info, bench.

bool IsNumber(const std::string& text)
{
  char* end = nullptr;
  std::strtod(text.c_str(), &end);
  return !text.empty() && end && *end == '\0';
}

// Takes "--name VALUE", "--name=VALUE" or "ALIAS VALUE" out of args; false when absent.
bool TakeOption(
  std::vector<std::string>& args, const std::string& name, const std::string& alias, std::string& value)
{
  bool found = false;
  for (size_t i = 0; i < args.size();)
  {
    const bool inlineValue = args[i].rfind(name + "=", 0) == 0;
    if (!inlineValue && args[i] != name && (alias.empty() || args[i] != alias))
    {
      ++i;
      continue;
    }
    if (found)
    {
      throw UsageError(name + " given twice");
    }
    found = true;
    if (inlineValue)
    {
      value = args[i].substr(name.size() + 1);
      args.erase(args.begin() + i);
    }
    else
    {
      const bool hasValue = i + 1 < args.size() && !args[i + 1].empty() &&
        (args[i + 1][0] != '-' || args[i + 1].size() == 1 || IsNumber(args[i + 1]));
      if (!hasValue)
      {
        throw UsageError(name + " needs a value");
      }
      value = args[i + 1];
      args.erase(args.begin() + i, args.begin() + i + 2);
    }
    if (value.empty())
    {
      throw UsageError(name + " needs a value");
    }
  }
  return found;
}

// Takes a flag out of args; whether it was there.
bool TakeFlag(std::vector<std::string>& args, const std::string& name, const std::string& alias)
{
  const size_t before = args.size();
  args.erase(std::remove_if(args.begin(), args.end(),
               [&](const std::string& a) { return a == name || (!alias.empty() && a == alias); }),
    args.end());
  return args.size() != before;
}

std::string NumberText(double value)
{
  std::ostringstream os;
  os << std::setprecision(6) << value;
  return os.str();
}

// A number option: finite, in [lo, hi] (or (lo, hi] when lowOpen), an integer when asked.
double ParseNumberOption(
  const std::string& name, const std::string& text, double lo, double hi, bool integer, bool lowOpen)
{
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  const bool whole = !text.empty() && end && *end == '\0';
  if (!whole || !std::isfinite(v) || v > hi || (lowOpen ? !(v > lo) : v < lo) ||
    (integer && v != std::floor(v)))
  {
    throw UsageError(name + " must be " + (integer ? "an integer" : "a number") + " in " +
      (lowOpen ? "(" : "[") + NumberText(lo) + ", " + NumberText(hi) + "], got \"" + text + "\"");
  }
  return v;
}

bool HasHelp(const std::vector<std::string>& args)
{
  return std::find(args.begin(), args.end(), "--help") != args.end() ||
    std::find(args.begin(), args.end(), "-h") != args.end();
}

// Progress of a command on the real stderr: one line per step, or one line rewritten on a terminal.
void ReportProgress(const char* command, int done, int total)
{
  const bool terminal = ::isatty(ErrorFd) != 0;
  std::ostringstream line;
  line << (terminal ? "\r" : "") << "hybridvr " << command << ": frame " << done << " of " << total
       << " (" << (100LL * done / total) << "%)";
  if (!terminal || done == total)
  {
    line << "\n";
  }
  WriteAll(ErrorFd, line.str().c_str());
}

//------------------------------------------------------------------------------
// The file names of an orbit's frames: FOLDER/BEFORE<number>AFTER, the number Width digits
// wide (zero-padded when Zero).
struct FramePattern
{
  std::string Folder;
  std::string Before;
  std::string After;
  int Width = 4;
  bool Zero = true;
};

// --output as a printf pattern (%d, %4d, %04d in the file name) or a plain name, which gets
// _0000 before its extension.
FramePattern ParseFramePattern(const std::string& output, int frames)
{
  const fs::path path(output);
  FramePattern pattern;
  pattern.Folder = path.parent_path().string();
  const std::string name = path.filename().string();
  if (pattern.Folder.find('%') != std::string::npos)
  {
    throw UsageError("--output " + output + ": only the file name may hold a %d pattern");
  }
  const size_t percent = name.find('%');
  if (percent == std::string::npos)
  {
    pattern.Before = path.stem().string() + "_";
    pattern.After = path.extension().string();
    pattern.Width = std::max<int>(4, static_cast<int>(std::to_string(frames - 1).size()));
    return pattern;
  }
  size_t i = percent + 1;
  pattern.Zero = i < name.size() && name[i] == '0';
  i += pattern.Zero ? 1 : 0;
  const size_t digits = i;
  while (i < name.size() && std::isdigit(static_cast<unsigned char>(name[i])))
  {
    ++i;
  }
  pattern.Width = i > digits ? std::min(9, std::stoi(name.substr(digits, std::min<size_t>(i - digits, 2)))) : 0;
  if (i >= name.size() || name[i] != 'd' || name.find('%', i) != std::string::npos)
  {
    throw UsageError("--output " + output + ": a frame pattern is one %d, %4d or %04d in the file "
                                            "name (e.g. frames/f%04d.png)");
  }
  pattern.Before = name.substr(0, percent);
  pattern.After = name.substr(i + 1);
  return pattern;
}

std::string FramePath(const FramePattern& pattern, int index)
{
  std::ostringstream name;
  name << pattern.Before << std::setfill(pattern.Zero ? '0' : ' ') << std::setw(pattern.Width)
       << index << pattern.After;
  return pattern.Folder.empty() ? name.str() : (fs::path(pattern.Folder) / name.str()).string();
}

struct OrbitOptions
{
  Options Render; // the scene, --output (the frames), --stats, --mapper, --window, --verbose
  FramePattern Frames;
  int NumberOfFrames = 36;
  double Degrees = 360.0;
  double Elevation = 0.0;
  std::string Animation;
  double FramesPerSecond = 12.0;
  bool Quiet = false;
};

OrbitOptions ParseOrbit(std::vector<std::string> args)
{
  OrbitOptions orbit;
  std::string value;
  if (TakeOption(args, "--frames", "", value))
  {
    orbit.NumberOfFrames = static_cast<int>(ParseNumberOption("--frames", value, 1, 100000, true, false));
  }
  if (TakeOption(args, "--degrees", "", value))
  {
    orbit.Degrees = ParseNumberOption("--degrees", value, -3600, 3600, false, false);
  }
  if (TakeOption(args, "--elevation", "", value))
  {
    orbit.Elevation = ParseNumberOption("--elevation", value, -89, 89, false, false);
  }
  const bool fpsGiven = TakeOption(args, "--fps", "", value);
  if (fpsGiven)
  {
    orbit.FramesPerSecond = ParseNumberOption("--fps", value, 0, 100, false, true);
  }
  if (TakeOption(args, "--animation", "", orbit.Animation))
  {
#ifdef HYBRIDVR_HAVE_OIIO
    const std::string problem = vtkHybridImageFormats::CheckAnimationFileName(orbit.Animation.c_str());
#else
    const std::string problem = "this build has no image output (HybridVR::IOOIIO was not built)";
#endif
    if (!problem.empty())
    {
      throw UsageError("--animation " + orbit.Animation + ": " + problem);
    }
  }
  else if (fpsGiven)
  {
    throw UsageError("--fps is the frame rate of --animation, which is not given");
  }
  orbit.Quiet = TakeFlag(args, "--quiet", "-q");
  orbit.Render = ParseRender(args);
  if (orbit.Render.Mapper == "reference")
  {
    throw UsageError("orbit renders its frames in one window: choose --mapper hybrid, vtk-gpu or "
                     "vtk-cpu (reference has no window)");
  }
  orbit.Frames = ParseFramePattern(orbit.Render.Output, orbit.NumberOfFrames);
  if (!orbit.Animation.empty() && !orbit.Render.Stats.empty() &&
    fs::absolute(orbit.Animation).lexically_normal() == fs::absolute(orbit.Render.Stats).lexically_normal())
  {
    throw UsageError("--animation and --stats name the same file");
  }
  return orbit;
}

// hybridvr orbit: the frames go to a hidden folder beside them, the animation and statistics
// to temporary names; everything is renamed into place once the last frame is written.
void Orbit(const OrbitOptions& orbit)
{
  const Options& options = orbit.Render;
  CheckOutputs(options);
  if (!orbit.Animation.empty())
  {
    CheckWritable(orbit.Animation, "animation");
  }
  vtkNew<vtkHybridOutputWindow> messages;
  messages->SetVerbose(options.Verbose);
  messages->Install();
  vtkNew<vtkHybridScene> scene;
  LoadScene(scene, options, messages);

  WindowInfo info;
  View view = OpenView(scene, options, messages, info);
  vtkCamera* camera = view.Renderer->GetActiveCamera();
  view.Renderer->SetNearClippingPlaneTolerance(0.001); // as the scene's: near >= far / 1000
  if (orbit.Elevation != 0.0)
  {
    camera->Elevation(orbit.Elevation); // the view up stays the scene's: the orbit's axis
    view.Renderer->ResetCameraClippingRange();
  }

  const fs::path folder = fs::absolute(orbit.Frames.Folder.empty() ? fs::path(".") : fs::path(orbit.Frames.Folder)) /
    (".hybridvr-" + std::to_string(::getpid()) + "-orbit");
  if (::mkdir(folder.c_str(), 0700) != 0)
  {
    throw RunError("cannot create the folder " + folder.string() + ": " + std::strerror(errno));
  }
  std::snprintf(TempFolderPath, sizeof(TempFolderPath), "%s", folder.c_str());
#ifdef HYBRIDVR_HAVE_OIIO
  vtkNew<vtkHybridAnimationWriter> animation;
  animation->SetFramesPerSecond(orbit.FramesPerSecond);
#endif
  Json frames = Json::array();
  Stage = "rendering (warm-up frame)";
  RenderAndWait(view, messages, options);
  const double step = orbit.Degrees / orbit.NumberOfFrames;
  for (int i = 0; i < orbit.NumberOfFrames; ++i)
  {
    if (i > 0)
    {
      camera->Azimuth(step);
      view.Renderer->ResetCameraClippingRange();
    }
    const Frame frame = RenderViewFrame(view, options, messages);
    Options frameOptions = options;
    frameOptions.Output = FramePath(orbit.Frames, i);
    Stage = "writing the frames";
    WriteImage(frame, (folder / fs::path(frameOptions.Output).filename()).string(), frameOptions,
      info, frame.CameraUsed);
#ifdef HYBRIDVR_HAVE_OIIO
    if (!orbit.Animation.empty() && !animation->AddFrame(frame.Image))
    {
      throw RunError("cannot write " + orbit.Animation + ": " + animation->GetErrorMessage());
    }
#endif
    if (!options.Stats.empty())
    {
      Json stats = Statistics(frameOptions, scene, info, frame);
      stats["file"] = fs::absolute(frameOptions.Output).lexically_normal().string();
      stats["azimuth_degrees"] = i * step;
      stats["elevation_degrees"] = orbit.Elevation;
      frames.push_back(stats);
    }
    if (!orbit.Quiet)
    {
      ReportProgress("orbit", i + 1, orbit.NumberOfFrames);
    }
  }
  std::string temporaryStats;
  if (!options.Stats.empty())
  {
    Stage = "writing the statistics";
    temporaryStats = WriteTemporaryJson(options.Stats, Json{ { "command", "orbit" }, { "frames", frames } });
  }
#ifdef HYBRIDVR_HAVE_OIIO
  if (!orbit.Animation.empty())
  {
    Stage = "writing the animation";
    animation->SetFileName(orbit.Animation.c_str());
    if (!animation->Write())
    {
      throw RunError(animation->GetErrorMessage());
    }
  }
#endif
  Stage = "renaming the files";
  for (int i = 0; i < orbit.NumberOfFrames; ++i)
  {
    const std::string target = FramePath(orbit.Frames, i);
    if (std::rename((folder / fs::path(target).filename()).c_str(), target.c_str()) != 0)
    {
      throw RunError("cannot write " + target + ": " + std::strerror(errno));
    }
  }
  RemoveFolder(TempFolderPath);
  TempFolderPath[0] = '\0';
  if (!temporaryStats.empty() && std::rename(temporaryStats.c_str(), options.Stats.c_str()) != 0)
  {
    throw RunError("cannot write " + options.Stats + ": " + std::strerror(errno));
  }
  TempStatsPath[0] = '\0';
  messages->Uninstall();
}

//------------------------------------------------------------------------------
struct InfoOptions
{
  std::string Input;
  std::string Array;
  std::string Preset;
  std::string Opacity;
  int Bins = 16;
  bool AsJson = false;
  bool Verbose = false;
};

// "S:A,S:A,..." into opacity points (their order and ranges are checked by Apply()).
void ParseOpacityPoints(const std::string& text, vtkHybridTransferFunction* tf)
{
  std::stringstream points(text);
  std::string point;
  while (std::getline(points, point, ','))
  {
    const size_t colon = point.find(':');
    if (colon == std::string::npos || !IsNumber(point.substr(0, colon)) ||
      !IsNumber(point.substr(colon + 1)))
    {
      throw UsageError("--opacity takes points SCALAR:OPACITY separated by commas (e.g. "
                       "0:0,40:0,120:0.5), got \"" + point + "\"");
    }
    tf->AddOpacityPoint(std::strtod(point.substr(0, colon).c_str(), nullptr),
      std::strtod(point.substr(colon + 1).c_str(), nullptr));
  }
  if (!tf->Check())
  {
    throw UsageError(std::string("--opacity: ") + tf->GetErrorMessage());
  }
}

InfoOptions ParseInfo(std::vector<std::string> args)
{
  InfoOptions info;
  std::string value;
  TakeOption(args, "--array", "", info.Array);
  if (TakeOption(args, "--bins", "", value))
  {
    info.Bins = static_cast<int>(ParseNumberOption("--bins", value, 1, 1024, true, false));
  }
  if (TakeOption(args, "--preset", "", info.Preset) &&
    !vtkHybridTransferFunction::IsPresetName(info.Preset.c_str()))
  {
    throw UsageError("unknown preset \"" + info.Preset + "\"; choose one of " +
      vtkHybridTransferFunction::GetPresetNames());
  }
  if (TakeOption(args, "--opacity", "", info.Opacity))
  {
    vtkNew<vtkHybridTransferFunction> tf;
    ParseOpacityPoints(info.Opacity, tf);
  }
  if (!info.Preset.empty() && !info.Opacity.empty())
  {
    throw UsageError("give --preset or --opacity, not both");
  }
  info.AsJson = TakeFlag(args, "--json", "");
  info.Verbose = TakeFlag(args, "--verbose", "-v");
  for (const std::string& arg : args)
  {
    if (arg.size() > 1 && arg[0] == '-')
    {
      throw UsageError("unknown option " + arg);
    }
    if (!info.Input.empty())
    {
      throw UsageError("more than one input given (" + info.Input + ", " + arg + ")");
    }
    info.Input = arg;
  }
  if (info.Input.empty())
  {
    throw UsageError("no volume or scene file given");
  }
  if (!info.Array.empty() && Extension(info.Input) == ".json")
  {
    throw UsageError("--array is for a volume file; a scene names its array in \"volume.array\"");
  }
  return info;
}

// The volume as the mappers see it: a scene file, or a volume file in a scene of defaults.
void LoadInfoInput(vtkHybridScene* scene, const InfoOptions& info)
{
  Stage = "loading the volume";
  if (Extension(info.Input) == ".json")
  {
    if (!scene->LoadFile(info.Input.c_str()))
    {
      throw RunError(scene->GetErrorMessage());
    }
    return;
  }
  Json volume = { { "file", fs::absolute(info.Input).lexically_normal().string() } };
  volume["array"] = info.Array.empty() ? Json() : Json(info.Array);
  if (!scene->LoadString(Json{ { "volume", volume } }.dump().c_str(), nullptr))
  {
    std::string message = scene->GetErrorMessage();
    const std::string prefix = "scene: ";
    throw RunError(message.rfind(prefix, 0) == 0 ? message.substr(prefix.size()) : message);
  }
}

void PrintInfoText(std::ostream& os, const Json& j)
{
  const Json& v = j["volume"];
  auto triple = [](const Json& a, const char* sep) {
    return NumberText(a[0].get<double>()) + sep + NumberText(a[1].get<double>()) + sep +
      NumberText(a[2].get<double>());
  };
  os << "file:          " << v["file"].get<std::string>() << "\n";
  os << "array:         " << v["array"].get<std::string>() << " (" << v["type"].get<std::string>()
     << ", 1 component)\n";
  os << "dimensions:    " << triple(v["dimensions"], " x ") << " = " << v["voxels"].get<long long>()
     << " voxels\n";
  os << "spacing:       " << triple(v["spacing"], " x ") << "\n";
  os << "origin:        " << triple(v["origin"], ", ") << "\n";
  const Json& b = v["world_bounds"];
  os << "world bounds:  [" << NumberText(b[0].get<double>()) << ", " << NumberText(b[1].get<double>())
     << "] x [" << NumberText(b[2].get<double>()) << ", " << NumberText(b[3].get<double>()) << "] x ["
     << NumberText(b[4].get<double>()) << ", " << NumberText(b[5].get<double>()) << "]\n";
  const Json& s = j["scalars"];
  os << "range:         " << NumberText(s["minimum"].get<double>()) << " to "
     << NumberText(s["maximum"].get<double>()) << " (mean " << NumberText(s["mean"].get<double>())
     << ", standard deviation " << NumberText(s["standard_deviation"].get<double>()) << "; "
     << s["non_finite_voxels"].get<long long>() << " non-finite voxels)\n";
  os << "percentiles:  ";
  for (auto it = s["percentiles"].begin(); it != s["percentiles"].end(); ++it)
  {
    os << " " << it.key() << "%: " << NumberText(it->get<double>());
  }
  os << "\n";
  const Json& h = j["histogram"];
  os << "histogram:     " << h.size() << " bins\n";
  const long long voxels = v["voxels"].get<long long>();
  for (const Json& bin : h)
  {
    const long long count = bin["count"].get<long long>();
    const double fraction = voxels > 0 ? static_cast<double>(count) / voxels : 0.0;
    os << "  [" << std::setw(11) << NumberText(bin["low"].get<double>()) << ", " << std::setw(11)
       << NumberText(bin["high"].get<double>()) << "] " << std::setw(11) << count << " "
       << std::setw(6) << std::fixed << std::setprecision(2) << 100.0 * fraction << "% "
       << std::string(static_cast<size_t>(std::lround(40.0 * fraction)), '#') << "\n";
    os.unsetf(std::ios::fixed);
  }
  const Json& e = j["empty_space"];
  os << "transfer function: " << e["transfer_function"].get<std::string>() << "\n";
  os << "empty space:   " << std::fixed << std::setprecision(2) << 100.0 * e["fraction"].get<double>()
     << "% of the voxels have opacity 0\n";
  os.unsetf(std::ios::fixed);
}

// hybridvr info: the statistics of the volume and its empty space, as text or JSON on stdout.
void Info(const InfoOptions& info)
{
  vtkNew<vtkHybridOutputWindow> messages;
  messages->SetVerbose(info.Verbose);
  messages->Install();
  vtkNew<vtkHybridScene> scene;
  LoadInfoInput(scene, info);
  vtkImageData* image = scene->GetVolumeData();

  Stage = "computing the statistics";
  vtkNew<vtkHybridVolumeStatistics> stats;
  stats->SetInputData(image);
  stats->SetNumberOfBins(info.Bins);
  if (!stats->Update())
  {
    throw RunError(std::string(scene->GetVolumeFileName()) + ": " + stats->GetErrorMessage());
  }

  vtkNew<vtkHybridTransferFunction> tf;
  vtkNew<vtkVolumeProperty> property;
  std::string tfName;
  if (!info.Preset.empty())
  {
    if (!tf->SetPreset(info.Preset.c_str(), stats) || !tf->Apply(property))
    {
      throw RunError(std::string("--preset ") + info.Preset + ": " + tf->GetErrorMessage());
    }
    tfName = std::string("the ") + tf->GetPresetName() + " preset";
  }
  else if (!info.Opacity.empty())
  {
    ParseOpacityPoints(info.Opacity, tf);
    tf->Apply(property);
    tfName = "the --opacity points (" + std::to_string(tf->GetNumberOfOpacityPoints()) + ")";
  }
  vtkPiecewiseFunction* opacity = !tfName.empty() ? property->GetScalarOpacity()
                                                  : scene->GetVolumeProperty()->GetScalarOpacity();
  if (tfName.empty())
  {
    tfName = Extension(info.Input) == ".json"
      ? "the scene's opacity"
      : "the scene format's default opacity (a ramp from 0 at the minimum to 1 at the maximum)";
  }
  const double empty = stats->ComputeEmptyFraction(opacity);
  if (empty < 0.0)
  {
    throw RunError(stats->GetErrorMessage());
  }

  auto vec = [](const double* d, int n) {
    Json a = Json::array();
    for (int i = 0; i < n; ++i)
    {
      a.push_back(d[i]);
    }
    return a;
  };
  int dims[3];
  image->GetDimensions(dims);
  double bounds[6];
  scene->GetWorldBounds(bounds);
  Json j;
  j["volume"] = { { "file", scene->GetVolumeFileName() }, { "array", stats->GetArrayName() },
    { "type", stats->GetScalarTypeName() }, { "dimensions", { dims[0], dims[1], dims[2] } },
    { "voxels", stats->GetNumberOfVoxels() }, { "spacing", vec(image->GetSpacing(), 3) },
    { "origin", vec(image->GetOrigin(), 3) }, { "world_bounds", vec(bounds, 6) } };
  Json percentiles;
  for (const double p : { 1.0, 5.0, 25.0, 50.0, 75.0, 95.0, 99.0 })
  {
    percentiles[NumberText(p)] = stats->GetPercentile(p);
  }
  j["scalars"] = { { "minimum", stats->GetMinimum() }, { "maximum", stats->GetMaximum() },
    { "mean", stats->GetMean() }, { "standard_deviation", stats->GetStandardDeviation() },
    { "non_finite_voxels", stats->GetNumberOfNonFiniteVoxels() }, { "percentiles", percentiles } };
  j["histogram"] = Json::array();
  for (int b = 0; b < stats->GetNumberOfHistogramBins(); ++b)
  {
    j["histogram"].push_back({ { "low", stats->GetHistogramBinLow(b) },
      { "high", stats->GetHistogramBinHigh(b) }, { "count", stats->GetHistogramCount(b) } });
  }
  j["empty_space"] = { { "transfer_function", tfName }, { "fraction", empty } };
  if (info.AsJson)
  {
    std::cout << j.dump(2) << "\n";
  }
  else
  {
    PrintInfoText(std::cout, j);
  }
  std::cout.flush();
  messages->Uninstall();
}

//------------------------------------------------------------------------------
// The folder of this program (/proc/self/exe), "" when unknown.
fs::path ProgramFolder()
{
  std::error_code ec;
  const fs::path self = fs::read_symlink("/proc/self/exe", ec);
  return ec ? fs::path() : self.parent_path();
}

// hybridvr bench: python3 benchmark.py --build <this program's folder>/.. ARGS, in place of
// this process.
int Bench(const std::vector<std::string>& args)
{
  const char* fromEnvironment = std::getenv("HYBRIDVR_BENCHMARK_SCRIPT");
  const std::string script =
    fromEnvironment && *fromEnvironment ? fromEnvironment : HYBRIDVR_BENCHMARK_SCRIPT;
  if (HasHelp(args))
  {
    std::cout << "usage: hybridvr bench [benchmark options]\n" << BenchHelp;
    std::cout.flush();
  }
  std::error_code ec;
  if (script.empty() || !fs::is_regular_file(script, ec))
  {
    PrintError("hybridvr bench runs Testing/Benchmark/benchmark.py of a hybridvr source checkout, "
               "which is not at \"" + script + "\"; set HYBRIDVR_BENCHMARK_SCRIPT to its path");
    return 1;
  }
  std::vector<std::string> command = { HYBRIDVR_PYTHON, script };
  const bool buildGiven = std::any_of(args.begin(), args.end(),
    [](const std::string& a) { return a == "--build" || a.rfind("--build=", 0) == 0; });
  if (!buildGiven && !ProgramFolder().empty())
  {
    command.push_back("--build");
    command.push_back(ProgramFolder().parent_path().string());
  }
  command.insert(command.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (std::string& a : command)
  {
    argv.push_back(&a[0]);
  }
  argv.push_back(nullptr);
  std::cout.flush();
  ::execv(command[0].c_str(), argv.data());
  PrintError("cannot run " + command[0] + ": " + std::strerror(errno));
  return 1;
}

bool IsNewCommand(const std::string& name)
{
  return name == "orbit" || name == "info" || name == "bench";
}

// orbit, info and bench: help and usage errors here, then the work with stderr kept quiet.
int RunNewCommand(std::vector<std::string> args)
{
  const std::string command = args[0];
  args.erase(args.begin());
  if (command == "bench")
  {
    return Bench(args);
  }
  if (HasHelp(args))
  {
    std::cout << (command == "orbit" ? OrbitUsage : InfoUsage)
              << (command == "orbit" ? OrbitHelp : InfoHelp);
    return 0;
  }
  OrbitOptions orbit;
  InfoOptions info;
  try
  {
    if (command == "orbit")
    {
      orbit = ParseOrbit(args);
    }
    else
    {
      info = ParseInfo(args);
    }
  }
  catch (const UsageError& e)
  {
    PrintError(std::string(e.what()) + " (see hybridvr " + command + " --help)");
    return 2;
  }
  ScopedQuietStderr quiet(command == "orbit" ? orbit.Render.Verbose : info.Verbose);
  InstallSignalHandlers();
  return RunAndReport([&] {
    if (command == "orbit")
    {
      Orbit(orbit);
    }
    else
    {
      Info(info);
    }
  });
}
} // namespace

int main(int argc, char* argv[])
{
  if (argc > 1 && IsNewCommand(argv[1]))
  {
    return RunNewCommand(std::vector<std::string>(argv + 1, argv + argc));
  }
  Options options;
  const int status = ParseCommandLine(std::vector<std::string>(argv + 1, argv + argc), options);
  if (status >= 0)
  {
    return status;
  }
  ScopedQuietStderr quiet(options.Verbose);
  InstallSignalHandlers();
  return RenderAndReport(options);
}
