// Mapper configurations of hybridvr-benchmark: what one row of the benchmark renders with.
//
// A configuration is a JSON object (an entry of CONFIG.json's "configs", or a --run
// "key=value,key=value" spec):
//   mapper                hybrid | vtk-gpu | vtk-cpu                        (required)
//   label                 free text for tables (default: made from the keys)
//   sample_distance (sd)  world units; or
//   sample_distance_factor (sdf)  times the smallest voxel spacing of the volume
//                         (neither given: the scene's sampling.sample_distance)
//   image_sample_distance (isd)  pixels between rays, in [1, 32], for every mapper (its
//                         SetImageSampleDistance; the fixed-point mapper's minimum and maximum
//                         too, so that it never adapts it); default 1
//   hybrid only: the keys of HybridKnobs() (hybridvrBenchmarkConfig.cxx), one table row per
//   setter of vtkHybridVolumeRayCastMapper; a key that is in no row is an error.
// A knob that a configuration does not give keeps the mapper's default, except slab_steps and
// use_jittering, which come from the scene's "sampling" (as the hybridvr program does).
#ifndef hybridvrBenchmarkConfig_h
#define hybridvrBenchmarkConfig_h

#include <nlohmann/json.hpp>

#include <functional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

class vtkHybridVolumeRayCastMapper;

namespace hybridvr
{
namespace bench
{
using Json = nlohmann::ordered_json;

/// A bad command line or configuration (exit status 2).
struct UsageError : public std::runtime_error
{
  using std::runtime_error::runtime_error;
};

std::string Lower(std::string s);
bool ParseBool(const std::string& key, const Json& v);
double ParseNumber(const std::string& key, const Json& v, double lo, double hi);
int ParseInt(const std::string& key, const Json& v, int lo, int hi);

/// One setter of vtkHybridVolumeRayCastMapper that configurations may set.
struct Knob
{
  enum Kinds
  {
    BOOL,
    INT,
    NUMBER,
    CHOICE ///< a string out of Choices, set as its index
  };
  std::string Key;
  std::string Alias; ///< short name for --run specs and labels ("" = none)
  int Kind = BOOL;
  double Lo = 0.0, Hi = 1.0;
  std::vector<std::string> Choices;
  std::function<void(vtkHybridVolumeRayCastMapper*, double)> Set;
  std::function<double(vtkHybridVolumeRayCastMapper*)> Get;

  /// The value of a configuration's JSON (checked against Kind, range, choices).
  double Parse(const Json& v) const;
  /// A value as JSON (bool, int, number or the choice's name).
  Json ToJson(double v) const;
};

/// The table of knobs (the only hybrid keys a configuration may give).
const std::vector<Knob>& HybridKnobs();

struct Config
{
  std::string Mapper;
  std::string Label;
  double SampleDistance = -1.0;       ///< world units; < 0: not given
  double SampleDistanceFactor = -1.0; ///< x smallest spacing; < 0: not given
  double ImageSampleDistance = 1.0;   ///< pixels between rays, every mapper (1: not given)
  std::vector<std::pair<const Knob*, double>> Knobs; ///< hybrid knobs as given, in order
  Json Given;                                        ///< the keys as given, for the rows

  /// World sample distance for a volume whose smallest spacing is minSpacing.
  double ResolveSampleDistance(double minSpacing, double sceneSampleDistance) const;
  /// Label given, or made from mapper, knobs (alias=value) and sample distance.
  std::string MakeLabel(double sampleDistance) const;
  /// Sets the scene's sampling defaults, then every knob given.
  void Apply(vtkHybridVolumeRayCastMapper* mapper, int sceneSlabSteps, bool sceneJitter) const;
  /// The value of every knob of the table as the mapper has it now.
  static Json EffectiveKnobs(vtkHybridVolumeRayCastMapper* mapper);
};

/// Parses one configuration object; throws UsageError naming the bad key.
Config ParseConfig(const Json& object);

/// "mapper=hybrid,n=32,sdf=0.5" -> a JSON object of numbers and strings (ParseConfig checks).
Json ParseSpec(const std::string& spec);
}
}

#endif
