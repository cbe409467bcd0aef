/* Preloaded into the sanitizer run (.ci/sanitize): dlclose() of Mesa's DRI driver
 * (<libdir>/dri/NAME_dri.so) does nothing, every other dlclose() closes as usual.
 *
 * Mesa keeps a few blocks in the driver's globals and unloads the driver from its own atexit
 * handler, before LeakSanitizer's check at exit: those blocks then look leaked from an
 * "<unknown module>" that clang 14's LeakSanitizer cannot match by name (leak:<unknown module>
 * came with clang 15, google/sanitizers#1653). With the driver still mapped its globals are
 * scanned like any other library's and whatever Mesa does leak is named by module in
 * .ci/lsan.supp. Leak detection stays on for everything. */
#define _GNU_SOURCE
#include <dlfcn.h>
#include <link.h>
#include <string.h>

int dlclose(void* handle) {
    static int (*real_dlclose)(void*);
    if (!real_dlclose) real_dlclose = (int (*)(void*))dlsym(RTLD_NEXT, "dlclose");
    struct link_map* map = NULL;
    if (dlinfo(handle, RTLD_DI_LINKMAP, &map) == 0 && map && map->l_name) {
        const char* dir = strstr(map->l_name, "/dri/");
        if (dir && strstr(dir, "_dri.so")) return 0;
    }
    return real_dlclose(handle);
}
