//! PIC midrange images: Intel HEX as gpasm / gplink write it (INHX8M, or INHX32 with extended linear
//! address records), and the symbol table of a gpasm listing.
//!
//! The HEX addresses are byte addresses of 14-bit words stored little-endian (word address * 2):
//! program memory 0x0000..0x3FFF, the ID locations at word 0x2000..0x2003 (ignored), the configuration
//! word at word 0x2007 (byte 0x400E), and the data EEPROM at word 0x2100 (byte 0x4200), one byte in the
//! low half of each word, the convention gpasm's `DE` directive and MPLAB follow.
//!
//! Like the AVR loaders, nothing from the file is trusted: every address is checked against the
//! PIC16F877's memories before anything is stored, so bad input is a typed [`ImageError`].

use super::ImageError;

/// Program memory of the PIC16F877 in words.
pub const FLASH_WORDS: usize = 8 * 1024;
/// Data EEPROM size in bytes.
pub const EEPROM_BYTES: usize = 256;
/// Word address of the ID locations.
pub const ID_WORD: u32 = 0x2000;
/// Word address of the configuration word.
pub const CONFIG_WORD: u32 = 0x2007;
/// Word address where the data EEPROM's contents start in a HEX file.
pub const EEPROM_WORD: u32 = 0x2100;

/// A PIC16F877 image.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct PicImage {
    /// Program memory from word 0, as long as the last word written (gaps erased, 0x3FFF).
    pub words: Vec<u16>,
    /// The configuration word, if the file has one.
    pub config: Option<u16>,
    /// EEPROM contents from offset 0, if the file has any (gaps erased, 0xFF).
    pub eeprom: Option<Vec<u8>>,
}

/// Parse gpasm / gplink Intel HEX text.
pub fn parse_hex(bytes: &[u8]) -> Result<PicImage, ImageError> {
    let mut image = PicImage::default();
    let mut eeprom: Vec<u8> = Vec::new();
    super::ihex::for_each_data_record(bytes, |start, value| {
        for (i, &b) in value.iter().enumerate() {
            store_byte(&mut image, &mut eeprom, start + i as u64, b)?;
        }
        Ok(())
    })?;
    if !eeprom.is_empty() {
        image.eeprom = Some(eeprom);
    }
    Ok(image)
}

/// Store one HEX byte at byte address `addr`.
fn store_byte(image: &mut PicImage, eeprom: &mut Vec<u8>, addr: u64, b: u8) -> Result<(), ImageError> {
    let word = addr / 2;
    let high = addr % 2 == 1;
    let set = |w: &mut u16| *w = if high { (*w & 0x00FF) | (u16::from(b) << 8) } else { (*w & 0xFF00) | u16::from(b) };
    if word < FLASH_WORDS as u64 {
        let i = word as usize;
        if image.words.len() <= i {
            image.words.resize(i + 1, 0x3FFF);
        }
        set(&mut image.words[i]);
        Ok(())
    } else if (u64::from(ID_WORD)..u64::from(ID_WORD) + 4).contains(&word) {
        Ok(())
    } else if word == u64::from(CONFIG_WORD) {
        let mut c = image.config.unwrap_or(0x3FFF);
        set(&mut c);
        image.config = Some(c & 0x3FFF);
        Ok(())
    } else if (u64::from(EEPROM_WORD)..u64::from(EEPROM_WORD) + EEPROM_BYTES as u64).contains(&word) {
        if !high {
            let i = (word - u64::from(EEPROM_WORD)) as usize;
            if eeprom.len() <= i {
                eeprom.resize(i + 1, 0xFF);
            }
            eeprom[i] = b;
        }
        Ok(())
    } else if word < u64::from(ID_WORD) {
        Err(ImageError::TooLarge { memory: "flash", end: (word + 1) * 2, size: FLASH_WORDS * 2 })
    } else {
        Err(ImageError::UnmappedAddress { addr, len: 1 })
    }
}

/// The labels of a gpasm listing's SYMBOL TABLE (name, value), in the order listed. Lines that are not
/// `NAME  HEXVALUE` are skipped; the table stops at the first blank line after it started.
pub fn parse_listing_symbols(text: &str) -> Vec<(String, u32)> {
    let mut out = Vec::new();
    let mut lines = text.lines().skip_while(|l| !l.starts_with("SYMBOL TABLE"));
    for line in lines.by_ref().skip(1) {
        let mut parts = line.split_whitespace();
        let (Some(name), Some(value), None) = (parts.next(), parts.next(), parts.next()) else {
            continue;
        };
        if let Ok(v) = u32::from_str_radix(value, 16) {
            out.push((name.to_string(), v));
        }
    }
    out
}

/// The program-memory symbols of a gplink map (`gplink -m`, what sdcc + gputils give; their listing has
/// no symbol table): the rows `NAME 0xADDRESS program STORAGE FILE` of its symbol tables, as (name, word
/// address). A symbol listed twice (the map sorts by name and by address) appears twice.
pub fn parse_map_symbols(text: &str) -> Vec<(String, u32)> {
    text.lines()
        .filter_map(|line| {
            let mut parts = line.split_whitespace();
            let (Some(name), Some(addr), Some("program")) = (parts.next(), parts.next(), parts.next()) else {
                return None;
            };
            let value = u32::from_str_radix(addr.strip_prefix("0x")?, 16).ok()?;
            Some((name.to_string(), value))
        })
        .collect()
}

/// Bytes in a block of a `.cod` file (ByteCraft's format, which gpasm and gplink write for gpsim).
const COD_BLOCK: usize = 512;
/// Offset in the directory block (block 0) of the long symbol table's first and last block numbers
/// (two little-endian u16; gputils' `COD_DIR_LSYMTAB`).
const COD_DIR_LSYMTAB: usize = 462;
/// Bytes of a long symbol entry besides its name: the length byte, a 16-bit type, a 32-bit value.
const COD_LSYM_OVERHEAD: usize = 7;

/// The symbols of a gpsim `.cod` file's long symbol table (name, value), in file order: what gpasm and
/// gplink write next to the image, labels (program addresses) and constants alike. Each entry is a
/// length byte, the name, a 16-bit type (little-endian) and a 32-bit value (big-endian); a block ends at
/// a zero length byte or where the next entry would not fit. A file that is too short, or whose
/// directory names blocks it does not have, gives what it holds (possibly nothing): never a panic.
pub fn parse_cod_symbols(bytes: &[u8]) -> Vec<(String, u32)> {
    let read_u16 = |at: usize| bytes.get(at..at + 2).map(|b| usize::from(u16::from_le_bytes([b[0], b[1]])));
    let (Some(first), Some(last)) = (read_u16(COD_DIR_LSYMTAB), read_u16(COD_DIR_LSYMTAB + 2)) else {
        return Vec::new();
    };
    let mut out = Vec::new();
    // Block 0 is the directory: a table starting there is no table.
    for block in first.max(1)..=last {
        let Some(data) = bytes.get(block * COD_BLOCK..(block + 1) * COD_BLOCK) else { break };
        let mut at = 0;
        while let Some(&len) = data.get(at) {
            let len = usize::from(len);
            let Some(entry) = data.get(at..at + len + COD_LSYM_OVERHEAD).filter(|_| len > 0) else { break };
            let name = String::from_utf8_lossy(&entry[1..=len]).into_owned();
            let v = &entry[len + 3..len + 7];
            out.push((name, u32::from_be_bytes([v[0], v[1], v[2], v[3]])));
            at += len + COD_LSYM_OVERHEAD;
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn inhx8m_words_config_and_eeprom() {
        // MOVLW 0x12 / MOVWF 0x20 at 0, config 0x3F71 at 0x400E, EEPROM bytes 1, 2 at 0x4200.
        let hex = ":040000001230A0001A\n:02400E00713F00\n:0442000001000200B7\n:00000001FF\n";
        let img = parse_hex(hex.as_bytes()).unwrap();
        assert_eq!(img.words, vec![0x3012, 0x00A0]);
        assert_eq!(img.config, Some(0x3F71));
        assert_eq!(img.eeprom, Some(vec![1, 2]));
    }

    #[test]
    fn bad_files_are_errors() {
        assert!(matches!(parse_hex(b":0400000012"), Err(ImageError::HexRecord { line: 1, .. })));
        assert!(matches!(parse_hex(b":040000001230A0001A\n"), Err(ImageError::HexNoEof)));
        // A data record at byte 0x5000 (word 0x2800) is nothing the 16F877 has.
        assert!(matches!(parse_hex(b":020000040000FA\n:025000000000AE\n:00000001FF\n"), Err(ImageError::UnmappedAddress { .. })));
    }

    #[test]
    fn listing_symbols() {
        let lst = "x\nSYMBOL TABLE\n  LABEL    VALUE\n\nADCON0   0000001F\ndone     00000008\n";
        let syms = parse_listing_symbols(lst);
        assert!(syms.contains(&("done".to_string(), 8)));
    }

    #[test]
    fn cod_symbols_from_gpasm_and_bad_files() {
        // gpasm 1.4.0's .cod of a corpus program: `done` is at 0x32 (its listing agrees), `rec1` at 0x33.
        let cod = include_bytes!("../../tests/pic_corpus/capture.cod");
        let syms = parse_cod_symbols(cod);
        assert!(syms.contains(&("done".to_string(), 0x32)));
        assert!(syms.contains(&("rec1".to_string(), 0x33)));
        assert!(syms.contains(&("CCP1CON".to_string(), 0x17)));
        let lst = include_str!("../../tests/pic_corpus/capture.lst");
        for (name, value) in parse_listing_symbols(lst) {
            assert!(syms.contains(&(name.clone(), value)), "{name} {value:#x} of the listing");
        }
        // Truncated anywhere, or with the directory pointing past the end or at itself: no panic.
        for n in (0..cod.len()).step_by(37) {
            let _ = parse_cod_symbols(&cod[..n]);
        }
        let mut bad = cod.to_vec();
        bad[COD_DIR_LSYMTAB..COD_DIR_LSYMTAB + 4].copy_from_slice(&[0, 0, 0xFF, 0xFF]);
        let _ = parse_cod_symbols(&bad);
        assert!(parse_cod_symbols(&[]).is_empty());
    }

    #[test]
    fn map_symbols() {
        let map = "  Symbols - Sorted by Name\n  Name  Address  Location  Storage File\n  ---- ----\n\
                   PSAVE   0x000070       data     extern hello.asm\n\
                   _done   0x00011e    program     extern hello.asm\n\
                   S_hello__done       code   0x00011e    program   0x000014\n";
        let syms = parse_map_symbols(map);
        assert_eq!(syms, vec![("_done".to_string(), 0x11E)]);
    }
}
