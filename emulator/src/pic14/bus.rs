//! The narrow interface between the midrange core and the rest of the PIC16F877.
//!
//! The core owns what its instructions touch directly: W, STATUS, FSR, PCLATH, the PC (so PCL), the
//! 8-level stack, program memory and the cycle counter, and it resolves banking: every file access is
//! turned into a 9-bit data address (STATUS.RP1:RP0 with the 7-bit `f`, or STATUS.IRP with FSR through
//! INDF). Every other address, INTCON included (peripherals set its flags), goes through a [`Bus`], so
//! the core knows nothing of peripherals. The board applies the mirroring of the register file map
//! (datasheet Figure 2-3): 0x70..0x7F in every bank, INTCON in every bank, TMR0 / PORTB and OPTION_REG /
//! TRISB in banks 0 / 2 and 1 / 3.
//!
//! No address is out of range: 9 bits cover the four banks, and unimplemented locations read as 0 and
//! ignore writes, as the datasheet says they do.

/// What the core sees of the chip around it.
///
/// `cycle` is the core's cycle counter at the instruction cycle the access happens in, so peripherals
/// that count time (timers, USART, ADC) can bring themselves up to date lazily instead of being ticked
/// every instruction.
pub trait Bus {
    /// Read the register at 9-bit data address `addr` (never INDF, PCL, STATUS, FSR or PCLATH).
    fn read(&mut self, addr: u16, cycle: u64) -> u8;

    /// Write the register at 9-bit data address `addr` (never INDF, PCL, STATUS, FSR or PCLATH).
    fn write(&mut self, addr: u16, value: u8, cycle: u64);

    /// INTCON.GIE is set and some interrupt source is both flagged and enabled (T0IE/T0IF, INTE/INTF,
    /// RBIE/RBIF, or PEIE with a PIR1/PIE1 or PIR2/PIE2 pair). Asked before every instruction, so a board
    /// keeps it in a plain field.
    fn interrupt_pending(&self) -> bool;

    /// The cycle from which the request [`Bus::interrupt_pending`] reports has stood (the cycle of the
    /// event that raised the flag, or of the write that enabled it). The core takes the interrupt at
    /// the first instruction boundary after that cycle, so the instruction that starts in it still
    /// runs, and the handler's first instruction starts 2 cycles after it at the earliest (what gpsim
    /// does, and the datasheet's "latency is the same for one or two cycle instructions").
    fn interrupt_since(&self) -> u64;

    /// Some interrupt source is flagged and enabled, whatever GIE says: what wakes the core from SLEEP
    /// (datasheet 12.13.1: "Wake-up is regardless of the state of the GIE bit").
    fn wake_pending(&self) -> bool;

    /// The core has taken an interrupt: the hardware clears GIE.
    fn interrupt_entered(&mut self, cycle: u64);

    /// RETFIE ran: the hardware sets GIE.
    fn retfie(&mut self, cycle: u64);

    /// SLEEP ran: the watchdog and (if assigned to it) its prescaler are cleared, the oscillator stops.
    fn sleep(&mut self, cycle: u64);

    /// CLRWDT ran: the watchdog and (if assigned to it) its prescaler are cleared.
    fn clear_watchdog(&mut self, cycle: u64);

    /// Whether reading the register at 9-bit address `addr` has no side effect and gives the same value
    /// at every cycle until the next [`Bus::deadline`] (RAM, interrupt flags, ports: they change only
    /// through instructions, events and calls from outside between runs). A wait loop on such a
    /// register can be skipped to the deadline with the cycle count unchanged. The default, false, is
    /// always safe.
    fn stable(&self, addr: u16) -> bool {
        let _ = addr;
        false
    }

    /// The cycle by which the core must hand control back so the board can service peripheral events.
    /// Read after every instruction, so a board keeps it in a plain field.
    fn deadline(&self) -> u64;

    /// The first cycle at which the core must look up from executing: [`Bus::deadline`], or the cycle
    /// after [`Bus::interrupt_since`] while [`Bus::interrupt_pending`] (the request is taken at the first
    /// instruction boundary after the cycle it stands from). Compared before every instruction, so a
    /// board keeps it in a plain field; the default derives it from the other three.
    #[inline(always)]
    fn due(&self) -> u64 {
        let deadline = self.deadline();
        if self.interrupt_pending() { deadline.min(self.interrupt_since().saturating_add(1)) } else { deadline }
    }
}

/// A flat 512-byte register file with INTCON-style interrupt lines set by tests, for the core's unit
/// tests. No mirroring: every 9-bit address is its own byte.
#[derive(Debug, Clone)]
pub struct FlatBus {
    /// The register file, indexed by 9-bit address.
    pub data: [u8; 512],
    /// What `interrupt_pending` returns while `gie` is set.
    pub irq: bool,
    /// What `interrupt_since` returns.
    pub irq_since: u64,
    /// The GIE bit as the core's interrupt entry and RETFIE left it.
    pub gie: bool,
    /// How many SLEEP instructions ran.
    pub sleeps: u32,
    /// How many CLRWDT instructions ran.
    pub watchdog_clears: u32,
    /// What `deadline` returns.
    pub deadline: u64,
}

impl Default for FlatBus {
    fn default() -> Self {
        Self { data: [0; 512], irq: false, irq_since: 0, gie: false, sleeps: 0, watchdog_clears: 0, deadline: u64::MAX }
    }
}

impl Bus for FlatBus {
    fn read(&mut self, addr: u16, _cycle: u64) -> u8 {
        self.data[usize::from(addr) & 0x1FF]
    }

    fn write(&mut self, addr: u16, value: u8, _cycle: u64) {
        self.data[usize::from(addr) & 0x1FF] = value;
    }

    fn interrupt_pending(&self) -> bool {
        self.gie && self.irq
    }

    fn interrupt_since(&self) -> u64 {
        self.irq_since
    }

    fn wake_pending(&self) -> bool {
        self.irq
    }

    fn interrupt_entered(&mut self, _cycle: u64) {
        self.gie = false;
    }

    fn retfie(&mut self, _cycle: u64) {
        self.gie = true;
    }

    fn sleep(&mut self, _cycle: u64) {
        self.sleeps += 1;
    }

    fn clear_watchdog(&mut self, _cycle: u64) {
        self.watchdog_clears += 1;
    }

    fn deadline(&self) -> u64 {
        self.deadline
    }
}
