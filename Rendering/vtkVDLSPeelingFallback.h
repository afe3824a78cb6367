// SPDX-License-Identifier: BSD-3-Clause
/**
 * @class   vtkVDLSPeelingFallback
 * @brief   Draws a volume after the translucent geometry where VTK's dual depth peeling
 *          would draw it inside its peels.
 *
 * vtkDualDepthPeelingPass draws volumes (UseDepthPeelingForVolumes) through
 * vtkOpenGLGPUVolumeRayCastMapper's own shader replacements, which vtkVDLSVolumeMapper does
 * not speak. When the mapper is called from inside the peeling, it calls Attach(): from
 * then on, each render of that renderer runs with UseDepthPeelingForVolumes off (set back
 * after the render), so the renderer draws the volume after its translucent geometry, as it
 * does for every volume without that flag; and for the frame in which it was attached, the
 * volume is drawn once the renderer is done (the late draw). Not wrapped: an implementation
 * detail of the mapper.
 */
#ifndef vtkVDLSPeelingFallback_h
#define vtkVDLSPeelingFallback_h

#include "vtkObject.h"

#include <functional> // For the late draw
#include <vector>     // For the renderers

class vtkRenderer;

class vtkVDLSPeelingFallback : public vtkObject
{
public:
  static vtkVDLSPeelingFallback* New();
  vtkTypeMacro(vtkVDLSPeelingFallback, vtkObject);

  /**
   * Takes `renderer` out of volume peeling from its next render on, and calls `lateDraw`
   * at the end of its current render. Idempotent per renderer (the late draw is replaced).
   */
  void Attach(vtkRenderer* renderer, std::function<void()> lateDraw);

  /** Whether the late draw is running (the mapper then draws as usual). */
  bool InLateDraw() const { return this->Drawing; }

  /** Removes the observers and gives every renderer its flag back. */
  void DetachAll();

protected:
  vtkVDLSPeelingFallback() = default;
  ~vtkVDLSPeelingFallback() override;

private:
  vtkVDLSPeelingFallback(const vtkVDLSPeelingFallback&) = delete;
  void operator=(const vtkVDLSPeelingFallback&) = delete;

  struct Entry;
  Entry* Find(vtkObject* renderer);
  void OnStart(vtkObject* caller, unsigned long, void*);
  void OnEnd(vtkObject* caller, unsigned long, void*);
  void OnDelete(vtkObject* caller, unsigned long, void*);

  std::vector<Entry*> Entries;
  bool Drawing = false;
};

#endif
