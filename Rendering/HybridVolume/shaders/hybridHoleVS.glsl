//VTK::System::Dec
// hybridvr hole filling: one point per hole ray, at its pixel.
in vec2 holePixel;  // pixel x, pixel y
uniform vec2 viewSize;
void main()
{
  gl_Position = vec4((holePixel + vec2(0.5)) / viewSize * 2.0 - vec2(1.0), 0.0, 1.0);
}
