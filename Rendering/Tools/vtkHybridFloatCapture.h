/**
 * @class   vtkHybridFloatCapture
 * @brief   what a renderer draws, as float32 RGBA: the renderer draws into a float framebuffer
 *
 * A render window's own framebuffer has 8 bits per channel: an accumulated opacity of 0.001
 * reads back as 0 (below half a step of 1/255). vtkHybridFloatCapture has one job: make a
 * renderer draw into a float32 color texture (a vtkFramebufferPass around the renderer's usual
 * steps, as the stability suite does) and read that texture back, so that an EXR or float TIFF
 * carries the mapper's float values. The window still shows the frame (the pass copies it to
 * the window's framebuffer).
 *
 * @code{.cpp}
 * vtkNew<vtkHybridFloatCapture> capture;
 * capture->SetRenderer(renderer); // from now on the renderer draws into float32
 * window->Render();
 * if (!capture->Capture()) { std::cerr << capture->GetErrorMessage() << "\n"; }
 * vtkImageData* rgba = capture->GetOutput(); // float RGBA, row 0 = bottom
 * capture->SetRenderer(nullptr);  // the renderer's own pass again
 * @endcode
 *
 * The output has the layout of vtkHybridWindowCapture's: a vtkFloatArray "RGBA" of 4
 * components, extent [0, w-1] x [0, h-1] x [0, 0] for a viewport of w x h pixels, row 0 at the
 * bottom; RGB = the scene over the renderer's background, A = accumulated opacity (background
 * alpha where nothing was drawn). Values are as the mapper wrote them (not clamped).
 *
 * SetRenderer() replaces the renderer's pass (the one it had is put back when the capture lets
 * go of the renderer: SetRenderer(nullptr), another renderer, or the capture's destruction);
 * it needs a vtkOpenGLRenderer. The depth target is 32-bit fixed point, as the window's:
 * vtkGPUVolumeRayCastMapper copies depth between the two and draws nothing when they differ.
 *
 * @sa vtkFramebufferPass vtkHybridWindowCapture
 */

#ifndef vtkHybridFloatCapture_h
#define vtkHybridFloatCapture_h

#include "hybridvrRenderingToolsModule.h" // For export macro
#include "vtkObject.h"
#include "vtkSmartPointer.h" // For ivars

#include <string> // For ivars

class vtkFramebufferPass;
class vtkImageData;
class vtkRenderPass;
class vtkRenderer;

class HYBRIDVRRENDERINGTOOLS_EXPORT vtkHybridFloatCapture : public vtkObject
{
public:
  static vtkHybridFloatCapture* New();
  vtkTypeMacro(vtkHybridFloatCapture, vtkObject);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  ///@{
  /**
   * The renderer to draw in float (see the class description). Default: none. Return 1 on
   * success, 0 (nothing changed, GetErrorMessage() says why) for a renderer that is not an
   * OpenGL one.
   */
  int SetRenderer(vtkRenderer* renderer);
  vtkRenderer* GetRenderer();
  ///@}

  /**
   * Read the float image of the renderer's last frame (call it after the window's Render()).
   * Return 1 on success; 0 with GetErrorMessage() when there is no renderer, no frame has been
   * rendered since SetRenderer(), or the texture cannot be read. A failure empties the output.
   */
  int Capture();

  /**
   * The image of the last successful Capture() (empty before one and after a failure).
   */
  vtkImageData* GetOutput();

  /**
   * One line naming the problem of the last failed call; "" after a success.
   */
  const char* GetErrorMessage() { return this->ErrorMessage.c_str(); }

protected:
  vtkHybridFloatCapture();
  ~vtkHybridFloatCapture() override;

  bool Fail(const std::string& message);
  void Release();

  vtkSmartPointer<vtkRenderer> Renderer;
  vtkSmartPointer<vtkRenderPass> PreviousPass;
  vtkSmartPointer<vtkFramebufferPass> Pass;
  vtkSmartPointer<vtkImageData> Output;
  std::string ErrorMessage;

private:
  vtkHybridFloatCapture(const vtkHybridFloatCapture&) = delete;
  void operator=(const vtkHybridFloatCapture&) = delete;
};

#endif
