//! The committed io-server image (firmware/images/atmega328p/io-server-*.elf) in the emulated
//! ATmega328P, spoken to through its UART with tether-protocol's encoder and decoder: every request
//! type, its reply, and what the pins and timers do meanwhile.

mod io_dev;

use io_dev::{BYTE_CYCLES, Dev, Received};
use tether_bridge::session::DeviceInfo;
use tether_emulator::avr::peripherals::gpio::{PinChange, Port};
use tether_protocol::message::{caps, pin_caps};
use tether_protocol::{Body, Envelope, ErrorCode, LearnParams, Mcu, PinMode, ServoValue, Version, encode_raw};

const CYCLES_PER_US: u64 = 16;

fn expect_identity(body: &Body, name: &str) {
    let Some(info) = DeviceInfo::from_body(body) else {
        panic!("not an Identity: {body:?}");
    };
    assert_eq!(
        info,
        DeviceInfo {
            protocol_version: tether_protocol::PROTOCOL_VERSION,
            firmware: name.to_owned(),
            firmware_version: Version { major: 0, minor: 1, patch: 0 },
            mcu: Mcu::Atmega328p,
            clock_hz: 16_000_000,
            flash_bytes: 32_768,
            ram_bytes: 2_048,
            eeprom_bytes: 1_024,
            // TETHER_FRAME_BUF: a 64-byte decoder's largest frame.
            max_frame: 66,
            capabilities: caps::PIN_IO | caps::SERVO | caps::ROBOT,
        }
    );
}

fn expect_error(body: Body, code: ErrorCode) {
    assert_eq!(body, Body::Error { code }, "expected Error({code:?})");
}

/// The analog reading the datasheet gives for `volts` with a 5 V AVcc reference.
fn adc_counts(volts: f64) -> f64 {
    (volts / 5.0 * 1023.0).min(1023.0)
}

#[test]
fn identity_after_reset_and_on_request() {
    let mut dev = Dev::new("alice");
    let boot = dev.wait_frame(16_000_000).expect("Identity after reset");
    let env = boot.msg.expect("decodable");
    assert_eq!(env.seq, 0, "the boot Identity carries seq 0");
    expect_identity(&env.body, "io-srv-alice");
    // Sent within the first millisecond: 29 bytes at 117,647 baud after a short start-up.
    assert!(boot.cycle < 16_000 + 60 * BYTE_CYCLES, "boot Identity at cycle {}", boot.cycle);
    let again = dev.request(77, Body::IdentityRequest);
    expect_identity(&again, "io-srv-alice");
    assert_eq!(dev.boots(), 1, "one start of main since power-on");
    // A restart without a power cycle (here: the PC put back at the reset vector, as a jump to 0 or a
    // bad interrupt vector does) is what `boots` is there to show, and it sends Identity unasked.
    dev.board.cpu_mut().pc = 0;
    let unasked = dev.wait_frame(16_000_000).expect("Identity after the restart");
    assert_eq!(unasked.msg.map(|e| e.seq), Ok(0));
    assert_eq!(dev.boots(), 2);

    let (_, qbert) = Dev::booted("qbert");
    expect_identity(&qbert.body, "io-srv-qbert");
}

#[test]
fn pong_time_follows_emulated_cycles() {
    let (mut dev, _) = Dev::booted("alice");
    dev.run(320_000); // past 16.4 ms, so both device times are 3-byte varints
    dev.send(&Envelope { seq: 1, body: Body::Ping { host_time_us: 0xDEAD_BEEF } });
    let first = dev.wait_frame(1_000_000).expect("Pong");
    dev.run(16_000_000 / 10 * 7 + 12_345); // 0.7 s and a bit
    dev.send(&Envelope { seq: 2, body: Body::Ping { host_time_us: 0xDEAD_BEEF } });
    let second = dev.wait_frame(1_000_000).expect("Pong");
    let (Ok(a), Ok(b)) = (first.msg, second.msg) else { panic!("undecodable Pong") };
    let Body::Pong { host_time_us: h1, device_time_us: d1 } = a.body else { panic!("{a:?}") };
    let Body::Pong { host_time_us: h2, device_time_us: d2 } = b.body else { panic!("{b:?}") };
    assert_eq!((h1, h2), (0xDEAD_BEEF, 0xDEAD_BEEF), "host time echoed");
    // Same-length requests and replies (d1 and d2 are both 3-byte varints), so the UART times cancel.
    // Both Pongs take the same path, so the time between their last bytes is the time between their
    // clock readings, up to Timer0's 4 us tick and the wait for a free UART.
    let emulated_us = (second.cycle - first.cycle) as f64 / CYCLES_PER_US as f64;
    let device_us = f64::from(d2.wrapping_sub(d1));
    assert!((device_us - emulated_us).abs() <= 12.0, "device {device_us} us, emulated {emulated_us} us");
    // And the device clock started at reset, give or take the start-up (painting 1.6 KB of free RAM
    // takes ~0.8 ms before main starts Timer0) and the 14-byte reply (1.2 ms).
    let at_reply = first.cycle as f64 / CYCLES_PER_US as f64;
    assert!(f64::from(d1) <= at_reply && at_reply - f64::from(d1) < 2_500.0, "d1 {d1} us, reply at {at_reply} us");
}

#[test]
fn analog_read_within_one_lsb() {
    let (mut dev, _) = Dev::booted("alice");
    for (i, volts) in [0.0, 0.7, 1.7, 2.5, 3.3, 4.99, 5.0].into_iter().enumerate() {
        let channel = (i % 6) as u8;
        dev.board.set_adc_voltage(channel, volts).expect("channel exists");
        let body = dev.request(10 + i as u8, Body::AnalogRead { channel });
        let Body::AnalogValue { channel: c, value } = body else { panic!("{body:?}") };
        assert_eq!(c, channel);
        let want = adc_counts(volts);
        assert!((f64::from(value) - want).abs() <= 1.0, "{volts} V on ADC{channel}: {value}, want {want:.1}");
    }
    expect_error(dev.request(40, Body::AnalogRead { channel: 8 }), ErrorCode::OutOfRange);
}

#[test]
fn digital_write_is_a_pin_edge_with_its_cycle() {
    let (mut dev, _) = Dev::booted("alice");
    dev.keep_pins = true;
    assert_eq!(dev.request(1, Body::SetPinMode { pin: 12, mode: PinMode::Output }), Body::Ack);
    dev.pins.clear();
    let sent = dev.board.cycles();
    assert_eq!(dev.request(2, Body::DigitalWrite { pin: 12, high: true }), Body::Ack);
    let replied = dev.board.cycles();
    let edges: Vec<&PinChange> = dev.pins.iter().filter(|c| c.port == Port::B && c.bit == 4).collect();
    assert_eq!(edges.len(), 1, "one edge on D12 (PB4): {edges:?}");
    assert!(edges[0].high);
    // After the request's last byte (5 bytes at 1,360 cycles) and before the reply was complete.
    assert!(edges[0].cycle > sent + 5 * BYTE_CYCLES && edges[0].cycle < replied, "edge at {}", edges[0].cycle);
    assert!(dev.board.pin_level(Port::B, 4).expect("PB4"));
    assert_eq!(dev.request(3, Body::DigitalWrite { pin: 12, high: false }), Body::Ack);
    assert!(!dev.board.pin_level(Port::B, 4).expect("PB4"));

    // An input read back, both levels.
    assert_eq!(dev.request(4, Body::SetPinMode { pin: 11, mode: PinMode::Input }), Body::Ack);
    for high in [true, false, true] {
        dev.board.set_pin(Port::B, 3, high).expect("PB3");
        assert_eq!(dev.request(5, Body::DigitalRead { pin: 11 }), Body::DigitalValue { pin: 11, high });
    }
    for pin in [0u8, 1, 20, 255] {
        expect_error(dev.request(6, Body::DigitalWrite { pin, high: true }), ErrorCode::OutOfRange);
        expect_error(dev.request(7, Body::SetPinMode { pin, mode: PinMode::Output }), ErrorCode::OutOfRange);
    }
    expect_error(dev.request(8, Body::SetPinMode { pin: 4, mode: PinMode::Analog }), ErrorCode::OutOfRange);
}

/// (rising cycle, width in cycles) of each complete high pulse on a pin.
fn pulses(changes: &[PinChange], port: Port, bit: u8) -> Vec<(u64, u64)> {
    let mut out = Vec::new();
    let mut rise = None;
    for c in changes.iter().filter(|c| c.port == port && c.bit == bit) {
        match (c.high, rise) {
            (true, _) => rise = Some(c.cycle),
            (false, Some(r)) => {
                out.push((r, c.cycle - r));
                rise = None;
            }
            (false, None) => {}
        }
    }
    out
}

fn assert_servo(dev: &Dev, port: Port, bit: u8, want_us: u64) {
    let p = pulses(&dev.pins, port, bit);
    assert!(p.len() >= 4, "pulses on P{port:?}{bit}: {p:?}");
    for w in p.windows(2) {
        let period = w[1].0 - w[0].0;
        assert!(period.abs_diff(20_000 * CYCLES_PER_US) <= 3 * CYCLES_PER_US, "frame {period} cycles");
    }
    let (lo, hi) = p.iter().fold((u64::MAX, 0), |(lo, hi), &(_, w)| (lo.min(w), hi.max(w)));
    println!("P{port:?}{bit}: {} pulses of {lo}..{hi} cycles, want {}", p.len(), want_us * CYCLES_PER_US);
    for &(_, width) in &p {
        assert!(
            width.abs_diff(want_us * CYCLES_PER_US) <= 2 * CYCLES_PER_US,
            "pulse of {} us on P{port:?}{bit}, want {want_us} us",
            width as f64 / CYCLES_PER_US as f64
        );
    }
}

#[test]
fn servo_pulses_have_their_width_in_a_20_ms_frame() {
    let (mut dev, _) = Dev::booted("alice");
    let cfg = |pin| Body::ServoConfig { pin, min_pulse_us: 1_000, max_pulse_us: 2_000 };
    assert_eq!(dev.request(1, cfg(9)), Body::Ack);
    assert_eq!(dev.request(2, Body::ServoWrite { pin: 9, value: ServoValue::Micros(1_500) }), Body::Ack);
    assert_eq!(dev.request(3, Body::SetPinMode { pin: 10, mode: PinMode::Servo }), Body::Ack);
    assert_eq!(dev.request(4, Body::ServoWrite { pin: 10, value: ServoValue::Micros(2_222) }), Body::Ack);
    dev.run(16_000 * 25);
    dev.keep_pins = true;
    dev.run(16_000 * 120);
    assert_servo(&dev, Port::B, 1, 1_500); // D9
    assert_servo(&dev, Port::B, 2, 2_222); // D10, the Servo library's 544..2400 defaults

    for (angle, want) in [(0u8, 1_000u64), (90, 1_500), (180, 2_000), (45, 1_250)] {
        assert_eq!(dev.request(5, Body::ServoWrite { pin: 9, value: ServoValue::Angle(angle) }), Body::Ack);
        dev.run(16_000 * 25);
        dev.pins.clear();
        dev.run(16_000 * 90);
        assert_servo(&dev, Port::B, 1, want);
    }
    dev.keep_pins = false;
    expect_error(dev.request(6, Body::ServoWrite { pin: 9, value: ServoValue::Angle(181) }), ErrorCode::OutOfRange);
    expect_error(dev.request(7, Body::ServoWrite { pin: 9, value: ServoValue::Micros(999) }), ErrorCode::OutOfRange);
    expect_error(dev.request(8, Body::ServoWrite { pin: 12, value: ServoValue::Micros(1_500) }), ErrorCode::OutOfRange);
    expect_error(
        dev.request(9, Body::ServoConfig { pin: 12, min_pulse_us: 2_000, max_pulse_us: 1_000 }),
        ErrorCode::OutOfRange,
    );
}

#[test]
fn qbert_arm_servos_follow_act() {
    let (mut dev, _) = Dev::booted("qbert");
    assert!(matches!(dev.request(1, Body::Act { action: 0 }), Body::ActDone { action: 0, .. }));
    assert!(matches!(dev.request(2, Body::Act { action: 3 }), Body::ActDone { action: 3, .. }));
    dev.run(16_000 * 25);
    dev.keep_pins = true;
    dev.run(16_000 * 90);
    // 544 + (2400 - 544) * angle / 180, rounded: 120 deg = 1781 us, 60 deg = 1163 us.
    assert_servo(&dev, Port::B, 1, 1_781); // shoulder, D9
    assert_servo(&dev, Port::B, 2, 1_163); // elbow, D10
    let obs = dev.request(3, Body::Observe);
    let Body::Observation { sensors, encoders, .. } = obs else { panic!("{obs:?}") };
    assert_eq!(sensors.as_slice(), &[120, 60]);
    assert_eq!(encoders.as_slice(), &[0]);
}

/// Drives Qbert's quadrature encoder (A on D2, B on D3) through `cycles` whole cycles of its four
/// states from both high (the pull-ups' idle), forward (A leads B) or backward.
fn quadrature(dev: &mut Dev, cycles: u32, forward: bool) {
    let states: [(bool, bool); 4] = if forward {
        [(false, true), (false, false), (true, false), (true, true)]
    } else {
        [(true, false), (false, false), (false, true), (true, true)]
    };
    for _ in 0..cycles {
        for (a, b) in states {
            dev.board.set_pin(Port::D, 3, b).expect("pin");
            dev.board.set_pin(Port::D, 2, a).expect("pin");
            dev.run(800);
        }
    }
}

#[test]
fn qbert_encoder_counts_both_ways_from_its_two_channels() {
    let (mut dev, _) = Dev::booted("qbert");
    quadrature(&mut dev, 10, true);
    let Body::Observation { encoders, .. } = dev.request(1, Body::Observe) else { panic!() };
    assert_eq!(encoders.as_slice(), &[20], "two counts (A's edges) a cycle forward");
    quadrature(&mut dev, 14, false);
    let Body::Observation { encoders, .. } = dev.request(2, Body::Observe) else { panic!() };
    assert_eq!(encoders.as_slice(), &[-8], "and back past where it began");
}

fn toggle(dev: &mut Dev, port: Port, bit: u8, times: u32) {
    let mut level = dev.board.pin_level(port, bit).expect("pin");
    for _ in 0..times {
        level = !level;
        dev.board.set_pin(port, bit, level).expect("pin");
        dev.run(800);
    }
}

#[test]
fn encoders_count_edges_with_the_wheel_direction() {
    let (mut dev, _) = Dev::booted("alice");
    toggle(&mut dev, Port::D, 2, 37);
    toggle(&mut dev, Port::D, 3, 12);
    let Body::Observation { encoders, .. } = dev.request(1, Body::Observe) else { panic!() };
    assert_eq!(encoders.as_slice(), &[37, 12]);
    // Turn left: the left wheel runs backwards, its edges count down.
    assert!(matches!(dev.request(2, Body::Act { action: 1 }), Body::ActDone { action: 1, .. }));
    toggle(&mut dev, Port::D, 2, 10);
    toggle(&mut dev, Port::D, 3, 5);
    let Body::Observation { encoders, .. } = dev.request(3, Body::Observe) else { panic!() };
    assert_eq!(encoders.as_slice(), &[27, 17]);
}

#[test]
fn alice_observe_and_act() {
    let (mut dev, _) = Dev::booted("alice");
    let volts = [0.4, 1.9, 3.1, 4.6];
    for (ch, v) in volts.iter().enumerate() {
        dev.board.set_adc_voltage(ch as u8, *v).expect("channel");
    }
    dev.run(16_000 * 50);
    let before = dev.board.cycles();
    let obs = dev.request(1, Body::Observe);
    let Body::Observation { millis, sensors, encoders } = obs else { panic!("{obs:?}") };
    assert_eq!(sensors.len(), 4);
    for (s, v) in sensors.iter().zip(volts) {
        assert!((f64::from(*s) - adc_counts(v)).abs() <= 1.0, "IR {s} for {v} V");
    }
    assert_eq!(encoders.as_slice(), &[0, 0]);
    let ms_now = dev.board.cycles() / 16_000;
    assert!(u64::from(millis) >= before / 16_000 && u64::from(millis) <= ms_now, "millis {millis}");

    dev.keep_pins = true;
    // {left enable D5, left forward D4, right enable D6, right forward D7}; step marker D8 (PB0).
    let table = [(0u8, [true, true, true, true]), (1, [true, false, true, true]), (2, [true, true, true, false]), (3, [false, true, false, true])];
    let mut marker = dev.board.pin_level(Port::B, 0).expect("PB0");
    for (action, [len, lfw, ren, rfw]) in table {
        dev.pins.clear();
        let (at, body) = dev.request_at(10 + action, Body::Act { action });
        let Body::ActDone { action: a, millis } = body else { panic!("{body:?}") };
        assert_eq!(a, action);
        // Applied just before its 9-byte reply; millis starts ~0.8 ms after reset (stack painting).
        let reply_ms = at / 16_000;
        assert!(u64::from(millis) <= reply_ms && u64::from(millis) + 2 >= reply_ms, "ActDone millis {millis}, reply at {reply_ms} ms");
        let lvl = |bit| dev.board.pin_level(Port::D, bit).expect("PD");
        assert_eq!([lvl(5), lvl(4), lvl(6), lvl(7)], [len, lfw, ren, rfw], "action {action}");
        let marks: Vec<_> = dev.pins.iter().filter(|c| c.port == Port::B && c.bit == 0).collect();
        assert_eq!(marks.len(), 1, "one step-marker edge per Act");
        marker = !marker;
        assert_eq!(marks[0].high, marker);
    }
    expect_error(dev.request(20, Body::Act { action: 4 }), ErrorCode::OutOfRange);
}

#[test]
fn capability_reply_lists_every_pin() {
    let (mut dev, _) = Dev::booted("alice");
    let Body::CapabilityReply { pin_modes } = dev.request(1, Body::CapabilityQuery) else { panic!() };
    assert_eq!(pin_modes.len(), 20);
    assert_eq!(&pin_modes[..2], &[0, 0], "D0 / D1 are the USART's");
    let digital = pin_caps::INPUT | pin_caps::OUTPUT | pin_caps::INPUT_PULLUP | pin_caps::SERVO;
    assert_eq!(pin_modes[2], digital);
    assert_eq!(pin_modes[3], digital | pin_caps::PWM);
    assert_eq!(pin_modes[9], digital, "D9 / D10: Timer1 drives the servos, no PWM");
    assert_eq!(pin_modes[14], digital | pin_caps::ANALOG);
}

#[test]
fn analog_and_digital_reports_at_the_sampling_interval() {
    let (mut dev, _) = Dev::booted("alice");
    dev.board.set_adc_voltage(1, 2.0).expect("ADC1");
    assert_eq!(dev.request(1, Body::SamplingInterval { interval_ms: 50 }), Body::Ack);
    assert_eq!(dev.request(2, Body::ReportAnalog { channel: 1, enable: true }), Body::Ack);
    assert_eq!(dev.request(3, Body::ReportDigital { port: 1, enable: true }), Body::Ack);
    let start = dev.board.cycles();
    dev.run(16_000 * 500);
    let reports: Vec<_> = dev.reports.drain(..).chain(dev.inbox.drain(..)).collect();
    let analog: Vec<_> = reports.iter().filter(|r| matches!(r.msg, Ok(Envelope { body: Body::AnalogValue { .. }, .. }))).collect();
    assert!((9..=11).contains(&analog.len()), "{} analog reports in 500 ms at 50 ms", analog.len());
    for w in analog.windows(2) {
        assert!((w[1].cycle - w[0].cycle).abs_diff(50 * 16_000) <= 2 * 16_000, "report spacing");
    }
    for r in &analog {
        let Ok(Envelope { body: Body::AnalogValue { channel, value }, .. }) = &r.msg else { unreachable!() };
        assert_eq!(*channel, 1);
        assert!((f64::from(*value) - adc_counts(2.0)).abs() <= 1.0);
    }
    // The digital port is reported once, then on change only.
    let port: Vec<_> = reports.iter().filter(|r| matches!(r.msg, Ok(Envelope { body: Body::DigitalPortValue { .. }, .. }))).collect();
    assert_eq!(port.len(), 1, "unchanged port reported once: {port:?}");
    assert!(reports[0].cycle > start);
    assert_eq!(dev.request(4, Body::SetPinMode { pin: 12, mode: PinMode::Output }), Body::Ack);
    assert_eq!(dev.request(5, Body::DigitalWrite { pin: 12, high: true }), Body::Ack);
    dev.run(16_000 * 60);
    assert_eq!(dev.request(6, Body::ReportAnalog { channel: 1, enable: false }), Body::Ack);
    let seen: Vec<Envelope> = dev.reports.drain(..).chain(dev.inbox.drain(..)).filter_map(|r| r.msg.ok()).collect();
    assert!(
        seen.iter().any(|e| e.body == Body::DigitalPortValue { port: 1, levels: 1 << 4 }),
        "D12 (bit 4 of port 1) high reported: {seen:?}"
    );
    dev.run(16_000 * 200);
    let after: Vec<_> = dev.inbox.drain(..).collect();
    assert!(after.is_empty(), "reports after ReportAnalog off, with no pin change: {after:?}");
    expect_error(dev.request(7, Body::SamplingInterval { interval_ms: 9 }), ErrorCode::OutOfRange);
    expect_error(dev.request(8, Body::ReportDigital { port: 3, enable: true }), ErrorCode::OutOfRange);
    expect_error(dev.request(9, Body::ReportAnalog { channel: 8, enable: true }), ErrorCode::OutOfRange);
}

/// Counters io-server keeps (firmware/io-server/counters.h), read through RewardStatsRead.
fn counters(dev: &mut Dev) -> Vec<u16> {
    let Body::RewardStats { first_minute, total_minutes, sums } = dev.request(200, Body::RewardStatsRead { first_minute: 0 })
    else {
        panic!("no counters")
    };
    assert_eq!((first_minute, total_minutes), (0, 11));
    sums.iter().map(|s| *s as u16).collect()
}

#[test]
fn every_error_code_and_its_counter() {
    let (mut dev, _) = Dev::booted("alice");
    // BadCrc: a good frame with one CRC byte changed (kept non-zero, so COBS stays valid).
    let mut wire = [0u8; 64];
    let n = tether_protocol::encode(&Envelope { seq: 9, body: Body::Observe }, &mut wire).expect("encodes");
    let crc_byte = n - 2;
    wire[crc_byte] = if wire[crc_byte] == 0xFF { 0x01 } else { wire[crc_byte] + 1 };
    dev.send_raw(&wire[..n]);
    let r = dev.wait_frame(1_000_000).expect("reply").msg.expect("decodable");
    assert_eq!(r, Envelope { seq: 0, body: Body::Error { code: ErrorCode::BadCrc } });
    // Undecodable: SetPinMode with mode 9, CRC good; the seq is trusted then.
    let mut raw = [0u8; 64];
    let n = encode_raw(&[21, 6, 2, 9], &mut raw).expect("frames");
    dev.send_raw(&raw[..n]);
    assert_eq!(dev.wait_frame(1_000_000).expect("reply").msg, Ok(Envelope { seq: 21, body: Body::Error { code: ErrorCode::Undecodable } }));
    // Undecodable: bytes left over after a message.
    let n = encode_raw(&[22, 21, 0], &mut raw).expect("frames");
    dev.send_raw(&raw[..n]);
    assert_eq!(dev.wait_frame(1_000_000).expect("reply").msg, Ok(Envelope { seq: 22, body: Body::Error { code: ErrorCode::Undecodable } }));
    // Undecodable: a frame too short for a CRC.
    dev.send_raw(&[0x02, 0x07, 0x00]);
    assert_eq!(dev.wait_frame(1_000_000).expect("reply").msg, Ok(Envelope { seq: 0, body: Body::Error { code: ErrorCode::Undecodable } }));
    // UnknownMessage: an index past the table, a device -> host variant, a learner command.
    let n = encode_raw(&[23, 40], &mut raw).expect("frames");
    dev.send_raw(&raw[..n]);
    assert_eq!(dev.wait_frame(1_000_000).expect("reply").msg, Ok(Envelope { seq: 23, body: Body::Error { code: ErrorCode::UnknownMessage } }));
    expect_error(dev.request(24, Body::Ack), ErrorCode::UnknownMessage);
    let params = LearnParams { states: 15, actions: 3, q_init: 0, q_max: 240, theta_q: 100, v_high: 64, gamma_high: 2, v_low: 32, gamma_low: 1, period_ms: 200, seed: 1 };
    expect_error(dev.request(25, Body::LearnStart { params }), ErrorCode::UnknownMessage);
    // OutOfRange.
    expect_error(dev.request(26, Body::AnalogWrite { pin: 4, value: 10 }), ErrorCode::OutOfRange);
    expect_error(dev.request(27, Body::AnalogWrite { pin: 5, value: 256 }), ErrorCode::OutOfRange);
    assert_eq!(dev.request(28, Body::AnalogWrite { pin: 5, value: 128 }), Body::Ack);
    // Busy: a fifth servo while four are attached.
    for pin in [9u8, 10, 11, 12] {
        assert_eq!(dev.request(29, Body::SetPinMode { pin, mode: PinMode::Servo }), Body::Ack);
    }
    expect_error(dev.request(30, Body::SetPinMode { pin: 13, mode: PinMode::Servo }), ErrorCode::Busy);
    assert_eq!(dev.request(31, Body::SetPinMode { pin: 12, mode: PinMode::Output }), Body::Ack, "detaches D12");
    assert_eq!(dev.request(32, Body::SetPinMode { pin: 13, mode: PinMode::Servo }), Body::Ack, "a slot is free again");
    // TooLong: 80 bytes before the delimiter, more than the 64-byte decoder holds.
    let mut long = vec![0x11u8; 80];
    long.push(0);
    dev.send_raw(&long);
    assert_eq!(dev.wait_frame(2_000_000).expect("reply").msg, Ok(Envelope { seq: 0, body: Body::Error { code: ErrorCode::TooLong } }));
    // A stray delimiter gets no reply, only a count.
    dev.send_raw(&[0, 0]);
    dev.run(16_000 * 5);
    assert!(dev.inbox.is_empty(), "no reply to empty frames: {:?}", dev.inbox);
    // And the device still answers.
    assert!(matches!(dev.request(33, Body::Ping { host_time_us: 1 }), Body::Pong { .. }));

    let c = counters(&mut dev);
    // bad CRC, undecodable, unknown, out of range, busy, too long, empty, ring full, overrun, frame
    // error, requests answered (Identity at boot is not a request).
    assert_eq!(&c[..10], &[1, 3, 3, 2, 1, 1, 2, 0, 0, 0], "counters {c:?}");
    assert_eq!(c[10], 8, "good requests answered before the read: {c:?}");
}

fn frame(seq: u8, body: Body) -> Vec<u8> {
    let mut wire = [0u8; tether_protocol::MAX_FRAME];
    let n = tether_protocol::encode(&Envelope { seq, body }, &mut wire).expect("encodes");
    wire[..n].to_vec()
}

#[test]
fn back_to_back_requests_wait_in_the_ring_while_replies_go_out() {
    let (mut dev, _) = Dev::booted("alice");
    // An Identity (37 bytes out) and then five Pings hard on its heels: their 50 bytes arrive while
    // the device is still sending, and wait in the 64-byte receive ring.
    let mut burst = frame(1, Body::IdentityRequest);
    for seq in 2..7 {
        burst.extend(frame(seq, Body::Ping { host_time_us: u32::from(seq) }));
    }
    dev.send_raw(&burst);
    dev.run(16_000 * 40);
    let seqs: Vec<u8> = dev.inbox.drain(..).map(|r| r.msg.expect("decodable").seq).collect();
    assert_eq!(seqs, [1, 2, 3, 4, 5, 6]);
    assert_eq!(counters(&mut dev)[7], 0, "nothing lost to a full ring");
}

#[test]
fn a_flood_loses_bytes_counted_and_the_device_recovers() {
    let (mut dev, _) = Dev::booted("alice");
    // 40 IdentityRequests back to back (240 bytes in 20 ms) ask for 1,480 bytes (126 ms) of replies:
    // the ring overflows while the device sends, and the bytes it cannot keep are dropped and counted.
    let mut flood = Vec::new();
    for seq in 0..40 {
        flood.extend(frame(seq, Body::IdentityRequest));
    }
    dev.send_raw(&flood);
    dev.run(16_000 * 400);
    let replies: Vec<Received> = dev.inbox.drain(..).collect();
    assert!(replies.len() < 40, "all 40 answered: the ring never overflowed?");
    assert!(replies.iter().all(|r| r.msg.is_ok()), "every reply decodes");
    // The losses can leave half a frame in the decoder: a 0x00 ends it (as a host resynchronises).
    dev.send_raw(&[0]);
    dev.run(16_000 * 20);
    dev.inbox.clear();
    let c = counters(&mut dev);
    assert!(c[7] > 0, "bytes lost to the full ring are counted: {c:?}");
    println!("flood: {} of 40 Identity requests answered, {} bytes lost to the full ring, counters {c:?}", replies.len(), c[7]);
    // Broken frames the losses made were answered as such; then the device answers as before.
    assert!(matches!(dev.request(99, Body::Ping { host_time_us: 5 }), Body::Pong { host_time_us: 5, .. }));
    assert_eq!(dev.boots(), 1);
}

#[test]
fn analog_write_is_fast_pwm_and_a_servo_takes_the_pin_over() {
    let (mut dev, _) = Dev::booted("alice");
    // D11 (OC2A, Timer2) and D5 (OC0B, Timer0): fast PWM at clk/64, a 16,384-cycle period.
    assert_eq!(dev.request(1, Body::AnalogWrite { pin: 11, value: 64 }), Body::Ack);
    assert_eq!(dev.request(2, Body::AnalogWrite { pin: 3, value: 200 }), Body::Ack);
    dev.run(16_000 * 5);
    dev.keep_pins = true;
    dev.run(16_000 * 20);
    for (port, bit, duty) in [(Port::B, 3, 64u64), (Port::D, 3, 200)] {
        let p = pulses(&dev.pins, port, bit);
        assert!(p.len() >= 15, "PWM pulses on P{port:?}{bit}: {}", p.len());
        for w in p.windows(2) {
            assert_eq!(w[1].0 - w[0].0, 256 * 64, "PWM period");
        }
        // Non-inverting fast PWM: high for OCR + 1 ticks of 64 cycles.
        assert!(p.iter().all(|&(_, width)| width == (duty + 1) * 64), "duty {duty} on P{port:?}{bit}: {:?}", &p[..2]);
    }
    // The servo takes D11 over: the timer output is disconnected, the pin carries servo pulses.
    assert_eq!(dev.request(3, Body::SetPinMode { pin: 11, mode: PinMode::Servo }), Body::Ack);
    assert_eq!(dev.request(4, Body::ServoWrite { pin: 11, value: ServoValue::Micros(1_200) }), Body::Ack);
    dev.run(16_000 * 25);
    dev.pins.clear();
    dev.run(16_000 * 90);
    assert_servo(&dev, Port::B, 3, 1_200);
    // Full scale and zero are steady levels.
    assert_eq!(dev.request(5, Body::AnalogWrite { pin: 3, value: 255 }), Body::Ack);
    dev.run(16_000 * 2);
    dev.pins.clear();
    dev.run(16_000 * 20);
    assert!(dev.pins.iter().all(|c| !(c.port == Port::D && c.bit == 3)), "no PWM edges at 255");
    assert!(dev.board.pin_level(Port::D, 3).expect("PD3"));
}
