// SPDX-License-Identifier: BSD-3-Clause
#include "vtkVDLSVolumeTexture.h"

#include "vtkDataArray.h"
#include "vtkImageData.h"
#include "vtkObjectFactory.h"
#include "vtkOpenGLRenderWindow.h"
#include "vtkTextureObject.h"
#include "vtk_glew.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

vtkStandardNewMacro(vtkVDLSVolumeTexture);

vtkVDLSVolumeTexture::vtkVDLSVolumeTexture() = default;
vtkVDLSVolumeTexture::~vtkVDLSVolumeTexture() = default;

namespace
{
template <typename T>
void FiniteRange(const T* p, size_t n, double range[2])
{
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (size_t i = 0; i < n; ++i)
  {
    const double v = static_cast<double>(p[i]);
    if (std::isfinite(v))
    {
      lo = v < lo ? v : lo;
      hi = v > hi ? v : hi;
    }
  }
  if (!(hi >= lo))
  {
    lo = hi = 0.0;
  }
  range[0] = lo;
  range[1] = hi;
}

template <typename T>
void Normalise(const T* p, size_t n, double lo, double scale, std::vector<float>& out)
{
  out.resize(n);
  for (size_t i = 0; i < n; ++i)
  {
    out[i] = vtkVDLSVolumeTexture::ToTextureUnits(static_cast<double>(p[i]), lo, scale);
  }
}
}

bool vtkVDLSVolumeTexture::Update(vtkOpenGLRenderWindow* context, vtkImageData* image,
  vtkDataArray* scalars, std::string& error, bool upload, bool cells)
{
  if ((this->Texture || !upload) && this->UploadedArray == scalars &&
    this->UploadedArrayMTime == scalars->GetMTime() && this->UploadedContext == context &&
    this->UploadedCells == cells)
  {
    return true;
  }
  int dims[3];
  image->GetDimensions(dims);
  if (cells)
  {
    for (int& d : dims)
    {
      d = std::max(d - 1, 1); // one texel per cell
    }
  }
  const int maxSize = vtkTextureObject::GetMaximumTextureSize3D(context);
  if (maxSize > 0 && (dims[0] > maxSize || dims[1] > maxSize || dims[2] > maxSize))
  {
    error = "the volume (" + std::to_string(dims[0]) + "x" + std::to_string(dims[1]) + "x" +
      std::to_string(dims[2]) + ") exceeds this context's 3D texture size limit of " +
      std::to_string(maxSize) + " texels per axis";
    return false;
  }
  if (!this->Texture)
  {
    this->Texture = vtkSmartPointer<vtkTextureObject>::New();
  }
  this->Texture->SetContext(context);
  const size_t n = static_cast<size_t>(dims[0]) * dims[1] * dims[2];
  const int type = scalars->GetDataType();
  void* raw = scalars->GetVoidPointer(0);
  bool ok = false;
  std::vector<unsigned char> bytes;
  std::vector<unsigned short> shorts;
  std::vector<float> floats;
  this->Texture->SetWrapS(vtkTextureObject::ClampToEdge);
  this->Texture->SetWrapT(vtkTextureObject::ClampToEdge);
  this->Texture->SetWrapR(vtkTextureObject::ClampToEdge);
  this->Texture->SetMinificationFilter(vtkTextureObject::Linear);
  this->Texture->SetMagnificationFilter(vtkTextureObject::Linear);
  this->Texture->ReleaseGraphicsResources(context);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  switch (type)
  {
    case VTK_UNSIGNED_CHAR:
    case VTK_SIGNED_CHAR:
    case VTK_CHAR:
    {
      const bool isSigned =
        type == VTK_SIGNED_CHAR || (type == VTK_CHAR && VTK_TYPE_CHAR_IS_SIGNED);
      const unsigned char* src = static_cast<const unsigned char*>(raw);
      if (isSigned && upload)
      {
        bytes.resize(n);
        const signed char* s = static_cast<const signed char*>(raw);
        for (size_t i = 0; i < n; ++i)
        {
          bytes[i] = static_cast<unsigned char>(s[i] + 128);
        }
        src = bytes.data();
      }
      this->Texture->SetInternalFormat(GL_R8);
      this->Texture->SetFormat(GL_RED);
      this->Texture->SetDataType(GL_UNSIGNED_BYTE);
      ok = !upload ||
        this->Texture->Create3DFromRaw(
          dims[0], dims[1], dims[2], 1, VTK_UNSIGNED_CHAR, const_cast<unsigned char*>(src));
      this->ValueToData[0] = 255.0;
      this->ValueToData[1] = isSigned ? -128.0 : 0.0;
      this->TextureBytes = n;
      break;
    }
    case VTK_UNSIGNED_SHORT:
    case VTK_SHORT:
    {
      const unsigned short* src = static_cast<const unsigned short*>(raw);
      if (type == VTK_SHORT)
      {
        shorts.resize(n);
        const short* s = static_cast<const short*>(raw);
        for (size_t i = 0; i < n; ++i)
        {
          shorts[i] = static_cast<unsigned short>(s[i] + 32768);
        }
        src = shorts.data();
      }
      this->Texture->SetInternalFormat(GL_R16);
      this->Texture->SetFormat(GL_RED);
      this->Texture->SetDataType(GL_UNSIGNED_SHORT);
      ok = !upload ||
        this->Texture->Create3DFromRaw(
          dims[0], dims[1], dims[2], 1, VTK_UNSIGNED_SHORT, const_cast<unsigned short*>(src));
      this->ValueToData[0] = 65535.0;
      this->ValueToData[1] = type == VTK_SHORT ? -32768.0 : 0.0;
      this->TextureBytes = 2 * n;
      break;
    }
    default:
    {
      double range[2];
      switch (type)
      {
        vtkTemplateMacro(FiniteRange(static_cast<const VTK_TT*>(raw), n, range));
        default:
          error = std::string("unsupported scalar type ") + scalars->GetDataTypeAsString();
          return false;
      }
      const double width = range[1] > range[0] ? range[1] - range[0] : 1.0;
      if (upload)
      {
        switch (type)
        {
          vtkTemplateMacro(
            Normalise(static_cast<const VTK_TT*>(raw), n, range[0], 1.0 / width, floats));
        }
      }
      this->Texture->SetInternalFormat(GL_R32F);
      this->Texture->SetFormat(GL_RED);
      this->Texture->SetDataType(GL_FLOAT);
      ok = !upload ||
        this->Texture->Create3DFromRaw(dims[0], dims[1], dims[2], 1, VTK_FLOAT, floats.data());
      this->ValueToData[0] = width;
      this->ValueToData[1] = range[0];
      this->DataRange[0] = range[0];
      this->DataRange[1] = range[1];
      this->TextureBytes = 4 * n;
      break;
    }
  }
  if (!ok)
  {
    error = "could not create the 3D texture (out of texture memory?)";
    this->TextureBytes = 0;
    return false;
  }
  if (this->TextureBytes < 4 * n)
  {
    double* r = scalars->GetRange(0);
    this->DataRange[0] = r[0];
    this->DataRange[1] = r[1];
  }
  this->UploadedArray = scalars;
  this->UploadedArrayMTime = scalars->GetMTime();
  this->UploadedContext = context;
  this->UploadedCells = cells;
  if (upload)
  {
    ++this->NumberOfUploads;
  }
  else
  {
    this->ReleaseTexture();
  }
  return true;
}

void vtkVDLSVolumeTexture::ReleaseTexture()
{
  if (this->Texture)
  {
    this->Texture->ReleaseGraphicsResources(this->UploadedContext);
    this->Texture = nullptr;
  }
  this->TextureBytes = 0;
}

void vtkVDLSVolumeTexture::ReleaseGraphicsResources(vtkWindow* window)
{
  if (this->Texture)
  {
    this->Texture->ReleaseGraphicsResources(window);
  }
  this->Texture = nullptr;
  this->UploadedArray = nullptr;
  this->UploadedContext = nullptr;
  this->TextureBytes = 0;
}

void vtkVDLSVolumeTexture::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "TextureBytes: " << this->TextureBytes << "\n";
  os << indent << "NumberOfUploads: " << this->NumberOfUploads << "\n";
}
