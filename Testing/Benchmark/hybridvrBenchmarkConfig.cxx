#include "hybridvrBenchmarkConfig.h"

#include "vtkHybridVolumeRayCastMapper.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <sstream>

namespace hybridvr
{
namespace bench
{
namespace
{
using HybridMapper = vtkHybridVolumeRayCastMapper;

// One row of the knob table from the mapper's setter and getter: the setter's parameter type
// (bool, int, double) is what the value is cast to.
template <typename T, typename Getter>
Knob MakeKnob(const char* key, const char* alias, int kind, double lo, double hi,
  void (HybridMapper::*set)(T), Getter get, std::vector<std::string> choices = {})
{
  Knob k;
  k.Key = key;
  k.Alias = alias;
  k.Kind = kind;
  k.Lo = lo;
  k.Hi = hi;
  k.Choices = std::move(choices);
  k.Set = [set](HybridMapper* m, double v) { (m->*set)(static_cast<T>(v)); };
  k.Get = [get](HybridMapper* m) { return static_cast<double>((m->*get)()); };
  return k;
}

// T: bool, or vtkTypeBool for a setter made with an int flag.
template <typename T, typename Getter>
Knob BoolKnob(const char* key, const char* alias, void (HybridMapper::*set)(T), Getter get)
{
  return MakeKnob(key, alias, Knob::BOOL, 0, 1, set, get);
}

template <typename T, typename Getter>
Knob IntKnob(const char* key, const char* alias, double lo, double hi, void (HybridMapper::*set)(T),
  Getter get)
{
  return MakeKnob(key, alias, Knob::INT, lo, hi, set, get);
}

template <typename Getter>
Knob NumberKnob(const char* key, const char* alias, double lo, double hi,
  void (HybridMapper::*set)(double), Getter get)
{
  return MakeKnob(key, alias, Knob::NUMBER, lo, hi, set, get);
}

template <typename Getter>
Knob ChoiceKnob(const char* key, const char* alias, std::vector<std::string> choices,
  void (HybridMapper::*set)(int), Getter get)
{
  const double hi = static_cast<double>(choices.size()) - 1;
  return MakeKnob(key, alias, Knob::CHOICE, 0, hi, set, get, std::move(choices));
}

// "configuration key \"sd\"", or "option --frames" for the command line's numbers.
std::string Named(const std::string& key)
{
  return !key.empty() && key[0] == '-' ? "option " + key : "configuration key \"" + key + "\"";
}

std::string FormatNumber(double v)
{
  std::ostringstream os;
  os.precision(4);
  os << v;
  return os.str();
}
}

//------------------------------------------------------------------------------
// The knobs: a new setter of the mapper is one line here (key, short alias or "", range or
// choices, setter, getter). Keep keys snake_case; the rows name knobs by key.
const std::vector<Knob>& HybridKnobs()
{
  using M = vtkHybridVolumeRayCastMapper;
  static const std::vector<Knob> knobs = {
    IntKnob("slab_steps", "n", 1, 1 << 20, &M::SetSlabSteps, &M::GetSlabSteps),
    IntKnob("tile_size", "tile", 8, 4096, &M::SetTileSize, &M::GetTileSize),
    BoolKnob("hole_prediction", "hp", &M::SetHolePrediction, &M::GetHolePrediction),
    BoolKnob("empty_space_skipping", "ess", &M::SetEmptySpaceSkipping, &M::GetEmptySpaceSkipping),
    BoolKnob("auto_balance", "ab", &M::SetAutoBalance, &M::GetAutoBalance),
    IntKnob("macro_cell_size", "mcs", 1, 256, &M::SetMacroCellSize, &M::GetMacroCellSize),
    NumberKnob("opacity_threshold", "ot", 0, 1, &M::SetOpacityThreshold, &M::GetOpacityThreshold),
    BoolKnob("use_jittering", "jitter", &M::SetUseJittering, &M::GetUseJittering),
    BoolKnob("synchronize_stages", "sync", &M::SetSynchronizeStages, &M::GetSynchronizeStages),
    BoolKnob("verify_prediction", "verify", &M::SetVerifyPrediction, &M::GetVerifyPrediction),
    ChoiceKnob("hole_fill", "", { "points", "pixels" }, &M::SetHoleFillMode, &M::GetHoleFillMode),
    BoolKnob("adaptive_stages", "adaptive", &M::SetAdaptiveStages, &M::GetAdaptiveStages),
    BoolKnob("pre_integration", "pi", &M::SetPreIntegration, &M::GetPreIntegration),
    ChoiceKnob("reconstruction_filter", "rf", { "off", "automatic", "fixed" },
      &M::SetReconstructionFilter, &M::GetReconstructionFilter),
    NumberKnob("reconstruction_filter_weight", "rfw", 0, 1.0 / 3.0,
      &M::SetReconstructionFilterWeight, &M::GetReconstructionFilterWeight),
    ChoiceKnob("cpu_compositing", "cpu", { "off", "automatic", "always" }, &M::SetCPUCompositing,
      &M::GetCPUCompositing),
    NumberKnob("maximum_samples_per_ray", "max_ray", 1, 16777216, &M::SetMaximumSamplesPerRay,
      &M::GetMaximumSamplesPerRay),
    NumberKnob("maximum_samples_per_frame", "max_frame", 1, 1e15, &M::SetMaximumSamplesPerFrame,
      &M::GetMaximumSamplesPerFrame),
  };
  return knobs;
}

//------------------------------------------------------------------------------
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
  if (v.is_number() && (v.get<double>() == 0.0 || v.get<double>() == 1.0))
  {
    return v.get<double>() == 1.0;
  }
  if (v.is_string())
  {
    const std::string s = Lower(v.get<std::string>());
    if (s == "1" || s == "true" || s == "on" || s == "yes")
      return true;
    if (s == "0" || s == "false" || s == "off" || s == "no")
      return false;
  }
  throw UsageError(Named(key) + " must be a boolean, got " + v.dump());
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
      throw UsageError(Named(key) + " must be a number, got \"" + s + "\"");
    }
  }
  else
  {
    throw UsageError(Named(key) + " must be a number, got " + v.dump());
  }
  if (!(d >= lo && d <= hi))
  {
    std::ostringstream os;
    os << Named(key) << " must be in [" << lo << ", " << hi << "], got " << d;
    throw UsageError(os.str());
  }
  return d;
}

int ParseInt(const std::string& key, const Json& v, int lo, int hi)
{
  const double d = ParseNumber(key, v, lo, hi);
  if (d != std::floor(d))
  {
    throw UsageError(Named(key) + " must be an integer, got " + v.dump());
  }
  return static_cast<int>(d);
}

//------------------------------------------------------------------------------
double Knob::Parse(const Json& v) const
{
  switch (this->Kind)
  {
    case BOOL:
      return ParseBool(this->Key, v) ? 1.0 : 0.0;
    case INT:
      return ParseInt(this->Key, v, static_cast<int>(this->Lo), static_cast<int>(this->Hi));
    case NUMBER:
      return ParseNumber(this->Key, v, this->Lo, this->Hi);
    default:
      break;
  }
  const std::string s = v.is_string() ? Lower(v.get<std::string>()) : "";
  for (size_t i = 0; i < this->Choices.size(); ++i)
  {
    if (s == this->Choices[i])
    {
      return static_cast<double>(i);
    }
  }
  std::string names;
  for (const std::string& c : this->Choices)
  {
    names += (names.empty() ? "\"" : ", \"") + c + "\"";
  }
  throw UsageError(
    "configuration key \"" + this->Key + "\" must be one of " + names + ", got " + v.dump());
}

Json Knob::ToJson(double v) const
{
  switch (this->Kind)
  {
    case BOOL:
      return Json(v != 0.0);
    case INT:
      return Json(static_cast<long long>(std::llround(v)));
    case NUMBER:
      return Json(v);
    default:
      break;
  }
  const long long i = std::llround(v);
  return i >= 0 && i < static_cast<long long>(this->Choices.size())
    ? Json(this->Choices[static_cast<size_t>(i)])
    : Json(i);
}

//------------------------------------------------------------------------------
double Config::ResolveSampleDistance(double minSpacing, double sceneSampleDistance) const
{
  return this->SampleDistance > 0   ? this->SampleDistance
    : this->SampleDistanceFactor > 0 ? this->SampleDistanceFactor * minSpacing
                                     : sceneSampleDistance;
}

std::string Config::MakeLabel(double sampleDistance) const
{
  if (!this->Label.empty())
  {
    return this->Label;
  }
  std::string label = this->Mapper;
  for (const auto& knob : this->Knobs)
  {
    const Json v = knob.first->ToJson(knob.second);
    const std::string name = knob.first->Alias.empty() ? knob.first->Key : knob.first->Alias;
    label += " " + name + "=" +
      (v.is_string() ? v.get<std::string>()
          : v.is_boolean() ? std::string(v.get<bool>() ? "1" : "0")
                           : FormatNumber(knob.second));
  }
  if (this->ImageSampleDistance != 1.0)
  {
    label += " isd=" + FormatNumber(this->ImageSampleDistance);
  }
  label += this->SampleDistanceFactor > 0
    ? " sd=" + FormatNumber(this->SampleDistanceFactor) + "vox"
    : " sd=" + FormatNumber(sampleDistance);
  return label;
}

void Config::Apply(HybridMapper* mapper, int sceneSlabSteps, bool sceneJitter) const
{
  mapper->SetSlabSteps(sceneSlabSteps);
  mapper->SetUseJittering(sceneJitter);
  mapper->SetAutoAdjustSampleDistances(false);
  for (const auto& knob : this->Knobs)
  {
    knob.first->Set(mapper, knob.second);
  }
}

Json Config::EffectiveKnobs(HybridMapper* mapper)
{
  Json knobs = Json::object();
  for (const Knob& k : HybridKnobs())
  {
    knobs[k.Key] = k.ToJson(k.Get(mapper));
  }
  return knobs;
}

//------------------------------------------------------------------------------
Config ParseConfig(const Json& object)
{
  if (!object.is_object())
  {
    throw UsageError("a configuration must be a JSON object, got " + object.dump());
  }
  Config c;
  std::vector<std::string> hybridKeys;
  for (auto it = object.begin(); it != object.end(); ++it)
  {
    const std::string& key = it.key();
    const Json& v = it.value();
    if (key == "mapper")
    {
      c.Mapper = v.is_string() ? v.get<std::string>() : "";
      if (c.Mapper != "hybrid" && c.Mapper != "vtk-gpu" && c.Mapper != "vtk-cpu")
      {
        throw UsageError("unknown mapper " + v.dump() + "; choose hybrid, vtk-gpu or vtk-cpu");
      }
      continue;
    }
    if (key == "label")
    {
      c.Label = v.is_string() ? v.get<std::string>() : v.dump();
      continue;
    }
    if (key == "sample_distance" || key == "sd")
    {
      c.SampleDistance = ParseNumber(key, v, 1e-30, 1e30);
      continue;
    }
    if (key == "sample_distance_factor" || key == "sdf")
    {
      c.SampleDistanceFactor = ParseNumber(key, v, 1e-6, 1e6);
      continue;
    }
    if (key == "image_sample_distance" || key == "isd")
    {
      c.ImageSampleDistance = ParseNumber(key, v, 1.0, 32.0);
      continue;
    }
    const auto& knobs = HybridKnobs();
    auto knob = std::find_if(knobs.begin(), knobs.end(),
      [&](const Knob& k) { return k.Key == key || (!k.Alias.empty() && k.Alias == key); });
    if (knob == knobs.end())
    {
      throw UsageError("unknown configuration key \"" + key + "\"");
    }
    c.Knobs.emplace_back(&*knob, knob->Parse(v));
    hybridKeys.push_back(key);
  }
  if (c.Mapper.empty())
  {
    throw UsageError("a configuration has no \"mapper\": " + object.dump());
  }
  if (c.Mapper != "hybrid" && !hybridKeys.empty())
  {
    throw UsageError("configuration key \"" + hybridKeys.front() +
      "\" is for the hybrid mapper only: " + object.dump());
  }
  if (c.SampleDistance > 0 && c.SampleDistanceFactor > 0)
  {
    throw UsageError("a configuration gives both sample_distance and sample_distance_factor: " +
      object.dump());
  }
  c.Given = object;
  return c;
}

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
}
}
