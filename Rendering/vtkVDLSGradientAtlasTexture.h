// SPDX-License-Identifier: BSD-3-Clause
/**
 * @class   vtkVDLSGradientAtlasTexture
 * @brief   The visible bricks, value and gradient per texel, as 3D textures (see
 *          vdlsGradientAtlas.h): what shaded composite layer passes read instead of the
 *          plain volume, one filtered read per sample instead of seven.
 *
 * Two textures: the pages (one RGBA32F texel per brick: atlas slot or empty, gradient
 * scales) and the atlas (for 8-bit data RGBA16F, or RGBA8 when compact; RGBA32F otherwise). Rebuilt when the data,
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
   * [0] + [1]), unless the same inputs are resident; `compact`: 4 bytes a texel for 8-bit
   * data (gradients quantised per brick) instead of 8 (exact). False (and `error`) when it
   * does not fit.
   */
  bool Update(vtkOpenGLRenderWindow* context, vtkDataArray* scalars, const int dims[3],
    const double valueToData[2], int brickSize, const std::vector<unsigned char>& occupancy,
    bool compact, std::string& error);

  vtkTextureObject* GetPages() const { return this->Pages; }
  vtkTextureObject* GetAtlas() const { return this->Atlas; }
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
  vtkOpenGLRenderWindow* Context = nullptr;
  vtkDataArray* Array = nullptr;
  vtkMTimeType ArrayMTime = 0;
  std::vector<unsigned char> Occupancy;
  bool Compact = false;
  int NumberOfBuilds = 0;
  int NumberOfRefreshes = 0;

  bool Refresh(vtkDataArray* scalars, const int dims[3], const double valueToData[2],
    const std::vector<unsigned char>& occupancy);
  bool UploadPages(vtkOpenGLRenderWindow* context);
};

#endif
