#include "vtkHybridRenderWindowFactory.h"

#include "vtkCommand.h"
#include "vtkHybridEGLRenderWindow.h"
#include "vtkObjectFactory.h"
#include "vtkOpenGLRenderWindow.h"
#include "vtkOpenGLState.h"
#include "vtkRenderingOpenGLConfigure.h" // VTK_USE_X, VTK_OPENGL_HAS_EGL, VTK_OPENGL_HAS_OSMESA
#include "vtkSmartPointer.h"

#include <cctype>
#include <climits>
#include <cstdlib>
#include <string>
#include <vector>

#if defined(VTK_OPENGL_HAS_EGL)
#include "vtkEGLRenderWindow.h"
#endif
#ifndef EGL_NO_X11
#define EGL_NO_X11
#endif
#ifndef MESA_EGL_NO_X11_HEADERS
#define MESA_EGL_NO_X11_HEADERS
#endif
#include <EGL/egl.h>
#if defined(VTK_OPENGL_HAS_OSMESA)
#include "vtkOSOpenGLRenderWindow.h"
#endif
// Last: Xlib's macros (None, Status, ...) must not reach the headers above.
#if defined(VTK_USE_X) && defined(HYBRIDVR_HAVE_X11)
#define HYBRIDVR_FACTORY_HAS_GLX 1
#include "vtkXOpenGLRenderWindow.h"
#include <X11/Xlib.h>
#endif

vtkStandardNewMacro(vtkHybridRenderWindowFactory);

namespace
{
// What the latest CreateRenderWindow() call on this thread found.
struct FactoryState
{
  std::string Error;
  std::string Backend;
  std::string BackendName;
  std::string Description;
  std::string Renderer;

  void Clear() { *this = FactoryState(); }
};

FactoryState& State()
{
  static thread_local FactoryState state;
  return state;
}

const char* const BackendNames[] = { "auto", "egl", "egl-device", "egl-surfaceless", "glx",
  "osmesa" };

std::string ToLower(const std::string& text)
{
  std::string result = text;
  for (char& c : result)
  {
    c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  }
  return result;
}

// Collects the errors and warnings a window reports while it is tried, instead of printing them.
class vtkMessageCollector : public vtkCommand
{
public:
  static vtkMessageCollector* New() { return new vtkMessageCollector; }
  vtkBaseTypeMacro(vtkMessageCollector, vtkCommand);

  void Execute(vtkObject*, unsigned long event, void* callData) override
  {
    if (event == vtkCommand::ExitEvent)
    {
      this->Append("the window asked to exit");
      return;
    }
    if (!callData)
    {
      return;
    }
    // "ERROR: In file, line N\nClass (0x...): message\n\n": keep the message.
    std::string text = static_cast<const char*>(callData);
    const size_t lineEnd = text.find('\n');
    if (lineEnd != std::string::npos)
    {
      text = text.substr(lineEnd + 1);
    }
    const size_t prefix = text.find("): ");
    if (prefix != std::string::npos)
    {
      text = text.substr(prefix + 3);
    }
    while (!text.empty() && std::isspace(static_cast<unsigned char>(text.back())))
    {
      text.pop_back();
    }
    if (event == vtkCommand::WarningEvent)
    {
      this->Warnings.push_back(text);
    }
    else
    {
      this->Append(text);
    }
  }

  void Append(const std::string& text)
  {
    if (!text.empty())
    {
      this->Errors += (this->Errors.empty() ? "" : "; ") + text;
    }
  }

  std::string Errors;
  std::vector<std::string> Warnings;
};

// One backend tried: the window on success, the reason on failure.
struct Attempt
{
  vtkSmartPointer<vtkOpenGLRenderWindow> Window;
  std::string Backend;
  std::string BackendName;
  std::string Description;
  std::string Renderer;
  std::string Reason;
};

// Initialize the window offscreen and check that it has a current OpenGL 3.2+ context.
bool InitializeAndCheck(vtkOpenGLRenderWindow* window, Attempt& attempt)
{
  vtkNew<vtkMessageCollector> collector;
  const unsigned long errorTag = window->AddObserver(vtkCommand::ErrorEvent, collector);
  const unsigned long warningTag = window->AddObserver(vtkCommand::WarningEvent, collector);
  const unsigned long exitTag = window->AddObserver(vtkCommand::ExitEvent, collector);

  window->SetOffScreenRendering(1);
  window->Initialize();
  window->MakeCurrent();

  std::string reason;
  int major = 0, minor = 0;
  if (!window->IsCurrent())
  {
    reason = "no OpenGL context is current after Initialize()";
  }
  else
  {
    window->GetOpenGLVersion(major, minor);
    if (major < 3 || (major == 3 && minor < 2))
    {
      reason = "VTK's OpenGL initialization failed (needs OpenGL 3.2 or later)";
    }
  }

  if (reason.empty())
  {
    attempt.Renderer = window->GetState()->GetRenderer();
    if (attempt.Renderer.empty())
    {
      reason = "the context reports no GL_RENDERER";
    }
  }

  auto egl = vtkHybridEGLRenderWindow::SafeDownCast(window);
  if (!reason.empty())
  {
    if (egl && *egl->GetInitializationError())
    {
      reason = egl->GetInitializationError();
    }
    else if (!collector->Errors.empty())
    {
      reason += ": " + collector->Errors;
    }
    window->Finalize();
  }

  window->RemoveObserver(errorTag);
  window->RemoveObserver(warningTag);
  window->RemoveObserver(exitTag);

  if (!reason.empty())
  {
    attempt.Reason = reason;
    return false;
  }
  if (egl)
  {
    attempt.Description = egl->GetActiveDeviceDescription();
  }
  attempt.Window = window;
  return true;
}

// HYBRIDVR_EGL_DEVICE, or 0.
bool EGLDeviceIndex(int& index, std::string& reason)
{
  index = 0;
  const char* text = std::getenv("HYBRIDVR_EGL_DEVICE");
  if (!text || !*text)
  {
    return true;
  }
  char* end = nullptr;
  const long value = std::strtol(text, &end, 10);
  if (end == text || *end != '\0' || value < 0 || value > INT_MAX)
  {
    reason = std::string("HYBRIDVR_EGL_DEVICE='") + text +
      "' is not a device index (a non-negative integer)";
    return false;
  }
  index = static_cast<int>(value);
  return true;
}

Attempt TryEGL(int platform)
{
  Attempt attempt;
  attempt.Backend = "egl";
  attempt.BackendName =
    platform == vtkHybridEGLRenderWindow::Device ? "egl-device" : "egl-surfaceless";

  int deviceIndex = 0;
  if (platform == vtkHybridEGLRenderWindow::Device && !EGLDeviceIndex(deviceIndex, attempt.Reason))
  {
    return attempt;
  }

#if defined(VTK_OPENGL_HAS_EGL)
  // VTK's own EGL window where VTK was built with it.
  if (platform == vtkHybridEGLRenderWindow::Device)
  {
    vtkNew<vtkEGLRenderWindow> vtkWindow;
    vtkWindow->SetDeviceIndex(deviceIndex);
    if (InitializeAndCheck(vtkWindow, attempt))
    {
      attempt.Description =
        "VTK vtkEGLRenderWindow, EGL device " + std::to_string(deviceIndex);
    }
    return attempt;
  }
#endif

  vtkNew<vtkHybridEGLRenderWindow> window;
  window->SetPlatform(platform);
  window->SetDeviceIndex(deviceIndex);
  InitializeAndCheck(window, attempt);
  return attempt;
}

Attempt TryGLX()
{
  Attempt attempt;
  attempt.Backend = "glx";
  attempt.BackendName = "glx";
#if defined(HYBRIDVR_FACTORY_HAS_GLX)
  // VTK's X window aborts the process when the display cannot be opened or lacks GLX: ask first.
  const char* displayName = std::getenv("DISPLAY");
  if (!displayName || !*displayName)
  {
    attempt.Reason = "DISPLAY is not set";
    return attempt;
  }
  Display* display = XOpenDisplay(nullptr);
  if (!display)
  {
    attempt.Reason = std::string("cannot open X display '") + displayName + "'";
    return attempt;
  }
  int opcode = 0, event = 0, error = 0;
  if (!XQueryExtension(display, "GLX", &opcode, &event, &error))
  {
    XCloseDisplay(display);
    attempt.Reason = std::string("X display '") + displayName + "' has no GLX extension";
    return attempt;
  }
  // glvnd lets one window-system API have a context current per thread, and VTK's X window
  // dies of an X error (BadAccess) when an EGL context is current: release that first.
  if (eglGetCurrentContext() != EGL_NO_CONTEXT)
  {
    eglMakeCurrent(eglGetCurrentDisplay(), EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
  }
  // This connection stays open until the window has its own: an X server resets when its last
  // client leaves, and refuses connections while it does.
  vtkNew<vtkXOpenGLRenderWindow> window;
  if (InitializeAndCheck(window, attempt))
  {
    attempt.Description = std::string("GLX on X display ") + displayName;
  }
  XCloseDisplay(display);
#else
  attempt.Reason = "this VTK build has no X (GLX) support";
#endif
  return attempt;
}

Attempt TryOSMesa()
{
  Attempt attempt;
  attempt.Backend = "osmesa";
  attempt.BackendName = "osmesa";
#if defined(VTK_OPENGL_HAS_OSMESA)
  vtkNew<vtkOSOpenGLRenderWindow> window;
  if (InitializeAndCheck(window, attempt))
  {
    attempt.Description = "OSMesa";
  }
#else
  attempt.Reason = "this VTK build has no OSMesa support";
#endif
  return attempt;
}
}

//------------------------------------------------------------------------------
vtkRenderWindow* vtkHybridRenderWindowFactory::CreateRenderWindow(const char* backend)
{
  FactoryState& state = State();
  state.Clear();

  std::string requested;
  std::string origin;
  if (backend && *backend)
  {
    requested = backend;
  }
  else if (const char* env = std::getenv("HYBRIDVR_WINDOW"))
  {
    requested = env;
    origin = " (from HYBRIDVR_WINDOW)";
  }
  if (requested.empty())
  {
    requested = "auto";
    origin.clear();
  }

  if (!vtkHybridRenderWindowFactory::IsBackendName(requested.c_str()))
  {
    state.Error = "unknown window backend '" + requested + "'" + origin + "; expected one of " +
      vtkHybridRenderWindowFactory::GetBackendNames();
    return nullptr;
  }
  const std::string name = ToLower(requested);

  std::vector<Attempt (*)()> order;
  auto device = [] { return TryEGL(vtkHybridEGLRenderWindow::Device); };
  auto surfaceless = [] { return TryEGL(vtkHybridEGLRenderWindow::Surfaceless); };
  if (name == "auto")
  {
    order = { TryGLX, device, surfaceless, TryOSMesa };
  }
  else if (name == "egl")
  {
    order = { device, surfaceless };
  }
  else if (name == "egl-device")
  {
    order = { device };
  }
  else if (name == "egl-surfaceless")
  {
    order = { surfaceless };
  }
  else if (name == "glx")
  {
    order = { TryGLX };
  }
  else
  {
    order = { TryOSMesa };
  }

  std::string reasons;
  for (auto tryBackend : order)
  {
    Attempt attempt = tryBackend();
    if (attempt.Window)
    {
      state.Backend = attempt.Backend;
      state.BackendName = attempt.BackendName;
      state.Description = attempt.Description;
      state.Renderer = attempt.Renderer;
      vtkRenderWindow* window = attempt.Window;
      window->Register(nullptr);
      return window;
    }
    reasons += (reasons.empty() ? "" : "; ") + attempt.BackendName + ": " + attempt.Reason;
  }

  if (order.size() == 1)
  {
    state.Error = "the '" + name + "' window backend does not work" + origin + ": " + reasons;
  }
  else
  {
    state.Error =
      "no OpenGL window backend works (asked for '" + name + "'" + origin + "): " + reasons;
  }
  return nullptr;
}

//------------------------------------------------------------------------------
const char* vtkHybridRenderWindowFactory::GetLastError()
{
  return State().Error.c_str();
}

//------------------------------------------------------------------------------
const char* vtkHybridRenderWindowFactory::GetLastBackend()
{
  return State().Backend.c_str();
}

//------------------------------------------------------------------------------
const char* vtkHybridRenderWindowFactory::GetLastBackendName()
{
  return State().BackendName.c_str();
}

//------------------------------------------------------------------------------
const char* vtkHybridRenderWindowFactory::GetLastDescription()
{
  return State().Description.c_str();
}

//------------------------------------------------------------------------------
const char* vtkHybridRenderWindowFactory::GetLastRenderer()
{
  return State().Renderer.c_str();
}

//------------------------------------------------------------------------------
const char* vtkHybridRenderWindowFactory::GetBackendNames()
{
  return "auto, egl, egl-device, egl-surfaceless, glx, osmesa";
}

//------------------------------------------------------------------------------
bool vtkHybridRenderWindowFactory::IsBackendName(const char* name)
{
  if (!name)
  {
    return false;
  }
  const std::string lower = ToLower(name);
  for (const char* known : BackendNames)
  {
    if (lower == known)
    {
      return true;
    }
  }
  return false;
}

//------------------------------------------------------------------------------
void vtkHybridRenderWindowFactory::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  const FactoryState& state = State();
  os << indent << "LastError: " << state.Error << "\n";
  os << indent << "LastBackend: " << state.Backend << "\n";
  os << indent << "LastBackendName: " << state.BackendName << "\n";
  os << indent << "LastDescription: " << state.Description << "\n";
  os << indent << "LastRenderer: " << state.Renderer << "\n";
}
