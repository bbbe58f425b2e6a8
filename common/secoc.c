/*
 * secoc.c - truncated AES-128-CMAC over libcrypto's EVP_MAC. See secoc.h.
 * libcrypto's functions come from secoc_crypto.h (loaded on first use).
 */
#include "secoc.h"

#include <errno.h>
#include <string.h>

#include <openssl/core_names.h>
#include <openssl/params.h> /* the OSSL_PARAM initialiser macros only: no function of it is called */

#include "secoc_crypto.h"

int secoc_mac_init(secoc_mac_t *m, const uint8_t key[SECOC_KEY_LEN])
{
    char cipher[] = "AES-128-CBC"; /* CMAC is defined over the block cipher in CBC mode */
    OSSL_PARAM params[] = {
        OSSL_PARAM_utf8_string(OSSL_MAC_PARAM_CIPHER, cipher, sizeof(cipher) - 1),
        OSSL_PARAM_END,
    };
    const secoc_crypto_t *c = secoc_crypto();
    EVP_MAC *mac;

    m->ctx = NULL;
    m->crypto = c;
    if (c == NULL)
        return -ELIBACC;
    mac = c->mac_fetch(NULL, "CMAC", NULL);
    if (mac == NULL)
        return -EIO;
    m->ctx = c->mac_ctx_new(mac);
    c->mac_free(mac); /* the context holds its own reference */
    if (m->ctx == NULL)
        return -ENOMEM;
    if (c->mac_init(m->ctx, key, SECOC_KEY_LEN, params) != 1) {
        secoc_mac_free(m);
        return -EIO;
    }
    return 0;
}

void secoc_mac_free(secoc_mac_t *m)
{
    if (m == NULL || m->ctx == NULL)
        return;
    m->crypto->mac_ctx_free(m->ctx); /* clears the key schedule */
    m->ctx = NULL;
}

int secoc_mac_full(secoc_mac_t *m, uint16_t data_id, const uint8_t *payload, size_t len, uint64_t fv,
                   uint8_t out[SECOC_CMAC_LEN])
{
    uint8_t in[2 + SECOC_MAX_PAYLOAD + 8];
    size_t n = 0, out_len = 0;

    if (m->ctx == NULL || len > SECOC_MAX_PAYLOAD)
        return -EINVAL;
    in[n++] = (uint8_t)(data_id >> 8);
    in[n++] = (uint8_t)data_id;
    memcpy(in + n, payload, len);
    n += len;
    for (int shift = 56; shift >= 0; shift -= 8)
        in[n++] = (uint8_t)(fv >> shift);
    /* Re-initialising with no key restarts the MAC under the key set at secoc_mac_init(). */
    if (m->crypto->mac_init(m->ctx, NULL, 0, NULL) != 1 || m->crypto->mac_update(m->ctx, in, n) != 1 ||
        m->crypto->mac_final(m->ctx, out, &out_len, SECOC_CMAC_LEN) != 1 || out_len != SECOC_CMAC_LEN)
        return -EIO;
    return 0;
}

int secoc_sign(secoc_mac_t *m, uint16_t data_id, const uint8_t *payload, size_t len, uint64_t fv,
               uint8_t mac[SECOC_MAC_LEN])
{
    uint8_t full[SECOC_CMAC_LEN];
    int rc = secoc_mac_full(m, data_id, payload, len, fv, full);

    if (rc == 0)
        memcpy(mac, full, SECOC_MAC_LEN);
    return rc;
}

int secoc_verify(secoc_mac_t *m, uint16_t data_id, const uint8_t *payload, size_t len, uint64_t fv,
                 const uint8_t mac[SECOC_MAC_LEN])
{
    uint8_t full[SECOC_CMAC_LEN];
    int rc = secoc_mac_full(m, data_id, payload, len, fv, full);

    if (rc != 0)
        return rc;
    /* CRYPTO_memcmp takes the same time wherever the first difference is. */
    return m->crypto->memcmp_ct(full, mac, SECOC_MAC_LEN) == 0 ? 0 : -EBADMSG;
}
