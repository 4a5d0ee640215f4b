#include "vtkHybridReferenceIntegrator.h"

#include "vtkHybridReferenceRayKernel.h"
#include "vtkHybridReferenceTransferFunctions.h"

#include "vtkAlgorithm.h"
#include "vtkAbstractVolumeMapper.h"
#include "vtkCamera.h"
#include "vtkColorTransferFunction.h"
#include "vtkDataArray.h"
#include "vtkDoubleArray.h"
#include "vtkFloatArray.h"
#include "vtkGPUVolumeRayCastMapper.h"
#include "vtkImageData.h"
#include "vtkMatrix3x3.h"
#include "vtkMatrix4x4.h"
#include "vtkNew.h"
#include "vtkObjectFactory.h"
#include "vtkPiecewiseFunction.h"
#include "vtkPointData.h"
#include "vtkRenderer.h"
#include "vtkSmartPointer.h"
#include "vtkVolume.h"
#include "vtkVolumeMapper.h"
#include "vtkVolumeProperty.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

vtkStandardNewMacro(vtkHybridReferenceIntegrator);
vtkCxxSetObjectMacro(vtkHybridReferenceIntegrator, VolumeProperty, vtkVolumeProperty);
vtkCxxSetObjectMacro(vtkHybridReferenceIntegrator, VolumeMatrix, vtkMatrix4x4);
vtkCxxSetObjectMacro(vtkHybridReferenceIntegrator, Camera, vtkCamera);

using namespace vtkHybridReferenceDetail;


//------------------------------------------------------------------------------
vtkHybridReferenceIntegrator::vtkHybridReferenceIntegrator()
{
  this->Input = nullptr;
  this->VolumeProperty = nullptr;
  this->VolumeMatrix = nullptr;
  this->Camera = nullptr;
  this->Size[0] = this->Size[1] = 256;
  this->Background[0] = this->Background[1] = this->Background[2] = 0.0;
  this->BlendMode = vtkVolumeMapper::COMPOSITE_BLEND;
  this->Tolerance = 1e-4;
  this->FixedStep = 0.0;
  this->FixedStepOffset = 0.0;
  this->SampleDistance = 1.0;
  this->AverageIPScalarRange[0] = VTK_FLOAT_MIN;
  this->AverageIPScalarRange[1] = VTK_FLOAT_MAX;
  this->ClipToFarPlane = 1;
  this->MaximumSubdivisionLevel = 40;
  this->OutputScalarType = VTK_FLOAT;
  this->Output = vtkImageData::New();
  this->ErrorImage = vtkImageData::New();
  this->RenderTimeMs = 0.0;
  this->NumberOfEvaluations = 0;
  this->NumberOfRays = 0;
  this->NumberOfCells = 0;
  this->MaxEstimatedError = 0.0;
  this->NumberOfUnconvergedRays = 0;
}

//------------------------------------------------------------------------------
vtkHybridReferenceIntegrator::~vtkHybridReferenceIntegrator()
{
  this->SetInputData(nullptr);
  this->SetVolumeProperty(nullptr);
  this->SetVolumeMatrix(nullptr);
  this->SetCamera(nullptr);
  this->Output->Delete();
  this->ErrorImage->Delete();
}

//------------------------------------------------------------------------------
void vtkHybridReferenceIntegrator::SetInputData(vtkImageData* input)
{
  vtkSetObjectBodyMacro(Input, vtkImageData, input);
}

//------------------------------------------------------------------------------
vtkImageData* vtkHybridReferenceIntegrator::GetOutput()
{
  return this->Output;
}

//------------------------------------------------------------------------------
vtkImageData* vtkHybridReferenceIntegrator::GetErrorImage()
{
  return this->ErrorImage;
}

//------------------------------------------------------------------------------
int vtkHybridReferenceIntegrator::Render()
{
  const auto start = std::chrono::steady_clock::now();
  this->Output->Initialize();
  this->ErrorImage->Initialize();
  this->NumberOfEvaluations = 0;
  this->NumberOfRays = 0;
  this->NumberOfCells = 0;
  this->MaxEstimatedError = 0.0;
  this->NumberOfUnconvergedRays = 0;
  this->RenderTimeMs = 0.0;

  // --- Validation: a clear error and an empty output.
  if (!this->Input)
  {
    vtkErrorMacro("Render: no input image (SetInputData).");
    return 0;
  }
  vtkDataArray* scalars = this->Input->GetPointData()->GetScalars();
  if (!scalars)
  {
    vtkErrorMacro("Render: the input image has no point scalars.");
    return 0;
  }
  if (!this->VolumeProperty)
  {
    vtkErrorMacro("Render: no volume property (SetVolumeProperty).");
    return 0;
  }
  if (!this->Camera)
  {
    vtkErrorMacro("Render: no camera (SetCamera).");
    return 0;
  }
  if (this->Size[0] <= 0 || this->Size[1] <= 0)
  {
    vtkErrorMacro("Render: invalid size " << this->Size[0] << " x " << this->Size[1] << ".");
    return 0;
  }
  if (!(this->Tolerance > 0.0) || !std::isfinite(this->Tolerance))
  {
    vtkErrorMacro("Render: Tolerance must be positive and finite, not " << this->Tolerance << ".");
    return 0;
  }
  if (!(this->FixedStep >= 0.0) || !std::isfinite(this->FixedStep))
  {
    vtkErrorMacro("Render: FixedStep must be >= 0 and finite, not " << this->FixedStep << ".");
    return 0;
  }
  if (this->OutputScalarType != VTK_FLOAT && this->OutputScalarType != VTK_DOUBLE)
  {
    vtkErrorMacro("Render: OutputScalarType must be VTK_FLOAT or VTK_DOUBLE.");
    return 0;
  }
  if (!(this->FixedStepOffset >= 0.0 && this->FixedStepOffset < 1.0))
  {
    vtkErrorMacro("Render: FixedStepOffset must be in [0, 1), not " << this->FixedStepOffset << ".");
    return 0;
  }
  Blend mode;
  switch (this->BlendMode)
  {
    case vtkVolumeMapper::COMPOSITE_BLEND:
      mode = Blend::Composite;
      break;
    case vtkVolumeMapper::MAXIMUM_INTENSITY_BLEND:
      mode = Blend::Maximum;
      break;
    case vtkVolumeMapper::MINIMUM_INTENSITY_BLEND:
      mode = Blend::Minimum;
      break;
    case vtkVolumeMapper::AVERAGE_INTENSITY_BLEND:
      mode = Blend::Average;
      break;
    case vtkVolumeMapper::ADDITIVE_BLEND:
      mode = Blend::Additive;
      break;
    default:
      vtkErrorMacro("Render: unsupported blend mode " << this->BlendMode
                                                      << " (composite, maximum, minimum, average "
                                                         "or additive).");
      return 0;
  }
  if (mode == Blend::Additive && this->FixedStep == 0.0 &&
    (!(this->SampleDistance > 0.0) || !std::isfinite(this->SampleDistance)))
  {
    vtkErrorMacro("Render: SampleDistance must be positive for the additive blend mode.");
    return 0;
  }
  vtkVolumeProperty* prop = this->VolumeProperty;
  if (prop->GetTransferFunctionMode() != vtkVolumeProperty::TF_1D)
  {
    vtkErrorMacro("Render: only 1D transfer functions are supported.");
    return 0;
  }
  const double unit = prop->GetScalarOpacityUnitDistance(0);
  if (!(unit > 0.0) || !std::isfinite(unit))
  {
    vtkErrorMacro("Render: ScalarOpacityUnitDistance must be positive, not " << unit << ".");
    return 0;
  }
  if (prop->GetShade(0) || prop->HasGradientOpacity(0))
  {
    vtkWarningMacro("Render: the reference integrator ignores shading and gradient opacity "
                    "(unshaded emission-absorption model).");
  }
  if (scalars->GetNumberOfComponents() > 1)
  {
    vtkWarningMacro("Render: the input scalars have " << scalars->GetNumberOfComponents()
                                                      << " components; component 0 is used.");
  }

  // --- Transfer functions.
  vtkHybridReferenceTransferFunctions tf;
  std::string tfError;
  vtkColorTransferFunction* color = nullptr;
  vtkPiecewiseFunction* gray = nullptr;
  if (prop->GetColorChannels(0) == 1)
  {
    gray = prop->GetGrayTransferFunction(0);
  }
  else
  {
    color = prop->GetRGBTransferFunction(0);
  }
  if (!tf.Initialize(prop->GetScalarOpacity(0), color, gray, &tfError))
  {
    vtkErrorMacro("Render: " << tfError << ".");
    return 0;
  }

  // --- Geometry: world from extent-relative index, then its inverse.
  Setup s;
  int extent[6];
  this->Input->GetExtent(extent);
  for (int a = 0; a < 3; ++a)
  {
    s.Dims[a] = extent[2 * a + 1] - extent[2 * a] + 1;
  }
  const vtkIdType nc = scalars->GetNumberOfComponents();
  if (static_cast<vtkIdType>(s.Dims[0]) * s.Dims[1] * s.Dims[2] != scalars->GetNumberOfTuples())
  {
    vtkErrorMacro("Render: the scalars do not match the image extent.");
    return 0;
  }
  s.Inc[0] = nc;
  s.Inc[1] = nc * s.Dims[0];
  s.Inc[2] = nc * s.Dims[0] * s.Dims[1];
  vtkNew<vtkMatrix4x4> indexToWorld;
  {
    const double* spacing = this->Input->GetSpacing();
    const double* origin = this->Input->GetOrigin();
    vtkMatrix3x3* dir = this->Input->GetDirectionMatrix();
    vtkNew<vtkMatrix4x4> physical;
    for (int r = 0; r < 3; ++r)
    {
      double o = origin[r];
      for (int c = 0; c < 3; ++c)
      {
        const double m = dir->GetElement(r, c) * spacing[c];
        physical->SetElement(r, c, m);
        o += m * extent[2 * c];
      }
      physical->SetElement(r, 3, o);
    }
    if (this->VolumeMatrix)
    {
      vtkMatrix4x4::Multiply4x4(this->VolumeMatrix, physical, indexToWorld);
    }
    else
    {
      indexToWorld->DeepCopy(physical);
    }
  }
  if (indexToWorld->GetElement(3, 0) != 0.0 || indexToWorld->GetElement(3, 1) != 0.0 ||
    indexToWorld->GetElement(3, 2) != 0.0 || indexToWorld->GetElement(3, 3) != 1.0)
  {
    vtkErrorMacro("Render: the volume matrix must be affine.");
    return 0;
  }
  const double det = indexToWorld->Determinant();
  if (!(std::fabs(det) > 0.0) || !std::isfinite(det))
  {
    vtkErrorMacro("Render: singular volume geometry (zero spacing or singular matrix).");
    return 0;
  }
  vtkNew<vtkMatrix4x4> worldToIndex;
  vtkMatrix4x4::Invert(indexToWorld, worldToIndex);

  const double aspect = static_cast<double>(this->Size[0]) / this->Size[1];
  vtkNew<vtkMatrix4x4> ndcToWorld;
  vtkMatrix4x4::Invert(this->Camera->GetCompositeProjectionTransformMatrix(aspect, -1, 1), ndcToWorld);
  for (int r = 0; r < 4; ++r)
  {
    for (int c = 0; c < 4; ++c)
    {
      s.WorldFromNDC[4 * r + c] = ndcToWorld->GetElement(r, c);
      s.IndexFromWorld[4 * r + c] = worldToIndex->GetElement(r, c);
      if (!std::isfinite(s.WorldFromNDC[4 * r + c]))
      {
        vtkErrorMacro("Render: the camera's projection cannot be inverted.");
        return 0;
      }
    }
  }

  // --- Fixed step: refuse a sample count that could not finish.
  if (this->FixedStep > 0.0)
  {
    double diag2 = 0.0;
    for (int a = 0; a < 3; ++a)
    {
      double col = 0.0;
      for (int r = 0; r < 3; ++r)
      {
        col += std::fabs(indexToWorld->GetElement(r, a)) * (s.Dims[a] - 1);
      }
      diag2 += col * col;
    }
    if (std::sqrt(diag2) / this->FixedStep > 1e9)
    {
      vtkErrorMacro("Render: FixedStep " << this->FixedStep
                                         << " needs more than 1e9 samples per ray.");
      return 0;
    }
  }

  // --- Scalar normalization (average / additive): finite range of component 0.
  double range[2] = { 0.0, 0.0 };
  scalars->GetFiniteRange(range, 0);

  // --- Non-finite voxels, the project's convention (the mapper's too): NaN and -Inf become
  // the lowest finite value, +Inf the highest, before any interpolation.
  // (A volume without any finite value stays as it is: every cell empty, the background.)
  vtkSmartPointer<vtkDataArray> cleaned;
  if ((scalars->GetDataType() == VTK_FLOAT || scalars->GetDataType() == VTK_DOUBLE) &&
    range[0] <= range[1])
  {
    const vtkIdType n = scalars->GetNumberOfTuples();
    for (vtkIdType i = 0; i < n; ++i)
    {
      const double v = scalars->GetComponent(i, 0);
      if (std::isfinite(v))
      {
        continue;
      }
      if (!cleaned)
      {
        cleaned = vtkSmartPointer<vtkDataArray>::Take(scalars->NewInstance());
        cleaned->DeepCopy(scalars);
      }
      cleaned->SetComponent(i, 0, v > 0.0 ? range[1] : range[0]);
    }
    if (cleaned)
    {
      scalars = cleaned;
    }
  }
  s.ScalarMin = range[0];
  s.ScalarInvWidth = (range[1] > range[0]) ? 1.0 / (range[1] - range[0]) : 0.0;
  if (mode == Blend::Average)
  {
    tf.AddBreakpoint(this->AverageIPScalarRange[0]);
    tf.AddBreakpoint(this->AverageIPScalarRange[1]);
  }

  s.TF = &tf;
  s.Mode = mode;
  s.Nearest = prop->GetInterpolationType() == VTK_NEAREST_INTERPOLATION;
  s.UnitDistance = unit;
  s.Tolerance = this->Tolerance;
  s.FixedStep = this->FixedStep;
  s.FixedStepOffset = this->FixedStepOffset;
  s.SampleDistance = this->SampleDistance;
  s.AverageRange[0] = this->AverageIPScalarRange[0];
  s.AverageRange[1] = this->AverageIPScalarRange[1];
  s.ErrorWeight = std::max(1.0, tf.GetMaximumColor());
  for (int c = 0; c < 3; ++c)
  {
    s.Background[c] = this->Background[c];
    s.ErrorWeight = std::max(s.ErrorWeight, std::fabs(this->Background[c]));
  }
  s.MaximumLevel = this->MaximumSubdivisionLevel;
  s.ClipFar = this->ClipToFarPlane != 0;
  s.Width = this->Size[0];
  s.Height = this->Size[1];

  // --- Integrate (in double; converted to OutputScalarType at the end).
  const vtkIdType npix = static_cast<vtkIdType>(s.Width) * s.Height;
  std::vector<double> rgba(4 * npix), error(npix, 0.0);
  Counters total;
  const bool thin = s.Dims[0] < 2 || s.Dims[1] < 2 || s.Dims[2] < 2;
  if (thin)
  {
    // No thickness: every ray misses.
    for (vtkIdType p = 0; p < npix; ++p)
    {
      for (int c = 0; c < 3; ++c)
      {
        rgba[4 * p + c] = s.Background[c];
      }
      rgba[4 * p + 3] = 0.0;
    }
  }
  else
  {
    void* raw = scalars->GetVoidPointer(0);
    switch (scalars->GetDataType())
    {
      vtkTemplateMacro(
        RunKernel<VTK_TT>(s, static_cast<const VTK_TT*>(raw), rgba.data(), error.data(), total));
      default:
        vtkErrorMacro("Render: unsupported scalar type " << scalars->GetDataTypeAsString() << ".");
        return 0;
    }
  }
  vtkSmartPointer<vtkDataArray> rgbaArray;
  vtkSmartPointer<vtkDataArray> errorArray;
  if (this->OutputScalarType == VTK_DOUBLE)
  {
    rgbaArray = vtkSmartPointer<vtkDoubleArray>::New();
    errorArray = vtkSmartPointer<vtkDoubleArray>::New();
  }
  else
  {
    rgbaArray = vtkSmartPointer<vtkFloatArray>::New();
    errorArray = vtkSmartPointer<vtkFloatArray>::New();
  }
  rgbaArray->SetName("RGBA");
  rgbaArray->SetNumberOfComponents(4);
  rgbaArray->SetNumberOfTuples(npix);
  errorArray->SetName("EstimatedError");
  errorArray->SetNumberOfComponents(1);
  errorArray->SetNumberOfTuples(npix);
  for (vtkIdType p = 0; p < npix; ++p)
  {
    rgbaArray->SetTuple(p, &rgba[4 * p]);
    errorArray->SetTuple1(p, error[p]);
  }

  // --- Publish.
  this->Output->SetDimensions(s.Width, s.Height, 1);
  this->Output->GetPointData()->SetScalars(rgbaArray);
  this->ErrorImage->SetDimensions(s.Width, s.Height, 1);
  this->ErrorImage->GetPointData()->SetScalars(errorArray);
  this->NumberOfEvaluations = total.Evaluations;
  this->NumberOfRays = total.Rays;
  this->NumberOfCells = total.Cells;
  this->MaxEstimatedError = total.MaxError;
  this->NumberOfUnconvergedRays = total.Unconverged;
  this->RenderTimeMs =
    std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  return 1;
}

//------------------------------------------------------------------------------
int vtkHybridReferenceIntegrator::SetInputsFromVolume(vtkRenderer* renderer, vtkVolume* volume)
{
  if (!renderer || !volume)
  {
    vtkErrorMacro("SetInputsFromVolume: renderer and volume are required.");
    return 0;
  }
  vtkAbstractVolumeMapper* mapper = volume->GetMapper();
  if (!mapper)
  {
    vtkErrorMacro("SetInputsFromVolume: the volume has no mapper.");
    return 0;
  }
  if (mapper->GetNumberOfInputConnections(0) > 0)
  {
    if (vtkAlgorithm* producer = mapper->GetInputAlgorithm(0, 0))
    {
      producer->Update();
    }
  }
  vtkImageData* image = vtkImageData::SafeDownCast(mapper->GetInputDataObject(0, 0));
  if (!image)
  {
    vtkErrorMacro("SetInputsFromVolume: the mapper's input is not a vtkImageData.");
    return 0;
  }
  if (!volume->GetProperty())
  {
    vtkErrorMacro("SetInputsFromVolume: the volume has no property.");
    return 0;
  }
  this->SetInputData(image);
  this->SetVolumeProperty(volume->GetProperty());
  this->SetVolumeMatrix(volume->GetMatrix());
  this->SetCamera(renderer->GetActiveCamera());
  this->SetBackground(renderer->GetBackground());
  if (vtkVolumeMapper* vm = vtkVolumeMapper::SafeDownCast(mapper))
  {
    this->SetBlendMode(vm->GetBlendMode());
    this->SetAverageIPScalarRange(vm->GetAverageIPScalarRange());
  }
  if (vtkGPUVolumeRayCastMapper* gm = vtkGPUVolumeRayCastMapper::SafeDownCast(mapper))
  {
    this->SetSampleDistance(gm->GetSampleDistance());
  }
  return 1;
}

//------------------------------------------------------------------------------
int vtkHybridReferenceIntegrator::RenderFromVolume(
  vtkRenderer* renderer, vtkVolume* volume, int width, int height)
{
  if (!this->SetInputsFromVolume(renderer, volume))
  {
    this->Output->Initialize();
    this->ErrorImage->Initialize();
    return 0;
  }
  this->SetSize(width, height);
  return this->Render();
}

//------------------------------------------------------------------------------
void vtkHybridReferenceIntegrator::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "Input: " << this->Input << "\n";
  os << indent << "VolumeProperty: " << this->VolumeProperty << "\n";
  os << indent << "VolumeMatrix: " << this->VolumeMatrix << "\n";
  os << indent << "Camera: " << this->Camera << "\n";
  os << indent << "Size: " << this->Size[0] << " x " << this->Size[1] << "\n";
  os << indent << "Background: " << this->Background[0] << ", " << this->Background[1] << ", "
     << this->Background[2] << "\n";
  os << indent << "BlendMode: " << this->BlendMode << "\n";
  os << indent << "Tolerance: " << this->Tolerance << "\n";
  os << indent << "FixedStep: " << this->FixedStep << "\n";
  os << indent << "FixedStepOffset: " << this->FixedStepOffset << "\n";
  os << indent << "SampleDistance: " << this->SampleDistance << "\n";
  os << indent << "AverageIPScalarRange: " << this->AverageIPScalarRange[0] << ", "
     << this->AverageIPScalarRange[1] << "\n";
  os << indent << "ClipToFarPlane: " << this->ClipToFarPlane << "\n";
  os << indent << "MaximumSubdivisionLevel: " << this->MaximumSubdivisionLevel << "\n";
  os << indent << "OutputScalarType: " << this->OutputScalarType << "\n";
  os << indent << "Output: " << this->Output << "\n";
  os << indent << "ErrorImage: " << this->ErrorImage << "\n";
  os << indent << "RenderTimeMs: " << this->RenderTimeMs << "\n";
  os << indent << "NumberOfEvaluations: " << this->NumberOfEvaluations << "\n";
  os << indent << "NumberOfRays: " << this->NumberOfRays << "\n";
  os << indent << "NumberOfCells: " << this->NumberOfCells << "\n";
  os << indent << "MaxEstimatedError: " << this->MaxEstimatedError << "\n";
  os << indent << "NumberOfUnconvergedRays: " << this->NumberOfUnconvergedRays << "\n";
}
