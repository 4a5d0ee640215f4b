// libFuzzer target: bytes -> a file of one volume format -> vtkHybridVolumeReader::Read (the
// checks before reading, the information pass, the size limit, then VTK's reader).
//
// Input: byte 0 picks the format (modulo 8: .vti, .mhd, .mha, .nii, .nii.gz, .nrrd, .nhdr,
// .vtk), the rest is the file. The same bytes are also written as "data.raw" beside it, the data
// file that the seed .mhd and .nhdr headers name. The volume size limit is 4 MiB here, so that
// a header may declare anything without the run going out of memory: what the limit lets
// through must read, or fail with one line.

#include "vtkHybridVolumeReader.h"

#include "vtkImageData.h"
#include "vtkNew.h"
#include "vtkObject.h"

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>
#include <unistd.h>

namespace
{
std::string Folder;

void WriteFile(const std::string& path, const uint8_t* data, size_t size)
{
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
}

void Require(bool condition, const char* what, const std::string& detail)
{
  if (!condition)
  {
    std::fprintf(stderr, "hybridvrFuzzVolumeReader: broken promise: %s [%s]\n", what,
      detail.substr(0, 300).c_str());
    std::abort();
  }
}
} // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***)
{
  vtkObject::GlobalWarningDisplayOff();
  // HYBRIDVR_FUZZ_FOLDER: an empty folder to work in under the same relative names on every
  // machine (the paths reach comparisons that steer libFuzzer's mutations, so a run of --runs
  // inputs from --seed stays the same run); else a new temporary folder.
  if (const char* fixed = std::getenv("HYBRIDVR_FUZZ_FOLDER"))
  {
    if (::chdir(fixed) != 0)
    {
      std::perror("hybridvrFuzzVolumeReader: HYBRIDVR_FUZZ_FOLDER");
      std::abort();
    }
    Folder = ".";
    return 0;
  }
  const char* tmp = std::getenv("TMPDIR");
  std::string pattern = std::string(tmp && *tmp ? tmp : "/tmp") + "/hybridvr-fuzz-XXXXXX";
  if (!::mkdtemp(&pattern[0]))
  {
    std::perror("hybridvrFuzzVolumeReader: mkdtemp");
    std::abort();
  }
  Folder = pattern;
  std::atexit([] {
    for (const char* name : { "volume.vti", "volume.mhd", "volume.mha", "volume.nii",
           "volume.nii.gz", "volume.nrrd", "volume.nhdr", "volume.vtk", "data.raw" })
    {
      ::unlink((Folder + "/" + name).c_str());
    }
    ::rmdir(Folder.c_str());
  });
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size)
{
  static const char* const names[8] = { "volume.vti", "volume.mhd", "volume.mha", "volume.nii",
    "volume.nii.gz", "volume.nrrd", "volume.nhdr", "volume.vtk" };
  if (size < 1)
  {
    return 0;
  }
  const std::string path = Folder + "/" + names[data[0] % 8];
  WriteFile(path, data + 1, size - 1);
  WriteFile(Folder + "/data.raw", data + 1, size - 1);

  vtkNew<vtkHybridVolumeReader> reader;
  reader->SetMaximumVolumeBytes(4 << 20);
  reader->SetFileName(path.c_str());
  const int ok = reader->Read();
  const std::string message = reader->GetErrorMessage();
  if (ok)
  {
    Require(message.empty(), "a success has no message", message);
    Require(reader->GetOutput() && reader->GetOutput()->GetNumberOfPoints() > 0,
      "a success has voxels", path);
  }
  else
  {
    Require(!message.empty(), "a failure has a message", path);
    Require(message.find('\n') == std::string::npos, "the message is one line", message);
    Require(reader->GetOutput() == nullptr, "a failure has no image", message);
  }
  ::unlink(path.c_str());
  return 0;
}
