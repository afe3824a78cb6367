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

vtkSmartPointer<vtkTextureObject> Make3D(
  vtkOpenGLRenderWindow* context, const int dims[3], bool half, bool linear, float* data)
{
  auto t = vtkSmartPointer<vtkTextureObject>::New();
  t->SetContext(context);
  t->SetInternalFormat(half ? GL_RGBA16F : GL_RGBA32F);
  t->SetFormat(GL_RGBA);
  t->SetDataType(GL_FLOAT);
  const int filter = linear ? vtkTextureObject::Linear : vtkTextureObject::Nearest;
  t->SetMinificationFilter(filter);
  t->SetMagnificationFilter(filter);
  t->SetWrapS(vtkTextureObject::ClampToEdge);
  t->SetWrapT(vtkTextureObject::ClampToEdge);
  t->SetWrapR(vtkTextureObject::ClampToEdge);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  const bool ok = t->Create3DFromRaw(dims[0], dims[1], dims[2], 4, VTK_FLOAT, data);
  return ok ? t : nullptr;
}
}

bool vtkVDLSGradientAtlasTexture::Update(vtkOpenGLRenderWindow* context, vtkDataArray* scalars,
  const int dims[3], const double valueToData[2], int brickSize,
  const std::vector<unsigned char>& occupancy, std::string& error)
{
  if (this->Atlas && this->Context == context && this->Array == scalars &&
    this->ArrayMTime == scalars->GetMTime() && this->Layout.BrickSize == brickSize &&
    this->Occupancy == occupancy)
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
    : this->Layout.Build(bytes.data(), dims, brickSize, occupancy, maxSize);
  if (!built)
  {
    error = "the visible bricks do not fit one 3D texture";
    return false;
  }
  const auto& b = this->Layout.Bricks;
  const int pageDims[3] = { b[0], b[1], b[2] };
  this->Pages = Make3D(context, pageDims, false, false, this->Layout.Pages.data());
  this->Atlas =
    Make3D(context, this->Layout.Dims.data(), this->Layout.Half, true, this->Layout.Texels.data());
  std::vector<float>().swap(this->Layout.Texels); // not needed once uploaded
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
