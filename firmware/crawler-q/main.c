/*
 * main.c - crawler-q: the Qbert crawler of 003_a4ae4521bd628815.txt
 * learning to crawl on the ATmega328P, with nothing on the host but a
 * terminal.
 *
 * After reset: Identity (seq 0), then the empty Q-table, red LED on.  Then
 * CRAWLER_LEARNING_ACTIONS (400) random actions, one every CRAWLER_PERIOD_MS
 * (723 ms: the paper's 83 a minute), each learned from with learner.c; the
 * table goes out after every CRAWLER_REPORT_EVERY actions (one pass over the
 * 4 states) and once more when learning ends.  Then red off, green on, and
 * the greedy policy for ever.
 *
 * The table goes out as QTableChunk reports with their own seq: `values`
 * are bytes of the table (int32 little-endian cells, row-major by state;
 * `offset` and `total` count bytes, total = 64), 32 bytes a frame.  The host
 * may also ask: IdentityRequest, Ping, QTableRead {offset, len <= 32} (bytes,
 * as above), LearnStop (exploit now), RewardStatsRead (the error counters,
 * as io-server answers it: RewardStats { first_minute = i, total_minutes =
 * COUNTER_COUNT, sums = counters i.. (u16 bits as i16) }, counters.h);
 * anything else gets Error.
 *
 * Pins are robots/qbert.h's: servos on D9 / D10 (Timer1, io-server's
 * servo.c), the encoder's A on D2 (INT0) and B on D3 (encoder.c's
 * quadrature build), red LED D7, green LED D8, step marker D13 (toggled at
 * each action).  Serial: 9600 baud 8N1 (the HC-05's rate), io-server's
 * uart.c with UBRR0 207 and U2X0: 9,615 baud, +0.16 %.
 *
 * The random actions come from xorshift32 (13, 17, 5) seeded with
 * CRAWLER_SEED xor one ADC0 reading, as the paper seeds Arduino's random()
 * from a floating analog pin: on a board the pin's noise varies the seed,
 * in the emulator the voltage the test sets picks it.
 */
#include <avr/interrupt.h>
#include <avr/io.h>
#include <avr/sleep.h>
#include <stdint.h>

#include "clock.h"
#include "counters.h"
#include "encoder.h"
#include "learner.h"
#include "pins.h"
#include "servo.h"
#include "tether_msg.h"
#include "tether_stream.h"
#include "uart.h"

#include "robots/qbert.h"

#define CRAWLER_F_CPU 16000000UL
#define CRAWLER_FLASH_BYTES 32768UL
#define CRAWLER_RAM_BYTES 2048u
#define CRAWLER_EEPROM_BYTES 1024u
#define CRAWLER_VERSION_MAJOR 0u
#define CRAWLER_VERSION_MINOR 1u
#define CRAWLER_VERSION_PATCH 0u
/** Milliseconds from one action to the next (60000 / 83). */
#define CRAWLER_PERIOD_MS 723u
/** Random actions before the policy is exploited. */
#define CRAWLER_LEARNING_ACTIONS 400u
/** Actions between two table reports while learning (a pass over the states). */
#define CRAWLER_REPORT_EVERY 4u
/** Part of the random seed that does not come from the ADC. */
#define CRAWLER_SEED 0x2545F491UL
/** ADC channel read for the seed (A0, left unconnected on the robot). */
#define CRAWLER_SEED_CHANNEL 0u

static const char firmware_name[] = "crawler-q";
static const uint8_t joint_pins[2] = {ROBOT_SHOULDER_PIN, ROBOT_ELBOW_PIN};
/* {joint, angle} */
static const uint8_t actions[ROBOT_ACTION_COUNT][2] = ROBOT_ACTIONS;

static tether_stream_t rx;
static tether_req_t req;
static tether_rep_t rep;
static uint8_t tx[TETHER_FRAME_BUF];
static learner_t learner;
static uint8_t report_seq = 1u;
static uint8_t learning;   /* 1 until the learning phase ends */
static uint8_t step_level; /* the step marker's level */
static uint32_t rng_state;

static uint32_t rng_next(void)
{
    uint32_t x = rng_state;
    x ^= x << 13;
    x ^= x >> 17;
    x ^= x << 5;
    rng_state = x;
    return x;
}

static void send_rep(void)
{
    uint8_t n;
    if (tether_encode_rep(&rep, tx, &n) == TETHER_OK) {
        uart_write(tx, n);
    }
}

static void send_identity(uint8_t seq)
{
    uint8_t i;
    rep.seq = seq;
    rep.kind = TETHER_IDENTITY;
    rep.u.identity.protocol_version = TETHER_PROTOCOL_VERSION;
    rep.u.identity.firmware_len = (uint8_t)(sizeof firmware_name - 1u);
    for (i = 0; i < sizeof firmware_name - 1u; i++) {
        rep.u.identity.firmware[i] = (uint8_t)firmware_name[i];
    }
    rep.u.identity.version_major = CRAWLER_VERSION_MAJOR;
    rep.u.identity.version_minor = CRAWLER_VERSION_MINOR;
    rep.u.identity.version_patch = CRAWLER_VERSION_PATCH;
    rep.u.identity.mcu = TETHER_MCU_ATMEGA328P;
    rep.u.identity.clock_hz = CRAWLER_F_CPU;
    rep.u.identity.flash_bytes = CRAWLER_FLASH_BYTES;
    rep.u.identity.ram_bytes = CRAWLER_RAM_BYTES;
    rep.u.identity.eeprom_bytes = CRAWLER_EEPROM_BYTES;
    rep.u.identity.max_frame = TETHER_FRAME_BUF;
    rep.u.identity.capabilities = TETHER_CAP_LEARNER;
    send_rep();
}

/* Fills rep with the table's bytes offset .. offset + len - 1 (checked by
 * the caller). */
static void chunk(uint8_t seq, uint8_t offset, uint8_t len)
{
    uint8_t i;
    rep.seq = seq;
    rep.kind = TETHER_QTABLE_CHUNK;
    rep.u.qtable_chunk.offset = offset;
    rep.u.qtable_chunk.total = LEARNER_TABLE_BYTES;
    rep.u.qtable_chunk.count = len;
    for (i = 0; i < len; i++) {
        rep.u.qtable_chunk.values[i] = learner_table_byte(&learner, (uint8_t)(offset + i));
    }
}

static void report_table(void)
{
    uint8_t off;
    for (off = 0; off < LEARNER_TABLE_BYTES; off = (uint8_t)(off + TETHER_QTABLE_CHUNK_CAP)) {
        chunk(report_seq++, off, TETHER_QTABLE_CHUNK_CAP);
        send_rep();
    }
}

static void send_error(uint8_t seq, uint8_t code)
{
    counter_inc(code);
    rep.seq = seq;
    rep.kind = TETHER_ERROR;
    rep.u.error.code = code;
    send_rep();
}

static void counters_reply(uint16_t first)
{
    uint8_t i;
    tether_reward_stats_t *r = &rep.u.reward_stats;
    rep.kind = TETHER_REWARD_STATS;
    r->first_minute = first;
    r->total_minutes = COUNTER_COUNT;
    r->count = 0;
    for (i = 0; i < TETHER_REWARD_STATS_CAP && first + i < COUNTER_COUNT; i++) {
        r->sums[i] = (int16_t)counter_get((uint8_t)(first + i));
        r->count++;
    }
}

static void handle_frame(void)
{
    uint8_t len;
    const uint8_t *msg = tether_stream_msg(&rx, &len);
    tether_err_t err = tether_decode_req(msg, len, &req);
    if (err != TETHER_OK) {
        send_error(len > 0u ? msg[0] : 0u, tether_err_code(err));
        return;
    }
    switch (req.kind) {
    case TETHER_IDENTITY_REQUEST:
        counter_inc(COUNTER_REQUESTS_OK);
        send_identity(req.seq);
        return;
    case TETHER_PING:
        rep.kind = TETHER_PONG;
        rep.u.pong.host_time_us = req.u.ping.host_time_us;
        rep.u.pong.device_time_us = clock_micros();
        break;
    case TETHER_QTABLE_READ:
        if (req.u.qtable_read.len > TETHER_QTABLE_CHUNK_CAP
            || req.u.qtable_read.offset > LEARNER_TABLE_BYTES
            || req.u.qtable_read.len > LEARNER_TABLE_BYTES - req.u.qtable_read.offset) {
            send_error(req.seq, TETHER_CODE_OUT_OF_RANGE);
            return;
        }
        chunk(req.seq, (uint8_t)req.u.qtable_read.offset, req.u.qtable_read.len);
        break;
    case TETHER_LEARN_STOP:
        learning = 0u;
        rep.kind = TETHER_ACK;
        break;
    case TETHER_REWARD_STATS_READ:
        counters_reply(req.u.reward_stats_read.first_minute);
        break;
    default:
        send_error(req.seq, TETHER_CODE_UNKNOWN_MESSAGE);
        return;
    }
    counter_inc(COUNTER_REQUESTS_OK);
    rep.seq = req.seq;
    send_rep();
}

static void poll_uart(void)
{
    uint8_t b;
    while (uart_get(&b)) {
        tether_err_t r = tether_stream_feed(&rx, b);
        if (r == TETHER_OK) {
            handle_frame();
        } else if (r == TETHER_ERR_EMPTY) {
            counter_inc(COUNTER_EMPTY_FRAME);
        } else if (r != TETHER_MORE && tether_err_code(r) != TETHER_CODE_NONE) {
            send_error(0, tether_err_code(r));
        }
    }
}

/* Idle sleep until an interrupt (Timer0 wakes it every 1.024 ms), unless a
 * byte is already waiting; SLEEP runs before any interrupt after SEI. */
static void idle(void)
{
    cli();
    if (uart_rx_empty()) {
        sleep_enable();
        sei();
        sleep_cpu();
        sleep_disable();
    }
    sei();
}

/* Serves the host until CRAWLER_PERIOD_MS have passed since `start`. */
static void wait_period(uint32_t start)
{
    while ((uint32_t)(clock_millis() - start) < CRAWLER_PERIOD_MS) {
        poll_uart();
        idle();
    }
}

static uint8_t joint_deg[2];

static uint8_t arm_state(void)
{
    /* Left forward at its low angle, right forward at its high one. */
    return (uint8_t)((joint_deg[0] == ROBOT_ARM_LOW_DEG ? 1u : 0u)
                     | (joint_deg[1] == ROBOT_ARM_HIGH_DEG ? 2u : 0u));
}

static void act(uint8_t a)
{
    uint8_t joint = actions[a][0];
    joint_deg[joint] = actions[a][1];
    (void)servo_write_deg(joint_pins[joint], joint_deg[joint]);
    step_level ^= 1u;
    (void)pins_write(ROBOT_STEP_PIN, step_level);
}

int main(void)
{
    uint32_t start;
    int32_t before;
    uint8_t s;
    clock_init();
    pins_init();
    servo_init();
    uart_init();
    encoder_init(ROBOT_ENCODER_COUNT);
    (void)pins_set_mode(ROBOT_RED_LED_PIN, TETHER_PIN_OUTPUT);
    (void)pins_set_mode(ROBOT_GREEN_LED_PIN, TETHER_PIN_OUTPUT);
    (void)pins_set_mode(ROBOT_STEP_PIN, TETHER_PIN_OUTPUT);
    /* Both arms back: state 0. */
    (void)servo_attach(joint_pins[0], ROBOT_SERVO_MIN_US, ROBOT_SERVO_MAX_US);
    (void)servo_attach(joint_pins[1], ROBOT_SERVO_MIN_US, ROBOT_SERVO_MAX_US);
    joint_deg[0] = ROBOT_ARM_HIGH_DEG;
    joint_deg[1] = ROBOT_ARM_LOW_DEG;
    (void)servo_write_deg(joint_pins[0], joint_deg[0]);
    (void)servo_write_deg(joint_pins[1], joint_deg[1]);
    rng_state = CRAWLER_SEED ^ pins_adc(CRAWLER_SEED_CHANNEL);
    learner_init(&learner);
    tether_stream_init(&rx);
    sei();
    send_identity(0);
    report_table();
    (void)pins_write(ROBOT_RED_LED_PIN, 1u);
    learning = 1u;
    start = clock_millis();
    wait_period(start); /* the arms reach their start */
    s = arm_state();
    while (learning && learner.steps < CRAWLER_LEARNING_ACTIONS) {
        uint8_t a = (uint8_t)((rng_next() >> 16) % LEARNER_ACTIONS);
        uint32_t now;
        before = encoder_count(0);
        start = clock_millis();
        act(a);
        wait_period(start);
        now = clock_millis();
        (void)learner_update(&learner, s, a, encoder_count(0) - before,
                             (uint16_t)(now - start), arm_state());
        s = arm_state();
        if (learner.steps % CRAWLER_REPORT_EVERY == 0u) {
            report_table();
        }
    }
    learning = 0u;
    report_table();
    (void)pins_write(ROBOT_RED_LED_PIN, 0u);
    (void)pins_write(ROBOT_GREEN_LED_PIN, 1u);
    for (;;) {
        start = clock_millis();
        act(learner_greedy(&learner, s));
        s = arm_state();
        wait_period(start);
    }
}
