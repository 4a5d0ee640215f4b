// vtkHybridEGLRenderWindow on one EGL platform (argument: "device" or "surfaceless"):
// render a known image and check its pixels, resize, finalize and render again, two windows
// at once, the capability report.
#include "HeadlessTestUtilities.h"

#include "vtkHybridEGLRenderWindow.h"
#include "vtkNew.h"

#include <cstdio>
#include <cstring>
#include <string>

int main(int argc, char* argv[])
{
  using namespace headless_test;
  if (argc != 2 || (std::strcmp(argv[1], "device") != 0 && std::strcmp(argv[1], "surfaceless")))
  {
    std::fprintf(stderr, "usage: %s device|surfaceless\n", argv[0]);
    return 1;
  }
  const std::string platform = argv[1];

  vtkNew<vtkHybridEGLRenderWindow> window;
  if (platform == "device")
  {
    window->SetPlatformToDevice();
  }
  else
  {
    window->SetPlatformToSurfaceless();
  }
  if (window->GetShowWindow() || !window->GetUseOffScreenBuffers())
  {
    std::fprintf(stderr, "FAIL: a new window is not offscreen\n");
    return 1;
  }
  if (window->HasValidContext() || std::strcmp(window->GetActivePlatformAsString(), "none") != 0)
  {
    std::fprintf(stderr, "FAIL: a new window claims a context\n");
    return 1;
  }

  const double blue[3] = { 0.2, 0.4, 0.6 };
  QuadScene scene(blue);
  window->AddRenderer(scene.Renderer);
  window->SetSize(64, 48);
  window->Initialize();
  if (!window->HasValidContext())
  {
    std::printf("SKIP: the EGL %s platform does not work here: %s\n", platform.c_str(),
      window->GetInitializationError());
    return HEADLESS_SKIP_CODE;
  }
  if (platform != window->GetActivePlatformAsString())
  {
    std::fprintf(stderr, "FAIL: active platform is %s, expected %s\n",
      window->GetActivePlatformAsString(), platform.c_str());
    return 1;
  }
  if (!window->IsCurrent() || !window->GetGenericContext() || !window->GetGenericDisplayId() ||
    !window->GetGenericDrawable() || !window->IsDirect())
  {
    std::fprintf(stderr, "FAIL: the context is not current or its handles are missing\n");
    return 1;
  }
  std::printf("device: %s (%d EGL devices)\n", window->GetActiveDeviceDescription(),
    window->GetNumberOfDevices());
  if (platform == "device" && window->GetNumberOfDevices() < 1)
  {
    std::fprintf(stderr, "FAIL: device platform active but GetNumberOfDevices() < 1\n");
    return 1;
  }

  // The capability report names the renderer.
  const std::string capabilities = window->ReportCapabilities();
  const size_t at = capabilities.find("OpenGL renderer string:");
  if (at == std::string::npos || capabilities.find("EGL platform:  " + platform) == std::string::npos)
  {
    std::fprintf(stderr, "FAIL: ReportCapabilities lacks the renderer or platform:\n%s\n",
      capabilities.c_str());
    return 1;
  }
  std::printf("%s\n", capabilities.substr(at, capabilities.find('\n', at) - at).c_str());
  int major = 0, minor = 0;
  window->GetOpenGLVersion(major, minor);
  std::printf("OpenGL %d.%d\n", major, minor);
  if (major < 3 || (major == 3 && minor < 2))
  {
    std::fprintf(stderr, "FAIL: OpenGL %d.%d is below 3.2\n", major, minor);
    return 1;
  }
  if (window->SupportsOpenGL() != 1)
  {
    std::fprintf(stderr, "FAIL: SupportsOpenGL() is 0: %s\n",
      window->GetOpenGLSupportMessage().c_str());
    return 1;
  }

  if (!RenderAndCheck(window, blue, "first render"))
  {
    return 1;
  }

  // Resize: a new pbuffer and new framebuffers.
  window->SetSize(80, 40);
  if (!RenderAndCheck(window, blue, "after resize"))
  {
    return 1;
  }

  // Finalize, then render again (Render initializes the window anew).
  window->Finalize();
  if (window->HasValidContext() || window->IsCurrent() || window->GetGenericContext())
  {
    std::fprintf(stderr, "FAIL: the window keeps a context after Finalize()\n");
    return 1;
  }
  if (!RenderAndCheck(window, blue, "after Finalize and Render"))
  {
    return 1;
  }

  // Two windows in one process, rendered in turn.
  const double green[3] = { 0.0, 1.0, 0.0 };
  {
    vtkNew<vtkHybridEGLRenderWindow> second;
    second->SetPlatform(window->GetPlatform());
    QuadScene secondScene(green);
    second->AddRenderer(secondScene.Renderer);
    second->SetSize(32, 32);
    if (!RenderAndCheck(second, green, "second window") ||
      !RenderAndCheck(window, blue, "first window after the second") ||
      !RenderAndCheck(second, green, "second window again"))
    {
      return 1;
    }
  }
  if (!RenderAndCheck(window, blue, "first window after the second was deleted"))
  {
    return 1;
  }

  // WindowRemap re-creates everything.
  window->WindowRemap();
  if (!window->HasValidContext() || !RenderAndCheck(window, blue, "after WindowRemap"))
  {
    return 1;
  }

  // A device index that does not exist fails with a clear reason and no context.
  if (platform == "device")
  {
    vtkNew<vtkHybridEGLRenderWindow> missing;
    missing->SetPlatformToDevice();
    missing->SetDeviceIndex(missing->GetNumberOfDevices() + 5);
    missing->SetGlobalWarningDisplay(0);
    missing->Initialize();
    missing->Render(); // reports the error again and must not crash
    missing->SetGlobalWarningDisplay(1);
    const std::string error = missing->GetInitializationError();
    if (missing->HasValidContext() || error.find("out of range") == std::string::npos)
    {
      std::fprintf(stderr, "FAIL: a missing device gave no clear error: '%s'\n", error.c_str());
      return 1;
    }
    std::printf("ok: missing device: %s\n", error.c_str());
  }

  std::printf("PASS\n");
  return 0;
}
