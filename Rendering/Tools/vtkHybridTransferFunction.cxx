#include "vtkHybridTransferFunction.h"

#include "vtkColorTransferFunction.h"
#include "vtkHybridVolumeStatistics.h"
#include "vtkNew.h"
#include "vtkObjectFactory.h"
#include "vtkPiecewiseFunction.h"
#include "vtkVolumeProperty.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <sstream>

vtkStandardNewMacro(vtkHybridTransferFunction);

namespace
{
// A number as messages show it: up to 6 significant digits.
std::string Number(double value)
{
  std::ostringstream os;
  os.precision(6);
  os << value;
  return os.str();
}

template <size_t N>
std::string PointText(const std::array<double, N>& p)
{
  std::string text = "(";
  for (size_t k = 0; k < N; ++k)
  {
    text += (k ? ", " : "") + Number(p[k]);
  }
  return text + ")";
}

// The first problem of a list of points, "" when there is none.
template <size_t N>
std::string CheckPoints(const std::vector<std::array<double, N>>& points, const char* what,
  const char* valueNames)
{
  for (size_t i = 0; i < points.size(); ++i)
  {
    const std::array<double, N>& p = points[i];
    const std::string name = std::string(what) + " point " + std::to_string(i + 1) + " of " +
      std::to_string(points.size()) + " " + PointText(p) + ": ";
    for (size_t k = 0; k < N; ++k)
    {
      if (!std::isfinite(p[k]))
      {
        return name + "every value must be a finite number";
      }
    }
    for (size_t k = 1; k < N; ++k)
    {
      if (p[k] < 0.0 || p[k] > 1.0)
      {
        return name + valueNames + " must be in [0, 1]";
      }
    }
    if (i > 0 && !(p[0] > points[i - 1][0]))
    {
      return name + "scalars must be strictly increasing (the point before is at " +
        Number(points[i - 1][0]) + ")";
    }
  }
  return std::string();
}

// A categorical palette for labels (distinct hues, then repeated).
const double LabelColors[][3] = { { 0.90, 0.30, 0.25 }, { 0.30, 0.65, 0.30 }, { 0.25, 0.45, 0.85 },
  { 0.95, 0.75, 0.20 }, { 0.60, 0.35, 0.75 }, { 0.20, 0.75, 0.80 }, { 0.95, 0.55, 0.70 },
  { 0.60, 0.45, 0.30 }, { 0.70, 0.85, 0.35 }, { 0.95, 0.60, 0.30 }, { 0.55, 0.60, 0.95 },
  { 0.85, 0.85, 0.85 } };
constexpr int NumberOfLabelColors = sizeof(LabelColors) / sizeof(LabelColors[0]);
constexpr int MaximumLabels = 1024;

struct Preset
{
  const char* Name;
  bool Relative; // points in [0, 1] of the range given; else absolute (Hounsfield units)
  std::vector<std::array<double, 4>> Color;
  std::vector<std::array<double, 2>> Opacity;
};

const std::vector<Preset>& Presets()
{
  static const std::vector<Preset> presets = {
    { "ct-bone", false,
      { { -3024, 0, 0, 0 }, { -16.4458, 0.729412, 0.254902, 0.301961 },
        { 641.385, 0.905882, 0.815686, 0.552941 }, { 3071, 1, 1, 1 } },
      { { -3024, 0 }, { -16.4458, 0 }, { 641.385, 0.715686 }, { 3071, 0.705882 } } },
    { "ct-soft-tissue", false,
      { { -1024, 0, 0, 0 }, { -200, 0.55, 0.25, 0.15 }, { -50, 0.78, 0.45, 0.30 },
        { 60, 0.88, 0.60, 0.50 }, { 300, 1.0, 0.90, 0.80 }, { 1200, 1, 1, 1 }, { 3071, 1, 1, 1 } },
      { { -1024, 0 }, { -200, 0 }, { -50, 0.04 }, { 60, 0.12 }, { 300, 0.25 }, { 1200, 0.6 },
        { 3071, 0.6 } } },
    { "mri", true,
      { { 0, 0, 0, 0 }, { 0.16, 0.55, 0.25, 0.15 }, { 0.32, 0.88, 0.60, 0.48 },
        { 0.47, 1.0, 0.92, 0.85 }, { 1, 1, 1, 1 } },
      { { 0, 0 }, { 0.12, 0 }, { 0.25, 0.03 }, { 0.45, 0.15 }, { 0.7, 0.45 }, { 1, 0.85 } } },
  };
  return presets;
}
} // namespace

//------------------------------------------------------------------------------
vtkHybridTransferFunction::vtkHybridTransferFunction()
  : Interpolation(VTK_LINEAR_INTERPOLATION)
  , Shade(-1)
{
}

//------------------------------------------------------------------------------
vtkHybridTransferFunction::~vtkHybridTransferFunction() = default;

//------------------------------------------------------------------------------
bool vtkHybridTransferFunction::Fail(const std::string& message)
{
  this->ErrorMessage = message;
  return false;
}

//------------------------------------------------------------------------------
void vtkHybridTransferFunction::RemoveAllPoints()
{
  this->Color.clear();
  this->Opacity.clear();
  this->PresetName.clear();
  this->Modified();
}

//------------------------------------------------------------------------------
void vtkHybridTransferFunction::AddColorPoint(double scalar, double r, double g, double b)
{
  this->Color.push_back({ scalar, r, g, b });
  this->PresetName.clear();
  this->Modified();
}

//------------------------------------------------------------------------------
void vtkHybridTransferFunction::AddOpacityPoint(double scalar, double opacity)
{
  this->Opacity.push_back({ scalar, opacity });
  this->PresetName.clear();
  this->Modified();
}

//------------------------------------------------------------------------------
void vtkHybridTransferFunction::GetColorPoint(int i, double point[4])
{
  for (int k = 0; k < 4; ++k)
  {
    point[k] = i >= 0 && i < this->GetNumberOfColorPoints() ? this->Color[i][k] : 0.0;
  }
}

//------------------------------------------------------------------------------
void vtkHybridTransferFunction::GetOpacityPoint(int i, double point[2])
{
  for (int k = 0; k < 2; ++k)
  {
    point[k] = i >= 0 && i < this->GetNumberOfOpacityPoints() ? this->Opacity[i][k] : 0.0;
  }
}

//------------------------------------------------------------------------------
int vtkHybridTransferFunction::Check()
{
  this->ErrorMessage.clear();
  if (this->Color.empty() && this->Opacity.empty())
  {
    return this->Fail("the transfer function has no points (give color or opacity points)");
  }
  std::string problem = CheckPoints(this->Color, "color", "r, g, b");
  if (problem.empty())
  {
    problem = CheckPoints(this->Opacity, "opacity", "the opacity");
  }
  return problem.empty() ? 1 : this->Fail(problem);
}

//------------------------------------------------------------------------------
int vtkHybridTransferFunction::Apply(vtkVolumeProperty* property)
{
  if (!property)
  {
    return this->Fail("no volume property to apply the transfer function to");
  }
  if (!this->Check())
  {
    return 0;
  }
  if (!this->Color.empty())
  {
    vtkNew<vtkColorTransferFunction> color;
    for (const auto& p : this->Color)
    {
      color->AddRGBPoint(p[0], p[1], p[2], p[3]);
    }
    property->SetColor(color);
  }
  if (!this->Opacity.empty())
  {
    vtkNew<vtkPiecewiseFunction> opacity;
    for (const auto& p : this->Opacity)
    {
      opacity->AddPoint(p[0], p[1]);
    }
    property->SetScalarOpacity(opacity);
  }
  property->SetInterpolationType(this->Interpolation);
  if (this->Shade >= 0)
  {
    property->SetShade(this->Shade);
  }
  return 1;
}

//------------------------------------------------------------------------------
double vtkHybridTransferFunction::GetOpacity(double scalar)
{
  const auto& p = this->Opacity;
  if (p.empty())
  {
    return 0.0;
  }
  if (!(scalar > p.front()[0]))
  {
    return p.front()[1];
  }
  if (scalar >= p.back()[0])
  {
    return p.back()[1];
  }
  const auto next = std::upper_bound(p.begin(), p.end(), scalar,
    [](double s, const std::array<double, 2>& q) { return s < q[0]; });
  const auto& b = *next;
  const auto& a = *(next - 1);
  const double t = (scalar - a[0]) / (b[0] - a[0]);
  return a[1] + t * (b[1] - a[1]);
}

//------------------------------------------------------------------------------
const char* vtkHybridTransferFunction::GetPresetNames()
{
  return "ct-bone, ct-soft-tissue, mri, label-map";
}

//------------------------------------------------------------------------------
std::string vtkHybridTransferFunction::GetCanonicalPresetName(const char* name)
{
  std::string key = name ? name : "";
  for (char& c : key)
  {
    c = (c == '_' || c == ' ') ? '-' : static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  }
  if (key == "label-map" || key == "labels" || key == "labelmap")
  {
    return "label-map";
  }
  for (const Preset& preset : Presets())
  {
    if (key == preset.Name)
    {
      return key;
    }
  }
  return std::string();
}

//------------------------------------------------------------------------------
bool vtkHybridTransferFunction::IsPresetName(const char* name)
{
  return !GetCanonicalPresetName(name).empty();
}

//------------------------------------------------------------------------------
void vtkHybridTransferFunction::SetLabelMap(int first, int last)
{
  for (int label = first; label <= last; ++label)
  {
    const double* c = LabelColors[((label % NumberOfLabelColors) + NumberOfLabelColors) % NumberOfLabelColors];
    const double a = label == 0 ? 0.0 : 0.5;
    for (const double s : { label - 0.25, label + 0.25 })
    {
      this->Color.push_back({ s, c[0], c[1], c[2] });
      this->Opacity.push_back({ s, a });
    }
  }
}

//------------------------------------------------------------------------------
int vtkHybridTransferFunction::SetPreset(const char* name, double low, double high)
{
  this->ErrorMessage.clear();
  const std::string canonical = GetCanonicalPresetName(name);
  if (canonical.empty())
  {
    return this->Fail(std::string("unknown transfer-function preset \"") + (name ? name : "") +
      "\"; choose one of " + GetPresetNames());
  }
  const Preset* preset = nullptr;
  for (const Preset& p : Presets())
  {
    preset = canonical == p.Name ? &p : preset;
  }
  const bool needsRange = canonical == "label-map" || (preset && preset->Relative);
  if (needsRange && !(std::isfinite(low) && std::isfinite(high) && low <= high))
  {
    return this->Fail("the " + canonical + " preset needs a finite scalar range low <= high, got [" +
      Number(low) + ", " + Number(high) + "]");
  }
  std::vector<std::array<double, 4>> color;
  std::vector<std::array<double, 2>> opacity;
  this->Color.swap(color);
  this->Opacity.swap(opacity);
  if (canonical == "label-map")
  {
    const double first = std::ceil(low), last = std::floor(high);
    if (last - first + 1 > MaximumLabels)
    {
      this->Color.swap(color);
      this->Opacity.swap(opacity);
      return this->Fail("the label-map preset takes at most " + std::to_string(MaximumLabels) +
        " labels; the range [" + Number(low) + ", " + Number(high) + "] holds " +
        Number(last - first + 1) + " (give points instead)");
    }
    this->SetLabelMap(static_cast<int>(first), static_cast<int>(std::max(first, last)));
    this->Interpolation = VTK_NEAREST_INTERPOLATION;
    this->Shade = 0;
  }
  else
  {
    // A constant volume gets a range of width 1 so that the points stay increasing.
    const double width = preset->Relative ? (high > low ? high - low : 1.0) : 1.0;
    const double offset = preset->Relative ? low : 0.0;
    for (auto p : preset->Color)
    {
      p[0] = offset + p[0] * width;
      this->Color.push_back(p);
    }
    for (auto p : preset->Opacity)
    {
      p[0] = offset + p[0] * width;
      this->Opacity.push_back(p);
    }
    this->Interpolation = VTK_LINEAR_INTERPOLATION;
    this->Shade = 1;
  }
  this->PresetName = canonical;
  this->Modified();
  return 1;
}

//------------------------------------------------------------------------------
int vtkHybridTransferFunction::SetPreset(const char* name, vtkHybridVolumeStatistics* statistics)
{
  if (!statistics || statistics->GetNumberOfHistogramBins() == 0)
  {
    return this->Fail("a preset for a volume needs its statistics (vtkHybridVolumeStatistics::Update())");
  }
  if (GetCanonicalPresetName(name) == "label-map")
  {
    return this->SetPreset(name, statistics->GetMinimum(), statistics->GetMaximum());
  }
  return this->SetPreset(name, statistics->GetPercentile(1.0), statistics->GetPercentile(99.5));
}

//------------------------------------------------------------------------------
void vtkHybridTransferFunction::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "NumberOfColorPoints: " << this->Color.size() << "\n";
  os << indent << "NumberOfOpacityPoints: " << this->Opacity.size() << "\n";
  os << indent << "Interpolation: " << this->Interpolation << "\n";
  os << indent << "Shade: " << this->Shade << "\n";
  os << indent << "PresetName: " << this->PresetName << "\n";
  os << indent << "ErrorMessage: " << this->ErrorMessage << "\n";
}
