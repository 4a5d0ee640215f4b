//VTK::System::Dec
// hybridvr composite: the rays' final state, as premultiplied RGBA over what is drawn already.
//HYBRID::Features
uniform sampler2D slabTex;
uniform vec2 viewSize;
in vec2 texCoord;                // full-viewport quad: pixel centers
#ifdef HYBRID_HOLES
uniform sampler2D holeTex;
#endif
#if !defined(HYBRID_COMPOSITE)
uniform sampler2D tableTex;
uniform vec2 tableMap;
uniform float tableSize;
uniform float unitDistance;
#endif
//VTK::Output::Dec

float hybridAlphaOf(float x)
{
  return x < 1.0e-3 ? x * (1.0 - 0.5 * x * (1.0 - x / 3.0)) : 1.0 - exp(-x);
}

void main()
{
  ivec2 pix = ivec2(texCoord * viewSize);
  vec4 state = texelFetch(slabTex, pix, 0);
#ifdef HYBRID_HOLES
  vec4 hole = texelFetch(holeTex, pix, 0);
#endif
#if defined(HYBRID_COMPOSITE)
#ifdef HYBRID_HOLES
  state += hole;
#endif
  if (state.w <= 0.0)
  {
    discard;
  }
  gl_FragData[0] = vec4(state.rgb, hybridAlphaOf(state.w));
#else
#ifdef HYBRID_HOLES
  if (hole.z > 0.5)
  {
    state = hole;
  }
#endif
  if (state.y <= 0.0)
  {
    discard;
  }
#if defined(HYBRID_MIP) || defined(HYBRID_MINIP)
  float u = clamp(state.x * tableMap.x + tableMap.y, 0.0, tableSize - 1.0);
  vec4 tf = texture(tableTex, vec2((u + 0.5) / tableSize, 0.5));
  float a = hybridAlphaOf(tf.a * unitDistance);
  gl_FragData[0] = vec4(tf.rgb * a, a);
#elif defined(HYBRID_AVERAGE)
  float v = clamp(state.x / state.y, 0.0, 1.0);
  gl_FragData[0] = vec4(vec3(v), 1.0);
#else
  float v = clamp(state.x, 0.0, 1.0);
  gl_FragData[0] = vec4(vec3(v), 1.0);
#endif
#endif
}
