//VTK::System::Dec
// SPDX-License-Identifier: BSD-3-Clause
//VDLS::Defines
//VTK::Output::Dec
// VDLS in VTK's dual depth peeling, range pass: per ray, the window-depth intervals of the
// two ray casts that VTK's volume shader makes in the current peeling stage (read from the
// peeling pass's depth textures, with VTK's rules), as (front start, front end, back start,
// back end); an empty interval (start >= end) casts nothing.
// VDLS_PEEL_STAGE: 1 initializing depth, 2 peeling, 3 alpha blending.

in vec2 texCoord;
uniform vec2 u_size; // the rays' grid
#if VDLS_PEEL_STAGE == 1 || VDLS_PEEL_STAGE == 2
uniform sampler2D outerDepthTex;
uniform sampler2D innerDepthTex;
#endif
#if VDLS_PEEL_STAGE == 2
uniform sampler2D opaqueDepthTex;
#endif
#if VDLS_PEEL_STAGE == 3
uniform sampler2D depthRangeTex;
#endif

void main()
{
  if (texCoord.x < -1.0)
  {
    discard; // never: keeps the quad's texture coordinate attribute alive
  }
  vec2 uv = gl_FragCoord.xy / u_size;
  vec2 front = vec2(1.0, 0.0);
  vec2 back = vec2(1.0, 0.0);
#if VDLS_PEEL_STAGE == 1
  vec2 inner = texture(innerDepthTex, uv).xy;
  vec2 outer = texture(outerDepthTex, uv).xy;
  bool hasOpaque = outer.y >= 0.0;
  bool hasTranslucent = inner.x != -1.0;
  if (!hasOpaque && !hasTranslucent)
  {
    back = vec2(0.0, 1.0);
  }
  else if (!hasTranslucent)
  {
    back = vec2(0.0, inner.y); // opaque geometry only
  }
  else
  {
    front = vec2(0.0, -inner.x);
    back = vec2(inner.y, hasOpaque ? outer.y : 1.0);
  }
#elif VDLS_PEEL_STAGE == 2
  vec2 inner = texture(innerDepthTex, uv).xy;
  vec2 outer = texture(outerDepthTex, uv).xy;
  if (outer.x != -1.0) // else: processed
  {
    float frontStart = -outer.x;
    float frontEnd = -inner.x;
    float backStart = inner.y;
    float backEnd = outer.y;
    bool onlyBack = frontStart == backStart && frontEnd == backEnd;
    bool noInner = inner.x == -1.0;
    if (noInner)
    {
      frontEnd = outer.y;
    }
    float opaque = texture(opaqueDepthTex, uv).x;
    bool endBehindOpaque = frontEnd >= opaque;
    if (!onlyBack)
    {
      front = vec2(frontStart, endBehindOpaque ? opaque : frontEnd);
    }
    if (!endBehindOpaque && !noInner)
    {
      back = vec2(backStart, backEnd);
    }
  }
#elif VDLS_PEEL_STAGE == 3
  vec2 range = texture(depthRangeTex, uv).xy;
  if (range.x != -1.0)
  {
    front = vec2(-range.x, range.y);
  }
#endif
  gl_FragData[0] = vec4(front, back);
}
