#include "vtkHybridFrameStatistics.h"

#include <cmath>
#include <sstream>

namespace
{
std::string Number(double v)
{
  if (!std::isfinite(v))
  {
    return "null";
  }
  std::ostringstream s;
  s.precision(10);
  s << v;
  return s.str();
}

std::string List(const std::vector<std::string>& items)
{
  std::string out = "[";
  for (size_t i = 0; i < items.size(); ++i)
  {
    out += (i ? ", \"" : "\"") + items[i] + "\"";
  }
  return out + "]";
}
}

std::string vtkHybridFrameStatistics::ToJSON() const
{
  std::ostringstream s;
  s << "{\"mapper\": \"hybrid\", \"frame_ms\": " << Number(this->FrameMs)
    << ", \"stages_ms\": {\"ray_determination\": " << Number(this->RayDeterminationMs)
    << ", \"upload\": " << Number(this->UploadMs) << ", \"slab\": " << Number(this->SlabMs)
    << ", \"hole_prediction\": " << Number(this->HolePredictionMs)
    << ", \"hole_filling\": " << Number(this->HoleFillingMs)
    << ", \"composite\": " << Number(this->CompositeMs) << "}"
    << ", \"synchronize_ms\": " << Number(this->SynchronizeMs)
    << ", \"frame_id\": " << this->FrameId << ", \"gpu_frame_ms\": " << Number(this->GPUFrameMs)
    << ", \"measured_frame\": " << this->MeasuredFrame
    << ", \"rays\": " << this->Rays << ", \"hole_candidates\": " << this->HoleCandidates
    << ", \"hole_rays\": " << this->HoleRays
    << ", \"predicted_saturated\": " << this->PredictedSaturated
    << ", \"false_holes\": " << this->FalseHoles << ", \"missed_holes\": " << this->MissedHoles
    << ", \"gpu_samples\": " << Number(this->SlabSamples + this->HoleSamples)
    << ", \"slab_samples\": " << Number(this->SlabSamples)
    << ", \"hole_samples\": " << Number(this->HoleSamples)
    << ", \"cpu_samples\": " << Number(this->CPUSamples)
    << ", \"skipped_samples\": " << Number(this->SkippedSamples) << ", \"tiles\": " << this->Tiles
    << ", \"tiles_drawn\": " << this->TilesDrawn << ", \"tile_size\": " << this->TileSize
    << ", \"gpu_idle_tiles\": " << this->GPUIdleTiles << ", \"packets\": " << this->Packets
    << ", \"refused_packets\": " << this->RefusedPackets << ", \"spans\": " << this->Spans
    << ", \"slab_pixels\": " << this->SlabPixels
    << ", \"slab_rectangles\": " << this->SlabRectangles
    << ", \"longest_ray\": " << Number(this->LongestRay)
    << ", \"shaders_compiled\": " << this->ShadersCompiled
    << ", \"slab_steps\": " << this->SlabSteps
    << ", \"slab_steps_used\": " << this->SlabStepsUsed
    << ", \"sample_distance\": " << Number(this->SampleDistance)
    << ", \"reconstruction_filter_weight\": " << Number(this->ReconstructionFilterWeight)
    << ", \"width\": " << this->Width << ", \"height\": " << this->Height
    << ", \"ray_width\": " << this->RayWidth << ", \"ray_height\": " << this->RayHeight
    << ", \"image_sample_distance\": " << Number(this->ImageSampleDistance)
    << ", \"allocated_ms\": " << Number(this->AllocatedMs)
    << ", \"volume_texture\": \"" << this->VolumeTexture << "\""
    << ", \"shader_features\": " << List(this->ShaderFeatures)
    << ", \"passes\": " << List(this->Passes)
    << ", \"cpu_features\": " << List(this->CPUFeatures)
    << ", \"hole_prediction_skipped\": \"" << this->PredictionSkipped << "\""
    << ", \"stages\": {";
  for (size_t i = 0; i < this->Stages.size(); ++i)
  {
    const Stage& g = this->Stages[i];
    s << (i ? ", " : "") << "\"" << g.Name << "\": {\"eligible\": " << (g.Eligible ? "true" : "false")
      << ", \"ran\": " << (g.Ran ? "true" : "false")
      << ", \"exploring\": " << (g.Exploring ? "true" : "false")
      << ", \"cost_ms\": " << Number(g.CostMs) << ", \"gain_ms\": " << Number(g.GainMs)
      << ", \"explorations\": " << g.Explorations << ", \"reason\": \"" << g.Reason << "\"}";
  }
  s << "}}";
  return s.str();
}
