//! The in-process emulated link over the PIC16F877, bare and wired to Alice's maze.

use std::collections::HashMap;
use std::path::PathBuf;
use std::time::Duration;
use tether_bridge::link::{DeviceSpec, EmulatedLink, Link, LinkProfile};
use tether_emulator::board::McuKind;
use tether_emulator::world::alice::{AlicePins, AliceWired, Maze, MazeKind};

fn repo(path: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("..")
        .join(path)
}

/// Reads until `want` bytes came or `limit` of link time passed.
fn read_bytes(link: &mut dyn Link, want: usize, limit: Duration) -> Vec<u8> {
    let mut got = Vec::new();
    let end = link.now() + limit;
    let mut buf = [0u8; 64];
    while got.len() < want && link.now() < end {
        let n = link
            .read(&mut buf, Duration::from_millis(10))
            .expect("read");
        got.extend_from_slice(&buf[..n]);
    }
    got
}

#[test]
fn the_pic_hello_image_speaks_through_the_link_at_its_own_baud() {
    let image = repo("firmware/pic14/hello/hello.hex");
    let mut link =
        EmulatedLink::open(McuKind::Pic16f877, &image, LinkProfile::Uart, 1).expect("hello.hex");
    assert_eq!(link.mcu(), McuKind::Pic16f877);
    let got = read_bytes(&mut link, 6, Duration::from_secs(1));
    assert_eq!(got, b"hello\n");
    // 19200 baud from SPBRG 12 with BRGH at 4 MHz: 19231 baud, 520 us a byte.
    assert_eq!(link.baud(), Some(19231));
    let t = link.now();
    assert!(
        t > Duration::from_micros(6 * 520) && t < Duration::from_millis(20),
        "{t:?}"
    );
    assert!(
        link.describe().starts_with("emulated:pic16f877:"),
        "{}",
        link.describe()
    );
    // A replug resets the PIC: it says hello again, and the link's clock goes on.
    link.reopen().expect("reopen");
    assert!(link.now() >= t);
    assert_eq!(read_bytes(&mut link, 6, Duration::from_secs(1)), b"hello\n");
    // Through a device spec, as the CLI opens it.
    let spec = DeviceSpec::emulated(
        &format!("emulated:pic16f877:{}", image.display()),
        LinkProfile::Uart,
        1,
    )
    .unwrap();
    let mut boxed = spec.open().expect("open");
    assert_eq!(
        read_bytes(boxed.as_mut(), 6, Duration::from_secs(1)),
        b"hello\n"
    );
}

/// An Intel HEX (INHX8M, as gplink writes it) of PIC words from address 0 and a config word.
fn pic_hex(words: &[u16], config: u16) -> String {
    let record = |addr: u16, data: &[u8]| {
        let mut bytes = vec![data.len() as u8, (addr >> 8) as u8, addr as u8, 0];
        bytes.extend_from_slice(data);
        let sum = bytes
            .iter()
            .fold(0u8, |a, b| a.wrapping_add(*b))
            .wrapping_neg();
        let hex: String = bytes
            .iter()
            .chain([sum].iter())
            .map(|b| format!("{b:02X}"))
            .collect();
        format!(":{hex}\n")
    };
    let code: Vec<u8> = words.iter().flat_map(|w| w.to_le_bytes()).collect();
    record(0, &code) + &record(0x2007 * 2, &config.to_le_bytes()) + ":00000001FF\n"
}

#[test]
fn a_wired_alice_moves_as_the_pic_drives_her_while_the_link_waits() {
    // RB0..RB3 outputs, RB0 and RB2 high: both motors forward, then spin in place.
    let words = [0x1683, 0x0186, 0x1283, 0x3005, 0x0086, 0x2805];
    let dir = std::env::temp_dir().join(format!("tether-emulated-pic-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let image = dir.join("forward.hex");
    std::fs::write(&image, pic_hex(&words, 0x3F71)).unwrap();

    let world = AliceWired::new(
        Maze::new(MazeKind::X),
        AlicePins::for_mcu(McuKind::Pic16f877),
        2,
    );
    let mut link = EmulatedLink::with_world(
        McuKind::Pic16f877,
        &image,
        Box::new(world),
        LinkProfile::Uart,
        1,
    )
    .expect("image");
    link.pause(Duration::from_secs(2));
    let metrics: HashMap<_, _> = link
        .world()
        .expect("a world")
        .metrics()
        .into_iter()
        .collect();
    assert!((79.0..81.0).contains(&metrics["y_mm"]), "{metrics:?}");
    assert_eq!(metrics["contacts"], 0.0);
    // Reading waits too: nothing comes, but time passes and she reaches the wall.
    let mut buf = [0u8; 8];
    assert_eq!(link.read(&mut buf, Duration::from_secs(4)).unwrap(), 0);
    let alice = link
        .world()
        .unwrap()
        .as_any()
        .downcast_ref::<AliceWired>()
        .unwrap()
        .alice();
    assert_eq!(alice.body().contacts, 1);
    // The same through a spec with a world name.
    let spec = DeviceSpec::emulated(
        &format!("emulated:pic16f877:{}", image.display()),
        LinkProfile::Uart,
        1,
    )
    .unwrap()
    .with_world("alice-h-maze")
    .unwrap();
    let mut link = spec.open_emulated().unwrap().expect("emulated");
    assert_eq!(link.world().unwrap().name(), "alice-h-maze");
    link.pause(Duration::from_secs(1));
    let y = link
        .world()
        .unwrap()
        .metrics()
        .into_iter()
        .find(|m| m.0 == "y_mm")
        .unwrap()
        .1;
    assert!(
        (78.0..81.0).contains(&y),
        "40 mm start + 40 mm in a second: {y}"
    );
    std::fs::remove_dir_all(&dir).ok();
}
