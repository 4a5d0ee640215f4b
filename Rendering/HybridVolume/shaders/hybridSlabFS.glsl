//VTK::System::Dec
// hybridvr slab pass: every ray advances up to N samples from its entry point (CPU-determined,
// empty space already skipped) and stores its accumulated state.
//HYBRID::Features
uniform sampler2D entryTex;      // this tile's rays: xyz first sample (index space), w samples
uniform sampler2D directionTex;  // xyz: index-space step, w: world step length
uniform ivec2 tileOrigin;        // the tile's lower-left pixel in the viewport
uniform vec2 viewSize;
in vec2 texCoord;                // full-viewport quad: pixel centers
//VTK::Output::Dec
//HYBRID::Integrate

void main()
{
  ivec2 pix = ivec2(texCoord * viewSize) - tileOrigin;
  vec4 entry = texelFetch(entryTex, pix, 0);
  vec4 dir = texelFetch(directionTex, pix, 0);
  vec4 acc = vec4(0.0);
  vec4 comp = vec4(0.0);
  hybridIntegrate(entry.xyz, dir.xyz, dir.w, int(entry.w), acc, comp);
  gl_FragData[0] = acc;
}
