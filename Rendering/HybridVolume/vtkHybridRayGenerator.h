/**
 * @class   vtkHybridRayGenerator
 * @brief   Step 1 of the hybrid frame: per-pixel rays, clipped, with empty space skipped.
 *
 * For every pixel of a tile (in parallel over rows, vtkSMPTools) the generator builds the ray
 * from the near plane (so a camera inside the volume works), clips it by the volume box (the
 * box spanned by the voxel centers, or the enabled cropping regions), the clipping planes, the
 * far plane and the opaque geometry's depth, walks the macro-cell grid with a 3D DDA, and
 * writes the ray's index texel and its non-empty segments. Rays with more steps than the slab
 * pass takes become holes (their resume point is recorded).
 *
 * Sampling: each non-empty segment of length L gets n = ceil(L / SampleDistance) equal steps of
 * length L / n <= SampleDistance, so no step leaves the segment. Point sampling takes one
 * sample at each step's midpoint (or a fixed per-pixel jitter offset); pre-integration reads
 * the scalar at both ends of every step (the segment's start is its first front sample).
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
  /// Index-space boxes (xmin, xmax, ymin, ymax, zmin, zmax) whose union is rendered.
  void SetBoxes(const std::vector<double>& boxes) { this->Boxes = boxes; }
  /// World-space planes (nx, ny, nz, d): the side n.x + d >= 0 is kept.
  void SetPlanes(const std::vector<double>& planes) { this->Planes = planes; }
  /// Window depth (0..1) of the viewport, row 0 at the bottom; nullptr: no opaque geometry.
  void SetDepth(const float* depth) { this->Depth = depth; }
  /// Macro-cell grid to skip empty space with; nullptr: no skipping.
  void SetGrid(const vtkHybridMacroCellGrid* grid) { this->Grid = grid; }

  ///@{
  /// World distance between samples. Default 1.
  vtkSetMacro(SampleDistance, double);
  vtkGetMacro(SampleDistance, double);
  ///@}
  ///@{
  /// Samples the slab pass takes per ray (N). Default 32.
  vtkSetClampMacro(SlabSteps, int, 1, VTK_INT_MAX);
  vtkGetMacro(SlabSteps, int);
  ///@}

  ///@{
  /**
   * Jitter each segment's first sample by a per-pixel offset in [0, 1) of a step (a fixed hash
   * of the pixel, so CPU prediction and GPU see the same positions) instead of the step's
   * midpoint. Trades banding for noise. Default off.
   */
  vtkSetMacro(Jitter, bool);
  vtkGetMacro(Jitter, bool);
  ///@}

  ///@{
  /**
   * Segments start at the segment's front (steps are integrated from both ends: pre-integrated
   * transfer functions) instead of the first step's midpoint; jitter does not apply. Default
   * off.
   */
  vtkSetMacro(PreIntegration, bool);
  vtkGetMacro(PreIntegration, bool);
  ///@}

  ///@{
  /**
   * Edge, in pixels, of the packets of rays that share one macro-cell traversal: the ray
   * through the packet's center walks the grid dilated by one block
   * (vtkHybridMacroCellGrid::TraverseDilated), which covers every ray of the packet as long as
   * they stay within one block of it; the generator checks that bound per packet (from its
   * corner rays, over the depth the packet spans) and falls back to one traversal per ray
   * where it fails. Trades a little empty space (up to one block at each end of a segment) for
   * PacketSize^2 fewer traversals. 1: one traversal per ray. Default 4.
   */
  vtkSetClampMacro(PacketSize, int, 1, 16);
  vtkGetMacro(PacketSize, int);
  ///@}

  /// Fill `tile` (its X0, Y0, Width, Height must be set). Not reentrant (row buffers).
  void Generate(vtkHybridRayTile& tile);

  ///@{
  /// Packets of the last Generate that shared one traversal / that the bound refused.
  long long GetPacketsTraversed() const { return this->PacketsTraversed; }
  long long GetPacketsRefused() const { return this->PacketsRefused; }
  ///@}

protected:
  vtkHybridRayGenerator();
  ~vtkHybridRayGenerator() override;

  struct RowOutput;
  struct RayScratch;
  struct PacketRay;
  int GeneratePacket(
    vtkHybridRayTile& tile, int row0, int rows, int col0, int cols, RayScratch& scratch);
  bool RayThrough(double px, double py, double pn[3], double dir[3], double& far) const;
  void ToIndex(const double pn[3], const double dir[3], double q0[3], double dq[3]) const;
  bool ClipRay(int px, int py, double q0[3], double dq[3], double& tMin, double& tMax,
    double& far) const;
  bool BoxIntervals(const double q0[3], const double dq[3], double tMin, double tMax,
    RayScratch& scratch, std::vector<double>& out) const;
  void EmitRay(vtkHybridRayTile& tile, int row, int col, const double q0[3], const double dq[3],
    const std::vector<double>& spans, RowOutput& out) const;


  int Width = 0, Height = 0;
  double NDCToWorld[16];
  double WorldToIndex[16];
  std::vector<double> Boxes;
  std::vector<double> Planes;
  const float* Depth = nullptr;
  const vtkHybridMacroCellGrid* Grid = nullptr;
  double SampleDistance = 1.0;
  int SlabSteps = 32;
  bool Jitter = false;
  bool PreIntegration = false;
  int PacketSize = 4;
  long long PacketsTraversed = 0;
  long long PacketsRefused = 0;
  std::vector<RowOutput> Rows; // per row of the current tile, kept between tiles and frames

private:
  vtkHybridRayGenerator(const vtkHybridRayGenerator&) = delete;
  void operator=(const vtkHybridRayGenerator&) = delete;
};

#endif
