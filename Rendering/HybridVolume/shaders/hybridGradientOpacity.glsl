// hybridvr: gradient opacity (inserted only when the property has it). VTK multiplies the
// scalar opacity a (per unit distance) by go(|grad s|); the extinction follows from a * go.
float hybridGradientOpacity(float sigma, vec3 g)
{
  float magnitude = length(gradientToWorld * g);
  float u = clamp(magnitude * gradientTableMap.x + gradientTableMap.y, 0.0, gradientTableSize - 1.0);
  float go = texture(gradientTableTex, vec2((u + 0.5) / gradientTableSize, 0.5)).r;
  float a = hybridAlpha(sigma * unitDistance) * go;
  return a >= 1.0 ? sigma : -log(1.0 - a) / unitDistance;
}
