// hybridvr: the one integration code of the slab and hole-filling passes.
// Inserted at //HYBRID::Integrate after the feature #defines (//HYBRID::Features).
// Positions are in volume index space (voxel centers at integers); a sample at q reads the
// texture at (q + 0.5) / volumeDims. The transfer-function table holds rgb and the extinction
// sigma per world unit; a step of world length ds has optical depth sigma * ds. With
// HYBRID_PREINTEGRATED a step reads the scalar at both of its ends and the pre-integrated
// table gives the extinction and color averaged over the scalars in between.

uniform sampler3D volumeTex;
uniform sampler2D tableTex;
uniform vec3 volumeDims;
uniform vec2 volumeMap;  // fetched value -> normalized scalar: v * volumeMap.x + volumeMap.y
uniform vec3 volumeCoord[2]; // index space -> texture coordinates: q * [0] + [1]
uniform vec4 tableCoord; // normalized scalar -> table texture coordinate (see hybridTable)
uniform vec2 fetchToTable; // fetched value -> table texture coordinate: volumeMap, then tableCoord
uniform vec2 tableMap;   // texel coordinate u = s * tableMap.x + tableMap.y
uniform float tableSize;
uniform float terminationDepth;
uniform float kahanOne;  // 1.0 (see the compensated sums below)
#ifdef HYBRID_CROPPING
uniform vec3 cropLo;       // cropping planes in index space (the lower and upper of each axis)
uniform vec3 cropHi;
uniform int cropRegions;   // kept regions, bit x + 3y + 9z as vtkVolumeMapper numbers them
#endif
#ifdef HYBRID_PREINTEGRATED
uniform sampler2D preintTex; // (color, sigma) averaged over the scalars from u_front to u_back
uniform float preintScale;   // pre-integration grid coordinate per table texel
uniform float preintSize;
#endif
//HYBRID::IntegrateDec

// The texture's value at index-space point q: (q + 0.5) / volumeDims, as one multiply-add
// (volumeCoord = (1 / dims, 0.5 / dims)).
float hybridFetch(vec3 q)
{
  return texture(volumeTex, q * volumeCoord[0] + volumeCoord[1]).r;
}

float hybridScalar(vec3 q)
{
  return hybridFetch(q) * volumeMap.x + volumeMap.y;
}

float hybridTexel(float s)
{
  return clamp(s * tableMap.x + tableMap.y, 0.0, tableSize - 1.0);
}

vec4 hybridTable(float s)
{
  // (clamp(u, 0, size - 1) + 0.5) / size with u = s * tableMap.x + tableMap.y, folded:
  // tableCoord = (tableMap.x / size, (tableMap.y + 0.5) / size, 0.5 / size, 1 - 0.5 / size).
  // The table is read with GL_NEAREST: entry floor(u + 0.5), as the CPU's SigmaAt.
  float c = clamp(s * tableCoord.x + tableCoord.y, tableCoord.z, tableCoord.w);
  return texture(tableTex, vec2(c, 0.5));
}

#ifdef HYBRID_PREINTEGRATED
// The step from scalar sFront to sBack: (color, sigma averaged over the scalars in between).
// (One fetch, no branch: the table's diagonal holds the point values, so short steps are
// covered too.)
vec4 hybridPreintegrated(float sFront, float sBack)
{
  vec2 u = vec2(hybridTexel(sFront), hybridTexel(sBack));
  return texture(preintTex, (u * preintScale + vec2(0.5)) / preintSize);
}
#endif

#ifdef HYBRID_CROPPING
// Whether index-space point q lies in a kept cropping region.
bool hybridCropped(vec3 q)
{
  ivec3 r = ivec3(step(cropLo, q)) + ivec3(greaterThan(q, cropHi));
  return ((cropRegions >> (r.x + 3 * r.y + 9 * r.z)) & 1) != 0;
}
#endif

// 1 - exp(-x) without cancellation for small x.
float hybridAlpha(float x)
{
  return x < 1.0e-3 ? x * (1.0 - 0.5 * x * (1.0 - x * (1.0 / 3.0))) : 1.0 - exp(-x);
}

//HYBRID::IntegrateImpl

#if defined(HYBRID_COMPOSITE)
// Composite one step of transfer-function value tf (rgb, sigma) at q. Returns true when the ray
// is saturated and nothing further can change it.
bool hybridComposite(vec4 tf, vec3 q, vec3 dq, float ds, inout vec4 acc, inout vec4 comp)
{
  // A transparent step changes nothing. Only where it would cost a gradient (6 fetches) or move
  // a compensated sum is it skipped by a branch: elsewhere the branch costs more than the step
  // (llvmpipe: 3-5 % of a frame at 2 voxels).
#if defined(HYBRID_GRADIENT) || defined(HYBRID_COMPENSATED)
  if (tf.a > 0.0)
#endif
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
#ifdef HYBRID_COMPENSATED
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
#else
    // Rays of at most a few thousand steps: plain sums, the transmittance T = exp(-tau) carried
    // along in comp.x (set by hybridIntegrate), one exponential a step.
    float alpha = hybridAlpha(x);
    acc.rgb += comp.x * alpha * color;
    comp.x *= 1.0 - alpha;
    acc.w += x;
#endif
    if (acc.w >= terminationDepth)
    {
      return true;
    }
  }
  return false;
}
#endif

// The segment's first sample and step in texture coordinates (set by hybridIntegrate): the
// fetches step there, not through index-space positions mapped per sample (on llvmpipe that
// mapping cost a fifth of a frame). Index-space positions are formed only where cropping or a
// gradient needs them.
vec3 hybridTexStart;
vec3 hybridTexStep;

// Step k of a segment from q0 (step dq, world length ds). `front` carries the scalar at the
// step's front from one step to the next (pre-integration). Returns true when saturated.
bool hybridStep(int k, vec3 q0, vec3 dq, float ds, inout float front, inout vec4 acc,
  inout vec4 comp)
{
#if defined(HYBRID_COMPOSITE) && defined(HYBRID_PREINTEGRATED)
  vec3 q = q0 + float(k + 1) * dq;
  float s = texture(volumeTex, hybridTexStart + float(k + 1) * hybridTexStep).r * volumeMap.x +
    volumeMap.y;
  vec4 tf = hybridPreintegrated(front, s);
  front = s;
#ifdef HYBRID_CROPPING
  if (!hybridCropped(q))
  {
    return false;
  }
#endif
  return hybridComposite(tf, q, dq, ds, acc, comp);
#else
  vec3 q = q0 + float(k) * dq;
#ifdef HYBRID_CROPPING
  if (!hybridCropped(q))
  {
    return false;
  }
#endif
  float v = texture(volumeTex, hybridTexStart + float(k) * hybridTexStep).r;
#if defined(HYBRID_COMPOSITE)
  // The table's coordinate straight from the fetched value (one multiply-add; the texture's
  // clamp-to-edge wrap does the clamp of hybridTable, whose entry the nearest fetch rounds to).
  vec4 tf = texture(tableTex, vec2(v * fetchToTable.x + fetchToTable.y, 0.5));
  return hybridComposite(tf, q, dq, ds, acc, comp);
#else
  float s = v * volumeMap.x + volumeMap.y;
#if defined(HYBRID_MIP)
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
    float y = hybridAlpha(hybridTable(s).a * ds) * s - comp.x;
    float t = acc.x + y;
    comp.x = (t - acc.x * kahanOne) - y;
    acc.x = t;
    acc.y += 1.0;
  }
#endif
  return false;
#endif
#endif
}

// Integrate n steps q0 + k * dq (world step ds) into acc; comp carries Kahan compensations.
// Returns true when the ray is saturated. When some ray of the pass has more steps than one
// shader invocation may loop over (Mesa's llvmpipe ends an invocation's loops after 65535
// iterations in all), the program is composed with HYBRID_UNROLL: steps in unrolled blocks.
bool hybridIntegrate(vec3 q0, vec3 dq, float ds, int n, inout vec4 acc, inout vec4 comp)
{
  float front = 0.0;
#if defined(HYBRID_COMPOSITE) && defined(HYBRID_PREINTEGRATED)
  front = hybridScalar(q0);
#endif
#if defined(HYBRID_COMPOSITE) && !defined(HYBRID_COMPENSATED)
  comp.x = exp(-acc.w); // the transmittance so far
#endif
  hybridTexStart = q0 * volumeCoord[0] + volumeCoord[1];
  hybridTexStep = dq * volumeCoord[0];
  int k = 0;
#ifdef HYBRID_UNROLL
  for (; k + HYBRID_UNROLL <= n; k += HYBRID_UNROLL)
  {
//HYBRID::Unrolled
  }
#endif
  for (; k < n; ++k)
  {
    if (hybridStep(k, q0, dq, ds, front, acc, comp))
    {
      return true;
    }
  }
  return false;
}
