/*
 * board.h - what io_core.c (the request dispatch both MCUs share) needs to
 * know of the chip it runs on: the Identity figures, the digital ports, the
 * shortest sampling interval.  One block per MCU; the pin numbering and the
 * pin functions themselves are in pins.h.
 */
#ifndef IO_BOARD_H
#define IO_BOARD_H

#include "tether_msg.h"

#define IO_VERSION_MAJOR 0u
#define IO_VERSION_MINOR 1u
#define IO_VERSION_PATCH 0u
/** Firmata's default sampling interval. */
#define IO_DEFAULT_INTERVAL_MS 19u

#if defined(__SDCC_pic14)
#define IO_MCU TETHER_MCU_PIC16F877
#define IO_F_CPU 4000000UL
/** 8192 words of 14 bits, as bytes (what compact-q reports too). */
#define IO_FLASH_BYTES 14336UL
#define IO_RAM_BYTES 368u
#define IO_EEPROM_BYTES 256u
/** Largest frame accepted, delimiter included (compact-q's wire path,
 *  cq_wire.h: 24 decoded bytes). */
#define IO_MAX_FRAME 26u
/** Digital ports A..E (pins 8 * port ..). */
#define IO_PORTS 5u
/** Shortest sampling interval accepted: 8 analog reports of 8 bytes each
 *  take 33 ms at 19200 baud; below that the reports outrun the wire. */
#define IO_MIN_INTERVAL_MS 40u
#else
#define IO_MCU TETHER_MCU_ATMEGA328P
#define IO_F_CPU 16000000UL
#define IO_FLASH_BYTES 32768UL
#define IO_RAM_BYTES 2048u
#define IO_EEPROM_BYTES 1024u
/** TETHER_FRAME_BUF: the protocol library's decoder. */
#define IO_MAX_FRAME TETHER_FRAME_BUF
/** Digital ports (pins 8 * port ..): D0-7, D8-13 + A0-1, A2-5. */
#define IO_PORTS 3u
/** Shortest sampling interval accepted: 8 analog reports take ~6.5 ms. */
#define IO_MIN_INTERVAL_MS 10u
#endif

#endif /* IO_BOARD_H */
