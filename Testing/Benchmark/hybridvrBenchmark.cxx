// hybridvr-benchmark: error against run time for one scene and a list of mapper configurations.
//
//   hybridvr-benchmark SCENE.json [--config CONFIG.json] [--run SPEC]... [--output ROWS.jsonl]
//                      [--csv ROWS.csv] [--cache DIR] [--images DIR] [--width W --height H]
//                      [--warmup N] [--frames K] [--rounds R] [--time-budget SECONDS]
//                      [--reference-tolerance T] [--window NAME] [--verbose]
//
// In one process and one window it
//   1. renders the scene's reference image once with vtkHybridReferenceIntegrator (adaptive,
//      continuous emission-absorption model), or reads it from the cache:
//      DIR/reference-<scene>-<hash>.exr, the hash covering the scene file's bytes, the volume
//      file's bytes, the image size, the reference tolerance and the bytes of the library that
//      holds vtkHybridReferenceIntegrator, so reruns of an unchanged scene skip it;
//   2. for every configuration: creates the mapper, renders `warmup` frames, then up to `frames`
//      timed frames (each = vtkRenderWindow::Render() + WaitForCompletion(), i.e. glFinish, so the
//      GPU work is inside the time), captures the last frame (float RGBA) and compares it with the
//      reference through vtkOIIOImageCompare (RMSE, max abs, PSNR over R, G, B, A). With
//      --rounds R the list is run R times (a new mapper each time, warm-up included) and the
//      timed frames of all rounds are pooled: a slow spell of a shared machine then spreads
//      over every configuration; the image of the last round is the one compared;
//   3. writes one JSON object per configuration (one line each) to --output (default stdout),
//      and optionally the same rows flattened as CSV.
// Progress goes to stderr.
//
// A configuration (JSON object in CONFIG.json's "configs", or --run "key=value,key=value"):
//   mapper                hybrid | vtk-gpu | vtk-cpu                        (required)
//   label                 free text for tables (default: made from the keys)
//   sample_distance (sd)  world units; or
//   sample_distance_factor (sdf)  times the smallest voxel spacing of the volume
//                         (neither given: the scene's sampling.sample_distance)
//   hybrid only: slab_steps (n), tile_size (tile), hole_prediction (hp), empty_space_skipping
//   (ess), auto_balance (ab), hole_fill (points|pixels), macro_cell_size (mcs),
//   opacity_threshold, synchronize_stages (sync); booleans as true/false/1/0/on/off.
// CONFIG.json may also give "warmup", "frames", "rounds", "time_budget_s" (command-line options
// win). The time budget (seconds per configuration, all rounds together) stops starting new
// timed frames once spent; every configuration gets at least one timed frame per round.
//
// Exit status: 0 when every configuration rendered, 1 when one or more failed (their rows say
// "status": "failed" with the reason), 2 for a bad command line or configuration, 3 when no
// OpenGL window could be created, 4 when the scene or the reference failed.

#include "vtkHybridReferenceIntegrator.h"
#include "vtkHybridRenderWindowFactory.h"
#include "vtkHybridScene.h"
#include "vtkHybridVolumeRayCastMapper.h"
#include "vtkHybridWindowCapture.h"
#include "vtkOIIOImageCompare.h"
#include "vtkOIIOImageReader.h"
#include "vtkOIIOImageWriter.h"

#include "vtkCamera.h"
#include "vtkColorTransferFunction.h"
#include "vtkPiecewiseFunction.h"
#include "vtkVolumeProperty.h"
#include "vtkDataArray.h"
#include "vtkFixedPointVolumeRayCastMapper.h"
#include "vtkGPUVolumeRayCastMapper.h"
#include "vtkImageData.h"
#include "vtkLogger.h"
#include "vtkNew.h"
#include "vtkObjectFactory.h"
#include "vtkOpenGLRenderWindow.h"
#include "vtkOutputWindow.h"
#include "vtkPointData.h"
#include "vtkRenderWindow.h"
#include "vtkRenderer.h"
#include "vtkSmartPointer.h"
#include "vtkVersion.h"
#include "vtkVolume.h"

#include "vtk_glew.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <dlfcn.h>
#include <unistd.h>
#include <vector>

namespace
{
namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;
using Clock = std::chrono::steady_clock;

// Bump when the reference's model or its settings change, so old cache entries are not used.
const char* const ReferenceCacheVersion = "hybridvr-reference-cache-v1";

const char* const Usage =
  "usage: hybridvr-benchmark SCENE.json [--config CONFIG.json] [--run SPEC]...\n"
  "         [--output ROWS.jsonl] [--csv ROWS.csv] [--cache DIR] [--images DIR]\n"
  "         [--width W] [--height H] [--warmup N] [--frames K] [--rounds R]\n"
  "         [--time-budget SECONDS]\n"
  "         [--reference-tolerance T] [--window NAME] [--verbose]\n"
  "  SPEC: mapper=hybrid|vtk-gpu|vtk-cpu[,sd=WORLD|sdf=FACTOR][,n=N][,tile=T][,hp=0|1]\n"
  "        [,ess=0|1][,ab=0|1][,hole_fill=points|pixels][,mcs=M][,sync=0|1][,label=TEXT]\n";

struct UsageError : public std::runtime_error
{
  using std::runtime_error::runtime_error;
};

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
  std::string Scene;
  std::string Config;
  std::vector<std::string> Runs;
  std::string Output;
  std::string Csv;
  std::string Cache;
  std::string Images;
  std::string Window;
  int Width = 0, Height = 0;
  int Warmup = -1, Frames = -1, Rounds = -1;
  double TimeBudget = -1.0;
  double ReferenceTolerance = 1e-4;
  bool Verbose = false;
};

struct Config
{
  std::string Mapper;
  std::string Label;
  double SampleDistance = -1.0;       // world units; < 0: not given
  double SampleDistanceFactor = -1.0; // x smallest spacing; < 0: not given
  int SlabSteps = -1;                 // < 0: the scene's
  int TileSize = 64;
  bool HolePrediction = true;
  bool EmptySpaceSkipping = true;
  bool AutoBalance = false;
  int HoleFill = -1; // -1 mapper default, 0 points, 1 pixels
  int MacroCellSize = 8;
  double OpacityThreshold = -1.0;
  bool SynchronizeStages = false;
  Json Given; // the keys as given, for the output rows
};

std::string Lower(std::string s)
{
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return std::tolower(c); });
  return s;
}

bool ParseBool(const std::string& key, const Json& v)
{
  if (v.is_boolean())
  {
    return v.get<bool>();
  }
  if (v.is_number_integer() && (v.get<int>() == 0 || v.get<int>() == 1))
  {
    return v.get<int>() == 1;
  }
  if (v.is_string())
  {
    const std::string s = Lower(v.get<std::string>());
    if (s == "1" || s == "true" || s == "on" || s == "yes")
      return true;
    if (s == "0" || s == "false" || s == "off" || s == "no")
      return false;
  }
  throw UsageError("configuration key \"" + key + "\" must be a boolean, got " + v.dump());
}

double ParseNumber(const std::string& key, const Json& v, double lo, double hi)
{
  double d = 0.0;
  if (v.is_number())
  {
    d = v.get<double>();
  }
  else if (v.is_string())
  {
    const std::string s = v.get<std::string>();
    char* end = nullptr;
    d = std::strtod(s.c_str(), &end);
    if (s.empty() || *end != '\0')
    {
      throw UsageError("configuration key \"" + key + "\" must be a number, got \"" + s + "\"");
    }
  }
  else
  {
    throw UsageError("configuration key \"" + key + "\" must be a number, got " + v.dump());
  }
  if (!(d >= lo && d <= hi))
  {
    std::ostringstream os;
    os << "configuration key \"" << key << "\" must be in [" << lo << ", " << hi << "], got " << d;
    throw UsageError(os.str());
  }
  return d;
}

int ParseInt(const std::string& key, const Json& v, int lo, int hi)
{
  const double d = ParseNumber(key, v, lo, hi);
  if (d != std::floor(d))
  {
    throw UsageError("configuration key \"" + key + "\" must be an integer, got " + v.dump());
  }
  return static_cast<int>(d);
}

Config ParseConfig(const Json& object)
{
  if (!object.is_object())
  {
    throw UsageError("a configuration must be a JSON object, got " + object.dump());
  }
  Config c;
  for (auto it = object.begin(); it != object.end(); ++it)
  {
    const std::string key = it.key();
    const Json& v = it.value();
    if (key == "mapper")
    {
      c.Mapper = v.is_string() ? v.get<std::string>() : "";
      if (c.Mapper != "hybrid" && c.Mapper != "vtk-gpu" && c.Mapper != "vtk-cpu")
      {
        throw UsageError("unknown mapper " + v.dump() + "; choose hybrid, vtk-gpu or vtk-cpu");
      }
    }
    else if (key == "label")
      c.Label = v.is_string() ? v.get<std::string>() : v.dump();
    else if (key == "sample_distance" || key == "sd")
      c.SampleDistance = ParseNumber(key, v, 1e-30, 1e30);
    else if (key == "sample_distance_factor" || key == "sdf")
      c.SampleDistanceFactor = ParseNumber(key, v, 1e-6, 1e6);
    else if (key == "slab_steps" || key == "n")
      c.SlabSteps = ParseInt(key, v, 1, 1 << 20);
    else if (key == "tile_size" || key == "tile")
      c.TileSize = ParseInt(key, v, 8, 4096);
    else if (key == "hole_prediction" || key == "hp")
      c.HolePrediction = ParseBool(key, v);
    else if (key == "empty_space_skipping" || key == "ess")
      c.EmptySpaceSkipping = ParseBool(key, v);
    else if (key == "auto_balance" || key == "ab")
      c.AutoBalance = ParseBool(key, v);
    else if (key == "synchronize_stages" || key == "sync")
      c.SynchronizeStages = ParseBool(key, v);
    else if (key == "macro_cell_size" || key == "mcs")
      c.MacroCellSize = ParseInt(key, v, 1, 256);
    else if (key == "opacity_threshold")
      c.OpacityThreshold = ParseNumber(key, v, 0.0, 1.0);
    else if (key == "hole_fill")
    {
      const std::string s = v.is_string() ? Lower(v.get<std::string>()) : "";
      if (s != "points" && s != "pixels")
      {
        throw UsageError("configuration key \"hole_fill\" must be \"points\" or \"pixels\", got " +
          v.dump());
      }
      c.HoleFill = s == "points" ? 0 : 1;
    }
    else
    {
      throw UsageError("unknown configuration key \"" + key + "\"");
    }
  }
  if (c.Mapper.empty())
  {
    throw UsageError("a configuration has no \"mapper\": " + object.dump());
  }
  if (c.SampleDistance > 0 && c.SampleDistanceFactor > 0)
  {
    throw UsageError("a configuration gives both sample_distance and sample_distance_factor: " +
      object.dump());
  }
  c.Given = object;
  return c;
}

// "mapper=hybrid,n=32,sdf=0.5" -> a JSON object of strings (ParseConfig converts).
Json ParseSpec(const std::string& spec)
{
  Json object = Json::object();
  std::stringstream ss(spec);
  std::string item;
  while (std::getline(ss, item, ','))
  {
    if (item.empty())
      continue;
    const size_t eq = item.find('=');
    if (eq == std::string::npos || eq == 0)
    {
      throw UsageError("bad --run item \"" + item + "\" (expected key=value)");
    }
    const std::string key = item.substr(0, eq);
    if (object.contains(key))
    {
      throw UsageError("--run gives \"" + key + "\" twice: " + spec);
    }
    const std::string value = item.substr(eq + 1);
    char* end = nullptr;
    const double d = std::strtod(value.c_str(), &end);
    if (!value.empty() && *end == '\0' && key != "label")
      object[key] = d;
    else
      object[key] = value;
  }
  return object;
}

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
    auto number = [&](double lo, double hi) {
      const std::string s = value();
      char* end = nullptr;
      const double d = std::strtod(s.c_str(), &end);
      if (s.empty() || *end != '\0' || !(d >= lo && d <= hi))
        throw UsageError(a + " needs a number in range, got \"" + s + "\"");
      return d;
    };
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
    else if (a == "--csv")
      o.Csv = value();
    else if (a == "--cache")
      o.Cache = value();
    else if (a == "--images")
      o.Images = value();
    else if (a == "--window")
      o.Window = value();
    else if (a == "--width")
      o.Width = static_cast<int>(number(1, 16384));
    else if (a == "--height")
      o.Height = static_cast<int>(number(1, 16384));
    else if (a == "--warmup")
      o.Warmup = static_cast<int>(number(0, 1000));
    else if (a == "--rounds")
      o.Rounds = static_cast<int>(number(1, 1000));
    else if (a == "--frames")
      o.Frames = static_cast<int>(number(1, 100000));
    else if (a == "--time-budget")
      o.TimeBudget = number(0, 1e9);
    else if (a == "--reference-tolerance")
      o.ReferenceTolerance = number(1e-12, 1.0);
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
  return o;
}

//------------------------------------------------------------------------------
// FNV-1a 64: a content hash for the reference cache (not a security measure).
struct Hasher
{
  uint64_t H = 1469598103934665603ULL;
  void Add(const void* data, size_t n)
  {
    const unsigned char* p = static_cast<const unsigned char*>(data);
    for (size_t i = 0; i < n; ++i)
    {
      this->H ^= p[i];
      this->H *= 1099511628211ULL;
    }
  }
  void Add(const std::string& s)
  {
    this->Add(s.data(), s.size());
    this->Add("\0", 1);
  }
  bool AddFile(const fs::path& path)
  {
    std::ifstream in(path, std::ios::binary);
    if (!in)
      return false;
    std::vector<char> buffer(1 << 20);
    while (in)
    {
      in.read(buffer.data(), static_cast<std::streamsize>(buffer.size()));
      this->Add(buffer.data(), static_cast<size_t>(in.gcount()));
    }
    return true;
  }
  std::string Hex() const
  {
    std::ostringstream os;
    os << std::hex << std::setw(16) << std::setfill('0') << this->H;
    return os.str();
  }
};

std::string ReadText(const std::string& path)
{
  std::ifstream in(path, std::ios::binary);
  if (!in)
    throw std::runtime_error("cannot read " + path);
  std::ostringstream os;
  os << in.rdbuf();
  return os.str();
}

std::string SceneHash(const Options& o, vtkHybridScene* scene, int w, int h)
{
  Hasher hash;
  hash.Add(ReferenceCacheVersion);
  hash.Add(ReadText(o.Scene));
  const fs::path volume = scene->GetVolumeFileName();
  std::error_code ec;
  if (fs::is_directory(volume, ec))
  {
    std::vector<fs::path> files;
    for (const auto& e : fs::directory_iterator(volume, ec))
      files.push_back(e.path());
    std::sort(files.begin(), files.end());
    for (const auto& f : files)
    {
      hash.Add(f.filename().string());
      hash.AddFile(f);
    }
  }
  else
  {
    hash.AddFile(volume);
  }
  std::ostringstream os;
  os.precision(17);
  os << w << "x" << h << " tol=" << o.ReferenceTolerance << " vtk=" << vtkVersion::GetVTKVersion();
  hash.Add(os.str());
  // The integrator's own code: a rebuilt reference library invalidates the cache.
  Dl_info info;
  if (dladdr(reinterpret_cast<void*>(&vtkHybridReferenceIntegrator::New), &info) && info.dli_fname)
  {
    hash.AddFile(info.dli_fname);
  }
  return hash.Hex();
}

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

// A property of its own for every configuration, sharing the scene's transfer functions.
// Mappers change the property they render: vtkVolumeProperty::GetGradientOpacity() creates a
// default (constant 1) gradient opacity function, after which HasGradientOpacity() is true;
// VTK's mappers call it, so without this a configuration would see what the ones before it did.
vtkSmartPointer<vtkVolumeProperty> FreshProperty(vtkVolumeProperty* p)
{
  auto q = vtkSmartPointer<vtkVolumeProperty>::New();
  q->SetIndependentComponents(p->GetIndependentComponents());
  q->SetInterpolationType(p->GetInterpolationType());
  if (p->GetColorChannels(0) == 1)
    q->SetColor(0, p->GetGrayTransferFunction(0));
  else
    q->SetColor(0, p->GetRGBTransferFunction(0));
  q->SetScalarOpacity(0, p->GetScalarOpacity(0));
  q->SetScalarOpacityUnitDistance(0, p->GetScalarOpacityUnitDistance(0));
  if (p->HasGradientOpacity(0))
  {
    q->SetGradientOpacity(0, p->GetStoredGradientOpacity(0));
    q->SetDisableGradientOpacity(0, p->GetDisableGradientOpacity(0));
  }
  q->SetShade(0, p->GetShade(0));
  q->SetAmbient(0, p->GetAmbient(0));
  q->SetDiffuse(0, p->GetDiffuse(0));
  q->SetSpecular(0, p->GetSpecular(0));
  q->SetSpecularPower(0, p->GetSpecularPower(0));
  return q;
}

std::string AutoLabel(const Config& c, double sd, int sceneSlabSteps)
{
  std::ostringstream os;
  os.precision(4);
  os << c.Mapper;
  if (c.Mapper == "hybrid")
  {
    if (c.AutoBalance)
      os << " N=auto";
    else
      os << " N=" << (c.SlabSteps > 0 ? c.SlabSteps : sceneSlabSteps);
    os << " tile=" << c.TileSize;
    if (!c.HolePrediction)
      os << " noHP";
    if (!c.EmptySpaceSkipping)
      os << " noESS";
    if (c.HoleFill == 0)
      os << " points";
    if (c.HoleFill == 1)
      os << " pixels";
    if (c.SynchronizeStages)
      os << " sync";
  }
  if (c.SampleDistanceFactor > 0)
    os << " sd=" << c.SampleDistanceFactor << "vox";
  else
    os << " sd=" << sd;
  return os.str();
}

// A NaN or infinity in JSON is null.
Json Num(double v)
{
  return std::isfinite(v) ? Json(v) : Json(nullptr);
}

std::string CsvField(const Json& v)
{
  std::string s = v.is_string() ? v.get<std::string>() : (v.is_null() ? "" : v.dump());
  if (s.find_first_of(",\"\n") != std::string::npos)
  {
    std::string q = "\"";
    for (char ch : s)
    {
      q += ch;
      if (ch == '"')
        q += '"';
    }
    return q + "\"";
  }
  return s;
}

const std::vector<std::string> CsvColumns = { "scene", "index", "label", "mapper",
  "sample_distance", "sample_distance_factor", "slab_steps", "tile_size", "hole_prediction",
  "empty_space_skipping", "auto_balance", "hole_fill", "status", "frames", "warmup_ms",
  "median_ms", "min_ms", "mean_ms", "rmse", "max_abs", "psnr", "rmse_8bit_reference", "rays", "hole_rays",
  "gpu_samples", "skipped_samples", "error" };

//------------------------------------------------------------------------------
int Run(const Options& o)
{
  vtkNew<vtkBenchmarkOutputWindow> messages;
  messages->Verbose = o.Verbose;
  vtkOutputWindow::SetInstance(messages);
  if (!o.Verbose)
  {
    vtkLogger::SetStderrVerbosity(vtkLogger::VERBOSITY_OFF);
  }

  // Configurations first: a bad one is found before any work.
  std::vector<Config> configs;
  int warmup = 2, frames = 5, rounds = 1;
  double budget = 30.0;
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
    {
      throw UsageError(o.Config + ": expected an object with a \"configs\" array");
    }
    for (auto it = doc.begin(); it != doc.end(); ++it)
    {
      if (it.key() == "warmup")
        warmup = ParseInt("warmup", it.value(), 0, 1000);
      else if (it.key() == "frames")
        frames = ParseInt("frames", it.value(), 1, 100000);
      else if (it.key() == "rounds")
        rounds = ParseInt("rounds", it.value(), 1, 1000);
      else if (it.key() == "time_budget_s")
        budget = ParseNumber("time_budget_s", it.value(), 0, 1e9);
      else if (it.key() != "configs" && it.key() != "comment")
        throw UsageError(o.Config + ": unknown key \"" + it.key() + "\"");
    }
    for (const Json& c : doc["configs"])
      configs.push_back(ParseConfig(c));
  }
  for (const std::string& spec : o.Runs)
    configs.push_back(ParseConfig(ParseSpec(spec)));
  if (o.Warmup >= 0)
    warmup = o.Warmup;
  if (o.Frames > 0)
    frames = o.Frames;
  if (o.TimeBudget >= 0)
    budget = o.TimeBudget;
  if (o.Rounds > 0)
    rounds = o.Rounds;

  // The scene.
  vtkNew<vtkHybridScene> scene;
  if (!scene->LoadFile(o.Scene.c_str()))
  {
    std::cerr << "hybridvr-benchmark: error: " << scene->GetErrorMessage() << "\n";
    return 4;
  }
  messages->Errors.clear();
  // The property as the scene file made it, before any mapper touched it.
  vtkSmartPointer<vtkVolumeProperty> pristine = FreshProperty(scene->GetVolumeProperty());
  const int w = o.Width > 0 ? o.Width : scene->GetImageWidth();
  const int h = o.Height > 0 ? o.Height : scene->GetImageHeight();
  double spacing[3];
  scene->GetVolumeData()->GetSpacing(spacing);
  const double minSpacing =
    std::min({ std::fabs(spacing[0]), std::fabs(spacing[1]), std::fabs(spacing[2]) });
  const std::string sceneName = fs::path(o.Scene).stem().string();

  // The window: one for every configuration.
  vtkSmartPointer<vtkRenderWindow> window =
    vtkSmartPointer<vtkRenderWindow>::Take(vtkHybridRenderWindowFactory::CreateRenderWindow(
      o.Window.empty() ? nullptr : o.Window.c_str()));
  if (!window)
  {
    std::cerr << "hybridvr-benchmark: error: no OpenGL window: "
              << vtkHybridRenderWindowFactory::GetLastError() << "\n";
    return 3;
  }
  messages->Errors.clear();
  const std::string glRenderer = vtkHybridRenderWindowFactory::GetLastRenderer();
  const std::string windowDescription = vtkHybridRenderWindowFactory::GetLastDescription();
  window->SetSize(w, h);
  window->SetAlphaBitPlanes(1);
  window->SetMultiSamples(0);
  vtkNew<vtkRenderer> renderer;
  window->AddRenderer(renderer);
  scene->ConfigureRenderer(renderer);

  // Outputs, once the scene and the window work: written as NAME.part, renamed at the end.
  std::ofstream rowsFile, csvFile;
  if (!o.Output.empty())
  {
    rowsFile.open(o.Output + ".part", std::ios::trunc);
    if (!rowsFile)
      throw UsageError("cannot write " + o.Output);
  }
  std::ostream& rows = o.Output.empty() ? std::cout : rowsFile;
  if (!o.Csv.empty())
  {
    csvFile.open(o.Csv + ".part", std::ios::trunc);
    if (!csvFile)
      throw UsageError("cannot write " + o.Csv);
    for (size_t i = 0; i < CsvColumns.size(); ++i)
      csvFile << (i ? "," : "") << CsvColumns[i];
    csvFile << "\n";
  }
  if (!o.Images.empty())
  {
    std::error_code ec;
    fs::create_directories(o.Images, ec);
  }

  // 1. The reference, from the cache when the scene did not change.
  const std::string hash = SceneHash(o, scene, w, h);
  fs::path cacheDir = !o.Cache.empty() ? fs::path(o.Cache)
    : !o.Output.empty()               ? fs::absolute(o.Output).parent_path()
                                      : fs::current_path();
  std::error_code ec;
  fs::create_directories(cacheDir, ec);
  const fs::path cacheFile = cacheDir / ("reference-" + sceneName + "-" + hash + ".exr");
  vtkSmartPointer<vtkImageData> reference;
  bool cached = false;
  double referenceMs = 0.0;
  double referenceMaxError = std::nan("");
  if (fs::exists(cacheFile, ec))
  {
    vtkNew<vtkOIIOImageReader> reader;
    reader->SetFileName(cacheFile.string().c_str());
    reader->Update();
    vtkImageData* img = reader->GetOutput();
    int dims[3] = { 0, 0, 0 };
    img->GetDimensions(dims);
    if (!*reader->GetErrorMessage() && dims[0] == w && dims[1] == h && img->GetPointData()->GetScalars() &&
      img->GetPointData()->GetScalars()->GetNumberOfComponents() == 4)
    {
      reference = vtkSmartPointer<vtkImageData>::New();
      reference->DeepCopy(img);
      cached = true;
      std::cerr << "[" << sceneName << "] reference: cached " << cacheFile.string() << "\n";
    }
    messages->Errors.clear();
  }
  if (!reference)
  {
    std::cerr << "[" << sceneName << "] reference: integrating " << w << "x" << h << " ...\n";
    vtkNew<vtkHybridReferenceIntegrator> integrator;
    integrator->SetInputData(scene->GetVolumeData());
    integrator->SetVolumeProperty(FreshProperty(pristine));
    integrator->SetVolumeMatrix(scene->GetVolumeMatrix());
    integrator->SetCamera(renderer->GetActiveCamera());
    integrator->SetSize(w, h);
    integrator->SetBackground(scene->GetBackground());
    integrator->SetBlendMode(scene->GetBlendMode());
    integrator->SetSampleDistance(scene->GetSampleDistance());
    integrator->SetTolerance(o.ReferenceTolerance);
    const Clock::time_point t0 = Clock::now();
    if (!integrator->Render())
    {
      std::cerr << "hybridvr-benchmark: error: the reference integrator failed"
                << (messages->Errors.empty() ? "" : ": " + messages->Errors.front()) << "\n";
      return 4;
    }
    referenceMs = MsSince(t0);
    referenceMaxError = integrator->GetMaxEstimatedError();
    reference = vtkSmartPointer<vtkImageData>::New();
    reference->DeepCopy(integrator->GetOutput());
    vtkNew<vtkOIIOImageWriter> writer;
    writer->SetInputData(reference);
    writer->SetFileName(cacheFile.string().c_str());
    writer->SetAttribute("hybridvr:scene", fs::absolute(o.Scene).string().c_str());
    writer->SetAttribute("hybridvr:scene_hash", hash.c_str());
    writer->SetAttribute("hybridvr:reference_ms", referenceMs);
    writer->SetAttribute("hybridvr:max_estimated_error", referenceMaxError);
    if (!writer->Write())
    {
      std::cerr << "[" << sceneName << "] warning: cannot cache the reference: "
                << writer->GetErrorMessage() << "\n";
    }
    std::cerr << "[" << sceneName << "] reference: " << std::fixed << std::setprecision(0)
              << referenceMs << " ms, max estimated error " << std::scientific
              << std::setprecision(2) << referenceMaxError << std::defaultfloat << "\n";
    messages->Errors.clear();
  }

  // The window's framebuffer holds 8 bits per channel: even an exact mapper differs from the
  // float reference by its rounding (RMSE about 1 / (255 sqrt(12)) = 1.1e-3 on smooth images).
  // The reference rounded to 8 bits is what an exact mapper would show: the second error.
  auto reference8 = vtkSmartPointer<vtkImageData>::New();
  reference8->DeepCopy(reference);
  {
    vtkDataArray* px = reference8->GetPointData()->GetScalars();
    for (vtkIdType i = 0; i < px->GetNumberOfTuples(); ++i)
    {
      for (int ch = 0; ch < px->GetNumberOfComponents(); ++ch)
      {
        const double v = std::min(1.0, std::max(0.0, px->GetComponent(i, ch)));
        px->SetComponent(i, ch, std::round(v * 255.0) / 255.0);
      }
    }
  }

  // 2. The configurations.
  int failed = 0;
  bool warnedLeak = false;
  vtkNew<vtkHybridWindowCapture> capture;
  capture->SetRenderWindow(window);
  capture->SetShouldRender(false);
  // Rounds: every configuration renders once per round, so that a slow spell of a shared
  // machine spreads over all of them instead of hitting a few; times of all rounds are pooled.
  std::vector<std::vector<double>> allTimes(configs.size());
  std::vector<std::vector<Json>> allStats(configs.size());
  std::vector<double> allWarmupMs(configs.size(), 0.0);
  std::vector<std::string> allErrors(configs.size());
  for (int round = 0; round < rounds; ++round)
  for (size_t index = 0; index < configs.size(); ++index)
  {
    const bool lastRound = round + 1 == rounds;
    const Config& c = configs[index];
    const double sd = c.SampleDistance > 0 ? c.SampleDistance
      : c.SampleDistanceFactor > 0         ? c.SampleDistanceFactor * minSpacing
                                           : scene->GetSampleDistance();
    const std::string label = c.Label.empty() ? AutoLabel(c, sd, scene->GetSlabSteps()) : c.Label;
    Json row;
    row["scene"] = sceneName;
    row["index"] = static_cast<int>(index);
    row["label"] = label;
    row["mapper"] = c.Mapper;
    row["sample_distance"] = sd;
    row["sample_distance_factor"] = sd / minSpacing;
    const bool hybridConfig = c.Mapper == "hybrid";
    row["slab_steps"] =
      hybridConfig ? Json(c.SlabSteps > 0 ? c.SlabSteps : scene->GetSlabSteps()) : Json(nullptr);
    row["tile_size"] = hybridConfig ? Json(c.TileSize) : Json(nullptr);
    row["hole_prediction"] = hybridConfig ? Json(c.HolePrediction) : Json(nullptr);
    row["empty_space_skipping"] = hybridConfig ? Json(c.EmptySpaceSkipping) : Json(nullptr);
    row["auto_balance"] = hybridConfig ? Json(c.AutoBalance) : Json(nullptr);
    row["hole_fill"] = !hybridConfig ? Json(nullptr)
      : c.HoleFill == 0              ? Json("points")
      : c.HoleFill == 1              ? Json("pixels")
                                     : Json("default");
    row["synchronize_stages"] = hybridConfig ? Json(c.SynchronizeStages) : Json(nullptr);
    row["config"] = c.Given;

    vtkSmartPointer<vtkVolumeMapper> mapper;
    vtkHybridVolumeRayCastMapper* hybrid = nullptr;
    if (c.Mapper == "hybrid")
    {
      auto m = vtkSmartPointer<vtkHybridVolumeRayCastMapper>::New();
      m->SetSlabSteps(c.SlabSteps > 0 ? c.SlabSteps : scene->GetSlabSteps());
      m->SetTileSize(c.TileSize);
      m->SetHolePrediction(c.HolePrediction);
      m->SetEmptySpaceSkipping(c.EmptySpaceSkipping);
      m->SetAutoBalance(c.AutoBalance);
      m->SetMacroCellSize(c.MacroCellSize);
      m->SetSynchronizeStages(c.SynchronizeStages);
      if (c.HoleFill >= 0)
        m->SetHoleFillMode(c.HoleFill);
      if (c.OpacityThreshold >= 0)
        m->SetOpacityThreshold(c.OpacityThreshold);
      m->SetAutoAdjustSampleDistances(false);
      hybrid = m;
      mapper = m;
    }
    else if (c.Mapper == "vtk-gpu")
      mapper = vtkSmartPointer<vtkGPUVolumeRayCastMapper>::New();
    else
      mapper = vtkSmartPointer<vtkFixedPointVolumeRayCastMapper>::New();

    vtkSmartPointer<vtkVolume> volume = vtkSmartPointer<vtkVolume>::Take(scene->NewVolume(mapper));
    volume->SetProperty(FreshProperty(pristine));
    // ConfigureMapper (inside NewVolume) sets the scene's sample distance: ours replaces it.
    if (hybrid)
      hybrid->SetSampleDistance(sd);
    else if (auto* gpu = vtkGPUVolumeRayCastMapper::SafeDownCast(mapper))
      gpu->SetSampleDistance(static_cast<float>(sd));
    else if (auto* cpu = vtkFixedPointVolumeRayCastMapper::SafeDownCast(mapper))
    {
      cpu->SetSampleDistance(static_cast<float>(sd));
      cpu->SetInteractiveSampleDistance(static_cast<float>(sd));
    }
    renderer->AddVolume(volume);
    messages->Errors.clear();

    std::string& error = allErrors[index];
    if (error.empty() && !scene->SupportsBlendMode(mapper))
      error = std::string("blend mode ") + scene->GetBlendModeName() + " not supported";
    auto check = [&]() {
      if (error.empty() && hybrid && !hybrid->GetLastError().empty())
        error = hybrid->GetLastError();
      if (error.empty() && !messages->Errors.empty())
        error = messages->Errors.front();
      return error.empty();
    };

    std::vector<double>& times = allTimes[index];
    std::vector<Json>& stats = allStats[index];
    double& warmupMs = allWarmupMs[index];
    const size_t timedBefore = times.size();
    const Clock::time_point configStart = Clock::now();
    for (int i = 0; i < warmup && check(); ++i)
    {
      const Clock::time_point t = Clock::now();
      window->Render();
      window->WaitForCompletion();
      warmupMs += MsSince(t);
    }
    for (int i = 0; i < frames && check(); ++i)
    {
      if (i > 0 && budget > 0 &&
        std::chrono::duration<double>(Clock::now() - configStart).count() > budget / rounds)
      {
        break; // enough: at least one timed frame, then the time budget rules
      }
      const Clock::time_point t = Clock::now();
      window->Render();
      window->WaitForCompletion();
      times.push_back(MsSince(t));
      if (hybrid)
      {
        try
        {
          stats.push_back(Json::parse(hybrid->GetFrameStatisticsJSON()));
        }
        catch (const Json::exception& e)
        {
          error = std::string("statistics are not JSON: ") + e.what();
        }
      }
    }
    check();
    if (!lastRound)
    {
      std::cerr << "[" << sceneName << " round " << round + 1 << "/" << rounds << ", " << index + 1
                << "/" << configs.size() << "] " << label << ": "
                << (error.empty() ? std::to_string(static_cast<int>(std::lround(
                                      Median(std::vector<double>(times.begin() + timedBefore, times.end()))))) + " ms"
                                  : "FAILED: " + error)
                << std::endl;
      renderer->RemoveVolume(volume);
      mapper->ReleaseGraphicsResources(window);
      CheckPixelStore(window);
      continue;
    }

    double rmse = std::nan(""), maxAbs = std::nan(""), psnr = std::nan("");
    if (error.empty())
    {
      if (!capture->Capture())
        error = std::string("capture failed: ") + capture->GetErrorMessage();
      else
      {
        vtkNew<vtkOIIOImageCompare> compare;
        if (!compare->CompareImages(capture->GetOutput(), reference))
          error = std::string("comparison failed: ") + compare->GetErrorMessage();
        else
        {
          rmse = compare->GetRMSE();
          maxAbs = compare->GetMaxAbsError();
          psnr = compare->GetPSNR();
          Json channels = Json::array();
          for (int ch = 0; ch < compare->GetNumberOfChannels(); ++ch)
            channels.push_back(Num(compare->GetChannelRMSE(ch)));
          row["rmse_rgba"] = channels;
          row["pixels_above_1_255"] = static_cast<long long>(compare->GetNumberOfPixelsAboveThreshold());
          if (compare->CompareImages(capture->GetOutput(), reference8))
          {
            row["rmse_8bit_reference"] = Num(compare->GetRMSE());
            row["max_abs_8bit_reference"] = Num(compare->GetMaxAbsError());
          }
        }
        if (!o.Images.empty())
        {
          std::ostringstream name;
          name << sceneName << "-" << std::setw(2) << std::setfill('0') << index << ".png";
          vtkNew<vtkOIIOImageWriter> writer;
          writer->SetInputData(capture->GetOutput());
          writer->SetFileName((fs::path(o.Images) / name.str()).string().c_str());
          writer->SetAttribute("hybridvr:label", label.c_str());
          writer->Write();
          row["image"] = (fs::path(o.Images) / name.str()).string();
        }
      }
    }

    // What the mapper left in the GL state that VTK relies on (restored here).
    const std::string leak = CheckPixelStore(window);
    row["gl_state_leak"] = leak;
    if (!leak.empty() && !warnedLeak)
    {
      std::cerr << "[" << sceneName << "] warning: " << label << " left " << leak
                << " (VTK expects 1: a later VTK volume upload of odd-width 8-bit data reads "
                   "past its buffer); restored after every configuration, see gl_state_leak\n";
      warnedLeak = true;
    }

    row["status"] = error.empty() ? "ok" : "failed";
    row["frames"] = static_cast<int>(times.size());
    row["warmup_frames"] = warmup * rounds;
    row["rounds"] = rounds;
    row["warmup_ms"] = warmupMs;
    row["times_ms"] = times;
    row["median_ms"] = Num(Median(times));
    row["min_ms"] = Num(times.empty() ? std::nan("") : *std::min_element(times.begin(), times.end()));
    double mean = 0.0;
    for (double t : times)
      mean += t;
    row["mean_ms"] = Num(times.empty() ? std::nan("") : mean / times.size());
    row["rmse"] = Num(rmse);
    row["max_abs"] = Num(maxAbs);
    row["psnr"] = Num(psnr);
    if (!stats.empty())
    {
      const Json& last = stats.back();
      for (const char* key : { "rays", "hole_rays", "gpu_samples", "skipped_samples",
             "hole_candidates", "predicted_saturated", "slab_samples", "hole_samples", "tiles",
             "tiles_drawn", "slab_steps_used" })
      {
        if (last.contains(key))
          row[key] = last[key];
      }
      if (last.contains("slab_steps"))
        row["slab_steps_used"] = last["slab_steps"];
      // Median over the timed frames of every stage time and GPU timer.
      for (const char* group : { "stages_ms", "gpu_timer_ms" })
      {
        if (!last.contains(group) || !last[group].is_object())
          continue;
        Json medians = Json::object();
        for (auto it = last[group].begin(); it != last[group].end(); ++it)
        {
          std::vector<double> v;
          for (const Json& s : stats)
            if (s.contains(group) && s[group].contains(it.key()) && s[group][it.key()].is_number())
              v.push_back(s[group][it.key()].get<double>());
          medians[it.key()] = Num(Median(v));
        }
        row[group] = medians;
      }
      std::vector<double> mapperMs;
      for (const Json& s : stats)
        if (s.contains("frame_ms") && s["frame_ms"].is_number())
          mapperMs.push_back(s["frame_ms"].get<double>());
      row["mapper_frame_ms"] = Num(Median(mapperMs));
      Json steps = Json::array();
      for (const Json& st : stats)
        steps.push_back(st.contains("slab_steps") ? st["slab_steps"] : Json());
      row["slab_steps_per_frame"] = steps;
      if (last.contains("shader_features"))
        row["shader_features"] = last["shader_features"];
      if (last.contains("passes"))
        row["passes"] = last["passes"];
      row["hybrid_stats"] = last;
    }
    row["error"] = error;
    row["reference_cached"] = cached;
    row["reference_ms"] = referenceMs;
    row["reference_file"] = cacheFile.string();
    row["scene_hash"] = hash;
    row["scene_file"] = fs::absolute(o.Scene).lexically_normal().string();
    row["width"] = w;
    row["height"] = h;
    row["gl_renderer"] = glRenderer;
    row["window"] = windowDescription;
    row["vtk_version"] = vtkVersion::GetVTKVersion();
    row["machine"] = Machine();
    {
      std::ifstream loadavg("/proc/loadavg");
      double l1 = std::nan("");
      loadavg >> l1;
      row["load_average_1min"] = Num(l1); // a shared machine: how busy it was
    }
    rows << row.dump() << "\n";
    rows.flush();
    if (csvFile)
    {
      for (size_t i = 0; i < CsvColumns.size(); ++i)
        csvFile << (i ? "," : "") << CsvField(row.contains(CsvColumns[i]) ? row[CsvColumns[i]] : Json());
      csvFile << "\n";
      csvFile.flush();
    }

    std::ostringstream line;
    line << "[" << sceneName << " " << index + 1 << "/" << configs.size() << "] " << label << ": ";
    if (error.empty())
    {
      line << std::fixed << std::setprecision(1) << Median(times) << " ms median ("
           << times.size() << " frames), RMSE " << std::scientific << std::setprecision(3) << rmse
           << ", max " << std::defaultfloat << std::setprecision(3) << maxAbs << ", PSNR "
           << std::fixed << std::setprecision(1) << psnr << " dB";
      if (!stats.empty() && stats.back().contains("gpu_samples"))
        line << ", gpu_samples " << stats.back()["gpu_samples"].dump();
    }
    else
    {
      line << "FAILED: " << error;
      ++failed;
    }
    std::cerr << line.str() << std::endl;

    renderer->RemoveVolume(volume);
    mapper->ReleaseGraphicsResources(window);

  }
  vtkOutputWindow::SetInstance(nullptr);
  for (auto& f : { std::make_pair(&rowsFile, o.Output), std::make_pair(&csvFile, o.Csv) })
  {
    if (f.second.empty())
      continue;
    f.first->close();
    fs::rename(f.second + ".part", f.second, ec);
    if (ec)
    {
      std::cerr << "hybridvr-benchmark: error: cannot write " << f.second << ": " << ec.message() << "\n";
      return 4;
    }
  }
  return failed ? 1 : 0;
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
