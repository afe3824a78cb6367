// SPDX-License-Identifier: BSD-3-Clause
#include "vtkVDLSGradientAtlasTexture.h"

#include "vtkDataArray.h"
#include "vtkObjectFactory.h"
#include "vtkOpenGLRenderWindow.h"
#include "vtkTextureObject.h"
#include "vtkVDLSVolumeTexture.h"
#include "vtk_glew.h"

vtkStandardNewMacro(vtkVDLSGradientAtlasTexture);

vtkVDLSGradientAtlasTexture::vtkVDLSGradientAtlasTexture() = default;
vtkVDLSGradientAtlasTexture::~vtkVDLSGradientAtlasTexture() = default;

namespace
{
// Calls f(value, bytes) with the plain volume texture's values read voxel by voxel: 8-bit
// data as its (shifted) bytes, everything else as floats in texture units.
template <typename T, typename F>
bool WithTextureValues(const T* p, const double valueToData[2], F&& f)
{
  const double offset = valueToData[1], scale = 1.0 / valueToData[0];
  if (sizeof(T) == 1)
  {
    return f([=](size_t i) { return static_cast<float>(p[i] - offset); }, true);
  }
  return f([=](size_t i)
    { return vtkVDLSVolumeTexture::ToTextureUnits(static_cast<double>(p[i]), offset, scale); },
    false);
}

vtkSmartPointer<vtkTextureObject> Make3D(vtkOpenGLRenderWindow* context, const int dims[3],
  int internalFormat, bool linear, int type, void* data)
{
  auto t = vtkSmartPointer<vtkTextureObject>::New();
  t->SetContext(context);
  t->SetInternalFormat(internalFormat);
  t->SetFormat(GL_RGBA);
  t->SetDataType(type == VTK_FLOAT ? GL_FLOAT : GL_UNSIGNED_BYTE);
  const int filter = linear ? vtkTextureObject::Linear : vtkTextureObject::Nearest;
  t->SetMinificationFilter(filter);
  t->SetMagnificationFilter(filter);
  t->SetWrapS(vtkTextureObject::ClampToEdge);
  t->SetWrapT(vtkTextureObject::ClampToEdge);
  t->SetWrapR(vtkTextureObject::ClampToEdge);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  const bool ok = t->Create3DFromRaw(dims[0], dims[1], dims[2], 4, type, data);
  return ok ? t : nullptr;
}
}

bool vtkVDLSGradientAtlasTexture::Update(vtkOpenGLRenderWindow* context, vtkDataArray* scalars,
  const int dims[3], const double valueToData[2], int brickSize,
  const std::vector<unsigned char>& occupancy, bool compact, std::string& error)
{
  const bool same = this->Atlas && this->Context == context && this->Array == scalars &&
    this->ArrayMTime == scalars->GetMTime() && this->Layout.BrickSize == brickSize &&
    this->Compact == compact;
  if (same && this->Occupancy == occupancy)
  {
    return true;
  }
  if (same && this->Refresh(scalars, dims, valueToData, occupancy))
  {
    return true;
  }
  this->ReleaseGraphicsResources(this->Context);
  const int maxSize = std::max(1, vtkTextureObject::GetMaximumTextureSize3D(context));
  bool built = false;
  switch (scalars->GetDataType())
  {
    vtkTemplateMacro(
      built = WithTextureValues(static_cast<const VTK_TT*>(scalars->GetVoidPointer(0)), valueToData,
        [&](auto value, bool bytes) {
          return this->Layout.BuildFrom(value, bytes, dims, brickSize, occupancy, maxSize, compact);
        }));
    default:
      error = "unsupported scalar type";
      return false;
  }
  if (!built)
  {
    error = "the visible bricks do not fit one 3D texture";
    return false;
  }
  this->UploadPages(context);
  const auto format = this->Layout.Format;
  this->Atlas = format == vdls::GradientAtlas::Byte8
    ? Make3D(context, this->Layout.Dims.data(), GL_RGBA8, true, VTK_UNSIGNED_CHAR,
        this->Layout.Bytes.data())
    : Make3D(context, this->Layout.Dims.data(),
        format == vdls::GradientAtlas::Half16 ? GL_RGBA16F : GL_RGBA32F, true, VTK_FLOAT,
        this->Layout.Texels.data());
  // Not needed once uploaded.
  std::vector<float>().swap(this->Layout.Texels);
  std::vector<unsigned char>().swap(this->Layout.Bytes);
  if (!this->Pages || !this->Atlas)
  {
    this->ReleaseGraphicsResources(context);
    error = "could not create the gradient atlas textures (out of texture memory?)";
    return false;
  }
  this->Context = context;
  this->Array = scalars;
  this->ArrayMTime = scalars->GetMTime();
  this->Occupancy = occupancy;
  this->Compact = compact;
  ++this->NumberOfBuilds;
  return true;
}

bool vtkVDLSGradientAtlasTexture::Refresh(vtkDataArray* scalars, const int dims[3],
  const double valueToData[2], const std::vector<unsigned char>& occupancy)
{
  bool ok = false;
  switch (scalars->GetDataType())
  {
    vtkTemplateMacro(
      ok = WithTextureValues(static_cast<const VTK_TT*>(scalars->GetVoidPointer(0)), valueToData,
        [&](auto value, bool) { return this->Layout.RefreshFrom(value, dims, occupancy); }));
  }
  if (!ok)
  {
    return false;
  }
  // The newly visible bricks into their slots, and all pages again (a few kilobytes).
  const int e = this->Layout.BrickSize + 1;
  const size_t block = 4 * static_cast<size_t>(e) * e * e;
  const bool bytes = this->Layout.Format == vdls::GradientAtlas::Byte8;
  this->Atlas->Bind();
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  for (size_t n = 0; n < this->Layout.BlockSlots.size(); ++n)
  {
    const std::array<int, 3> o = this->Layout.SlotOrigin(this->Layout.BlockSlots[n]);
    glTexSubImage3D(GL_TEXTURE_3D, 0, o[0], o[1], o[2], e, e, e, GL_RGBA,
      bytes ? GL_UNSIGNED_BYTE : GL_FLOAT,
      bytes ? static_cast<const void*>(&this->Layout.BlockBytes[block * n])
            : static_cast<const void*>(&this->Layout.BlockTexels[block * n]));
  }
  this->Atlas->Deactivate();
  std::vector<float>().swap(this->Layout.BlockTexels);
  std::vector<unsigned char>().swap(this->Layout.BlockBytes);
  if (!this->UploadPages(this->Context))
  {
    return false;
  }
  this->Occupancy = occupancy;
  ++this->NumberOfRefreshes;
  return true;
}

bool vtkVDLSGradientAtlasTexture::UploadPages(vtkOpenGLRenderWindow* context)
{
  if (this->Pages)
  {
    this->Pages->ReleaseGraphicsResources(context);
  }
  const auto& b = this->Layout.Bricks;
  const int pageDims[3] = { b[0], b[1], b[2] };
  this->Pages = Make3D(context, pageDims, GL_RGBA32F, false, VTK_FLOAT, this->Layout.Pages.data());
  return this->Pages != nullptr;
}

void vtkVDLSGradientAtlasTexture::ReleaseGraphicsResources(vtkWindow* window)
{
  for (auto* t : { &this->Pages, &this->Atlas })
  {
    if (*t && window)
    {
      (*t)->ReleaseGraphicsResources(window);
    }
    *t = nullptr;
  }
  this->Array = nullptr;
  this->Context = nullptr;
}

void vtkVDLSGradientAtlasTexture::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "StoredBricks: " << this->Layout.NumberOfStoredBricks << "\n";
  os << indent << "NumberOfBuilds: " << this->NumberOfBuilds << "\n";
}
