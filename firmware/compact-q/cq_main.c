/*
 * cq_main.c - compact-q: the Compact Q-Learning of the seed paper
 * 000_2777f31e0e014d2d on the robot Alice, supervised over tether's protocol.
 *
 * After reset it sends Identity (seq 0) and waits, motors off (mode idle).
 * Every learning cycle (period_ms, 200 ms in the paper, counted in 10 ms
 * timer ticks) while learning or exploiting, cq_step: reads the 4 IR sensors,
 * forms the state y and the reward of the previous action, updates
 * Q(x, a) (learning only), picks the next action (roulette while learning,
 * greedy while exploiting), drives the motors and toggles the step marker.
 * Rewards are summed per minute of cycles and each minute's sum is written
 * to EEPROM (cq_eeprom.h).
 *
 * Requests (every reply carries the request's seq):
 *   IdentityRequest  -> Identity
 *   Ping             -> Pong (device time in us)
 *   LearnStart       -> Ack, a fresh table of q_init, the PRNG seeded, the
 *                       minute record restarted, learning; Error(OutOfRange)
 *                       unless states = 15, actions = 3, q_init <= q_max,
 *                       20 <= period_ms <= 60000
 *   LearnStop        -> Ack, exploiting (greedy, no updates, rewards still
 *                       summed per minute)
 *   PolicySave       -> Ack once the parameters, the PRNG state and the
 *                       table are in EEPROM (about 58 writes of 4 ms on the
 *                       PIC, fewer when bytes are unchanged); Error(Busy)
 *                       if the magic byte does not read back
 *   PolicyLoad       -> Ack, table, parameters and PRNG state from EEPROM,
 *                       learning resumed; Error(OutOfRange) if none saved
 *   QTableRead       -> QTableChunk; Error(OutOfRange) if offset > 45 or
 *                       len > 32
 *   RewardStatsRead  -> RewardStats (the recorded minutes from first_minute,
 *                       12 at most, none when first_minute is past the end)
 * Anything else that decodes to a known index gets Error(UnknownMessage)
 * (whatever its fields), a malformed request Error(Undecodable); a bad frame
 * Error(BadCrc / Undecodable / TooLong) with seq 0; a lone 0x00 nothing.
 */
#include <stdint.h>

/* Another learner on this main loop (firmware/float-q) names its own header, which gives the
 * learner's interface of cq_learn.h, the EEPROM layout of cq_eeprom.h and the firmware's name. */
#ifdef CQ_LEARNER_HEADER
#include CQ_LEARNER_HEADER
#else
#include "cq_eeprom.h"
#include "cq_learn.h"
#endif
#include "cq_wire.h"
#include "hal.h"

/* Wire indexes (protocol/src/message.rs). */
#define K_IDENTITY_REQUEST 0u
#define K_IDENTITY 1u
#define K_PING 2u
#define K_PONG 3u
#define K_ACK 4u
#define K_ERROR 5u
#define K_LEARN_START 25u
#define K_LEARN_STOP 26u
#define K_POLICY_SAVE 27u
#define K_POLICY_LOAD 28u
#define K_QTABLE_READ 29u
#define K_QTABLE_CHUNK 30u
#define K_REWARD_STATS_READ 31u
#define K_REWARD_STATS 32u
#define K_VARIANTS 33u
/* ErrorCode. */
#define E_BAD_CRC 0u
#define E_UNDECODABLE 1u
#define E_UNKNOWN 2u
#define E_OUT_OF_RANGE 3u
#define E_BUSY 4u
#define E_TOO_LONG 5u
/* Identity. */
#define PROTOCOL_VERSION 1u
#define VERSION_MAJOR 0u
#define VERSION_MINOR 1u
#define VERSION_PATCH 0u
#ifndef CQ_NAME_LEN
#define CQ_NAME_LEN 9u
#define CQ_NAME {'c', 'o', 'm', 'p', 'a', 'c', 't', '-', 'q'}
#endif
#define NAME_LEN CQ_NAME_LEN
/* LEARNER | EEPROM_POLICY | REWARD_STATS. */
#define CAPABILITIES 0x0038u
/* Varint groups. */
#define VARINT_MORE 0x80u
#define VARINT_BITS 0x7Fu
#define VARINT_U32_MAX_BYTES 5u
/* Limits. */
#define QTABLE_CHUNK_CAP 32u
#define REWARD_STATS_CAP 12u
#define PERIOD_MIN_MS 20u
#define PERIOD_MAX_MS 60000u
#define MINUTE_MS 60000u
/* The paper's parameters, in force until a LearnStart or a PolicyLoad. */
#define PAPER_Q_INIT 0u
#define PAPER_Q_MAX 240u
#define PAPER_THETA_Q 100u
#define PAPER_V_HIGH 64u
#define PAPER_GAMMA_HIGH 2u
#define PAPER_V_LOW 32u
#define PAPER_GAMMA_LOW 1u
#define PAPER_PERIOD_MS 200u
/* The one state 4 sensor bits cannot be (obstacles all round) folds into
 * "front, front-left and front-right blocked". */
#define STATE_ALL_BLOCKED 15u
#define STATE_FRONT_BLOCKED 7u

/* Modes. */
#define MODE_IDLE 0u
#define MODE_LEARN 1u
#define MODE_EXPLOIT 2u

static const char name[NAME_LEN] = CQ_NAME;

/* Kept extern (not static) so the emulator tests find them in the map. */
uint8_t cq_mode;
uint8_t cq_state;     /* x: the state of the last step */
uint8_t cq_action;    /* a: the action taken in it */
uint8_t cq_have_prev; /* a step has been taken since (re)starting */
uint16_t cq_period_ms = PAPER_PERIOD_MS;
uint16_t cq_steps;    /* learning cycles since reset (wraps) */
uint8_t cq_minutes;   /* minutes recorded in EEPROM */
static uint16_t elapsed_ms;
static uint16_t minute_ms;
static int16_t minute_sum;
static uint8_t ticks_seen;

/* The minute record goes to EEPROM in the background (a write takes 4 ms on
 * the PIC, 3.4 ms on the ATmega: three of them would block the main loop for
 * 120 received bytes at 115200 baud, more than the receive ring holds). */
#ifndef EE_QUEUE
#define EE_QUEUE 4u
#endif
static uint8_t ee_q_addr[EE_QUEUE];
static uint8_t ee_q_val[EE_QUEUE];
static uint8_t ee_q_len;
static uint8_t ee_q_pos;

/* Starts the next queued write if the EEPROM is free. */
static void ee_service(void)
{
    if (ee_q_pos >= ee_q_len || hal_ee_busy()) {
        return;
    }
    hal_ee_write(ee_q_addr[ee_q_pos], ee_q_val[ee_q_pos]);
    ee_q_pos++;
    if (ee_q_pos >= ee_q_len) {
        ee_q_pos = 0u;
        ee_q_len = 0u;
    }
}

/* Writes whatever is queued, waiting: before anything reads or writes the
 * EEPROM on a request. */
static void ee_flush(void)
{
    while (ee_q_len != 0u) {
        ee_service();
    }
}

static void ee_queue(uint8_t addr, uint8_t v)
{
    if (ee_q_len >= EE_QUEUE) {
        ee_flush();
    }
    ee_q_addr[ee_q_len] = addr;
    ee_q_val[ee_q_len] = v;
    ee_q_len++;
}

static void reply_error(uint8_t seq, uint8_t code)
{
    cq_begin(seq, K_ERROR);
    cq_put_u8(code);
    cq_send();
}

static void reply_identity(uint8_t seq)
{
    uint8_t i;
    cq_begin(seq, K_IDENTITY);
    cq_put_u8(PROTOCOL_VERSION);
    cq_put_u8(NAME_LEN);
    for (i = 0; i < NAME_LEN; i++) {
        cq_put_u8((uint8_t)name[i]);
    }
    cq_put_u8(VERSION_MAJOR);
    cq_put_u8(VERSION_MINOR);
    cq_put_u8(VERSION_PATCH);
    cq_put_u8(CQ_MCU);
    cq_v32 = CQ_CLOCK_HZ;
    cq_put_u32();
    cq_v32 = CQ_FLASH_BYTES;
    cq_put_u32();
    cq_put_u16(CQ_RAM_BYTES);
    cq_put_u16(CQ_EEPROM_BYTES);
    cq_put_u16(CQ_MAX_FRAME);
    cq_put_u16(CAPABILITIES);
    cq_send();
}

static void reply_ack(uint8_t seq)
{
    cq_begin(seq, K_ACK);
    cq_send();
}

/* The state of the 4 sensor readings (cq_learn.h: bit 0 front, 1 front-left,
 * 2 front-right, 3 rear) and the reward of the action that led there. */
static int8_t step_reward;
static uint8_t sense(void)
{
    uint8_t f = hal_adc8(CQ_SENSOR_FRONT);
    uint8_t fl = hal_adc8(CQ_SENSOR_FRONT_LEFT);
    uint8_t fr = hal_adc8(CQ_SENSOR_FRONT_RIGHT);
    uint8_t rr = hal_adc8(CQ_SENSOR_REAR);
    uint8_t s = 0u;
    if (f >= CQ_OBSTACLE_THRESHOLD) {
        s |= 1u;
    }
    if (fl >= CQ_OBSTACLE_THRESHOLD) {
        s |= 2u;
    }
    if (fr >= CQ_OBSTACLE_THRESHOLD) {
        s |= 4u;
    }
    if (rr >= CQ_OBSTACLE_THRESHOLD) {
        s |= 8u;
    }
    if (s == STATE_ALL_BLOCKED) {
        s = STATE_FRONT_BLOCKED;
    }
    if (f >= CQ_HIT_THRESHOLD || fl >= CQ_HIT_THRESHOLD || fr >= CQ_HIT_THRESHOLD) {
        step_reward = -1;
    } else if (cq_action == CQ_ACTION_FORWARD) {
        step_reward = 1;
    } else {
        step_reward = 0;
    }
    return s;
}

/* Adds the step's reward to the minute; a whole minute goes to EEPROM. */
static void count_reward(void)
{
    /* minute_ms + period_ms >= 60000, written so that it cannot overflow 16 bits. */
    uint16_t room = (uint16_t)(MINUTE_MS - cq_period_ms);
    minute_sum += step_reward;
    if (minute_ms < room) {
        minute_ms += cq_period_ms;
        return;
    }
    minute_ms -= room;
    if (cq_minutes < CQ_EE_MINUTES) {
        uint8_t at = (uint8_t)(CQ_EE_SUMS + cq_minutes + cq_minutes);
        ee_queue(at, (uint8_t)minute_sum);
        ee_queue((uint8_t)(at + 1u), (uint8_t)((uint16_t)minute_sum >> 8));
        cq_minutes++;
        ee_queue(CQ_EE_MINUTES_ADDR, cq_minutes);
    }
    minute_sum = 0;
}

/* One learning cycle. */
CQ_NOINLINE void cq_step(void)
{
    uint8_t y = sense();
    uint8_t a;
    if (cq_have_prev) {
        if (cq_mode == MODE_LEARN) {
            cq_update(cq_state, cq_action, step_reward, y);
        }
        count_reward();
    }
    if (cq_mode == MODE_LEARN) {
        a = cq_select(y);
    } else {
        a = cq_greedy(y);
    }
    hal_motors(a);
    cq_state = y;
    cq_action = a;
    cq_have_prev = 1u;
    cq_steps++;
    /* Last: once the marker moves, the cycle's state, action and motors are all in place. */
    hal_step_toggle();
}

static void restart_cycle(uint8_t mode)
{
    cq_mode = mode;
    cq_have_prev = 0u;
    elapsed_ms = 0u;
}

/* Two passes over the fields: check them all, then take them, so that a
 * refused LearnStart changes nothing (and no copy of them needs RAM). */
static void learn_start(uint8_t seq)
{
    uint8_t start = cq_rd_pos;
    uint8_t i;
    uint8_t states = cq_get_u8();
    uint8_t actions = cq_get_u8();
    uint8_t q_init = cq_get_u8();
    uint8_t q_max = cq_get_u8();
    uint16_t period;
    cq_rd_pos = (uint8_t)(cq_rd_pos + 5u); /* theta_q, v_high, gamma_high, v_low, gamma_low */
    period = cq_get_u16();
    cq_get_u32();
    if (cq_rd_bad || cq_rd_pos != cq_rx_len) {
        reply_error(seq, E_UNDECODABLE);
        return;
    }
    if (states != CQ_STATES || actions != CQ_ACTIONS || q_init > q_max
        || period < PERIOD_MIN_MS || period > PERIOD_MAX_MS) {
        reply_error(seq, E_OUT_OF_RANGE);
        return;
    }
    for (i = 0; i < CQ_PARAMS; i++) {
        cq_par[i] = cq_buf[(uint8_t)(start + 2u + i)];
    }
    cq_period_ms = period;
    cq_seed((uint16_t)((uint16_t)cq_v32 ^ (uint16_t)(cq_v32 >> 16)));
    cq_table_init();
    cq_minutes = 0u;
    hal_ee_write(CQ_EE_MINUTES_ADDR, 0u);
    minute_ms = 0u;
    minute_sum = 0;
    restart_cycle(MODE_LEARN);
    reply_ack(seq);
}

static void policy_save(uint8_t seq)
{
    uint8_t i;
    hal_ee_write(CQ_EE_MAGIC_ADDR, 0xFFu);
    for (i = 0; i < CQ_PARAMS; i++) {
        hal_ee_write((uint8_t)(CQ_EE_PARAMS + i), cq_par[i]);
    }
    hal_ee_write(CQ_EE_PERIOD, (uint8_t)cq_period_ms);
    hal_ee_write(CQ_EE_PERIOD + 1u, (uint8_t)(cq_period_ms >> 8));
    hal_ee_write(CQ_EE_RAND, cq_rand_lo);
    hal_ee_write(CQ_EE_RAND + 1u, cq_rand_hi);
    for (i = 0; i < CQ_TABLE_BYTES; i++) {
        hal_ee_write((uint8_t)(CQ_EE_CELLS + i), cq_table_byte(i));
    }
    hal_ee_write(CQ_EE_MAGIC_ADDR, CQ_EE_MAGIC);
    /* The read waits for the last write to finish: Ack means the policy is in EEPROM. */
    if (hal_ee_read(CQ_EE_MAGIC_ADDR) != CQ_EE_MAGIC) {
        reply_error(seq, E_BUSY);
        return;
    }
    reply_ack(seq);
}

static void policy_load(uint8_t seq)
{
    uint8_t i;
    uint16_t period;
    if (hal_ee_read(CQ_EE_MAGIC_ADDR) != CQ_EE_MAGIC) {
        reply_error(seq, E_OUT_OF_RANGE);
        return;
    }
    period = (uint16_t)(hal_ee_read(CQ_EE_PERIOD) | ((uint16_t)hal_ee_read(CQ_EE_PERIOD + 1u) << 8));
    if (period < PERIOD_MIN_MS || period > PERIOD_MAX_MS) {
        reply_error(seq, E_OUT_OF_RANGE);
        return;
    }
    cq_period_ms = period;
    for (i = 0; i < CQ_PARAMS; i++) {
        cq_par[i] = hal_ee_read((uint8_t)(CQ_EE_PARAMS + i));
    }
    cq_rand_lo = hal_ee_read(CQ_EE_RAND);
    cq_rand_hi = hal_ee_read(CQ_EE_RAND + 1u);
    if ((cq_rand_lo | cq_rand_hi) == 0u) {
        cq_rand_lo = (uint8_t)CQ_RAND_ZERO_SEED;
        cq_rand_hi = (uint8_t)(CQ_RAND_ZERO_SEED >> 8);
    }
    for (i = 0; i < CQ_TABLE_BYTES; i++) {
        cq_table_set_byte(i, hal_ee_read((uint8_t)(CQ_EE_CELLS + i)));
    }
    restart_cycle(MODE_LEARN);
    reply_ack(seq);
}

static void qtable_read(uint8_t seq)
{
    uint16_t offset = cq_get_u16();
    uint8_t len = cq_get_u8();
    uint8_t i;
    uint8_t left;
    if (cq_rd_bad || cq_rd_pos != cq_rx_len) {
        reply_error(seq, E_UNDECODABLE);
        return;
    }
    if (offset > CQ_TABLE_BYTES || len > QTABLE_CHUNK_CAP) {
        reply_error(seq, E_OUT_OF_RANGE);
        return;
    }
    left = (uint8_t)(CQ_TABLE_BYTES - (uint8_t)offset);
    if (len > left) {
        len = left;
    }
    cq_begin(seq, K_QTABLE_CHUNK);
    cq_put_u16(offset);
    cq_put_u16(CQ_TABLE_BYTES);
    cq_put_u8(len);
    for (i = 0; i < len; i++) {
        cq_put_u8(cq_table_byte((uint8_t)offset + i));
    }
    cq_send();
}

static void reward_stats(uint8_t seq)
{
    uint16_t first = cq_get_u16();
    uint8_t n = 0u;
    uint8_t i;
    if (cq_rd_bad || cq_rd_pos != cq_rx_len) {
        reply_error(seq, E_UNDECODABLE);
        return;
    }
    if (first < cq_minutes) {
        n = (uint8_t)(cq_minutes - (uint8_t)first);
        if (n > REWARD_STATS_CAP) {
            n = REWARD_STATS_CAP;
        }
    }
    cq_begin(seq, K_REWARD_STATS);
    cq_put_u16(first);
    cq_put_u16(cq_minutes);
    cq_put_u8(n);
    for (i = 0; i < n; i++) {
        uint8_t at = (uint8_t)(CQ_EE_SUMS + (uint8_t)first + (uint8_t)first + i + i);
        uint16_t v = (uint16_t)(hal_ee_read(at) | ((uint16_t)hal_ee_read((uint8_t)(at + 1u)) << 8));
        /* zigzag: (v << 1) ^ (v >> 15, arithmetic) */
        uint16_t z = (uint16_t)(v << 1);
        if (v & 0x8000u) {
            z = (uint16_t)~z;
        }
        cq_put_u16(z);
    }
    cq_send();
}

/* A good frame: its payload is cq_rx[0 .. cq_rx_len). */
static void request(void)
{
    uint8_t seq;
    uint8_t kind;
    uint8_t big = 0u;
    uint8_t b;
    uint8_t n;
    if (cq_rx_len == 0u) {
        reply_error(0u, E_UNDECODABLE);
        return;
    }
    seq = cq_buf[0];
    cq_rd_pos = 1u;
    cq_rd_bad = 0u;
    /* The variant index as tether-protocol's read_varint takes it: up to 5
     * bytes; anything at or above K_VARIANTS is unknown before any field is
     * looked at. */
    b = cq_get_u8();
    kind = (uint8_t)(b & VARINT_BITS);
    n = 1u;
    while ((b & VARINT_MORE) && !cq_rd_bad && n < VARINT_U32_MAX_BYTES) {
        b = cq_get_u8();
        if (b & VARINT_BITS) {
            big = 1u;
        }
        n++;
    }
    if (cq_rd_bad || (b & VARINT_MORE)) {
        reply_error(seq, E_UNDECODABLE);
        return;
    }
    if (big || kind >= K_VARIANTS) {
        reply_error(seq, E_UNKNOWN);
        return;
    }
    ee_flush();
    if (kind == K_IDENTITY_REQUEST || kind == K_LEARN_STOP || kind == K_POLICY_SAVE
        || kind == K_POLICY_LOAD) {
        if (cq_rd_pos != cq_rx_len) {
            reply_error(seq, E_UNDECODABLE);
        } else if (kind == K_IDENTITY_REQUEST) {
            reply_identity(seq);
        } else if (kind == K_LEARN_STOP) {
            cq_mode = MODE_EXPLOIT;
            reply_ack(seq);
        } else if (kind == K_POLICY_SAVE) {
            policy_save(seq);
        } else {
            policy_load(seq);
        }
    } else if (kind == K_PING) {
        cq_get_u32();
        if (cq_rd_bad || cq_rd_pos != cq_rx_len) {
            reply_error(seq, E_UNDECODABLE);
            return;
        }
        cq_begin(seq, K_PONG);
        cq_put_u32();
        cq_v32 = hal_time_us();
        cq_put_u32();
        cq_send();
    } else if (kind == K_LEARN_START) {
        learn_start(seq);
    } else if (kind == K_QTABLE_READ) {
        qtable_read(seq);
    } else if (kind == K_REWARD_STATS_READ) {
        reward_stats(seq);
    } else {
        reply_error(seq, E_UNKNOWN);
    }
}

static void frame_result(uint8_t r)
{
    if (r == CQ_RX_FRAME) {
        request();
    } else if (r == CQ_RX_CRC) {
        reply_error(0u, E_BAD_CRC);
    } else if (r == CQ_RX_OVERSIZE) {
        reply_error(0u, E_TOO_LONG);
    } else if (r == CQ_RX_BAD) {
        reply_error(0u, E_UNDECODABLE);
    }
}

/* Timer ticks since the last look; a cycle is due when period_ms have
 * passed (a late cycle does not make later ones come early: missed time is
 * dropped). */
static uint8_t cycle_due(void)
{
    uint8_t t = hal_ticks;
    uint8_t d = (uint8_t)(t - ticks_seen);
    ticks_seen = t;
    if (cq_mode == MODE_IDLE) {
        return 0u;
    }
    while (d != 0u) {
        elapsed_ms += HAL_TICK_MS;
        d--;
    }
    if (elapsed_ms < cq_period_ms) {
        return 0u;
    }
    elapsed_ms -= cq_period_ms;
    if (elapsed_ms >= cq_period_ms) {
        elapsed_ms = 0u;
    }
    return 1u;
}

/* The first value of every variable of the main loop and the learner: RAM is undefined at power-on
 * and sdcc's pic14 start-up only copies initialised variables (cq_period_ms, the PRNG), so nothing
 * else may count on being zero (a queue length of garbage made ee_flush spin for ever). None of these
 * is the interrupt's (hal_init sets its own), so this runs after hal_init: the timer then starts as
 * early after reset as before, and the learning cycles keep their phase against the world's ticks
 * (the main job's figures depend on it, docs/REPRODUCTION.md). */
static void first_values(void)
{
    cq_mode = MODE_IDLE;
    cq_state = 0u;
    cq_action = 0u;
    cq_have_prev = 0u;
    cq_steps = 0u;
    elapsed_ms = 0u;
    minute_ms = 0u;
    minute_sum = 0;
    ticks_seen = 0u;
    ee_q_len = 0u;
    ee_q_pos = 0u;
    step_reward = 0;
    cq_q_init = PAPER_Q_INIT;
    cq_q_max = PAPER_Q_MAX;
    cq_theta_q = PAPER_THETA_Q;
    cq_v_high = PAPER_V_HIGH;
    cq_gamma_high = PAPER_GAMMA_HIGH;
    cq_v_low = PAPER_V_LOW;
    cq_gamma_low = PAPER_GAMMA_LOW;
    cq_table_init();
    cq_wire_init();
}

/* sdcc wants void main; C99 hosted and avr-gcc want int (it never returns). */
#if defined(__SDCC)
void main(void)
#else
int main(void)
#endif
{
    hal_init();
    first_values();
    cq_minutes = hal_ee_read(CQ_EE_MINUTES_ADDR);
    if (cq_minutes > CQ_EE_MINUTES) {
        cq_minutes = 0u;
    }
    reply_identity(0u);
    for (;;) {
        uint8_t tail = hal_ring_tail;
        if (tail != hal_ring_head) {
            uint8_t b = hal_ring[tail];
            uint8_t r;
            hal_ring_tail = HAL_RING_NEXT(tail);
            r = cq_rx_byte(b);
            if (r != CQ_RX_MORE) {
                frame_result(r);
            }
        }
        /* A build may hold cycles back while CQ_STEP_GATE() is 0 (firmware/float-q: while a frame
         * is coming in; its step uses the frame buffer as scratch). */
#ifdef CQ_STEP_GATE
        if (CQ_STEP_GATE() && cycle_due()) {
#else
        if (cycle_due()) {
#endif
            cq_step();
            /* And may note when a step ended (float-q: its gate times a stalled frame from there). */
#ifdef CQ_STEP_DONE
            CQ_STEP_DONE();
#endif
        }
        ee_service();
        if (ee_q_len == 0u) {
            hal_idle();
        }
    }
}
