// hybridvr: central-difference gradient of the normalized scalar in index space (inserted only
// when shading or gradient opacity is on). One voxel to each side, clamped at the faces.
vec3 hybridGradient(vec3 q)
{
  vec3 hi = volumeDims - vec3(1.0);
  vec3 g;
  g.x = hybridScalar(vec3(min(q.x + 1.0, hi.x), q.yz)) - hybridScalar(vec3(max(q.x - 1.0, 0.0), q.yz));
  g.y = hybridScalar(vec3(q.x, min(q.y + 1.0, hi.y), q.z)) - hybridScalar(vec3(q.x, max(q.y - 1.0, 0.0), q.z));
  g.z = hybridScalar(vec3(q.xy, min(q.z + 1.0, hi.z))) - hybridScalar(vec3(q.xy, max(q.z - 1.0, 0.0)));
  return 0.5 * g;
}
