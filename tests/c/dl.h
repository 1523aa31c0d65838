/*
 * dl.h: loading a shared library by path, on POSIX (dlopen) and Windows
 * (LoadLibrary), for the C importers of tests/c:
 *
 *   void *dl_open(const char *path);      NULL on failure (dl_error() says why)
 *   void *dl_sym(void *lib, const char *name);
 *   int dl_close(void *lib);              0 on success
 *   const char *dl_error(void);
 *
 * dl_sym returns the function's address as void * (POSIX does the same);
 * callers convert it to the function type they expect.
 */
#ifndef PCR_TESTS_DL_H
#define PCR_TESTS_DL_H

#ifdef _WIN32
#include <stdio.h>
#include <string.h>
#include <windows.h>

static inline void *dl_open(const char *path) { return (void *)LoadLibraryA(path); }

static inline void *dl_sym(void *lib, const char *name) {
    FARPROC f = GetProcAddress((HMODULE)lib, name);
    void *p;
    memcpy(&p, &f, sizeof p); /* a function address as an object pointer */
    return p;
}

static inline int dl_close(void *lib) { return FreeLibrary((HMODULE)lib) ? 0 : 1; }

static inline const char *dl_error(void) {
    static char msg[64];
    snprintf(msg, sizeof msg, "Windows error %lu", (unsigned long)GetLastError());
    return msg;
}
#else
#include <dlfcn.h>

static inline void *dl_open(const char *path) { return dlopen(path, RTLD_NOW | RTLD_LOCAL); }
static inline void *dl_sym(void *lib, const char *name) { return dlsym(lib, name); }
static inline int dl_close(void *lib) { return dlclose(lib); }

static inline const char *dl_error(void) {
    const char *e = dlerror();
    return e != NULL ? e : "no error";
}
#endif

#endif
