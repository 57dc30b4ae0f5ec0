; fq_scratch_io.inc - fq_float.asm's scratch in the whole float-q (included with -D FQ_SCRATCH).
; ---- the scratch of the whole float-q (gpasm -D FQ_SCRATCH=_fq_io) -----------------------------
; fq_pic16f877.c's frame buffer holds it: the buffer is free while a learning step runs, and these
; routines run only in a step or while a request is answered before its reply is begun (see there).
; The 20 bytes below at its start, fq_exp's x and r after them; fq_exp's n as a float and its
; polynomial (one 4 bytes: n as a float is dead once p is made), n, and the byte kept while b is
; loaded, in the shared bank's STK12..STK07 (addresses rising), which sdcc's code leaves unused: no
; call of the program passes more than 7 bytes of arguments.
        extern  FQ_SCRATCH, STK07, STK08, STK09, STK10, STK11, STK12
#define A3 (FQ_SCRATCH + 0)
#define AE (FQ_SCRATCH + 1)
#define AM2 (FQ_SCRATCH + 2)
#define AM1 (FQ_SCRATCH + 3)
#define AM0 (FQ_SCRATCH + 4)
#define AX (FQ_SCRATCH + 5)
#define B3 (FQ_SCRATCH + 6)
#define BE (FQ_SCRATCH + 7)
#define BM2 (FQ_SCRATCH + 8)
#define BM1 (FQ_SCRATCH + 9)
#define BM0 (FQ_SCRATCH + 10)
#define BX (FQ_SCRATCH + 11)
#define SGN (FQ_SCRATCH + 12)
#define EL (FQ_SCRATCH + 13)
#define EH (FQ_SCRATCH + 14)
#define CNT (FQ_SCRATCH + 15)
#define Q0 (FQ_SCRATCH + 16)
#define Q1 (FQ_SCRATCH + 17)
#define Q2 (FQ_SCRATCH + 18)
#define Q3 (FQ_SCRATCH + 19)
#define XX (FQ_SCRATCH + 20)
#define XR (FQ_SCRATCH + 24)
#define XT STK12
#define XP STK12
#define XN STK08
#define XW STK07
