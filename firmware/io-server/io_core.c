/* io_core.c - see io_core.h. */
#include "io_core.h"

#include "board.h"
#include "clock.h"
#include "counters.h"
#include "pins.h"
#include "robot.h"
#include "servo.h"

static const char firmware_name[] = ROBOT_FIRMWARE_NAME;

tether_req_t io_req;
tether_rep_t io_rep;

/* All set by io_core_init. */
static uint8_t report_seq;           /* seq of unsolicited reports */
static uint8_t analog_reports;       /* bit c: report ADC channel c */
static uint8_t digital_reports;      /* bit p: report port p */
static uint8_t port_last[IO_PORTS];  /* levels last reported */
static uint8_t port_fresh;           /* bit p: report port p even if unchanged */
static uint16_t interval_ms;
static uint32_t last_report_ms;
/* Exactly-once Act (a rule of the wire, protocol/src/message.rs): the seq of
 * the last request when it was an Act that acted (0: none; seq 0 is the
 * device's).  A retry with the same seq and nothing in between gets its
 * ActDone again (millis: now; the PIC's RAM has no 4 bytes to keep the
 * first's) instead of a second step. */
static uint8_t act_seq;

void io_core_init(void)
{
    uint8_t i;
    report_seq = 1u; /* the boot Identity has seq 0 */
    act_seq = 0u;
    analog_reports = 0u;
    digital_reports = 0u;
    port_fresh = 0u;
    for (i = 0; i < IO_PORTS; i++) {
        port_last[i] = 0u;
    }
    interval_ms = IO_DEFAULT_INTERVAL_MS;
    last_report_ms = 0u;
}

void io_send_error(uint8_t seq, uint8_t code)
{
    counter_inc(code);
    io_rep.seq = seq;
    io_rep.kind = TETHER_ERROR;
    io_rep.u.error.code = code;
    io_send();
}

void io_send_identity(uint8_t seq)
{
    uint8_t i;
    io_rep.seq = seq;
    io_rep.kind = TETHER_IDENTITY;
    io_rep.u.identity.protocol_version = TETHER_PROTOCOL_VERSION;
    io_rep.u.identity.firmware_len = (uint8_t)(sizeof firmware_name - 1u);
    for (i = 0; i < sizeof firmware_name - 1u; i++) {
        io_rep.u.identity.firmware[i] = (uint8_t)firmware_name[i];
    }
    io_rep.u.identity.version_major = IO_VERSION_MAJOR;
    io_rep.u.identity.version_minor = IO_VERSION_MINOR;
    io_rep.u.identity.version_patch = IO_VERSION_PATCH;
    io_rep.u.identity.mcu = IO_MCU;
    io_rep.u.identity.clock_hz = IO_F_CPU;
    io_rep.u.identity.flash_bytes = IO_FLASH_BYTES;
    io_rep.u.identity.ram_bytes = IO_RAM_BYTES;
    io_rep.u.identity.eeprom_bytes = IO_EEPROM_BYTES;
    io_rep.u.identity.max_frame = IO_MAX_FRAME;
    io_rep.u.identity.capabilities = TETHER_CAP_PIN_IO | TETHER_CAP_SERVO | TETHER_CAP_ROBOT;
    io_send();
}

static void capability_reply(void)
{
    uint8_t pin;
    io_rep.kind = TETHER_CAPABILITY_REPLY;
    io_rep.u.capability_reply.count = PINS_COUNT;
    for (pin = 0; pin < PINS_COUNT; pin++) {
        io_rep.u.capability_reply.pin_modes[pin] = pins_caps(pin);
    }
}

static void counters_reply(uint16_t first)
{
    uint8_t i;
    io_rep.kind = TETHER_REWARD_STATS;
    io_rep.u.reward_stats.first_minute = first;
    io_rep.u.reward_stats.total_minutes = COUNTER_COUNT;
    io_rep.u.reward_stats.count = 0;
    /* Every counter fits one reply (COUNTER_COUNT <= TETHER_REWARD_STATS_CAP),
     * so the loop runs on 8 bits from the first one asked for. */
    if (first >= COUNTER_COUNT) {
        return;
    }
    io_rep.u.reward_stats.count = (uint8_t)(COUNTER_COUNT - first);
    for (i = 0; i < io_rep.u.reward_stats.count; i++) {
        io_rep.u.reward_stats.sums[i] = (int16_t)counter_get((uint8_t)(i + first));
    }
}
#if COUNTER_COUNT > TETHER_REWARD_STATS_CAP
#error "counters_reply: more counters than one RewardStats carries"
#endif

/* Acts on io_req; fills io_rep and returns TETHER_CODE_NONE, or returns the
 * ErrorCode to reply with. */
static uint8_t dispatch(void)
{
    uint8_t code = TETHER_CODE_NONE;
    uint8_t bit;
    io_rep.kind = TETHER_ACK;
    switch (io_req.kind) {
    case TETHER_PING:
        io_rep.kind = TETHER_PONG;
        io_rep.u.pong.host_time_us = io_req.u.ping.host_time_us;
        io_rep.u.pong.device_time_us = clock_micros();
        break;
    case TETHER_SET_PIN_MODE:
        code = pins_set_mode(io_req.u.set_pin_mode.pin, io_req.u.set_pin_mode.mode);
        break;
    case TETHER_DIGITAL_WRITE:
        code = pins_write(io_req.u.digital_write.pin, io_req.u.digital_write.on);
        break;
    case TETHER_DIGITAL_READ:
        io_rep.kind = TETHER_DIGITAL_VALUE;
        io_rep.u.digital_value.pin = io_req.u.digital_read.pin;
        code = pins_read(io_req.u.digital_read.pin, &io_rep.u.digital_value.on);
        break;
    case TETHER_ANALOG_WRITE:
        code = pins_pwm(io_req.u.analog_write.pin, io_req.u.analog_write.value);
        break;
    case TETHER_ANALOG_READ:
        if (io_req.u.analog_read.pin >= PINS_ADC_CHANNELS) {
            return TETHER_CODE_OUT_OF_RANGE;
        }
        io_rep.kind = TETHER_ANALOG_VALUE;
        io_rep.u.analog_value.pin = io_req.u.analog_read.pin;
        io_rep.u.analog_value.value = pins_adc(io_req.u.analog_read.pin);
        break;
    case TETHER_REPORT_ANALOG:
    case TETHER_REPORT_DIGITAL:
        /* The same type at the same place in the union for both. */
        bit = (uint8_t)(1u << (io_req.u.report_analog.pin & 7u));
        if (io_req.kind == TETHER_REPORT_ANALOG) {
            if (io_req.u.report_analog.pin >= PINS_ADC_CHANNELS) {
                return TETHER_CODE_OUT_OF_RANGE;
            }
            if (io_req.u.report_analog.on) {
                analog_reports |= bit;
            } else {
                analog_reports &= (uint8_t)~bit;
            }
            break;
        }
        if (io_req.u.report_digital.pin >= IO_PORTS) {
            return TETHER_CODE_OUT_OF_RANGE;
        }
        if (io_req.u.report_digital.on) {
            digital_reports |= bit;
            port_fresh |= bit;
        } else {
            digital_reports &= (uint8_t)~bit;
        }
        break;
    case TETHER_SAMPLING_INTERVAL:
        if (io_req.u.sampling_interval.interval_ms < IO_MIN_INTERVAL_MS) {
            return TETHER_CODE_OUT_OF_RANGE;
        }
        interval_ms = io_req.u.sampling_interval.interval_ms;
        break;
    case TETHER_SERVO_CONFIG:
        code = servo_attach(io_req.u.servo_config.pin, io_req.u.servo_config.min_pulse_us,
                            io_req.u.servo_config.max_pulse_us);
        break;
    case TETHER_SERVO_WRITE:
        if (io_req.u.servo_write.kind == TETHER_SERVO_ANGLE) {
            code = servo_write_deg(io_req.u.servo_write.pin, io_req.u.servo_write.angle);
        } else {
            code = servo_write_us(io_req.u.servo_write.pin, io_req.u.servo_write.micros);
        }
        break;
    case TETHER_CAPABILITY_QUERY:
        capability_reply();
        break;
    case TETHER_OBSERVE:
        io_rep.kind = TETHER_OBSERVATION;
        robot_observe(&io_rep.u.observation);
        break;
    case TETHER_ACT:
        if (io_req.seq != act_seq || act_seq == 0u) {
            act_seq = 0u;
            code = robot_act(io_req.u.act.action);
            if (code == TETHER_CODE_NONE) {
                act_seq = io_req.seq;
            }
        }
        io_rep.kind = TETHER_ACT_DONE;
        io_rep.u.act_done.action = io_req.u.act.action;
        io_rep.u.act_done.millis = clock_millis();
        break;
    case TETHER_REWARD_STATS_READ:
        counters_reply(io_req.u.reward_stats_read.first_minute);
        break;
    default:
        /* The learner's messages: io-server has none. */
        code = TETHER_CODE_UNKNOWN_MESSAGE;
        break;
    }
    return code;
}

void io_answer(void)
{
    uint8_t code;
    if (io_req.kind != TETHER_ACT) {
        act_seq = 0u; /* any other request in between forgets the Act */
    }
    if (io_req.kind == TETHER_IDENTITY_REQUEST) {
        counter_inc(COUNTER_REQUESTS_OK);
        io_send_identity(io_req.seq);
        return;
    }
    code = dispatch();
    if (code != TETHER_CODE_NONE) {
        io_send_error(io_req.seq, code);
        return;
    }
    counter_inc(COUNTER_REQUESTS_OK);
    io_rep.seq = io_req.seq;
    io_send();
}

void io_reports_poll(void)
{
    uint8_t i;
    uint8_t bit;
    uint32_t now;
    if (analog_reports == 0u && digital_reports == 0u) {
        return;
    }
    now = clock_millis();
    if ((uint32_t)(now - last_report_ms) < interval_ms) {
        return;
    }
    last_report_ms = now;
    for (i = 0, bit = 1u; i < PINS_ADC_CHANNELS; i++, bit = (uint8_t)(bit << 1)) {
        if (analog_reports & bit) {
            io_rep.seq = report_seq++;
            io_rep.kind = TETHER_ANALOG_VALUE;
            io_rep.u.analog_value.pin = i;
            io_rep.u.analog_value.value = pins_adc(i);
            io_send();
        }
    }
    for (i = 0, bit = 1u; i < IO_PORTS; i++, bit = (uint8_t)(bit << 1)) {
        if (digital_reports & bit) {
            uint8_t levels = pins_port_levels(i);
            if (levels != port_last[i] || (port_fresh & bit)) {
                port_last[i] = levels;
                port_fresh &= (uint8_t)~bit;
                io_rep.seq = report_seq++;
                io_rep.kind = TETHER_DIGITAL_PORT_VALUE;
                io_rep.u.digital_port_value.port = i;
                io_rep.u.digital_port_value.levels = levels;
                io_send();
            }
        }
    }
}
