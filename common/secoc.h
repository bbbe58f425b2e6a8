/*
 * secoc.h - the message authentication code of the security profile
 * (AUTOSAR SecOC style): AES-128-CMAC from OpenSSL 3's libcrypto (EVP_MAC
 * "CMAC"), truncated to SECOC_MAC_LEN bytes in the frame.
 *
 * MAC input, in this order (docs/SECURITY.md, "Frame layout"):
 *   data ID      2 bytes, big-endian (the message's E2EDataID)
 *   payload      the classical frame's bytes as sent (CRC and counter included)
 *   freshness    the full 64-bit freshness value, big-endian (common/secoc_fv.h)
 * The frame carries the first SECOC_MAC_LEN bytes of the 16-byte CMAC.
 *
 * A secoc_mac_t holds one keyed CMAC context: built once at start, reused for
 * every frame (no allocation per frame). Verification compares in constant
 * time. Nothing here prints or keeps a copy of the key outside libcrypto.
 */
#ifndef ECBS_SECOC_H
#define ECBS_SECOC_H

#include <stddef.h>
#include <stdint.h>

#include <openssl/types.h>

#include "secoc_crypto.h"

#define SECOC_KEY_LEN     16u /* AES-128 */
#define SECOC_CMAC_LEN    16u /* the untruncated CMAC */
#define SECOC_MAC_LEN     4u  /* bytes of the MAC in the frame: 32 bits */
#define SECOC_MAX_PAYLOAD 56u /* longest payload a MAC covers (a 64-byte FD frame less the trailer) */

typedef struct {
    EVP_MAC_CTX *ctx;             /* keyed AES-128-CMAC; NULL when not initialised */
    const secoc_crypto_t *crypto; /* libcrypto's functions (secoc_crypto.h) */
} secoc_mac_t;

/*
 * secoc_mac_init() - key a CMAC context with @key.
 * Return: 0; -ELIBACC if libcrypto could not be loaded (secoc_crypto_error()
 * says why); -ENOMEM or -EIO if libcrypto refused (no CMAC or AES-128-CBC in
 * the provider in use). On failure @m is left unusable but safe to free.
 */
int secoc_mac_init(secoc_mac_t *m, const uint8_t key[SECOC_KEY_LEN]);

/* secoc_mac_free() - release the context (and libcrypto's copy of the key). NULL-safe, idempotent. */
void secoc_mac_free(secoc_mac_t *m);

/*
 * secoc_mac_full() - the 16-byte CMAC of (@data_id, @payload[0..@len-1], @fv).
 * Return: 0; -EINVAL if @len > SECOC_MAX_PAYLOAD or @m is not keyed; -EIO if
 * libcrypto failed.
 */
int secoc_mac_full(secoc_mac_t *m, uint16_t data_id, const uint8_t *payload, size_t len, uint64_t fv,
                   uint8_t out[SECOC_CMAC_LEN]);

/* secoc_sign() - the truncated MAC for the frame into @mac. Return: as secoc_mac_full(). */
int secoc_sign(secoc_mac_t *m, uint16_t data_id, const uint8_t *payload, size_t len, uint64_t fv,
               uint8_t mac[SECOC_MAC_LEN]);

/*
 * secoc_verify() - check a received truncated MAC, in constant time.
 * Return: 0 if authentic; -EBADMSG if not; -EINVAL or -EIO as secoc_mac_full().
 */
int secoc_verify(secoc_mac_t *m, uint16_t data_id, const uint8_t *payload, size_t len, uint64_t fv,
                 const uint8_t mac[SECOC_MAC_LEN]);

#endif /* ECBS_SECOC_H */
