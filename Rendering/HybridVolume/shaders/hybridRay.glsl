// hybridvr: each pixel's ray, built on the GPU exactly as vtkHybridRayGenerator::PixelRange and
// PixelSegments build it on the CPU: from the near to the far plane (lambda 0 to 1), clipped to
// the volume box, the clipping planes and the opaque geometry's depth, over the non-empty spans
// the CPU found for the pixel's packet. Inserted at //HYBRID::Ray.
uniform mat4 ndcToIndex;          // NDC -> volume index space (the camera and the volume's matrix)
uniform mat3 indexToWorld;        // linear part: world lengths of index-space vectors
uniform vec2 viewSize;
uniform float sampleDistance;     // world units
uniform vec3 boxMin;              // the volume's box in index space (a sliver wider: see the mapper)
uniform vec3 boxMax;
uniform sampler2D packetTex;      // per packet of the tile: first span, spans, step bound, and
                                  // the packet's reference lambda (in units of 2^-24), whole
                                  // numbers below 2^24 stored as floats
uniform samplerBuffer spanTex;    // (lambda0, lambda1) a span, minus the reference
uniform int packetShift;        // log2 of the packet edge in pixels (a shift: llvmpipe divides
                                  // integers one lane at a time)
uniform ivec2 tileOrigin;         // the tile's lower-left pixel in the viewport
#ifdef HYBRID_PLANES
uniform vec4 clipPlanes[HYBRID_PLANES]; // in index space: n.q + d >= 0 is kept
#endif
#ifdef HYBRID_DEPTH
uniform sampler2D depthTex;       // window depth of the viewport's opaque geometry
#endif
#ifdef HYBRID_TRIM
uniform sampler3D occupancyTex;   // per macro cell: 1 non-empty, 0 empty (the exact grid)
uniform vec3 gridDims;           // macro cells per axis
uniform float blockSize;          // macro-cell edge in voxels
#endif

struct HybridRay
{
  vec3 qn;      // index-space point at the packet's reference lambda
  vec3 dq;      // index-space change per unit of lambda
  float far;    // world length of the near-far segment
  float lo;     // the clipped lambda range, from the reference
  float hi;
  float offset; // first sample within the first step (fraction of a step)
  ivec4 packet;
};

#ifdef HYBRID_JITTER
// The fixed per-pixel offset of vtkHybridRayGenerator (the same integer hash).
float hybridPixelHash(ivec2 p)
{
  uint h = (uint(p.x) * 0x8da6b343u) ^ (uint(p.y) * 0xd8163841u);
  h ^= h >> 15u;
  h *= 0x2c1b3c6du;
  h ^= h >> 12u;
  h *= 0x297a2d39u;
  h ^= h >> 15u;
  return float(h >> 8u) * (1.0 / 16777216.0);
}
#endif

bool hybridRay(ivec2 pix, out HybridRay r)
{
  r.packet = ivec4(texelFetch(packetTex, (pix - tileOrigin) >> packetShift, 0));
  if (r.packet.y <= 0)
  {
    return false;
  }
  vec2 ndc = 2.0 * (vec2(pix) + vec2(0.5)) / viewSize - vec2(1.0);
  vec4 hn = ndcToIndex * vec4(ndc, -1.0, 1.0);
  vec4 hf = ndcToIndex * vec4(ndc, 1.0, 1.0);
  vec3 qn = hn.xyz * (1.0 / hn.w); // one division each, not three
  r.dq = hf.xyz * (1.0 / hf.w) - qn;
  r.far = length(indexToWorld * r.dq);
  // Lambda is measured from the packet's reference (near the volume), so that lengths come out
  // exact even when the volume is a small part of the near-far range.
  float reference = float(r.packet.w) * (1.0 / 16777216.0);
  r.qn = qn + reference * r.dq;
  // The box, as slabs (a zero direction component becomes a tiny one: no 0 * inf).
  vec3 inv = 1.0 / mix(r.dq, vec3(1.0e-30), equal(r.dq, vec3(0.0)));
  vec3 t0 = (boxMin - r.qn) * inv;
  vec3 t1 = (boxMax - r.qn) * inv;
  vec3 tNear = min(t0, t1);
  vec3 tFar = max(t0, t1);
  r.lo = max(max(max(tNear.x, tNear.y), tNear.z), -reference);
  r.hi = min(min(min(tFar.x, tFar.y), tFar.z), 1.0 - reference);
#ifdef HYBRID_PLANES
  for (int i = 0; i < HYBRID_PLANES; ++i)
  {
    float s0 = dot(clipPlanes[i].xyz, r.qn) + clipPlanes[i].w;
    float ds = dot(clipPlanes[i].xyz, r.dq);
    if (ds == 0.0)
    {
      if (s0 < 0.0)
      {
        return false;
      }
    }
    else if (ds > 0.0)
    {
      r.lo = max(r.lo, -s0 / ds);
    }
    else
    {
      r.hi = min(r.hi, -s0 / ds);
    }
  }
#endif
#ifdef HYBRID_DEPTH
  float z = texelFetch(depthTex, pix, 0).r;
  if (z < 1.0)
  {
    vec4 h = ndcToIndex * vec4(ndc, 2.0 * z - 1.0, 1.0);
    r.hi = min(r.hi, dot(h.xyz / h.w - r.qn, r.dq) / dot(r.dq, r.dq));
  }
#endif
#if defined(HYBRID_COMPOSITE) && defined(HYBRID_PREINTEGRATED)
  r.offset = 0.0;
#elif defined(HYBRID_JITTER)
  r.offset = hybridPixelHash(pix);
#else
  r.offset = 0.5;
#endif
  return r.hi > r.lo;
}

#ifdef HYBRID_TRIM
// The packet's spans come from a grid dilated by one block: walk this ray's own macro cells
// from lambda a toward b (either way) for at most 3 cells and return where the first non-empty
// one begins (b when they are all empty up to it), as vtkHybridMacroCellGrid::SkipEmpty does.
float hybridSkipEmpty(HybridRay r, float a, float b)
{
  float span = abs(b - a);
  float dir = b >= a ? 1.0 : -1.0;
  vec3 d = r.dq * dir / blockSize;        // cells per unit of lambda
  vec3 p = (r.qn + a * r.dq) / blockSize; // cell coordinates at a
  ivec3 cell = ivec3(floor(p + d * (1.0e-6 * span)));
  if (any(lessThan(cell, ivec3(0))) || any(greaterThanEqual(cell, ivec3(gridDims))))
  {
    return a; // outside the grid: keep the span as it is
  }
  ivec3 stepDir = ivec3(sign(d));
  vec3 ad = max(abs(d), vec3(1.0e-30));
  vec3 next = mix(p - vec3(cell), vec3(cell) + vec3(1.0) - p, greaterThan(d, vec3(0.0)));
  vec3 tMax = mix(vec3(1.0e30), next / ad, notEqual(stepDir, ivec3(0)));
  vec3 tDelta = 1.0 / ad;
  float travelled = 0.0;
  for (int k = 0; k < 3; ++k)
  {
    if (texelFetch(occupancyTex, cell, 0).r > 0.5)
    {
      return a + dir * travelled;
    }
    if (tMax.x <= tMax.y && tMax.x <= tMax.z)
    {
      travelled = tMax.x;
      cell.x += stepDir.x;
      tMax.x += tDelta.x;
    }
    else if (tMax.y <= tMax.z)
    {
      travelled = tMax.y;
      cell.y += stepDir.y;
      tMax.y += tDelta.y;
    }
    else
    {
      travelled = tMax.z;
      cell.z += stepDir.z;
      tMax.z += tDelta.z;
    }
    if (travelled >= span || any(lessThan(cell, ivec3(0))) || any(greaterThanEqual(cell, ivec3(gridDims))))
    {
      return b; // empty up to b, or beyond the grid
    }
  }
  return a + dir * travelled;
}
#endif

// Integrate the ray's steps [skip, skip + budget) (counted across its spans): each span of world
// length L gets ceil(L / sampleDistance) equal steps. Returns true when the ray is saturated.
bool hybridIntegrateRay(HybridRay r, int skip, int budget, inout vec4 acc, inout vec4 comp)
{
  for (int i = 0; i < r.packet.y && budget > 0; ++i)
  {
    vec2 span = texelFetch(spanTex, r.packet.x + i).xy;
    float a = max(span.x, r.lo);
    float b = min(span.y, r.hi);
#ifdef HYBRID_TRIM
    if (b > a)
    {
      a = hybridSkipEmpty(r, a, b);
    }
    if (b > a)
    {
      b = hybridSkipEmpty(r, b, a);
    }
#endif
    float len = (b - a) * r.far;
    if (!(len > 0.0))
    {
      continue;
    }
    int n = max(1, int(ceil(len / sampleDistance - 1.0e-6)));
    if (skip >= n)
    {
      skip -= n;
      continue;
    }
    float dl = (b - a) / float(n);
    vec3 step = r.dq * dl;
    vec3 q0 = r.qn + (a + (float(skip) + r.offset) * dl) * r.dq;
    int m = min(n - skip, budget);
    if (hybridIntegrate(q0, step, dl * r.far, m, acc, comp))
    {
      return true;
    }
    budget -= m;
    skip = 0;
  }
  return false;
}
