// TestHybridVolumeReader: the format dispatch of vtkHybridVolumeReader: each format read by its
// reader (the same sphere in each), the rescaling of NIfTI and DICOM, an unknown extension, a
// missing file, a broken file of each format, and a reader that throws; the volume size limit
// (headers that declare 10^15 voxels in each format, refused before any allocation); paths that
// are not regular files (devices, FIFOs, links to them, in DICOM folders and as data files),
// refused without being opened; and every input the fuzzer (Testing/Fuzz) found crashing,
// leaking or hanging VTK's readers.

#include "vtkHybridVolumeReader.h"
#include "hybridSceneTestData.h"

#include "vtkBitArray.h"
#include "vtkCellData.h"
#include "vtkDataArray.h"
#include "vtkDoubleArray.h"
#include "vtkFieldData.h"
#include "vtkFloatArray.h"
#include "vtkIdTypeArray.h"
#include "vtkImageData.h"
#include "vtkIntArray.h"
#include "vtkLookupTable.h"
#include "vtkMatrix3x3.h"
#include "vtkNIFTIImageWriter.h"
#include "vtkNew.h"
#include "vtkPointData.h"
#include "vtkStringArray.h"
#include "vtkStructuredPointsWriter.h"
#include "vtkUnsignedCharArray.h"

#include <cstdint>
#include <cstring>
#include <string>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>
#include <utility>
#include <vector>

namespace
{
// Read `name` from `dir`: expect success with that format and the sphere's geometry.
void ExpectSphere(const std::string& dir, const std::string& name, const std::string& format,
  const double origin[3])
{
  vtkNew<vtkHybridVolumeReader> reader;
  reader->SetFileName((dir + "/" + name).c_str());
  if (!reader->Read())
  {
    std::cerr << name << ": expected success, got: " << reader->GetErrorMessage() << "\n";
    ++Failures;
    return;
  }
  vtkImageData* image = reader->GetOutput();
  CHECK(image != nullptr);
  CHECK(std::string(reader->GetErrorMessage()).empty());
  if (std::string(reader->GetFormatName()) != format)
  {
    std::cerr << name << ": format " << reader->GetFormatName() << ", expected " << format << "\n";
    ++Failures;
  }
  int dims[3];
  image->GetDimensions(dims);
  double spacing[3];
  image->GetSpacing(spacing);
  double range[2] = { 0, 0 };
  if (vtkDataArray* scalars = image->GetPointData()->GetScalars())
  {
    scalars->GetRange(range);
  }
  const bool good = dims[0] == 16 && dims[1] == 16 && dims[2] == 16 && Near(spacing[0], 0.5) &&
    Near(spacing[1], 1.0) && Near(spacing[2], 2.0) && Near(range[0], 0.0, 1e-6) &&
    Near(range[1], 1.0 - std::sqrt(0.75) / 8.0, 1e-5) && Near(image->GetOrigin()[0], origin[0]) &&
    Near(image->GetOrigin()[2], origin[2]);
  if (!good)
  {
    std::cerr << name << ": wrong volume: dims " << dims[0] << " " << dims[1] << " " << dims[2]
              << " spacing " << spacing[0] << " " << spacing[1] << " " << spacing[2] << " range "
              << range[0] << " " << range[1] << " origin " << image->GetOrigin()[0] << "\n";
    ++Failures;
  }
  CHECK(reader->GetRescaleSlope() == 1.0 && reader->GetRescaleIntercept() == 0.0);
}

// Read `path`: expect failure with exactly `expected` (or a message starting with it).
void ExpectError(const std::string& path, const std::string& expected, bool prefixOnly = false)
{
  vtkNew<vtkHybridVolumeReader> reader;
  reader->SetFileName(path.empty() ? nullptr : path.c_str());
  const int ok = reader->Read();
  const std::string message = reader->GetErrorMessage();
  const bool matches = prefixOnly ? message.rfind(expected, 0) == 0 : message == expected;
  if (ok || !matches || message.find('\n') != std::string::npos || reader->GetOutput())
  {
    std::cerr << "expected error [" << expected << "]" << (prefixOnly ? " (prefix)" : "")
              << " for " << path << "\n  got ok=" << ok << " [" << message << "]\n";
    ++Failures;
  }
}

void TestFormats(const std::string& dir)
{
  const double vtkOrigin[3] = { 1.0, 2.0, 3.0 };
  const double zero[3] = { 0.0, 0.0, 0.0 }; // NIfTI: matrices ignored; NRRD: no "space origin"
  ExpectSphere(dir, "sphere.vti", "VTK XML image data", vtkOrigin);
  ExpectSphere(dir, "SPHERE_UPPER.VTI", "VTK XML image data", vtkOrigin);
  ExpectSphere(dir, "sphere.mhd", "MetaImage", vtkOrigin);
  ExpectSphere(dir, "sphere.mha", "MetaImage", vtkOrigin);
  ExpectSphere(dir, "sphere.nii", "NIfTI", zero);
  ExpectSphere(dir, "sphere.nii.gz", "NIfTI", zero);
  ExpectSphere(dir, "sphere.nrrd", "NRRD", zero);
  ExpectSphere(dir, "sphere.nhdr", "NRRD", zero);
  ExpectSphere(dir, "sphere.vtk", "legacy VTK structured points", vtkOrigin);

  // A DICOM series folder (with or without a trailing '/').
  for (const std::string name : { "dicom", "dicom/" })
  {
    vtkNew<vtkHybridVolumeReader> reader;
    reader->SetFileName((dir + "/" + name).c_str());
    CHECK(reader->Read() == 1);
    CHECK(std::string(reader->GetFormatName()) == "DICOM series");
    if (vtkImageData* image = reader->GetOutput())
    {
      int dims[3];
      image->GetDimensions(dims);
      CHECK(dims[0] == 8 && dims[1] == 8 && dims[2] == 3);
      CHECK(Near(image->GetSpacing()[0], 1.5));
      CHECK(reader->GetRescaleSlope() == 1.0 && reader->GetRescaleIntercept() == 0.0);
    }
  }

  // Several arrays and a direction matrix come through as the file has them.
  {
    vtkNew<vtkHybridVolumeReader> reader;
    reader->SetFileName((dir + "/two_arrays.vti").c_str());
    CHECK(reader->Read() == 1 && reader->GetOutput()->GetPointData()->GetNumberOfArrays() == 2);
    reader->SetFileName((dir + "/direction.vti").c_str());
    CHECK(reader->Read() == 1 && !reader->GetOutput()->GetDirectionMatrix()->IsIdentity());
  }
}

void TestRescale(const std::string& dir)
{
  {
    vtkNew<vtkNIFTIImageWriter> w;
    w->SetInputData(MakeSphere());
    w->SetFileName((dir + "/rescaled.nii").c_str());
    w->SetRescaleSlope(2.0);
    w->SetRescaleIntercept(10.0);
    w->Write();
  }
  WriteDICOMSeries(dir + "/dicom_rescaled", 2, 0.5, -100.0);
  vtkNew<vtkHybridVolumeReader> reader;
  reader->SetFileName((dir + "/rescaled.nii").c_str());
  CHECK(reader->Read() == 1);
  CHECK(reader->GetRescaleSlope() == 2.0 && reader->GetRescaleIntercept() == 10.0);
  reader->SetFileName((dir + "/dicom_rescaled").c_str());
  CHECK(reader->Read() == 1);
  CHECK(Near(reader->GetRescaleSlope(), 0.5) && Near(reader->GetRescaleIntercept(), -100.0));
  // A failed read forgets what the last one found.
  reader->SetFileName((dir + "/missing.nii").c_str());
  CHECK(reader->Read() == 0);
  CHECK(reader->GetOutput() == nullptr && reader->GetRescaleSlope() == 1.0 &&
    reader->GetRescaleIntercept() == 0.0 && std::string(reader->GetFormatName()).empty());
}

void TestErrors(const std::string& dir)
{
  const std::string cannot = "cannot read volume " + dir;
  ExpectError("", "no volume file given");
  ExpectError(dir + "/missing.vti", "volume file not found: " + dir + "/missing.vti");
  ExpectError(dir + "/missing_folder/", "volume file not found: " + dir + "/missing_folder");
  ExpectError(dir + "/sphere.raw", "unsupported volume format: " + dir +
      "/sphere.raw (supported: .vti, .mhd, .mha, .nii, .nii.gz, .nrrd, .nhdr, .vtk, or a folder "
      "of DICOM files)");
  ExpectError(dir + "/garbage.vti", cannot + "/garbage.vti: not a VTK XML image data file");
  ExpectError(dir + "/truncated.vti", cannot + "/truncated.vti: ", true);
  ExpectError(dir + "/garbage.mha", cannot + "/garbage.mha: not a MetaImage file");
  ExpectError(dir + "/corrupt_raw.mhd", cannot + "/corrupt_raw.mhd: ", true);
  ExpectError(dir + "/garbage.nii", cannot + "/garbage.nii: not a NIfTI file");
  ExpectError(dir + "/garbage.nii.gz", cannot + "/garbage.nii.gz: not a NIfTI file");
  ExpectError(dir + "/garbage.nrrd", cannot + "/garbage.nrrd: not a NRRD file");
  ExpectError(dir + "/garbage.vtk", cannot + "/garbage.vtk: ", true);
  ExpectError(dir + "/polydata.vtk", cannot + "/polydata.vtk: ", true);
  ExpectError(dir + "/empty_dir",
    cannot + "/empty_dir: the folder holds no files (a folder volume must be one DICOM series)");
  ExpectError(dir + "/not_dicom", cannot + "/not_dicom: not a readable DICOM series (", true);

}

// A NIfTI-1 header (352 bytes: the header and its extension flag) with these dimensions and
// data type, little endian unless `bigEndian`, followed by `data`.
std::string NIfTIHeader(const int16_t dims[8], int16_t datatype, int16_t bitpix, bool bigEndian,
  const std::string& data = std::string())
{
  std::string h(352, '\0');
  auto put = [&](size_t at, const void* value, size_t n) {
    const unsigned char* b = static_cast<const unsigned char*>(value);
    for (size_t i = 0; i < n; ++i)
    {
      h[at + i] = static_cast<char>(b[bigEndian ? n - 1 - i : i]);
    }
  };
  const int32_t size = 348;
  put(0, &size, 4);
  for (int i = 0; i < 8; ++i)
  {
    put(40 + 2 * i, &dims[i], 2);
  }
  put(70, &datatype, 2);
  put(72, &bitpix, 2);
  for (int i = 0; i < 8; ++i)
  {
    const float one = 1.0f;
    put(76 + 4 * i, &one, 4);
  }
  const float offset = 352.0f;
  put(108, &offset, 4);
  std::memcpy(&h[344], "n+1", 4);
  return h + data;
}

// Headers that declare 10^15 voxels, in every format: refused from the header, before any reader
// allocates (a 6-line .nhdr like this one corrupted the heap in vtkNrrdReader); and the limit
// itself, exactly.
void TestSizeLimit(const std::string& dir)
{
  const std::string cannot = "cannot read volume " + dir;
  const std::string limit = ", more than the volume size limit of ";
  WriteText(dir + "/huge.raw", "x");
  WriteText(dir + "/huge.mhd", "ObjectType = Image\nNDims = 3\nDimSize = 100000 100000 100000\n"
                               "ElementType = MET_UCHAR\nElementDataFile = huge.raw\n");
  ExpectError(dir + "/huge.mhd",
    cannot + "/huge.mhd: its 100000 x 100000 x 100000 voxels of 1 byte need 909.5 TiB" + limit, true);
  WriteText(dir + "/huge.nhdr", "NRRD0004\ntype: uchar\ndimension: 3\nsizes: 100000 100000 100000\n"
                                "encoding: raw\ndata file: huge.raw\n");
  ExpectError(dir + "/huge.nhdr",
    cannot + "/huge.nhdr: its 100000 x 100000 x 100000 voxels of 1 byte need 909.5 TiB" + limit, true);
  WriteText(dir + "/huge.vti",
    "<?xml version=\"1.0\"?>\n<VTKFile type=\"ImageData\" version=\"1.0\" "
    "byte_order=\"LittleEndian\"><ImageData WholeExtent=\"0 99999 0 99999 0 99999\" "
    "Origin=\"0 0 0\" Spacing=\"1 1 1\"><Piece Extent=\"0 99999 0 99999 0 99999\"><PointData "
    "Scalars=\"d\"><DataArray type=\"Float32\" Name=\"d\" format=\"ascii\">0</DataArray>"
    "</PointData></Piece></ImageData></VTKFile>\n");
  ExpectError(dir + "/huge.vti",
    cannot + "/huge.vti: its 100000 x 100000 x 100000 voxels of 4 bytes need 3638.0 TiB" + limit,
    true);
  WriteText(dir + "/huge.vtk", "# vtk DataFile Version 3.0\nhuge\nASCII\nDATASET STRUCTURED_POINTS\n"
                               "DIMENSIONS 100000 100000 100000\nSPACING 1 1 1\nORIGIN 0 0 0\n"
                               "POINT_DATA 1000000000000000\nSCALARS d float\nLOOKUP_TABLE default\n0\n");
  ExpectError(dir + "/huge.vtk", cannot + "/huge.vtk: its ", true);
  const int16_t hugeDims[8] = { 3, 30000, 30000, 30000, 1, 1, 1, 1 };
  WriteText(dir + "/huge.nii", NIfTIHeader(hugeDims, 4, 16, false, "xx"));
  ExpectError(dir + "/huge.nii",
    cannot + "/huge.nii: its 30000 x 30000 x 30000 voxels of 2 bytes need 49.1 TiB" + limit, true);

  // The limit: 16^3 floats are 16384 bytes.
  vtkNew<vtkHybridVolumeReader> reader;
  CHECK(reader->GetMaximumVolumeBytes() == vtkHybridVolumeReader::GetDefaultMaximumVolumeBytes());
  const double memory = static_cast<double>(::sysconf(_SC_PHYS_PAGES)) * ::sysconf(_SC_PAGE_SIZE);
  CHECK(vtkHybridVolumeReader::GetDefaultMaximumVolumeBytes() > 0 &&
    vtkHybridVolumeReader::GetDefaultMaximumVolumeBytes() <= 0.5 * memory + 1);
  reader->SetFileName((dir + "/sphere.vti").c_str());
  reader->SetMaximumVolumeBytes(16384);
  CHECK(reader->Read() == 1);
  reader->SetMaximumVolumeBytes(16383);
  CHECK(reader->Read() == 0 && reader->GetOutput() == nullptr);
  const std::string message = reader->GetErrorMessage();
  if (message != cannot + "/sphere.vti: its 16 x 16 x 16 voxels of 4 bytes need 16.0 KiB, more "
                 "than the volume size limit of 16.0 KiB (MaximumVolumeBytes)")
  {
    std::cerr << "limit message: " << message << "\n";
    ++Failures;
  }
}

// Under an address-space limit (setrlimit), the default volume limit is half of it, and an
// allocation that fails all the same is named with the file. Run in a child process, which may
// lose its memory; skipped under AddressSanitizer, which reserves terabytes of address space.
#if defined(__has_feature)
#if __has_feature(address_sanitizer)
#define HYBRIDVR_TEST_UNDER_ASAN 1
#endif
#endif
#if defined(__SANITIZE_ADDRESS__)
#define HYBRIDVR_TEST_UNDER_ASAN 1
#endif

void TestMemoryLimit(const std::string& dir)
{
#if defined(HYBRIDVR_TEST_UNDER_ASAN)
  (void)dir;
  std::cout << "TestMemoryLimit: not run under AddressSanitizer\n";
#else
  // 1 GiB of floats: 512 x 512 x 1024 voxels, declared by a 7-line header.
  WriteText(dir + "/gib.raw", "x");
  WriteText(dir + "/gib.nhdr", "NRRD0004\ntype: float\ndimension: 3\nsizes: 512 512 1024\n"
                               "encoding: raw\nendian: little\ndata file: gib.raw\n");
  const pid_t child = ::fork();
  if (child == 0)
  {
    struct rlimit limit;
    limit.rlim_cur = limit.rlim_max = 768LL << 20; // 768 MiB of address space
    ::setrlimit(RLIMIT_AS, &limit);
    int failures = 0;
    vtkNew<vtkHybridVolumeReader> reader;
    reader->SetFileName((dir + "/gib.nhdr").c_str());
    const std::string cannot = "cannot read volume " + dir + "/gib.nhdr: ";
    failures += reader->GetMaximumVolumeBytes() == (384LL << 20) ? 0 : 1;
    failures += reader->Read() == 0 ? 0 : 1;
    const std::string refused = reader->GetErrorMessage();
    failures += refused == cannot + "its 512 x 512 x 1024 voxels of 4 bytes need 1.0 GiB, more "
                                    "than the volume size limit of 384.0 MiB (half of this "
                                    "process's memory limit)" ? 0 : 1;
    // With the limit lifted, the allocation is tried before VTK's reader tries it (a failed one
    // there is a double free): the message names the file and the reason.
    reader->SetMaximumVolumeBytes(VTK_TYPE_INT64_MAX);
    failures += reader->Read() == 0 ? 0 : 1;
    const std::string failed = reader->GetErrorMessage();
    failures += failed == cannot + "not enough memory to read it: its arrays need 1.0 GiB" ? 0 : 1;
    if (failures)
    {
      std::cerr << "memory limit: " << refused << "\n  then: " << failed << "\n";
    }
    std::_Exit(failures ? 1 : 0);
  }
  int status = 0;
  CHECK(child > 0 && ::waitpid(child, &status, 0) == child);
  CHECK(WIFEXITED(status) && WEXITSTATUS(status) == 0);
#endif
}

// Devices, FIFOs and links to them, as the volume, in a DICOM folder, as a data file: refused
// from stat() alone. A FIFO that was opened would block this test until its timeout.
void TestNonRegularFiles(const std::string& dir)
{
  const std::string cannot = "cannot read volume " + dir;
  CHECK(::mkfifo((dir + "/fifo.nrrd").c_str(), 0600) == 0);
  ExpectError(dir + "/fifo.nrrd", cannot + "/fifo.nrrd: not a regular file (a FIFO)");
  CHECK(::symlink("/dev/zero", (dir + "/zero.nrrd").c_str()) == 0);
  ExpectError(dir + "/zero.nrrd",
    cannot + "/zero.nrrd: not a regular file (a link to /dev/zero, a character device)");
  CHECK(::symlink("/dev/urandom", (dir + "/random.mhd").c_str()) == 0);
  ExpectError(dir + "/random.mhd",
    cannot + "/random.mhd: not a regular file (a link to /dev/urandom, a character device)");
  ExpectError("/dev/zero", "cannot read volume /dev/zero: not a regular file (a character device)");
  CHECK(::symlink((dir + "/fifo.nrrd").c_str(), (dir + "/to_fifo.vti").c_str()) == 0);
  ExpectError(dir + "/to_fifo.vti", cannot + "/to_fifo.vti: not a regular file (a link to " + dir +
      "/fifo.nrrd, a FIFO)");

  // A DICOM folder: vtkDICOMImageReader opens every file in it.
  WriteDICOMSeries(dir + "/dicom_fifo", 2);
  CHECK(::mkfifo((dir + "/dicom_fifo/slice.fifo").c_str(), 0600) == 0);
  ExpectError(dir + "/dicom_fifo",
    cannot + "/dicom_fifo: the folder holds slice.fifo, which is not a regular file (a FIFO)");

  // Data files of detached headers.
  WriteText(dir + "/fifo_data.nhdr",
    "NRRD0004\ntype: uchar\ndimension: 3\nsizes: 2 2 2\nencoding: raw\ndata file: fifo.nrrd\n\n");
  ExpectError(dir + "/fifo_data.nhdr", cannot + "/fifo_data.nhdr: its data file " + dir +
      "/fifo.nrrd is not a regular file (a FIFO)");
  WriteText(dir + "/zero_data.mhd", "ObjectType = Image\nNDims = 3\nDimSize = 2 2 2\n"
                                    "ElementType = MET_UCHAR\nElementDataFile = /dev/zero\n");
  ExpectError(dir + "/zero_data.mhd",
    cannot + "/zero_data.mhd: its data file /dev/zero is not a regular file (a character device)");
  WriteText(dir + "/folder_data.nhdr",
    "NRRD0004\ntype: uchar\ndimension: 3\nsizes: 2 2 2\nencoding: raw\ndata file: empty_dir\n\n");
  ExpectError(dir + "/folder_data.nhdr",
    cannot + "/folder_data.nhdr: its data file " + dir + "/empty_dir is a folder, not a file");
}

// Each input that crashed or hung vtkNrrdReader, vtkNIFTIImageReader or
// vtkStructuredPointsReader under the fuzzer (their seeds are in Testing/Fuzz/corpus/volume),
// and the hazards of the same code paths found by reading them.
void TestFuzzerFindings(const std::string& dir)
{
  const std::string cannot = "cannot read volume " + dir;
  const std::string nrrd = "NRRD0004\ntype: uchar\n";
  // vtkNrrdReader read through a null stream: a missing file of a pattern, no "sizes", "sizes"
  // before "dimension".
  WriteText(dir + "/pattern.nhdr",
    nrrd + "dimension: 3\nsizes: 2 2 2\nencoding: raw\ndata file: slice%02d.raw 1 2 1\n\n");
  ExpectError(dir + "/pattern.nhdr",
    cannot + "/pattern.nhdr: its data file " + dir + "/slice01.raw does not exist");
  WriteText(dir + "/missing_data.nhdr",
    nrrd + "dimension: 3\nsizes: 2 2 2\nencoding: raw\ndata file: missing.raw\n\n");
  ExpectError(dir + "/missing_data.nhdr",
    cannot + "/missing_data.nhdr: its data file " + dir + "/missing.raw does not exist");
  WriteText(dir + "/no_sizes.nrrd", "NRRDspacings: 0.5 1 2\nencoding: raw\nendian: little\n\nxxxx");
  ExpectError(dir + "/no_sizes.nrrd", cannot + "/no_sizes.nrrd: its NRRD header has no \"sizes\" field");
  WriteText(dir + "/no_dimension.nrrd", nrrd + "sizes: 3 2 2\nencoding: raw\n\nxxxxxxxxxxxx");
  ExpectError(dir + "/no_dimension.nrrd",
    cannot + "/no_dimension.nrrd: its NRRD header gives \"sizes\" before \"dimension\"");
  WriteText(dir + "/bad_dimension.nrrd", nrrd + "dimension: -1\nsizes: 2\n\nxx");
  ExpectError(dir + "/bad_dimension.nrrd", cannot +
      "/bad_dimension.nrrd: its NRRD header's \"dimension\" must be an integer in [1, 16], got \"-1\"");
  WriteText(dir + "/few_sizes.nrrd", nrrd + "dimension: 3\nsizes: 2 2\n\nxxxx");
  ExpectError(dir + "/few_sizes.nrrd", cannot + "/few_sizes.nrrd: its NRRD header's \"sizes\" must be 3 "
      "integers in [1, 2147483647] (\"dimension\" is 3)");
  // vtkNrrdReader read through a null stream: an image of one axis once it took a first axis of
  // at most 9 as the components (the suite's fuzz run found "sizes: 2 22"), or of one axis.
  WriteText(dir + "/one_axis_left.nrrd", nrrd + "dimension: 2\nsizes: 2 22\nencoding: raw\n\n" +
      std::string(44, 'x'));
  ExpectError(dir + "/one_axis_left.nrrd", cannot + "/one_axis_left.nrrd: its NRRD image has too "
      "few axes for VTK's reader: sizes \"2 22\" leave fewer than 2 image axes (2 or 3 are needed; "
      "the first axis, at most 9 long or without spacing, is read as the components)");
  WriteText(dir + "/one_axis.nrrd", nrrd + "dimension: 1\nsizes: 22\nencoding: raw\n\n" +
      std::string(22, 'x'));
  ExpectError(dir + "/one_axis.nrrd", cannot + "/one_axis.nrrd: its NRRD image has too few axes "
      "for VTK's reader: sizes \"22\" leave fewer than 2 image axes (2 or 3 are needed)");
  WriteText(dir + "/spacing_none.nrrd", nrrd + "dimension: 2\nsizes: 12 22\n"
      "space directions: none (1,0)\nencoding: raw\n\n" + std::string(264, 'x'));
  ExpectError(dir + "/spacing_none.nrrd", cannot + "/spacing_none.nrrd: its NRRD image has too few "
      "axes for VTK's reader", true);
  // vtkNrrdReader read through a null stream: several data files (each taken as a slice) for an
  // image of 2 axes (found by the fuzzer: corpus/volume/crash-nrrd-two-files-2d-image.nhdr, "data
  // file" given twice with "sizes: 3 2 1"; a LIST of two for a 30 x 20 image crashed the same way).
  WriteText(dir + "/slice.raw", std::string(600, 'x'));
  WriteText(dir + "/two_files.nhdr", nrrd + "dimension: 3\nsizes: 3 2 1\nencoding: raw\n"
                                    "data file: slice.raw\ndata file: slice.raw\n");
  ExpectError(dir + "/two_files.nhdr", cannot + "/two_files.nhdr: its NRRD header names 2 data "
      "files for an image of 2 axes (sizes \"3 2 1\", the first axis read as the components): VTK's "
      "reader takes several files only as the slices of an image of 3 axes");
  WriteText(dir + "/list_2d.nhdr", nrrd + "dimension: 2\nsizes: 30 20\nencoding: raw\n"
                                  "data file: LIST\nslice.raw\nslice.raw\n");
  ExpectError(dir + "/list_2d.nhdr", cannot + "/list_2d.nhdr: its NRRD header names 2 data files "
      "for an image of 2 axes (sizes \"30 20\"): VTK's reader takes several files only as the "
      "slices of an image of 3 axes");
  // vtkNrrdReader looped forever: a header whose last line has no newline (a NUL ends it too).
  WriteText(dir + "/no_newline.nhdr", nrrd + "dimension: 3\nsizes: 2 2 2\nencoding: raw\nendd in");
  ExpectError(dir + "/no_newline.nhdr",
    cannot + "/no_newline.nhdr: its NRRD header does not end with a newline");
  WriteText(dir + "/nul.nrrd", nrrd + "dimension: 3\nsizes: 3 2 1\nendi" + std::string(1, '\0') +
      "an: little\n\nxxxxxx");
  ExpectError(dir + "/nul.nrrd", cannot + "/nul.nrrd: its NRRD header holds a NUL byte (at byte 51)");
  // vtkNrrdReader read word 0 of an empty "data file", ran snprintf on the pattern, looped on a
  // step of 0.
  WriteText(dir + "/empty_data.nhdr", nrrd + "dimension: 3\nsizes: 2 2 2\ndata file: \n\n");
  ExpectError(dir + "/empty_data.nhdr",
    cannot + "/empty_data.nhdr: its NRRD header's \"data file\" is empty");
  WriteText(dir + "/format.nhdr", nrrd + "dimension: 3\nsizes: 2 2 2\ndata file: %s%n%s 1 2 1\n\n");
  ExpectError(dir + "/format.nhdr", cannot + "/format.nhdr: its NRRD data file pattern \"%s%n%s 1 2 "
      "1\" is not supported (one %d of width < 10, integers min max step, step >= 1, at most 4096 "
      "files)");
  WriteText(dir + "/step0.nhdr", nrrd + "dimension: 3\nsizes: 2 2 2\ndata file: s%d.raw 1 2 0\n\n");
  ExpectError(dir + "/step0.nhdr", cannot + "/step0.nhdr: its NRRD data file pattern ", true);
  WriteText(dir + "/format.mhd", "ObjectType = Image\nNDims = 3\nDimSize = 2 2 2\n"
                                 "ElementType = MET_UCHAR\nElementDataFile = %s%s%s 1 2 1\n");
  ExpectError(dir + "/format.mhd", cannot + "/format.mhd: its data file pattern ", true);

  // MetaIO read NDims (and NDims^2) values per field: an NDims of 10^50 never ended.
  WriteText(dir + "/ndims.mha", "ObjectType = Image\nNDims = " + std::string(50, '9') + " 3\n"
                                "DimSize = 2 2 2\nElementType = MET_UCHAR\nElementDataFile = LOCAL\nxxxxxxxx");
  ExpectError(dir + "/ndims.mha", cannot + "/ndims.mha: its MetaImage header's NDims must be an "
      "integer in [1, 10], got \"" + std::string(40, '9') + "\"");
  WriteText(dir + "/dimsize.mha", "ObjectType = Image\nNDims = 3\nDimSize = 2 2\n"
                                  "ElementType = MET_UCHAR\nElementDataFile = LOCAL\nxxxxxxxx");
  ExpectError(dir + "/dimsize.mha", cannot + "/dimsize.mha: its MetaImage header's DimSize must "
      "follow NDims with NDims integers in [1, 2147483647], got \"2 2\"");
  WriteText(dir + "/channels.mha", "ObjectType = Image\nNDims = 3\nDimSize = 2 2 2\n"
    "ElementNumberOfChannels = 100000000\nElementType = MET_UCHAR\nElementDataFile = LOCAL\nxx");
  ExpectError(dir + "/channels.mha", cannot + "/channels.mha: its MetaImage header's "
      "ElementNumberOfChannels must be an integer in [1, 1024], got \"100000000\"");

  // MetaIO allocates CompressedDataSize bytes (found by reading it, next to the fuzzer's finds).
  WriteText(dir + "/compressed.mha", "ObjectType = Image\nNDims = 3\nDimSize = 2 2 2\n"
    "CompressedData = True\nCompressedDataSize = 1000000000000\nElementType = MET_UCHAR\n"
    "ElementDataFile = LOCAL\nxxxxxxxx");
  ExpectError(dir + "/compressed.mha", cannot + "/compressed.mha: its MetaImage header's "
      "CompressedDataSize (1000000000000 bytes) is more than its files hold (", true);

  // MetaIO copied a field name of 300 characters into 255 bytes.
  WriteText(dir + "/name.mha", "ObjectType = Image\nNDims = 3\n" + std::string(300, 'N') +
      " = 1\nDimSize = 2 2 2\nElementType = MET_UCHAR\nElementDataFile = LOCAL\nxxxxxxxx");
  ExpectError(dir + "/name.mha", cannot + "/name.mha: its MetaImage header has a field name of "
      "301 characters (MetaIO takes at most 254)");

  // vtkXMLDataParser allocates what an array's binary header says: 2^32 compressed blocks
  // (16 GiB of block sizes), a 4 GiB block, a 4 GiB compressed block, a 4 GiB raw array.
  auto vti = [&](const std::string& name, const std::string& compressor, const std::string& data) {
    WriteText(dir + "/" + name,
      "<?xml version=\"1.0\"?>\n<VTKFile type=\"ImageData\" version=\"0.1\" "
      "byte_order=\"LittleEndian\" header_type=\"UInt32\"" + compressor + ">\n<ImageData "
      "WholeExtent=\"0 2 0 1 0 1\" Origin=\"0 0 0\" Spacing=\"1 1 1\">\n<Piece Extent=\"0 2 0 1 0 "
      "1\">\n<PointData Scalars=\"d\">\n<DataArray type=\"UInt8\" Name=\"d\" format=\"binary\">\n" +
      data + "\n</DataArray>\n</PointData>\n</Piece>\n</ImageData>\n</VTKFile>\n");
  };
  const std::string zlib = " compressor=\"vtkZLibDataCompressor\"";
  const std::string payload = "eJxjENGwCUip6Fmw5cQdABZkBSk=";
  vti("blocks.vti", zlib, "/////wCAAAAMAAAAFAAAAA==" + payload);
  ExpectError(dir + "/blocks.vti", cannot + "/blocks.vti: its array \"d\" has a binary header of "
      "4294967295 compressed blocks, more than the file's bytes");
  vti("block.vti", zlib, "AQAAAP//////////FAAAAA==" + payload);
  ExpectError(dir + "/block.vti", cannot + "/block.vti: its array \"d\" has a binary header of "
      "4.0 GiB uncompressed, more than its extent declares (12 bytes)");
  vti("compressed.vti", zlib, "AQAAAACAAAAMAAAA8P///w==" + payload);
  ExpectError(dir + "/compressed.vti", cannot + "/compressed.vti: its array \"d\" has a binary "
      "header with a compressed block of 4.0 GiB, more than the file's ", true);
  vti("raw.vti", "", "8P///w==AAAA");
  ExpectError(dir + "/raw.vti", cannot + "/raw.vti: its array \"d\" has a binary header of 4.0 GiB, "
      "more than the file holds or its extent declares");
  vti("good.vti", zlib, "AQAAAACAAAAMAAAAFAAAAA==" + payload); // the seed's own header reads
  {
    vtkNew<vtkHybridVolumeReader> reader;
    reader->SetFileName((dir + "/good.vti").c_str());
    CHECK(reader->Read() == 1);
  }

  // vtkXMLStructuredDataReader leaked two array iterators and the arrays they held (about 1 KB)
  // when it read a piece narrower than the extent a slice at a time and a slice did not read
  // (found by the fuzzer: corpus/volume/leak-xml-piece-array-short.vti, a piece of 3 x 3 x 2
  // points in a WholeExtent of 3 x 2 x 2 with 12 bytes for its 18). An array shorter than its
  // piece is refused, in each format. (Corrupt compressed data of the right size, which no
  // header tells, still leak inside VTK: leak-xml-pieces-corrupt-zlib.vti, suppressed in
  // Testing/Fuzz/lsan.supp; here only refused.)
  auto pieces = [&](const std::string& name, const std::string& wholeExtent,
                  const std::vector<std::pair<std::string, std::string>>& extentsAndArrays,
                  const std::string& compressor = " compressor=\"vtkZLibDataCompressor\"") {
    std::string text = "<?xml version=\"1.0\"?>\n<VTKFile type=\"ImageData\" version=\"0.1\" "
      "byte_order=\"LittleEndian\" header_type=\"UInt32\"" + compressor + ">\n<ImageData "
      "WholeExtent=\"" + wholeExtent + "\" Origin=\"0 0 0\" Spacing=\"1 1 1\">\n";
    for (const auto& piece : extentsAndArrays)
    {
      text += "<Piece Extent=\"" + piece.first + "\">\n<PointData Scalars=\"d\">\n" + piece.second +
        "\n</PointData>\n</Piece>\n";
    }
    WriteText(dir + "/" + name, text + "</ImageData>\n</VTKFile>\n");
  };
  auto array = [](const std::string& format, const std::string& data) {
    return "<DataArray type=\"UInt8\" Name=\"d\" format=\"" + format + "\">\n" + data +
      "\n</DataArray>";
  };
  pieces("piece_short.vti", "0 2 0 1 0 1",
    { { "0 2 0 2 0 1", array("binary", "AQAAAACAAAAMAAAAFAAAAA==" + payload) } });
  ExpectError(dir + "/piece_short.vti", cannot + "/piece_short.vti: its array \"d\" holds 12 "
      "bytes, fewer than the 18 its piece's extent needs");
  pieces("piece_short_raw.vti", "0 2 0 1 0 1",
    { { "0 2 0 1 0 1", array("binary", "BgAAAA==AAAAAAAAAA==") } }, "");
  ExpectError(dir + "/piece_short_raw.vti", cannot + "/piece_short_raw.vti: its array \"d\" holds "
      "6 bytes, fewer than the 12 its piece's extent needs");
  pieces("piece_short_ascii.vti", "0 2 0 1 0 1",
    { { "0 2 0 1 0 1", array("ascii", "1 2 3\n4 5") } });
  ExpectError(dir + "/piece_short_ascii.vti", cannot + "/piece_short_ascii.vti: its array \"d\" "
      "holds 5 values, fewer than the 12 its piece's extent needs");
  // Two pieces split along y (each narrower than the extent) read, value by value.
  const std::string lower = array("binary", "AQAAAACAAAAMAAAAFAAAAA==eJxjYGRiZmHl5OLm4eUDAAFpAFU=");
  const std::string upper = array("binary", "AQAAAACAAAAMAAAAFAAAAA==eJxjZmFlY+fg4eXjFxAEAAJTAHk=");
  pieces("two_pieces.vti", "0 2 0 2 0 1", { { "0 2 0 1 0 1", lower }, { "0 2 1 2 0 1", upper } });
  {
    vtkNew<vtkHybridVolumeReader> reader;
    reader->SetFileName((dir + "/two_pieces.vti").c_str());
    CHECK(reader->Read() == 1);
    if (vtkImageData* image = reader->GetOutput())
    {
      int dims[3];
      image->GetDimensions(dims);
      CHECK(dims[0] == 3 && dims[1] == 3 && dims[2] == 2);
      for (int z = 0; z < 2; ++z)
        for (int y = 0; y < 3; ++y)
          for (int x = 0; x < 3; ++x)
          {
            CHECK(image->GetScalarComponentAsDouble(x, y, z, 0) == x + 3 * y + 9 * z);
          }
    }
  }
  // The lower piece's zlib stream corrupt, its sizes right: refused while VTK reads.
  pieces("two_pieces_corrupt.vti", "0 2 0 2 0 1",
    { { "0 2 0 1 0 1", array("binary", "AQAAAACAAAAMAAAAFAAAAA==eJxjYJtiM2Hl5OLm4eUDAAFpAFU=") },
      { "0 2 1 2 0 1", upper } });
  {
    vtkNew<vtkHybridVolumeReader> reader;
    reader->SetFileName((dir + "/two_pieces_corrupt.vti").c_str());
    CHECK(reader->Read() == 0);
    const std::string message = reader->GetErrorMessage();
    CHECK(message.rfind(cannot + "/two_pieces_corrupt.vti: ", 0) == 0);
  }

  // Two inputs the fuzzer reported as slow units (23 s and 55 s) are refused in milliseconds:
  // the fuzzer had been stopped (SIGSTOP, while benchmarks ran) during them. Kept as seeds
  // (corpus/volume/slow-paused-*.nrrd); this one has no NRRD magic, the other gives "sizes"
  // before "dimension" (no_dimension.nrrd above).
  WriteText(dir + "/no_magic.nrrd", "N" + std::string(65, '\xb2') + std::string(122, '\xff') +
      std::string(38, '\xb2') + "RRD0\xc9" "coding: raw\n\n" + std::string(4, '\0') + "\xea" +
      std::string(4, '\0'));
  ExpectError(dir + "/no_magic.nrrd", cannot + "/no_magic.nrrd: not a NRRD file");

  // vtkNIFTIImageReader read out of bounds in its information pass: dim[0] = 0, an unknown data
  // type (both byte orders).
  const int16_t noDims[8] = { 0, 3, 3, 2, 2, 1, 1, 1 };
  WriteText(dir + "/dim0.nii", NIfTIHeader(noDims, 2, 8, false, std::string(12, 'x')));
  ExpectError(dir + "/dim0.nii", cannot +
      "/dim0.nii: its NIfTI header's dim[0] (the number of dimensions) must be in [1, 7], got 0");
  const int16_t dims[8] = { 3, 3, 2, 2, 1, 1, 1, 1 };
  WriteText(dir + "/datatype.nii", NIfTIHeader(dims, 25700, 8, false, std::string(12, 'x')));
  ExpectError(dir + "/datatype.nii",
    cannot + "/datatype.nii: its NIfTI header's datatype 25700 is not a NIfTI data type");
  WriteText(dir + "/datatype_be.nii", NIfTIHeader(dims, 0, 0, true, std::string(12, 'x')));
  ExpectError(dir + "/datatype_be.nii",
    cannot + "/datatype_be.nii: its NIfTI header's datatype 0 is not a NIfTI data type");
  std::string wrongSize = NIfTIHeader(dims, 2, 8, true, std::string(12, 'x'));
  wrongSize[0] = 4; // sizeof_hdr 0x04020000 (big endian), the magic still "n+1"
  wrongSize[1] = 2;
  wrongSize[2] = wrongSize[3] = 0;
  WriteText(dir + "/size.nii", wrongSize);
  ExpectError(dir + "/size.nii",
    cannot + "/size.nii: its NIfTI header's sizeof_hdr is 67239936, not 348");
  WriteText(dir + "/short.nii", std::string(100, 'x'));
  ExpectError(dir + "/short.nii", cannot + "/short.nii: its NIfTI header is cut short (100 of at "
      "least 348 bytes)");
  // The same header, sound, reads (big endian too).
  WriteText(dir + "/be.nii", NIfTIHeader(dims, 2, 8, true, std::string(12, 'x')));
  {
    vtkNew<vtkHybridVolumeReader> reader;
    reader->SetFileName((dir + "/be.nii").c_str());
    CHECK(reader->Read() == 1);
  }

  // vtkStructuredPointsReader allocated what a FIELD array line says (4 TB here).
  WriteText(dir + "/field.vtk", "# vtk DataFile Version 3.0\nx\nASCII\nDATASET STRUCTURED_POINTS\n"
                                "DIMENSIONS 2 2 2\nSPACING 1 1 1\nORIGIN 0 0 0\nPOINT_DATA 8\n"
                                "SCALARS d float 1\nLOOKUP_TABLE default\n1 2 3 4 5 6 7 8\n"
                                "FIELD f 1\nbig 1000000 1000000 float\n0\n");
  const long long size = static_cast<long long>(fs::file_size(dir + "/field.vtk"));
  ExpectError(dir + "/field.vtk", cannot + "/field.vtk: its field data (\"FIELD\" in POINT_DATA): "
      "its array \"big\" declares 1000000000000 values, more than a file of " +
      std::to_string(size) + " bytes can hold");

  // vtkStructuredPointsReader crashed (a null pointer) on field data of the dataset (before
  // POINT_DATA) that did not read. Found by the fuzzer (corpus/volume/crash-legacy-dataset-
  // field-unreadable.vtk): "SPACING 0.5 1 2field" is the spacing 0.5 1 2 and then the keyword
  // "field", whose array "2" has "POINT_DATA" where its number of tuples belongs.
  const std::string legacy = "# vtk DataFile Version 5.1\nvtk output\nBINARY\n"
                             "DATASET STRUCTURED_POINTS\nDIMENSIONS 3 2 2\n";
  const std::string colors = "POINT_DATA 12\nCOLOR_SCALARS d 1\n" +
    std::string("\x00\x14\x28\x3c\x50\x64\x78\x8c\xa0\xb4\xc8\xdc\x0a", 13);
  const std::string field = ": its field data (\"field\" after DATASET STRUCTURED_POINTS)";
  const std::string upperField = ": its field data (\"FIELD\" after DATASET STRUCTURED_POINTS)";
  WriteText(dir + "/glued_field.vtk",
    legacy + "SPACING 0.5 1 2field\nORIGIversionN 1 2 3\n" + colors);
  ExpectError(dir + "/glued_field.vtk", cannot + "/glued_field.vtk" + field +
      ": its array \"2\" is not followed by its numbers of components and tuples and its type");
  // The same crash, each way a block fails to read: no number of arrays, an unknown type, a bit
  // array cut short (binary and ASCII), a type that is missing at the end of the file.
  const std::string spacing = "SPACING 0.5 1 2\nORIGIN 1 2 3\n";
  WriteText(dir + "/field_header.vtk", legacy + spacing + "FIELD f x\n" + colors);
  ExpectError(dir + "/field_header.vtk", cannot + "/field_header.vtk" + upperField +
      " does not start with a name and a number of arrays");
  WriteText(dir + "/field_type.vtk", legacy + spacing + "FIELD f 1\nnames 1 1 half\n" + colors);
  ExpectError(dir + "/field_type.vtk", cannot + "/field_type.vtk" + upperField + ": its array "
      "\"names\" of type \"half\" does not read (Unsupported data type: half)");
  WriteText(dir + "/field_bits.vtk", legacy + spacing + "FIELD f 1\nmask 1 64 bit\n\xff");
  ExpectError(dir + "/field_bits.vtk", cannot + "/field_bits.vtk" + upperField + ": its array "
      "\"mask\" of type \"bit\" does not read (Error reading binary bit array!)");
  std::string asciiBits = legacy + spacing + "Field f 1\nmask 1 3 bit\n1 0 x\n" + colors;
  asciiBits.replace(asciiBits.find("BINARY"), 6, "ASCII");
  WriteText(dir + "/field_ascii_bits.vtk", asciiBits);
  ExpectError(dir + "/field_ascii_bits.vtk", cannot + "/field_ascii_bits.vtk: its field data "
      "(\"Field\" after DATASET STRUCTURED_POINTS): its array \"mask\" of type \"bit\" does not "
      "read (Error reading ascii bit array! tuple: 2, component: 0)");
  WriteText(dir + "/field_end.vtk", legacy + spacing + "FIELD f 2\nNULL_ARRAY\nlast 1 1");
  ExpectError(dir + "/field_end.vtk", cannot + "/field_end.vtk" + upperField + ": its array "
      "\"last\" is not followed by its numbers of components and tuples and its type");
  // Its counts, which the lines that CheckLegacyCounts reads do not show here, are bounded before
  // VTK allocates them: 2 * 10^9 arrays (lower case), and 10^12 values over two lines.
  WriteText(dir + "/field_arrays.vtk", legacy + spacing + "field f 2000000000\n" + colors);
  const std::string arraysSize =
    std::to_string(static_cast<long long>(fs::file_size(dir + "/field_arrays.vtk")));
  ExpectError(dir + "/field_arrays.vtk", cannot + "/field_arrays.vtk" + field +
      " declares 2000000000 arrays, more than a file of " + arraysSize + " bytes can hold");
  WriteText(dir + "/field_values.vtk",
    legacy + spacing + "FIELD f 1\nbig 1000000\n1000000 float\n" + colors);
  const std::string valuesSize =
    std::to_string(static_cast<long long>(fs::file_size(dir + "/field_values.vtk")));
  ExpectError(dir + "/field_values.vtk", cannot + "/field_values.vtk" + upperField + ": its array "
      "\"big\" declares 1000000000000 values, more than a file of " + valuesSize + " bytes can hold");
  // The field data that VTK's writer puts there (after DATASET, ASCII and binary) read, as does
  // the crash's file with its two words apart.
  for (const bool binary : { false, true })
  {
    vtkSmartPointer<vtkImageData> sphere = MakeSphere();
    vtkNew<vtkDoubleArray> time;
    time->SetName("TIME");
    time->InsertNextValue(1.5);
    vtkNew<vtkStringArray> names;
    names->SetName("names");
    names->InsertNextValue("a sphere");
    names->InsertNextValue("");
    vtkNew<vtkBitArray> bits;
    bits->SetName("bits");
    bits->SetNumberOfComponents(3);
    for (int i = 0; i < 12; ++i)
    {
      bits->InsertNextValue(i % 3 == 0);
    }
    sphere->GetFieldData()->AddArray(time);
    sphere->GetFieldData()->AddArray(names);
    sphere->GetFieldData()->AddArray(bits);
    const std::string name = binary ? "field_binary.vtk" : "field_ascii.vtk";
    vtkNew<vtkStructuredPointsWriter> w;
    w->SetInputData(sphere);
    w->SetFileName((dir + "/" + name).c_str());
    w->SetFileType(binary ? VTK_BINARY : VTK_ASCII);
    w->Write();
    CHECK(ReadText(dir + "/" + name).find("\nFIELD FieldData 3\n") != std::string::npos);
    const double origin[3] = { 1.0, 2.0, 3.0 };
    ExpectSphere(dir, name, "legacy VTK structured points", origin);
  }
  WriteText(dir + "/field_apart.vtk", legacy + "SPACING 0.5 1 2 field\nORIGIversionN 1\n"
      "TIME 1 1 double\n" + std::string("\x3f\xf8\0\0\0\0\0\0", 8) + "\nORIGIN 1 2 3\n" + colors);
  {
    vtkNew<vtkHybridVolumeReader> reader;
    reader->SetFileName((dir + "/field_apart.vtk").c_str());
    CHECK(reader->Read() == 1);
    if (vtkImageData* image = reader->GetOutput())
    {
      CHECK(image->GetNumberOfPoints() == 12 && Near(image->GetOrigin()[2], 3.0));
      vtkDataArray* time = image->GetFieldData()->GetArray("TIME");
      CHECK(time && Near(time->GetComponent(0, 0), 1.5));
    }
  }

  // The attribute sections (POINT_DATA, CELL_DATA) are read first the same way, block by block as
  // VTK's ReadPointData and ReadCellData read them, and every count VTK allocates from is bounded,
  // however it is spelled. Found by reading VTK (corpus/volume/*-legacy-*.vtk): a FIELD
  // array's type read by its start ("int16" is int: 4 TB), a FIELD header in lower case (2 * 10^9
  // array pointers), a second SCALARS block (10^8 components: the information pass declares only
  // the first block's, so the volume size limit does not apply).
  const std::string points = "# vtk DataFile Version 3.0\nx\nASCII\nDATASET STRUCTURED_POINTS\n"
                             "DIMENSIONS 2 2 2\nSPACING 1 1 1\nORIGIN 0 0 0\nPOINT_DATA 8\n"
                             "SCALARS d float 1\nLOOKUP_TABLE default\n1 2 3 4 5 6 7 8\n";
  auto expectTooMany = [&](const std::string& name, const std::string& text,
                         const std::string& what) {
    WriteText(dir + "/" + name, text);
    ExpectError(dir + "/" + name, cannot + "/" + name + ": " + what + ", more than a file of " +
        std::to_string(static_cast<long long>(fs::file_size(dir + "/" + name))) +
        " bytes can hold");
  };
  expectTooMany("pd_int16.vtk", points + "FIELD f 1\nbig 1000000 1000000 int16\n0\n",
    "its field data (\"FIELD\" in POINT_DATA): its array \"big\" declares 1000000000000 values");
  expectTooMany("pd_lower_field.vtk", points + "field f 2000000000\n0\n",
    "its field data (\"field\" in POINT_DATA) declares 2000000000 arrays");
  expectTooMany("pd_two_scalars.vtk",
    points + "SCALARS e float 100000000\nLOOKUP_TABLE default\n0\n",
    "its \"SCALARS\" block \"e\" in POINT_DATA declares 800000000 values");
  // The other counts: a lookup table's colors, a CELL_DATA inside POINT_DATA (VTK takes its count
  // as it stands), color scalars' components, vectors' tuples of 3, a field array's components.
  expectTooMany("pd_lut.vtk", points + "lookup_table t 1000000000\n",
    "its \"lookup_table\" block \"t\" in POINT_DATA declares 1000000000 colors");
  expectTooMany("pd_cells.vtk",
    points + "cell_data 100000000\nScalars c float\nLOOKUP_TABLE default\n0\n",
    "its \"Scalars\" block \"c\" in CELL_DATA declares 100000000 values");
  expectTooMany("pd_colors.vtk", points + "COLOR_SCALARS c 100000000\n0\n",
    "its \"COLOR_SCALARS\" block \"c\" in POINT_DATA declares 800000000 values");
  expectTooMany("pd_vectors.vtk",
    points + "CELL_DATA 1\nPOINT_DATA 1000\nvectors v float\n0\n",
    "its \"vectors\" block \"v\" in POINT_DATA declares 3000 values");
  expectTooMany("pd_components.vtk", points + "FIELD f 1\nnone 1000000000 0 float\n",
    "its field data (\"FIELD\" in POINT_DATA): its array \"none\" declares 1000000000 components");
  // A binary string's length, which ReadArray allocates before it reads the string (2^61 bytes).
  const std::string binaryPoints = "# vtk DataFile Version 3.0\nx\nBINARY\nDATASET "
    "STRUCTURED_POINTS\nDIMENSIONS 2 2 2\nSPACING 1 1 1\nORIGIN 0 0 0\nPOINT_DATA 8\n"
    "SCALARS d unsigned_char\nLOOKUP_TABLE default\n" + std::string("\0\1\2\3\4\5\6\7\n", 9);
  WriteText(dir + "/pd_string.vtk", binaryPoints + "FIELD f 1\nnames 1 1 string\n" +
      std::string("\x20\0\0\0\0\0\0\0abc\n", 12));
  ExpectError(dir + "/pd_string.vtk", cannot + "/pd_string.vtk: its field data (\"FIELD\" in "
      "POINT_DATA): its array \"names\": its string 0 declares 2305843009213693952 bytes, more "
      "than the rest of the file");
  // Blocks that VTK does not read are refused: it leaks a lookup table whose colors do not read,
  // and the string array of a SCALARS block; and when a CELL_DATA inside POINT_DATA stops at a
  // block it cannot read, ReadPointData goes on reading keywords from there (here a SCALARS block
  // of 1000 components).
  WriteText(dir + "/pd_lut_short.vtk", points + "LOOKUP_TABLE t 2\n0 0 0 1 1 1 1\n");
  ExpectError(dir + "/pd_lut_short.vtk", cannot + "/pd_lut_short.vtk: its \"LOOKUP_TABLE\" block "
      "\"t\" in POINT_DATA holds fewer than its 2 colors");
  WriteText(dir + "/pd_string_scalars.vtk", points + "SCALARS s string\nLOOKUP_TABLE default\n"
      "a\nb\nc\nd\ne\nf\ng\nh\n");
  ExpectError(dir + "/pd_string_scalars.vtk", cannot + "/pd_string_scalars.vtk: its \"SCALARS\" "
      "block \"s\" in POINT_DATA is of type \"string\", not numbers");
  WriteText(dir + "/pd_cells_stop.vtk", points + "CELL_DATA 1\nSCALARS c float\nLOOKUP_TABLE "
      "default\n0\nbad\nSCALARS e float 1000\nLOOKUP_TABLE default\n0\n");
  ExpectError(dir + "/pd_cells_stop.vtk", cannot + "/pd_cells_stop.vtk: its CELL_DATA holds "
      "\"bad\" after its \"SCALARS\" block \"c\", where an attribute belongs");
  // VTK reads each section inside the one before: 60,000 of them (a 750 KB file) overflow its
  // stack.
  std::string sections = points;
  for (int i = 0; i < 40; ++i)
  {
    sections += "CELL_DATA 1\nPOINT_DATA 8\n";
  }
  WriteText(dir + "/pd_sections.vtk", sections);
  ExpectError(dir + "/pd_sections.vtk", cannot + "/pd_sections.vtk: its POINT_DATA and CELL_DATA "
      "sections follow each other more than 64 times");

  // Every attribute block VTK's writer writes reads (ASCII and binary): cell data first (color
  // scalars, field data), then point data (scalars with a lookup table, vectors, normals, texture
  // coordinates, tensors, global and pedigree ids, field data).
  for (const bool binary : { false, true })
  {
    vtkSmartPointer<vtkImageData> sphere = MakeSphere();
    const vtkIdType count = sphere->GetNumberOfPoints();
    vtkNew<vtkLookupTable> table;
    table->SetNumberOfTableValues(4);
    table->Build();
    sphere->GetPointData()->GetScalars()->SetLookupTable(table);
    auto add = [&](vtkDataArray* array, const char* name, int components, int attribute) {
      array->SetName(name);
      array->SetNumberOfComponents(components);
      array->SetNumberOfTuples(count);
      for (vtkIdType i = 0; i < count * components; ++i)
      {
        array->SetVariantValue(i, static_cast<double>(i % 7));
      }
      if (attribute >= 0)
      {
        sphere->GetPointData()->SetAttribute(array, attribute);
      }
      else
      {
        sphere->GetPointData()->AddArray(array);
      }
    };
    vtkNew<vtkFloatArray> vectors, normals, coordinates, tensors;
    vtkNew<vtkIdTypeArray> ids;
    vtkNew<vtkIntArray> extra;
    add(vectors, "velocity", 3, vtkDataSetAttributes::VECTORS);
    add(normals, "normals", 3, vtkDataSetAttributes::NORMALS);
    add(coordinates, "uv", 2, vtkDataSetAttributes::TCOORDS);
    add(tensors, "stress", 9, vtkDataSetAttributes::TENSORS);
    add(ids, "ids", 1, vtkDataSetAttributes::GLOBALIDS);
    add(extra, "extra", 2, -1);
    vtkNew<vtkStringArray> pedigree;
    pedigree->SetName("pedigree");
    for (vtkIdType i = 0; i < count; ++i)
    {
      pedigree->InsertNextValue(i % 3 ? "point" : "");
    }
    sphere->GetPointData()->SetPedigreeIds(pedigree);
    vtkNew<vtkUnsignedCharArray> colors;
    colors->SetName("colors");
    colors->SetNumberOfComponents(4);
    colors->SetNumberOfTuples(sphere->GetNumberOfCells());
    colors->FillValue(200);
    sphere->GetCellData()->SetScalars(colors);
    vtkNew<vtkDoubleArray> weights;
    weights->SetName("weights");
    weights->SetNumberOfTuples(sphere->GetNumberOfCells());
    weights->FillValue(0.25);
    sphere->GetCellData()->AddArray(weights);
    const std::string name = binary ? "attributes_binary.vtk" : "attributes_ascii.vtk";
    vtkNew<vtkStructuredPointsWriter> w;
    w->SetInputData(sphere);
    w->SetFileName((dir + "/" + name).c_str());
    w->SetFileType(binary ? VTK_BINARY : VTK_ASCII);
    w->Write();
    const std::string text = ReadText(dir + "/" + name);
    for (const char* block : { "CELL_DATA 3375\nCOLOR_SCALARS colors 4\n", "FIELD FieldData 1\n",
           "POINT_DATA 4096\nSCALARS density float\nLOOKUP_TABLE lookup_table\n",
           "LOOKUP_TABLE lookup_table 4\n", "VECTORS velocity float\n", "NORMALS normals float\n",
           "TEXTURE_COORDINATES uv 2 float\n", "TENSORS stress float\n", "GLOBAL_IDS ids vtkIdType\n",
           "PEDIGREE_IDS pedigree string\n", "extra 2 4096 int\n" })
    {
      if (text.find(block) == std::string::npos)
      {
        std::cerr << name << ": the writer wrote no \"" << block << "\"\n";
        ++Failures;
      }
    }
    const double origin[3] = { 1.0, 2.0, 3.0 };
    ExpectSphere(dir, name, "legacy VTK structured points", origin);
  }
}
} // namespace

int main()
{
  const std::string dir = TestDirectory("TestHybridVolumeReader");
  WriteTestVolumes(dir);
  TestFormats(dir);
  TestRescale(dir);
  TestErrors(dir);
  TestSizeLimit(dir);
  TestMemoryLimit(dir);
  TestNonRegularFiles(dir);
  TestFuzzerFindings(dir);
  if (Failures)
  {
    std::cerr << Failures << " check(s) failed\n";
    return EXIT_FAILURE;
  }
  std::cout << "TestHybridVolumeReader: all checks passed\n";
  return EXIT_SUCCESS;
}
