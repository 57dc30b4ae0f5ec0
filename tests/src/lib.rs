//! End-to-end tests live in `tests/tests/`; this library holds their shared helpers.

use std::path::PathBuf;

/// The repository root (this crate lives in `tests/`).
pub fn repo_root() -> PathBuf {
    let manifest = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    manifest.parent().map(PathBuf::from).unwrap_or(manifest)
}

/// A symbol's address in a gplink map (`name 0xADDR data|program ...`): `kind` is `data` (a file
/// register) or `program` (a word address). Panics with the name when the map lacks it.
pub fn gplink_symbol(map: &str, name: &str, kind: &str) -> u16 {
    map.lines()
        .find_map(|line| {
            let mut f = line.split_whitespace();
            match (f.next(), f.next(), f.next()) {
                (Some(n), Some(a), Some(k)) if n == name && k == kind => {
                    a.strip_prefix("0x").and_then(|h| u16::from_str_radix(h, 16).ok())
                }
                _ => None,
            }
        })
        .unwrap_or_else(|| panic!("{name} ({kind}) in the map"))
}
