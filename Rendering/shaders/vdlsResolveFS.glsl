//VTK::System::Dec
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

vec4 finalColor(vec4 c)
{
  return vec4(c.rgb / u_finalColor.x + (0.5 - u_finalColor.y / u_finalColor.x) * c.a, c.a);
}

void main()
{
  vec4 acc = texture(u_accumulation, (gl_FragCoord.xy - u_viewport.xy) / u_viewport.zw);
#if VDLS_BLEND == 0 || VDLS_BLEND == 5
  gl_FragData[0] = finalColor(acc);
#elif VDLS_BLEND == 1 || VDLS_BLEND == 2
  // The extreme values are filtered by hand over the rays that have one: a filtered read
  // mixes the "no sample" marker (+-1e30) into its neighbours by any weight, even the
  // rounding off a texel centre, which classifies as the largest or smallest value.
  vec2 size = vec2(textureSize(u_accumulation, 0));
  vec2 pos = (gl_FragCoord.xy - u_viewport.xy) / u_viewport.zw * size - 0.5;
  vec2 base = floor(pos);
  vec2 f = pos - base;
  float sum = 0.0;
  float weight = 0.0;
  for (int j = 0; j < 2; ++j)
  {
    for (int i = 0; i < 2; ++i)
    {
      ivec2 texel = clamp(ivec2(base) + ivec2(i, j), ivec2(0), ivec2(size) - 1);
      float v = texelFetch(u_accumulation, texel, 0).r;
      float w = (i == 0 ? 1.0 - f.x : f.x) * (j == 0 ? 1.0 - f.y : f.y);
      if (abs(v) < 1e29 && w > 1e-6)
      {
        sum += w * v;
        weight += w;
      }
    }
  }
  if (weight <= 0.0)
  {
    discard;
  }
  acc.r = sum / weight;
  vec4 c = texture(u_colorTable, vec2(acc.r * u_valueToTable.x + u_valueToTable.y, 0.5));
  gl_FragData[0] = finalColor(vec4(c.rgb * c.a, c.a));
#elif VDLS_BLEND == 3
  // Mean of the sums: grey, opaque (as VTK).
  if (acc.g <= 0.0)
  {
    discard;
  }
  float mean = clamp(acc.r / acc.g, 0.0, 1.0);
  gl_FragData[0] = finalColor(vec4(vec3(mean), 1.0));
#elif VDLS_BLEND == 4
  if (acc.g <= 0.0)
  {
    discard; // no ray through the volume here
  }
  gl_FragData[0] = finalColor(vec4(vec3(clamp(acc.r, 0.0, 1.0)), 1.0));
#endif
}
