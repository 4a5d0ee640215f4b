/**
 * @class   vtkHybridShaderComposer
 * @brief   Composes the hybrid passes' GLSL from real .glsl files and the frame's features.
 *
 * A feature that is off contributes no code: its #define is absent, so the preprocessor drops
 * its blocks, and its helper functions are not inserted. Every substitution is checked; a
 * marker that is missing is an error (never a silently unchanged shader).
 */
#ifndef vtkHybridShaderComposer_h
#define vtkHybridShaderComposer_h

#include "hybridvrRenderingHybridVolumeModule.h" // for export macro

#include <string> // for std::string
#include <vector> // for std::vector

struct HYBRIDVRRENDERINGHYBRIDVOLUME_EXPORT vtkHybridShaderFeatures
{
  int BlendMode = 0;          ///< vtkVolumeMapper blend mode
  bool Linear = true;         ///< trilinear (else nearest) interpolation
  bool Holes = false;         ///< the frame has a hole-filling pass
  bool Shading = false;       ///< Blinn-Phong with the renderer's lights (composite only)
  bool GradientOpacity = false; ///< opacity scaled by the gradient-opacity function (composite)
  bool PreIntegration = false; ///< steps integrated from both ends (composite only)
  bool HolePixels = false;    ///< hole filling as a viewport pass (else GL_POINTS)
  bool Compensated = false;   ///< compensated (Kahan) sums: rays of more than CompactSteps steps
  int Planes = 0;             ///< clipping planes (their count)
  bool Depth = false;         ///< opaque geometry's depth clips the rays
  bool Cropping = false;      ///< per-sample cropping-region test
  bool Jitter = false;        ///< per-pixel jittered first sample
  bool Trim = false;          ///< spans of the dilated grid trimmed to each ray's own macro cells
  bool Direct = false;        ///< slab blended straight into the window (composite, no holes)
  int Unroll = 1;             ///< samples per unrolled block (1: a plain loop)
  bool Filter = false;        ///< composite pass: the reconstruction filter (composite blend)
  bool Upsample = false;      ///< composite pass: rays on a coarser grid than the pixels
  bool Resolved = false;      ///< composite pass: the state holds final premultiplied colours
  bool operator==(const vtkHybridShaderFeatures& o) const
  {
    return this->BlendMode == o.BlendMode && this->Linear == o.Linear && this->Holes == o.Holes &&
      this->Shading == o.Shading && this->GradientOpacity == o.GradientOpacity &&
      this->PreIntegration == o.PreIntegration && this->HolePixels == o.HolePixels &&
      this->Compensated == o.Compensated && this->Planes == o.Planes && this->Depth == o.Depth &&
      this->Cropping == o.Cropping && this->Jitter == o.Jitter && this->Trim == o.Trim &&
      this->Direct == o.Direct && this->Unroll == o.Unroll && this->Filter == o.Filter &&
      this->Upsample == o.Upsample && this->Resolved == o.Resolved;
  }
  bool operator!=(const vtkHybridShaderFeatures& o) const { return !(*this == o); }
  /// The names of the slab and hole passes' features that are on (for the frame statistics;
  /// the composite pass's own, Filter, Upsample and Resolved, the mapper names from what ran).
  std::vector<std::string> Names() const;
};

class HYBRIDVRRENDERINGHYBRIDVOLUME_EXPORT vtkHybridShaderComposer
{
public:
  enum Pass
  {
    SLAB = 0,
    HOLE = 1,
    COMPOSITE = 2
  };
  /// Fragment shader of a pass. Returns false (and sets error) when a substitution fails.
  static bool FragmentShader(
    int pass, const vtkHybridShaderFeatures& f, std::string& source, std::string& error);
  /// Vertex shader of the hole-filling points.
  static std::string HoleVertexShader();

  /**
   * The unroll factor a pass needs for rays of up to `samples` samples: 1 (a plain loop) up to
   * 60000 samples, else the power of two that keeps the loop under 60000 iterations (at most
   * 256). Mesa's llvmpipe ends a shader invocation's loops after 65535 iterations in all; GPUs
   * have no such cap, and unrolling only costs compile time there.
   */
  static int UnrollFor(double samples);

  /**
   * Steps a ray may take with plain float sums (relative rounding under ~3e-4, far below an
   * 8-bit pixel); longer rays get compensated sums.
   */
  static constexpr double CompactSteps = 4096.0;
};

#endif
