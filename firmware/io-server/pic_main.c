/*
 * pic_main.c - io-server's frame path, interrupt and main loop on the
 * PIC16F877 (4 MHz, 19200 baud).  What each request does is io_core.c's,
 * shared with the ATmega328P build.
 *
 * The frames are compact-q's lean wire code (../compact-q/cq_wire.c: COBS
 * and CRC byte by byte on global buffers, the results of tether-protocol's
 * Decoder); the messages in them pic_wire.c's.
 *
 * cq_buf holds the frame coming in and, once its fields are read, the
 * reply: so reports are sent only while no frame is half received.
 */
#include "board.h"
#include "clock.h"
#include "counters.h"
#include "cq_wire.h"
#include "io_core.h"
#include "pic16f877.h"
#include "pic_counters.h"
#include "pic_encoder.h"
#include "pic_timer.h"
#include "pic_uart.h"
#include "pic_wire.h"
#include "pins.h"
#include "robot.h"
#include "servo.h"

/* XT oscillator, watchdog off, power-up timer and brown-out reset on, LVP off. */
__code uint16_t __at(CONFIG_WORD_ADDR) cfg = TETHER_PIC16F877_CONFIG_DEFAULT;

/** Starts of main since power-on: zeroed when PCON says power-on (NOT_POR
 *  clear), so a restart without one (a jump to 0, a stack overflow's
 *  wrong return, a brown-out) makes it 2 or more; tests read it by its
 *  symbol.  Not initialised by the start-up code (sdcc pic14 clears no
 *  RAM it has no initial value for: idata.c only copies initial values). */
uint8_t io_boots;

/* A frame is half received: cq_buf holds it (no report may be built). */
static uint8_t frame_open;
/* The decoder drops bytes up to the next 0x00 (cq_buf is free). */
static uint8_t discarding;

/** One received byte through the decoder, and what its result asks for
 *  (a good frame's reply included: the cycle measurements of a request
 *  start at its entry). */
void io_rx(uint8_t b)
{
    uint8_t r = cq_rx_byte(b);
    if (r == CQ_RX_MORE) {
        /* A 0x00 that ends a dropped frame is MORE too, and frees cq_buf. */
        if (b == 0u) {
            discarding = 0u;
        }
        frame_open = (uint8_t)(!discarding && b != 0u);
        return;
    }
    frame_open = 0u;
    discarding = 0u;
    switch (r) {
    case CQ_RX_FRAME:
        /* Here, not in a function of its own: the hardware stack has 8
         * levels, and the deepest reply path needs 7 of them below main. */
        r = wire_decode_req();
        if (r != TETHER_CODE_NONE) {
            /* The CRC was good, so the seq (first byte) is the sender's. */
            io_send_error(cq_rx_len > 0u ? cq_buf[0] : 0u, r);
        } else {
            io_answer();
        }
        break;
    case CQ_RX_EMPTY:
        counter_inc(COUNTER_EMPTY_FRAME);
        break;
    case CQ_RX_OVERSIZE:
        discarding = 1u;
        io_send_error(0u, TETHER_CODE_TOO_LONG);
        break;
    case CQ_RX_CRC:
        io_send_error(0u, TETHER_CODE_BAD_CRC);
        break;
    default:
        io_send_error(0u, TETHER_CODE_UNDECODABLE);
        break;
    }
}

void main(void)
{
    if (!(PCON & PCON_NOT_POR_MASK)) {
        io_boots = 0u;
    }
    PCON |= PCON_NOT_POR_MASK | PCON_NOT_BOR_MASK;
    io_boots++;
    /* sdcc's pic14 start-up clears no RAM: everything that needs a first
     * value gets it here or in the init functions (cq_wire.c's receive
     * state through its own rx_reset, in this module). */
    frame_open = 0u;
    discarding = 0u;
    rx_reset();
    pic_counters_init();
    io_core_init();
    pins_init();
    servo_init();
    clock_init();
    robot_init();
    uart_init();
    INTCON |= INTCON_GIE_MASK;
    io_send_identity(0u);
    for (;;) {
        if (uart_ready()) {
            io_rx(uart_pop());
        } else if (!frame_open) {
            io_reports_poll();
        }
    }
}
