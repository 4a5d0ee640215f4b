//VTK::System::Dec
// hybridvr hole filling: resume a ray where the slab pass left it (after N steps) and integrate
// its remaining steps, over the same spans.
//HYBRID::Features
uniform sampler2D slabTex;
uniform int slabSteps;
#ifdef HYBRID_HOLE_PIXELS
in vec2 texCoord;                // pixel mode: a viewport quad over the tile
#endif
//VTK::Output::Dec
//HYBRID::Integrate
//HYBRID::Ray

void main()
{
  // Pixel mode: a viewport quad over the tile; point mode (the seed paper's): one GL_POINT at
  // each hole ray's pixel. Either way the fragment's pixel names the ray.
#ifdef HYBRID_HOLE_PIXELS
  ivec2 pix = ivec2(texCoord * viewSize);
#else
  ivec2 pix = ivec2(gl_FragCoord.xy);
#endif
  HybridRay ray;
  if (!hybridRay(pix, ray) || ray.packet.z <= slabSteps)
  {
    discard; // no ray, or the slab pass took every step of its packet's rays
  }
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
  hybridIntegrateRay(ray, slabSteps, 2147483647, acc, comp);
#ifdef HYBRID_COMPOSITE
  gl_FragData[0] = vec4(acc.rgb, acc.w - slab.w); // added to the slab's state when compositing
#else
  gl_FragData[0] = vec4(acc.xy, 1.0, 0.0);        // z = 1: this pixel has a hole state
#endif
}
