// The scene as hybridvr-benchmark's mappers and peers get it.
//
// ExportPeerScene writes what a process without the project's code (benchmark/peer_vtk.py,
// run by another VTK) needs to render exactly the same frames: FILE.json with
//   volume_file        the loaded volume as .vti (what the mappers get: the chosen array as
//                      point scalars, origin, spacing, identity direction), cached by content
//   volume_matrix      16 numbers, row-major (the scene's volume_matrix with the file's
//                      direction folded in), or null
//   color              [[x, r, g, b, midpoint, sharpness], ...] (vtkColorTransferFunction nodes)
//                      with color_space and color_clamping; or gray: [[x, v, midpoint,
//                      sharpness], ...] when the property has a gray function
//   opacity            [[x, a, midpoint, sharpness], ...] with opacity_clamping
//   gradient_opacity   nodes as opacity, or null
//   unit_distance, interpolation ("linear" | "nearest"), shade, ambient, diffuse, specular,
//   specular_power, blend_mode (vtkVolumeMapper constant) and blend_mode_name, background,
//   width, height, min_spacing, jitter, view_angle, parallel_projection, parallel_scale,
//   warmup, frames, rounds, poses (every frame's position, focal point, view up, clipping range),
//   probes ([{"frame": k, "reference": FILE.f32}]), path (kind, step, swing).
#ifndef hybridvrBenchmarkScene_h
#define hybridvrBenchmarkScene_h

#include "hybridvrBenchmarkPath.h" // for Path, Json

#include "vtkSmartPointer.h"

#include <string>
#include <vector>

class vtkHybridScene;
class vtkVolumeProperty;

namespace hybridvr
{
namespace bench
{
/**
 * A property of its own for every configuration, sharing the scene's transfer functions.
 * Mappers change the property they render: vtkVolumeProperty::GetGradientOpacity() creates a
 * default (constant 1) gradient opacity function, after which HasGradientOpacity() is true;
 * VTK's mappers call it, so without this a configuration would see what the ones before it did.
 */
vtkSmartPointer<vtkVolumeProperty> FreshProperty(vtkVolumeProperty* p);

/// The smallest voxel spacing of the scene's volume (world units before the volume matrix).
double MinSpacing(vtkHybridScene* scene);

struct Probe
{
  int Frame = 0;
  std::string Reference; ///< the reference integrator's image of the pose (raw float32)
};

struct Schedule
{
  int Warmup = 2;
  int Frames = 8;
  int Rounds = 3;
};

/**
 * Writes the peer's scene file (see above) as `file`; the volume goes to cacheDir as
 * volume-<scene>-<hash>.vti unless already there. Throws std::runtime_error on failure.
 */
void ExportPeerScene(const std::string& file, const std::string& cacheDir,
  const std::string& sceneFile, vtkHybridScene* scene, vtkVolumeProperty* property, int width,
  int height, const Schedule& schedule, const Path& path, const std::vector<Probe>& probes);
}
}

#endif
