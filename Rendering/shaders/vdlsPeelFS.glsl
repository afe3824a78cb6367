//VTK::System::Dec
// SPDX-License-Identifier: BSD-3-Clause
//VDLS::Defines
//VTK::Output::Dec
// VDLS in VTK's dual depth peeling, output pass: drawn with the proxy box into the peeling
// pass's targets, as VTK's volume shader writes them in the current stage, from the two
// ray casts of the range pass (premultiplied colours): initializing depth: back and front;
// peeling: back, and the front under-blended with the last front colour (alpha stored as
// 1 - alpha for MAX blending); alpha blending: the one cast.
// VDLS_PEEL_STAGE: 1 initializing depth, 2 peeling, 3 alpha blending.

uniform vec4 u_viewport; // the peeling targets' viewport (x, y, w, h)
uniform sampler2D u_front;
uniform sampler2D u_back;
#if VDLS_PEEL_STAGE == 2
uniform sampler2D outerDepthTex;
uniform sampler2D lastFrontColorTex;
#endif
#if VDLS_PEEL_STAGE == 3
uniform sampler2D depthRangeTex;
#endif

void main()
{
  vec2 uv = (gl_FragCoord.xy - u_viewport.xy) / u_viewport.zw;
  vec4 front = texture(u_front, uv);
  vec4 back = texture(u_back, uv);
#if VDLS_PEEL_STAGE == 1
  gl_FragData[0] = back;
  gl_FragData[1] = front;
#elif VDLS_PEEL_STAGE == 2
  if (texture(outerDepthTex, uv).x == -1.0)
  {
    discard; // processed
  }
  vec4 lastFront = texture(lastFrontColorTex, uv);
  lastFront.a = 1.0 - lastFront.a;
  gl_FragData[0] = back;
  gl_FragData[1].rgb = lastFront.a * front.rgb + lastFront.rgb;
  gl_FragData[1].a = 1.0 - lastFront.a * (1.0 - front.a);
#else
  if (texture(depthRangeTex, uv).x == -1.0)
  {
    discard; // processed
  }
  gl_FragData[0] = front;
#endif
}
