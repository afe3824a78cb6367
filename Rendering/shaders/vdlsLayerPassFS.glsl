//VTK::System::Dec
// SPDX-License-Identifier: BSD-3-Clause
//VDLS::Defines
#define VDLS_GRADIENTS (VDLS_SHADE || VDLS_GRADIENT_OPACITY || VDLS_TF2D == VDLS_TF2D_GRADIENT)
//VTK::Output::Dec
// VDLS layer pass: each fragment is one ray; it evaluates the layers
// [u_firstLayer, u_firstLayer + u_layerCount) of its ray (segmented ray traversal) and
// writes the segment's contribution, which fixed-function blending folds into the image.
//
// VDLS_BLEND: one of the VDLS_BLEND_* modes (composite, maximum, minimum, average, additive,
// iso-surface, slice), all defined by vtkVDLSLayerPass from its Blend enum, as are the limits.
// Each mode has its own function over a ray's segment; main() only reads the ray.
// VDLS_BACK_TO_FRONT: composite the segment back to front (blended "over").
// VDLS_SHADE, VDLS_GRADIENT_OPACITY: gradients by central differences on the fly.
// VDLS_TERMINATION: early ray termination from the rays' opacity so far, refreshed every
// few passes: rays past the threshold are discarded, the others stop inside their segment.
// The second output counts the samples evaluated (blended additively).
// VDLS_BRICKS: composite rays skip the empty min-max bricks they cross (additive ones the
// transparent bricks: they add nothing).
// VDLS_EXTREMES: maximum (minimum) intensity rays skip the bricks whose largest (smallest)
// value cannot beat the ray's extreme so far, and stop at the data's extreme; a coarse pass
// over the segment's samples (every VDLS_COARSE_STRIDE-th) gives that extreme a head start.
// VDLS_ATLAS: composite rays read value and gradient of the visible bricks from one atlas
// (vdlsGradientAtlas.h), through a page per brick; empty pages are skipped as VDLS_BRICKS.
// VDLS_ATLAS_PACKED: its values and gradients are levels on per-brick scales (Short10);
// VDLS_ATLAS_SPLIT: the values in a texture of their own (Short10).
// VDLS_CELL_DATA: the volume texture holds one value per cell, at the cell's centre.
// VDLS_COMPONENTS (1-4), VDLS_COMPONENT_MODE: several components (composite only),
// independent (each through its own table row, functions, shading and weight, combined as
// VTK's mapper does), LA (colour from the first through row 0, opacity from the second
// through row 1) or RGBA (colour direct, opacity from the fourth through row 1).
// VDLS_MASK: a binary mask (samples where the mask is not above 0 are skipped, as cropped
// ones) or a label map (a labelled sample takes its label's row of u_labelTable, blended
// with the unlabelled colour by u_maskBlend, VTK's MaskBlendFactor).
// VDLS_PREINTEGRATE: composite, one component, 1D functions: pre-integrated classification
// of the segment between consecutive samples (compositePreIntegrated()).
// VDLS_TF2D: a 2D transfer function over (value, gradient magnitude) or (value, a second
// array), in place of the 1D colour and opacity tables.
// VDLS_REGION_TEST: cropping that is not a box: samples outside the kept regions are
// skipped (box-shaped cropping and clipping planes are cut by the ray set-up instead).
// VDLS_RECORD (hardware selection, RenderToImage's depth): the second output holds 1 + the
// layer of the ray's picked sample (0: none) instead of the sample count: the first sample
// at which the ray's opacity passes VDLS_RECORD_ALPHA (composite, iso-surface, slice), the
// extreme's sample (maximum, minimum), the first sample with some opacity (average,
// additive). The mapper then draws each ray as one segment.

in vec2 texCoord;
uniform sampler2D u_entry; // the rays: first sample, packed count and tail (vdlsRayStep)
//VDLS::RayStep
uniform sampler3D u_volume;
uniform sampler2D u_colorTable;
uniform sampler2D u_gradientOpacityTable;
uniform int u_firstLayer;
uniform int u_layerCount;
uniform vec3 u_invDims;
uniform vec2 u_valueToTable;   // table coordinate = value * x + y
uniform vec2 u_valueToData;    // data value = value * x + y
uniform vec2 u_gradientRange;  // gradient opacity table: |g| -> (|g| - y) * x
uniform mat3 u_gradientToView;     // index-space gradient -> view space (shading)
uniform mat3 u_gradientToPhysical; // index-space gradient -> the image's physical space
uniform mat3 u_indexToView;
uniform vec3 u_indexToViewOrigin; // view-space position of index (0, 0, 0)
uniform vec3 u_ambient;        // per-light sums are done on the CPU where possible
uniform vec4 u_shading[VDLS_COMPONENTS]; // per component: ka, kd, ks, specular power
uniform vec3 u_lightDirection[VDLS_LIGHT_SLOTS]; // view space, from the surface to the light
uniform vec3 u_lightDiffuse[VDLS_LIGHT_SLOTS];
uniform vec3 u_lightSpecular[VDLS_LIGHT_SLOTS];
#if VDLS_POSITIONAL
uniform vec3 u_lightPosition[VDLS_LIGHT_SLOTS];    // view space
uniform vec3 u_lightSpotAxis[VDLS_LIGHT_SLOTS];    // view space, from the light outwards
uniform vec3 u_lightAttenuation[VDLS_LIGHT_SLOTS]; // 1 / (x + y d + z d^2)
uniform float u_lightConeCos[VDLS_LIGHT_SLOTS];    // cos(cone angle); < -1: no cone
uniform float u_lightExponent[VDLS_LIGHT_SLOTS];
#endif
uniform float u_isoValues[VDLS_ISO_SLOTS];
uniform int u_numberOfIsoValues;
uniform float u_averageRange[2];
uniform vec3 u_maxIndex;       // dims - 1
#if VDLS_BLEND == VDLS_BLEND_SLICE
uniform vec4 u_slicePlane; // index space: dot(xyz, p) + w = 0
#endif
#if VDLS_ATLAS
uniform sampler3D u_pages; // per brick: atlas slot (< 0: empty), packed gradient scales
uniform sampler3D u_atlas; // (value, gradient) per texel of the visible bricks
#if VDLS_ATLAS_SPLIT
uniform sampler3D u_atlasValues; // split: the values (u_atlas: the gradients in rgb)
#endif
uniform vec3 u_invAtlasDims;
uniform vec2 u_atlasGrid;          // slots along x and y
uniform float u_atlasValueScale;   // texture units per atlas unit (gradients too, unpacked)
#endif
#if VDLS_BRICKS
uniform sampler3D u_occupancy; // min-max bricks: 0 where every sample is transparent
#endif
#if VDLS_EXTREMES
uniform sampler3D u_extremes;  // per brick: its smallest and largest value (texture units)
uniform float u_globalExtreme; // the data's maximum (minimum), texture units
#endif
#if VDLS_BRICKS || VDLS_ATLAS || VDLS_EXTREMES
uniform float u_brickSize;
// Steps from sample p to the first sample past its brick's faces along `dir`.
float stepsOutOfBrick(vec3 p, vec3 dir, vec3 brick)
{
  vec3 lo = brick * u_brickSize;
  vec3 hi = lo + u_brickSize;
  vec3 t = vec3(1e30);
  for (int a = 0; a < 3; ++a)
  {
    if (dir[a] > 0.0)
    {
      t[a] = (hi[a] - p[a]) / dir[a];
    }
    else if (dir[a] < 0.0)
    {
      t[a] = (lo[a] - p[a]) / dir[a];
    }
  }
  return max(1.0, ceil(min(min(t.x, t.y), t.z)));
}
// What to add to the layer index (before the loop's own step) to leave `brick` in the
// traversal's direction.
int layersToLeave(vec3 p, vec3 dv, vec3 brick)
{
#if VDLS_BACK_TO_FRONT
  return 1 - int(stepsOutOfBrick(p, -dv, brick));
#else
  return int(stepsOutOfBrick(p, dv, brick)) - 1;
#endif
}
#endif
#if VDLS_MASK
uniform sampler3D u_mask;   // one value per voxel, read at the nearest voxel
uniform vec2 u_maskToData;  // mask data value = texel * x + y
#endif
#if VDLS_MASK == VDLS_MASK_LABEL
uniform sampler2D u_labelTable;  // row L: label L's colour and opacity (rows 1..)
uniform float u_labelRows;
uniform float u_maskBlend;
#if VDLS_LABEL_GRADIENT_OPACITY
uniform sampler2D u_labelGradientTable; // row L: label L's gradient opacity
uniform float u_labelGradientScale;     // |g| (data units) -> table coordinate
#endif
// The label of the voxel nearest p (0: none, or no row of its own).
float labelAt(vec3 p)
{
  ivec3 voxel = ivec3(clamp(floor(p + 0.5), vec3(0.0), u_maxIndex));
  float label = floor(texelFetch(u_mask, voxel, 0).r * u_maskToData.x + u_maskToData.y + 0.5);
  return label >= 1.0 && label < u_labelRows ? label : 0.0;
}
#endif
#if VDLS_TF2D
uniform sampler2D u_transfer2D; // RGBA over (normalised value, second axis)
#endif
#if VDLS_TF2D == VDLS_TF2D_ARRAY
uniform sampler3D u_yAxis;      // the second array, texture units
uniform vec2 u_yToUnit;         // its texel -> the table's second coordinate
#endif
#if VDLS_COMPONENTS > 1
uniform vec4 u_toTableScale;    // per component: table coordinate = value * scale + bias
uniform vec4 u_toTableBias;
uniform vec4 u_toDataScale;     // per component: data units per texture unit
uniform vec4 u_gradientScale;   // per component: |g| (data units) -> gradient table x
uniform vec4 u_gradientOffset;  //   (|g| - offset) * scale
uniform vec4 u_weights;         // ComponentWeight
#endif
#if VDLS_MASK == VDLS_MASK_BINARY
// A binary mask drops the samples whose nearest voxel is not above 0 (as VTK's).
bool maskedOut(vec3 p)
{
  ivec3 voxel = ivec3(clamp(floor(p + 0.5), vec3(0.0), u_maxIndex));
  return texelFetch(u_mask, voxel, 0).r * u_maskToData.x + u_maskToData.y <= 0.0;
}
#else
bool maskedOut(vec3 p)
{
  return false;
}
#endif
#if VDLS_REGION_TEST
uniform vec3 u_regionLo; // index-space cropping planes, lo < hi
uniform vec3 u_regionHi;
uniform int u_regionFlags; // bit cx + 3 cy + 9 cz: region kept
// Whether VTK's cropping drops the sample at p (region 0 below lo, 1 between, 2 above).
bool cropped(vec3 p)
{
  ivec3 c = ivec3(greaterThanEqual(p, u_regionLo)) + ivec3(greaterThanEqual(p, u_regionHi));
  return ((u_regionFlags >> (c.x + 3 * c.y + 9 * c.z)) & 1) == 0 || maskedOut(p);
}
#else
bool cropped(vec3 p)
{
  return maskedOut(p);
}
#endif
#if VDLS_TERMINATION
uniform sampler2D u_opacitySoFar; // accumulated opacity as of the last check
uniform float u_terminationAlpha;
float g_opacitySoFar = 0.0;
#endif

#if VDLS_PARTITIONS
uniform vec3 u_partitionOrigin; // index of the partition texture's first texel
uniform vec3 u_partitionLo;     // the samples it owns: index positions in [lo, hi)
uniform vec3 u_partitionHi;
#endif

// The volume texture coordinate of index-space point p.
vec3 volumeCoordinate(vec3 p)
{
#if VDLS_PARTITIONS
  p -= u_partitionOrigin;
#endif
#if VDLS_CELL_DATA
  // Cell data: cell i spans index [i, i + 1], its texel centre at i + 0.5 (VTK's mapping).
  return p * u_invDims;
#else
  return (p + 0.5) * u_invDims;
#endif
}

#if VDLS_COMPONENTS > 1
#define Value vec4
bool invalid(vec4 v)
{
  return any(isnan(v));
}
vec4 sampleValue(vec3 p)
{
  return texture(u_volume, volumeCoordinate(p));
}
#else
#define Value float
bool invalid(float v)
{
  return isnan(v);
}
float sampleValue(vec3 p)
{
  return texture(u_volume, volumeCoordinate(p)).r;
}
#endif

vec4 classify(float v)
{
  return texture(u_colorTable, vec2(v * u_valueToTable.x + u_valueToTable.y, 0.5));
}

// Average and additive blending: the table holds only the opacity (one channel).
float opacityOf(float v)
{
  return texture(u_colorTable, vec2(v * u_valueToTable.x + u_valueToTable.y, 0.5)).r;
}

// One ray: its first sample, the step between samples (index space), its number of samples
// and the layers [first, end) of this segment.
struct Ray
{
  vec3 entry;
  vec3 dv;
  int n;
  int first;
  int end;
  float tail; // from the last sample to the ray's end, in steps (vdlsRaySetupFS)
};

#if VDLS_PARTITIONS
// The layers of the segment whose samples this partition owns. Each boundary's layer is
// computed alike by the partitions on its two sides (the same expression of the same
// values), so each sample is drawn by exactly one partition.
void clipToPartition(inout Ray ray)
{
  float first = float(ray.first), end = float(ray.end);
  for (int a = 0; a < 3; ++a)
  {
    float e = ray.entry[a], d = ray.dv[a];
    if (d == 0.0)
    {
      end = e >= u_partitionLo[a] && e < u_partitionHi[a] ? end : first;
      continue;
    }
    // The first layer past each boundary plane, clamped before the conversion to int.
    float kLo = clamp(ceil((u_partitionLo[a] - e) / d), -1.0, float(ray.n) + 1.0);
    float kHi = clamp(ceil((u_partitionHi[a] - e) / d), -1.0, float(ray.n) + 1.0);
    first = max(first, d > 0.0 ? kLo : kHi);
    end = min(end, d > 0.0 ? kHi : kLo);
  }
  ray.first = int(first);
  ray.end = max(int(end), ray.first);
}
#endif

#if VDLS_GRADIENTS && VDLS_COMPONENTS > 1
// Every component's gradient (texture units per index step) by central differences:
// component c's is (gx[c], gy[c], gz[c]).
void gradientsIndex(vec3 p, out vec4 gx, out vec4 gy, out vec4 gz)
{
  gx = 0.5 * (sampleValue(p + vec3(1.0, 0.0, 0.0)) - sampleValue(p - vec3(1.0, 0.0, 0.0)));
  gy = 0.5 * (sampleValue(p + vec3(0.0, 1.0, 0.0)) - sampleValue(p - vec3(0.0, 1.0, 0.0)));
  gz = 0.5 * (sampleValue(p + vec3(0.0, 0.0, 1.0)) - sampleValue(p - vec3(0.0, 0.0, 1.0)));
}
#elif VDLS_GRADIENTS
// Gradient in texture-value units per index step, by central differences. Data units are
// u_valueToData.x times that: the scale is applied after lengths are taken, so that data of
// any magnitude (1e-30 .. 1e30) neither overflows nor underflows in float.
vec3 gradientIndex(vec3 p)
{
  vec3 g;
  g.x = sampleValue(p + vec3(1.0, 0.0, 0.0)) - sampleValue(p - vec3(1.0, 0.0, 0.0));
  g.y = sampleValue(p + vec3(0.0, 1.0, 0.0)) - sampleValue(p - vec3(0.0, 1.0, 0.0));
  g.z = sampleValue(p + vec3(0.0, 0.0, 1.0)) - sampleValue(p - vec3(0.0, 0.0, 1.0));
  return 0.5 * g;
}
#endif

#if VDLS_SHADE
// VDLS_LIGHTS lights (compile-time, so the loop unrolls), of the kinds VDLS_LIGHT_KINDS: a
// headlight shines along the ray, a positional light (VTK's model) from its position to the
// sample, attenuated by 1 / (a0 + a1 d + a2 d^2), and within its cone (angle <= 90) by the
// cosine to its axis to the power of its exponent; the others from their direction.
// VDLS_SPECULAR is 0 when no light can add a specular term (ks or every specular colour
// zero), VDLS_TWO_SIDED follows the renderer. pView: the sample's view-space position.
const int lightKind[VDLS_LIGHT_SLOTS] = VDLS_LIGHT_KINDS;
// k: ambient, diffuse, specular coefficients and specular power.
vec3 shade(vec4 k, vec3 color, vec3 gView, vec3 viewDir, vec3 pView)
{
  float len2 = dot(gView, gView);
  vec3 result = k.x * u_ambient * color;
  if (len2 <= 0.0 || isnan(len2)) // no direction, or a NaN neighbour: ambient only
  {
    return clamp(result, 0.0, 1.0);
  }
  // The surface normal points against the gradient (from dense to empty).
  vec3 normal = -gView * inversesqrt(len2);
  for (int l = 0; l < VDLS_LIGHTS; ++l)
  {
    vec3 ldir = lightKind[l] == VDLS_HEADLIGHT ? viewDir : u_lightDirection[l];
    float attenuation = 1.0;
#if VDLS_POSITIONAL
    if (lightKind[l] == VDLS_POSITIONAL_LIGHT)
    {
      vec3 toLight = u_lightPosition[l] - pView;
      float d = length(toLight);
      ldir = d > 0.0 ? toLight / d : viewDir;
      vec3 k = u_lightAttenuation[l];
      attenuation = 1.0 / max(k.x + k.y * d + k.z * d * d, 1e-30);
      float coneDot = dot(-ldir, u_lightSpotAxis[l]);
      if (u_lightConeCos[l] >= -1.0)
      {
        attenuation *= coneDot >= u_lightConeCos[l] ? pow(max(coneDot, 0.0), u_lightExponent[l]) : 0.0;
      }
    }
#endif
    float nDotL = dot(normal, ldir);
#if VDLS_TWO_SIDED
    nDotL = abs(nDotL);
#endif
    result += k.y * attenuation * max(nDotL, 0.0) * u_lightDiffuse[l] * color;
#if VDLS_SPECULAR
    // Phong: the reflected light direction against the direction to the eye.
    vec3 r = 2.0 * dot(normal, ldir) * normal - ldir;
    float rDotV = dot(r, viewDir);
    if (nDotL > 0.0 && rDotV > 0.0)
    {
      result += k.z * attenuation * pow(rDotV, k.w) * u_lightSpecular[l];
    }
#endif
  }
  return clamp(result, 0.0, 1.0);
}
#endif


#if VDLS_ATLAS && VDLS_BLEND == VDLS_BLEND_COMPOSITE
vec4 g_page;  // the atlas page and texel of the last sample fetched
vec4 g_texel;

// Texel `t` of brick `brick`'s page: packed pages have two (0: slot and value scale, 1: the
// gradient scales), the others one.
vec4 pageTexel(vec3 brick, int t)
{
#if VDLS_ATLAS_PACKED
  return texelFetch(u_pages, ivec3(brick) * ivec3(2, 1, 1) + ivec3(t, 0, 0), 0);
#else
  return texelFetch(u_pages, ivec3(brick), 0);
#endif
}

// The atlas texture coordinate of index-space point p, in the brick of page g_page.
vec3 atlasCoordinate(vec3 p)
{
  vec3 q = clamp(p, vec3(0.0), u_maxIndex);
  vec3 brick = floor(q / u_brickSize);
  // Slot -> atlas cell (the +0.5 keeps exact integers exact under inexact division).
  float row = floor((g_page.x + 0.5) / u_atlasGrid.x);
  float layer = floor((g_page.x + 0.5) / (u_atlasGrid.x * u_atlasGrid.y));
  vec3 cell = vec3(g_page.x - row * u_atlasGrid.x, row - layer * u_atlasGrid.y, layer);
  return (cell * (u_brickSize + 1.0) + (q - brick * u_brickSize) + 0.5) * u_invAtlasDims;
}
#endif
#if VDLS_BRICKS
vec3 g_occupiedBrick = vec3(-1.0);
#endif

// The value of layer k's sample at p. False when the sample is skipped: cropped, or in an
// empty brick or atlas page, k then moving on to the brick's faces (before the loop's step).
bool fetchValue(vec3 p, vec3 dv, inout int k, out Value v)
{
  v = Value(0.0);
  if (cropped(p))
  {
    return false;
  }
#if VDLS_ATLAS && VDLS_BLEND == VDLS_BLEND_COMPOSITE
  // Value and gradient from the brick's page; an empty page is skipped to its faces.
  vec3 q = clamp(p, vec3(0.0), u_maxIndex);
  vec3 brick = floor(q / u_brickSize);
  g_page = pageTexel(brick, 0);
  if (g_page.x < 0.0)
  {
    k += layersToLeave(p, dv, brick);
    return false;
  }
#if VDLS_ATLAS_SPLIT
  // The value alone; the gradient is read where it is needed (gradientAt()).
  g_texel = vec4(texture(u_atlasValues, atlasCoordinate(p)).r, 0.0, 0.0, 0.0);
#else
  g_texel = texture(u_atlas, atlasCoordinate(p));
#endif
#if VDLS_ATLAS_PACKED
  v = g_texel.r * g_page.y + g_page.z; // the level on the brick's value scale
#else
  v = g_texel.r * u_atlasValueScale;
#endif
#elif VDLS_BRICKS && VDLS_BLEND == VDLS_BLEND_COMPOSITE
  // In-ray empty-space skipping: a sample in an empty brick is exactly transparent, and so
  // are the following ones up to the brick's faces.
  vec3 brick = floor(clamp(p, vec3(0.0), u_maxIndex) / u_brickSize);
  if (brick != g_occupiedBrick && texelFetch(u_occupancy, ivec3(brick), 0).r < 0.5)
  {
    k += layersToLeave(p, dv, brick);
    return false;
  }
  g_occupiedBrick = brick; // looked up once per brick the ray enters
  v = sampleValue(p);
#else
  v = sampleValue(p);
#endif
  return true;
}

#if VDLS_GRADIENTS && VDLS_COMPONENTS == 1
// The index-space gradient at the sample last fetched (at p).
vec3 gradientAt(vec3 p)
{
#if VDLS_ATLAS && VDLS_BLEND == VDLS_BLEND_COMPOSITE
#if VDLS_ATLAS_PACKED
  // Levels on the brick's scales (Short10): component = (level - z) s, the steps s in the
  // page's second texel, the zero levels z as z0 + 1024 z1 in its first, z2 in the second
  // texel's w.
  vec3 brick = floor(clamp(p, vec3(0.0), u_maxIndex) / u_brickSize);
  vec4 scales = pageTexel(brick, 1);
  float z1 = floor((g_page.w + 0.5) / 1024.0);
  vec3 zero = vec3(g_page.w - 1024.0 * z1, z1, scales.w);
  vec3 levels = texture(u_atlas, atlasCoordinate(p)).rgb * 1023.0 - zero;
  // A zero decodes to float rounding noise; the smallest true value an interpolated level
  // gives is 1/256 of a level: keep zero a zero (no normal).
  return levels * step(vec3(1e-3), abs(levels)) * scales.xyz;
#else
  return g_texel.gba * u_atlasValueScale;
#endif
#else
  return gradientIndex(p);
#endif
}
#endif

#if VDLS_SHADE
// The sample's view-space position (positional lights only).
vec3 viewPosition(vec3 p)
{
#if VDLS_POSITIONAL
  return u_indexToView * p + u_indexToViewOrigin;
#else
  return vec3(0.0);
#endif
}
#endif

#if VDLS_COMPONENTS > 1
// The centre of row `row` of the colour table.
float tableRow(int row)
{
  return (float(row) + 0.5) / float(VDLS_TABLE_ROWS);
}

// Gradient opacity of component c (its index-space gradient g) through gradient row `row`.
float componentGradientOpacity(int c, vec3 g, int row)
{
  float gLength = length(u_gradientToPhysical * g) * abs(u_toDataScale[c]);
  return texture(u_gradientOpacityTable,
    vec2((gLength - u_gradientOffset[c]) * u_gradientScale[c],
      (float(row) + 0.5) / float(VDLS_GRADIENT_ROWS))).r;
}

// Several components: a sample's colour (not premultiplied), as VTK's mapper combines them.
vec4 sampleColor(vec4 v, vec3 p, vec3 viewDir)
{
  vec4 x = v * u_toTableScale + u_toTableBias;
#if VDLS_GRADIENTS
  vec4 gx, gy, gz;
  gradientsIndex(p, gx, gy, gz);
#endif
#if VDLS_SHADE
  vec3 pView = viewPosition(p);
#endif
#if VDLS_COMPONENT_MODE == VDLS_INDEPENDENT
  // Each component through its own row, gradient opacity and shading; the premultiplied
  // colours weighted by ComponentWeight, the opacity sum(a^2) / sum(a w) (VTK's rule; at
  // most 1 here: VTK's exceeds 1 with small weights).
  vec3 premultiplied = vec3(0.0);
  float total = 0.0;
  float squares = 0.0;
  for (int c = 0; c < VDLS_COMPONENTS; ++c)
  {
    if (u_weights[c] <= 0.0)
    {
      continue;
    }
    vec4 color = texture(u_colorTable, vec2(x[c], tableRow(c)));
#if VDLS_GRADIENT_OPACITY
    color.a *= componentGradientOpacity(c, vec3(gx[c], gy[c], gz[c]), c);
#endif
    if (color.a <= 0.0)
    {
      continue;
    }
#if VDLS_SHADE
    color.rgb = shade(u_shading[c], color.rgb,
      u_gradientToView * vec3(gx[c], gy[c], gz[c]) * sign(u_toDataScale[c]), viewDir, pView);
#endif
    total += color.a * u_weights[c];
    premultiplied += color.rgb * color.a * u_weights[c];
    squares += color.a * color.a;
  }
  if (total <= 0.0)
  {
    return vec4(0.0);
  }
  float alpha = min(1.0, squares / total);
  return vec4(premultiplied / alpha, alpha);
#else
  // Dependent components: the opacity of the last through row 1; the colour of the first
  // through row 0 (LA) or the first three direct (RGBA); gradients of the first (VTK's).
  vec4 color;
  color.a = texture(u_colorTable, vec2(x[VDLS_COMPONENTS - 1], tableRow(1))).a;
#if VDLS_COMPONENT_MODE == VDLS_LA
  color.rgb = texture(u_colorTable, vec2(x[0], tableRow(0))).rgb;
#else
  color.rgb = clamp(x.rgb, 0.0, 1.0);
#endif
#if VDLS_GRADIENT_OPACITY
  color.a *= componentGradientOpacity(0, vec3(gx[0], gy[0], gz[0]), 0);
#endif
  if (color.a <= 0.0)
  {
    return color;
  }
#if VDLS_SHADE
  color.rgb = shade(u_shading[0], color.rgb,
    u_gradientToView * vec3(gx[0], gy[0], gz[0]) * sign(u_toDataScale[0]), viewDir, pView);
#endif
  return color;
#endif
}

#else
// One component: the colour and opacity of value v (table coordinate x) before gradient
// opacity and shading; gIndex: the sample's gradient when they need it.
vec4 classifyValue(float v, float x, vec3 p, vec3 gIndex)
{
#if VDLS_TF2D == VDLS_TF2D_GRADIENT
  // VTK's second axis: |g| (the image's space, data units, x mean spacing) over a quarter
  // of the scalar range.
  float y = length(u_gradientToPhysical * gIndex) * abs(u_valueToData.x) * u_gradientRange.x;
  return texture(u_transfer2D, vec2(x, y));
#elif VDLS_TF2D == VDLS_TF2D_ARRAY
  float y = texture(u_yAxis, volumeCoordinate(p)).r * u_yToUnit.x + u_yToUnit.y;
  return texture(u_transfer2D, vec2(x, y));
#else
  return texture(u_colorTable, vec2(x, 0.5));
#endif
}

// A sample's colour (not premultiplied): classification of value v, gradient opacity, and
// shading by the one light loop (shade()); with a label map, the label's colour blended in.
// Alpha 0: transparent, nothing else computed.
vec4 sampleColor(float v, vec3 p, vec3 viewDir)
{
  float x = v * u_valueToTable.x + u_valueToTable.y;
#if VDLS_MASK == VDLS_MASK_LABEL
  float label = u_maskBlend > 0.0 ? labelAt(p) : 0.0;
#else
  const float label = 0.0;
#endif
#if VDLS_TF2D == VDLS_TF2D_GRADIENT
  vec3 gIndex = gradientAt(p);
  vec4 c = classifyValue(v, x, p, gIndex);
#else
  vec4 c = classifyValue(v, x, p, vec3(0.0));
#if !VDLS_GRADIENT_OPACITY
  if (c.a <= 0.0 && label == 0.0)
  {
    return c;
  }
#endif
#if VDLS_GRADIENTS
  vec3 gIndex = gradientAt(p);
#endif
#endif
#if VDLS_GRADIENT_OPACITY || VDLS_LABEL_GRADIENT_OPACITY
  // VTK's convention: the gradient in the image's own space (without the vtkVolume
  // matrix), in data units, times the mean |spacing| (folded into u_gradientRange.x).
  float gLength = length(u_gradientToPhysical * gIndex) * abs(u_valueToData.x);
#endif
#if VDLS_GRADIENT_OPACITY
  c.a *= texture(u_gradientOpacityTable,
    vec2((gLength - u_gradientRange.y) * u_gradientRange.x, 0.5)).r;
#endif
#if VDLS_SHADE
  // Direction only: the sign of the data scale decides which way "dense" is.
  vec3 gView = u_gradientToView * gIndex * sign(u_valueToData.x);
  vec3 pView = viewPosition(p);
#endif
#if VDLS_MASK == VDLS_MASK_LABEL
  if (label > 0.0)
  {
    // VTK's label map: the label's colour (shaded, with the label's gradient opacity),
    // blended with the unlabelled colour: (1 - f) unlabelled + f label.
    vec4 l = texture(u_labelTable, vec2(x, (label + 0.5) / u_labelRows));
#if VDLS_LABEL_GRADIENT_OPACITY
    l.a *= texture(u_labelGradientTable,
      vec2(gLength * u_labelGradientScale, (label + 0.5) / u_labelRows)).r;
#endif
#if VDLS_SHADE
    if (l.a > 0.0)
    {
      l.rgb = shade(u_shading[0], l.rgb, gView, viewDir, pView);
    }
    if (c.a > 0.0)
    {
      c.rgb = shade(u_shading[0], c.rgb, gView, viewDir, pView);
    }
#endif
    vec4 unlabelled = c.a > 0.0 ? c : vec4(0.0);
    return u_maskBlend * l + (1.0 - u_maskBlend) * unlabelled;
  }
#endif
  if (c.a <= 0.0)
  {
    return c;
  }
#if VDLS_SHADE
  c.rgb = shade(u_shading[0], c.rgb, gView, viewDir, pView);
#endif
  return c;
}
#endif

#if VDLS_BLEND == VDLS_BLEND_COMPOSITE || VDLS_BLEND == VDLS_BLEND_ISOSURFACE
// Front to back ("under"): sample colour c (not premultiplied) of layer k into acc, the
// picked layer recorded; true when the ray is done (early ray termination).
bool under(inout vec4 acc, vec4 c, int k, inout float pickLayer)
{
  acc += (1.0 - acc.a) * vec4(c.rgb * c.a, c.a);
#if VDLS_RECORD
  if (pickLayer < 0.0 && acc.a > VDLS_RECORD_ALPHA)
  {
    pickLayer = float(k);
  }
#endif
#if VDLS_TERMINATION
  return g_opacitySoFar + (1.0 - g_opacitySoFar) * acc.a >= u_terminationAlpha;
#else
  return false;
#endif
}
#endif

#if VDLS_PREINTEGRATE
uniform sampler2D u_preIntegrated; // premultiplied RGBA of a segment over (front, back)
uniform vec2 u_preIntegratedMap;   // 1D table coordinate -> the table's texture coordinate
// Pre-integrated classification (composite, one component). The tables' texture
// coordinate of the segment from a sample of value `front` to one of value `back`.
vec2 segmentCoordinate(float front, float back)
{
  vec2 x = clamp(vec2(front, back) * u_valueToTable.x + u_valueToTable.y, 0.0, 1.0);
  return x * u_preIntegratedMap.x + u_preIntegratedMap.y;
}

// The premultiplied colour and opacity of that segment, one sample distance long.
// front = back: the point sample, as without pre-integration.
vec4 segmentTable(float front, float back)
{
  return texture(u_preIntegrated, segmentCoordinate(front, back));
}

// The segment's colour (not premultiplied) from its table entry s (s.a > 0), with the
// gradient opacity and shading of gIndex, the segment's gradient (index space), at p.
vec4 segmentColor(vec4 s, vec3 gIndex, vec3 p, vec3 viewDir)
{
  vec4 c = vec4(s.rgb / s.a, s.a);
#if VDLS_GRADIENT_OPACITY
  float gLength = length(u_gradientToPhysical * gIndex) * abs(u_valueToData.x);
  c.a *= texture(u_gradientOpacityTable,
    vec2((gLength - u_gradientRange.y) * u_gradientRange.x, 0.5)).r;
#endif
#if VDLS_SHADE
  if (c.a > 0.0)
  {
    c.rgb = shade(u_shading[0], c.rgb, u_gradientToView * gIndex * sign(u_valueToData.x),
      viewDir, viewPosition(p));
  }
#endif
  return c;
}

// One end of a segment: its value and position.
struct SegmentEnd
{
  float v;
  vec3 p;
  bool valid;  // read: not cropped, masked out or NaN
  bool stored; // read as a sample (from the atlas, where there is one), not raw
};

SegmentEnd segmentEnd(float v, vec3 p, bool valid, bool stored)
{
  SegmentEnd e;
  e.v = v;
  e.p = p;
  e.valid = valid;
  e.stored = stored;
  return e;
}

// The end at p read straight from the volume texture: the end of a segment whose other end
// is a sample but which itself was skipped (an empty brick or atlas page), so that the
// segment is integrated as without skipping. Cropped, masked out and NaN ends stay invalid.
SegmentEnd rawEnd(vec3 p, inout float evaluated)
{
  if (cropped(p))
  {
    return segmentEnd(0.0, p, false, false);
  }
  float v = sampleValue(p);
  evaluated += 1.0;
  return segmentEnd(v, p, !isnan(v), false);
}

// A sample read as one (not raw), as a segment end.
SegmentEnd sampleEnd(float v, vec3 p, bool fetched)
{
  return segmentEnd(v, p, fetched && !isnan(v), fetched);
}

#if VDLS_GRADIENTS
uniform sampler2D u_preIntegratedCentroids; // where a segment's opacity is taken, times it

// The index-space gradient at p, the centroid of the segment from `front` to `back`. With
// the atlas: from the atlas, without a branch to central differences (llvmpipe would run
// both): where p's brick has no page (p can lie just across the face of an empty brick
// from a read end), at the closest point of the brick of an end that was read as a sample.
vec3 segmentGradient(vec3 p, SegmentEnd front, SegmentEnd back)
{
#if VDLS_ATLAS && VDLS_BLEND == VDLS_BLEND_COMPOSITE
  vec3 brick = floor(clamp(p, vec3(0.0), u_maxIndex) / u_brickSize);
  vec3 endBrick =
    floor(clamp(back.stored ? back.p : front.p, vec3(0.0), u_maxIndex) / u_brickSize);
  bool paged = pageTexel(brick, 0).x >= 0.0;
  vec3 lo = endBrick * u_brickSize;
  vec3 q = paged ? p : clamp(p, lo, lo + vec3(u_brickSize - 1e-3));
  vec4 savedPage = g_page;
  vec4 savedTexel = g_texel;
  g_page = pageTexel(paged ? brick : endBrick, 0);
#if !VDLS_ATLAS_SPLIT
  g_texel = texture(u_atlas, atlasCoordinate(q));
#endif
  vec3 g = gradientAt(q);
  g_page = savedPage;
  g_texel = savedTexel;
  return g;
#else
  return gradientIndex(p);
#endif
}
#endif

// The colour (not premultiplied) of the segment from `front` to `back` (a valid end),
// `fraction` of a sample distance long (1, or less for the ray's tail: VTK's opacity
// correction of the table's entry). Where the front could not be read (cropped, masked out,
// NaN) the segment is the point sample at the back, as without pre-integration. Gradient
// opacity and shading take the gradient at the segment's centroid (vdlsPreIntegration.h:
// where its opacity is taken, e.g. where it crosses an opacity spike), computed only for
// segments that show.
vec4 preIntegratedColor(SegmentEnd front, SegmentEnd back, float fraction, vec3 viewDir)
{
  float f = front.valid ? front.v : back.v;
  vec4 s = segmentTable(f, back.v);
  if (s.a <= 0.0)
  {
    return vec4(0.0);
  }
#if VDLS_GRADIENTS
  vec3 p = back.p;
  if (front.valid)
  {
    // Stored times the opacity, interpolated as the table's opacity is.
    float moment = texture(u_preIntegratedCentroids, segmentCoordinate(f, back.v)).r;
    p = mix(front.p, back.p, clamp(moment / s.a, 0.0, 1.0));
  }
  vec4 c = segmentColor(s, segmentGradient(p, front, back), p, viewDir);
#else
  vec4 c = segmentColor(s, vec3(0.0), back.p, viewDir);
#endif
  if (fraction < 1.0)
  {
    c.a = c.a < 1.0 ? 1.0 - pow(1.0 - c.a, fraction) : 1.0;
  }
  return c;
}

// The ray's end (its tail's back end): read as a sample; from the volume texture where its
// brick is skipped.
SegmentEnd tailEnd(vec3 p, vec3 dv, inout float evaluated)
{
  int k = 0;
  float v;
  bool fetched = fetchValue(p, dv, k, v);
  evaluated += fetched ? 1.0 : 0.0;
  return fetched ? sampleEnd(v, p, fetched) : rawEnd(p, evaluated);
}

// Composite with pre-integration: the segment of sample k spans from sample k - 1 to k (the
// first sample's from the entry, sample -1); the ray's tail, from its last sample to where it
// ends, is one more, shorter segment. A segment's front sample in the previous pass is read
// again (one sample more per pass). A segment with one end in a skipped stretch reads that
// end from the volume texture; segments with both ends there are transparent (every value
// between them is). Back to front, sample k waits for sample k - 1.
vec4 compositePreIntegrated(Ray ray, vec3 viewDir, inout float evaluated, inout float pickLayer)
{
  vec4 acc = vec4(0.0);
  bool tail = ray.end == ray.n && ray.tail > 0.0;
  vec3 tailPosition = ray.entry + (float(ray.n - 1) + ray.tail) * ray.dv;
#if VDLS_BACK_TO_FRONT
  // back: the sample after this front, when its segment belongs to this pass.
  SegmentEnd back =
    tail ? tailEnd(tailPosition, ray.dv, evaluated) : segmentEnd(0.0, vec3(0.0), false, false);
  bool haveBack = tail;
  float fraction = tail ? ray.tail : 1.0;
  for (int k = ray.end - 1; k >= ray.first - 1; --k)
  {
    vec3 p = ray.entry + float(k) * ray.dv;
    float v = 0.0;
    bool fetched = fetchValue(p, ray.dv, k, v); // k moves to the brick's start when skipped
    evaluated += fetched ? 1.0 : 0.0;
    SegmentEnd front = sampleEnd(v, p, fetched);
    if (haveBack)
    {
      bool rawFront = !fetched && back.valid;
      if (rawFront || (fetched && !back.valid))
      {
        SegmentEnd e = rawEnd(rawFront ? p : back.p, evaluated);
        if (rawFront)
        {
          front = e;
        }
        else
        {
          back = e;
        }
      }
      if (back.valid)
      {
        vec4 c = preIntegratedColor(front, back, fraction, viewDir);
        if (c.a > 0.0)
        {
          acc = vec4(c.rgb * c.a, c.a) + (1.0 - c.a) * acc;
        }
      }
    }
    fraction = 1.0;
    back = fetched ? front : segmentEnd(0.0, ray.entry + float(k) * ray.dv, false, false);
    haveBack = k >= ray.first;
  }
#else
  vec3 p = ray.entry + float(ray.first - 1) * ray.dv;
  float v;
  int k = ray.first - 1;
  bool fetched = fetchValue(p, ray.dv, k, v);
  evaluated += fetched ? 1.0 : 0.0;
  SegmentEnd front = sampleEnd(v, p, fetched);
  bool done = false;
  for (k = ray.first; k < ray.end; ++k)
  {
    p = ray.entry + float(k) * ray.dv;
    int kBack = k;
    fetched = fetchValue(p, ray.dv, k, v); // k moves to the brick's end when skipped
    evaluated += fetched ? 1.0 : 0.0;
    SegmentEnd back = sampleEnd(v, p, fetched);
    // One end skipped (or cropped, NaN), the other read: the skipped one from the volume
    // texture (one read per sample at most).
    bool rawBack = !fetched && front.valid;
    if (rawBack || (fetched && !front.valid))
    {
      SegmentEnd e = rawEnd(rawBack ? p : ray.entry + float(kBack - 1) * ray.dv, evaluated);
      if (rawBack)
      {
        back = e;
      }
      else
      {
        front = e;
      }
    }
    if (back.valid)
    {
      vec4 c = preIntegratedColor(front, back, 1.0, viewDir);
      if (c.a > 0.0 && under(acc, c, kBack, pickLayer))
      {
        done = true;
        break;
      }
    }
    front = fetched ? back : segmentEnd(0.0, ray.entry + float(k) * ray.dv, false, false);
  }
  if (tail && !done)
  {
    if (!front.valid)
    {
      front = rawEnd(ray.entry + float(ray.n - 1) * ray.dv, evaluated);
    }
    SegmentEnd back = tailEnd(tailPosition, ray.dv, evaluated);
    if (front.valid && back.valid)
    {
      vec4 c = preIntegratedColor(front, back, ray.tail, viewDir);
      if (c.a > 0.0)
      {
        under(acc, c, ray.n - 1, pickLayer);
      }
    }
  }
#endif
  return acc;
}
#endif

#if VDLS_BLEND == VDLS_BLEND_ISOSURFACE
// Whether the segment between two samples (texture values v0, v1) crosses an iso value;
// hitValue: the texture value of the first surface it meets, the crossed iso value nearest
// to where it starts (whatever their order).
bool crossesIso(float v0, float v1, out float hitValue)
{
  float data0 = v0 * u_valueToData.x + u_valueToData.y;
  float data1 = v1 * u_valueToData.x + u_valueToData.y;
  float nearest = 1e30;
  bool hit = false;
  hitValue = v1;
  for (int s = 0; s < u_numberOfIsoValues; ++s)
  {
    float iso = u_isoValues[s];
    if ((data0 - iso) * (data1 - iso) <= 0.0 && data0 != data1 && abs(iso - data0) < nearest)
    {
      hit = true;
      nearest = abs(iso - data0);
      hitValue = (iso - u_valueToData.y) / u_valueToData.x;
    }
  }
  return hit;
}
#endif

#if VDLS_BLEND == VDLS_BLEND_COMPOSITE || VDLS_BLEND == VDLS_BLEND_ISOSURFACE
// Composite and iso-surface band: the segment's premultiplied colour, front to back ("under")
// or, composite only, back to front ("over").
vec4 compositeSegment(Ray ray, vec3 viewDir, inout float evaluated, inout float pickLayer)
{
#if VDLS_PREINTEGRATE && VDLS_BLEND == VDLS_BLEND_COMPOSITE
  return compositePreIntegrated(ray, viewDir, evaluated, pickLayer);
#endif
  vec4 acc = vec4(0.0);
#if VDLS_BLEND == VDLS_BLEND_ISOSURFACE
  vec3 previousPosition = ray.entry + float(ray.first - 1) * ray.dv;
  float previous = sampleValue(previousPosition);
  bool havePrevious = ray.first > 0 && !isnan(previous) && !cropped(previousPosition);
  evaluated += 1.0;
#endif
#if VDLS_BACK_TO_FRONT && VDLS_BLEND == VDLS_BLEND_COMPOSITE
  for (int k = ray.end - 1; k >= ray.first; --k)
#else
  for (int k = ray.first; k < ray.end; ++k)
#endif
  {
    vec3 p = ray.entry + float(k) * ray.dv; // direct positions: no drift over layers
    Value v;
    bool fetched = fetchValue(p, ray.dv, k, v);
    evaluated += fetched ? 1.0 : 0.0;
    if (!fetched || invalid(v))
    {
#if VDLS_BLEND == VDLS_BLEND_ISOSURFACE
      havePrevious = false;
#endif
      continue;
    }
#if VDLS_BLEND == VDLS_BLEND_ISOSURFACE
    // Iso-surface: a hit where the segment between two samples crosses an iso value.
    float hitValue;
    bool hit = havePrevious && crossesIso(previous, v, hitValue);
    previous = v;
    havePrevious = true;
    if (!hit)
    {
      continue;
    }
    vec4 c = sampleColor(hitValue, p, viewDir);
#else
    vec4 c = sampleColor(v, p, viewDir);
#endif
    if (c.a <= 0.0)
    {
      continue;
    }
#if VDLS_BACK_TO_FRONT && VDLS_BLEND == VDLS_BLEND_COMPOSITE
    acc = vec4(c.rgb * c.a, c.a) + (1.0 - c.a) * acc;
#else
    if (under(acc, c, k, pickLayer))
    {
      break;
    }
#endif
  }
  return acc;
}

#elif VDLS_BLEND == VDLS_BLEND_MAXIMUM || VDLS_BLEND == VDLS_BLEND_MINIMUM
// Maximum / minimum intensity: the extreme value; the resolve pass classifies it.
// Several (independent) components: each component's extreme, the resolve pass combines.
vec4 extremeSegment(Ray ray, inout float evaluated, inout float pickLayer)
{
#if VDLS_BLEND == VDLS_BLEND_MAXIMUM
  Value extreme = Value(-VDLS_NO_VALUE);
#else
  Value extreme = Value(VDLS_NO_VALUE);
#endif
#if VDLS_EXTREMES && !VDLS_RECORD
  // A coarse bound first: every VDLS_COARSE_STRIDE-th sample of the segment. Its extreme is
  // one of the segment's samples, so the skipping below may start from it (exact: the bricks
  // it makes hopeless cannot beat it, and it is the answer when none beats it). On llvmpipe
  // neighbouring rays run in lockstep: a ray that starts with its extreme nearly known skips
  // at once, and its neighbours with it (one segment per ray, the mapper draws these modes so).
  // (Not while recording: the first sample that reaches the extreme is the one picked.)
  for (int k = ray.first + VDLS_COARSE_STRIDE / 2; k < ray.end; k += VDLS_COARSE_STRIDE)
  {
    vec3 p = ray.entry + float(k) * ray.dv;
    Value v = sampleValue(p);
    evaluated += 1.0;
    if (invalid(v) || cropped(p))
    {
      continue;
    }
#if VDLS_BLEND == VDLS_BLEND_MAXIMUM
    extreme = max(extreme, v);
    if (extreme >= u_globalExtreme)
#else
    extreme = min(extreme, v);
    if (extreme <= u_globalExtreme)
#endif
    {
      return vec4(extreme); // nothing can beat the data's extreme
    }
  }
#endif
#if VDLS_EXTREMES
  int nextBrick = ray.first; // the layer of the first sample past the current brick
#endif
  for (int k = ray.first; k < ray.end; ++k)
  {
    vec3 p = ray.entry + float(k) * ray.dv;
#if VDLS_EXTREMES
    // A brick whose extreme does not beat the ray's cannot change it (exact: trilinear
    // samples lie between the voxels' values, and the brick holds every voxel they read).
    // Looked up once per brick the ray enters (the steps to its faces computed then).
    if (k >= nextBrick)
    {
      vec3 brick = floor(clamp(p, vec3(0.0), u_maxIndex) / u_brickSize);
      int inside = int(stepsOutOfBrick(p, ray.dv, brick));
      vec2 range = texelFetch(u_extremes, ivec3(brick), 0).rg;
#if VDLS_BLEND == VDLS_BLEND_MAXIMUM
      bool hopeless = range.y <= extreme;
#else
      bool hopeless = range.x >= extreme;
#endif
      nextBrick = k + inside;
      if (hopeless)
      {
        k = nextBrick - 1;
        continue;
      }
    }
#endif
    Value v = sampleValue(p);
    evaluated += 1.0;
    if (invalid(v) || cropped(p))
    {
      continue;
    }
#if VDLS_BLEND == VDLS_BLEND_MAXIMUM
    Value next = max(extreme, v);
#else
    Value next = min(extreme, v);
#endif
    if (next != extreme)
    {
      extreme = next;
      pickLayer = float(k);
#if VDLS_EXTREMES
#if VDLS_BLEND == VDLS_BLEND_MAXIMUM
      if (extreme >= u_globalExtreme)
#else
      if (extreme <= u_globalExtreme)
#endif
      {
        break; // nothing further can beat the data's extreme
      }
#endif
    }
  }
  return vec4(extreme);
}

#elif VDLS_BLEND == VDLS_BLEND_AVERAGE || VDLS_BLEND == VDLS_BLEND_ADDITIVE
// Sums over the normalised value s (VTK's convention), blended additively across passes.
// Average: (sum of opacity x s, number of samples in the range), or with the paper's
// plain mean (sum of s, number of samples). Additive: sum of opacity x s.
// Several (independent) components: the weighted sum over the components of opacity x s
// (linear, so the components combine per sample; average: over the same samples, the mapper
// requires the whole AverageIPScalarRange).
vec4 sumSegment(Ray ray, inout float evaluated, inout float pickLayer)
{
  vec4 sum = vec4(0.0);
#if VDLS_BRICKS
  vec3 occupied = vec3(-1.0);
#endif
  for (int k = ray.first; k < ray.end; ++k)
  {
    vec3 p = ray.entry + float(k) * ray.dv;
#if VDLS_BRICKS
    // Additive and average: a transparent brick adds nothing (its samples still count).
    vec3 brick = floor(clamp(p, vec3(0.0), u_maxIndex) / u_brickSize);
    if (brick != occupied)
    {
      if (texelFetch(u_occupancy, ivec3(brick), 0).r < 0.5)
      {
        int skip = layersToLeave(p, ray.dv, brick);
#if VDLS_BLEND == VDLS_BLEND_AVERAGE
        // Average: each sample of a transparent brick adds 0 and counts 1 (the mapper skips
        // bricks only where every value lies in AverageIPScalarRange).
        sum.g += float(min(k + skip + 1, ray.end) - k);
#else
        sum.g += 1.0;
#endif
        k += skip;
        continue;
      }
      occupied = brick;
    }
#endif
    Value v = sampleValue(p);
    evaluated += 1.0;
    if (invalid(v) || cropped(p))
    {
      continue;
    }
#if VDLS_COMPONENTS > 1
    vec4 x = v * u_toTableScale + u_toTableBias;
    float total = 0.0;
    bool shows = false;
    for (int c = 0; c < VDLS_COMPONENTS; ++c)
    {
      float opacity = texture(u_colorTable, vec2(x[c], tableRow(c))).a;
      shows = shows || (opacity > 0.0 && u_weights[c] > 0.0);
#if VDLS_PLAIN_MEAN && VDLS_BLEND == VDLS_BLEND_AVERAGE
      total += u_weights[c] * x[c];
#else
      total += u_weights[c] * opacity * x[c];
#endif
    }
    if (pickLayer < 0.0 && shows)
    {
      pickLayer = float(k);
    }
    sum += vec4(total, 1.0, 0.0, 0.0);
    continue;
#else
    float sn = v * u_valueToTable.x + u_valueToTable.y;
    float opacity = opacityOf(v);
    if (pickLayer < 0.0 && opacity > 0.0)
    {
      pickLayer = float(k);
    }
#if VDLS_BLEND == VDLS_BLEND_AVERAGE
    float data = v * u_valueToData.x + u_valueToData.y;
    if (data >= u_averageRange[0] && data <= u_averageRange[1])
    {
#if VDLS_PLAIN_MEAN
      sum += vec4(sn, 1.0, 0.0, 0.0);
#else
      sum += vec4(opacity * sn, 1.0, 0.0, 0.0);
#endif
    }
#else
    sum += vec4(opacity * sn, 1.0, 0.0, 0.0);
#endif
#endif
  }
  return sum;
}

#elif VDLS_BLEND == VDLS_BLEND_SLICE
// Slice (VTK's, with a vtkPlane): the classified (and shaded) colour where the ray meets the
// plane, if that point is inside the volume, kept by cropping and in front of the geometry
// (on the ray's samples, to within a step). No gradient opacity, as VTK.
vec4 sliceSample(Ray ray, vec3 viewDir, inout float evaluated, inout float pickLayer)
{
  float denom = dot(u_slicePlane.xyz, ray.dv);
  if (abs(denom) <= 1e-7 * length(u_slicePlane.xyz) * length(ray.dv))
  {
    return vec4(0.0); // the ray runs along the plane
  }
  float t = -(dot(u_slicePlane.xyz, ray.entry) + u_slicePlane.w) / denom;
  vec3 p = ray.entry + t * ray.dv;
  if (t < -1.0 || t > float(ray.n) || any(lessThan(p, vec3(0.0))) ||
    any(greaterThan(p, u_maxIndex)) || cropped(p))
  {
    return vec4(0.0);
  }
  float v = sampleValue(p);
  evaluated += 1.0;
  if (isnan(v))
  {
    return vec4(0.0);
  }
  vec4 c = sampleColor(v, p, viewDir);
  if (c.a > VDLS_RECORD_ALPHA)
  {
    pickLayer = t;
  }
  return vec4(c.rgb * c.a, c.a);
}
#endif

void main()
{
  if (texCoord.x < -1.0)
  {
    discard; // never: keeps the quad's texture coordinate attribute alive
  }
  ivec2 px = ivec2(gl_FragCoord.xy);
#if VDLS_TERMINATION
  g_opacitySoFar = texelFetch(u_opacitySoFar, px, 0).r;
  if (g_opacitySoFar >= u_terminationAlpha)
  {
    discard;
  }
#endif
  vec4 entry = texelFetch(u_entry, px, 0);
  Ray ray;
  ray.n = int(raySamples(entry.w));
  // Early outside-volume test: this ray has no sample on these layers.
  if (u_firstLayer >= ray.n)
  {
    discard;
  }
  ray.entry = entry.xyz;
  ray.tail = rayTail(entry.w);
  ray.dv = rayStep(gl_FragCoord.xy);
  ray.first = u_firstLayer;
  ray.end = min(ray.n, u_firstLayer + u_layerCount);
#if VDLS_PARTITIONS
  clipToPartition(ray);
  if (ray.first >= ray.end)
  {
    discard; // no sample of this pass in this partition
  }
#endif
  float evaluated = 0.0; // samples fetched by this fragment
  float pickLayer = -1.0;
#if VDLS_SHADE
  // The direction to the eye from the ray's entry, as VTK's ray caster takes it (also for
  // parallel projection); headlights shine along it.
  vec3 entryView = u_indexToView * ray.entry + u_indexToViewOrigin;
  vec3 viewDir =
    length(entryView) > 0.0 ? -normalize(entryView) : -normalize(u_indexToView * ray.dv);
#else
  vec3 viewDir = vec3(0.0);
#endif
#if VDLS_BLEND == VDLS_BLEND_COMPOSITE || VDLS_BLEND == VDLS_BLEND_ISOSURFACE
  gl_FragData[0] = compositeSegment(ray, viewDir, evaluated, pickLayer);
#elif VDLS_BLEND == VDLS_BLEND_MAXIMUM || VDLS_BLEND == VDLS_BLEND_MINIMUM
  gl_FragData[0] = extremeSegment(ray, evaluated, pickLayer);
#elif VDLS_BLEND == VDLS_BLEND_AVERAGE || VDLS_BLEND == VDLS_BLEND_ADDITIVE
  gl_FragData[0] = sumSegment(ray, evaluated, pickLayer);
#elif VDLS_BLEND == VDLS_BLEND_SLICE
  gl_FragData[0] = sliceSample(ray, viewDir, evaluated, pickLayer);
#endif
#if VDLS_RECORD
  gl_FragData[1] = vec4(pickLayer + 1.0);
#else
  gl_FragData[1] = vec4(evaluated);
#endif
}
