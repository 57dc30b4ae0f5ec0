/* tether_pc.c - postcard primitives; see tether_pc.h. */
#include "tether_pc.h"

/* Varint layout: 7 payload bits a byte, bit 7 says another byte follows. */
#define VARINT_MORE 0x80u
#define VARINT_BITS 0x7Fu
/* Longest varint of a u32, and the largest last byte it allows (4 bits). */
#define VARINT_U32_BYTES 5u
#define VARINT_U32_LAST_MAX 0x0Fu

void tether_rd_init(tether_reader_t *r, const uint8_t *buf, uint8_t len)
{
    r->buf = buf;
    r->len = len;
    r->pos = 0;
    r->err = TETHER_OK;
}

static void rd_fail(tether_reader_t *r)
{
    if (r->err == TETHER_OK) {
        r->err = TETHER_ERR_UNDECODABLE;
    }
}

uint8_t tether_rd_u8(tether_reader_t *r)
{
    uint8_t v;
    if (r->err != TETHER_OK || r->pos >= r->len) {
        rd_fail(r);
        return 0;
    }
    v = r->buf[r->pos];
    r->pos++;
    return v;
}

uint8_t tether_rd_bool(tether_reader_t *r)
{
    uint8_t v = tether_rd_u8(r);
    if (v > 1u) {
        rd_fail(r);
        return 0;
    }
    return v;
}

uint32_t tether_rd_u32(tether_reader_t *r)
{
    uint32_t out = 0;
    uint8_t i;
    uint8_t b;
    for (i = 0; i < VARINT_U32_BYTES; i++) {
        b = tether_rd_u8(r);
        if (r->err != TETHER_OK) {
            return 0;
        }
        out |= (uint32_t)(b & VARINT_BITS) << (7u * i);
        if ((b & VARINT_MORE) == 0u) {
            if (i == VARINT_U32_BYTES - 1u && b > VARINT_U32_LAST_MAX) {
                break;
            }
            return out;
        }
    }
    rd_fail(r);
    return 0;
}

uint32_t tether_rd_index(tether_reader_t *r)
{
    uint32_t out = 0;
    uint8_t i;
    uint8_t b;
    for (i = 0; i < VARINT_U32_BYTES; i++) {
        b = tether_rd_u8(r);
        if (r->err != TETHER_OK) {
            return 0;
        }
        if ((b & VARINT_MORE) == 0u) {
            if (i == VARINT_U32_BYTES - 1u && b > VARINT_U32_LAST_MAX) {
                return UINT32_MAX; /* past u32: as unknown as any large index */
            }
            return out | ((uint32_t)b << (7u * i));
        }
        out |= (uint32_t)(b & VARINT_BITS) << (7u * i);
    }
    rd_fail(r);
    return 0;
}

uint16_t tether_rd_u16(tether_reader_t *r)
{
    /* postcard caps a u16 varint at 3 bytes; the value check below rejects
     * what a 4th or 5th byte could add, and a 3-byte form above 0xFFFF. */
    uint8_t start = r->pos;
    uint32_t v = tether_rd_u32(r);
    if (r->err == TETHER_OK && ((uint8_t)(r->pos - start) > 3u || v > 0xFFFFu)) {
        rd_fail(r);
        return 0;
    }
    return (uint16_t)v;
}

int16_t tether_rd_i16(tether_reader_t *r)
{
    uint16_t z = tether_rd_u16(r);
    /* Undo zigzag without shifting a negative number. */
    if (z & 1u) {
        return (int16_t)(-(int32_t)(z >> 1) - 1);
    }
    return (int16_t)(z >> 1);
}

int32_t tether_rd_i32(tether_reader_t *r)
{
    uint32_t z = tether_rd_u32(r);
    if (z & 1u) {
        return (int32_t)(-(int32_t)(z >> 1) - 1);
    }
    return (int32_t)(z >> 1);
}

uint8_t tether_rd_len(tether_reader_t *r, uint8_t max)
{
    uint32_t n = tether_rd_u32(r);
    if (n > max) {
        rd_fail(r);
        return 0;
    }
    return (uint8_t)n;
}

uint8_t tether_rd_bytes(tether_reader_t *r, uint8_t *dst, uint8_t max)
{
    uint8_t n = tether_rd_len(r, max);
    uint8_t i;
    if (r->err != TETHER_OK) {
        return 0;
    }
    if (n > (uint8_t)(r->len - r->pos)) {
        rd_fail(r);
        return 0;
    }
    for (i = 0; i < n; i++) {
        dst[i] = r->buf[r->pos];
        r->pos++;
    }
    return n;
}

uint8_t tether_rd_variant(tether_reader_t *r, uint8_t count)
{
    uint32_t v = tether_rd_u32(r);
    if (v >= count) {
        rd_fail(r);
        return 0;
    }
    return (uint8_t)v;
}

tether_err_t tether_rd_finish(const tether_reader_t *r)
{
    if (r->err != TETHER_OK) {
        return r->err;
    }
    if (r->pos != r->len) {
        return TETHER_ERR_UNDECODABLE;
    }
    return TETHER_OK;
}

void tether_wr_init(tether_writer_t *w, uint8_t *buf, uint8_t cap)
{
    w->buf = buf;
    w->cap = cap;
    w->len = 0;
    w->err = TETHER_OK;
}

void tether_wr_u8(tether_writer_t *w, uint8_t v)
{
    if (w->err != TETHER_OK) {
        return;
    }
    if (w->len >= w->cap) {
        w->err = TETHER_ERR_NO_ROOM;
        return;
    }
    w->buf[w->len] = v;
    w->len++;
}

void tether_wr_u32(tether_writer_t *w, uint32_t v)
{
    while (v > VARINT_BITS) {
        tether_wr_u8(w, (uint8_t)((v & VARINT_BITS) | VARINT_MORE));
        v >>= 7;
    }
    tether_wr_u8(w, (uint8_t)v);
}

void tether_wr_i32(tether_writer_t *w, int32_t v)
{
    /* zigzag: 0 -1 1 -2 2 ... -> 0 1 2 3 4 ..., done on unsigned values so
     * no negative number is shifted. */
    uint32_t z = (uint32_t)v << 1;
    if (v < 0) {
        z = ~z;
    }
    tether_wr_u32(w, z);
}

void tether_wr_bytes(tether_writer_t *w, const uint8_t *src, uint8_t len,
                     uint8_t max)
{
    uint8_t i;
    if (len > max) {
        if (w->err == TETHER_OK) {
            w->err = TETHER_ERR_NO_ROOM;
        }
        return;
    }
    tether_wr_u32(w, len);
    for (i = 0; i < len; i++) {
        tether_wr_u8(w, src[i]);
    }
}
