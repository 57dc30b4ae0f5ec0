/* robot.c - see robot.h: the code behind each kind of pin map. */
#include "robot.h"

#include "clock.h"
#include "encoder.h"
#include "pins.h"
#include "servo.h"

#if ROBOT_SENSOR_COUNT > TETHER_SENSOR_CAP || ROBOT_ENCODER_COUNT > TETHER_ENCODER_CAP
#error "the pin map has more sensors or encoders than an Observation carries"
#endif

/* The step marker's level (robot_init: sdcc's pic14 start-up clears no RAM). */
static uint8_t step_level;

static void step_marker(void)
{
    step_level ^= 1u;
    (void)pins_write(ROBOT_STEP_PIN, step_level);
}

#if defined(ROBOT_KIND_WHEELS)

static const uint8_t sensor_channels[] = ROBOT_SENSOR_CHANNELS;
/* {left enable, left forward, right enable, right forward} */
static const uint8_t actions[ROBOT_ACTION_COUNT][4] = ROBOT_ACTIONS;

void robot_init(void)
{
    step_level = 0u;
    (void)pins_set_mode(ROBOT_LEFT_EN_PIN, TETHER_PIN_OUTPUT);
    (void)pins_set_mode(ROBOT_LEFT_DIR_PIN, TETHER_PIN_OUTPUT);
    (void)pins_set_mode(ROBOT_RIGHT_EN_PIN, TETHER_PIN_OUTPUT);
    (void)pins_set_mode(ROBOT_RIGHT_DIR_PIN, TETHER_PIN_OUTPUT);
    (void)pins_set_mode(ROBOT_STEP_PIN, TETHER_PIN_OUTPUT);
    encoder_init(ROBOT_ENCODER_COUNT);
}

void robot_observe(tether_observation_t *obs)
{
    uint8_t i;
    obs->sensor_count = ROBOT_SENSOR_COUNT;
    for (i = 0; i < ROBOT_SENSOR_COUNT; i++) {
        obs->sensors[i] = pins_adc(sensor_channels[i]);
    }
    obs->encoder_count = ROBOT_ENCODER_COUNT;
    for (i = 0; i < ROBOT_ENCODER_COUNT; i++) {
        obs->encoders[i] = encoder_count(i);
    }
    obs->millis = clock_millis();
}

uint8_t robot_act(uint8_t action)
{
    const uint8_t *a;
    if (action >= ROBOT_ACTION_COUNT) {
        return TETHER_CODE_OUT_OF_RANGE;
    }
    a = actions[action];
    /* Direction before enable, so a wheel never runs the old way. */
    (void)pins_write(ROBOT_LEFT_DIR_PIN, a[1]);
    (void)pins_write(ROBOT_RIGHT_DIR_PIN, a[3]);
    encoder_set_forward(0, a[1]);
    encoder_set_forward(1, a[3]);
    (void)pins_write(ROBOT_LEFT_EN_PIN, a[0]);
    (void)pins_write(ROBOT_RIGHT_EN_PIN, a[2]);
    step_marker();
    return TETHER_CODE_NONE;
}

#elif defined(ROBOT_KIND_PWM_WHEELS)

/* Two wheels whose speed is a PWM duty on the enable pin and whose way is
 * the direction pin (robots/epuck.h); Act picks a motor choice per wheel. */
static const uint8_t sensor_channels[] = ROBOT_SENSOR_CHANNELS;
/* {PWM duty, forward} of each motor choice */
static const uint8_t wheel_speeds[ROBOT_WHEEL_CHOICES][2] = ROBOT_WHEEL_SPEEDS;

#if ROBOT_ACTION_COUNT != ROBOT_WHEEL_CHOICES * ROBOT_WHEEL_CHOICES
#error "a PWM-wheels pin map's actions are every (left, right) pair of its motor choices"
#endif

void robot_init(void)
{
    step_level = 0u;
    (void)pins_set_mode(ROBOT_LEFT_EN_PIN, TETHER_PIN_PWM);
    (void)pins_set_mode(ROBOT_LEFT_DIR_PIN, TETHER_PIN_OUTPUT);
    (void)pins_set_mode(ROBOT_RIGHT_EN_PIN, TETHER_PIN_PWM);
    (void)pins_set_mode(ROBOT_RIGHT_DIR_PIN, TETHER_PIN_OUTPUT);
    (void)pins_set_mode(ROBOT_STEP_PIN, TETHER_PIN_OUTPUT);
    encoder_init(ROBOT_ENCODER_COUNT);
}

void robot_observe(tether_observation_t *obs)
{
    uint8_t i;
    obs->sensor_count = ROBOT_SENSOR_COUNT;
    for (i = 0; i < ROBOT_SENSOR_COUNT; i++) {
        obs->sensors[i] = pins_adc(sensor_channels[i]);
    }
    obs->encoder_count = 0u;
    obs->millis = clock_millis();
}

uint8_t robot_act(uint8_t action)
{
    const uint8_t *left;
    const uint8_t *right;
    if (action >= ROBOT_ACTION_COUNT) {
        return TETHER_CODE_OUT_OF_RANGE;
    }
    left = wheel_speeds[action / ROBOT_WHEEL_CHOICES];
    right = wheel_speeds[action % ROBOT_WHEEL_CHOICES];
    /* Direction before speed, as the wheels kind: a wheel never runs the
     * new speed the old way. */
    (void)pins_write(ROBOT_LEFT_DIR_PIN, left[1]);
    (void)pins_write(ROBOT_RIGHT_DIR_PIN, right[1]);
    (void)pins_pwm(ROBOT_LEFT_EN_PIN, left[0]);
    (void)pins_pwm(ROBOT_RIGHT_EN_PIN, right[0]);
    step_marker();
    return TETHER_CODE_NONE;
}

#elif defined(ROBOT_KIND_HBRIDGE)

/* Each wheel's H-bridge has a forward and a backward input (compact-q's
 * wiring on the PIC16F877). */
#define ROBOT_MOTOR_COUNT 4u
static const uint8_t sensor_channels[] = ROBOT_SENSOR_CHANNELS;
static const uint8_t motor_pins[ROBOT_MOTOR_COUNT] = ROBOT_MOTOR_PINS;
/* {left forward, left backward, right forward, right backward} */
static const uint8_t actions[ROBOT_ACTION_COUNT][ROBOT_MOTOR_COUNT] = ROBOT_ACTIONS;

void robot_init(void)
{
    uint8_t i;
    step_level = 0u;
    for (i = 0; i < ROBOT_MOTOR_COUNT; i++) {
        (void)pins_write(motor_pins[i], 0u);
        (void)pins_set_mode(motor_pins[i], TETHER_PIN_OUTPUT);
    }
    (void)pins_set_mode(ROBOT_STEP_PIN, TETHER_PIN_OUTPUT);
    encoder_init(ROBOT_ENCODER_COUNT);
}

void robot_observe(tether_observation_t *obs)
{
    uint8_t i;
    obs->sensor_count = ROBOT_SENSOR_COUNT;
    for (i = 0; i < ROBOT_SENSOR_COUNT; i++) {
        obs->sensors[i] = pins_adc(sensor_channels[i]);
    }
    obs->encoder_count = ROBOT_ENCODER_COUNT;
    for (i = 0; i < ROBOT_ENCODER_COUNT; i++) {
        obs->encoders[i] = encoder_count(i);
    }
    obs->millis = clock_millis();
}

uint8_t robot_act(uint8_t action)
{
    uint8_t i;
    uint8_t level;
    if (action >= ROBOT_ACTION_COUNT) {
        return TETHER_CODE_OUT_OF_RANGE;
    }
    /* Inputs that go low first, then those that go high: one wheel never
     * has both inputs high, not even for an instruction. */
    for (level = 0; level < 2u; level++) {
        for (i = 0; i < ROBOT_MOTOR_COUNT; i++) {
            if (actions[action][i] == level) {
                (void)pins_write(motor_pins[i], level);
            }
        }
    }
    /* A wheel counts backwards while its backward input is high. */
    encoder_set_forward(0, (uint8_t)(actions[action][1] == 0u));
    encoder_set_forward(1, (uint8_t)(actions[action][3] == 0u));
    step_marker();
    return TETHER_CODE_NONE;
}

#elif defined(ROBOT_KIND_ARM)

static const uint8_t joint_pins[2] = {ROBOT_SHOULDER_PIN, ROBOT_ELBOW_PIN};
/* {joint, angle} */
static const uint8_t actions[ROBOT_ACTION_COUNT][2] = ROBOT_ACTIONS;
static uint8_t joint_deg[2];

void robot_init(void)
{
    uint8_t j;
    step_level = 0u;
    for (j = 0; j < 2u; j++) {
        (void)servo_attach(joint_pins[j], ROBOT_SERVO_MIN_US, ROBOT_SERVO_MAX_US);
        joint_deg[j] = ROBOT_ARM_LOW_DEG;
        (void)servo_write_deg(joint_pins[j], ROBOT_ARM_LOW_DEG);
    }
    (void)pins_set_mode(ROBOT_STEP_PIN, TETHER_PIN_OUTPUT);
    encoder_init(ROBOT_ENCODER_COUNT);
}

void robot_observe(tether_observation_t *obs)
{
    uint8_t i;
    /* The arm's two joint angles, in degrees, stand for sensors. */
    obs->sensor_count = 2u;
    obs->sensors[0] = joint_deg[0];
    obs->sensors[1] = joint_deg[1];
    obs->encoder_count = ROBOT_ENCODER_COUNT;
    for (i = 0; i < ROBOT_ENCODER_COUNT; i++) {
        obs->encoders[i] = encoder_count(i);
    }
    obs->millis = clock_millis();
}

uint8_t robot_act(uint8_t action)
{
    uint8_t joint;
    if (action >= ROBOT_ACTION_COUNT) {
        return TETHER_CODE_OUT_OF_RANGE;
    }
    joint = actions[action][0];
    joint_deg[joint] = actions[action][1];
    (void)servo_write_deg(joint_pins[joint], joint_deg[joint]);
    step_marker();
    return TETHER_CODE_NONE;
}

#elif defined(ROBOT_KIND_QUAD)

static const uint8_t servo_pins[ROBOT_QUAD_CHANNELS] = ROBOT_SERVO_PINS;
static const int16_t deg0[ROBOT_QUAD_CHANNELS] = ROBOT_QUAD_DEG0;
static const int8_t step_deg[ROBOT_QUAD_CHANNELS] = ROBOT_QUAD_STEP_DEG;
/* Grid position of each motor, and the motors the last Act drove against
 * an end of their range (bit j = motor j). */
static uint8_t position[ROBOT_QUAD_CHANNELS];
static uint8_t limit_mask;

static void quad_write(uint8_t j)
{
    int16_t deg = (int16_t)(deg0[j] + (int16_t)step_deg[j] * (int16_t)position[j]);
    (void)servo_write_deg(servo_pins[j], (uint8_t)deg);
}

void robot_init(void)
{
    uint8_t j;
    for (j = 0; j < ROBOT_QUAD_CHANNELS; j++) {
        (void)servo_attach(servo_pins[j], ROBOT_SERVO_MIN_US, ROBOT_SERVO_MAX_US);
        position[j] = (uint8_t)((ROBOT_QUAD_POSITIONS - 1u) / 2u);
        quad_write(j);
    }
    limit_mask = 0;
    (void)pins_set_mode(ROBOT_STEP_PIN, TETHER_PIN_OUTPUT);
}

void robot_observe(tether_observation_t *obs)
{
    uint8_t j;
    obs->sensor_count = ROBOT_SENSOR_COUNT;
    for (j = 0; j < ROBOT_QUAD_CHANNELS; j++) {
        obs->sensors[j] = position[j];
    }
    obs->sensors[ROBOT_QUAD_CHANNELS] = limit_mask;
    obs->encoder_count = 0;
    obs->millis = clock_millis();
}

uint8_t robot_act(uint8_t action)
{
    uint8_t j;
    if (action >= ROBOT_ACTION_COUNT) {
        return TETHER_CODE_OUT_OF_RANGE;
    }
    limit_mask = 0;
    for (j = 0; j < ROBOT_QUAD_CHANNELS; j++) {
        /* c = 3b - 2: up one for a 1 bit, down two for a 0. */
        if ((action >> j) & 1u) {
            if (position[j] + 1u < ROBOT_QUAD_POSITIONS) {
                position[j]++;
            } else {
                limit_mask |= (uint8_t)(1u << j);
            }
        } else if (position[j] >= 2u) {
            position[j] = (uint8_t)(position[j] - 2u);
        } else {
            position[j] = 0;
            limit_mask |= (uint8_t)(1u << j);
        }
        quad_write(j);
    }
    step_marker();
    return TETHER_CODE_NONE;
}

#else
#error "the robot header defines none of ROBOT_KIND_WHEELS, _PWM_WHEELS, _HBRIDGE, _ARM, _QUAD"
#endif
