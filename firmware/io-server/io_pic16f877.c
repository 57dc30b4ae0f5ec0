/*
 * io_pic16f877.c - io-server's PIC16F877 build as one translation unit.
 *
 * sdcc's pic14 port gives function temporaries a static home and shares
 * them only between the functions of one module, whose call tree it sees
 * (firmware/compact-q/cq_pic16f877.c found 146 bytes as four modules, 50 as
 * one), so the PIC build is this one file, which includes the rest: the
 * shared request dispatch and robot code (io_core.c, robot.c), compact-q's
 * wire code, and the PIC's own board files (pic_*.c).  The ATmega328P build
 * compiles io_core.c and robot.c separately with main.c and its board files.
 */
#include "../compact-q/cq_wire.c"
#include "pic_counters.c"
#include "pic_uart.c"
#include "pic_pins.c"
#include "pic_timer.c"
#include "pic_encoder.c"
#include "pic_wire.c"
#include "robot.c"
#include "io_core.c"
#include "pic_main.c"
