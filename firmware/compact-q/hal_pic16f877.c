/* hal_pic16f877.c - compact-q's board layer on the PIC16F877 at 4 MHz (sdcc
 * pic14).  Pin map: pins_pic16f877.h.  One instruction cycle is 1 us. */
#include "hal.h"

#include "pic16f877.h"

/* XT oscillator, watchdog off, power-up timer and brown-out reset on, LVP off. */
__code uint16_t __at(CONFIG_WORD_ADDR) cfg = TETHER_PIC16F877_CONFIG_DEFAULT;

/* 4 MHz / (16 * (12 + 1)) = 19231 baud with BRGH = 1 (Table 10-4, +0.16 %). */
#define SPBRG_19200 12u
/* TMR1 at 1 MHz (1:1) and CCP1 compare with special event trigger (mode 1011):
 * the match resets TMR1, so a tick is CCPR1 + 1 counts... the datasheet's reset
 * comes on the match itself, which the emulator models as a period of CCPR1. */
#define TICK_COUNTS 10000u
#define CCP1_SPECIAL_EVENT 0x0Bu
/* ADCON1: PCFG 0010 (AN0..AN4 analog, VDD / VSS reference), ADFM 0 (left
 * justified: ADRESH holds the top 8 bits). */
#define ADCON1_AN0_TO_AN4 0x02u
/* ADCON0: Fosc / 8 (TAD 2 us at 4 MHz, above the 1.6 us minimum), ADON. */
#define ADCON0_FOSC8_ON 0x41u
#define ADCON0_CHS_SHIFT 3u
/* Acquisition wait before GO: about 20 us (datasheet 11.1, Example 11-1). */
#define ADC_ACQ_LOOPS 5u
/* TRISC: RC7 (RX) input, RC6 (TX) output, the rest outputs. */
#define TRISC_RX 0x80u
/* TRISA: RA0..RA5 inputs (analog). */
#define TRISA_ALL_IN 0x3Fu
/* EEPROM unlock (Example 4-2). */
#define EE_KEY1 0x55u
#define EE_KEY2 0xAAu

volatile uint8_t hal_ring[HAL_RING];
volatile uint8_t hal_ring_head;
volatile uint8_t hal_ring_tail;
volatile uint8_t hal_rx_lost;
volatile uint8_t hal_ticks;
/* Microseconds at the last tick; hal_time_us adds TMR1. */
static volatile uint32_t tick_us;

/* No calls in here: the interrupt costs one of the 8 stack levels, no more. */
void isr(void) __interrupt 0
{
    if (PIR1 & PIR1_RCIF_MASK) {
        uint8_t next;
        if (RCSTA & RCSTA_OERR_MASK) {
            /* An overrun stops reception until CREN is cleared (10.2.2). */
            RCSTA &= (uint8_t)~RCSTA_CREN_MASK;
            RCSTA |= RCSTA_CREN_MASK;
            hal_rx_lost++;
        }
        while (PIR1 & PIR1_RCIF_MASK) {
            uint8_t b = RCREG;
            next = HAL_RING_NEXT(hal_ring_head);
            if (next == hal_ring_tail) {
                hal_rx_lost++;
            } else {
                hal_ring[hal_ring_head] = b;
                hal_ring_head = next;
            }
        }
    }
    if (PIR1 & PIR1_CCP1IF_MASK) {
        PIR1 &= (uint8_t)~PIR1_CCP1IF_MASK;
        hal_ticks++;
        tick_us += (uint32_t)TICK_COUNTS;
    }
}

void hal_init(void)
{
    PORTB = 0u;
    TRISB = 0u;
    TRISA = TRISA_ALL_IN;
    TRISC = TRISC_RX;
    ADCON1 = ADCON1_AN0_TO_AN4;
    ADCON0 = ADCON0_FOSC8_ON;
    SPBRG = SPBRG_19200;
    TXSTA = TXSTA_TXEN_MASK | TXSTA_BRGH_MASK;
    RCSTA = RCSTA_SPEN_MASK | RCSTA_CREN_MASK;
    CCPR1L = (uint8_t)TICK_COUNTS;
    CCPR1H = (uint8_t)(TICK_COUNTS >> 8);
    CCP1CON = CCP1_SPECIAL_EVENT;
    TMR1L = 0u;
    TMR1H = 0u;
    T1CON = T1CON_TMR1ON_MASK;
    /* First values here, not from the C start-up: sdcc's pic14 start-up clears no RAM (it only copies
     * initialised variables), and the chip's RAM is undefined at power-on. Before interrupts go on,
     * after the timer starts (its phase from reset stays what it was before these lines). */
    hal_ring_head = 0u;
    hal_ring_tail = 0u;
    hal_rx_lost = 0u;
    hal_ticks = 0u;
    tick_us = 0u;
    PIE1 = PIE1_RCIE_MASK | PIE1_CCP1IE_MASK;
    INTCON = INTCON_PEIE_MASK | INTCON_GIE_MASK;
}

void hal_tx(uint8_t b)
{
    while (!(PIR1 & PIR1_TXIF_MASK)) {
    }
    TXREG = b;
}

uint8_t hal_adc8(uint8_t ch)
{
    uint8_t i;
    ADCON0 = (uint8_t)(ADCON0_FOSC8_ON | (uint8_t)(ch << ADCON0_CHS_SHIFT));
    for (i = 0; i < ADC_ACQ_LOOPS; i++) {
    }
    ADCON0 |= ADCON0_GO_DONE_MASK;
    while (ADCON0 & ADCON0_GO_DONE_MASK) {
    }
    return ADRESH;
}

void hal_motors(uint8_t action)
{
    uint8_t m;
    if (action == 0u) {
        m = CQ_LEFT_FWD | CQ_RIGHT_FWD;
    } else if (action == 1u) {
        m = CQ_LEFT_BACK | CQ_RIGHT_FWD;
    } else if (action == 2u) {
        m = CQ_LEFT_FWD | CQ_RIGHT_BACK;
    } else {
        m = 0u;
    }
    PORTB = (uint8_t)((PORTB & (uint8_t)~CQ_MOTOR_MASK) | m);
}

void hal_step_toggle(void)
{
    PORTB ^= CQ_STEP_MARKER;
}

void hal_idle(void)
{
}

uint8_t hal_ee_busy(void)
{
    return (uint8_t)(EECON1 & EECON1_WR_MASK);
}

uint8_t hal_ee_read(uint8_t addr)
{
    while (EECON1 & EECON1_WR_MASK) {
    }
    EEADR = addr;
    EECON1 = EECON1_RD_MASK;
    return EEDATA;
}

void hal_ee_write(uint8_t addr, uint8_t v)
{
    if (hal_ee_read(addr) == v) {
        return;
    }
    EEADR = addr;
    EEDATA = v;
    EECON1 = EECON1_WREN_MASK;
    INTCON &= (uint8_t)~INTCON_GIE_MASK;
    EECON2 = EE_KEY1;
    EECON2 = EE_KEY2;
    EECON1 |= EECON1_WR_MASK;
    INTCON |= INTCON_GIE_MASK;
    EECON1 &= (uint8_t)~EECON1_WREN_MASK;
}

uint32_t hal_time_us(void)
{
    uint32_t t;
    uint8_t lo;
    uint8_t hi;
    INTCON &= (uint8_t)~INTCON_GIE_MASK;
    t = tick_us;
    hi = TMR1H;
    lo = TMR1L;
    if (hi != TMR1H) {
        hi = TMR1H;
        lo = TMR1L;
    }
    if (PIR1 & PIR1_CCP1IF_MASK) {
        /* The tick came after GIE went off and TMR1 restarted: count it. */
        t += (uint32_t)TICK_COUNTS;
        hi = 0u;
        lo = 0u;
    }
    INTCON |= INTCON_GIE_MASK;
    return t + (uint32_t)(((uint16_t)hi << 8) | lo);
}
