//VTK::System::Dec
// SPDX-License-Identifier: BSD-3-Clause
//VDLS::Defines
//VTK::Output::Dec
// VDLS ray set-up, fragment stage: one fragment per ray, drawn for the back faces of the
// proxy box. The paper's two view-dependent buffers in one float target:
//   layer sample texture L  = (entry point in index space, rayPack(n, tail))
//   delta vector texture dv = (step between two samples in index space, sample count n):
//     the step is recomputed from the camera by the passes that read the rays (rayStep(),
//     vdlsRayStep.glsl: the same code, so the same step), n is packed with the tail.
// tail: the distance in steps, in [0, 1], from the ray's last sample to where it really ends
// (the box's exit, opaque geometry, a clipping plane, the peeling interval's end); 0 where
// the last sample is not the ray's last (the hull's exit, the sample budget). Point samples
// leave it out, as VTK's do; pre-integration integrates it.
// The ray runs from the near plane through the back-face fragment; it is clipped to the box
// analytically (slab test), to the near plane (camera inside) and to the depth of opaque
// geometry. Samples are a world distance u_sampleDistance apart; as in VTK's ray caster the
// first lies one step past the entry, and a ray that enters the box has at least one.

//VDLS::RayStep
uniform vec3 u_boxLo;
uniform vec3 u_boxHi;
#if VDLS_DEPTH_MS
uniform sampler2DMS u_depthMS;   // the window's multisampled depth
uniform vec4 u_depthViewport;    // the renderer's viewport in it
#else
uniform sampler2D u_depth;
#endif
uniform int u_useDepth;
uniform int u_maxSamples;
uniform int u_jitter;    // VTK's UseJittering: first sample at a random fraction of a step
// (u_nearNdc, vdlsRayStep: where rays start at the latest: VTK's near plane, pushed inward.)
// Space leaping: window depths of the nearest entry into and the farthest exit from the
// visible homo-region boxes (u_useHull), or the near plane for the entry (u_hullFromNear,
// when the eye is inside a box). The sample lattice stays anchored at the volume's entry,
// so skipping empty space moves no sample.
uniform int u_useHull;
uniform int u_hullFromNear;
uniform sampler2D u_hullEntry;
uniform sampler2D u_hullExit;
// Depth peeling: each ray cast only over the window depths [start, end) that VTK's peeling
// stage gives it (u_range: front interval in xy, back interval in zw; u_rangeHalf picks
// one), on the same lattice, so that consecutive intervals share no sample and miss none.
uniform int u_useRange;
uniform int u_rangeHalf;
uniform sampler2D u_range;
// Clipping planes and box-shaped cropping: index-space half-spaces dot(xyz, p) + w >= 0.
// Their intersection with the ray is one interval; samples outside it are dropped, the
// others stay where they were (the lattice is the volume's, not the planes').
#if VDLS_CLIP_PLANES > 0
uniform vec4 u_clipPlanes[VDLS_CLIP_PLANES];
#endif

void main()
{
  vec2 uv = gl_FragCoord.xy / u_targetSize;
  vec2 ndc = uv * 2.0 - 1.0;
  vec3 a = unproject(ndc, u_nearNdc);
  vec3 b = unproject(ndc, gl_FragCoord.z * 2.0 - 1.0);
  vec3 dir = b - a;

  // Slab test with a safe reciprocal: rays parallel to a face get +-1e30.
  vec3 s = sign(dir) + vec3(equal(dir, vec3(0.0)));
  vec3 inv = s / max(abs(dir), vec3(1e-30));
  vec3 t0 = (u_boxLo - a) * inv;
  vec3 t1 = (u_boxHi - a) * inv;
  vec3 tn = min(t0, t1);
  vec3 tf = max(t0, t1);
  float tEntry = max(max(tn.x, tn.y), max(tn.z, 0.0));
  float tExit = min(min(tf.x, tf.y), tf.z);

  // Rasterized means the ray meets the box: a grazing ray that the slab test misses by
  // rounding still gets its one sample (as VTK's does).
  tExit = max(tExit, tEntry);
  float tOpaque = 1e30;
  if (u_useDepth != 0)
  {
#if VDLS_DEPTH_MS
    ivec2 dp = ivec2(u_depthViewport.xy + uv * u_depthViewport.zw);
    float d = texelFetch(u_depthMS, dp, 0).r;
#else
    float d = texture(u_depth, uv).r;
#endif
    if (d < 1.0)
    {
      vec3 o = unproject(ndc, d * 2.0 - 1.0);
      tOpaque = dot(o - a, dir) / dot(dir, dir);
    }
  }

  float worldLength = length(u_indexToWorld * dir);
  vec3 step = rayStep(gl_FragCoord.xy); // as the passes that read the rays compute it
  float kFirst = 1.0;
  float kLast = 0.0;
  float endSteps = 0.0; // where the ray ends, in steps from the entry
  if (tOpaque > tEntry && worldLength > 0.0)
  {
    float len = (min(tExit, tOpaque) - tEntry) * worldLength;
    endSteps = len / u_sampleDistance;
    kLast = max(floor(endSteps), 1.0);
  }
  // Lattice: sample k lies at tEntry + (k + jitter) stepT, jitter in (-1, 0].
  float jitter = 0.0;
  if (u_jitter != 0)
  {
    // A per-pixel hash in [0, 1): the lattice starts that fraction of a step past the entry.
    jitter = fract(sin(dot(gl_FragCoord.xy, vec2(12.9898, 78.233))) * 43758.5453) - 1.0;
  }
  if (u_useRange != 0 && kLast >= kFirst)
  {
    vec4 r = texture(u_range, uv);
    vec2 z = u_rangeHalf == 0 ? r.xy : r.zw;
    if (z.x < z.y)
    {
      float stepT = u_sampleDistance / worldLength;
      vec3 pStart = unproject(ndc, z.x * 2.0 - 1.0);
      vec3 pEnd = unproject(ndc, z.y * 2.0 - 1.0);
      float tS = dot(pStart - a, dir) / dot(dir, dir);
      float tE = dot(pEnd - a, dir) / dot(dir, dir);
      kFirst = max(kFirst, ceil((tS - tEntry) / stepT - jitter));
      kLast = min(kLast, ceil((tE - tEntry) / stepT - jitter) - 1.0);
      endSteps = min(endSteps, (tE - tEntry) / stepT);
    }
    else
    {
      kLast = 0.0;
      kFirst = 1.0;
    }
  }
#if VDLS_CLIP_PLANES > 0
  if (kLast >= kFirst)
  {
    float tIn = -1e30;
    float tOut = 1e30;
    for (int i = 0; i < VDLS_CLIP_PLANES; ++i)
    {
      float rate = dot(u_clipPlanes[i].xyz, dir);
      float at0 = dot(u_clipPlanes[i].xyz, a) + u_clipPlanes[i].w;
      if (rate > 0.0)
      {
        tIn = max(tIn, -at0 / rate);
      }
      else if (rate < 0.0)
      {
        tOut = min(tOut, -at0 / rate);
      }
      else if (at0 < 0.0)
      {
        tOut = -1e30; // parallel to the plane, on the clipped side
      }
    }
    float stepT = u_sampleDistance / worldLength;
    kFirst = max(kFirst, ceil((tIn - tEntry) / stepT - jitter));
    kLast = min(kLast, floor((tOut - tEntry) / stepT - jitter));
    endSteps = min(endSteps, (tOut - tEntry) / stepT);
  }
#endif
  float kEnd = kLast; // the last sample before the ray's real end
  if (u_useHull != 0 && kLast >= kFirst)
  {
    float zx = texture(u_hullExit, uv).r;
    if (zx <= 0.0)
    {
      kLast = 0.0; // no visible box on this ray
    }
    else
    {
      float stepT = u_sampleDistance / worldLength;
      vec3 pExit = unproject(ndc, zx * 2.0 - 1.0);
      float tB = dot(pExit - a, dir) / dot(dir, dir);
      float tA = 0.0;
      if (u_hullFromNear == 0)
      {
        vec3 pEntry = unproject(ndc, texture(u_hullEntry, uv).r * 2.0 - 1.0);
        tA = dot(pEntry - a, dir) / dot(dir, dir);
      }
      // One step of margin each way absorbs depth-buffer rounding.
      kFirst = max(kFirst, ceil((tA - tEntry) / stepT) - 1.0);
      kLast = min(kLast, floor((tB - tEntry) / stepT) + 1.0);
    }
  }
  float n = kLast >= kFirst ? min(kLast - kFirst + 1.0, float(u_maxSamples)) : 0.0;
  float offset = kFirst + jitter;
  float last = kFirst + n - 1.0;
  float tail = n > 0.0 && last == kEnd ? clamp(endSteps - (last + jitter), 0.0, 1.0) : 0.0;
  gl_FragData[0] = vec4(a + tEntry * dir + offset * step, rayPack(n, tail));
}
