//VTK::System::Dec
// SPDX-License-Identifier: BSD-3-Clause
// VDLS proxy geometry, vertex stage: the proxy box in the volume's index space (ray set-up
// and resolve draw it).
in vec4 vertexMC;
uniform mat4 u_indexToClip;
void main()
{
  gl_Position = u_indexToClip * vertexMC;
}
