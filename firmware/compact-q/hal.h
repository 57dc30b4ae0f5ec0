/*
 * hal.h - what compact-q needs from a board, implemented once per MCU
 * (hal_pic16f877.c with sdcc, hal_atmega328p.c with avr-gcc).  The pin map
 * of the robot on that MCU (sensor channels, motor and marker pins,
 * thresholds) is in pins_<mcu>.h, included here.
 *
 * Interrupts: the UART receive interrupt puts bytes into hal_ring, the timer
 * interrupt counts hal_ticks every HAL_TICK_MS; everything else runs in the
 * main loop (cq_main.c).
 */
#ifndef CQ_HAL_H
#define CQ_HAL_H

#include <stdint.h>

#if defined(__SDCC_pic14)
#include "pins_pic16f877.h"
#elif defined(__AVR__)
#include "pins_atmega328p.h"
#elif defined(CQ_HOST)
/* Host tests of the board-free parts (test/host_wire.c): no pin map. */
#else
#error "compact-q builds for the PIC16F877 (sdcc -mpic14) or the ATmega328P (avr-gcc)"
#endif

/** Keeps a function out of line (avr-gcc would inline cq_step into main;
 *  the tests and a logic analyser time it from its entry to its return). */
#if defined(__GNUC__)
#define CQ_NOINLINE __attribute__((noinline))
#else
#define CQ_NOINLINE
#endif

/** Timer tick: the learning cycle is counted in these. */
#define HAL_TICK_MS 10u
/** Receive ring: 32 bytes, or what the build gives (firmware/float-q: 24, its largest frame and
 *  one; a ring of n holds n - 1). HAL_RING_NEXT(i): the slot after i. */
#ifndef HAL_RING
#define HAL_RING 32u
#endif
#define HAL_RING_MASK (HAL_RING - 1u)
#if (HAL_RING & (HAL_RING - 1u)) == 0u
#define HAL_RING_NEXT(i) ((uint8_t)(((i) + 1u) & HAL_RING_MASK))
#else
#define HAL_RING_NEXT(i) ((uint8_t)((uint8_t)((i) + 1u) == HAL_RING ? 0u : (uint8_t)((i) + 1u)))
#endif

/** Received bytes, written by the receive interrupt at hal_ring_head. */
extern volatile uint8_t hal_ring[HAL_RING];
/** Next slot the interrupt writes. */
extern volatile uint8_t hal_ring_head;
/** Next slot the main loop reads. */
extern volatile uint8_t hal_ring_tail;
/** Bytes lost to a full ring or a receive overrun (wraps). */
extern volatile uint8_t hal_rx_lost;
/** Timer ticks not yet taken by the main loop (wraps at 256: taken often). */
extern volatile uint8_t hal_ticks;

/** Clock, UART, timer, ADC, pins, interrupts on.  Motors off. */
void hal_init(void);
/** Sends one byte, waiting for room in the transmitter. */
void hal_tx(uint8_t b);
/** One conversion of ADC channel `ch`: the top 8 of its 10 bits. */
uint8_t hal_adc8(uint8_t ch);
/** Drives the motors for `action` (0 forward, 1 left, 2 right) or stops
 *  them (any other value). */
void hal_motors(uint8_t action);
/** Toggles the step-marker pin (once per learning cycle). */
void hal_step_toggle(void);
/** Reads EEPROM byte `addr`. */
uint8_t hal_ee_read(uint8_t addr);
/** Writes EEPROM byte `addr` (waits for the previous write, then starts
 *  this one; skipped when the byte already holds `v`, to spare wear). */
void hal_ee_write(uint8_t addr, uint8_t v);
/** Non-zero while an EEPROM write is in progress. */
uint8_t hal_ee_busy(void);
/** Waits for the next interrupt when no received byte is waiting (the
 *  ATmega328P sleeps in idle mode; the PIC16F877 returns at once: TMR1 in
 *  synchronous mode stops while it sleeps). */
void hal_idle(void);
/** Microseconds since reset (wraps after about 71.6 minutes). */
uint32_t hal_time_us(void);

#endif /* CQ_HAL_H */
