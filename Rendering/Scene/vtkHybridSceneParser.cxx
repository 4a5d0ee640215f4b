#include "vtkHybridSceneParser.h"

#include "vtkMath.h"
#include "vtkMatrix4x4.h"
#include "vtkObjectFactory.h"
#include "vtkHybridSceneStrings.h"

#include <nlohmann/json.hpp>

#include <cmath>
#include <functional>
#include <set>
#include <stdexcept>
#include <utility>
#include <vector>

vtkStandardNewMacro(vtkHybridSceneParser);

namespace
{
using Json = nlohmann::ordered_json;
using vtkHybridSceneStrings::Lower;
using vtkHybridSceneStrings::Number;
using vtkHybridSceneStrings::Quote;

// Every rule that is broken ends in one of these; Parse() turns it into the message.
struct ParseError : public std::runtime_error
{
  using std::runtime_error::runtime_error;
};

[[noreturn]] void Fail(const std::string& message)
{
  throw ParseError(message);
}

std::string Compact(const Json& scalar)
{
  return scalar.dump(-1, ' ', false, Json::error_handler_t::replace);
}

// A JSON value as it appears in a message: compact (as Json::dump() writes it), at most 60
// characters. The value comes from the user's file and may be nested arbitrarily deep: it is
// walked with an explicit stack (never recursively, as dump() would) and the walk stops as soon
// as the text is longer than the 60 characters it may show.
std::string Shown(const Json& value)
{
  constexpr size_t limit = 60;
  struct Level
  {
    const Json* Container;
    Json::const_iterator Next;
  };
  std::vector<Level> stack;
  std::string text;
  auto enter = [&](const Json& v) {
    if (v.is_object() || v.is_array())
    {
      text += v.is_object() ? '{' : '[';
      stack.push_back({ &v, v.cbegin() });
    }
    else
    {
      text += Compact(v);
    }
  };
  enter(value);
  while (!stack.empty() && text.size() <= limit)
  {
    Level& top = stack.back();
    const Json& container = *top.Container;
    if (top.Next == container.cend())
    {
      text += container.is_object() ? '}' : ']';
      stack.pop_back();
      continue;
    }
    if (top.Next != container.cbegin())
    {
      text += ',';
    }
    if (container.is_object())
    {
      text += Compact(Json(top.Next.key())) + ":";
    }
    const Json& child = *top.Next;
    ++top.Next;
    enter(child); // may grow the stack: `top` is not used after this
  }
  if (text.size() > limit)
  {
    text = text.substr(0, limit - 3) + "...";
  }
  return text;
}

// A key as a message shows it: at most 60 characters (a key may be a megabyte long).
std::string Cut(const std::string& key)
{
  return key.size() <= 60 ? key : key.substr(0, 57) + "...";
}

std::string Join(const std::string& path, const std::string& key)
{
  return path.empty() ? key : path + "." + key;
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
    std::string message = "unknown key " + Quote(Cut(Join(path, key)));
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

bool Positive(double v)
{
  return v > 0.0;
}

// A transfer function: an array of points [scalar, v1, ..., vn], strictly increasing scalars,
// values checked by `ok`.
template <size_t Width>
std::vector<std::array<double, Width>> GetPoints(const Json& value, const std::string& path,
  const std::string& pointText, const std::function<bool(size_t, double)>& ok)
{
  if (!value.is_array() || value.empty())
  {
    Fail(Quote(path) + " must be a non-empty array of " + pointText + " points, got " +
      Shown(value));
  }
  std::vector<std::array<double, Width>> points;
  for (size_t p = 0; p < value.size(); ++p)
  {
    const Json& point = value[p];
    bool good = point.is_array() && point.size() == Width;
    for (size_t i = 0; good && i < Width; ++i)
    {
      good = IsFiniteNumber(point[i]) && ok(i, point[i].get<double>());
    }
    if (!good)
    {
      Fail(Quote(path + "[" + std::to_string(p) + "]") + " must be " + pointText + ", got " +
        Shown(point));
    }
    std::array<double, Width> values;
    for (size_t i = 0; i < Width; ++i)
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

const std::vector<std::pair<std::string, int>> BlendModes = {
  { "composite", vtkVolumeMapper::COMPOSITE_BLEND },
  { "mip", vtkVolumeMapper::MAXIMUM_INTENSITY_BLEND },
  { "minip", vtkVolumeMapper::MINIMUM_INTENSITY_BLEND },
  { "average", vtkVolumeMapper::AVERAGE_INTENSITY_BLEND },
  { "additive", vtkVolumeMapper::ADDITIVE_BLEND },
};

//------------------------------------------------------------------------------
// Parse text into JSON; duplicate keys (which nlohmann would silently overwrite) are errors.
// The parser itself is iterative; the callback keeps one frame per open object or array.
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
    Fail("duplicate key " + Quote(Cut(duplicate)));
  }
  return root;
}

//------------------------------------------------------------------------------
// One function per section of the scene; each checks its keys and fills its part.
void ParseVolume(const Json& root, vtkHybridSceneDescription& spec)
{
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
}

void ParseTransferFunction(const Json& tf, vtkHybridSceneDescription& spec)
{
  const std::string path = "transfer_function";
  RequireObject(tf, path);
  CheckKeys(tf, path, { "color", "opacity", "gradient_opacity", "unit_distance", "interpolation" });
  const auto unitValue = [](size_t i, double x) { return i == 0 || InUnit(x); };
  if (const Json* v = Find(tf, "color"))
  {
    spec.HasColor = true;
    spec.Color =
      GetPoints<4>(*v, path + ".color", "[scalar, r, g, b] with r, g, b in [0, 1]", unitValue);
  }
  if (const Json* v = Find(tf, "opacity"))
  {
    spec.HasOpacity = true;
    spec.Opacity =
      GetPoints<2>(*v, path + ".opacity", "[scalar, opacity] with opacity in [0, 1]", unitValue);
  }
  if (const Json* v = Find(tf, "gradient_opacity"))
  {
    spec.HasGradientOpacity = true;
    spec.GradientOpacity = GetPoints<2>(*v, path + ".gradient_opacity",
      "[gradient magnitude >= 0, opacity] with opacity in [0, 1]",
      [](size_t i, double x) { return i == 0 ? x >= 0.0 : InUnit(x); });
  }
  if (const Json* v = Find(tf, "unit_distance"))
  {
    spec.UnitDistance = GetNumber(*v, path + ".unit_distance", "a number > 0", Positive);
  }
  if (const Json* v = Find(tf, "interpolation"))
  {
    spec.Interpolation = GetChoice(*v, path + ".interpolation",
      { { "linear", VTK_LINEAR_INTERPOLATION }, { "nearest", VTK_NEAREST_INTERPOLATION } });
  }
}

void ParseShading(const Json& shading, vtkHybridSceneDescription& spec)
{
  RequireObject(shading, "shading");
  CheckKeys(shading, "shading", { "enabled", "ambient", "diffuse", "specular", "specular_power" });
  if (const Json* v = Find(shading, "enabled"))
  {
    spec.Shade = GetBool(*v, "shading.enabled");
  }
  const std::string unit = "a number in [0, 1]";
  if (const Json* v = Find(shading, "ambient"))
  {
    spec.Ambient = GetNumber(*v, "shading.ambient", unit, InUnit);
  }
  if (const Json* v = Find(shading, "diffuse"))
  {
    spec.Diffuse = GetNumber(*v, "shading.diffuse", unit, InUnit);
  }
  if (const Json* v = Find(shading, "specular"))
  {
    spec.Specular = GetNumber(*v, "shading.specular", unit, InUnit);
  }
  if (const Json* v = Find(shading, "specular_power"))
  {
    spec.SpecularPower = GetNumber(*v, "shading.specular_power", "a number in [0, 128]",
      [](double x) { return x >= 0.0 && x <= 128.0; });
  }
}

// Camera lengths (coordinates, parallel scale) are at most 1e18 in magnitude, so that a
// distance squared (at most (2e18)^2 = 4e36) stays finite even in float32 (3.4e38), where the
// GPU computes; 1e300 would overflow to inf and a view direction of 0.
constexpr double CameraLengthLimit = 1e18;

bool CameraCoordinate(double x)
{
  return std::fabs(x) <= CameraLengthLimit;
}

void ParseCamera(const Json& camera, vtkHybridSceneDescription& spec)
{
  RequireObject(camera, "camera");
  CheckKeys(camera, "camera",
    { "position", "focal_point", "view_up", "view_angle", "parallel_projection",
      "parallel_scale" });
  const std::string point = "[x, y, z] (3 numbers in [-1e+18, 1e+18])";
  if (const Json* v = Find(camera, "position"))
  {
    spec.HasPosition = true;
    GetVector3(*v, "camera.position", point, CameraCoordinate, spec.Position);
  }
  if (const Json* v = Find(camera, "focal_point"))
  {
    spec.HasFocalPoint = true;
    GetVector3(*v, "camera.focal_point", point, CameraCoordinate, spec.FocalPoint);
  }
  if (const Json* v = Find(camera, "view_up"))
  {
    const std::string direction = "[x, y, z] (3 numbers) not all 0";
    GetVector3(*v, "camera.view_up", direction, Any, spec.ViewUp);
    if (spec.ViewUp[0] == 0.0 && spec.ViewUp[1] == 0.0 && spec.ViewUp[2] == 0.0)
    {
      Fail("\"camera.view_up\" must be " + direction + ", got " + Shown(*v));
    }
  }
  if (const Json* v = Find(camera, "view_angle"))
  {
    // vtkCamera's own range: it clamps SetViewAngle() to [1e-8, 179] without a word.
    spec.ViewAngle = GetNumber(*v, "camera.view_angle", "a number in [1e-08, 179]",
      [](double x) { return x >= 1e-8 && x <= 179.0; });
  }
  if (const Json* v = Find(camera, "parallel_projection"))
  {
    spec.Parallel = GetBool(*v, "camera.parallel_projection");
  }
  if (const Json* v = Find(camera, "parallel_scale"))
  {
    spec.HasParallelScale = true;
    spec.ParallelScale = GetNumber(*v, "camera.parallel_scale", "a number in [1e-18, 1e+18]",
      [](double x) { return x >= 1.0 / CameraLengthLimit && x <= CameraLengthLimit; });
  }
}

void ParseImage(const Json& image, vtkHybridSceneDescription& spec)
{
  RequireObject(image, "image");
  CheckKeys(image, "image", { "width", "height", "background" });
  if (const Json* v = Find(image, "width"))
  {
    spec.Width = GetInteger(*v, "image.width", 1, 16384);
  }
  if (const Json* v = Find(image, "height"))
  {
    spec.Height = GetInteger(*v, "image.height", 1, 16384);
  }
  if (const Json* v = Find(image, "background"))
  {
    GetVector3(*v, "image.background", "[r, g, b] with values in [0, 1]", InUnit, spec.Background);
  }
  // A frame is read back as float RGBA: 2^26 pixels are 1 GiB of it (and of the GL buffers).
  constexpr long long maximumPixels = 1LL << 26;
  if (static_cast<long long>(spec.Width) * spec.Height > maximumPixels)
  {
    Fail("\"image.width\" x \"image.height\" must be at most " + std::to_string(maximumPixels) +
      " pixels (8192 x 8192), got " + std::to_string(spec.Width) + " x " +
      std::to_string(spec.Height));
  }
}

void ParseSampling(const Json& sampling, vtkHybridSceneDescription& spec)
{
  RequireObject(sampling, "sampling");
  CheckKeys(
    sampling, "sampling", { "sample_distance", "slab_steps", "jitter", "image_sample_distance" });
  if (const Json* v = Find(sampling, "sample_distance"))
  {
    spec.SampleDistance = GetNumber(*v, "sampling.sample_distance", "a number > 0", Positive);
  }
  if (const Json* v = Find(sampling, "slab_steps"))
  {
    spec.SlabSteps = GetInteger(*v, "sampling.slab_steps", 1, VTK_INT_MAX);
  }
  if (const Json* v = Find(sampling, "jitter"))
  {
    spec.Jitter = GetBool(*v, "sampling.jitter");
  }
  if (const Json* v = Find(sampling, "image_sample_distance"))
  {
    // (VTK's mappers clamp theirs to [0.1, 100]; fewer rays than one every 32 pixels is no image.)
    spec.ImageSampleDistance = GetNumber(*v, "sampling.image_sample_distance",
      "a number in [1, 32]", [](double x) { return x >= 1.0 && x <= 32.0; });
  }
}

// "volume_matrix": null, 16 numbers or 4 rows of 4, row-major, affine, invertible.
void ParseVolumeMatrix(const Json& m, vtkHybridSceneDescription& spec)
{
  if (m.is_null())
  {
    return;
  }
  const std::string wrong = "\"volume_matrix\" must be null, 16 numbers or 4 rows of 4 numbers "
                            "(row-major), got " + Shown(m);
  std::vector<double> values;
  if (m.is_array() && m.size() == 16)
  {
    for (const Json& x : m)
    {
      if (!IsFiniteNumber(x))
      {
        Fail(wrong);
      }
      values.push_back(x.get<double>());
    }
  }
  else if (m.is_array() && m.size() == 4)
  {
    for (const Json& row : m)
    {
      if (!row.is_array() || row.size() != 4)
      {
        Fail(wrong);
      }
      for (const Json& x : row)
      {
        if (!IsFiniteNumber(x))
        {
          Fail(wrong);
        }
        values.push_back(x.get<double>());
      }
    }
  }
  else
  {
    Fail(wrong);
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

vtkHybridSceneDescription ParseScene(const Json& root)
{
  vtkHybridSceneDescription spec;
  if (!root.is_object())
  {
    Fail("the scene must be a JSON object, got " + Shown(root));
  }
  CheckKeys(root, "",
    { "volume", "transfer_function", "blend_mode", "shading", "camera", "image", "sampling",
      "volume_matrix" });
  ParseVolume(root, spec);
  if (const Json* v = Find(root, "transfer_function"))
  {
    ParseTransferFunction(*v, spec);
  }
  if (const Json* v = Find(root, "blend_mode"))
  {
    spec.BlendMode = GetChoice(*v, "blend_mode", BlendModes);
  }
  if (const Json* v = Find(root, "shading"))
  {
    ParseShading(*v, spec);
  }
  if (const Json* v = Find(root, "camera"))
  {
    ParseCamera(*v, spec);
  }
  if (const Json* v = Find(root, "image"))
  {
    ParseImage(*v, spec);
  }
  if (const Json* v = Find(root, "sampling"))
  {
    ParseSampling(*v, spec);
  }
  if (const Json* v = Find(root, "volume_matrix"))
  {
    ParseVolumeMatrix(*v, spec);
  }
  return spec;
}
} // namespace

//------------------------------------------------------------------------------
vtkHybridSceneParser::vtkHybridSceneParser() = default;

//------------------------------------------------------------------------------
vtkHybridSceneParser::~vtkHybridSceneParser() = default;

//------------------------------------------------------------------------------
int vtkHybridSceneParser::Parse(const std::string& text)
{
  this->Description = vtkHybridSceneDescription();
  this->ErrorMessage.clear();
  int ok = 1;
  try
  {
    this->Description = ParseScene(ParseJson(text));
  }
  catch (const std::exception& e) // ParseError, and std::bad_alloc on absurd input
  {
    this->Description = vtkHybridSceneDescription();
    this->ErrorMessage = e.what();
    ok = 0;
  }
  this->Modified();
  return ok;
}

//------------------------------------------------------------------------------
const char* vtkHybridSceneParser::GetBlendModeName(int blendMode)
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
void vtkHybridSceneParser::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  const vtkHybridSceneDescription& d = this->Description;
  os << indent << "ErrorMessage: " << this->ErrorMessage << "\n";
  os << indent << "VolumeFile: " << d.VolumeFile << "\n";
  os << indent << "Array: " << (d.HasArray ? d.Array : std::string("(active scalars)")) << "\n";
  os << indent << "ColorPoints: " << d.Color.size() << (d.HasColor ? "" : " (default ramp)") << "\n";
  os << indent << "OpacityPoints: " << d.Opacity.size() << (d.HasOpacity ? "" : " (default ramp)")
     << "\n";
  os << indent << "GradientOpacityPoints: " << d.GradientOpacity.size() << "\n";
  os << indent << "BlendMode: " << vtkHybridSceneParser::GetBlendModeName(d.BlendMode) << "\n";
  os << indent << "Image: " << d.Width << " x " << d.Height << "\n";
  os << indent << "SampleDistance: " << d.SampleDistance << "\n";
  os << indent << "SlabSteps: " << d.SlabSteps << "\n";
}
