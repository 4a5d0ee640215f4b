// Camera paths of hybridvr-benchmark: where the camera is at every frame of a round.
//
// Every round of every configuration (and the peer processes, which get the poses exported)
// renders the same list of poses, frame k at pose k, warm-up frames included:
//   orbit  (outside views) frame k: the scene's camera turned about the focal point by
//          Step * k degrees of azimuth (about the view-up axis) and Swing * sin(2 pi k / 40)
//          degrees of elevation: a user turning the volume.
//   fly    (camera inside the volume: virtual endoscopy) the camera moves forward Step voxels
//          (smallest spacing) a frame along its view direction while its heading swings:
//          yaw Swing * sin(2 pi k / 40), pitch Swing / 2 * sin(2 pi k / 20) degrees, relative
//          to the scene's view direction; the focal point stays ahead at the scene's distance.
//   static every frame at the scene's camera (the old protocol).
//   auto   fly when the scene's camera is inside the volume's world bounds, else orbit.
// Defaults: orbit Step 4 (degrees a frame), Swing 10; fly Step 1 (voxel a frame), Swing 10.
// Each pose's clipping range is vtkRenderer::ResetCameraClippingRange of the volume's world
// bounds (near plane tolerance 0.001; static: the scene's own range), and it is part of the
// pose: every mapper, the peers and the reference see the same frustum.
#ifndef hybridvrBenchmarkPath_h
#define hybridvrBenchmarkPath_h

#include "hybridvrBenchmarkConfig.h" // for Json

#include <string>
#include <vector>

class vtkCamera;
class vtkHybridScene;
class vtkRenderer;

namespace hybridvr
{
namespace bench
{
struct Pose
{
  double Position[3];
  double FocalPoint[3];
  double ViewUp[3];
  double ClippingRange[2];

  /// Sets position, focal point, view up and clipping range (the rest is the scene's).
  void ApplyTo(vtkCamera* camera) const;
  /// The numbers at full precision, for cache keys.
  std::string Key() const;
  Json ToJson() const;
};

struct PathSpec
{
  std::string Kind = "auto"; ///< auto, orbit, fly, static
  double Step = -1.0;        ///< < 0: the kind's default
  double Swing = -1.0;       ///< < 0: the kind's default
};

struct Path
{
  std::string Kind; ///< orbit, fly or static (auto resolved)
  double Step = 0.0;
  double Swing = 0.0;
  std::vector<Pose> Poses;

  Json Describe() const;
};

/**
 * The `count` poses of `spec` for the scene. The renderer's active camera is used to build
 * them (it must hold the scene's camera, ConfigureRenderer) and is left at pose 0.
 */
Path MakePath(vtkHybridScene* scene, vtkRenderer* renderer, const PathSpec& spec, int count);
}
}

#endif
