/*
 * secoc_crypto.h - the few libcrypto functions the security profile calls,
 * loaded with dlopen() the first time the profile keys a MAC.
 *
 * Why not link libcrypto: mapping and relocating it costs every process about
 * 1.6 MB of resident memory at start (its relocated data and GOT alone are
 * ~400 kB), while the profile is off by default. Loaded on first use, a daemon
 * without the profile never maps it (docs/BENCH.md, "Memory").
 *
 * The library is the one the build was configured against
 * (ECBS_LIBCRYPTO_SONAME, from pkg-config at build time).
 */
#ifndef ECBS_SECOC_CRYPTO_H
#define ECBS_SECOC_CRYPTO_H

#include <stddef.h>

#include <openssl/core.h>
#include <openssl/types.h>

typedef struct {
    EVP_MAC *(*mac_fetch)(OSSL_LIB_CTX *libctx, const char *algorithm, const char *properties);
    EVP_MAC_CTX *(*mac_ctx_new)(EVP_MAC *mac);
    void (*mac_free)(EVP_MAC *mac);
    void (*mac_ctx_free)(EVP_MAC_CTX *ctx);
    int (*mac_init)(EVP_MAC_CTX *ctx, const unsigned char *key, size_t keylen, const OSSL_PARAM params[]);
    int (*mac_update)(EVP_MAC_CTX *ctx, const unsigned char *data, size_t datalen);
    int (*mac_final)(EVP_MAC_CTX *ctx, unsigned char *out, size_t *outl, size_t outsize);
    int (*memcmp_ct)(const void *a, const void *b, size_t len); /* CRYPTO_memcmp: constant time */
} secoc_crypto_t;

/*
 * secoc_crypto() - the loaded functions, loading the library on the first call.
 * Return: the table; NULL if the library or one of its functions is missing
 * (then secoc_crypto_error() says which, and every later call fails the same way).
 */
const secoc_crypto_t *secoc_crypto(void);

/* secoc_crypto_error() - why the last secoc_crypto() failed ("" if it did not). */
const char *secoc_crypto_error(void);

#endif /* ECBS_SECOC_CRYPTO_H */
