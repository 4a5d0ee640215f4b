//VTK::System::Dec
// hybridvr composite: the rays' final state, as premultiplied RGBA over what is drawn already.
//HYBRID::Features
uniform sampler2D slabTex;
uniform vec2 raySize;            // the ray grid (the viewport, or coarser: see HYBRID_UPSAMPLE)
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
  return x < 1.0e-3 ? x * (1.0 - 0.5 * x * (1.0 - x * (1.0 / 3.0))) : 1.0 - exp(-x);
}

// One ray's premultiplied colour and opacity (zero where no ray was cast).
vec4 hybridRayColor(ivec2 pix)
{
  vec4 state = texelFetch(slabTex, pix, 0);
#if defined(HYBRID_RESOLVED)
  return state; // the slab wrote the final colour (a one-pass frame)
#elif defined(HYBRID_COMPOSITE)
#ifdef HYBRID_HOLES
  state += texelFetch(holeTex, pix, 0);
#endif
  return state.w > 0.0 ? vec4(state.rgb, hybridAlphaOf(state.w)) : vec4(0.0);
#else
#ifdef HYBRID_HOLES
  vec4 hole = texelFetch(holeTex, pix, 0);
  if (hole.z > 0.5)
  {
    state = hole;
  }
#endif
  if (state.y <= 0.0)
  {
    return vec4(0.0);
  }
#if defined(HYBRID_MIP) || defined(HYBRID_MINIP)
  float u = clamp(state.x * tableMap.x + tableMap.y, 0.0, tableSize - 1.0);
  vec4 tf = texture(tableTex, vec2((u + 0.5) / tableSize, 0.5));
  float a = hybridAlphaOf(tf.a * unitDistance);
  return vec4(tf.rgb * a, a);
#elif defined(HYBRID_AVERAGE)
  return vec4(vec3(clamp(state.x / state.y, 0.0, 1.0)), 1.0);
#else
  return vec4(vec3(clamp(state.x, 0.0, 1.0)), 1.0);
#endif
#endif
}

// The colour of ray pixel pix as the image shows it: the ray's own, or with HYBRID_FILTER the
// 3x3 neighbourhood's colours (each a ray's image) weighted by the tensor product of
// (w, 1 - 2w, w); rows and columns beyond the ray grid repeat its edge, as a clamped texture.
vec4 hybridPixelColor(ivec2 pix)
{
#ifdef HYBRID_FILTER
  ivec2 last = ivec2(raySize) - 1;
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
  return color;
#else
  return hybridRayColor(pix);
#endif
}

void main()
{
#if defined(HYBRID_UPSAMPLE) && defined(HYBRID_RESOLVED) && !defined(HYBRID_FILTER)
  // The same bilinear interpolation as below, of colours already final: one linear-filtered
  // fetch (the state texture clamps to its edge; texel centres are the rays).
  vec4 color = texture(slabTex, texCoord);
#elif defined(HYBRID_UPSAMPLE)
  // Rays cast on a coarser grid than the pixels (ImageSampleDistance): the pixel centre's
  // bilinear interpolation of the four ray colours around it (premultiplied, so a ray that
  // missed the volume counts as transparent black); beyond the grid its edge repeats.
  vec2 r = texCoord * raySize - vec2(0.5);
  vec2 r0 = floor(r);
  vec2 t = r - r0;
  ivec2 p0 = ivec2(r0);
  ivec2 last = ivec2(raySize) - 1;
  vec4 c00 = hybridPixelColor(clamp(p0, ivec2(0), last));
  vec4 c10 = hybridPixelColor(clamp(p0 + ivec2(1, 0), ivec2(0), last));
  vec4 c01 = hybridPixelColor(clamp(p0 + ivec2(0, 1), ivec2(0), last));
  vec4 c11 = hybridPixelColor(clamp(p0 + ivec2(1, 1), ivec2(0), last));
  vec4 color = mix(mix(c00, c10, t.x), mix(c01, c11, t.x), t.y);
#else
  vec4 color = hybridPixelColor(ivec2(texCoord * raySize));
#endif
  if (color.a <= 0.0)
  {
    discard;
  }
  gl_FragData[0] = color;
}
