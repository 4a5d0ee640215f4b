#include "vtkHybridEGLRenderWindow.h"

#include "vtkObjectFactory.h"
#include "vtkOpenGLState.h"
#include "vtkRenderer.h"
#include "vtkRendererCollection.h"
#include "vtk_glew.h"

// The EGL headers must not pull in Xlib (its macros clash with VTK's names).
#ifndef EGL_NO_X11
#define EGL_NO_X11
#endif
#ifndef MESA_EGL_NO_X11_HEADERS
#define MESA_EGL_NO_X11_HEADERS
#endif
#include <EGL/egl.h>
#include <EGL/eglext.h>

#include <cstring>
#include <map>
#include <mutex>
#include <sstream>
#include <vector>

#if defined(__unix__)
#include <dlfcn.h> // dlsym: GLX entry points, only where libGLX is loaded
#endif

namespace
{
// Values from EGL_EXT_platform_device and EGL_MESA_platform_surfaceless, for old headers.
constexpr EGLenum PlatformDeviceEXT = 0x313F;
constexpr EGLenum PlatformSurfacelessMESA = 0x31DD;
constexpr EGLint DRMDeviceFileEXT = 0x3233;

// A readable name for an EGL error code.
std::string EGLErrorString(EGLint code)
{
  const char* name = nullptr;
  switch (code)
  {
    case EGL_SUCCESS:
      name = "EGL_SUCCESS";
      break;
    case EGL_NOT_INITIALIZED:
      name = "EGL_NOT_INITIALIZED";
      break;
    case EGL_BAD_ACCESS:
      name = "EGL_BAD_ACCESS";
      break;
    case EGL_BAD_ALLOC:
      name = "EGL_BAD_ALLOC";
      break;
    case EGL_BAD_ATTRIBUTE:
      name = "EGL_BAD_ATTRIBUTE";
      break;
    case EGL_BAD_CONFIG:
      name = "EGL_BAD_CONFIG";
      break;
    case EGL_BAD_CONTEXT:
      name = "EGL_BAD_CONTEXT";
      break;
    case EGL_BAD_CURRENT_SURFACE:
      name = "EGL_BAD_CURRENT_SURFACE";
      break;
    case EGL_BAD_DISPLAY:
      name = "EGL_BAD_DISPLAY";
      break;
    case EGL_BAD_MATCH:
      name = "EGL_BAD_MATCH";
      break;
    case EGL_BAD_NATIVE_PIXMAP:
      name = "EGL_BAD_NATIVE_PIXMAP";
      break;
    case EGL_BAD_NATIVE_WINDOW:
      name = "EGL_BAD_NATIVE_WINDOW";
      break;
    case EGL_BAD_PARAMETER:
      name = "EGL_BAD_PARAMETER";
      break;
    case EGL_BAD_SURFACE:
      name = "EGL_BAD_SURFACE";
      break;
    case EGL_CONTEXT_LOST:
      name = "EGL_CONTEXT_LOST";
      break;
    default:
      break;
  }
  std::ostringstream out;
  if (name)
  {
    out << name << " (0x" << std::hex << code << ")";
  }
  else
  {
    out << "EGL error 0x" << std::hex << code;
  }
  return out.str();
}

// True when the space-separated extension list holds exactly this name.
bool HasExtension(const char* list, const char* name)
{
  if (!list || !name || !*name)
  {
    return false;
  }
  const size_t length = std::strlen(name);
  for (const char* p = list; (p = std::strstr(p, name)) != nullptr; p += length)
  {
    const bool startOk = (p == list) || (p[-1] == ' ');
    const bool endOk = (p[length] == ' ') || (p[length] == '\0');
    if (startOk && endOk)
    {
      return true;
    }
  }
  return false;
}

// The client extensions and extension entry points, loaded once with eglGetProcAddress.
struct EGLClientAPI
{
  std::string ClientExtensions;
  PFNEGLQUERYDEVICESEXTPROC QueryDevices = nullptr;
  PFNEGLQUERYDEVICESTRINGEXTPROC QueryDeviceString = nullptr;
  PFNEGLGETPLATFORMDISPLAYEXTPROC GetPlatformDisplay = nullptr;

  static const EGLClientAPI& Get()
  {
    static EGLClientAPI api;
    static std::once_flag once;
    std::call_once(once, [] { api.Load(); });
    return api;
  }

  bool HasClientExtension(const char* name) const
  {
    return HasExtension(this->ClientExtensions.c_str(), name);
  }

  bool HasDeviceEnumeration() const
  {
    return this->QueryDevices && this->GetPlatformDisplay &&
      (this->HasClientExtension("EGL_EXT_device_base") ||
        this->HasClientExtension("EGL_EXT_device_enumeration")) &&
      this->HasClientExtension("EGL_EXT_platform_device");
  }

private:
  void Load()
  {
    // Without EGL_EXT_client_extensions this returns nullptr (and sets EGL_BAD_DISPLAY).
    const char* ext = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
    if (!ext)
    {
      eglGetError();
      return;
    }
    this->ClientExtensions = ext;
    if (!this->HasClientExtension("EGL_EXT_platform_base"))
    {
      return;
    }
    this->GetPlatformDisplay = reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(
      eglGetProcAddress("eglGetPlatformDisplayEXT"));
    this->QueryDevices =
      reinterpret_cast<PFNEGLQUERYDEVICESEXTPROC>(eglGetProcAddress("eglQueryDevicesEXT"));
    this->QueryDeviceString = reinterpret_cast<PFNEGLQUERYDEVICESTRINGEXTPROC>(
      eglGetProcAddress("eglQueryDeviceStringEXT"));
  }
};

// eglGetPlatformDisplayEXT returns the same EGLDisplay for every window on one device: it is
// initialized by the first window and terminated when the last one lets it go.
class EGLDisplayRegistry
{
public:
  static bool Acquire(EGLDisplay display, EGLint& major, EGLint& minor)
  {
    std::lock_guard<std::mutex> lock(Mutex());
    int& count = Counts()[display];
    if (eglInitialize(display, &major, &minor) != EGL_TRUE)
    {
      if (count == 0)
      {
        Counts().erase(display);
      }
      return false;
    }
    ++count;
    return true;
  }

  static void Release(EGLDisplay display)
  {
    std::lock_guard<std::mutex> lock(Mutex());
    auto it = Counts().find(display);
    if (it == Counts().end())
    {
      return;
    }
    if (--it->second <= 0)
    {
      Counts().erase(it);
      eglTerminate(display);
    }
  }

private:
  static std::mutex& Mutex()
  {
    static std::mutex mutex;
    return mutex;
  }
  static std::map<EGLDisplay, int>& Counts()
  {
    static std::map<EGLDisplay, int> counts;
    return counts;
  }
};

// glvnd lets one window-system API have a current context per thread. A GLX context left
// current by another window makes eglMakeCurrent fail with EGL_BAD_ACCESS; release it through
// libGLX, looked up at run time so that this library does not need GLX.
bool ReleaseCurrentGLXContext()
{
#if defined(__unix__) && defined(RTLD_DEFAULT)
  using GetCurrentType = void* (*)();
  using MakeCurrentType = int (*)(void*, unsigned long, void*);
  auto getContext = reinterpret_cast<GetCurrentType>(dlsym(RTLD_DEFAULT, "glXGetCurrentContext"));
  auto getDisplay = reinterpret_cast<GetCurrentType>(dlsym(RTLD_DEFAULT, "glXGetCurrentDisplay"));
  auto makeCurrent = reinterpret_cast<MakeCurrentType>(dlsym(RTLD_DEFAULT, "glXMakeCurrent"));
  if (!getContext || !getDisplay || !makeCurrent || !getContext())
  {
    return false;
  }
  void* display = getDisplay();
  return display && makeCurrent(display, 0 /* None */, nullptr) != 0;
#else
  return false;
#endif
}

struct SavedContext
{
  EGLDisplay Display;
  EGLSurface Draw;
  EGLSurface Read;
  EGLContext Context;
};
}

//------------------------------------------------------------------------------
class vtkHybridEGLRenderWindow::vtkInternals
{
public:
  EGLDisplay Display = EGL_NO_DISPLAY;
  EGLConfig Config = nullptr;
  EGLContext Context = EGL_NO_CONTEXT;
  EGLSurface Surface = EGL_NO_SURFACE;
  EGLint EGLMajor = 0;
  EGLint EGLMinor = 0;
  std::string DeviceDescription;
  std::string InitializationError;
  std::vector<SavedContext> ContextStack;
};

vtkStandardNewMacro(vtkHybridEGLRenderWindow);

//------------------------------------------------------------------------------
vtkHybridEGLRenderWindow::vtkHybridEGLRenderWindow()
  : Platform(vtkHybridEGLRenderWindow::Auto)
  , ActivePlatform(-1)
  , Internals(new vtkInternals)
{
  // A pbuffer cannot be shown: render to VTK's framebuffers.
  this->ShowWindow = false;
  this->UseOffScreenBuffers = true;
  this->ScreenSize[0] = 1920;
  this->ScreenSize[1] = 1080;
  delete[] this->WindowName;
  const char* name = "hybridvr EGL";
  this->WindowName = new char[std::strlen(name) + 1];
  std::strcpy(this->WindowName, name);
}

//------------------------------------------------------------------------------
vtkHybridEGLRenderWindow::~vtkHybridEGLRenderWindow()
{
  this->Finalize();

  vtkRenderer* ren;
  vtkCollectionSimpleIterator rit;
  this->Renderers->InitTraversal(rit);
  while ((ren = this->Renderers->GetNextRenderer(rit)))
  {
    ren->SetRenderWindow(nullptr);
  }
  delete this->Internals;
}

//------------------------------------------------------------------------------
const char* vtkHybridEGLRenderWindow::GetPlatformAsString()
{
  switch (this->Platform)
  {
    case Device:
      return "device";
    case Surfaceless:
      return "surfaceless";
    default:
      return "auto";
  }
}

//------------------------------------------------------------------------------
const char* vtkHybridEGLRenderWindow::GetActivePlatformAsString()
{
  switch (this->ActivePlatform)
  {
    case Device:
      return "device";
    case Surfaceless:
      return "surfaceless";
    default:
      return "none";
  }
}

//------------------------------------------------------------------------------
const char* vtkHybridEGLRenderWindow::GetActiveDeviceDescription()
{
  return this->Internals->DeviceDescription.c_str();
}

//------------------------------------------------------------------------------
bool vtkHybridEGLRenderWindow::HasValidContext()
{
  return this->Internals->Context != EGL_NO_CONTEXT && this->Initialized;
}

//------------------------------------------------------------------------------
const char* vtkHybridEGLRenderWindow::GetInitializationError()
{
  return this->Internals->InitializationError.c_str();
}

//------------------------------------------------------------------------------
int vtkHybridEGLRenderWindow::GetNumberOfDevices()
{
  const EGLClientAPI& api = EGLClientAPI::Get();
  if (!api.HasDeviceEnumeration())
  {
    return 0;
  }
  EGLint count = 0;
  if (api.QueryDevices(0, nullptr, &count) != EGL_TRUE)
  {
    eglGetError();
    return 0;
  }
  return static_cast<int>(count);
}

//------------------------------------------------------------------------------
void vtkHybridEGLRenderWindow::ReportInitializationError(const std::string& message)
{
  this->Internals->InitializationError = message;
  vtkErrorMacro(<< message);
}

//------------------------------------------------------------------------------
bool vtkHybridEGLRenderWindow::CreateContextOnPlatform(int platform, std::string& reason)
{
  vtkInternals* impl = this->Internals;
  const EGLClientAPI& api = EGLClientAPI::Get();

  // 1. The display.
  EGLDisplay display = EGL_NO_DISPLAY;
  std::string description;
  if (platform == Device)
  {
    if (!api.HasDeviceEnumeration())
    {
      reason = "EGL lacks the device extensions (EGL_EXT_device_enumeration or "
               "EGL_EXT_device_base, EGL_EXT_platform_device, EGL_EXT_platform_base)";
      return false;
    }
    EGLint count = 0;
    if (api.QueryDevices(0, nullptr, &count) != EGL_TRUE)
    {
      reason = "eglQueryDevicesEXT failed: " + EGLErrorString(eglGetError());
      return false;
    }
    if (count <= 0)
    {
      reason = "eglQueryDevicesEXT lists no EGL device";
      return false;
    }
    const int index = this->DeviceIndex;
    if (index < 0 || index >= count)
    {
      std::ostringstream out;
      out << "device index " << index << " is out of range (" << count << " EGL device"
          << (count == 1 ? "" : "s") << ": 0 to " << count - 1 << ")";
      reason = out.str();
      return false;
    }
    std::vector<EGLDeviceEXT> devices(static_cast<size_t>(count));
    if (api.QueryDevices(count, devices.data(), &count) != EGL_TRUE || index >= count)
    {
      reason = "eglQueryDevicesEXT failed: " + EGLErrorString(eglGetError());
      return false;
    }
    display = api.GetPlatformDisplay(PlatformDeviceEXT, devices[index], nullptr);
    if (display == EGL_NO_DISPLAY)
    {
      reason = "eglGetPlatformDisplayEXT(EGL_PLATFORM_DEVICE_EXT) failed: " +
        EGLErrorString(eglGetError());
      return false;
    }

    std::ostringstream out;
    out << "EGL device " << index << " of " << count;
    const char* deviceExtensions =
      api.QueryDeviceString ? api.QueryDeviceString(devices[index], EGL_EXTENSIONS) : nullptr;
    const char* drmFile = nullptr;
    if (HasExtension(deviceExtensions, "EGL_EXT_device_drm"))
    {
      drmFile = api.QueryDeviceString(devices[index], DRMDeviceFileEXT);
    }
    if (drmFile)
    {
      out << " (" << drmFile << ")";
    }
    else if (HasExtension(deviceExtensions, "EGL_MESA_device_software"))
    {
      out << " (software, EGL_MESA_device_software)";
    }
    eglGetError();
    description = out.str();
  }
  else
  {
    if (!api.GetPlatformDisplay || !api.HasClientExtension("EGL_MESA_platform_surfaceless"))
    {
      reason = "EGL lacks EGL_MESA_platform_surfaceless (or EGL_EXT_platform_base)";
      return false;
    }
    display = api.GetPlatformDisplay(PlatformSurfacelessMESA, EGL_DEFAULT_DISPLAY, nullptr);
    if (display == EGL_NO_DISPLAY)
    {
      reason = "eglGetPlatformDisplayEXT(EGL_PLATFORM_SURFACELESS_MESA) failed: " +
        EGLErrorString(eglGetError());
      return false;
    }
    description = "EGL surfaceless platform (Mesa)";
  }

  EGLint major = 0, minor = 0;
  if (!EGLDisplayRegistry::Acquire(display, major, minor))
  {
    reason = "eglInitialize failed: " + EGLErrorString(eglGetError());
    return false;
  }

  EGLContext context = EGL_NO_CONTEXT;
  EGLSurface surface = EGL_NO_SURFACE;
  auto fail = [&](const std::string& why) {
    reason = why;
    if (surface != EGL_NO_SURFACE)
    {
      eglDestroySurface(display, surface);
    }
    if (context != EGL_NO_CONTEXT)
    {
      eglDestroyContext(display, context);
    }
    EGLDisplayRegistry::Release(display);
    return false;
  };

  // 2. Desktop OpenGL (EGL 1.4 or later).
  if (major < 1 || (major == 1 && minor < 4))
  {
    std::ostringstream out;
    out << "EGL " << major << "." << minor << " is too old (desktop OpenGL needs EGL 1.4)";
    return fail(out.str());
  }
  if (eglBindAPI(EGL_OPENGL_API) != EGL_TRUE)
  {
    return fail("eglBindAPI(EGL_OPENGL_API) failed: " + EGLErrorString(eglGetError()));
  }

  // 3. An RGBA8 pbuffer configuration with a depth buffer; exactly 8 bits a channel and a
  // 24-bit depth where the implementation offers it.
  const EGLint configAttributes[] = { EGL_SURFACE_TYPE, EGL_PBUFFER_BIT, EGL_RENDERABLE_TYPE,
    EGL_OPENGL_BIT, EGL_RED_SIZE, 8, EGL_GREEN_SIZE, 8, EGL_BLUE_SIZE, 8, EGL_ALPHA_SIZE, 8,
    EGL_DEPTH_SIZE, 24, EGL_NONE };
  EGLint numConfigs = 0;
  if (eglChooseConfig(display, configAttributes, nullptr, 0, &numConfigs) != EGL_TRUE ||
    numConfigs <= 0)
  {
    return fail("no EGL configuration with an RGBA8 pbuffer, a 24-bit depth buffer and "
                "desktop OpenGL");
  }
  std::vector<EGLConfig> configs(static_cast<size_t>(numConfigs));
  eglChooseConfig(display, configAttributes, configs.data(), numConfigs, &numConfigs);
  EGLConfig config = configs[0];
  int bestScore = -1;
  for (EGLint i = 0; i < numConfigs; ++i)
  {
    EGLint r = 0, g = 0, b = 0, a = 0, depth = 0;
    eglGetConfigAttrib(display, configs[i], EGL_RED_SIZE, &r);
    eglGetConfigAttrib(display, configs[i], EGL_GREEN_SIZE, &g);
    eglGetConfigAttrib(display, configs[i], EGL_BLUE_SIZE, &b);
    eglGetConfigAttrib(display, configs[i], EGL_ALPHA_SIZE, &a);
    eglGetConfigAttrib(display, configs[i], EGL_DEPTH_SIZE, &depth);
    const int score = ((r == 8 && g == 8 && b == 8 && a == 8) ? 2 : 0) + (depth == 24 ? 1 : 0);
    if (score > bestScore)
    {
      bestScore = score;
      config = configs[i];
    }
  }

  // 4. A 3.2 core context; else the implementation's default one (checked for 3.2 later).
  const bool createContextAttribs = (major > 1 || minor >= 5) ||
    HasExtension(eglQueryString(display, EGL_EXTENSIONS), "EGL_KHR_create_context");
  if (createContextAttribs)
  {
    const EGLint contextAttributes[] = { EGL_CONTEXT_MAJOR_VERSION, 3, EGL_CONTEXT_MINOR_VERSION,
      2, EGL_CONTEXT_OPENGL_PROFILE_MASK, EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT, EGL_NONE };
    context = eglCreateContext(display, config, EGL_NO_CONTEXT, contextAttributes);
  }
  if (context == EGL_NO_CONTEXT)
  {
    context = eglCreateContext(display, config, EGL_NO_CONTEXT, nullptr);
  }
  if (context == EGL_NO_CONTEXT)
  {
    return fail("eglCreateContext failed: " + EGLErrorString(eglGetError()));
  }

  // 5. The pbuffer, at the window's size.
  const EGLint width = this->Size[0] > 0 ? this->Size[0] : 300;
  const EGLint height = this->Size[1] > 0 ? this->Size[1] : 300;
  const EGLint surfaceAttributes[] = { EGL_WIDTH, width, EGL_HEIGHT, height, EGL_NONE };
  surface = eglCreatePbufferSurface(display, config, surfaceAttributes);
  if (surface == EGL_NO_SURFACE)
  {
    std::ostringstream out;
    out << "eglCreatePbufferSurface(" << width << " x " << height
        << ") failed: " << EGLErrorString(eglGetError());
    return fail(out.str());
  }

  // 6. Current.
  if (eglMakeCurrent(display, surface, surface, context) != EGL_TRUE)
  {
    EGLint code = eglGetError();
    if (code == EGL_BAD_ACCESS && ReleaseCurrentGLXContext() &&
      eglMakeCurrent(display, surface, surface, context) == EGL_TRUE)
    {
      code = EGL_SUCCESS;
    }
    if (code != EGL_SUCCESS)
    {
      return fail("eglMakeCurrent failed: " + EGLErrorString(code));
    }
  }

  impl->Display = display;
  impl->Config = config;
  impl->Context = context;
  impl->Surface = surface;
  impl->EGLMajor = major;
  impl->EGLMinor = minor;
  impl->DeviceDescription = description;
  this->ActivePlatform = platform;
  this->Size[0] = width;
  this->Size[1] = height;

  EGLint maxWidth = 0, maxHeight = 0;
  eglGetConfigAttrib(display, config, EGL_MAX_PBUFFER_WIDTH, &maxWidth);
  eglGetConfigAttrib(display, config, EGL_MAX_PBUFFER_HEIGHT, &maxHeight);
  if (maxWidth > 0 && maxHeight > 0)
  {
    this->ScreenSize[0] = maxWidth;
    this->ScreenSize[1] = maxHeight;
  }
  return true;
}

//------------------------------------------------------------------------------
void vtkHybridEGLRenderWindow::CreateAWindow()
{
  vtkInternals* impl = this->Internals;
  if (impl->Context != EGL_NO_CONTEXT)
  {
    return;
  }
  impl->InitializationError.clear();

  std::string errors;
  std::string reason;
  bool created = false;
  if (this->Platform == Auto || this->Platform == Device)
  {
    created = this->CreateContextOnPlatform(Device, reason);
    if (!created)
    {
      errors = "device platform: " + reason;
    }
  }
  if (!created && (this->Platform == Auto || this->Platform == Surfaceless))
  {
    reason.clear();
    created = this->CreateContextOnPlatform(Surfaceless, reason);
    if (!created)
    {
      errors += (errors.empty() ? "" : "; ") + std::string("surfaceless platform: ") + reason;
    }
  }
  if (!created)
  {
    this->ReportInitializationError("cannot create an EGL context: " + errors);
  }
}

//------------------------------------------------------------------------------
void vtkHybridEGLRenderWindow::DestroyWindow()
{
  vtkInternals* impl = this->Internals;
  if (impl->Context != EGL_NO_CONTEXT)
  {
    // Free VTK's resources while this context is current.
    this->MakeCurrent();
    if (this->IsCurrent())
    {
      this->ReleaseGraphicsResources(this);
      glFinish();
      eglMakeCurrent(impl->Display, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
    }
    else
    {
      vtkWarningMacro(<< "the EGL context could not be made current to free VTK's resources");
    }
    eglDestroyContext(impl->Display, impl->Context);
    if (impl->Surface != EGL_NO_SURFACE)
    {
      eglDestroySurface(impl->Display, impl->Surface);
    }
    EGLDisplayRegistry::Release(impl->Display);
  }
  impl->Display = EGL_NO_DISPLAY;
  impl->Config = nullptr;
  impl->Context = EGL_NO_CONTEXT;
  impl->Surface = EGL_NO_SURFACE;
  impl->DeviceDescription.clear();
  impl->ContextStack.clear();
  this->ActivePlatform = -1;
  this->Mapped = 0;
  // A new context needs glewInit and VTK's state set up again.
  this->Initialized = false;
  this->GlewInitValid = false;
}

//------------------------------------------------------------------------------
void vtkHybridEGLRenderWindow::Initialize()
{
  vtkInternals* impl = this->Internals;
  if (impl->Context != EGL_NO_CONTEXT)
  {
    return;
  }
  this->CreateAWindow();
  if (impl->Context == EGL_NO_CONTEXT)
  {
    return;
  }
  this->MakeCurrent();

  // Tell the renderers about the new context.
  vtkRenderer* ren;
  vtkCollectionSimpleIterator rit;
  this->Renderers->InitTraversal(rit);
  while ((ren = this->Renderers->GetNextRenderer(rit)))
  {
    ren->SetRenderWindow(nullptr);
    ren->SetRenderWindow(this);
  }

  this->OpenGLInit();
  if (!this->Initialized)
  {
    // OpenGLInitContext reported why; keep that message.
    const std::string error = impl->InitializationError;
    this->DestroyWindow();
    impl->InitializationError = error;
    return;
  }
  this->Mapped = 0;
}

//------------------------------------------------------------------------------
void vtkHybridEGLRenderWindow::Finalize()
{
  this->DestroyWindow();
}

//------------------------------------------------------------------------------
void vtkHybridEGLRenderWindow::WindowRemap()
{
  this->Finalize();
  this->Initialize();
}

//------------------------------------------------------------------------------
void vtkHybridEGLRenderWindow::OpenGLInitContext()
{
  this->ContextCreationTime.Modified();
  if (this->Initialized)
  {
    return;
  }

  // glewInit() loads the OpenGL entry points, then (with a GLX build of GLEW) looks for a GLX
  // display, which an EGL context does not have.
  const GLenum result = glewInit();
  bool accepted = (result == GLEW_OK);
#ifdef GLEW_ERROR_NO_GLX_DISPLAY
  accepted = accepted || (result == GLEW_ERROR_NO_GLX_DISPLAY);
#endif
  if (!accepted)
  {
    std::ostringstream out;
    out << "GLEW could not be initialized: "
        << reinterpret_cast<const char*>(glewGetErrorString(result)) << " (code " << result
        << ")";
    this->GlewInitValid = false;
    this->ReportInitializationError(out.str());
    return;
  }
  if (!GLEW_VERSION_3_2 && !GLEW_VERSION_3_1)
  {
    const char* version = reinterpret_cast<const char*>(glGetString(GL_VERSION));
    this->GlewInitValid = false;
    this->ReportInitializationError(
      std::string("the EGL context is not OpenGL 3.2 or later (GL_VERSION: ") +
      (version ? version : "unknown") + ")");
    return;
  }
  // The entry points VTK uses first must have been loaded before glewInit returned.
  if (!glGenFramebuffers || !glBlitFramebuffer || !glGenVertexArrays || !glCreateShader ||
    !glBlendFuncSeparate || !glTexImage3D)
  {
    this->GlewInitValid = false;
    this->ReportInitializationError("glewInit did not load the OpenGL 3.2 entry points");
    return;
  }
  this->GlewInitValid = true;
  this->Initialized = true;

  // The widest line the implementation draws, asked once.
  this->MaximumHardwareLineWidth = 1.0;
  GLfloat range[2] = { 1.0f, 1.0f };
  glGetFloatv(this->LineSmoothing ? GL_SMOOTH_LINE_WIDTH_RANGE : GL_ALIASED_LINE_WIDTH_RANGE,
    range);
  if (glGetError() == GL_NO_ERROR)
  {
    this->MaximumHardwareLineWidth = range[1];
  }
}

//------------------------------------------------------------------------------
void vtkHybridEGLRenderWindow::Render()
{
  if (!this->Initialized)
  {
    if (this->Size[0] == 0 && this->Size[1] == 0)
    {
      this->SetSize(300, 300);
    }
    this->Initialize();
    if (!this->Initialized)
    {
      return;
    }
  }
  this->Superclass::Render();
}

//------------------------------------------------------------------------------
void vtkHybridEGLRenderWindow::Start()
{
  if (!this->Initialized)
  {
    this->Initialize();
    if (!this->Initialized)
    {
      return;
    }
  }
  this->Superclass::Start();
}

//------------------------------------------------------------------------------
void vtkHybridEGLRenderWindow::SetSize(int width, int height)
{
  if (this->Size[0] == width && this->Size[1] == height)
  {
    return;
  }
  this->Superclass::SetSize(width, height);

  vtkInternals* impl = this->Internals;
  if (impl->Surface == EGL_NO_SURFACE || width <= 0 || height <= 0)
  {
    return;
  }
  EGLint w = 0, h = 0;
  eglQuerySurface(impl->Display, impl->Surface, EGL_WIDTH, &w);
  eglQuerySurface(impl->Display, impl->Surface, EGL_HEIGHT, &h);
  if (w == width && h == height)
  {
    return;
  }
  const EGLint attributes[] = { EGL_WIDTH, width, EGL_HEIGHT, height, EGL_NONE };
  EGLSurface surface = eglCreatePbufferSurface(impl->Display, impl->Config, attributes);
  if (surface == EGL_NO_SURFACE)
  {
    // VTK renders into its own framebuffers, which do follow the new size.
    vtkWarningMacro(<< "eglCreatePbufferSurface(" << width << " x " << height
                    << ") failed: " << EGLErrorString(eglGetError())
                    << "; keeping the old pbuffer");
    return;
  }
  const bool current = this->IsCurrent();
  if (current)
  {
    eglMakeCurrent(impl->Display, surface, surface, impl->Context);
  }
  eglDestroySurface(impl->Display, impl->Surface);
  impl->Surface = surface;
}

//------------------------------------------------------------------------------
void vtkHybridEGLRenderWindow::MakeCurrent()
{
  vtkInternals* impl = this->Internals;
  if (impl->Context == EGL_NO_CONTEXT)
  {
    return;
  }
  if (eglGetCurrentContext() == impl->Context && eglGetCurrentSurface(EGL_DRAW) == impl->Surface)
  {
    return;
  }
  // The bound API is per thread: another thread than the creator's may render.
  if (eglQueryAPI() != EGL_OPENGL_API)
  {
    eglBindAPI(EGL_OPENGL_API);
  }
  if (eglMakeCurrent(impl->Display, impl->Surface, impl->Surface, impl->Context) != EGL_TRUE)
  {
    EGLint code = eglGetError();
    if (code == EGL_BAD_ACCESS && ReleaseCurrentGLXContext() &&
      eglMakeCurrent(impl->Display, impl->Surface, impl->Surface, impl->Context) == EGL_TRUE)
    {
      return;
    }
    vtkErrorMacro(<< "eglMakeCurrent failed: " << EGLErrorString(code));
  }
}

//------------------------------------------------------------------------------
void vtkHybridEGLRenderWindow::ReleaseCurrent()
{
  vtkInternals* impl = this->Internals;
  if (impl->Context != EGL_NO_CONTEXT && eglGetCurrentContext() == impl->Context)
  {
    eglMakeCurrent(impl->Display, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
  }
}

//------------------------------------------------------------------------------
bool vtkHybridEGLRenderWindow::IsCurrent()
{
  vtkInternals* impl = this->Internals;
  return impl->Context != EGL_NO_CONTEXT && eglGetCurrentContext() == impl->Context;
}

//------------------------------------------------------------------------------
void vtkHybridEGLRenderWindow::PushContext()
{
  vtkInternals* impl = this->Internals;
  SavedContext saved = { eglGetCurrentDisplay(), eglGetCurrentSurface(EGL_DRAW),
    eglGetCurrentSurface(EGL_READ), eglGetCurrentContext() };
  impl->ContextStack.push_back(saved);
  this->MakeCurrent();
}

//------------------------------------------------------------------------------
void vtkHybridEGLRenderWindow::PopContext()
{
  vtkInternals* impl = this->Internals;
  if (impl->ContextStack.empty())
  {
    return;
  }
  const SavedContext saved = impl->ContextStack.back();
  impl->ContextStack.pop_back();
  if (saved.Context == eglGetCurrentContext() && saved.Draw == eglGetCurrentSurface(EGL_DRAW) &&
    saved.Read == eglGetCurrentSurface(EGL_READ))
  {
    return;
  }
  if (saved.Context == EGL_NO_CONTEXT)
  {
    this->ReleaseCurrent();
  }
  else if (eglMakeCurrent(saved.Display, saved.Draw, saved.Read, saved.Context) != EGL_TRUE)
  {
    vtkWarningMacro(<< "could not restore the previous EGL context: "
                    << EGLErrorString(eglGetError()));
  }
}

//------------------------------------------------------------------------------
const char* vtkHybridEGLRenderWindow::ReportCapabilities()
{
  vtkInternals* impl = this->Internals;
  if (impl->Context == EGL_NO_CONTEXT || !this->Initialized)
  {
    delete[] this->Capabilities;
    const char* none = "no EGL context (call Initialize() or Render() first)\n";
    this->Capabilities = new char[std::strlen(none) + 1];
    std::strcpy(this->Capabilities, none);
    return this->Capabilities;
  }

  std::ostringstream out;
  out << "EGL platform:  " << this->GetActivePlatformAsString() << "\n";
  out << "EGL device:  " << impl->DeviceDescription << "\n";
  const char* vendor = eglQueryString(impl->Display, EGL_VENDOR);
  const char* version = eglQueryString(impl->Display, EGL_VERSION);
  out << "EGL vendor string:  " << (vendor ? vendor : "unknown") << "\n";
  out << "EGL version string:  " << (version ? version : "unknown") << "\n";
  const char* gl = this->Superclass::ReportCapabilities();
  out << (gl ? gl : "");

  const std::string text = out.str();
  delete[] this->Capabilities;
  this->Capabilities = new char[text.size() + 1];
  std::memcpy(this->Capabilities, text.c_str(), text.size() + 1);
  return this->Capabilities;
}

//------------------------------------------------------------------------------
void* vtkHybridEGLRenderWindow::GetGenericDisplayId()
{
  return this->Internals->Display;
}

//------------------------------------------------------------------------------
void* vtkHybridEGLRenderWindow::GetGenericContext()
{
  return this->Internals->Context;
}

//------------------------------------------------------------------------------
void* vtkHybridEGLRenderWindow::GetGenericDrawable()
{
  return this->Internals->Surface;
}

//------------------------------------------------------------------------------
int* vtkHybridEGLRenderWindow::GetScreenSize()
{
  return this->ScreenSize;
}

//------------------------------------------------------------------------------
vtkTypeBool vtkHybridEGLRenderWindow::IsDirect()
{
  return this->Internals->Context != EGL_NO_CONTEXT ? 1 : 0;
}

//------------------------------------------------------------------------------
void vtkHybridEGLRenderWindow::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  vtkInternals* impl = this->Internals;
  os << indent << "Platform: " << this->GetPlatformAsString() << "\n";
  os << indent << "ActivePlatform: " << this->GetActivePlatformAsString() << "\n";
  os << indent << "ActiveDeviceDescription: " << impl->DeviceDescription << "\n";
  os << indent << "InitializationError: " << impl->InitializationError << "\n";
  os << indent << "EGLVersion: " << impl->EGLMajor << "." << impl->EGLMinor << "\n";
  os << indent << "Display: " << impl->Display << "\n";
  os << indent << "Context: " << impl->Context << "\n";
  os << indent << "Surface: " << impl->Surface << "\n";
}
