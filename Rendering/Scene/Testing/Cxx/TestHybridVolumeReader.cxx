// TestHybridVolumeReader: the format dispatch of vtkHybridVolumeReader: each format read by its
// reader (the same sphere in each), the rescaling of NIfTI and DICOM, an unknown extension, a
// missing file, a broken file of each format, and a reader that throws.

#include "vtkHybridVolumeReader.h"
#include "hybridSceneTestData.h"

#include "vtkDataArray.h"
#include "vtkImageData.h"
#include "vtkMatrix3x3.h"
#include "vtkNIFTIImageWriter.h"
#include "vtkNew.h"
#include "vtkPointData.h"

#include <string>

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

  // A header that asks for 10^15 voxels: the reader's allocation throws, the message says which
  // file failed.
  WriteText(dir + "/huge.mhd", "ObjectType = Image\nNDims = 3\nDimSize = 100000 100000 100000\n"
                               "ElementType = MET_UCHAR\nElementDataFile = huge.raw\n");
  WriteText(dir + "/huge.raw", "x");
  ExpectError(dir + "/huge.mhd", cannot + "/huge.mhd: ", true);
}
} // namespace

int main()
{
  const std::string dir = TestDirectory("TestHybridVolumeReader");
  WriteTestVolumes(dir);
  TestFormats(dir);
  TestRescale(dir);
  TestErrors(dir);
  if (Failures)
  {
    std::cerr << Failures << " check(s) failed\n";
    return EXIT_FAILURE;
  }
  std::cout << "TestHybridVolumeReader: all checks passed\n";
  return EXIT_SUCCESS;
}
