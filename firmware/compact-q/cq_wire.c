/* cq_wire.c - frames in and out on global buffers (see cq_wire.h). */
#include "cq_wire.h"

#include "hal.h"

/* COBS: the largest code byte, a block of 254 data bytes with no zero after. */
#define COBS_MAX_CODE 0xFFu
/* CRC-16/MCRF4XX initial value. */
#define CRC_INIT 0xFFFFu
/* Bit 7 of a varint byte: more bytes follow. */
#define VARINT_MORE 0x80u
#define VARINT_BITS 0x7Fu
/* Largest last byte of a 3-byte u16 / 5-byte u32 varint (16 - 14, 32 - 28 bits). */
#define U16_LAST_MAX 0x03u
#define U32_LAST_MAX 0x0Fu

/* cq_rx_flags bits. */
#define RXF_STARTED 0x01u /* a byte of this frame has come */
#define RXF_ZERO    0x02u /* the current block ends in an implied zero */
#define RXF_DISCARD 0x04u /* dropping bytes up to the next 0x00 */

#ifndef cq_buf
uint8_t cq_buf[CQ_TX_BUF];
#endif
uint8_t cq_rx_len;
uint32_t cq_v32;
uint8_t cq_tx_len;
uint8_t cq_rd_pos;
uint8_t cq_rd_bad;

static uint8_t rx_pos;   /* decoded bytes of the frame in progress */
static uint8_t rx_left;  /* data bytes still due in the current COBS block */
static uint8_t rx_flags;
/* The CRC register over the decoded bytes (0 at the end of a good frame), and the one crc_byte works
 * on, each as two bytes: 16-bit shifts would cost sdcc's pic14 code temporaries and cycles. */
static uint8_t rx_crc_lo = (uint8_t)CRC_INIT;
static uint8_t rx_crc_hi = (uint8_t)(CRC_INIT >> 8);
static uint8_t crc_lo;
static uint8_t crc_hi;

/* One byte into crc_hi:crc_lo (avr-libc's _crc_ccitt_update:
 * d = b ^ lo; d ^= d << 4; crc = ((d << 8) | hi) ^ (d >> 4) ^ (d << 3), taken byte by byte: the low
 * byte is hi ^ (d >> 4) ^ (d << 3), the high byte d ^ (d >> 5)). */
static void crc_byte(uint8_t b)
{
    uint8_t d = (uint8_t)(b ^ crc_lo);
    d ^= (uint8_t)(d << 4);
    crc_lo = (uint8_t)(crc_hi ^ (uint8_t)(d >> 4) ^ (uint8_t)(d << 3));
    crc_hi = (uint8_t)(d ^ (uint8_t)(d >> 5));
}

static void rx_reset(void)
{
    rx_pos = 0u;
    rx_left = 0u;
    rx_flags = 0u;
    rx_crc_lo = (uint8_t)CRC_INIT;
    rx_crc_hi = (uint8_t)(CRC_INIT >> 8);
}

#ifndef CQ_WIRE_NO_INIT
/* io-server's PIC16F877 build defines CQ_WIRE_NO_INIT: gplink keeps unreferenced functions, and these
 * words do not fit beside it (it is 12 words short with them; its own init and the decoder's resync on
 * the first 0x00 cover a garbage start, tests/tests/io_server_pic.rs). */
void cq_wire_init(void)
{
    rx_reset();
    cq_rx_len = 0u;
    cq_tx_len = 0u;
    cq_rd_pos = 0u;
    cq_rd_bad = 0u;
    cq_v32 = 0u;
}
#endif

/* Stores a decoded byte; 0 if the buffer is full (the frame is then dropped). */
static uint8_t rx_store(uint8_t b)
{
    if (rx_pos >= CQ_RX_BUF) {
        rx_reset();
        rx_flags = RXF_DISCARD;
        return 0u;
    }
    cq_buf[rx_pos] = b;
    rx_pos++;
    crc_lo = rx_crc_lo;
    crc_hi = rx_crc_hi;
    crc_byte(b);
    rx_crc_lo = crc_lo;
    rx_crc_hi = crc_hi;
    return 1u;
}

uint8_t cq_rx_byte(uint8_t b)
{
    if (b == 0u) {
        uint8_t r = CQ_RX_FRAME;
        if (rx_flags & RXF_DISCARD) {
            rx_reset();
            return CQ_RX_MORE;
        }
        if (!(rx_flags & RXF_STARTED)) {
            return CQ_RX_EMPTY;
        }
        if (rx_left != 0u || rx_pos < 2u) {
            r = CQ_RX_BAD;
        } else if ((rx_crc_lo | rx_crc_hi) != 0u) {
            r = CQ_RX_CRC;
        }
        cq_rx_len = (uint8_t)(rx_pos - 2u);
        rx_reset();
        return r;
    }
    if (rx_flags & RXF_DISCARD) {
        return CQ_RX_MORE;
    }
    rx_flags |= RXF_STARTED;
    if (rx_left == 0u) {
        if ((rx_flags & RXF_ZERO) && !rx_store(0u)) {
            return CQ_RX_OVERSIZE;
        }
        rx_left = (uint8_t)(b - 1u);
        if (b != COBS_MAX_CODE) {
            rx_flags |= RXF_ZERO;
        } else {
            rx_flags &= (uint8_t)~RXF_ZERO;
        }
    } else {
        if (!rx_store(b)) {
            return CQ_RX_OVERSIZE;
        }
        rx_left--;
    }
    return CQ_RX_MORE;
}

void cq_begin(uint8_t seq, uint8_t kind)
{
    cq_tx_len = 0u;
    cq_put_u8(seq);
    cq_put_u8(kind);
}

void cq_put_u8(uint8_t v)
{
    /* Room for the CRC and the delimiter is kept; every reply fits (CQ_TX_BUF). */
    if (cq_tx_len < CQ_TX_BUF - 4u) {
        cq_tx_len++;
        cq_buf[cq_tx_len] = v;
    }
}

void cq_put_u16(uint16_t v)
{
    while (v >= VARINT_MORE) {
        cq_put_u8((uint8_t)((uint8_t)v | VARINT_MORE));
        v >>= 7;
    }
    cq_put_u8((uint8_t)v);
}

void cq_put_u32(void)
{
    while (cq_v32 >= VARINT_MORE) {
        cq_put_u8((uint8_t)((uint8_t)cq_v32 | VARINT_MORE));
        cq_v32 >>= 7;
    }
    cq_put_u8((uint8_t)cq_v32);
}

void cq_send(void)
{
    uint8_t i;
    uint8_t code_at = 0u;
    uint8_t code = 1u;
    uint8_t end;
    crc_lo = (uint8_t)CRC_INIT;
    crc_hi = (uint8_t)(CRC_INIT >> 8);
    for (i = 1u; i <= cq_tx_len; i++) {
        crc_byte(cq_buf[i]);
    }
    cq_buf[cq_tx_len + 1u] = crc_lo;
    cq_buf[cq_tx_len + 2u] = crc_hi;
    end = (uint8_t)(cq_tx_len + 3u);
    for (i = 1u; i < end; i++) {
        if (cq_buf[i] == 0u) {
            cq_buf[code_at] = code;
            code_at = i;
            code = 1u;
        } else {
            code++;
        }
    }
    cq_buf[code_at] = code;
    cq_buf[end] = 0u;
    for (i = 0u; i <= end; i++) {
        hal_tx(cq_buf[i]);
    }
}

uint8_t cq_get_u8(void)
{
    uint8_t v;
    if (cq_rd_pos >= cq_rx_len) {
        cq_rd_bad = 1u;
        return 0u;
    }
    v = cq_buf[cq_rd_pos];
    cq_rd_pos++;
    return v;
}

uint16_t cq_get_u16(void)
{
    uint8_t b0 = cq_get_u8();
    uint8_t b1;
    uint8_t b2;
    if (!(b0 & VARINT_MORE)) {
        return b0;
    }
    b1 = cq_get_u8();
    if (!(b1 & VARINT_MORE)) {
        return (uint16_t)((b0 & VARINT_BITS) | ((uint16_t)b1 << 7));
    }
    b2 = cq_get_u8();
    if (b2 > U16_LAST_MAX) {
        cq_rd_bad = 1u;
        return 0u;
    }
    return (uint16_t)((b0 & VARINT_BITS) | ((uint16_t)(b1 & VARINT_BITS) << 7)
                      | ((uint16_t)b2 << 14));
}

void cq_get_u32(void)
{
    /* Constant shifts only: a variable 32-bit shift is a library call on the PIC. */
    uint8_t b = cq_get_u8();
    cq_v32 = (uint8_t)(b & VARINT_BITS);
    if (!(b & VARINT_MORE)) {
        return;
    }
    b = cq_get_u8();
    cq_v32 |= (uint32_t)(b & VARINT_BITS) << 7;
    if (!(b & VARINT_MORE)) {
        return;
    }
    b = cq_get_u8();
    cq_v32 |= (uint32_t)(b & VARINT_BITS) << 14;
    if (!(b & VARINT_MORE)) {
        return;
    }
    b = cq_get_u8();
    cq_v32 |= (uint32_t)(b & VARINT_BITS) << 21;
    if (!(b & VARINT_MORE)) {
        return;
    }
    b = cq_get_u8();
    if (b > U32_LAST_MAX) {
        cq_rd_bad = 1u;
        cq_v32 = 0u;
        return;
    }
    cq_v32 |= (uint32_t)b << 28;
}
