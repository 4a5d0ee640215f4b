#include "vtkHybridWindowCapture.h"

#include "vtkDataObject.h"
#include "vtkFloatArray.h"
#include "vtkImageData.h"
#include "vtkInformation.h"
#include "vtkInformationVector.h"
#include "vtkNew.h"
#include "vtkObjectFactory.h"
#include "vtkPointData.h"
#include "vtkRenderWindow.h"
#include "vtkStreamingDemandDrivenPipeline.h"

vtkStandardNewMacro(vtkHybridWindowCapture);
vtkCxxSetObjectMacro(vtkHybridWindowCapture, RenderWindow, vtkRenderWindow);

//------------------------------------------------------------------------------
vtkHybridWindowCapture::vtkHybridWindowCapture()
{
  this->SetNumberOfInputPorts(0);
  this->SetNumberOfOutputPorts(1);
}

//------------------------------------------------------------------------------
vtkHybridWindowCapture::~vtkHybridWindowCapture()
{
  this->SetRenderWindow(nullptr);
}

//------------------------------------------------------------------------------
void vtkHybridWindowCapture::Fail(const std::string& message)
{
  this->ErrorMessage = message;
  vtkErrorMacro(<< message);
}

//------------------------------------------------------------------------------
int vtkHybridWindowCapture::Capture()
{
  this->Modified();
  this->Update();
  return this->ErrorMessage.empty() ? 1 : 0;
}

//------------------------------------------------------------------------------
int vtkHybridWindowCapture::RequestInformation(
  vtkInformation*, vtkInformationVector**, vtkInformationVector* outputVector)
{
  this->ErrorMessage.clear();
  vtkInformation* outInfo = outputVector->GetInformationObject(0);
  int extent[6] = { 0, -1, 0, -1, 0, 0 };
  if (this->RenderWindow)
  {
    const int* size = this->RenderWindow->GetSize();
    extent[1] = size[0] - 1;
    extent[3] = size[1] - 1;
  }
  outInfo->Set(vtkStreamingDemandDrivenPipeline::WHOLE_EXTENT(), extent, 6);
  double spacing[3] = { 1.0, 1.0, 1.0 };
  double origin[3] = { 0.0, 0.0, 0.0 };
  outInfo->Set(vtkDataObject::SPACING(), spacing, 3);
  outInfo->Set(vtkDataObject::ORIGIN(), origin, 3);
  vtkDataObject::SetPointDataActiveScalarInfo(outInfo, VTK_FLOAT, 4);
  return 1;
}

//------------------------------------------------------------------------------
int vtkHybridWindowCapture::RequestData(
  vtkInformation*, vtkInformationVector**, vtkInformationVector* outputVector)
{
  this->ErrorMessage.clear();
  vtkImageData* output = vtkImageData::GetData(outputVector, 0);
  if (!output)
  {
    return 0;
  }
  output->Initialize();
  if (!this->RenderWindow)
  {
    this->Fail("no render window set");
    return 1;
  }
  if (this->ShouldRender)
  {
    this->RenderWindow->Render();
  }
  const int* size = this->RenderWindow->GetSize();
  const int w = size[0];
  const int h = size[1];
  if (w <= 0 || h <= 0)
  {
    this->Fail("the render window has no pixels (size " + std::to_string(w) + "x" +
      std::to_string(h) + ")");
    return 1;
  }
  vtkNew<vtkFloatArray> pixels;
  pixels->SetName("RGBA");
  pixels->SetNumberOfComponents(4);
  pixels->SetNumberOfTuples(static_cast<vtkIdType>(w) * h);
  const int result = this->RenderWindow->GetRGBAPixelData(
    0, 0, w - 1, h - 1, this->ReadFrontBuffer ? 1 : 0, pixels, 0);
  if (result != VTK_OK || pixels->GetNumberOfTuples() != static_cast<vtkIdType>(w) * h)
  {
    this->Fail(std::string("reading the pixels of the ") + this->RenderWindow->GetClassName() +
      " failed (" + (this->ReadFrontBuffer ? "front" : "back") +
      " buffer); the window type may not support GetRGBAPixelData");
    return 1;
  }
  output->SetExtent(0, w - 1, 0, h - 1, 0, 0);
  output->SetSpacing(1.0, 1.0, 1.0);
  output->SetOrigin(0.0, 0.0, 0.0);
  output->GetPointData()->SetScalars(pixels);
  return 1;
}

//------------------------------------------------------------------------------
void vtkHybridWindowCapture::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "RenderWindow: " << this->RenderWindow << "\n";
  os << indent << "ReadFrontBuffer: " << this->ReadFrontBuffer << "\n";
  os << indent << "ShouldRender: " << this->ShouldRender << "\n";
  os << indent << "ErrorMessage: " << this->ErrorMessage << "\n";
}
