/*
 * main.c - io-server for the ATmega328P: the device side of tether's
 * protocol for learners on the host.
 *
 * After reset it sends Identity (seq 0).  Received bytes (uart.c's ring)
 * go to the streaming decoder; each good request gets its reply with the
 * request's seq; a bad frame gets Error with the code the library maps
 * (seq 0: a bad frame's seq cannot be trusted), a stray 0x00 nothing.
 * Between requests it sends the analog / digital reports the host turned on,
 * every sampling interval, and sleeps (idle) until the next interrupt.
 *
 * What each request does is io_core.c's, shared with the PIC16F877 build
 * (main_pic16f877.c); this file is the ATmega328P's frame path (the
 * protocol library), start-up and sleep.
 */
#include <avr/interrupt.h>
#include <avr/io.h>
#include <avr/sleep.h>
#include <stdint.h>

#include "clock.h"
#include "io_core.h"
#include "counters.h"
#include "encoder.h"
#include "pins.h"
#include "robot.h"
#include "servo.h"
#include "tether_msg.h"
#include "tether_stream.h"
#include "uart.h"

/** What stack painting writes between the end of .bss and the stack. */
#define IO_STACK_PAINT 0xC5u

static tether_stream_t rx;
static uint8_t tx[TETHER_FRAME_BUF];

/** Starts of main since power-on: kept in .noinit (start-up code leaves
 *  it alone), zeroed when MCUSR says power-on.  Anything that restarts the
 *  program without a power cycle (a jump to 0, a bad interrupt vector, a
 *  watchdog or brown-out reset) makes it 2 or more; tests read it from
 *  SRAM by its symbol. */
uint8_t io_boots __attribute__((section(".noinit")));

/* Stack painting: before .data and .bss are set up (.init3, after the stack
 * pointer and r1), fill the free RAM between the heap start (end of .bss)
 * and the stack with IO_STACK_PAINT, so the deepest stack use can be read
 * back (the emulator test does, a debugger can on a real board). */
extern uint8_t __heap_start;
void io_paint_stack(void) __attribute__((naked, used, section(".init3")));
void io_paint_stack(void)
{
    uint8_t *p = &__heap_start;
    while (p <= (uint8_t *)RAMEND) {
        *p++ = IO_STACK_PAINT;
    }
}

/** Encodes io_rep and sends it (noinline: the cycle measurements stop
 *  here). */
__attribute__((noinline)) void io_send(void)
{
    uint8_t n;
    if (tether_encode_rep(&io_rep, tx, &n) == TETHER_OK) {
        uart_write(tx, n);
    }
}

/** Handles the frame the decoder reported good (noinline: the cycle
 *  measurements start here). */
__attribute__((noinline)) void io_handle_frame(void)
{
    uint8_t len;
    const uint8_t *msg = tether_stream_msg(&rx, &len);
    tether_err_t err = tether_decode_req(msg, len, &io_req);
    if (err != TETHER_OK) {
        /* The CRC was good, so the seq (first byte) is the sender's. */
        io_send_error(len > 0u ? msg[0] : 0u, tether_err_code(err));
        return;
    }
    io_answer();
}

/* Idle sleep until an interrupt, unless a byte is already waiting.  SEI's
 * next instruction (SLEEP) runs before any interrupt, so a byte that
 * arrives after the check still wakes the core. */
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

int main(void)
{
    uint8_t b;
    if (MCUSR & (1u << PORF)) {
        io_boots = 0;
    }
    MCUSR = 0;
    io_boots++;
    set_sleep_mode(SLEEP_MODE_IDLE);
    clock_init();
    pins_init();
    servo_init();
    robot_init();
    uart_init();
    tether_stream_init(&rx);
    io_core_init();
    sei();
    io_send_identity(0);
    for (;;) {
        if (uart_get(&b)) {
            tether_err_t r = tether_stream_feed(&rx, b);
            if (r == TETHER_OK) {
                io_handle_frame();
            } else if (r == TETHER_ERR_EMPTY) {
                counter_inc(COUNTER_EMPTY_FRAME);
            } else if (r != TETHER_MORE && tether_err_code(r) != TETHER_CODE_NONE) {
                io_send_error(0, tether_err_code(r));
            }
        } else {
            idle();
        }
        io_reports_poll();
    }
}
