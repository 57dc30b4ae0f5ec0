/*
 * fq_pic16f877.c - float-q for the PIC16F877 as one translation unit (as
 * compact-q's cq_pic16f877.c: sdcc's pic14 port shares function temporaries
 * only within a module).
 *
 * The learner is this folder's; the wire path, the board layer and the main
 * loop are compact-q's own sources, compiled from ../compact-q unchanged:
 * CQ_LEARNER_HEADER makes cq_main.c include fq_learn.h (learner interface,
 * EEPROM layout, name) in place of cq_learn.h and cq_eeprom.h.  The float
 * helpers and fq_exp are fq_float.asm's, linked beside this module (before
 * libsdcc, whose float helpers they replace).  Its code fits the chip, its
 * data does not (README.md, "What it needs").
 */
#define CQ_LEARNER_HEADER "fq_learn.h"

#include "fq_learn.c"
#include "fq_exp.h"
#include "../compact-q/cq_wire.c"
#include "../compact-q/hal_pic16f877.c"
#include "../compact-q/cq_main.c"
