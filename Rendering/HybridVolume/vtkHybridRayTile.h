/**
 * @file   vtkHybridRayTile.h
 * @brief  Plain data that flows from ray determination (CPU) to the GPU passes for one tile.
 *
 * Every pixel of the tile has a ray; every ray a list of non-empty segments (empty space is
 * already skipped). A segment is two texels of four floats: (start.xyz, steps) and
 * (step.xyz, step length), positions in volume index space. The slab pass takes the first
 * SlabSteps steps of a ray's list, across the empty gaps between its segments; the
 * hole-filling pass resumes where the slab stopped. Indices are integers (exact for any
 * image size), sample counts per segment are exact in float up to 2^24.
 */
#ifndef vtkHybridRayTile_h
#define vtkHybridRayTile_h

#include "vtkType.h" // for vtkIdType

#include <cstdint> // for uint8_t, int32_t
#include <vector>  // for std::vector

/// A ray that still has steps left after the slab pass.
struct vtkHybridHoleRay
{
  int X = 0, Y = 0;            ///< pixel in the viewport
  int Segment = 0;             ///< tile-local segment where the slab pass stopped
  int Skip = 0;                ///< steps of that segment the slab pass took
  double RemainingSamples = 0; ///< steps left for hole filling
};

struct vtkHybridRayTile
{
  /// Integers per pixel in Index: first segment, number of segments, steps (clamped), unused.
  static constexpr int IndexComponents = 4;
  /// Floats per segment in Segments.
  static constexpr int SegmentFloats = 8;

  int X0 = 0, Y0 = 0, Width = 0, Height = 0;
  std::vector<int32_t> Index;            ///< IndexComponents ints a pixel, row 0 at the bottom
  std::vector<float> Segments;           ///< SegmentFloats floats a segment
  std::vector<vtkHybridHoleRay> Holes;   ///< rays with steps left after the slab
  std::vector<uint8_t> PredictedSaturated; ///< per hole: the CPU proved the slab saturates it
  vtkIdType Rays = 0;                    ///< pixels whose ray meets non-empty space
  double SlabSamples = 0;                ///< steps the slab pass takes (upper bound)
  double PlannedSamples = 0;             ///< steps of all non-empty segments
  double BoxSamples = 0;                 ///< steps without empty-space skipping
  double LongestRay = 0;                 ///< most steps of any ray of the tile
  double LongestHole = 0;                ///< most steps any hole has left

  vtkIdType GetNumberOfSegments() const
  {
    return static_cast<vtkIdType>(this->Segments.size() / SegmentFloats);
  }
};

#endif
