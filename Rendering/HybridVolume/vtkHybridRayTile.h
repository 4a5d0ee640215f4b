/**
 * @file   vtkHybridRayTile.h
 * @brief  Plain data that flows from ray determination (CPU) to the GPU passes for one tile.
 *
 * The CPU determines empty space per *packet* of PacketSize x PacketSize pixels: one list of
 * non-empty spans of the near-far parameter lambda (a ray's point is near + lambda * (far -
 * near), affine in the pixel position) that covers every ray of the packet. The GPU builds
 * each pixel's ray itself (the camera, the volume box, clipping planes, opaque depth), clips the
 * packet's spans to it and takes equal steps of at most the sample distance in each span. The
 * slab pass takes a ray's first SlabSteps steps across its spans (the gaps between them cost
 * nothing); the hole-filling pass resumes where the slab stopped. Indices are integers.
 *
 * Per packet: first span, number of spans, an upper bound of the steps of any of its rays, and
 * the packet's reference lambda (a float's bits): spans are stored relative to it, so that the
 * GPU measures a span's length without cancelling two nearby absolute lambdas (the reference in
 * units of 2^-24, exact as an integer and as a float).
 */
#ifndef vtkHybridRayTile_h
#define vtkHybridRayTile_h

#include "vtkType.h" // for vtkIdType

#include <cstdint> // for uint8_t, int32_t
#include <vector>  // for std::vector

/// A ray that may still have steps left after the slab pass (its pixel).
struct vtkHybridHoleRay
{
  int X = 0, Y = 0;            ///< pixel in the viewport
  double RemainingSamples = 0; ///< steps left for hole filling (as the CPU counts them)
};

struct vtkHybridRayTile
{
  /// Integers per packet in Index: first span, number of spans, step bound, reference lambda.
  static constexpr int IndexComponents = 4;

  int X0 = 0, Y0 = 0, Width = 0, Height = 0;
  int PacketSize = 1;
  int PacketsX = 0, PacketsY = 0;
  std::vector<int32_t> Index;            ///< IndexComponents ints a packet, row 0 at the bottom
  std::vector<float> Spans;              ///< 2 floats a span: lambda0, lambda1 - reference
  std::vector<vtkHybridHoleRay> Holes;   ///< rays with steps left after the slab (see below)
  std::vector<uint8_t> PredictedSaturated; ///< per hole: the CPU proved the slab saturates it
  /// Holes lists every ray with steps left (HolesExact), or is empty and HoleCandidates counts
  /// the pixels of packets whose bound exceeds the slab (pixel-mode hole filling needs no list).
  bool HolesExact = false;
  vtkIdType HoleCandidates = 0;
  vtkIdType Rays = 0;          ///< pixels of packets that meet non-empty space (upper bound)
  double SlabSamples = 0;      ///< steps the slab pass takes (upper bound)
  double PlannedSamples = 0;   ///< steps of all non-empty spans (upper bound)
  double BoxSamples = 0;       ///< steps without empty-space skipping (upper bound)
  double LongestRay = 0;       ///< step bound of the longest ray
  vtkIdType Packets = 0;       ///< packets with some span
  vtkIdType RefusedPackets = 0; ///< packets too wide for one traversal (not skipped)

  vtkIdType GetNumberOfSpans() const { return static_cast<vtkIdType>(this->Spans.size() / 2); }
  bool HasHoleCandidates() const { return this->HoleCandidates > 0; }
};

#endif
