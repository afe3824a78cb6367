// SPDX-License-Identifier: BSD-3-Clause
// The rays' step and sample counts. vdlsRaySetupFS writes one float target per ray: its
// first sample (xyz) and, in w, its number of samples n plus half its tail (the fraction of
// a step from its last sample to its real end, in [0, 1]). The step between samples is
// recomputed from the camera wherever it is needed, by this same code: the pixel's ray from
// the near plane to the far plane, scaled to a world distance of u_sampleDistance.
uniform mat4 u_clipToIndex;
uniform mat3 u_indexToWorld;
uniform float u_sampleDistance;
uniform vec2 u_targetSize; // the ray grid
uniform float u_nearNdc;

vec3 unproject(vec2 ndc, float z)
{
  vec4 p = u_clipToIndex * vec4(ndc, z, 1.0);
  return p.xyz / p.w;
}

// The index-space step of the ray of the ray-grid pixel whose centre is at `pixel`.
vec3 rayStep(vec2 pixel)
{
  vec2 ndc = pixel / u_targetSize * 2.0 - 1.0;
  vec3 dir = unproject(ndc, 1.0) - unproject(ndc, u_nearNdc);
  return dir * (u_sampleDistance / max(length(u_indexToWorld * dir), 1e-30));
}

// The w of a ray's entry: n samples (n < 2^22, exact) and the tail (half of it kept below
// the next integer, so that floor() gives n back).
float rayPack(float n, float tail)
{
  return n + 0.5 * clamp(tail, 0.0, 1.0);
}
float raySamples(float w)
{
  return floor(w);
}
float rayTail(float w)
{
  return 2.0 * (w - floor(w));
}
