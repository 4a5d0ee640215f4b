/**
 * @file   vtkHybridRayTile.h
 * @brief  Plain data that flows from ray determination (CPU) to the GPU passes for one tile.
 *
 * Per pixel of the tile: the entry texel (first sample position in index space, number of
 * samples the slab pass takes) and the direction texel (index-space step, world step length).
 * Per hole candidate: its pixel and its remaining segments, each two texels:
 * (start.xyz, count) and (step.xyz, step length).
 */
#ifndef vtkHybridRayTile_h
#define vtkHybridRayTile_h

#include "vtkType.h" // for vtkIdType

#include <cstdint> // for uint8_t
#include <vector>  // for std::vector

struct vtkHybridHoleRay
{
  int X = 0, Y = 0;          ///< pixel in the viewport
  int FirstSegment = 0;      ///< index into vtkHybridRayTile::Segments (in segments, not floats)
  int NumberOfSegments = 0;  ///< remaining non-empty segments past the slab
  double RemainingSamples = 0;
};

struct vtkHybridRayTile
{
  int X0 = 0, Y0 = 0, Width = 0, Height = 0;
  std::vector<float> Entry;              ///< 4 floats a pixel
  std::vector<float> Direction;          ///< 4 floats a pixel
  std::vector<vtkHybridHoleRay> Holes;   ///< rays with work left after the slab
  std::vector<uint8_t> PredictedSaturated; ///< per hole: the CPU proved the slab saturates it
  std::vector<float> Segments;           ///< 8 floats a segment
  vtkIdType Rays = 0;                    ///< pixels whose ray meets non-empty space
  double SlabSamples = 0;                ///< samples the slab pass takes (upper bound)
  double PlannedSamples = 0;             ///< samples of all non-empty segments
  double BoxSamples = 0;                 ///< samples without empty-space skipping
};

#endif
