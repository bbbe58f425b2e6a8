/*
 * bms_state.h - the BMS state file: a bms_snapshot_t that survives restarts.
 *
 * Used only by the daemon (main.c); the logic never touches files. The file
 * is text, one "key value" per line, so it can be read and diffed:
 *
 *   ecbs-bms-state 1          magic and format version
 *   seq 42
 *   soc_a 0.81234...          %.17g: doubles come back bit for bit
 *   ...
 *   crc32 1a2b3c4d            CRC-32 (ISO-HDLC) of every byte before this line
 *
 * Writing is atomic: "<path>.tmp" is written, fsync()ed, the current <path>
 * is renamed to "<path>.prev", the new file renamed over <path>, and the
 * directory is fsync()ed, so a crash leaves the old or the new file, never a
 * mix. Reading checks the checksum first, then the version, then that every
 * key is present exactly once with a well-formed value. A torn or corrupt
 * <path> (a storage that did not keep the write order, a crash between the
 * two renames) is detected by those checks, and bms_state_load() falls back
 * to <path>.prev, one write older.
 */
#ifndef ECBS_BMS_STATE_H
#define ECBS_BMS_STATE_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "bms.h"

#define BMS_STATE_VERSION   1
#define BMS_STATE_MAX_BYTES 4096 /* a larger file is not ours */

/* bms_crc32() - CRC-32/ISO-HDLC (poly 0x04C11DB7 reflected, init and xorout 0xFFFFFFFF) of @len bytes. */
uint32_t bms_crc32(const void *data, size_t len);

/*
 * bms_state_format() - the file's text for @snap into @buf.
 * Return: its length, or -ENOSPC if @buf_len is too small.
 */
int bms_state_format(const bms_snapshot_t *snap, char *buf, size_t buf_len);

/*
 * bms_state_parse() - @len bytes of file text into @snap.
 * Return: 0; -EBADMSG when it is not a state file, the checksum does not match, or a line is malformed,
 * missing, repeated or unknown; -EPROTONOSUPPORT for another format version. @err (may be NULL) gets one
 * line naming what is wrong and on which line; it does not name the file (the caller does).
 */
int bms_state_parse(const char *text, size_t len, bms_snapshot_t *snap, char *err, size_t err_len);

/*
 * bms_state_write() - write @snap to @path atomically (see above).
 * Return: 0 or -errno of the failing call; @err names the path and the call.
 */
int bms_state_write(const char *path, const bms_snapshot_t *snap, char *err, size_t err_len);

/*
 * bms_state_read() - read @path into @snap.
 * Return: 0; -ENOENT when there is no file; -EBADMSG, -EPROTONOSUPPORT as bms_state_parse(); other -errno
 * from open/read. @err names the path and what is wrong.
 */
int bms_state_read(const char *path, bms_snapshot_t *snap, char *err, size_t err_len);

#define BMS_STATE_PREV_SUFFIX ".prev"

/*
 * bms_state_load() - bms_state_read() of @path; when it is missing or
 * unusable, of "<path>.prev" (the copy before the last write). *@from_prev
 * says which one was used. Return: 0 when either was good (@err then says why
 * the previous copy was used, or is empty); otherwise the error of @path, as
 * bms_state_read(), with both reasons in @err.
 */
int bms_state_load(const char *path, bms_snapshot_t *snap, bool *from_prev, char *err, size_t err_len);

/*
 * The journal, "<path>.journal": what a kill -9 would otherwise lose between two writes of the state file.
 * Two slots of BMS_JOURNAL_SLOT_BYTES, each the state file's text (with its checksum) padded with NUL bytes;
 * an entry goes to slot seq % 2 by one pwrite() without fsync(). A killed process cannot lose what the kernel
 * already has, and the page cache takes the writes, so the storage sees the kernel's periodic write-back of
 * one page, not every entry. A slot torn by a power loss fails its checksum and the other slot (one entry
 * older) or the state file is used; whichever good copy has the highest seq wins.
 */
#define BMS_JOURNAL_SUFFIX     ".journal"
#define BMS_JOURNAL_SLOT_BYTES 1024
#define BMS_JOURNAL_SLOTS      2

/* bms_journal_open() - open (create) the journal @path for writing. Return: the fd, or -errno (@err says). */
int bms_journal_open(const char *path, char *err, size_t err_len);

/* bms_journal_write() - @snap into its slot of the journal @fd. Return: 0 or -errno (@err says). */
int bms_journal_write(int fd, const bms_snapshot_t *snap, char *err, size_t err_len);

/*
 * bms_journal_read() - the newest good slot of the journal @path into @snap.
 * Return: 0; -ENOENT when there is no journal or no slot was ever written; -EBADMSG when no written slot is
 * good; other -errno from open/read. @err (may be NULL) names the path and each written slot that is not
 * good, and why (empty when every written slot is good).
 */
int bms_journal_read(const char *path, bms_snapshot_t *snap, char *err, size_t err_len);

#endif /* ECBS_BMS_STATE_H */
