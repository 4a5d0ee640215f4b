#include "vtkHybridVolumeCompatibility.h"

#include "vtkCollectionIterator.h"
#include "vtkDataArray.h"
#include "vtkGPUVolumeRayCastMapper.h"
#include "vtkImageData.h"
#include "vtkInformation.h"
#include "vtkInformationObjectBaseVectorKey.h"
#include "vtkLight.h"
#include "vtkLightCollection.h"
#include "vtkObjectFactory.h"
#include "vtkOpenGLRenderPass.h"
#include "vtkPlaneCollection.h"
#include "vtkPointData.h"
#include "vtkRenderer.h"
#include "vtkShaderProperty.h"
#include "vtkVersionMacros.h"
#include "vtkVolume.h"
#include "vtkVolumeProperty.h"

vtkStandardNewMacro(vtkHybridVolumeCompatibility);

namespace
{
const char* BlendModeName(int mode)
{
  switch (mode)
  {
    case vtkVolumeMapper::ISOSURFACE_BLEND:
      return "isosurface";
    case vtkVolumeMapper::SLICE_BLEND:
      return "slice";
    default:
      return "unknown";
  }
}

bool SupportedBlendMode(int mode)
{
  return mode == vtkVolumeMapper::COMPOSITE_BLEND ||
    mode == vtkVolumeMapper::MAXIMUM_INTENSITY_BLEND ||
    mode == vtkVolumeMapper::MINIMUM_INTENSITY_BLEND ||
    mode == vtkVolumeMapper::AVERAGE_INTENSITY_BLEND || mode == vtkVolumeMapper::ADDITIVE_BLEND;
}

// Shading lit only by lights the hybrid mapper treats exactly: directional ones.
bool HasPositionalLight(vtkRenderer* renderer)
{
  vtkLightCollection* lights = renderer->GetLights();
  vtkCollectionSimpleIterator it;
  lights->InitTraversal(it);
  while (vtkLight* light = lights->GetNextLight(it))
  {
    if (light->GetSwitch() && light->GetPositional())
    {
      return true;
    }
  }
  return false;
}

bool HasCustomShader(vtkVolume* volume)
{
  vtkShaderProperty* shader = volume->GetShaderProperty(); // made on first request
  return shader &&
    (shader->HasVertexShaderCode() || shader->HasFragmentShaderCode() ||
    shader->HasGeometryShaderCode() || shader->GetNumberOfShaderReplacements() > 0);
}
}

//------------------------------------------------------------------------------
vtkDataArray* vtkHybridVolumeCompatibility::FindPointScalars(vtkGPUVolumeRayCastMapper* mapper)
{
  vtkImageData* image =
    mapper ? vtkImageData::SafeDownCast(mapper->GetInputDataObject(0, 0)) : nullptr;
  if (!image)
  {
    return nullptr;
  }
  int cellFlag = 0;
  vtkDataArray* scalars = vtkAbstractMapper::GetScalars(image, mapper->GetScalarMode(),
    mapper->GetArrayAccessMode(), mapper->GetArrayId(), mapper->GetArrayName(), cellFlag);
  return cellFlag == 0 ? scalars : nullptr;
}

//------------------------------------------------------------------------------
std::string vtkHybridVolumeCompatibility::Check(
  vtkGPUVolumeRayCastMapper* mapper, vtkRenderer* renderer, vtkVolume* volume)
{
  if (!mapper || !renderer || !volume)
  {
    return "no mapper, renderer or volume";
  }
  if (volume->IsA("vtkMultiVolume") || mapper->GetNumberOfInputPorts() < 1 ||
    mapper->GetInputCount() > 1)
  {
    return "several inputs (vtkMultiVolume)";
  }

  // The data.
  vtkDataObject* data = mapper->GetInputDataObject(0, 0);
  vtkImageData* image = vtkImageData::SafeDownCast(data);
  if (!image)
  {
    return std::string("the input is ") + (data ? data->GetClassName() : "missing") +
      ", not vtkImageData";
  }
  int cellFlag = 0;
  vtkDataArray* scalars = vtkAbstractMapper::GetScalars(image, mapper->GetScalarMode(),
    mapper->GetArrayAccessMode(), mapper->GetArrayId(), mapper->GetArrayName(), cellFlag);
  if (!scalars)
  {
    return "no scalars to render";
  }
  if (cellFlag == 1)
  {
    return "cell scalars";
  }
  if (cellFlag != 0)
  {
    return "field-data scalars";
  }
  if (scalars->GetNumberOfComponents() != 1)
  {
    return std::to_string(scalars->GetNumberOfComponents()) + "-component scalars";
  }
  vtkPointData* pd = image->GetPointData();
  if (scalars != pd->GetScalars() &&
    (!scalars->GetName() || pd->GetAbstractArray(scalars->GetName()) != scalars))
  {
    return "a point array without a unique name";
  }
  if (mapper->GetMaskInput())
  {
    return mapper->GetMaskType() == vtkGPUVolumeRayCastMapper::LabelMapMaskType
      ? "a label-map mask (MaskInput)"
      : "a binary mask (MaskInput)";
  }

  // How it is rendered.
  const int blend = mapper->GetBlendMode();
  if (!SupportedBlendMode(blend))
  {
    return std::string("the ") + BlendModeName(blend) + " blend mode";
  }
  vtkVolumeProperty* property = volume->GetProperty();
  if (!property)
  {
    return "the volume has no property";
  }
  if (property->GetTransferFunctionMode() == vtkVolumeProperty::TF_2D)
  {
    return "a 2D transfer function";
  }
  if (property->GetInterpolationType() != VTK_NEAREST_INTERPOLATION &&
    property->GetInterpolationType() != VTK_LINEAR_INTERPOLATION)
  {
    return "cubic interpolation";
  }
  if (property->GetComponentWeight(0) != 1.0)
  {
    return "a component weight other than 1";
  }
  vtkPlaneCollection* planes = mapper->GetClippingPlanes();
  if (property->GetUseClippedVoxelIntensity() && planes && planes->GetNumberOfItems() > 0)
  {
    return "UseClippedVoxelIntensity";
  }
  if (blend == vtkVolumeMapper::COMPOSITE_BLEND && property->GetShade(0) &&
    HasPositionalLight(renderer))
  {
    return "shading with a positional or spot light";
  }
  if (HasCustomShader(volume))
  {
    return "custom shader code on the volume (vtkShaderProperty)";
  }

  // What the caller wants back, and passes the hybrid mapper does not take part in.
  if (mapper->GetRenderToImage())
  {
    return "RenderToImage";
  }
  if (mapper->GetUseDepthPass())
  {
    return "UseDepthPass";
  }
  if (mapper->GetFinalColorWindow() != 1.0f || mapper->GetFinalColorLevel() != 0.5f)
  {
    return "FinalColorWindow/FinalColorLevel";
  }
  // A render pass that changes the volume's shaders (dual depth peeling with translucent
  // geometry) or reads IDs back (hardware selection) needs VTK's own shaders.
  vtkInformation* keys = volume->GetPropertyKeys();
  if (keys && keys->Has(vtkOpenGLRenderPass::RenderPasses()) &&
    keys->Length(vtkOpenGLRenderPass::RenderPasses()) > 0)
  {
    vtkObjectBase* pass = keys->Get(
      vtkOpenGLRenderPass::RenderPasses(), keys->Length(vtkOpenGLRenderPass::RenderPasses()) - 1);
    return std::string("a render pass that changes the volume's shaders (") +
      (pass ? pass->GetClassName() : "vtkOpenGLRenderPass") + ")";
  }
  if (renderer->GetSelector())
  {
    return "hardware selection (picking)";
  }
#if VTK_VERSION_NUMBER >= VTK_VERSION_CHECK(9, 2, 0)
  if (mapper->GetVolumetricScatteringBlending() > 0.0f)
  {
    return "volumetric scattering";
  }
#endif
  return std::string();
}

//------------------------------------------------------------------------------
void vtkHybridVolumeCompatibility::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
}
