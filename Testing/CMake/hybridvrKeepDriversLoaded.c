/*
 * Preloaded into the tests of the sanitizer build (Testing/CMake/hybridvrSanitizers.cmake):
 * a dlclose() that leaves Mesa's DRI drivers (".../dri/<name>_dri.so") loaded and passes every
 * other call on to the C library.
 *
 * Why: Mesa keeps a few blocks in the globals of its DRI driver and does not free them when
 * eglTerminate() unloads the driver (on llvmpipe: two blocks of 56 bytes, allocated with calloc,
 * each time an EGL display is initialised). Once the driver is unloaded, its globals are gone,
 * so LeakSanitizer reports the blocks as leaked at exit, with allocation stacks in a module
 * that no longer exists ("<unknown module>"), which no suppression can name. Kept loaded, the
 * blocks stay reachable from the driver's globals and are not reported; nothing else changes
 * (a driver that is opened again gets the same, still loaded, copy).
 *
 * Built without sanitizers, so it can come first in LD_PRELOAD (ASAN_OPTIONS then needs
 * verify_asan_link_order=0).
 */
#define _GNU_SOURCE
#include <dlfcn.h>
#include <link.h>
#include <string.h>

int dlclose(void* handle)
{
  static int (*next)(void*) = 0;
  if (!next)
  {
    next = (int (*)(void*))dlsym(RTLD_NEXT, "dlclose");
  }
  struct link_map* map = 0;
  if (handle && dlinfo(handle, RTLD_DI_LINKMAP, &map) == 0 && map && map->l_name &&
    strstr(map->l_name, "/dri/") && strstr(map->l_name, "_dri.so"))
  {
    return 0; /* Mesa's driver stays loaded */
  }
  return next ? next(handle) : -1;
}
