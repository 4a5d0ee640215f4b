#include "vtkHybridBrickedScalars.h"

#include "vtkHybridScalarVolume.h"
#include "vtkObjectFactory.h"
#include "vtkSMPTools.h"

#include <cmath>
#include <cstring>

#if defined(__linux__)
#include <sys/mman.h> // for madvise
#endif

vtkStandardNewMacro(vtkHybridBrickedScalars);

vtkHybridBrickedScalars::vtkHybridBrickedScalars() = default;
vtkHybridBrickedScalars::~vtkHybridBrickedScalars() = default;

namespace
{
// Ask for transparent huge pages over an allocation not yet touched (Linux; elsewhere, or when
// the kernel says no, the pages stay small).
void AdviseHugePages(void* data, size_t bytes)
{
#if defined(__linux__) && defined(MADV_HUGEPAGE)
  const uintptr_t huge = uintptr_t(2) << 20;
  const uintptr_t begin = (reinterpret_cast<uintptr_t>(data) + huge - 1) & ~(huge - 1);
  const uintptr_t end = (reinterpret_cast<uintptr_t>(data) + bytes) & ~(huge - 1);
  if (end > begin)
  {
    madvise(reinterpret_cast<void*>(begin), end - begin, MADV_HUGEPAGE);
  }
#else
  (void)data;
  (void)bytes;
#endif
}
}

//------------------------------------------------------------------------------
bool vtkHybridBrickedScalars::Update(const vtkHybridScalarVolume* volume)
{
  if (!volume || (volume == this->BuiltVolume && volume->GetBuildTime() == this->BuiltFrom &&
                   this->Bytes > 0))
  {
    return false;
  }
  const int* dims = volume->GetDimensions();
  if (dims[0] < 1 || dims[1] < 1 || dims[2] < 1 || !volume->GetData())
  {
    // No scalars (yet): nothing to sample.
    std::vector<uint8_t>().swap(this->Storage);
    this->Voxels = nullptr;
    this->Bytes = 0;
    this->BuiltVolume = nullptr;
    return false;
  }
  const double* range = volume->GetRange();
  const double width = range[1] - range[0];
  const int type = volume->GetInputType();
  const bool bytes = type == VTK_UNSIGNED_CHAR || type == VTK_CHAR || type == VTK_SIGNED_CHAR;
  const bool shorts = type == VTK_UNSIGNED_SHORT || type == VTK_SHORT;
  // An integer input's normalized value s = (v - lo) / width comes back as the integer
  // v - lo = s * width rounded (s carries 24 bits, v - lo at most 16); width <= 65535.
  const bool integers = (bytes || shorts) && width <= (bytes ? 255.0 : 65535.0);
  this->Bytes = integers ? (bytes ? 1 : 2) : 4;
  this->Scale = integers ? static_cast<float>(1.0 / width) : 1.0f;
  size_t bricks = 1;
  for (int a = 0; a < 3; ++a)
  {
    this->Dims[a] = dims[a];
    this->Bricks[a] = std::max(1, (dims[a] - 1 + BrickCells - 1) / BrickCells);
    this->Last[a] = static_cast<float>(dims[a] - 1);
    this->LastCell[a] = std::max(dims[a] - 2, 0);
    bricks *= static_cast<size_t>(this->Bricks[a]);
  }
  const size_t total = bricks * BrickVoxels * this->Bytes;
  std::vector<uint8_t>().swap(this->Storage);
  this->Storage.reserve(total);
  AdviseHugePages(this->Storage.data(), total);
  this->Storage.resize(total);
  this->Voxels = this->Storage.data();

  const float* data = volume->GetData();
  const size_t sy = static_cast<size_t>(dims[0]), sz = sy * dims[1];
  const int nb = this->Bytes;
  uint8_t* out = this->Storage.data();
  vtkSMPTools::For(0, static_cast<vtkIdType>(bricks), [&](vtkIdType first, vtkIdType last) {
    for (vtkIdType brick = first; brick < last; ++brick)
    {
      const int b0 = static_cast<int>(brick % this->Bricks[0]);
      const int b1 = static_cast<int>((brick / this->Bricks[0]) % this->Bricks[1]);
      const int b2 = static_cast<int>(brick / (static_cast<vtkIdType>(this->Bricks[0]) * this->Bricks[1]));
      uint8_t* o = out + static_cast<size_t>(brick) * BrickVoxels * nb;
      for (int l2 = 0; l2 < Edge; ++l2)
      {
        const size_t k = static_cast<size_t>(std::min(BrickCells * b2 + l2, dims[2] - 1));
        for (int l1 = 0; l1 < Edge; ++l1)
        {
          const size_t j = static_cast<size_t>(std::min(BrickCells * b1 + l1, dims[1] - 1));
          for (int l0 = 0; l0 < Edge; ++l0, o += nb)
          {
            const size_t i = static_cast<size_t>(std::min(BrickCells * b0 + l0, dims[0] - 1));
            const float s = data[k * sz + j * sy + i];
            if (nb == 1)
            {
              *o = static_cast<uint8_t>(std::lround(s * width));
            }
            else if (nb == 2)
            {
              const uint16_t v = static_cast<uint16_t>(std::lround(s * width));
              std::memcpy(o, &v, sizeof v);
            }
            else
            {
              std::memcpy(o, &s, sizeof s);
            }
          }
        }
      }
    }
  });
  this->BuiltVolume = volume;
  this->BuiltFrom = volume->GetBuildTime();
  this->Modified();
  return true;
}

//------------------------------------------------------------------------------
void vtkHybridBrickedScalars::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "Dimensions: " << this->Dims[0] << " " << this->Dims[1] << " " << this->Dims[2]
     << "\n";
  os << indent << "Bricks: " << this->Bricks[0] << " " << this->Bricks[1] << " "
     << this->Bricks[2] << "\n";
  os << indent << "BytesPerVoxel: " << this->Bytes << "\n";
}
