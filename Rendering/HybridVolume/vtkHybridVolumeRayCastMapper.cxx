#include "vtkHybridVolumeRayCastMapper.h"

#include "vtkCamera.h"
#include "vtkDataArray.h"
#include "vtkHybridHolePredictor.h"
#include "vtkHybridMacroCellGrid.h"
#include "vtkHybridRayCastPasses.h"
#include "vtkHybridRayGenerator.h"
#include "vtkHybridRayTile.h"
#include "vtkHybridScalarVolume.h"
#include "vtkHybridShaderComposer.h"
#include "vtkHybridTransferFunctionTable.h"
#include "vtkImageData.h"
#include "vtkLight.h"
#include "vtkLightCollection.h"
#include "vtkMatrix3x3.h"
#include "vtkMatrix4x4.h"
#include "vtkObjectFactory.h"
#include "vtkOpenGLRenderTimer.h"
#include "vtkOpenGLRenderWindow.h"
#include "vtkOpenGLState.h"
#include "vtkPiecewiseFunction.h"
#include "vtkPlane.h"
#include "vtkPlaneCollection.h"
#include "vtkPropCollection.h"
#include "vtkRenderer.h"
#include "vtkVolume.h"
#include "vtkVolumeProperty.h"
#include "vtk_glew.h"

#include <algorithm>
#include <chrono>
#include <cmath>

vtkStandardNewMacro(vtkHybridVolumeRayCastMapper);

namespace
{
using Clock = std::chrono::steady_clock;
double Ms(Clock::time_point a, Clock::time_point b)
{
  return std::chrono::duration<double, std::milli>(b - a).count();
}
// Gradient opacity that can change the image: on, and not the constant 1 that
// vtkVolumeProperty creates as soon as anyone asks for the function.
bool HasEffectiveGradientOpacity(vtkVolumeProperty* property)
{
  if (!property->HasGradientOpacity(0) || property->GetDisableGradientOpacity(0))
  {
    return false;
  }
  vtkPiecewiseFunction* go = property->GetGradientOpacity(0);
  const int n = go->GetSize();
  for (int i = 0; i < n; ++i)
  {
    double node[4];
    go->GetNodeValue(i, node);
    if (node[1] != 1.0)
    {
      return true;
    }
  }
  return false;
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

//------------------------------------------------------------------------------
vtkHybridVolumeRayCastMapper::vtkHybridVolumeRayCastMapper() = default;

vtkHybridVolumeRayCastMapper::~vtkHybridVolumeRayCastMapper()
{
  delete this->SlabTimer;
  delete this->HoleTimer;
}

//------------------------------------------------------------------------------
std::string vtkHybridVolumeRayCastMapper::GetFrameStatisticsJSON() const
{
  return this->Statistics.ToJSON();
}

//------------------------------------------------------------------------------
void vtkHybridVolumeRayCastMapper::Render(vtkRenderer* ren, vtkVolume* vol)
{
  this->LastError.clear();
  if (!this->RenderFrame(ren, vol) && !this->LastError.empty())
  {
    vtkErrorMacro(<< this->LastError);
  }
}

//------------------------------------------------------------------------------
void vtkHybridVolumeRayCastMapper::BuildBoxes(vtkImageData* input, std::vector<double>& boxes) const
{
  const int* dims = this->Volume->GetDimensions();
  const double full[6] = { 0.0, dims[0] - 1.0, 0.0, dims[1] - 1.0, 0.0, dims[2] - 1.0 };
  boxes.clear();
  if (!this->Cropping)
  {
    boxes.insert(boxes.end(), full, full + 6);
    return;
  }
  // Cropping planes are in data coordinates; the regions are numbered x + 3y + 9z.
  double origin[3], spacing[3], cut[6];
  int extent[6];
  input->GetOrigin(origin);
  input->GetSpacing(spacing);
  input->GetExtent(extent);
  for (int a = 0; a < 3; ++a)
  {
    double p0 = (this->CroppingRegionPlanes[2 * a] - origin[a]) / spacing[a] - extent[2 * a];
    double p1 = (this->CroppingRegionPlanes[2 * a + 1] - origin[a]) / spacing[a] - extent[2 * a];
    cut[2 * a] = std::min(p0, p1);
    cut[2 * a + 1] = std::max(p0, p1);
  }
  for (int region = 0; region < 27; ++region)
  {
    if (!(this->CroppingRegionFlags & (1 << region)))
    {
      continue;
    }
    const int idx[3] = { region % 3, (region / 3) % 3, region / 9 };
    double box[6];
    bool empty = false;
    for (int a = 0; a < 3; ++a)
    {
      const double lo = idx[a] == 0 ? full[2 * a] : cut[2 * a + (idx[a] == 1 ? 0 : 1)];
      const double hi = idx[a] == 2 ? full[2 * a + 1] : cut[2 * a + (idx[a] == 0 ? 0 : 1)];
      box[2 * a] = std::max(lo, full[2 * a]);
      box[2 * a + 1] = std::min(hi, full[2 * a + 1]);
      empty = empty || box[2 * a] > box[2 * a + 1];
    }
    if (!empty)
    {
      boxes.insert(boxes.end(), box, box + 6);
    }
  }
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
  rect[0] = std::max(0, static_cast<int>(std::floor((lo[0] + 1.0) * 0.5 * w)) - 1);
  rect[1] = std::max(0, static_cast<int>(std::floor((lo[1] + 1.0) * 0.5 * h)) - 1);
  rect[2] = std::min(w, static_cast<int>(std::ceil((hi[0] + 1.0) * 0.5 * w)) + 1);
  rect[3] = std::min(h, static_cast<int>(std::ceil((hi[1] + 1.0) * 0.5 * h)) + 1);
  return rect[2] > rect[0] && rect[3] > rect[1];
}

//------------------------------------------------------------------------------
bool vtkHybridVolumeRayCastMapper::RenderFrame(vtkRenderer* ren, vtkVolume* vol)
{
  const Clock::time_point start = Clock::now();
  vtkHybridFrameStatistics st;
  st.SlabSteps = this->SlabSteps;

  vtkOpenGLRenderWindow* win = vtkOpenGLRenderWindow::SafeDownCast(ren->GetRenderWindow());
  if (!win)
  {
    this->LastError = "vtkHybridVolumeRayCastMapper needs an OpenGL render window";
    return false;
  }
  if (this->GetNumberOfInputConnections(0) > 0)
  {
    this->GetInputAlgorithm()->Update();
  }
  vtkImageData* input = vtkImageData::SafeDownCast(this->GetInputDataObject(0, 0));
  vtkVolumeProperty* property = vol->GetProperty();
  if (!input || !property)
  {
    this->LastError = !input ? "no input image data" : "the volume has no property";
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
  if (!this->Volume->Update(input, arrayName))
  {
    this->LastError = this->Volume->GetError();
    return false;
  }
  const int blend = this->GetBlendMode();
  if (blend != COMPOSITE_BLEND && blend != MAXIMUM_INTENSITY_BLEND &&
    blend != MINIMUM_INTENSITY_BLEND && blend != AVERAGE_INTENSITY_BLEND && blend != ADDITIVE_BLEND)
  {
    this->LastError = "blend mode " + std::to_string(blend) + " is not supported";
    return false;
  }
  this->Table->Update(property, this->Volume->GetRange());
  const bool linear = property->GetInterpolationType() == VTK_LINEAR_INTERPOLATION;

  int w, h, x0, y0;
  ren->GetTiledSizeAndOrigin(&w, &h, &x0, &y0);
  st.Width = w;
  st.Height = h;
  vtkHybridShaderFeatures features;
  features.BlendMode = blend;
  features.Linear = linear;
  features.Shading = blend == COMPOSITE_BLEND && property->GetShade(0) != 0;
  features.GradientOpacity = blend == COMPOSITE_BLEND && HasEffectiveGradientOpacity(property);
  features.Unroll = vtkHybridShaderComposer::UnrollFor(this->SlabSteps);
  st.ShaderFeatures = features.Names();
  if (w < 1 || h < 1 || (blend == COMPOSITE_BLEND && this->Table->IsFullyTransparent()))
  {
    st.FrameMs = Ms(start, Clock::now());
    this->Statistics = st; // nothing can be visible: no pass runs
    return true;
  }

  // Geometry: NDC -> world, world -> index space.
  double ndcToWorld[16], worldToIndex[16];
  vtkHybridShadingParameters shading;
  {
    vtkNew<vtkMatrix4x4> m;
    m->DeepCopy(ren->GetActiveCamera()->GetCompositeProjectionTransformMatrix(
      ren->GetTiledAspectRatio(), -1, 1));
    m->Invert();
    ToArray(m, ndcToWorld);

    // Index space counts from the extent's first point: data = origin + D * spacing * (ext0 + ijk).
    double origin[3], spacing[3];
    int extent[6];
    input->GetOrigin(origin);
    input->GetSpacing(spacing);
    input->GetExtent(extent);
    vtkNew<vtkMatrix4x4> indexToData;
    vtkMatrix3x3* dir = input->GetDirectionMatrix();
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
    vtkMatrix4x4::Multiply4x4(vol->GetMatrix(), indexToData, indexToWorld);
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
    if (features.Shading || features.GradientOpacity)
    {
      this->ComputeShading(ren, property, indexToWorld, shading);
    }
    indexToWorld->Invert();
    ToArray(indexToWorld, worldToIndex);
    st.SampleDistance = this->AutoAdjustSampleDistances ? 0.5 * scaleMin : this->SampleDistance;
  }
  // Keep per-segment sample counts exact in float (2^24) along the box diagonal.
  {
    const double* b = vol->GetBounds();
    const double diag =
      std::sqrt((b[1] - b[0]) * (b[1] - b[0]) + (b[3] - b[2]) * (b[3] - b[2]) +
        (b[5] - b[4]) * (b[5] - b[4]));
    if (std::isfinite(diag) && diag / st.SampleDistance > 16777000.0)
    {
      st.SampleDistance = diag / 16777000.0;
      vtkWarningMacro(<< "sample distance raised to " << st.SampleDistance
                      << " (more than 2^24 samples per ray)");
    }
  }

  // Empty-space skipping.
  int classify = -1;
  if (this->EmptySpaceSkipping)
  {
    if (blend == COMPOSITE_BLEND && this->Table->HasTransparentRange())
    {
      classify = vtkHybridMacroCellGrid::OPACITY;
    }
    else if (blend == MAXIMUM_INTENSITY_BLEND)
    {
      classify = vtkHybridMacroCellGrid::MAXIMUM;
    }
    else if (blend == MINIMUM_INTENSITY_BLEND)
    {
      classify = vtkHybridMacroCellGrid::MINIMUM;
    }
  }
  if (classify >= 0)
  {
    this->Grid->SetBlockSize(this->MacroCellSize);
    this->Grid->UpdateRanges(this->Volume);
    if (this->ClassifiedTableTime != this->Table->GetMTime() ||
      this->ClassifiedGridTime != this->Grid->GetRangesTime() || this->ClassifiedMode != classify)
    {
      this->Grid->Classify(this->Table, classify);
      this->ClassifiedTableTime = this->Table->GetMTime();
      this->ClassifiedGridTime = this->Grid->GetRangesTime();
      this->ClassifiedMode = classify;
    }
    st.CPUFeatures.emplace_back("empty_space_skipping");
  }

  // Opaque geometry: its depth clips the rays.
  std::vector<float> depth;
  {
    bool opaque = false;
    vtkPropCollection* props = ren->GetViewProps();
    vtkCollectionSimpleIterator it;
    props->InitTraversal(it);
    while (vtkProp* p = props->GetNextProp(it))
    {
      opaque = opaque || (p != vol && p->GetVisibility() && p->HasOpaqueGeometry());
    }
    if (opaque)
    {
      depth.resize(static_cast<size_t>(w) * h);
      vtkOpenGLState* state = win->GetState();
      GLint samples = 0;
      glGetIntegerv(GL_SAMPLES, &samples);
      if (samples > 0)
      {
        // A multisampled target: VTK's read-back resolves it first.
        vtkOpenGLState::ScopedglEnableDisable ss(state, GL_SCISSOR_TEST);
        win->GetZbufferData(x0, y0, x0 + w - 1, y0 + h - 1, depth.data());
      }
      else
      {
        // Whatever framebuffer the opaque pass drew into (a render pass's, or the window's).
        GLint drawFbo = 0;
        glGetIntegerv(GL_DRAW_FRAMEBUFFER_BINDING, &drawFbo);
        state->PushReadFramebufferBinding();
        glBindFramebuffer(GL_READ_FRAMEBUFFER, drawFbo);
        // One float a pixel: rows need pack alignment 1 (VTK's own value) for any width.
        state->vtkglPixelStorei(GL_PACK_ALIGNMENT, 1);
        glReadPixels(x0, y0, w, h, GL_DEPTH_COMPONENT, GL_FLOAT, depth.data());
        state->PopReadFramebufferBinding();
      }
      st.CPUFeatures.emplace_back("opaque_depth");
    }
  }

  std::vector<double> boxes, planes;
  this->BuildBoxes(input, boxes);
  this->BuildPlanes(planes);
  if (this->Cropping)
  {
    st.CPUFeatures.emplace_back("cropping");
  }
  if (!planes.empty())
  {
    st.CPUFeatures.emplace_back("clipping_planes");
  }
  if (boxes.empty())
  {
    st.FrameMs = Ms(start, Clock::now());
    this->Statistics = st;
    return true;
  }

  vtkHybridRayGenerator* gen = this->Generator;
  gen->SetViewport(w, h);
  gen->SetNDCToWorld(ndcToWorld);
  gen->SetWorldToIndex(worldToIndex);
  gen->SetBoxes(boxes);
  gen->SetPlanes(planes);
  gen->SetDepth(depth.empty() ? nullptr : depth.data());
  gen->SetGrid(classify >= 0 ? this->Grid.Get() : nullptr);
  gen->SetSampleDistance(st.SampleDistance);
  gen->SetSlabSteps(this->SlabSteps);
  gen->SetJitter(this->UseJittering);
  if (this->UseJittering)
  {
    st.CPUFeatures.emplace_back("jittering");
  }

  const double tauMax = this->OpacityThreshold >= 1.0
    ? 1e30
    : -std::log1p(-std::max(this->OpacityThreshold, 0.0));
  // Gradient opacity can only lower the opacity, so the CPU bound would need the gradient:
  // with it on, every candidate stays a hole and the GPU decides.
  // And no prediction when no ray can saturate within the slab: N steps of at most the
  // table's largest extinction stay below the termination depth; nor when the last frame of
  // the very same scene (camera, volume, property, data, mapper settings) proved almost no ray
  // saturated: the GPU checks every hole anyway.
  vtkMTimeType sceneTime = std::max(ren->GetActiveCamera()->GetMTime(), vol->GetMTime());
  sceneTime = std::max(sceneTime, property->GetMTime());
  sceneTime = std::max(sceneTime, this->Table->GetMTime());
  sceneTime = std::max(sceneTime, this->Volume->GetBuildTime());
  sceneTime = std::max(sceneTime, this->GetMTime());
  const bool provedUseless = !this->PredictionPaysOff && sceneTime == this->PredictionSceneTime;
  const bool canSaturate =
    static_cast<double>(this->SlabSteps) * st.SampleDistance * this->Table->GetMaxSigma() >=
    tauMax;
  const bool predict = this->HolePrediction && blend == COMPOSITE_BLEND &&
    !features.GradientOpacity && canSaturate && !provedUseless;
  if (this->HolePrediction && blend == COMPOSITE_BLEND && !features.GradientOpacity && !predict)
  {
    st.PredictionSkipped = !canSaturate ? "cannot_saturate" : "spared_nothing_last_frame";
  }
  this->Predictor->SetVolume(this->Volume);
  this->Predictor->SetTable(this->Table);
  this->Predictor->SetTerminationDepth(tauMax);
  this->Predictor->SetLinearInterpolation(linear);

  // GPU resources.
  Clock::time_point t = Clock::now();
  if (!this->Passes->UploadVolume(win, this->Volume, linear) ||
    !this->Passes->UploadTable(win, this->Table) ||
    !this->Passes->BeginFrame(win, w, h, features, static_cast<float>(tauMax)))
  {
    this->LastError = this->Passes->GetError();
    return false;
  }
  if (features.Shading || features.GradientOpacity)
  {
    this->Passes->SetShading(win, shading);
  }
  if (blend == AVERAGE_INTENSITY_BLEND)
  {
    this->Passes->SetAverageRange(
      this->AverageIPScalarRange[0], this->AverageIPScalarRange[1], this->Volume->GetRange());
  }
  st.UploadMs += Ms(t, Clock::now());

  // GPU timers of the previous frame.
  if (vtkOpenGLRenderTimer::IsSupported())
  {
    if (!this->SlabTimer)
    {
      this->SlabTimer = new vtkOpenGLRenderTimer;
      this->HoleTimer = new vtkOpenGLRenderTimer;
    }
    st.GPUSlabMs = 1000.0 * this->SlabTimer->GetReusableElapsedSeconds();
    st.GPUHoleMs = 1000.0 * this->HoleTimer->GetReusableElapsedSeconds();
  }

  // Steps 1-3, tile by tile: rays of tile i, its slab on the GPU, then the prediction of the
  // previous tile while the GPU works.
  int rect[4];
  if (!this->ScreenRect(ren, vol, w, h, rect))
  {
    st.FrameMs = Ms(start, Clock::now());
    this->Statistics = st;
    return true;
  }
  const int ts = this->TileSize;
  std::vector<vtkHybridRayTile> tiles;
  for (int ty = rect[1]; ty < rect[3]; ty += ts)
  {
    for (int tx = rect[0]; tx < rect[2]; tx += ts)
    {
      vtkHybridRayTile tile;
      tile.X0 = tx;
      tile.Y0 = ty;
      tile.Width = std::min(ts, rect[2] - tx);
      tile.Height = std::min(ts, rect[3] - ty);
      tiles.push_back(std::move(tile));
    }
  }
  st.Tiles = static_cast<int>(tiles.size());
  if (this->SlabTimer)
  {
    this->SlabTimer->ReusableStart();
  }
  int drawn[4] = { w, h, 0, 0 };
  int pending = -1;
  bool predicted = false;
  auto predictTile = [&](int i) {
    const Clock::time_point p0 = Clock::now();
    vtkHybridRayTile& tile = tiles[i];
    if (predict && !tile.Holes.empty())
    {
      st.PredictedSaturated += this->Predictor->Predict(tile);
      predicted = true;
    }
    else
    {
      tile.PredictedSaturated.assign(tile.Holes.size(), 0);
    }
    st.HolePredictionMs += Ms(p0, Clock::now());
  };
  for (size_t i = 0; i < tiles.size(); ++i)
  {
    vtkHybridRayTile& tile = tiles[i];
    t = Clock::now();
    gen->Generate(tile);
    st.RayDeterminationMs += Ms(t, Clock::now());
    st.Rays += tile.Rays;
    st.HoleCandidates += static_cast<long long>(tile.Holes.size());
    st.SlabSamples += tile.SlabSamples;
    st.SkippedSamples += std::max(0.0, tile.BoxSamples - tile.PlannedSamples);
    if (tile.Rays == 0)
    {
      continue; // no GPU draw for a tile that no ray enters
    }
    t = Clock::now();
    this->Passes->DrawSlab(win, tile, st.TilesDrawn, ts);
    if (!this->Passes->GetError().empty())
    {
      this->LastError = this->Passes->GetError();
      return false;
    }
    if (this->SynchronizeStages)
    {
      glFinish();
    }
    st.SlabMs += Ms(t, Clock::now());
    ++st.TilesDrawn;
    drawn[0] = std::min(drawn[0], tile.X0);
    drawn[1] = std::min(drawn[1], tile.Y0);
    drawn[2] = std::max(drawn[2], tile.X0 + tile.Width);
    drawn[3] = std::max(drawn[3], tile.Y0 + tile.Height);
    if (pending >= 0)
    {
      predictTile(pending);
    }
    pending = static_cast<int>(i);
  }
  if (pending >= 0)
  {
    predictTile(pending);
  }
  if (this->SlabTimer)
  {
    this->SlabTimer->ReusableStop();
  }
  st.Passes.emplace_back("ray_determination");
  if (st.TilesDrawn == 0)
  {
    st.FrameMs = Ms(start, Clock::now());
    this->Statistics = st;
    return true;
  }
  st.Passes.emplace_back("slab");
  if (predicted)
  {
    st.Passes.emplace_back("hole_prediction");
  }
  if (predict)
  {
    // Worth it again next frame only if it spared a noticeable share of the holes.
    this->PredictionPaysOff = st.PredictedSaturated * 100 >= st.HoleCandidates;
    this->PredictionSceneTime = sceneTime;
  }
  else if (!provedUseless)
  {
    this->PredictionPaysOff = true;
  }

  // Step 4: one point per hole ray, its remaining segments in a buffer texture.
  std::vector<float> points, segments;
  std::vector<int> holeTiles; // x0, y0, x1, y1 of each tile that keeps a hole
  double longestHole = 0.0;
  for (const vtkHybridRayTile& tile : tiles)
  {
    const size_t before = points.size();
    for (size_t k = 0; k < tile.Holes.size(); ++k)
    {
      if (tile.PredictedSaturated.size() == tile.Holes.size() && tile.PredictedSaturated[k])
      {
        continue;
      }
      const vtkHybridHoleRay& hole = tile.Holes[k];
      points.insert(points.end(),
        { static_cast<float>(hole.X), static_cast<float>(hole.Y),
          static_cast<float>(segments.size() / 8), static_cast<float>(hole.NumberOfSegments) });
      segments.insert(segments.end(), tile.Segments.begin() + 8 * hole.FirstSegment,
        tile.Segments.begin() + 8 * (hole.FirstSegment + hole.NumberOfSegments));
      st.HoleSamples += hole.RemainingSamples;
      longestHole = std::max(longestHole, hole.RemainingSamples);
    }
    if (points.size() > before)
    {
      holeTiles.insert(holeTiles.end(),
        { tile.X0, tile.Y0, tile.X0 + tile.Width, tile.Y0 + tile.Height });
    }
  }
  st.HoleRays = static_cast<long long>(points.size() / 4);
  const bool holes = st.HoleRays > 0;
  if (holes)
  {
    t = Clock::now();
    if (this->HoleTimer)
    {
      this->HoleTimer->ReusableStart();
    }
    this->Passes->DrawHoles(
      win, points, segments, this->HoleFillMode == HOLE_FILL_PIXELS, holeTiles,
      vtkHybridShaderComposer::UnrollFor(longestHole));
    if (this->HoleTimer)
    {
      this->HoleTimer->ReusableStop();
    }
    if (this->SynchronizeStages)
    {
      glFinish();
    }
    st.HoleFillingMs = Ms(t, Clock::now());
    if (!this->Passes->GetError().empty())
    {
      this->LastError = this->Passes->GetError();
      return false;
    }
    st.Passes.emplace_back("hole_filling");
    st.ShaderFeatures.emplace_back(
      this->HoleFillMode == HOLE_FILL_PIXELS ? "hole_pixels" : "hole_points");
    const int unroll = vtkHybridShaderComposer::UnrollFor(longestHole);
    if (unroll > 1)
    {
      st.ShaderFeatures.emplace_back("hole_unrolled_" + std::to_string(unroll));
    }
  }

  if (this->VerifyPrediction && blend == COMPOSITE_BLEND)
  {
    const std::vector<float> slab = this->Passes->ReadSlabState(win);
    st.FalseHoles = 0;
    st.MissedHoles = 0;
    for (const vtkHybridRayTile& tile : tiles)
    {
      for (size_t k = 0; k < tile.Holes.size(); ++k)
      {
        const vtkHybridHoleRay& hole = tile.Holes[k];
        const float tau = slab[4 * (static_cast<size_t>(hole.Y) * w + hole.X) + 3];
        const bool saturated = tau >= static_cast<float>(tauMax);
        const bool predicted = k < tile.PredictedSaturated.size() && tile.PredictedSaturated[k];
        st.FalseHoles += (!predicted && saturated) ? 1 : 0;
        st.MissedHoles += (predicted && !saturated) ? 1 : 0;
      }
    }
  }

  t = Clock::now();
  const int origin[2] = { x0, y0 };
  if (!this->Passes->Composite(win, origin, drawn, holes))
  {
    this->LastError = this->Passes->GetError();
    return false;
  }
  if (this->SynchronizeStages)
  {
    glFinish();
  }
  st.CompositeMs = Ms(t, Clock::now());
  st.Passes.emplace_back("composite");
  if (holes)
  {
    st.ShaderFeatures.emplace_back("hole_state");
  }
  if (blend == COMPOSITE_BLEND)
  {
    st.ShaderFeatures.emplace_back("early_termination");
  }
  st.FrameMs = Ms(start, Clock::now());
  this->Statistics = st;
  if (this->AutoBalance)
  {
    this->Balance();
  }
  return true;
}

//------------------------------------------------------------------------------
void vtkHybridVolumeRayCastMapper::ComputeShading(vtkRenderer* ren, vtkVolumeProperty* property,
  vtkMatrix4x4* indexToWorld, vtkHybridShadingParameters& sh) const
{
  // A: index -> world (linear part); gradients transform with A^-T.
  vtkNew<vtkMatrix3x3> a, aInvT, view, tmp;
  for (int r = 0; r < 3; ++r)
  {
    for (int c = 0; c < 3; ++c)
    {
      a->SetElement(r, c, indexToWorld->GetElement(r, c));
    }
  }
  aInvT->DeepCopy(a);
  aInvT->Invert();
  aInvT->Transpose();
  vtkMatrix4x4* viewMatrix = ren->GetActiveCamera()->GetViewTransformMatrix();
  for (int r = 0; r < 3; ++r)
  {
    for (int c = 0; c < 3; ++c)
    {
      view->SetElement(r, c, viewMatrix->GetElement(r, c));
    }
  }
  auto columnMajor = [](vtkMatrix3x3* m, double scale, float out[9]) {
    for (int r = 0; r < 3; ++r)
    {
      for (int c = 0; c < 3; ++c)
      {
        out[3 * c + r] = static_cast<float>(scale * m->GetElement(r, c));
      }
    }
  };
  const double* range = this->Volume->GetRange();
  columnMajor(aInvT, range[1] - range[0], sh.GradientToWorld);
  vtkMatrix3x3::Multiply3x3(view, aInvT, tmp);
  columnMajor(tmp, 1.0, sh.GradientToView);
  vtkMatrix3x3::Multiply3x3(view, a, tmp);
  columnMajor(tmp, 1.0, sh.IndexToView);

  sh.Ambient = static_cast<float>(property->GetAmbient(0));
  sh.Diffuse = static_cast<float>(property->GetDiffuse(0));
  sh.Specular = static_cast<float>(property->GetSpecular(0));
  sh.SpecularPower = static_cast<float>(property->GetSpecularPower(0));
  sh.TwoSided = ren->GetTwoSidedLighting();
  sh.LightCount = 0;
  vtkLightCollection* lights = ren->GetLights();
  vtkCollectionSimpleIterator it;
  lights->InitTraversal(it);
  while (vtkLight* light = lights->GetNextLight(it))
  {
    if (!light->GetSwitch() || sh.LightCount >= 8)
    {
      continue;
    }
    double l[3];
    if (light->LightTypeIsHeadlight())
    {
      l[0] = 0.0;
      l[1] = 0.0;
      l[2] = 1.0;
    }
    else
    {
      double p[3], f[3], w[3];
      light->GetTransformedPosition(p);
      light->GetTransformedFocalPoint(f);
      for (int c = 0; c < 3; ++c)
      {
        w[c] = p[c] - f[c];
      }
      view->MultiplyPoint(w, l);
      const double len = std::sqrt(l[0] * l[0] + l[1] * l[1] + l[2] * l[2]);
      for (double& c : l)
      {
        c = len > 0.0 ? c / len : 0.0;
      }
    }
    const double intensity = light->GetIntensity();
    double dc[3], sc[3];
    light->GetDiffuseColor(dc);
    light->GetSpecularColor(sc);
    for (int c = 0; c < 3; ++c)
    {
      sh.LightDirection[3 * sh.LightCount + c] = static_cast<float>(l[c]);
      sh.LightDiffuse[3 * sh.LightCount + c] = static_cast<float>(dc[c] * intensity);
      sh.LightSpecular[3 * sh.LightCount + c] = static_cast<float>(sc[c] * intensity);
    }
    ++sh.LightCount;
  }

  if (HasEffectiveGradientOpacity(property))
  {
    vtkPiecewiseFunction* go = property->GetGradientOpacity(0);
    double r[2];
    go->GetRange(r);
    if (!(r[1] > r[0]))
    {
      r[1] = r[0] + 1.0;
    }
    const int n = 1024;
    sh.GradientTable.resize(n);
    for (int i = 0; i < n; ++i)
    {
      const double v = go->GetValue(r[0] + (r[1] - r[0]) * i / (n - 1));
      sh.GradientTable[i] = static_cast<float>(std::isfinite(v) ? std::min(std::max(v, 0.0), 1.0) : 0.0);
    }
    sh.GradientTableMap[0] = static_cast<float>((n - 1) / (r[1] - r[0]));
    sh.GradientTableMap[1] = static_cast<float>(-r[0] * (n - 1) / (r[1] - r[0]));
  }
}

//------------------------------------------------------------------------------
void vtkHybridVolumeRayCastMapper::Balance()
{
  // Hill climbing on the frame time: keep stepping N the same way while frames get faster;
  // on a slower frame turn back with a smaller step. Once the step is below 5 % N stays, until
  // the frame time drifts by more than 25 % from the settled one (a new view, new data).
  const double ms = this->Statistics.FrameMs;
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
}

//------------------------------------------------------------------------------
void vtkHybridVolumeRayCastMapper::ReleaseGraphicsResources(vtkWindow* win)
{
  this->Passes->ReleaseGraphicsResources(win);
  if (this->SlabTimer)
  {
    this->SlabTimer->ReleaseGraphicsResources();
    this->HoleTimer->ReleaseGraphicsResources();
  }
  this->Superclass::ReleaseGraphicsResources(win);
}

//------------------------------------------------------------------------------
void vtkHybridVolumeRayCastMapper::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "SlabSteps: " << this->SlabSteps << "\n";
  os << indent << "TileSize: " << this->TileSize << "\n";
  os << indent << "AutoBalance: " << this->AutoBalance << "\n";
  os << indent << "SampleDistance: " << this->SampleDistance << "\n";
  os << indent << "AutoAdjustSampleDistances: " << this->AutoAdjustSampleDistances << "\n";
  os << indent << "OpacityThreshold: " << this->OpacityThreshold << "\n";
  os << indent << "MacroCellSize: " << this->MacroCellSize << "\n";
  os << indent << "UseJittering: " << this->UseJittering << "\n";
  os << indent << "EmptySpaceSkipping: " << this->EmptySpaceSkipping << "\n";
  os << indent << "HolePrediction: " << this->HolePrediction << "\n";
  os << indent << "VerifyPrediction: " << this->VerifyPrediction << "\n";
  os << indent << "SynchronizeStages: " << this->SynchronizeStages << "\n";
  os << indent << "HoleFillMode: "
     << (this->HoleFillMode == HOLE_FILL_PIXELS ? "pixels" : "points") << "\n";
}
