// Test data of the HybridVR::RenderingScene tests: a small sphere volume, and
// the same volume written in every format the scene takes (plus broken files of each), in a
// fresh folder under $HYBRIDVR_TEMP_DIR (or the system temp folder).

#ifndef hybridSceneTestData_h
#define hybridSceneTestData_h

#include "hybridSceneTestCheck.h"

#include "vtkCellData.h"
#include "vtkFloatArray.h"
#include "vtkImageData.h"
#include "vtkMetaImageWriter.h"
#include "vtkNIFTIImageWriter.h"
#include "vtkNew.h"
#include "vtkPointData.h"
#include "vtkSmartPointer.h"
#include "vtkStructuredPointsWriter.h"
#include "vtkXMLImageDataWriter.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <iterator>
#include <string>

namespace
{
namespace fs = std::filesystem;

// A 16^3 float sphere field (1 at the center, 0 at radius 8 and beyond), spacing (0.5, 1, 2),
// origin (1, 2, 3).
vtkSmartPointer<vtkImageData> MakeSphere(int components = 1)
{
  auto image = vtkSmartPointer<vtkImageData>::New();
  image->SetDimensions(16, 16, 16);
  image->SetSpacing(0.5, 1.0, 2.0);
  image->SetOrigin(1.0, 2.0, 3.0);
  vtkNew<vtkFloatArray> values;
  values->SetName("density");
  values->SetNumberOfComponents(components);
  values->SetNumberOfTuples(16 * 16 * 16);
  for (int k = 0; k < 16; ++k)
  {
    for (int j = 0; j < 16; ++j)
    {
      for (int i = 0; i < 16; ++i)
      {
        const double r = std::sqrt((i - 7.5) * (i - 7.5) + (j - 7.5) * (j - 7.5) + (k - 7.5) * (k - 7.5));
        const float v = static_cast<float>(std::max(0.0, 1.0 - r / 8.0));
        for (int c = 0; c < components; ++c)
        {
          values->SetComponent(i + 16 * (j + 16 * k), c, v);
        }
      }
    }
  }
  image->GetPointData()->SetScalars(values);
  return image;
}

void WriteVTI(vtkImageData* image, const std::string& path)
{
  vtkNew<vtkXMLImageDataWriter> writer;
  writer->SetInputData(image);
  writer->SetFileName(path.c_str());
  writer->Write();
}

void WriteText(const std::string& path, const std::string& text)
{
  std::ofstream out(path, std::ios::binary);
  out << text;
}

std::string ReadText(const std::string& path)
{
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

// A NRRD file (attached data) or header + detached raw file of the sphere.
void WriteNrrd(vtkImageData* image, const std::string& path, bool detached)
{
  std::string header = "NRRD0004\ntype: float\ndimension: 3\nsizes: 16 16 16\n"
                       "spacings: 0.5 1 2\nencoding: raw\nendian: little\n";
  const auto* data = static_cast<const char*>(image->GetScalarPointer());
  const size_t bytes = 16 * 16 * 16 * sizeof(float);
  if (detached)
  {
    const std::string raw = fs::path(path).replace_extension(".raw").string();
    header += "data file: " + fs::path(raw).filename().string() + "\n\n";
    WriteText(path, header);
    std::ofstream out(raw, std::ios::binary);
    out.write(data, bytes);
  }
  else
  {
    header += "\n";
    std::ofstream out(path, std::ios::binary);
    out << header;
    out.write(data, bytes);
  }
}

// --- a minimal DICOM series (explicit VR little endian), enough for vtkDICOMImageReader ---
void Put16(std::string& s, uint16_t v)
{
  s += static_cast<char>(v & 0xff);
  s += static_cast<char>(v >> 8);
}
void Put32(std::string& s, uint32_t v)
{
  Put16(s, static_cast<uint16_t>(v & 0xffff));
  Put16(s, static_cast<uint16_t>(v >> 16));
}
void Element(std::string& s, uint16_t group, uint16_t element, const char* vr, const std::string& value)
{
  std::string v = value;
  if (v.size() % 2)
  {
    v += (std::string(vr) == "UI" || std::string(vr) == "OB") ? '\0' : ' ';
  }
  Put16(s, group);
  Put16(s, element);
  s += vr;
  const std::string longVR[] = { "OB", "OW", "SQ", "UN", "UT" };
  bool isLong = false;
  for (const auto& l : longVR)
  {
    isLong = isLong || l == vr;
  }
  if (isLong)
  {
    Put16(s, 0);
    Put32(s, static_cast<uint32_t>(v.size()));
  }
  else
  {
    Put16(s, static_cast<uint16_t>(v.size()));
  }
  s += v;
}
std::string US(uint16_t v)
{
  std::string s;
  Put16(s, v);
  return s;
}
// `slices` 8x8 slices, 1.5 x 1.5 x 2 mm; a rescale slope/intercept other than (1, 0) is written
// as (0028,1053)/(0028,1052).
void WriteDICOMSeries(
  const std::string& folder, int slices, double rescaleSlope = 1.0, double rescaleIntercept = 0.0)
{
  fs::create_directories(folder);
  for (int z = 0; z < slices; ++z)
  {
    std::string meta;
    Element(meta, 0x0002, 0x0001, "OB", std::string("\0\1", 2));
    Element(meta, 0x0002, 0x0002, "UI", "1.2.840.10008.5.1.4.1.1.7");
    Element(meta, 0x0002, 0x0003, "UI", "1.2.3.4.5." + std::to_string(z + 1));
    Element(meta, 0x0002, 0x0010, "UI", "1.2.840.10008.1.2.1");
    std::string file(128, '\0');
    file += "DICM";
    std::string groupLength;
    Put16(groupLength, 0x0002);
    Put16(groupLength, 0x0000);
    groupLength += "UL";
    Put16(groupLength, 4);
    Put32(groupLength, static_cast<uint32_t>(meta.size()));
    file += groupLength + meta;
    std::string data;
    Element(data, 0x0008, 0x0016, "UI", "1.2.840.10008.5.1.4.1.1.7");
    Element(data, 0x0008, 0x0018, "UI", "1.2.3.4.5." + std::to_string(z + 1));
    Element(data, 0x0008, 0x0060, "CS", "OT");
    Element(data, 0x0020, 0x000d, "UI", "1.2.3.4");
    Element(data, 0x0020, 0x000e, "UI", "1.2.3.4.1");
    Element(data, 0x0020, 0x0013, "IS", std::to_string(z + 1));
    Element(data, 0x0020, 0x0032, "DS", "0\\0\\" + std::to_string(2 * z));
    Element(data, 0x0020, 0x0037, "DS", "1\\0\\0\\0\\1\\0");
    Element(data, 0x0028, 0x0002, "US", US(1));
    Element(data, 0x0028, 0x0004, "CS", "MONOCHROME2");
    Element(data, 0x0028, 0x0010, "US", US(8)); // rows
    Element(data, 0x0028, 0x0011, "US", US(8)); // columns
    Element(data, 0x0028, 0x0030, "DS", "1.5\\1.5");
    Element(data, 0x0028, 0x0100, "US", US(16));
    Element(data, 0x0028, 0x0101, "US", US(16));
    Element(data, 0x0028, 0x0102, "US", US(15));
    Element(data, 0x0028, 0x0103, "US", US(0));
    if (rescaleSlope != 1.0 || rescaleIntercept != 0.0)
    {
      Element(data, 0x0028, 0x1052, "DS", std::to_string(rescaleIntercept));
      Element(data, 0x0028, 0x1053, "DS", std::to_string(rescaleSlope));
    }
    std::string pixels;
    for (int i = 0; i < 64; ++i)
    {
      Put16(pixels, static_cast<uint16_t>(100 * z + i));
    }
    Element(data, 0x7fe0, 0x0010, "OW", pixels);
    WriteText(folder + "/slice" + std::to_string(z) + ".dcm", file + data);
  }
}

// A fresh, empty folder for one test's files.
std::string TestDirectory(const std::string& name)
{
  const char* temp = std::getenv("HYBRIDVR_TEMP_DIR");
  fs::path base = (temp && *temp) ? fs::path(temp) : fs::temp_directory_path();
  const fs::path dirPath = fs::absolute(base / name).lexically_normal();
  fs::remove_all(dirPath);
  fs::create_directories(dirPath);
  return dirPath.string();
}

// Every volume the tests read: the sphere in each format (sphere.vti, SPHERE_UPPER.VTI,
// sphere.mhd/.zraw, sphere.mha, sphere.nii, sphere.nii.gz, sphere.vtk, sphere.nrrd,
// sphere.nhdr/.raw, dicom/), two_arrays.vti, vector.vti, cells.vti, direction.vti, and broken
// files (garbage.*, truncated.vti, corrupt_raw.mhd, polydata.vtk, sphere.raw, empty_dir/,
// not_dicom/).
inline void WriteTestVolumes(const std::string& dir)
{
  // The volumes.
  vtkSmartPointer<vtkImageData> sphere = MakeSphere();
  WriteVTI(sphere, dir + "/sphere.vti");
  WriteVTI(sphere, dir + "/SPHERE_UPPER.VTI");
  for (const char* name : { "sphere.mhd", "sphere.mha", "corrupt_raw.mhd" })
  {
    const std::string stem = fs::path(name).stem().string();
    vtkNew<vtkMetaImageWriter> w;
    w->SetInputData(sphere);
    w->SetFileName((dir + "/" + name).c_str());
    if (fs::path(name).extension() == ".mhd")
    {
      w->SetRAWFileName((dir + "/" + stem + ".zraw").c_str());
    }
    w->SetCompression(true);
    w->Write();
  }
  // The compressed data of corrupt_raw.mhd is replaced by garbage of the same size.
  WriteText(dir + "/corrupt_raw.zraw", std::string(fs::file_size(dir + "/corrupt_raw.zraw"), 'x'));
  WriteText(dir + "/sphere.raw", "raw data\n");
  for (const char* name : { "/sphere.nii", "/sphere.nii.gz" })
  {
    vtkNew<vtkNIFTIImageWriter> w;
    w->SetInputData(sphere);
    w->SetFileName((dir + name).c_str());
    w->Write();
  }
  {
    vtkNew<vtkStructuredPointsWriter> w;
    w->SetInputData(sphere);
    w->SetFileName((dir + "/sphere.vtk").c_str());
    w->SetFileTypeToBinary();
    w->Write();
  }
  WriteNrrd(sphere, dir + "/sphere.nrrd", false);
  WriteNrrd(sphere, dir + "/sphere.nhdr", true);
  WriteDICOMSeries(dir + "/dicom", 3);
  {
    auto two = MakeSphere();
    vtkNew<vtkFloatArray> second;
    second->SetName("second");
    second->SetNumberOfTuples(two->GetNumberOfPoints());
    for (vtkIdType i = 0; i < two->GetNumberOfPoints(); ++i)
    {
      second->SetValue(i, 2.0f * two->GetPointData()->GetScalars()->GetComponent(i, 0));
    }
    two->GetPointData()->AddArray(second);
    WriteVTI(two, dir + "/two_arrays.vti");
    WriteVTI(MakeSphere(3), dir + "/vector.vti");
    auto cells = vtkSmartPointer<vtkImageData>::New();
    cells->SetDimensions(4, 4, 4);
    vtkNew<vtkFloatArray> cellValues;
    cellValues->SetName("cells");
    cellValues->SetNumberOfTuples(27);
    cellValues->Fill(1.0);
    cells->GetCellData()->SetScalars(cellValues);
    WriteVTI(cells, dir + "/cells.vti");
    auto rotated = MakeSphere();
    rotated->SetDirectionMatrix(0, -1, 0, 1, 0, 0, 0, 0, 1);
    WriteVTI(rotated, dir + "/direction.vti");
  }
  // Broken files.
  WriteText(dir + "/garbage.vti", "this is not XML\n");
  {
    const std::string good = ReadText(dir + "/sphere.vti");
    WriteText(dir + "/truncated.vti", good.substr(0, good.size() / 2));
  }
  WriteText(dir + "/garbage.mha", "garbage garbage\n");
  WriteText(dir + "/garbage.nii", std::string(400, 'x'));
  WriteText(dir + "/garbage.nii.gz", std::string(400, 'x'));
  WriteText(dir + "/garbage.nrrd", "not a nrrd\n");
  WriteText(dir + "/garbage.vtk", "garbage\n");
  WriteText(dir + "/polydata.vtk", "# vtk DataFile Version 3.0\nx\nASCII\nDATASET POLYDATA\nPOINTS 1 float\n0 0 0\n");
  fs::create_directories(dir + "/empty_dir");
  fs::create_directories(dir + "/not_dicom");
  WriteText(dir + "/not_dicom/readme.txt", "hello\n");
}
} // namespace

#endif
