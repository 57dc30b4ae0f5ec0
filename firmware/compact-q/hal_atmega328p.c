/* hal_atmega328p.c - compact-q's board layer on the ATmega328P at 16 MHz
 * (avr-gcc, avr-libc).  Pin map: pins_atmega328p.h. */
#include "hal.h"

#include <avr/eeprom.h>
#include <avr/interrupt.h>
#include <avr/io.h>
#include <avr/sleep.h>

/* 115200 baud with U2X0: 16 MHz / (8 * (16 + 1)) = 117647 (+2.1 %), as io-server. */
#define UBRR_115200 16u
/* Timer1 CTC at 16 MHz / 8 = 2 MHz: 20000 counts = 10 ms. */
#define TICK_COUNTS 20000u
#define COUNTS_PER_US 2u
#define TICK_US 10000ul
/* ADC: AVCC reference, left adjusted (ADCH = top 8 bits), clock 16 MHz / 128 = 125 kHz. */
#define ADMUX_AVCC_LEFT ((1u << REFS0) | (1u << ADLAR))
#define ADC_PRESCALE_128 ((1u << ADPS2) | (1u << ADPS1) | (1u << ADPS0))
#define ADC_CHANNEL_MASK 0x07u

volatile uint8_t hal_ring[HAL_RING];
volatile uint8_t hal_ring_head;
volatile uint8_t hal_ring_tail;
volatile uint8_t hal_rx_lost;
volatile uint8_t hal_ticks;
static volatile uint32_t tick_us;

ISR(USART_RX_vect)
{
    uint8_t status = UCSR0A;
    uint8_t b = UDR0;
    uint8_t next = (uint8_t)((hal_ring_head + 1u) & HAL_RING_MASK);
    if (status & (1u << DOR0)) {
        hal_rx_lost++;
    }
    if (next == hal_ring_tail) {
        hal_rx_lost++;
        return;
    }
    hal_ring[hal_ring_head] = b;
    hal_ring_head = next;
}

ISR(TIMER1_COMPA_vect)
{
    hal_ticks++;
    tick_us += TICK_US;
}

void hal_init(void)
{
    PORTB = 0u;
    DDRB = CQ_MOTOR_MASK | CQ_STEP_MARKER;
    UBRR0H = 0u;
    UBRR0L = UBRR_115200;
    UCSR0A = (uint8_t)(1u << U2X0);
    UCSR0C = (uint8_t)((1u << UCSZ01) | (1u << UCSZ00));
    UCSR0B = (uint8_t)((1u << RXCIE0) | (1u << RXEN0) | (1u << TXEN0));
    ADMUX = ADMUX_AVCC_LEFT;
    ADCSRA = (uint8_t)((1u << ADEN) | ADC_PRESCALE_128);
    OCR1A = TICK_COUNTS - 1u;
    TCCR1A = 0u;
    TCCR1B = (uint8_t)((1u << WGM12) | (1u << CS11));
    TIMSK1 = (uint8_t)(1u << OCIE1A);
    /* First values here, not from the C start-up: sdcc's pic14 start-up clears no RAM (it only copies
     * initialised variables), and the chip's RAM is undefined at power-on. Before interrupts go on,
     * after the timer starts (its phase from reset stays what it was before these lines). */
    hal_ring_head = 0u;
    hal_ring_tail = 0u;
    hal_rx_lost = 0u;
    hal_ticks = 0u;
    tick_us = 0u;
    sei();
}

void hal_tx(uint8_t b)
{
    while ((UCSR0A & (1u << UDRE0)) == 0u) {
    }
    UDR0 = b;
}

uint8_t hal_adc8(uint8_t ch)
{
    ADMUX = (uint8_t)(ADMUX_AVCC_LEFT | (ch & ADC_CHANNEL_MASK));
    ADCSRA |= (uint8_t)(1u << ADSC);
    while (ADCSRA & (1u << ADSC)) {
    }
    return ADCH;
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
    PINB = CQ_STEP_MARKER; /* writing 1 to PINx toggles the pin */
}

void hal_idle(void)
{
    cli();
    if (hal_ring_head == hal_ring_tail) {
        /* sei takes effect after the next instruction, so no interrupt slips in between the check
         * and the sleep (datasheet 7.1, and avr-libc's sleep.h example). */
        set_sleep_mode(SLEEP_MODE_IDLE);
        sleep_enable();
        sei();
        sleep_cpu();
        sleep_disable();
    }
    sei();
}

uint8_t hal_ee_busy(void)
{
    return (uint8_t)(EECR & (1u << EEPE));
}

uint8_t hal_ee_read(uint8_t addr)
{
    return eeprom_read_byte((const uint8_t *)(uintptr_t)addr);
}

void hal_ee_write(uint8_t addr, uint8_t v)
{
    eeprom_update_byte((uint8_t *)(uintptr_t)addr, v);
}

uint32_t hal_time_us(void)
{
    uint32_t t;
    uint16_t c;
    uint8_t sreg = SREG;
    cli();
    t = tick_us;
    c = TCNT1;
    if (TIFR1 & (1u << OCF1A)) {
        /* The compare came after interrupts went off: count its tick. */
        t += TICK_US;
        c = TCNT1;
    }
    SREG = sreg;
    return t + c / COUNTS_PER_US;
}
