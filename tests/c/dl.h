/* The few dynamic-loading calls the test hosts use, on POSIX (dlopen) and on Windows
 * (LoadLibrary, for the mingw builds that tests/python/test_wine.py runs under wine), so that
 * each host is one source for both. */
#ifndef CRF_TEST_DL_H
#define CRF_TEST_DL_H

#ifdef _WIN32
#define WIN32_LEAN_AND_MEAN
#include <stdio.h>
#include <windows.h>
typedef HMODULE dl_lib;
#define dl_open(path) LoadLibraryA(path)
/* Through size_t, so that the caller's cast to the fmi2 function type is the same on both
 * systems and draws no function-pointer-cast warning. */
#define dl_sym(lib, name) ((size_t)GetProcAddress((lib), (name)))
#define dl_close(lib) FreeLibrary(lib)
static const char *dl_error(void) {
    static char text[64];
    snprintf(text, sizeof text, "LoadLibrary failed, error %lu", (unsigned long)GetLastError());
    return text;
}
#else
#include <dlfcn.h>
typedef void *dl_lib;
#define dl_open(path) dlopen((path), RTLD_NOW | RTLD_LOCAL)
#define dl_sym(lib, name) ((size_t)dlsym((lib), (name)))
#define dl_close(lib) dlclose(lib)
#define dl_error() dlerror()
#endif

#endif
