/*
 * pic_wire.c - the messages inside compact-q's frames on the PIC16F877:
 * requests decoded from cq_buf into io_req, as tether_decode_req does, and
 * io_rep encoded into cq_buf, as tether_write_rep does (firmware/lib's
 * pointer-based reader and writer do not fit this chip with sdcc 4.2.0:
 * tether_pc.c alone asks 173 bytes of temporaries in one bank,
 * tether_write_rep 1,757 words, tether_decode_req 1,450).
 *
 * Both are table-driven: sdcc's pic14 code for one call per field took 844
 * words for the replies and 439 for the requests.  Each kind has a field
 * list; the code walks io_req's or io_rep's bytes in order with FSR / INDF
 * (sdcc lays structs out packed and little-endian) and reads or writes each
 * field as postcard does.  The tests check every kind against
 * tether-protocol.
 */
#include "pic_wire.h"

#include "cq_wire.h"
#include "io_core.h"
#include "pic16f877.h"

/* postcard's bool bytes. */
#define PC_TRUE 1u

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
/* Capacities above 15 do not fit the 4 bits: CapabilityReply's 40 pins and
 * Identity's 12 name bytes are F_VEC_BYTES. */
#define F_VEC_BYTES 0x78u /* a byte Vec whose capacity follows in the next entry */
/* Request fields (decoded only: the encoder never meets them). */
#define F_BOOL 6u       /* a bool byte: 0 or 1 */
#define F_VARIANT 0x40u /* an enum index below the low bits, one byte */
#define F_SERVO 0x20u   /* ServoWrite's value: Angle(u8) or Micros(u16) */
#define F_UNKNOWN 0x10u /* a variant io-server does not take: UnknownMessage */

/* Every kind's field list, in one table (sdcc reads a const array with a
 * computed RETLW, far cheaper than a pointer per list), as tether-protocol
 * orders the fields; the comments give each list's first index. */
static const uint8_t fields[] = {
    /* 0: no fields */ F_END,
    /* 1: Identity */ F_U8, F_VEC_BYTES, TETHER_FIRMWARE_NAME_CAP, F_U8, F_U8, F_U8, F_U8,
    F_U32, F_U32, F_U16, F_U16, F_U16, F_U16, F_END,
    /* 15: Pong */ F_U32, F_U32, F_END,
    /* 18: DigitalValue, DigitalPortValue */ F_U8, F_U8, F_END,
    /* 21: AnalogValue, AnalogWrite */ F_U8, F_U16, F_END,
    /* 24: Error, DigitalRead, AnalogRead, Act */ F_U8, F_END,
    /* 26: CapabilityReply */ F_VEC_BYTES, TETHER_PIN_CAP, F_END,
    /* 29: Observation */ F_U32, F_VEC(F_U16, TETHER_SENSOR_CAP), F_VEC(F_I32, TETHER_ENCODER_CAP),
    F_END,
    /* 33: ActDone */ F_U8, F_U32, F_END,
    /* 36: RewardStats */ F_U16, F_U16, F_VEC(F_I16, TETHER_REWARD_STATS_CAP), F_END,
    /* 40: Ping */ F_U32, F_END,
    /* 42: SetPinMode */ F_U8, F_VARIANT | TETHER_PIN_MODE_COUNT, F_END,
    /* 45: DigitalWrite, ReportAnalog, ReportDigital */ F_U8, F_BOOL, F_END,
    /* 48: SamplingInterval, RewardStatsRead */ F_U16, F_END,
    /* 50: ServoConfig */ F_U8, F_U16, F_U16, F_END,
    /* 54: ServoWrite */ F_U8, F_SERVO, F_END,
    /* 57: LearnStart, QTableRead (a learner's, with fields: io-server answers
     * UnknownMessage without reading them, where the ATmega328P build reads
     * them first and may say Undecodable), every device -> host kind */
    F_UNKNOWN,
};
#define L_NONE 0u
#define L_UNKNOWN 57u

/* Where each reply kind's list starts (request kinds: no fields). */
static const uint8_t rep_at[TETHER_BODY_VARIANTS] = {
    L_NONE, 1u, L_NONE, 15u, L_NONE, 24u, L_NONE, L_NONE, L_NONE, 18u, L_NONE,
    L_NONE, 21u, L_NONE, L_NONE, 18u, L_NONE, L_NONE, L_NONE, L_NONE, 26u, L_NONE,
    29u, L_NONE, 33u, L_NONE, L_NONE, L_NONE, L_NONE, L_NONE, L_NONE, L_NONE, 36u};
/* Where each request kind's list starts (reply kinds: unknown). */
static const uint8_t req_at[TETHER_BODY_VARIANTS] = {
    L_NONE, L_UNKNOWN, 40u, L_UNKNOWN, L_UNKNOWN, L_UNKNOWN, 42u, 45u, 24u, L_UNKNOWN, 21u,
    24u, L_UNKNOWN, 45u, 45u, L_UNKNOWN, 48u, 50u, 54u, L_NONE, L_UNKNOWN, L_NONE,
    L_UNKNOWN, 24u, L_UNKNOWN, L_UNKNOWN, L_NONE, L_NONE, L_NONE, L_UNKNOWN, L_UNKNOWN, 48u,
    L_UNKNOWN};

/* The walk's position in io_rep or io_req (FSR), and whether the struct
 * is above 0xFF (IRP): both set again for every byte, as sdcc's own array
 * code moves FSR and IRP in between. */
static uint8_t enc_fsr;
static uint8_t enc_irp;

/* Points FSR / IRP at the next byte of the struct walked.  A macro, not a
 * function: sdcc 4.2.0 moved `INDF = v` ahead of a call that set FSR. */
#define WALK_POINT()                              \
    do {                                          \
        if (enc_irp) {                            \
            STATUS |= STATUS_IRP_MASK;            \
        } else {                                  \
            STATUS &= (uint8_t)~STATUS_IRP_MASK;  \
        }                                         \
        FSR = enc_fsr;                            \
        enc_fsr++;                                \
    } while (0)

/* The next byte of the struct walked. */
static uint8_t rep_byte(void)
{
    WALK_POINT();
    return INDF;
}

/* Stores the next byte of the struct walked. */
static void req_byte(uint8_t v)
{
    WALK_POINT();
    INDF = v;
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
    uint8_t at;
    uint8_t j;
    uint8_t op;
    uint8_t cap;
    uint8_t count;
    uint8_t type;
    cq_begin(io_rep.seq, io_rep.kind);
    at = io_rep.kind < TETHER_BODY_VARIANTS ? rep_at[io_rep.kind] : L_NONE;
    enc_irp = (uint8_t)((uint16_t)&io_rep.u >= 0x100u);
    enc_fsr = (uint8_t)(uint16_t)&io_rep.u;
    for (;;) {
        op = fields[at];
        at++;
        if (op == F_END) {
            break;
        }
        if (op == F_VEC_BYTES) {
            cap = fields[at];
            at++;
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

/* Reads one field of `type` into io_req (the bytes it takes in the
 * struct), setting cq_rd_bad when it is malformed. */
static void get_field(uint8_t type)
{
    uint8_t b;
    if (type == F_U8 || type == F_BOOL) {
        b = cq_get_u8();
        if (type == F_BOOL && b > PC_TRUE) {
            cq_rd_bad = 1u;
        }
        req_byte(b);
        return;
    }
    if (type & F_VARIANT) {
        cq_get_u32();
        if (cq_v32 >= (uint8_t)(type & (uint8_t)~F_VARIANT)) {
            cq_rd_bad = 1u;
        }
        req_byte((uint8_t)cq_v32);
        return;
    }
    if (type == F_U16) {
        acc.v = cq_get_u16();
    } else {
        cq_get_u32();
        acc.v = cq_v32;
    }
    req_byte(acc.b[0]);
    req_byte(acc.b[1]);
    if (type == F_U32) {
        req_byte(acc.b[2]);
        req_byte(acc.b[3]);
    }
}

uint8_t wire_decode_req(void)
{
    uint8_t at;
    uint8_t op;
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
    at = req_at[io_req.kind];
    enc_irp = (uint8_t)((uint16_t)&io_req.u >= 0x100u);
    enc_fsr = (uint8_t)(uint16_t)&io_req.u;
    for (;;) {
        op = fields[at];
        at++;
        if (op == F_END) {
            break;
        }
        if (op == F_UNKNOWN) {
            return TETHER_CODE_UNKNOWN_MESSAGE;
        }
        if (op == F_SERVO) {
            /* kind, then angle and micros (the one not sent is 0). */
            get_field(F_VARIANT | TETHER_SERVO_VALUE_COUNT);
            io_req.u.servo_write.angle = 0u;
            io_req.u.servo_write.micros = 0u;
            if (io_req.u.servo_write.kind == TETHER_SERVO_ANGLE) {
                io_req.u.servo_write.angle = cq_get_u8();
            } else {
                io_req.u.servo_write.micros = cq_get_u16();
            }
            break;
        }
        get_field(op);
    }
    if (cq_rd_bad || cq_rd_pos != cq_rx_len) {
        return TETHER_CODE_UNDECODABLE;
    }
    return TETHER_CODE_NONE;
}
