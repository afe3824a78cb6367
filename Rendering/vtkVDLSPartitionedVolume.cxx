// SPDX-License-Identifier: BSD-3-Clause
#include "vtkVDLSPartitionedVolume.h"

#include "vtkObjectFactory.h"
#include "vtkTextureObject.h"
#include "vtkVDLSVolumeTexture.h"
#include "vtk_glew.h"

#include <algorithm>

vtkStandardNewMacro(vtkVDLSPartitionedVolume);

vtkVDLSPartitionedVolume::vtkVDLSPartitionedVolume() = default;
vtkVDLSPartitionedVolume::~vtkVDLSPartitionedVolume() = default;

int vtkVDLSPartitionedVolume::Plan(
  const int dims[3], int bytesPerTexel, int maxSize, double budget, int border, std::string& error)
{
  const std::array<double, 6> key = { { double(dims[0]), double(dims[1]), double(dims[2]),
    double(bytesPerTexel), double(maxSize), budget } };
  if (key == this->Key && border <= this->Border && !this->Partitions.empty())
  {
    return this->GetNumberOfPartitions();
  }
  // A border with room to grow: a slightly larger sample distance keeps the plan.
  const int wide = std::max(border, 2 * border - 3);
  const double texels = budget > 0.0 ? budget / std::max(1, bytesPerTexel) : 0.0;
  std::vector<vdls::Partition> plan = vdls::PlanPartitions(dims, maxSize, texels, wide);
  int used = wide;
  if (plan.empty() && wide > border)
  {
    plan = vdls::PlanPartitions(dims, maxSize, texels, border);
    used = border;
  }
  if (plan.empty())
  {
    error = "the volume (" + std::to_string(dims[0]) + "x" + std::to_string(dims[1]) + "x" +
      std::to_string(dims[2]) + ") cannot be partitioned into textures of at most " +
      std::to_string(maxSize) + " texels per axis" +
      (budget > 0.0 ? " and " + std::to_string(static_cast<long long>(budget)) + " bytes" : "") +
      " with borders of " + std::to_string(border) + " texels (the sample distance)";
    return 0;
  }
  double total = 0.0;
  for (const vdls::Partition& p : plan)
  {
    total += p.Texels() * bytesPerTexel;
  }
  const bool streaming = budget > 0.0 && total > budget;
  const bool same = plan.size() == this->Partitions.size() && streaming == this->Streaming &&
    std::equal(plan.begin(), plan.end(), this->Partitions.begin(),
      [](const vdls::Partition& a, const vdls::Partition& b)
      { return a.TexLo == b.TexLo && a.TexHi == b.TexHi && a.Lo == b.Lo && a.Hi == b.Hi; });
  if (!same)
  {
    for (const auto& t : this->Textures)
    {
      this->RetiredUploads += t->GetNumberOfUploads();
      t->ReleaseTexture();
    }
    this->Textures.clear();
    const size_t n = streaming ? 1 : plan.size();
    for (size_t i = 0; i < n; ++i)
    {
      this->Textures.push_back(vtkSmartPointer<vtkVDLSVolumeTexture>::New());
    }
  }
  this->Partitions = plan;
  this->Streaming = streaming;
  this->Key = key;
  this->Border = used;
  return this->GetNumberOfPartitions();
}

vtkTextureObject* vtkVDLSPartitionedVolume::Activate(int i, vtkOpenGLRenderWindow* context,
  vtkImageData* image, vtkDataArray* scalars, bool cells, std::string& error)
{
  if (i < 0 || i >= this->GetNumberOfPartitions())
  {
    error = "no such partition";
    return nullptr;
  }
  const vdls::Partition& p = this->Partitions[i];
  vtkVDLSVolumeTexture* t = this->Textures[this->Streaming ? 0 : i];
  const int box[6] = { p.TexLo[0], p.TexLo[1], p.TexLo[2], p.TexHi[0], p.TexHi[1], p.TexHi[2] };
  if (!t->Update(context, image, scalars, error, true, cells, box))
  {
    return nullptr;
  }
  return t->GetTexture();
}

double vtkVDLSPartitionedVolume::ContextTextureMemory()
{
  GLint kb[4] = { 0, 0, 0, 0 };
  if (GLEW_NVX_gpu_memory_info)
  {
    glGetIntegerv(GL_GPU_MEMORY_INFO_DEDICATED_VIDMEM_NVX, kb);
  }
  else if (GLEW_ATI_meminfo)
  {
    glGetIntegerv(GL_TEXTURE_FREE_MEMORY_ATI, kb);
  }
  return 1024.0 * std::max(0, kb[0]);
}

size_t vtkVDLSPartitionedVolume::GetTextureBytes() const
{
  size_t bytes = 0;
  for (const auto& t : this->Textures)
  {
    bytes += t->GetTextureBytes();
  }
  return bytes;
}

int vtkVDLSPartitionedVolume::GetNumberOfUploads() const
{
  int n = this->RetiredUploads;
  for (const auto& t : this->Textures)
  {
    n += t->GetNumberOfUploads();
  }
  return n;
}

void vtkVDLSPartitionedVolume::ReleaseGraphicsResources(vtkWindow* window)
{
  for (const auto& t : this->Textures)
  {
    t->ReleaseGraphicsResources(window);
  }
}

void vtkVDLSPartitionedVolume::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "NumberOfPartitions: " << this->Partitions.size() << "\n";
  os << indent << "Streaming: " << this->Streaming << "\n";
  os << indent << "Border: " << this->Border << "\n";
}
