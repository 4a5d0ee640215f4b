#include "vtkHybridShaderComposer.h"

#include "vtkShaderProgram.h"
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
    return true;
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
    Replace(source, "//HYBRID::Ray", hybridRay, error);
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
