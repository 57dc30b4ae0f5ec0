/* tether_msg_req.c - host -> device messages: decode (what a device does)
 * and encode (what a host or a test does); see tether_msg.h. */
#include "tether_msg.h"

uint8_t tether_kind_is_request(uint8_t kind)
{
    switch (kind) {
    case TETHER_IDENTITY_REQUEST:
    case TETHER_PING:
    case TETHER_SET_PIN_MODE:
    case TETHER_DIGITAL_WRITE:
    case TETHER_DIGITAL_READ:
    case TETHER_ANALOG_WRITE:
    case TETHER_ANALOG_READ:
    case TETHER_REPORT_ANALOG:
    case TETHER_REPORT_DIGITAL:
    case TETHER_SAMPLING_INTERVAL:
    case TETHER_SERVO_CONFIG:
    case TETHER_SERVO_WRITE:
    case TETHER_CAPABILITY_QUERY:
    case TETHER_OBSERVE:
    case TETHER_ACT:
    case TETHER_LEARN_START:
    case TETHER_LEARN_STOP:
    case TETHER_POLICY_SAVE:
    case TETHER_POLICY_LOAD:
    case TETHER_QTABLE_READ:
    case TETHER_REWARD_STATS_READ:
        return 1;
    default:
        return 0;
    }
}


tether_err_t tether_decode_req(const uint8_t *msg, uint8_t len,
                               tether_req_t *out)
{
    tether_reader_t r;
    uint32_t kind;

    tether_rd_init(&r, msg, len);
    out->seq = tether_rd_u8(&r);
    kind = tether_rd_index(&r);
    if (r.err != TETHER_OK) {
        return r.err;
    }
    if (kind >= TETHER_BODY_VARIANTS || !tether_kind_is_request((uint8_t)kind)) {
        return TETHER_ERR_UNKNOWN;
    }
    out->kind = (uint8_t)kind;
    switch (out->kind) {
    case TETHER_PING:
        out->u.ping.host_time_us = tether_rd_u32(&r);
        break;
    case TETHER_SET_PIN_MODE:
        out->u.set_pin_mode.pin = tether_rd_u8(&r);
        out->u.set_pin_mode.mode = tether_rd_variant(&r, TETHER_PIN_MODE_COUNT);
        break;
    case TETHER_DIGITAL_WRITE:
    case TETHER_REPORT_ANALOG:
    case TETHER_REPORT_DIGITAL:
        /* digital_write, report_analog and report_digital are the same
         * type at the same place in the union: one read serves all three. */
        out->u.digital_write.pin = tether_rd_u8(&r);
        out->u.digital_write.on = tether_rd_bool(&r);
        break;
    case TETHER_DIGITAL_READ:
        out->u.digital_read.pin = tether_rd_u8(&r);
        break;
    case TETHER_ANALOG_READ:
        out->u.analog_read.pin = tether_rd_u8(&r);
        break;
    case TETHER_ACT:
        out->u.act.action = tether_rd_u8(&r);
        break;
    case TETHER_ANALOG_WRITE:
        out->u.analog_write.pin = tether_rd_u8(&r);
        out->u.analog_write.value = tether_rd_u16(&r);
        break;
    case TETHER_SAMPLING_INTERVAL:
        out->u.sampling_interval.interval_ms = tether_rd_u16(&r);
        break;
    case TETHER_SERVO_CONFIG:
        out->u.servo_config.pin = tether_rd_u8(&r);
        out->u.servo_config.min_pulse_us = tether_rd_u16(&r);
        out->u.servo_config.max_pulse_us = tether_rd_u16(&r);
        break;
    case TETHER_SERVO_WRITE:
        out->u.servo_write.pin = tether_rd_u8(&r);
        out->u.servo_write.kind = tether_rd_variant(&r, TETHER_SERVO_VALUE_COUNT);
        out->u.servo_write.angle = 0;
        out->u.servo_write.micros = 0;
        if (out->u.servo_write.kind == TETHER_SERVO_ANGLE) {
            out->u.servo_write.angle = tether_rd_u8(&r);
        } else {
            out->u.servo_write.micros = tether_rd_u16(&r);
        }
        break;
    case TETHER_LEARN_START:
        out->u.learn_start.states = tether_rd_u8(&r);
        out->u.learn_start.actions = tether_rd_u8(&r);
        out->u.learn_start.q_init = tether_rd_u8(&r);
        out->u.learn_start.q_max = tether_rd_u8(&r);
        out->u.learn_start.theta_q = tether_rd_u8(&r);
        out->u.learn_start.v_high = tether_rd_u8(&r);
        out->u.learn_start.gamma_high = tether_rd_u8(&r);
        out->u.learn_start.v_low = tether_rd_u8(&r);
        out->u.learn_start.gamma_low = tether_rd_u8(&r);
        out->u.learn_start.period_ms = tether_rd_u16(&r);
        out->u.learn_start.seed = tether_rd_u32(&r);
        break;
    case TETHER_QTABLE_READ:
        out->u.qtable_read.offset = tether_rd_u16(&r);
        out->u.qtable_read.len = tether_rd_u8(&r);
        break;
    case TETHER_REWARD_STATS_READ:
        out->u.reward_stats_read.first_minute = tether_rd_u16(&r);
        break;
    default:
        /* IdentityRequest, CapabilityQuery, Observe, LearnStop, PolicySave,
         * PolicyLoad: no fields. */
        break;
    }
    return tether_rd_finish(&r);
}

void tether_write_req(tether_writer_t *w, const tether_req_t *m)
{
    if (!tether_kind_is_request(m->kind)) {
        if (w->err == TETHER_OK) {
            w->err = TETHER_ERR_UNKNOWN;
        }
        return;
    }
    tether_wr_u8(w, m->seq);
    tether_wr_u32(w, m->kind);
    switch (m->kind) {
    case TETHER_PING:
        tether_wr_u32(w, m->u.ping.host_time_us);
        break;
    case TETHER_SET_PIN_MODE:
        tether_wr_u8(w, m->u.set_pin_mode.pin);
        tether_wr_u32(w, m->u.set_pin_mode.mode);
        break;
    case TETHER_DIGITAL_WRITE:
    case TETHER_REPORT_ANALOG:
    case TETHER_REPORT_DIGITAL:
        tether_wr_u8(w, m->u.digital_write.pin);
        tether_wr_bool(w, m->u.digital_write.on);
        break;
    case TETHER_DIGITAL_READ:
        tether_wr_u8(w, m->u.digital_read.pin);
        break;
    case TETHER_ANALOG_READ:
        tether_wr_u8(w, m->u.analog_read.pin);
        break;
    case TETHER_ACT:
        tether_wr_u8(w, m->u.act.action);
        break;
    case TETHER_ANALOG_WRITE:
        tether_wr_u8(w, m->u.analog_write.pin);
        tether_wr_u16(w, m->u.analog_write.value);
        break;
    case TETHER_SAMPLING_INTERVAL:
        tether_wr_u16(w, m->u.sampling_interval.interval_ms);
        break;
    case TETHER_SERVO_CONFIG:
        tether_wr_u8(w, m->u.servo_config.pin);
        tether_wr_u16(w, m->u.servo_config.min_pulse_us);
        tether_wr_u16(w, m->u.servo_config.max_pulse_us);
        break;
    case TETHER_SERVO_WRITE:
        tether_wr_u8(w, m->u.servo_write.pin);
        tether_wr_u32(w, m->u.servo_write.kind);
        if (m->u.servo_write.kind == TETHER_SERVO_ANGLE) {
            tether_wr_u8(w, m->u.servo_write.angle);
        } else {
            tether_wr_u16(w, m->u.servo_write.micros);
        }
        break;
    case TETHER_LEARN_START:
        tether_wr_u8(w, m->u.learn_start.states);
        tether_wr_u8(w, m->u.learn_start.actions);
        tether_wr_u8(w, m->u.learn_start.q_init);
        tether_wr_u8(w, m->u.learn_start.q_max);
        tether_wr_u8(w, m->u.learn_start.theta_q);
        tether_wr_u8(w, m->u.learn_start.v_high);
        tether_wr_u8(w, m->u.learn_start.gamma_high);
        tether_wr_u8(w, m->u.learn_start.v_low);
        tether_wr_u8(w, m->u.learn_start.gamma_low);
        tether_wr_u16(w, m->u.learn_start.period_ms);
        tether_wr_u32(w, m->u.learn_start.seed);
        break;
    case TETHER_QTABLE_READ:
        tether_wr_u16(w, m->u.qtable_read.offset);
        tether_wr_u8(w, m->u.qtable_read.len);
        break;
    case TETHER_REWARD_STATS_READ:
        tether_wr_u16(w, m->u.reward_stats_read.first_minute);
        break;
    default:
        break;
    }
}

tether_err_t tether_encode_req(const tether_req_t *m, uint8_t *frame,
                               uint8_t *frame_len)
{
    tether_writer_t w;
    tether_frame_begin(&w, frame);
    tether_write_req(&w, m);
    return tether_frame_finish(&w, frame, frame_len);
}
