/**
 * @class   vtkHybridRayGenerator
 * @brief   Step 1 of the hybrid frame: which parts of the rays cross non-empty space.
 *
 * The image is cut into packets of PacketSize x PacketSize pixels. For every packet (in
 * parallel, vtkSMPTools) the generator walks the macro-cell grid once, along the ray through
 * the packet's center, on the grid dilated by one block (vtkHybridMacroCellGrid), and writes
 * the packet's non-empty spans of the near-far parameter lambda. Every ray's point at a given
 * lambda is affine in its pixel position, so the packet's corner rays bound how far any of its
 * rays strays from the center one; the generator checks that the bound stays within one block
 * over the depth the packet spans, and otherwise gives the packet one span over its whole depth
 * (correct, just not skipped). With PacketSize 1 the packet's ray is the pixel's and the exact
 * grid is walked.
 *
 * Everything per pixel (the ray from the near plane, so a camera inside the volume works, the
 * volume box, clipping planes, the depth of opaque geometry, cropping regions, the steps in each
 * span) the GPU does itself (hybridRay.glsl); PixelSegments() does the same on the CPU for the
 * rays that need it (hole prediction, the points of point-mode hole filling), in double
 * precision. Sampling: each span of world length L gets n = ceil(L / SampleDistance) equal
 * steps of length L / n <= SampleDistance; point sampling takes one sample at each step's
 * midpoint (or a fixed per-pixel jitter offset), pre-integration reads the scalar at both ends
 * of every step.
 */
#ifndef vtkHybridRayGenerator_h
#define vtkHybridRayGenerator_h

#include "hybridvrRenderingHybridVolumeModule.h" // for export macro
#include "vtkHybridRayTile.h"                    // for vtkHybridRayTile
#include "vtkObject.h"

#include <vector> // for std::vector

class vtkHybridMacroCellGrid;

class HYBRIDVRRENDERINGHYBRIDVOLUME_EXPORT vtkHybridRayGenerator : public vtkObject
{
public:
  static vtkHybridRayGenerator* New();
  vtkTypeMacro(vtkHybridRayGenerator, vtkObject);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  /// Viewport size in pixels.
  void SetViewport(int width, int height)
  {
    this->Width = width;
    this->Height = height;
  }
  /// Inverse of the camera's composite projection (NDC -> world), row-major 4x4.
  void SetNDCToWorld(const double m[16]);
  /// World -> volume index space, row-major 4x4 (affine).
  void SetWorldToIndex(const double m[16]);
  /// The volume's box in index space (the box spanned by the voxel centers).
  void SetVolumeBox(const double box[6]);
  /// World-space planes (nx, ny, nz, d): the side n.x + d >= 0 is kept.
  void SetPlanes(const std::vector<double>& planes) { this->Planes = planes; }
  /// Window depth (0..1) of the viewport, row 0 at the bottom; nullptr: no opaque geometry.
  void SetDepth(const float* depth) { this->Depth = depth; }
  /// Macro-cell grid to skip empty space with; nullptr: no skipping.
  void SetGrid(const vtkHybridMacroCellGrid* grid) { this->Grid = grid; }
  /**
   * Cropping: index-space planes (x0, x1, y0, y1, z0, z1) and the regions kept (bit
   * x + 3y + 9z, as vtkVolumeMapper); enabled false: no cropping.
   */
  void SetCropping(bool enabled, const double planes[6], int regions);

  ///@{
  /// World distance between samples. Default 1.
  vtkSetMacro(SampleDistance, double);
  vtkGetMacro(SampleDistance, double);
  ///@}
  ///@{
  /// Steps the slab pass takes per ray (N). Default 128.
  vtkSetClampMacro(SlabSteps, int, 1, VTK_INT_MAX);
  vtkGetMacro(SlabSteps, int);
  ///@}

  ///@{
  /**
   * Jitter each span's first sample by a per-pixel offset in [0, 1) of a step (a fixed hash of
   * the pixel, the same in hybridRay.glsl) instead of the step's midpoint. Default off.
   */
  vtkSetMacro(Jitter, bool);
  vtkGetMacro(Jitter, bool);
  ///@}

  ///@{
  /**
   * Steps start at the span's front (both ends of every step are read: pre-integrated
   * transfer functions) instead of the first step's midpoint; jitter does not apply. Default
   * off.
   */
  vtkSetMacro(PreIntegration, bool);
  vtkGetMacro(PreIntegration, bool);
  ///@}

  ///@{
  /**
   * Trim each span, per ray, to the ray's own macro cells (at most 3 cells at each end), as
   * the GPU does with span trimming on (hybridRay.glsl): PixelSegments then returns the steps
   * the GPU takes. Default off.
   */
  vtkSetMacro(Trim, bool);
  vtkGetMacro(Trim, bool);
  ///@}

  ///@{
  /**
   * Edge of the packets in pixels (1, 2, 4 or 8; tiles are multiples of it). Default 4. Other
   * values are clamped to [1, 8] and rounded down to a power of two (the shaders find a pixel's
   * packet with a shift: llvmpipe divides integers lane by lane). See ChoosePacketSize().
   */
  void SetPacketSize(int size);
  vtkGetMacro(PacketSize, int);
  ///@}

  /**
   * The largest packet edge (8, 4, 2, 1) for which rays of a packet stay within one macro
   * cell of each other through the whole volume box, estimated from the box's corners: packets
   * of that size are rarely refused.
   */
  int ChoosePacketSize(const int rect[4]) const;

  /// Fill `tile` (its X0, Y0, Width, Height must be set; X0, Y0 multiples of PacketSize).
  void Generate(vtkHybridRayTile& tile) const;

  /**
   * List in tile.Holes every ray of the tile's candidate packets that may have steps left after
   * the slab (counted as the GPU does, with a margin for float rounding: an extra hole costs
   * the GPU one test, a missing one would lose image content). Sets tile.HolesExact.
   */
  void ListHoles(vtkHybridRayTile& tile) const;

  /**
   * The ray of pixel (px, py) of the tile as the GPU builds it: its segments (8 floats each:
   * start.xyz, steps, step.xyz, step length; index space), appended to `segments`. Returns the
   * number of steps.
   */
  double PixelSegments(const vtkHybridRayTile& tile, int px, int py, std::vector<float>& segments) const;

  /// True when an index-space point is inside the kept cropping regions (or no cropping).
  bool InsideCropping(const float q[3]) const;

  ///@{
  /// For the GPU: the same parameters the CPU used.
  const double* GetNDCToWorld() const { return this->NDCToWorld; }
  const double* GetWorldToIndex() const { return this->WorldToIndex; }
  const double* GetVolumeBox() const { return this->VolumeBox; }
  const std::vector<double>& GetPlanes() const { return this->Planes; }
  bool GetCroppingEnabled() const { return this->CroppingEnabled; }
  const double* GetCroppingPlanes() const { return this->CroppingPlanes; }
  int GetCroppingRegions() const { return this->CroppingRegions; }
  ///@}

protected:
  vtkHybridRayGenerator();
  ~vtkHybridRayGenerator() override;

  struct Scratch;
  bool RayThrough(double px, double py, double pn[3], double dir[3], double& far) const;
  void ToIndex(const double pn[3], const double dir[3], double far, double qn[3], double dq[3]) const;
  void GeneratePacket(vtkHybridRayTile& tile, int i, int j, Scratch& scratch) const;
  bool PixelRange(int px, int py, double reference, double qn[3], double dq[3], double& far,
    double& lo, double& hi) const;

  int Width = 0, Height = 0;
  double NDCToWorld[16];
  double WorldToIndex[16];
  double VolumeBox[6] = { 0, 0, 0, 0, 0, 0 };
  std::vector<double> Planes;
  const float* Depth = nullptr;
  const vtkHybridMacroCellGrid* Grid = nullptr;
  bool CroppingEnabled = false;
  double CroppingPlanes[6] = { 0, 0, 0, 0, 0, 0 };
  int CroppingRegions = 0;
  double SampleDistance = 1.0;
  int SlabSteps = 128;
  bool Jitter = false;
  bool PreIntegration = false;
  int PacketSize = 4;
  bool Trim = false;

private:
  vtkHybridRayGenerator(const vtkHybridRayGenerator&) = delete;
  void operator=(const vtkHybridRayGenerator&) = delete;
};

#endif
