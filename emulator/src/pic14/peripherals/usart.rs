//! The USART in asynchronous mode (datasheet section 10): 8N1 or 9-bit frames at the baud rate SPBRG
//! and TXSTA.BRGH give (Table 10-1: Fosc / (64 (X + 1)) with BRGH = 0, Fosc / (16 (X + 1)) with
//! BRGH = 1; in instruction cycles of 4 clocks, a bit is 16 (X + 1) or 4 (X + 1) cycles).
//!
//! Transmit: the baud rate generator is a free-running counter, restarted by a write of SPBRG ("Writing
//! a new value to the SPBRG register causes the BRG timer to be reset", 10.1), and "the actual
//! transmission will not occur until the TXREG register has been loaded with data and the baud rate
//! generator (BRG) has produced a shift clock" (10.2.1): a frame starts on the first BRG tick at or
//! after the byte reaches the shift register TSR. "Normally, when transmission is first started, the TSR
//! register is empty. At that point, transfer to the TXREG register will result in an immediate
//! transfer to TSR, resulting in an empty TXREG" (10.2.1): a byte written while the TSR is empty moves
//! in at once (TRMT falls, TXIF stays set); otherwise it waits in TXREG with TXIF clear. "The TSR
//! register is not loaded until the STOP bit has been transmitted from the previous load. As soon as the
//! STOP bit is transmitted, the TSR is loaded with new data from the TXREG register (if available)",
//! and TRMT "is set when the TSR register is empty" (10.2.1): the TSR holds a frame until its stop bit
//! ends; then the waiting byte moves in (TXIF rises, its start bit begins on that same shift clock, so
//! back-to-back frames leave no gap) or TRMT rises. TXIF is 0 until the transmitter is enabled (PIR1
//! resets to 0; "Enable the transmission by setting bit TXEN, which will also set bit TXIF", 10.2.1).
//! The byte is stamped with the cycle its stop bit ends. The TX pin (RC6, read through PORTC while SPEN
//! is set) follows the frame: high when idle, the start bit low, the data bits LSb first, the 9th bit
//! with TX9, the stop bit high, each [`Usart::bit_cycles`] long. Its edges are not queued as pin
//! changes (ten a byte, for nobody: a UART reader takes the bytes from the board's UART output, each
//! stamped with the cycle its stop bit ends, which is the cycle the line says the byte is complete).
//!
//! gpsim 0.31 differs (written down in `emulator/tests/pic_corpus/PROVENANCE.md`): it sets TRMT and
//! moves TXREG into the TSR when the stop bit begins, a bit time early, and starts its BRG at SPEN
//! rather than at the SPBRG write.
//!
//! Receive: bytes pushed from outside arrive back to back at the firmware's own baud while SPEN and
//! CREN are set, into the two-deep receive FIFO (RCIF while it is not empty). A byte that arrives with
//! the FIFO full sets OERR and is lost, and reception stops until CREN is cleared (10.2.2; the two bytes
//! in the FIFO stay readable). Bytes arrive at the firmware's baud; a byte pushed with
//! [`Usart::push_framing_error`] has its stop bit at 0: "the framing error bit FERR is set if a stop bit
//! is detected as clear. Bit FERR and the 9th receive bit are buffered the same way as the receive data.
//! Reading the RCREG will load bits RX9D and FERR with new values" (10.2.2), so FERR reads 1 while that
//! byte is the one RCREG gives next.

use std::collections::VecDeque;

/// Bytes kept in the input and output queues before new ones are dropped (and counted).
pub const QUEUE_CAPACITY: usize = 1 << 16;
/// Depth of the receive FIFO (RCREG and the byte behind it).
pub const RX_FIFO_DEPTH: usize = 2;

/// TXSTA bits (register 10-1).
pub mod txsta {
    /// 9th bit of transmit data.
    pub const TX9D: u8 = 1 << 0;
    /// TSR empty.
    pub const TRMT: u8 = 1 << 1;
    /// High baud rate select.
    pub const BRGH: u8 = 1 << 2;
    /// Synchronous mode (not modelled).
    pub const SYNC: u8 = 1 << 4;
    /// Transmit enable.
    pub const TXEN: u8 = 1 << 5;
    /// 9-bit transmission.
    pub const TX9: u8 = 1 << 6;
}

/// RCSTA bits (register 10-2).
pub mod rcsta {
    /// 9th bit of received data.
    pub const RX9D: u8 = 1 << 0;
    /// Overrun error.
    pub const OERR: u8 = 1 << 1;
    /// Framing error.
    pub const FERR: u8 = 1 << 2;
    /// Continuous receive enable.
    pub const CREN: u8 = 1 << 4;
    /// 9-bit reception.
    pub const RX9: u8 = 1 << 6;
    /// Serial port enable.
    pub const SPEN: u8 = 1 << 7;
}

/// The USART.
#[derive(Debug, Clone)]
pub struct Usart {
    /// TXSTA, TRMT included.
    pub txsta: u8,
    /// RCSTA, OERR and FERR included.
    pub rcsta: u8,
    /// SPBRG.
    pub spbrg: u8,
    /// TXREG holds a byte waiting for the TSR.
    txreg: Option<u8>,
    /// The frame in the TSR (the data bits, the 9th in bit 8) and the cycle it starts (its start bit's
    /// first BRG tick).
    tsr: Option<(u16, u64)>,
    /// The cycle the BRG last restarted (SPBRG written).
    brg_origin: u64,
    /// The cycle the line is free again (the end of the last frame's stop bit).
    line_free: u64,
    /// Received bytes with their framing error bit.
    rx_fifo: VecDeque<(u8, bool)>,
    /// Bytes from outside, each with whether its stop bit is bad.
    input: VecDeque<(u8, bool)>,
    output: VecDeque<(u64, u8)>,
    /// The cycle the next input byte finishes arriving, while one is on the line.
    rx_due: Option<u64>,
    /// Output bytes dropped because nobody drained them.
    pub output_dropped: u64,
    /// Input bytes refused because the queue was full.
    pub input_dropped: u64,
    /// Bytes lost to receive overrun.
    pub overruns: u64,
}

impl Default for Usart {
    fn default() -> Self {
        Self {
            txsta: txsta::TRMT,
            rcsta: 0,
            spbrg: 0,
            txreg: None,
            tsr: None,
            brg_origin: 0,
            line_free: 0,
            rx_fifo: VecDeque::new(),
            input: VecDeque::new(),
            output: VecDeque::new(),
            rx_due: None,
            output_dropped: 0,
            input_dropped: 0,
            overruns: 0,
        }
    }
}

impl Usart {
    /// Register reset: queued outside input and drained output are kept.
    pub fn reset(&mut self) {
        self.txsta = txsta::TRMT;
        self.rcsta = 0;
        self.spbrg = 0;
        self.txreg = None;
        self.tsr = None;
        self.rx_fifo.clear();
        self.rx_due = None;
    }

    /// Power-on: as [`Usart::reset`], and the cycle counter restarts from 0, so the times kept in cycles
    /// (the line free again, the BRG's origin) restart with it; a frame that was on the line is gone.
    pub fn power_on(&mut self) {
        self.reset();
        self.line_free = 0;
        self.brg_origin = 0;
    }

    /// RCSTA.FERR follows the byte at the head of the receive FIFO.
    fn sync_ferr(&mut self) {
        let ferr = self.rx_fifo.front().is_some_and(|&(_, bad)| bad);
        self.rcsta = if ferr { self.rcsta | rcsta::FERR } else { self.rcsta & !rcsta::FERR };
    }

    /// SPBRG written at `cycle`: the BRG restarts.
    pub fn write_spbrg(&mut self, value: u8, cycle: u64) {
        self.spbrg = value;
        self.brg_origin = cycle;
    }

    /// The first BRG tick at or after `cycle`.
    fn next_tick(&self, cycle: u64) -> u64 {
        let bit = self.bit_cycles();
        if cycle <= self.brg_origin {
            return self.brg_origin;
        }
        self.brg_origin + (cycle - self.brg_origin).div_ceil(bit) * bit
    }

    fn data_bits(&self) -> u64 {
        if self.txsta & txsta::TX9 != 0 { 9 } else { 8 }
    }

    /// Instruction cycles per bit.
    pub fn bit_cycles(&self) -> u64 {
        let n = u64::from(self.spbrg) + 1;
        if self.txsta & txsta::BRGH != 0 { 4 * n } else { 16 * n }
    }

    /// The baud rate at an instruction clock of `instruction_hz`.
    pub fn baud(&self, instruction_hz: u64) -> f64 {
        instruction_hz as f64 / self.bit_cycles() as f64
    }

    fn frame_cycles(&self, nine: bool) -> u64 {
        self.bit_cycles() * if nine { 11 } else { 10 }
    }

    fn tx_enabled(&self) -> bool {
        self.txsta & txsta::TXEN != 0 && self.rcsta & rcsta::SPEN != 0
    }

    /// TXIF: TXREG is empty and the transmitter enabled.
    pub fn txif(&self) -> bool {
        self.txreg.is_none() && self.tx_enabled()
    }

    /// RCIF: the receive FIFO holds a byte.
    pub fn rcif(&self) -> bool {
        !self.rx_fifo.is_empty()
    }

    /// TXSTA as read (TRMT: the TSR is empty; it changes only at a TXREG write and at a frame's end).
    pub fn read_txsta(&self) -> u8 {
        (self.txsta & !txsta::TRMT) | if self.tsr.is_none() { txsta::TRMT } else { 0 }
    }

    /// Whether the USART drives the TX pin (RC6): SPEN set.
    pub fn drives_tx_pin(&self) -> bool {
        self.rcsta & rcsta::SPEN != 0
    }

    /// Whether the TX pin's level can change before the next event (a frame is in the TSR).
    pub fn tx_pin_moving(&self) -> bool {
        self.tsr.is_some()
    }

    /// The TX pin's level at `cycle` while [`Usart::drives_tx_pin`]: high when idle and for the stop bit,
    /// low for the start bit, the data bits LSb first in between.
    pub fn tx_level(&self, cycle: u64) -> bool {
        let Some((frame, start)) = self.tsr else { return true };
        if cycle < start {
            return true;
        }
        let bit = (cycle - start) / self.bit_cycles();
        match bit {
            0 => false,
            b if b <= self.data_bits() => frame >> (b - 1) & 1 != 0,
            _ => true,
        }
    }

    /// TXREG written at `cycle`.
    pub fn write_txreg(&mut self, byte: u8, cycle: u64) {
        self.txreg = Some(byte);
        self.load_tsr(cycle);
    }

    fn load_tsr(&mut self, cycle: u64) {
        if self.tsr.is_none() && self.tx_enabled() {
            if let Some(b) = self.txreg.take() {
                let start = self.next_tick(cycle.max(self.line_free));
                let ninth = if self.txsta & (txsta::TX9 | txsta::TX9D) == txsta::TX9 | txsta::TX9D { 0x100 } else { 0 };
                self.tsr = Some((u16::from(b) | ninth, start));
            }
        }
    }

    /// When the TSR next empties (its frame's stop bit ends).
    pub fn tx_due(&self) -> Option<u64> {
        self.tsr.map(|(_, start)| start + (2 + self.data_bits()) * self.bit_cycles())
    }

    /// The frame's stop bit ended at `cycle`: the byte is out (stamped with that cycle), the TSR is
    /// empty, and TXREG moves in.
    pub fn tx_done(&mut self, cycle: u64) {
        if let Some((frame, _)) = self.tsr.take() {
            self.line_free = cycle;
            if self.output.len() == QUEUE_CAPACITY {
                self.output.pop_front();
                self.output_dropped += 1;
            }
            self.output.push_back((cycle, frame as u8));
        }
        self.load_tsr(cycle);
    }

    /// TXSTA written at `cycle` (TRMT is read-only).
    pub fn write_txsta(&mut self, value: u8, cycle: u64) {
        self.txsta = value & !txsta::TRMT;
        self.load_tsr(cycle);
    }

    /// RCSTA written at `cycle` (OERR, FERR and RX9D are read-only; clearing CREN clears OERR).
    pub fn write_rcsta(&mut self, value: u8, cycle: u64) {
        let ro = rcsta::OERR | rcsta::FERR | rcsta::RX9D;
        self.rcsta = (value & !ro) | (self.rcsta & ro);
        if value & rcsta::CREN == 0 {
            self.rcsta &= !rcsta::OERR;
        }
        if self.rcsta & rcsta::SPEN == 0 {
            self.tsr = None;
        }
        self.arm_rx(cycle);
        self.load_tsr(cycle);
    }

    /// RCREG read: the oldest received byte (0 when empty).
    pub fn read_rcreg(&mut self) -> u8 {
        let byte = self.rx_fifo.pop_front().map_or(0, |(b, _)| b);
        self.sync_ferr();
        byte
    }

    fn receiving(&self) -> bool {
        self.rcsta & (rcsta::SPEN | rcsta::CREN) == rcsta::SPEN | rcsta::CREN && self.rcsta & rcsta::OERR == 0
    }

    fn arm_rx(&mut self, cycle: u64) {
        if !self.receiving() || self.input.is_empty() {
            self.rx_due = None;
        } else if self.rx_due.is_none() {
            self.rx_due = Some(cycle + self.frame_cycles(false));
        }
    }

    /// When the next input byte finishes arriving.
    pub fn rx_due(&self) -> Option<u64> {
        self.rx_due
    }

    /// The byte on the line finished arriving at `cycle`.
    pub fn rx_done(&mut self, cycle: u64) {
        self.rx_due = None;
        if let Some(b) = self.input.pop_front() {
            if self.rx_fifo.len() >= RX_FIFO_DEPTH {
                self.rcsta |= rcsta::OERR;
                self.overruns += 1;
            } else {
                self.rx_fifo.push_back(b);
                self.sync_ferr();
            }
        }
        self.arm_rx(cycle);
    }

    /// Queue bytes from outside at `cycle`.
    pub fn push_input(&mut self, bytes: &[u8], cycle: u64) {
        for &b in bytes {
            self.queue_input(b, false);
        }
        self.arm_rx(cycle);
    }

    /// Queue one byte from outside at `cycle` whose stop bit is 0 (a framing error).
    pub fn push_framing_error(&mut self, byte: u8, cycle: u64) {
        self.queue_input(byte, true);
        self.arm_rx(cycle);
    }

    fn queue_input(&mut self, byte: u8, bad_stop: bool) {
        if self.input.len() == QUEUE_CAPACITY {
            self.input_dropped += 1;
        } else {
            self.input.push_back((byte, bad_stop));
        }
    }

    /// Input bytes not yet received.
    pub fn input_pending(&self) -> usize {
        self.input.len()
    }

    /// Drain the transmitted bytes.
    pub fn drain_output(&mut self) -> impl Iterator<Item = (u64, u8)> + '_ {
        self.output.drain(..)
    }
}
