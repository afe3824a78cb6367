// SPDX-License-Identifier: BSD-3-Clause
#include "vtkVDLSPeelingFallback.h"

#include "vtkCommand.h"
#include "vtkObjectFactory.h"
#include "vtkRenderer.h"

#include <algorithm>

vtkStandardNewMacro(vtkVDLSPeelingFallback);

struct vtkVDLSPeelingFallback::Entry
{
  vtkRenderer* Renderer = nullptr; // observed: removed on its DeleteEvent
  unsigned long Tags[3] = { 0, 0, 0 };
  bool Restore = false; // the flag was turned off for the current render
  std::function<void()> LateDraw;
};

vtkVDLSPeelingFallback::~vtkVDLSPeelingFallback()
{
  this->DetachAll();
}

vtkVDLSPeelingFallback::Entry* vtkVDLSPeelingFallback::Find(vtkObject* renderer)
{
  for (Entry* e : this->Entries)
  {
    if (e->Renderer == renderer)
    {
      return e;
    }
  }
  return nullptr;
}

void vtkVDLSPeelingFallback::Attach(vtkRenderer* renderer, std::function<void()> lateDraw)
{
  Entry* e = this->Find(renderer);
  if (!e)
  {
    e = new Entry;
    e->Renderer = renderer;
    e->Tags[0] =
      renderer->AddObserver(vtkCommand::StartEvent, this, &vtkVDLSPeelingFallback::OnStart);
    e->Tags[1] = renderer->AddObserver(vtkCommand::EndEvent, this, &vtkVDLSPeelingFallback::OnEnd);
    e->Tags[2] =
      renderer->AddObserver(vtkCommand::DeleteEvent, this, &vtkVDLSPeelingFallback::OnDelete);
    this->Entries.push_back(e);
  }
  e->LateDraw = std::move(lateDraw);
}

void vtkVDLSPeelingFallback::OnStart(vtkObject* caller, unsigned long, void*)
{
  Entry* e = this->Find(caller);
  if (e && e->Renderer->GetUseDepthPeeling() && e->Renderer->GetUseDepthPeelingForVolumes())
  {
    e->Renderer->SetUseDepthPeelingForVolumes(false);
    e->Restore = true;
  }
}

void vtkVDLSPeelingFallback::OnEnd(vtkObject* caller, unsigned long, void*)
{
  Entry* e = this->Find(caller);
  if (!e)
  {
    return;
  }
  if (e->Restore)
  {
    e->Renderer->SetUseDepthPeelingForVolumes(true);
    e->Restore = false;
  }
  if (e->LateDraw)
  {
    std::function<void()> draw = std::move(e->LateDraw);
    e->LateDraw = nullptr;
    this->Drawing = true;
    draw();
    this->Drawing = false;
  }
}

void vtkVDLSPeelingFallback::OnDelete(vtkObject* caller, unsigned long, void*)
{
  Entry* e = this->Find(caller);
  if (e)
  {
    this->Entries.erase(std::find(this->Entries.begin(), this->Entries.end(), e));
    delete e;
  }
}

void vtkVDLSPeelingFallback::DetachAll()
{
  for (Entry* e : this->Entries)
  {
    for (unsigned long tag : e->Tags)
    {
      e->Renderer->RemoveObserver(tag);
    }
    if (e->Restore)
    {
      e->Renderer->SetUseDepthPeelingForVolumes(true);
    }
    delete e;
  }
  this->Entries.clear();
}
