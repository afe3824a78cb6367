// SPDX-License-Identifier: BSD-3-Clause
/**
 * @class   vtkVDLSVolumeTexture
 * @brief   The scalar volume as a 3D texture, uploaded once per change of the data.
 *
 * 8-bit data goes up as R8, 16-bit as R16 (signed types shifted to unsigned), everything
 * else as R32F normalised to the finite scalar range with NaN and infinities stored as NaN
 * (the layer pass skips them); 2 to 4 components as RG, RGB, RGBA of the same kind, each
 * float component over its own range. GetValueToData() maps a texture value back to data
 * units.
 * No gradient volume is kept: gradients are computed on the fly only when shading or
 * gradient opacity asks for them.
 *
 * Data that must be converted (signed to unsigned, other types to float) goes up a slab of
 * slices at a time, so that the host never holds a converted copy of the whole volume.
 *
 * It does not resample: a box beyond the context's 3D texture size is an error (the mapper
 * partitions such volumes, vdlsPartitions.h).
 */
#ifndef vtkVDLSVolumeTexture_h
#define vtkVDLSVolumeTexture_h

#include "vtkObject.h"
#include "vtkSmartPointer.h" // For the texture
#include "vtkTimeStamp.h"    // For upload time

#include <array>  // For the box
#include <cmath>  // For isfinite
#include <limits> // For NaN
#include <string> // For the error text

class vtkDataArray;
class vtkImageData;
class vtkOpenGLRenderWindow;
class vtkTextureObject;
class vtkWindow;

class vtkVDLSVolumeTexture : public vtkObject
{
public:
  static vtkVDLSVolumeTexture* New();
  vtkTypeMacro(vtkVDLSVolumeTexture, vtkObject);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  /**
   * Uploads `scalars` (1 to 4 components: point data of `image`, or with `cells` its cell data,
   * one texel per cell) unless the same array, unmodified, is already resident in this
   * context. With `upload` false only the value mapping and the range are brought up to
   * date (for passes that read the volume from elsewhere, such as the gradient atlas). With
   * `box` (texels [box[0..2], box[3..5]) of the volume) only that box goes up: a partition
   * of a volume too big for one texture; the value mapping stays the whole volume's. On
   * failure returns false and sets `error`.
   */
  bool Update(vtkOpenGLRenderWindow* context, vtkImageData* image, vtkDataArray* scalars,
    std::string& error, bool upload = true, bool cells = false, const int* box = nullptr);

  /** Frees the texture, keeping the value mapping and range. */
  void ReleaseTexture();

  vtkTextureObject* GetTexture() const { return this->Texture; }

  /** Component `c`'s data value = texture value * [0] + [1]. */
  const double* GetValueToData(int c = 0) const { return this->ValueToData[c]; }

  /** Finite range of component `c` of the data. */
  const double* GetDataRange(int c = 0) const { return this->DataRange[c]; }

  /** Components of the array last updated (1 to 4). */
  int GetNumberOfComponents() const { return this->NumberOfComponents; }

  /**
   * A float texel of data value `v`: (v - lo) * inverseWidth over the finite range [lo, lo +
   * 1 / inverseWidth], non-finite as NaN. Other textures that hold the volume in the same
   * units (the gradient atlas) convert with it.
   */
  static float ToTextureUnits(double v, double lo, double inverseWidth)
  {
    return std::isfinite(v) ? static_cast<float>((v - lo) * inverseWidth)
                            : std::numeric_limits<float>::quiet_NaN();
  }

  /** Texels per axis of a volume of `points` points: one per point, or per cell. */
  static void TexelDims(const int points[3], bool cells, int texels[3])
  {
    for (int a = 0; a < 3; ++a)
    {
      texels[a] = cells && points[a] > 1 ? points[a] - 1 : points[a];
    }
  }

  /** Bytes per value of the texture for data of VTK type `type`: 1, 2 or 4. */
  static int BytesPerValue(int type)
  {
    return type == VTK_UNSIGNED_CHAR || type == VTK_SIGNED_CHAR || type == VTK_CHAR
      ? 1
      : (type == VTK_UNSIGNED_SHORT || type == VTK_SHORT ? 2 : 4);
  }

  /** Bytes of texture memory held. */
  size_t GetTextureBytes() const { return this->TextureBytes; }

  /** Number of uploads so far (tests check that an unchanged volume is not re-uploaded). */
  int GetNumberOfUploads() const { return this->NumberOfUploads; }

  void ReleaseGraphicsResources(vtkWindow* window);

protected:
  vtkVDLSVolumeTexture();
  ~vtkVDLSVolumeTexture() override;

private:
  vtkVDLSVolumeTexture(const vtkVDLSVolumeTexture&) = delete;
  void operator=(const vtkVDLSVolumeTexture&) = delete;

  vtkSmartPointer<vtkTextureObject> Texture;
  vtkDataArray* UploadedArray = nullptr;
  vtkMTimeType UploadedArrayMTime = 0;
  vtkOpenGLRenderWindow* UploadedContext = nullptr;
  bool UploadedCells = false;
  std::array<int, 6> UploadedBox = { { 0, 0, 0, 0, 0, 0 } };
  double ValueToData[4][2] = { { 1.0, 0.0 }, { 1.0, 0.0 }, { 1.0, 0.0 }, { 1.0, 0.0 } };
  double DataRange[4][2] = { { 0.0, 1.0 }, { 0.0, 1.0 }, { 0.0, 1.0 }, { 0.0, 1.0 } };
  int NumberOfComponents = 1;
  size_t TextureBytes = 0;
  int NumberOfUploads = 0;
};

#endif
