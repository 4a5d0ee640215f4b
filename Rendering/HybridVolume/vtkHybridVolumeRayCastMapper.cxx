#include "vtkHybridVolumeRayCastMapper.h"

#include "vtkCamera.h"
#include "vtkCommand.h"
#include "vtkHybridCPUCompositor.h"
#include "vtkHybridHolePredictor.h"
#include "vtkHybridLighting.h"
#include "vtkHybridMacroCellGrid.h"
#include "vtkHybridPreIntegrationTable.h"
#include "vtkHybridRayCastPasses.h"
#include "vtkHybridRayGenerator.h"
#include "vtkHybridRayGridGovernor.h"
#include "vtkHybridRayTile.h"
#include "vtkHybridScalarVolume.h"
#include "vtkHybridShaderComposer.h"
#include "vtkHybridStageGovernor.h"
#include "vtkHybridTileScheduler.h"
#include "vtkHybridTransferFunctionTable.h"
#include "vtkImageData.h"
#include "vtkMatrix3x3.h"
#include "vtkLogger.h"
#include "vtkMatrix4x4.h"
#include "vtkObjectFactory.h"
#include "vtkOpenGLRenderWindow.h"
#include "vtkPlane.h"
#include "vtkPlaneCollection.h"
#include "vtkPropCollection.h"
#include "vtkRenderer.h"
#include "vtkVolume.h"
#include "vtkVolumeProperty.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <sstream>

vtkStandardNewMacro(vtkHybridVolumeRayCastMapper);

namespace
{
using Clock = std::chrono::steady_clock;
double Ms(Clock::time_point a, Clock::time_point b)
{
  return std::chrono::duration<double, std::milli>(b - a).count();
}
void ToArray(vtkMatrix4x4* m, double out[16])
{
  for (int r = 0; r < 4; ++r)
  {
    for (int c = 0; c < 4; ++c)
    {
      out[4 * r + c] = m->GetElement(r, c);
    }
  }
}
}

// Everything one frame works with, handed from stage to stage.
struct vtkHybridVolumeRayCastMapper::Frame
{
  vtkRenderer* Renderer = nullptr;
  vtkVolume* Volume = nullptr;
  vtkOpenGLRenderWindow* Window = nullptr;
  vtkImageData* Input = nullptr;
  vtkVolumeProperty* Property = nullptr;
  int Blend = 0;
  bool Linear = true;
  int Width = 0, Height = 0, X0 = 0, Y0 = 0; // the viewport
  int RayWidth = 0, RayHeight = 0; // the ray grid (the viewport unless ImageSampleDistance > 1)
  int Rect[4] = { 0, 0, 0, 0 };  // the volume's screen rectangle in the ray grid
  int Drawn[4] = { 0, 0, 0, 0 }; // the drawn tiles' bounding rectangle (ray grid)
  vtkHybridShaderFeatures Features;
  double NDCToWorld[16];
  double WorldToIndex[16];
  vtkHybridShadingParameters Shading;
  int Classify = -1;
  std::vector<float> Depth;
  std::vector<double> Planes;
  double CropPlanes[6] = { 0, 0, 0, 0, 0, 0 };
  bool Cropping = false;
  vtkHybridRayParameters Rays;
  double TauMax = 0.0;
  bool CanPredict = false, Predict = false;
  bool CanTile = false, Tile = false;
  bool CanTrim = false;
  bool CanSplit = false, Split = true;
  bool CanCPU = false, CPU = false; // the CPU composites this frame's rays (CPUCompositing)
  bool NoOverlap = false; // the overlap stages (split at N, tiling) are left out (see ChooseStages)
  bool NeedsComposite = false; // the filter or a coarser ray grid: the composite pass has work
  int SlabSteps = 128; // N of this frame
  bool Holes = false;
  bool Resolved = false;     // one-pass tiles write final colours for the composite pass
  double VoxelSize = 1.0;    // the smallest world spacing of the voxels
  double Diagonal = 0.0;     // the volume's bounding box diagonal (world)
  double FilterWeight = 0.0; // the composite's reconstruction filter (0: none)
  bool GPUStarted = false;
  int ProgramsBuilt = 0; // the passes' count of compiled shaders when the frame began
  bool Done = false; // nothing (more) to draw: the frame is complete
  Clock::time_point Start;
  vtkHybridFrameStatistics St;
};

//------------------------------------------------------------------------------
vtkHybridVolumeRayCastMapper::vtkHybridVolumeRayCastMapper()
{
  // Both start off (the cheaper guess on most machines); the governor measures the other arm.
  this->PredictionKnob = this->Governor->AddKnob("hole_prediction", false);
  this->TilingKnob = this->Governor->AddKnob("tiling", false);
  this->TrimmingKnob = this->Governor->AddKnob("span_trimming", true);
  this->SplitKnob = this->Governor->AddKnob("slab_split", false);
  this->CPUKnob = this->Governor->AddKnob("cpu_compositing", false);
  this->Governor->SetExploitationFrames(150);
}

vtkHybridVolumeRayCastMapper::~vtkHybridVolumeRayCastMapper() = default;

//------------------------------------------------------------------------------
void vtkHybridVolumeRayCastMapper::SetSampleDistance(double distance)
{
  if (!(distance > 0.0) || !std::isfinite(distance))
  {
    vtkErrorMacro(<< "SampleDistance must be a positive finite number, got " << distance
                  << "; it stays " << this->SampleDistance);
    return;
  }
  distance = std::min(distance, 1e30);
  if (distance != this->SampleDistance)
  {
    this->SampleDistance = distance;
    this->Modified();
  }
}

//------------------------------------------------------------------------------
std::string vtkHybridVolumeRayCastMapper::GetFrameStatisticsJSON() const
{
  return this->Statistics.ToJSON();
}

//------------------------------------------------------------------------------
std::string vtkHybridVolumeRayCastMapper::GetShaderSource(int pass) const
{
  return this->Passes->GetShaderSource(pass);
}

//------------------------------------------------------------------------------
void vtkHybridVolumeRayCastMapper::Render(vtkRenderer* ren, vtkVolume* vol)
{
  this->InvokeEvent(vtkCommand::VolumeMapperRenderStartEvent, nullptr);
  const Clock::time_point start = Clock::now();
  this->LastError.clear();
  const bool ok = this->RenderFrame(ren, vol);
  this->TimeToDraw = 1e-3 * Ms(start, Clock::now());
  this->InvokeEvent(vtkCommand::VolumeMapperRenderEndEvent, nullptr);
  if (!ok && !this->LastError.empty())
  {
    vtkErrorMacro(<< this->LastError);
  }
}

//------------------------------------------------------------------------------
bool vtkHybridVolumeRayCastMapper::RenderFrame(vtkRenderer* ren, vtkVolume* vol)
{
  Frame f;
  f.Start = Clock::now();
  f.Renderer = ren;
  f.Volume = vol;
  f.St.FrameId = ++this->FrameCount;
  f.St.SlabSteps = this->SlabSteps;
  f.ProgramsBuilt = this->Passes->GetNumberOfProgramsBuilt();
  bool ok = this->ValidateInputs(f) && (f.Done || this->ComputeGeometry(f));
  if (ok && !f.Done)
  {
    this->LimitSamples(f);
    this->ClassifyEmptySpace(f);
    ok = this->CaptureDepth(f);
  }
  if (ok && !f.Done)
  {
    this->ConfigureRays(f);
    this->ChooseStages(f);
    ok = this->PrepareGPU(f) && this->CastRays(f) && (f.Done || this->FillHoles(f));
  }
  if (ok && !f.Done)
  {
    this->VerifyHoles(f);
    ok = this->CompositeFrame(f);
  }
  this->FinishFrame(f);
  return ok;
}

//------------------------------------------------------------------------------
bool vtkHybridVolumeRayCastMapper::ValidateInputs(Frame& f)
{
  f.Window = vtkOpenGLRenderWindow::SafeDownCast(f.Renderer->GetRenderWindow());
  if (!f.Window)
  {
    this->LastError = "vtkHybridVolumeRayCastMapper needs an OpenGL render window";
    return false;
  }
  // An error the application left pending is not this frame's (see BeginErrorScope).
  if (const int n = this->Passes->BeginErrorScope(f.Window))
  {
    vtkLog(TRACE, "discarded " << n << " OpenGL error(s) pending before the frame");
  }
  this->ReportFrameCosts(f.Window);
  if (this->RendererName.empty())
  {
    this->RendererName = this->Passes->GetRendererName(f.Window);
    // Software rasterizers filter float textures faster than normalized 16-bit ones, and there
    // CPU compositing starts on: a coarse ray grid's frame cost less composited on the CPU in
    // about 4 of 5 of the benchmark's scenes and settings (the governor measures the slab pass
    // as the alternative). Span trimming's first arm there depends on the step (below).
    const bool software = vtkHybridRayCastPasses::IsSoftwareRenderer(this->RendererName);
    this->SoftwareRenderer = software;
    this->Volume->SetGPUFloat(software);
    this->Governor->SetInitialChoice(this->CPUKnob, software);
  }
  if (this->GetNumberOfInputConnections(0) > 0)
  {
    this->GetInputAlgorithm()->Update();
  }
  f.Input = vtkImageData::SafeDownCast(this->GetInputDataObject(0, 0));
  f.Property = f.Volume->GetProperty();
  if (!f.Input || !f.Property)
  {
    this->LastError = !f.Input ? "no input image data" : "the volume has no property";
    return false;
  }
  const char* arrayName = (this->ScalarMode == VTK_SCALAR_MODE_USE_POINT_FIELD_DATA &&
                            this->ArrayAccessMode == VTK_GET_ARRAY_BY_NAME)
    ? this->ArrayName
    : nullptr;
  if (this->ScalarMode == VTK_SCALAR_MODE_USE_CELL_DATA ||
    this->ScalarMode == VTK_SCALAR_MODE_USE_CELL_FIELD_DATA)
  {
    this->LastError = "cell scalars are not supported yet";
    return false;
  }
  // Unfiltered, 8-bit scalars lose nothing in an 8-bit texture (a quarter of the floats').
  this->Volume->SetGPUNearest(f.Property->GetInterpolationType() == VTK_NEAREST_INTERPOLATION);
  if (!this->Volume->Update(f.Input, arrayName))
  {
    this->LastError = this->Volume->GetError();
    return false;
  }
  const int gpuType = this->Volume->GetGPUType();
  f.St.VolumeTexture = gpuType == VTK_UNSIGNED_CHAR ? "unorm8"
    : gpuType == VTK_UNSIGNED_SHORT                 ? "unorm16"
                                                    : "float32";
  f.Blend = this->GetBlendMode();
  if (f.Blend != COMPOSITE_BLEND && f.Blend != MAXIMUM_INTENSITY_BLEND &&
    f.Blend != MINIMUM_INTENSITY_BLEND && f.Blend != AVERAGE_INTENSITY_BLEND &&
    f.Blend != ADDITIVE_BLEND)
  {
    this->LastError = "blend mode " + std::to_string(f.Blend) + " is not supported";
    return false;
  }
  this->Table->Update(f.Property, this->Volume->GetRange());
  f.Linear = f.Property->GetInterpolationType() == VTK_LINEAR_INTERPOLATION;
  f.Renderer->GetTiledSizeAndOrigin(&f.Width, &f.Height, &f.X0, &f.Y0);
  f.St.Width = f.Width;
  f.St.Height = f.Height;
  // Rays on a grid of ceil(size / d) points (a size that is a multiple of d gets exactly
  // size / d, whatever the rounding of the division).
  double isd = this->ImageSampleDistance;
  const double allotted = f.Volume->GetAllocatedRenderTime();
  f.St.AllocatedMs = 1000.0 * allotted;
  if (this->AutoAdjustImageSampleDistances)
  {
    this->RayGrid->SetDistanceRange(
      this->MinimumImageSampleDistance, this->MaximumImageSampleDistance);
    isd = this->RayGrid->Choose(f.St.FrameId, allotted);
  }
  f.St.ImageSampleDistance = isd;
  f.RayWidth = isd > 1.0 ? static_cast<int>(std::ceil(f.Width / isd - 1e-9)) : f.Width;
  f.RayHeight = isd > 1.0 ? static_cast<int>(std::ceil(f.Height / isd - 1e-9)) : f.Height;
  f.St.RayWidth = f.RayWidth;
  f.St.RayHeight = f.RayHeight;
  vtkHybridShaderFeatures& features = f.Features;
  const bool composite = f.Blend == COMPOSITE_BLEND;
  features.BlendMode = f.Blend;
  features.Linear = f.Linear;
  features.Shading = composite && f.Property->GetShade(0) != 0;
  features.GradientOpacity = composite && vtkHybridLighting::HasGradientOpacity(f.Property);
  // Pre-integration assumes the scalar varies linearly within a step: not with nearest
  // interpolation, where it jumps.
  features.PreIntegration = composite && this->PreIntegration && f.Linear;
  f.St.ShaderFeatures = features.Names();
  // Nothing can be visible: no pass runs.
  f.Done = f.Width < 1 || f.Height < 1 || (composite && this->Table->IsFullyTransparent());
  return true;
}

//------------------------------------------------------------------------------
bool vtkHybridVolumeRayCastMapper::ComputeGeometry(Frame& f)
{
  // NDC -> world.
  vtkNew<vtkMatrix4x4> m;
  m->DeepCopy(f.Renderer->GetActiveCamera()->GetCompositeProjectionTransformMatrix(
    f.Renderer->GetTiledAspectRatio(), -1, 1));
  m->Invert();
  ToArray(m, f.NDCToWorld);

  // Index space counts from the extent's first point: data = origin + D * spacing * (ext0 + ijk).
  double origin[3], spacing[3];
  int extent[6];
  f.Input->GetOrigin(origin);
  f.Input->GetSpacing(spacing);
  f.Input->GetExtent(extent);
  vtkNew<vtkMatrix4x4> indexToData;
  vtkMatrix3x3* dir = f.Input->GetDirectionMatrix();
  for (int r = 0; r < 3; ++r)
  {
    double t = origin[r];
    for (int c = 0; c < 3; ++c)
    {
      const double e = (dir ? dir->GetElement(r, c) : (r == c)) * spacing[c];
      indexToData->SetElement(r, c, e);
      t += e * extent[2 * c];
    }
    indexToData->SetElement(r, 3, t);
  }
  vtkNew<vtkMatrix4x4> indexToWorld;
  vtkMatrix4x4::Multiply4x4(f.Volume->GetMatrix(), indexToData, indexToWorld);
  double scaleMin = 1e300;
  for (int c = 0; c < 3; ++c)
  {
    double n = 0.0;
    for (int r = 0; r < 3; ++r)
    {
      n += indexToWorld->GetElement(r, c) * indexToWorld->GetElement(r, c);
    }
    scaleMin = std::min(scaleMin, std::sqrt(n));
  }
  if (!(std::fabs(indexToWorld->Determinant()) > 0.0))
  {
    this->LastError = "the volume's index-to-world transform is singular (zero spacing or scale)";
    return false;
  }
  if (f.Features.Shading || f.Features.GradientOpacity)
  {
    vtkHybridLighting::Compute(
      f.Renderer, f.Property, indexToWorld, this->Volume->GetRange(), f.Shading);
  }
  indexToWorld->Invert();
  ToArray(indexToWorld, f.WorldToIndex);
  f.VoxelSize = scaleMin;
  f.St.SampleDistance = this->AutoAdjustSampleDistances ? 0.5 * scaleMin : this->SampleDistance;
  if (!this->ScreenRect(f.Renderer, f.Volume, f.RayWidth, f.RayHeight, f.Rect))
  {
    f.Done = true; // the volume is off screen
  }
  return true;
}

//------------------------------------------------------------------------------
void vtkHybridVolumeRayCastMapper::LimitSamples(Frame& f)
{
  // Steps per ray are at most the box diagonal over the sample distance; per frame at most that
  // for every pixel of the volume's screen rectangle.
  const double* b = f.Volume->GetBounds();
  const double diag = std::sqrt((b[1] - b[0]) * (b[1] - b[0]) + (b[3] - b[2]) * (b[3] - b[2]) +
    (b[5] - b[4]) * (b[5] - b[4]));
  f.Diagonal = diag;
  if (!std::isfinite(diag) || !(diag > 0.0))
  {
    return;
  }
  const double pixels =
    static_cast<double>(f.Rect[2] - f.Rect[0]) * static_cast<double>(f.Rect[3] - f.Rect[1]);
  const double wanted = f.St.SampleDistance;
  double sd = wanted;
  const char* limit = nullptr;
  if (diag / sd > this->MaximumSamplesPerRay)
  {
    sd = diag / this->MaximumSamplesPerRay;
    limit = "MaximumSamplesPerRay";
  }
  if (pixels * (diag / sd) > this->MaximumSamplesPerFrame)
  {
    sd = pixels * diag / this->MaximumSamplesPerFrame;
    limit = "MaximumSamplesPerFrame";
  }
  if (!limit)
  {
    this->LastLimitWarning.clear();
    return;
  }
  f.St.SampleDistance = sd;
  std::ostringstream os;
  os << "sample distance " << wanted << " would exceed " << limit << " ("
     << (limit[14] == 'R' ? this->MaximumSamplesPerRay : this->MaximumSamplesPerFrame)
     << " samples); this frame uses " << sd;
  if (os.str() != this->LastLimitWarning)
  {
    this->LastLimitWarning = os.str();
    vtkWarningMacro(<< this->LastLimitWarning);
  }
}

//------------------------------------------------------------------------------
void vtkHybridVolumeRayCastMapper::ClassifyEmptySpace(Frame& f)
{
  if (this->EmptySpaceSkipping)
  {
    if (f.Blend == COMPOSITE_BLEND && this->Table->HasTransparentRange())
    {
      f.Classify = vtkHybridMacroCellGrid::OPACITY;
    }
    else if (f.Blend == MAXIMUM_INTENSITY_BLEND)
    {
      f.Classify = vtkHybridMacroCellGrid::MAXIMUM;
    }
    else if (f.Blend == MINIMUM_INTENSITY_BLEND)
    {
      f.Classify = vtkHybridMacroCellGrid::MINIMUM;
    }
  }
  if (f.Classify < 0)
  {
    return; // nothing to skip: no macro-cell traversal
  }
  this->Grid->SetBlockSize(this->MacroCellSize);
  this->Grid->UpdateRanges(this->Volume);
  if (this->ClassifiedTableTime != this->Table->GetMTime() ||
    this->ClassifiedGridTime != this->Grid->GetRangesTime() || this->ClassifiedMode != f.Classify)
  {
    this->Grid->Classify(this->Table, f.Classify);
    this->ClassifiedTableTime = this->Table->GetMTime();
    this->ClassifiedGridTime = this->Grid->GetRangesTime();
    this->ClassifiedMode = f.Classify;
  }
  f.St.CPUFeatures.emplace_back("empty_space_skipping");
}

//------------------------------------------------------------------------------
bool vtkHybridVolumeRayCastMapper::CaptureDepth(Frame& f)
{
  // Opaque geometry clips the rays: read its depth only when there is some.
  bool opaque = false;
  vtkPropCollection* props = f.Renderer->GetViewProps();
  vtkCollectionSimpleIterator it;
  props->InitTraversal(it);
  while (vtkProp* p = props->GetNextProp(it))
  {
    opaque = opaque || (p != f.Volume && p->GetVisibility() && p->HasOpaqueGeometry());
  }
  if (opaque)
  {
    if (!this->Passes->ReadDepth(f.Window, f.X0, f.Y0, f.Width, f.Height, f.Depth))
    {
      this->LastError = this->Passes->GetError();
      return false;
    }
    f.St.CPUFeatures.emplace_back("opaque_depth");
    if (f.RayWidth != f.Width || f.RayHeight != f.Height)
    {
      // Each ray takes the depth of the pixel under its centre.
      std::vector<float> rays(static_cast<size_t>(f.RayWidth) * f.RayHeight);
      for (int y = 0; y < f.RayHeight; ++y)
      {
        const int py = std::min(f.Height - 1,
          static_cast<int>((y + 0.5) * f.Height / static_cast<double>(f.RayHeight)));
        for (int x = 0; x < f.RayWidth; ++x)
        {
          const int px = std::min(f.Width - 1,
            static_cast<int>((x + 0.5) * f.Width / static_cast<double>(f.RayWidth)));
          rays[static_cast<size_t>(y) * f.RayWidth + x] =
            f.Depth[static_cast<size_t>(py) * f.Width + px];
        }
      }
      f.Depth.swap(rays);
    }
  }
  this->BuildPlanes(f.Planes);
  f.Cropping = this->BuildCropping(f.Input, f.CropPlanes);
  f.Features.Planes = static_cast<int>(f.Planes.size() / 4);
  f.Features.Depth = !f.Depth.empty();
  f.Features.Cropping = f.Cropping;
  // Every cropping region off: nothing to draw.
  f.Done = this->Cropping && (this->CroppingRegionFlags & 0x7ffffff) == 0;
  return true;
}

//------------------------------------------------------------------------------
void vtkHybridVolumeRayCastMapper::ConfigureRays(Frame& f)
{
  const bool preintegrated = f.Features.PreIntegration;
  vtkHybridRayGenerator* gen = this->Generator;
  // The box spanned by the voxel centers, a sliver wider along the axes it has extent in, so
  // that a ray along a face stays inside whatever the float rounding of the GPU's ray (a
  // one-voxel-thin axis stays thin: rays meet it over zero length).
  const int* dims = this->Volume->GetDimensions();
  double box[6];
  for (int a = 0; a < 3; ++a)
  {
    const double sliver = dims[a] > 1 ? 1e-4 : 0.0;
    box[2 * a] = -sliver;
    box[2 * a + 1] = dims[a] - 1.0 + sliver;
  }
  gen->SetViewport(f.RayWidth, f.RayHeight);
  gen->SetNDCToWorld(f.NDCToWorld);
  gen->SetWorldToIndex(f.WorldToIndex);
  gen->SetVolumeBox(box);
  gen->SetPlanes(f.Planes);
  gen->SetDepth(f.Depth.empty() ? nullptr : f.Depth.data());
  gen->SetGrid(f.Classify >= 0 ? this->Grid.Get() : nullptr);
  gen->SetCropping(f.Cropping, f.CropPlanes, this->CroppingRegionFlags);
  gen->SetSampleDistance(f.St.SampleDistance);
  f.FilterWeight = f.Blend == COMPOSITE_BLEND
    ? this->ComputeReconstructionFilterWeight(f.St.SampleDistance / f.VoxelSize)
    : 0.0;
  f.St.ReconstructionFilterWeight = f.FilterWeight;
  // The reconstruction filter averages neighbouring rays: jittered, they sample at different
  // phases, and the average is that of nine sampling patterns (numerics.md, "Reconstruction
  // filter"); unjittered, neighbours share their errors.
  f.Features.Jitter = (this->UseJittering || f.FilterWeight > 0.0) && !preintegrated;
  gen->SetJitter(f.Features.Jitter);
  gen->SetPreIntegration(preintegrated);
  // Packets of rays share one traversal; tiles and the rectangle align to them.
  const int packet = gen->ChoosePacketSize(f.Rect);
  gen->SetPacketSize(packet);
  f.Rect[0] -= f.Rect[0] % packet;
  f.Rect[1] -= f.Rect[1] % packet;
  if (f.Classify >= 0)
  {
    f.St.CPUFeatures.emplace_back("ray_packets_" + std::to_string(packet));
  }

  // The same rays for the GPU (matrices column-major, as GLSL takes them): NDC straight to
  // index space, the index-to-world linear part for lengths, planes moved to index space.
  vtkHybridRayParameters& rays = f.Rays;
  double ndcToIndex[16], indexToWorld[16];
  vtkMatrix4x4::Multiply4x4(f.WorldToIndex, f.NDCToWorld, ndcToIndex);
  vtkMatrix4x4::Invert(f.WorldToIndex, indexToWorld);
  for (int r = 0; r < 4; ++r)
  {
    for (int c = 0; c < 4; ++c)
    {
      rays.NDCToIndex[4 * c + r] = static_cast<float>(ndcToIndex[4 * r + c]);
      if (r < 3 && c < 3)
      {
        rays.IndexToWorld[3 * c + r] = static_cast<float>(indexToWorld[4 * r + c]);
      }
    }
  }
  rays.Planes.clear();
  for (size_t k = 0; k + 3 < f.Planes.size(); k += 4)
  {
    // n.x + d with x = A q + b: (A^T n).q + (n.b + d).
    const double* pl = &f.Planes[k];
    for (int c = 0; c < 3; ++c)
    {
      rays.Planes.push_back(static_cast<float>(pl[0] * indexToWorld[c] +
        pl[1] * indexToWorld[4 + c] + pl[2] * indexToWorld[8 + c]));
    }
    rays.Planes.push_back(static_cast<float>(pl[0] * indexToWorld[3] + pl[1] * indexToWorld[7] +
      pl[2] * indexToWorld[11] + pl[3]));
  }
  for (int a = 0; a < 3; ++a)
  {
    rays.BoxMin[a] = static_cast<float>(box[2 * a]);
    rays.BoxMax[a] = static_cast<float>(box[2 * a + 1]);
    rays.CropLo[a] = static_cast<float>(std::min(f.CropPlanes[2 * a], f.CropPlanes[2 * a + 1]));
    rays.CropHi[a] = static_cast<float>(std::max(f.CropPlanes[2 * a], f.CropPlanes[2 * a + 1]));
  }
  rays.SampleDistance = static_cast<float>(f.St.SampleDistance);
  rays.CropRegions = this->CroppingRegionFlags;
  rays.Depth = f.Depth.empty() ? nullptr : f.Depth.data();
  f.TauMax = this->OpacityThreshold >= 1.0
    ? 1e30
    : -std::log1p(-std::max(this->OpacityThreshold, 0.0));
  if (preintegrated)
  {
    this->PreIntegrationTable->Update(this->Table, f.St.SampleDistance);
  }
  vtkHybridHolePredictor* predictor = this->Predictor;
  predictor->SetVolume(this->Volume);
  predictor->SetTable(this->Table);
  predictor->SetTerminationDepth(f.TauMax);
  predictor->SetLinearInterpolation(f.Linear);
  predictor->SetPreIntegration(preintegrated);
  predictor->SetGenerator(gen);
  predictor->SetTableWidening(preintegrated ? this->PreIntegrationTable->GetWidening() : 0);
}

//------------------------------------------------------------------------------
void vtkHybridVolumeRayCastMapper::ChooseStages(Frame& f)
{
  // Hole prediction applies in composite mode when some ray can saturate within the slab (N
  // steps of the table's largest extinction reach the termination depth); gradient opacity
  // can only lower the opacity, so a CPU bound would need the gradient: with it on, every
  // candidate stays a hole and the GPU decides.
  const bool composite = f.Blend == COMPOSITE_BLEND;
  const bool canSaturate =
    static_cast<double>(this->SlabSteps) * f.St.SampleDistance * this->Table->GetMaxSigma() >=
    f.TauMax;
  // Splitting the rays at N (the slab, then hole filling) is what lets the CPU predict while
  // the GPU works; in one pass every ray is done in the slab.
  f.CanSplit = true;
  // The split and tiling are there to overlap the CPU's work (ray determination of the next
  // tile, hole prediction) with the GPU's. Where the GL renderer runs on the CPU's own cores
  // there is nothing to overlap with: the governor measured both to cost more than they save
  // in every scene and setting of the benchmark on llvmpipe (a tiled frame there 2-3x the
  // frame in one tile), so with AdaptiveStages it leaves them out instead of spending frames
  // on exploring them (they stay off; AdaptiveStages off or the settings of a forced
  // configuration still run them).
  f.NoOverlap = this->AdaptiveStages && this->SoftwareRenderer;
  const bool split =
    !this->AdaptiveStages || (!f.NoOverlap && this->Governor->GetChoice(this->SplitKnob));
  f.CanPredict = this->HolePrediction && composite && !f.Features.GradientOpacity && canSaturate &&
    split;
  const int rw = f.Rect[2] - f.Rect[0], rh = f.Rect[3] - f.Rect[1];
  f.CanTile = this->TileSize < rw || this->TileSize < rh;
  // The reconstruction filter reads the rays around a pixel, a coarser ray grid is interpolated
  // to the pixels: the composite pass has work. The CPU compositor does the plain composite
  // blend of a one-pass frame that goes through the composite pass anyway (it writes resolved
  // colours).
  f.NeedsComposite = f.FilterWeight > 0.0 || f.RayWidth != f.Width || f.RayHeight != f.Height;
  f.CanCPU = this->CPUCompositing != CPU_COMPOSITING_OFF && composite && f.NeedsComposite &&
    !this->VerifyPrediction && !f.Features.Shading && !f.Features.GradientOpacity &&
    !f.Features.PreIntegration && !split;

  // What this machine's other mappers learned applies to frames of about as many rays and
  // samples per ray: the stages' worth changes with both (the CPU compositor's most of all:
  // on the CT at a ray every 2 pixels it cost less than the slab pass at 1 voxel and more at
  // 4), so the profile is the renderer, the ray count's power of 4 and the power of 2 of the
  // steps along the volume's diagonal.
  const double rays = std::max(1.0, static_cast<double>(f.RayWidth) * f.RayHeight);
  const double steps = std::max(1.0, f.Diagonal / f.St.SampleDistance);
  this->Governor->SetProfile(this->RendererName + ", rays 4^" +
    std::to_string(static_cast<int>(std::floor(std::log(rays) / std::log(4.0) + 1e-9))) +
    ", steps 2^" + std::to_string(static_cast<int>(std::floor(std::log2(std::min(steps, 1e9))))));
  // A scene change that can change what the stages are worth (not the camera).
  std::ostringstream key;
  key << this->Table->GetMTime() << " " << this->Volume->GetBuildTime() << " " << this->GetMTime()
      << " " << f.RayWidth << "x" << f.RayHeight << " " << f.Blend << f.Linear << f.Features.Shading
      << f.Features.GradientOpacity << " " << this->SlabSteps;
  if (key.str() != this->SceneKey)
  {
    // (The first scene of a mapper is no change: the governor starts from what this machine's
    // other mappers learned, if anything.)
    if (!this->SceneKey.empty())
    {
      this->Governor->Invalidate();
    }
    this->SceneKey = key.str();
  }
  // Span trimming costs a short DDA per span on the GPU and saves the steps of the dilated
  // grid's extra cells: worth it when steps are many. On a software rasterizer the DDA runs for
  // every span whatever the mask (see vtkHybridTileCover), so trimming starts on only for steps
  // under 1.5 voxels: in the benchmark of 16 December (new mappers, the first frames) trimming
  // always on took a median 0.84 of the default's time at 1 voxel (faster on 16 of 16 scene
  // sizes), 1.01 at 2, 1.06 at 4 and 1.13 at 8 voxels. The governor measures it either way;
  // this is the arm before its first exploration.
  this->Governor->SetInitialChoice(
    this->TrimmingKnob, !this->SoftwareRenderer || f.St.SampleDistance < 1.5 * f.VoxelSize);
  f.CanTrim = f.Classify >= 0 && this->Generator->GetPacketSize() > 1;
  std::vector<bool> eligible(this->Governor->GetNumberOfKnobs(), false);
  eligible[this->PredictionKnob] = f.CanPredict;
  eligible[this->TilingKnob] = f.CanTile && !f.NoOverlap;
  eligible[this->TrimmingKnob] = f.CanTrim;
  eligible[this->SplitKnob] = f.CanSplit && !f.NoOverlap;
  eligible[this->CPUKnob] = f.CanCPU && this->CPUCompositing == CPU_COMPOSITING_AUTOMATIC;
  std::vector<bool> arms = eligible;
  if (this->AdaptiveStages)
  {
    arms = this->Governor->Decide(f.St.FrameId, eligible);
  }
  f.Split = arms[this->SplitKnob];
  f.CPU = f.CanCPU && !f.Split &&
    (this->CPUCompositing == CPU_COMPOSITING_ALWAYS || arms[this->CPUKnob]);
  f.Predict = arms[this->PredictionKnob] && f.Split;
  f.Tile = arms[this->TilingKnob];
  f.SlabSteps = f.Split ? this->SlabSteps : static_cast<int>(this->MaximumSamplesPerRay);
  f.St.SlabStepsUsed = f.SlabSteps;
  this->Generator->SetSlabSteps(f.SlabSteps);
  this->Predictor->SetSlabSteps(f.SlabSteps);
  // Spans from the dilated grid are trimmed on the GPU to each ray's own macro cells, unless
  // hole prediction runs: it must see the very sample positions the GPU takes.
  f.Features.Trim = arms[this->TrimmingKnob] && !f.Predict;
  this->Generator->SetTrim(f.Features.Trim);
  if (!this->HolePrediction)
  {
    f.St.PredictionSkipped = "disabled";
  }
  else if (!f.Split)
  {
    f.St.PredictionSkipped = "one_pass";
  }
  else if (composite && f.Features.GradientOpacity)
  {
    f.St.PredictionSkipped = "gradient_opacity";
  }
  else if (composite && !canSaturate)
  {
    f.St.PredictionSkipped = "cannot_saturate";
  }
  else if (f.CanPredict && !f.Predict)
  {
    f.St.PredictionSkipped = "costs_more_than_it_saves";
  }
}

//------------------------------------------------------------------------------
bool vtkHybridVolumeRayCastMapper::PrepareGPU(Frame& f)
{
  const Clock::time_point t = Clock::now();
  vtkHybridRayCastPasses* passes = this->Passes;
  bool ok = passes->UploadVolume(f.Window, this->Volume, f.Linear) &&
    passes->UploadTable(f.Window, this->Table) &&
    (!f.Features.PreIntegration ||
      passes->UploadPreIntegrationTable(f.Window, this->PreIntegrationTable)) &&
    ((!f.Features.Shading && !f.Features.GradientOpacity) ||
      passes->SetShading(f.Window, f.Shading));
  if (ok && f.Blend == AVERAGE_INTENSITY_BLEND)
  {
    passes->SetAverageRange(
      this->AverageIPScalarRange[0], this->AverageIPScalarRange[1], this->Volume->GetRange());
  }
  ok = ok &&
    passes->BeginFrame(f.Window, f.RayWidth, f.RayHeight, f.Features, static_cast<float>(f.TauMax),
      f.SlabSteps, f.St.FrameId);
  f.GPUStarted = ok;
  ok = ok && passes->SetRays(f.Window, f.Rays) &&
    (!f.Features.Trim ||
      passes->UploadOccupancy(f.Window, this->Grid->GetGridDimensions(),
        this->Grid->GetBlockLength(), this->Grid->GetEmptyFlags(), this->Grid->GetClassifyTime()));
  f.St.ShaderFeatures = f.Features.Names();
  f.St.UploadMs += Ms(t, Clock::now());
  if (!ok)
  {
    this->LastError = passes->GetError();
  }
  return ok;
}

//------------------------------------------------------------------------------
bool vtkHybridVolumeRayCastMapper::CastRays(Frame& f)
{
  // Steps 1-3, tile by tile (the scheduler owns the CPU/GPU overlap).
  vtkHybridTileScheduler::Result r;
  const int tileSize = f.Tile ? this->TileSize : 0;
  f.St.TileSize = tileSize;
  const int origin[2] = { f.X0, f.Y0 };
  // Tiles blend straight into the window unless the composite pass has work: the prediction's
  // verification reads the state back, or f.NeedsComposite (ChooseStages). A one-pass frame (no
  // split at N: every ray's steps, up to MaximumSamplesPerRay, in the slab) that needs the
  // composite pass has its tiles write their final colours into the state instead, so that the
  // composite pass reads colours (no 1 - exp(-tau) per tap; the interpolation one linear-filtered
  // fetch).
  const bool composite = f.Blend == COMPOSITE_BLEND;
  const bool needsComposite = f.NeedsComposite;
  f.Resolved = composite && !this->VerifyPrediction && needsComposite && !f.Split;
  this->Passes->SetResolvedState(f.Resolved);
  this->Scheduler->SetDirect(
    composite && !this->VerifyPrediction && (!needsComposite || f.Resolved), origin, f.Resolved);
  if (f.CPU)
  {
    vtkHybridCPUCompositor* cpu = this->CPUCompositor;
    cpu->SetVolume(this->Volume);
    cpu->SetTable(this->Table);
    cpu->SetGenerator(this->Generator);
    cpu->SetTerminationDepth(f.TauMax);
    cpu->SetLinearInterpolation(f.Linear);
    cpu->SetMaximumSteps(f.SlabSteps);
    if (cpu->Update())
    {
      // Its first frame also copies the scalars: that cost is no measure of the stage.
      this->DiscardFrameCost(f.St.FrameId);
    }
  }
  this->Scheduler->SetCPUCompositor(f.CPU ? this->CPUCompositor.Get() : nullptr);
  if (!this->Scheduler->Run(f.Window, this->Generator, this->Predictor, this->Passes, f.Rect,
        tileSize, f.Predict, this->SynchronizeStages, r))
  {
    this->LastError = this->Scheduler->GetError();
    return false;
  }
  f.St.RayDeterminationMs = r.RayDeterminationMs;
  // A frame composited on the CPU has that instead of the slab pass: its slab stage.
  f.St.SlabMs = r.SlabMs + r.CPUCompositingMs;
  f.St.HolePredictionMs = r.HolePredictionMs;
  f.St.SynchronizeMs += r.SynchronizeMs;
  f.St.CPUCompositingMs = r.CPUCompositingMs;
  f.St.CPUSamples = r.CPUSamples;
  f.St.Tiles = r.Tiles;
  f.St.TilesDrawn = r.TilesDrawn;
  f.St.SlabPixels = this->Passes->GetSlabPixels();
  f.St.SlabRectangles = this->Passes->GetSlabRectangles();
  f.St.GPUIdleTiles = r.GPUIdleTiles;
  f.St.PredictedSaturated = r.PredictedSaturated;
  f.Drawn[0] = f.RayWidth;
  f.Drawn[1] = f.RayHeight;
  f.Drawn[2] = f.Drawn[3] = 0;
  for (const vtkHybridRayTile& tile : this->Scheduler->GetTiles())
  {
    f.St.Rays += tile.Rays;
    f.St.Packets += tile.Packets;
    f.St.RefusedPackets += tile.RefusedPackets;
    f.St.Spans += tile.GetNumberOfSpans();
    f.St.SlabSamples += f.CPU ? 0.0 : tile.SlabSamples;
    f.St.SkippedSamples += std::max(0.0, tile.BoxSamples - tile.PlannedSamples);
    f.St.LongestRay = std::max(f.St.LongestRay, tile.LongestRay);
    if (tile.Packets > 0)
    {
      f.Drawn[0] = std::min(f.Drawn[0], tile.X0);
      f.Drawn[1] = std::min(f.Drawn[1], tile.Y0);
      f.Drawn[2] = std::max(f.Drawn[2], tile.X0 + tile.Width);
      f.Drawn[3] = std::max(f.Drawn[3], tile.Y0 + tile.Height);
    }
  }
  f.St.Passes.emplace_back("ray_determination");
  if (r.TilesDrawn == 0)
  {
    f.Done = true; // no ray meets non-empty space
    return true;
  }
  f.St.Passes.emplace_back(f.CPU ? "cpu_compositing" : "slab");
  if (r.Predicted)
  {
    f.St.Passes.emplace_back("hole_prediction");
  }
  return true;
}

//------------------------------------------------------------------------------
bool vtkHybridVolumeRayCastMapper::FillHoles(Frame& f)
{
  if (f.Resolved)
  {
    return true; // every tile was drawn whole (one pass): no hole state to add to
  }
  // Step 4: the tiles that may keep a hole (pixel mode: each pixel resumes its own ray or
  // discards at once), or one point per hole ray (point mode).
  const bool pixels = this->HoleFillMode == HOLE_FILL_PIXELS;
  const bool listed = !pixels || this->VerifyPrediction;
  std::vector<vtkHybridHoleDraw> draws;
  std::vector<float> points;
  std::vector<vtkHybridRayTile>& tiles = this->Scheduler->GetTiles();
  const std::vector<int>& slots = this->Scheduler->GetSlots();
  for (size_t i = 0; i < tiles.size(); ++i)
  {
    vtkHybridRayTile& tile = tiles[i];
    if (slots[i] < 0 || !tile.HasHoleCandidates())
    {
      continue;
    }
    if (listed && !tile.HolesExact)
    {
      this->Generator->ListHoles(tile);
    }
    vtkHybridHoleDraw d;
    d.Slot = slots[i];
    d.Rect[0] = tile.X0;
    d.Rect[1] = tile.Y0;
    d.Rect[2] = tile.X0 + tile.Width;
    d.Rect[3] = tile.Y0 + tile.Height;
    d.FirstPoint = static_cast<int>(points.size() / 2);
    if (tile.HolesExact)
    {
      f.St.HoleCandidates += static_cast<long long>(tile.Holes.size());
      for (size_t k = 0; k < tile.Holes.size(); ++k)
      {
        if (tile.PredictedSaturated[k])
        {
          continue;
        }
        const vtkHybridHoleRay& hole = tile.Holes[k];
        ++d.Points;
        f.St.HoleSamples += hole.RemainingSamples;
        if (!pixels)
        {
          points.push_back(static_cast<float>(hole.X));
          points.push_back(static_cast<float>(hole.Y));
        }
      }
    }
    else
    {
      // Pixel mode without a list: every pixel of the tile's candidate packets may be a hole.
      f.St.HoleCandidates += tile.HoleCandidates;
      d.Points = static_cast<int>(tile.HoleCandidates);
      f.St.HoleSamples += std::max(0.0, tile.PlannedSamples - tile.SlabSamples);
    }
    f.St.HoleRays += d.Points;
    if (d.Points > 0)
    {
      draws.push_back(d);
    }
  }
  f.Holes = !draws.empty();
  if (!f.Holes)
  {
    return true; // no hole-filling pass when no ray is a hole
  }
  const Clock::time_point t = Clock::now();
  const double longest = std::max(0.0, f.St.LongestRay - f.SlabSteps);
  const int unroll = vtkHybridShaderComposer::UnrollFor(longest);
  const bool compensated = f.St.LongestRay > vtkHybridShaderComposer::CompactSteps;
  if (!this->Passes->DrawHoles(f.Window, draws, points, pixels, unroll, compensated))
  {
    this->LastError = this->Passes->GetError();
    return false;
  }
  if (this->SynchronizeStages)
  {
    const Clock::time_point w = Clock::now();
    this->Passes->Finish(f.Window);
    f.St.SynchronizeMs += Ms(w, Clock::now());
  }
  f.St.HoleFillingMs = Ms(t, Clock::now());
  f.St.Passes.emplace_back("hole_filling");
  f.St.ShaderFeatures.emplace_back(pixels ? "hole_pixels" : "hole_points");
  if (unroll > 1)
  {
    f.St.ShaderFeatures.emplace_back("hole_unrolled_" + std::to_string(unroll));
  }
  if (compensated && !f.Features.Compensated)
  {
    f.St.ShaderFeatures.emplace_back("hole_compensated_sums");
  }
  return true;
}

//------------------------------------------------------------------------------
void vtkHybridVolumeRayCastMapper::VerifyHoles(Frame& f)
{
  if (!this->VerifyPrediction || f.Blend != COMPOSITE_BLEND)
  {
    return;
  }
  // Debugging: the slab's real state against the prediction.
  const std::vector<float> slab = this->Passes->ReadSlabState(f.Window);
  f.St.FalseHoles = 0;
  f.St.MissedHoles = 0;
  for (const vtkHybridRayTile& tile : this->Scheduler->GetTiles())
  {
    for (size_t k = 0; tile.HolesExact && k < tile.Holes.size(); ++k)
    {
      const vtkHybridHoleRay& hole = tile.Holes[k];
      const float tau = slab[4 * (static_cast<size_t>(hole.Y) * f.RayWidth + hole.X) + 3];
      const bool saturated = tau >= static_cast<float>(f.TauMax);
      const bool predicted = k < tile.PredictedSaturated.size() && tile.PredictedSaturated[k];
      f.St.FalseHoles += (!predicted && saturated) ? 1 : 0;
      f.St.MissedHoles += (predicted && !saturated) ? 1 : 0;
    }
  }
}

//------------------------------------------------------------------------------
bool vtkHybridVolumeRayCastMapper::CompositeFrame(Frame& f)
{
  if (!this->Passes->GetStateUsed())
  {
    f.St.Passes.emplace_back("direct");
    if (f.Blend == COMPOSITE_BLEND)
    {
      f.St.ShaderFeatures.emplace_back("early_termination");
    }
    return true; // every tile blended straight into the window: no composite pass
  }
  const Clock::time_point t = Clock::now();
  const int origin[2] = { f.X0, f.Y0 };
  const int viewport[2] = { f.Width, f.Height };
  if (!this->Passes->Composite(
        f.Window, origin, viewport, f.Drawn, f.Holes, static_cast<float>(f.FilterWeight)))
  {
    this->LastError = this->Passes->GetError();
    return false;
  }
  if (this->SynchronizeStages)
  {
    const Clock::time_point w = Clock::now();
    this->Passes->Finish(f.Window);
    f.St.SynchronizeMs += Ms(w, Clock::now());
  }
  f.St.CompositeMs = Ms(t, Clock::now());
  f.St.Passes.emplace_back("composite");
  if (f.Holes)
  {
    f.St.ShaderFeatures.emplace_back("hole_state");
  }
  if (f.Blend == COMPOSITE_BLEND)
  {
    f.St.ShaderFeatures.emplace_back("early_termination");
  }
  // What the composite program did, as the passes composed it.
  const vtkHybridShaderFeatures& drawn = this->Passes->GetCompositeFeaturesUsed();
  if (drawn.Filter)
  {
    f.St.ShaderFeatures.emplace_back("reconstruction_filter");
  }
  if (drawn.Upsample)
  {
    f.St.ShaderFeatures.emplace_back("image_upsampling");
  }
  if (drawn.Resolved)
  {
    f.St.ShaderFeatures.emplace_back("resolved_state");
  }
  return true;
}

//------------------------------------------------------------------------------
double vtkHybridVolumeRayCastMapper::ComputeReconstructionFilterWeight(double voxels) const
{
  switch (this->ReconstructionFilter)
  {
    case RECONSTRUCTION_FILTER_FIXED:
      return this->ReconstructionFilterWeight;
    case RECONSTRUCTION_FILTER_AUTOMATIC:
      // Documentation/numerics.md, "Reconstruction filter": none up to two voxels, then
      // growing with the sample distance to 0.25 at 5 voxels.
      return std::isfinite(voxels) ? 0.25 * std::min(1.0, std::max(0.0, (voxels - 2.0) / 3.0))
                                   : 0.0;
    default:
      return 0.0;
  }
}

//------------------------------------------------------------------------------
void vtkHybridVolumeRayCastMapper::FinishFrame(Frame& f)
{
  if (f.GPUStarted)
  {
    this->Passes->EndFrame(f.Window);
  }
  if (f.Window)
  {
    this->Passes->EndErrorScope(f.Window);
  }
  f.St.ShadersCompiled = this->Passes->GetNumberOfProgramsBuilt() - f.ProgramsBuilt;
  if (f.St.ShadersCompiled > 0)
  {
    // A shader compiled in this frame (a stage's arm used for the first time): on llvmpipe
    // that alone cost the frame 4-8 ms, no measure of the arm (an exploration of CPU
    // compositing on the CT lost to the slab pass's compile every time, 13-15 ms against 9,
    // while the slab pass's frames cost 5.5 ms).
    this->DiscardFrameCost(f.St.FrameId);
  }
  vtkHybridFrameStatistics& st = f.St;
  const bool adaptive = this->AdaptiveStages;
  auto stage = [&](const char* name, int knob, bool eligible, bool ran, double cost,
                 bool forced = false, bool leftOut = false) {
    vtkHybridFrameStatistics::Stage s;
    s.Name = name;
    s.Eligible = eligible;
    s.Ran = ran;
    s.CostMs = cost;
    s.Exploring = adaptive && this->Governor->IsExploring(knob);
    s.GainMs = this->Governor->GetMeasuredGain(knob);
    s.Explorations = this->Governor->GetNumberOfExplorations(knob);
    s.Reason = !eligible ? "does_not_apply"
      : !adaptive || forced ? (ran ? "always_on" : "off")
      : leftOut          ? "software_rasterizer"
      : s.Exploring      ? "measuring"
      : std::isnan(s.GainMs) ? "not_measured" // the first guess, or another mapper's choice
      : ran              ? "pays_off"
                         : "costs_more_than_it_saves";
    st.Stages.push_back(s);
  };
  stage("hole_prediction", this->PredictionKnob, f.CanPredict, f.Predict,
    f.Predict ? st.HolePredictionMs : 0.0);
  stage("tiling", this->TilingKnob, f.CanTile, f.Tile, -1.0, false, f.NoOverlap);
  stage("span_trimming", this->TrimmingKnob, f.CanTrim, f.Features.Trim, -1.0);
  stage("slab_split", this->SplitKnob, f.CanSplit, f.Split, -1.0, false, f.NoOverlap);
  stage("cpu_compositing", this->CPUKnob, f.CanCPU, f.CPU, f.CPU ? st.CPUCompositingMs : 0.0,
    this->CPUCompositing == CPU_COMPOSITING_ALWAYS);
  for (const vtkHybridShaderFeatures& g : this->Passes->GetSlabFeaturesUsed())
  {
    const std::vector<std::string> extra = { g.Unroll > 1 ? "unrolled_" + std::to_string(g.Unroll) : "",
      g.Compensated ? "compensated_sums" : "" };
    for (const std::string& name : extra)
    {
      if (!name.empty() &&
        std::find(st.ShaderFeatures.begin(), st.ShaderFeatures.end(), name) == st.ShaderFeatures.end())
      {
        st.ShaderFeatures.push_back(name);
      }
    }
  }
  st.GPUFrameMs = this->Statistics.MeasuredFrame >= 0 && st.MeasuredFrame < 0
    ? this->Statistics.GPUFrameMs
    : st.GPUFrameMs;
  if (st.MeasuredFrame < 0)
  {
    st.MeasuredFrame = this->Statistics.MeasuredFrame;
  }
  st.FrameMs = Ms(f.Start, Clock::now());
  this->Statistics = st;
}

//------------------------------------------------------------------------------
void vtkHybridVolumeRayCastMapper::DiscardFrameCost(long long frame)
{
  this->Governor->Discard(frame);
  this->RayGrid->Discard(frame);
}

//------------------------------------------------------------------------------
void vtkHybridVolumeRayCastMapper::ReportFrameCosts(vtkOpenGLRenderWindow* win)
{
  for (const vtkHybridFrameTimer::Measurement& m : this->Passes->PollFrameTimes(win))
  {
    this->Governor->Report(m.Frame, m.Milliseconds);
    this->RayGrid->Report(m.Frame, m.Milliseconds);
    this->Statistics.GPUFrameMs = m.Milliseconds;
    this->Statistics.MeasuredFrame = m.Frame;
    if (this->AutoBalance)
    {
      this->Balance(m.Frame, m.Milliseconds);
    }
  }
}

//------------------------------------------------------------------------------
bool vtkHybridVolumeRayCastMapper::BuildCropping(vtkImageData* input, double cut[6]) const
{
  // Cropping planes are in data coordinates; the regions are numbered x + 3y + 9z. All 27
  // regions on is no cropping at all.
  if (!this->Cropping || (this->CroppingRegionFlags & 0x7ffffff) == 0x7ffffff)
  {
    return false;
  }
  double origin[3], spacing[3];
  int extent[6];
  input->GetOrigin(origin);
  input->GetSpacing(spacing);
  input->GetExtent(extent);
  for (int a = 0; a < 3; ++a)
  {
    const double p0 = (this->CroppingRegionPlanes[2 * a] - origin[a]) / spacing[a] - extent[2 * a];
    const double p1 = (this->CroppingRegionPlanes[2 * a + 1] - origin[a]) / spacing[a] - extent[2 * a];
    cut[2 * a] = std::min(p0, p1);
    cut[2 * a + 1] = std::max(p0, p1);
  }
  return true;
}

//------------------------------------------------------------------------------
void vtkHybridVolumeRayCastMapper::BuildPlanes(std::vector<double>& planes) const
{
  planes.clear();
  if (!this->ClippingPlanes)
  {
    return;
  }
  // VTK keeps the side a plane's normal points to: n . (x - o) >= 0.
  for (int i = 0; i < this->ClippingPlanes->GetNumberOfItems(); ++i)
  {
    vtkPlane* p = this->ClippingPlanes->GetItem(i);
    double n[3], o[3];
    p->GetNormal(n);
    p->GetOrigin(o);
    const double len = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
    if (!(len > 0.0))
    {
      continue;
    }
    for (double& c : n)
    {
      c /= len;
    }
    planes.insert(planes.end(), { n[0], n[1], n[2], -(n[0] * o[0] + n[1] * o[1] + n[2] * o[2]) });
  }
}

//------------------------------------------------------------------------------
bool vtkHybridVolumeRayCastMapper::ScreenRect(
  vtkRenderer* ren, vtkVolume* vol, int w, int h, int rect[4]) const
{
  rect[0] = 0;
  rect[1] = 0;
  rect[2] = w;
  rect[3] = h;
  double b[6];
  vol->GetBounds(b);
  vtkMatrix4x4* proj =
    ren->GetActiveCamera()->GetCompositeProjectionTransformMatrix(ren->GetTiledAspectRatio(), -1, 1);
  double lo[2] = { 1e300, 1e300 }, hi[2] = { -1e300, -1e300 };
  for (int c = 0; c < 8; ++c)
  {
    const double p[4] = { b[c & 1 ? 1 : 0], b[c & 2 ? 3 : 2], b[c & 4 ? 5 : 4], 1.0 };
    double q[4];
    proj->MultiplyPoint(p, q);
    if (!(q[3] > 0.0))
    {
      return true; // a corner behind the eye: use the whole viewport
    }
    for (int a = 0; a < 2; ++a)
    {
      lo[a] = std::min(lo[a], q[a] / q[3]);
      hi[a] = std::max(hi[a], q[a] / q[3]);
    }
  }
  // NDC beyond the viewport (a very narrow view puts the corners far outside) is clamped
  // before it becomes a pixel index; NaN (a degenerate camera) takes the whole viewport.
  for (int a = 0; a < 2; ++a)
  {
    lo[a] = std::isnan(lo[a]) ? -1.0 : std::min(std::max(lo[a], -2.0), 2.0);
    hi[a] = std::isnan(hi[a]) ? 1.0 : std::min(std::max(hi[a], -2.0), 2.0);
  }
  rect[0] = std::max(0, static_cast<int>(std::floor((lo[0] + 1.0) * 0.5 * w)) - 1);
  rect[1] = std::max(0, static_cast<int>(std::floor((lo[1] + 1.0) * 0.5 * h)) - 1);
  rect[2] = std::min(w, static_cast<int>(std::ceil((hi[0] + 1.0) * 0.5 * w)) + 1);
  rect[3] = std::min(h, static_cast<int>(std::ceil((hi[1] + 1.0) * 0.5 * h)) + 1);
  return rect[2] > rect[0] && rect[3] > rect[1];
}

//------------------------------------------------------------------------------
void vtkHybridVolumeRayCastMapper::Balance(long long frame, double ms)
{
  // Hill climbing on the frame cost: keep stepping N the same way while frames get cheaper; on
  // a dearer frame turn back with a smaller step. Once the step is below 5 % N stays, until the
  // cost drifts by more than 25 % from the settled one (a new view, new data). Only frames
  // rendered with the current N count (costs arrive frames later).
  if (frame < this->BalanceFirstFrame)
  {
    return;
  }
  const double magnitude = std::fabs(std::log(this->BalanceFactor));
  if (magnitude < std::log(1.05))
  {
    if (this->BalanceLastMs > 0.0 && std::fabs(ms - this->BalanceLastMs) > 0.25 * this->BalanceLastMs)
    {
      this->BalanceFactor = 1.5; // probe again
      this->BalanceLastMs = ms;
    }
    return;
  }
  if (this->BalanceLastMs > 0.0 && ms > this->BalanceLastMs)
  {
    this->BalanceFactor = 1.0 / std::sqrt(this->BalanceFactor); // back, half the log step
  }
  this->BalanceLastMs = ms;
  const int next = static_cast<int>(std::lround(this->SlabSteps * this->BalanceFactor));
  this->SlabSteps = std::min(4096, std::max(1, next));
  this->BalanceFirstFrame = this->FrameCount + 1;
}

//------------------------------------------------------------------------------
void vtkHybridVolumeRayCastMapper::ReleaseGraphicsResources(vtkWindow* win)
{
  this->Passes->ReleaseGraphicsResources(win);
  this->Superclass::ReleaseGraphicsResources(win);
}

//------------------------------------------------------------------------------
void vtkHybridVolumeRayCastMapper::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "SlabSteps: " << this->SlabSteps << "\n";
  os << indent << "TileSize: " << this->TileSize << "\n";
  os << indent << "AdaptiveStages: " << this->AdaptiveStages << "\n";
  os << indent << "PreIntegration: " << this->PreIntegration << "\n";
  os << indent << "AutoBalance: " << this->AutoBalance << "\n";
  os << indent << "SampleDistance: " << this->SampleDistance << "\n";
  os << indent << "AutoAdjustSampleDistances: " << this->AutoAdjustSampleDistances << "\n";
  os << indent << "ReconstructionFilter: "
     << (this->ReconstructionFilter == RECONSTRUCTION_FILTER_OFF     ? "Off"
            : this->ReconstructionFilter == RECONSTRUCTION_FILTER_FIXED ? "Fixed"
                                                                        : "Automatic")
     << "\n";
  os << indent << "ReconstructionFilterWeight: " << this->ReconstructionFilterWeight << "\n";
  os << indent << "ImageSampleDistance: " << this->ImageSampleDistance << "\n";
  os << indent << "AutoAdjustImageSampleDistances: " << this->AutoAdjustImageSampleDistances
     << "\n";
  os << indent << "MinimumImageSampleDistance: " << this->MinimumImageSampleDistance << "\n";
  os << indent << "MaximumImageSampleDistance: " << this->MaximumImageSampleDistance << "\n";
  os << indent << "OpacityThreshold: " << this->OpacityThreshold << "\n";
  os << indent << "MacroCellSize: " << this->MacroCellSize << "\n";
  os << indent << "UseJittering: " << this->UseJittering << "\n";
  os << indent << "EmptySpaceSkipping: " << this->EmptySpaceSkipping << "\n";
  os << indent << "HolePrediction: " << this->HolePrediction << "\n";
  os << indent << "VerifyPrediction: " << this->VerifyPrediction << "\n";
  os << indent << "SynchronizeStages: " << this->SynchronizeStages << "\n";
  os << indent << "MaximumSamplesPerRay: " << this->MaximumSamplesPerRay << "\n";
  os << indent << "MaximumSamplesPerFrame: " << this->MaximumSamplesPerFrame << "\n";
  os << indent << "HoleFillMode: "
     << (this->HoleFillMode == HOLE_FILL_PIXELS ? "pixels" : "points") << "\n";
  os << indent << "CPUCompositing: "
     << (this->CPUCompositing == CPU_COMPOSITING_OFF   ? "Off"
            : this->CPUCompositing == CPU_COMPOSITING_ALWAYS ? "Always"
                                                             : "Automatic")
     << "\n";
}
