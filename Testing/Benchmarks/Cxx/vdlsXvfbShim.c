/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * Preloaded into a relocated Xvfb (scripts/pack-gpu-bench.sh's archive): the X server runs
 * "<XkbBinDirectory>/xkbcomp" to compile its keymap, and XkbBinDirectory is the build's
 * /usr/bin with no option to move it (-xkbdir moves only the XKB data). When
 * VDLS_XKB_BIN_DIR is set, this sets the server's XkbBinDirectory (an exported global of
 * Xvfb) to it before main() runs, then takes itself out of LD_PRELOAD so that the shell and
 * xkbcomp the server starts do not load it. The symbol is weak: in any other program the
 * shim does nothing.
 */
#include <stdlib.h>
#include <string.h>

extern const char* XkbBinDirectory __attribute__((weak));

__attribute__((constructor)) static void vdlsSetXkbBinDirectory(void)
{
  const char* dir = getenv("VDLS_XKB_BIN_DIR");
  if (dir && *dir && &XkbBinDirectory)
  {
    XkbBinDirectory = strdup(dir);
  }
  unsetenv("LD_PRELOAD");
}
