/*
 * pins_pic16f877.h - Alice on the PIC16F877 (4 MHz crystal): what compact-q
 * drives and reads.
 *
 *   IR sensors   AN0 (RA0) front, AN1 (RA1) front-left, AN2 (RA2)
 *                front-right, AN3 (RA3) rear; VDD / VSS reference
 *   left motor   RB0 forward, RB1 backward
 *   right motor  RB2 forward, RB3 backward
 *   step marker  RB4, toggled once per learning cycle
 *   serial       RC6 TX, RC7 RX, 19200 baud 8N1 (SPBRG 12, BRGH 1: +0.16 %)
 *   timer        TMR1 1:1 with CCP1 special event trigger every 10 ms
 */
#ifndef CQ_PINS_PIC16F877_H
#define CQ_PINS_PIC16F877_H

/** Identity.mcu (TETHER_MCU_PIC16F877). */
#define CQ_MCU 1u
#define CQ_CLOCK_HZ 4000000ul
/** 8192 words of 14 bits. */
#define CQ_FLASH_BYTES 14336ul
#define CQ_RAM_BYTES 368u
#define CQ_EEPROM_BYTES 256u

/** ADC channels of the sensors, in state-bit order. */
#define CQ_SENSOR_FRONT 0u
#define CQ_SENSOR_FRONT_LEFT 1u
#define CQ_SENSOR_FRONT_RIGHT 2u
#define CQ_SENSOR_REAR 3u

/** A sensor at or above this (top 8 ADC bits, 5 V full scale: 77 = 1.51 V)
 *  sees an obstacle: its state bit is 1. */
#define CQ_OBSTACLE_THRESHOLD 77u
/** A front sensor (front, front-left, front-right) at or above this
 *  (154 = 3.02 V) is too close to a wall: reward -1. */
#define CQ_HIT_THRESHOLD 154u

/** PORTB bits of the motors and the marker. */
#define CQ_LEFT_FWD 0x01u
#define CQ_LEFT_BACK 0x02u
#define CQ_RIGHT_FWD 0x04u
#define CQ_RIGHT_BACK 0x08u
#define CQ_STEP_MARKER 0x10u
#define CQ_MOTOR_MASK 0x0Fu

#endif /* CQ_PINS_PIC16F877_H */
