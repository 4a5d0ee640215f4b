#include "vtkHybridShaderComposer.h"

#include "vtkShaderProgram.h"
#include "vtkVolumeMapper.h"

#include "hybridCompositeFS.h"
#include "hybridHoleFS.h"
#include "hybridHoleVS.h"
#include "hybridIntegrate.h"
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
  if (!Replace(integrate, "//HYBRID::IntegrateDec", dec, error) ||
    !Replace(integrate, "//HYBRID::IntegrateImpl", "", error))
  {
    return false;
  }
  return Replace(source, "//HYBRID::Integrate", integrate, error);
}

//------------------------------------------------------------------------------
std::string vtkHybridShaderComposer::HoleVertexShader()
{
  return hybridHoleVS;
}
