//VTK::System::Dec
// SPDX-License-Identifier: BSD-3-Clause
//VDLS::Defines
//VTK::Output::Dec
// VDLS resolve: turns the accumulated layers into a premultiplied colour, which is blended
// over the render window's image (opaque geometry and background). Drawn with the proxy
// box's back faces, so that multisampled windows get the box's edge coverage as VTK's.
uniform sampler2D u_accumulation;
uniform vec4 u_viewport;
uniform sampler2D u_colorTable;
uniform vec2 u_valueToTable;
uniform vec2 u_finalColor; // window, level (VTK's FinalColorWindow / Level)
#if VDLS_COMPONENTS > 1
uniform vec4 u_toTableScale; // per component: value -> table coordinate
uniform vec4 u_toTableBias;
uniform vec4 u_weights;      // ComponentWeight
#endif
#if VDLS_PICK || VDLS_DEPTH_IMAGE
uniform sampler2D u_pickLayers; // 1 + the picked sample's layer per ray, 0: none
uniform sampler2D u_entry; // the rays (vdlsRayStep)
//VDLS::RayStep

// The ray's texel under this fragment, and its picked sample in index space (false: none).
bool pickedSample(out ivec2 texel, out vec3 p)
{
  ivec2 size = textureSize(u_pickLayers, 0);
  texel = clamp(ivec2((gl_FragCoord.xy - u_viewport.xy) / u_viewport.zw * vec2(size)),
    ivec2(0), size - 1);
  float layer = texelFetch(u_pickLayers, texel, 0).r - 1.0;
  p = texelFetch(u_entry, texel, 0).xyz + max(layer, 0.0) * rayStep(vec2(texel) + 0.5);
  return layer >= 0.0;
}
#endif

#if VDLS_PICK
// Hardware selection: where the volume shows (alpha past VDLS_PICK_ALPHA), the pass's id
// instead of the colour: the selector's colour (prop, composite, process passes), or the
// cell id (+1) of the picked sample's cell (low or high 24 bits), as vtkHardwareSelector
// reads them.
uniform int u_pickMode;      // VDLS_PICK_COLOR, VDLS_PICK_CELL_LOW or VDLS_PICK_CELL_HIGH
uniform vec3 u_pickColor;
uniform vec3 u_cellDims; // cells per axis (at least 1)

vec4 pickId(vec4 color)
{
  if (color.a <= VDLS_PICK_ALPHA)
  {
    discard;
  }
  if (u_pickMode == VDLS_PICK_COLOR)
  {
    return vec4(u_pickColor, 1.0);
  }
  ivec2 texel;
  vec3 p;
  if (!pickedSample(texel, p))
  {
    discard;
  }
  uvec3 cell = uvec3(clamp(ivec3(floor(p)), ivec3(0), ivec3(u_cellDims) - 1));
  uvec3 dims = uvec3(ivec3(u_cellDims));
  uint id = cell.x + dims.x * (cell.y + dims.y * cell.z) + 1u;
  if (u_pickMode == VDLS_PICK_CELL_HIGH)
  {
    id = id >> 24u;
  }
  return vec4(uvec3(id, id >> 8u, id >> 16u) & uvec3(255u), 255.0) / 255.0;
}
#else
vec4 pickId(vec4 color)
{
  return color;
}
#endif

#if VDLS_DEPTH_IMAGE
// RenderToImage's depth (VTK's convention): the window depth of the ray's first sample with
// some opacity; 1 where there is none, or with ClampDepthToBackface the depth of its last
// sample (where it leaves the volume, to within a step).
uniform mat4 u_indexToClip;
uniform int u_clampDepthToBackface;

float depthImage()
{
  ivec2 texel;
  vec3 p;
  if (!pickedSample(texel, p))
  {
    if (u_clampDepthToBackface == 0)
    {
      return 1.0;
    }
    vec4 entry = texelFetch(u_entry, texel, 0);
    p = entry.xyz + max(raySamples(entry.w) - 1.0, 0.0) * rayStep(vec2(texel) + 0.5);
  }
  vec4 clip = u_indexToClip * vec4(p, 1.0);
  return clamp(0.5 * clip.z / clip.w + 0.5, 0.0, 1.0);
}
#endif

vec4 finalColor(vec4 c)
{
  return vec4(c.rgb / u_finalColor.x + (0.5 - u_finalColor.y / u_finalColor.x) * c.a, c.a);
}

vec4 resolve()
{
  vec4 acc = texture(u_accumulation, (gl_FragCoord.xy - u_viewport.xy) / u_viewport.zw);
#if VDLS_BLEND == VDLS_BLEND_COMPOSITE || VDLS_BLEND == VDLS_BLEND_ISOSURFACE || VDLS_BLEND == VDLS_BLEND_SLICE
  return finalColor(acc);
#elif VDLS_BLEND == VDLS_BLEND_MAXIMUM || VDLS_BLEND == VDLS_BLEND_MINIMUM
  // The extreme values are filtered by hand over the rays that have one: a filtered read
  // mixes the "no sample" marker (+-VDLS_NO_VALUE) into its neighbours by any weight, even the
  // rounding off a texel centre, which classifies as the largest or smallest value.
  vec2 size = vec2(textureSize(u_accumulation, 0));
  vec2 pos = (gl_FragCoord.xy - u_viewport.xy) / u_viewport.zw * size - 0.5;
  vec2 base = floor(pos);
  vec2 f = pos - base;
  // (Per component: several independent components each keep their extreme.)
  vec4 sum = vec4(0.0);
  vec4 weight = vec4(0.0);
  for (int j = 0; j < 2; ++j)
  {
    for (int i = 0; i < 2; ++i)
    {
      ivec2 texel = clamp(ivec2(base) + ivec2(i, j), ivec2(0), ivec2(size) - 1);
      vec4 v = texelFetch(u_accumulation, texel, 0);
      float w = (i == 0 ? 1.0 - f.x : f.x) * (j == 0 ? 1.0 - f.y : f.y);
      vec4 has = step(abs(v), vec4(0.1 * VDLS_NO_VALUE)) * float(w > 1e-6);
      sum += has * w * v;
      weight += has * w;
    }
  }
  if (weight.r <= 0.0)
  {
    discard;
  }
#if VDLS_COMPONENTS > 1
  // Each component's extreme through its own row, premultiplied and weighted (VTK's sum;
  // the opacity at most 1).
  vec4 x = sum / max(weight, vec4(1e-30)) * u_toTableScale + u_toTableBias;
  vec4 c = vec4(0.0);
  for (int k = 0; k < VDLS_COMPONENTS; ++k)
  {
    vec4 t = texture(u_colorTable, vec2(x[k], (float(k) + 0.5) / float(VDLS_TABLE_ROWS)));
    c += u_weights[k] * vec4(t.rgb * t.a, t.a);
  }
  c.a = min(c.a, 1.0);
  return finalColor(c);
#else
  acc.r = sum.r / weight.r;
  vec4 c = texture(u_colorTable, vec2(acc.r * u_valueToTable.x + u_valueToTable.y, 0.5));
  return finalColor(vec4(c.rgb * c.a, c.a));
#endif
#elif VDLS_BLEND == VDLS_BLEND_AVERAGE
  // Mean of the sums: grey, opaque (as VTK).
  if (acc.g <= 0.0)
  {
    discard;
  }
  float mean = clamp(acc.r / acc.g, 0.0, 1.0);
  return finalColor(vec4(vec3(mean), 1.0));
#elif VDLS_BLEND == VDLS_BLEND_ADDITIVE
  if (acc.g <= 0.0)
  {
    discard; // no ray through the volume here
  }
  return finalColor(vec4(vec3(clamp(acc.r, 0.0, 1.0)), 1.0));
#endif
}

void main()
{
  gl_FragData[0] = pickId(resolve());
#if VDLS_DEPTH_IMAGE
  gl_FragData[1] = vec4(depthImage());
#endif
}
