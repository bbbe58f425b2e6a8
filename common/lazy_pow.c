/*
 * lazy_pow.c - libm's pow through dlopen(). See lazy_pow.h.
 */
#include "lazy_pow.h"

#include <dlfcn.h>
#include <errno.h>
#include <gnu/lib-names.h> /* LIBM_SO: libm's soname on this target */
#include <string.h>

#include "errmsg.h"

static double (*pow_fn)(double, double);

int lazy_pow_load(char *err, size_t err_len)
{
    if (pow_fn != NULL)
        return 0;
    /* RTLD_NOLOAD first: a program linked with libm (ecbs-sim, the tests) has it already. */
    void *lib = dlopen(LIBM_SO, RTLD_NOW | RTLD_LOCAL | RTLD_NOLOAD);
    if (lib == NULL)
        lib = dlopen(LIBM_SO, RTLD_NOW | RTLD_LOCAL);
    if (lib == NULL) {
        const char *why = dlerror();
        return errmsg(err, err_len, -ENOENT, "cannot load %s for pow: %s", LIBM_SO, why ? why : "?");
    }
    void *sym = dlsym(lib, "pow");
    if (sym == NULL) {
        dlclose(lib);
        return errmsg(err, err_len, -ENOENT, "%s has no pow", LIBM_SO);
    }
    /* POSIX: a function's address fits an object pointer; memcpy says so without a cast. */
    memcpy(&pow_fn, &sym, sizeof(pow_fn));
    return 0; /* the library stays loaded for the life of the process */
}

double lazy_pow(double x, double y)
{
    if (pow_fn == NULL && lazy_pow_load(NULL, 0) < 0)
        return __builtin_nan("");
    return pow_fn(x, y);
}
