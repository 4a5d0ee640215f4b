#include "vtkHybridShaderComposer.h"

#include "vtkShaderProgram.h"

#include <cctype>
#include <cstring>
#include <set>
#include <sstream>
#include "vtkVolumeMapper.h"

#include "hybridCompositeFS.h"
#include "hybridGradient.h"
#include "hybridGradientOpacity.h"
#include "hybridHoleFS.h"
#include "hybridHoleVS.h"
#include "hybridIntegrate.h"
#include "hybridRay.h"
#include "hybridShading.h"
#include "hybridSlabFS.h"

namespace
{
const char* BlendDefine(int mode)
{
  switch (mode)
  {
    case vtkVolumeMapper::MAXIMUM_INTENSITY_BLEND:
      return "HYBRID_MIP";
    case vtkVolumeMapper::MINIMUM_INTENSITY_BLEND:
      return "HYBRID_MINIP";
    case vtkVolumeMapper::AVERAGE_INTENSITY_BLEND:
      return "HYBRID_AVERAGE";
    case vtkVolumeMapper::ADDITIVE_BLEND:
      return "HYBRID_ADDITIVE";
    default:
      return "HYBRID_COMPOSITE";
  }
}

// A small evaluator of the preprocessor conditions the .glsl files use on HYBRID_ macros:
// defined(NAME), !, &&, || and parentheses.
class ConditionParser
{
public:
  ConditionParser(const std::string& text, const std::set<std::string>& defined)
    : Text(text)
    , Defined(defined)
  {
  }
  bool Parse(bool& value)
  {
    value = this->Or();
    this->Skip();
    return this->Ok && this->Pos == this->Text.size();
  }

private:
  void Skip()
  {
    while (this->Pos < this->Text.size() && std::isspace(static_cast<unsigned char>(this->Text[this->Pos])))
    {
      ++this->Pos;
    }
  }
  bool Eat(const char* token)
  {
    this->Skip();
    const size_t n = std::strlen(token);
    if (this->Text.compare(this->Pos, n, token) == 0)
    {
      this->Pos += n;
      return true;
    }
    return false;
  }
  std::string Name()
  {
    this->Skip();
    const size_t b = this->Pos;
    while (this->Pos < this->Text.size() &&
      (std::isalnum(static_cast<unsigned char>(this->Text[this->Pos])) || this->Text[this->Pos] == '_'))
    {
      ++this->Pos;
    }
    return this->Text.substr(b, this->Pos - b);
  }
  bool Or()
  {
    bool v = this->And();
    while (this->Eat("||"))
    {
      const bool w = this->And();
      v = v || w;
    }
    return v;
  }
  bool And()
  {
    bool v = this->Unary();
    while (this->Eat("&&"))
    {
      const bool w = this->Unary();
      v = v && w;
    }
    return v;
  }
  bool Unary()
  {
    if (this->Eat("!"))
    {
      return !this->Unary();
    }
    if (this->Eat("("))
    {
      const bool v = this->Or();
      this->Ok = this->Ok && this->Eat(")");
      return v;
    }
    if (this->Eat("defined"))
    {
      const bool paren = this->Eat("(");
      const std::string name = this->Name();
      if (paren)
      {
        this->Ok = this->Ok && this->Eat(")");
      }
      this->Ok = this->Ok && name.compare(0, 7, "HYBRID_") == 0;
      return this->Defined.count(name) > 0;
    }
    this->Ok = false;
    return false;
  }
  const std::string& Text;
  const std::set<std::string>& Defined;
  size_t Pos = 0;
  bool Ok = true;
};

// Drop the code of the HYBRID_ conditionals that are off, so that the source handed to GL
// holds only what the frame's features use (and what is off is absent from it, testably).
bool ResolveConditionals(std::string& source, std::string& error)
{
  std::istringstream in(source);
  std::ostringstream out;
  std::set<std::string> defined;
  struct Level
  {
    bool Active;    // lines of the current branch are kept
    bool Taken;     // some branch of this #if was taken
    bool Enclosing; // the enclosing level is active
  };
  std::vector<Level> stack;
  auto active = [&]() { return stack.empty() || stack.back().Active; };
  std::string line;
  while (std::getline(in, line))
  {
    const size_t first = line.find_first_not_of(" \t");
    const std::string t = first == std::string::npos ? "" : line.substr(first);
    auto condition = [&](const std::string& text, bool& value) {
      if (!ConditionParser(text, defined).Parse(value))
      {
        error = "shader composer: cannot evaluate \"" + line + "\"";
        return false;
      }
      return true;
    };
    bool value = false;
    if (t.compare(0, 7, "#ifdef ") == 0 || t.compare(0, 8, "#ifndef ") == 0 || t.compare(0, 4, "#if ") == 0)
    {
      const bool ifdef = t.compare(0, 7, "#ifdef ") == 0, ifndef = t.compare(0, 8, "#ifndef ") == 0;
      const std::string rest = t.substr(ifdef ? 7 : ifndef ? 8 : 4);
      if (!condition(ifdef || ifndef ? "defined(" + rest + ")" : rest, value))
      {
        return false;
      }
      value = ifndef ? !value : value;
      const bool enclosing = active();
      stack.push_back({ enclosing && value, value, enclosing });
      continue;
    }
    if (t.compare(0, 6, "#elif ") == 0 || t.compare(0, 5, "#else") == 0 || t.compare(0, 6, "#endif") == 0)
    {
      if (stack.empty())
      {
        error = "shader composer: unbalanced \"" + line + "\"";
        return false;
      }
      Level& l = stack.back();
      if (t.compare(0, 6, "#endif") == 0)
      {
        stack.pop_back();
      }
      else if (t.compare(0, 5, "#else") == 0)
      {
        l.Active = l.Enclosing && !l.Taken;
        l.Taken = true;
      }
      else
      {
        if (!condition(t.substr(6), value))
        {
          return false;
        }
        l.Active = l.Enclosing && !l.Taken && value;
        l.Taken = l.Taken || value;
      }
      continue;
    }
    if (!active())
    {
      continue;
    }
    if (t.compare(0, 8, "#define ") == 0)
    {
      std::istringstream d(t.substr(8));
      std::string name;
      d >> name;
      defined.insert(name);
    }
    out << line << "\n";
  }
  if (!stack.empty())
  {
    error = "shader composer: an #if without #endif";
    return false;
  }
  source = out.str();
  return true;
}

bool Replace(std::string& source, const char* marker, const std::string& text, std::string& error)
{
  if (!vtkShaderProgram::Substitute(source, marker, text, false))
  {
    error = std::string("shader marker ") + marker + " not found";
    return false;
  }
  return true;
}
}

//------------------------------------------------------------------------------
std::vector<std::string> vtkHybridShaderFeatures::Names() const
{
  std::vector<std::string> names;
  switch (this->BlendMode)
  {
    case vtkVolumeMapper::MAXIMUM_INTENSITY_BLEND:
      names.emplace_back("mip");
      break;
    case vtkVolumeMapper::MINIMUM_INTENSITY_BLEND:
      names.emplace_back("minip");
      break;
    case vtkVolumeMapper::AVERAGE_INTENSITY_BLEND:
      names.emplace_back("average");
      break;
    case vtkVolumeMapper::ADDITIVE_BLEND:
      names.emplace_back("additive");
      break;
    default:
      names.emplace_back("composite");
  }
  names.emplace_back(this->Linear ? "linear" : "nearest");
  if (this->PreIntegration && this->BlendMode == vtkVolumeMapper::COMPOSITE_BLEND)
  {
    names.emplace_back("preintegrated");
  }
  if (this->Unroll > 1)
  {
    names.emplace_back("unrolled_" + std::to_string(this->Unroll));
  }
  if (this->Compensated)
  {
    names.emplace_back("compensated_sums");
  }
  if (this->Planes > 0)
  {
    names.emplace_back("clipping_planes");
  }
  if (this->Depth)
  {
    names.emplace_back("opaque_depth");
  }
  if (this->Cropping)
  {
    names.emplace_back("cropping");
  }
  if (this->Jitter)
  {
    names.emplace_back("jittering");
  }
  if (this->Trim)
  {
    names.emplace_back("span_trimming");
  }
  if (this->GradientOpacity)
  {
    names.emplace_back("gradient_opacity");
  }
  if (this->Shading)
  {
    names.emplace_back("shading");
  }
  if (this->Shading || this->GradientOpacity)
  {
    names.emplace_back("gradient");
  }
  return names;
}

//------------------------------------------------------------------------------
bool vtkHybridShaderComposer::FragmentShader(
  int pass, const vtkHybridShaderFeatures& f, std::string& source, std::string& error)
{
  switch (pass)
  {
    case SLAB:
      source = hybridSlabFS;
      break;
    case HOLE:
      source = hybridHoleFS;
      break;
    default:
      source = hybridCompositeFS;
  }
  std::string defines = std::string("#define ") + BlendDefine(f.BlendMode) + "\n";
  if (f.Holes && pass == COMPOSITE)
  {
    defines += "#define HYBRID_HOLES\n";
  }
  const bool composite = f.BlendMode == vtkVolumeMapper::COMPOSITE_BLEND;
  if (f.Filter && composite && pass == COMPOSITE)
  {
    defines += "#define HYBRID_FILTER\n";
  }
  if (f.Upsample && pass == COMPOSITE)
  {
    defines += "#define HYBRID_UPSAMPLE\n";
  }
  if (f.Resolved && composite && pass == COMPOSITE)
  {
    defines += "#define HYBRID_RESOLVED\n";
  }
  const bool shading = composite && f.Shading;
  const bool gradientOpacity = composite && f.GradientOpacity;
  if (pass == HOLE && f.HolePixels)
  {
    defines += "#define HYBRID_HOLE_PIXELS\n";
  }
  if (pass != COMPOSITE)
  {
    defines += (composite && f.PreIntegration) ? "#define HYBRID_PREINTEGRATED\n" : "";
    defines += f.Compensated ? "#define HYBRID_COMPENSATED\n" : "";
    defines += f.Planes > 0 ? "#define HYBRID_PLANES " + std::to_string(f.Planes) + "\n" : "";
    defines += f.Depth ? "#define HYBRID_DEPTH\n" : "";
    defines += f.Cropping ? "#define HYBRID_CROPPING\n" : "";
    defines += f.Jitter ? "#define HYBRID_JITTER\n" : "";
    defines += f.Trim ? "#define HYBRID_TRIM\n" : "";
    defines += (pass == SLAB && f.Direct && composite) ? "#define HYBRID_DIRECT\n" : "";
    defines += shading ? "#define HYBRID_SHADING\n" : "";
    defines += gradientOpacity ? "#define HYBRID_GRADIENT_OPACITY\n" : "";
    defines += (shading || gradientOpacity) ? "#define HYBRID_GRADIENT\n" : "";
  }
  if (!Replace(source, "//HYBRID::Features", defines, error))
  {
    return false;
  }
  if (pass == COMPOSITE)
  {
    return ResolveConditionals(source, error);
  }
  std::string integrate = hybridIntegrate;
  std::string dec;
  if (f.BlendMode == vtkVolumeMapper::AVERAGE_INTENSITY_BLEND)
  {
    dec += "uniform vec2 averageMap;   // normalized scalar -> data value\n"
           "uniform vec2 averageRange; // vtkVolumeMapper::AverageIPScalarRange\n";
  }
  std::string impl;
  if (shading || gradientOpacity)
  {
    impl += hybridGradient;
  }
  if (gradientOpacity)
  {
    dec += "uniform mat3 gradientToWorld;  // index-space normalized gradient -> data units\n"
           "uniform sampler2D gradientTableTex;\n"
           "uniform vec2 gradientTableMap;\n"
           "uniform float gradientTableSize;\n"
           "uniform float unitDistance;\n";
    impl += hybridGradientOpacity;
  }
  if (shading)
  {
    dec += "uniform mat3 gradientToView;  // index-space gradient -> view-space normal direction\n"
           "uniform mat3 indexToView;     // index-space direction -> view space\n"
           "uniform float ambient;\n"
           "uniform float diffuseCoefficient;\n"
           "uniform float specularCoefficient;\n"
           "uniform float specularPower;\n"
           "uniform vec3 lightAmbient;\n"
           "uniform int lightCount;\n"
           "uniform int twoSidedLighting;\n"
           "uniform vec3 lightDirection[8];\n"
           "uniform vec3 lightDiffuse[8];\n"
           "uniform vec3 lightSpecular[8];\n";
    impl += hybridShading;
  }
  // The unrolled block of hybridIntegrate (see the comment there), only when a ray needs it.
  const int unroll = f.Unroll;
  if (unroll > 1)
  {
    dec += "#define HYBRID_UNROLL " + std::to_string(unroll) + "\n";
  }
  std::string unrolled;
  for (int i = 0; i < unroll && unroll > 1; ++i)
  {
    unrolled += "    if (hybridStep(k + " + std::to_string(i) +
      ", q0, dq, ds, front, acc, comp)) { return true; }\n";
  }
  if (!Replace(integrate, "//HYBRID::IntegrateDec", dec, error) ||
    !Replace(integrate, "//HYBRID::IntegrateImpl", impl, error) ||
    !Replace(integrate, "//HYBRID::Unrolled", unrolled, error))
  {
    return false;
  }
  return Replace(source, "//HYBRID::Integrate", integrate, error) &&
    Replace(source, "//HYBRID::Ray", hybridRay, error) && ResolveConditionals(source, error);
}

//------------------------------------------------------------------------------
int vtkHybridShaderComposer::UnrollFor(double samples)
{
  int unroll = 1;
  while (unroll < 256 && samples / unroll > 60000.0)
  {
    unroll *= 2;
  }
  return unroll;
}

//------------------------------------------------------------------------------
std::string vtkHybridShaderComposer::HoleVertexShader()
{
  return hybridHoleVS;
}
