// vtkHybridRenderWindowFactory, one case per run (argument):
//   auto             no X display: "auto" and a null name choose EGL
//   egl              "egl", "egl-device", "egl-surfaceless": working offscreen EGL windows
//   env              HYBRIDVR_WINDOW and HYBRIDVR_EGL_DEVICE, good and bad values
//   unknown          an unknown name gives a clear error
//   osmesa           OSMesa where VTK has it, else SKIP with the reason
//   glx              starts its own Xvfb: "glx" and "auto" choose GLX, GLX and EGL windows mixed
//   nothing-works    no EGL vendor, no X display: one error naming every backend tried
#include "HeadlessTestUtilities.h"

#include "vtkHybridEGLRenderWindow.h"
#include "vtkHybridRenderWindowFactory.h"
#include "vtkRenderingOpenGLConfigure.h"
#include "vtkSmartPointer.h"

#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#include <fcntl.h>
#include <sys/prctl.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#if defined(HYBRIDVR_TEST_HAVE_X11)
#include <X11/Xlib.h>
#endif

namespace
{
using headless_test::RenderAndCheck;
const double Blue[3] = { 0.2, 0.4, 0.6 };

vtkSmartPointer<vtkRenderWindow> Create(const char* backend)
{
  return vtkSmartPointer<vtkRenderWindow>::Take(
    vtkHybridRenderWindowFactory::CreateRenderWindow(backend));
}

bool Contains(const std::string& text, const char* part)
{
  return text.find(part) != std::string::npos;
}

// The window renders the quad correctly.
bool CheckRenders(vtkRenderWindow* window, const char* what)
{
  headless_test::QuadScene scene(Blue);
  window->AddRenderer(scene.Renderer);
  window->SetSize(48, 40);
  const bool ok = RenderAndCheck(window, Blue, what);
  window->RemoveRenderer(scene.Renderer);
  return ok;
}

// A created window: offscreen, current, with the expected backend; renders the quad correctly.
bool CheckWindow(vtkRenderWindow* window, const char* backend, const char* backendName,
  const char* what)
{
  if (!window)
  {
    std::fprintf(stderr, "FAIL: %s: no window: %s\n", what,
      vtkHybridRenderWindowFactory::GetLastError());
    return false;
  }
  const std::string last = vtkHybridRenderWindowFactory::GetLastBackend();
  const std::string lastName = vtkHybridRenderWindowFactory::GetLastBackendName();
  std::printf("%s: %s [%s] %s, %s, GL_RENDERER %s\n", what, last.c_str(), lastName.c_str(),
    window->GetClassName(), vtkHybridRenderWindowFactory::GetLastDescription(),
    vtkHybridRenderWindowFactory::GetLastRenderer());
  if (last != backend || (backendName && lastName != backendName))
  {
    std::fprintf(stderr, "FAIL: %s: backend %s [%s], expected %s [%s]\n", what, last.c_str(),
      lastName.c_str(), backend, backendName ? backendName : "any");
    return false;
  }
  if (*vtkHybridRenderWindowFactory::GetLastError() != '\0' ||
    *vtkHybridRenderWindowFactory::GetLastRenderer() == '\0')
  {
    std::fprintf(stderr, "FAIL: %s: error set or renderer empty after a success\n", what);
    return false;
  }
  if (window->GetShowWindow() || !window->GetUseOffScreenBuffers() || !window->IsCurrent())
  {
    std::fprintf(stderr, "FAIL: %s: window is not offscreen or not current\n", what);
    return false;
  }
  if (window->GetReferenceCount() != 1)
  {
    std::fprintf(stderr, "FAIL: %s: reference count %d, expected 1 (a new reference)\n", what,
      window->GetReferenceCount());
    return false;
  }
  return CheckRenders(window, what);
}

bool ExpectFailure(const char* backend, const char* what, const char* const* parts)
{
  vtkSmartPointer<vtkRenderWindow> window = Create(backend);
  const std::string error = vtkHybridRenderWindowFactory::GetLastError();
  std::printf("%s: %s\n", what, error.c_str());
  if (window)
  {
    std::fprintf(stderr, "FAIL: %s: got a %s window\n", what, window->GetClassName());
    return false;
  }
  if (*vtkHybridRenderWindowFactory::GetLastBackend() != '\0')
  {
    std::fprintf(stderr, "FAIL: %s: a backend is reported after a failure\n", what);
    return false;
  }
  for (const char* const* p = parts; *p; ++p)
  {
    if (!Contains(error, *p))
    {
      std::fprintf(stderr, "FAIL: %s: the error does not mention '%s'\n", what, *p);
      return false;
    }
  }
  return true;
}

int TestAuto()
{
  unsetenv("DISPLAY");
  unsetenv("HYBRIDVR_WINDOW");
  unsetenv("HYBRIDVR_EGL_DEVICE");
  if (!CheckWindow(Create("auto"), "egl", nullptr, "auto without X") ||
    !CheckWindow(Create(nullptr), "egl", nullptr, "null name without X") ||
    !CheckWindow(Create(""), "egl", nullptr, "empty name without X") ||
    !CheckWindow(Create("AUTO"), "egl", nullptr, "AUTO without X"))
  {
    return 1;
  }
  return 0;
}

int TestEGL()
{
  unsetenv("HYBRIDVR_EGL_DEVICE");
  if (!CheckWindow(Create("egl"), "egl", nullptr, "egl"))
  {
    return 1;
  }
  int skipped = 0;
  for (const char* name : { "egl-device", "egl-surfaceless" })
  {
    vtkSmartPointer<vtkRenderWindow> window = Create(name);
    if (!window)
    {
      std::printf("not available: %s: %s\n", name, vtkHybridRenderWindowFactory::GetLastError());
      ++skipped;
      continue;
    }
    if (!CheckWindow(window, "egl", name, name))
    {
      return 1;
    }
#if !defined(VTK_OPENGL_HAS_EGL)
    auto egl = vtkHybridEGLRenderWindow::SafeDownCast(window);
    const char* expected = std::strcmp(name, "egl-device") == 0 ? "device" : "surfaceless";
    if (!egl || std::strcmp(egl->GetActivePlatformAsString(), expected) != 0)
    {
      std::fprintf(stderr, "FAIL: %s: not a vtkHybridEGLRenderWindow on the %s platform\n", name,
        expected);
      return 1;
    }
#endif
  }
  // Two factory windows alive at once.
  vtkSmartPointer<vtkRenderWindow> a = Create("egl");
  if (!CheckWindow(a, "egl", nullptr, "first of two"))
  {
    return 1;
  }
  vtkSmartPointer<vtkRenderWindow> b = Create("egl");
  if (!CheckWindow(b, "egl", nullptr, "second of two") || !CheckRenders(a, "first of two again"))
  {
    return 1;
  }
  if (skipped == 2)
  {
    std::printf("SKIP: neither egl-device nor egl-surfaceless works alone\n");
    return HEADLESS_SKIP_CODE;
  }
  return 0;
}

int TestEnvironment()
{
  unsetenv("DISPLAY");
  unsetenv("HYBRIDVR_EGL_DEVICE");
  setenv("HYBRIDVR_WINDOW", "egl-surfaceless", 1);
  vtkSmartPointer<vtkRenderWindow> fromEnv = Create(nullptr);
  if (fromEnv)
  {
    if (!CheckWindow(fromEnv, "egl", "egl-surfaceless", "HYBRIDVR_WINDOW=egl-surfaceless"))
    {
      return 1;
    }
  }
  else
  {
    std::printf("surfaceless not available: %s\n", vtkHybridRenderWindowFactory::GetLastError());
  }
  // An explicit name wins over the variable.
  setenv("HYBRIDVR_WINDOW", "osmesa", 1);
  if (!CheckWindow(Create("egl"), "egl", nullptr, "explicit egl over HYBRIDVR_WINDOW=osmesa"))
  {
    return 1;
  }
  setenv("HYBRIDVR_WINDOW", "nonsense", 1);
  const char* badWindow[] = { "unknown window backend 'nonsense'", "HYBRIDVR_WINDOW", "egl-device",
    nullptr };
  if (!ExpectFailure(nullptr, "HYBRIDVR_WINDOW=nonsense", badWindow))
  {
    return 1;
  }
  unsetenv("HYBRIDVR_WINDOW");

  setenv("HYBRIDVR_EGL_DEVICE", "abc", 1);
  const char* badIndex[] = { "HYBRIDVR_EGL_DEVICE='abc'", "egl-device", nullptr };
  if (!ExpectFailure("egl-device", "HYBRIDVR_EGL_DEVICE=abc", badIndex))
  {
    return 1;
  }
  setenv("HYBRIDVR_EGL_DEVICE", "-1", 1);
  if (!ExpectFailure("egl-device", "HYBRIDVR_EGL_DEVICE=-1", badIndex + 1))
  {
    return 1;
  }
  setenv("HYBRIDVR_EGL_DEVICE", "999", 1);
  const char* outOfRange[] = { "egl-device", "out of range", nullptr };
  if (!ExpectFailure("egl-device", "HYBRIDVR_EGL_DEVICE=999", outOfRange))
  {
    return 1;
  }
  // "egl" goes on to the surfaceless platform.
  if (fromEnv && !CheckWindow(Create("egl"), "egl", "egl-surfaceless", "egl with device 999"))
  {
    return 1;
  }
  setenv("HYBRIDVR_EGL_DEVICE", "0", 1);
  vtkSmartPointer<vtkRenderWindow> device0 = Create("egl-device");
  if (device0 && !CheckWindow(device0, "egl", "egl-device", "HYBRIDVR_EGL_DEVICE=0"))
  {
    return 1;
  }
  unsetenv("HYBRIDVR_EGL_DEVICE");
  return 0;
}

int TestUnknown()
{
  const char* parts[] = { "unknown window backend 'vulkan'", "auto", "egl", "egl-device",
    "egl-surfaceless", "glx", "osmesa", nullptr };
  if (!ExpectFailure("vulkan", "unknown name", parts))
  {
    return 1;
  }
  if (vtkHybridRenderWindowFactory::IsBackendName("vulkan") ||
    !vtkHybridRenderWindowFactory::IsBackendName("egl-surfaceless") ||
    !vtkHybridRenderWindowFactory::IsBackendName("GLX") ||
    vtkHybridRenderWindowFactory::IsBackendName(nullptr))
  {
    std::fprintf(stderr, "FAIL: IsBackendName\n");
    return 1;
  }
  return 0;
}

int TestOSMesa()
{
  vtkSmartPointer<vtkRenderWindow> window = Create("osmesa");
#if defined(VTK_OPENGL_HAS_OSMESA)
  if (!window)
  {
    std::printf("SKIP: VTK has OSMesa but it does not work here: %s\n",
      vtkHybridRenderWindowFactory::GetLastError());
    return HEADLESS_SKIP_CODE;
  }
  return CheckWindow(window, "osmesa", "osmesa", "osmesa") ? 0 : 1;
#else
  const std::string error = vtkHybridRenderWindowFactory::GetLastError();
  if (window || !Contains(error, "osmesa: this VTK build has no OSMesa support"))
  {
    std::fprintf(stderr, "FAIL: osmesa on a VTK without it: window %p, error '%s'\n",
      static_cast<void*>(window.GetPointer()), error.c_str());
    return 1;
  }
  std::printf("SKIP: %s\n", error.c_str());
  return HEADLESS_SKIP_CODE;
#endif
}

int TestNothingWorks()
{
  // glvnd finds no EGL vendor with this (read at the first EGL call), and there is no X display.
  setenv("__EGL_VENDOR_LIBRARY_FILENAMES", "/nonexistent/hybridvr-no-vendor.json", 1);
  unsetenv("__EGL_VENDOR_LIBRARY_DIRS");
  unsetenv("DISPLAY");
  unsetenv("HYBRIDVR_WINDOW");
  unsetenv("HYBRIDVR_EGL_DEVICE");
  vtkSmartPointer<vtkRenderWindow> window = Create("auto");
  if (window && vtkHybridRenderWindowFactory::GetLastBackend() == std::string("osmesa"))
  {
    std::printf("SKIP: OSMesa works, so 'auto' cannot fail here\n");
    return HEADLESS_SKIP_CODE;
  }
  const char* parts[] = { "no OpenGL window backend works", "'auto'", "glx: DISPLAY is not set",
    "egl-device: ", "egl-surfaceless: ", "osmesa: ", nullptr };
  if (window)
  {
    std::fprintf(stderr, "FAIL: got a %s window without EGL vendors or X\n",
      window->GetClassName());
    return 1;
  }
  if (!ExpectFailure("auto", "nothing works", parts))
  {
    return 1;
  }
  const char* eglParts[] = { "egl-device: ", "egl-surfaceless: ", nullptr };
  return ExpectFailure("egl", "egl without vendors", eglParts) ? 0 : 1;
}

#if defined(HYBRIDVR_TEST_HAVE_X11)
// An Xvfb of the test's own, on a free display number; stopped when the object goes, and by the
// kernel (PR_SET_PDEATHSIG) should the test die first.
class XvfbServer
{
public:
  ~XvfbServer() { this->Stop(); }

  bool Start(const std::string& executable, std::string& reason)
  {
    const int first = 90 + static_cast<int>(getpid() % 100);
    for (int attempt = 0; attempt < 20; ++attempt)
    {
      const int number = first + attempt;
      const std::string lock = "/tmp/.X" + std::to_string(number) + "-lock";
      const std::string socket = "/tmp/.X11-unix/X" + std::to_string(number);
      struct stat info;
      if (stat(lock.c_str(), &info) == 0 || stat(socket.c_str(), &info) == 0)
      {
        continue;
      }
      if (this->Launch(executable, number))
      {
        return true;
      }
    }
    reason = "could not start Xvfb on any display number tried";
    return false;
  }

  void Stop()
  {
    if (this->Connection)
    {
      XCloseDisplay(this->Connection);
      this->Connection = nullptr;
    }
    if (this->Pid <= 0)
    {
      return;
    }
    kill(this->Pid, SIGTERM);
    for (int i = 0; i < 50; ++i)
    {
      if (waitpid(this->Pid, nullptr, WNOHANG) == this->Pid)
      {
        this->Pid = -1;
        return;
      }
      usleep(100000);
    }
    kill(this->Pid, SIGKILL);
    waitpid(this->Pid, nullptr, 0);
    this->Pid = -1;
  }

  std::string Name() const { return ":" + std::to_string(this->Number); }

private:
  bool Launch(const std::string& executable, int number)
  {
    const std::string display = ":" + std::to_string(number);
    const pid_t pid = fork();
    if (pid < 0)
    {
      return false;
    }
    if (pid == 0)
    {
      prctl(PR_SET_PDEATHSIG, SIGTERM);
      const int null = open("/dev/null", O_RDWR);
      if (null >= 0)
      {
        dup2(null, STDIN_FILENO);
        dup2(null, STDOUT_FILENO);
        dup2(null, STDERR_FILENO);
      }
      execl(executable.c_str(), "Xvfb", display.c_str(), "-nolisten", "tcp", "-screen", "0",
        "320x240x24", static_cast<char*>(nullptr));
      _exit(127);
    }
    this->Pid = pid;
    this->Number = number;
    // Wait until the server answers (up to 15 s), or until it exits (display taken).
    for (int i = 0; i < 150; ++i)
    {
      if (waitpid(pid, nullptr, WNOHANG) == pid)
      {
        this->Pid = -1;
        return false;
      }
      // The connection stays open while the server runs: an X server resets when its last
      // client leaves, and refuses connections while it does.
      if ((this->Connection = XOpenDisplay(display.c_str())) != nullptr)
      {
        return true;
      }
      usleep(100000);
    }
    this->Stop();
    return false;
  }

  pid_t Pid = -1;
  int Number = -1;
  Display* Connection = nullptr;
};

std::string FindXvfb()
{
  const char* path = std::getenv("PATH");
  std::string dirs = path ? path : "";
  dirs += ":/usr/bin:/usr/local/bin";
  size_t start = 0;
  while (start <= dirs.size())
  {
    const size_t end = dirs.find(':', start);
    const std::string dir = dirs.substr(start, end == std::string::npos ? end : end - start);
    if (!dir.empty())
    {
      const std::string candidate = dir + "/Xvfb";
      if (access(candidate.c_str(), X_OK) == 0)
      {
        return candidate;
      }
    }
    if (end == std::string::npos)
    {
      break;
    }
    start = end + 1;
  }
  return std::string();
}
#endif

int TestGLX()
{
#if !defined(HYBRIDVR_TEST_HAVE_X11)
  std::printf("SKIP: the test was built without X11\n");
  return HEADLESS_SKIP_CODE;
#else
  const std::string xvfb = FindXvfb();
  if (xvfb.empty())
  {
    std::printf("SKIP: Xvfb is not installed (Debian: apt-get install xvfb)\n");
    return HEADLESS_SKIP_CODE;
  }
  XvfbServer server; // declared before the windows: they go first
  std::string reason;
  if (!server.Start(xvfb, reason))
  {
    std::fprintf(stderr, "FAIL: %s\n", reason.c_str());
    return 1;
  }
  setenv("DISPLAY", server.Name().c_str(), 1);
  unsetenv("HYBRIDVR_WINDOW");
  std::printf("Xvfb on %s\n", server.Name().c_str());

  int result = 0;
  {
    vtkSmartPointer<vtkRenderWindow> glx = Create("glx");
    if (!CheckWindow(glx, "glx", "glx", "glx"))
    {
      return 1;
    }
    if (!Contains(vtkHybridRenderWindowFactory::GetLastDescription(), server.Name().c_str()))
    {
      std::fprintf(stderr, "FAIL: the description does not name the display\n");
      return 1;
    }
    vtkSmartPointer<vtkRenderWindow> automatic = Create("auto");
    if (!CheckWindow(automatic, "glx", "glx", "auto with X"))
    {
      return 1;
    }
    // EGL windows next to GLX ones, in turn on one thread. The EGL window takes over from a
    // current GLX context itself; the factory releases a current EGL context before it creates
    // a GLX window; a GLX window used after an EGL one needs the EGL window's ReleaseCurrent().
    vtkSmartPointer<vtkRenderWindow> egl = Create("egl");
    if (!CheckWindow(egl, "egl", nullptr, "egl next to glx"))
    {
      result = 1;
    }
    else
    {
      vtkSmartPointer<vtkRenderWindow> glx2 = Create("glx");
      if (!CheckWindow(glx2, "glx", "glx", "glx created while egl is current") ||
        !CheckRenders(egl, "egl after glx"))
      {
        result = 1;
      }
      egl->ReleaseCurrent();
      if (result == 0 && (!CheckRenders(glx, "glx after egl") || !CheckRenders(egl, "egl again")))
      {
        result = 1;
      }
      egl->ReleaseCurrent(); // before the GLX windows are destroyed
    }
  }
  server.Stop();
  return result;
#endif
}
}

int main(int argc, char* argv[])
{
  if (argc != 2)
  {
    std::fprintf(stderr, "usage: %s auto|egl|env|unknown|osmesa|glx|nothing-works\n", argv[0]);
    return 1;
  }
  const std::string mode = argv[1];
  int result = 1;
  if (mode == "auto")
  {
    result = TestAuto();
  }
  else if (mode == "egl")
  {
    result = TestEGL();
  }
  else if (mode == "env")
  {
    result = TestEnvironment();
  }
  else if (mode == "unknown")
  {
    result = TestUnknown();
  }
  else if (mode == "osmesa")
  {
    result = TestOSMesa();
  }
  else if (mode == "glx")
  {
    result = TestGLX();
  }
  else if (mode == "nothing-works")
  {
    result = TestNothingWorks();
  }
  else
  {
    std::fprintf(stderr, "unknown test case '%s'\n", mode.c_str());
    return 1;
  }
  if (result == 0)
  {
    std::printf("PASS\n");
  }
  return result;
}
