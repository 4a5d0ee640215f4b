#include "vtkHybridFloatCapture.h"

#include "vtkFloatArray.h"
#include "vtkFramebufferPass.h"
#include "vtkImageData.h"
#include "vtkNew.h"
#include "vtkObjectFactory.h"
#include "vtkOpenGLRenderer.h"
#include "vtkPixelBufferObject.h"
#include "vtkPointData.h"
#include "vtkRenderStepsPass.h"
#include "vtkRenderWindow.h"
#include "vtkTextureObject.h"

vtkStandardNewMacro(vtkHybridFloatCapture);

//------------------------------------------------------------------------------
vtkHybridFloatCapture::vtkHybridFloatCapture()
  : Output(vtkSmartPointer<vtkImageData>::New())
{
}

//------------------------------------------------------------------------------
vtkHybridFloatCapture::~vtkHybridFloatCapture()
{
  this->Release();
}

//------------------------------------------------------------------------------
bool vtkHybridFloatCapture::Fail(const std::string& message)
{
  this->ErrorMessage = message;
  return false;
}

//------------------------------------------------------------------------------
// Give the renderer its own pass back and free the float targets.
void vtkHybridFloatCapture::Release()
{
  if (!this->Renderer)
  {
    return;
  }
  if (this->Renderer->GetPass() == this->Pass)
  {
    this->Renderer->SetPass(this->PreviousPass);
  }
  if (vtkRenderWindow* window = this->Renderer->GetRenderWindow())
  {
    this->Pass->ReleaseGraphicsResources(window);
  }
  this->Renderer = nullptr;
  this->PreviousPass = nullptr;
  this->Pass = nullptr;
}

//------------------------------------------------------------------------------
int vtkHybridFloatCapture::SetRenderer(vtkRenderer* renderer)
{
  this->ErrorMessage.clear();
  if (renderer == this->Renderer)
  {
    return 1;
  }
  if (renderer && !vtkOpenGLRenderer::SafeDownCast(renderer))
  {
    return this->Fail(std::string("a float capture needs an OpenGL renderer, not a ") +
      renderer->GetClassName());
  }
  this->Release();
  this->Output->Initialize();
  if (renderer)
  {
    vtkNew<vtkRenderStepsPass> steps;
    this->Pass = vtkSmartPointer<vtkFramebufferPass>::New();
    this->Pass->SetDelegatePass(steps);
    this->Pass->SetColorFormat(vtkTextureObject::Float32);
    this->Pass->SetDepthFormat(vtkTextureObject::Fixed32);
    this->PreviousPass = renderer->GetPass();
    this->Renderer = renderer;
    renderer->SetPass(this->Pass);
  }
  this->Modified();
  return 1;
}

//------------------------------------------------------------------------------
vtkRenderer* vtkHybridFloatCapture::GetRenderer()
{
  return this->Renderer;
}

//------------------------------------------------------------------------------
vtkImageData* vtkHybridFloatCapture::GetOutput()
{
  return this->Output;
}

//------------------------------------------------------------------------------
int vtkHybridFloatCapture::Capture()
{
  this->ErrorMessage.clear();
  this->Output->Initialize();
  if (!this->Renderer)
  {
    return this->Fail("no renderer to capture (SetRenderer)");
  }
  vtkTextureObject* texture = this->Pass->GetColorTexture();
  int size[2] = { 0, 0 };
  this->Renderer->GetTiledSize(&size[0], &size[1]);
  if (!texture || !texture->GetHandle())
  {
    return this->Fail("the renderer has not drawn a frame into the float target yet (call the "
                      "window's Render() first)");
  }
  const int w = static_cast<int>(texture->GetWidth());
  const int h = static_cast<int>(texture->GetHeight());
  if (w <= 0 || h <= 0 || w != size[0] || h != size[1])
  {
    return this->Fail("the float target (" + std::to_string(w) + "x" + std::to_string(h) +
      ") does not match the renderer's viewport (" + std::to_string(size[0]) + "x" +
      std::to_string(size[1]) + "): render again before capturing");
  }
  vtkPixelBufferObject* pbo = texture->Download();
  if (!pbo)
  {
    return this->Fail("cannot download the float target from OpenGL");
  }
  vtkNew<vtkFloatArray> pixels;
  pixels->SetName("RGBA");
  pixels->SetNumberOfComponents(4);
  pixels->SetNumberOfTuples(static_cast<vtkIdType>(w) * h);
  unsigned int dims[2] = { static_cast<unsigned int>(w), static_cast<unsigned int>(h) };
  vtkIdType increments[2] = { 0, 0 };
  const bool ok = pbo->Download2D(VTK_FLOAT, pixels->GetPointer(0), dims, 4, increments);
  pbo->Delete();
  if (!ok)
  {
    return this->Fail("cannot read the float target back from OpenGL");
  }
  this->Output->SetExtent(0, w - 1, 0, h - 1, 0, 0);
  this->Output->SetSpacing(1.0, 1.0, 1.0);
  this->Output->SetOrigin(0.0, 0.0, 0.0);
  this->Output->GetPointData()->SetScalars(pixels);
  return 1;
}

//------------------------------------------------------------------------------
void vtkHybridFloatCapture::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "Renderer: " << this->Renderer.GetPointer() << "\n";
  os << indent << "ErrorMessage: " << this->ErrorMessage << "\n";
}
