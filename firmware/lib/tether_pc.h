/*
 * tether_pc.h - postcard primitives: the byte encoding of every message field.
 *
 * postcard (https://postcard.jamesmunns.com/wire-format) writes, with no
 * padding and no field names:
 *   u8, i8          one raw byte (i8 as two's complement)
 *   u16, u32        unsigned LEB128 varint: 7 bits a byte, low group first,
 *                   bit 7 set on every byte but the last (u16 at most 3 bytes,
 *                   u32 at most 5)
 *   i16, i32        zigzag ((n << 1) ^ (n >> bits-1)) then as u16 / u32
 *   bool            0x00 or 0x01, any other byte is an error
 *   Option<T>       0x00 for None, 0x01 then T for Some
 *   enum            variant index as a u32 varint, then the variant's fields
 *   str, [u8], Vec  length as a varint, then the elements
 *   [T; N], struct  the elements / fields in order, no length
 *
 * Reader and writer keep a sticky error: after the first failure every call
 * does nothing and the error stays, so a message codec reads or writes all its
 * fields and checks once at the end.  Lengths and positions are uint8_t
 * because no frame is longer than 255 bytes.
 */
#ifndef TETHER_PC_H
#define TETHER_PC_H

#include <stdint.h>
#include "tether_err.h"

/** A cursor over bytes being decoded. */
typedef struct {
    const uint8_t *buf; /**< the message bytes */
    uint8_t len;        /**< how many bytes buf holds */
    uint8_t pos;        /**< next byte to read */
    tether_err_t err;   /**< TETHER_OK or the first error met */
} tether_reader_t;

/** A cursor over a buffer being encoded into. */
typedef struct {
    uint8_t *buf;     /**< where bytes go */
    uint8_t cap;      /**< room in buf */
    uint8_t len;      /**< bytes written so far */
    tether_err_t err; /**< TETHER_OK or the first error met */
} tether_writer_t;

/** Starts reading `len` bytes at `buf`.  No error codes. */
void tether_rd_init(tether_reader_t *r, const uint8_t *buf, uint8_t len);
/** Reads a raw byte (u8 / i8).  Error: TETHER_ERR_UNDECODABLE past the end
 *  (0 is returned then). */
uint8_t tether_rd_u8(tether_reader_t *r);
/** Reads a bool.  Error: TETHER_ERR_UNDECODABLE past the end or for a byte
 *  other than 0 and 1. */
uint8_t tether_rd_bool(tether_reader_t *r);
/** Reads a u16 varint.  Error: TETHER_ERR_UNDECODABLE past the end, longer
 *  than 3 bytes, or a value above 0xFFFF. */
uint16_t tether_rd_u16(tether_reader_t *r);
/** Reads a u32 varint (also enum variant indexes and lengths).  Error:
 *  TETHER_ERR_UNDECODABLE past the end, longer than 5 bytes, or a value
 *  above 0xFFFFFFFF. */
uint32_t tether_rd_u32(tether_reader_t *r);
/** Reads a message's variant index, as tether-protocol's read_varint: a u32
 *  varint of up to 5 bytes, where a value past 0xFFFFFFFF reads as
 *  0xFFFFFFFF (an unknown index like any other large one, not a malformed
 *  frame).  Error: TETHER_ERR_UNDECODABLE past the end or when a 5th byte
 *  still says more follow. */
uint32_t tether_rd_index(tether_reader_t *r);
/** Reads a zigzag i16.  Errors as tether_rd_u16. */
int16_t tether_rd_i16(tether_reader_t *r);
/** Reads a zigzag i32.  Errors as tether_rd_u32. */
int32_t tether_rd_i32(tether_reader_t *r);
/** Reads a length (a varint) and checks it against `max`.  Error:
 *  TETHER_ERR_UNDECODABLE as tether_rd_u32, or if the length exceeds `max`
 *  (0 is returned then). */
uint8_t tether_rd_len(tether_reader_t *r, uint8_t max);
/** Reads a length-prefixed byte string into `dst` (room for `max` bytes) and
 *  returns its length.  Errors as tether_rd_len, or past the end. */
uint8_t tether_rd_bytes(tether_reader_t *r, uint8_t *dst, uint8_t max);
/** Reads an enum variant index and checks it is below `count`.  Error:
 *  TETHER_ERR_UNDECODABLE as tether_rd_u32 or if the index is >= count. */
uint8_t tether_rd_variant(tether_reader_t *r, uint8_t count);
/** Checks the whole input was consumed.  Returns r->err, or
 *  TETHER_ERR_UNDECODABLE if bytes are left over. */
tether_err_t tether_rd_finish(const tether_reader_t *r);

/** Starts writing into `cap` bytes at `buf`.  No error codes. */
void tether_wr_init(tether_writer_t *w, uint8_t *buf, uint8_t cap);
/** Writes a raw byte (u8 / i8 / bool / Option tag).  Error:
 *  TETHER_ERR_NO_ROOM when the buffer is full. */
void tether_wr_u8(tether_writer_t *w, uint8_t v);
/** Writes a u16 / u32 / enum index / length as a varint.  Error:
 *  TETHER_ERR_NO_ROOM when the buffer is full. */
void tether_wr_u32(tether_writer_t *w, uint32_t v);
/** Writes a zigzag i32 (also i16, whose zigzag form is the same varint).
 *  Error: TETHER_ERR_NO_ROOM. */
void tether_wr_i32(tether_writer_t *w, int32_t v);
/** Writes a length-prefixed byte string of `len` bytes.  Errors:
 *  TETHER_ERR_NO_ROOM if it does not fit, or if len exceeds `max` (the
 *  field's capacity in the Rust type). */
void tether_wr_bytes(tether_writer_t *w, const uint8_t *src, uint8_t len,
                     uint8_t max);

/** Writes a u16 varint. */
#define tether_wr_u16(w, v) tether_wr_u32((w), (uint32_t)(uint16_t)(v))
/** Writes a zigzag i16. */
#define tether_wr_i16(w, v) tether_wr_i32((w), (int32_t)(int16_t)(v))
/** Writes a bool as 0 / 1. */
#define tether_wr_bool(w, v) tether_wr_u8((w), (uint8_t)((v) ? 1u : 0u))

#endif /* TETHER_PC_H */
