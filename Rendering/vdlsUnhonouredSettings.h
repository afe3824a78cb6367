// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file   vdlsUnhonouredSettings.h
 * @brief  The settings of a vtkGPUVolumeRayCastMapper scene that vtkVDLSVolumeMapper does
 *         not honour, each with the message that names it and says what is drawn instead.
 *
 * Read from the mapper (its public getters), the volume's property and the renderer (its
 * lights, depth peeling); the mapper reports each once (vtkWarningMacro). The README's
 * drop-in table lists them; TestVDLSSettings sets each and checks its message.
 */
#ifndef vdlsUnhonouredSettings_h
#define vdlsUnhonouredSettings_h

#include <string> // For messages
#include <vector> // For the list

class vtkGPUVolumeRayCastMapper;
class vtkRenderer;
class vtkVolume;

namespace vdls
{

struct UnhonouredSetting
{
  std::string Setting; ///< a key: the setting's name (one warning per mapper and key)
  std::string Message;
};

/** Every setting of this scene that is not honoured (empty when all are). */
std::vector<UnhonouredSetting> FindUnhonouredSettings(
  vtkGPUVolumeRayCastMapper* mapper, vtkRenderer* ren, vtkVolume* vol);

}

#endif
