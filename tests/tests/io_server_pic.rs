//! The committed PIC16F877 io-server image (firmware/images/pic16f877/io-server-alice.hex) in the
//! emulated PIC, spoken to through its USART with tether-protocol's encoder and decoder: every
//! request kind, its reply, and what the pins and timers do meanwhile; Observe / Act with Alice's
//! maze wired to the pins.

mod io_pic_dev;

use std::collections::HashMap;

use io_pic_dev::{BYTE_CYCLES, Dev, HZ};
use tether_bridge::session::DeviceInfo;
use tether_emulator::board::{Pin, PinEdge, PortName};
use tether_emulator::power_on_ram::PowerOnRam;
use tether_emulator::rng::Rng;
use tether_emulator::world::WiredWorld;
use tether_emulator::world::alice::MazeKind;
use tether_protocol::message::{caps, pin_caps};
use tether_protocol::{
    Body, Envelope, ErrorCode, LearnParams, Mcu, PinMode, ServoValue, Version, encode_raw,
};

/// Pin numbers of io-server on the PIC16F877 (firmware/io-server/pic_pins.h): 8 * port + bit.
fn pin_no(port: PortName, bit: u8) -> u8 {
    let p = match port {
        PortName::A => 0,
        PortName::B => 1,
        PortName::C => 2,
        PortName::D => 3,
        _ => 4,
    };
    p * 8 + bit
}

/// The reading the datasheet's converter gives for `volts` with VDD = 5 V (10 bits).
fn adc_counts(volts: f64) -> f64 {
    (volts / 5.0 * 1024.0).floor().min(1023.0)
}

fn expect_error(body: Body, code: ErrorCode) {
    assert_eq!(body, Body::Error { code }, "expected Error({code:?})");
}

/// (rising cycle, width) of each complete high pulse on a pin.
fn pulses(edges: &[PinEdge], pin: Pin) -> Vec<(u64, u64)> {
    let mut out = Vec::new();
    let mut rise = None;
    for e in edges.iter().filter(|e| e.pin == pin) {
        match (e.high, rise) {
            (true, _) => rise = Some(e.cycle),
            (false, Some(r)) => {
                out.push((r, e.cycle - r));
                rise = None;
            }
            (false, None) => {}
        }
    }
    out
}

fn expect_identity(body: &Body) {
    let Some(info) = DeviceInfo::from_body(body) else {
        panic!("not an Identity: {body:?}");
    };
    assert_eq!(
        info,
        DeviceInfo {
            protocol_version: tether_protocol::PROTOCOL_VERSION,
            firmware: "io-srv-alice".to_owned(),
            firmware_version: Version {
                major: 0,
                minor: 1,
                patch: 0
            },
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
    assert!(
        boot.cycle < 80_000 + 40 * BYTE_CYCLES,
        "boot Identity at cycle {}",
        boot.cycle
    );
    let again = dev.request(77, Body::IdentityRequest);
    expect_identity(&again);
    assert_eq!(dev.boots(), 1);
    println!("hardware stack peak {} of 8", dev.max_stack);
}

#[test]
fn pong_time_follows_emulated_cycles() {
    let (mut dev, _) = Dev::booted();
    dev.run(40_000); // past 16.4 ms: both device times are 3-byte varints
    let (c1, first) = dev.request_at(
        1,
        Body::Ping {
            host_time_us: 0xDEAD_BEEF,
        },
    );
    dev.run(700_000 + 12_345);
    let (c2, second) = dev.request_at(
        2,
        Body::Ping {
            host_time_us: 0xDEAD_BEEF,
        },
    );
    let Body::Pong {
        host_time_us: h1,
        device_time_us: d1,
    } = first
    else {
        panic!("{first:?}")
    };
    let Body::Pong {
        host_time_us: h2,
        device_time_us: d2,
    } = second
    else {
        panic!("{second:?}")
    };
    assert_eq!((h1, h2), (0xDEAD_BEEF, 0xDEAD_BEEF), "host time echoed");
    // The same path both times: the time between the replies' last bytes is the time between the
    // two clock readings, up to the wait for the USART's next bit boundary (52 cycles a bit) and a
    // timer interrupt (under 300 cycles) that may land between the reading and the reply.
    let device_us = u64::from(d2.wrapping_sub(d1));
    assert!(
        device_us.abs_diff(c2 - c1) <= 360,
        "device {device_us} us, emulated {} us",
        c2 - c1
    );
    // And the device clock starts at reset, give or take the start-up.
    assert!(
        u64::from(d1) <= c1 && c1 - u64::from(d1) < 20_000,
        "d1 {d1} us, reply at {c1}"
    );
}

#[test]
fn analog_read_all_eight_channels() {
    let (mut dev, _) = Dev::booted();
    for (i, volts) in [0.0, 0.7, 1.7, 2.5, 3.3, 4.2, 4.99, 5.0]
        .into_iter()
        .enumerate()
    {
        dev.set_adc(i as u8, volts);
    }
    for ch in 0..8u8 {
        let body = dev.request(10 + ch, Body::AnalogRead { channel: ch });
        let Body::AnalogValue { channel, value } = body else {
            panic!("{body:?}")
        };
        assert_eq!(channel, ch);
        let volts = [0.0, 0.7, 1.7, 2.5, 3.3, 4.2, 4.99, 5.0][usize::from(ch)];
        assert!(
            (f64::from(value) - adc_counts(volts)).abs() <= 1.0,
            "AN{ch}: {value} for {volts} V"
        );
    }
    expect_error(
        dev.request(30, Body::AnalogRead { channel: 8 }),
        ErrorCode::OutOfRange,
    );
    // AN5..AN7 are port E: analog mode on one of them is accepted, and so is digital again.
    assert_eq!(
        dev.request(
            31,
            Body::SetPinMode {
                pin: 32,
                mode: PinMode::Analog
            }
        ),
        Body::Ack
    );
    assert_eq!(
        dev.request(
            32,
            Body::SetPinMode {
                pin: 32,
                mode: PinMode::Input
            }
        ),
        Body::Ack
    );
    // RA0..RA3 and RA5 are analog only.
    assert_eq!(
        dev.request(
            33,
            Body::SetPinMode {
                pin: 0,
                mode: PinMode::Analog
            }
        ),
        Body::Ack
    );
    expect_error(
        dev.request(
            34,
            Body::SetPinMode {
                pin: 0,
                mode: PinMode::Output,
            },
        ),
        ErrorCode::OutOfRange,
    );
}

#[test]
fn digital_write_is_a_pin_edge_and_read_follows_the_pin() {
    let (mut dev, _) = Dev::booted();
    let rd2 = pin_no(PortName::D, 2);
    assert_eq!(
        dev.request(
            1,
            Body::SetPinMode {
                pin: rd2,
                mode: PinMode::Output
            }
        ),
        Body::Ack
    );
    dev.keep_pins = true;
    dev.pins.clear();
    let sent = dev.cycles();
    let (replied, body) = dev.request_at(
        2,
        Body::DigitalWrite {
            pin: rd2,
            high: true,
        },
    );
    assert_eq!(body, Body::Ack);
    let edges: Vec<_> = dev
        .pins
        .iter()
        .filter(|e| e.pin == Pin::new(PortName::D, 2))
        .collect();
    assert_eq!(edges.len(), 1, "{edges:?}");
    assert!(edges[0].high && edges[0].cycle > sent + 5 * BYTE_CYCLES && edges[0].cycle < replied);
    assert!(dev.pin(PortName::D, 2));
    assert_eq!(
        dev.request(
            3,
            Body::DigitalWrite {
                pin: rd2,
                high: false
            }
        ),
        Body::Ack
    );
    assert!(!dev.pin(PortName::D, 2));
    // An input read back, both levels (RB7, with the pull-up mode PORTB has).
    let rb7 = pin_no(PortName::B, 7);
    assert_eq!(
        dev.request(
            4,
            Body::SetPinMode {
                pin: rb7,
                mode: PinMode::InputPullup
            }
        ),
        Body::Ack
    );
    for high in [true, false, true] {
        dev.set_pin(PortName::B, 7, high);
        assert_eq!(
            dev.request(5, Body::DigitalRead { pin: rb7 }),
            Body::DigitalValue { pin: rb7, high }
        );
    }
    // Not pins, the USART's, analog only.
    for pin in [0u8, 6, 7, 22, 23, 35, 255] {
        expect_error(
            dev.request(6, Body::DigitalWrite { pin, high: true }),
            ErrorCode::OutOfRange,
        );
        expect_error(
            dev.request(7, Body::DigitalRead { pin }),
            ErrorCode::OutOfRange,
        );
    }
    expect_error(
        dev.request(
            8,
            Body::SetPinMode {
                pin: 24,
                mode: PinMode::Analog,
            },
        ),
        ErrorCode::OutOfRange,
    );
    expect_error(
        dev.request(
            9,
            Body::SetPinMode {
                pin: 24,
                mode: PinMode::InputPullup,
            },
        ),
        ErrorCode::OutOfRange,
    );
    expect_error(
        dev.request(
            10,
            Body::SetPinMode {
                pin: 24,
                mode: PinMode::Pwm,
            },
        ),
        ErrorCode::OutOfRange,
    );
}

fn assert_servo(edges: &[PinEdge], pin: Pin, want_us: u64) {
    let p = pulses(edges, pin);
    assert!(p.len() >= 4, "pulses on {pin:?}: {p:?}");
    for w in p.windows(2) {
        assert!(
            (w[1].0 - w[0].0).abs_diff(20_000) <= 2,
            "frame of {} cycles",
            w[1].0 - w[0].0
        );
    }
    for &(_, width) in &p {
        assert!(
            width.abs_diff(want_us) <= 1,
            "pulse of {width} us on {pin:?}, want {want_us}"
        );
    }
}

#[test]
fn servo_pulses_have_their_width_in_a_20_ms_frame() {
    let (mut dev, _) = Dev::booted();
    let (rd0, rd1) = (pin_no(PortName::D, 0), pin_no(PortName::D, 1));
    let cfg = |pin| Body::ServoConfig {
        pin,
        min_pulse_us: 1_000,
        max_pulse_us: 2_000,
    };
    assert_eq!(dev.request(1, cfg(rd0)), Body::Ack);
    assert_eq!(
        dev.request(
            2,
            Body::ServoWrite {
                pin: rd0,
                value: ServoValue::Micros(1_500)
            }
        ),
        Body::Ack
    );
    assert_eq!(
        dev.request(
            3,
            Body::SetPinMode {
                pin: rd1,
                mode: PinMode::Servo
            }
        ),
        Body::Ack
    );
    assert_eq!(
        dev.request(
            4,
            Body::ServoWrite {
                pin: rd1,
                value: ServoValue::Micros(2_222)
            }
        ),
        Body::Ack
    );
    dev.run(25_000);
    dev.keep_pins = true;
    dev.run(120_000);
    assert_servo(&dev.pins, Pin::new(PortName::D, 0), 1_500);
    assert_servo(&dev.pins, Pin::new(PortName::D, 1), 2_222); // the Servo library's 544..2400
    for (angle, want) in [
        (0u8, 1_000u64),
        (90, 1_500),
        (180, 2_000),
        (45, 1_250),
        (1, 1_006),
    ] {
        assert_eq!(
            dev.request(
                5,
                Body::ServoWrite {
                    pin: rd0,
                    value: ServoValue::Angle(angle)
                }
            ),
            Body::Ack
        );
        dev.run(25_000);
        dev.pins.clear();
        dev.run(90_000);
        assert_servo(&dev.pins, Pin::new(PortName::D, 0), want);
    }
    dev.keep_pins = false;
    // Two slots on this chip: a third servo is Busy until one is detached.
    expect_error(
        dev.request(
            6,
            Body::SetPinMode {
                pin: 26,
                mode: PinMode::Servo,
            },
        ),
        ErrorCode::Busy,
    );
    assert_eq!(
        dev.request(
            7,
            Body::SetPinMode {
                pin: rd1,
                mode: PinMode::Output
            }
        ),
        Body::Ack
    );
    assert_eq!(
        dev.request(
            8,
            Body::SetPinMode {
                pin: 26,
                mode: PinMode::Servo
            }
        ),
        Body::Ack
    );
    expect_error(
        dev.request(
            9,
            Body::ServoWrite {
                pin: rd0,
                value: ServoValue::Angle(181),
            },
        ),
        ErrorCode::OutOfRange,
    );
    expect_error(
        dev.request(
            10,
            Body::ServoWrite {
                pin: rd0,
                value: ServoValue::Micros(999),
            },
        ),
        ErrorCode::OutOfRange,
    );
    expect_error(
        dev.request(
            11,
            Body::ServoWrite {
                pin: rd1,
                value: ServoValue::Micros(1_500),
            },
        ),
        ErrorCode::OutOfRange,
    );
    expect_error(
        dev.request(
            12,
            Body::ServoConfig {
                pin: 27,
                min_pulse_us: 2_000,
                max_pulse_us: 1_000,
            },
        ),
        ErrorCode::OutOfRange,
    );
    expect_error(
        dev.request(
            13,
            Body::ServoConfig {
                pin: 4,
                min_pulse_us: 1_000,
                max_pulse_us: 2_000,
            },
        ),
        ErrorCode::OutOfRange,
    );
}

#[test]
fn analog_write_is_ccp2_pwm_on_rc1() {
    let (mut dev, _) = Dev::booted();
    let rc1 = pin_no(PortName::C, 1);
    assert_eq!(
        dev.request(
            1,
            Body::AnalogWrite {
                pin: rc1,
                value: 64
            }
        ),
        Body::Ack
    );
    dev.run(5_000);
    dev.keep_pins = true;
    dev.run(20_000);
    let p = pulses(&dev.pins, Pin::new(PortName::C, 1));
    assert!(p.len() >= 15, "PWM pulses: {p:?}");
    for w in p.windows(2) {
        assert_eq!(w[1].0 - w[0].0, 1_024, "PWM period (PR2 255, 1:4)");
    }
    // High for duty / 256 of the period: 64 x 4 cycles.
    assert!(p.iter().all(|&(_, width)| width == 256), "{:?}", &p[..2]);
    expect_error(
        dev.request(
            2,
            Body::AnalogWrite {
                pin: rc1,
                value: 256,
            },
        ),
        ErrorCode::OutOfRange,
    );
    expect_error(
        dev.request(3, Body::AnalogWrite { pin: 18, value: 10 }),
        ErrorCode::OutOfRange,
    );
    // Full scale is a steady level.
    assert_eq!(
        dev.request(
            4,
            Body::AnalogWrite {
                pin: rc1,
                value: 255
            }
        ),
        Body::Ack
    );
    dev.run(2_000);
    dev.pins.clear();
    dev.run(10_000);
    assert!(
        dev.pins.iter().all(|e| e.pin != Pin::new(PortName::C, 1)),
        "no PWM edges at 255"
    );
    assert!(dev.pin(PortName::C, 1));
}

fn toggle(dev: &mut Dev, bit: u8, times: u32) {
    let mut level = dev.pin(PortName::B, bit);
    for _ in 0..times {
        level = !level;
        dev.set_pin(PortName::B, bit, level);
        dev.run(300);
    }
}

#[test]
fn encoders_count_edges_with_the_wheel_direction() {
    let (mut dev, _) = Dev::booted();
    toggle(&mut dev, 5, 37);
    toggle(&mut dev, 6, 12);
    let Body::Observation { encoders, .. } = dev.request(1, Body::Observe) else {
        panic!()
    };
    assert_eq!(encoders.as_slice(), &[37, 12]);
    // Turn left: the left wheel runs backwards, its edges count down.
    assert!(matches!(
        dev.request(2, Body::Act { action: 1 }),
        Body::ActDone { action: 1, .. }
    ));
    toggle(&mut dev, 5, 40);
    toggle(&mut dev, 6, 5);
    let Body::Observation { encoders, .. } = dev.request(3, Body::Observe) else {
        panic!()
    };
    assert_eq!(encoders.as_slice(), &[-3, 17]);
}

#[test]
fn observe_and_act_on_alices_pins() {
    let (mut dev, _) = Dev::booted();
    let volts = [0.4, 1.9, 3.1, 4.6];
    for (ch, v) in volts.iter().enumerate() {
        dev.set_adc(ch as u8, *v);
    }
    dev.run(50_000);
    let before = dev.cycles();
    let obs = dev.request(1, Body::Observe);
    let Body::Observation {
        millis,
        sensors,
        encoders,
    } = obs
    else {
        panic!("{obs:?}")
    };
    assert_eq!(sensors.len(), 4);
    for (s, v) in sensors.iter().zip(volts) {
        assert!(
            (f64::from(*s) - adc_counts(v)).abs() <= 1.0,
            "IR {s} for {v} V"
        );
    }
    assert_eq!(encoders.as_slice(), &[0, 0]);
    assert!(
        u64::from(millis) >= before / 1_000 && u64::from(millis) <= dev.cycles() / 1_000,
        "millis {millis}"
    );
    dev.keep_pins = true;
    // {left forward RB0, left backward RB1, right forward RB2, right backward RB3}; marker RB4.
    let table = [
        (0u8, [true, false, true, false]),
        (1, [false, true, true, false]),
        (2, [true, false, false, true]),
        (3, [false; 4]),
    ];
    let mut marker = dev.pin(PortName::B, 4);
    for (action, levels) in table {
        let before: [bool; 4] = std::array::from_fn(|b| dev.pin(PortName::B, b as u8));
        dev.pins.clear();
        let (at, body) = dev.request_at(10 + action, Body::Act { action });
        let Body::ActDone { action: a, millis } = body else {
            panic!("{body:?}")
        };
        assert_eq!(a, action);
        assert!(
            u64::from(millis) <= at / 1_000 && u64::from(millis) + 12 >= at / 1_000,
            "ActDone millis {millis}, reply at {at}"
        );
        let now: Vec<bool> = (0..4).map(|b| dev.pin(PortName::B, b)).collect();
        assert_eq!(now, levels, "action {action}");
        let marks: Vec<_> = dev
            .pins
            .iter()
            .filter(|e| e.pin == Pin::new(PortName::B, 4))
            .collect();
        assert_eq!(marks.len(), 1, "one step-marker edge per Act");
        marker = !marker;
        assert_eq!(marks[0].high, marker);
        // A wheel never has both bridge inputs high, not even between two writes.
        let mut lv = before;
        for e in dev
            .pins
            .iter()
            .filter(|e| e.pin.port == PortName::B && e.pin.bit < 4)
        {
            lv[usize::from(e.pin.bit)] = e.high;
            let shoot_through = (lv[0] && lv[1]) || (lv[2] && lv[3]);
            assert!(!shoot_through, "shoot-through at {}", e.cycle);
        }
    }
    expect_error(
        dev.request(20, Body::Act { action: 4 }),
        ErrorCode::OutOfRange,
    );
}

#[test]
fn alice_in_the_x_maze_moves_as_act_says() {
    let mut dev = Dev::with_alice(MazeKind::X, 3);
    let boot = dev.wait_frame(HZ).expect("Identity");
    assert!(boot.msg.is_ok());
    let metrics =
        |dev: &Dev| -> HashMap<&'static str, f64> { dev.alice().metrics().into_iter().collect() };
    let start = metrics(&dev);
    let Body::Observation { sensors: s0, .. } = dev.request(1, Body::Observe) else {
        panic!()
    };
    assert!(matches!(
        dev.request(2, Body::Act { action: 0 }),
        Body::ActDone { action: 0, .. }
    ));
    dev.run(HZ); // one second straight ahead: 40 mm
    let m = metrics(&dev);
    let moved = m["y_mm"] - start["y_mm"];
    assert!(
        (38.0..41.5).contains(&moved),
        "{moved} mm in a second: {m:?}"
    );
    assert!(matches!(
        dev.request(3, Body::Act { action: 1 }),
        Body::ActDone { action: 1, .. }
    ));
    dev.run(HZ / 2);
    let m2 = metrics(&dev);
    assert!(m2["spin_s"] > 0.45, "turning on the spot: {m2:?}");
    assert!(
        (m2["y_mm"] - m["y_mm"]).abs() < 2.0,
        "no forward motion while spinning: {m2:?}"
    );
    assert!(matches!(
        dev.request(4, Body::Act { action: 3 }),
        Body::ActDone { action: 3, .. }
    ));
    let Body::Observation { sensors: s1, .. } = dev.request(5, Body::Observe) else {
        panic!()
    };
    assert_ne!(s0, s1, "the IR readings follow the robot");
    // The world counts the firmware's step marker: one toggle per Act.
    assert_eq!(metrics(&dev)["steps"], 3.0);
}

#[test]
fn capability_reply_lists_every_pin() {
    let (mut dev, _) = Dev::booted();
    let Body::CapabilityReply { pin_modes } = dev.request(1, Body::CapabilityQuery) else {
        panic!()
    };
    assert_eq!(pin_modes.len(), 35);
    let digital = pin_caps::INPUT | pin_caps::OUTPUT | pin_caps::SERVO;
    assert_eq!(
        &pin_modes[..8],
        &[
            pin_caps::ANALOG,
            pin_caps::ANALOG,
            pin_caps::ANALOG,
            pin_caps::ANALOG,
            pin_caps::INPUT | pin_caps::OUTPUT,
            pin_caps::ANALOG,
            0,
            0
        ]
    );
    assert_eq!(pin_modes[8], digital | pin_caps::INPUT_PULLUP, "RB0");
    assert_eq!(pin_modes[17], digital | pin_caps::PWM, "RC1");
    assert_eq!(&pin_modes[22..24], &[0, 0], "RC6 / RC7 are the USART's");
    assert_eq!(pin_modes[24], digital, "RD0");
    assert_eq!(pin_modes[34], digital | pin_caps::ANALOG, "RE2 / AN7");
}

#[test]
fn analog_and_digital_reports_at_the_sampling_interval() {
    let (mut dev, _) = Dev::booted();
    dev.set_adc(1, 2.0);
    assert_eq!(
        dev.request(1, Body::SamplingInterval { interval_ms: 50 }),
        Body::Ack
    );
    assert_eq!(
        dev.request(
            2,
            Body::ReportAnalog {
                channel: 1,
                enable: true
            }
        ),
        Body::Ack
    );
    assert_eq!(
        dev.request(
            3,
            Body::ReportDigital {
                port: 3,
                enable: true
            }
        ),
        Body::Ack
    );
    dev.run(500_000);
    let reports: Vec<_> = dev.reports.drain(..).chain(dev.inbox.drain(..)).collect();
    let analog: Vec<_> = reports
        .iter()
        .filter(|r| {
            matches!(
                r.msg,
                Ok(Envelope {
                    body: Body::AnalogValue { .. },
                    ..
                })
            )
        })
        .collect();
    assert!(
        (9..=11).contains(&analog.len()),
        "{} analog reports in 500 ms at 50 ms",
        analog.len()
    );
    for w in analog.windows(2) {
        assert!(
            (w[1].cycle - w[0].cycle).abs_diff(50_000) <= 2_000,
            "report spacing {}",
            w[1].cycle - w[0].cycle
        );
    }
    for r in &analog {
        let Ok(Envelope {
            body: Body::AnalogValue { channel, value },
            ..
        }) = &r.msg
        else {
            unreachable!()
        };
        assert_eq!(*channel, 1);
        assert!((f64::from(*value) - adc_counts(2.0)).abs() <= 1.0);
    }
    let port: Vec<_> = reports
        .iter()
        .filter(|r| {
            matches!(
                r.msg,
                Ok(Envelope {
                    body: Body::DigitalPortValue { .. },
                    ..
                })
            )
        })
        .collect();
    assert_eq!(port.len(), 1, "unchanged port reported once: {port:?}");
    let rd4 = pin_no(PortName::D, 4);
    assert_eq!(
        dev.request(
            4,
            Body::SetPinMode {
                pin: rd4,
                mode: PinMode::Output
            }
        ),
        Body::Ack
    );
    assert_eq!(
        dev.request(
            5,
            Body::DigitalWrite {
                pin: rd4,
                high: true
            }
        ),
        Body::Ack
    );
    dev.run(60_000);
    assert_eq!(
        dev.request(
            6,
            Body::ReportAnalog {
                channel: 1,
                enable: false
            }
        ),
        Body::Ack
    );
    let seen: Vec<Envelope> = dev
        .reports
        .drain(..)
        .chain(dev.inbox.drain(..))
        .filter_map(|r| r.msg.ok())
        .collect();
    assert!(
        seen.iter().any(|e| e.body
            == Body::DigitalPortValue {
                port: 3,
                levels: 1 << 4
            }),
        "RD4 high reported: {seen:?}"
    );
    dev.run(200_000);
    let after: Vec<_> = dev.inbox.drain(..).collect();
    assert!(
        after.is_empty(),
        "reports after ReportAnalog off, with no pin change: {after:?}"
    );
    expect_error(
        dev.request(7, Body::SamplingInterval { interval_ms: 39 }),
        ErrorCode::OutOfRange,
    );
    expect_error(
        dev.request(
            8,
            Body::ReportDigital {
                port: 5,
                enable: true,
            },
        ),
        ErrorCode::OutOfRange,
    );
    expect_error(
        dev.request(
            9,
            Body::ReportAnalog {
                channel: 8,
                enable: true,
            },
        ),
        ErrorCode::OutOfRange,
    );
}

/// The counters io-server keeps (firmware/io-server/counters.h), read through RewardStatsRead.
fn counters(dev: &mut Dev) -> Vec<u16> {
    let Body::RewardStats {
        first_minute,
        total_minutes,
        sums,
    } = dev.request(200, Body::RewardStatsRead { first_minute: 0 })
    else {
        panic!("no counters")
    };
    assert_eq!((first_minute, total_minutes), (0, 11));
    sums.iter().map(|s| *s as u16).collect()
}

#[test]
fn every_error_code_and_its_counter() {
    let (mut dev, _) = Dev::booted();
    // BadCrc: a good frame with one CRC byte changed (kept non-zero, so COBS stays valid).
    let mut wire = [0u8; 64];
    let n = tether_protocol::encode(
        &Envelope {
            seq: 9,
            body: Body::Observe,
        },
        &mut wire,
    )
    .expect("encodes");
    wire[n - 2] = if wire[n - 2] == 0xFF {
        0x01
    } else {
        wire[n - 2] + 1
    };
    dev.send_raw(&wire[..n]);
    let r = dev.wait_frame(HZ).expect("reply").msg.expect("decodable");
    assert_eq!(
        r,
        Envelope {
            seq: 0,
            body: Body::Error {
                code: ErrorCode::BadCrc
            }
        }
    );
    let mut raw = [0u8; 64];
    // Undecodable: SetPinMode with mode 9 (CRC good: the seq is trusted), bytes left over, too short.
    let n = encode_raw(&[21, 6, 2, 9], &mut raw).expect("frames");
    dev.send_raw(&raw[..n]);
    assert_eq!(
        dev.wait_frame(HZ).expect("reply").msg,
        Ok(Envelope {
            seq: 21,
            body: Body::Error {
                code: ErrorCode::Undecodable
            }
        })
    );
    let n = encode_raw(&[22, 21, 0], &mut raw).expect("frames");
    dev.send_raw(&raw[..n]);
    assert_eq!(
        dev.wait_frame(HZ).expect("reply").msg,
        Ok(Envelope {
            seq: 22,
            body: Body::Error {
                code: ErrorCode::Undecodable
            }
        })
    );
    dev.send_raw(&[0x02, 0x07, 0x00]);
    assert_eq!(
        dev.wait_frame(HZ).expect("reply").msg,
        Ok(Envelope {
            seq: 0,
            body: Body::Error {
                code: ErrorCode::Undecodable
            }
        })
    );
    // UnknownMessage: past the table, a device -> host variant, a learner command.
    let n = encode_raw(&[23, 40], &mut raw).expect("frames");
    dev.send_raw(&raw[..n]);
    assert_eq!(
        dev.wait_frame(HZ).expect("reply").msg,
        Ok(Envelope {
            seq: 23,
            body: Body::Error {
                code: ErrorCode::UnknownMessage
            }
        })
    );
    expect_error(dev.request(24, Body::Ack), ErrorCode::UnknownMessage);
    let params = LearnParams {
        states: 15,
        actions: 3,
        q_init: 0,
        q_max: 240,
        theta_q: 100,
        v_high: 64,
        gamma_high: 2,
        v_low: 32,
        gamma_low: 1,
        period_ms: 200,
        seed: 1,
    };
    expect_error(
        dev.request(25, Body::LearnStart { params }),
        ErrorCode::UnknownMessage,
    );
    // OutOfRange (twice).
    expect_error(
        dev.request(26, Body::AnalogWrite { pin: 4, value: 10 }),
        ErrorCode::OutOfRange,
    );
    expect_error(
        dev.request(27, Body::Act { action: 9 }),
        ErrorCode::OutOfRange,
    );
    // Busy: a third servo while two are attached.
    assert_eq!(
        dev.request(
            28,
            Body::SetPinMode {
                pin: 24,
                mode: PinMode::Servo
            }
        ),
        Body::Ack
    );
    assert_eq!(
        dev.request(
            29,
            Body::SetPinMode {
                pin: 25,
                mode: PinMode::Servo
            }
        ),
        Body::Ack
    );
    expect_error(
        dev.request(
            30,
            Body::SetPinMode {
                pin: 26,
                mode: PinMode::Servo,
            },
        ),
        ErrorCode::Busy,
    );
    // TooLong: 40 bytes before the delimiter, more than the 24 decoded bytes the decoder holds.
    let mut long = vec![0x11u8; 40];
    long.push(0);
    dev.send_raw(&long);
    assert_eq!(
        dev.wait_frame(HZ).expect("reply").msg,
        Ok(Envelope {
            seq: 0,
            body: Body::Error {
                code: ErrorCode::TooLong
            }
        })
    );
    // A stray delimiter gets no reply, only a count.
    dev.send_raw(&[0, 0]);
    dev.run(20_000);
    assert!(
        dev.inbox.is_empty(),
        "no reply to empty frames: {:?}",
        dev.inbox
    );
    assert!(matches!(
        dev.request(31, Body::Ping { host_time_us: 1 }),
        Body::Pong { .. }
    ));
    let c = counters(&mut dev);
    // bad CRC, undecodable, unknown, out of range, busy, too long, empty, ring full, overrun, frame
    // error, requests answered (the boot Identity is not a request).
    assert_eq!(&c[..10], &[1, 3, 3, 2, 1, 1, 2, 0, 0, 0], "counters {c:?}");
    assert_eq!(c[10], 3, "good requests answered before the read: {c:?}");
}

#[test]
fn garbage_is_counted_and_dropped() {
    let (mut dev, _) = Dev::booted();
    let mut rng = Rng::new(7);
    let mut sent = 0;
    // 20,000 random bytes in bursts a host might send, with good requests in between.
    for burst in 0..40u8 {
        let bytes: Vec<u8> = (0..500).map(|_| (rng.next_u64() & 0xFF) as u8).collect();
        dev.send_raw(&bytes);
        sent += bytes.len();
        while dev.pic().uart_input_pending() > 0 {
            dev.run(10_000);
        }
        dev.send_raw(&[0]);
        dev.run(30_000);
        dev.inbox.clear();
        let body = dev.request(
            burst,
            Body::Ping {
                host_time_us: u32::from(burst),
            },
        );
        assert!(
            matches!(body, Body::Pong { host_time_us, .. } if host_time_us == u32::from(burst)),
            "{body:?}"
        );
    }
    let c = counters(&mut dev);
    let errors: u32 = c[..7].iter().map(|&v| u32::from(v)).sum();
    println!(
        "{sent} garbage bytes: counters {c:?}, stack peak {} of 8",
        dev.max_stack
    );
    assert!(errors > 50, "bad frames counted: {c:?}");
    assert_eq!(dev.boots(), 1, "no restart");
    assert_eq!(dev.pic().watchdog_resets(), 0);
}

#[test]
fn receive_path_keeps_up_with_19200_baud() {
    let (mut dev, _) = Dev::booted();
    let mut cycles = Vec::new();
    for seed in 0..6u32 {
        // Frames of 9 to 12 bytes: every byte goes through cq_rx_byte.
        let body = match seed % 3 {
            0 => Body::Ping {
                host_time_us: seed.wrapping_mul(0x9E37_79B9),
            },
            1 => Body::ServoConfig {
                pin: 24,
                min_pulse_us: 1_000 + seed as u16,
                max_pulse_us: 2_000,
            },
            _ => Body::SetPinMode {
                pin: 26,
                mode: PinMode::Output,
            },
        };
        dev.send(&Envelope {
            seq: seed as u8,
            body,
        });
        cycles.extend(dev.function_cycles("cq_rx_byte", 7));
        assert!(dev.wait_frame(HZ).is_some(), "a reply");
    }
    cycles.sort_unstable();
    let (median, max) = (cycles[cycles.len() / 2], cycles[cycles.len() - 1]);
    // The receive interrupt's share of each byte, and the timer's (once per servo interval).
    let (uart_isr, timer_isr) = dev.isr_cycles(40);
    println!(
        "cq_rx_byte: {} / {median} / {max} cycles (min / median / max of {}, interrupts that land inside included); \
         receive interrupt {} / {} cycles, timer interrupt {} / {} (min / max); stack peak {} of 8",
        cycles[0],
        cycles.len(),
        uart_isr.iter().min().unwrap_or(&0),
        uart_isr.iter().max().unwrap_or(&0),
        timer_isr.iter().min().unwrap_or(&0),
        timer_isr.iter().max().unwrap_or(&0),
        dev.max_stack
    );
    let uart_max = *uart_isr.iter().max().expect("receive interrupts seen");
    let decode_max = *cycles
        .iter()
        .filter(|&&c| c < 300)
        .max()
        .expect("samples with no interrupt inside");
    // A byte's decode and its interrupt fit the 520 cycles the next byte takes to arrive, with room.
    assert!(
        decode_max + uart_max < BYTE_CYCLES * 3 / 4,
        "decode {decode_max} + interrupt {uart_max} cycles a byte"
    );
    // The worst sample is one with the timer's interrupt inside; that one is once per 20 ms frame
    // and servo pulse, and the ring takes up the slack.
    assert!(max < 2 * BYTE_CYCLES, "a received byte costs {max} cycles");
}

/// Runs tools/gpsim-usart on the committed image's .cod up to `symbol`: (cycles, TXREG bytes).
fn gpsim_to(symbol: &str) -> (u64, Vec<u8>) {
    let root = tether_tests::repo_root();
    let out = std::process::Command::new(root.join("tools/gpsim-usart"))
        .arg(root.join("firmware/images/pic16f877/io-server-alice.cod"))
        .arg(symbol)
        .output()
        .expect("tools/gpsim-usart runs (gpsim installed?)");
    assert!(
        out.status.success(),
        "gpsim: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    let err = String::from_utf8_lossy(&out.stderr);
    let cycles = err
        .lines()
        .find_map(|l| {
            l.strip_prefix("gpsim: ")?
                .split_whitespace()
                .next()?
                .parse()
                .ok()
        })
        .unwrap_or_else(|| panic!("no cycle count from gpsim: {err}"));
    (cycles, out.stdout)
}

#[test]
#[ignore = "oracle: gpsim"]
fn boot_agrees_with_gpsim_to_the_cycle() {
    // Start-up, the board set-up and the boot Identity built and encoded (table-driven encoder, CRC,
    // COBS): pure CPU work, the same cycle in both emulators.
    let (g_send, _) = gpsim_to("_cq_send");
    let mut dev = Dev::new();
    let at = dev.symbol("_cq_send") as u16;
    assert_eq!(
        dev.pic_mut().run_until_pc(at, HZ).expect("runs"),
        tether_emulator::pic14::RunStop::PcReached
    );
    let ours = dev.cycles();
    println!("first entry of cq_send: tether {ours} cycles, gpsim {g_send}");
    assert_eq!(ours, g_send, "cycles to the first cq_send");
    // Then the frame goes out through the USART, polled on TXIF, until the main loop's first
    // report poll: the same bytes handed to TXREG.
    let (g_poll, g_bytes) = gpsim_to("_io_reports_poll");
    let at = dev.symbol("_io_reports_poll") as u16;
    assert_eq!(
        dev.pic_mut().run_until_pc(at, HZ).expect("runs"),
        tether_emulator::pic14::RunStop::PcReached
    );
    let ours_poll = dev.cycles();
    dev.run(5_000); // the last bytes leave the shift register
    let boot = dev.wait_frame(HZ).expect("the boot Identity");
    println!("first entry of io_reports_poll: tether {ours_poll} cycles, gpsim {g_poll}");
    assert_eq!(boot.bytes, g_bytes, "the bytes written to TXREG");
    // Polling TXIF, tether writes each byte a bit time later than gpsim: the byte waiting in TXREG
    // moves into the TSR (TXIF) when the previous stop bit has been transmitted (datasheet 10.2.1,
    // tether), not when it begins (gpsim 0.31), 52 cycles at 19200 baud; less gpsim's later shift clock
    // (its BRG restarts at SPEN, tether's at the SPBRG write) and the TXIF loop's 3-cycle turns: 45
    // (emulator/tests/pic_corpus/PROVENANCE.md, case 2). Everything before the first byte agrees to the
    // cycle (above).
    assert_eq!(
        ours_poll as i64 - g_poll as i64,
        TX_POLL_BEHIND_GPSIM,
        "tether {ours_poll}, gpsim {g_poll}"
    );
}

/// Cycles tether reaches io-server's first report poll after gpsim: the TXIF case above.
const TX_POLL_BEHIND_GPSIM: i64 = 45;

/// Cycles io-server spends per request kind (the figures of docs/BENCHMARKS.md, "io-server on the
/// PIC16F877"): `answer` from entering `io_answer` (the request decoded) to entering `cq_send` (the
/// reply encoded, CRC and COBS next); `turnaround` from the end of the request's last byte to the
/// start of the reply's first. `cargo test -p tether-tests --test io_server_pic -- --nocapture
/// cycles_per_request` prints the table.
#[test]
fn cycles_per_request_kind() {
    let (mut dev, _) = Dev::booted();
    assert_eq!(
        dev.request(
            1,
            Body::ServoConfig {
                pin: 24,
                min_pulse_us: 1_000,
                max_pulse_us: 2_000
            }
        ),
        Body::Ack
    );
    let requests = [
        ("IdentityRequest", Body::IdentityRequest),
        (
            "Ping",
            Body::Ping {
                host_time_us: 123_456_789,
            },
        ),
        (
            "SetPinMode",
            Body::SetPinMode {
                pin: 26,
                mode: PinMode::Output,
            },
        ),
        (
            "DigitalWrite",
            Body::DigitalWrite {
                pin: 26,
                high: true,
            },
        ),
        ("DigitalRead", Body::DigitalRead { pin: 27 }),
        ("AnalogRead", Body::AnalogRead { channel: 2 }),
        (
            "AnalogWrite",
            Body::AnalogWrite {
                pin: 17,
                value: 100,
            },
        ),
        (
            "SamplingInterval",
            Body::SamplingInterval { interval_ms: 100 },
        ),
        (
            "ServoConfig",
            Body::ServoConfig {
                pin: 25,
                min_pulse_us: 1_000,
                max_pulse_us: 2_000,
            },
        ),
        (
            "ServoWrite (angle)",
            Body::ServoWrite {
                pin: 24,
                value: ServoValue::Angle(90),
            },
        ),
        ("CapabilityQuery", Body::CapabilityQuery),
        ("Observe", Body::Observe),
        ("Act", Body::Act { action: 0 }),
        ("RewardStatsRead", Body::RewardStatsRead { first_minute: 0 }),
        ("Act (out of range)", Body::Act { action: 9 }),
    ];
    let answer = dev.symbol("_io_answer") as u16;
    let send = dev.symbol("_cq_send") as u16;
    println!("| request | bytes in | bytes out | answer (cycles) | turnaround (cycles) |");
    println!("|---|---:|---:|---:|---:|");
    for (i, (name, body)) in requests.into_iter().enumerate() {
        dev.run(30_000);
        dev.inbox.clear();
        let mut wire = [0u8; tether_protocol::MAX_FRAME];
        let n = tether_protocol::encode(
            &Envelope {
                seq: 10 + i as u8,
                body: body.clone(),
            },
            &mut wire,
        )
        .expect("encodes");
        let t0 = dev.cycles();
        dev.send_raw(&wire[..n]);
        let pic = dev.pic_mut();
        assert_eq!(
            pic.run_until_pc(answer, t0 + HZ).expect("runs"),
            tether_emulator::pic14::RunStop::PcReached,
            "{name}"
        );
        let c0 = pic.cycles();
        assert_eq!(
            pic.run_until_pc(send, t0 + HZ).expect("runs"),
            tether_emulator::pic14::RunStop::PcReached,
            "{name}"
        );
        let c1 = pic.cycles();
        let reply = dev.wait_frame(HZ).expect("a reply");
        let first = reply.cycle - (reply.bytes.len() as u64 - 1) * BYTE_CYCLES - BYTE_CYCLES;
        let turnaround = first.saturating_sub(t0 + n as u64 * BYTE_CYCLES);
        println!(
            "| {name} | {n} | {} | {} | {turnaround} |",
            reply.bytes.len(),
            c1 - c0
        );
        // Handled well inside a 20 ms servo frame, the ADC's conversions included.
        assert!(c1 - c0 < 20_000, "{name}: {} cycles", c1 - c0);
    }
}

fn frame(seq: u8, body: Body) -> Vec<u8> {
    let mut wire = [0u8; tether_protocol::MAX_FRAME];
    let n = tether_protocol::encode(&Envelope { seq, body }, &mut wire).expect("encodes");
    wire[..n].to_vec()
}

#[test]
fn back_to_back_requests_wait_in_the_ring_while_replies_go_out() {
    let (mut dev, _) = Dev::booted();
    // Three Pings hard on the heels of an Act: their 30 bytes arrive while the device is still
    // answering, and wait in the 32-byte receive ring.
    let mut burst = frame(1, Body::Act { action: 3 });
    for seq in 2..5 {
        burst.extend(frame(
            seq,
            Body::Ping {
                host_time_us: u32::from(seq),
            },
        ));
    }
    dev.send_raw(&burst);
    dev.run(200_000);
    let seqs: Vec<u8> = dev
        .inbox
        .drain(..)
        .map(|r| r.msg.expect("decodable").seq)
        .collect();
    assert_eq!(seqs, [1, 2, 3, 4]);
    assert_eq!(counters(&mut dev)[7], 0, "nothing lost to a full ring");
}

#[test]
fn a_flood_loses_bytes_counted_and_the_device_recovers() {
    let (mut dev, _) = Dev::booted();
    // 20 IdentityRequests back to back (120 bytes in 62 ms) ask for 720 bytes (375 ms) of replies:
    // the ring overflows while the device sends, and what it cannot keep is dropped and counted.
    let mut flood = Vec::new();
    for seq in 0..20 {
        flood.extend(frame(seq, Body::IdentityRequest));
    }
    dev.send_raw(&flood);
    dev.run(1_000_000);
    let replies: Vec<_> = dev.inbox.drain(..).collect();
    assert!(
        replies.len() < 20,
        "all 20 answered: the ring never overflowed?"
    );
    assert!(replies.iter().all(|r| r.msg.is_ok()), "every reply decodes");
    dev.send_raw(&[0]);
    dev.run(20_000);
    dev.inbox.clear();
    let c = counters(&mut dev);
    assert!(c[7] > 0, "bytes lost to the full ring are counted: {c:?}");
    println!(
        "flood: {} of 20 Identity requests answered, {} bytes lost to the full ring, counters {c:?}",
        replies.len(),
        c[7]
    );
    assert!(matches!(
        dev.request(99, Body::Ping { host_time_us: 5 }),
        Body::Pong {
            host_time_us: 5,
            ..
        }
    ));
    assert_eq!(dev.boots(), 1);
}

/// A request of a random kind with random field values (in range or not).
fn random_request(rng: &mut Rng) -> Body {
    let r = |rng: &mut Rng, n: u64| rng.next_u64() % n;
    let pin = |rng: &mut Rng| (rng.next_u64() % 40) as u8;
    match r(rng, 16) {
        0 => Body::IdentityRequest,
        1 => Body::Ping {
            host_time_us: rng.next_u64() as u32,
        },
        2 => Body::SetPinMode {
            pin: pin(rng),
            mode: [
                PinMode::Input,
                PinMode::Output,
                PinMode::Analog,
                PinMode::Pwm,
                PinMode::Servo,
                PinMode::InputPullup,
            ][r(rng, 6) as usize],
        },
        3 => Body::DigitalWrite {
            pin: pin(rng),
            high: r(rng, 2) == 1,
        },
        4 => Body::DigitalRead { pin: pin(rng) },
        5 => Body::AnalogWrite {
            pin: pin(rng),
            value: r(rng, 300) as u16,
        },
        6 => Body::AnalogRead {
            channel: r(rng, 10) as u8,
        },
        7 => Body::ReportAnalog {
            channel: r(rng, 10) as u8,
            enable: false,
        },
        8 => Body::ReportDigital {
            port: r(rng, 7) as u8,
            enable: false,
        },
        9 => Body::SamplingInterval {
            interval_ms: r(rng, 200) as u16,
        },
        10 => Body::ServoConfig {
            pin: pin(rng),
            min_pulse_us: r(rng, 3_500) as u16,
            max_pulse_us: r(rng, 3_500) as u16,
        },
        11 => Body::ServoWrite {
            pin: pin(rng),
            value: if r(rng, 2) == 0 {
                ServoValue::Angle(r(rng, 256) as u8)
            } else {
                ServoValue::Micros(r(rng, 4_000) as u16)
            },
        },
        12 => Body::CapabilityQuery,
        13 => Body::Observe,
        14 => Body::Act {
            action: r(rng, 6) as u8,
        },
        _ => Body::RewardStatsRead {
            first_minute: r(rng, 14) as u16,
        },
    }
}

#[test]
fn random_requests_and_broken_frames_leave_it_answering() {
    let (mut dev, _) = Dev::booted();
    let mut rng = Rng::new(11);
    let mut answered = 0;
    for i in 0..3_000u32 {
        let seq = (i % 250) as u8 + 1;
        let mut wire = frame(seq, random_request(&mut rng));
        let kind = rng.next_u64() % 8;
        if kind == 0 && wire.len() > 3 {
            // Corrupted: one byte changed (the reply is an Error, or nothing for a lost delimiter).
            let at = (rng.next_u64() % (wire.len() as u64 - 1)) as usize;
            wire[at] ^= 1 << (rng.next_u64() % 8);
            dev.send_raw(&wire);
            dev.send_raw(&[0]);
            dev.run(60_000);
            dev.inbox.clear();
            continue;
        }
        if kind == 1 {
            // Oversize: 30 to 90 non-zero bytes, then the delimiter.
            let n = 30 + (rng.next_u64() % 60) as usize;
            let long: Vec<u8> = (0..n)
                .map(|_| (rng.next_u64() % 255) as u8 + 1)
                .chain([0])
                .collect();
            dev.send_raw(&long);
            let r = dev.wait_frame(HZ).expect("a reply to an oversize frame");
            assert_eq!(
                r.msg,
                Ok(Envelope {
                    seq: 0,
                    body: Body::Error {
                        code: ErrorCode::TooLong
                    }
                })
            );
            dev.run(10_000);
            dev.inbox.clear();
            continue;
        }
        dev.send_raw(&wire);
        let reply = dev
            .wait_frame(HZ)
            .unwrap_or_else(|| panic!("no reply to request {i}"));
        let env = reply.msg.expect("a decodable reply");
        assert_eq!(env.seq, seq, "request {i}: {:?}", env.body);
        answered += 1;
    }
    let c = counters(&mut dev);
    println!(
        "3,000 frames: {answered} valid requests answered, counters {c:?}, stack peak {} of 8",
        dev.max_stack
    );
    assert_eq!(dev.boots(), 1, "no restart");
    assert_eq!(c[7], 0, "nothing lost to the ring, one request at a time");
}

#[test]
fn it_starts_right_whatever_ram_holds_at_power_on() {
    // sdcc's pic14 start-up copies initial values and clears nothing else: whatever the firmware
    // needs at zero it must set itself. Power-on RAM is undefined; try constant and seeded patterns.
    for pattern in [
        PowerOnRam::Fill(0xFF),
        PowerOnRam::Fill(0xA5),
        PowerOnRam::Seeded(1),
        PowerOnRam::Seeded(0xDEAD_BEEF),
    ] {
        let mut dev = Dev::with_ram(pattern);
        let boot = dev.wait_frame(HZ).expect("Identity after reset");
        let env = boot.msg.expect("decodable");
        assert_eq!(env.seq, 0);
        expect_identity(&env.body);
        // No reports were asked for: none come.
        dev.run(300_000);
        assert!(dev.inbox.is_empty(), "{pattern}: {:?}", dev.inbox);
        assert_eq!(
            &counters(&mut dev)[..10],
            &[0; 10],
            "{pattern}: counters start at 0"
        );
        // The clock starts at reset, and the step marker toggles from low.
        let Body::Pong { device_time_us, .. } = dev.request(1, Body::Ping { host_time_us: 0 })
        else {
            panic!()
        };
        assert!(
            u64::from(device_time_us) <= dev.cycles(),
            "{pattern}: {device_time_us} us at {}",
            dev.cycles()
        );
        assert!(
            !dev.pin(PortName::B, 4),
            "{pattern}: marker low after reset"
        );
        // Each Act its own seq: a repeated seq would be a retry, answered without acting.
        for (seq, high) in [(2, true), (4, false), (5, true)] {
            assert!(matches!(
                dev.request(seq, Body::Act { action: 3 }),
                Body::ActDone { .. }
            ));
            assert_eq!(
                dev.pin(PortName::B, 4),
                high,
                "{pattern}: the marker toggles"
            );
        }
        let Body::Observation { encoders, .. } = dev.request(3, Body::Observe) else {
            panic!()
        };
        assert_eq!(encoders.as_slice(), &[0, 0], "{pattern}");
        // A servo's frame runs from a clean state.
        assert_eq!(
            dev.request(
                4,
                Body::ServoConfig {
                    pin: 24,
                    min_pulse_us: 1_000,
                    max_pulse_us: 2_000
                }
            ),
            Body::Ack
        );
        dev.run(25_000);
        dev.keep_pins = true;
        dev.run(90_000);
        assert_servo(&dev.pins, Pin::new(PortName::D, 0), 1_500);
    }
}

#[test]
fn a_repeated_act_with_its_seq_is_answered_without_acting() {
    // The wire's exactly-once rule (tether-protocol's message docs, "Retries"), in io_core.c.
    let (mut dev, _) = Dev::booted();
    let mut marker = dev.pin(PortName::B, 4);
    let mut act = |dev: &mut Dev, seq: u8, toggles: bool, what: &str| {
        let reply = dev.request(seq, Body::Act { action: 3 });
        assert!(
            matches!(reply, Body::ActDone { action: 3, .. }),
            "{what}: {reply:?}"
        );
        let now = dev.pin(PortName::B, 4);
        assert_eq!(now != marker, toggles, "{what}: the step marker");
        marker = now;
    };
    act(&mut dev, 7, true, "first Act");
    act(&mut dev, 7, false, "its retry");
    act(&mut dev, 7, false, "a second retry");
    act(&mut dev, 8, true, "the next Act");
    assert!(matches!(
        dev.request(9, Body::Ping { host_time_us: 1 }),
        Body::Pong { .. }
    ));
    act(&mut dev, 8, true, "an Act with an old seq after a Ping");
    expect_error(
        dev.request(10, Body::Act { action: 4 }),
        ErrorCode::OutOfRange,
    );
    act(&mut dev, 8, true, "after a refused Act");
    act(&mut dev, 0, true, "seq 0");
    act(&mut dev, 0, true, "seq 0 again: never remembered");
}

#[test]
fn device_time_never_goes_back_while_servos_change() {
    // The seeded mix that shows it: servos on port D attached, detached and moved, Pings between.
    // Each Pong is compared with the one before. It once fell 65,536 us behind at request 1,410: the
    // emulator missed CCP1's compare match when TMR2 (the RC1 PWM's period) matched in the same
    // cycle, so TMR1 ran a whole roll-over past it (emulator/src/pic14/io.rs reschedule_timers12).
    let (mut dev, _) = Dev::booted();
    let mut rng = Rng::new(5);
    let mut last = 0u32;
    let mut seq = 1u8;
    for i in 0..3_000 {
        seq = seq.wrapping_add(1).max(1);
        let pin = 24 + rng.below(3) as u8;
        let body = match rng.below(5) {
            0 => Body::SetPinMode {
                pin,
                mode: PinMode::Servo,
            },
            1 => Body::SetPinMode {
                pin,
                mode: PinMode::Output,
            },
            2 => Body::ServoWrite {
                pin,
                value: ServoValue::Micros(544 + rng.below(1_857) as u16),
            },
            _ => Body::Ping { host_time_us: 0 },
        };
        let (at, reply) = dev.request_at(seq, body);
        if let Body::Pong { device_time_us, .. } = reply {
            assert!(
                device_time_us >= last,
                "request {i}: device time {device_time_us} us after {last} us, at cycle {at}"
            );
            last = device_time_us;
        }
        dev.run(rng.below(30_000));
    }
}
