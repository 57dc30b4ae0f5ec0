/*
 * pic_main.c - io-server's frame path, interrupt and main loop on the
 * PIC16F877 (4 MHz, 19200 baud).  What each request does is io_core.c's,
 * shared with the ATmega328P build.
 *
 * The frames are compact-q's lean wire code (../compact-q/cq_wire.c: COBS
 * and CRC byte by byte on global buffers, the results of tether-protocol's
 * Decoder): firmware/lib's pointer-based reader and writer do not fit this
 * chip with sdcc 4.2.0 (tether_pc.c alone asks 173 bytes of temporaries in
 * one bank, tether_write_rep 1,757 words).  So this file decodes a request
 * from cq_buf into io_req field by field, as tether_decode_req does, and
 * encodes io_rep with cq_put_*, as tether_write_rep does; the tests check
 * every kind against tether-protocol.
 *
 * cq_buf holds the frame coming in and, once its fields are read, the
 * reply: so reports are sent only while no frame is half received.
 */
#include "board.h"
#include "clock.h"
#include "counters.h"
#include "cq_wire.h"
#include "io_core.h"
#include "pic16f877.h"
#include "pic_encoder.h"
#include "pic_timer.h"
#include "pic_uart.h"
#include "pins.h"
#include "robot.h"
#include "servo.h"

/* XT oscillator, watchdog off, power-up timer and brown-out reset on, LVP off. */
__code uint16_t __at(CONFIG_WORD_ADDR) cfg = TETHER_PIC16F877_CONFIG_DEFAULT;

/* postcard's bool bytes. */
#define PC_TRUE 1u

/** Starts of main since power-on: zeroed when PCON says power-on (NOT_POR
 *  clear), so a restart without one (a jump to 0, a stack overflow's
 *  wrong return, a brown-out) makes it 2 or more; tests read it by its
 *  symbol.  Not initialised by the start-up code (sdcc pic14 clears no
 *  RAM it has no initial value for). */
uint8_t io_boots;

/* A frame is half received: cq_buf holds it (no report may be built). */
static uint8_t frame_open;
/* The decoder drops bytes up to the next 0x00 (cq_buf is free). */
static uint8_t discarding;

void isr(void) __interrupt 0
{
    PIC_UART_ISR()
    PIC_ENCODER_ISR()
    if (PIR1 & PIR1_CCP1IF_MASK) {
        timer_isr_body();
    }
}

/* The reply encoder is table-driven: sdcc's pic14 code for one cq_put_*
 * call per field (as tether_write_rep has) took 844 words, a tenth of the
 * chip.  Each reply kind has a field list; the encoder walks io_rep's
 * bytes in order with FSR / INDF (sdcc lays structs out packed and
 * little-endian) and writes each field as postcard does. */
#define F_END 0u  /* end of the list */
#define F_U8 1u   /* u8 / bool / small enum index: one raw byte */
#define F_U16 2u  /* u16 (2 bytes): varint */
#define F_U32 3u  /* u32 (4 bytes): varint */
#define F_I16 4u  /* i16 (2 bytes): zigzag varint */
#define F_I32 5u  /* i32 (4 bytes): zigzag varint */
/* A Vec: a count byte, then `cap` elements of the type in the low bits, of
 * which the first `count` are sent (length varint: counts are below 128). */
#define F_VEC(type, cap) (uint8_t)(0x80u | ((cap) << 3) | (type))
#define F_VEC_BIT 0x80u
#define F_TYPE_MASK 0x07u
#define F_CAP_SHIFT 3u
#define F_CAP_MASK 0x0Fu
/* The longest field lists. */
#define F_LIST 13u

/* Field lists by reply kind, as tether_write_rep writes them.  Capacities
 * above 15 do not fit the 4 bits: CapabilityReply's 40 pins and
 * Identity's 12 name bytes are F_VEC_BYTES. */
#define F_VEC_BYTES 0x78u /* a byte Vec whose capacity follows in the next entry */

static const uint8_t f_identity[F_LIST] = {
    F_U8, F_VEC_BYTES, TETHER_FIRMWARE_NAME_CAP, F_U8, F_U8, F_U8, F_U8,
    F_U32, F_U32, F_U16, F_U16, F_U16, F_U16};
static const uint8_t f_pong[] = {F_U32, F_U32, F_END};
static const uint8_t f_u8_u8[] = {F_U8, F_U8, F_END};
static const uint8_t f_u8_u16[] = {F_U8, F_U16, F_END};
static const uint8_t f_u8[] = {F_U8, F_END};
static const uint8_t f_capability[] = {F_VEC_BYTES, TETHER_PIN_CAP, F_END};
static const uint8_t f_observation[] = {
    F_U32, F_VEC(F_U16, TETHER_SENSOR_CAP), F_VEC(F_I32, TETHER_ENCODER_CAP), F_END};
static const uint8_t f_act_done[] = {F_U8, F_U32, F_END};
static const uint8_t f_reward_stats[] = {
    F_U16, F_U16, F_VEC(F_I16, TETHER_REWARD_STATS_CAP), F_END};
static const uint8_t f_none[] = {F_END};

/* The walk's position in io_rep (FSR), and whether io_rep is above 0xFF
 * (IRP): both set again for every byte, as sdcc's own array code moves
 * FSR and IRP in between. */
static uint8_t enc_fsr;
static uint8_t enc_irp;

/* The next byte of io_rep. */
static uint8_t rep_byte(void)
{
    uint8_t v;
    if (enc_irp) {
        STATUS |= STATUS_IRP_MASK;
    } else {
        STATUS &= (uint8_t)~STATUS_IRP_MASK;
    }
    FSR = enc_fsr;
    v = INDF;
    enc_fsr++;
    return v;
}

/* The field being encoded, byte by byte (constant indexes into a union
 * cost sdcc's pic14 code no pointer and no shift). */
static union {
    uint32_t v;
    uint8_t b[4];
} acc;

/* One field of `type` from io_rep, as postcard writes it. */
static void put_field(uint8_t type)
{
    uint8_t neg;
    acc.v = 0u;
    acc.b[0] = rep_byte();
    if (type == F_U8) {
        cq_put_u8(acc.b[0]);
        return;
    }
    acc.b[1] = rep_byte();
    if (type == F_U32 || type == F_I32) {
        acc.b[2] = rep_byte();
        acc.b[3] = rep_byte();
    }
    if (type == F_I16 || type == F_I32) {
        neg = (uint8_t)((type == F_I16 ? acc.b[1] : acc.b[3]) & 0x80u);
        acc.v <<= 1;
        if (neg) {
            acc.v = ~acc.v;
        }
        if (type == F_I16) {
            acc.b[2] = 0u;
            acc.b[3] = 0u;
        }
    }
    cq_v32 = acc.v;
    cq_put_u32();
}

/** Encodes io_rep as a frame and sends it (the cycle measurements stop
 *  here), field by field as tether_write_rep. */
void io_send(void)
{
    const uint8_t *f;
    uint8_t i;
    uint8_t j;
    uint8_t op;
    uint8_t cap;
    uint8_t count;
    uint8_t type;
    switch (io_rep.kind) {
    case TETHER_IDENTITY: f = f_identity; break;
    case TETHER_PONG: f = f_pong; break;
    case TETHER_ERROR: f = f_u8; break;
    case TETHER_DIGITAL_VALUE:
    case TETHER_DIGITAL_PORT_VALUE: f = f_u8_u8; break;
    case TETHER_ANALOG_VALUE: f = f_u8_u16; break;
    case TETHER_CAPABILITY_REPLY: f = f_capability; break;
    case TETHER_OBSERVATION: f = f_observation; break;
    case TETHER_ACT_DONE: f = f_act_done; break;
    case TETHER_REWARD_STATS: f = f_reward_stats; break;
    default: f = f_none; break; /* Ack: no fields */
    }
    cq_begin(io_rep.seq, io_rep.kind);
    enc_irp = (uint8_t)((uint16_t)&io_rep.u >= 0x100u);
    enc_fsr = (uint8_t)(uint16_t)&io_rep.u;
    for (i = 0; i < F_LIST; i++) {
        op = f[i];
        if (op == F_END) {
            break;
        }
        if (op == F_VEC_BYTES) {
            i++;
            cap = f[i];
            type = F_U8;
        } else if (op & F_VEC_BIT) {
            cap = (uint8_t)((op >> F_CAP_SHIFT) & F_CAP_MASK);
            type = (uint8_t)(op & F_TYPE_MASK);
        } else {
            put_field(op);
            continue;
        }
        count = rep_byte();
        cq_put_u8(count);
        for (j = 0; j < cap; j++) {
            if (j < count) {
                put_field(type);
            } else {
                /* Skip the unused element's bytes. */
                enc_fsr = (uint8_t)(enc_fsr + ((type == F_U8) ? 1u
                                               : (type == F_U16 || type == F_I16) ? 2u : 4u));
            }
        }
    }
    cq_send();
}

/* A bool byte: 0 or 1, anything else malformed. */
static uint8_t get_bool(void)
{
    uint8_t b = cq_get_u8();
    if (b > PC_TRUE) {
        cq_rd_bad = 1u;
    }
    return b;
}

/* An enum index below `count` (a varint: one byte below 128). */
static uint8_t get_variant(uint8_t count)
{
    cq_get_u32();
    if (cq_v32 >= count) {
        cq_rd_bad = 1u;
        return 0u;
    }
    return (uint8_t)cq_v32;
}

/* Decodes cq_buf[0 .. cq_rx_len) into io_req, as tether_decode_req: returns
 * TETHER_CODE_NONE, or the ErrorCode to reply with (UnknownMessage for a
 * variant past the table or a device -> host one, Undecodable for anything
 * malformed or bytes left over). */
static uint8_t decode_req(void)
{
    cq_rd_pos = 0u;
    cq_rd_bad = 0u;
    io_req.seq = cq_get_u8();
    cq_get_u32();
    if (cq_rd_bad) {
        return TETHER_CODE_UNDECODABLE;
    }
    if (cq_v32 >= TETHER_BODY_VARIANTS) {
        return TETHER_CODE_UNKNOWN_MESSAGE;
    }
    io_req.kind = (uint8_t)cq_v32;
    switch (io_req.kind) {
    case TETHER_IDENTITY_REQUEST:
    case TETHER_CAPABILITY_QUERY:
    case TETHER_OBSERVE:
    case TETHER_LEARN_STOP:
    case TETHER_POLICY_SAVE:
    case TETHER_POLICY_LOAD:
        break;
    case TETHER_PING:
        cq_get_u32();
        io_req.u.ping.host_time_us = cq_v32;
        break;
    case TETHER_SET_PIN_MODE:
        io_req.u.set_pin_mode.pin = cq_get_u8();
        io_req.u.set_pin_mode.mode = get_variant(TETHER_PIN_MODE_COUNT);
        break;
    case TETHER_DIGITAL_WRITE:
    case TETHER_REPORT_ANALOG:
    case TETHER_REPORT_DIGITAL:
        /* The same type at the same place in the union for all three. */
        io_req.u.digital_write.pin = cq_get_u8();
        io_req.u.digital_write.on = get_bool();
        break;
    case TETHER_DIGITAL_READ:
    case TETHER_ANALOG_READ:
    case TETHER_ACT:
        io_req.u.digital_read.pin = cq_get_u8();
        break;
    case TETHER_ANALOG_WRITE:
        io_req.u.analog_write.pin = cq_get_u8();
        io_req.u.analog_write.value = cq_get_u16();
        break;
    case TETHER_SAMPLING_INTERVAL:
        io_req.u.sampling_interval.interval_ms = cq_get_u16();
        break;
    case TETHER_SERVO_CONFIG:
        io_req.u.servo_config.pin = cq_get_u8();
        io_req.u.servo_config.min_pulse_us = cq_get_u16();
        io_req.u.servo_config.max_pulse_us = cq_get_u16();
        break;
    case TETHER_SERVO_WRITE:
        io_req.u.servo_write.pin = cq_get_u8();
        io_req.u.servo_write.kind = get_variant(TETHER_SERVO_VALUE_COUNT);
        io_req.u.servo_write.angle = 0u;
        io_req.u.servo_write.micros = 0u;
        if (io_req.u.servo_write.kind == TETHER_SERVO_ANGLE) {
            io_req.u.servo_write.angle = cq_get_u8();
        } else {
            io_req.u.servo_write.micros = cq_get_u16();
        }
        break;
    case TETHER_LEARN_START:
    case TETHER_QTABLE_READ:
        /* A learner's requests with fields: io-server has no learner, and
         * answers UnknownMessage without reading them (the ATmega328P build
         * reads them first, so a malformed one is Undecodable there). */
        return TETHER_CODE_UNKNOWN_MESSAGE;
    case TETHER_REWARD_STATS_READ:
        io_req.u.reward_stats_read.first_minute = cq_get_u16();
        break;
    default:
        /* A device -> host variant. */
        return TETHER_CODE_UNKNOWN_MESSAGE;
    }
    if (cq_rd_bad || cq_rd_pos != cq_rx_len) {
        return TETHER_CODE_UNDECODABLE;
    }
    return TETHER_CODE_NONE;
}

/** Handles the frame the decoder reported good (the cycle measurements
 *  start here). */
void io_handle_frame(void)
{
    uint8_t code = decode_req();
    if (code != TETHER_CODE_NONE) {
        /* The CRC was good, so the seq (first byte) is the sender's. */
        io_send_error(cq_rx_len > 0u ? cq_buf[0] : 0u, code);
        return;
    }
    io_answer();
}

/** One received byte through the decoder, and what its result asks for. */
void io_rx(uint8_t b)
{
    uint8_t r = cq_rx_byte(b);
    if (r == CQ_RX_MORE) {
        /* A 0x00 that ends a dropped frame is MORE too, and frees cq_buf. */
        if (b == 0u) {
            discarding = 0u;
        }
        frame_open = (uint8_t)(!discarding && b != 0u);
        return;
    }
    frame_open = 0u;
    discarding = 0u;
    switch (r) {
    case CQ_RX_FRAME:
        io_handle_frame();
        break;
    case CQ_RX_EMPTY:
        counter_inc(COUNTER_EMPTY_FRAME);
        break;
    case CQ_RX_OVERSIZE:
        discarding = 1u;
        io_send_error(0u, TETHER_CODE_TOO_LONG);
        break;
    case CQ_RX_CRC:
        io_send_error(0u, TETHER_CODE_BAD_CRC);
        break;
    default:
        io_send_error(0u, TETHER_CODE_UNDECODABLE);
        break;
    }
}

void main(void)
{
    uint8_t b;
    if (!(PCON & PCON_NOT_POR_MASK)) {
        io_boots = 0u;
    }
    PCON |= PCON_NOT_POR_MASK | PCON_NOT_BOR_MASK;
    io_boots++;
    frame_open = 0u;
    discarding = 0u;
    pins_init();
    servo_init();
    clock_init();
    robot_init();
    uart_init();
    INTCON |= INTCON_GIE_MASK;
    io_send_identity(0u);
    for (;;) {
        if (uart_get(&b)) {
            io_rx(b);
        } else if (!frame_open) {
            io_reports_poll();
        }
    }
}
