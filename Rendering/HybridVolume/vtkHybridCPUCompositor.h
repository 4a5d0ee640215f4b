/**
 * @class   vtkHybridCPUCompositor
 * @brief   The slab pass of a one-pass frame done by the CPU: every ray of a tile composited
 *          front to back into final premultiplied colours.
 *
 * Where the "GPU" is a software rasterizer on the same cores (Mesa's llvmpipe), a frame with
 * few rays (a coarse ImageSampleDistance) costs the rasterizer more per sample than a plain
 * CPU loop: its shader runs rays in SIMD groups that wait for their longest member, and rays
 * several voxels apart share no texture cache lines. This class takes such a tile's rays
 * exactly as the slab shader takes them (vtkHybridRayGenerator::PixelSegments: the same
 * spans, steps and first-sample offsets, in double precision), samples the normalized
 * scalars of vtkHybridScalarVolume as the GPU's texture does (trilinear between voxel
 * centres, or the nearest voxel, the edge repeated beyond the volume; from its own bricked copy,
 * vtkHybridBrickedScalars, built at the first use after the scalars change), looks each sample up
 * in the transfer-function table as the GPU's nearest fetch does, and composites with the
 * slab's arithmetic (alpha = 1 - exp(-sigma ds), without cancellation, stop at the termination
 * depth; the sums in double). Rays go in 8x8 blocks, so that neighbours share cache lines. The
 * result is what a resolved slab pass writes into the ray state: premultiplied colour and
 * opacity 1 - exp(-tau), zero where no ray was cast; the mapper uploads it and the composite
 * pass draws it.
 *
 * Only the plain composite blend is done here (no shading, gradient opacity, pre-integration
 * or split at N); the mapper uses it only for such frames, and only while its stage governor
 * measures it to be cheaper than the GPU's slab (knob "cpu_compositing").
 */
#ifndef vtkHybridCPUCompositor_h
#define vtkHybridCPUCompositor_h

#include "hybridvrRenderingHybridVolumeModule.h" // for export macro
#include "vtkHybridRayTile.h"                    // for vtkHybridRayTile
#include "vtkNew.h"                              // for vtkNew
#include "vtkObject.h"

#include <vector> // for std::vector

class vtkHybridBrickedScalars;
class vtkHybridRayGenerator;
class vtkHybridScalarVolume;
class vtkHybridTransferFunctionTable;

class HYBRIDVRRENDERINGHYBRIDVOLUME_EXPORT vtkHybridCPUCompositor : public vtkObject
{
public:
  static vtkHybridCPUCompositor* New();
  vtkTypeMacro(vtkHybridCPUCompositor, vtkObject);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  void SetVolume(const vtkHybridScalarVolume* v) { this->Volume = v; }
  void SetTable(const vtkHybridTransferFunctionTable* t) { this->Table = t; }
  /// The generator that built the tile's rays (their positions, spans and steps).
  void SetGenerator(const vtkHybridRayGenerator* g) { this->Generator = g; }

  ///@{
  /// Optical depth at which a ray stops (the slab's terminationDepth). Default 6.2.
  vtkSetMacro(TerminationDepth, double);
  vtkGetMacro(TerminationDepth, double);
  ///@}

  ///@{
  /// Trilinear interpolation (true) or the nearest voxel. Default true.
  vtkSetMacro(LinearInterpolation, bool);
  vtkGetMacro(LinearInterpolation, bool);
  ///@}

  ///@{
  /// Steps of one ray at most (the one-pass slab's budget). Default 2^24.
  vtkSetMacro(MaximumSteps, double);
  vtkGetMacro(MaximumSteps, double);
  ///@}

  /// Bring the bricked copy of the volume's scalars up to date (before Composite). Returns
  /// true when it was (re)built: a one-time cost of this frame.
  bool Update();

  /**
   * Composite every ray of `tile` into `rgba`: tile.Width x tile.Height pixels, row 0 at the
   * bottom, 4 floats each (premultiplied colour, opacity). Returns the samples taken (0 when
   * the volume, table or generator is missing or Update was not called: then every pixel is
   * transparent).
   */
  double Composite(const vtkHybridRayTile& tile, std::vector<float>& rgba) const;

protected:
  vtkHybridCPUCompositor();
  ~vtkHybridCPUCompositor() override;

  const vtkHybridScalarVolume* Volume = nullptr;
  vtkNew<vtkHybridBrickedScalars> Scalars;
  const vtkHybridTransferFunctionTable* Table = nullptr;
  const vtkHybridRayGenerator* Generator = nullptr;
  double TerminationDepth = 6.2;
  bool LinearInterpolation = true;
  double MaximumSteps = 16777216.0;

private:
  vtkHybridCPUCompositor(const vtkHybridCPUCompositor&) = delete;
  void operator=(const vtkHybridCPUCompositor&) = delete;
};

#endif
