#include "vtkHybridLighting.h"

#include "vtkCamera.h"
#include "vtkLight.h"
#include "vtkLightCollection.h"
#include "vtkMatrix3x3.h"
#include "vtkMatrix4x4.h"
#include "vtkPiecewiseFunction.h"
#include "vtkRenderer.h"
#include "vtkVolumeProperty.h"

#include <algorithm>
#include <cmath>

//------------------------------------------------------------------------------
// Gradient opacity that can change the image: on, and not the constant 1 that
// vtkVolumeProperty creates as soon as anyone asks for the function.
bool vtkHybridLighting::HasGradientOpacity(vtkVolumeProperty* property)
{
  if (!property->HasGradientOpacity(0) || property->GetDisableGradientOpacity(0))
  {
    return false;
  }
  vtkPiecewiseFunction* go = property->GetGradientOpacity(0);
  const int n = go->GetSize();
  for (int i = 0; i < n; ++i)
  {
    double node[4];
    go->GetNodeValue(i, node);
    if (node[1] != 1.0)
    {
      return true;
    }
  }
  return false;
}

//------------------------------------------------------------------------------
void vtkHybridLighting::Compute(vtkRenderer* ren, vtkVolumeProperty* property,
  vtkMatrix4x4* indexToWorld, const double range[2], vtkHybridShadingParameters& sh)
{
  // A: index -> world (linear part); gradients transform with A^-T.
  vtkNew<vtkMatrix3x3> a, aInvT, view, tmp;
  for (int r = 0; r < 3; ++r)
  {
    for (int c = 0; c < 3; ++c)
    {
      a->SetElement(r, c, indexToWorld->GetElement(r, c));
    }
  }
  aInvT->DeepCopy(a);
  aInvT->Invert();
  aInvT->Transpose();
  vtkMatrix4x4* viewMatrix = ren->GetActiveCamera()->GetViewTransformMatrix();
  for (int r = 0; r < 3; ++r)
  {
    for (int c = 0; c < 3; ++c)
    {
      view->SetElement(r, c, viewMatrix->GetElement(r, c));
    }
  }
  auto columnMajor = [](vtkMatrix3x3* m, double scale, float out[9]) {
    for (int r = 0; r < 3; ++r)
    {
      for (int c = 0; c < 3; ++c)
      {
        out[3 * c + r] = static_cast<float>(scale * m->GetElement(r, c));
      }
    }
  };
  columnMajor(aInvT, range[1] - range[0], sh.GradientToWorld);
  vtkMatrix3x3::Multiply3x3(view, aInvT, tmp);
  columnMajor(tmp, 1.0, sh.GradientToView);
  vtkMatrix3x3::Multiply3x3(view, a, tmp);
  columnMajor(tmp, 1.0, sh.IndexToView);

  sh.Ambient = static_cast<float>(property->GetAmbient(0));
  sh.Diffuse = static_cast<float>(property->GetDiffuse(0));
  sh.Specular = static_cast<float>(property->GetSpecular(0));
  sh.SpecularPower = static_cast<float>(property->GetSpecularPower(0));
  sh.TwoSided = ren->GetTwoSidedLighting();
  sh.LightCount = 0;
  vtkLightCollection* lights = ren->GetLights();
  vtkCollectionSimpleIterator it;
  lights->InitTraversal(it);
  while (vtkLight* light = lights->GetNextLight(it))
  {
    if (!light->GetSwitch() || sh.LightCount >= 8)
    {
      continue;
    }
    double l[3];
    if (light->LightTypeIsHeadlight())
    {
      l[0] = 0.0;
      l[1] = 0.0;
      l[2] = 1.0;
    }
    else
    {
      double p[3], f[3], w[3];
      light->GetTransformedPosition(p);
      light->GetTransformedFocalPoint(f);
      for (int c = 0; c < 3; ++c)
      {
        w[c] = p[c] - f[c];
      }
      view->MultiplyPoint(w, l);
      const double len = std::sqrt(l[0] * l[0] + l[1] * l[1] + l[2] * l[2]);
      for (double& c : l)
      {
        c = len > 0.0 ? c / len : 0.0;
      }
    }
    const double intensity = light->GetIntensity();
    double dc[3], sc[3];
    light->GetDiffuseColor(dc);
    light->GetSpecularColor(sc);
    for (int c = 0; c < 3; ++c)
    {
      sh.LightDirection[3 * sh.LightCount + c] = static_cast<float>(l[c]);
      sh.LightDiffuse[3 * sh.LightCount + c] = static_cast<float>(dc[c] * intensity);
      sh.LightSpecular[3 * sh.LightCount + c] = static_cast<float>(sc[c] * intensity);
    }
    ++sh.LightCount;
  }

  if (HasGradientOpacity(property))
  {
    vtkPiecewiseFunction* go = property->GetGradientOpacity(0);
    double r[2];
    go->GetRange(r);
    if (!(r[1] > r[0]))
    {
      r[1] = r[0] + 1.0;
    }
    const int n = 1024;
    sh.GradientTable.resize(n);
    for (int i = 0; i < n; ++i)
    {
      const double v = go->GetValue(r[0] + (r[1] - r[0]) * i / (n - 1));
      sh.GradientTable[i] = static_cast<float>(std::isfinite(v) ? std::min(std::max(v, 0.0), 1.0) : 0.0);
    }
    sh.GradientTableMap[0] = static_cast<float>((n - 1) / (r[1] - r[0]));
    sh.GradientTableMap[1] = static_cast<float>(-r[0] * (n - 1) / (r[1] - r[0]));
  }
}
