/**
 * @class   vtkHybridTransferFunction
 * @brief   transfer-function points that are checked before they reach a vtkVolumeProperty,
 *          and the named presets (CT bone, CT soft tissue, MRI, label map)
 *
 * vtkHybridTransferFunction has one job: hold the color and opacity points a program or a
 * script gives (or a preset makes), say in one line what is wrong with them, and put them on a
 * vtkVolumeProperty only when nothing is. The rules are the scene file's
 * (Rendering/Scene/README.md): every number finite, scalars strictly increasing within each list,
 * r, g, b and opacity in [0, 1].
 *
 * @code{.py}
 * tf = hybridvr.vtkHybridTransferFunction()
 * tf.AddOpacityPoint(0, 0.0)
 * tf.AddOpacityPoint(100, 0.8)
 * if not tf.Apply(volume.GetProperty()):
 *     raise ValueError(tf.GetErrorMessage())
 * tf.SetPreset("ct-bone", lo, hi)   # or "ct-soft-tissue", "mri", "label-map"
 * @endcode
 *
 * Presets (GetPresetNames()):
 * - "ct-bone": Hounsfield units (absolute; the range given is ignored): transparent below
 *   -16 HU, bone white and opaque, shading on (3D Slicer's CT-Bone points);
 * - "ct-soft-tissue": Hounsfield units: skin, fat and muscle semi-transparent, bone brighter,
 *   shading on;
 * - "mri": relative to the range given (e.g. the volume's 1st to 99.5th percentile):
 *   transparent in the lowest 12 %, warm gray to white, shading on;
 * - "label-map": one color per integer label in the range given (label 0 transparent, at most
 *   1024 labels), nearest interpolation, shading off.
 * Names are case-insensitive; '_' and ' ' may stand for '-' ("CT bone", "label_map").
 *
 * Apply() replaces the color function when color points were given, the scalar opacity
 * function when opacity points were given (at least one of the two is needed), the
 * interpolation, and the shading when Shade is 0 or 1 (presets set it; -1, the default, leaves
 * the property's). A failed Check() or Apply() leaves the property untouched.
 *
 * @sa vtkVolumeProperty vtkColorTransferFunction vtkPiecewiseFunction
 */

#ifndef vtkHybridTransferFunction_h
#define vtkHybridTransferFunction_h

#include "hybridvrRenderingToolsModule.h" // For export macro
#include "vtkObject.h"

#include <array>  // For the points
#include <string> // For ivars
#include <vector> // For the points

class vtkHybridVolumeStatistics;
class vtkVolumeProperty;

class HYBRIDVRRENDERINGTOOLS_EXPORT vtkHybridTransferFunction : public vtkObject
{
public:
  static vtkHybridTransferFunction* New();
  vtkTypeMacro(vtkHybridTransferFunction, vtkObject);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  ///@{
  /**
   * The points, in the order given (Check() says when they are not sorted).
   * RemoveAllPoints() also forgets the preset name.
   */
  void RemoveAllPoints();
  void AddColorPoint(double scalar, double r, double g, double b);
  void AddOpacityPoint(double scalar, double opacity);
  int GetNumberOfColorPoints() { return static_cast<int>(this->Color.size()); }
  int GetNumberOfOpacityPoints() { return static_cast<int>(this->Opacity.size()); }
  ///@}

  ///@{
  /**
   * Point i as [scalar, r, g, b] or [scalar, opacity]; zeros for an index out of range.
   */
  void GetColorPoint(int i, double point[4]);
  void GetOpacityPoint(int i, double point[2]);
  ///@}

  ///@{
  /**
   * The volume property's interpolation: VTK_LINEAR_INTERPOLATION (default) or
   * VTK_NEAREST_INTERPOLATION (the label-map preset).
   */
  vtkSetClampMacro(Interpolation, int, 0, 1);
  vtkGetMacro(Interpolation, int);
  ///@}

  ///@{
  /**
   * Shading for Apply(): 1 on, 0 off, -1 (default) leave the property's as it is.
   */
  vtkSetClampMacro(Shade, int, -1, 1);
  vtkGetMacro(Shade, int);
  ///@}

  /**
   * Check the points. Return 1 when they obey the rules, else 0 with one line in
   * GetErrorMessage() naming the point, e.g.
   * `opacity point 2 of 3 (10, 0.5): scalars must be strictly increasing (the point before is at 20)`.
   */
  int Check();

  /**
   * Check(), then put the points on the property (see the class description). Return 1 on
   * success; 0 (property untouched) when the points break a rule or property is nullptr.
   */
  int Apply(vtkVolumeProperty* property);

  /**
   * The opacity at a scalar, as vtkPiecewiseFunction evaluates the points (linear between
   * points, clamped to the end values outside them); 0 without opacity points. Meaningful only
   * after a successful Check().
   */
  double GetOpacity(double scalar);

  /**
   * One line naming the problem of the last failed Check(), Apply() or SetPreset(); "" after a
   * success.
   */
  const char* GetErrorMessage() { return this->ErrorMessage.c_str(); }

  ///@{
  /**
   * The presets: their names, comma separated ("ct-bone, ct-soft-tissue, mri, label-map"),
   * whether a name is one (in the spellings the class description allows), its canonical
   * name ("" when unknown).
   */
  static const char* GetPresetNames();
  static bool IsPresetName(const char* name);
  static std::string GetCanonicalPresetName(const char* name);
  ///@}

  /**
   * Replace the points by a preset for scalars in [low, high] (the data range, or a robust
   * part of it; the CT presets use Hounsfield units and ignore it). Return 1 on success, else 0
   * with GetErrorMessage() (unknown name, a range that is not finite or not increasing where
   * the preset needs one, more than 1024 labels).
   */
  int SetPreset(const char* name, double low, double high);

  /**
   * The same for a volume described by `statistics` (after its Update()): the label map over
   * [minimum, maximum], the others over [1st, 99.5th percentile], so that a few outliers do not
   * squeeze the transfer function.
   */
  int SetPreset(const char* name, vtkHybridVolumeStatistics* statistics);

  /**
   * The canonical name of the preset the points came from; "" when they were given one by one.
   */
  const char* GetPresetName() { return this->PresetName.c_str(); }

protected:
  vtkHybridTransferFunction();
  ~vtkHybridTransferFunction() override;

  bool Fail(const std::string& message);
  void SetLabelMap(int first, int last);

  std::vector<std::array<double, 4>> Color;
  std::vector<std::array<double, 2>> Opacity;
  int Interpolation;
  int Shade;
  std::string PresetName;
  std::string ErrorMessage;

private:
  vtkHybridTransferFunction(const vtkHybridTransferFunction&) = delete;
  void operator=(const vtkHybridTransferFunction&) = delete;
};

#endif
