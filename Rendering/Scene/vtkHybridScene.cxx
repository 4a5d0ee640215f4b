#include "vtkHybridScene.h"

#include "vtkCamera.h"
#include "vtkCellData.h"
#include "vtkColorTransferFunction.h"
#include "vtkDataArray.h"
#include "vtkDoubleArray.h"
#include "vtkFixedPointVolumeRayCastMapper.h"
#include "vtkFloatArray.h"
#include "vtkHybridOutputWindow.h"
#include "vtkHybridRenderSetup.h"
#include "vtkHybridSceneFiles.h"
#include "vtkHybridSceneParser.h"
#include "vtkHybridSceneStrings.h"
#include "vtkHybridVolumeRayCastMapper.h"
#include "vtkHybridVolumeReader.h"
#include "vtkImageData.h"
#include "vtkMath.h"
#include "vtkMatrix3x3.h"
#include "vtkMatrix4x4.h"
#include "vtkNew.h"
#include "vtkObjectFactory.h"
#include "vtkPiecewiseFunction.h"
#include "vtkPointData.h"
#include "vtkRenderer.h"
#include "vtkVolume.h"
#include "vtkVolumeMapper.h"
#include "vtkVolumeProperty.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <new>
#include <sstream>
#include <stdexcept>

vtkStandardNewMacro(vtkHybridScene);

namespace
{
namespace fs = std::filesystem;
using vtkHybridSceneStrings::Number;
using vtkHybridSceneStrings::Quote;

// Everything that goes wrong while loading ends in one of these; Load() puts the scene's name
// in front.
struct SceneError : public std::runtime_error
{
  using std::runtime_error::runtime_error;
};

[[noreturn]] void Fail(const std::string& message)
{
  throw SceneError(message);
}

// The largest scene file read (a scene is a few hundred bytes; this only bounds what a wrong
// path costs).
constexpr long long MaximumSceneBytes = 16LL * 1024 * 1024;

std::string ReadTextFile(const std::string& path)
{
  // stat() alone decides: a FIFO would block the first read, a device would read without end.
  std::string kind;
  switch (vtkHybridSceneFiles::Classify(path, kind))
  {
    case vtkHybridSceneFiles::Kind::Missing:
      Fail("scene file not found: " + path);
    case vtkHybridSceneFiles::Kind::Folder:
      Fail("the scene is a folder, not a file: " + path);
    case vtkHybridSceneFiles::Kind::Other:
      Fail("the scene is not a regular file: " + path + " (" + kind + ")");
    case vtkHybridSceneFiles::Kind::Regular:
      break;
  }
  if (vtkHybridSceneFiles::Size(path) > MaximumSceneBytes)
  {
    Fail("the scene file " + path + " holds " + std::to_string(vtkHybridSceneFiles::Size(path)) +
      " bytes, more than the limit of " + std::to_string(MaximumSceneBytes) + " (16 MiB)");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in)
  {
    Fail("cannot read scene file " + path + ": " + std::strerror(errno));
  }
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad())
  {
    Fail("cannot read scene file " + path + ": " + std::strerror(errno));
  }
  return text.str();
}

// "volume.file" relative to the scene's folder, absolute and normalized.
fs::path ResolveVolumePath(const std::string& file, const std::string& baseDir)
{
  fs::path path(file);
  if (path.is_relative())
  {
    path = fs::path(baseDir) / path;
  }
  std::error_code ec;
  return fs::absolute(path, ec).lexically_normal();
}

// The array to render; throws with the reason.
vtkDataArray* ChooseArray(vtkImageData* image, const vtkHybridSceneDescription& spec,
  const std::string& path, std::string& arrayName)
{
  vtkPointData* pd = image->GetPointData();
  vtkDataArray* array = nullptr;
  if (spec.HasArray)
  {
    array = pd->GetArray(spec.Array.c_str());
    if (!array)
    {
      if (pd->GetAbstractArray(spec.Array.c_str()))
      {
        Fail("volume array " + Quote(spec.Array) + " in " + path + " is not numeric");
      }
      std::string names;
      for (int i = 0; i < pd->GetNumberOfArrays(); ++i)
      {
        const char* n = pd->GetArrayName(i);
        names += (i ? ", " : "") + Quote(n ? n : "");
      }
      Fail("volume array " + Quote(spec.Array) + " not found in " + path + " (point arrays: " +
        (names.empty() ? std::string("none") : names) + ")");
    }
  }
  else
  {
    array = pd->GetScalars();
    for (int i = 0; !array && i < pd->GetNumberOfArrays(); ++i)
    {
      array = pd->GetArray(i);
    }
    if (!array)
    {
      if (image->GetCellData()->GetNumberOfArrays() > 0)
      {
        Fail("cannot read volume " + path +
          ": it has only cell data arrays (cell scalars are not supported yet)");
      }
      Fail("cannot read volume " + path + ": it has no point data array");
    }
  }
  arrayName = array->GetName() ? array->GetName() : "";
  if (array->GetNumberOfComponents() != 1)
  {
    Fail("multi-component volumes are not supported yet (array " + Quote(arrayName) + " of " +
      path + " has " + std::to_string(array->GetNumberOfComponents()) + " components)");
  }
  if (array->GetNumberOfTuples() != image->GetNumberOfPoints())
  {
    Fail("cannot read volume " + path + ": array " + Quote(arrayName) + " has " +
      std::to_string(array->GetNumberOfTuples()) + " values for " +
      std::to_string(image->GetNumberOfPoints()) + " voxels");
  }
  return array;
}

// v * slope + intercept, as float (double when the input is double).
vtkSmartPointer<vtkDataArray> Rescale(vtkDataArray* in, double slope, double intercept)
{
  vtkSmartPointer<vtkDataArray> out;
  if (in->GetDataType() == VTK_DOUBLE)
  {
    out = vtkSmartPointer<vtkDoubleArray>::New();
  }
  else
  {
    out = vtkSmartPointer<vtkFloatArray>::New();
  }
  out->SetName(in->GetName());
  out->SetNumberOfComponents(1);
  const vtkIdType n = in->GetNumberOfTuples();
  out->SetNumberOfTuples(n);
  for (vtkIdType i = 0; i < n; ++i)
  {
    out->SetComponent(i, 0, in->GetComponent(i, 0) * slope + intercept);
  }
  return out;
}

// The scene's volume: the read image's geometry with an identity direction and the one array,
// rescaled, as its active scalars.
vtkSmartPointer<vtkImageData> MakeVolumeData(vtkImageData* image, vtkDataArray* chosen,
  double slope, double intercept, const std::string& path)
{
  double spacing[3];
  image->GetSpacing(spacing);
  for (int i = 0; i < 3; ++i)
  {
    if (!std::isfinite(spacing[i]) || spacing[i] <= 0.0)
    {
      Fail("cannot read volume " + path + ": its spacing (" + Number(spacing[0]) + ", " +
        Number(spacing[1]) + ", " + Number(spacing[2]) + ") must be positive");
    }
  }
  double origin[3];
  image->GetOrigin(origin);
  if (!std::isfinite(origin[0]) || !std::isfinite(origin[1]) || !std::isfinite(origin[2]))
  {
    Fail("cannot read volume " + path + ": its origin is not finite");
  }
  auto data = vtkSmartPointer<vtkImageData>::New();
  data->SetExtent(image->GetExtent());
  data->SetOrigin(origin);
  data->SetSpacing(spacing);
  vtkSmartPointer<vtkDataArray> scalars = chosen;
  if (slope != 1.0 || intercept != 0.0)
  {
    scalars = Rescale(chosen, slope, intercept);
  }
  data->GetPointData()->SetScalars(scalars);
  return data;
}

// World placement: volume_matrix * (the file's direction about the origin); nullptr = identity.
vtkSmartPointer<vtkMatrix4x4> MakeVolumeMatrix(
  const vtkHybridSceneDescription& spec, vtkImageData* image)
{
  vtkSmartPointer<vtkMatrix4x4> matrix;
  if (spec.HasMatrix)
  {
    matrix = vtkSmartPointer<vtkMatrix4x4>::New();
    matrix->DeepCopy(spec.Matrix);
  }
  vtkMatrix3x3* direction = image->GetDirectionMatrix();
  if (direction && !direction->IsIdentity())
  {
    double origin[3];
    image->GetOrigin(origin);
    auto placed = vtkSmartPointer<vtkMatrix4x4>::New(); // [D | o - D o]
    for (int r = 0; r < 3; ++r)
    {
      double t = origin[r];
      for (int c = 0; c < 3; ++c)
      {
        placed->SetElement(r, c, direction->GetElement(r, c));
        t -= direction->GetElement(r, c) * origin[c];
      }
      placed->SetElement(r, 3, t);
    }
    if (matrix)
    {
      vtkMatrix4x4::Multiply4x4(matrix, placed, placed);
    }
    matrix = placed;
  }
  return matrix;
}

// Transfer functions (given, or ramps over the data's range), shading and interpolation.
vtkSmartPointer<vtkVolumeProperty> MakeProperty(
  const vtkHybridSceneDescription& spec, vtkDataArray* scalars)
{
  double range[2];
  scalars->GetRange(range, 0);
  if (!std::isfinite(range[0]) || !std::isfinite(range[1]) || range[0] > range[1])
  {
    range[0] = 0.0;
    range[1] = 1.0;
  }
  if (range[1] <= range[0])
  {
    range[1] = range[0] + 1.0;
  }
  vtkNew<vtkColorTransferFunction> color;
  if (spec.HasColor)
  {
    for (const auto& p : spec.Color)
    {
      color->AddRGBPoint(p[0], p[1], p[2], p[3]);
    }
  }
  else
  {
    color->AddRGBPoint(range[0], 0.0, 0.0, 0.0);
    color->AddRGBPoint(range[1], 1.0, 1.0, 1.0);
  }
  vtkNew<vtkPiecewiseFunction> opacity;
  if (spec.HasOpacity)
  {
    for (const auto& p : spec.Opacity)
    {
      opacity->AddPoint(p[0], p[1]);
    }
  }
  else
  {
    opacity->AddPoint(range[0], 0.0);
    opacity->AddPoint(range[1], 1.0);
  }
  auto property = vtkSmartPointer<vtkVolumeProperty>::New();
  property->SetColor(color);
  property->SetScalarOpacity(opacity);
  if (spec.HasGradientOpacity)
  {
    vtkNew<vtkPiecewiseFunction> gradient;
    for (const auto& p : spec.GradientOpacity)
    {
      gradient->AddPoint(p[0], p[1]);
    }
    property->SetGradientOpacity(gradient);
  }
  property->SetScalarOpacityUnitDistance(spec.UnitDistance);
  property->SetInterpolationType(spec.Interpolation);
  property->SetShade(spec.Shade ? 1 : 0);
  property->SetAmbient(spec.Ambient);
  property->SetDiffuse(spec.Diffuse);
  property->SetSpecular(spec.Specular);
  property->SetSpecularPower(spec.SpecularPower);
  property->SetIndependentComponents(1);
  return property;
}

// `v` scaled to length 1, computed without overflow or underflow (divided by its largest
// component first); false when it is 0 or not finite.
bool UnitVector(const double v[3], double unit[3])
{
  const double largest = std::max({ std::fabs(v[0]), std::fabs(v[1]), std::fabs(v[2]) });
  if (!(largest > 0.0) || !std::isfinite(largest))
  {
    return false;
  }
  for (int i = 0; i < 3; ++i)
  {
    unit[i] = v[i] / largest;
  }
  const double norm = vtkMath::Norm(unit);
  for (int i = 0; i < 3; ++i)
  {
    unit[i] /= norm;
  }
  return true;
}

// Camera lengths stay within the parser's bound (1e18: a squared distance stays finite in
// float32): what is derived from the volume must too.
constexpr double CameraLengthLimit = 1e18;

bool WithinCameraLimit(const double v[3])
{
  for (int i = 0; i < 3; ++i)
  {
    if (!(std::fabs(v[i]) <= CameraLengthLimit))
    {
      return false;
    }
  }
  return true;
}

std::string Vector(const double v[3])
{
  return "[" + Number(v[0]) + ", " + Number(v[1]) + ", " + Number(v[2]) + "]";
}

// A ray through the volume is at most its world diagonal long: sample_distance must not ask for
// more samples on it than the mappers take (vtkHybridScene::GetMaximumSamplesPerRay()).
void CheckSamplesPerRay(double sampleDistance, const double bounds[6])
{
  const double dx = bounds[1] - bounds[0], dy = bounds[3] - bounds[2], dz = bounds[5] - bounds[4];
  const double diagonal = std::sqrt(dx * dx + dy * dy + dz * dz);
  const double limit = vtkHybridScene::GetMaximumSamplesPerRay();
  if (std::isfinite(diagonal) && diagonal / sampleDistance > limit)
  {
    Fail("\"sampling.sample_distance\" " + Number(sampleDistance) + " asks for up to " +
      Number(diagonal / sampleDistance) + " samples per ray across the volume (its diagonal is " +
      Number(diagonal) + "); the limit is " + Number(limit) + " samples per ray: use at least " +
      Number(diagonal / limit));
  }
}

// The camera with its defaults resolved against the volume's world bounds
// (vtkRenderer::ResetCamera's distance and parallel scale).
struct ResolvedCamera
{
  double Position[3];
  double FocalPoint[3];
  double ViewUp[3];
  double ParallelScale;
};

ResolvedCamera ResolveCamera(const vtkHybridSceneDescription& spec, const double bounds[6])
{
  ResolvedCamera camera;
  for (int i = 0; i < 6; ++i)
  {
    if (!(std::fabs(bounds[i]) <= CameraLengthLimit))
    {
      Fail("the volume's world bounds [" + Number(bounds[0]) + ", " + Number(bounds[1]) + "] x [" +
        Number(bounds[2]) + ", " + Number(bounds[3]) + "] x [" + Number(bounds[4]) + ", " +
        Number(bounds[5]) + "] go beyond the camera's limit of 1e+18 (origin, spacing or "
        "\"volume_matrix\" too large)");
    }
  }
  const double center[3] = { 0.5 * (bounds[0] + bounds[1]), 0.5 * (bounds[2] + bounds[3]),
    0.5 * (bounds[4] + bounds[5]) };
  double radius = 0.0;
  for (int i = 0; i < 3; ++i)
  {
    radius += (bounds[2 * i + 1] - bounds[2 * i]) * (bounds[2 * i + 1] - bounds[2 * i]);
  }
  radius = radius > 0.0 ? 0.5 * std::sqrt(radius) : 0.5;
  const double* focal = spec.HasFocalPoint ? spec.FocalPoint : center;
  std::copy(focal, focal + 3, camera.FocalPoint);
  camera.ParallelScale = spec.ParallelScale;
  if (spec.HasPosition)
  {
    std::copy(spec.Position, spec.Position + 3, camera.Position);
  }
  else
  {
    double toCamera[3] = { 0.0, -1.0, 0.0 };
    double upUnit[3];
    UnitVector(spec.ViewUp, upUnit);
    if (std::fabs(vtkMath::Dot(upUnit, toCamera)) > 0.999)
    {
      toCamera[1] = 0.0;
      toCamera[2] = 1.0;
    }
    double angle = vtkMath::RadiansFromDegrees(spec.ViewAngle);
    const double aspect = static_cast<double>(spec.Width) / spec.Height;
    double fitScale = radius;
    if (aspect < 1.0)
    {
      angle = 2.0 * std::atan(std::tan(0.5 * angle) * aspect);
      fitScale /= aspect;
    }
    const double distance = radius / std::sin(0.5 * angle);
    for (int i = 0; i < 3; ++i)
    {
      camera.Position[i] = camera.FocalPoint[i] + distance * toCamera[i];
    }
    if (!WithinCameraLimit(camera.Position))
    {
      Fail("the default \"camera.position\" " + Vector(camera.Position) +
        " goes beyond the camera's limit of 1e+18 (give \"camera.position\", or a larger "
        "\"camera.view_angle\" than " + Number(spec.ViewAngle) + ")");
    }
    if (!spec.HasParallelScale)
    {
      camera.ParallelScale = std::min(std::max(fitScale, 1.0 / CameraLengthLimit), CameraLengthLimit);
    }
  }
  // The view direction: position and focal point are within 1e18, so their difference is
  // finite; it must not be 0 (nor vanish in the camera's own arithmetic).
  const double difference[3] = { camera.FocalPoint[0] - camera.Position[0],
    camera.FocalPoint[1] - camera.Position[1], camera.FocalPoint[2] - camera.Position[2] };
  double view[3];
  const double distance = std::sqrt(vtkMath::Dot(difference, difference));
  if (!UnitVector(difference, view))
  {
    Fail("\"camera.position\" must differ from \"camera.focal_point\" (both are " +
      Vector(camera.FocalPoint) + ")");
  }
  if (!(distance >= 1.0 / CameraLengthLimit))
  {
    Fail("\"camera.position\" must be at least 1e-18 away from \"camera.focal_point\" (it is " +
      Number(distance) + " away)");
  }
  double upUnit[3];
  UnitVector(spec.ViewUp, upUnit); // the parser refused a view_up of 0
  std::copy(upUnit, upUnit + 3, camera.ViewUp);
  double side[3];
  vtkMath::Cross(view, upUnit, side);
  if (vtkMath::Norm(side) < 1e-6)
  {
    Fail("\"camera.view_up\" must not be parallel to the view direction (view_up " +
      Vector(spec.ViewUp) + ", focal_point - position " + Vector(difference) + ")");
  }
  return camera;
}
} // namespace

//------------------------------------------------------------------------------
vtkHybridScene::vtkHybridScene()
{
  this->Clear();
}

//------------------------------------------------------------------------------
vtkHybridScene::~vtkHybridScene() = default;

//------------------------------------------------------------------------------
void vtkHybridScene::Clear()
{
  const vtkHybridSceneDescription defaults;
  this->VolumeFileName.clear();
  this->ArrayName.clear();
  this->VolumeData = nullptr;
  this->VolumeProperty = nullptr;
  this->VolumeMatrix = nullptr;
  this->BlendMode = defaults.BlendMode;
  this->ImageWidth = defaults.Width;
  this->ImageHeight = defaults.Height;
  std::copy(defaults.Background, defaults.Background + 3, this->Background);
  this->SampleDistance = defaults.SampleDistance;
  this->SlabSteps = defaults.SlabSteps;
  this->Jitter = defaults.Jitter;
  this->ImageSampleDistance = defaults.ImageSampleDistance;
  std::fill(this->CameraPosition, this->CameraPosition + 3, 0.0);
  this->CameraPosition[1] = -1.0;
  std::fill(this->CameraFocalPoint, this->CameraFocalPoint + 3, 0.0);
  std::copy(defaults.ViewUp, defaults.ViewUp + 3, this->CameraViewUp);
  this->CameraViewAngle = defaults.ViewAngle;
  this->CameraParallelProjection = defaults.Parallel;
  this->CameraParallelScale = defaults.ParallelScale;
}

//------------------------------------------------------------------------------
int vtkHybridScene::LoadFile(const char* path)
{
  this->Clear();
  this->ErrorMessage.clear();
  this->SceneName = (path && *path) ? path : "scene";
  if (!path || !*path)
  {
    this->ErrorMessage = "no scene file given";
    this->Modified();
    return 0;
  }
  std::string text;
  try
  {
    text = ReadTextFile(path);
  }
  catch (const SceneError& e)
  {
    this->ErrorMessage = OneLine(e.what());
    this->Modified();
    return 0;
  }
  std::error_code ec;
  fs::path base = fs::absolute(fs::path(path), ec).parent_path();
  return this->Load(text, base.string());
}

//------------------------------------------------------------------------------
int vtkHybridScene::LoadString(const char* json, const char* baseDir)
{
  this->Clear();
  this->ErrorMessage.clear();
  this->SceneName = "scene";
  std::error_code ec;
  const std::string base =
    (baseDir && *baseDir) ? std::string(baseDir) : fs::current_path(ec).string();
  return this->Load(json ? json : "", base);
}

//------------------------------------------------------------------------------
int vtkHybridScene::Load(const std::string& text, const std::string& baseDir)
{
  std::string step = "parsing the scene"; // what an out-of-memory message names
  try
  {
    // 1. The scene file's text: checked, defaults applied.
    vtkNew<vtkHybridSceneParser> parser;
    if (!parser->Parse(text))
    {
      Fail(parser->GetErrorMessage());
    }
    const vtkHybridSceneDescription& spec = parser->GetDescription();

    // 2. The volume file, read by the reader of its format.
    const fs::path volumeFile = ResolveVolumePath(spec.VolumeFile, baseDir);
    std::string volumePath = volumeFile.string();
    if (volumePath.size() > 1 && volumePath.back() == '/')
    {
      volumePath.pop_back();
    }
    step = "reading the volume " + volumePath;
    vtkNew<vtkHybridVolumeReader> reader;
    reader->SetFileName(volumeFile.string().c_str());
    if (!reader->Read())
    {
      Fail(reader->GetErrorMessage());
    }
    vtkImageData* image = reader->GetOutput();

    // 3. The scene's objects.
    step = "preparing the volume " + volumePath + " (" +
      vtkHybridSceneFiles::Bytes(static_cast<double>(image->GetActualMemorySize()) * 1024.0) +
      " read)";
    std::string arrayName;
    vtkDataArray* chosen = ChooseArray(image, spec, volumePath, arrayName);
    vtkSmartPointer<vtkImageData> data = MakeVolumeData(
      image, chosen, reader->GetRescaleSlope(), reader->GetRescaleIntercept(), volumePath);
    vtkSmartPointer<vtkMatrix4x4> matrix = MakeVolumeMatrix(spec, image);
    vtkSmartPointer<vtkVolumeProperty> property =
      MakeProperty(spec, data->GetPointData()->GetScalars());

    this->VolumeFileName = volumePath;
    this->ArrayName = arrayName;
    this->VolumeData = data;
    this->VolumeProperty = property;
    this->VolumeMatrix = matrix;
    this->BlendMode = spec.BlendMode;
    this->ImageWidth = spec.Width;
    this->ImageHeight = spec.Height;
    std::copy(spec.Background, spec.Background + 3, this->Background);
    this->SampleDistance = spec.SampleDistance;
    this->SlabSteps = spec.SlabSteps;
    this->Jitter = spec.Jitter;
    this->ImageSampleDistance = spec.ImageSampleDistance;

    // 4. The camera, its defaults resolved against the volume's world bounds.
    double bounds[6];
    this->GetWorldBounds(bounds);
    const ResolvedCamera camera = ResolveCamera(spec, bounds);
    CheckSamplesPerRay(spec.SampleDistance, bounds);
    std::copy(camera.Position, camera.Position + 3, this->CameraPosition);
    std::copy(camera.FocalPoint, camera.FocalPoint + 3, this->CameraFocalPoint);
    std::copy(camera.ViewUp, camera.ViewUp + 3, this->CameraViewUp);
    this->CameraViewAngle = spec.ViewAngle;
    this->CameraParallelProjection = spec.Parallel;
    this->CameraParallelScale = camera.ParallelScale;
  }
  catch (const std::bad_alloc&)
  {
    this->Clear();
    this->ErrorMessage = OneLine(this->SceneName + ": out of memory while " + step);
    this->Modified();
    return 0;
  }
  catch (const std::exception& e) // SceneError
  {
    this->Clear();
    this->ErrorMessage = OneLine(this->SceneName + ": " + e.what());
    this->Modified();
    return 0;
  }
  this->ErrorMessage.clear();
  this->Modified();
  return 1;
}

//------------------------------------------------------------------------------
double vtkHybridScene::GetMaximumSamplesPerRay()
{
  return 16777216.0; // 2^24: vtkHybridVolumeRayCastMapper's MaximumSamplesPerRay
}

//------------------------------------------------------------------------------
vtkImageData* vtkHybridScene::GetVolumeData()
{
  return this->VolumeData;
}

//------------------------------------------------------------------------------
vtkVolumeProperty* vtkHybridScene::GetVolumeProperty()
{
  return this->VolumeProperty;
}

//------------------------------------------------------------------------------
vtkMatrix4x4* vtkHybridScene::GetVolumeMatrix()
{
  return this->VolumeMatrix;
}

//------------------------------------------------------------------------------
const char* vtkHybridScene::GetBlendModeName(int blendMode)
{
  return vtkHybridSceneParser::GetBlendModeName(blendMode);
}

//------------------------------------------------------------------------------
const char* vtkHybridScene::GetBlendModeName()
{
  return vtkHybridScene::GetBlendModeName(this->BlendMode);
}

//------------------------------------------------------------------------------
void vtkHybridScene::GetWorldBounds(double bounds[6])
{
  if (!this->VolumeData)
  {
    bounds[0] = bounds[2] = bounds[4] = 0.0;
    bounds[1] = bounds[3] = bounds[5] = 0.0;
    return;
  }
  double local[6];
  this->VolumeData->GetBounds(local);
  if (!this->VolumeMatrix)
  {
    std::copy(local, local + 6, bounds);
    return;
  }
  for (int i = 0; i < 3; ++i)
  {
    bounds[2 * i] = VTK_DOUBLE_MAX;
    bounds[2 * i + 1] = -VTK_DOUBLE_MAX;
  }
  for (int corner = 0; corner < 8; ++corner)
  {
    const double p[4] = { local[(corner & 1) ? 1 : 0], local[(corner & 2) ? 3 : 2],
      local[(corner & 4) ? 5 : 4], 1.0 };
    double q[4];
    this->VolumeMatrix->MultiplyPoint(p, q);
    for (int i = 0; i < 3; ++i)
    {
      bounds[2 * i] = std::min(bounds[2 * i], q[i]);
      bounds[2 * i + 1] = std::max(bounds[2 * i + 1], q[i]);
    }
  }
}

//------------------------------------------------------------------------------
void vtkHybridScene::ConfigureCamera(vtkCamera* camera)
{
  if (!camera)
  {
    return;
  }
  camera->SetPosition(this->CameraPosition);
  camera->SetFocalPoint(this->CameraFocalPoint);
  camera->SetViewUp(this->CameraViewUp);
  camera->OrthogonalizeViewUp();
  camera->SetViewAngle(this->CameraViewAngle);
  camera->SetParallelProjection(this->CameraParallelProjection ? 1 : 0);
  camera->SetParallelScale(this->CameraParallelScale);

  // Clipping range that holds the volume: the depths of its world-box corners along the view
  // direction, a little room on both sides, near at least 1/1000 of far (a 24-bit depth
  // buffer's tolerance in vtkRenderer).
  double bounds[6];
  this->GetWorldBounds(bounds);
  double view[3] = { this->CameraFocalPoint[0] - this->CameraPosition[0],
    this->CameraFocalPoint[1] - this->CameraPosition[1],
    this->CameraFocalPoint[2] - this->CameraPosition[2] };
  vtkMath::Normalize(view);
  double nearest = VTK_DOUBLE_MAX;
  double farthest = -VTK_DOUBLE_MAX;
  for (int corner = 0; corner < 8; ++corner)
  {
    const double p[3] = { bounds[(corner & 1) ? 1 : 0], bounds[(corner & 2) ? 3 : 2],
      bounds[(corner & 4) ? 5 : 4] };
    const double depth = (p[0] - this->CameraPosition[0]) * view[0] +
      (p[1] - this->CameraPosition[1]) * view[1] + (p[2] - this->CameraPosition[2]) * view[2];
    nearest = std::min(nearest, depth);
    farthest = std::max(farthest, depth);
  }
  if (!(farthest > 0.0))
  {
    // The volume is behind the camera: any valid range shows nothing.
    farthest = 1.0;
    nearest = 0.5;
  }
  const double room = 0.01 * (farthest - std::max(nearest, 0.0)) + 1e-6 * farthest;
  nearest = std::max(nearest, 0.0) - room;
  farthest = farthest + room;
  nearest = std::max(nearest, 0.001 * farthest);
  camera->SetClippingRange(nearest, farthest);
}

//------------------------------------------------------------------------------
void vtkHybridScene::ConfigureRenderer(vtkRenderer* renderer)
{
  if (!renderer)
  {
    return;
  }
  renderer->SetBackground(this->Background);
  renderer->SetBackgroundAlpha(0.0);
  this->ConfigureCamera(renderer->GetActiveCamera());
}

//------------------------------------------------------------------------------
void vtkHybridScene::ConfigureMapper(vtkVolumeMapper* mapper)
{
  if (!mapper)
  {
    return;
  }
  if (this->VolumeData)
  {
    mapper->SetInputData(this->VolumeData);
  }
  mapper->SetBlendMode(this->BlendMode);
  if (!vtkHybridVolumeRayCastMapper::SafeDownCast(mapper))
  {
    vtkHybridRenderSetup::ConfigureSampling(
      mapper, this->SampleDistance, this->SlabSteps, this->Jitter);
    vtkHybridRenderSetup::ConfigureImageSampling(mapper, this->ImageSampleDistance);
  }
}

//------------------------------------------------------------------------------
bool vtkHybridScene::SupportsBlendMode(vtkVolumeMapper* mapper)
{
  if (vtkFixedPointVolumeRayCastMapper::SafeDownCast(mapper))
  {
    return this->BlendMode != vtkVolumeMapper::AVERAGE_INTENSITY_BLEND;
  }
  return mapper != nullptr;
}

//------------------------------------------------------------------------------
vtkVolume* vtkHybridScene::NewVolume(vtkVolumeMapper* mapper)
{
  vtkVolume* volume = vtkVolume::New();
  if (mapper)
  {
    this->ConfigureMapper(mapper);
    volume->SetMapper(mapper);
  }
  if (this->VolumeProperty)
  {
    volume->SetProperty(this->VolumeProperty);
  }
  if (this->VolumeMatrix)
  {
    volume->SetUserMatrix(this->VolumeMatrix);
  }
  return volume;
}

//------------------------------------------------------------------------------
std::string vtkHybridScene::OneLine(std::string text)
{
  return vtkHybridOutputWindow::OneLine(std::move(text));
}

//------------------------------------------------------------------------------
std::string vtkHybridScene::CleanVTKMessage(const std::string& raw)
{
  return vtkHybridOutputWindow::CleanVTKMessage(raw);
}

//------------------------------------------------------------------------------
void vtkHybridScene::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  auto vector3 = [&os](const char* name, const double* v) {
    os << name << ": " << v[0] << " " << v[1] << " " << v[2] << "\n";
  };
  os << indent << "SceneName: " << this->SceneName << "\n";
  os << indent << "ErrorMessage: " << this->ErrorMessage << "\n";
  os << indent << "VolumeFileName: " << this->VolumeFileName << "\n";
  os << indent << "ArrayName: " << this->ArrayName << "\n";
  os << indent << "VolumeData: " << this->VolumeData.Get() << "\n";
  os << indent << "VolumeProperty: " << this->VolumeProperty.Get() << "\n";
  os << indent << "VolumeMatrix: ";
  if (this->VolumeMatrix)
  {
    for (int i = 0; i < 16; ++i)
    {
      os << (i ? " " : "") << this->VolumeMatrix->GetData()[i];
    }
    os << "\n";
  }
  else
  {
    os << "(none)\n";
  }
  os << indent << "BlendMode: " << this->GetBlendModeName() << "\n";
  os << indent << "ImageWidth: " << this->ImageWidth << "\n";
  os << indent << "ImageHeight: " << this->ImageHeight << "\n";
  os << indent;
  vector3("Background", this->Background);
  os << indent << "SampleDistance: " << this->SampleDistance << "\n";
  os << indent << "SlabSteps: " << this->SlabSteps << "\n";
  os << indent << "Jitter: " << (this->Jitter ? "true" : "false") << "\n";
  os << indent << "ImageSampleDistance: " << this->ImageSampleDistance << "\n";
  os << indent;
  vector3("CameraPosition", this->CameraPosition);
  os << indent;
  vector3("CameraFocalPoint", this->CameraFocalPoint);
  os << indent;
  vector3("CameraViewUp", this->CameraViewUp);
  os << indent << "CameraViewAngle: " << this->CameraViewAngle << "\n";
  os << indent << "CameraParallelProjection: "
     << (this->CameraParallelProjection ? "true" : "false") << "\n";
  os << indent << "CameraParallelScale: " << this->CameraParallelScale << "\n";
}
