// SPDX-License-Identifier: BSD-3-Clause
/**
 * @class   vtkVDLSPartitionedVolume
 * @brief   A volume too big for one 3D texture, as textures of partitions.
 *
 * Plan() cuts the volume (vdls::PlanPartitions) where it exceeds the texture size limit on
 * an axis or the memory budget of the volume texture. Within the budget every partition's
 * texture stays resident; over it the partitions share one texture, uploaded partition by
 * partition as they are drawn (streaming: each frame uploads the volume once, the budget is
 * never exceeded). The value mapping of every partition is the whole volume's
 * (vtkVDLSVolumeTexture with a box), so partitions draw the unpartitioned picture.
 */
#ifndef vtkVDLSPartitionedVolume_h
#define vtkVDLSPartitionedVolume_h

#include "vdlsPartitions.h" // For the plan
#include "vtkObject.h"
#include "vtkSmartPointer.h" // For the textures

#include <array>  // For the plan's key
#include <string> // For errors
#include <vector> // For the partitions

class vtkDataArray;
class vtkImageData;
class vtkOpenGLRenderWindow;
class vtkTextureObject;
class vtkVDLSVolumeTexture;
class vtkWindow;

class vtkVDLSPartitionedVolume : public vtkObject
{
public:
  static vtkVDLSPartitionedVolume* New();
  vtkTypeMacro(vtkVDLSPartitionedVolume, vtkObject);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  /**
   * Plans the partitions of a volume of `dims` texels of `bytesPerTexel` bytes for textures
   * of at most `maxSize` texels per axis and `budget` bytes in all (<= 0: no budget), with
   * at least `border` texels of border. Keeps the plan (and its resident textures) while
   * these allow it; a wider border than needed is kept. Returns the number of partitions (1:
   * the volume fits one texture), 0 with `error` set when no plan fits.
   */
  int Plan(const int dims[3], int bytesPerTexel, int maxSize, double budget, int border,
    std::string& error);

  int GetNumberOfPartitions() const { return static_cast<int>(this->Partitions.size()); }
  const vdls::Partition& GetPartition(int i) const { return this->Partitions[i]; }
  const std::vector<vdls::Partition>& GetPartitions() const { return this->Partitions; }

  /** Whether the partitions share one texture, uploaded as each is drawn. */
  bool GetStreaming() const { return this->Streaming; }

  /**
   * The texture of partition `i` of `scalars` (point data of `image`, or its cell data),
   * uploaded unless resident. Null with `error` set on failure.
   */
  vtkTextureObject* Activate(int i, vtkOpenGLRenderWindow* context, vtkImageData* image,
    vtkDataArray* scalars, bool cells, std::string& error);

  /**
   * The video memory the current context reports (GL_NVX_gpu_memory_info's dedicated
   * memory, GL_ATI_meminfo's free texture memory), 0 where it reports none (Mesa).
   */
  static double ContextTextureMemory();

  /** Bytes of texture memory held now. */
  size_t GetTextureBytes() const;

  /** Partition uploads so far. */
  int GetNumberOfUploads() const;

  void ReleaseGraphicsResources(vtkWindow* window);

protected:
  vtkVDLSPartitionedVolume();
  ~vtkVDLSPartitionedVolume() override;

private:
  vtkVDLSPartitionedVolume(const vtkVDLSPartitionedVolume&) = delete;
  void operator=(const vtkVDLSPartitionedVolume&) = delete;

  std::vector<vdls::Partition> Partitions;
  std::vector<vtkSmartPointer<vtkVDLSVolumeTexture>> Textures; ///< one, or one per partition
  std::array<double, 6> Key = { { 0, 0, 0, 0, 0, 0 } };        ///< dims, bytes, size, budget
  int Border = 0;
  bool Streaming = false;
  int RetiredUploads = 0; ///< uploads of textures since freed
};

#endif
