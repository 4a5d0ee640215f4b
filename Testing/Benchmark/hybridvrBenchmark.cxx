// hybridvr-benchmark: frame time and error of mapper configurations on one scene, with the
// camera moving as a user moves it.
//
//   hybridvr-benchmark SCENE.json [--config CONFIG.json] [--run SPEC]... [--output ROWS.jsonl]
//                      [--cache DIR] [--probe-dir DIR] [--images DIR] [--export PEER.json]
//                      [--width W --height H] [--warmup N] [--frames K] [--rounds R]
//                      [--probes P] [--path auto|orbit|fly|static] [--step S] [--swing DEG]
//                      [--reference-tolerance T] [--window NAME] [--interleave] [--verbose]
//
// In one process and one window:
//   1. The camera path (hybridvrBenchmarkPath.h): warmup + frames poses, an orbit around the
//      volume or a fly-through when the camera is inside it; frame k of every round of every
//      configuration is at pose k. P probe frames (default 3, static path 1) are spread over the
//      timed frames: frame warmup + floor((i + 0.5) * frames / P), i < P.
//   2. The reference integrator's image of every probe pose, from the cache or rendered now
//      (hybridvrBenchmarkImages.h).
//   3. With --export, the peer's scene file (hybridvrBenchmarkScene.h): all a VTK of another
//      version needs to render the same frames in a process of its own (benchmark/peer_vtk.py).
//   4. R rounds; in each, every configuration: a new mapper, then frames 0 .. warmup+frames-1,
//      the camera moved to the frame's pose before it, each timed as vtkRenderWindow::Render()
//      + WaitForCompletion() (glFinish: the GPU work is inside the time). In the last round the
//      probe frames are also read back (float RGBA, outside the time) and written raw to
//      --probe-dir. One row per configuration and round goes to --output as a JSON line:
//      times_ms (the timed frames), warmup_ms, probes [{frame, image, reference}], the hybrid
//      mapper's statistics of every timed frame (frame_stats) and its knobs.
//   With --interleave the program says "ready" on stdout once set up, then runs one round per
//   line read from stdin and answers "done R" after each (EOF or "quit" ends it), so that a
//   driver (benchmark.py) can interleave the rounds of several processes.
// No error is computed here: benchmark.py scores every probe image of every process with one
// function (probe_error). Progress goes to stderr.
//
// Configurations: hybridvrBenchmarkConfig.h. CONFIG.json may also give "warmup", "frames",
// "rounds", "probes" (command-line options win).
//
// Exit status: 0 when every configuration rendered, 1 when one or more failed (their rows say
// "status": "failed" with the reason), 2 for a bad command line or configuration, 3 when no
// OpenGL window could be created, 4 when the scene or the reference failed.

#include "hybridvrBenchmarkConfig.h"
#include "hybridvrBenchmarkImages.h"
#include "hybridvrBenchmarkPath.h"
#include "hybridvrBenchmarkScene.h"

#include "vtkHybridRenderWindowFactory.h"
#include "vtkHybridScene.h"
#include "vtkHybridVolumeRayCastMapper.h"
#include "vtkHybridWindowCapture.h"

#include "vtkCamera.h"
#include "vtkFixedPointVolumeRayCastMapper.h"
#include "vtkGPUVolumeRayCastMapper.h"
#include "vtkLogger.h"
#include "vtkNew.h"
#include "vtkObjectFactory.h"
#include "vtkOpenGLRenderWindow.h"
#include "vtkOutputWindow.h"
#include "vtkRenderWindow.h"
#include "vtkRenderer.h"
#include "vtkSmartPointer.h"
#include "vtkVersion.h"
#include "vtkVolume.h"
#include "vtkVolumeProperty.h"

#include "vtk_glew.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <sstream>
#include <string>
#include <thread>
#include <unistd.h>
#include <vector>

namespace
{
namespace fs = std::filesystem;
using namespace hybridvr::bench;
using Clock = std::chrono::steady_clock;

const char* const Usage =
  "usage: hybridvr-benchmark SCENE.json [--config CONFIG.json] [--run SPEC]...\n"
  "         [--output ROWS.jsonl] [--cache DIR] [--probe-dir DIR] [--images DIR]\n"
  "         [--export PEER.json] [--width W --height H] [--warmup N] [--frames K]\n"
  "         [--rounds R] [--probes P] [--path auto|orbit|fly|static] [--step S]\n"
  "         [--swing DEG] [--reference-tolerance T] [--window NAME] [--interleave]\n"
  "         [--verbose]\n"
  "  SPEC: mapper=hybrid|vtk-gpu|vtk-cpu[,sd=WORLD|sdf=FACTOR][,isd=PIXELS][,label=TEXT]\n"
  "        [,KNOB=VALUE]...\n"
  "  KNOB (hybrid): n, tile, hp, ess, ab, mcs, ot, jitter, sync, verify, hole_fill (or the\n"
  "        long keys of hybridvrBenchmarkConfig.cxx)\n";

//------------------------------------------------------------------------------
// VTK's error messages are collected per configuration; warnings go to stderr with --verbose.
class vtkBenchmarkOutputWindow : public vtkOutputWindow
{
public:
  static vtkBenchmarkOutputWindow* New();
  vtkTypeMacro(vtkBenchmarkOutputWindow, vtkOutputWindow);
  void DisplayText(const char* text) override
  {
    if (this->Verbose && text)
    {
      std::cerr << text;
    }
  }
  void DisplayErrorText(const char* text) override
  {
    // Keep the message, not "ERROR: In file, line N" (the scene module's cleaner).
    const std::string line = text ? text : "";
    const std::string message = vtkHybridScene::CleanVTKMessage(line);
    this->Errors.push_back(message.empty() ? line : message);
    this->DisplayText(text);
  }
  void DisplayWarningText(const char* text) override { this->DisplayText(text); }
  void DisplayGenericWarningText(const char* text) override { this->DisplayText(text); }
  void DisplayDebugText(const char* text) override { this->DisplayText(text); }
  bool Verbose = false;
  std::vector<std::string> Errors;

protected:
  vtkBenchmarkOutputWindow() = default;
  ~vtkBenchmarkOutputWindow() override = default;
};
vtkStandardNewMacro(vtkBenchmarkOutputWindow);

//------------------------------------------------------------------------------
struct Options
{
  std::string Scene, Config, Output, Cache, ProbeDir, Images, Export, Window;
  std::vector<std::string> Runs;
  int Width = 0, Height = 0;
  int Warmup = -1, Frames = -1, Rounds = -1, Probes = -1;
  PathSpec Path;
  double ReferenceTolerance = 1e-4;
  bool Interleave = false;
  bool Verbose = false;
};

Options ParseOptions(int argc, char* argv[])
{
  Options o;
  std::vector<std::string> args(argv + 1, argv + argc);
  for (size_t i = 0; i < args.size(); ++i)
  {
    const std::string& a = args[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= args.size())
        throw UsageError(a + " needs a value");
      return args[++i];
    };
    auto number = [&](double lo, double hi) { return ParseNumber(a, Json(value()), lo, hi); };
    auto integer = [&](int lo, int hi) { return ParseInt(a, Json(value()), lo, hi); };
    if (a == "-h" || a == "--help")
    {
      std::cout << Usage;
      std::exit(0);
    }
    else if (a == "--config")
      o.Config = value();
    else if (a == "--run")
      o.Runs.push_back(value());
    else if (a == "--output" || a == "-o")
      o.Output = value();
    else if (a == "--cache")
      o.Cache = value();
    else if (a == "--probe-dir")
      o.ProbeDir = value();
    else if (a == "--images")
      o.Images = value();
    else if (a == "--export")
      o.Export = value();
    else if (a == "--window")
      o.Window = value();
    else if (a == "--width")
      o.Width = integer(1, 16384);
    else if (a == "--height")
      o.Height = integer(1, 16384);
    else if (a == "--warmup")
      o.Warmup = integer(0, 1000);
    else if (a == "--frames")
      o.Frames = integer(1, 100000);
    else if (a == "--rounds")
      o.Rounds = integer(1, 1000);
    else if (a == "--probes")
      o.Probes = integer(1, 1000);
    else if (a == "--path")
      o.Path.Kind = value();
    else if (a == "--step")
      o.Path.Step = number(0, 1e6);
    else if (a == "--swing")
      o.Path.Swing = number(0, 80);
    else if (a == "--reference-tolerance")
      o.ReferenceTolerance = number(1e-12, 1.0);
    else if (a == "--interleave")
      o.Interleave = true;
    else if (a == "-v" || a == "--verbose")
      o.Verbose = true;
    else if (!a.empty() && a[0] == '-')
      throw UsageError("unknown option " + a);
    else if (o.Scene.empty())
      o.Scene = a;
    else
      throw UsageError("more than one scene file given");
  }
  if (o.Scene.empty())
    throw UsageError("no scene file given");
  if ((o.Width > 0) != (o.Height > 0))
    throw UsageError("--width and --height go together");
  if (o.Config.empty() && o.Runs.empty())
    throw UsageError("no configuration: give --config FILE or --run SPEC");
  if (o.Interleave && o.Output.empty())
    throw UsageError("--interleave needs --output (stdout answers the driver)");
  return o;
}

// The configurations and the schedule: CONFIG.json, then --run specs; options win.
std::vector<Config> ReadConfigs(const Options& o, Schedule& schedule, int& probes)
{
  std::vector<Config> configs;
  if (!o.Config.empty())
  {
    Json doc;
    try
    {
      doc = Json::parse(ReadText(o.Config));
    }
    catch (const Json::exception& e)
    {
      throw UsageError(o.Config + ": not JSON: " + e.what());
    }
    if (!doc.is_object() || !doc.contains("configs") || !doc["configs"].is_array())
      throw UsageError(o.Config + ": expected an object with a \"configs\" array");
    for (auto it = doc.begin(); it != doc.end(); ++it)
    {
      const std::string& key = it.key();
      if (key == "warmup")
        schedule.Warmup = ParseInt(key, it.value(), 0, 1000);
      else if (key == "frames")
        schedule.Frames = ParseInt(key, it.value(), 1, 100000);
      else if (key == "rounds")
        schedule.Rounds = ParseInt(key, it.value(), 1, 1000);
      else if (key == "probes")
        probes = ParseInt(key, it.value(), 1, 1000);
      else if (key != "configs" && key != "comment")
        throw UsageError(o.Config + ": unknown key \"" + key + "\"");
    }
    for (const Json& c : doc["configs"])
      configs.push_back(ParseConfig(c));
  }
  for (const std::string& spec : o.Runs)
    configs.push_back(ParseConfig(ParseSpec(spec)));
  schedule.Warmup = o.Warmup >= 0 ? o.Warmup : schedule.Warmup;
  schedule.Frames = o.Frames > 0 ? o.Frames : schedule.Frames;
  schedule.Rounds = o.Rounds > 0 ? o.Rounds : schedule.Rounds;
  probes = o.Probes > 0 ? o.Probes : probes;
  return configs;
}

//------------------------------------------------------------------------------
double Median(std::vector<double> v)
{
  if (v.empty())
    return std::nan("");
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

double MsSince(Clock::time_point t)
{
  return std::chrono::duration<double, std::milli>(Clock::now() - t).count();
}

// A NaN or infinity in JSON is null.
Json Num(double v)
{
  return std::isfinite(v) ? Json(v) : Json(nullptr);
}

std::string Machine()
{
  char host[256] = "";
  ::gethostname(host, sizeof(host) - 1);
  std::string cpu;
  std::ifstream info("/proc/cpuinfo");
  std::string line;
  while (std::getline(info, line))
  {
    if (line.rfind("model name", 0) == 0)
    {
      const size_t colon = line.find(':');
      cpu = colon == std::string::npos ? line : line.substr(colon + 2);
      break;
    }
  }
  std::ostringstream os;
  os << host << ", " << (cpu.empty() ? "unknown CPU" : cpu) << ", "
     << std::thread::hardware_concurrency() << " hardware threads";
  return os.str();
}

double LoadAverage()
{
  std::ifstream loadavg("/proc/loadavg");
  double l1 = std::nan("");
  loadavg >> l1;
  return l1;
}

// VTK sets GL_(UN)PACK_ALIGNMENT to 1 when it creates a context and relies on it (its volume
// texture uploads rows of odd byte length). A mapper that changes it and does not restore it
// breaks the next mapper in the same window: report that, and restore VTK's value.
std::string CheckPixelStore(vtkRenderWindow* window)
{
  vtkOpenGLRenderWindow* gl = vtkOpenGLRenderWindow::SafeDownCast(window);
  if (!gl)
    return std::string();
  gl->MakeCurrent();
  std::string leaks;
  for (const auto& p : { std::make_pair(GL_UNPACK_ALIGNMENT, "GL_UNPACK_ALIGNMENT"),
         std::make_pair(GL_PACK_ALIGNMENT, "GL_PACK_ALIGNMENT") })
  {
    GLint value = 1;
    glGetIntegerv(p.first, &value);
    if (value != 1)
    {
      leaks += std::string(leaks.empty() ? "" : ", ") + p.second + "=" + std::to_string(value);
      glPixelStorei(p.first, 1);
    }
  }
  return leaks;
}

// Probe frames: P frames spread over the timed frames.
std::vector<int> ProbeFrames(const Schedule& s, int probes)
{
  std::vector<int> frames;
  const int p = std::min(probes, s.Frames);
  for (int i = 0; i < p; ++i)
    frames.push_back(s.Warmup + static_cast<int>(std::floor((i + 0.5) * s.Frames / p)));
  return frames;
}

//------------------------------------------------------------------------------
// One configuration's mapper in the window.
struct Instance
{
  vtkSmartPointer<vtkVolumeMapper> Mapper;
  vtkHybridVolumeRayCastMapper* Hybrid = nullptr;
  vtkSmartPointer<vtkVolume> Volume;
  std::string Error;
};

// What one configuration did in one round.
struct FrameLog
{
  std::vector<double> WarmupMs, TimesMs;
  std::vector<Json> Stats;
  Json Probes = Json::array();
};

class Benchmark
{
public:
  explicit Benchmark(const Options& o)
    : O(o)
  {
  }
  int Setup();
  int GetRounds() const { return this->Plan.Rounds; }
  void RunRound(int round);
  int Finish();

private:
  int OpenWindow();
  void PrepareProbes();
  Json RowHead(size_t index, int round, double sd) const;
  Instance Create(const Config& c, double sd);
  void Remove(Instance& m);
  bool Check(Instance& m);
  FrameLog RunFrames(Instance& m, size_t index, bool probeRound);
  Json CaptureProbe(size_t index, const Probe& probe, std::string& error);
  void AddStatistics(Json& row, const FrameLog& log, Instance& m) const;
  void WriteRow(const Json& row);

  const Options& O;
  vtkNew<vtkBenchmarkOutputWindow> Messages;
  vtkNew<vtkHybridScene> Scene;
  vtkSmartPointer<vtkVolumeProperty> Pristine;
  vtkSmartPointer<vtkRenderWindow> Window;
  vtkNew<vtkRenderer> Renderer;
  vtkNew<vtkHybridWindowCapture> Capture;
  std::vector<Config> Configs;
  Schedule Plan;
  int NumberOfProbes = 3;
  Path CameraPath;
  std::vector<Probe> Probes;
  std::string SceneName, SceneHash, GLRenderer, WindowDescription, CacheDir, ProbeDir;
  std::string MachineName;
  int Width = 0, Height = 0;
  double MinSpacing = 1.0;
  std::ofstream RowsFile;
  int Failed = 0;
  bool WarnedLeak = false;
};

int Benchmark::Setup()
{
  this->Messages->Verbose = this->O.Verbose;
  vtkOutputWindow::SetInstance(this->Messages);
  if (!this->O.Verbose)
    vtkLogger::SetStderrVerbosity(vtkLogger::VERBOSITY_OFF);
  // Configurations first: a bad one is found before any work.
  this->Configs = ReadConfigs(this->O, this->Plan, this->NumberOfProbes);
  if (!this->Scene->LoadFile(this->O.Scene.c_str()))
  {
    std::cerr << "hybridvr-benchmark: error: " << this->Scene->GetErrorMessage() << "\n";
    return 4;
  }
  // The property as the scene file made it, before any mapper touched it.
  this->Pristine = FreshProperty(this->Scene->GetVolumeProperty());
  this->Width = this->O.Width > 0 ? this->O.Width : this->Scene->GetImageWidth();
  this->Height = this->O.Height > 0 ? this->O.Height : this->Scene->GetImageHeight();
  this->MinSpacing = hybridvr::bench::MinSpacing(this->Scene);
  this->SceneName = fs::path(this->O.Scene).stem().string();
  this->MachineName = Machine();
  if (int status = this->OpenWindow())
    return status;
  this->CameraPath = MakePath(
    this->Scene, this->Renderer, this->O.Path, this->Plan.Warmup + this->Plan.Frames);
  if (this->CameraPath.Kind == "static" && this->O.Probes <= 0)
    this->NumberOfProbes = 1; // every pose is the same
  this->PrepareProbes();
  this->Messages->Errors.clear();
  if (!this->O.Export.empty())
  {
    ExportPeerScene(this->O.Export, this->CacheDir, this->O.Scene, this->Scene, this->Pristine,
      this->Width, this->Height, this->Plan, this->CameraPath, this->Probes);
  }
  if (!this->O.Output.empty())
  {
    this->RowsFile.open(this->O.Output + ".part", std::ios::trunc);
    if (!this->RowsFile)
      throw UsageError("cannot write " + this->O.Output);
  }
  return 0;
}

int Benchmark::OpenWindow()
{
  this->Window = vtkSmartPointer<vtkRenderWindow>::Take(
    vtkHybridRenderWindowFactory::CreateRenderWindow(
      this->O.Window.empty() ? nullptr : this->O.Window.c_str()));
  if (!this->Window)
  {
    std::cerr << "hybridvr-benchmark: error: no OpenGL window: "
              << vtkHybridRenderWindowFactory::GetLastError() << "\n";
    return 3;
  }
  this->GLRenderer = vtkHybridRenderWindowFactory::GetLastRenderer();
  this->WindowDescription = vtkHybridRenderWindowFactory::GetLastDescription();
  this->Window->SetSize(this->Width, this->Height);
  this->Window->SetAlphaBitPlanes(1);
  this->Window->SetMultiSamples(0);
  this->Window->AddRenderer(this->Renderer);
  this->Scene->ConfigureRenderer(this->Renderer);
  this->Capture->SetRenderWindow(this->Window);
  this->Capture->SetShouldRender(false);
  return 0;
}

// The probe frames and the reference image of each, from the cache or rendered now.
void Benchmark::PrepareProbes()
{
  this->CacheDir = !this->O.Cache.empty() ? this->O.Cache
    : !this->O.Output.empty() ? fs::absolute(this->O.Output).parent_path().string()
                              : fs::current_path().string();
  this->CacheDir = fs::absolute(this->CacheDir).lexically_normal().string();
  const std::string& cache = this->CacheDir;
  // Absolute paths in the rows: the scorer may run elsewhere.
  this->ProbeDir = fs::absolute(!this->O.ProbeDir.empty() ? fs::path(this->O.ProbeDir)
                                                          : fs::path(cache) / "probes")
                     .lexically_normal()
                     .string();
  std::error_code ec;
  fs::create_directories(this->ProbeDir, ec);
  if (!this->O.Images.empty())
    fs::create_directories(this->O.Images, ec);
  ReferenceCache references(this->Scene, this->Pristine, this->O.Scene, cache, this->Width,
    this->Height, this->O.ReferenceTolerance);
  this->SceneHash = references.GetBaseHash();
  std::string images = this->O.Images;
  int cachedCount = 0;
  for (int frame : ProbeFrames(this->Plan, this->NumberOfProbes))
  {
    bool cached = false;
    Probe probe;
    probe.Frame = frame;
    probe.Reference = references.Ensure(
      this->CameraPath.Poses[frame], cached, images.empty() ? nullptr : &images);
    cachedCount += cached ? 1 : 0;
    this->Probes.push_back(probe);
  }
  std::cerr << "[" << this->SceneName << " " << this->Width << "x" << this->Height << "] path "
            << this->CameraPath.Kind << ", " << this->Probes.size() << " probe frames, "
            << cachedCount << " references cached in " << cache << "\n";
}

void Benchmark::RunRound(int round)
{
  for (size_t index = 0; index < this->Configs.size(); ++index)
  {
    const Config& c = this->Configs[index];
    const double sd = c.ResolveSampleDistance(this->MinSpacing, this->Scene->GetSampleDistance());
    Json row = this->RowHead(index, round, sd);
    Instance m = this->Create(c, sd);
    const FrameLog log = this->RunFrames(m, index, round + 1 == this->Plan.Rounds);
    this->AddStatistics(row, log, m);
    this->Remove(m);
    row["gl_state_leak"] = CheckPixelStore(this->Window);
    if (!row["gl_state_leak"].get<std::string>().empty() && !this->WarnedLeak)
    {
      std::cerr << "[" << this->SceneName << "] warning: " << row["label"].get<std::string>()
                << " left " << row["gl_state_leak"].get<std::string>()
                << " (VTK expects 1); restored after every configuration, see gl_state_leak\n";
      this->WarnedLeak = true;
    }
    row["status"] = m.Error.empty() ? "ok" : "failed";
    row["error"] = m.Error;
    this->Failed += m.Error.empty() ? 0 : 1;
    this->WriteRow(row);
    std::cerr << "[" << this->SceneName << " " << this->Width << "x" << this->Height << " round "
              << round + 1 << "/" << this->Plan.Rounds << ", " << index + 1 << "/"
              << this->Configs.size() << "] " << row["label"].get<std::string>() << ": "
              << (m.Error.empty() ? std::to_string(std::lround(Median(log.TimesMs))) + " ms median"
                                  : "FAILED: " + m.Error)
              << std::endl;
  }
}

Json Benchmark::RowHead(size_t index, int round, double sd) const
{
  const Config& c = this->Configs[index];
  Json row;
  row["scene"] = this->SceneName;
  row["width"] = this->Width;
  row["height"] = this->Height;
  row["process"] = "hybridvr-benchmark";
  row["index"] = static_cast<int>(index);
  row["label"] = c.MakeLabel(sd);
  row["mapper"] = c.Mapper;
  row["vtk_version"] = vtkVersion::GetVTKVersion();
  row["sample_distance"] = sd;
  row["sample_distance_factor"] = sd / this->MinSpacing;
  row["config"] = c.Given;
  row["round"] = round;
  row["rounds"] = this->Plan.Rounds;
  row["path"] = this->CameraPath.Describe();
  row["warmup_frames"] = this->Plan.Warmup;
  row["frames"] = this->Plan.Frames;
  return row;
}

Instance Benchmark::Create(const Config& c, double sd)
{
  Instance m;
  if (c.Mapper == "hybrid")
  {
    auto hybrid = vtkSmartPointer<vtkHybridVolumeRayCastMapper>::New();
    m.Hybrid = hybrid;
    m.Mapper = hybrid;
  }
  else if (c.Mapper == "vtk-gpu")
    m.Mapper = vtkSmartPointer<vtkGPUVolumeRayCastMapper>::New();
  else
    m.Mapper = vtkSmartPointer<vtkFixedPointVolumeRayCastMapper>::New();
  // NewVolume configures VTK's mappers fairly (automatic sample distances off, image sample
  // distance 1, the fixed-point mapper's interactive sample distance = its sample distance);
  // the sample distance is then the configuration's.
  m.Volume = vtkSmartPointer<vtkVolume>::Take(this->Scene->NewVolume(m.Mapper));
  m.Volume->SetProperty(FreshProperty(this->Pristine));
  if (m.Hybrid)
  {
    c.Apply(m.Hybrid, this->Scene->GetSlabSteps(), this->Scene->GetJitter());
    m.Hybrid->SetSampleDistance(sd);
    m.Hybrid->SetImageSampleDistance(c.ImageSampleDistance);
  }
  else if (auto* gpu = vtkGPUVolumeRayCastMapper::SafeDownCast(m.Mapper))
  {
    gpu->SetSampleDistance(static_cast<float>(sd));
    gpu->SetImageSampleDistance(static_cast<float>(c.ImageSampleDistance));
  }
  else if (auto* cpu = vtkFixedPointVolumeRayCastMapper::SafeDownCast(m.Mapper))
  {
    cpu->SetSampleDistance(static_cast<float>(sd));
    cpu->SetInteractiveSampleDistance(static_cast<float>(sd));
    const float isd = static_cast<float>(c.ImageSampleDistance);
    cpu->SetImageSampleDistance(isd);
    cpu->SetMinimumImageSampleDistance(isd);
    cpu->SetMaximumImageSampleDistance(isd);
  }
  this->Renderer->AddVolume(m.Volume);
  this->Messages->Errors.clear();
  if (!this->Scene->SupportsBlendMode(m.Mapper))
    m.Error = std::string("blend mode ") + this->Scene->GetBlendModeName() + " not supported";
  return m;
}

void Benchmark::Remove(Instance& m)
{
  this->Check(m);
  this->Renderer->RemoveVolume(m.Volume);
  m.Mapper->ReleaseGraphicsResources(this->Window);
}

bool Benchmark::Check(Instance& m)
{
  if (m.Error.empty() && m.Hybrid && !m.Hybrid->GetLastError().empty())
    m.Error = m.Hybrid->GetLastError();
  if (m.Error.empty() && !this->Messages->Errors.empty())
    m.Error = this->Messages->Errors.front();
  return m.Error.empty();
}

FrameLog Benchmark::RunFrames(Instance& m, size_t index, bool probeRound)
{
  FrameLog log;
  vtkCamera* camera = this->Renderer->GetActiveCamera();
  auto probe = this->Probes.begin();
  const int count = static_cast<int>(this->CameraPath.Poses.size());
  for (int k = 0; k < count && this->Check(m); ++k)
  {
    this->CameraPath.Poses[k].ApplyTo(camera);
    const Clock::time_point t = Clock::now();
    this->Window->Render();
    this->Window->WaitForCompletion();
    const double ms = MsSince(t);
    (k < this->Plan.Warmup ? log.WarmupMs : log.TimesMs).push_back(ms);
    if (m.Hybrid && k >= this->Plan.Warmup)
    {
      try
      {
        log.Stats.push_back(Json::parse(m.Hybrid->GetFrameStatisticsJSON()));
      }
      catch (const Json::exception& e)
      {
        m.Error = std::string("statistics are not JSON: ") + e.what();
      }
    }
    if (probeRound && probe != this->Probes.end() && probe->Frame == k && this->Check(m))
    {
      log.Probes.push_back(this->CaptureProbe(index, *probe, m.Error));
      ++probe;
    }
  }
  return log;
}

Json Benchmark::CaptureProbe(size_t index, const Probe& probe, std::string& error)
{
  std::ostringstream name;
  name << this->SceneName << "-" << this->Width << "x" << this->Height << "-cxx-c"
       << std::setw(2) << std::setfill('0') << index << "-f" << std::setw(3) << probe.Frame;
  const std::string file = (fs::path(this->ProbeDir) / (name.str() + ".f32")).string();
  if (!this->Capture->Capture())
    error = std::string("capture failed: ") + this->Capture->GetErrorMessage();
  else
    error = WriteRawRGBA(this->Capture->GetOutput(), file);
  if (error.empty() && !this->O.Images.empty())
    WritePreview(this->Capture->GetOutput(),
      (fs::path(this->O.Images) / (name.str() + ".png")).string(), name.str());
  return Json{ { "frame", probe.Frame }, { "image", file }, { "reference", probe.Reference } };
}

void Benchmark::AddStatistics(Json& row, const FrameLog& log, Instance& m) const
{
  row["knobs"] = m.Hybrid ? Config::EffectiveKnobs(m.Hybrid) : Json(nullptr);
  row["warmup_ms"] = log.WarmupMs;
  row["times_ms"] = log.TimesMs;
  row["median_ms"] = Num(Median(log.TimesMs));
  row["probes"] = log.Probes;
  if (!log.Stats.empty())
    row["frame_stats"] = log.Stats;
  row["gl_renderer"] = this->GLRenderer;
  row["window"] = this->WindowDescription;
  row["machine"] = this->MachineName;
  row["scene_file"] = fs::absolute(this->O.Scene).lexically_normal().string();
  row["scene_hash"] = this->SceneHash;
  row["load_average_1min"] = Num(LoadAverage()); // a shared machine: how busy it was
}

void Benchmark::WriteRow(const Json& row)
{
  std::ostream& out = this->O.Output.empty() ? std::cout : this->RowsFile;
  out << row.dump() << "\n";
  out.flush();
}

int Benchmark::Finish()
{
  vtkOutputWindow::SetInstance(nullptr);
  if (!this->O.Output.empty())
  {
    this->RowsFile.close();
    std::error_code ec;
    fs::rename(this->O.Output + ".part", this->O.Output, ec);
    if (ec)
    {
      std::cerr << "hybridvr-benchmark: error: cannot write " << this->O.Output << ": "
                << ec.message() << "\n";
      return 4;
    }
  }
  return this->Failed ? 1 : 0;
}

// --interleave: a line on stdin starts a round; EOF or "quit" ends the run.
bool NextRoundRequested()
{
  std::string line;
  return std::getline(std::cin, line) && line != "quit";
}

int Run(const Options& o)
{
  Benchmark bench(o);
  if (int status = bench.Setup())
    return status;
  if (o.Interleave)
    std::cout << "ready" << std::endl;
  for (int round = 0; round < bench.GetRounds(); ++round)
  {
    if (o.Interleave && !NextRoundRequested())
      break;
    bench.RunRound(round);
    if (o.Interleave)
      std::cout << "done " << round << std::endl;
  }
  return bench.Finish();
}
} // namespace

int main(int argc, char* argv[])
{
  Options options;
  try
  {
    options = ParseOptions(argc, argv);
  }
  catch (const UsageError& e)
  {
    std::cerr << "hybridvr-benchmark: error: " << e.what() << "\n" << Usage;
    return 2;
  }
  try
  {
    return Run(options);
  }
  catch (const UsageError& e)
  {
    std::cerr << "hybridvr-benchmark: error: " << e.what() << "\n";
    return 2;
  }
  catch (const std::exception& e)
  {
    std::cerr << "hybridvr-benchmark: error: " << e.what() << "\n";
    return 4;
  }
}
