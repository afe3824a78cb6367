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
  int internalFormat, int format, int type, bool linear, void* data)
{
  auto t = vtkSmartPointer<vtkTextureObject>::New();
  t->SetContext(context);
  t->SetInternalFormat(internalFormat);
  t->SetFormat(format);
  t->SetDataType(type);
  const int filter = linear ? vtkTextureObject::Linear : vtkTextureObject::Nearest;
  t->SetMinificationFilter(filter);
  t->SetMagnificationFilter(filter);
  t->SetWrapS(vtkTextureObject::ClampToEdge);
  t->SetWrapT(vtkTextureObject::ClampToEdge);
  t->SetWrapR(vtkTextureObject::ClampToEdge);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  const int components = format == GL_RED ? 1 : 4;
  const int vtkType = type == GL_FLOAT
    ? VTK_FLOAT
    : (type == GL_UNSIGNED_BYTE
          ? VTK_UNSIGNED_CHAR
          : (type == GL_UNSIGNED_SHORT ? VTK_UNSIGNED_SHORT : VTK_UNSIGNED_INT));
  const bool ok = t->Create3DFromRaw(dims[0], dims[1], dims[2], components, vtkType, data);
  return ok ? t : nullptr;
}

// GL internal format, format and type of the atlas's main plane.
void MainFormat(vdls::GradientAtlas::Encoding e, int& internal, int& format, int& type)
{
  format = GL_RGBA;
  switch (e)
  {
    case vdls::GradientAtlas::Short10:
      internal = GL_RGB10_A2;
      type = GL_UNSIGNED_INT_2_10_10_10_REV;
      break;
    case vdls::GradientAtlas::Half16:
      internal = GL_RGBA16F;
      type = GL_FLOAT;
      break;
    default:
      internal = GL_RGBA32F;
      type = GL_FLOAT;
      break;
  }
}

// Uploads texels [x, x + w) x [y, y + h) x [z, z + d) of `t` from `data`.
void SubImage(vtkTextureObject* t, int format, int type, const int origin[3], int w, int h, int d,
  const void* data)
{
  t->Bind();
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  glTexSubImage3D(GL_TEXTURE_3D, 0, origin[0], origin[1], origin[2], w, h, d, format, type, data);
  t->Deactivate();
}
}

bool vtkVDLSGradientAtlasTexture::Update(vtkOpenGLRenderWindow* context, vtkDataArray* scalars,
  const int dims[3], const double valueToData[2], int brickSize,
  const std::vector<unsigned char>& occupancy, bool compact, double maxBytes, bool& overBudget,
  std::string& error)
{
  overBudget = false;
  const bool same = this->Atlas && this->Context == context && this->Array == scalars &&
    this->ArrayMTime == scalars->GetMTime() && this->Layout.BrickSize == brickSize &&
    this->Compact == compact;
  const bool fits = static_cast<double>(this->Layout.TextureBytes()) <= maxBytes;
  if (same && fits && this->Occupancy == occupancy)
  {
    return true;
  }
  if (same && fits && this->Refresh(scalars, dims, valueToData, occupancy))
  {
    return true;
  }
  this->ReleaseGraphicsResources(this->Context);
  const Rejected& r = this->OverBudget;
  if (r.Array == scalars && r.ArrayMTime == scalars->GetMTime() && r.BrickSize == brickSize &&
    r.Compact == compact && maxBytes <= r.MaxBytes && r.Occupancy == occupancy)
  {
    overBudget = true;
    return false;
  }
  const bool bytes = scalars->GetDataTypeSize() == 1;
  const auto exact = bytes ? vdls::GradientAtlas::Half16 : vdls::GradientAtlas::Float32;
  // Compact: 16-bit values and 10-bit gradients on per-brick scales for every type (bytes
  // quantised the small gradients of a brick that also holds steep ones: dark rims where a
  // value saturates, clipped blobs 40.6 dB from the float64 reference, 55.3 now).
  const auto quantised = vdls::GradientAtlas::Short10;
  int built = this->Build(context, scalars, dims, valueToData, brickSize, occupancy,
    compact ? quantised : exact, maxBytes, error);
  if (built == 2)
  {
    built = this->Build(
      context, scalars, dims, valueToData, brickSize, occupancy, exact, maxBytes, error);
  }
  if (built == 1)
  {
    this->OverBudget =
      Rejected{ scalars, scalars->GetMTime(), brickSize, compact, maxBytes, occupancy };
    overBudget = true;
    error = "the atlas would take more texture memory than allowed";
  }
  if (built != 0)
  {
    this->ReleaseGraphicsResources(context);
    this->Layout = vdls::GradientAtlas();
    return false;
  }
  this->OverBudget = Rejected();
  this->Context = context;
  this->Array = scalars;
  this->ArrayMTime = scalars->GetMTime();
  this->Occupancy = occupancy;
  this->Compact = compact;
  ++this->NumberOfBuilds;
  return true;
}

int vtkVDLSGradientAtlasTexture::Build(vtkOpenGLRenderWindow* context, vtkDataArray* scalars,
  const int dims[3], const double valueToData[2], int brickSize,
  const std::vector<unsigned char>& occupancy, vdls::GradientAtlas::Encoding format,
  double maxBytes, std::string& error)
{
  this->ReleaseGraphicsResources(context);
  const int maxSize = std::max(1, vtkTextureObject::GetMaximumTextureSize3D(context));
  const bool bytes = scalars->GetDataTypeSize() == 1;
  const float unit = bytes ? 1.0f / 255.0f : 1.0f;
  vdls::GradientAtlas& layout = this->Layout;
  // With room for later edits if the budget allows, else without.
  bool planned = layout.Plan(dims, brickSize, occupancy, maxSize, format, unit, true);
  if (planned && static_cast<double>(layout.TextureBytes()) > maxBytes)
  {
    planned = layout.Plan(dims, brickSize, occupancy, maxSize, format, unit, false);
  }
  if (!planned)
  {
    error = "the visible bricks do not fit one 3D texture";
    return 3;
  }
  if (static_cast<double>(layout.TextureBytes()) > maxBytes)
  {
    return 1;
  }
  int internal, glFormat, glType;
  MainFormat(format, internal, glFormat, glType);
  this->Atlas = Make3D(context, layout.Dims.data(), internal, glFormat, glType, true, nullptr);
  if (format == vdls::GradientAtlas::Short10)
  {
    this->Values =
      Make3D(context, layout.Dims.data(), GL_R16, GL_RED, GL_UNSIGNED_SHORT, true, nullptr);
  }
  if (!this->Atlas || (format == vdls::GradientAtlas::Short10 && !this->Values))
  {
    error = "could not create the gradient atlas texture (out of texture memory?)";
    return 3;
  }
  // One layer of slots at a time: encoded, uploaded, its memory reused for the next.
  const size_t texels = layout.LayerTexels();
  std::vector<unsigned char> main(texels * layout.MainBytes());
  std::vector<unsigned char> values(texels * layout.ValueBytes());
  const int e = layout.BrickSize + 1;
  bool ok = true;
  for (int z = 0; z < layout.NumberOfLayers() && ok; ++z)
  {
    std::fill(main.begin(), main.end(), 0);
    std::fill(values.begin(), values.end(), 0);
    switch (scalars->GetDataType())
    {
      vtkTemplateMacro(
        ok = WithTextureValues(static_cast<const VTK_TT*>(scalars->GetVoidPointer(0)), valueToData,
          [&](auto value, bool)
          { return layout.EncodeLayer(value, dims, z, main.data(), values.data()); }));
      default:
        error = "unsupported scalar type";
        return 3;
    }
    if (ok)
    {
      const int origin[3] = { 0, 0, z * e };
      SubImage(
        this->Atlas, glFormat, glType, origin, layout.Dims[0], layout.Dims[1], e, main.data());
      if (this->Values)
      {
        SubImage(this->Values, GL_RED, GL_UNSIGNED_SHORT, origin, layout.Dims[0], layout.Dims[1], e,
          values.data());
      }
    }
  }
  if (!ok)
  {
    return 2; // a NaN in a brick: levels cannot hold it
  }
  if (!this->UploadPages(context))
  {
    error = "could not create the gradient atlas pages (out of texture memory?)";
    return 3;
  }
  return 0;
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
  const vdls::GradientAtlas& layout = this->Layout;
  const int e = layout.BrickSize + 1;
  const size_t texels = static_cast<size_t>(e) * e * e;
  int internal, glFormat, glType;
  MainFormat(layout.Format, internal, glFormat, glType);
  for (size_t n = 0; n < layout.BlockSlots.size(); ++n)
  {
    const std::array<int, 3> o = layout.SlotOrigin(layout.BlockSlots[n]);
    SubImage(this->Atlas, glFormat, glType, o.data(), e, e, e,
      &layout.BlockMain[texels * layout.MainBytes() * n]);
    if (this->Values)
    {
      SubImage(this->Values, GL_RED, GL_UNSIGNED_SHORT, o.data(), e, e, e,
        &layout.BlockValues[texels * layout.ValueBytes() * n]);
    }
  }
  std::vector<unsigned char>().swap(this->Layout.BlockMain);
  std::vector<unsigned char>().swap(this->Layout.BlockValues);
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
  const int pageDims[3] = { b[0] * this->Layout.PageFloats() / 4, b[1], b[2] };
  this->Pages =
    Make3D(context, pageDims, GL_RGBA32F, GL_RGBA, GL_FLOAT, false, this->Layout.Pages.data());
  return this->Pages != nullptr;
}

void vtkVDLSGradientAtlasTexture::ReleaseGraphicsResources(vtkWindow* window)
{
  for (auto* t : { &this->Pages, &this->Atlas, &this->Values })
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
