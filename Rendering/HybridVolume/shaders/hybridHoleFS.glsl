//VTK::System::Dec
// hybridvr hole filling: resume the ray where the slab left it and integrate its remaining
// non-empty segments (texel 2i: start.xyz, count; texel 2i + 1: step.xyz, step length).
//HYBRID::Features
uniform sampler2D slabTex;
uniform samplerBuffer segmentTex;
#ifdef HYBRID_HOLE_PIXELS
// Pixel mode: a viewport quad; each pixel reads (first segment, count) from holeIndexTex.
uniform sampler2D holeIndexTex;
uniform vec2 viewSize;
in vec2 texCoord;
#else
// Point mode (the seed paper's): one GL_POINT per hole ray.
flat in vec2 holeSegments;
#endif
//VTK::Output::Dec
//HYBRID::Integrate

void main()
{
#ifdef HYBRID_HOLE_PIXELS
  ivec2 pix = ivec2(texCoord * viewSize);
  vec2 holeSegments = texelFetch(holeIndexTex, pix, 0).xy;
  if (holeSegments.y <= 0.0)
  {
    discard;
  }
#else
  ivec2 pix = ivec2(gl_FragCoord.xy);
#endif
  vec4 slab = texelFetch(slabTex, pix, 0);
#ifdef HYBRID_COMPOSITE
  // The GPU confirms the CPU's prediction: a saturated ray stops here.
  if (slab.w >= terminationDepth)
  {
    discard;
  }
  vec4 acc = vec4(0.0, 0.0, 0.0, slab.w);
#else
  vec4 acc = slab;
#endif
  vec4 comp = vec4(0.0);
  int first = int(holeSegments.x);
  int count = int(holeSegments.y);
  for (int i = 0; i < count; ++i)
  {
    vec4 start = texelFetch(segmentTex, 2 * (first + i));
    vec4 step = texelFetch(segmentTex, 2 * (first + i) + 1);
    if (hybridIntegrate(start.xyz, step.xyz, step.w, int(start.w), acc, comp))
    {
      break;
    }
  }
#ifdef HYBRID_COMPOSITE
  gl_FragData[0] = vec4(acc.rgb, acc.w - slab.w); // added to the slab's state when compositing
#else
  gl_FragData[0] = vec4(acc.xy, 1.0, 0.0);        // z = 1: this pixel has a hole state
#endif
}
