//! The committed compact-q images (firmware/compact-q) in the emulator: Identity and Ping, learning
//! when started, exploiting when stopped, the policy's save / load round trip through EEPROM, the
//! per-minute reward sums, and the PIC's 8-level hardware stack never overflowing.

mod cq_dev;

use cq_dev::{Dev, HIT_THRESHOLD, Mcu, OBSTACLE_THRESHOLD, paper_params};
use tether_protocol::{Body, ErrorCode, Mcu as WireMcu};

const CLEAR: u8 = 20;
const NEAR: u8 = OBSTACLE_THRESHOLD + 10;
const HIT: u8 = HIT_THRESHOLD + 10;

fn identity_and_ping(mcu: Mcu) {
    let (mut dev, boot) = Dev::booted(mcu);
    assert_eq!(boot.seq, 0);
    let Body::Identity { firmware, mcu: wire_mcu, max_frame, capabilities, .. } = boot.body.clone() else {
        panic!("boot frame: {boot:?}");
    };
    assert_eq!(firmware.as_str(), "compact-q");
    assert_eq!(wire_mcu, if mcu == Mcu::Pic { WireMcu::Pic16f877 } else { WireMcu::Atmega328p });
    assert_eq!(max_frame, 26);
    assert_eq!(capabilities, 0x38);
    assert_eq!(dev.request(5, Body::IdentityRequest), boot.body);
    let Body::Pong { host_time_us, device_time_us } = dev.request(6, Body::Ping { host_time_us: 0xDEAD_BEEF }) else {
        panic!("no Pong");
    };
    assert_eq!(host_time_us, 0xDEAD_BEEF);
    let now_us = dev.cycles() * 1_000_000 / mcu.cycle_hz();
    assert!(device_time_us as u64 <= now_us && device_time_us as u64 + 20_000 > now_us, "{device_time_us} vs {now_us}");
    assert!(!dev.hw_stack_overflowed());
}

#[test]
fn pic_identity_and_ping() {
    identity_and_ping(Mcu::Pic);
}

#[test]
fn avr_identity_and_ping() {
    identity_and_ping(Mcu::Avr);
}
