/*
 * secoc_crypto_linked.c - the table of secoc_crypto.h filled from a libcrypto
 * linked into the program, for a statically linked program (ecbs-plant,
 * common/mk/static.mk), where dlopen() would bring a second C library into
 * the process. The functions are the same; only how they are found differs.
 * A program links this object or secoc_crypto.c, never both.
 */
#include "secoc_crypto.h"

#include <openssl/crypto.h>
#include <openssl/evp.h>

static const secoc_crypto_t table = {
    .mac_fetch = EVP_MAC_fetch,
    .mac_ctx_new = EVP_MAC_CTX_new,
    .mac_free = EVP_MAC_free,
    .mac_ctx_free = EVP_MAC_CTX_free,
    .mac_init = EVP_MAC_init,
    .mac_update = EVP_MAC_update,
    .mac_final = EVP_MAC_final,
    .memcmp_ct = CRYPTO_memcmp,
};

const secoc_crypto_t *secoc_crypto(void)
{
    return &table;
}

const char *secoc_crypto_error(void)
{
    return "";
}
