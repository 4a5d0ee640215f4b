// vtkHybridPreIntegrationTable against a fine numerical integration of a step whose scalar runs
// linearly from its front to its back value: the optical depth exactly, the emitted color
// closely (attenuation inside the step included), either direction, steps into opacity 1, and
// the diagonal (a step of one scalar) equal to the point table.
#include "vtkColorTransferFunction.h"
#include "vtkHybridPreIntegrationTable.h"
#include "vtkHybridTransferFunctionTable.h"
#include "vtkNew.h"
#include "vtkPiecewiseFunction.h"
#include "vtkVolumeProperty.h"

#include <algorithm>
#include <cmath>
#include <iostream>
#include <string>

namespace
{
int Failures = 0;
void Check(bool ok, const std::string& what)
{
  std::cout << (ok ? "  ok: " : "  FAILED: ") << what << "\n";
  Failures += ok ? 0 : 1;
}

// Alpha and premultiplied color of one step of length ds whose scalar goes linearly from sf
// to sb, by 200,000 sub-steps of the transfer functions themselves.
void Exact(vtkColorTransferFunction* c, vtkPiecewiseFunction* o, double sf, double sb, double ds,
  double& alpha, double rgb[3])
{
  const int k = 200000;
  double tau = 0.0;
  rgb[0] = rgb[1] = rgb[2] = 0.0;
  for (int i = 0; i < k; ++i)
  {
    const double s = sf + (sb - sf) * (i + 0.5) / k;
    const double a = std::min(o->GetValue(s), 1.0 - 1e-15);
    const double x = -std::log1p(-a) * ds / k;
    double col[3];
    c->GetColor(s, col);
    const double t = std::exp(-tau), al = -std::expm1(-x);
    for (int ch = 0; ch < 3; ++ch)
    {
      rgb[ch] += t * al * col[ch];
    }
    tau += x;
  }
  alpha = -std::expm1(-tau);
}
}

int main()
{
  vtkNew<vtkColorTransferFunction> color;
  vtkNew<vtkPiecewiseFunction> opacity;
  vtkNew<vtkVolumeProperty> property;
  color->AddRGBPoint(0, 0, 0, 0);
  color->AddRGBPoint(40, 0.55, 0.25, 0.15);
  color->AddRGBPoint(80, 0.88, 0.6, 0.48);
  color->AddRGBPoint(120, 1, 0.92, 0.85);
  color->AddRGBPoint(254, 1, 1, 1);
  opacity->AddPoint(0, 0);
  opacity->AddPoint(35, 0);
  opacity->AddPoint(60, 0.005);
  opacity->AddPoint(100, 0.3);
  opacity->AddPoint(140, 0.9);
  opacity->AddPoint(254, 0.95);
  property->SetColor(color);
  property->SetScalarOpacity(opacity);
  vtkNew<vtkHybridTransferFunctionTable> table;
  const double range[2] = { 0.0, 254.0 };
  table->Update(property, range);
  vtkNew<vtkHybridPreIntegrationTable> pre;
  const double ds = 4.0;
  Check(pre->Update(table, ds), "builds");
  Check(!pre->Update(table, ds), "no rebuild for the same table and step");
  const double n = table->GetSize() - 1;
  auto u = [&](double s) { return s / 254.0 * n; };

  const double steps[][2] = { { 60, 120 }, { 120, 60 }, { 30, 200 }, { 200, 30 }, { 100, 101 },
    { 150, 250 }, { 0, 30 } };
  double worstAlpha = 0.0, worstColor = 0.0;
  for (const auto& st : steps)
  {
    double alpha, rgb[3], v[4];
    Exact(color, opacity, st[0], st[1], ds, alpha, rgb);
    pre->Average(u(st[0]), u(st[1]), v);
    const double a = -std::expm1(-v[3] * ds);
    worstAlpha = std::max(worstAlpha, std::fabs(a - alpha));
    for (int c = 0; c < 3; ++c)
    {
      worstColor = std::max(worstColor, std::fabs(v[c] * a - rgb[c]));
    }
    std::cout << "  step " << st[0] << " -> " << st[1] << ": alpha " << a << " (exact " << alpha
              << "), color " << v[0] * a << " " << v[1] * a << " " << v[2] * a << " (exact "
              << rgb[0] << " " << rgb[1] << " " << rgb[2] << ")\n";
  }
  // The optical depth is exact up to the 4096-entry table; the color's ordering inside the
  // step is integrated in sub-intervals.
  Check(worstAlpha < 2e-3, "alpha of a step within 2e-3 (" + std::to_string(worstAlpha) + ")");
  Check(worstColor < 5e-3, "color of a step within 5e-3 (" + std::to_string(worstColor) + ")");

  // The front matters: a step from dark/transparent into bright/opaque differs from the reverse.
  double fwd[4], back[4];
  pre->Average(u(30), u(200), fwd);
  pre->Average(u(200), u(30), back);
  Check(std::fabs(fwd[3] - back[3]) < 1e-6 * std::max(1.0, fwd[3]), "the same optical depth both ways");
  Check(back[0] > fwd[0] + 0.01, "the color of what a ray meets first weighs more");

  // The diagonal: a step of one scalar is the point table.
  double diag[4];
  pre->Average(u(100), u(100), diag);
  const float* pt = table->GetTable();
  const int i = static_cast<int>(std::lround(u(100)));
  Check(std::fabs(diag[3] - pt[4 * i + 3]) < 1e-3 * pt[4 * i + 3] + 1e-6, "diagonal = point sigma");

  // Opacity 1: a step that touches it saturates and shows the color where it enters.
  vtkNew<vtkPiecewiseFunction> opaque;
  opaque->AddPoint(0, 0);
  opaque->AddPoint(100, 0.2);
  opaque->AddPoint(101, 1.0);
  opaque->AddPoint(254, 1.0);
  property->SetScalarOpacity(opaque);
  table->Update(property, range);
  Check(pre->Update(table, ds), "rebuilds when the table changes");
  double v[4];
  pre->Average(u(50), u(200), v);
  Check(v[3] * ds > 50.0, "a step into opacity 1 saturates (optical depth " + std::to_string(v[3] * ds) + ")");
  double c100[3];
  color->GetColor(101, c100);
  Check(std::fabs(v[0] - c100[0]) < 0.1, "and is mostly the color at its entry");
  pre->Average(u(10), u(90), v);
  Check(v[3] * ds < 5.0 && std::isfinite(v[3]), "a step short of it does not");
  pre->Average(u(90), u(10), v);
  Check(std::isfinite(v[0]) && std::isfinite(v[3]), "finite both ways");

  if (Failures)
  {
    std::cout << "FAILED (" << Failures << " failures)\n";
    return 1;
  }
  std::cout << "all passed\n";
  return 0;
}
