#include "hybridvrBenchmarkPath.h"

#include "hybridvrBenchmarkScene.h"

#include "vtkHybridScene.h"

#include "vtkCamera.h"
#include "vtkMath.h"
#include "vtkRenderer.h"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace hybridvr
{
namespace bench
{
namespace
{
const double SwingPeriod = 40.0; // frames of one full swing (elevation, yaw)

Json Triple(const double v[3])
{
  return Json::array({ v[0], v[1], v[2] });
}

bool Inside(const double p[3], const double bounds[6])
{
  for (int i = 0; i < 3; ++i)
  {
    if (p[i] <= bounds[2 * i] || p[i] >= bounds[2 * i + 1])
    {
      return false;
    }
  }
  return true;
}

// The camera's pose; its clipping range reset to the volume's bounds unless `keepRange` (the
// static path keeps the scene's own range, as the hybridvr program renders it).
Pose Capture(vtkRenderer* renderer, const double bounds[6], bool keepRange)
{
  vtkCamera* camera = renderer->GetActiveCamera();
  if (!keepRange)
  {
    double b[6];
    std::copy(bounds, bounds + 6, b);
    renderer->ResetCameraClippingRange(b);
  }
  Pose pose;
  camera->GetPosition(pose.Position);
  camera->GetFocalPoint(pose.FocalPoint);
  camera->GetViewUp(pose.ViewUp);
  camera->GetClippingRange(pose.ClippingRange);
  return pose;
}

// Frame k of an orbit: the scene's camera turned about its focal point.
void OrbitPose(vtkHybridScene* scene, vtkCamera* camera, const Path& path, int k)
{
  scene->ConfigureCamera(camera);
  camera->Azimuth(path.Step * k);
  camera->Elevation(path.Swing * std::sin(2.0 * vtkMath::Pi() * k / SwingPeriod));
  camera->OrthogonalizeViewUp();
}

// Frame k of a fly-through at `position`: the scene's view direction turned by the swing.
void FlyPose(vtkHybridScene* scene, vtkCamera* camera, const Path& path, int k,
  const double position[3])
{
  scene->ConfigureCamera(camera);
  double direction[3];
  camera->GetDirectionOfProjection(direction);
  const double distance = camera->GetDistance();
  camera->SetPosition(position[0], position[1], position[2]);
  camera->SetFocalPoint(position[0] + distance * direction[0],
    position[1] + distance * direction[1], position[2] + distance * direction[2]);
  const double phase = 2.0 * vtkMath::Pi() * k / SwingPeriod;
  camera->Yaw(path.Swing * std::sin(phase));
  camera->Pitch(0.5 * path.Swing * std::sin(2.0 * phase));
  camera->OrthogonalizeViewUp();
}
}

//------------------------------------------------------------------------------
void Pose::ApplyTo(vtkCamera* camera) const
{
  camera->SetPosition(this->Position);
  camera->SetFocalPoint(this->FocalPoint);
  camera->SetViewUp(this->ViewUp);
  camera->SetClippingRange(this->ClippingRange);
}

std::string Pose::Key() const
{
  std::ostringstream os;
  os.precision(17);
  for (const double* v : { this->Position, this->FocalPoint, this->ViewUp })
  {
    os << v[0] << " " << v[1] << " " << v[2] << " ";
  }
  os << this->ClippingRange[0] << " " << this->ClippingRange[1];
  return os.str();
}

Json Pose::ToJson() const
{
  Json j;
  j["position"] = Triple(this->Position);
  j["focal_point"] = Triple(this->FocalPoint);
  j["view_up"] = Triple(this->ViewUp);
  j["clipping_range"] = Json::array({ this->ClippingRange[0], this->ClippingRange[1] });
  return j;
}

Json Path::Describe() const
{
  Json j;
  j["kind"] = this->Kind;
  j["step"] = this->Step;
  j["step_unit"] = this->Kind == "orbit" ? "degrees of azimuth a frame"
    : this->Kind == "fly"                ? "voxels forward a frame"
                                         : "none";
  j["swing_degrees"] = this->Swing;
  j["swing_period_frames"] = SwingPeriod;
  j["frames"] = static_cast<int>(this->Poses.size());
  return j;
}

//------------------------------------------------------------------------------
Path MakePath(vtkHybridScene* scene, vtkRenderer* renderer, const PathSpec& spec, int count)
{
  double bounds[6];
  scene->GetWorldBounds(bounds);
  double position[3];
  scene->GetCameraPosition(position);
  Path path;
  path.Kind = spec.Kind;
  if (path.Kind == "auto")
  {
    path.Kind = Inside(position, bounds) ? "fly" : "orbit";
  }
  if (path.Kind != "orbit" && path.Kind != "fly" && path.Kind != "static")
  {
    throw UsageError("unknown path \"" + spec.Kind + "\"; choose auto, orbit, fly or static");
  }
  const bool isStatic = path.Kind == "static";
  path.Step = isStatic ? 0.0 : spec.Step >= 0 ? spec.Step : path.Kind == "orbit" ? 4.0 : 1.0;
  path.Swing = isStatic ? 0.0 : spec.Swing >= 0 ? spec.Swing : 10.0;

  vtkCamera* camera = renderer->GetActiveCamera();
  renderer->SetNearClippingPlaneTolerance(0.001);
  const double stepWorld = path.Step * MinSpacing(scene);
  for (int k = 0; k < count; ++k)
  {
    if (path.Kind == "fly")
    {
      FlyPose(scene, camera, path, k, position);
    }
    else if (path.Kind == "orbit")
    {
      OrbitPose(scene, camera, path, k);
    }
    else
    {
      scene->ConfigureCamera(camera);
    }
    path.Poses.push_back(Capture(renderer, bounds, isStatic));
    if (path.Kind == "fly")
    {
      double direction[3];
      camera->GetDirectionOfProjection(direction);
      for (int i = 0; i < 3; ++i)
      {
        position[i] += stepWorld * direction[i];
      }
    }
  }
  scene->ConfigureCamera(camera);
  if (!path.Poses.empty())
  {
    path.Poses.front().ApplyTo(camera);
  }
  return path;
}
}
}
