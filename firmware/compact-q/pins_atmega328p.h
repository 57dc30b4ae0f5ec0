/*
 * pins_atmega328p.h - Alice on the ATmega328P (16 MHz, an Arduino Uno):
 * what compact-q drives and reads.  Arduino pin numbers in brackets.
 *
 *   IR sensors   ADC0 (A0) front, ADC1 (A1) front-left, ADC2 (A2)
 *                front-right, ADC3 (A3) rear; AVCC reference
 *   left motor   PB0 (D8) forward, PB1 (D9) backward
 *   right motor  PB2 (D10) forward, PB3 (D11) backward
 *   step marker  PB4 (D12), toggled once per learning cycle
 *   serial       PD1 TX, PD0 RX, 115200 baud 8N1 (UBRR0 16, U2X0: +2.1 %)
 *   timer        Timer1 CTC, 1:8, OCR1A 19999: every 10 ms
 */
#ifndef CQ_PINS_ATMEGA328P_H
#define CQ_PINS_ATMEGA328P_H

/** Identity.mcu (TETHER_MCU_ATMEGA328P). */
#define CQ_MCU 0u
#define CQ_CLOCK_HZ 16000000ul
#define CQ_FLASH_BYTES 32768ul
#define CQ_RAM_BYTES 2048u
#define CQ_EEPROM_BYTES 1024u

/** ADC channels of the sensors, in state-bit order. */
#define CQ_SENSOR_FRONT 0u
#define CQ_SENSOR_FRONT_LEFT 1u
#define CQ_SENSOR_FRONT_RIGHT 2u
#define CQ_SENSOR_REAR 3u

/** As on the PIC: top 8 ADC bits, 5 V full scale. */
#define CQ_OBSTACLE_THRESHOLD 77u
#define CQ_HIT_THRESHOLD 154u

/** PORTB bits of the motors and the marker. */
#define CQ_LEFT_FWD 0x01u
#define CQ_LEFT_BACK 0x02u
#define CQ_RIGHT_FWD 0x04u
#define CQ_RIGHT_BACK 0x08u
#define CQ_STEP_MARKER 0x10u
#define CQ_MOTOR_MASK 0x0Fu

#endif /* CQ_PINS_ATMEGA328P_H */
