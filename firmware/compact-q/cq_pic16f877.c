/*
 * cq_pic16f877.c - the PIC16F877 build as one translation unit.
 *
 * sdcc's pic14 port gives function temporaries (r0x...) a static home and shares them only between
 * the functions of one module, whose call tree it sees (the interrupt's are kept apart). Compiled as
 * four modules, compact-q's temporaries took 146 of the chip's 368 bytes; as this one, 50. The
 * ATmega328P build compiles the same files separately (avr-gcc keeps locals in registers and on the
 * stack).
 */
#include "cq_learn.c"
#include "cq_wire.c"
#include "hal_pic16f877.c"
#include "cq_main.c"
