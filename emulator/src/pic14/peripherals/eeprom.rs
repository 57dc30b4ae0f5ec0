//! The 256-byte data EEPROM (datasheet section 4): EEADR / EEDATA / EECON1 / EECON2.
//!
//! A read (EECON1.RD with EEPGD clear) puts the byte in EEDATA at once ("the data is available in the
//! very next instruction cycle"). A write needs the unlock sequence, 0x55 then 0xAA written to EECON2,
//! immediately followed by setting WR with WREN set (Example 4-2); anything else in between cancels it.
//! The write takes TWRITE (parameter D122: 4 ms typical), then WR clears and EEIF is set.
//!
//! Program-memory reads (4.5): with EEPGD set, RD reads the 14-bit word at EEADRH:EEADR into
//! EEDATH:EEDATA; "the microcontroller will use the next two instruction cycles to read the data. This
//! causes these two instructions immediately following the BSF EECON1,RD instruction to be ignored". The
//! word lives in the core, so the module only records the request ([`Eeprom::take_program_read`]) and
//! the board performs it (and skips the two instructions) before the next instruction runs.
//! Program-memory writes (EEPGD with WR) are refused (WRERR stays clear).

/// EEPROM size in bytes.
pub const EEPROM_SIZE: usize = 256;
/// Write time, microseconds (D122, typical).
pub const WRITE_TIME_US: u64 = 4_000;
/// The first unlock byte.
pub const UNLOCK_1: u8 = 0x55;
/// The second unlock byte.
pub const UNLOCK_2: u8 = 0xAA;

/// EECON1 bits (register 4-1).
pub mod eecon1 {
    /// Read control.
    pub const RD: u8 = 1 << 0;
    /// Write control.
    pub const WR: u8 = 1 << 1;
    /// Write enable.
    pub const WREN: u8 = 1 << 2;
    /// Write error (a reset interrupted a write).
    pub const WRERR: u8 = 1 << 3;
    /// Program / data memory select.
    pub const EEPGD: u8 = 1 << 7;
    /// Bits that exist (4..6 read as 0).
    pub const IMPLEMENTED: u8 = RD | WR | WREN | WRERR | EEPGD;
}

/// Where the unlock sequence stands.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Unlock {
    Locked,
    Got55,
    Unlocked,
}

/// The data EEPROM and its registers.
#[derive(Debug, Clone)]
pub struct Eeprom {
    /// Contents; erased cells read 0xFF.
    pub data: Box<[u8; EEPROM_SIZE]>,
    /// EEADR.
    pub eeadr: u8,
    /// EEDATA.
    pub eedata: u8,
    /// EEADRH (program-memory address high byte, 5 bits).
    pub eeadrh: u8,
    /// EEDATH (program-memory data high byte, 6 bits).
    pub eedath: u8,
    /// EECON1 without RD (which always reads 0 after the read).
    pub eecon1: u8,
    unlock: Unlock,
    /// A write in progress: (address, byte).
    pending: Option<(u8, u8)>,
    /// A program-memory read asked for: the 13-bit word address.
    program_read: Option<u16>,
    /// Writes completed.
    pub writes: u64,
    /// WR set without a valid unlock sequence (or without WREN): ignored, as on the chip.
    pub refused_writes: u64,
}

impl Default for Eeprom {
    fn default() -> Self {
        Self {
            data: Box::new([0xFF; EEPROM_SIZE]),
            eeadr: 0,
            eedata: 0,
            eeadrh: 0,
            eedath: 0,
            eecon1: 0,
            unlock: Unlock::Locked,
            pending: None,
            program_read: None,
            writes: 0,
            refused_writes: 0,
        }
    }
}

impl Eeprom {
    /// Register reset (contents kept).
    pub fn reset(&mut self) {
        self.eecon1 = 0;
        self.unlock = Unlock::Locked;
        self.pending = None;
        self.program_read = None;
    }

    /// The program-memory read RD with EEPGD asked for, if any (taken once): EEADRH:EEADR.
    pub fn take_program_read(&mut self) -> Option<u16> {
        self.program_read.take()
    }

    /// Whether a program-memory read waits for the board.
    pub fn program_read_pending(&self) -> bool {
        self.program_read.is_some()
    }

    /// The board read `word` for the pending program-memory read: EEDATH gets its upper 6 bits.
    pub fn program_word_read(&mut self, word: u16) {
        [self.eedata, self.eedath] = (word & 0x3FFF).to_le_bytes();
    }

    /// EECON2 written: advances the unlock sequence.
    pub fn write_eecon2(&mut self, value: u8) {
        self.unlock = match (self.unlock, value) {
            (Unlock::Locked, UNLOCK_1) => Unlock::Got55,
            (Unlock::Got55, UNLOCK_2) => Unlock::Unlocked,
            (_, UNLOCK_1) => Unlock::Got55,
            _ => Unlock::Locked,
        };
    }

    /// Any other register write breaks the sequence (it must be "immediately followed" by WR).
    pub fn other_write(&mut self) {
        if self.unlock == Unlock::Unlocked {
            self.unlock = Unlock::Locked;
        }
    }

    /// EECON1 written. Returns true if a write started (the board arms the write-done event).
    pub fn write_eecon1(&mut self, value: u8) -> bool {
        let unlocked = self.unlock == Unlock::Unlocked;
        self.unlock = Unlock::Locked;
        // WR and RD can only be set by software, not cleared; WRERR and WREN are plain bits.
        let keep = self.eecon1 & eecon1::WR;
        self.eecon1 = (value & (eecon1::WREN | eecon1::WRERR | eecon1::EEPGD)) | keep;
        if value & eecon1::RD != 0 {
            if value & eecon1::EEPGD == 0 {
                self.eedata = self.data[usize::from(self.eeadr)];
            } else {
                self.program_read = Some((u16::from(self.eeadrh) << 8) | u16::from(self.eeadr));
            }
        }
        if value & eecon1::WR != 0 && keep == 0 {
            if unlocked && value & eecon1::WREN != 0 && value & eecon1::EEPGD == 0 {
                self.eecon1 |= eecon1::WR;
                self.pending = Some((self.eeadr, self.eedata));
                return true;
            }
            self.refused_writes += 1;
        }
        false
    }

    /// The write finished: the byte lands, WR clears. The board sets EEIF.
    pub fn finish_write(&mut self) {
        if let Some((addr, byte)) = self.pending.take() {
            self.data[usize::from(addr)] = byte;
            self.writes += 1;
        }
        self.eecon1 &= !eecon1::WR;
    }
}
