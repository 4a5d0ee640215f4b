// Tests of the object-factory plugin's classes in a headless window (EGL, or GLX when a display
// answers). Usage: TestHybridGPUVolumeRayCastMapper <case>
//   factory     Install(): vtkGPUVolumeRayCastMapper::New() and vtkSmartVolumeMapper's GPU path
//               give the hybrid-backed mapper; Uninstall() gives VTK's back
//   forwarding  the GPU mapper's settings reach the hybrid mapper: every image equals the hybrid
//               mapper's own with the same settings (blend modes, cropping, clipping, jitter,
//               array by name, sample-distance rules)
//   fallback    what the hybrid mapper does not do renders through VTK's mapper, identical to
//               vtkOpenGLGPUVolumeRayCastMapper's image, with one warning naming the reason
//   failure     a hybrid failure (a volume without finite values) falls back with one warning
//               and no error, is not retried until the input changes, then the hybrid renders
//   picking     hardware selection renders the volume through VTK's mapper, the next frame
//               through the hybrid one again
//   lifetime    after hybrid frames an input is freed with its last owner (no reference cycle
//               through the hybrid mapper inside), and a new input is rendered, not a stale copy
//   brainsmall  the real MRI head through the hybrid-backed mapper against its baseline and
//               against VTK's own mapper
#include "vtkActor.h"
#include "vtkActorCollection.h"
#include "hybridTestUtilities.h"

#include "vtkCallbackCommand.h"
#include "vtkCamera.h"
#include "vtkCellData.h"
#include "vtkColorTransferFunction.h"
#include "vtkCommand.h"
#include "vtkContourValues.h"
#include "vtkFloatArray.h"
#include "vtkGPUVolumeRayCastMapper.h"
#include "vtkHardwareSelector.h"
#include "vtkHybridGPUVolumeRayCastMapper.h"
#include "vtkHybridImageRegression.h"
#include "vtkHybridRenderWindowFactory.h"
#include "vtkHybridVolumeCompatibility.h"
#include "vtkHybridVolumeObjectFactory.h"
#include "vtkHybridVolumeRayCastMapper.h"
#include "vtkHybridWindowCapture.h"
#include "vtkImageData.h"
#include "vtkLight.h"
#include "vtkNew.h"
#include "vtkObjectFactoryCollection.h"
#include "vtkOpenGLGPUVolumeRayCastMapper.h"
#include "vtkPiecewiseFunction.h"
#include "vtkPlane.h"
#include "vtkPlaneCollection.h"
#include "vtkPointData.h"
#include "vtkPolyDataMapper.h"
#include "vtkProperty.h"
#include "vtkRenderWindow.h"
#include "vtkRenderer.h"
#include "vtkSelection.h"
#include "vtkSmartPointer.h"
#include "vtkSmartVolumeMapper.h"
#include "vtkSphereSource.h"
#include "vtkVolume.h"
#include "vtkVolumeProperty.h"
#include "vtkWeakPointer.h"
#include "vtkXMLImageDataReader.h"
#include "vtksys/SystemTools.hxx"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <functional>
#include <iostream>
#include <map>
#include <string>
#include <vector>

using hybridtest::MaxAbs;
using hybridtest::RMSE;

namespace
{
int Failures = 0;
void Check(bool ok, const std::string& what)
{
  std::cout << (ok ? "  ok: " : "  FAILED: ") << what << "\n";
  Failures += ok ? 0 : 1;
}

// A 40^3 float blob (0 outside a radius), centred at the origin.
vtkSmartPointer<vtkImageData> Blob(int components = 1, const char* name = "density")
{
  const int n = 40;
  auto img = vtkSmartPointer<vtkImageData>::New();
  img->SetDimensions(n, n, n);
  img->SetOrigin(-(n - 1) / 2.0, -(n - 1) / 2.0, -(n - 1) / 2.0);
  vtkNew<vtkFloatArray> a;
  a->SetName(name);
  a->SetNumberOfComponents(components);
  a->SetNumberOfTuples(static_cast<vtkIdType>(n) * n * n);
  vtkIdType id = 0;
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i, ++id)
      {
        const double x = 2.0 * i / (n - 1) - 1, y = 2.0 * j / (n - 1) - 1, z = 2.0 * k / (n - 1) - 1;
        const double r = std::sqrt(x * x + y * y + 1.3 * z * z);
        const double v = r < 0.85 ? (1.0 - r) * (1.0 + 0.3 * std::sin(6.0 * x)) : 0.0;
        for (int c = 0; c < components; ++c)
          a->SetComponent(id, c, c == 0 ? v : 1.0 - v);
      }
  img->GetPointData()->SetScalars(a);
  return img;
}

// The mapper tests' headless scene, with a transfer function for Blob() and a camera on it.
struct Scene : hybridtest::Scene
{
  bool Init(int size)
  {
    if (!this->hybridtest::Scene::Init(size, size))
      return false;
    this->Color->AddRGBPoint(0.0, 0.2, 0.3, 1.0);
    this->Color->AddRGBPoint(0.5, 1.0, 0.4, 0.2);
    this->Color->AddRGBPoint(1.0, 1.0, 1.0, 0.7);
    this->Opacity->AddPoint(0.0, 0.0);
    this->Opacity->AddPoint(0.1, 0.0);
    this->Opacity->AddPoint(1.0, 0.6);
    this->LookFrom(30, -110, 40);
    return true;
  }
};

// Alpha above 2 % somewhere: something was drawn.
bool Drawn(const std::vector<float>& a)
{
  for (size_t i = 3; i < a.size(); i += 4)
    if (a[i] > 0.02f)
      return true;
  return false;
}

// Counts the warnings and errors an object reports (and keeps them from the output window).
struct MessageCounter
{
  vtkNew<vtkCallbackCommand> Command;
  std::vector<std::string> Warnings, Errors;
  void Watch(vtkObject* o)
  {
    this->Command->SetClientData(this);
    this->Command->SetCallback([](vtkObject*, unsigned long id, void* self, void* data) {
      auto* me = static_cast<MessageCounter*>(self);
      (id == vtkCommand::WarningEvent ? me->Warnings : me->Errors)
        .emplace_back(data ? static_cast<const char*>(data) : "");
    });
    o->AddObserver(vtkCommand::WarningEvent, this->Command);
    o->AddObserver(vtkCommand::ErrorEvent, this->Command);
  }
};

std::string ReadFile(const std::string& path)
{
  std::ifstream in(path);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

std::string TempFile(const std::string& name)
{
  const char* dir = std::getenv("HYBRIDVR_TEMP_DIR");
  return std::string(dir ? dir : "/tmp") + "/" + name;
}

//------------------------------------------------------------------------------
int TestFactory()
{
  Check(!vtkHybridVolumeObjectFactory::IsInstalled(), "not installed at start");
  {
    vtkSmartPointer<vtkGPUVolumeRayCastMapper> m = vtkSmartPointer<vtkGPUVolumeRayCastMapper>::New();
    Check(m->IsA("vtkOpenGLGPUVolumeRayCastMapper") && !m->IsA("vtkHybridGPUVolumeRayCastMapper"),
      std::string("before Install(): ") + m->GetClassName());
  }
  Check(vtkHybridVolumeObjectFactory::Install(), "Install() returns true");
  Check(vtkHybridVolumeObjectFactory::Install(), "a second Install() too");
  int mine = 0;
  vtkObjectFactoryCollection* all = vtkObjectFactory::GetRegisteredFactories();
  vtkCollectionSimpleIterator it;
  all->InitTraversal(it);
  while (vtkObjectFactory* f = all->GetNextObjectFactory(it))
    mine += f->IsA("vtkHybridVolumeObjectFactory") ? 1 : 0;
  Check(mine == 1, "one factory registered, not " + std::to_string(mine));
  {
    vtkSmartPointer<vtkGPUVolumeRayCastMapper> m = vtkSmartPointer<vtkGPUVolumeRayCastMapper>::New();
    Check(m->IsA("vtkHybridGPUVolumeRayCastMapper"), std::string("after Install(): ") + m->GetClassName());
  }

  // vtkSmartVolumeMapper's GPU path: its frames appear in the frame log as hybrid frames.
  Scene s;
  if (!s.Init(64))
    return 125;
  const std::string log = TempFile("TestHybridGPUVolumeRayCastMapper-factory.jsonl");
  std::remove(log.c_str());
  setenv("HYBRIDVR_FRAME_LOG", log.c_str(), 1);
  vtkSmartPointer<vtkImageData> blob = Blob();
  vtkNew<vtkSmartVolumeMapper> smart;
  smart->SetRequestedRenderModeToGPU();
  smart->SetInputData(blob);
  std::vector<float> img = s.Render(smart);
  unsetenv("HYBRIDVR_FRAME_LOG");
  const std::string lines = ReadFile(log);
  std::cout << "  frame log: " << lines;
  Check(lines.find("\"mapper\": \"hybrid\"") != std::string::npos,
    "vtkSmartVolumeMapper's frame was rendered by the hybrid mapper");
  Check(Drawn(img), "and drew the volume");

  vtkHybridVolumeObjectFactory::Uninstall();
  Check(!vtkHybridVolumeObjectFactory::IsInstalled(), "Uninstall() removes it");
  {
    vtkSmartPointer<vtkGPUVolumeRayCastMapper> m = vtkSmartPointer<vtkGPUVolumeRayCastMapper>::New();
    Check(m && m->IsA("vtkOpenGLGPUVolumeRayCastMapper") && !m->IsA("vtkHybridGPUVolumeRayCastMapper"),
      std::string("after Uninstall(): ") + (m ? m->GetClassName() : "nullptr"));
  }
  return 0;
}

//------------------------------------------------------------------------------
int TestForwarding()
{
  Scene s;
  if (!s.Init(80))
    return 125;
  vtkSmartPointer<vtkImageData> blob = Blob(1, "density");
  // A second, inactive point array of the same values: the array chosen by name must be used.
  vtkNew<vtkFloatArray> zeros;
  zeros->SetName("zeros");
  zeros->SetNumberOfTuples(blob->GetNumberOfPoints());
  zeros->Fill(0.0);
  blob->GetPointData()->AddArray(zeros);
  blob->GetPointData()->SetActiveScalars("zeros");

  vtkNew<vtkHybridGPUVolumeRayCastMapper> glue;
  vtkNew<vtkHybridVolumeRayCastMapper> direct;
  glue->SetInputData(blob);
  direct->SetInputData(blob);
  glue->SelectScalarArray("density");
  glue->SetScalarModeToUsePointFieldData();
  direct->SelectScalarArray("density");
  direct->SetScalarModeToUsePointFieldData();

  struct Setting
  {
    std::string Name;
    std::function<void(vtkVolumeMapper*)> Apply;
    double DirectSampleDistance;
    bool Visible = true; // MinIP of a blob in empty space is the empty space's (transparent)
  };
  vtkNew<vtkPlaneCollection> planes;
  vtkNew<vtkPlane> plane;
  plane->SetOrigin(0, 0, 0);
  plane->SetNormal(1, 0.3, 0);
  planes->AddItem(plane);
  // GPU mapper defaults: AutoAdjustSampleDistances on = the smallest voxel spacing (1 here).
  const std::vector<Setting> settings = {
    { "defaults (auto-adjusted sample distance)", [](vtkVolumeMapper*) {}, 1.0 },
    { "MIP", [](vtkVolumeMapper* m) { m->SetBlendModeToMaximumIntensity(); }, 1.0 },
    { "MinIP", [](vtkVolumeMapper* m) { m->SetBlendModeToMinimumIntensity(); }, 1.0, false },
    { "additive", [](vtkVolumeMapper* m) { m->SetBlendModeToAdditive(); }, 1.0 },
    { "average with range",
      [](vtkVolumeMapper* m) {
        m->SetBlendModeToAverageIntensity();
        m->SetAverageIPScalarRange(0.05, 0.8);
      },
      1.0 },
    { "cropping",
      [](vtkVolumeMapper* m) {
        m->SetBlendModeToComposite();
        m->CroppingOn();
        m->SetCroppingRegionPlanes(-10, 12, -15, 15, -8, 20);
        m->SetCroppingRegionFlagsToFence();
      },
      1.0 },
    { "clipping plane",
      [&](vtkVolumeMapper* m) {
        m->CroppingOff();
        m->SetClippingPlanes(planes);
      },
      1.0 },
    { "jittering",
      [](vtkVolumeMapper* m) {
        m->RemoveAllClippingPlanes();
        if (auto* g = vtkGPUVolumeRayCastMapper::SafeDownCast(m))
          g->UseJitteringOn();
        else
          vtkHybridVolumeRayCastMapper::SafeDownCast(m)->UseJitteringOn();
      },
      1.0 },
    { "fixed sample distance 0.3",
      [](vtkVolumeMapper* m) {
        if (auto* g = vtkGPUVolumeRayCastMapper::SafeDownCast(m))
        {
          g->UseJitteringOff();
          g->AutoAdjustSampleDistancesOff();
          g->SetSampleDistance(0.3f);
        }
        else
          vtkHybridVolumeRayCastMapper::SafeDownCast(m)->UseJitteringOff();
      },
      static_cast<double>(0.3f) },
    { "locked to the input spacing (40^3 voxels: 1/6 * (0.01 + 0.99 * 39/100))",
      [](vtkVolumeMapper* m) {
        if (auto* g = vtkGPUVolumeRayCastMapper::SafeDownCast(m))
          g->LockSampleDistanceToInputSpacingOn();
      },
      (3.0 / 6.0) * (0.01 + 0.99 * std::pow(39.0 * 39.0 * 39.0, 0.333) / 100.0) },
    { "image sample distance 2 (sample distances not adjusted automatically)",
      [](vtkVolumeMapper* m) {
        if (auto* g = vtkGPUVolumeRayCastMapper::SafeDownCast(m))
          g->SetImageSampleDistance(2.0f);
        else
          vtkHybridVolumeRayCastMapper::SafeDownCast(m)->SetImageSampleDistance(2.0);
      },
      (3.0 / 6.0) * (0.01 + 0.99 * std::pow(39.0 * 39.0 * 39.0, 0.333) / 100.0) },
    { "image sample distance 2 with automatic sample distances, a still render: a ray every pixel",
      [](vtkVolumeMapper* m) {
        if (auto* g = vtkGPUVolumeRayCastMapper::SafeDownCast(m))
          g->AutoAdjustSampleDistancesOn();
        else
          vtkHybridVolumeRayCastMapper::SafeDownCast(m)->SetImageSampleDistance(1.0);
      },
      1.0 },
  };
  for (const Setting& setting : settings)
  {
    setting.Apply(glue);
    setting.Apply(direct);
    direct->SetSampleDistance(setting.DirectSampleDistance);
    const std::vector<float> a = s.Render(glue);
    const std::vector<float> b = s.Render(direct);
    const double d = MaxAbs(a, b);
    Check(glue->GetLastFrameWasHybrid() && Drawn(a) == setting.Visible && d == 0.0,
      setting.Name + ": hybrid frame, " + (setting.Visible ? "drawn" : "transparent") + ", equals the hybrid mapper's own image (max |d| " +
        std::to_string(d) + ", sample distance " +
        std::to_string(glue->GetHybridMapper()->GetSampleDistance()) + ")");
  }

  // Automatic sample distances while an interactor turns the volume: the render window's
  // DesiredUpdateRate allots the volume a microsecond, which no frame fits, so once the first
  // frames' costs are measured the rays are MaximumImageSampleDistance (5 here) pixels apart:
  // the image of the hybrid mapper's own at image sample distance 5.
  glue->SetMaximumImageSampleDistance(5.0f);
  s.Window->SetDesiredUpdateRate(1e6);
  std::vector<float> a;
  for (int i = 0; i < 8; ++i)
  {
    a = s.Render(glue);
    if (glue->GetFrameStatisticsJSON().find("\"ray_width\": 16,") != std::string::npos)
      break;
  }
  direct->SetImageSampleDistance(5.0);
  direct->SetSampleDistance(1.0);
  const std::vector<float> b = s.Render(direct);
  Check(glue->GetLastFrameWasHybrid() &&
      glue->GetFrameStatisticsJSON().find("\"ray_width\": 16,") != std::string::npos && Drawn(a) &&
      MaxAbs(a, b) == 0.0,
    "interaction (a microsecond allotted): rays 5 pixels apart (16 across 80), the hybrid "
    "mapper's image at image sample distance 5 (max |d| " + std::to_string(MaxAbs(a, b)) + ")");
  s.Window->SetDesiredUpdateRate(0.0001);
  a = s.Render(glue);
  Check(glue->GetFrameStatisticsJSON().find("\"ray_width\": 80,") != std::string::npos,
    "the interaction ends (VTK's still rate): a ray every pixel again");
  return 0;
}

//------------------------------------------------------------------------------
struct FallbackCase
{
  std::string Name;
  std::string Reason; // expected in the warning
  std::function<void(Scene&, vtkGPUVolumeRayCastMapper*)> Apply;
  size_t Warnings = 1; // a fallback asked for (ForceFallback) is not warned about
};

int TestFallback()
{
  const std::vector<FallbackCase> cases = {
    { "cell scalars", "cell scalars",
      [](Scene&, vtkGPUVolumeRayCastMapper* m) {
        auto img = vtkSmartPointer<vtkImageData>::New();
        img->SetDimensions(21, 21, 21);
        img->SetOrigin(-10, -10, -10);
        vtkNew<vtkFloatArray> a;
        a->SetNumberOfTuples(img->GetNumberOfCells());
        for (vtkIdType i = 0; i < a->GetNumberOfTuples(); ++i)
          a->SetValue(i, static_cast<float>((i * 7919) % 97) / 97.0f);
        img->GetCellData()->SetScalars(a);
        m->SetInputData(img);
      } },
    { "two components", "2-component scalars",
      [](Scene& s, vtkGPUVolumeRayCastMapper* m) {
        m->SetInputData(Blob(2));
        s.Property->IndependentComponentsOff();
      } },
    { "binary mask", "a binary mask (MaskInput)",
      [](Scene&, vtkGPUVolumeRayCastMapper* m) {
        vtkSmartPointer<vtkImageData> blob = Blob();
        auto mask = vtkSmartPointer<vtkImageData>::New();
        mask->CopyStructure(blob);
        mask->AllocateScalars(VTK_UNSIGNED_CHAR, 1);
        for (vtkIdType i = 0; i < mask->GetNumberOfPoints(); ++i)
          mask->GetPointData()->GetScalars()->SetTuple1(i, (i % 40) < 20 ? 255 : 0);
        m->SetInputData(blob);
        m->SetMaskInput(mask);
        m->SetMaskTypeToBinary();
      } },
    { "isosurface", "isosurface blend mode",
      [](Scene& s, vtkGPUVolumeRayCastMapper* m) {
        m->SetInputData(Blob());
        m->SetBlendModeToIsoSurface();
        s.Property->GetIsoSurfaceValues()->SetValue(0, 0.4);
      } },
    { "2D transfer function", "a 2D transfer function",
      [](Scene& s, vtkGPUVolumeRayCastMapper* m) {
        m->SetInputData(Blob());
        auto tf = vtkSmartPointer<vtkImageData>::New();
        tf->SetDimensions(64, 64, 1);
        tf->AllocateScalars(VTK_FLOAT, 4);
        auto* p = static_cast<float*>(tf->GetScalarPointer());
        for (int j = 0; j < 64; ++j)
          for (int i = 0; i < 64; ++i, p += 4)
          {
            p[0] = i / 63.0f;
            p[1] = 0.5f;
            p[2] = 1.0f - i / 63.0f;
            p[3] = i > 10 ? 0.05f : 0.0f;
          }
        s.Property->SetTransferFunction2D(tf);
        s.Property->SetTransferFunctionMode(vtkVolumeProperty::TF_2D);
      } },
    { "positional light", "shading with a positional or spot light",
      [](Scene& s, vtkGPUVolumeRayCastMapper* m) {
        m->SetInputData(Blob());
        s.Property->ShadeOn();
        vtkNew<vtkLight> light;
        light->SetPositional(true);
        light->SetPosition(40, -80, 60);
        light->SetFocalPoint(0, 0, 0);
        light->SetConeAngle(60);
        s.Renderer->AddLight(light);
      } },
    { "depth peeling among translucent geometry", "a render pass that changes the volume's shaders",
      [](Scene& s, vtkGPUVolumeRayCastMapper* m) {
        m->SetInputData(Blob());
        if (s.Renderer->GetActors()->GetNumberOfItems() == 0)
        {
          vtkNew<vtkSphereSource> sphere;
          sphere->SetRadius(12);
          sphere->SetCenter(6, -10, 4);
          vtkNew<vtkPolyDataMapper> pm;
          pm->SetInputConnection(sphere->GetOutputPort());
          vtkNew<vtkActor> actor;
          actor->SetMapper(pm);
          actor->GetProperty()->SetOpacity(0.4);
          s.Renderer->AddActor(actor);
        }
        s.Renderer->UseDepthPeelingOn();
        s.Renderer->UseDepthPeelingForVolumesOn();
      } },
    { "forced", "ForceFallback is on",
      [](Scene&, vtkGPUVolumeRayCastMapper* m) {
        m->SetInputData(Blob());
        if (auto* glue = vtkHybridGPUVolumeRayCastMapper::SafeDownCast(m))
          glue->ForceFallbackOn();
      },
      0 },
  };
  for (const FallbackCase& c : cases)
  {
    std::cout << c.Name << ":\n";
    Scene s;
    if (!s.Init(64))
      return 125;
    vtkNew<vtkHybridGPUVolumeRayCastMapper> glue;
    vtkNew<vtkOpenGLGPUVolumeRayCastMapper> vtk;
    c.Apply(s, glue);
    c.Apply(s, vtk);
    vtk->SetInputConnection(glue->GetInputConnection(0, 0));
    MessageCounter messages;
    messages.Watch(glue);
    const std::vector<float> ref = s.Render(vtk);
    std::vector<float> img = s.Render(glue);
    img = s.Render(glue); // a second frame: no second warning
    const std::string reason = glue->GetFallbackReason();
    Check(!glue->GetLastFrameWasHybrid() && reason.find(c.Reason) != std::string::npos,
      "VTK's mapper rendered it; reason \"" + reason + "\"");
    Check(messages.Warnings.size() == c.Warnings &&
        glue->GetNumberOfFallbackWarnings() == static_cast<int>(c.Warnings) &&
        (c.Warnings == 0 || messages.Warnings[0].find(c.Reason) != std::string::npos),
      std::to_string(c.Warnings) + " warning(s) naming it (" + std::to_string(messages.Warnings.size()) + ")" +
        (messages.Warnings.empty() ? std::string() : ": " + messages.Warnings[0]));
    Check(messages.Errors.empty(), "no error");
    const double d = MaxAbs(img, ref);
    Check(Drawn(img) && d < 1e-6, "drawn, the image of vtkOpenGLGPUVolumeRayCastMapper (max |d| " +
        std::to_string(d) + ")");
    Check(glue->GetFrameStatisticsJSON().find("\"fallback\"") != std::string::npos,
      "statistics: " + glue->GetFrameStatisticsJSON());
  }
  return 0;
}

//------------------------------------------------------------------------------
// After a hybrid frame, the input and its producer go when their last owner lets go (the hybrid
// mapper inside once kept them alive through a pipeline connection the garbage collector did not
// see: a leak of the whole input). The same after the input is replaced and its copy renewed.
int TestLifetime()
{
  vtkWeakPointer<vtkImageData> first, second;
  vtkWeakPointer<vtkAlgorithm> producer;
  {
    Scene s;
    if (!s.Init(48))
      return 125;
    vtkNew<vtkHybridGPUVolumeRayCastMapper> glue;
    {
      vtkSmartPointer<vtkImageData> blob = Blob();
      first = blob.GetPointer();
      glue->SetInputData(blob);
      producer = glue->GetInputAlgorithm();
    }
    const std::vector<float> a = s.Render(glue);
    Check(glue->GetLastFrameWasHybrid() && Drawn(a), "a hybrid frame of the first input");
    {
      vtkSmartPointer<vtkImageData> blob = Blob();
      second = blob.GetPointer();
      for (vtkIdType i = 0; i < blob->GetNumberOfPoints(); ++i)
        blob->GetPointData()->GetScalars()->SetComponent(i, 0, 0.0); // nothing to see
      glue->SetInputData(blob);
    }
    Check(first == nullptr && producer == nullptr,
      "the first input and its producer are gone once the mapper takes another");
    const std::vector<float> b = s.Render(glue);
    Check(glue->GetLastFrameWasHybrid() && !Drawn(b),
      "the next frame is of the new input (transparent), not of a stale copy");
  }
  Check(second == nullptr, "the second input is gone with the mapper and the scene");
  return 0;
}

//------------------------------------------------------------------------------
int TestFailure()
{
  Scene s;
  if (!s.Init(64))
    return 125;
  vtkSmartPointer<vtkImageData> blob = Blob();
  vtkDataArray* a = blob->GetPointData()->GetScalars();
  std::vector<double> values(a->GetNumberOfTuples());
  for (vtkIdType i = 0; i < a->GetNumberOfTuples(); ++i)
  {
    values[i] = a->GetTuple1(i);
    a->SetTuple1(i, std::nan(""));
  }
  vtkNew<vtkHybridGPUVolumeRayCastMapper> glue;
  glue->SetInputData(blob);
  MessageCounter messages, hybridMessages;
  messages.Watch(glue);
  s.Render(glue);
  const std::string reason = glue->GetFallbackReason();
  Check(!glue->GetLastFrameWasHybrid() &&
      reason.find("the hybrid mapper failed: the volume has no finite scalar value") == 0,
    "a hybrid failure falls back: \"" + reason + "\"");
  Check(messages.Warnings.size() == 1 && messages.Errors.empty(),
    "one warning, no error (" + std::to_string(messages.Warnings.size()) + ", " +
      std::to_string(messages.Errors.size()) + ")");
  // Not retried while nothing changes: the hybrid mapper's Render is not called again.
  const vtkMTimeType hybridTime = glue->GetHybridMapper()->GetMTime();
  s.Render(glue);
  Check(!glue->GetLastFrameWasHybrid() && messages.Warnings.size() == 1 &&
      glue->GetHybridMapper()->GetMTime() == hybridTime,
    "the next frame does not retry it");
  for (vtkIdType i = 0; i < a->GetNumberOfTuples(); ++i)
    a->SetTuple1(i, values[i]);
  a->Modified();
  const std::vector<float> img = s.Render(glue);
  Check(glue->GetLastFrameWasHybrid() && Drawn(img), "after the input changes the hybrid renders");
  return 0;
}

//------------------------------------------------------------------------------
int TestPicking()
{
  Scene s;
  if (!s.Init(64))
    return 125;
  vtkNew<vtkHybridGPUVolumeRayCastMapper> glue;
  glue->SetInputData(Blob());
  MessageCounter messages;
  messages.Watch(glue);
  s.Render(glue);
  Check(glue->GetLastFrameWasHybrid(), "a frame before picking is hybrid");
  vtkNew<vtkHardwareSelector> selector;
  selector->SetRenderer(s.Renderer);
  selector->SetArea(0, 0, 63, 63);
  vtkSmartPointer<vtkSelection> picked = vtk::TakeSmartPointer(selector->Select());
  Check(std::string(glue->GetFallbackReason()) == "hardware selection (picking)",
    std::string("the selection render falls back: \"") + glue->GetFallbackReason() + "\"");
  Check(picked && picked->GetNumberOfNodes() > 0, "and picks the volume");
  Check(messages.Warnings.size() == 1, "one warning");
  s.Render(glue);
  Check(glue->GetLastFrameWasHybrid(), "the next frame is hybrid again");
  return 0;
}

//------------------------------------------------------------------------------
int TestBrainsmall()
{
  const char* dataDir = std::getenv("HYBRIDVR_DATA_DIR");
  const std::string file = std::string(dataDir ? dataDir : "data") + "/brainsmall.vti";
  if (!vtksys::SystemTools::FileExists(file))
  {
    std::cout << "SKIP: " << file << " is missing (run Utilities/prepare_data.py)\n";
    return 125;
  }
  vtkNew<vtkXMLImageDataReader> reader;
  reader->SetFileName(file.c_str());
  Scene s;
  if (!s.Init(128))
    return 125;
  s.Color->RemoveAllPoints();
  s.Color->AddRGBPoint(0, 0.0, 0.0, 0.0);
  s.Color->AddRGBPoint(60, 0.7, 0.35, 0.25);
  s.Color->AddRGBPoint(120, 1.0, 0.85, 0.7);
  s.Color->AddRGBPoint(255, 1.0, 1.0, 1.0);
  s.Opacity->RemoveAllPoints();
  s.Opacity->AddPoint(0, 0.0);
  s.Opacity->AddPoint(40, 0.0);
  s.Opacity->AddPoint(90, 0.15);
  s.Opacity->AddPoint(255, 0.8);
  vtkCamera* cam = s.Renderer->GetActiveCamera();
  cam->SetFocalPoint(64, 64, 42);
  cam->SetPosition(64 + 80, 64 - 260, 42 + 120);

  vtkNew<vtkHybridGPUVolumeRayCastMapper> glue;
  glue->SetInputConnection(reader->GetOutputPort());
  vtkNew<vtkOpenGLGPUVolumeRayCastMapper> vtk;
  vtk->SetInputConnection(reader->GetOutputPort());
  const std::vector<float> ref = s.Render(vtk);
  const std::vector<float> img = s.Render(glue);
  std::cout << "  " << glue->GetFrameStatisticsJSON() << "\n";
  Check(glue->GetLastFrameWasHybrid() && glue->GetHybridMapper()->GetNumberOfRays() > 0,
    "the hybrid mapper rendered it");
  const double rmse = RMSE(img, ref);
  Check(rmse < 0.02, "RMSE against vtkOpenGLGPUVolumeRayCastMapper " + std::to_string(rmse));

  vtkNew<vtkHybridWindowCapture> capture;
  capture->SetRenderWindow(s.Window);
  capture->SetShouldRender(false);
  capture->SetReadFrontBuffer(false);
  vtkNew<vtkHybridImageRegression> regression;
  const char* src = std::getenv("HYBRIDVR_SOURCE_DIR");
  regression->SetBaselineDirectory(
    (std::string(src ? src : ".") + "/Plugin/VTK/Testing/Data/Baseline").c_str());
  const int ok = capture->Capture() &&
    regression->Run(capture->GetOutput(), "TestHybridGPUVolumeRayCastMapper_brainsmall", 0.01);
  std::cout << regression->GetReport() << "\n";
  Check(ok != 0, "matches its baseline");
  return 0;
}
}

int main(int argc, char* argv[])
{
  const std::string which = argc > 1 ? argv[1] : "factory";
  const std::map<std::string, std::function<int()>> cases = { { "factory", TestFactory },
    { "forwarding", TestForwarding }, { "fallback", TestFallback }, { "failure", TestFailure },
    { "picking", TestPicking }, { "lifetime", TestLifetime }, { "brainsmall", TestBrainsmall } };
  auto it = cases.find(which);
  if (it == cases.end())
  {
    std::cerr << "unknown case " << which << "\n";
    return 2;
  }
  const int code = it->second();
  if (code == 125)
    return code;
  std::cout << (Failures ? "FAILED" : "passed") << "\n";
  return Failures ? 1 : 0;
}
