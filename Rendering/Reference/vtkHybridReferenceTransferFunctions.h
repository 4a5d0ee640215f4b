/**
 * @class   vtkHybridReferenceTransferFunctions
 * @brief   thread-safe snapshot of a volume property's 1D transfer functions
 *
 * Private helper of vtkHybridReferenceIntegrator (a plain C++ class, not wrapped).
 *
 * It copies the nodes of the scalar opacity function (vtkPiecewiseFunction) and of the
 * color function (vtkColorTransferFunction, or the gray vtkPiecewiseFunction when the
 * property has one color channel) and evaluates them analytically with the same formulas
 * as vtkPiecewiseFunction::GetValue and vtkColorTransferFunction::GetColor (midpoint,
 * sharpness, clamping, the first-node convention of each). No lookup table is involved.
 *
 * The functions are smooth between breakpoints (the nodes, plus the midpoints of
 * intervals whose midpoint/sharpness make them non-linear); GetBreakpoints() returns the
 * sorted union, so that a caller can cut a ray where the integrand is not smooth.
 *
 * Configurations this class does not reproduce itself (a color function in a color space
 * other than RGB, log scale, above/below range colors, a subclass of
 * vtkColorTransferFunction, an opacity function in log scale) are evaluated by calling
 * GetValue()/GetColor() of the VTK object (read-only calls, safe from several threads
 * after Build()); this is slower but exact.
 *
 * The opacity evaluation also returns 1 - a computed without cancellation where the
 * interval is linear, so that -log(1 - a) stays accurate when a is close to 1.
 */

#ifndef vtkHybridReferenceTransferFunctions_h
#define vtkHybridReferenceTransferFunctions_h

#include <string>
#include <vector>

class vtkColorTransferFunction;
class vtkPiecewiseFunction;

class vtkHybridReferenceTransferFunctions
{
public:
  /**
   * Take a snapshot. color may be null when gray is given (and vice versa); opacity must
   * not be null. Returns false (with a message in error) when the functions are unusable.
   */
  bool Initialize(vtkPiecewiseFunction* opacity, vtkColorTransferFunction* color,
    vtkPiecewiseFunction* gray, std::string* error);

  /**
   * Add extra breakpoints (e.g. the ends of an average-intensity scalar range).
   */
  void AddBreakpoint(double x);

  /**
   * Sorted, unique breakpoints of both functions.
   */
  const std::vector<double>& GetBreakpoints() const { return this->Breakpoints; }

  ///@{
  /**
   * Interval of x: the opacity (or color) function is smooth on the open set of scalars
   * that share an interval index. Index i in [0, n]: 0 is "at or before the first node",
   * n is "after the last node", i in (0, n) is (x[i-1], x[i]].
   */
  int OpacityInterval(double x) const;
  int ColorInterval(double x) const;
  ///@}

  /**
   * Opacity a(x) in [0, 1] and its complement b = 1 - a (accurate near a = 1), using the
   * formula of the given interval (so that it extends continuously to its ends).
   */
  void Opacity(int interval, double x, double& a, double& b) const;

  /**
   * Color c(x) (RGB) with the formula of the given interval.
   */
  void Color(int interval, double x, double rgb[3]) const;

  /**
   * True when the opacity is zero for every scalar in [lo, hi] (O(log n)).
   */
  bool OpacityIsZeroOn(double lo, double hi) const;

  /**
   * True when the opacity interval is identically zero.
   */
  bool OpacityIntervalIsZero(int interval) const { return this->ZeroInterval[interval] != 0; }

  /**
   * Largest color channel value the color function can take (>= 0).
   */
  double GetMaximumColor() const { return this->MaximumColor; }

  /**
   * True when some evaluation goes through the VTK objects (slower path).
   */
  bool UsesVTKEvaluation() const { return this->OpacityFallback || this->ColorFallback; }

private:
  struct Function
  {
    std::vector<double> X;
    std::vector<double> Y; // Channels values per node
    std::vector<double> Midpoint;
    std::vector<double> Sharpness;
    int Channels = 1;
    bool Clamping = true;
    bool FirstNodeInclusive = false; // color functions return node 0 at x == x0
    int Interval(double x) const;
    // Writes Channels values; for Channels == 1 also the complement.
    void Evaluate(int interval, double x, double* out, double* complement) const;
  };

  static void CopyPiecewise(vtkPiecewiseFunction* f, Function& out);
  void AddFunctionBreakpoints(const Function& f);

  Function OpacityFunction;
  Function ColorFunction;
  vtkPiecewiseFunction* OpacityObject = nullptr;
  vtkColorTransferFunction* ColorObject = nullptr;
  vtkPiecewiseFunction* GrayObject = nullptr;
  bool OpacityFallback = false;
  bool ColorFallback = false;
  std::vector<double> Breakpoints;
  std::vector<char> ZeroInterval;    // per opacity interval
  std::vector<int> NonZeroPrefix;    // prefix count of non-zero opacity intervals
  double MaximumColor = 1.0;
};

#endif
// VTK-HeaderTest-Exclude: vtkHybridReferenceTransferFunctions.h
