/*
 * robots/alice_pic16f877.h - pin map of Alice on the PIC16F877, the chip
 * of the compact Q-learning paper: the pins firmware/compact-q drives
 * (compact-q/pins_pic16f877.h), so the emulated Alice world wires either
 * program the same way (AlicePins::for_mcu).  Pin numbers: pic_pins.h
 * (8 * port + bit).
 *
 *   IR sensors   AN0 (RA0) front, AN1 (RA1) front-left, AN2 (RA2)
 *                front-right, AN3 (RA3) rear
 *   left motor   RB0 forward, RB1 backward   (H-bridge inputs)
 *   right motor  RB2 forward, RB3 backward
 *   step marker  RB4, toggled once per Act
 *   encoders     RB5 left, RB6 right (PORTB change interrupt; RB0/INT is
 *                the left motor's, as in compact-q)
 *   serial       RC6 TX, RC7 RX, 19200 baud 8N1
 */
#ifndef ROBOT_ALICE_PIC16F877_H
#define ROBOT_ALICE_PIC16F877_H

/** Identity.firmware: 12 bytes at most, names the pin map. */
#define ROBOT_FIRMWARE_NAME "io-srv-alice"
/** Which io-server robot code this map uses (robot.c). */
#define ROBOT_KIND_HBRIDGE 1

/** IR sensors, front, front-left, front-right, rear: ADC channels. */
#define ROBOT_SENSOR_COUNT 4u
#define ROBOT_SENSOR_CHANNELS {0u, 1u, 2u, 3u}

/** Wheel encoders: left RB5, right RB6 (PORTB masks). */
#define ROBOT_ENCODER_COUNT 2u
#define ROBOT_ENCODER_LEFT_MASK 0x20u
#define ROBOT_ENCODER_RIGHT_MASK 0x40u

/** Motor pins, in the order of each action's levels. */
#define ROBOT_MOTOR_PINS {8u, 9u, 10u, 11u}

/** Toggled once per Act, for run-time budget reports (RB4). */
#define ROBOT_STEP_PIN 12u

/* Actions, numbered as compact-q numbers them (0..2) plus stop: each entry
 * is {left forward, left backward, right forward, right backward}. */
#define ROBOT_ACTION_COUNT 4u
#define ROBOT_ACTIONS {                                          \
    {1u, 0u, 1u, 0u}, /* 0: straight ahead */                    \
    {0u, 1u, 1u, 0u}, /* 1: turn left on the spot */             \
    {1u, 0u, 0u, 1u}, /* 2: turn right on the spot */            \
    {0u, 0u, 0u, 0u}, /* 3: stop */                              \
}

#endif /* ROBOT_ALICE_PIC16F877_H */
