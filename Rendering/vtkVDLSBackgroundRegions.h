// SPDX-License-Identifier: BSD-3-Clause
/**
 * @class   vtkVDLSBackgroundRegions
 * @brief   The homo-regions space leaping needs, computed on a worker thread.
 *
 * Space leaping needs the volume's homo-regions, cut at the faces of bricks (16^3 from 128^3
 * voxels on, 4^3 and 8^3 below) with the pieces of one bucket in one brick joined
 * (vdls::BrickRegionSet, by vtkHomoRegionFilter's bucketing): the boxes it reads, at
 * 0.05-0.6 bytes per voxel where the full region set takes 8-52. A pass over every voxel
 * that takes longer than a frame on large volumes. A first frame need not wait for it: with Background on, Get() starts the pass on a
 * worker thread for the data it is given (a shallow copy of the image, so that the user's
 * pipeline objects are never touched from the thread) and returns null until it is done;
 * frames meanwhile are drawn without the hull (exactly, only slower). A new time step starts
 * a new pass (the one running is aborted). With Background off the pass runs in Get().
 *
 * The array is read while the user may modify it in place: a pass whose data changed while
 * it ran is discarded (its key, the array and its modification time, no longer matches).
 */
#ifndef vtkVDLSBackgroundRegions_h
#define vtkVDLSBackgroundRegions_h

#include "vtkObject.h"
#include "vtkSmartPointer.h" // For members
#include "vtkTimeStamp.h"    // For the regions' time

#include <future> // For the worker
#include <memory> // For the job

class vtkDataArray;
class vtkHomoRegionFilter;
class vtkImageData;
namespace vdls
{
struct BrickRegionSet;
}

class vtkVDLSBackgroundRegions : public vtkObject
{
public:
  static vtkVDLSBackgroundRegions* New();
  vtkTypeMacro(vtkVDLSBackgroundRegions, vtkObject);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  /**
   * The regions of `input`'s active point scalars, or null: while a background pass runs, or
   * after an error (GetFailed()).
   */
  const vdls::BrickRegionSet* Get(vtkImageData* input, bool background);

  /**
   * Stops the pass that is running, if any (it ends soon after; the next Get() collects it
   * and starts anew): for frames that leave the regions out, so that the worker does not
   * take a core from them for regions of data that is gone.
   */
  void Abort();

  /** The last pass failed (bad input, out of memory). */
  bool GetFailed() const { return this->Failed; }

  /** Modification time of the regions Get() returned (for what is derived from them). */
  vtkMTimeType GetRegionsTime() const { return this->RegionsTime; }

  /** Passes started so far. */
  int GetNumberOfScans() const { return this->NumberOfScans; }

protected:
  vtkVDLSBackgroundRegions();
  ~vtkVDLSBackgroundRegions() override;

private:
  vtkVDLSBackgroundRegions(const vtkVDLSBackgroundRegions&) = delete;
  void operator=(const vtkVDLSBackgroundRegions&) = delete;

  /** What a pass is of: the array and its modification time, the image's geometry time. */
  struct Key
  {
    vtkDataArray* Array = nullptr; // compared, never dereferenced
    vtkMTimeType ArrayTime = 0;
    vtkMTimeType ImageTime = 0;
    bool operator==(const Key& o) const;
  };
  struct Job;
  Key KeyOf(vtkImageData* input) const;
  void Start(vtkImageData* input, const Key& key);

  std::unique_ptr<vdls::BrickRegionSet> Done; ///< the regions in use
  Key DoneKey;
  std::unique_ptr<Job> Running;
  bool Failed = false;
  vtkTimeStamp RegionsTime;
  int NumberOfScans = 0;
};

#endif
