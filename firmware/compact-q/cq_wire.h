/*
 * cq_wire.h - a lean device side of tether's wire protocol for compact-q:
 * the same frames as firmware/lib and protocol/ (checked against the Rust
 * decoder by the emulator tests), but on global buffers with no pointers, so
 * that sdcc's pic14 code calls no generic-pointer helpers and the receive
 * path stays well inside the ~520 instruction cycles a byte of 19200 baud
 * leaves the PIC16F877.
 *
 *   frame = COBS(payload ++ crc16_le) ++ 0x00, CRC-16/MCRF4XX (init 0xFFFF)
 *
 * Receive (cq_rx_byte): the state machine of tether-protocol's Decoder<N>
 * with N = CQ_RX_BUF, result for result.  Transmit: the payload is written at
 * cq_tx + 1 with cq_put_*, then cq_send appends the CRC, COBS-encodes in
 * place (every reply is below 254 bytes, so one code byte in front is all
 * COBS adds) and sends the frame.
 */
#ifndef CQ_WIRE_H
#define CQ_WIRE_H

#include <stdint.h>

/** Decoded bytes (payload + CRC) of the largest frame accepted: the largest
 *  request compact-q takes, LearnStart (seq 1 + body 18 + CRC 2 = 21), and
 *  room to spare.  A frame decoding to more is answered Error(TooLong). */
#ifndef CQ_RX_BUF
#define CQ_RX_BUF 24u
#endif
/** Largest frame accepted, delimiter included (Identity.max_frame). */
#define CQ_MAX_FRAME (CQ_RX_BUF + 2u)
/** Frame buffer: the largest reply, RewardStats (seq 1 + body 44), plus
 *  CRC 2, the COBS code byte and the delimiter. */
#define CQ_TX_BUF 49u
/* (A build may give a smaller CQ_RX_BUF, its largest request; firmware/float-q does, and defines
 * cq_buf as part of its own union, so that it declares and defines the buffer itself.) */

/* cq_rx_byte results. */
#define CQ_RX_MORE     0u /**< taken, no result yet */
#define CQ_RX_FRAME    1u /**< a good frame: cq_buf[0 .. cq_rx_len) is the payload */
#define CQ_RX_EMPTY    2u /**< a 0x00 with nothing before it: stay silent */
#define CQ_RX_OVERSIZE 3u /**< decodes past CQ_RX_BUF: Error(TooLong), rest dropped */
#define CQ_RX_BAD      4u /**< COBS error or shorter than the CRC: Error(Undecodable) */
#define CQ_RX_CRC      5u /**< CRC mismatch: Error(BadCrc) */

/** One buffer both ways (RAM is 368 bytes): the decoded bytes of the frame
 *  coming in (payload + CRC, at most CQ_RX_BUF), then, once its fields are
 *  read, the reply going out (payload at cq_buf[1 ..]).  A request's fields
 *  must all be read before cq_begin. */
#ifndef cq_buf
extern uint8_t cq_buf[CQ_TX_BUF];
#endif
/** After CQ_RX_FRAME: payload bytes in cq_buf. */
extern uint8_t cq_rx_len;
/** The u32 that cq_put_u32 writes and cq_get_u32 reads (a global, as
 *  sdcc's pic14 code keeps every function's temporaries apart). */
extern uint32_t cq_v32;
/** Payload bytes written so far (at cq_tx + 1). */
extern uint8_t cq_tx_len;
/** Read position in cq_rx while a request is parsed. */
extern uint8_t cq_rd_pos;
/** Set by a read past the payload or a malformed varint. */
extern uint8_t cq_rd_bad;

/** Every first value of the wire path (decoder state, buffer lengths, reader): RAM is undefined at
 * power-on and sdcc's pic14 start-up clears nothing, so main calls this before the first byte. */
void cq_wire_init(void);

/** Feeds one received byte; returns a CQ_RX_* result. */
uint8_t cq_rx_byte(uint8_t b);

/** Starts a reply: seq, then the variant index. */
void cq_begin(uint8_t seq, uint8_t kind);
/** Appends a raw byte. */
void cq_put_u8(uint8_t v);
/** Appends a u16 varint. */
void cq_put_u16(uint16_t v);
/** Appends cq_v32 as a u32 varint (cq_v32 is consumed). */
void cq_put_u32(void);
/** CRC, COBS and delimiter, then sends the frame (hal_tx). */
void cq_send(void);

/** Reads a raw byte of the payload (0 and cq_rd_bad past the end). */
uint8_t cq_get_u8(void);
/** Reads a u16 varint as postcard does (at most 3 bytes, the third at most
 *  3; overlong forms accepted); 0 and cq_rd_bad when malformed. */
uint16_t cq_get_u16(void);
/** Reads a u32 varint into cq_v32 (at most 5 bytes, the fifth at most 15). */
void cq_get_u32(void);

#endif /* CQ_WIRE_H */
