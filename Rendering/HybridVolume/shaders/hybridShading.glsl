// hybridvr: Blinn-Phong shading with the renderer's lights (inserted only when shading is on).
// Normals are the negated gradient in view space; a zero gradient gives a zero normal, so only
// the ambient term remains (never a NaN).
vec3 hybridShade(vec3 g, vec3 dq, vec3 color)
{
  vec3 n = gradientToView * g;
  float len = length(n);
  n = len > 1.0e-20 ? -n / len : vec3(0.0);
  vec3 v = -normalize(indexToView * dq);
  vec3 diffuse = vec3(0.0);
  vec3 specular = vec3(0.0);
  for (int i = 0; i < lightCount; ++i)
  {
    vec3 l = lightDirection[i];
    float nDotL = dot(n, l);
    if (nDotL < 0.0 && twoSidedLighting != 0)
    {
      nDotL = -nDotL;
    }
    if (nDotL > 0.0)
    {
      diffuse += nDotL * lightDiffuse[i];
      float nDotH = dot(n, normalize(l + v));
      if (nDotH < 0.0 && twoSidedLighting != 0)
      {
        nDotH = -nDotH;
      }
      if (nDotH > 0.0)
      {
        specular += pow(nDotH, specularPower) * lightSpecular[i];
      }
    }
  }
  return clamp(ambient * lightAmbient * color + diffuse * color * diffuseCoefficient +
      specular * specularCoefficient, 0.0, 1.0);
}
