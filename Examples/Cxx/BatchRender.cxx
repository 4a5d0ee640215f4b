// Example: a headless batch. Each volume is read (any format a scene file takes), given a
// transfer-function preset, and rendered from several directions in one window; each image
// goes to OUTDIR with its frame statistics (as metadata, and as a .json beside it).
//
//   BatchRender [--preset ct-bone|ct-soft-tissue|mri|label-map] [--views K] [--size N]
//               [--format png|exr|jpg|...] --output-dir OUTDIR VOLUME...
//
// .exr, .tif, .hdr and .fits keep the renderer's float values (the renderer draws into a float
// target); the other formats are 8-bit.
#include "vtkAutoInit.h"
VTK_MODULE_INIT(vtkRenderingOpenGL2);
VTK_MODULE_INIT(vtkRenderingVolumeOpenGL2);

#include "vtkCamera.h"
#include "vtkHybridFloatCapture.h"
#include "vtkHybridImageFormats.h"
#include "vtkHybridRenderSetup.h"
#include "vtkHybridRenderWindowFactory.h"
#include "vtkHybridScene.h"
#include "vtkHybridTransferFunction.h"
#include "vtkHybridVolumeRayCastMapper.h"
#include "vtkHybridVolumeStatistics.h"
#include "vtkHybridWindowCapture.h"
#include "vtkImageData.h"
#include "vtkNew.h"
#include "vtkOIIOImageWriter.h"
#include "vtkRenderWindow.h"
#include "vtkRenderer.h"
#include "vtkSmartPointer.h"
#include "vtkVolume.h"
#include "vtkVolumeProperty.h"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

namespace
{
struct Options
{
  std::string Preset = "mri";
  std::string Format = "png";
  std::string OutputDir;
  int Views = 4;
  int Size = 256;
  std::vector<std::string> Volumes;
};

int Usage(const std::string& problem)
{
  std::cerr << "BatchRender: " << problem << "\nusage: BatchRender [--preset NAME] [--views K] "
            << "[--size N] [--format EXT] --output-dir OUTDIR VOLUME...\n";
  return 2;
}

// The volume as the mappers see it (every format of a scene file, rescaling applied).
bool Load(vtkHybridScene* scene, const std::string& path)
{
  std::string quoted; // the path as a JSON string
  for (const char c : path)
  {
    quoted += (c == '"' || c == '\\') ? std::string("\\") + c : std::string(1, c);
  }
  const std::string json = "{\"volume\": {\"file\": \"" + quoted + "\"}}";
  if (!scene->LoadString(json.c_str(), nullptr))
  {
    std::cerr << path << ": " << scene->GetErrorMessage() << "\n";
    return false;
  }
  return true;
}

std::string Stem(const std::string& path)
{
  std::string name = path.substr(path.find_last_of('/') + 1);
  for (const char* ext : { ".nii.gz", ".vti", ".mhd", ".mha", ".nii", ".nrrd", ".nhdr", ".vtk" })
  {
    const std::string e(ext);
    if (name.size() > e.size() && name.compare(name.size() - e.size(), e.size(), e) == 0)
    {
      return name.substr(0, name.size() - e.size());
    }
  }
  return name;
}

// One view of the volume: render, read back (float for float formats), write image + stats.
bool RenderView(vtkRenderWindow* window, vtkRenderer* renderer, vtkHybridVolumeRayCastMapper* mapper,
  const std::string& path)
{
  vtkNew<vtkHybridFloatCapture> floatCapture;
  const bool keepsFloat = vtkHybridImageFormats::KeepsFloat(path.c_str());
  if (keepsFloat)
  {
    floatCapture->SetRenderer(renderer); // the renderer draws into float32 from now on
  }
  window->Render();
  vtkSmartPointer<vtkImageData> rgba;
  if (keepsFloat && floatCapture->Capture())
  {
    rgba = floatCapture->GetOutput();
  }
  vtkNew<vtkHybridWindowCapture> windowCapture;
  if (!keepsFloat)
  {
    windowCapture->SetRenderWindow(window);
    windowCapture->ShouldRenderOff();
    if (windowCapture->Capture())
    {
      rgba = windowCapture->GetOutput();
    }
  }
  if (!rgba)
  {
    std::cerr << path << ": cannot read the image back\n";
    return false;
  }
  const std::string stats = mapper->GetFrameStatisticsJSON();
  auto image = vtkSmartPointer<vtkImageData>::Take(
    vtkHybridImageFormats::NewImageForFile(rgba, path.c_str())); // RGB for formats without alpha
  vtkNew<vtkOIIOImageWriter> writer;
  writer->SetInputData(image);
  writer->SetFileName(path.c_str());
  writer->SetAttribute("hybridvr:statistics", stats.c_str());
  if (!writer->Write())
  {
    std::cerr << writer->GetErrorMessage() << "\n";
    return false;
  }
  std::ofstream(path + ".json") << stats << "\n";
  std::cout << "wrote " << path << "\n";
  return true;
}
} // namespace

int main(int argc, char* argv[])
{
  Options options;
  for (int i = 1; i < argc; ++i)
  {
    const std::string arg = argv[i];
    const bool hasValue = i + 1 < argc;
    if (arg == "--preset" && hasValue)
    {
      options.Preset = argv[++i];
    }
    else if (arg == "--format" && hasValue)
    {
      options.Format = argv[++i];
    }
    else if (arg == "--output-dir" && hasValue)
    {
      options.OutputDir = argv[++i];
    }
    else if ((arg == "--views" || arg == "--size") && hasValue)
    {
      (arg == "--views" ? options.Views : options.Size) = std::atoi(argv[++i]);
    }
    else if (!arg.empty() && arg[0] == '-')
    {
      return Usage("unknown option or missing value: " + arg);
    }
    else
    {
      options.Volumes.push_back(arg);
    }
  }
  if (options.OutputDir.empty() || options.Volumes.empty())
  {
    return Usage("give --output-dir and at least one volume");
  }
  if (options.Views < 1 || options.Size < 1 || options.Size > 16384)
  {
    return Usage("--views must be >= 1 and --size in [1, 16384]");
  }
  if (!vtkHybridTransferFunction::IsPresetName(options.Preset.c_str()))
  {
    return Usage(std::string("unknown preset; choose one of ") + vtkHybridTransferFunction::GetPresetNames());
  }
  const std::string probe = options.OutputDir + "/x." + options.Format;
  const std::string formatProblem = vtkHybridImageFormats::CheckImageFileName(probe.c_str());
  if (!formatProblem.empty())
  {
    return Usage(formatProblem);
  }
  std::error_code error;
  std::filesystem::create_directories(options.OutputDir, error);
  if (error)
  {
    std::cerr << "BatchRender: cannot create " << options.OutputDir << ": " << error.message() << "\n";
    return 1;
  }

  // One window and one mapper for the whole batch: shaders are compiled once.
  auto window = vtkSmartPointer<vtkRenderWindow>::Take(
    vtkHybridRenderSetup::NewRenderWindow(nullptr, options.Size, options.Size));
  if (!window)
  {
    std::cerr << vtkHybridRenderWindowFactory::GetLastError() << "\n";
    return 1;
  }
  vtkNew<vtkRenderer> renderer;
  renderer->SetBackgroundAlpha(0.0);
  window->AddRenderer(renderer);
  vtkNew<vtkHybridVolumeRayCastMapper> mapper;
  mapper->SetSlabSteps(32);

  int failures = 0;
  for (const std::string& path : options.Volumes)
  {
    vtkNew<vtkHybridScene> scene;
    vtkNew<vtkHybridVolumeStatistics> statistics;
    vtkNew<vtkHybridTransferFunction> tf;
    if (!Load(scene, path))
    {
      ++failures;
      continue;
    }
    statistics->SetInputData(scene->GetVolumeData());
    if (!statistics->Update() || !tf->SetPreset(options.Preset.c_str(), statistics) ||
      !tf->Apply(scene->GetVolumeProperty()))
    {
      std::cerr << path << ": " << statistics->GetErrorMessage() << tf->GetErrorMessage() << "\n";
      ++failures;
      continue;
    }
    const double* spacing = scene->GetVolumeData()->GetSpacing();
    mapper->SetSampleDistance(0.5 * std::min({ spacing[0], spacing[1], spacing[2] }));
    auto volume = vtkSmartPointer<vtkVolume>::Take(scene->NewVolume(mapper));
    renderer->AddVolume(volume);
    scene->ConfigureRenderer(renderer); // the scene format's default camera, around the volume
    for (int view = 0; view < options.Views; ++view)
    {
      const std::string out = options.OutputDir + "/" + Stem(path) + "_" + std::to_string(view) +
        "." + options.Format;
      failures += RenderView(window, renderer, mapper, out) ? 0 : 1;
      renderer->GetActiveCamera()->Azimuth(360.0 / options.Views);
      renderer->ResetCameraClippingRange();
    }
    renderer->RemoveVolume(volume);
  }
  return failures == 0 ? 0 : 1;
}
