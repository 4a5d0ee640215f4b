//VTK::System::Dec
// hybridvr slab pass: every ray advances up to N steps over the non-empty spans of its packet
// (CPU-determined, empty space already skipped, gaps between spans crossed for free) and stores
// its accumulated state.
//HYBRID::Features
uniform int slabSteps;           // N
in vec2 texCoord;                // full-viewport quad: pixel centers
//VTK::Output::Dec
//HYBRID::Integrate
//HYBRID::Ray

void main()
{
  ivec2 pix = ivec2(texCoord * viewSize);
  HybridRay ray;
  if (!hybridRay(pix, ray))
  {
    discard; // no ray: the cleared state stays
  }
  vec4 acc = vec4(0.0);
  vec4 comp = vec4(0.0);
  hybridIntegrateRay(ray, 0, slabSteps, acc, comp);
#ifdef HYBRID_DIRECT
  // The whole ray in this pass (no hole can follow): premultiplied color and opacity, blended
  // over the window's framebuffer at once (no state texture, no composite pass).
  if (acc.w <= 0.0)
  {
    discard;
  }
  gl_FragData[0] = vec4(acc.rgb, hybridAlpha(acc.w));
#else
  gl_FragData[0] = acc;
#endif
}
