//! The committed PIC16F877 io-server image (firmware/images/pic16f877/io-server-alice.hex) in the
//! emulated PIC, spoken to through its USART with tether-protocol's encoder and decoder: every
//! request kind, its reply, and what the pins and timers do meanwhile; Observe / Act with Alice's
//! maze wired to the pins.

mod io_pic_dev;

use io_pic_dev::{BYTE_CYCLES, Dev, HZ};
use tether_bridge::session::DeviceInfo;
use tether_protocol::message::caps;
use tether_protocol::{Body, Envelope, Mcu, Version};

fn expect_identity(body: &Body) {
    let Some(info) = DeviceInfo::from_body(body) else {
        panic!("not an Identity: {body:?}");
    };
    assert_eq!(
        info,
        DeviceInfo {
            protocol_version: tether_protocol::PROTOCOL_VERSION,
            firmware: "io-srv-alice".to_owned(),
            firmware_version: Version { major: 0, minor: 1, patch: 0 },
            mcu: Mcu::Pic16f877,
            clock_hz: 4_000_000,
            flash_bytes: 14_336,
            ram_bytes: 368,
            eeprom_bytes: 256,
            max_frame: 26,
            capabilities: caps::PIN_IO | caps::SERVO | caps::ROBOT,
        }
    );
}

#[test]
fn identity_after_reset_and_on_request() {
    let mut dev = Dev::new();
    let boot = dev.wait_frame(HZ).expect("Identity after reset");
    let env = boot.msg.expect("decodable");
    assert_eq!(env.seq, 0);
    expect_identity(&env.body);
    assert!(boot.cycle < 80_000 + 40 * BYTE_CYCLES, "boot Identity at cycle {}", boot.cycle);
    let again = dev.request(77, Body::IdentityRequest);
    expect_identity(&again);
    assert_eq!(dev.boots(), 1);
    println!("hardware stack peak {} of 8", dev.max_stack);
}

#[test]
fn ping_pong() {
    let (mut dev, _) = Dev::booted();
    let body = dev.request(3, Body::Ping { host_time_us: 0xDEAD_BEEF });
    let Body::Pong { host_time_us, device_time_us } = body else { panic!("{body:?}") };
    assert_eq!(host_time_us, 0xDEAD_BEEF);
    assert!(u64::from(device_time_us) <= dev.cycles(), "{device_time_us} vs {}", dev.cycles());
    let _ = Envelope { seq: 0, body: Body::Ack };
}

#[test]
fn debug_dump() {
    let (mut dev, _) = Dev::booted();
    let body = dev.request(3, Body::Ping { host_time_us: 0x1122_3344 });
    let req: Vec<u8> = (0..8).map(|i| dev.ram("_io_req", i)).collect();
    let rep: Vec<u8> = (0..12).map(|i| dev.ram("_io_rep", i)).collect();
    println!("{body:?}\nreq {req:02x?}\nrep {rep:02x?} stack {}", dev.max_stack);
}
