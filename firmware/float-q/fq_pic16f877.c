/*
 * fq_pic16f877.c - float-q for the PIC16F877 as one translation unit (as
 * compact-q's cq_pic16f877.c: sdcc's pic14 port shares function temporaries
 * only within a module).
 *
 * The learner is this folder's; the wire path, the board layer and the main
 * loop are compact-q's own sources, compiled from ../compact-q:
 * CQ_LEARNER_HEADER makes cq_main.c include fq_learn.h (learner interface,
 * EEPROM layout, name) in place of cq_learn.h and cq_eeprom.h.  The float
 * helpers and fq_exp are fq_float.asm's, linked beside this module (before
 * libsdcc, whose float helpers they replace).
 *
 * What makes its data fit the chip's 368 bytes (README.md, "What it needs"):
 *
 *   - the frame buffer holds the float scratch during a learning step: the
 *     buffer (cq_buf, here fq_io.buf) holds a frame's decoded bytes while it
 *     comes in and the reply while a request is answered, never during a
 *     step if no step starts while a frame is coming in (CQ_STEP_GATE
 *     below: a step due then waits for the frame's end, at most a frame's
 *     time, 12 ms at 19200 baud).  So fq_float.asm's scratch (assembled
 *     with -D FQ_SCRATCH=_fq_io) and the learner's working floats
 *     (FQ_WORK) lie in it.  Outside a step the float routines run only in
 *     cq_table_init, which LearnStart calls after its fields are read and
 *     before its reply is begun, and at reset;
 *   - the largest request float-q takes is its frame limit (CQ_RX_BUF 21:
 *     LearnStart, seq 1 + body 18 + CRC 2), the receive ring holds one such
 *     frame and one byte (HAL_RING 24, its largest frame plus the
 *     delimiter plus one), the EEPROM queue the three writes a minute makes
 *     (EE_QUEUE 3).
 */
#include <stdint.h>

#define CQ_LEARNER_HEADER "fq_learn.h"
#define CQ_RX_BUF 21u
#define HAL_RING 24u
#define EE_QUEUE 3u

#include "../compact-q/cq_wire.h"
#include "fq_learn.h"

/* fq_float.asm's scratch (fq_scratch_io.inc: 20 bytes of the helpers, fq_exp's x and r). */
#define FQ_FSCRATCH 28u

/* The frame buffer, and what a learning step keeps in it. */
union fq_io {
    uint8_t buf[CQ_TX_BUF];
    struct {
        uint8_t fscratch[FQ_FSCRATCH];
        struct fq_work w;
    } step;
};
union fq_io fq_io;
#define cq_buf (fq_io.buf)
#define FQ_WORK (fq_io.step.w)
/* Both fit the buffer (a negative array size otherwise). */
typedef char fq_io_fits[(FQ_FSCRATCH + sizeof(struct fq_work) <= CQ_TX_BUF) ? 1 : -1];

#include "fq_learn.c"
#include "fq_exp.h"
#include "../compact-q/cq_wire.c"
#include "../compact-q/hal_pic16f877.c"

/* Ticks a frame may stay unfinished before a due step goes on without it (its bytes so far are then
 * forgotten, and what comes next starts a new frame): 2 to 3 ticks of 10 ms, more than the 12 ms a
 * whole frame takes. */
#define FQ_FRAME_TICKS 3u
static uint8_t fq_gate_tick;

/* 1 when a learning step may start: no frame is coming in (or the one coming in is being dropped,
 * its bytes no longer stored).  While one is, the step waits; fq_gate_tick is the tick when the
 * decoder was last seen idle or bytes were waiting in the ring, so a frame whose bytes stop
 * coming holds the steps back for FQ_FRAME_TICKS at most. */
static uint8_t fq_step_gate(void)
{
    uint8_t t = hal_ticks;
    if (!(rx_flags & RXF_STARTED) || (rx_flags & RXF_DISCARD) || hal_ring_tail != hal_ring_head) {
        fq_gate_tick = t;
        return (uint8_t)(!(rx_flags & RXF_STARTED) || (rx_flags & RXF_DISCARD));
    }
    if ((uint8_t)(t - fq_gate_tick) < FQ_FRAME_TICKS) {
        return 0u;
    }
    rx_reset();
    return 1u;
}
#define CQ_STEP_GATE fq_step_gate
/* A step reads no byte for 28 ms, nearly 3 ticks: a frame whose first byte is read just after it would
 * look stalled against the tick of the gate's last look before it, and be forgotten (the robustness
 * harness found a request's first byte lost so). Its stall is timed from the step's end. */
#define CQ_STEP_DONE() (fq_gate_tick = hal_ticks)

#include "../compact-q/cq_main.c"
