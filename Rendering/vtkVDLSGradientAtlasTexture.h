// SPDX-License-Identifier: BSD-3-Clause
/**
 * @class   vtkVDLSGradientAtlasTexture
 * @brief   The visible bricks, value and gradient per texel, as 3D textures (see
 *          vdlsGradientAtlas.h): what shaded composite layer passes read instead of the
 *          plain volume, one filtered read per sample instead of seven.
 *
 * Two or three textures: the pages (RGBA32F, one texel per brick, two when compact: atlas
 * slot or empty, value and gradient scales) and the atlas (compact: RGB10_A2 gradients and
 * an R16 value texture beside them, for every type; exact: RGBA16F for
 * 8-bit data, RGBA32F for the others), uploaded one layer of slots at a time (the host holds
 * one layer). Rebuilt when the data,
 * the brick size or the visible bricks change, i.e. on transfer-function edits that change
 * which bricks show; the voxels are read again only inside visible bricks. A change of the
 * visible bricks alone refreshes in place when the free slots allow: newly visible bricks
 * are written into free slots, bricks no longer visible keep theirs (their pages say
 * empty), so that transfer-function edits upload only what appears.
 */
#ifndef vtkVDLSGradientAtlasTexture_h
#define vtkVDLSGradientAtlasTexture_h

#include "vtkObject.h"
#include "vtkSmartPointer.h" // For the textures

#include "vdlsGradientAtlas.h" // For the layout

#include <string> // For the error text
#include <vector> // For the occupancy

class vtkDataArray;
class vtkOpenGLRenderWindow;
class vtkTextureObject;
class vtkWindow;

class vtkVDLSGradientAtlasTexture : public vtkObject
{
public:
  static vtkVDLSGradientAtlasTexture* New();
  vtkTypeMacro(vtkVDLSGradientAtlasTexture, vtkObject);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  /**
   * Builds and uploads the atlas of the bricks `occupancy` marks visible, from `scalars`
   * (dims, one component) mapped to texture units by `valueToData` (data = texture value *
   * [0] + [1]), unless the same inputs are resident; `compact`: 6 bytes a texel (value and
   * gradients quantised per brick, Short10) instead of 8 (8-bit data) or 16, exact. At most
   * `maxBytes` of texture (pages and atlas; without the spare slots if need be): above it,
   * false with `overBudget` set and nothing held. False (and `error`) when it does not fit
   * the 3D texture size or cannot be created.
   */
  bool Update(vtkOpenGLRenderWindow* context, vtkDataArray* scalars, const int dims[3],
    const double valueToData[2], int brickSize, const std::vector<unsigned char>& occupancy,
    bool compact, double maxBytes, bool& overBudget, std::string& error);

  vtkTextureObject* GetPages() const { return this->Pages; }
  vtkTextureObject* GetAtlas() const { return this->Atlas; }
  /** Short10: the values (R16), in the atlas's layout; otherwise null. */
  vtkTextureObject* GetValues() const { return this->Values; }
  const vdls::GradientAtlas& GetLayout() const { return this->Layout; }
  size_t GetTextureBytes() const { return this->Atlas ? this->Layout.TextureBytes() : 0; }
  int GetNumberOfBuilds() const { return this->NumberOfBuilds; }
  int GetNumberOfRefreshes() const { return this->NumberOfRefreshes; }

  void ReleaseGraphicsResources(vtkWindow* window);

protected:
  vtkVDLSGradientAtlasTexture();
  ~vtkVDLSGradientAtlasTexture() override;

private:
  vtkVDLSGradientAtlasTexture(const vtkVDLSGradientAtlasTexture&) = delete;
  void operator=(const vtkVDLSGradientAtlasTexture&) = delete;

  vdls::GradientAtlas Layout;
  vtkSmartPointer<vtkTextureObject> Pages;
  vtkSmartPointer<vtkTextureObject> Atlas;
  vtkSmartPointer<vtkTextureObject> Values;
  vtkOpenGLRenderWindow* Context = nullptr;
  vtkDataArray* Array = nullptr;
  vtkMTimeType ArrayMTime = 0;
  std::vector<unsigned char> Occupancy;
  bool Compact = false;
  /** What was last found over budget (not planned again each frame). */
  struct Rejected
  {
    vtkDataArray* Array = nullptr; // compared, never dereferenced
    vtkMTimeType ArrayMTime = 0;
    int BrickSize = 0;
    bool Compact = false;
    double MaxBytes = 0;
    std::vector<unsigned char> Occupancy;
  } OverBudget;
  int NumberOfBuilds = 0;
  int NumberOfRefreshes = 0;

  bool Refresh(vtkDataArray* scalars, const int dims[3], const double valueToData[2],
    const std::vector<unsigned char>& occupancy);
  /** Plans, creates and fills the atlas in `format`; 0 done, 1 over budget, 2 a NaN stopped
   * Short10, 3 failed (`error`). */
  int Build(vtkOpenGLRenderWindow* context, vtkDataArray* scalars, const int dims[3],
    const double valueToData[2], int brickSize, const std::vector<unsigned char>& occupancy,
    vdls::GradientAtlas::Encoding format, double maxBytes, std::string& error);
  bool UploadPages(vtkOpenGLRenderWindow* context);
};

#endif
