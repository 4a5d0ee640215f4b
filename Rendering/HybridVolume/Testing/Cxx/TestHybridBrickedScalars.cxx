// vtkHybridBrickedScalars: the CPU compositor's bricked copy of the scalars samples as the GPU's
// texture does. At random index-space points (inside, on brick borders, beyond the volume) its
// trilinear and nearest samples equal those of the scalar volume's own floats, for 8-bit,
// 16-bit and float scalars, sizes that end a brick early, one brick exactly, and axes one or
// two voxels thin; integer scalars are stored in 1 or 2 bytes, others in 4; a changed input is
// copied again, an unchanged one is not.
#include "vtkHybridBrickedScalars.h"
#include "vtkHybridScalarVolume.h"
#include "vtkImageData.h"
#include "vtkNew.h"
#include "vtkPointData.h"
#include "vtkDataArray.h"

#include <algorithm>
#include <cmath>
#include <iostream>
#include <random>
#include <string>

namespace
{
int Failures = 0;
void Check(bool ok, const std::string& what)
{
  std::cout << (ok ? "  ok: " : "  FAILED: ") << what << "\n";
  Failures += ok ? 0 : 1;
}

vtkSmartPointer<vtkImageData> Volume(int nx, int ny, int nz, int type, unsigned seed)
{
  auto image = vtkSmartPointer<vtkImageData>::New();
  image->SetDimensions(nx, ny, nz);
  image->AllocateScalars(type, 1);
  std::mt19937 rng(seed);
  const double hi = type == VTK_UNSIGNED_CHAR ? 255.0 : (type == VTK_SHORT ? 30000.0 : 1e5);
  const double lo = type == VTK_SHORT ? -30000.0 : (type == VTK_FLOAT ? -3.5e4 : 0.0);
  std::uniform_real_distribution<double> value(lo, hi);
  vtkDataArray* s = image->GetPointData()->GetScalars();
  for (vtkIdType i = 0; i < s->GetNumberOfTuples(); ++i)
  {
    const double v = value(rng);
    s->SetComponent(i, 0, type == VTK_FLOAT ? v : std::floor(v));
  }
  return image;
}

// The texture's samples from the scalar volume's floats (the reference).
double ReferenceLinear(const vtkHybridScalarVolume* v, const double q[3])
{
  const int* d = v->GetDimensions();
  int i0[3], i1[3];
  double t[3];
  for (int a = 0; a < 3; ++a)
  {
    const double c = std::min(std::max(q[a], 0.0), d[a] - 1.0);
    i0[a] = std::min(static_cast<int>(std::floor(c)), std::max(d[a] - 2, 0));
    i1[a] = std::min(i0[a] + 1, d[a] - 1);
    t[a] = c - i0[a];
  }
  double sum = 0.0;
  for (int corner = 0; corner < 8; ++corner)
  {
    double w = 1.0;
    int i[3];
    for (int a = 0; a < 3; ++a)
    {
      const bool up = (corner >> a) & 1;
      i[a] = up ? i1[a] : i0[a];
      w *= up ? t[a] : 1.0 - t[a];
    }
    sum += w * v->At(i[0], i[1], i[2]);
  }
  return sum;
}

double ReferenceNearest(const vtkHybridScalarVolume* v, const double q[3])
{
  const int* d = v->GetDimensions();
  int i[3];
  for (int a = 0; a < 3; ++a)
  {
    const double c = std::min(std::max(q[a], 0.0), d[a] - 1.0);
    i[a] = static_cast<int>(std::floor(c + 0.5));
  }
  return v->At(i[0], i[1], i[2]);
}
}

int main()
{
  struct Size
  {
    int X, Y, Z;
  };
  const Size sizes[] = { { 9, 9, 9 }, { 10, 17, 3 }, { 41, 37, 23 }, { 20, 1, 2 } };
  for (int type : { VTK_UNSIGNED_CHAR, VTK_SHORT, VTK_FLOAT })
  {
    for (const Size& size : sizes)
    {
      const std::string what = std::string(type == VTK_UNSIGNED_CHAR ? "8-bit" : type == VTK_SHORT ? "16-bit" : "float") +
        " " + std::to_string(size.X) + "x" + std::to_string(size.Y) + "x" + std::to_string(size.Z);
      auto image = Volume(size.X, size.Y, size.Z, type, 7u + size.X);
      vtkNew<vtkHybridScalarVolume> volume;
      if (!volume->Update(image))
      {
        Check(false, what + ": scalar volume " + volume->GetError());
        continue;
      }
      vtkNew<vtkHybridBrickedScalars> bricks;
      Check(bricks->GetBytesPerVoxel() == 0, what + ": empty before the first copy");
      Check(bricks->Update(volume), what + ": copied");
      Check(!bricks->Update(volume), what + ": not copied again unchanged");
      const int bytes = type == VTK_UNSIGNED_CHAR ? 1 : type == VTK_SHORT ? 2 : 4;
      Check(bricks->GetBytesPerVoxel() == bytes, what + ": " + std::to_string(bytes) + " bytes a voxel");
      std::mt19937 rng(11);
      std::uniform_real_distribution<double> x(-1.5, size.X + 0.5), y(-1.5, size.Y + 0.5),
        z(-1.5, size.Z + 0.5);
      double linear = 0.0, nearest = 0.0;
      for (int k = 0; k < 20000; ++k)
      {
        double q[3] = { x(rng), y(rng), z(rng) };
        if (k % 4 == 0)
        {
          q[k % 3] = std::round(q[k % 3] / 8.0) * 8.0; // on a brick border
        }
        linear = std::max(linear, std::fabs(bricks->Linear(q) - ReferenceLinear(volume, q)));
        nearest = std::max(nearest, std::fabs(bricks->Nearest(q) - ReferenceNearest(volume, q)));
      }
      std::cout << what << ": max |linear - reference| " << linear << ", nearest " << nearest << "\n";
      Check(linear < 2e-6, what + ": trilinear samples");
      Check(nearest < 1e-6, what + ": nearest samples");
    }
  }
  {
    // A scalar volume without scalars (never updated): nothing copied, nothing to sample.
    vtkNew<vtkHybridScalarVolume> none;
    vtkNew<vtkHybridBrickedScalars> bricks;
    Check(!bricks->Update(none) && bricks->GetBytesPerVoxel() == 0, "no scalars: nothing copied");
  }
  // A changed input is copied again.
  auto image = Volume(12, 12, 12, VTK_UNSIGNED_CHAR, 3);
  vtkNew<vtkHybridScalarVolume> volume;
  volume->Update(image);
  vtkNew<vtkHybridBrickedScalars> bricks;
  bricks->Update(volume);
  image->GetPointData()->GetScalars()->SetComponent(0, 0, 17);
  image->GetPointData()->GetScalars()->Modified();
  volume->Update(image);
  Check(bricks->Update(volume), "a changed input: copied again");
  const double q[3] = { 0, 0, 0 };
  Check(std::fabs(bricks->Nearest(q) - volume->At(0, 0, 0)) < 1e-6, "with the new value");
  std::cout << (Failures ? "FAILED" : "passed") << " (" << Failures << " failures)\n";
  return Failures ? 1 : 0;
}
