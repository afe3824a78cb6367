// SPDX-License-Identifier: BSD-3-Clause
#include "vtkVDLSBackgroundRegions.h"

#include "vtkDataArray.h"
#include "vtkHomoRegionFilter.h"
#include "vtkImageData.h"
#include "vtkObjectFactory.h"
#include "vtkPointData.h"
#include "vtkPolyData.h"

#include "vdlsHomoRegions.h"

#include <chrono>

vtkStandardNewMacro(vtkVDLSBackgroundRegions);

// A pass on the worker thread: its own filter and image (a shallow copy), touched by no
// other thread until the future is ready.
struct vtkVDLSBackgroundRegions::Job
{
  Key For;
  vtkSmartPointer<vtkHomoRegionFilter> Filter;
  vtkSmartPointer<vtkImageData> Image;
  std::unique_ptr<vdls::BrickRegionSet> Regions;
  std::future<void> Finished;
};

namespace
{
// Edge of the bricks the regions are cut at: about the cells of the box query's grid
// (vdls::ComputeVisibleBoxes: 8192 cells for the default budget, 3^3 voxels at 64^3, 25^3 at
// 512^3), so that the cut costs the hull little, and at most 16: 0.05-0.6 bytes per voxel on
// smooth to noisy 8-bit data there (8^3: 0.2-3.6; small volumes can afford it).
int RegionBrickSize(vtkImageData* image)
{
  const double voxels = static_cast<double>(image->GetNumberOfPoints());
  return voxels <= 64.0 * 64 * 64 ? 4 : (voxels <= 128.0 * 128 * 128 ? 8 : 16);
}
}

vtkVDLSBackgroundRegions::vtkVDLSBackgroundRegions() = default;

vtkVDLSBackgroundRegions::~vtkVDLSBackgroundRegions()
{
  if (this->Running)
  {
    this->Running->Filter->SetAbortExecute(1);
    this->Running->Finished.wait();
  }
}

bool vtkVDLSBackgroundRegions::Key::operator==(const Key& o) const
{
  return Array == o.Array && ArrayTime == o.ArrayTime && ImageTime == o.ImageTime;
}

vtkVDLSBackgroundRegions::Key vtkVDLSBackgroundRegions::KeyOf(vtkImageData* input) const
{
  Key key;
  key.Array = input->GetPointData()->GetScalars();
  key.ArrayTime = key.Array ? key.Array->GetMTime() : 0;
  key.ImageTime = input->GetMTime();
  return key;
}

namespace
{
vtkSmartPointer<vtkHomoRegionFilter> MakeFilter()
{
  // Its bucketing, input checks and abort flag; not its pipeline.
  return vtkSmartPointer<vtkHomoRegionFilter>::New();
}
}

void vtkVDLSBackgroundRegions::Start(vtkImageData* input, const Key& key)
{
  this->Running = std::make_unique<Job>();
  Job* job = this->Running.get();
  job->For = key;
  job->Filter = MakeFilter();
  job->Image = vtkSmartPointer<vtkImageData>::New();
  job->Image->ShallowCopy(input);
  job->Filter->SetInputData(job->Image);
  ++this->NumberOfScans;
  job->Finished = std::async(std::launch::async,
    [job]()
    { job->Regions = job->Filter->ComputeBrickRegions(job->Image, RegionBrickSize(job->Image)); });
}

const vdls::BrickRegionSet* vtkVDLSBackgroundRegions::Get(vtkImageData* input, bool background)
{
  const Key key = this->KeyOf(input);
  if (this->Done && this->DoneKey == key)
  {
    return this->Failed ? nullptr : this->Done.get();
  }
  // The regions of other data are of no more use: freed before the next pass.
  this->Done.reset();
  if (this->Running)
  {
    Job& job = *this->Running;
    if (!(job.For == key))
    {
      job.Filter->SetAbortExecute(1); // an older time step: finish soon, then start anew
    }
    if (background && job.Finished.wait_for(std::chrono::seconds(0)) != std::future_status::ready)
    {
      return nullptr;
    }
    job.Finished.get();
    std::unique_ptr<Job> finished = std::move(this->Running);
    if (finished->For == key)
    {
      // (Aborted passes are of older keys; input the filter refuses gives no set.)
      const bool computed = finished->Regions != nullptr;
      this->Done =
        computed ? std::move(finished->Regions) : std::make_unique<vdls::BrickRegionSet>();
      this->Failed = !computed || this->Done->Header.Status != vdls::HomoRegionStatus::Success;
      this->DoneKey = key;
      this->RegionsTime.Modified();
      return this->Failed ? nullptr : this->Done.get();
    }
  }
  this->Start(input, key);
  if (background)
  {
    return nullptr;
  }
  return this->Get(input, false);
}

void vtkVDLSBackgroundRegions::Abort()
{
  if (this->Running)
  {
    this->Running->Filter->SetAbortExecute(1);
    this->Running->For = Key(); // an aborted pass is incomplete: never taken for any data
  }
}

void vtkVDLSBackgroundRegions::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "NumberOfScans: " << this->NumberOfScans << "\n";
  os << indent << "Running: " << (this->Running ? "yes" : "no") << "\n";
}
