#include "hybridvrBenchmarkScene.h"

#include "hybridvrBenchmarkImages.h"

#include "vtkHybridScene.h"

#include "vtkColorTransferFunction.h"
#include "vtkImageData.h"
#include "vtkMatrix4x4.h"
#include "vtkNew.h"
#include "vtkPiecewiseFunction.h"
#include "vtkVersion.h"
#include "vtkVolumeProperty.h"
#include "vtkXMLImageDataWriter.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <stdexcept>

namespace hybridvr
{
namespace bench
{
namespace fs = std::filesystem;

namespace
{
Json PiecewiseNodes(vtkPiecewiseFunction* f)
{
  Json nodes = Json::array();
  for (int i = 0; f && i < f->GetSize(); ++i)
  {
    double n[4];
    f->GetNodeValue(i, n);
    nodes.push_back(Json::array({ n[0], n[1], n[2], n[3] }));
  }
  return nodes;
}

Json ColorNodes(vtkColorTransferFunction* f)
{
  Json nodes = Json::array();
  for (int i = 0; f && i < f->GetSize(); ++i)
  {
    double n[6];
    f->GetNodeValue(i, n);
    nodes.push_back(Json::array({ n[0], n[1], n[2], n[3], n[4], n[5] }));
  }
  return nodes;
}

// The volume the mappers get, as .vti in the cache (written once per scene and volume file).
std::string ExportVolume(
  const std::string& cacheDir, const std::string& sceneFile, vtkHybridScene* scene)
{
  Hasher hash;
  hash.Add("hybridvr-peer-volume-v1");
  hash.Add(ReadText(sceneFile));
  hash.AddFileOrFolder(scene->GetVolumeFileName());
  hash.Add(vtkVersion::GetVTKVersion());
  const fs::path file = fs::absolute(fs::path(cacheDir) /
    ("volume-" + fs::path(sceneFile).stem().string() + "-" + hash.Hex() + ".vti"));
  std::error_code ec;
  if (fs::exists(file, ec))
  {
    return file.string();
  }
  fs::create_directories(file.parent_path(), ec);
  const std::string part = file.string() + ".part";
  vtkNew<vtkXMLImageDataWriter> writer;
  writer->SetInputData(scene->GetVolumeData());
  writer->SetFileName(part.c_str());
  writer->SetCompressorTypeToLZ4();
  writer->SetDataModeToAppended();
  if (!writer->Write())
  {
    throw std::runtime_error("cannot write the peer's volume " + part);
  }
  fs::rename(part, file, ec);
  if (ec)
  {
    throw std::runtime_error("cannot write the peer's volume " + file.string());
  }
  return file.string();
}

void AddTransferFunctions(Json& j, vtkVolumeProperty* p)
{
  if (p->GetColorChannels(0) == 1)
  {
    j["gray"] = PiecewiseNodes(p->GetGrayTransferFunction(0));
    j["color"] = nullptr;
  }
  else
  {
    vtkColorTransferFunction* color = p->GetRGBTransferFunction(0);
    j["color"] = ColorNodes(color);
    j["color_space"] = color->GetColorSpace();
    j["color_clamping"] = color->GetClamping() != 0;
    j["gray"] = nullptr;
  }
  vtkPiecewiseFunction* opacity = p->GetScalarOpacity(0);
  j["opacity"] = PiecewiseNodes(opacity);
  j["opacity_clamping"] = opacity->GetClamping() != 0;
  const bool gradient = p->HasGradientOpacity(0) && !p->GetDisableGradientOpacity(0);
  j["gradient_opacity"] = gradient ? PiecewiseNodes(p->GetStoredGradientOpacity(0)) : Json();
  j["unit_distance"] = p->GetScalarOpacityUnitDistance(0);
  j["interpolation"] =
    p->GetInterpolationType() == VTK_NEAREST_INTERPOLATION ? "nearest" : "linear";
  j["shade"] = p->GetShade(0) != 0;
  j["ambient"] = p->GetAmbient(0);
  j["diffuse"] = p->GetDiffuse(0);
  j["specular"] = p->GetSpecular(0);
  j["specular_power"] = p->GetSpecularPower(0);
}
}

//------------------------------------------------------------------------------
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

double MinSpacing(vtkHybridScene* scene)
{
  double s[3];
  scene->GetVolumeData()->GetSpacing(s);
  return std::min({ std::fabs(s[0]), std::fabs(s[1]), std::fabs(s[2]) });
}

//------------------------------------------------------------------------------
void ExportPeerScene(const std::string& file, const std::string& cacheDir,
  const std::string& sceneFile, vtkHybridScene* scene, vtkVolumeProperty* property, int width,
  int height, const Schedule& schedule, const Path& path, const std::vector<Probe>& probes)
{
  Json j;
  j["format"] = "hybridvr-benchmark peer scene v1";
  j["scene"] = fs::path(sceneFile).stem().string();
  j["scene_file"] = fs::absolute(sceneFile).lexically_normal().string();
  j["volume_file"] = ExportVolume(cacheDir, sceneFile, scene);
  j["volume_matrix"] = nullptr;
  if (vtkMatrix4x4* m = scene->GetVolumeMatrix())
  {
    j["volume_matrix"] = Json::array();
    for (int i = 0; i < 16; ++i)
      j["volume_matrix"].push_back(m->GetData()[i]);
  }
  AddTransferFunctions(j, property);
  j["blend_mode"] = scene->GetBlendMode();
  j["blend_mode_name"] = scene->GetBlendModeName();
  const double* bg = scene->GetBackground();
  j["background"] = Json::array({ bg[0], bg[1], bg[2] });
  j["width"] = width;
  j["height"] = height;
  j["min_spacing"] = MinSpacing(scene);
  j["scene_sample_distance"] = scene->GetSampleDistance();
  j["jitter"] = scene->GetJitter();
  j["view_angle"] = scene->GetCameraViewAngle();
  j["parallel_projection"] = scene->GetCameraParallelProjection();
  j["parallel_scale"] = scene->GetCameraParallelScale();
  j["warmup"] = schedule.Warmup;
  j["frames"] = schedule.Frames;
  j["rounds"] = schedule.Rounds;
  j["path"] = path.Describe();
  j["poses"] = Json::array();
  for (const Pose& pose : path.Poses)
    j["poses"].push_back(pose.ToJson());
  j["probes"] = Json::array();
  for (const Probe& probe : probes)
    j["probes"].push_back({ { "frame", probe.Frame }, { "reference", probe.Reference } });
  const std::string part = file + ".part";
  {
    std::ofstream out(part, std::ios::trunc);
    out << j.dump(1) << "\n";
    if (!out)
      throw std::runtime_error("cannot write " + file);
  }
  std::error_code ec;
  fs::rename(part, file, ec);
  if (ec)
    throw std::runtime_error("cannot write " + file);
}
}
}
