/* tether_msg_rep.c - device -> host messages: encode (what a device does)
 * and decode (what a host or a test does); see tether_msg.h. */
#include "tether_msg.h"

/* Whether n bytes are well-formed UTF-8 as Rust's str accepts it: no
 * overlong forms, no surrogates, nothing above U+10FFFF. */
static uint8_t utf8_valid(const uint8_t *b, uint8_t n)
{
    uint8_t i = 0;
    uint8_t need;
    uint8_t lo;
    uint8_t hi;
    uint8_t k;
    while (i < n) {
        uint8_t c = b[i];
        if (c < 0x80u) {
            i++;
            continue;
        }
        lo = 0x80u;
        hi = 0xBFu;
        if (c < 0xC2u) {
            return 0;
        } else if (c < 0xE0u) {
            need = 1;
        } else if (c < 0xF0u) {
            need = 2;
            if (c == 0xE0u) {
                lo = 0xA0u;
            } else if (c == 0xEDu) {
                hi = 0x9Fu;
            }
        } else if (c < 0xF5u) {
            need = 3;
            if (c == 0xF0u) {
                lo = 0x90u;
            } else if (c == 0xF4u) {
                hi = 0x8Fu;
            }
        } else {
            return 0;
        }
        if (need >= (uint8_t)(n - i)) {
            return 0;
        }
        if (b[i + 1u] < lo || b[i + 1u] > hi) {
            return 0;
        }
        for (k = 2; k <= need; k++) {
            if ((b[i + k] & 0xC0u) != 0x80u) {
                return 0;
            }
        }
        i = (uint8_t)(i + need + 1u);
    }
    return 1;
}

uint8_t tether_err_code(tether_err_t err)
{
    switch (err) {
    case TETHER_ERR_CRC:
        return TETHER_CODE_BAD_CRC;
    case TETHER_ERR_OVERSIZE:
        return TETHER_CODE_TOO_LONG;
    case TETHER_ERR_UNKNOWN:
        return TETHER_CODE_UNKNOWN_MESSAGE;
    case TETHER_ERR_COBS:
    case TETHER_ERR_SHORT:
    case TETHER_ERR_UNDECODABLE:
        return TETHER_CODE_UNDECODABLE;
    default:
        return TETHER_CODE_NONE;
    }
}

void tether_write_rep(tether_writer_t *w, const tether_rep_t *m)
{
    uint8_t i;
    uint8_t n;

    if (m->kind >= TETHER_BODY_VARIANTS || tether_kind_is_request(m->kind)) {
        if (w->err == TETHER_OK) {
            w->err = TETHER_ERR_UNKNOWN;
        }
        return;
    }
    tether_wr_u8(w, m->seq);
    tether_wr_u32(w, m->kind);
    switch (m->kind) {
    case TETHER_IDENTITY:
        tether_wr_u8(w, m->u.identity.protocol_version);
        tether_wr_bytes(w, m->u.identity.firmware, m->u.identity.firmware_len,
                        TETHER_FIRMWARE_NAME_CAP);
        tether_wr_u8(w, m->u.identity.version_major);
        tether_wr_u8(w, m->u.identity.version_minor);
        tether_wr_u8(w, m->u.identity.version_patch);
        tether_wr_u32(w, m->u.identity.mcu);
        tether_wr_u32(w, m->u.identity.clock_hz);
        tether_wr_u32(w, m->u.identity.flash_bytes);
        tether_wr_u16(w, m->u.identity.ram_bytes);
        tether_wr_u16(w, m->u.identity.eeprom_bytes);
        tether_wr_u16(w, m->u.identity.max_frame);
        tether_wr_u16(w, m->u.identity.capabilities);
        break;
    case TETHER_PONG:
        tether_wr_u32(w, m->u.pong.host_time_us);
        tether_wr_u32(w, m->u.pong.device_time_us);
        break;
    case TETHER_ERROR:
        tether_wr_u32(w, m->u.error.code);
        break;
    case TETHER_DIGITAL_VALUE:
        tether_wr_u8(w, m->u.digital_value.pin);
        tether_wr_bool(w, m->u.digital_value.on);
        break;
    case TETHER_ANALOG_VALUE:
        tether_wr_u8(w, m->u.analog_value.pin);
        tether_wr_u16(w, m->u.analog_value.value);
        break;
    case TETHER_DIGITAL_PORT_VALUE:
        tether_wr_u8(w, m->u.digital_port_value.port);
        tether_wr_u8(w, m->u.digital_port_value.levels);
        break;
    case TETHER_CAPABILITY_REPLY:
        tether_wr_bytes(w, m->u.capability_reply.pin_modes,
                        m->u.capability_reply.count, TETHER_PIN_CAP);
        break;
    case TETHER_OBSERVATION:
        tether_wr_u32(w, m->u.observation.millis);
        n = m->u.observation.sensor_count;
        if (n > TETHER_SENSOR_CAP) {
            w->err = TETHER_ERR_NO_ROOM;
            break;
        }
        tether_wr_u32(w, n);
        for (i = 0; i < n; i++) {
            tether_wr_u16(w, m->u.observation.sensors[i]);
        }
        n = m->u.observation.encoder_count;
        if (n > TETHER_ENCODER_CAP) {
            w->err = TETHER_ERR_NO_ROOM;
            break;
        }
        tether_wr_u32(w, n);
        for (i = 0; i < n; i++) {
            tether_wr_i32(w, m->u.observation.encoders[i]);
        }
        break;
    case TETHER_ACT_DONE:
        tether_wr_u8(w, m->u.act_done.action);
        tether_wr_u32(w, m->u.act_done.millis);
        break;
    case TETHER_QTABLE_CHUNK:
        tether_wr_u16(w, m->u.qtable_chunk.offset);
        tether_wr_u16(w, m->u.qtable_chunk.total);
        tether_wr_bytes(w, m->u.qtable_chunk.values, m->u.qtable_chunk.count,
                        TETHER_QTABLE_CHUNK_CAP);
        break;
    case TETHER_REWARD_STATS:
        tether_wr_u16(w, m->u.reward_stats.first_minute);
        tether_wr_u16(w, m->u.reward_stats.total_minutes);
        n = m->u.reward_stats.count;
        if (n > TETHER_REWARD_STATS_CAP) {
            w->err = TETHER_ERR_NO_ROOM;
            break;
        }
        tether_wr_u32(w, n);
        for (i = 0; i < n; i++) {
            tether_wr_i16(w, m->u.reward_stats.sums[i]);
        }
        break;
    default:
        /* Ack: no fields. */
        break;
    }
}

tether_err_t tether_encode_rep(const tether_rep_t *m, uint8_t *frame,
                               uint8_t *frame_len)
{
    tether_writer_t w;
    tether_frame_begin(&w, frame);
    tether_write_rep(&w, m);
    return tether_frame_finish(&w, frame, frame_len);
}

tether_err_t tether_decode_rep(const uint8_t *msg, uint8_t len,
                               tether_rep_t *out)
{
    tether_reader_t r;
    uint32_t kind;
    uint8_t i;
    uint8_t n;

    tether_rd_init(&r, msg, len);
    out->seq = tether_rd_u8(&r);
    kind = tether_rd_index(&r);
    if (r.err != TETHER_OK) {
        return r.err;
    }
    if (kind >= TETHER_BODY_VARIANTS || tether_kind_is_request((uint8_t)kind)) {
        return TETHER_ERR_UNKNOWN;
    }
    out->kind = (uint8_t)kind;
    switch (out->kind) {
    case TETHER_IDENTITY:
        out->u.identity.protocol_version = tether_rd_u8(&r);
        out->u.identity.firmware_len = tether_rd_bytes(
            &r, out->u.identity.firmware, TETHER_FIRMWARE_NAME_CAP);
        if (!utf8_valid(out->u.identity.firmware, out->u.identity.firmware_len)) {
            return TETHER_ERR_UNDECODABLE;
        }
        out->u.identity.version_major = tether_rd_u8(&r);
        out->u.identity.version_minor = tether_rd_u8(&r);
        out->u.identity.version_patch = tether_rd_u8(&r);
        out->u.identity.mcu = tether_rd_variant(&r, TETHER_MCU_COUNT);
        out->u.identity.clock_hz = tether_rd_u32(&r);
        out->u.identity.flash_bytes = tether_rd_u32(&r);
        out->u.identity.ram_bytes = tether_rd_u16(&r);
        out->u.identity.eeprom_bytes = tether_rd_u16(&r);
        out->u.identity.max_frame = tether_rd_u16(&r);
        out->u.identity.capabilities = tether_rd_u16(&r);
        break;
    case TETHER_PONG:
        out->u.pong.host_time_us = tether_rd_u32(&r);
        out->u.pong.device_time_us = tether_rd_u32(&r);
        break;
    case TETHER_ERROR:
        out->u.error.code = tether_rd_variant(&r, TETHER_CODE_COUNT);
        break;
    case TETHER_DIGITAL_VALUE:
        out->u.digital_value.pin = tether_rd_u8(&r);
        out->u.digital_value.on = tether_rd_bool(&r);
        break;
    case TETHER_ANALOG_VALUE:
        out->u.analog_value.pin = tether_rd_u8(&r);
        out->u.analog_value.value = tether_rd_u16(&r);
        break;
    case TETHER_DIGITAL_PORT_VALUE:
        out->u.digital_port_value.port = tether_rd_u8(&r);
        out->u.digital_port_value.levels = tether_rd_u8(&r);
        break;
    case TETHER_CAPABILITY_REPLY:
        out->u.capability_reply.count = tether_rd_bytes(
            &r, out->u.capability_reply.pin_modes, TETHER_PIN_CAP);
        break;
    case TETHER_OBSERVATION:
        out->u.observation.millis = tether_rd_u32(&r);
        n = tether_rd_len(&r, TETHER_SENSOR_CAP);
        out->u.observation.sensor_count = n;
        for (i = 0; i < n; i++) {
            out->u.observation.sensors[i] = tether_rd_u16(&r);
        }
        n = tether_rd_len(&r, TETHER_ENCODER_CAP);
        out->u.observation.encoder_count = n;
        for (i = 0; i < n; i++) {
            out->u.observation.encoders[i] = tether_rd_i32(&r);
        }
        break;
    case TETHER_ACT_DONE:
        out->u.act_done.action = tether_rd_u8(&r);
        out->u.act_done.millis = tether_rd_u32(&r);
        break;
    case TETHER_QTABLE_CHUNK:
        out->u.qtable_chunk.offset = tether_rd_u16(&r);
        out->u.qtable_chunk.total = tether_rd_u16(&r);
        out->u.qtable_chunk.count = tether_rd_bytes(
            &r, out->u.qtable_chunk.values, TETHER_QTABLE_CHUNK_CAP);
        break;
    case TETHER_REWARD_STATS:
        out->u.reward_stats.first_minute = tether_rd_u16(&r);
        out->u.reward_stats.total_minutes = tether_rd_u16(&r);
        n = tether_rd_len(&r, TETHER_REWARD_STATS_CAP);
        out->u.reward_stats.count = n;
        for (i = 0; i < n; i++) {
            out->u.reward_stats.sums[i] = tether_rd_i16(&r);
        }
        break;
    default:
        /* Ack: no fields. */
        break;
    }
    return tether_rd_finish(&r);
}
