/*
 * secoc_crypto.c - libcrypto loaded on first use. See secoc_crypto.h.
 */
#include "secoc_crypto.h"

#include <dlfcn.h>
#include <stdio.h>
#include <string.h>

#ifndef ECBS_LIBCRYPTO_SONAME
#error "ECBS_LIBCRYPTO_SONAME (the Makefile derives it from pkg-config's libcrypto) is not defined"
#endif

_Static_assert(sizeof(void *) == sizeof(void (*)(void)),
               "dlsym's object pointer must hold a function address");

/* Each symbol and the slot of the table it fills. */
static const struct {
    const char *name;
    size_t offset;
} symbols[] = {
    { "EVP_MAC_fetch", offsetof(secoc_crypto_t, mac_fetch) },
    { "EVP_MAC_CTX_new", offsetof(secoc_crypto_t, mac_ctx_new) },
    { "EVP_MAC_free", offsetof(secoc_crypto_t, mac_free) },
    { "EVP_MAC_CTX_free", offsetof(secoc_crypto_t, mac_ctx_free) },
    { "EVP_MAC_init", offsetof(secoc_crypto_t, mac_init) },
    { "EVP_MAC_update", offsetof(secoc_crypto_t, mac_update) },
    { "EVP_MAC_final", offsetof(secoc_crypto_t, mac_final) },
    { "CRYPTO_memcmp", offsetof(secoc_crypto_t, memcmp_ct) },
};

static secoc_crypto_t table;
static enum { NOT_TRIED, LOADED, FAILED } state;
static char error[256];

static int load(void)
{
    void *lib = dlopen(ECBS_LIBCRYPTO_SONAME, RTLD_NOW | RTLD_LOCAL);

    if (lib == NULL) {
        const char *why = dlerror();

        snprintf(error, sizeof(error), "cannot load %s: %s", ECBS_LIBCRYPTO_SONAME, why ? why : "?");
        return -1;
    }
    for (size_t i = 0; i < sizeof(symbols) / sizeof(symbols[0]); i++) {
        void *sym = dlsym(lib, symbols[i].name);

        if (sym == NULL) {
            snprintf(error, sizeof(error), "%s has no %s", ECBS_LIBCRYPTO_SONAME, symbols[i].name);
            dlclose(lib);
            return -1;
        }
        /* POSIX guarantees a function's address fits an object pointer; memcpy says so without a cast. */
        memcpy((char *)&table + symbols[i].offset, &sym, sizeof(sym));
    }
    return 0; /* the library stays loaded for the life of the process */
}

const secoc_crypto_t *secoc_crypto(void)
{
    if (state == NOT_TRIED)
        state = load() == 0 ? LOADED : FAILED;
    return state == LOADED ? &table : NULL;
}

const char *secoc_crypto_error(void)
{
    return state == FAILED ? error : "";
}
