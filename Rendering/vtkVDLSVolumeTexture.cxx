// SPDX-License-Identifier: BSD-3-Clause
#include "vtkVDLSVolumeTexture.h"

#include "vtkDataArray.h"
#include "vtkImageData.h"
#include "vtkObjectFactory.h"
#include "vtkOpenGLRenderWindow.h"
#include "vtkTextureObject.h"
#include "vtk_glew.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <vector>

vtkStandardNewMacro(vtkVDLSVolumeTexture);

vtkVDLSVolumeTexture::vtkVDLSVolumeTexture() = default;
vtkVDLSVolumeTexture::~vtkVDLSVolumeTexture() = default;

namespace
{
template <typename T>
void FiniteRange(const T* p, size_t n, int stride, int c, double range[2])
{
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (size_t i = 0; i < n; ++i)
  {
    const double v = static_cast<double>(p[i * stride + c]);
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

// The range of component `c` of 8- or 16-bit integers, as vtkDataArray::GetRange gives it, in
// one tight pass (VTK 9.2's takes 0.6 s for 256^3 bytes here, this one under 0.01 s: it is
// paid again at every time step).
template <typename T>
void IntegerRange(const T* p, size_t n, int stride, int c, double range[2])
{
  T lo = p[c], hi = p[c];
  if (stride == 1)
  {
    for (size_t i = 0; i < n; ++i)
    {
      lo = p[i] < lo ? p[i] : lo;
      hi = p[i] > hi ? p[i] : hi;
    }
  }
  else
  {
    for (size_t i = 0; i < n; ++i)
    {
      const T v = p[i * stride + c];
      lo = v < lo ? v : lo;
      hi = v > hi ? v : hi;
    }
  }
  range[0] = static_cast<double>(lo);
  range[1] = static_cast<double>(hi);
}

// Each component over its own finite range (x = value * width + lo), interleaved: values
// [begin, end) into out.
template <typename T>
void Normalise(
  const T* p, size_t begin, size_t end, int stride, const double (*range)[2], float* out)
{
  for (int c = 0; c < stride; ++c)
  {
    const double width = range[c][1] > range[c][0] ? range[c][1] - range[c][0] : 1.0;
    const double lo = range[c][0], inverse = 1.0 / width;
    for (size_t i = begin + c; i < end; i += stride)
    {
      out[i - begin] = vtkVDLSVolumeTexture::ToTextureUnits(static_cast<double>(p[i]), lo, inverse);
    }
  }
}

// Creates the texture of the texels box [lo, hi) of a volume of `dims` texels and fills it a
// slab of slices at a time (about 16 MB each): convert(begin, end, out) writes the values
// [begin, end) of the volume as T (a row of the box at a time, or a slab when rows are whole).
template <typename T, typename F>
bool UploadSlabs(vtkTextureObject* t, const int dims[3], const int box[6], int comps, int vtkType,
  GLenum format, GLenum glType, F convert)
{
  const int size[3] = { box[3] - box[0], box[4] - box[1], box[5] - box[2] };
  if (!t->Create3DFromRaw(size[0], size[1], size[2], comps, vtkType, nullptr))
  {
    return false;
  }
  const size_t row = static_cast<size_t>(size[0]) * comps;
  const size_t slice = row * size[1];
  const bool wholeRows = size[0] == dims[0] && size[1] == dims[1];
  const int per = static_cast<int>(
    std::max<size_t>(1, std::min<size_t>(size[2], (size_t(16) << 20) / (slice * sizeof(T)))));
  std::vector<T> buffer(slice * per);
  t->Bind();
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  const size_t dimRow = static_cast<size_t>(dims[0]) * comps;
  const size_t dimSlice = dimRow * dims[1];
  for (int k0 = 0; k0 < size[2]; k0 += per)
  {
    const int k1 = std::min(size[2], k0 + per);
    if (wholeRows)
    {
      convert(dimSlice * (box[2] + k0), dimSlice * (box[2] + k1), buffer.data());
    }
    else
    {
      for (int k = k0; k < k1; ++k)
      {
        for (int j = 0; j < size[1]; ++j)
        {
          const size_t b =
            dimSlice * (box[2] + k) + dimRow * (box[1] + j) + static_cast<size_t>(box[0]) * comps;
          convert(b, b + row, buffer.data() + slice * (k - k0) + row * j);
        }
      }
    }
    glTexSubImage3D(
      GL_TEXTURE_3D, 0, 0, 0, k0, size[0], size[1], k1 - k0, format, glType, buffer.data());
  }
  t->Deactivate();
  return true;
}

// A converter for UploadSlabs: values [b, e) of `s` shifted by `shift` (signed to unsigned,
// or 0: a copy).
template <typename Out, typename In>
auto Shifted(const In* s, Out shift)
{
  return [s, shift](size_t b, size_t e, Out* out)
  {
    for (size_t i = b; i < e; ++i)
    {
      out[i - b] = static_cast<Out>(s[i] + shift);
    }
  };
}

// GL formats of 1..4 components.
const GLenum Formats[4] = { GL_RED, GL_RG, GL_RGB, GL_RGBA };
const GLenum Bytes[4] = { GL_R8, GL_RG8, GL_RGB8, GL_RGBA8 };
const GLenum Shorts[4] = { GL_R16, GL_RG16, GL_RGB16, GL_RGBA16 };
const GLenum Floats[4] = { GL_R32F, GL_RG32F, GL_RGB32F, GL_RGBA32F };
}

bool vtkVDLSVolumeTexture::Update(vtkOpenGLRenderWindow* context, vtkImageData* image,
  vtkDataArray* scalars, std::string& error, bool upload, bool cells, const int* box)
{
  int points[3], dims[3];
  image->GetDimensions(points);
  TexelDims(points, cells, dims);
  const std::array<int, 6> whole = { { 0, 0, 0, dims[0], dims[1], dims[2] } };
  std::array<int, 6> b = whole;
  if (box)
  {
    std::copy(box, box + 6, b.begin());
  }
  if ((this->Texture || !upload) && this->UploadedArray == scalars &&
    this->UploadedArrayMTime == scalars->GetMTime() && this->UploadedContext == context &&
    this->UploadedCells == cells && (this->UploadedBox == b || !upload))
  {
    return true;
  }
  for (int a = 0; a < 3; ++a)
  {
    if (b[a] < 0 || b[a] >= b[a + 3] || b[a + 3] > dims[a])
    {
      error = "the texture's box lies outside the volume";
      return false;
    }
  }
  const bool partial = b != whole;
  // The ranges (and value mapping) of this array's version are known when only the box
  // changed: partitions, each uploaded in turn, read the whole array once, not once each.
  const bool rangesKnown = this->UploadedArray == scalars &&
    this->UploadedArrayMTime == scalars->GetMTime() && this->UploadedCells == cells &&
    this->NumberOfComponents == scalars->GetNumberOfComponents();
  const int size[3] = { b[3] - b[0], b[4] - b[1], b[5] - b[2] };
  const int comps = scalars->GetNumberOfComponents();
  if (comps < 1 || comps > 4)
  {
    error = "the array has " + std::to_string(comps) + " components; 1 to 4 are supported";
    return false;
  }
  const int maxSize = vtkTextureObject::GetMaximumTextureSize3D(context);
  if (upload && maxSize > 0 && (size[0] > maxSize || size[1] > maxSize || size[2] > maxSize))
  {
    error = "the volume (" + std::to_string(size[0]) + "x" + std::to_string(size[1]) + "x" +
      std::to_string(size[2]) + ") exceeds this context's 3D texture size limit of " +
      std::to_string(maxSize) + " texels per axis";
    return false;
  }
  if (!this->Texture)
  {
    this->Texture = vtkSmartPointer<vtkTextureObject>::New();
  }
  this->Texture->SetContext(context);
  const size_t n = static_cast<size_t>(dims[0]) * dims[1] * dims[2];
  const size_t values = static_cast<size_t>(size[0]) * size[1] * size[2] * comps;
  const int type = scalars->GetDataType();
  void* raw = scalars->GetVoidPointer(0);
  bool ok = false;
  this->Texture->SetWrapS(vtkTextureObject::ClampToEdge);
  this->Texture->SetWrapT(vtkTextureObject::ClampToEdge);
  this->Texture->SetWrapR(vtkTextureObject::ClampToEdge);
  this->Texture->SetMinificationFilter(vtkTextureObject::Linear);
  this->Texture->SetMagnificationFilter(vtkTextureObject::Linear);
  this->Texture->ReleaseGraphicsResources(context);
  const GLenum format = Formats[comps - 1];
  this->Texture->SetFormat(format);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  double valueToData[2] = { 1.0, 0.0 };
  vtkTextureObject* t = this->Texture;
  switch (type)
  {
    case VTK_UNSIGNED_CHAR:
    case VTK_SIGNED_CHAR:
    case VTK_CHAR:
    {
      const bool isSigned =
        type == VTK_SIGNED_CHAR || (type == VTK_CHAR && VTK_TYPE_CHAR_IS_SIGNED);
      this->Texture->SetInternalFormat(Bytes[comps - 1]);
      this->Texture->SetDataType(GL_UNSIGNED_BYTE);
      const signed char* s = static_cast<const signed char*>(raw);
      const unsigned char shift = isSigned ? 128 : 0;
      ok = !upload ||
        (isSigned || partial
            ? UploadSlabs<unsigned char>(t, dims, b.data(), comps, VTK_UNSIGNED_CHAR, format,
                GL_UNSIGNED_BYTE, Shifted(s, shift))
            : t->Create3DFromRaw(dims[0], dims[1], dims[2], comps, VTK_UNSIGNED_CHAR, raw));
      valueToData[0] = 255.0;
      valueToData[1] = isSigned ? -128.0 : 0.0;
      this->TextureBytes = values;
      break;
    }
    case VTK_UNSIGNED_SHORT:
    case VTK_SHORT:
    {
      this->Texture->SetInternalFormat(Shorts[comps - 1]);
      this->Texture->SetDataType(GL_UNSIGNED_SHORT);
      const short* s = static_cast<const short*>(raw);
      const unsigned short shift = type == VTK_SHORT ? 32768 : 0;
      ok = !upload ||
        (type == VTK_SHORT || partial
            ? UploadSlabs<unsigned short>(t, dims, b.data(), comps, VTK_UNSIGNED_SHORT, format,
                GL_UNSIGNED_SHORT, Shifted(s, shift))
            : t->Create3DFromRaw(dims[0], dims[1], dims[2], comps, VTK_UNSIGNED_SHORT, raw));
      valueToData[0] = 65535.0;
      valueToData[1] = type == VTK_SHORT ? -32768.0 : 0.0;
      this->TextureBytes = 2 * values;
      break;
    }
    default:
    {
      for (int c = 0; c < comps && !rangesKnown; ++c)
      {
        switch (type)
        {
          vtkTemplateMacro(
            FiniteRange(static_cast<const VTK_TT*>(raw), n, comps, c, this->DataRange[c]));
          default:
            error = std::string("unsupported scalar type ") + scalars->GetDataTypeAsString();
            return false;
        }
        const double* r = this->DataRange[c];
        this->ValueToData[c][0] = r[1] > r[0] ? r[1] - r[0] : 1.0;
        this->ValueToData[c][1] = r[0];
      }
      this->Texture->SetInternalFormat(Floats[comps - 1]);
      this->Texture->SetDataType(GL_FLOAT);
      const auto* range = this->DataRange;
      ok = !upload ||
        UploadSlabs<float>(t, dims, b.data(), comps, VTK_FLOAT, format, GL_FLOAT,
          [&](size_t b0, size_t e, float* out)
          {
            switch (type)
            {
              vtkTemplateMacro(
                Normalise(static_cast<const VTK_TT*>(raw), b0, e, comps, range, out));
            }
          });
      this->TextureBytes = 4 * values;
      break;
    }
  }
  if (!ok)
  {
    error = "could not create the 3D texture (out of texture memory?)";
    this->TextureBytes = 0;
    return false;
  }
  if (this->TextureBytes < 4 * values && !rangesKnown)
  {
    for (int c = 0; c < comps; ++c)
    {
      switch (type)
      {
        vtkTemplateMacro(
          IntegerRange(static_cast<const VTK_TT*>(raw), n, comps, c, this->DataRange[c]));
      }
      this->ValueToData[c][0] = valueToData[0];
      this->ValueToData[c][1] = valueToData[1];
    }
  }
  this->NumberOfComponents = comps;
  this->UploadedArray = scalars;
  this->UploadedArrayMTime = scalars->GetMTime();
  this->UploadedContext = context;
  this->UploadedCells = cells;
  this->UploadedBox = b;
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
