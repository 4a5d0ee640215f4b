// vtkHybridTransferFunction: every rule of the points (each broken once), Apply() leaving the
// property untouched on failure, the presets, GetOpacity() against vtkPiecewiseFunction.
#include "hybridSceneTestCheck.h"
#include "vtkColorTransferFunction.h"
#include "vtkHybridTransferFunction.h"
#include "vtkHybridVolumeStatistics.h"
#include "vtkImageData.h"
#include "vtkNew.h"
#include "vtkPiecewiseFunction.h"
#include "vtkPointData.h"
#include "vtkUnsignedShortArray.h"
#include "vtkVolumeProperty.h"

#include <cstdlib>
#include <limits>
#include <string>

namespace
{
bool Contains(const std::string& text, const std::string& part)
{
  return text.find(part) != std::string::npos;
}

// The points must be refused with a message holding `expected`, and the property not changed.
void ExpectRefused(vtkHybridTransferFunction* tf, const std::string& expected)
{
  vtkNew<vtkVolumeProperty> property;
  vtkPiecewiseFunction* before = property->GetScalarOpacity();
  CHECK(tf->Check() == 0);
  CHECK(tf->Apply(property) == 0);
  CHECK(property->GetScalarOpacity() == before);
  CHECK(Contains(tf->GetErrorMessage(), expected));
  if (!Contains(tf->GetErrorMessage(), expected))
  {
    std::cerr << "  message: " << tf->GetErrorMessage() << "\n  expected: " << expected << "\n";
  }
}

void TestRules()
{
  const double nan = std::numeric_limits<double>::quiet_NaN();
  vtkNew<vtkHybridTransferFunction> tf;
  ExpectRefused(tf, "has no points");

  tf->AddOpacityPoint(0, 0);
  tf->AddOpacityPoint(20, 0.5);
  tf->AddOpacityPoint(10, 0.8);
  ExpectRefused(tf, "opacity point 3 of 3 (10, 0.8): scalars must be strictly increasing (the point before is at 20)");

  tf->RemoveAllPoints();
  tf->AddOpacityPoint(0, 0);
  tf->AddOpacityPoint(0, 1);
  ExpectRefused(tf, "strictly increasing");

  tf->RemoveAllPoints();
  tf->AddOpacityPoint(0, 1.5);
  ExpectRefused(tf, "opacity point 1 of 1 (0, 1.5): the opacity must be in [0, 1]");

  tf->RemoveAllPoints();
  tf->AddColorPoint(0, 0, -0.1, 0);
  ExpectRefused(tf, "color point 1 of 1 (0, 0, -0.1, 0): r, g, b must be in [0, 1]");

  tf->RemoveAllPoints();
  tf->AddColorPoint(nan, 0, 0, 0);
  ExpectRefused(tf, "every value must be a finite number");

  tf->RemoveAllPoints();
  tf->AddOpacityPoint(std::numeric_limits<double>::infinity(), 0.5);
  ExpectRefused(tf, "finite number");

  // Good points reach the property.
  tf->RemoveAllPoints();
  tf->AddColorPoint(0, 0, 0, 0);
  tf->AddColorPoint(100, 1, 0.5, 0.25);
  tf->AddOpacityPoint(0, 0);
  tf->AddOpacityPoint(50, 0.2);
  tf->AddOpacityPoint(100, 1);
  vtkNew<vtkVolumeProperty> property;
  CHECK(tf->Apply(property) == 1);
  CHECK(std::string(tf->GetErrorMessage()).empty());
  CHECK(property->GetScalarOpacity()->GetSize() == 3);
  CHECK(Near(property->GetScalarOpacity()->GetValue(75), 0.6));
  double rgb[3];
  property->GetRGBTransferFunction()->GetColor(100, rgb);
  CHECK(Near(rgb[1], 0.5));
  CHECK(tf->Apply(nullptr) == 0);

  // GetOpacity evaluates as vtkPiecewiseFunction does, clamped at both ends.
  for (double s : { -10.0, 0.0, 12.5, 50.0, 99.0, 100.0, 1000.0 })
  {
    CHECK(Near(tf->GetOpacity(s), property->GetScalarOpacity()->GetValue(s)));
  }
}

void TestPresets()
{
  vtkNew<vtkHybridTransferFunction> tf;
  CHECK(std::string(vtkHybridTransferFunction::GetPresetNames()) == "ct-bone, ct-soft-tissue, mri, label-map");
  CHECK(vtkHybridTransferFunction::IsPresetName("CT bone"));
  CHECK(vtkHybridTransferFunction::IsPresetName("label_map"));
  CHECK(!vtkHybridTransferFunction::IsPresetName("ct-lung"));
  CHECK(tf->SetPreset("ct-lung", 0, 1) == 0);
  CHECK(Contains(tf->GetErrorMessage(), "unknown transfer-function preset \"ct-lung\"; choose one of"));

  for (const char* name : { "ct-bone", "ct-soft-tissue", "mri", "label-map" })
  {
    CHECK(tf->SetPreset(name, 0, 20) == 1);
    CHECK(tf->Check() == 1);
    CHECK(std::string(tf->GetPresetName()) == name);
    CHECK(tf->GetShade() >= 0);
  }
  // CT presets are in Hounsfield units: air is transparent, dense bone opaque.
  CHECK(tf->SetPreset("ct-bone", 0, 1) == 1);
  CHECK(tf->GetOpacity(-1000) == 0.0);
  CHECK(tf->GetOpacity(1500) > 0.6);
  // mri spans the range given.
  CHECK(tf->SetPreset("mri", 100, 200) == 1);
  CHECK(tf->GetOpacity(105) == 0.0);
  CHECK(Near(tf->GetOpacity(200), 0.85));
  CHECK(tf->SetPreset("mri", 5, 5) == 1); // a constant volume still gets increasing points
  CHECK(tf->Check() == 1);
  CHECK(tf->SetPreset("mri", 10, 0) == 0);
  CHECK(Contains(tf->GetErrorMessage(), "needs a finite scalar range low <= high"));
  CHECK(tf->SetPreset("mri", 0, std::numeric_limits<double>::quiet_NaN()) == 0);
  // label-map: one color per label, label 0 transparent, nearest interpolation, at most 1024.
  CHECK(tf->SetPreset("label-map", 0, 3) == 1);
  CHECK(tf->GetInterpolation() == VTK_NEAREST_INTERPOLATION);
  CHECK(tf->GetOpacity(0) == 0.0);
  CHECK(tf->GetOpacity(2) > 0.0);
  double a[4], b[4];
  tf->GetColorPoint(2, a); // label 1
  tf->GetColorPoint(4, b); // label 2
  CHECK(a[1] != b[1] || a[2] != b[2] || a[3] != b[3]);
  const int points = tf->GetNumberOfOpacityPoints();
  CHECK(tf->SetPreset("label-map", 0, 5000) == 0);
  CHECK(Contains(tf->GetErrorMessage(), "at most 1024 labels"));
  CHECK(tf->GetNumberOfOpacityPoints() == points); // a refused preset keeps the points
  // Adding a point by hand forgets the preset's name.
  tf->AddOpacityPoint(10, 0.5);
  CHECK(std::string(tf->GetPresetName()).empty());

  // The preset of a volume: the label map over [min, max], the others over percentiles.
  vtkNew<vtkImageData> image;
  image->SetDimensions(10, 10, 10);
  vtkNew<vtkUnsignedShortArray> values;
  values->SetNumberOfTuples(1000);
  for (vtkIdType i = 0; i < 1000; ++i)
  {
    values->SetValue(i, static_cast<unsigned short>(i < 995 ? i % 100 : 60000)); // outliers
  }
  image->GetPointData()->SetScalars(values);
  vtkNew<vtkHybridVolumeStatistics> stats;
  stats->SetInputData(image);
  CHECK(tf->SetPreset("mri", stats) == 0); // no Update() yet
  CHECK(stats->Update() == 1);
  CHECK(tf->SetPreset("mri", stats) == 1);
  CHECK(Near(tf->GetOpacity(99), 0.85, 0.05)); // the outliers at 60000 do not squeeze it
}
} // namespace

int main()
{
  TestRules();
  TestPresets();
  return Failures == 0 ? EXIT_SUCCESS : EXIT_FAILURE;
}

