#include "hybridvrBenchmarkImages.h"

#include "hybridvrBenchmarkScene.h"

#include "vtkHybridReferenceIntegrator.h"
#include "vtkHybridScene.h"
#include "vtkOIIOImageWriter.h"

#include "vtkCamera.h"
#include "vtkDataArray.h"
#include "vtkImageData.h"
#include "vtkNew.h"
#include "vtkPointData.h"
#include "vtkVersion.h"
#include "vtkVolumeProperty.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <sstream>
#include <stdexcept>
#include <vector>

#include <dlfcn.h>

namespace hybridvr
{
namespace bench
{
namespace fs = std::filesystem;

namespace
{
// Bump when the reference's model, its settings or the file format change.
const char* const ReferenceCacheVersion = "hybridvr-reference-cache-v2-raw-f32";

bool RenameInto(const std::string& part, const std::string& path)
{
  std::error_code ec;
  fs::rename(part, path, ec);
  return !ec;
}
}

//------------------------------------------------------------------------------
void Hasher::Add(const void* data, size_t n)
{
  const unsigned char* p = static_cast<const unsigned char*>(data);
  for (size_t i = 0; i < n; ++i)
  {
    this->H ^= p[i];
    this->H *= 1099511628211ULL;
  }
}

void Hasher::Add(const std::string& s)
{
  this->Add(s.data(), s.size());
  this->Add("\0", 1);
}

bool Hasher::AddFile(const std::string& path)
{
  std::ifstream in(path, std::ios::binary);
  if (!in)
    return false;
  std::vector<char> buffer(1 << 20);
  while (in)
  {
    in.read(buffer.data(), static_cast<std::streamsize>(buffer.size()));
    this->Add(buffer.data(), static_cast<size_t>(in.gcount()));
  }
  return true;
}

void Hasher::AddFileOrFolder(const std::string& path)
{
  std::error_code ec;
  if (!fs::is_directory(path, ec))
  {
    this->AddFile(path);
    return;
  }
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(path, ec))
    files.push_back(e.path());
  std::sort(files.begin(), files.end());
  for (const auto& f : files)
  {
    this->Add(f.filename().string());
    this->AddFile(f.string());
  }
}

std::string Hasher::Hex() const
{
  std::ostringstream os;
  os << std::hex << std::setw(16) << std::setfill('0') << this->H;
  return os.str();
}

std::string ReadText(const std::string& path)
{
  std::ifstream in(path, std::ios::binary);
  if (!in)
    throw std::runtime_error("cannot read " + path);
  std::ostringstream os;
  os << in.rdbuf();
  return os.str();
}

//------------------------------------------------------------------------------
std::string WriteRawRGBA(vtkImageData* image, const std::string& path)
{
  vtkDataArray* px = image ? image->GetPointData()->GetScalars() : nullptr;
  if (!px || px->GetNumberOfComponents() != 4)
  {
    return "no RGBA image to write to " + path;
  }
  std::vector<float> values(static_cast<size_t>(px->GetNumberOfTuples()) * 4);
  for (vtkIdType i = 0; i < px->GetNumberOfTuples(); ++i)
  {
    for (int c = 0; c < 4; ++c)
    {
      values[static_cast<size_t>(i) * 4 + c] = static_cast<float>(px->GetComponent(i, c));
    }
  }
  const std::string part = path + ".part";
  {
    std::ofstream out(part, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(values.data()),
      static_cast<std::streamsize>(values.size() * sizeof(float)));
    if (!out)
    {
      return "cannot write " + path;
    }
  }
  return RenameInto(part, path) ? std::string() : "cannot write " + path;
}

void WritePreview(vtkImageData* image, const std::string& path, const std::string& label)
{
  vtkNew<vtkOIIOImageWriter> writer;
  writer->SetInputData(image);
  writer->SetFileName(path.c_str());
  writer->SetAttribute("hybridvr:label", label.c_str());
  writer->Write();
}

//------------------------------------------------------------------------------
ReferenceCache::ReferenceCache(vtkHybridScene* scene, vtkVolumeProperty* property,
  const std::string& sceneFile, const std::string& cacheDir, int width, int height,
  double tolerance)
  : Scene(scene)
  , Property(property)
  , SceneFile(sceneFile)
  , Directory(cacheDir)
  , Width(width)
  , Height(height)
  , Tolerance(tolerance)
{
  this->SceneName = fs::path(sceneFile).stem().string();
  std::error_code ec;
  fs::create_directories(cacheDir, ec);
  Hasher hash;
  hash.Add(ReferenceCacheVersion);
  hash.Add(ReadText(sceneFile));
  hash.AddFileOrFolder(scene->GetVolumeFileName());
  std::ostringstream os;
  os.precision(17);
  os << width << "x" << height << " tol=" << tolerance << " vtk=" << vtkVersion::GetVTKVersion();
  hash.Add(os.str());
  // The integrator's own code: a rebuilt reference library invalidates the cache.
  Dl_info info;
  if (dladdr(reinterpret_cast<void*>(&vtkHybridReferenceIntegrator::New), &info) && info.dli_fname)
  {
    hash.AddFile(info.dli_fname);
  }
  this->BaseHash = hash.Hex();
}

std::string ReferenceCache::Ensure(const Pose& pose, bool& cached, std::string* previewDir)
{
  Hasher hash;
  hash.Add(this->BaseHash);
  hash.Add(pose.Key());
  const std::string stem =
    (fs::path(this->Directory) / ("reference-" + this->SceneName + "-" + hash.Hex())).string();
  const std::string file = stem + ".f32";
  std::error_code ec;
  const uintmax_t bytes = static_cast<uintmax_t>(this->Width) * this->Height * 16;
  cached = fs::exists(file, ec) && fs::file_size(file, ec) == bytes;
  if (cached)
  {
    return file;
  }

  vtkNew<vtkCamera> camera;
  this->Scene->ConfigureCamera(camera);
  pose.ApplyTo(camera);
  vtkNew<vtkHybridReferenceIntegrator> integrator;
  integrator->SetInputData(this->Scene->GetVolumeData());
  integrator->SetVolumeProperty(FreshProperty(this->Property));
  integrator->SetVolumeMatrix(this->Scene->GetVolumeMatrix());
  integrator->SetCamera(camera);
  integrator->SetSize(this->Width, this->Height);
  integrator->SetBackground(this->Scene->GetBackground());
  integrator->SetBlendMode(this->Scene->GetBlendMode());
  integrator->SetSampleDistance(this->Scene->GetSampleDistance());
  integrator->SetTolerance(this->Tolerance);
  const auto t0 = std::chrono::steady_clock::now();
  if (!integrator->Render())
  {
    throw std::runtime_error("the reference integrator failed");
  }
  const double ms =
    std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  this->TotalMs += ms;
  const std::string error = WriteRawRGBA(integrator->GetOutput(), file);
  if (!error.empty())
  {
    throw std::runtime_error(error);
  }
  Json meta;
  meta["scene"] = fs::absolute(this->SceneFile).lexically_normal().string();
  meta["width"] = this->Width;
  meta["height"] = this->Height;
  meta["format"] = "float32 RGBA, row 0 = bottom";
  meta["pose"] = pose.ToJson();
  meta["tolerance"] = this->Tolerance;
  meta["reference_ms"] = ms;
  meta["max_estimated_error"] = integrator->GetMaxEstimatedError();
  std::ofstream(stem + ".json") << meta.dump(1) << "\n";
  if (previewDir)
  {
    WritePreview(integrator->GetOutput(),
      (fs::path(*previewDir) / (fs::path(stem).filename().string() + ".png")).string(),
      "reference");
  }
  std::cerr << "[" << this->SceneName << " " << this->Width << "x" << this->Height
            << "] reference: " << std::fixed << std::setprecision(0) << ms
            << " ms, max estimated error " << std::scientific << std::setprecision(2)
            << integrator->GetMaxEstimatedError() << std::defaultfloat << "\n";
  return file;
}
}
}
