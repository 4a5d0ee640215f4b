//VTK::System::Dec
// hybridvr slab pass: every ray advances up to N steps over its non-empty segments
// (CPU-determined, empty space already skipped, gaps between segments crossed for free) and
// stores its accumulated state.
//HYBRID::Features
uniform isampler2D indexTex;     // this tile's rays: first segment, segments, steps
uniform ivec2 tileOrigin;        // the tile's lower-left pixel in the viewport
uniform int slabSteps;           // N
uniform vec2 viewSize;
in vec2 texCoord;                // full-viewport quad: pixel centers
//VTK::Output::Dec
//HYBRID::Integrate

void main()
{
  ivec2 pix = ivec2(texCoord * viewSize);
  ivec4 ray = texelFetch(indexTex, pix - tileOrigin, 0);
  if (ray.y <= 0)
  {
    discard; // no ray: the cleared state stays
  }
  vec4 acc = vec4(0.0);
  vec4 comp = vec4(0.0);
  hybridIntegrateSegments(ray.x, ray.y, 0, slabSteps, acc, comp);
  gl_FragData[0] = acc;
}
