/*
 * pic_wire.h - the messages of io-server's PIC16F877 build (pic_wire.c):
 * the request in cq_buf decoded into io_req, io_rep encoded and sent.
 */
#ifndef IO_PIC_WIRE_H
#define IO_PIC_WIRE_H

#include <stdint.h>

/** Decodes cq_buf[0 .. cq_rx_len) into io_req, as tether_decode_req:
 *  returns TETHER_CODE_NONE, or the ErrorCode to reply with
 *  (UnknownMessage for a variant past the table, a device -> host one or a
 *  learner's request with fields; Undecodable for anything malformed or
 *  bytes left over). */
uint8_t wire_decode_req(void);

/* io_send (io_core.h) is pic_wire.c's too: io_rep encoded into cq_buf and
 * sent with cq_send. */

#endif /* IO_PIC_WIRE_H */
