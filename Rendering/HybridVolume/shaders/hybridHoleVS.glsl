//VTK::System::Dec
// hybridvr hole filling: one point per hole ray, at its pixel.
in vec4 holeVertex;  // pixel x, pixel y, first segment, number of segments
uniform vec2 viewSize;
flat out vec2 holeSegments;
void main()
{
  gl_Position = vec4((holeVertex.xy + vec2(0.5)) / viewSize * 2.0 - vec2(1.0), 0.0, 1.0);
  holeSegments = holeVertex.zw;
}
