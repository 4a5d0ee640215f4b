/**
 * @class vtkHybridWindowCapture
 * @brief Grabs what a vtkRenderWindow shows as a float RGBA vtkImageData.
 *
 * A source (no inputs) whose output is the window's pixels read with
 * vtkRenderWindow::GetRGBAPixelData() into a vtkFloatArray "RGBA": 4 components, values in
 * [0,1] as OpenGL returns them, extent [0,w-1]x[0,h-1]x[0,0] for a window of w x h pixels,
 * row 0 = bottom (OpenGL and VTK agree, no flip; vtkOIIOImageWriter flips when writing).
 * Alpha is what the framebuffer holds: the renderer's background alpha where nothing was
 * drawn (0 by default), and for volume rendering the accumulated opacity.
 *
 * Which buffer: with VTK 9.1's vtkOpenGLRenderWindow every window (on-screen, off-screen,
 * EGL, OSMesa) renders into its own framebuffer objects. ReadFrontBuffer = true (the
 * default) reads the display framebuffer, which holds the finished frame once Render() has
 * returned (vtkRenderWindow::Frame() copies the render framebuffer there when SwapBuffers is
 * on, the default); false reads the render framebuffer (multisampling resolved), which is
 * what to use for a window with SwapBuffers off or from inside a render pass.
 *
 * The class only uses vtkRenderWindow's interface (VTK::RenderingCore); it works with any
 * window type the caller created. Like vtkWindowToImageFilter, it does not see the window
 * change: call Capture() (or Modified() then Update()) for each new frame.
 *
 * @code
 * vtkNew<vtkHybridWindowCapture> capture;
 * capture->SetRenderWindow(window);
 * if (!capture->Capture()) { std::cerr << capture->GetErrorMessage() << "\n"; }
 * vtkImageData* rgba = capture->GetOutput();
 * @endcode
 */

#ifndef vtkHybridWindowCapture_h
#define vtkHybridWindowCapture_h

#include "hybridvrIOOIIOModule.h" // for export macro
#include "vtkImageAlgorithm.h"

#include <string> // for std::string

class vtkRenderWindow;

class HYBRIDVRIOOIIO_EXPORT vtkHybridWindowCapture : public vtkImageAlgorithm
{
public:
  static vtkHybridWindowCapture* New();
  vtkTypeMacro(vtkHybridWindowCapture, vtkImageAlgorithm);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  ///@{
  /** The window to read. Default: nullptr. */
  virtual void SetRenderWindow(vtkRenderWindow* window);
  vtkGetObjectMacro(RenderWindow, vtkRenderWindow);
  ///@}

  ///@{
  /** Read the display (front) framebuffer rather than the render one. Default: true. */
  vtkSetMacro(ReadFrontBuffer, bool);
  vtkGetMacro(ReadFrontBuffer, bool);
  vtkBooleanMacro(ReadFrontBuffer, bool);
  ///@}

  ///@{
  /** Call the window's Render() before reading. Default: true. */
  vtkSetMacro(ShouldRender, bool);
  vtkGetMacro(ShouldRender, bool);
  vtkBooleanMacro(ShouldRender, bool);
  ///@}

  /**
   * Marks the capture out of date and updates it. Returns 1 on success, 0 on error (then
   * GetErrorMessage() says why and the output is empty).
   */
  int Capture();

  /** Sentence describing the last error; "" after a good capture. */
  const char* GetErrorMessage() const { return this->ErrorMessage.c_str(); }

protected:
  vtkHybridWindowCapture();
  ~vtkHybridWindowCapture() override;

  int RequestInformation(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;
  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;
  void Fail(const std::string& message);

  vtkRenderWindow* RenderWindow = nullptr;
  bool ReadFrontBuffer = true;
  bool ShouldRender = true;
  std::string ErrorMessage;

private:
  vtkHybridWindowCapture(const vtkHybridWindowCapture&) = delete;
  void operator=(const vtkHybridWindowCapture&) = delete;
};

#endif
