// SPDX-License-Identifier: BSD-3-Clause
#include "vtkVDLSObjectFactory.h"

#include "vtkCollection.h"
#include "vtkObjectFactoryCollection.h"
#include "vtkVDLSVolumeMapper.h"
#include "vtkVersion.h"

#include <cstdlib>
#include <cstring>
#include <string>
#include <utility>
#include <vector>

vtkStandardNewMacro(vtkVDLSObjectFactory);

namespace
{
const char* const OverriddenClass = "vtkGPUVolumeRayCastMapper";

vtkObject* CreateVDLSVolumeMapper()
{
  return vtkVDLSVolumeMapper::New();
}

struct FactoryState
{
  vtkVDLSObjectFactory* Factory = nullptr;
  // The other factories' overrides this one disabled: (factory, subclass name).
  std::vector<std::pair<vtkObjectFactory*, std::string>> Disabled;
};

FactoryState& State()
{
  static FactoryState state;
  return state;
}

// VDLS_OVERRIDE_GPU_MAPPER=1 (or on, true, yes) turns the override on when the library
// loads: the option for programs that cannot call OverrideGPUVolumeRayCastMapper (ParaView).
struct EnvironmentSwitch
{
  EnvironmentSwitch()
  {
    const char* v = std::getenv("VDLS_OVERRIDE_GPU_MAPPER");
    if (v &&
      (!std::strcmp(v, "1") || !std::strcmp(v, "on") || !std::strcmp(v, "ON") ||
        !std::strcmp(v, "true") || !std::strcmp(v, "yes")))
    {
      vtkVDLSObjectFactory::Install();
    }
  }
};
const EnvironmentSwitch Switch;
}

vtkVDLSObjectFactory::vtkVDLSObjectFactory()
{
  this->RegisterOverride(OverriddenClass, "vtkVDLSVolumeMapper",
    "View Dependent Layer Sampling volume mapper", 1, CreateVDLSVolumeMapper);
}

const char* vtkVDLSObjectFactory::GetVTKSourceVersion()
{
  return VTK_SOURCE_VERSION;
}

const char* vtkVDLSObjectFactory::GetDescription()
{
  return "VDLS: vtkGPUVolumeRayCastMapper drawn by vtkVDLSVolumeMapper";
}

bool vtkVDLSObjectFactory::IsInstalled()
{
  return State().Factory != nullptr;
}

void vtkVDLSObjectFactory::Install()
{
  FactoryState& state = State();
  if (state.Factory)
  {
    return;
  }
  // Disable every other registered override of the class, remembering which were on.
  vtkObjectFactoryCollection* factories = vtkObjectFactory::GetRegisteredFactories();
  vtkCollectionSimpleIterator it;
  factories->InitTraversal(it);
  while (vtkObjectFactory* f = factories->GetNextObjectFactory(it))
  {
    for (int i = 0; i < f->GetNumberOfOverrides(); ++i)
    {
      if (!std::strcmp(f->GetClassOverrideName(i), OverriddenClass) && f->GetEnableFlag(i))
      {
        const std::string subclass = f->GetClassOverrideWithName(i);
        f->SetEnableFlag(0, OverriddenClass, subclass.c_str());
        state.Disabled.emplace_back(f, subclass);
        f->Register(nullptr);
      }
    }
  }
  state.Factory = vtkVDLSObjectFactory::New();
  vtkObjectFactory::RegisterFactory(state.Factory);
}

void vtkVDLSObjectFactory::Uninstall()
{
  FactoryState& state = State();
  if (!state.Factory)
  {
    return;
  }
  vtkObjectFactory::UnRegisterFactory(state.Factory);
  state.Factory->Delete();
  state.Factory = nullptr;
  for (auto& d : state.Disabled)
  {
    d.first->SetEnableFlag(1, OverriddenClass, d.second.c_str());
    d.first->UnRegister(nullptr);
  }
  state.Disabled.clear();
}
