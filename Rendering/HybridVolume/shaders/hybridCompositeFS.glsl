//VTK::System::Dec
// hybridvr composite: the rays' final state, as premultiplied RGBA over what is drawn already.
//HYBRID::Features
uniform sampler2D slabTex;
uniform vec2 viewSize;
in vec2 texCoord;                // full-viewport quad: pixel centers
#ifdef HYBRID_HOLES
uniform sampler2D holeTex;
#endif
#ifdef HYBRID_FILTER
uniform float filterWeight;      // reconstruction filter: separable (w, 1 - 2w, w)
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

#if defined(HYBRID_COMPOSITE)
// One ray's premultiplied colour and opacity (slab and hole state added).
vec4 hybridRayColor(ivec2 pix)
{
  vec4 state = texelFetch(slabTex, pix, 0);
#ifdef HYBRID_HOLES
  state += texelFetch(holeTex, pix, 0);
#endif
  return state.w > 0.0 ? vec4(state.rgb, hybridAlphaOf(state.w)) : vec4(0.0);
}
#endif

void main()
{
  ivec2 pix = ivec2(texCoord * viewSize);
#if defined(HYBRID_COMPOSITE)
#ifdef HYBRID_FILTER
  // The 3x3 neighbourhood's colours (each a ray's image) weighted by the tensor product of
  // (w, 1 - 2w, w); rows and columns beyond the viewport repeat its edge, as a clamped texture.
  ivec2 last = ivec2(viewSize) - 1;
  vec3 w1 = vec3(filterWeight, 1.0 - 2.0 * filterWeight, filterWeight);
  vec4 color = vec4(0.0);
  for (int dy = -1; dy <= 1; ++dy)
  {
    vec4 row = vec4(0.0);
    for (int dx = -1; dx <= 1; ++dx)
    {
      row += w1[dx + 1] * hybridRayColor(clamp(pix + ivec2(dx, dy), ivec2(0), last));
    }
    color += w1[dy + 1] * row;
  }
#else
  vec4 color = hybridRayColor(pix);
#endif
  if (color.a <= 0.0)
  {
    discard;
  }
  gl_FragData[0] = color;
#else
  vec4 state = texelFetch(slabTex, pix, 0);
#ifdef HYBRID_HOLES
  vec4 hole = texelFetch(holeTex, pix, 0);
#endif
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
