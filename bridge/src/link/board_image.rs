//! Putting a firmware image on a new emulated board of either MCU, refusing images built for the
//! other one.

use super::LinkError;
use std::path::Path;
use tether_emulator::avr::Atmega328p;
use tether_emulator::board::{Board, McuKind};
use tether_emulator::image::pic14::parse_hex;
use tether_emulator::image::{Image, MemoryLimits};
use tether_emulator::pic14::Pic16f877;

/// ELF's `e_machine` for Atmel AVR.
const EM_AVR: u16 = 83;
/// Offset of `e_machine` in an ELF header.
const E_MACHINE_OFFSET: usize = 18;
/// `EI_DATA` (byte 5) value of a little-endian ELF.
const ELFDATA2LSB: u8 = 1;
/// The widest PIC16F877 program word: 14 bits.
const PIC_WORD_MASK: u16 = 0x3FFF;
/// avr-gcc's reset vector is a `jmp` (0x940C, 0x940D with address bits) on the ATmega328P, or an `rjmp`
/// (0xCxxx) on smaller parts and hand-written vectors.
fn is_avr_reset_jump(word: u16) -> bool {
    word & 0xFE0E == 0x940C || word & 0xF000 == 0xC000
}
/// The largest PIC HEX file read: an 8K-word image with its EEPROM is about 40 KB of text.
const MAX_PIC_HEX_BYTES: u64 = 1 << 20;

/// A new board of `mcu` (16 MHz ATmega328P, 4 MHz PIC16F877) with `path` loaded and just reset: an
/// ELF or Intel HEX from avr-gcc for the AVR, Intel HEX from gplink (sdcc, gpasm) for the PIC. The
/// image's EEPROM contents, and the PIC's configuration word, are loaded with it.
pub fn load_board(mcu: McuKind, path: &Path) -> Result<Box<dyn Board>, LinkError> {
    match mcu {
        McuKind::Pic16f877 => Ok(Box::new(load_pic(path)?)),
        _ => Ok(Box::new(load_avr(path)?)),
    }
}

/// A 16 MHz ATmega328P with `path` (ELF or HEX) loaded.
pub fn load_avr(path: &Path) -> Result<Atmega328p, LinkError> {
    check_elf_machine(path)?;
    check_not_pic_hex(path)?;
    let loaded = Image::load(path, MemoryLimits::ATMEGA328P).map_err(|e| LinkError::Setup {
        path: path.to_path_buf(),
        reason: e.to_string(),
    })?;
    let mut board = Atmega328p::new();
    board.load_flash(&loaded.flash)?;
    if let Some(eeprom) = &loaded.eeprom {
        board.load_eeprom(eeprom)?;
    }
    Ok(board)
}

/// A 4 MHz PIC16F877 with the Intel HEX `path` loaded (program memory, configuration word, EEPROM).
pub fn load_pic(path: &Path) -> Result<Pic16f877, LinkError> {
    let setup = |reason: String| LinkError::Setup {
        path: path.to_path_buf(),
        reason,
    };
    let size = std::fs::metadata(path)
        .map_err(|e| setup(e.to_string()))?
        .len();
    if size > MAX_PIC_HEX_BYTES {
        return Err(setup(format!(
            "{size} bytes is too large for a PIC16F877 HEX file"
        )));
    }
    let bytes = std::fs::read(path).map_err(|e| setup(e.to_string()))?;
    if bytes.starts_with(b"\x7fELF") {
        return Err(LinkError::NotPicHex {
            path: path.to_path_buf(),
        });
    }
    let image = parse_hex(&bytes).map_err(|e| setup(e.to_string()))?;
    if let Some((at, &word)) = image.words.iter().enumerate().find(|(_, w)| **w > PIC_WORD_MASK) {
        return Err(LinkError::HexForOtherMcu {
            path: path.to_path_buf(),
            wanted: "PIC16F877",
            built_for: "ATmega328P",
            hint: "atmega328p",
            why: format!("program word {at:#06x} is {word:#06x}, wider than the PIC's 14 bits"),
        });
    }
    let mut board = Pic16f877::new();
    board.load_flash(&image.words)?;
    if let Some(config) = image.config {
        board.set_config(config);
    }
    if let Some(eeprom) = &image.eeprom {
        board.load_eeprom(eeprom)?;
    }
    Ok(board)
}

/// The MCU an image was built for, from its contents: an ELF (avr-gcc) or an Intel HEX with avr-gcc's
/// reset jump is the ATmega328P's, an Intel HEX that sets the PIC configuration word and starts with
/// anything else is the PIC16F877's (what [`load_board`] checks). A file that cannot be read or parsed
/// is taken as the ATmega328P's, whose loader then says what is wrong with it.
pub fn image_mcu(path: &Path) -> McuKind {
    if check_not_pic_hex(path).is_err() {
        McuKind::Pic16f877
    } else {
        McuKind::Atmega328p
    }
}

/// Refuses an image built for the other MCU than `mcu` (the check [`load_board`] makes), for tools
/// that read an image without loading a board.
pub fn check_image_for(mcu: McuKind, path: &Path) -> Result<(), LinkError> {
    match mcu {
        McuKind::Pic16f877 => load_pic(path).map(|_| ()),
        _ => {
            check_elf_machine(path)?;
            check_not_pic_hex(path)
        }
    }
}

/// Refuses an Intel HEX from gplink: one that parses as a PIC image with a configuration word and whose
/// first word is not the jump avr-gcc puts at the reset vector.
fn check_not_pic_hex(path: &Path) -> Result<(), LinkError> {
    let Ok(bytes) = std::fs::read(path) else {
        return Ok(());
    }; // Image::load reports a missing file
    let Ok(image) = parse_hex(&bytes) else {
        return Ok(()); // not a HEX, or too big for a PIC: Image::load decides
    };
    let first = image.words.first().copied();
    match (image.config, first) {
        (Some(config), Some(first)) if !is_avr_reset_jump(first) => Err(LinkError::HexForOtherMcu {
            path: path.to_path_buf(),
            wanted: "ATmega328P",
            built_for: "PIC16F877",
            hint: "pic16f877",
            why: format!(
                "it sets the PIC configuration word (0x2007 = {config:#06x}) and starts with {first:#06x}, \
                 not avr-gcc's reset jump"
            ),
        }),
        _ => Ok(()),
    }
}

/// Refuses an ELF built for another machine (an x86 or ARM build of the firmware, say). HEX files carry
/// no machine: [`check_not_pic_hex`] looks at their contents instead.
fn check_elf_machine(path: &Path) -> Result<(), LinkError> {
    let Ok(bytes) = std::fs::read(path) else {
        return Ok(());
    }; // Image::load reports a missing file
    if bytes.get(..4) != Some(b"\x7fELF".as_slice()) {
        return Ok(());
    }
    let Some(&[a, b]) = bytes.get(E_MACHINE_OFFSET..E_MACHINE_OFFSET + 2) else {
        return Ok(());
    };
    let machine = if bytes.get(5) == Some(&ELFDATA2LSB) {
        u16::from_le_bytes([a, b])
    } else {
        u16::from_be_bytes([a, b])
    };
    if machine == EM_AVR {
        Ok(())
    } else {
        Err(LinkError::WrongMcu {
            path: path.to_path_buf(),
            machine,
        })
    }
}
