// hybridvr: render a scene file (format: Rendering/Scene/README.md) to an image, with statistics.
//
//   hybridvr render SCENE.json --output OUT.(png|exr|tif|tiff)
//                   [--mapper hybrid|vtk-gpu|vtk-cpu|reference] [--stats STATS.json]
//                   [--window auto|egl|glx|osmesa] [--verbose]
//   hybridvr --help | --version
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
#include "vtkHybridWindowCapture.h"
#include "vtkOIIOImageWriter.h"
#endif

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <fcntl.h>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <new>
#include <sstream>
#include <stdexcept>
#include <string>
#include <sys/stat.h>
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
  "usage: hybridvr render SCENE.json --output OUT.(png|exr|tif|tiff)\n"
  "                       [--mapper hybrid|vtk-gpu|vtk-cpu|reference] [--stats STATS.json]\n"
  "                       [--window auto|egl|glx|osmesa] [--verbose]\n"
  "       hybridvr --help | --version\n";

const char* const Help =
  "\n"
  "Renders the volume of a scene file (JSON: volume, transfer_function, blend_mode, shading,\n"
  "camera, image, sampling, volume_matrix) into an image: RGB = the volume over the scene's\n"
  "background, A = accumulated opacity, row 0 = top of the view. .exr and .tif/.tiff keep\n"
  "float32 values, .png is 8-bit.\n"
  "\n"
  "options:\n"
  "  -o, --output FILE   the image to write (.png, .exr, .tif, .tiff); required\n"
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
  const std::string ext = Extension(options.Output);
  if (ext != ".png" && ext != ".exr" && ext != ".tif" && ext != ".tiff")
  {
    throw UsageError("unsupported output format \"" + (ext.empty() ? std::string("(none)") : ext) +
      "\" for " + options.Output + ": use .png, .exr, .tif or .tiff");
  }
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

Frame RenderWithWindow(vtkHybridScene* scene, const Options& options,
  vtkHybridOutputWindow* messages, WindowInfo& info)
{
  Frame frame;
  vtkSmartPointer<vtkVolumeMapper> mapper = vtkSmartPointer<vtkVolumeMapper>::Take(
    vtkHybridRenderSetup::NewMapper(options.Mapper.c_str(), scene));
  if (!mapper)
  {
    throw RunError("mapper \"" + options.Mapper + "\" is not available in this build");
  }
  if (!scene->SupportsBlendMode(mapper))
  {
    throw RunError(std::string("the ") + options.Mapper + " mapper cannot render blend_mode \"" +
      scene->GetBlendModeName() + "\"");
  }

  Stage = "creating the OpenGL window";
  vtkSmartPointer<vtkRenderWindow> window =
    vtkSmartPointer<vtkRenderWindow>::Take(vtkHybridRenderSetup::NewRenderWindow(
      options.Window.c_str(), scene->GetImageWidth(), scene->GetImageHeight()));
  if (!window)
  {
    throw RunError(OneLine(vtkHybridRenderWindowFactory::GetLastError()));
  }
  info.Backend = vtkHybridRenderWindowFactory::GetLastBackend();
  info.Description = vtkHybridRenderWindowFactory::GetLastDescription();
  info.Renderer = vtkHybridRenderWindowFactory::GetLastRenderer();
  messages->ClearErrors(); // backends that failed before one worked are not our error
  vtkNew<vtkRenderer> renderer;
  window->AddRenderer(renderer);
  vtkSmartPointer<vtkVolume> volume = vtkSmartPointer<vtkVolume>::Take(scene->NewVolume(mapper));
  renderer->AddVolume(volume);
  scene->ConfigureRenderer(renderer);

  Stage = "rendering (warm-up frame)";
  auto start = std::chrono::steady_clock::now();
  window->Render();
  window->WaitForCompletion();
  frame.WarmupMs = MillisecondsSince(start);
  ThrowIfVTKErrors(messages, "rendering failed (" + options.Mapper + ")");

  Stage = "rendering (timed frame)";
  start = std::chrono::steady_clock::now();
  window->Render();
  window->WaitForCompletion();
  frame.FrameMs = MillisecondsSince(start);
  ThrowIfVTKErrors(messages, "rendering failed (" + options.Mapper + ")");
  if (auto* hybrid = vtkHybridVolumeRayCastMapper::SafeDownCast(mapper))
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
  frame.CameraUsed = CameraJson(renderer->GetActiveCamera());

  Stage = "reading the image back";
  auto image = vtkSmartPointer<vtkImageData>::New();
#ifdef HYBRIDVR_HAVE_OIIO
  vtkNew<vtkHybridWindowCapture> capture;
  capture->SetRenderWindow(window);
  capture->SetShouldRender(false); // the timed frame is the one to keep
  if (!capture->Capture())
  {
    throw RunError(std::string("cannot read the image back: ") + capture->GetErrorMessage());
  }
  image->DeepCopy(capture->GetOutput());
#else
  const int w = scene->GetImageWidth(), h = scene->GetImageHeight();
  vtkNew<vtkFloatArray> rgba;
  rgba->SetName("RGBA");
  rgba->SetNumberOfComponents(4);
  rgba->SetNumberOfTuples(static_cast<vtkIdType>(w) * h);
  window->GetRGBAPixelData(0, 0, w - 1, h - 1, 1, rgba);
  image->SetDimensions(w, h, 1);
  image->GetPointData()->SetScalars(rgba);
#endif
  ThrowIfVTKErrors(messages, "cannot read the image back");
  frame.Image = image;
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
  writer->SetInputData(frame.Image);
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
    tempStats = TempName(options.Stats);
    std::snprintf(TempStatsPath, sizeof(TempStatsPath), "%s", tempStats.c_str());
    std::ofstream out(tempStats, std::ios::binary | std::ios::trunc);
    out << Statistics(options, scene, info, frame).dump(2) << "\n";
    out.close();
    if (!out)
    {
      throw RunError("cannot write " + options.Stats + ": " + std::strerror(errno));
    }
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

  Stage = "loading the scene";
  vtkNew<vtkHybridScene> scene;
  if (!scene->LoadFile(options.Scene.c_str()))
  {
    throw RunError(scene->GetErrorMessage());
  }
  messages->ClearErrors(); // what the readers said is in the scene's message already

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
    PrintError("unknown command \"" + args[0] + "\" (the command is: hybridvr render SCENE.json "
      "--output OUT.png; see hybridvr --help)");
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

// Render, and turn any failure into the one line on stderr and the exit status.
int RenderAndReport(const Options& options)
{
  int status = 0;
  try
  {
    Render(options);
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
} // namespace

int main(int argc, char* argv[])
{
  Options options;
  const int status = ParseCommandLine(std::vector<std::string>(argv + 1, argv + argc), options);
  if (status >= 0)
  {
    return status;
  }
  ScopedQuietStderr quiet(options.Verbose);
  for (int sig : { SIGSEGV, SIGBUS, SIGFPE, SIGILL, SIGABRT, SIGINT, SIGTERM })
  {
    std::signal(sig, hybridvrSignalHandler);
  }
  return RenderAndReport(options);
}
