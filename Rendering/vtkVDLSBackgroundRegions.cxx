// SPDX-License-Identifier: BSD-3-Clause
#include "vtkVDLSBackgroundRegions.h"

#include "vtkDataArray.h"
#include "vtkHomoRegionFilter.h"
#include "vtkImageData.h"
#include "vtkObjectFactory.h"
#include "vtkPointData.h"
#include "vtkPolyData.h"

#include <chrono>

vtkStandardNewMacro(vtkVDLSBackgroundRegions);

// A pass on the worker thread: its own filter and image (a shallow copy), touched by no
// other thread until the future is ready.
struct vtkVDLSBackgroundRegions::Job
{
  Key For;
  vtkSmartPointer<vtkHomoRegionFilter> Filter;
  vtkSmartPointer<vtkImageData> Image;
  std::future<void> Finished;
};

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
  auto filter = vtkSmartPointer<vtkHomoRegionFilter>::New();
  filter->GenerateGeometryOff();
  filter->GenerateFieldDataOff(); // the region set is all space leaping reads
  filter->SetNumberOfThreads(1);  // the other core renders meanwhile
  return filter;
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
  vtkHomoRegionFilter* filter = job->Filter;
  job->Finished = std::async(std::launch::async, [filter]() { filter->Update(); });
}

const vdls::HomoRegionSet* vtkVDLSBackgroundRegions::Get(vtkImageData* input, bool background)
{
  const Key key = this->KeyOf(input);
  if (this->Done && this->DoneKey == key)
  {
    return this->Done->GetRegionSet();
  }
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
      this->Done = finished->Filter;
      this->DoneKey = key;
      this->Failed = this->Done->GetRegionSet() == nullptr;
      this->RegionsTime = this->Done->GetOutput()->GetMTime();
      return this->Done->GetRegionSet();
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
