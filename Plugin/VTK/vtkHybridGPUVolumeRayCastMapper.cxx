#include "vtkHybridGPUVolumeRayCastMapper.h"

#include "vtkCallbackCommand.h"
#include "vtkCommand.h"
#include "vtkDataArray.h"
#include "vtkHybridVolumeCompatibility.h"
#include "vtkHybridVolumeRayCastMapper.h"
#include "vtkImageData.h"
#include "vtkMatrix4x4.h"
#include "vtkObjectFactory.h"
#include "vtkPointData.h"
#include "vtkVolume.h"
#include "vtkVolumeProperty.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <unistd.h> // getpid

vtkStandardNewMacro(vtkHybridGPUVolumeRayCastMapper);

namespace
{
std::string JSONString(const std::string& text)
{
  std::ostringstream out;
  out << '"';
  for (const char c : text)
  {
    switch (c)
    {
      case '"':
        out << "\\\"";
        break;
      case '\\':
        out << "\\\\";
        break;
      case '\n':
        out << "\\n";
        break;
      default:
        if (static_cast<unsigned char>(c) < 0x20)
        {
          out << ' ';
        }
        else
        {
          out << c;
        }
    }
  }
  out << '"';
  return out.str();
}
}

//------------------------------------------------------------------------------
vtkHybridGPUVolumeRayCastMapper::vtkHybridGPUVolumeRayCastMapper()
{
  // The hybrid mapper's errors become the reason of a fallback, not a printed error.
  this->ErrorCatcher->SetCallback(&vtkHybridGPUVolumeRayCastMapper::CatchError);
  this->ErrorCatcher->SetClientData(this);
  this->Hybrid->AddObserver(vtkCommand::ErrorEvent, this->ErrorCatcher);
}

vtkHybridGPUVolumeRayCastMapper::~vtkHybridGPUVolumeRayCastMapper()
{
  this->Hybrid->RemoveObserver(this->ErrorCatcher);
}

//------------------------------------------------------------------------------
void vtkHybridGPUVolumeRayCastMapper::CatchError(
  vtkObject*, unsigned long, void* clientData, void* callData)
{
  auto* self = static_cast<vtkHybridGPUVolumeRayCastMapper*>(clientData);
  self->HybridError = callData ? static_cast<const char*>(callData) : "unknown error";
}

//------------------------------------------------------------------------------
vtkHybridVolumeRayCastMapper* vtkHybridGPUVolumeRayCastMapper::GetHybridMapper()
{
  return this->Hybrid;
}

//------------------------------------------------------------------------------
void vtkHybridGPUVolumeRayCastMapper::GPURender(vtkRenderer* ren, vtkVolume* vol)
{
  std::string reason = this->ForceFallback
    ? std::string("ForceFallback is on")
    : vtkHybridVolumeCompatibility::Check(this, ren, vol);
  if (reason.empty() && !this->FailureReason.empty())
  {
    if (this->GetStateTime(vol) == this->FailureTime)
    {
      reason = this->FailureReason; // nothing changed since the hybrid mapper failed
    }
    else
    {
      this->FailureReason.clear();
    }
  }
  if (reason.empty())
  {
    this->ConfigureHybrid(vol);
    this->HybridError.clear();
    this->Hybrid->Render(ren, vol);
    const std::string error =
      !this->Hybrid->GetLastError().empty() ? this->Hybrid->GetLastError() : this->HybridError;
    if (error.empty())
    {
      this->FinishFrame(reason);
      return;
    }
    reason = "the hybrid mapper failed: " + error;
    this->FailureReason = reason;
    this->FailureTime = this->GetStateTime(vol);
  }
  this->FinishFrame(reason);
  this->Superclass::GPURender(ren, vol);
}

//------------------------------------------------------------------------------
void vtkHybridGPUVolumeRayCastMapper::ConfigureHybrid(vtkVolume* vol)
{
  vtkHybridVolumeRayCastMapper* hybrid = this->Hybrid;
  vtkImageData* input = vtkImageData::SafeDownCast(this->GetInputDataObject(0, 0));
  vtkImageData* copy = vtkImageData::SafeDownCast(hybrid->GetInput());
  if (!copy)
  {
    vtkNew<vtkImageData> created; // owned by the hybrid mapper's own trivial producer
    hybrid->SetInputData(created);
    copy = created;
    this->CopiedInput = nullptr;
  }
  // A new input object, or the same one modified (its arrays included): copy again. (The
  // pointer alone would not do: a new input may reuse a freed one's address, but its
  // modification time is then newer than the one recorded.)
  if (this->CopiedInput != input || this->CopiedInputTime != input->GetMTime())
  {
    copy->ShallowCopy(input);
    this->CopiedInput = input;
    this->CopiedInputTime = input->GetMTime();
  }
  // The array: the input's active point scalars, or the same array by name.
  vtkDataArray* scalars = vtkHybridVolumeCompatibility::FindPointScalars(this);
  if (scalars == input->GetPointData()->GetScalars())
  {
    hybrid->SetScalarMode(VTK_SCALAR_MODE_DEFAULT);
  }
  else
  {
    hybrid->SetScalarMode(VTK_SCALAR_MODE_USE_POINT_FIELD_DATA);
    if (hybrid->GetArrayAccessMode() != VTK_GET_ARRAY_BY_NAME || !hybrid->GetArrayName() ||
      std::string(hybrid->GetArrayName()) != scalars->GetName())
    {
      hybrid->SelectScalarArray(scalars->GetName());
    }
  }
  hybrid->SetBlendMode(this->GetBlendMode());
  hybrid->SetCropping(this->GetCropping());
  hybrid->SetCroppingRegionFlags(this->GetCroppingRegionFlags());
  hybrid->SetCroppingRegionPlanes(this->GetCroppingRegionPlanes());
  hybrid->SetClippingPlanes(this->GetClippingPlanes());
  hybrid->SetAverageIPScalarRange(this->GetAverageIPScalarRange());
  hybrid->SetUseJittering(this->GetUseJittering() != 0);
  hybrid->SetAutoAdjustSampleDistances(false);
  hybrid->SetSampleDistance(this->ComputeSampleDistance(input, vol));
  // As vtkOpenGLGPUVolumeRayCastMapper: ImageSampleDistance when the sample distances are not
  // adjusted automatically, else a ray grid that follows the render time allotted to the volume
  // (between the minimum and the maximum image sample distance; a still render gets the
  // minimum).
  hybrid->SetImageSampleDistance(
    this->AutoAdjustSampleDistances ? 1.0 : static_cast<double>(this->ImageSampleDistance));
  hybrid->SetAutoAdjustImageSampleDistances(this->AutoAdjustSampleDistances != 0);
  hybrid->SetMinimumImageSampleDistance(this->MinimumImageSampleDistance);
  hybrid->SetMaximumImageSampleDistance(this->MaximumImageSampleDistance);
}

//------------------------------------------------------------------------------
double vtkHybridGPUVolumeRayCastMapper::ComputeSampleDistance(vtkImageData* input, vtkVolume* vol)
{
  double spacing[3];
  input->GetSpacing(spacing);
  // The smallest voxel edge in world units (the volume's scale included).
  vtkMatrix4x4* m = vol->GetMatrix();
  double smallest = VTK_DOUBLE_MAX;
  for (int c = 0; c < 3; ++c)
  {
    double n = 0.0;
    for (int r = 0; r < 3; ++r)
    {
      n += m->GetElement(r, c) * m->GetElement(r, c);
    }
    smallest = std::min(smallest, std::fabs(spacing[c]) * std::sqrt(n));
  }
  double d = this->SampleDistance;
  if (this->AutoAdjustSampleDistances)
  {
    d = smallest;
  }
  else if (this->LockSampleDistanceToInputSpacing)
  {
    int extent[6];
    input->GetExtent(extent);
    d = this->SpacingAdjustedSampleDistance(spacing, extent);
  }
  if (!(d > 0.0) || !std::isfinite(d))
  {
    d = smallest > 0.0 && std::isfinite(smallest) ? smallest : 1.0;
  }
  return d;
}

//------------------------------------------------------------------------------
vtkMTimeType vtkHybridGPUVolumeRayCastMapper::GetStateTime(vtkVolume* vol)
{
  vtkMTimeType t = this->GetMTime();
  if (vtkDataObject* input = this->GetInputDataObject(0, 0))
  {
    t = std::max(t, input->GetMTime());
  }
  if (vol->GetProperty())
  {
    t = std::max(t, vol->GetProperty()->GetMTime());
  }
  return t;
}

//------------------------------------------------------------------------------
void vtkHybridGPUVolumeRayCastMapper::FinishFrame(const std::string& reason)
{
  this->Rendered = true;
  if (vtkImageData* input = vtkImageData::SafeDownCast(this->GetInputDataObject(0, 0)))
  {
    input->GetExtent(this->LastInputExtent);
  }
  this->LastFrameWasHybrid = reason.empty();
  this->FallbackReason = reason;
  if (!reason.empty() && !this->ForceFallback && reason != this->WarnedReason)
  {
    vtkWarningMacro(<< "hybrid ray casting cannot render this volume (" << reason
                    << "); VTK's vtkOpenGLGPUVolumeRayCastMapper renders it instead.");
    this->WarnedReason = reason;
    ++this->NumberOfFallbackWarnings;
  }
  const char* log = std::getenv("HYBRIDVR_FRAME_LOG");
  if (log && *log)
  {
    std::string path = log;
    const size_t p = path.find("%p");
    if (p != std::string::npos)
    {
      path.replace(p, 2, std::to_string(static_cast<long>(getpid())));
    }
    std::ofstream out(path, std::ios::app);
    out << this->GetFrameStatisticsJSON() << "\n";
  }
}

//------------------------------------------------------------------------------
std::string vtkHybridGPUVolumeRayCastMapper::GetFrameStatisticsJSON() const
{
  if (!this->Rendered)
  {
    return "{}";
  }
  // What this class adds: the extent rendered and the hybrid mapper's settings.
  vtkHybridVolumeRayCastMapper* h = this->Hybrid;
  std::ostringstream added;
  added << "\"input_extent\": [";
  for (int i = 0; i < 6; ++i)
  {
    added << (i ? ", " : "") << this->LastInputExtent[i];
  }
  added << "], \"settings\": {\"slab_steps\": " << h->GetSlabSteps()
        << ", \"tile_size\": " << h->GetTileSize()
        << ", \"auto_balance\": " << (h->GetAutoBalance() ? "true" : "false")
        << ", \"hole_prediction\": " << (h->GetHolePrediction() ? "true" : "false")
        << ", \"sample_distance\": " << h->GetSampleDistance()
        << ", \"image_sample_distance\": " << h->GetImageSampleDistance()
        << ", \"reconstruction_filter\": \""
        << (h->GetReconstructionFilter() == vtkHybridVolumeRayCastMapper::RECONSTRUCTION_FILTER_OFF
               ? "off"
               : h->GetReconstructionFilter() ==
                   vtkHybridVolumeRayCastMapper::RECONSTRUCTION_FILTER_FIXED
               ? "fixed"
               : "automatic")
        << "\", \"reconstruction_filter_weight\": " << h->GetReconstructionFilterWeight()
        << ", \"cpu_compositing\": \""
        << (h->GetCPUCompositing() == vtkHybridVolumeRayCastMapper::CPU_COMPOSITING_OFF ? "off"
               : h->GetCPUCompositing() == vtkHybridVolumeRayCastMapper::CPU_COMPOSITING_ALWAYS
               ? "always"
               : "automatic")
        << "\"}";
  if (this->LastFrameWasHybrid)
  {
    // The hybrid mapper's object, with those added at the end.
    std::string json = h->GetFrameStatisticsJSON();
    const size_t close = json.rfind('}');
    if (close != std::string::npos)
    {
      json.insert(close, ", " + added.str());
    }
    return json;
  }
  return "{\"mapper\": \"vtk-gpu\", \"fallback\": " + JSONString(this->FallbackReason) + ", " +
    added.str() + "}";
}

//------------------------------------------------------------------------------
void vtkHybridGPUVolumeRayCastMapper::ReleaseGraphicsResources(vtkWindow* window)
{
  this->Hybrid->ReleaseGraphicsResources(window);
  this->Superclass::ReleaseGraphicsResources(window);
}

//------------------------------------------------------------------------------
void vtkHybridGPUVolumeRayCastMapper::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "ForceFallback: " << this->ForceFallback << "\n";
  os << indent << "LastFrameWasHybrid: " << this->LastFrameWasHybrid << "\n";
  os << indent << "FallbackReason: " << this->FallbackReason << "\n";
  os << indent << "NumberOfFallbackWarnings: " << this->NumberOfFallbackWarnings << "\n";
  os << indent << "HybridMapper:\n";
  this->Hybrid->PrintSelf(os, indent.GetNextIndent());
}
