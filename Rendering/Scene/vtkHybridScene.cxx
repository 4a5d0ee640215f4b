#include "vtkHybridScene.h"

#include "vtkAlgorithm.h"
#include "vtkCamera.h"
#include "vtkColorTransferFunction.h"
#include "vtkCommand.h"
#include "vtkDICOMImageReader.h"
#include "vtkDataArray.h"
#include "vtkErrorCode.h"
#include "vtkExecutive.h"
#include "vtkFixedPointVolumeRayCastMapper.h"
#include "vtkFloatArray.h"
#include "vtkDoubleArray.h"
#include "vtkGPUVolumeRayCastMapper.h"
#include "vtkImageData.h"
#include "vtkMath.h"
#include "vtkMatrix3x3.h"
#include "vtkMatrix4x4.h"
#include "vtkMetaImageReader.h"
#include "vtkNIFTIImageReader.h"
#include "vtkNew.h"
#include "vtkNrrdReader.h"
#include "vtkObjectFactory.h"
#include "vtkPiecewiseFunction.h"
#include "vtkPointData.h"
#include "vtkCellData.h"
#include "vtkRenderer.h"
#include "vtkStructuredPointsReader.h"
#include "vtkVolume.h"
#include "vtkVolumeMapper.h"
#include "vtkVolumeProperty.h"
#include "vtkXMLImageDataReader.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <array>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <set>
#include <sstream>
#include <stdexcept>
#include <vector>

vtkStandardNewMacro(vtkHybridScene);

namespace
{
using Json = nlohmann::ordered_json;
namespace fs = std::filesystem;

//------------------------------------------------------------------------------
// Everything that goes wrong while loading ends in one of these; Load() turns it into the
// one-line error message.
struct SceneError : public std::runtime_error
{
  using std::runtime_error::runtime_error;
};

[[noreturn]] void Fail(const std::string& message)
{
  throw SceneError(message);
}

std::string Quote(const std::string& text)
{
  return "\"" + text + "\"";
}

// A JSON value as it appears in a message: compact, at most 60 characters.
std::string Shown(const Json& value)
{
  std::string text = value.dump(-1, ' ', false, Json::error_handler_t::replace);
  if (text.size() > 60)
  {
    text = text.substr(0, 57) + "...";
  }
  return text;
}

std::string Number(double value)
{
  std::ostringstream os;
  os.precision(10);
  os << value;
  return os.str();
}

std::string Join(const std::string& path, const std::string& key)
{
  return path.empty() ? key : path + "." + key;
}

std::string Lower(std::string text)
{
  std::transform(text.begin(), text.end(), text.begin(),
    [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return text;
}

bool EndsWith(const std::string& text, const std::string& tail)
{
  return text.size() >= tail.size() && text.compare(text.size() - tail.size(), tail.size(), tail) == 0;
}

// Levenshtein distance, for "did you mean" hints on unknown keys.
size_t EditDistance(const std::string& a, const std::string& b)
{
  std::vector<size_t> row(b.size() + 1);
  for (size_t j = 0; j <= b.size(); ++j)
  {
    row[j] = j;
  }
  for (size_t i = 1; i <= a.size(); ++i)
  {
    size_t diagonal = row[0];
    row[0] = i;
    for (size_t j = 1; j <= b.size(); ++j)
    {
      const size_t above = row[j];
      row[j] = std::min({ row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1) });
      diagonal = above;
    }
  }
  return row[b.size()];
}

//------------------------------------------------------------------------------
// Typed access to the JSON tree. Every function names the full key path in its message.
void RequireObject(const Json& value, const std::string& path)
{
  if (!value.is_object())
  {
    Fail(Quote(path) + " must be an object, got " + Shown(value));
  }
}

void CheckKeys(const Json& object, const std::string& path, const std::vector<std::string>& allowed)
{
  for (auto it = object.begin(); it != object.end(); ++it)
  {
    const std::string& key = it.key();
    if (std::find(allowed.begin(), allowed.end(), key) != allowed.end())
    {
      continue;
    }
    std::string best;
    size_t bestDistance = 3; // suggest only close names
    for (const std::string& candidate : allowed)
    {
      const size_t d = EditDistance(Lower(key), candidate);
      if (d < bestDistance)
      {
        bestDistance = d;
        best = candidate;
      }
    }
    std::string message = "unknown key " + Quote(Join(path, key));
    if (!best.empty())
    {
      message += " (did you mean " + Quote(best) + "?)";
    }
    else
    {
      message += " (known keys:";
      for (size_t i = 0; i < allowed.size(); ++i)
      {
        message += (i ? ", " : " ") + allowed[i];
      }
      message += ")";
    }
    Fail(message);
  }
}

const Json* Find(const Json& object, const char* key)
{
  auto it = object.find(key);
  return it == object.end() ? nullptr : &*it;
}

bool IsFiniteNumber(const Json& value)
{
  return value.is_number() && std::isfinite(value.get<double>());
}

double GetNumber(const Json& value, const std::string& path, const std::string& what,
  const std::function<bool(double)>& ok)
{
  if (!IsFiniteNumber(value) || !ok(value.get<double>()))
  {
    Fail(Quote(path) + " must be " + what + ", got " + Shown(value));
  }
  return value.get<double>();
}

int GetInteger(const Json& value, const std::string& path, int lo, int hi)
{
  const std::string what = "an integer in [" + std::to_string(lo) + ", " +
    (hi == VTK_INT_MAX ? std::string("inf)") : std::to_string(hi) + "]");
  const double x = GetNumber(value, path, what,
    [&](double v) { return v == std::floor(v) && v >= lo && v <= hi; });
  return static_cast<int>(x);
}

bool GetBool(const Json& value, const std::string& path)
{
  if (!value.is_boolean())
  {
    Fail(Quote(path) + " must be true or false, got " + Shown(value));
  }
  return value.get<bool>();
}

std::string GetString(const Json& value, const std::string& path)
{
  if (!value.is_string() || value.get<std::string>().empty())
  {
    Fail(Quote(path) + " must be a non-empty string, got " + Shown(value));
  }
  return value.get<std::string>();
}

int GetChoice(const Json& value, const std::string& path,
  const std::vector<std::pair<std::string, int>>& choices)
{
  if (value.is_string())
  {
    for (const auto& choice : choices)
    {
      if (choice.first == value.get<std::string>())
      {
        return choice.second;
      }
    }
  }
  std::string names;
  for (size_t i = 0; i < choices.size(); ++i)
  {
    names += (i ? ", " : "") + Quote(choices[i].first);
  }
  Fail(Quote(path) + " must be one of " + names + ", got " + Shown(value));
}

void GetVector3(const Json& value, const std::string& path, const std::string& what,
  const std::function<bool(double)>& ok, double out[3])
{
  bool good = value.is_array() && value.size() == 3;
  for (size_t i = 0; good && i < 3; ++i)
  {
    good = IsFiniteNumber(value[i]) && ok(value[i].get<double>());
  }
  if (!good)
  {
    Fail(Quote(path) + " must be " + what + ", got " + Shown(value));
  }
  for (int i = 0; i < 3; ++i)
  {
    out[i] = value[i].get<double>();
  }
}

bool InUnit(double v)
{
  return v >= 0.0 && v <= 1.0;
}

bool Any(double)
{
  return true;
}

// A transfer function: an array of points [scalar, v1, ..., vn], strictly increasing scalars,
// values checked by `ok`.
std::vector<std::vector<double>> GetPoints(const Json& value, const std::string& path,
  size_t width, const std::string& pointText, const std::function<bool(size_t, double)>& ok)
{
  if (!value.is_array() || value.empty())
  {
    Fail(Quote(path) + " must be a non-empty array of " + pointText + " points, got " +
      Shown(value));
  }
  std::vector<std::vector<double>> points;
  for (size_t p = 0; p < value.size(); ++p)
  {
    const Json& point = value[p];
    bool good = point.is_array() && point.size() == width;
    for (size_t i = 0; good && i < width; ++i)
    {
      good = IsFiniteNumber(point[i]) && ok(i, point[i].get<double>());
    }
    if (!good)
    {
      Fail(Quote(path + "[" + std::to_string(p) + "]") + " must be " + pointText + ", got " +
        Shown(point));
    }
    std::vector<double> values(width);
    for (size_t i = 0; i < width; ++i)
    {
      values[i] = point[i].get<double>();
    }
    if (!points.empty() && !(values[0] > points.back()[0]))
    {
      Fail(Quote(path) + " must be sorted by strictly increasing scalar: point " +
        std::to_string(p) + " (" + Number(values[0]) + ") follows " + Number(points.back()[0]));
    }
    points.push_back(values);
  }
  return points;
}

//------------------------------------------------------------------------------
// The scene as written, with the defaults of DESIGN.md section 4.
struct SceneSpec
{
  std::string VolumeFile;
  bool HasArray = false;
  std::string Array;
  bool HasColor = false;
  std::vector<std::vector<double>> Color;
  bool HasOpacity = false;
  std::vector<std::vector<double>> Opacity;
  bool HasGradientOpacity = false;
  std::vector<std::vector<double>> GradientOpacity;
  double UnitDistance = 1.0;
  int Interpolation = VTK_LINEAR_INTERPOLATION;
  int BlendMode = vtkVolumeMapper::COMPOSITE_BLEND;
  bool Shade = false;
  double Ambient = 0.1;
  double Diffuse = 0.7;
  double Specular = 0.2;
  double SpecularPower = 10.0;
  bool HasPosition = false;
  double Position[3] = { 0, 0, 0 };
  bool HasFocalPoint = false;
  double FocalPoint[3] = { 0, 0, 0 };
  double ViewUp[3] = { 0, 0, 1 };
  double ViewAngle = 30.0;
  bool Parallel = false;
  bool HasParallelScale = false;
  double ParallelScale = 1.0;
  int Width = 512;
  int Height = 512;
  double Background[3] = { 0, 0, 0 };
  double SampleDistance = 0.5;
  int SlabSteps = 16;
  bool Jitter = false;
  bool HasMatrix = false;
  double Matrix[16] = { 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1 };
};

const std::vector<std::pair<std::string, int>> BlendModes = {
  { "composite", vtkVolumeMapper::COMPOSITE_BLEND },
  { "mip", vtkVolumeMapper::MAXIMUM_INTENSITY_BLEND },
  { "minip", vtkVolumeMapper::MINIMUM_INTENSITY_BLEND },
  { "average", vtkVolumeMapper::AVERAGE_INTENSITY_BLEND },
  { "additive", vtkVolumeMapper::ADDITIVE_BLEND },
};

// Parse text into JSON; duplicate keys (which nlohmann would silently overwrite) are errors.
Json ParseJson(const std::string& text)
{
  struct Frame
  {
    bool IsObject;
    std::set<std::string> Keys;
    std::string Key;
  };
  std::vector<Frame> frames;
  std::string duplicate;
  auto callback = [&](int, Json::parse_event_t event, Json& parsed) {
    switch (event)
    {
      case Json::parse_event_t::object_start:
        frames.push_back({ true, {}, {} });
        break;
      case Json::parse_event_t::array_start:
        frames.push_back({ false, {}, {} });
        break;
      case Json::parse_event_t::object_end:
      case Json::parse_event_t::array_end:
        if (!frames.empty())
        {
          frames.pop_back();
        }
        break;
      case Json::parse_event_t::key:
        if (!frames.empty() && parsed.is_string())
        {
          Frame& top = frames.back();
          top.Key = parsed.get<std::string>();
          if (!top.Keys.insert(top.Key).second && duplicate.empty())
          {
            for (const Frame& frame : frames)
            {
              if (frame.IsObject && !frame.Key.empty())
              {
                duplicate = Join(duplicate, frame.Key);
              }
            }
          }
        }
        break;
      default:
        break;
    }
    return true;
  };
  Json root;
  try
  {
    root = Json::parse(text, callback);
  }
  catch (const Json::exception& e)
  {
    std::string what = e.what();
    // "[json.exception.parse_error.101] parse error at line 1, ..." -> "parse error at line 1, ..."
    const size_t bracket = what.find("] ");
    if (what.rfind("[json.exception.", 0) == 0 && bracket != std::string::npos)
    {
      what = what.substr(bracket + 2);
    }
    Fail("invalid JSON: " + what);
  }
  if (!duplicate.empty())
  {
    Fail("duplicate key " + Quote(duplicate));
  }
  return root;
}

SceneSpec ParseSpec(const Json& root)
{
  SceneSpec spec;
  if (!root.is_object())
  {
    Fail("the scene must be a JSON object, got " + Shown(root));
  }
  CheckKeys(root, "",
    { "volume", "transfer_function", "blend_mode", "shading", "camera", "image", "sampling",
      "volume_matrix" });

  // volume
  const Json* volume = Find(root, "volume");
  if (!volume)
  {
    Fail("\"volume\" is required (e.g. \"volume\": {\"file\": \"head.vti\"})");
  }
  RequireObject(*volume, "volume");
  CheckKeys(*volume, "volume", { "file", "array" });
  const Json* file = Find(*volume, "file");
  if (!file)
  {
    Fail("\"volume.file\" is required");
  }
  spec.VolumeFile = GetString(*file, "volume.file");
  if (const Json* array = Find(*volume, "array"))
  {
    if (!array->is_null())
    {
      spec.HasArray = true;
      spec.Array = GetString(*array, "volume.array");
    }
  }

  // transfer_function
  if (const Json* tf = Find(root, "transfer_function"))
  {
    const std::string path = "transfer_function";
    RequireObject(*tf, path);
    CheckKeys(
      *tf, path, { "color", "opacity", "gradient_opacity", "unit_distance", "interpolation" });
    if (const Json* v = Find(*tf, "color"))
    {
      spec.HasColor = true;
      spec.Color = GetPoints(*v, path + ".color", 4, "[scalar, r, g, b] with r, g, b in [0, 1]",
        [](size_t i, double x) { return i == 0 || InUnit(x); });
    }
    if (const Json* v = Find(*tf, "opacity"))
    {
      spec.HasOpacity = true;
      spec.Opacity = GetPoints(*v, path + ".opacity", 2, "[scalar, opacity] with opacity in [0, 1]",
        [](size_t i, double x) { return i == 0 || InUnit(x); });
    }
    if (const Json* v = Find(*tf, "gradient_opacity"))
    {
      spec.HasGradientOpacity = true;
      spec.GradientOpacity = GetPoints(*v, path + ".gradient_opacity", 2,
        "[gradient magnitude >= 0, opacity] with opacity in [0, 1]",
        [](size_t i, double x) { return i == 0 ? x >= 0.0 : InUnit(x); });
    }
    if (const Json* v = Find(*tf, "unit_distance"))
    {
      spec.UnitDistance =
        GetNumber(*v, path + ".unit_distance", "a number > 0", [](double x) { return x > 0.0; });
    }
    if (const Json* v = Find(*tf, "interpolation"))
    {
      spec.Interpolation = GetChoice(*v, path + ".interpolation",
        { { "linear", VTK_LINEAR_INTERPOLATION }, { "nearest", VTK_NEAREST_INTERPOLATION } });
    }
  }

  if (const Json* v = Find(root, "blend_mode"))
  {
    spec.BlendMode = GetChoice(*v, "blend_mode", BlendModes);
  }

  // shading
  if (const Json* shading = Find(root, "shading"))
  {
    RequireObject(*shading, "shading");
    CheckKeys(*shading, "shading", { "enabled", "ambient", "diffuse", "specular", "specular_power" });
    if (const Json* v = Find(*shading, "enabled"))
    {
      spec.Shade = GetBool(*v, "shading.enabled");
    }
    const std::string unit = "a number in [0, 1]";
    if (const Json* v = Find(*shading, "ambient"))
    {
      spec.Ambient = GetNumber(*v, "shading.ambient", unit, InUnit);
    }
    if (const Json* v = Find(*shading, "diffuse"))
    {
      spec.Diffuse = GetNumber(*v, "shading.diffuse", unit, InUnit);
    }
    if (const Json* v = Find(*shading, "specular"))
    {
      spec.Specular = GetNumber(*v, "shading.specular", unit, InUnit);
    }
    if (const Json* v = Find(*shading, "specular_power"))
    {
      spec.SpecularPower = GetNumber(*v, "shading.specular_power", "a number in [0, 128]",
        [](double x) { return x >= 0.0 && x <= 128.0; });
    }
  }

  // camera
  if (const Json* camera = Find(root, "camera"))
  {
    RequireObject(*camera, "camera");
    CheckKeys(*camera, "camera",
      { "position", "focal_point", "view_up", "view_angle", "parallel_projection",
        "parallel_scale" });
    const std::string xyz = "[x, y, z] (3 numbers)";
    if (const Json* v = Find(*camera, "position"))
    {
      spec.HasPosition = true;
      GetVector3(*v, "camera.position", xyz, Any, spec.Position);
    }
    if (const Json* v = Find(*camera, "focal_point"))
    {
      spec.HasFocalPoint = true;
      GetVector3(*v, "camera.focal_point", xyz, Any, spec.FocalPoint);
    }
    if (const Json* v = Find(*camera, "view_up"))
    {
      GetVector3(*v, "camera.view_up", xyz + " not all 0", Any, spec.ViewUp);
      if (vtkMath::Norm(spec.ViewUp) == 0.0)
      {
        Fail("\"camera.view_up\" must be " + xyz + " not all 0, got " + Shown(*v));
      }
    }
    if (const Json* v = Find(*camera, "view_angle"))
    {
      spec.ViewAngle = GetNumber(*v, "camera.view_angle", "a number in (0, 180)",
        [](double x) { return x > 0.0 && x < 180.0; });
    }
    if (const Json* v = Find(*camera, "parallel_projection"))
    {
      spec.Parallel = GetBool(*v, "camera.parallel_projection");
    }
    if (const Json* v = Find(*camera, "parallel_scale"))
    {
      spec.HasParallelScale = true;
      spec.ParallelScale =
        GetNumber(*v, "camera.parallel_scale", "a number > 0", [](double x) { return x > 0.0; });
    }
  }

  // image
  if (const Json* image = Find(root, "image"))
  {
    RequireObject(*image, "image");
    CheckKeys(*image, "image", { "width", "height", "background" });
    if (const Json* v = Find(*image, "width"))
    {
      spec.Width = GetInteger(*v, "image.width", 1, 16384);
    }
    if (const Json* v = Find(*image, "height"))
    {
      spec.Height = GetInteger(*v, "image.height", 1, 16384);
    }
    if (const Json* v = Find(*image, "background"))
    {
      GetVector3(*v, "image.background", "[r, g, b] with values in [0, 1]", InUnit, spec.Background);
    }
  }

  // sampling
  if (const Json* sampling = Find(root, "sampling"))
  {
    RequireObject(*sampling, "sampling");
    CheckKeys(*sampling, "sampling", { "sample_distance", "slab_steps", "jitter" });
    if (const Json* v = Find(*sampling, "sample_distance"))
    {
      spec.SampleDistance = GetNumber(
        *v, "sampling.sample_distance", "a number > 0", [](double x) { return x > 0.0; });
    }
    if (const Json* v = Find(*sampling, "slab_steps"))
    {
      spec.SlabSteps = GetInteger(*v, "sampling.slab_steps", 1, VTK_INT_MAX);
    }
    if (const Json* v = Find(*sampling, "jitter"))
    {
      spec.Jitter = GetBool(*v, "sampling.jitter");
    }
  }

  // volume_matrix: null, 16 numbers or 4 rows of 4, row-major.
  if (const Json* m = Find(root, "volume_matrix"))
  {
    if (!m->is_null())
    {
      const std::string what = "null, 16 numbers or 4 rows of 4 numbers (row-major)";
      std::vector<double> values;
      if (m->is_array() && m->size() == 16)
      {
        for (const Json& x : *m)
        {
          if (!IsFiniteNumber(x))
          {
            Fail("\"volume_matrix\" must be " + what + ", got " + Shown(*m));
          }
          values.push_back(x.get<double>());
        }
      }
      else if (m->is_array() && m->size() == 4)
      {
        for (const Json& row : *m)
        {
          if (!row.is_array() || row.size() != 4)
          {
            Fail("\"volume_matrix\" must be " + what + ", got " + Shown(*m));
          }
          for (const Json& x : row)
          {
            if (!IsFiniteNumber(x))
            {
              Fail("\"volume_matrix\" must be " + what + ", got " + Shown(*m));
            }
            values.push_back(x.get<double>());
          }
        }
      }
      else
      {
        Fail("\"volume_matrix\" must be " + what + ", got " + Shown(*m));
      }
      std::copy(values.begin(), values.end(), spec.Matrix);
      if (spec.Matrix[12] != 0.0 || spec.Matrix[13] != 0.0 || spec.Matrix[14] != 0.0 ||
        spec.Matrix[15] != 1.0)
      {
        Fail("\"volume_matrix\" must be affine: its last row must be [0, 0, 0, 1]");
      }
      const double det = vtkMatrix4x4::Determinant(spec.Matrix);
      if (!std::isfinite(det) || det == 0.0)
      {
        Fail("\"volume_matrix\" must be invertible (its determinant is " + Number(det) + ")");
      }
      spec.HasMatrix = true;
    }
  }
  return spec;
}

//------------------------------------------------------------------------------
// Collects the errors that VTK's readers (and their executives and parsers) report, so that
// they become the message instead of text on the terminal.
class vtkHybridSceneErrorCollector : public vtkCommand
{
public:
  static vtkHybridSceneErrorCollector* New() { return new vtkHybridSceneErrorCollector; }

  void Execute(vtkObject* caller, unsigned long event, void* callData) override
  {
    if (event != vtkCommand::ErrorEvent)
    {
      return; // warnings are dropped
    }
    const std::string text =
      vtkHybridScene::CleanVTKMessage(callData ? static_cast<const char*>(callData) : "");
    if (text.empty())
    {
      return;
    }
    // The executive's "returned failure for request" says nothing the reader did not.
    if (vtkExecutive::SafeDownCast(caller) || text.find("returned failure for request") != std::string::npos)
    {
      this->PipelineErrors.push_back(text);
    }
    else
    {
      this->Errors.push_back(text);
    }
  }

  bool Any() const { return !this->Errors.empty() || !this->PipelineErrors.empty(); }

  std::string First() const
  {
    if (!this->Errors.empty())
    {
      return this->Errors.front();
    }
    return this->PipelineErrors.empty() ? std::string() : this->PipelineErrors.front();
  }

  std::vector<std::string> Errors;
  std::vector<std::string> PipelineErrors;
};

// Some readers' libraries (MetaIO, the DICOM parser) report problems on std::cerr only, and
// then return garbage without an error: while a volume is read, std::cerr goes to a buffer and
// whatever lands there is treated as the reader's error.
class ScopedCerrCapture
{
public:
  ScopedCerrCapture()
    : Saved(std::cerr.rdbuf(this->Buffer.rdbuf()))
  {
  }
  ~ScopedCerrCapture() { std::cerr.rdbuf(this->Saved); }
  std::string FirstLine() const
  {
    std::istringstream lines(this->Buffer.str());
    std::string line;
    while (std::getline(lines, line))
    {
      line = vtkHybridScene::OneLine(line);
      if (!line.empty())
      {
        return line;
      }
    }
    return std::string();
  }

private:
  std::ostringstream Buffer;
  std::streambuf* Saved;
  ScopedCerrCapture(const ScopedCerrCapture&) = delete;
  void operator=(const ScopedCerrCapture&) = delete;
};

void Observe(vtkObject* object, vtkCommand* observer)
{
  if (object)
  {
    object->AddObserver(vtkCommand::ErrorEvent, observer);
    object->AddObserver(vtkCommand::WarningEvent, observer);
  }
}

const char* SupportedFormats =
  "supported: .vti, .mhd, .mha, .nii, .nii.gz, .nrrd, .nhdr, .vtk, or a folder of DICOM files";

// Read any supported volume format. Throws SceneError with the reason.
vtkSmartPointer<vtkImageData> ReadVolume(const std::string& path, double& rescaleSlope,
  double& rescaleIntercept)
{
  rescaleSlope = 1.0;
  rescaleIntercept = 0.0;
  std::error_code ec;
  const bool isDirectory = fs::is_directory(path, ec);
  const std::string name = Lower(fs::path(path).filename().string());
  const std::string cannot = "cannot read volume " + path + ": ";

  ScopedCerrCapture cerrText;
  vtkNew<vtkHybridSceneErrorCollector> errors;
  vtkSmartPointer<vtkAlgorithm> reader;
  vtkNIFTIImageReader* nifti = nullptr;
  vtkDICOMImageReader* dicom = nullptr;

  if (isDirectory)
  {
    size_t files = 0;
    for (const auto& entry : fs::directory_iterator(path, ec))
    {
      files += entry.is_regular_file(ec) ? 1 : 0;
    }
    if (files == 0)
    {
      Fail(cannot + "the folder holds no files (a folder volume must be one DICOM series)");
    }
    auto r = vtkSmartPointer<vtkDICOMImageReader>::New();
    Observe(r, errors);
    r->SetDirectoryName(path.c_str());
    dicom = r;
    reader = r;
  }
  else if (EndsWith(name, ".vti"))
  {
    auto r = vtkSmartPointer<vtkXMLImageDataReader>::New();
    Observe(r, errors);
    r->SetReaderErrorObserver(errors);
    r->SetParserErrorObserver(errors);
    if (!r->CanReadFile(path.c_str()))
    {
      Fail(cannot + "not a VTK XML image data file");
    }
    r->SetFileName(path.c_str());
    reader = r;
  }
  else if (EndsWith(name, ".mhd") || EndsWith(name, ".mha"))
  {
    auto r = vtkSmartPointer<vtkMetaImageReader>::New();
    Observe(r, errors);
    if (!r->CanReadFile(path.c_str()))
    {
      Fail(cannot + "not a MetaImage file");
    }
    r->SetFileName(path.c_str());
    reader = r;
  }
  else if (EndsWith(name, ".nii") || EndsWith(name, ".nii.gz"))
  {
    auto r = vtkSmartPointer<vtkNIFTIImageReader>::New();
    Observe(r, errors);
    if (!r->CanReadFile(path.c_str()))
    {
      Fail(cannot + "not a NIfTI file");
    }
    r->SetFileName(path.c_str());
    nifti = r;
    reader = r;
  }
  else if (EndsWith(name, ".nrrd") || EndsWith(name, ".nhdr"))
  {
    auto r = vtkSmartPointer<vtkNrrdReader>::New();
    Observe(r, errors);
    if (!r->CanReadFile(path.c_str()))
    {
      Fail(cannot + "not a NRRD file");
    }
    r->SetFileName(path.c_str());
    reader = r;
  }
  else if (EndsWith(name, ".vtk"))
  {
    auto r = vtkSmartPointer<vtkStructuredPointsReader>::New();
    Observe(r, errors);
    r->SetFileName(path.c_str());
    if (!r->IsFileStructuredPoints())
    {
      Fail(cannot + (errors->Any() ? errors->First()
                                   : std::string("not a legacy VTK structured points file")));
    }
    reader = r;
  }
  else
  {
    Fail("unsupported volume format: " + path + " (" + SupportedFormats + ")");
  }

  Observe(reader->GetExecutive(), errors);
  reader->Update();

  if (errors->Any())
  {
    Fail(cannot + (dicom ? "not a readable DICOM series (" + errors->First() + ")" : errors->First()));
  }
  // The DICOM parser also prints harmless remarks about real-world files: only VTK's errors
  // count there.
  const std::string printed = cerrText.FirstLine();
  if (!printed.empty() && !dicom)
  {
    Fail(cannot + printed);
  }
  if (reader->GetErrorCode() != vtkErrorCode::NoError)
  {
    Fail(cannot + vtkErrorCode::GetStringFromErrorCode(reader->GetErrorCode()));
  }
  vtkImageData* image = vtkImageData::SafeDownCast(reader->GetOutputDataObject(0));
  if (!image || image->GetNumberOfPoints() <= 0)
  {
    Fail(cannot + "the file holds no voxels");
  }
  if (nifti)
  {
    rescaleSlope = nifti->GetRescaleSlope();
    rescaleIntercept = nifti->GetRescaleIntercept();
  }
  if (dicom)
  {
    rescaleSlope = dicom->GetRescaleSlope();
    rescaleIntercept = dicom->GetRescaleOffset();
  }
  if (rescaleSlope == 0.0 || !std::isfinite(rescaleSlope) || !std::isfinite(rescaleIntercept))
  {
    // NIfTI: scl_slope 0 means "no scaling".
    rescaleSlope = 1.0;
    rescaleIntercept = 0.0;
  }
  vtkSmartPointer<vtkImageData> result = image;
  return result;
}

// Choose the array to render; throws with the reason.
vtkDataArray* ChooseArray(vtkImageData* image, const SceneSpec& spec, const std::string& path,
  std::string& arrayName)
{
  vtkPointData* pd = image->GetPointData();
  vtkDataArray* array = nullptr;
  if (spec.HasArray)
  {
    array = pd->GetArray(spec.Array.c_str());
    if (!array)
    {
      if (pd->GetAbstractArray(spec.Array.c_str()))
      {
        Fail("volume array " + Quote(spec.Array) + " in " + path + " is not numeric");
      }
      std::string names;
      for (int i = 0; i < pd->GetNumberOfArrays(); ++i)
      {
        const char* n = pd->GetArrayName(i);
        names += (i ? ", " : "") + Quote(n ? n : "");
      }
      Fail("volume array " + Quote(spec.Array) + " not found in " + path + " (point arrays: " +
        (names.empty() ? std::string("none") : names) + ")");
    }
  }
  else
  {
    array = pd->GetScalars();
    for (int i = 0; !array && i < pd->GetNumberOfArrays(); ++i)
    {
      array = pd->GetArray(i);
    }
    if (!array)
    {
      if (image->GetCellData()->GetNumberOfArrays() > 0)
      {
        Fail("cannot read volume " + path +
          ": it has only cell data arrays (cell scalars are not supported yet)");
      }
      Fail("cannot read volume " + path + ": it has no point data array");
    }
  }
  arrayName = array->GetName() ? array->GetName() : "";
  if (array->GetNumberOfComponents() != 1)
  {
    Fail("multi-component volumes are not supported yet (array " + Quote(arrayName) + " of " +
      path + " has " + std::to_string(array->GetNumberOfComponents()) + " components)");
  }
  if (array->GetNumberOfTuples() != image->GetNumberOfPoints())
  {
    Fail("cannot read volume " + path + ": array " + Quote(arrayName) + " has " +
      std::to_string(array->GetNumberOfTuples()) + " values for " +
      std::to_string(image->GetNumberOfPoints()) + " voxels");
  }
  return array;
}

// v * slope + intercept, as float (double when the input is double).
vtkSmartPointer<vtkDataArray> Rescale(vtkDataArray* in, double slope, double intercept)
{
  vtkSmartPointer<vtkDataArray> out;
  if (in->GetDataType() == VTK_DOUBLE)
  {
    out = vtkSmartPointer<vtkDoubleArray>::New();
  }
  else
  {
    out = vtkSmartPointer<vtkFloatArray>::New();
  }
  out->SetName(in->GetName());
  out->SetNumberOfComponents(1);
  const vtkIdType n = in->GetNumberOfTuples();
  out->SetNumberOfTuples(n);
  for (vtkIdType i = 0; i < n; ++i)
  {
    out->SetComponent(i, 0, in->GetComponent(i, 0) * slope + intercept);
  }
  return out;
}

std::string ReadTextFile(const std::string& path)
{
  std::error_code ec;
  if (!fs::exists(path, ec))
  {
    Fail("scene file not found: " + path);
  }
  if (fs::is_directory(path, ec))
  {
    Fail("the scene is a folder, not a file: " + path);
  }
  std::ifstream in(path, std::ios::binary);
  if (!in)
  {
    Fail("cannot read scene file " + path + ": " + std::strerror(errno));
  }
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad())
  {
    Fail("cannot read scene file " + path + ": " + std::strerror(errno));
  }
  return text.str();
}
} // namespace

//------------------------------------------------------------------------------
vtkHybridScene::vtkHybridScene()
{
  this->Clear();
}

//------------------------------------------------------------------------------
vtkHybridScene::~vtkHybridScene() = default;

//------------------------------------------------------------------------------
void vtkHybridScene::Clear()
{
  const SceneSpec defaults;
  this->VolumeFileName.clear();
  this->ArrayName.clear();
  this->VolumeData = nullptr;
  this->VolumeProperty = nullptr;
  this->VolumeMatrix = nullptr;
  this->BlendMode = defaults.BlendMode;
  this->ImageWidth = defaults.Width;
  this->ImageHeight = defaults.Height;
  std::copy(defaults.Background, defaults.Background + 3, this->Background);
  this->SampleDistance = defaults.SampleDistance;
  this->SlabSteps = defaults.SlabSteps;
  this->Jitter = defaults.Jitter;
  std::fill(this->CameraPosition, this->CameraPosition + 3, 0.0);
  this->CameraPosition[1] = -1.0;
  std::fill(this->CameraFocalPoint, this->CameraFocalPoint + 3, 0.0);
  std::copy(defaults.ViewUp, defaults.ViewUp + 3, this->CameraViewUp);
  this->CameraViewAngle = defaults.ViewAngle;
  this->CameraParallelProjection = defaults.Parallel;
  this->CameraParallelScale = defaults.ParallelScale;
}

//------------------------------------------------------------------------------
int vtkHybridScene::LoadFile(const char* path)
{
  this->Clear();
  this->ErrorMessage.clear();
  this->SceneName = (path && *path) ? path : "scene";
  if (!path || !*path)
  {
    this->ErrorMessage = "no scene file given";
    this->Modified();
    return 0;
  }
  std::string text;
  try
  {
    text = ReadTextFile(path);
  }
  catch (const SceneError& e)
  {
    this->ErrorMessage = OneLine(e.what());
    this->Modified();
    return 0;
  }
  std::error_code ec;
  fs::path base = fs::absolute(fs::path(path), ec).parent_path();
  return this->Load(text, base.string());
}

//------------------------------------------------------------------------------
int vtkHybridScene::LoadString(const char* json, const char* baseDir)
{
  this->Clear();
  this->ErrorMessage.clear();
  this->SceneName = "scene";
  std::error_code ec;
  const std::string base = (baseDir && *baseDir) ? std::string(baseDir) : fs::current_path(ec).string();
  return this->Load(json ? json : "", base);
}

//------------------------------------------------------------------------------
int vtkHybridScene::Load(const std::string& text, const std::string& baseDir)
{
  try
  {
    const SceneSpec spec = ParseSpec(ParseJson(text));

    // The volume file.
    fs::path file(spec.VolumeFile);
    if (file.is_relative())
    {
      file = fs::path(baseDir) / file;
    }
    std::error_code ec;
    fs::path normal = fs::absolute(file, ec).lexically_normal();
    std::string volumePath = normal.string();
    if (volumePath.size() > 1 && volumePath.back() == '/')
    {
      volumePath.pop_back();
    }
    if (!fs::exists(normal, ec))
    {
      Fail("volume file not found: " + volumePath);
    }
    double slope = 1.0, intercept = 0.0;
    vtkSmartPointer<vtkImageData> image = ReadVolume(volumePath, slope, intercept);
    std::string arrayName;
    vtkDataArray* chosen = ChooseArray(image, spec, volumePath, arrayName);

    double spacing[3];
    image->GetSpacing(spacing);
    for (int i = 0; i < 3; ++i)
    {
      if (!std::isfinite(spacing[i]) || spacing[i] <= 0.0)
      {
        Fail("cannot read volume " + volumePath + ": its spacing (" + Number(spacing[0]) + ", " +
          Number(spacing[1]) + ", " + Number(spacing[2]) + ") must be positive");
      }
    }
    double origin[3];
    image->GetOrigin(origin);
    if (!std::isfinite(origin[0]) || !std::isfinite(origin[1]) || !std::isfinite(origin[2]))
    {
      Fail("cannot read volume " + volumePath + ": its origin is not finite");
    }

    // A fresh image: same geometry, identity direction, the one array as active scalars.
    auto data = vtkSmartPointer<vtkImageData>::New();
    data->SetExtent(image->GetExtent());
    data->SetOrigin(origin);
    data->SetSpacing(spacing);
    vtkSmartPointer<vtkDataArray> scalars = chosen;
    if (slope != 1.0 || intercept != 0.0)
    {
      scalars = Rescale(chosen, slope, intercept);
    }
    data->GetPointData()->SetScalars(scalars);

    // World placement: volume_matrix * (the file's direction about the origin).
    vtkSmartPointer<vtkMatrix4x4> matrix;
    if (spec.HasMatrix)
    {
      matrix = vtkSmartPointer<vtkMatrix4x4>::New();
      matrix->DeepCopy(spec.Matrix);
    }
    vtkMatrix3x3* direction = image->GetDirectionMatrix();
    if (direction && !direction->IsIdentity())
    {
      auto placed = vtkSmartPointer<vtkMatrix4x4>::New(); // [D | o - D o]
      for (int r = 0; r < 3; ++r)
      {
        double t = origin[r];
        for (int c = 0; c < 3; ++c)
        {
          placed->SetElement(r, c, direction->GetElement(r, c));
          t -= direction->GetElement(r, c) * origin[c];
        }
        placed->SetElement(r, 3, t);
      }
      if (matrix)
      {
        vtkMatrix4x4::Multiply4x4(matrix, placed, placed);
      }
      matrix = placed;
    }

    // Transfer functions: given, or ramps over the data's range.
    double range[2];
    scalars->GetRange(range, 0);
    if (!std::isfinite(range[0]) || !std::isfinite(range[1]) || range[0] > range[1])
    {
      range[0] = 0.0;
      range[1] = 1.0;
    }
    if (range[1] <= range[0])
    {
      range[1] = range[0] + 1.0;
    }
    vtkNew<vtkColorTransferFunction> color;
    if (spec.HasColor)
    {
      for (const auto& p : spec.Color)
      {
        color->AddRGBPoint(p[0], p[1], p[2], p[3]);
      }
    }
    else
    {
      color->AddRGBPoint(range[0], 0.0, 0.0, 0.0);
      color->AddRGBPoint(range[1], 1.0, 1.0, 1.0);
    }
    vtkNew<vtkPiecewiseFunction> opacity;
    if (spec.HasOpacity)
    {
      for (const auto& p : spec.Opacity)
      {
        opacity->AddPoint(p[0], p[1]);
      }
    }
    else
    {
      opacity->AddPoint(range[0], 0.0);
      opacity->AddPoint(range[1], 1.0);
    }
    auto property = vtkSmartPointer<vtkVolumeProperty>::New();
    property->SetColor(color);
    property->SetScalarOpacity(opacity);
    if (spec.HasGradientOpacity)
    {
      vtkNew<vtkPiecewiseFunction> gradient;
      for (const auto& p : spec.GradientOpacity)
      {
        gradient->AddPoint(p[0], p[1]);
      }
      property->SetGradientOpacity(gradient);
    }
    property->SetScalarOpacityUnitDistance(spec.UnitDistance);
    property->SetInterpolationType(spec.Interpolation);
    property->SetShade(spec.Shade ? 1 : 0);
    property->SetAmbient(spec.Ambient);
    property->SetDiffuse(spec.Diffuse);
    property->SetSpecular(spec.Specular);
    property->SetSpecularPower(spec.SpecularPower);
    property->SetIndependentComponents(1);

    // Commit.
    this->VolumeFileName = volumePath;
    this->ArrayName = arrayName;
    this->VolumeData = data;
    this->VolumeProperty = property;
    this->VolumeMatrix = matrix;
    this->BlendMode = spec.BlendMode;
    this->ImageWidth = spec.Width;
    this->ImageHeight = spec.Height;
    std::copy(spec.Background, spec.Background + 3, this->Background);
    this->SampleDistance = spec.SampleDistance;
    this->SlabSteps = spec.SlabSteps;
    this->Jitter = spec.Jitter;

    // Camera: resolve the defaults against the volume's world bounds (vtkRenderer::ResetCamera).
    double bounds[6];
    this->GetWorldBounds(bounds);
    const double center[3] = { 0.5 * (bounds[0] + bounds[1]), 0.5 * (bounds[2] + bounds[3]),
      0.5 * (bounds[4] + bounds[5]) };
    double radius = 0.0;
    for (int i = 0; i < 3; ++i)
    {
      radius += (bounds[2 * i + 1] - bounds[2 * i]) * (bounds[2 * i + 1] - bounds[2 * i]);
    }
    radius = radius > 0.0 ? 0.5 * std::sqrt(radius) : 0.5;
    double focal[3];
    std::copy(spec.HasFocalPoint ? spec.FocalPoint : center,
      (spec.HasFocalPoint ? spec.FocalPoint : center) + 3, focal);
    double up[3] = { spec.ViewUp[0], spec.ViewUp[1], spec.ViewUp[2] };
    double position[3];
    double parallelScale = spec.ParallelScale;
    if (spec.HasPosition)
    {
      std::copy(spec.Position, spec.Position + 3, position);
    }
    else
    {
      double toCamera[3] = { 0.0, -1.0, 0.0 };
      double upUnit[3] = { up[0], up[1], up[2] };
      vtkMath::Normalize(upUnit);
      if (std::fabs(vtkMath::Dot(upUnit, toCamera)) > 0.999)
      {
        toCamera[1] = 0.0;
        toCamera[2] = 1.0;
      }
      double angle = vtkMath::RadiansFromDegrees(spec.ViewAngle);
      const double aspect = static_cast<double>(spec.Width) / spec.Height;
      double fitScale = radius;
      if (aspect < 1.0)
      {
        angle = 2.0 * std::atan(std::tan(0.5 * angle) * aspect);
        fitScale /= aspect;
      }
      const double distance = radius / std::sin(0.5 * angle);
      for (int i = 0; i < 3; ++i)
      {
        position[i] = focal[i] + distance * toCamera[i];
      }
      if (!spec.HasParallelScale)
      {
        parallelScale = fitScale;
      }
    }
    double view[3] = { focal[0] - position[0], focal[1] - position[1], focal[2] - position[2] };
    if (vtkMath::Normalize(view) == 0.0)
    {
      Fail("\"camera.position\" must differ from \"camera.focal_point\" (both are [" +
        Number(focal[0]) + ", " + Number(focal[1]) + ", " + Number(focal[2]) + "])");
    }
    double upUnit[3] = { up[0], up[1], up[2] };
    vtkMath::Normalize(upUnit);
    double side[3];
    vtkMath::Cross(view, upUnit, side);
    if (vtkMath::Norm(side) < 1e-6)
    {
      Fail("\"camera.view_up\" must not be parallel to the view direction (focal_point - "
           "position)");
    }
    std::copy(position, position + 3, this->CameraPosition);
    std::copy(focal, focal + 3, this->CameraFocalPoint);
    std::copy(up, up + 3, this->CameraViewUp);
    this->CameraViewAngle = spec.ViewAngle;
    this->CameraParallelProjection = spec.Parallel;
    this->CameraParallelScale = parallelScale;
  }
  catch (const SceneError& e)
  {
    this->Clear();
    this->ErrorMessage = OneLine(this->SceneName + ": " + e.what());
    this->Modified();
    return 0;
  }
  catch (const std::exception& e)
  {
    this->Clear();
    this->ErrorMessage = OneLine(this->SceneName + ": " + e.what());
    this->Modified();
    return 0;
  }
  this->ErrorMessage.clear();
  this->Modified();
  return 1;
}

//------------------------------------------------------------------------------
vtkImageData* vtkHybridScene::GetVolumeData()
{
  return this->VolumeData;
}

//------------------------------------------------------------------------------
vtkVolumeProperty* vtkHybridScene::GetVolumeProperty()
{
  return this->VolumeProperty;
}

//------------------------------------------------------------------------------
vtkMatrix4x4* vtkHybridScene::GetVolumeMatrix()
{
  return this->VolumeMatrix;
}

//------------------------------------------------------------------------------
const char* vtkHybridScene::GetBlendModeName(int blendMode)
{
  for (const auto& mode : BlendModes)
  {
    if (mode.second == blendMode)
    {
      return mode.first.c_str();
    }
  }
  return "unknown";
}

//------------------------------------------------------------------------------
const char* vtkHybridScene::GetBlendModeName()
{
  return vtkHybridScene::GetBlendModeName(this->BlendMode);
}

//------------------------------------------------------------------------------
void vtkHybridScene::GetWorldBounds(double bounds[6])
{
  if (!this->VolumeData)
  {
    bounds[0] = bounds[2] = bounds[4] = 0.0;
    bounds[1] = bounds[3] = bounds[5] = 0.0;
    return;
  }
  double local[6];
  this->VolumeData->GetBounds(local);
  if (!this->VolumeMatrix)
  {
    std::copy(local, local + 6, bounds);
    return;
  }
  for (int i = 0; i < 3; ++i)
  {
    bounds[2 * i] = VTK_DOUBLE_MAX;
    bounds[2 * i + 1] = -VTK_DOUBLE_MAX;
  }
  for (int corner = 0; corner < 8; ++corner)
  {
    const double p[4] = { local[(corner & 1) ? 1 : 0], local[(corner & 2) ? 3 : 2],
      local[(corner & 4) ? 5 : 4], 1.0 };
    double q[4];
    this->VolumeMatrix->MultiplyPoint(p, q);
    for (int i = 0; i < 3; ++i)
    {
      bounds[2 * i] = std::min(bounds[2 * i], q[i]);
      bounds[2 * i + 1] = std::max(bounds[2 * i + 1], q[i]);
    }
  }
}

//------------------------------------------------------------------------------
void vtkHybridScene::ConfigureCamera(vtkCamera* camera)
{
  if (!camera)
  {
    return;
  }
  camera->SetPosition(this->CameraPosition);
  camera->SetFocalPoint(this->CameraFocalPoint);
  camera->SetViewUp(this->CameraViewUp);
  camera->OrthogonalizeViewUp();
  camera->SetViewAngle(this->CameraViewAngle);
  camera->SetParallelProjection(this->CameraParallelProjection ? 1 : 0);
  camera->SetParallelScale(this->CameraParallelScale);

  // Clipping range that holds the volume: the depths of its world-box corners along the view
  // direction, a little room on both sides, near at least 1/1000 of far (a 24-bit depth
  // buffer's tolerance in vtkRenderer).
  double bounds[6];
  this->GetWorldBounds(bounds);
  double view[3] = { this->CameraFocalPoint[0] - this->CameraPosition[0],
    this->CameraFocalPoint[1] - this->CameraPosition[1],
    this->CameraFocalPoint[2] - this->CameraPosition[2] };
  vtkMath::Normalize(view);
  double nearest = VTK_DOUBLE_MAX;
  double farthest = -VTK_DOUBLE_MAX;
  for (int corner = 0; corner < 8; ++corner)
  {
    const double p[3] = { bounds[(corner & 1) ? 1 : 0], bounds[(corner & 2) ? 3 : 2],
      bounds[(corner & 4) ? 5 : 4] };
    const double depth = (p[0] - this->CameraPosition[0]) * view[0] +
      (p[1] - this->CameraPosition[1]) * view[1] + (p[2] - this->CameraPosition[2]) * view[2];
    nearest = std::min(nearest, depth);
    farthest = std::max(farthest, depth);
  }
  if (!(farthest > 0.0))
  {
    // The volume is behind the camera: any valid range shows nothing.
    farthest = 1.0;
    nearest = 0.5;
  }
  const double room = 0.01 * (farthest - std::max(nearest, 0.0)) + 1e-6 * farthest;
  nearest = std::max(nearest, 0.0) - room;
  farthest = farthest + room;
  nearest = std::max(nearest, 0.001 * farthest);
  camera->SetClippingRange(nearest, farthest);
}

//------------------------------------------------------------------------------
void vtkHybridScene::ConfigureRenderer(vtkRenderer* renderer)
{
  if (!renderer)
  {
    return;
  }
  renderer->SetBackground(this->Background);
  renderer->SetBackgroundAlpha(0.0);
  this->ConfigureCamera(renderer->GetActiveCamera());
}

//------------------------------------------------------------------------------
void vtkHybridScene::ConfigureMapper(vtkVolumeMapper* mapper)
{
  if (!mapper)
  {
    return;
  }
  if (this->VolumeData)
  {
    mapper->SetInputData(this->VolumeData);
  }
  mapper->SetBlendMode(this->BlendMode);
  if (auto gpu = vtkGPUVolumeRayCastMapper::SafeDownCast(mapper))
  {
    gpu->SetAutoAdjustSampleDistances(0);
    gpu->SetLockSampleDistanceToInputSpacing(0);
    gpu->SetSampleDistance(static_cast<float>(this->SampleDistance));
    gpu->SetImageSampleDistance(1.0f);
    gpu->SetUseJittering(this->Jitter ? 1 : 0);
  }
  else if (auto cpu = vtkFixedPointVolumeRayCastMapper::SafeDownCast(mapper))
  {
    cpu->SetAutoAdjustSampleDistances(0);
    cpu->SetLockSampleDistanceToInputSpacing(0);
    cpu->SetSampleDistance(static_cast<float>(this->SampleDistance));
    cpu->SetInteractiveSampleDistance(static_cast<float>(this->SampleDistance));
    cpu->SetImageSampleDistance(1.0f);
    cpu->SetMinimumImageSampleDistance(1.0f);
    cpu->SetMaximumImageSampleDistance(1.0f);
  }
}

//------------------------------------------------------------------------------
bool vtkHybridScene::SupportsBlendMode(vtkVolumeMapper* mapper)
{
  if (vtkFixedPointVolumeRayCastMapper::SafeDownCast(mapper))
  {
    return this->BlendMode != vtkVolumeMapper::AVERAGE_INTENSITY_BLEND;
  }
  return mapper != nullptr;
}

//------------------------------------------------------------------------------
vtkVolume* vtkHybridScene::NewVolume(vtkVolumeMapper* mapper)
{
  vtkVolume* volume = vtkVolume::New();
  if (mapper)
  {
    this->ConfigureMapper(mapper);
    volume->SetMapper(mapper);
  }
  if (this->VolumeProperty)
  {
    volume->SetProperty(this->VolumeProperty);
  }
  if (this->VolumeMatrix)
  {
    volume->SetUserMatrix(this->VolumeMatrix);
  }
  return volume;
}

//------------------------------------------------------------------------------
void vtkHybridScene::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "SceneName: " << this->SceneName << "\n";
  os << indent << "ErrorMessage: " << this->ErrorMessage << "\n";
  os << indent << "VolumeFileName: " << this->VolumeFileName << "\n";
  os << indent << "ArrayName: " << this->ArrayName << "\n";
  os << indent << "VolumeData: " << this->VolumeData.Get() << "\n";
  os << indent << "VolumeProperty: " << this->VolumeProperty.Get() << "\n";
  os << indent << "VolumeMatrix: ";
  if (this->VolumeMatrix)
  {
    for (int i = 0; i < 16; ++i)
    {
      os << (i ? " " : "") << this->VolumeMatrix->GetData()[i];
    }
    os << "\n";
  }
  else
  {
    os << "(none)\n";
  }
  os << indent << "BlendMode: " << this->GetBlendModeName() << "\n";
  os << indent << "ImageWidth: " << this->ImageWidth << "\n";
  os << indent << "ImageHeight: " << this->ImageHeight << "\n";
  os << indent << "Background: " << this->Background[0] << " " << this->Background[1] << " "
     << this->Background[2] << "\n";
  os << indent << "SampleDistance: " << this->SampleDistance << "\n";
  os << indent << "SlabSteps: " << this->SlabSteps << "\n";
  os << indent << "Jitter: " << (this->Jitter ? "true" : "false") << "\n";
  os << indent << "CameraPosition: " << this->CameraPosition[0] << " " << this->CameraPosition[1]
     << " " << this->CameraPosition[2] << "\n";
  os << indent << "CameraFocalPoint: " << this->CameraFocalPoint[0] << " "
     << this->CameraFocalPoint[1] << " " << this->CameraFocalPoint[2] << "\n";
  os << indent << "CameraViewUp: " << this->CameraViewUp[0] << " " << this->CameraViewUp[1] << " "
     << this->CameraViewUp[2] << "\n";
  os << indent << "CameraViewAngle: " << this->CameraViewAngle << "\n";
  os << indent << "CameraParallelProjection: " << (this->CameraParallelProjection ? "true" : "false")
     << "\n";
  os << indent << "CameraParallelScale: " << this->CameraParallelScale << "\n";
}

//------------------------------------------------------------------------------
std::string vtkHybridScene::OneLine(std::string text)
{
  for (char& c : text)
  {
    if (c == '\n' || c == '\r' || c == '\t')
    {
      c = ' ';
    }
  }
  // Collapse runs of blanks and trim.
  std::string out;
  for (char c : text)
  {
    if (c == ' ' && (out.empty() || out.back() == ' '))
    {
      continue;
    }
    out += c;
  }
  while (!out.empty() && out.back() == ' ')
  {
    out.pop_back();
  }
  return out;
}

//------------------------------------------------------------------------------
std::string vtkHybridScene::CleanVTKMessage(const std::string& raw)
{
  std::istringstream lines(raw);
  std::string line;
  while (std::getline(lines, line))
  {
    if (line.rfind("ERROR: In ", 0) == 0 || line.rfind("Warning: In ", 0) == 0 ||
      line.rfind("Generic Warning: In ", 0) == 0)
    {
      continue;
    }
    line = vtkHybridScene::OneLine(line);
    if (line.empty())
    {
      continue;
    }
    const size_t paren = line.find(" (0x");
    const size_t close = line.find("): ");
    if (paren != std::string::npos && close != std::string::npos && paren < close &&
      line.find(' ') == paren)
    {
      line = line.substr(close + 3);
    }
    return vtkHybridScene::OneLine(line);
  }
  return std::string();
}
