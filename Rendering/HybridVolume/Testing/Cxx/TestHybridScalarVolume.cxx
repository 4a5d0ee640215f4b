// vtkHybridScalarVolume: what the GPU gets. 8- and 16-bit scalars go as normalized 16-bit
// integers whose mapped value equals the CPU's float exactly; with GPUFloat they go as the CPU's
// floats themselves, switching back and forth without a new input (the texture follows
// BuildTime); other types always go as floats. And the nearest-entry look-up of the
// transfer-function table (SigmaAt) is the entry a GL_NEAREST fetch reads.
#include "vtkColorTransferFunction.h"
#include "vtkHybridScalarVolume.h"
#include "vtkHybridTransferFunctionTable.h"
#include "vtkImageData.h"
#include "vtkNew.h"
#include "vtkPiecewiseFunction.h"
#include "vtkPointData.h"
#include "vtkDataArray.h"
#include "vtkVolumeProperty.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <iostream>
#include <string>

namespace
{
int Failures = 0;
void Check(bool ok, const std::string& what)
{
  std::cout << (ok ? "  ok: " : "  FAILED: ") << what << "\n";
  Failures += ok ? 0 : 1;
}

vtkSmartPointer<vtkImageData> Ramp(int type)
{
  auto image = vtkSmartPointer<vtkImageData>::New();
  image->SetDimensions(7, 5, 3);
  image->AllocateScalars(type, 1);
  for (vtkIdType i = 0; i < 7 * 5 * 3; ++i)
  {
    image->GetPointData()->GetScalars()->SetComponent(i, 0, (i * 37) % 200 + 10);
  }
  return image;
}

// The largest |GPU value mapped back - CPU float| over the voxels.
double GPUDeviation(vtkHybridScalarVolume* v)
{
  const int* d = v->GetDimensions();
  const vtkIdType n = static_cast<vtkIdType>(d[0]) * d[1] * d[2];
  double worst = 0.0;
  for (vtkIdType i = 0; i < n; ++i)
  {
    double g = 0.0;
    if (v->GetGPUType() == VTK_UNSIGNED_SHORT)
    {
      g = static_cast<const uint16_t*>(v->GetGPUData())[i] / 65535.0 * v->GetGPUScale() +
        v->GetGPUBias();
    }
    else if (v->GetGPUType() == VTK_UNSIGNED_CHAR)
    {
      g = static_cast<const uint8_t*>(v->GetGPUData())[i] / 255.0 * v->GetGPUScale() +
        v->GetGPUBias();
    }
    else
    {
      g = static_cast<const float*>(v->GetGPUData())[i] * v->GetGPUScale() + v->GetGPUBias();
    }
    worst = std::max(worst, std::abs(g - v->GetData()[i]));
  }
  return worst;
}
}

int main()
{
  vtkNew<vtkHybridScalarVolume> v;
  auto bytes = Ramp(VTK_UNSIGNED_CHAR);
  Check(v->Update(bytes) && v->GetGPUType() == VTK_UNSIGNED_SHORT,
    "8-bit scalars go as normalized 16-bit integers by default");
  Check(GPUDeviation(v) < 1e-6, "their mapped value is the CPU's float");
  const vtkMTimeType first = v->GetBuildTime();
  Check(v->Update(bytes) && v->GetBuildTime() == first, "an unchanged input is not converted again");

  v->SetGPUFloat(true);
  Check(v->Update(bytes) && v->GetGPUType() == VTK_FLOAT, "GPUFloat: the same input goes as floats");
  Check(v->GetGPUData() == static_cast<const void*>(v->GetData()) && GPUDeviation(v) == 0.0,
    "GPUFloat: the GPU gets the CPU's floats themselves");
  Check(v->GetBuildTime() > first, "GPUFloat: the build time moves (the texture is uploaded again)");
  const vtkMTimeType second = v->GetBuildTime();
  Check(v->Update(bytes) && v->GetBuildTime() == second, "GPUFloat: and only once");

  v->SetGPUFloat(false);
  Check(v->Update(bytes) && v->GetGPUType() == VTK_UNSIGNED_SHORT && v->GetBuildTime() > second &&
      GPUDeviation(v) < 1e-6,
    "back to 16-bit integers when GPUFloat is turned off");

  // Nearest interpolation: 8-bit scalars as 8-bit integers (exact unfiltered), whatever
  // GPUFloat says; other types are not affected and not converted again.
  v->SetGPUFloat(true);
  v->SetGPUNearest(true);
  const vtkMTimeType third = v->GetBuildTime();
  Check(v->Update(bytes) && v->GetGPUType() == VTK_UNSIGNED_CHAR && v->GetBuildTime() > third &&
      GPUDeviation(v) < 1e-6,
    "GPUNearest: 8-bit scalars go as 8-bit integers, their mapped value the CPU's float");
  auto signedBytes = Ramp(VTK_SIGNED_CHAR);
  for (vtkIdType i = 0; i < 7 * 5 * 3; ++i)
  {
    signedBytes->GetPointData()->GetScalars()->SetComponent(i, 0, (i * 37) % 250 - 125);
  }
  vtkNew<vtkHybridScalarVolume> sv;
  sv->SetGPUNearest(true);
  Check(sv->Update(signedBytes) && sv->GetGPUType() == VTK_UNSIGNED_CHAR && GPUDeviation(sv) < 1e-6,
    "GPUNearest: signed 8-bit scalars too (shifted by 128)");
  v->SetGPUNearest(false);
  Check(v->Update(bytes) && v->GetGPUType() == VTK_FLOAT, "GPUNearest off: floats again (GPUFloat)");
  v->SetGPUFloat(false);
  vtkNew<vtkHybridScalarVolume> shorts;
  auto words = Ramp(VTK_UNSIGNED_SHORT);
  Check(shorts->Update(words) && shorts->GetGPUType() == VTK_UNSIGNED_SHORT, "16-bit scalars");
  const vtkMTimeType built = shorts->GetBuildTime();
  shorts->SetGPUNearest(true);
  Check(shorts->Update(words) && shorts->GetGPUType() == VTK_UNSIGNED_SHORT &&
      shorts->GetBuildTime() == built,
    "GPUNearest leaves 16-bit scalars as they are, without converting them again");

  // Large label volumes with GPUFloat: 63 levels or fewer as bytes scaled by floor(255 /
  // levels), exact; more levels, a smaller volume, GPUFloat off: as before.
  auto labels = Ramp(VTK_UNSIGNED_CHAR);
  for (vtkIdType i = 0; i < 7 * 5 * 3; ++i)
  {
    labels->GetPointData()->GetScalars()->SetComponent(i, 0, 3 + (i * 7) % 30); // 3 .. 32
  }
  vtkNew<vtkHybridScalarVolume> lv;
  lv->SetGPUFloat(true);
  Check(lv->GetLabelBytesVoxels() == 16777216, "LabelBytesVoxels: 2^24 by default");
  Check(lv->Update(labels) && lv->GetGPUType() == VTK_FLOAT,
    "labels: a small volume (105 voxels) keeps the floats");
  const vtkMTimeType labelFloats = lv->GetBuildTime();
  lv->SetLabelBytesVoxels(100);
  Check(lv->Update(labels) && lv->GetGPUType() == VTK_UNSIGNED_CHAR &&
      lv->GetBuildTime() > labelFloats && GPUDeviation(lv) < 1e-6,
    "labels (29 levels) in a volume of LabelBytesVoxels or more: bytes, exact, uploaded again");
  const uint8_t* stored = static_cast<const uint8_t*>(lv->GetGPUData());
  bool scaled = true;
  for (vtkIdType i = 0; i < 7 * 5 * 3; ++i)
  {
    scaled = scaled && stored[i] == ((i * 7) % 30) * 8; // k = floor(255 / 29) = 8
  }
  Check(scaled, "each byte is (s - min) * 8 (k = floor(255 / 29))");
  lv->SetGPUFloat(false);
  Check(lv->Update(labels) && lv->GetGPUType() == VTK_UNSIGNED_SHORT,
    "labels without GPUFloat: 16-bit integers");
  lv->SetGPUFloat(true);
  Check(lv->Update(bytes) && lv->GetGPUType() == VTK_FLOAT,
    "200 levels (more than 63) keep the floats");
  lv->SetGPUNearest(true);
  Check(lv->Update(labels) && lv->GetGPUType() == VTK_UNSIGNED_CHAR && GPUDeviation(lv) < 1e-6 &&
      static_cast<const uint8_t*>(lv->GetGPUData())[0] == 3,
    "labels sampled nearest: the bytes themselves (unscaled)");

  vtkNew<vtkHybridScalarVolume> f;
  Check(f->Update(Ramp(VTK_DOUBLE)) && f->GetGPUType() == VTK_FLOAT && GPUDeviation(f) == 0.0,
    "double scalars always go as floats");

  // The table's CPU look-up is the entry a GL_NEAREST fetch at (u + 0.5) / Size reads: entry
  // floor(u + 0.5) of the texel coordinate u.
  vtkNew<vtkPiecewiseFunction> opacity;
  opacity->AddPoint(0.0, 0.0);
  opacity->AddPoint(1.0, 0.9);
  vtkNew<vtkColorTransferFunction> color;
  color->AddRGBPoint(0.0, 1, 1, 1);
  vtkNew<vtkVolumeProperty> property;
  property->SetScalarOpacity(opacity);
  property->SetColor(color);
  vtkNew<vtkHybridTransferFunctionTable> table;
  table->SetSize(8);
  const double range[2] = { 0.0, 1.0 };
  table->Update(property, range);
  bool nearest = true;
  for (int k = 0; k <= 700; ++k)
  {
    const float sn = k / 700.0f;
    const float u = table->TexelCoordinate(sn);
    const int entry = std::min(static_cast<int>(std::floor(u + 0.5f)), table->GetSize() - 1);
    nearest = nearest && table->SigmaAt(sn) == table->GetTable()[4 * entry + 3];
  }
  Check(nearest, "SigmaAt reads the nearest table entry");
  return Failures ? 1 : 0;
}
