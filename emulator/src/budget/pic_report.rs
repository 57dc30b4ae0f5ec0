//! The static budget of a PIC16F877 image: program words from the Intel HEX, and RAM per bank from the
//! gplink map beside it (`prog.map` for `prog.hex`, written by `gplink -m`), which is what sdcc + gputils
//! give instead of an ELF file.
//!
//! Program memory counts the words the HEX file writes below the ID locations (the configuration word
//! and EEPROM records are not program). RAM counts the map's `udata` / `idata` sections placed in the
//! general-purpose banks: sdcc pic14 gives every global and, overlaid, every function's locals and
//! parameters a static home there, so this is all the data RAM the program needs; the return stack is
//! the chip's own 8-level hardware stack, not RAM (`tether budget --run` reports its peak).

use super::mcu::Mcu;
use super::static_report::{Usage, thousands};
use super::BudgetError;
use crate::image::pic14::{CONFIG_WORD, ID_WORD, parse_hex};
use crate::image::MAX_FILE_BYTES;
use serde::Serialize;
use std::path::Path;

/// One section of the gplink map.
#[derive(Debug, Clone, PartialEq, Eq, Serialize)]
pub struct MapSection {
    /// The section's name (`S_main__main`: function `main` of `main.c`; `UD_main_0`: its data).
    pub name: String,
    /// `code`, `romdata`, `udata` or `idata`.
    pub kind: String,
    /// Word address (program) or data-space address (data).
    pub address: u32,
    /// Words for program sections, bytes for data sections.
    pub size: u32,
    /// Whether it lives in program memory (else in data RAM).
    pub program: bool,
}

/// Use of one RAM bank.
#[derive(Debug, Clone, PartialEq, Eq, Serialize)]
pub struct BankUse {
    /// The bank's name.
    pub name: &'static str,
    /// Bytes used.
    pub used: u32,
    /// Bytes in it.
    pub size: u32,
}

/// The static budget of a PIC16F877 image.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PicReport {
    /// Program words written, of 8,192.
    pub program_words: Usage,
    /// General-purpose RAM used, of 368 bytes (unknown without a map).
    pub ram: Option<Usage>,
    /// Per bank (empty without a map).
    pub banks: Vec<BankUse>,
    /// EEPROM bytes the HEX file initialises, of 256 (None if it writes none).
    pub eeprom: Option<Usage>,
    /// The configuration word, if the file sets it.
    pub config_word: Option<u16>,
    /// The largest sections, largest first (program in words, data in bytes).
    pub largest: Vec<MapSection>,
    /// Why a figure is missing.
    pub note: Option<String>,
}

impl PicReport {
    /// Report `hex` (and the `.map` beside it, if there is one), keeping the `top` largest sections.
    pub fn from_file(hex: &Path, top: usize) -> Result<Self, BudgetError> {
        let read = |path: &Path| -> Result<Vec<u8>, BudgetError> {
            let io = |source| BudgetError::Io { path: path.display().to_string(), source };
            let size = std::fs::metadata(path).map_err(io)?.len();
            if size > MAX_FILE_BYTES {
                return Err(BudgetError::Image(crate::image::ImageError::FileTooLarge { size, max: MAX_FILE_BYTES }));
            }
            std::fs::read(path).map_err(io)
        };
        let hex_bytes = read(hex)?;
        let map_path = hex.with_extension("map");
        let map = if map_path.is_file() { Some(String::from_utf8_lossy(&read(&map_path)?).into_owned()) } else { None };
        Self::from_parts(&hex_bytes, map.as_deref(), top)
    }

    /// Report an image held in memory, with its map text if known.
    pub fn from_parts(hex: &[u8], map: Option<&str>, top: usize) -> Result<Self, BudgetError> {
        let memory = Mcu::Pic16f877.memory();
        let image = parse_hex(hex)?;
        let erased = 0x3FFF;
        // parse_hex fills gaps with the erased value; a word the file writes as 0x3FFF is rare (ADDLW 0xFF)
        // and is counted by the map's sections when there is one.
        let written = image.words.iter().filter(|w| **w != erased).count() as u32;
        let sections = map.map(parse_sections).unwrap_or_default();
        let code_words: u32 = sections
            .iter()
            .filter(|s| s.program && s.address < ID_WORD && s.address != CONFIG_WORD)
            .map(|s| s.size)
            .sum();
        let program_used = if map.is_some() { code_words.max(written) } else { written };
        let mut banks: Vec<BankUse> =
            memory.regions.iter().map(|r| BankUse { name: r.name, used: 0, size: u32::from(r.size) }).collect();
        for s in sections.iter().filter(|s| !s.program) {
            for (bank, region) in banks.iter_mut().zip(memory.regions.iter()) {
                let (start, end) = (u32::from(region.start), u32::from(region.start) + u32::from(region.size));
                // The part of the section inside this bank (a section never crosses one, but be exact).
                let lo = s.address.max(start);
                let hi = (s.address + s.size).min(end);
                if hi > lo {
                    bank.used += hi - lo;
                }
            }
        }
        let ram = map.map(|_| Usage { used: banks.iter().map(|b| b.used).sum(), total: memory.ram });
        let mut largest: Vec<MapSection> = sections
            .into_iter()
            .filter(|s| s.size > 0 && (s.program || banks_contain(memory.regions, s.address)))
            .filter(|s| s.address != CONFIG_WORD)
            .collect();
        largest.sort_by(|a, b| b.size.cmp(&a.size).then_with(|| a.name.cmp(&b.name)));
        largest.truncate(top);
        let eeprom = image.eeprom.as_ref().map(|e| Usage { used: e.len() as u32, total: memory.eeprom });
        let note = map.is_none().then(|| {
            "no gplink map beside the HEX file (link with `gplink -m`): RAM and the sections are unknown".to_owned()
        });
        Ok(Self {
            program_words: Usage { used: program_used, total: memory.flash },
            ram,
            banks: if map.is_some() { banks } else { Vec::new() },
            eeprom,
            config_word: image.config,
            largest,
            note,
        })
    }

    /// The summary lines, in the form MPLAB and the Arduino IDE users know.
    pub fn lines(&self) -> Vec<String> {
        let p = &self.program_words;
        let mut lines = vec![format!(
            "Program uses {} words ({}%) of program memory. Maximum is {} words.",
            thousands(p.used),
            p.arduino_percent(),
            thousands(p.total)
        )];
        if let Some(ram) = &self.ram {
            lines.push(format!(
                "Data uses {} bytes ({}%) of RAM, leaving {} bytes. Maximum is {} bytes (the return stack is \
                 the 8-level hardware stack, not RAM).",
                thousands(ram.used),
                ram.arduino_percent(),
                thousands(ram.left()),
                thousands(ram.total)
            ));
        }
        lines
    }
}

fn banks_contain(regions: &[super::mcu::RamRegion], address: u32) -> bool {
    regions.iter().any(|r| (u32::from(r.start)..u32::from(r.start) + u32::from(r.size)).contains(&address))
}

/// The rows of the map's "Section Info" table: `NAME TYPE 0xADDRESS LOCATION 0xSIZE`.
pub(super) fn parse_sections(map: &str) -> Vec<MapSection> {
    let mut out = Vec::new();
    let mut lines = map.lines().skip_while(|l| !l.contains("Section Info"));
    for line in lines.by_ref().skip(1) {
        if line.contains("Program Memory Usage") || line.contains("Symbols") {
            break;
        }
        let f: Vec<&str> = line.split_whitespace().collect();
        let [name, kind, address, location, size] = f.as_slice() else { continue };
        let hex = |s: &str| s.strip_prefix("0x").and_then(|h| u32::from_str_radix(h, 16).ok());
        let (Some(address), Some(bytes)) = (hex(address), hex(size)) else { continue };
        let program = *location == "program";
        if !program && *location != "data" {
            continue;
        }
        // Program sections: the address is a word address and the size is in bytes, two per word.
        let size = if program { bytes.div_ceil(2) } else { bytes };
        out.push(MapSection { name: (*name).to_owned(), kind: (*kind).to_owned(), address, size, program });
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    const MAP: &str = "gplink-1.4.0\n                                 Section Info\n\
        Section       Type    Address   Location Size(Bytes)\n\
        ---------  ---------  ---------  ---------  ---------\n\
        STARTUP       code   0x000000    program   0x000008\n\
        S_t__main       code   0x000004    program   0x000010\n\
        .config_2007_T.O       code   0x002007    program   0x000002\n\
        UD_abs_pic16f877_0005      udata   0x000005       data   0x000001\n\
        UD_t_0      udata   0x000020       data   0x00002d\n\
        sharebank      udata   0x000070       data   0x000010\n\
        UD_t_1      udata   0x0000a0       data   0x000005\n\
                              Program Memory Usage\n";

    #[test]
    fn words_and_banks_from_the_map() {
        // Four words at 0 (MOVLW 0x12, MOVWF 0x20, twice) and the config word.
        let hex = b":080000001230A0001230A00034\n:02400E00713F00\n:00000001FF\n";
        let r = PicReport::from_parts(hex, Some(MAP), 10).unwrap();
        assert_eq!(r.program_words.used, 12); // STARTUP 4 words + main 8 words, more than the 4 written
        assert_eq!(r.ram.unwrap().used, 45 + 16 + 5); // the SFR placeholder at 0x05 is not RAM
        assert_eq!(r.banks[0].used, 45);
        assert_eq!(r.banks[1].used, 5);
        assert_eq!(r.banks[4].used, 16);
        assert_eq!(r.config_word, Some(0x3F71));
        assert_eq!(r.largest[0].name, "UD_t_0");
        assert!(r.lines()[0].starts_with("Program uses 12 words (0%) of program memory. Maximum is 8,192 words."));
        let no_map = PicReport::from_parts(hex, None, 10).unwrap();
        assert_eq!((no_map.program_words.used, no_map.ram), (4, None));
        assert!(no_map.note.is_some());
    }

    #[test]
    fn a_bad_hex_is_an_error() {
        assert!(PicReport::from_parts(b":0400000012", Some(MAP), 10).is_err());
    }
}
