/**
 * @class   vtkHybridReferenceIntegrator
 * @brief   CPU, double-precision reference integrator of the volume rendering integral
 *
 * vtkHybridReferenceIntegrator integrates one ray per pixel through a vtkImageData (point
 * scalars, any scalar type, component 0) and produces the image that every mapper of the
 * project is measured against. It is not a mapper and has no GPU code: the work is spread
 * over the pixels with vtkSMPTools.
 *
 * Rays are those of vtkCamera / vtkRenderer for a viewport of Size[0] x Size[1] pixels:
 * pixel (i, j) (j = 0 is the bottom row, as in VTK images) goes through normalized device
 * coordinates x = 2 (i + 0.5) / w - 1, y = 2 (j + 0.5) / h - 1, and is obtained by inverting
 * vtkCamera::GetCompositeProjectionTransformMatrix(w / h, -1, 1). A ray starts on the near
 * clipping plane (so a camera inside the volume works) and, when ClipToFarPlane is on,
 * ends on the far clipping plane, as with VTK's GPU ray caster whose depth buffer is cleared
 * to the far plane. It is clipped to the box spanned by the voxel centers (extent, spacing,
 * origin and direction matrix of the image, then VolumeMatrix).
 *
 * The model (Documentation/numerics.md, "The model"), for COMPOSITE_BLEND:
 * - s(t): trilinear interpolation of the point scalars (nearest voxel when the property's
 *   interpolation type is VTK_NEAREST_INTERPOLATION);
 * - a(s), c(s): the scalar opacity function and the color function (RGB, or gray when the
 *   property has one color channel), evaluated analytically with the formulas of
 *   vtkPiecewiseFunction::GetValue / vtkColorTransferFunction::GetColor (no table);
 * - sigma(s) = -ln(1 - a(s)) / u, u = ScalarOpacityUnitDistance;
 * - C = integral c sigma exp(-tau) dt, A = 1 - exp(-tau_total); output RGB = C + (1 - A) bg.
 * Distances (t, u, FixedStep, SampleDistance) are world distances. VTK's GPU ray caster
 * measures them in dataset coordinates: the two agree unless VolumeMatrix scales.
 * Where a(s) = 1 on a stretch of the ray of positive length, sigma is infinite: the ray
 * saturates at the first point of that stretch (C += T c there, A = 1 exactly). Where a(s)
 * only touches 1 at isolated points, -ln(1 - a) has an integrable logarithmic singularity:
 * its finite optical depth is integrated (the continuous limit of the discrete model).
 *
 * Method and STATED ERROR BOUND (COMPOSITE_BLEND, adaptive mode, FixedStep == 0):
 * each ray is cut at voxel-cell faces (inside a cell s(t) is a cubic polynomial), at the
 * extrema of that cubic and at every crossing of a transfer-function breakpoint (nodes, and
 * midpoints of non-linear intervals), found by safeguarded Newton iteration, so that the
 * integrand is smooth on every piece. Each piece is integrated with 4-point Gauss-Legendre
 * collocation of the system tau' = sigma, C' = c sigma exp(-tau) (order 8; exact when sigma
 * and c are constant), on panels that are bisected until the difference between a panel and
 * its two halves, weighted by the transmittance in front of it, is below a share of
 * Tolerance proportional to the panel's length. Pieces that end where a(s) -> 1 are
 * integrated after a polynomial change of variable that removes the log singularity. The
 * panel differences bound the errors of the accepted (finer) results, and an error dA in a
 * layer's opacity changes any output channel by at most max(1, max color, max background)
 * dA, which the weighting accounts for; rays stop once the remaining transmittance can change
 * no channel by more than Tolerance / 100. Half of Tolerance is spread over the panels, so
 * that, per pixel and per channel (R, G, B, A):
 *     |reference - exact| <= estimated error <= Tolerance   (plus double rounding, ~1e-12),
 * where the estimated error is the sum of the accepted panel differences and of the
 * termination bound; it is reported (GetMaxEstimatedError, GetErrorImage) and can exceed
 * Tolerance only where MaximumSubdivisionLevel or the cap of 4096 bisections per piece
 * stopped a refinement (such rays are counted in GetNumberOfUnconvergedRays). The bound is
 * "estimated" in the usual sense of adaptive quadrature: the panel difference estimates the
 * error of the coarser panel, so it is conservative for the accepted finer one (by factors
 * of 10 to 1000 in the tests, which check it against closed-form and self-converged values).
 *
 * Other blend modes (VTK's conventions, checked in vtkVolumeShaderComposer.h):
 * - MAXIMUM/MINIMUM_INTENSITY_BLEND: the exact max/min of the interpolated scalar over the
 *   clipped ray (extrema of the cubics), mapped through the color and the opacity function
 *   without opacity correction: RGB = c a + (1 - a) bg, A = a.
 * - AVERAGE_INTENSITY_BLEND: VTK averages a(s) * sn over the samples whose s lies in
 *   AverageIPScalarRange, sn = (s - r0) / (r1 - r0) with [r0, r1] the finite range of the
 *   input scalars; gray output, clamped to [0, 1], alpha 1. The reference computes the
 *   continuous mean: integral over {t : s(t) in range} of a sn dt / length of that set.
 *   A ray with no such stretch shows the background (VTK discards it).
 * - ADDITIVE_BLEND: VTK sums a(s) * sn over its samples; gray, clamped, alpha 1. The
 *   continuous counterpart is (1 / d) integral a sn dt with d = SampleDistance.
 * These integrals use the same piecewise adaptive Gauss quadrature with the same bound.
 *
 * Fixed-step mode (FixedStep > 0): the discrete model of the GPU ray casters, for
 * convergence studies and the benchmark. Samples at t_k = t_entry + (k + FixedStepOffset) d,
 * k = 0, 1, ... while t_k < t_exit, each composited front to back with the corrected opacity
 * alpha = 1 - (1 - a)^(d / u) (computed as -expm1((d / u) log1p(-a)), accumulating optical
 * depth so that tiny opacities over 1e6 steps stay exact); MIP/MinIP take the max/min over
 * the samples, AVERAGE the mean of a sn over samples in range, ADDITIVE the plain sum. No
 * early ray termination threshold is applied. The estimated error is not defined (0).
 *
 * Not modelled: gradient opacity and shading (a warning is printed when the property has
 * them on; the reference integrates the unshaded emission-absorption model), cropping,
 * clipping planes, 2D transfer functions (refused), several components (component 0 is used).
 *
 * Non-finite voxels, the project's convention (vtkHybridVolumeRayCastMapper follows it too):
 * before any interpolation NaN and -Inf become the lowest finite value of component 0, +Inf
 * the highest. (The kernel itself would still treat a NaN as an empty cell and clamp values
 * beyond +-1e300.) Volumes
 * with fewer than 2 points along an axis have no thickness and render as background. The
 * output never contains NaN.
 *
 * Output: GetOutput() is a Size[0] x Size[1] x 1 vtkImageData with float (or double, see
 * OutputScalarType) RGBA point scalars named "RGBA": premultiplied volume color composited
 * over Background, A = opacity.
 */

#ifndef vtkHybridReferenceIntegrator_h
#define vtkHybridReferenceIntegrator_h

#include "hybridvrRenderingReferenceModule.h" // for export macro
#include "vtkObject.h"

class vtkCamera;
class vtkImageData;
class vtkMatrix4x4;
class vtkRenderer;
class vtkVolume;
class vtkVolumeProperty;

class HYBRIDVRRENDERINGREFERENCE_EXPORT vtkHybridReferenceIntegrator : public vtkObject
{
public:
  static vtkHybridReferenceIntegrator* New();
  vtkTypeMacro(vtkHybridReferenceIntegrator, vtkObject);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  ///@{
  /**
   * The volume: point scalars (any type; component 0 is integrated). Default: none.
   */
  virtual void SetInputData(vtkImageData* input);
  vtkGetObjectMacro(Input, vtkImageData);
  ///@}

  ///@{
  /**
   * Transfer functions, unit distance and interpolation type. Default: none.
   */
  virtual void SetVolumeProperty(vtkVolumeProperty* property);
  vtkGetObjectMacro(VolumeProperty, vtkVolumeProperty);
  ///@}

  ///@{
  /**
   * World-from-dataset matrix, i.e. vtkVolume::GetMatrix(). Default: none (identity).
   */
  virtual void SetVolumeMatrix(vtkMatrix4x4* matrix);
  vtkGetObjectMacro(VolumeMatrix, vtkMatrix4x4);
  ///@}

  ///@{
  /**
   * The camera. Default: none.
   */
  virtual void SetCamera(vtkCamera* camera);
  vtkGetObjectMacro(Camera, vtkCamera);
  ///@}

  ///@{
  /**
   * Image size in pixels (the viewport the camera projects onto). Default: 256 x 256.
   */
  vtkSetVector2Macro(Size, int);
  vtkGetVector2Macro(Size, int);
  ///@}

  ///@{
  /**
   * Background color the volume is composited over. Default: (0, 0, 0).
   */
  vtkSetVector3Macro(Background, double);
  vtkGetVector3Macro(Background, double);
  ///@}

  ///@{
  /**
   * vtkVolumeMapper::COMPOSITE_BLEND, MAXIMUM_INTENSITY_BLEND, MINIMUM_INTENSITY_BLEND,
   * AVERAGE_INTENSITY_BLEND or ADDITIVE_BLEND (others are refused by Render()).
   * Default: COMPOSITE_BLEND.
   */
  vtkSetMacro(BlendMode, int);
  vtkGetMacro(BlendMode, int);
  ///@}

  ///@{
  /**
   * The stated error bound per pixel and channel of the adaptive mode. Default: 1e-4.
   */
  vtkSetMacro(Tolerance, double);
  vtkGetMacro(Tolerance, double);
  ///@}

  ///@{
  /**
   * When > 0: fixed-step front-to-back compositing with this step (world units), the
   * discrete model of GPU ray casters, instead of the adaptive integration. Default: 0.
   */
  vtkSetMacro(FixedStep, double);
  vtkGetMacro(FixedStep, double);
  ///@}

  ///@{
  /**
   * First sample of the fixed-step mode at t_entry + FixedStepOffset * FixedStep, in
   * [0, 1). Default: 0 (first sample on the entry point).
   */
  vtkSetMacro(FixedStepOffset, double);
  vtkGetMacro(FixedStepOffset, double);
  ///@}

  ///@{
  /**
   * The sample distance (world units) that normalizes ADDITIVE_BLEND in adaptive mode
   * (VTK's additive blend is a per-sample sum). RenderFromVolume() takes it from a
   * vtkGPUVolumeRayCastMapper. Default: 1.
   */
  vtkSetMacro(SampleDistance, double);
  vtkGetMacro(SampleDistance, double);
  ///@}

  ///@{
  /**
   * Scalars averaged by AVERAGE_INTENSITY_BLEND. Default: (VTK_FLOAT_MIN, VTK_FLOAT_MAX), as
   * vtkVolumeMapper.
   */
  vtkSetVector2Macro(AverageIPScalarRange, double);
  vtkGetVector2Macro(AverageIPScalarRange, double);
  ///@}

  ///@{
  /**
   * End rays on the camera's far clipping plane. Default: on.
   */
  vtkSetMacro(ClipToFarPlane, vtkTypeBool);
  vtkGetMacro(ClipToFarPlane, vtkTypeBool);
  vtkBooleanMacro(ClipToFarPlane, vtkTypeBool);
  ///@}

  ///@{
  /**
   * Scalar type of the output image: VTK_FLOAT or VTK_DOUBLE (for checks below float
   * precision). Default: VTK_FLOAT.
   */
  vtkSetMacro(OutputScalarType, int);
  vtkGetMacro(OutputScalarType, int);
  void SetOutputScalarTypeToFloat() { this->SetOutputScalarType(VTK_FLOAT); }
  void SetOutputScalarTypeToDouble() { this->SetOutputScalarType(VTK_DOUBLE); }
  ///@}

  ///@{
  /**
   * Deepest bisection of a smooth piece in the adaptive mode (a panel of 2^-level of the
   * piece). Default: 40.
   */
  vtkSetClampMacro(MaximumSubdivisionLevel, int, 1, 60);
  vtkGetMacro(MaximumSubdivisionLevel, int);
  ///@}

  /**
   * Integrate every pixel. Returns 1 on success; on bad input, 0 with an error and an empty
   * output.
   */
  int Render();

  /**
   * Take input (mapper input port 0), property, volume matrix, camera, background, blend
   * mode, AverageIPScalarRange (and SampleDistance of a vtkGPUVolumeRayCastMapper) from a
   * standard VTK scene. Updates the mapper's input pipeline. Returns 1 on success.
   */
  int SetInputsFromVolume(vtkRenderer* renderer, vtkVolume* volume);

  /**
   * SetInputsFromVolume(), SetSize(width, height), then Render().
   */
  int RenderFromVolume(vtkRenderer* renderer, vtkVolume* volume, int width, int height);

  /**
   * The image of the last Render(): float RGBA, Size[0] x Size[1], row 0 at the bottom.
   */
  vtkImageData* GetOutput();

  /**
   * Estimated error per pixel of the last adaptive Render() (one component of
   * OutputScalarType, named "EstimatedError"); zeros in fixed-step mode.
   */
  vtkImageData* GetErrorImage();

  ///@{
  /**
   * Statistics of the last Render().
   * RenderTimeMs: wall-clock time; NumberOfEvaluations: scalar + transfer-function
   * evaluations (fixed-step: samples); NumberOfRays: rays that met the volume;
   * NumberOfCells: cell segments traversed; MaxEstimatedError: the largest per-pixel
   * estimated error (adaptive mode); NumberOfUnconvergedRays: rays where
   * MaximumSubdivisionLevel stopped a refinement.
   */
  vtkGetMacro(RenderTimeMs, double);
  vtkGetMacro(NumberOfEvaluations, vtkIdType);
  vtkGetMacro(NumberOfRays, vtkIdType);
  vtkGetMacro(NumberOfCells, vtkIdType);
  vtkGetMacro(MaxEstimatedError, double);
  vtkGetMacro(NumberOfUnconvergedRays, vtkIdType);
  ///@}

protected:
  vtkHybridReferenceIntegrator();
  ~vtkHybridReferenceIntegrator() override;

  vtkImageData* Input;
  vtkVolumeProperty* VolumeProperty;
  vtkMatrix4x4* VolumeMatrix;
  vtkCamera* Camera;
  int Size[2];
  double Background[3];
  int BlendMode;
  double Tolerance;
  double FixedStep;
  double FixedStepOffset;
  double SampleDistance;
  double AverageIPScalarRange[2];
  vtkTypeBool ClipToFarPlane;
  int MaximumSubdivisionLevel;
  int OutputScalarType;

  vtkImageData* Output;
  vtkImageData* ErrorImage;
  double RenderTimeMs;
  vtkIdType NumberOfEvaluations;
  vtkIdType NumberOfRays;
  vtkIdType NumberOfCells;
  double MaxEstimatedError;
  vtkIdType NumberOfUnconvergedRays;

private:
  vtkHybridReferenceIntegrator(const vtkHybridReferenceIntegrator&) = delete;
  void operator=(const vtkHybridReferenceIntegrator&) = delete;
};

#endif
