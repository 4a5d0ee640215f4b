//VTK::System::Dec
// hybridvr hole filling: resume the ray where the slab left it and integrate its remaining
// non-empty segments (texel 2i: start.xyz, count; texel 2i + 1: step.xyz, step length).
//HYBRID::Features
uniform sampler2D slabTex;
uniform samplerBuffer segmentTex;
flat in vec2 holeSegments;
//VTK::Output::Dec
//HYBRID::Integrate

void main()
{
  ivec2 pix = ivec2(gl_FragCoord.xy);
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
