// Images of hybridvr-benchmark: the probe images every mapper leaves, and the reference
// integrator's image of every probe pose, cached across runs.
//
// One raw format for all of them, so that one function (benchmark.py's probe_error) scores
// every mapper, in this process or in a peer's: float32 little-endian RGBA, row 0 = the bottom
// of the view (OpenGL's and vtkImageData's order), no header; width and height are in the rows
// (and, for references, in the FILE.json beside them).
//
// Reference cache: DIR/reference-<scene>-<hash>.f32 (+ .json: scene, pose, size, time,
// max estimated error), the hash covering the cache version, the scene file's bytes, the volume
// file's bytes, the image size, the reference tolerance, the VTK version, the bytes of the
// library that holds vtkHybridReferenceIntegrator, and the pose (position, focal point, view up,
// clipping range at full precision): reruns of an unchanged scene and path skip the integrator.
#ifndef hybridvrBenchmarkImages_h
#define hybridvrBenchmarkImages_h

#include "hybridvrBenchmarkPath.h" // for Pose

#include "vtkSmartPointer.h"

#include <cstdint>
#include <string>

class vtkHybridScene;
class vtkImageData;
class vtkVolumeProperty;

namespace hybridvr
{
namespace bench
{
/// FNV-1a 64: a content hash for caches (not a security measure).
struct Hasher
{
  uint64_t H = 1469598103934665603ULL;
  void Add(const void* data, size_t n);
  void Add(const std::string& s);
  bool AddFile(const std::string& path);
  /// A file, or every file of a folder (a DICOM series) in name order.
  void AddFileOrFolder(const std::string& path);
  std::string Hex() const;
};

std::string ReadText(const std::string& path);

/// Writes RGBA of `image` (any scalar type, 4 components) as raw float32; "" or why not.
std::string WriteRawRGBA(vtkImageData* image, const std::string& path);

/// Writes `image` as an 8-bit PNG for people to look at (failures are ignored).
void WritePreview(vtkImageData* image, const std::string& path, const std::string& label);

/// The reference integrator's image of each pose, rendered once and kept in a folder.
class ReferenceCache
{
public:
  ReferenceCache(vtkHybridScene* scene, vtkVolumeProperty* property, const std::string& sceneFile,
    const std::string& cacheDir, int width, int height, double tolerance);

  /**
   * The cache file of `pose`, rendered now when it is missing. Throws std::runtime_error when
   * the integrator fails. `cached` says whether the file was there.
   */
  std::string Ensure(const Pose& pose, bool& cached, std::string* previewDir = nullptr);

  const std::string& GetBaseHash() const { return this->BaseHash; }
  double GetTotalMs() const { return this->TotalMs; }

private:
  vtkHybridScene* Scene;
  vtkSmartPointer<vtkVolumeProperty> Property;
  std::string SceneName, SceneFile, Directory, BaseHash;
  int Width, Height;
  double Tolerance;
  double TotalMs = 0.0;
};
}
}

#endif
