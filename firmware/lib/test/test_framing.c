/*
 * test_framing.c - CRC, COBS, postcard primitives, the in-place frame
 * encoder, the streaming decoder, and every way a frame can be corrupted.
 *
 * Expected bytes come from outside this library: the CRC check value from the
 * CRC catalogue, COBS vectors from Cheshire and Baker's paper / Wikipedia's
 * table, varints from the postcard wire-format spec.
 */
#include <stdio.h>
#include <string.h>

#include "test.h"
#include "tether_cobs.h"
#include "tether_crc.h"
#include "tether_frame.h"
#include "tether_msg.h"
#include "tether_pc.h"
#include "tether_stream.h"

/* ---- CRC ---------------------------------------------------------------- */

static void test_crc(void)
{
    static const uint8_t check[] = "123456789";
    uint8_t buf[12];
    uint16_t crc;

    /* Catalogue check value of CRC-16/MCRF4XX. */
    CHECK(tether_crc(check, 9) == 0x6F91u, "crc(123456789) == 0x6F91");
    CHECK(tether_crc(check, 0) == 0xFFFFu, "crc of nothing is the init value");
    /* A message followed by its CRC, little-endian, leaves 0: the streaming
     * decoder relies on it. */
    memcpy(buf, check, 9);
    crc = tether_crc(buf, 9);
    buf[9] = (uint8_t)(crc & 0xFFu);
    buf[10] = (uint8_t)(crc >> 8);
    CHECK(tether_crc(buf, 11) == 0u, "crc over message ++ crc_le is 0");
    /* Non-zero init: leading zeros change the CRC. */
    buf[0] = 0;
    buf[1] = 0;
    CHECK(tether_crc(buf, 1) != tether_crc(buf, 2), "leading zeros are seen");
}

/* ---- COBS --------------------------------------------------------------- */

typedef struct {
    const char *name;
    uint8_t raw_len;
    uint8_t raw[8];
    uint8_t enc_len;
    uint8_t enc[9];
} cobs_vec_t;

static const cobs_vec_t cobs_vectors[] = {
    {"00", 1, {0x00}, 2, {0x01, 0x01}},
    {"00 00", 2, {0x00, 0x00}, 3, {0x01, 0x01, 0x01}},
    {"00 11 00", 3, {0x00, 0x11, 0x00}, 4, {0x01, 0x02, 0x11, 0x01}},
    {"11 22 00 33", 4, {0x11, 0x22, 0x00, 0x33}, 5, {0x03, 0x11, 0x22, 0x02, 0x33}},
    {"11 22 33 44", 4, {0x11, 0x22, 0x33, 0x44}, 5, {0x05, 0x11, 0x22, 0x33, 0x44}},
    {"11 00 00 00", 4, {0x11, 0x00, 0x00, 0x00}, 5, {0x02, 0x11, 0x01, 0x01, 0x01}},
    {"empty", 0, {0}, 1, {0x01}},
};

static void test_cobs_long(void)
{
    uint8_t raw[255];
    uint8_t enc[255];
    uint8_t dec[255];
    uint8_t n;
    uint8_t i;

    /* 01..FE (254 bytes): one full block, FF 01..FE. */
    for (i = 0; i < 254u; i++) {
        raw[i] = (uint8_t)(i + 1u);
    }
    CHECK_ERR(tether_cobs_encode(raw, 254, enc, sizeof enc, &n), TETHER_OK, "cobs 254");
    CHECK(n == 255u && enc[0] == 0xFFu && enc[1] == 0x01u && enc[254] == 0xFEu,
          "cobs 01..FE -> FF 01..FE");
    CHECK_ERR(tether_cobs_decode(enc, n, dec, sizeof dec, &n), TETHER_OK, "uncobs 254");
    CHECK_BYTES(dec, n, raw, 254, "uncobs 01..FE");
    /* 01..FE 11 (255 bytes) would encode to FF 01..FE 02 11, 257 bytes:
     * more than a uint8_t length holds, so it is NO_ROOM, not a wrap. */
    raw[254] = 0x11;
    CHECK_ERR(tether_cobs_encode(raw, 255, enc, 255, &n), TETHER_ERR_NO_ROOM,
              "cobs of 255 bytes into 255");
    /* 00 01..FD (254 bytes): 01 FE 01..FD, 255 bytes. */
    raw[0] = 0;
    for (i = 1; i < 254u; i++) {
        raw[i] = i;
    }
    CHECK_ERR(tether_cobs_encode(raw, 254, enc, 255, &n), TETHER_OK, "cobs 00 01..FD");
    CHECK(n == 255u && enc[0] == 0x01u && enc[1] == 0xFEu && enc[254] == 0xFDu,
          "cobs 00 01..FD -> 01 FE 01..FD");
    CHECK_ERR(tether_cobs_decode(enc, n, dec, sizeof dec, &n), TETHER_OK, "uncobs 00 01..FD");
    CHECK_BYTES(dec, n, raw, 254, "uncobs 00 01..FD");
}

static void test_cobs(void)
{
    uint8_t out[16];
    uint8_t n;
    unsigned i;
    static const uint8_t zero_inside[] = {0x03, 0x11, 0x00, 0x01};
    static const uint8_t past_end[] = {0x05, 0x11, 0x22};
    static const uint8_t four[] = {0x11, 0x22, 0x33, 0x44};

    for (i = 0; i < sizeof cobs_vectors / sizeof cobs_vectors[0]; i++) {
        const cobs_vec_t *v = &cobs_vectors[i];
        CHECK_ERR(tether_cobs_encode(v->raw, v->raw_len, out, sizeof out, &n),
                  TETHER_OK, v->name);
        CHECK_BYTES(out, n, v->enc, v->enc_len, v->name);
        CHECK_ERR(tether_cobs_decode(v->enc, v->enc_len, out, sizeof out, &n),
                  TETHER_OK, v->name);
        CHECK_BYTES(out, n, v->raw, v->raw_len, v->name);
    }
    test_cobs_long();
    CHECK_ERR(tether_cobs_decode(out, 0, out, sizeof out, &n), TETHER_ERR_EMPTY,
              "uncobs of nothing");
    CHECK_ERR(tether_cobs_decode(zero_inside, 4, out, sizeof out, &n), TETHER_ERR_COBS,
              "uncobs with a 00 inside");
    CHECK_ERR(tether_cobs_decode(past_end, 3, out, sizeof out, &n), TETHER_ERR_COBS,
              "uncobs with a block past the end");
    CHECK_ERR(tether_cobs_encode(four, 4, out, 4, &n), TETHER_ERR_NO_ROOM,
              "cobs into too small a buffer");
    CHECK_ERR(tether_cobs_decode(cobs_vectors[4].enc, 5, out, 3, &n), TETHER_ERR_NO_ROOM,
              "uncobs into too small a buffer");
}

/* ---- postcard primitives ------------------------------------------------ */

static void check_u32_bytes(uint32_t v, const uint8_t *want, uint8_t n, const char *ctx)
{
    uint8_t buf[8];
    tether_writer_t w;
    tether_reader_t r;
    tether_wr_init(&w, buf, sizeof buf);
    tether_wr_u32(&w, v);
    CHECK_BYTES(buf, w.len, want, n, ctx);
    tether_rd_init(&r, want, n);
    CHECK(tether_rd_u32(&r) == v && tether_rd_finish(&r) == TETHER_OK, ctx);
}

static void check_i32_bytes(int32_t v, const uint8_t *want, uint8_t n, const char *ctx)
{
    uint8_t buf[8];
    tether_writer_t w;
    tether_reader_t r;
    tether_wr_init(&w, buf, sizeof buf);
    tether_wr_i32(&w, v);
    CHECK_BYTES(buf, w.len, want, n, ctx);
    tether_rd_init(&r, want, n);
    CHECK(tether_rd_i32(&r) == v && tether_rd_finish(&r) == TETHER_OK, ctx);
}

static void check_rd_fails(const uint8_t *b, uint8_t n, uint8_t which, const char *ctx)
{
    tether_reader_t r;
    tether_rd_init(&r, b, n);
    switch (which) {
    case 0: (void)tether_rd_u16(&r); break;
    case 1: (void)tether_rd_u32(&r); break;
    case 2: (void)tether_rd_bool(&r); break;
    case 3: (void)tether_rd_i16(&r); break;
    default: (void)tether_rd_len(&r, 4); break;
    }
    CHECK_ERR(tether_rd_finish(&r), TETHER_ERR_UNDECODABLE, ctx);
}

static void test_postcard(void)
{
    static const uint8_t b0[] = {0x00}, b127[] = {0x7F}, b128[] = {0x80, 0x01},
                         b300[] = {0xAC, 0x02}, bffff[] = {0xFF, 0xFF, 0x03},
                         bmax[] = {0xFF, 0xFF, 0xFF, 0xFF, 0x0F},
                         zm1[] = {0x01}, z1[] = {0x02}, zm64[] = {0x7F},
                         z64[] = {0x80, 0x01};
    static const uint8_t u16_over[] = {0xFF, 0xFF, 0x04},
                         u16_long[] = {0x80, 0x80, 0x80, 0x00},
                         u32_over[] = {0xFF, 0xFF, 0xFF, 0xFF, 0x10},
                         u32_long[] = {0x80, 0x80, 0x80, 0x80, 0x80, 0x00},
                         cut[] = {0x80}, bool2[] = {0x02}, len5[] = {0x05},
                         i16_over[] = {0x80, 0x80, 0x04}, left[] = {0x01, 0x00};
    uint8_t buf[4];
    tether_writer_t w;
    tether_reader_t r;

    check_u32_bytes(0, b0, 1, "varint 0");
    check_u32_bytes(127, b127, 1, "varint 127");
    check_u32_bytes(128, b128, 2, "varint 128");
    check_u32_bytes(300, b300, 2, "varint 300");
    check_u32_bytes(0xFFFFu, bffff, 3, "varint 65535");
    check_u32_bytes(0xFFFFFFFFu, bmax, 5, "varint u32 max");
    check_i32_bytes(-1, zm1, 1, "zigzag -1");
    check_i32_bytes(1, z1, 1, "zigzag 1");
    check_i32_bytes(-64, zm64, 1, "zigzag -64");
    check_i32_bytes(64, z64, 2, "zigzag 64");
    check_i32_bytes((int32_t)(-2147483647 - 1), bmax, 5, "zigzag i32 min");
    tether_rd_init(&r, bffff, 3);
    CHECK(tether_rd_i16(&r) == -32768 && tether_rd_finish(&r) == TETHER_OK, "zigzag i16 min");
    tether_rd_init(&r, bffff, 3);
    CHECK(tether_rd_u16(&r) == 0xFFFFu && tether_rd_finish(&r) == TETHER_OK, "u16 max");

    check_rd_fails(u16_over, 3, 0, "u16 above 65535");
    check_rd_fails(u16_long, 4, 0, "u16 varint of 4 bytes");
    check_rd_fails(u32_over, 5, 1, "u32 above 2^32-1");
    check_rd_fails(u32_long, 6, 1, "u32 varint of 6 bytes");
    check_rd_fails(cut, 1, 1, "varint cut short");
    check_rd_fails(cut, 0, 1, "varint from nothing");
    check_rd_fails(bool2, 1, 2, "bool 2");
    check_rd_fails(i16_over, 3, 3, "i16 zigzag above 65535");
    check_rd_fails(len5, 1, 4, "length 5 over capacity 4");

    tether_rd_init(&r, left, 2);
    (void)tether_rd_u8(&r);
    CHECK_ERR(tether_rd_finish(&r), TETHER_ERR_UNDECODABLE, "bytes left over");

    tether_wr_init(&w, buf, 2);
    tether_wr_u32(&w, 300);
    CHECK_ERR(w.err, TETHER_OK, "varint 300 fits 2 bytes");
    tether_wr_u8(&w, 1);
    CHECK_ERR(w.err, TETHER_ERR_NO_ROOM, "writer full");
    tether_wr_init(&w, buf, 4);
    tether_wr_bytes(&w, buf, 3, 2);
    CHECK_ERR(w.err, TETHER_ERR_NO_ROOM, "bytes above their capacity");
}

/* ---- in-place frames against a reference built from the parts --------- */

/* A little deterministic generator so the frame test covers many shapes. */
static uint32_t rng_state = 12345u;
static uint8_t rng_byte(void)
{
    rng_state = rng_state * 1103515245u + 12345u;
    return (uint8_t)(rng_state >> 16);
}

static void test_frame_builder(void)
{
    uint8_t msg[TETHER_MSG_MAX + 1];
    uint8_t payload[TETHER_MSG_MAX + TETHER_CRC_LEN];
    uint8_t want[TETHER_FRAME_BUF + 1];
    uint8_t frame[TETHER_FRAME_BUF];
    uint8_t want_len;
    uint8_t frame_len;
    uint8_t len;
    uint8_t i;
    unsigned round;
    int all_ok = 1;
    uint16_t crc;
    tether_writer_t w;
    tether_stream_t s;
    const uint8_t *got;
    uint8_t got_len;

    for (round = 0; round < 2000u; round++) {
        len = (uint8_t)(1u + round % TETHER_MSG_MAX);
        for (i = 0; i < len; i++) {
            /* Half the rounds are zero-heavy to exercise COBS. */
            msg[i] = (round & 1u) ? (uint8_t)(rng_byte() & 0x03u) : rng_byte();
        }
        crc = tether_crc(msg, len);
        memcpy(payload, msg, len);
        payload[len] = (uint8_t)(crc & 0xFFu);
        payload[len + 1u] = (uint8_t)(crc >> 8);
        if (tether_cobs_encode(payload, (uint8_t)(len + 2u), want, sizeof want,
                               &want_len) != TETHER_OK) {
            all_ok = 0;
            break;
        }
        want[want_len] = 0;
        want_len++;

        tether_frame_begin(&w, frame);
        for (i = 0; i < len; i++) {
            tether_wr_u8(&w, msg[i]);
        }
        if (tether_frame_finish(&w, frame, &frame_len) != TETHER_OK ||
            frame_len != want_len || memcmp(frame, want, want_len) != 0) {
            all_ok = 0;
            CHECK_BYTES(frame, frame_len, want, want_len, "in-place frame vs cobs(msg ++ crc)");
            break;
        }
        tether_stream_init(&s);
        for (i = 0; i + 1u < frame_len; i++) {
            if (tether_stream_feed(&s, frame[i]) != TETHER_MORE) {
                all_ok = 0;
            }
        }
        if (tether_stream_feed(&s, frame[frame_len - 1u]) != TETHER_OK) {
            all_ok = 0;
        }
        got = tether_stream_msg(&s, &got_len);
        if (got_len != len || memcmp(got, msg, len) != 0) {
            all_ok = 0;
        }
        if (!all_ok) {
            break;
        }
    }
    CHECK(all_ok, "2000 frames of 1..TETHER_MSG_MAX bytes: in-place encoder == "
                  "cobs(msg ++ crc_le) ++ 00, and the stream decodes each back");

    /* The longest message fills the stream's buffer exactly and its frame
     * the frame buffer; one byte more does not fit. */
    tether_frame_begin(&w, frame);
    for (i = 0; i < TETHER_MSG_MAX; i++) {
        tether_wr_u8(&w, 0x5A);
    }
    CHECK_ERR(tether_frame_finish(&w, frame, &frame_len), TETHER_OK, "longest message");
    CHECK(frame_len == TETHER_FRAME_BUF, "longest frame is TETHER_FRAME_BUF bytes");
    tether_stream_init(&s);
    CHECK_ERR(tether_stream_feed_buf(&s, frame, frame_len, &i), TETHER_OK,
              "stream takes a frame that fills its buffer exactly");
    tether_wr_u8(&w, 0x5A);
    CHECK_ERR(tether_frame_finish(&w, frame, &frame_len), TETHER_ERR_NO_ROOM,
              "message one byte over TETHER_MSG_MAX");
    tether_frame_begin(&w, frame);
    CHECK_ERR(tether_frame_finish(&w, frame, &frame_len), TETHER_ERR_EMPTY,
              "frame of no message");
}

/* ---- corruption cases --------------------------------------------------- */

uint8_t test_decode_any(const uint8_t *msg, uint8_t len)
{
    tether_req_t req;
    tether_rep_t rep;
    if (len >= 2u && tether_kind_is_request(msg[1])) {
        return tether_decode_req(msg, len, &req);
    }
    return tether_decode_rep(msg, len, &rep);
}

/* Feeds `n` bytes to a fresh decoder and returns the result at the first
 * byte that ends a frame (TETHER_MORE if none did). */
static uint8_t feed_all(const uint8_t *b, unsigned n, tether_stream_t *s)
{
    unsigned i;
    uint8_t res = TETHER_MORE;
    tether_stream_init(s);
    for (i = 0; i < n; i++) {
        res = tether_stream_feed(s, b[i]);
        if (res != TETHER_MORE) {
            break;
        }
    }
    return res;
}

/* The result of a whole frame: the stream's error, or if the stream took it,
 * the message decoder's. */
static uint8_t frame_result(const uint8_t *b, unsigned n)
{
    tether_stream_t s;
    const uint8_t *msg;
    uint8_t len;
    uint8_t res = feed_all(b, n, &s);
    if (res != TETHER_OK) {
        return res;
    }
    msg = tether_stream_msg(&s, &len);
    return test_decode_any(msg, len);
}

void test_corruptions(const uint8_t *frame, uint8_t len, const char *name)
{
    uint8_t buf[TETHER_FRAME_BUF + 80];
    uint8_t is_code[TETHER_FRAME_BUF];
    uint8_t n = (uint8_t)(len - 1u); /* encoded bytes, delimiter left out */
    uint8_t pos;
    uint8_t i;
    uint8_t bit;
    uint8_t want;
    uint8_t last_code = 0;
    char ctx[160];
    int flips_ok = 1;
    int cuts_ok = 1;
    tether_stream_t s;

    if (len < 2u || len > TETHER_FRAME_BUF || frame[n] != 0u) {
        snprintf(ctx, sizeof ctx, "%.63s: not a frame ending in 00", name);
        CHECK(0, ctx);
        return;
    }
    snprintf(ctx, sizeof ctx, "%.63s: intact frame decodes", name);
    CHECK_ERR(frame_result(frame, len), TETHER_OK, ctx);

    /* Where the COBS code bytes are. */
    memset(is_code, 0, sizeof is_code);
    for (pos = 0; pos < n; pos = (uint8_t)(pos + frame[pos])) {
        is_code[pos] = 1;
        last_code = pos;
    }

    /* Every single-bit flip of a data byte that does not make it 0x00 keeps
     * the COBS structure, and a CRC-16 catches every single-bit error. */
    for (i = 0; i < n; i++) {
        if (is_code[i]) {
            continue;
        }
        for (bit = 0; bit < 8u; bit++) {
            memcpy(buf, frame, len);
            buf[i] = (uint8_t)(buf[i] ^ (1u << bit));
            if (buf[i] == 0u) {
                continue;
            }
            want = TETHER_ERR_CRC;
            if (frame_result(buf, len) != want) {
                snprintf(ctx, sizeof ctx, "%.63s: bit %u of byte %u flipped", name, bit, i);
                CHECK_ERR(frame_result(buf, len), want, ctx);
                flips_ok = 0;
            }
        }
    }
    snprintf(ctx, sizeof ctx, "%.63s: every data-byte bit flip is ERR_CRC", name);
    CHECK(flips_ok, ctx);

    /* Truncation to k encoded bytes, then the delimiter: nothing is EMPTY;
     * a cut inside a COBS block is ERR_COBS; a cut at a block boundary
     * leaves valid COBS, too short for a CRC (ERR_SHORT) or with a wrong
     * one, except when the block cut off is
     * the lone 01 of a trailing 0x00 (CRC high byte 0): then the CRC still
     * checks (this CRC's property) and the message, one byte short, is
     * ERR_UNDECODABLE. */
    for (i = 0; i < n; i++) {
        memcpy(buf, frame, i);
        buf[i] = 0;
        if (i == 0u) {
            want = TETHER_ERR_EMPTY;
        } else if (!is_code[i]) {
            want = TETHER_ERR_COBS;
        } else if (i <= 2u) {
            /* Below 254 bytes, a cut at a block boundary after i encoded
             * bytes leaves i - 1 decoded bytes. */
            want = TETHER_ERR_SHORT;
        } else if (i == last_code && frame[i] == 1u && i + 1u == n) {
            want = TETHER_ERR_UNDECODABLE;
        } else {
            want = TETHER_ERR_CRC;
        }
        if (frame_result(buf, (unsigned)i + 1u) != want) {
            snprintf(ctx, sizeof ctx, "%.63s: cut to %u of %u bytes", name, i, n);
            CHECK_ERR(frame_result(buf, (unsigned)i + 1u), want, ctx);
            cuts_ok = 0;
        }
    }
    snprintf(ctx, sizeof ctx, "%.63s: every truncation gives its exact error", name);
    CHECK(cuts_ok, ctx);

    /* Extra byte before the delimiter.  01 opens an empty block, so the
     * decoded bytes gain a trailing 0x00, which leaves this CRC's residue 0:
     * only the message decoder's "no bytes left over" rule catches it. */
    memcpy(buf, frame, n);
    buf[n] = 0x01;
    buf[n + 1u] = 0;
    snprintf(ctx, sizeof ctx, "%.63s: extra 01 before the delimiter", name);
    CHECK_ERR(frame_result(buf, (unsigned)n + 2u), TETHER_ERR_UNDECODABLE, ctx);
    buf[n] = 0x05;
    snprintf(ctx, sizeof ctx, "%.63s: extra 05 before the delimiter", name);
    CHECK_ERR(frame_result(buf, (unsigned)n + 2u), TETHER_ERR_COBS, ctx);

    /* Bad COBS code: the first block claims one byte more than remain. */
    memcpy(buf, frame, len);
    buf[0] = (uint8_t)(n + 1u);
    snprintf(ctx, sizeof ctx, "%.63s: first code byte past the end", name);
    CHECK_ERR(frame_result(buf, len), TETHER_ERR_COBS, ctx);
    /* ... and the last block one byte more than remain. */
    memcpy(buf, frame, len);
    buf[last_code] = (uint8_t)(n - last_code + 1u);
    snprintf(ctx, sizeof ctx, "%.63s: last code byte past the end", name);
    CHECK_ERR(frame_result(buf, len), TETHER_ERR_COBS, ctx);

    /* Oversize: the frame behind TETHER_STREAM_BUF + 2 empty COBS blocks
     * (01 01 ...: each code after the first adds a 0x00) with no delimiter
     * between is one frame too long, reported at the first byte too many,
     * after which the decoder is quiet up to the 0x00; the next frame
     * decodes. */
    memset(buf, 0x01, TETHER_STREAM_BUF + 2u);
    memcpy(buf + TETHER_STREAM_BUF + 2u, frame, len);
    memcpy(buf + TETHER_STREAM_BUF + 2u + len, frame, len);
    {
        uint8_t total = (uint8_t)(TETHER_STREAM_BUF + 2u + 2u * len);
        uint8_t got[4];
        uint8_t at[4];
        uint8_t ngot = 0;
        uint8_t res;
        tether_stream_init(&s);
        for (i = 0; i < total; i++) {
            res = tether_stream_feed(&s, buf[i]);
            if (res != TETHER_MORE && ngot < 4u) {
                got[ngot] = res;
                at[ngot] = i;
                ngot++;
            }
        }
        snprintf(ctx, sizeof ctx, "%.63s: behind %u empty blocks: OVERSIZE at byte %u, then OK",
                 name, TETHER_STREAM_BUF + 2u, TETHER_STREAM_BUF + 1u);
        CHECK(ngot == 2u && got[0] == TETHER_ERR_OVERSIZE && at[0] == TETHER_STREAM_BUF + 1u &&
              got[1] == TETHER_OK, ctx);
    }
}

/* ---- streaming ---------------------------------------------------------- */

static void test_stream(void)
{
    uint8_t frames[3][TETHER_FRAME_BUF];
    uint8_t lens[3];
    uint8_t line[300];
    uint8_t want_res[16];
    uint8_t nwant = 0;
    unsigned n = 0;
    unsigned chunk;
    unsigned k;
    uint8_t i;
    uint8_t used;
    uint8_t res;
    uint8_t nres;
    int chunks_ok = 1;
    tether_req_t req;
    tether_stream_t s;
    const uint8_t *msg;
    uint8_t mlen;
    static const uint8_t garbage_cobs[] = {0xAB, 0xCD, 0xEF};
    static const uint8_t zeros[] = {0x00, 0x00};
    static const uint8_t short1[] = {0x01, 0x00};
    static const uint8_t short2[] = {0x03, 0x01, 0x02, 0x00};
    static const uint8_t short_one[] = {0x02, 0x07, 0x00};
    static const uint8_t crc_of_nothing[] = {0x03, 0xFF, 0xFF, 0x00};

    /* Three frames: a Ping, a ServoWrite, an IdentityRequest. */
    memset(&req, 0, sizeof req);
    req.seq = 1;
    req.kind = TETHER_PING;
    req.u.ping.host_time_us = 0x01000000u;
    CHECK_ERR(tether_encode_req(&req, frames[0], &lens[0]), TETHER_OK, "encode Ping");
    req.seq = 2;
    req.kind = TETHER_SERVO_WRITE;
    req.u.servo_write.pin = 9;
    req.u.servo_write.kind = TETHER_SERVO_MICROS;
    req.u.servo_write.micros = 1500;
    CHECK_ERR(tether_encode_req(&req, frames[1], &lens[1]), TETHER_OK, "encode ServoWrite");
    req.seq = 0;
    req.kind = TETHER_IDENTITY_REQUEST;
    CHECK_ERR(tether_encode_req(&req, frames[2], &lens[2]), TETHER_OK,
              "encode IdentityRequest");

    /* The line: 00, garbage + 00, frame 0, 00 00, frame 1, 70 bytes of
     * garbage with no 00 glued to frame 2 (one oversize result, then quiet
     * up to frame 2's 00), frame 2, frame 0 again. */
    line[n++] = 0x00;
    want_res[nwant++] = TETHER_ERR_EMPTY;
    memcpy(line + n, garbage_cobs, 3);
    n += 3;
    line[n++] = 0x00;
    want_res[nwant++] = TETHER_ERR_COBS;
    memcpy(line + n, frames[0], lens[0]);
    n += lens[0];
    want_res[nwant++] = TETHER_OK;
    memcpy(line + n, zeros, 2);
    n += 2;
    want_res[nwant++] = TETHER_ERR_EMPTY;
    want_res[nwant++] = TETHER_ERR_EMPTY;
    memcpy(line + n, frames[1], lens[1]);
    n += lens[1];
    want_res[nwant++] = TETHER_OK;
    memset(line + n, 0x33, 70);
    n += 70;
    memcpy(line + n, frames[2], lens[2]);
    n += lens[2];
    want_res[nwant++] = TETHER_ERR_OVERSIZE;
    memcpy(line + n, frames[2], lens[2]);
    n += lens[2];
    want_res[nwant++] = TETHER_OK;
    memcpy(line + n, frames[0], lens[0]);
    n += lens[0];
    want_res[nwant++] = TETHER_OK;

    /* Fed in every chunk size from 1 byte to the whole line, the results
     * and decoded messages are the same. */
    for (chunk = 1; chunk <= n; chunk++) {
        uint8_t seqs[4];
        uint8_t nseq = 0;
        tether_stream_init(&s);
        nres = 0;
        k = 0;
        while (k < n) {
            uint8_t take = (uint8_t)((n - k < chunk) ? (n - k) : chunk);
            res = tether_stream_feed_buf(&s, line + k, take, &used);
            k += used;
            if (res == TETHER_MORE) {
                continue;
            }
            if (nres >= nwant || res != want_res[nres]) {
                chunks_ok = 0;
            }
            nres++;
            if (res == TETHER_OK) {
                msg = tether_stream_msg(&s, &mlen);
                if (tether_decode_req(msg, mlen, &req) != TETHER_OK || nseq >= 4u) {
                    chunks_ok = 0;
                } else {
                    seqs[nseq++] = req.seq;
                }
            }
        }
        if (nres != nwant || nseq != 4u || seqs[0] != 1u || seqs[1] != 2u ||
            seqs[2] != 0u || seqs[3] != 1u) {
            chunks_ok = 0;
        }
        if (!chunks_ok) {
            printf("  (chunk size %u)\n", chunk);
            break;
        }
    }
    CHECK(chunks_ok, "stream with garbage, empty and oversize frames gives the same "
                     "results in every chunk size");

    /* Too short to carry a CRC; and the CRC of nothing (CRC of empty is
     * FFFF, 03 01 02 decodes to 01 02). */
    CHECK_ERR(feed_all(short1, 2, &s), TETHER_ERR_SHORT, "frame of 0 decoded bytes");
    CHECK_ERR(feed_all(short_one, 3, &s), TETHER_ERR_SHORT, "frame of 1 decoded byte");
    CHECK_ERR(feed_all(short2, 4, &s), TETHER_ERR_CRC, "frame of 2 decoded bytes, bad CRC");
    CHECK_ERR(feed_all(crc_of_nothing, 4, &s), TETHER_OK, "frame of a CRC and nothing else");
    CHECK(s.ready == 0u, "... holds a message of 0 bytes");
    /* Oversize by exactly one byte: TETHER_STREAM_BUF + 1 empty blocks fill
     * the buffer with zeros, one more overflows it at once. */
    tether_stream_init(&s);
    res = TETHER_MORE;
    for (i = 0; i <= TETHER_STREAM_BUF; i++) {
        res = tether_stream_feed(&s, 0x01);
        if (res != TETHER_MORE) {
            break;
        }
    }
    CHECK(res == TETHER_MORE, "TETHER_STREAM_BUF + 1 empty blocks fit");
    CHECK_ERR(tether_stream_feed(&s, 0x01), TETHER_ERR_OVERSIZE,
              "one empty block more is oversize, at once");
    CHECK_ERR(tether_stream_feed(&s, 0x07), TETHER_MORE, "bytes after oversize are dropped");
    CHECK_ERR(tether_stream_feed(&s, 0x00), TETHER_MORE, "... up to the 00, quietly");
    CHECK_ERR(feed_all(frames[0], lens[0], &s), TETHER_OK, "fresh frame after oversize");
    /* A full (FF) block implies no zero: FF + 254 bytes would be 254
     * decoded bytes, oversize at the byte after TETHER_STREAM_BUF data. */
    tether_stream_init(&s);
    res = tether_stream_feed(&s, 0xFF);
    for (i = 0; i < TETHER_STREAM_BUF && res == TETHER_MORE; i++) {
        res = tether_stream_feed(&s, 0x11);
    }
    CHECK(res == TETHER_MORE, "FF block: TETHER_STREAM_BUF data bytes fit");
    CHECK_ERR(tether_stream_feed(&s, 0x11), TETHER_ERR_OVERSIZE, "FF block: one more is oversize");
}

/* ---- message-level errors ----------------------------------------------- */

static uint8_t frame_of(const uint8_t *msg, uint8_t len)
{
    uint8_t frame[TETHER_FRAME_BUF];
    uint8_t flen;
    uint8_t i;
    tether_writer_t w;
    tether_frame_begin(&w, frame);
    for (i = 0; i < len; i++) {
        tether_wr_u8(&w, msg[i]);
    }
    if (tether_frame_finish(&w, frame, &flen) != TETHER_OK) {
        return 0xFF;
    }
    return frame_result(frame, flen);
}

static void test_messages(void)
{
    static const uint8_t seq_only[] = {0x07};
    static const uint8_t idx_33[] = {0x07, 33};
    static const uint8_t idx_big[] = {0x07, 0x80, 0x01};
    static const uint8_t idx_over[] = {0x07, 0xFF, 0xFF, 0xFF, 0xFF, 0x1F};
    static const uint8_t idx_endless[] = {0x07, 0x80, 0x80, 0x80, 0x80, 0x80};
    static const uint8_t bad_bool[] = {0x07, TETHER_DIGITAL_WRITE, 13, 2};
    static const uint8_t bad_mode[] = {0x07, TETHER_SET_PIN_MODE, 13, TETHER_PIN_MODE_COUNT};
    static const uint8_t bad_servo[] = {0x07, TETHER_SERVO_WRITE, 9, 2, 90};
    static const uint8_t ping_cut[] = {0x07, TETHER_PING, 0x80};
    static const uint8_t u16_over[] = {0x07, TETHER_SAMPLING_INTERVAL, 0xFF, 0xFF, 0x04};
    static const uint8_t caps_over[] = {0x07, TETHER_CAPABILITY_REPLY, 41};
    static const uint8_t err_code[] = {0x07, TETHER_ERROR, TETHER_CODE_COUNT};
    static const uint8_t extra[] = {0x07, TETHER_OBSERVE, 0x00};
    uint8_t frame[TETHER_FRAME_BUF];
    uint8_t flen;
    tether_req_t req;
    tether_rep_t rep;

    CHECK_ERR(frame_of(seq_only, 1), TETHER_ERR_UNDECODABLE, "seq and no body");
    CHECK_ERR(frame_of(idx_33, 2), TETHER_ERR_UNKNOWN, "variant index 33");
    CHECK_ERR(frame_of(idx_big, 3), TETHER_ERR_UNKNOWN, "variant index 128");
    /* Past u32: unknown, as tether-protocol's read_varint saturates it. */
    CHECK_ERR(frame_of(idx_over, 6), TETHER_ERR_UNKNOWN, "variant index past u32");
    CHECK_ERR(frame_of(idx_endless, 6), TETHER_ERR_UNDECODABLE, "variant index varint never ends");
    CHECK_ERR(tether_decode_req(idx_33 + 0, 2, &req), TETHER_ERR_UNKNOWN, "decode_req 33");
    {
        static const uint8_t ident[] = {0x07, TETHER_ACK};
        static const uint8_t obs[] = {0x07, TETHER_OBSERVE};
        CHECK_ERR(tether_decode_req(ident, 2, &req), TETHER_ERR_UNKNOWN,
                  "a device -> host variant sent to the device");
        CHECK_ERR(tether_decode_rep(obs, 2, &rep), TETHER_ERR_UNKNOWN,
                  "a host -> device variant sent to the host");
    }
    CHECK_ERR(frame_of(bad_bool, 4), TETHER_ERR_UNDECODABLE, "bool 2");
    CHECK_ERR(frame_of(bad_mode, 4), TETHER_ERR_UNDECODABLE, "PinMode index 6");
    CHECK_ERR(frame_of(bad_servo, 5), TETHER_ERR_UNDECODABLE, "ServoValue index 2");
    CHECK_ERR(frame_of(ping_cut, 3), TETHER_ERR_UNDECODABLE, "Ping's u32 cut short");
    CHECK_ERR(frame_of(u16_over, 5), TETHER_ERR_UNDECODABLE, "u16 field above 65535");
    CHECK_ERR(frame_of(caps_over, 3), TETHER_ERR_UNDECODABLE, "pin list of 41 > 40");
    CHECK_ERR(frame_of(err_code, 3), TETHER_ERR_UNDECODABLE, "ErrorCode index 6");
    CHECK_ERR(frame_of(extra, 3), TETHER_ERR_UNDECODABLE, "a byte after Observe");

    /* The reply code of each error, as tether-protocol's FrameError::code. */
    CHECK(tether_err_code(TETHER_ERR_CRC) == TETHER_CODE_BAD_CRC, "CRC -> BadCrc");
    CHECK(tether_err_code(TETHER_ERR_OVERSIZE) == TETHER_CODE_TOO_LONG, "OVERSIZE -> TooLong");
    CHECK(tether_err_code(TETHER_ERR_UNKNOWN) == TETHER_CODE_UNKNOWN_MESSAGE,
          "UNKNOWN -> UnknownMessage");
    CHECK(tether_err_code(TETHER_ERR_COBS) == TETHER_CODE_UNDECODABLE, "COBS -> Undecodable");
    CHECK(tether_err_code(TETHER_ERR_SHORT) == TETHER_CODE_UNDECODABLE, "SHORT -> Undecodable");
    CHECK(tether_err_code(TETHER_ERR_UNDECODABLE) == TETHER_CODE_UNDECODABLE,
          "UNDECODABLE -> Undecodable");
    CHECK(tether_err_code(TETHER_ERR_EMPTY) == TETHER_CODE_NONE, "EMPTY -> no reply");
    CHECK(tether_err_code(TETHER_OK) == TETHER_CODE_NONE, "OK -> no reply");

    memset(&req, 0, sizeof req);
    req.kind = TETHER_ACK;
    CHECK_ERR(tether_encode_req(&req, frame, &flen), TETHER_ERR_UNKNOWN,
              "encode_req of a device -> host kind");
    memset(&rep, 0, sizeof rep);
    rep.kind = TETHER_OBSERVE;
    CHECK_ERR(tether_encode_rep(&rep, frame, &flen), TETHER_ERR_UNKNOWN,
              "encode_rep of a host -> device kind");
    rep.kind = TETHER_BODY_VARIANTS;
    CHECK_ERR(tether_encode_rep(&rep, frame, &flen), TETHER_ERR_UNKNOWN,
              "encode_rep of kind 33");
    rep.kind = TETHER_OBSERVATION;
    rep.u.observation.sensor_count = TETHER_SENSOR_CAP + 1u;
    CHECK_ERR(tether_encode_rep(&rep, frame, &flen), TETHER_ERR_NO_ROOM,
              "Observation with 9 sensors");
    rep.kind = TETHER_CAPABILITY_REPLY;
    rep.u.capability_reply.count = TETHER_PIN_CAP + 1u;
    CHECK_ERR(tether_encode_rep(&rep, frame, &flen), TETHER_ERR_NO_ROOM,
              "CapabilityReply with 41 pins");
}

void test_framing(void)
{
    test_crc();
    test_cobs();
    test_postcard();
    test_frame_builder();
    test_stream();
    test_messages();
}
