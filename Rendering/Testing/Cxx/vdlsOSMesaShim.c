// SPDX-License-Identifier: BSD-3-Clause
/* Preloaded by TestVDLSOSMesa in its --osmesa mode (LD_PRELOAD, together with libOSMesa).
 *
 * VTK 9.2 loads every OpenGL function past 1.1 with GLEW, and Debian's GLEW is the GLX
 * build. VTK 9.2 has no hook to supply its own loader (vtkOpenGLRenderWindow's
 * SetOpenGLSymbolLoader came with glad in VTK 9.3), so this library interposes:
 *
 * - glXGetProcAddressARB / glXGetProcAddress, which glewInit() asks for every function.
 *   With glvnd, libGLX hands out dispatch stubs that go through glvnd's current GLX context;
 *   with an OSMesa context current there is none and every call would be a no-op. Here GL
 *   names are answered by OSMesaGetProcAddress. There are no GLX functions: glX* names get
 *   NULL, except glXGetCurrentDisplay, which says truthfully that there is no display.
 *
 * - glewInit, which is GLEW's GL initialization followed by its GLX one. The GLX part fails
 *   without a display (GLEW_ERROR_NO_GLX_DISPLAY, which only that part returns, after the GL
 *   part succeeded), and VTK 9.2 treats any failure as "GLEW could not be initialized"
 *   (later VTKs accept this one). The GL function pointers are set by then, so while an
 *   OSMesa context is current this reports GLEW_OK for it.
 *
 * The OpenGL 1.1 functions VTK calls directly are not here: they resolve to libOSMesa's
 * exports because the test preloads libOSMesa right after this library.
 * Only for the OSMesa run: an X client must not load this.
 */
#define _GNU_SOURCE
#include <GL/osmesa.h>

#include <dlfcn.h>
#include <string.h>

/* From GL/glew.h, which cannot be included with GL/gl.h (osmesa.h) before it. */
#define VDLS_GLEW_OK 0
#define VDLS_GLEW_ERROR_NO_GL_VERSION 1
#define VDLS_GLEW_ERROR_NO_GLX_DISPLAY 4

#define VDLS_SHIM_EXPORT __attribute__((visibility("default")))

typedef void (*vdlsGLProc)(void);

static void* vdlsGetCurrentDisplay(void)
{
  return NULL;
}

static vdlsGLProc vdlsGetProcAddress(const GLubyte* name)
{
  const char* n = (const char*)name;
  if (!n)
  {
    return NULL;
  }
  if (strncmp(n, "glX", 3) == 0)
  {
    return strcmp(n, "glXGetCurrentDisplay") == 0 ? (vdlsGLProc)vdlsGetCurrentDisplay : NULL;
  }
  return (vdlsGLProc)OSMesaGetProcAddress(n);
}

VDLS_SHIM_EXPORT vdlsGLProc glXGetProcAddressARB(const GLubyte* name)
{
  return vdlsGetProcAddress(name);
}

VDLS_SHIM_EXPORT vdlsGLProc glXGetProcAddress(const GLubyte* name)
{
  return vdlsGetProcAddress(name);
}

VDLS_SHIM_EXPORT GLenum glewInit(void)
{
  typedef GLenum (*InitFn)(void);
  InitFn next = (InitFn)dlsym(RTLD_NEXT, "glewInit");
  if (!next)
  {
    return VDLS_GLEW_ERROR_NO_GL_VERSION;
  }
  GLenum result = next();
  if (result == VDLS_GLEW_ERROR_NO_GLX_DISPLAY && OSMesaGetCurrentContext() != NULL)
  {
    result = VDLS_GLEW_OK;
  }
  return result;
}

/* Lets the test check that it runs with the shim preloaded. */
VDLS_SHIM_EXPORT int vdlsOSMesaShimLoaded(void)
{
  return 1;
}
