/**
 * @class   vtkHybridRenderWindowFactory
 * @brief   choose an OpenGL window backend, check that it works, create the window
 *
 * vtkHybridRenderWindowFactory has one job: given a backend name, create an offscreen OpenGL
 * render window of that kind whose context has actually been created (initialized, made current,
 * OpenGL 3.2 or later), or say why none could be. It is used through static methods, from C++
 * and from Python:
 *
 * @code{.cpp}
 * vtkSmartPointer<vtkRenderWindow> window =
 *   vtkSmartPointer<vtkRenderWindow>::Take(vtkHybridRenderWindowFactory::CreateRenderWindow("auto"));
 * if (!window)
 * {
 *   std::cerr << vtkHybridRenderWindowFactory::GetLastError() << "\n";
 * }
 * std::cout << vtkHybridRenderWindowFactory::GetLastBackend() << "\n"; // "egl", "glx", "osmesa"
 * @endcode
 * @code{.py}
 * from hybridvr import vtkHybridRenderWindowFactory as F
 * window = F.CreateRenderWindow("egl")   # None on failure, F.GetLastError() says why
 * @endcode
 *
 * Backend names (lower case; upper case is accepted too):
 * - "auto": "glx" when an X display answers (XOpenDisplay on $DISPLAY succeeds and the server has
 *   the GLX extension), else "egl-device", else "egl-surfaceless", else "osmesa";
 * - "egl": "egl-device", else "egl-surfaceless";
 * - "egl-device": the EGL device platform, device index from the environment variable
 *   HYBRIDVR_EGL_DEVICE (default 0, the first device);
 * - "egl-surfaceless": Mesa's surfaceless EGL platform;
 * - "glx": VTK's X window (vtkXOpenGLRenderWindow), on $DISPLAY;
 * - "osmesa": VTK's OSMesa window, where VTK was built with it (VTK_OPENGL_HAS_OSMESA); Debian's
 *   VTK 9.1 was not, and the reason given is "this VTK build has no OSMesa support".
 * A null or empty name means the value of the environment variable HYBRIDVR_WINDOW, and "auto"
 * when that is unset or empty.
 *
 * The EGL backends create a vtkHybridEGLRenderWindow with its platform fixed to Device or
 * Surfaceless, except where VTK itself was built with EGL (VTK_OPENGL_HAS_EGL): then "egl-device"
 * (and "egl"'s first try) create VTK's vtkEGLRenderWindow.
 *
 * Every window returned renders offscreen (SetOffScreenRendering(1)) and has its context current.
 * A backend that fails is released before the next is tried; errors it reports while being
 * tried are collected, not printed. When every backend tried fails, the result is nullptr and
 * GetLastError() names each backend tried and why it failed, e.g.
 * "no OpenGL window backend works (asked for 'auto'): glx: DISPLAY is not set; egl-device: ...;
 * egl-surfaceless: ...; osmesa: this VTK build has no OSMesa support".
 *
 * The "last" values are kept per thread and describe the latest CreateRenderWindow() call on
 * that thread; the strings returned stay valid until the next call on that thread (copy them to
 * keep them).
 *
 * VTK's default of 8 multisamples is kept: SetMultiSamples(0) on the window returned gives
 * images without edge antialiasing (exact pixel values).
 *
 * @sa vtkHybridEGLRenderWindow
 */

#ifndef vtkHybridRenderWindowFactory_h
#define vtkHybridRenderWindowFactory_h

#include "hybridvrRenderingHeadlessModule.h" // For export macro
#include "vtkObject.h"
#include "vtkWrappingHints.h" // For VTK_NEWINSTANCE

class vtkRenderWindow;

class HYBRIDVRRENDERINGHEADLESS_EXPORT vtkHybridRenderWindowFactory : public vtkObject
{
public:
  static vtkHybridRenderWindowFactory* New();
  vtkTypeMacro(vtkHybridRenderWindowFactory, vtkObject);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  /**
   * Create a working offscreen render window of the named backend (see the class description):
   * a new reference the caller owns (in C++ e.g. vtkSmartPointer<vtkRenderWindow>::Take()), or
   * nullptr when no backend tried works (then GetLastError() says why) or the name is unknown.
   */
  VTK_NEWINSTANCE
  static vtkRenderWindow* CreateRenderWindow(const char* backend);

  /**
   * Why the last CreateRenderWindow() failed; empty after a success.
   */
  static const char* GetLastError();

  /**
   * The backend of the window the last CreateRenderWindow() returned: "egl", "glx" or "osmesa";
   * empty after a failure.
   */
  static const char* GetLastBackend();

  /**
   * The precise backend of that window, a name CreateRenderWindow() accepts to get the same kind
   * again: "egl-device", "egl-surfaceless", "glx" or "osmesa"; empty after a failure.
   */
  static const char* GetLastBackendName();

  /**
   * What the window runs on, for logs and statistics, e.g. "EGL device 0 of 1 (software,
   * EGL_MESA_device_software)", "GLX on X display :99"; empty after a failure.
   */
  static const char* GetLastDescription();

  /**
   * The GL_RENDERER string of that window's context (e.g. "llvmpipe (LLVM 15.0.6, 256 bits)");
   * empty after a failure.
   */
  static const char* GetLastRenderer();

  /**
   * The backend names CreateRenderWindow() accepts, comma separated:
   * "auto, egl, egl-device, egl-surfaceless, glx, osmesa".
   */
  static const char* GetBackendNames();

  /**
   * True when name is one of GetBackendNames() (case-insensitive).
   */
  static bool IsBackendName(const char* name);

protected:
  vtkHybridRenderWindowFactory() = default;
  ~vtkHybridRenderWindowFactory() override = default;

private:
  vtkHybridRenderWindowFactory(const vtkHybridRenderWindowFactory&) = delete;
  void operator=(const vtkHybridRenderWindowFactory&) = delete;
};

#endif
