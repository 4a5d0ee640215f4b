// hybridvr: the one integration function of the slab and hole-filling passes.
// Inserted at //HYBRID::Integrate after the feature #defines (//HYBRID::Features).
// Positions are in volume index space (voxel centers at integers); a sample at q reads the
// texture at (q + 0.5) / volumeDims. The transfer-function table holds rgb and the extinction
// sigma per world unit; a step of world length ds has optical depth sigma * ds.

uniform sampler3D volumeTex;
uniform sampler2D tableTex;
uniform vec3 volumeDims;
uniform vec2 tableMap;   // texel coordinate u = s * tableMap.x + tableMap.y
uniform float tableSize;
uniform float terminationDepth;
uniform float kahanOne;  // 1.0 (see the compensated sums below)
//HYBRID::IntegrateDec

float hybridScalar(vec3 q)
{
  return texture(volumeTex, (q + vec3(0.5)) / volumeDims).r;
}

vec4 hybridTable(float s)
{
  float u = clamp(s * tableMap.x + tableMap.y, 0.0, tableSize - 1.0);
  return texture(tableTex, vec2((u + 0.5) / tableSize, 0.5));
}

// 1 - exp(-x) without cancellation for small x.
float hybridAlpha(float x)
{
  return x < 1.0e-3 ? x * (1.0 - 0.5 * x * (1.0 - x / 3.0)) : 1.0 - exp(-x);
}

//HYBRID::IntegrateImpl

// One sample at q. Returns true when the ray is saturated (composite) and nothing further can
// change it.
bool hybridSample(vec3 q, vec3 dq, float ds, inout vec4 acc, inout vec4 comp)
{
  float s = hybridScalar(q);
#if defined(HYBRID_COMPOSITE)
  vec4 tf = hybridTable(s);
  if (tf.a > 0.0)
  {
#ifdef HYBRID_GRADIENT
    vec3 g = hybridGradient(q);
#endif
#ifdef HYBRID_GRADIENT_OPACITY
    float x = hybridGradientOpacity(tf.a, g) * ds;
#else
    float x = tf.a * ds;
#endif
    vec3 color = tf.rgb;
#ifdef HYBRID_SHADING
    color = hybridShade(g, dq, color);
#endif
    // Front to back: C += T * alpha * c, tau += sigma ds (compensated sums: a million tiny
    // steps must not round away).
    // (kahanOne is 1.0 from a uniform: it keeps the compiler from simplifying (t - acc) - y to 0,
    // which GLSL allows for expressions not marked precise.)
    vec3 y = exp(-acc.w) * hybridAlpha(x) * color - comp.rgb;
    vec3 t = acc.rgb + y;
    comp.rgb = (t - acc.rgb * kahanOne) - y;
    acc.rgb = t;
    float yw = x - comp.w;
    float tw = acc.w + yw;
    comp.w = (tw - acc.w * kahanOne) - yw;
    acc.w = tw;
    if (acc.w >= terminationDepth)
    {
      return true;
    }
  }
#elif defined(HYBRID_MIP)
  acc.x = acc.y > 0.0 ? max(acc.x, s) : s;
  acc.y += 1.0;
#elif defined(HYBRID_MINIP)
  acc.x = acc.y > 0.0 ? min(acc.x, s) : s;
  acc.y += 1.0;
#elif defined(HYBRID_AVERAGE) || defined(HYBRID_ADDITIVE)
#ifdef HYBRID_AVERAGE
  float value = s * averageMap.x + averageMap.y;
  if (value >= averageRange.x && value <= averageRange.y)
#endif
  {
    float v = hybridAlpha(hybridTable(s).a * ds) * s - comp.x;
    float t = acc.x + v;
    comp.x = (t - acc.x * kahanOne) - v;
    acc.x = t;
    acc.y += 1.0;
  }
#endif
  return false;
}

// Integrate n samples q0 + k * dq (world step ds) into acc; comp carries Kahan compensations.
// Returns true when the ray is saturated. When some ray of the pass has more samples than one
// shader invocation may loop over (Mesa's llvmpipe ends an invocation's loops after 65535
// iterations in all), the program is composed with HYBRID_UNROLL: samples in unrolled blocks.
bool hybridIntegrate(vec3 q0, vec3 dq, float ds, int n, inout vec4 acc, inout vec4 comp)
{
  int k = 0;
#ifdef HYBRID_UNROLL
  for (; k + HYBRID_UNROLL <= n; k += HYBRID_UNROLL)
  {
//HYBRID::Unrolled
  }
#endif
  for (; k < n; ++k)
  {
    if (hybridSample(q0 + float(k) * dq, dq, ds, acc, comp))
    {
      return true;
    }
  }
  return false;
}
