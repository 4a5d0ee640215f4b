#include "vtkHybridScalarVolume.h"

#include "vtkDataArray.h"
#include "vtkImageData.h"
#include "vtkObjectFactory.h"
#include "vtkPointData.h"
#include "vtkSMPTools.h"

#include <cmath>
#include <limits>
#include <type_traits>

vtkStandardNewMacro(vtkHybridScalarVolume);

vtkHybridScalarVolume::vtkHybridScalarVolume() = default;
vtkHybridScalarVolume::~vtkHybridScalarVolume() = default;

//------------------------------------------------------------------------------
bool vtkHybridScalarVolume::Update(vtkImageData* image, const char* arrayName)
{
  this->Error.clear();
  if (!image)
  {
    this->Error = "no input image data";
    return false;
  }
  int dims[3];
  image->GetDimensions(dims);
  const vtkIdType count = static_cast<vtkIdType>(dims[0]) * dims[1] * dims[2];
  if (dims[0] < 1 || dims[1] < 1 || dims[2] < 1 || count == 0)
  {
    this->Error = "the input image data is empty";
    return false;
  }
  vtkDataArray* scalars = arrayName && *arrayName
    ? image->GetPointData()->GetArray(arrayName)
    : image->GetPointData()->GetScalars();
  if (!scalars)
  {
    this->Error = arrayName && *arrayName
      ? std::string("the input has no point array named \"") + arrayName + "\""
      : std::string("the input has no point scalars (cell scalars are not supported yet)");
    return false;
  }
  if (scalars->GetNumberOfTuples() != count)
  {
    this->Error = "the scalar array does not match the image dimensions";
    return false;
  }
  if (scalars->GetNumberOfComponents() != 1)
  {
    this->Error = "multi-component scalars (" + std::to_string(scalars->GetNumberOfComponents()) +
      " components) are not supported yet";
    return false;
  }
  const vtkMTimeType t = std::max(image->GetMTime(), scalars->GetMTime());
  if (t == this->InputTime && image == this->LastInput &&
    this->LastArray == (arrayName ? arrayName : "") && !this->Data.empty())
  {
    if (this->GPUFloat != this->GPUFloatBuilt ||
      (this->Input8Bit &&
        (this->GPUNearest != this->GPUNearestBuilt ||
          this->LabelBytesVoxels != this->LabelBytesVoxelsBuilt)))
    {
      // Only the GPU's format changed: convert again for it (the texture follows BuildTime).
      this->BuildGPUData(scalars);
      this->Modified();
      this->BuildTime = this->GetMTime();
    }
    return true;
  }

  // Finite range in double precision.
  struct RangeFunctor
  {
    vtkDataArray* A;
    vtkSMPThreadLocal<double> Lo, Hi;
    vtkSMPThreadLocal<vtkIdType> Bad;
    void Initialize()
    {
      this->Lo.Local() = std::numeric_limits<double>::infinity();
      this->Hi.Local() = -std::numeric_limits<double>::infinity();
      this->Bad.Local() = 0;
    }
    void operator()(vtkIdType b, vtkIdType e)
    {
      double& lo = this->Lo.Local();
      double& hi = this->Hi.Local();
      vtkIdType& bad = this->Bad.Local();
      for (vtkIdType i = b; i < e; ++i)
      {
        const double v = this->A->GetComponent(i, 0);
        if (!std::isfinite(v))
        {
          ++bad;
          continue;
        }
        lo = v < lo ? v : lo;
        hi = v > hi ? v : hi;
      }
    }
    void Reduce() {}
  } rf;
  rf.A = scalars;
  vtkSMPTools::For(0, count, rf);
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  this->NonFinite = 0;
  for (double v : rf.Lo)
  {
    lo = std::min(lo, v);
  }
  for (double v : rf.Hi)
  {
    hi = std::max(hi, v);
  }
  for (vtkIdType v : rf.Bad)
  {
    this->NonFinite += v;
  }
  if (!(lo <= hi))
  {
    this->Error = "the volume has no finite scalar value";
    return false;
  }
  if (!(hi > lo))
  {
    hi = lo + 1.0; // constant field: any value normalizes to 0
  }
  this->Range[0] = lo;
  this->Range[1] = hi;
  std::copy(dims, dims + 3, this->Dimensions);

  this->Data.resize(count);
  float* out = this->Data.data();
  const double scale = 1.0 / (hi - lo);
  vtkSMPTools::For(0, count, [&](vtkIdType b, vtkIdType e) {
    for (vtkIdType i = b; i < e; ++i)
    {
      double v = scalars->GetComponent(i, 0);
      if (std::isnan(v) || v < lo)
      {
        v = lo;
      }
      else if (v > hi)
      {
        v = hi;
      }
      out[i] = static_cast<float>((v - lo) * scale);
    }
  });
  this->BuildGPUData(scalars);
  this->InputTime = t;
  this->LastInput = image;
  this->LastArray = arrayName ? arrayName : "";
  this->Modified();
  this->BuildTime = this->GetMTime();
  return true;
}

//------------------------------------------------------------------------------
void vtkHybridScalarVolume::BuildGPUData(vtkDataArray* scalars)
{
  // 8- and 16-bit scalars go to the GPU as normalized 16-bit integers (2 bytes a voxel instead
  // of 4: less memory, faster fetches); the shader maps a fetched value v in [0, 1] back to
  // the normalized scalar with v * GPUScale + GPUBias. Everything else goes as the floats of
  // Data.
  const int type = scalars->GetDataType();
  this->InputType = type;
  const vtkIdType count = static_cast<vtkIdType>(this->Data.size());
  const double lo = this->Range[0], width = this->Range[1] - this->Range[0];
  double typeMin = 0.0, levels = 0.0;
  switch (type)
  {
    case VTK_UNSIGNED_CHAR:
      levels = 255.0;
      break;
    case VTK_CHAR:
    case VTK_SIGNED_CHAR:
      typeMin = -128.0;
      levels = 255.0;
      break;
    case VTK_UNSIGNED_SHORT:
      levels = 65535.0;
      break;
    case VTK_SHORT:
      typeMin = -32768.0;
      levels = 65535.0;
      break;
    default:
      break;
  }
  this->GPUData16.clear();
  this->GPUData8.clear();
  this->GPUFloatBuilt = this->GPUFloat;
  this->GPUNearestBuilt = this->GPUNearest;
  this->LabelBytesVoxelsBuilt = this->LabelBytesVoxels;
  this->Input8Bit = levels == 255.0;
  const bool bytes = this->Input8Bit && this->GPUNearest;
  // (s - offset) * factor into out, in parallel (whole numbers: the cast is exact).
  auto convert = [&](auto& out, double offset, double factor) {
    using T = typename std::decay<decltype(out)>::type::value_type;
    out.resize(count);
    T* o = out.data();
    vtkSMPTools::For(0, count, [&](vtkIdType b, vtkIdType e) {
      for (vtkIdType i = b; i < e; ++i)
      {
        o[i] = static_cast<T>((scalars->GetComponent(i, 0) - offset) * factor);
      }
    });
  };
  // A large label volume on a software rasterizer (see LabelBytesVoxels): 63 levels or fewer
  // (the range of 8-bit scalars holds whole numbers), each byte (s - lo) * k.
  const bool labelBytes = this->Input8Bit && !this->GPUNearest && this->GPUFloat &&
    width <= 63.0 && count >= this->LabelBytesVoxels;
  if (labelBytes)
  {
    const double k = std::floor(255.0 / width);
    this->GPUType = VTK_UNSIGNED_CHAR;
    this->GPUScale = 255.0 / (k * width);
    this->GPUBias = 0.0;
    convert(this->GPUData8, lo, k);
    return;
  }
  if (levels == 0.0 || (this->GPUFloat && !bytes))
  {
    this->GPUType = VTK_FLOAT;
    this->GPUScale = 1.0;
    this->GPUBias = 0.0;
    return;
  }
  this->GPUScale = levels / width;
  this->GPUBias = (typeMin - lo) / width;
  if (bytes)
  {
    // Fetched unfiltered, the byte comes back exactly: v = (s - typeMin) / 255.
    this->GPUType = VTK_UNSIGNED_CHAR;
    convert(this->GPUData8, typeMin, 1.0);
    return;
  }
  // 8-bit scalars go as 16-bit ones too (v * 257): some rasterizers (llvmpipe) filter 8-bit
  // textures in 8-bit arithmetic, which moves interpolated values by whole units of the data.
  this->GPUType = VTK_UNSIGNED_SHORT;
  convert(this->GPUData16, typeMin, levels == 255.0 ? 257.0 : 1.0);
}

//------------------------------------------------------------------------------
const void* vtkHybridScalarVolume::GetGPUData() const
{
  switch (this->GPUType)
  {
    case VTK_UNSIGNED_SHORT:
      return this->GPUData16.data();
    case VTK_UNSIGNED_CHAR:
      return this->GPUData8.data();
    default:
      return this->Data.data();
  }
}

//------------------------------------------------------------------------------
void vtkHybridScalarVolume::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "Dimensions: " << this->Dimensions[0] << " " << this->Dimensions[1] << " "
     << this->Dimensions[2] << "\n";
  os << indent << "Range: " << this->Range[0] << " " << this->Range[1] << "\n";
  os << indent << "NonFinite: " << this->NonFinite << "\n";
  os << indent << "GPUType: " << vtkImageScalarTypeNameMacro(this->GPUType) << "\n";
  os << indent << "GPUFloat: " << this->GPUFloat << "\n";
  os << indent << "GPUNearest: " << this->GPUNearest << "\n";
  os << indent << "LabelBytesVoxels: " << this->LabelBytesVoxels << "\n";
}
