//! Stray writes: stores a firmware makes outside the data it owns, counted by the emulator as they happen.
//!
//! The stack paint ([`super::runtime`]) shows how deep the stack went, but not a store through a wild
//! pointer that lands in free RAM and leaves the stack alone; this watch does.
//!
//! - **ATmega328P** ([`crate::avr::Atmega328p::watch_stray_writes`]): a store to SRAM at or above a floor
//!   (the end of the globals, avr-libc's `__heap_start`) and below SP. Every legitimate store of a program
//!   that does not use the heap lands either in its globals (below the floor) or in the stack at or above
//!   SP: PUSH writes at SP itself, and avr-gcc's frames are allocated by moving SP down before they are
//!   written through Y. So anything between is a write to memory nobody owns. The core checks it at each
//!   store (one compare against a field that is `u16::MAX` while disarmed). Arm it after start-up: the
//!   start-up code's stack paint itself writes there.
//! - **PIC16F877** ([`crate::pic14::Pic16f877::watch_stray_writes`]): a store to a general-purpose
//!   register no section of the gplink map allocates ([`allocated_data`]). sdcc pic14 gives every global,
//!   every function's locals and parameters and its own scratch registers a static home in the map, so a
//!   write anywhere else in the banks is a write outside the program's data.
//!
//! The watch records how many stores strayed and the first and the last of them; it never changes what
//! the store does (the chip would have written the byte too).

use serde::Serialize;

use super::pic_report::parse_sections;

/// One store outside the program's data.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub struct StrayWrite {
    /// Data address written (AVR data space; PIC 9-bit file address as the core resolved it).
    pub addr: u16,
    /// Program counter of the storing instruction: AVR byte address; `None` on the PIC, whose bus does not
    /// see the PC.
    pub pc: Option<u32>,
    /// Cycle of the store.
    pub cycle: u64,
    /// AVR: the stack pointer at the store; `None` on the PIC.
    pub sp: Option<u16>,
}

/// What the watch saw.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize)]
pub struct StrayWrites {
    /// Stores outside the data since the watch was armed.
    pub count: u64,
    /// The first of them.
    pub first: Option<StrayWrite>,
    /// The last of them.
    pub last: Option<StrayWrite>,
}

impl StrayWrites {
    /// Records one stray store.
    #[cold]
    pub fn note(&mut self, write: StrayWrite) {
        self.count += 1;
        if self.first.is_none() {
            self.first = Some(write);
        }
        self.last = Some(write);
    }
}

/// The data addresses a gplink map allocates: `(start, bytes)` of every section it places in data memory
/// (`udata`, `idata`, the `sharebank`; the SFR sections sdcc emits for absolute registers too: they are
/// not general-purpose RAM and the watch ignores them).
pub fn allocated_data(map: &str) -> Vec<(u16, u16)> {
    parse_sections(map)
        .into_iter()
        .filter(|s| !s.program)
        .filter_map(|s| Some((u16::try_from(s.address).ok()?, u16::try_from(s.size).ok()?)))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_first_and_last_are_kept() {
        let mut s = StrayWrites::default();
        for addr in [0x300, 0x301, 0x302] {
            s.note(StrayWrite {
                addr,
                pc: Some(2),
                cycle: u64::from(addr),
                sp: None,
            });
        }
        assert_eq!(s.count, 3);
        assert_eq!(s.first.map(|w| w.addr), Some(0x300));
        assert_eq!(s.last.map(|w| w.addr), Some(0x302));
    }

    #[test]
    fn an_avr_store_below_sp_is_stray_and_a_push_is_not() {
        use crate::avr::Atmega328p;
        // ldi r16, 0x55; sts 0x0400, r16; push r16; rjmp .-2
        let program = [0x05, 0xE5, 0x00, 0x93, 0x00, 0x04, 0x0F, 0x93, 0xFF, 0xCF];
        let mut avr = Atmega328p::new();
        avr.load_flash(&program).unwrap();
        avr.watch_stray_writes(0x300);
        avr.run_until(20).unwrap();
        let s = avr.stray_writes();
        assert_eq!(s.count, 1, "{s:?}");
        let w = s.first.unwrap();
        assert_eq!((w.addr, w.pc, w.sp), (0x400, Some(2), Some(0x8FF)));
        // Disarmed (the floor above any SP), nothing counts.
        let mut avr = Atmega328p::new();
        avr.load_flash(&program).unwrap();
        avr.run_until(20).unwrap();
        assert_eq!(avr.stray_writes().count, 0);
    }

    #[test]
    fn a_pic_store_to_an_unallocated_register_is_stray() {
        use crate::pic14::Pic16f877;
        // movlw 0x55; movwf 0x30; goto 2
        let program = [0x3055, 0x00B0, 0x2802];
        let run = |allocated: &[(u16, u16)]| {
            let mut pic = Pic16f877::new();
            pic.load_flash(&program).unwrap();
            pic.watch_stray_writes(allocated);
            pic.run_until(10).unwrap();
            pic.stray_writes()
        };
        let s = run(&[(0x20, 0x10)]);
        assert_eq!((s.count, s.first.map(|w| w.addr)), (1, Some(0x30)));
        assert_eq!(run(&[(0x30, 1)]).count, 0);
    }

    #[test]
    fn data_sections_of_a_map() {
        let map = "gplink-1.4.0\n                                 Section Info\n\
            Section       Type    Address   Location Size(Bytes)\n\
            ---------  ---------  ---------  ---------  ---------\n\
            STARTUP       code   0x000000    program   0x000008\n\
            UD_t_0      udata   0x000020       data   0x00002d\n\
            sharebank      udata_shr   0x000070       data   0x000010\n\
            IDD_t_0      idata   0x0000a0       data   0x000005\n\
            \n                              Program Memory Usage\n";
        assert_eq!(
            allocated_data(map),
            vec![(0x20, 0x2d), (0x70, 0x10), (0xa0, 5)]
        );
    }
}
