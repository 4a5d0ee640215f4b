// TestHybridScene: scene parsing (defaults, every key), the volume formats, and the one-line
// error message of every class of bad input.
//
// Volumes are written to a fresh folder under $HYBRIDVR_TEMP_DIR (or the system temp folder) by
// hybridSceneTestData.h.

#include "vtkHybridScene.h"
#include "hybridSceneTestData.h"

#include "vtkCamera.h"
#include "vtkColorTransferFunction.h"
#include "vtkFixedPointVolumeRayCastMapper.h"
#include "vtkFloatArray.h"
#include "vtkGPUVolumeRayCastMapper.h"
#include "vtkImageData.h"
#include "vtkMath.h"
#include "vtkMatrix3x3.h"
#include "vtkMatrix4x4.h"
#include "vtkNew.h"
#include "vtkPiecewiseFunction.h"
#include "vtkPointData.h"
#include "vtkCellData.h"
#include "vtkVolume.h"
#include "vtkVolumeProperty.h"

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <string>
#include <sys/stat.h>
#include <unistd.h>
#include <vector>

namespace
{
std::string Scene(const std::string& volume, const std::string& rest = "")
{
  return "{\"volume\": {\"file\": \"" + volume + "\"}" + (rest.empty() ? "" : ", " + rest) + "}";
}

// Expect failure with a message that contains `expected`, starts with "scene: " and is one line.
void ExpectError(const std::string& json, const std::string& dir, const std::string& expected)
{
  vtkNew<vtkHybridScene> scene;
  const int ok = scene->LoadString(json.c_str(), dir.c_str());
  const std::string message = scene->GetErrorMessage();
  const bool good = !ok && message.find(expected) != std::string::npos &&
    message.rfind("scene: ", 0) == 0 && message.find('\n') == std::string::npos &&
    scene->GetVolumeData() == nullptr;
  if (std::getenv("HYBRIDVR_TEST_VERBOSE"))
  {
    std::cout << message << "\n";
  }
  if (!good)
  {
    std::cerr << "expected error containing [" << expected << "] for " << json << "\n  got ok="
              << ok << " message [" << message << "]\n";
    ++Failures;
  }
}

void ExpectLoads(const std::string& json, const std::string& dir, const char* what)
{
  vtkNew<vtkHybridScene> scene;
  if (!scene->LoadString(json.c_str(), dir.c_str()))
  {
    std::cerr << what << ": expected success, got: " << scene->GetErrorMessage() << "\n";
    ++Failures;
  }
}

void TestDefaults(const std::string& dir)
{
  vtkNew<vtkHybridScene> scene;
  CHECK(scene->LoadString(Scene("sphere.vti").c_str(), dir.c_str()) == 1);
  CHECK(std::string(scene->GetErrorMessage()).empty());
  CHECK(scene->IsLoaded());
  vtkImageData* data = scene->GetVolumeData();
  CHECK(data != nullptr);
  if (!data)
  {
    return;
  }
  int dims[3];
  data->GetDimensions(dims);
  CHECK(dims[0] == 16 && dims[1] == 16 && dims[2] == 16);
  CHECK(data->GetPointData()->GetScalars() != nullptr);
  CHECK(data->GetPointData()->GetNumberOfArrays() == 1);
  CHECK(std::string(scene->GetArrayName()) == "density");
  CHECK(std::string(scene->GetVolumeFileName()) == (fs::path(dir) / "sphere.vti").string());
  CHECK(scene->GetImageWidth() == 512 && scene->GetImageHeight() == 512);
  CHECK(scene->GetBackground()[0] == 0.0 && scene->GetBackground()[2] == 0.0);
  CHECK(scene->GetSampleDistance() == 0.5);
  CHECK(scene->GetSlabSteps() == 16);
  CHECK(!scene->GetJitter());
  CHECK(scene->GetImageSampleDistance() == 1.0);
  CHECK(scene->GetVolumeMatrix() == nullptr);
  CHECK(scene->GetBlendMode() == vtkVolumeMapper::COMPOSITE_BLEND);
  CHECK(std::string(scene->GetBlendModeName()) == "composite");

  vtkVolumeProperty* property = scene->GetVolumeProperty();
  CHECK(property->GetScalarOpacityUnitDistance() == 1.0);
  CHECK(property->GetInterpolationType() == VTK_LINEAR_INTERPOLATION);
  CHECK(property->GetShade() == 0);
  CHECK(Near(property->GetAmbient(), 0.1) && Near(property->GetDiffuse(), 0.7));
  CHECK(Near(property->GetSpecular(), 0.2) && Near(property->GetSpecularPower(), 10.0));
  CHECK(!property->HasGradientOpacity());
  // Default ramps over the data range [0, max].
  double range[2];
  data->GetPointData()->GetScalars()->GetRange(range);
  CHECK(property->GetScalarOpacity()->GetSize() == 2);
  CHECK(Near(property->GetScalarOpacity()->GetValue(range[0]), 0.0));
  CHECK(Near(property->GetScalarOpacity()->GetValue(range[1]), 1.0));
  double rgb[3];
  property->GetRGBTransferFunction()->GetColor(range[1], rgb);
  CHECK(Near(rgb[0], 1.0) && Near(rgb[1], 1.0) && Near(rgb[2], 1.0));

  // World bounds: origin (1, 2, 3) + 15 * spacing (0.5, 1, 2).
  double bounds[6];
  scene->GetWorldBounds(bounds);
  CHECK(Near(bounds[0], 1.0) && Near(bounds[1], 8.5) && Near(bounds[2], 2.0) &&
    Near(bounds[3], 17.0) && Near(bounds[4], 3.0) && Near(bounds[5], 33.0));

  // Default camera: at the center, from -y, at ResetCamera's distance for 30 degrees.
  vtkNew<vtkCamera> camera;
  scene->ConfigureCamera(camera);
  const double center[3] = { 4.75, 9.5, 18.0 };
  const double radius = 0.5 * std::sqrt(7.5 * 7.5 + 15.0 * 15.0 + 30.0 * 30.0);
  const double distance = radius / std::sin(vtkMath::RadiansFromDegrees(15.0));
  double* fp = camera->GetFocalPoint();
  double* pos = camera->GetPosition();
  CHECK(Near(fp[0], center[0]) && Near(fp[1], center[1]) && Near(fp[2], center[2]));
  CHECK(Near(pos[0], center[0]) && Near(pos[1], center[1] - distance) && Near(pos[2], center[2]));
  CHECK(Near(camera->GetViewUp()[2], 1.0));
  CHECK(Near(camera->GetViewAngle(), 30.0));
  CHECK(!camera->GetParallelProjection());
  CHECK(Near(camera->GetParallelScale(), radius));
  double clip[2];
  camera->GetClippingRange(clip);
  CHECK(clip[0] > 0.0 && clip[0] < distance - 7.5 && clip[1] > distance + 7.5); // y half-size 7.5

  // Mapper configuration.
  vtkNew<vtkGPUVolumeRayCastMapper> gpu;
  vtkSmartPointer<vtkVolume> volume = vtkSmartPointer<vtkVolume>::Take(scene->NewVolume(gpu));
  CHECK(volume->GetMapper() == gpu.Get());
  CHECK(volume->GetProperty() == property);
  CHECK(gpu->GetInput() == data);
  CHECK(gpu->GetAutoAdjustSampleDistances() == 0);
  CHECK(Near(gpu->GetSampleDistance(), 0.5));
  CHECK(gpu->GetUseJittering() == 0);
  vtkNew<vtkFixedPointVolumeRayCastMapper> cpu;
  scene->ConfigureMapper(cpu);
  CHECK(cpu->GetAutoAdjustSampleDistances() == 0);
  CHECK(Near(cpu->GetSampleDistance(), 0.5) && Near(cpu->GetInteractiveSampleDistance(), 0.5));
  CHECK(Near(cpu->GetImageSampleDistance(), 1.0));
  CHECK(scene->SupportsBlendMode(cpu) && scene->SupportsBlendMode(gpu));
}

void TestEveryKey(const std::string& dir)
{
  const std::string json = R"({
    "volume": {"file": "two_arrays.vti", "array": "second"},
    "transfer_function": {
      "color": [[0, 1, 0, 0], [0.5, 0, 1, 0], [1, 0, 0, 1]],
      "opacity": [[0, 0], [1, 0.5]],
      "gradient_opacity": [[0, 0.2], [2, 1]],
      "unit_distance": 2.5,
      "interpolation": "nearest"
    },
    "blend_mode": "average",
    "shading": {"enabled": true, "ambient": 0.3, "diffuse": 0.6, "specular": 0.4, "specular_power": 20},
    "camera": {"position": [0, -50, 0], "focal_point": [1, 2, 3], "view_up": [0, 0, 2],
               "view_angle": 45, "parallel_projection": true, "parallel_scale": 7},
    "image": {"width": 64, "height": 32, "background": [0.1, 0.2, 0.3]},
    "sampling": {"sample_distance": 0.25, "slab_steps": 8, "jitter": true, "image_sample_distance": 2.5},
    "volume_matrix": [[2, 0, 0, 1], [0, 1, 0, 2], [0, 0, 1, 3], [0, 0, 0, 1]]
  })";
  vtkNew<vtkHybridScene> scene;
  const int ok = scene->LoadString(json.c_str(), dir.c_str());
  if (!ok)
  {
    std::cerr << "every-key scene failed: " << scene->GetErrorMessage() << "\n";
    ++Failures;
    return;
  }
  CHECK(std::string(scene->GetArrayName()) == "second");
  CHECK(scene->GetVolumeData()->GetPointData()->GetNumberOfArrays() == 1);
  CHECK(Near(scene->GetVolumeData()->GetPointData()->GetScalars()->GetRange()[1], 2.0 * (1.0 - std::sqrt(0.75) / 8.0), 1e-5));
  vtkVolumeProperty* p = scene->GetVolumeProperty();
  CHECK(p->GetRGBTransferFunction()->GetSize() == 3);
  double rgb[3];
  p->GetRGBTransferFunction()->GetColor(0.5, rgb);
  CHECK(Near(rgb[1], 1.0, 1e-6));
  CHECK(Near(p->GetScalarOpacity()->GetValue(1.0), 0.5));
  CHECK(p->HasGradientOpacity());
  CHECK(Near(p->GetStoredGradientOpacity()->GetValue(0.0), 0.2));
  CHECK(Near(p->GetScalarOpacityUnitDistance(), 2.5));
  CHECK(p->GetInterpolationType() == VTK_NEAREST_INTERPOLATION);
  CHECK(p->GetShade() == 1 && Near(p->GetAmbient(), 0.3) && Near(p->GetDiffuse(), 0.6));
  CHECK(Near(p->GetSpecular(), 0.4) && Near(p->GetSpecularPower(), 20.0));
  CHECK(scene->GetBlendMode() == vtkVolumeMapper::AVERAGE_INTENSITY_BLEND);
  CHECK(scene->GetImageWidth() == 64 && scene->GetImageHeight() == 32);
  CHECK(Near(scene->GetBackground()[1], 0.2));
  CHECK(Near(scene->GetSampleDistance(), 0.25) && scene->GetSlabSteps() == 8 && scene->GetJitter());
  CHECK(scene->GetImageSampleDistance() == 2.5);
  vtkMatrix4x4* m = scene->GetVolumeMatrix();
  CHECK(m && Near(m->GetElement(0, 0), 2.0) && Near(m->GetElement(0, 3), 1.0) &&
    Near(m->GetElement(2, 3), 3.0));
  vtkNew<vtkCamera> camera;
  scene->ConfigureCamera(camera);
  CHECK(Near(camera->GetPosition()[1], -50.0) && Near(camera->GetFocalPoint()[2], 3.0));
  CHECK(Near(camera->GetViewAngle(), 45.0) && camera->GetParallelProjection());
  CHECK(Near(camera->GetParallelScale(), 7.0));
  vtkNew<vtkFixedPointVolumeRayCastMapper> cpu;
  CHECK(!scene->SupportsBlendMode(cpu));
  vtkNew<vtkGPUVolumeRayCastMapper> gpu;
  scene->ConfigureMapper(gpu);
  CHECK(gpu->GetUseJittering() == 1 && gpu->GetBlendMode() == vtkVolumeMapper::AVERAGE_INTENSITY_BLEND);
  // World bounds with the matrix: x = 2 * [1, 8.5] + 1.
  double bounds[6];
  scene->GetWorldBounds(bounds);
  CHECK(Near(bounds[0], 3.0) && Near(bounds[1], 18.0) && Near(bounds[2], 4.0));

  // 16-number matrix, explicit nulls.
  ExpectLoads(Scene("sphere.vti",
                "\"volume_matrix\": [1,0,0,0, 0,1,0,0, 0,0,1,0, 0,0,0,1], \"camera\": {}"),
    dir, "16-number matrix");
  ExpectLoads(R"({"volume": {"file": "sphere.vti", "array": null}, "volume_matrix": null})", dir,
    "null array and matrix");
  // A camera that looks along -y with view_up along y: the default position moves to +z.
  {
    vtkNew<vtkHybridScene> s;
    CHECK(s->LoadString(Scene("sphere.vti", "\"camera\": {\"view_up\": [0, 1, 0]}").c_str(), dir.c_str()));
    CHECK(s->GetCameraPosition()[2] > s->GetCameraFocalPoint()[2]);
  }
  // Parallel projection with the automatic camera: the bounding sphere radius.
  {
    vtkNew<vtkHybridScene> s;
    CHECK(s->LoadString(
      Scene("sphere.vti", "\"camera\": {\"parallel_projection\": true}, \"image\": {\"width\": 50, \"height\": 100}").c_str(),
      dir.c_str()));
    const double radius = 0.5 * std::sqrt(7.5 * 7.5 + 15.0 * 15.0 + 30.0 * 30.0);
    CHECK(Near(s->GetCameraParallelScale(), 2.0 * radius));
  }
}

void TestFormats(const std::string& dir)
{
  const char* files[] = { "sphere.vti", "sphere.mhd", "sphere.mha", "sphere.nii", "sphere.nii.gz",
    "sphere.vtk", "sphere.nrrd", "sphere.nhdr", "SPHERE_UPPER.VTI" };
  for (const char* file : files)
  {
    vtkNew<vtkHybridScene> scene;
    if (!scene->LoadString(Scene(file).c_str(), dir.c_str()))
    {
      std::cerr << file << ": " << scene->GetErrorMessage() << "\n";
      ++Failures;
      continue;
    }
    vtkImageData* data = scene->GetVolumeData();
    int dims[3];
    data->GetDimensions(dims);
    double spacing[3];
    data->GetSpacing(spacing);
    double range[2];
    data->GetPointData()->GetScalars()->GetRange(range);
    const bool good = dims[0] == 16 && dims[1] == 16 && dims[2] == 16 && Near(spacing[0], 0.5) &&
      Near(spacing[1], 1.0) && Near(spacing[2], 2.0) && Near(range[1], 1.0 - std::sqrt(0.75) / 8.0, 1e-5);
    if (!good)
    {
      std::cerr << file << ": wrong volume: dims " << dims[0] << " " << dims[1] << " " << dims[2]
                << " spacing " << spacing[0] << " " << spacing[1] << " " << spacing[2]
                << " max " << range[1] << "\n";
      ++Failures;
    }
    const std::string name = file;
    if (name.find(".nii") != std::string::npos || name.find(".nrrd") != std::string::npos ||
      name.find(".nhdr") != std::string::npos)
    {
      // NIfTI: matrices ignored, origin 0; NRRD without "space origin": origin 0.
      CHECK(Near(data->GetOrigin()[0], 0.0) && Near(data->GetOrigin()[2], 0.0));
    }
    else
    {
      CHECK(Near(data->GetOrigin()[0], 1.0) && Near(data->GetOrigin()[2], 3.0));
    }
  }

  // A relative path with folders, from LoadFile: relative to the scene file.
  fs::create_directories(dir + "/scenes");
  WriteText(dir + "/scenes/rel.json", Scene("../sphere.vti"));
  {
    vtkNew<vtkHybridScene> scene;
    CHECK(scene->LoadFile((dir + "/scenes/rel.json").c_str()) == 1);
    CHECK(std::string(scene->GetVolumeFileName()) == (fs::path(dir) / "sphere.vti").string());
  }

  // DICOM series folder.
  {
    vtkNew<vtkHybridScene> scene;
    if (!scene->LoadString(Scene("dicom").c_str(), dir.c_str()))
    {
      std::cerr << "dicom: " << scene->GetErrorMessage() << "\n";
      ++Failures;
    }
    else
    {
      int dims[3];
      scene->GetVolumeData()->GetDimensions(dims);
      CHECK(dims[0] == 8 && dims[1] == 8 && dims[2] == 3);
      CHECK(Near(scene->GetVolumeData()->GetSpacing()[0], 1.5));
    }
  }

  // A direction matrix is folded into the volume matrix.
  {
    vtkNew<vtkHybridScene> scene;
    CHECK(scene->LoadString(Scene("direction.vti").c_str(), dir.c_str()) == 1);
    vtkMatrix4x4* m = scene->GetVolumeMatrix();
    CHECK(m != nullptr);
    if (m)
    {
      // Rotation of 90 degrees about z about the origin (1, 2, 3): x' = 1 - (y - 2).
      CHECK(Near(m->GetElement(0, 1), -1.0) && Near(m->GetElement(1, 0), 1.0));
      const double p[4] = { 1.0, 2.0, 3.0, 1.0 };
      double q[4];
      m->MultiplyPoint(p, q);
      CHECK(Near(q[0], 1.0) && Near(q[1], 2.0) && Near(q[2], 3.0));
    }
    CHECK(scene->GetVolumeData()->GetDirectionMatrix()->IsIdentity());
  }
}

void TestErrors(const std::string& dir)
{
  // JSON syntax and structure.
  ExpectError("{\"volume\": ", dir, "invalid JSON: parse error at line 1");
  ExpectError("", dir, "invalid JSON");
  ExpectError("[1, 2]", dir, "the scene must be a JSON object, got [1,2]");
  ExpectError("{}", dir, "\"volume\" is required");
  ExpectError("{\"volume\": {}}", dir, "\"volume.file\" is required");
  ExpectError("{\"volume\": \"sphere.vti\"}", dir, "\"volume\" must be an object, got \"sphere.vti\"");
  ExpectError(R"({"volume": {"file": "sphere.vti"}, "image": {"width": 64, "width": 32}})", dir,
    "duplicate key \"image.width\"");
  // Unknown keys, with and without a hint.
  ExpectError(Scene("sphere.vti", R"("transfer_function": {"colour": [[0, 1, 1, 1]]})"), dir,
    "unknown key \"transfer_function.colour\" (did you mean \"color\"?)");
  ExpectError(Scene("sphere.vti", R"("lights": [])"), dir, "unknown key \"lights\" (known keys:");
  ExpectError(R"({"volume": {"file": "sphere.vti", "format": "vti"}})", dir, "unknown key \"volume.format\"");
  ExpectError(Scene("sphere.vti", R"("camera": {"fov": 30})"), dir, "unknown key \"camera.fov\"");
  // Types and ranges.
  ExpectError(Scene("sphere.vti", R"("camera": {"view_angle": "abc"})"), dir,
    "\"camera.view_angle\" must be a number in [1e-08, 179], got \"abc\"");
  ExpectError(Scene("sphere.vti", R"("camera": {"view_angle": 180})"), dir,
    "\"camera.view_angle\" must be a number in [1e-08, 179], got 180");
  ExpectError(Scene("sphere.vti", R"("camera": {"position": [1, 2]})"), dir,
    "\"camera.position\" must be [x, y, z] (3 numbers in [-1e+18, 1e+18]), got [1,2]");
  ExpectError(Scene("sphere.vti", R"("camera": {"view_up": [0, 0, 0]})"), dir, "\"camera.view_up\" must be");
  ExpectError(Scene("sphere.vti", R"("camera": {"parallel_scale": 0})"), dir,
    "\"camera.parallel_scale\" must be a number in [1e-18, 1e+18], got 0");
  ExpectError(Scene("sphere.vti", R"("camera": {"parallel_projection": 1})"), dir,
    "\"camera.parallel_projection\" must be true or false, got 1");
  ExpectError(Scene("sphere.vti", R"("camera": {"position": [1, 2, 3], "focal_point": [1, 2, 3]})"),
    dir, "\"camera.position\" must differ from \"camera.focal_point\"");
  ExpectError(Scene("sphere.vti", R"("camera": {"position": [0, 0, 10], "focal_point": [0, 0, 0]})"),
    dir, "\"camera.view_up\" must not be parallel to the view direction");
  ExpectError(Scene("sphere.vti", R"("image": {"width": 0})"), dir,
    "\"image.width\" must be an integer in [1, 16384], got 0");
  ExpectError(Scene("sphere.vti", R"("image": {"height": 16385})"), dir,
    "\"image.height\" must be an integer in [1, 16384], got 16385");
  ExpectError(Scene("sphere.vti", R"("image": {"width": 12.5})"), dir,
    "\"image.width\" must be an integer in [1, 16384], got 12.5");
  ExpectError(Scene("sphere.vti", R"("image": {"background": [0, 0, 2]})"), dir,
    "\"image.background\" must be [r, g, b] with values in [0, 1], got [0,0,2]");
  ExpectError(Scene("sphere.vti", R"("image": [])"), dir, "\"image\" must be an object, got []");
  ExpectError(Scene("sphere.vti", R"("sampling": {"sample_distance": -1})"), dir,
    "\"sampling.sample_distance\" must be a number > 0, got -1");
  ExpectError(Scene("sphere.vti", R"("sampling": {"sample_distance": 1e999})"), dir,
    "invalid JSON: number overflow parsing '1e999'");
  ExpectError(Scene("sphere.vti", R"("sampling": {"slab_steps": 0})"), dir,
    "\"sampling.slab_steps\" must be an integer in [1, inf), got 0");
  ExpectError(Scene("sphere.vti", R"("sampling": {"jitter": "yes"})"), dir,
    "\"sampling.jitter\" must be true or false, got \"yes\"");
  for (const char* bad : { "0.5", "33", "\"2\"", "null" })
  {
    ExpectError(Scene("sphere.vti", std::string(R"("sampling": {"image_sample_distance": )") + bad + "}"),
      dir, "\"sampling.image_sample_distance\" must be a number in [1, 32], got " + std::string(bad));
  }
  ExpectError(Scene("sphere.vti", R"("transfer_function": {"unit_distance": 0})"), dir,
    "\"transfer_function.unit_distance\" must be a number > 0, got 0");
  ExpectError(Scene("sphere.vti", R"("transfer_function": {"interpolation": "cubic"})"), dir,
    "\"transfer_function.interpolation\" must be one of \"linear\", \"nearest\", got \"cubic\"");
  ExpectError(Scene("sphere.vti", R"("blend_mode": "max")"), dir,
    "\"blend_mode\" must be one of \"composite\", \"mip\", \"minip\", \"average\", \"additive\", got \"max\"");
  ExpectError(Scene("sphere.vti", R"("shading": {"ambient": 1.5})"), dir,
    "\"shading.ambient\" must be a number in [0, 1], got 1.5");
  ExpectError(Scene("sphere.vti", R"("shading": {"specular_power": 200})"), dir,
    "\"shading.specular_power\" must be a number in [0, 128], got 200");
  ExpectError(Scene("sphere.vti", R"("shading": {"enabled": "true"})"), dir,
    "\"shading.enabled\" must be true or false, got \"true\"");
  // Transfer function points.
  ExpectError(Scene("sphere.vti", R"("transfer_function": {"opacity": [[0, 0], [1, 1.5]]})"), dir,
    "\"transfer_function.opacity[1]\" must be [scalar, opacity] with opacity in [0, 1], got [1,1.5]");
  ExpectError(Scene("sphere.vti", R"("transfer_function": {"opacity": [[1, 0], [0, 1]]})"), dir,
    "\"transfer_function.opacity\" must be sorted by strictly increasing scalar: point 1 (0) follows 1");
  ExpectError(Scene("sphere.vti", R"("transfer_function": {"opacity": [[0, 0], [0, 1]]})"), dir,
    "must be sorted by strictly increasing scalar");
  ExpectError(Scene("sphere.vti", R"("transfer_function": {"opacity": []})"), dir,
    "\"transfer_function.opacity\" must be a non-empty array of [scalar, opacity]");
  ExpectError(Scene("sphere.vti", R"("transfer_function": {"color": [[0, 1, 1]]})"), dir,
    "\"transfer_function.color[0]\" must be [scalar, r, g, b] with r, g, b in [0, 1], got [0,1,1]");
  ExpectError(Scene("sphere.vti", R"("transfer_function": {"color": [[0, 1, -1, 1]]})"), dir,
    "\"transfer_function.color[0]\" must be [scalar, r, g, b]");
  ExpectError(Scene("sphere.vti", R"("transfer_function": {"gradient_opacity": [[-1, 1]]})"), dir,
    "\"transfer_function.gradient_opacity[0]\" must be [gradient magnitude >= 0, opacity]");
  // Volume matrix.
  ExpectError(Scene("sphere.vti", R"("volume_matrix": [1, 2, 3])"), dir,
    "\"volume_matrix\" must be null, 16 numbers or 4 rows of 4 numbers (row-major), got [1,2,3]");
  ExpectError(Scene("sphere.vti", R"("volume_matrix": [[1,0,0,0],[0,1,0,0],[0,0,1,0],[0,0,0]])"),
    dir, "\"volume_matrix\" must be null, 16 numbers or 4 rows of 4 numbers");
  ExpectError(Scene("sphere.vti", R"("volume_matrix": [0,0,0,0, 0,1,0,0, 0,0,1,0, 0,0,0,1])"), dir,
    "\"volume_matrix\" must be invertible");
  ExpectError(Scene("sphere.vti", R"("volume_matrix": [1,0,0,0, 0,1,0,0, 0,0,1,0, 0,0,1,1])"), dir,
    "\"volume_matrix\" must be affine: its last row must be [0, 0, 0, 1]");
  // Volume files.
  const std::string abs = fs::path(dir).string();
  ExpectError(Scene("missing.vti"), dir, "volume file not found: " + abs + "/missing.vti");
  ExpectError(R"({"volume": {"file": ""}})", dir, "\"volume.file\" must be a non-empty string, got \"\"");
  ExpectError(R"({"volume": {"file": 3}})", dir, "\"volume.file\" must be a non-empty string, got 3");
  ExpectError(Scene("sphere.raw"), dir, "unsupported volume format: " + abs + "/sphere.raw (supported:");
  ExpectError(Scene("garbage.vti"), dir, "cannot read volume " + abs + "/garbage.vti: not a VTK XML image data file");
  ExpectError(Scene("truncated.vti"), dir, "cannot read volume " + abs + "/truncated.vti: ");
  ExpectError(Scene("corrupt_raw.mhd"), dir, "cannot read volume " + abs + "/corrupt_raw.mhd: ");
  ExpectError(Scene("garbage.mha"), dir, "cannot read volume " + abs + "/garbage.mha: not a MetaImage file");
  ExpectError(Scene("garbage.nii"), dir, "cannot read volume " + abs + "/garbage.nii: not a NIfTI file");
  ExpectError(Scene("garbage.nii.gz"), dir, "cannot read volume " + abs + "/garbage.nii.gz: not a NIfTI file");
  ExpectError(Scene("garbage.nrrd"), dir, "cannot read volume " + abs + "/garbage.nrrd: not a NRRD file");
  ExpectError(Scene("garbage.vtk"), dir, "cannot read volume " + abs + "/garbage.vtk: ");
  ExpectError(Scene("polydata.vtk"), dir, "cannot read volume " + abs + "/polydata.vtk: ");
  ExpectError(Scene("empty_dir"), dir, "cannot read volume " + abs + "/empty_dir: the folder holds no files");
  ExpectError(Scene("not_dicom"), dir, "cannot read volume " + abs + "/not_dicom: ");
  ExpectError(R"({"volume": {"file": "two_arrays.vti", "array": "third"}})", dir,
    "volume array \"third\" not found in " + abs + "/two_arrays.vti (point arrays: \"density\", \"second\")");
  ExpectError(Scene("vector.vti"), dir, "multi-component volumes are not supported yet");
  ExpectError(Scene("cells.vti"), dir, "it has only cell data arrays (cell scalars are not supported yet)");

  // LoadFile's own errors name the file.
  {
    vtkNew<vtkHybridScene> scene;
    CHECK(scene->LoadFile((dir + "/nope.json").c_str()) == 0);
    CHECK(std::string(scene->GetErrorMessage()) == "scene file not found: " + dir + "/nope.json");
    WriteText(dir + "/bad.json", "{\"volume\": {\"file\": \"sphere.vti\"},\n \"camera\": {\"view_angle\": \"abc\"}}");
    CHECK(scene->LoadFile((dir + "/bad.json").c_str()) == 0);
    CHECK(std::string(scene->GetErrorMessage()) ==
      dir + "/bad.json: \"camera.view_angle\" must be a number in [1e-08, 179], got \"abc\"");
    // A failure clears what a success loaded.
    WriteText(dir + "/good.json", Scene("sphere.vti"));
    CHECK(scene->LoadFile((dir + "/good.json").c_str()) == 1);
    CHECK(scene->GetVolumeData() != nullptr);
    CHECK(scene->LoadFile((dir + "/bad.json").c_str()) == 0);
    CHECK(scene->GetVolumeData() == nullptr && scene->GetVolumeProperty() == nullptr);
  }
}
// The limits of Rendering/Scene/README.md ("Resource limits") that need the volume, and the
// camera values that used to give the wrong message (a position at 1e300 reported "view_up must
// not be parallel").
void TestLimits(const std::string& dir)
{
  // Camera coordinates within 1e18; view_up any finite non-zero vector (normalized here).
  ExpectError(Scene("sphere.vti", R"("camera": {"position": [1e300, 0, 0]})"), dir,
    "\"camera.position\" must be [x, y, z] (3 numbers in [-1e+18, 1e+18]), got [1e+300,0,0]");
  ExpectError(Scene("sphere.vti", R"("camera": {"focal_point": [0, -1e19, 0]})"), dir,
    "\"camera.focal_point\" must be [x, y, z] (3 numbers in [-1e+18, 1e+18]), got [0,-1e+19,0]");
  ExpectError(Scene("sphere.vti", R"("camera": {"parallel_scale": 1e300})"), dir,
    "\"camera.parallel_scale\" must be a number in [1e-18, 1e+18], got 1e+300");
  ExpectError(Scene("sphere.vti", R"("camera": {"position": [0, -1e-19, 0], "focal_point": [0, 0, 0]})"),
    dir, "\"camera.position\" must be at least 1e-18 away from \"camera.focal_point\" (it is 1e-19 away)");
  ExpectError(Scene("sphere.vti", R"("camera": {"view_angle": 179.5})"), dir,
    "\"camera.view_angle\" must be a number in [1e-08, 179], got 179.5");
  {
    vtkNew<vtkHybridScene> scene;
    CHECK(scene->LoadString(Scene("sphere.vti",
      R"("camera": {"position": [1e17, 0, 0], "focal_point": [0, 0, 0], "view_up": [0, 1e-300, 1e-300]})")
        .c_str(), dir.c_str()) == 1);
    CHECK(Near(scene->GetCameraViewUp()[1], std::sqrt(0.5)) && Near(scene->GetCameraViewUp()[2], std::sqrt(0.5)));
    CHECK(scene->LoadString(Scene("sphere.vti",
      R"("camera": {"position": [0, -100, 0], "view_up": [1e300, 0, 1e300]})").c_str(), dir.c_str()) == 1);
    CHECK(Near(scene->GetCameraViewUp()[0], std::sqrt(0.5)));
    for (const char* angle : { "1e-08", "179" })
    {
      CHECK(scene->LoadString(
        Scene("sphere.vti", std::string(R"("camera": {"view_angle": )") + angle + "}").c_str(),
        dir.c_str()) == 1);
    }
    // The default position for a tiny view angle stays a finite, usable camera.
    double p[3];
    scene->GetCameraPosition(p);
    CHECK(std::isfinite(p[0]) && std::isfinite(p[1]) && std::isfinite(p[2]));
  }
  // A volume placed beyond the camera's range.
  ExpectError(Scene("sphere.vti", R"("volume_matrix": [2e17,0,0,0, 0,1,0,0, 0,0,1,0, 0,0,0,1])"), dir,
    "the volume's world bounds [2e+17, 1.7e+18] x [2, 17] x [3, 33] go beyond the camera's limit of "
    "1e+18 (origin, spacing or \"volume_matrix\" too large)");
  ExpectError(Scene("sphere.vti", R"("volume_matrix": [1e17,0,0,0, 0,1,0,0, 0,0,1,0, 0,0,0,1])"), dir,
    "the default \"camera.position\" [4.75e+17, -1.448888739e+18, 18] goes beyond the camera's "
    "limit of 1e+18 (give \"camera.position\", or a larger \"camera.view_angle\" than 30)");

  // Samples per ray: the sphere's world diagonal is sqrt(7.5^2 + 15^2 + 30^2) = 34.37.
  CHECK(vtkHybridScene::GetMaximumSamplesPerRay() == 16777216.0);
  ExpectError(Scene("sphere.vti", R"("sampling": {"sample_distance": 1e-6})"), dir,
    "\"sampling.sample_distance\" 1e-06 asks for up to 34369317.71 samples per ray across the "
    "volume (its diagonal is 34.36931771); the limit is 16777216 samples per ray: use at least "
    "2.048570973e-06");
  {
    vtkNew<vtkHybridScene> scene;
    CHECK(scene->LoadString(
      Scene("sphere.vti", R"("sampling": {"sample_distance": 2.1e-6})").c_str(), dir.c_str()) == 1);
  }

  // Scene files that are not regular files are refused before they are opened (a FIFO would
  // block this test until its timeout); so is one larger than 16 MiB.
  vtkNew<vtkHybridScene> scene;
  CHECK(::mkfifo((dir + "/fifo.json").c_str(), 0600) == 0);
  CHECK(scene->LoadFile((dir + "/fifo.json").c_str()) == 0);
  CHECK(std::string(scene->GetErrorMessage()) ==
    "the scene is not a regular file: " + dir + "/fifo.json (a FIFO)");
  CHECK(scene->LoadFile("/dev/zero") == 0);
  CHECK(std::string(scene->GetErrorMessage()) ==
    "the scene is not a regular file: /dev/zero (a character device)");
  CHECK(::symlink("/dev/urandom", (dir + "/random.json").c_str()) == 0);
  CHECK(scene->LoadFile((dir + "/random.json").c_str()) == 0);
  CHECK(std::string(scene->GetErrorMessage()) == "the scene is not a regular file: " + dir +
      "/random.json (a link to /dev/urandom, a character device)");
  WriteText(dir + "/big.json", Scene("sphere.vti") + std::string(16 * 1024 * 1024, ' '));
  CHECK(scene->LoadFile((dir + "/big.json").c_str()) == 0);
  CHECK(std::string(scene->GetErrorMessage()) == "the scene file " + dir + "/big.json holds " +
      std::to_string(Scene("sphere.vti").size() + 16 * 1024 * 1024) +
      " bytes, more than the limit of 16777216 (16 MiB)");

  // A huge volume in a scene: the reader's limit, named in the scene's message.
  WriteText(dir + "/huge.nhdr", "NRRD0004\ntype: uchar\ndimension: 3\nsizes: 100000 100000 100000\n"
                                "encoding: raw\ndata file: sphere.raw\n");
  ExpectError(Scene("huge.nhdr"), dir, "huge.nhdr: its 100000 x 100000 x 100000 voxels of 1 byte "
    "need 909.5 TiB, more than the volume size limit of ");
}
} // namespace

int main()
{
  const std::string dir = TestDirectory("TestHybridScene");
  WriteTestVolumes(dir);

  TestDefaults(dir);
  TestEveryKey(dir);
  TestFormats(dir);
  TestErrors(dir);
  TestLimits(dir);

  if (Failures)
  {
    std::cerr << Failures << " check(s) failed\n";
    return EXIT_FAILURE;
  }
  std::cout << "TestHybridScene: all checks passed\n";
  return EXIT_SUCCESS;
}
