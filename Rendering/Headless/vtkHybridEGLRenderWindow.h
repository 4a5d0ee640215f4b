/**
 * @class   vtkHybridEGLRenderWindow
 * @brief   OpenGL render window on an EGL pbuffer: renders with no X server
 *
 * vtkHybridEGLRenderWindow is a vtkOpenGLRenderWindow whose OpenGL context comes from EGL, so it
 * needs neither an X server nor a VTK built with EGL support (VTK_OPENGL_HAS_EGL): it works with
 * Debian's X-only VTK 9.1, where GL calls reach the EGL context through glvnd.
 *
 * The EGL display comes from one of two platforms (see SetPlatform()):
 * - the EGL device platform (EGL_EXT_platform_device): the devices listed by eglQueryDevicesEXT,
 *   the one used chosen by vtkRenderWindow::SetDeviceIndex() (default 0, the first device; with
 *   Mesa alone that is Mesa's software device, llvmpipe);
 * - Mesa's surfaceless platform (EGL_MESA_platform_surfaceless).
 * With the default, Auto, the device platform is tried first and the surfaceless one second.
 *
 * The window creates an RGBA8 pbuffer with a 24-bit depth buffer (alpha planes included, so
 * images read back with GetRGBAPixelData() carry the accumulated opacity in A), binds the desktop
 * OpenGL API and asks for a 3.2 core context (falling back to the implementation's default
 * context, which must still be OpenGL 3.2 or later). VTK renders into its own framebuffer objects;
 * the pbuffer follows SetSize() all the same. Offscreen rendering is on from the start
 * (ShowWindow off, UseOffScreenBuffers on): there is nothing to show.
 *
 * Why not vtkGenericOpenGLRenderWindow: this class owns its context, so Initialize(), Finalize()
 * and re-Initialize() create and destroy it like any VTK window. Why not VTK's own
 * vtkOpenGLRenderWindow::OpenGLInitContext(): with a GLX build of GLEW, glewInit() loads every
 * OpenGL entry point and then fails with GLEW_ERROR_NO_GLX_DISPLAY because no GLX display is
 * current; this class accepts that code (and only that one), checks that the entry points VTK
 * needs were loaded and that the context is OpenGL 3.2 or later.
 *
 * Several windows may live in one process; each has its own context (no sharing), and the EGL
 * display of a platform is initialized once and terminated when its last window is finalized.
 * With glvnd only one window-system API may have a context current on a thread: before making
 * its context current this window releases a GLX context that is current on the thread; a GLX
 * window (vtkXOpenGLRenderWindow) used after it should be preceded by this window's
 * ReleaseCurrent() (VTK 9.1's X window dies of an X BadAccess error otherwise, also when it
 * is destroyed); vtkHybridRenderWindowFactory releases a current EGL context before it creates a
 * GLX window.
 *
 * When no context can be created, Initialize() reports one error (also kept in
 * GetInitializationError()), HasValidContext() stays false and Render() does nothing else.
 *
 * @sa vtkHybridRenderWindowFactory, which chooses between this window, VTK's GLX window and
 * (where VTK has it) OSMesa.
 */

#ifndef vtkHybridEGLRenderWindow_h
#define vtkHybridEGLRenderWindow_h

#include "hybridvrRenderingHeadlessModule.h" // For export macro
#include "vtkOpenGLRenderWindow.h"

#include <string> // for std::string

class HYBRIDVRRENDERINGHEADLESS_EXPORT vtkHybridEGLRenderWindow : public vtkOpenGLRenderWindow
{
public:
  static vtkHybridEGLRenderWindow* New();
  vtkTypeMacro(vtkHybridEGLRenderWindow, vtkOpenGLRenderWindow);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  /**
   * Where the EGL display comes from.
   */
  enum PlatformType
  {
    Auto = 0,       ///< the device platform, and the surfaceless one when that fails
    Device = 1,     ///< the EGL device platform (EGL_EXT_platform_device), device DeviceIndex
    Surfaceless = 2 ///< Mesa's surfaceless platform (EGL_MESA_platform_surfaceless)
  };

  ///@{
  /**
   * The EGL platform to create the display on: Auto (default), Device or Surfaceless.
   * It is used by the next Initialize(); a change does not affect a context that exists
   * (call Finalize() first). The device is chosen with SetDeviceIndex() (default 0).
   */
  vtkSetClampMacro(Platform, int, Auto, Surfaceless);
  vtkGetMacro(Platform, int);
  void SetPlatformToAuto() { this->SetPlatform(Auto); }
  void SetPlatformToDevice() { this->SetPlatform(Device); }
  void SetPlatformToSurfaceless() { this->SetPlatform(Surfaceless); }
  /** "auto", "device" or "surfaceless". */
  const char* GetPlatformAsString();
  ///@}

  /**
   * The platform the current context was created on: Device or Surfaceless, or -1 when there is
   * no context.
   */
  vtkGetMacro(ActivePlatform, int);

  /**
   * "device", "surfaceless", or "none" when there is no context.
   */
  const char* GetActivePlatformAsString();

  /**
   * What the current context runs on, e.g. "EGL device 0 of 1 (software, EGL_MESA_device_software)"
   * or "EGL surfaceless platform (Mesa)"; empty when there is no context.
   */
  const char* GetActiveDeviceDescription();

  /**
   * True when the window holds an EGL context on which VTK's OpenGL initialization succeeded.
   */
  bool HasValidContext();

  /**
   * Why the last Initialize() failed (each platform tried and its reason); empty when it
   * succeeded or was not called.
   */
  const char* GetInitializationError();

  /**
   * The number of EGL devices eglQueryDevicesEXT reports (0 when the device extensions are
   * missing).
   */
  int GetNumberOfDevices() override;

  ///@{
  /**
   * Create (Initialize) or destroy (Finalize) the EGL display, context and pbuffer. Initialize()
   * does nothing when a context exists. Finalize() releases VTK's graphics resources first; the
   * window can be initialized again afterwards. WindowRemap() does both.
   */
  void Initialize() override;
  void Finalize() override;
  void WindowRemap() override;
  ///@}

  /**
   * Render the window's renderers; creates the context first where needed. When no context can
   * be created it reports the error and renders nothing.
   */
  void Render() override;

  /**
   * Begin a frame: as vtkOpenGLRenderWindow, but without any OpenGL call when the context could
   * not be created.
   */
  void Start() override;

  ///@{
  /**
   * Set the size in pixels. With a context, the pbuffer is re-created at the new size (VTK's own
   * framebuffers follow at the next Start()).
   */
  void SetSize(int width, int height) override;
  void SetSize(int a[2]) override { this->SetSize(a[0], a[1]); }
  ///@}

  ///@{
  /**
   * Make the context current, release it, ask whether it is current on this thread.
   */
  void MakeCurrent() override;
  void ReleaseCurrent() override;
  bool IsCurrent() override;
  ///@}

  ///@{
  /**
   * Save the EGL context current on this thread and make this window's current; restore it.
   */
  void PushContext() override;
  void PopContext() override;
  ///@}

  /**
   * Initialize VTK's OpenGL state in the current context: calls glewInit() and accepts
   * GLEW_ERROR_NO_GLX_DISPLAY (see the class description).
   */
  void OpenGLInitContext() override;

  /**
   * The EGL platform, device, vendor and version, followed by VTK's report (OpenGL vendor,
   * renderer and version strings and the extensions).
   */
  const char* ReportCapabilities() override;

  ///@{
  /**
   * EGL handles: the EGLDisplay, the EGLContext, the EGLSurface (pbuffer); nullptr without a
   * context.
   */
  void* GetGenericDisplayId() override;
  void* GetGenericContext() override;
  void* GetGenericDrawable() override;
  ///@}

  /**
   * The largest pbuffer the EGL configuration allows (1920 x 1080 before a context exists).
   */
  int* GetScreenSize() VTK_SIZEHINT(2) override;

  /**
   * 1 when a context exists (EGL contexts render directly), 0 otherwise.
   */
  vtkTypeBool IsDirect() override;

  /**
   * A pbuffer has no full-screen mode: ignored.
   */
  void SetFullScreen(vtkTypeBool) override {}

protected:
  vtkHybridEGLRenderWindow();
  ~vtkHybridEGLRenderWindow() override;

  void CreateAWindow() override;
  void DestroyWindow() override;

  int Platform;
  int ActivePlatform;

private:
  vtkHybridEGLRenderWindow(const vtkHybridEGLRenderWindow&) = delete;
  void operator=(const vtkHybridEGLRenderWindow&) = delete;

  bool CreateContextOnPlatform(int platform, std::string& reason);
  void ReportInitializationError(const std::string& message);

  class vtkInternals;
  vtkInternals* Internals;
};

#endif
