// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file   vdlsVTKCompat.h
 * @brief  What differs between the VTKs VDLS builds against: VTK 9.2 (ParaView 5.11, Debian
 *         12) and VTK 9.3 (ParaView 5.13, Debian 13).
 *
 * The one place in the C++ sources that knows about VTK versions; the CMake side is
 * cmake/vdlsParaViewSDK.cmake. Each helper gives the same answer on every version, so that
 * callers need no version test. Private to VDLS::Rendering (not installed).
 *
 * Differences found, and where they are handled:
 * - vtkPiecewiseFunction::GetValue(x) at exactly its last node, with clamping off: VTK 9.2
 *   gives that node's value, VTK 9.3 gives 0 (its table lookup became an upper_bound search,
 *   which counts the last node as outside). VDLS reads functions clamped into their own range
 *   (the NATIVE range types, the gradient opacity table's last entry), so it reads the last
 *   node on both: PiecewiseValue() below.
 * - Everything else VDLS uses from VTK (vtkOpenGL*, vtkShaderProgram, vtkVolumeProperty,
 *   vtkGPUVolumeRayCastMapper's virtuals, vtkMultiProcessController, ParaView's
 *   vtkImageVolumeRepresentation) compiles and behaves the same on both.
 * Testing/Cxx/TestVDLSVTKCompat.cxx checks each helper against VTK 9.2's answer on whichever
 * VTK it is built with.
 */
#ifndef vdlsVTKCompat_h
#define vdlsVTKCompat_h

#include "vtkPiecewiseFunction.h" // For PiecewiseValue

namespace vdls
{

/**
 * f->GetValue(x) as VTK 9.2 reads it, on every version: at exactly the last node's position
 * the value of the first node there (or, when that is the only node position, the node's
 * value with clamping on and 0 without). f must not be null.
 */
inline double PiecewiseValue(vtkPiecewiseFunction* f, double x)
{
  double node[4] = { 0.0, 0.0, 0.5, 0.0 };
  int first = f->GetSize() - 1;
  if (first < 0 || f->GetNodeValue(first, node) != 1 || x != node[0])
  {
    return f->GetValue(x);
  }
  double before[4] = { 0.0, 0.0, 0.5, 0.0 };
  while (first > 0 && f->GetNodeValue(first - 1, before) == 1 && before[0] == x)
  {
    --first;
    node[1] = before[1];
  }
  return first > 0 || f->GetClamping() ? node[1] : 0.0;
}

} // namespace vdls

#endif
