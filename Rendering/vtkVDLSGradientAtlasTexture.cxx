#include "vtkVDLSGradientAtlasTexture.h"

#include "vtkDataArray.h"
#include "vtkObjectFactory.h"
#include "vtkOpenGLRenderWindow.h"
#include "vtkTextureObject.h"
#include "vtk_glew.h"

#include <cmath>
#include <limits>

vtkStandardNewMacro(vtkVDLSGradientAtlasTexture);

vtkVDLSGradientAtlasTexture::vtkVDLSGradientAtlasTexture() = default;
vtkVDLSGradientAtlasTexture::~vtkVDLSGradientAtlasTexture() = default;

namespace
{
// The plain volume texture's values: 8-bit data as its (shifted) bytes, everything else as
// floats in texture units, non-finite as NaN.
template <typename T>
void TextureValues(const T* p, size_t n, const double valueToData[2],
  std::vector<unsigned char>& bytes, std::vector<float>& floats)
{
  if (sizeof(T) == 1)
  {
    bytes.resize(n);
    for (size_t i = 0; i < n; ++i)
    {
      bytes[i] = static_cast<unsigned char>(static_cast<double>(p[i]) - valueToData[1]);
    }
    return;
  }
  floats.resize(n);
  const double scale = 1.0 / valueToData[0];
  for (size_t i = 0; i < n; ++i)
  {
    const double v = static_cast<double>(p[i]);
    floats[i] = std::isfinite(v) ? static_cast<float>((v - valueToData[1]) * scale)
                                 : std::numeric_limits<float>::quiet_NaN();
  }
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
  if (this->Atlas && this->Context == context && this->Array == scalars &&
    this->ArrayMTime == scalars->GetMTime() && this->Layout.BrickSize == brickSize &&
    this->Occupancy == occupancy && this->Compact == compact)
  {
    return true;
  }
  this->ReleaseGraphicsResources(this->Context);
  const size_t n = static_cast<size_t>(dims[0]) * dims[1] * dims[2];
  std::vector<unsigned char> bytes;
  std::vector<float> floats;
  switch (scalars->GetDataType())
  {
    vtkTemplateMacro(TextureValues(
      static_cast<const VTK_TT*>(scalars->GetVoidPointer(0)), n, valueToData, bytes, floats));
    default:
      error = "unsupported scalar type";
      return false;
  }
  const int maxSize = std::max(1, vtkTextureObject::GetMaximumTextureSize3D(context));
  const bool built = bytes.empty()
    ? this->Layout.Build(floats.data(), dims, brickSize, occupancy, maxSize)
    : this->Layout.Build(bytes.data(), dims, brickSize, occupancy, maxSize, compact);
  if (!built)
  {
    error = "the visible bricks do not fit one 3D texture";
    return false;
  }
  const auto& b = this->Layout.Bricks;
  const int pageDims[3] = { b[0], b[1], b[2] };
  this->Pages = Make3D(context, pageDims, GL_RGBA32F, false, VTK_FLOAT, this->Layout.Pages.data());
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
