//VTK::System::Dec
// SPDX-License-Identifier: BSD-3-Clause
//VTK::Output::Dec
// VDLS space leaping: the window depth of a face of the homo-region boxes. Drawn once for
// the front faces with MIN blending (nearest entry into any box) and once for the back
// faces with MAX blending (farthest exit): the hull the ray set-up clips rays to.
void main()
{
  gl_FragData[0] = vec4(gl_FragCoord.z);
}
