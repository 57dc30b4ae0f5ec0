/*
 * io_core.h - io-server's request dispatch, in portable C shared by the
 * ATmega328P build (main.c, with the protocol library) and the PIC16F877
 * build (main_pic16f877.c, with compact-q's lean wire path).
 *
 * The MCU's main loop decodes a request into io_req and calls io_answer,
 * which acts on it and replies through io_send (the MCU's: it encodes io_rep
 * as a frame and sends it).  io_reports_poll sends the reports the host
 * turned on, every sampling interval.  Error counters (counters.h) are read
 * with RewardStatsRead: the protocol has no counter message yet, and
 * io-server has no learner, so RewardStatsRead { first_minute = i } gets
 * RewardStats { first_minute = i, total_minutes = COUNTER_COUNT,
 * sums = counters i.. (u16 bits as i16) }.
 */
#ifndef IO_CORE_H
#define IO_CORE_H

#include <stdint.h>

#include "tether_msg.h"

/** The request being answered (filled by the MCU's decoder). */
extern tether_req_t io_req;
/** The reply being built (sent by io_send). */
extern tether_rep_t io_rep;

/** Sets io_core's state to its start: no reports, the default interval.
 *  Call once before the first request: sdcc's pic14 start-up clears no
 *  RAM (only variables with an initial value get one). */
void io_core_init(void);

/** Encodes io_rep as a frame and sends it: the MCU's own (main.c,
 *  main_pic16f877.c). */
void io_send(void);

/** Counts `code` (counters.h) and sends Error { code } with `seq`. */
void io_send_error(uint8_t seq, uint8_t code);

/** Sends Identity with `seq` (0 for the one after reset). */
void io_send_identity(uint8_t seq);

/** io_req holds a request that decoded: acts on it and sends the reply (or
 *  Error with the code its handling gave), counting either way. */
void io_answer(void);

/** Sends the analog / digital reports the host turned on, when the sampling
 *  interval has passed since the last ones. */
void io_reports_poll(void);

#endif /* IO_CORE_H */
