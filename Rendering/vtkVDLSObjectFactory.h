// SPDX-License-Identifier: BSD-3-Clause
/**
 * @class   vtkVDLSObjectFactory
 * @brief   Object factory whose one override makes vtkGPUVolumeRayCastMapper::New() return
 *          a vtkVDLSVolumeMapper.
 *
 * Used by vtkVDLSVolumeMapper::OverrideGPUVolumeRayCastMapper(): Install() registers the
 * factory and disables the other factories' overrides of vtkGPUVolumeRayCastMapper (VTK's
 * RenderingVolumeOpenGL2 registers one), remembering which; Uninstall() unregisters it and
 * enables exactly those again. Not wrapped: an implementation detail of the mapper.
 */
#ifndef vtkVDLSObjectFactory_h
#define vtkVDLSObjectFactory_h

#include "vtkObjectFactory.h"

class vtkVDLSObjectFactory : public vtkObjectFactory
{
public:
  static vtkVDLSObjectFactory* New();
  vtkTypeMacro(vtkVDLSObjectFactory, vtkObjectFactory);

  const char* GetVTKSourceVersion() override;
  const char* GetDescription() override;

  /** Registers the override (idempotent). */
  static void Install();
  /** Removes it and gives the other factories their overrides back (idempotent). */
  static void Uninstall();
  static bool IsInstalled();

protected:
  vtkVDLSObjectFactory();
  ~vtkVDLSObjectFactory() override = default;

private:
  vtkVDLSObjectFactory(const vtkVDLSObjectFactory&) = delete;
  void operator=(const vtkVDLSObjectFactory&) = delete;
};

#endif
