//! The committed io-server-firmata image (firmware/images/atmega328p/io-server-firmata.elf) in the
//! emulated ATmega328P, spoken to in Firmata 2.5 with tether-protocol's parser and encoder: the
//! boot reports, the queries, analog reporting of a voltage the test sets, and servo pulses
//! measured on the pin.

mod firmata_dev;

use firmata_dev::{FirmataDev, SECOND, adc_counts, pulse_widths_us};
use tether_protocol::firmata::{Message, PinMode};

/// Servo range the tests configure (the Arduino Servo library's default).
const SERVO_MIN_US: u16 = 544;
const SERVO_MAX_US: u16 = 2400;
/// A pulse's edges come at the servo interrupt's latency, which depends on the instruction the
/// core is in (and any interrupts-off section): io-server's tests allow the same 2 us.
const SERVO_TOLERANCE_US: f64 = 2.0;

fn booted() -> FirmataDev {
    let mut dev = FirmataDev::new();
    dev.wait_for(SECOND, |m| matches!(m, Message::Firmware(_))).expect("REPORT_FIRMWARE after reset");
    dev
}

#[test]
fn version_and_firmware_after_reset() {
    let mut dev = FirmataDev::new();
    dev.run(SECOND / 10);
    let got: Vec<Message> = dev.inbox.drain(..).map(|(_, m)| m).collect();
    assert_eq!(got.len(), 2, "{got:?}");
    assert_eq!(got[0], Message::ProtocolVersion { major: 2, minor: 5 });
    let Message::Firmware(fw) = &got[1] else { panic!("{got:?}") };
    assert_eq!((fw.major, fw.minor, fw.name_str()), (2, 5, Some("io-server-firmata")));
    assert_eq!(dev.bad, 0);
}

#[test]
fn queries_are_answered() {
    let mut dev = booted();
    dev.send(&Message::ProtocolVersionQuery);
    let (_, v) = dev.wait_for(SECOND / 10, |m| matches!(m, Message::ProtocolVersion { .. })).expect("version");
    assert_eq!(v, Message::ProtocolVersion { major: 2, minor: 5 });

    dev.send(&Message::FirmwareQuery);
    let (_, fw) = dev.wait_for(SECOND / 10, |m| matches!(m, Message::Firmware(_))).expect("firmware reply");
    let Message::Firmware(fw) = fw else { unreachable!() };
    assert_eq!(fw.name_str(), Some("io-server-firmata"));

    dev.send(&Message::CapabilityQuery);
    let (_, caps) = dev.wait_for(SECOND / 5, |m| matches!(m, Message::CapabilityResponse(_))).expect("capabilities");
    let Message::CapabilityResponse(caps) = caps else { unreachable!() };
    assert_eq!(caps.len(), 20, "D0..D13 and A0..A5");
    assert_eq!(caps.pin(0), Some(&[][..]), "D0 is the USART's");
    assert_eq!(caps.resolution(9, PinMode::Servo), Some(14));
    assert_eq!(caps.resolution(3, PinMode::Pwm), Some(8));
    assert_eq!(caps.resolution(9, PinMode::Pwm), None, "Timer1 is the servos'");
    assert_eq!(caps.resolution(14, PinMode::Analog), Some(10));
    assert_eq!(caps.resolution(13, PinMode::Analog), None);
    assert_eq!(caps.resolution(13, PinMode::InputPullup), Some(1));

    dev.send(&Message::AnalogMappingQuery);
    let (_, map) = dev.wait_for(SECOND / 10, |m| matches!(m, Message::AnalogMappingResponse(_))).expect("mapping");
    let Message::AnalogMappingResponse(map) = map else { unreachable!() };
    assert_eq!(map.channels.len(), 20);
    assert_eq!(map.pin_of_channel(0), Some(14));
    assert_eq!(map.pin_of_channel(5), Some(19));
    assert_eq!(map.channels[13], None);
    assert_eq!(dev.bad, 0);
}

#[test]
fn analog_pin_reports_the_voltage_every_interval() {
    let mut dev = booted();
    dev.board.set_adc_voltage(2, 3.3).expect("ADC2 exists");
    dev.send(&Message::ReportAnalog { pin: 2, enable: true });
    dev.run(SECOND / 5);
    let reports: Vec<(u64, u16)> = dev
        .inbox
        .drain(..)
        .filter_map(|(c, m)| match m {
            Message::AnalogIo { pin: 2, value } => Some((c, value)),
            _ => None,
        })
        .collect();
    // 200 ms at the default 19 ms: the immediate one and about ten more.
    assert!((10..=12).contains(&reports.len()), "{} reports", reports.len());
    for &(_, v) in &reports {
        assert!((f64::from(v) - adc_counts(3.3)).abs() <= 1.0, "3.3 V read as {v}");
    }
    let gaps: Vec<f64> = reports.windows(2).skip(1).map(|w| (w[1].0 - w[0].0) as f64 / 16_000.0).collect();
    for g in &gaps {
        assert!((18.0..=21.0).contains(g), "reports {g} ms apart: {gaps:?}");
    }

    // A new voltage shows in the next reports; a 50 ms interval slows them; off stops them.
    dev.board.set_adc_voltage(2, 1.0).expect("ADC2 exists");
    dev.send(&Message::SamplingInterval { interval_ms: 50 });
    dev.run(SECOND / 10);
    dev.inbox.clear();
    dev.run(SECOND / 2);
    let values: Vec<u16> =
        dev.inbox.drain(..).filter_map(|(_, m)| if let Message::AnalogIo { value, .. } = m { Some(value) } else { None }).collect();
    assert!((9..=11).contains(&values.len()), "{} reports in 500 ms at 50 ms", values.len());
    assert!(values.iter().all(|&v| (f64::from(v) - adc_counts(1.0)).abs() <= 1.0), "{values:?}");
    dev.send(&Message::ReportAnalog { pin: 2, enable: false });
    dev.run(SECOND / 10);
    dev.inbox.clear();
    dev.run(SECOND / 5);
    assert!(dev.inbox.is_empty(), "reports after turning them off: {:?}", dev.inbox);
}

#[test]
fn servo_write_sets_the_pulse_width() {
    let mut dev = booted();
    dev.send(&Message::SetPinMode { pin: 9, mode: PinMode::Servo });
    dev.send(&Message::ServoConfig { pin: 9, min_pulse_us: SERVO_MIN_US, max_pulse_us: SERVO_MAX_US });
    for angle in [0u16, 45, 90, 180] {
        dev.send(&Message::AnalogIo { pin: 9, value: angle });
        dev.run(SECOND / 20); // past the frame the write lands in
        dev.pins.clear();
        dev.keep_pins = true;
        dev.run(SECOND / 10); // five 20 ms frames
        dev.keep_pins = false;
        let widths = pulse_widths_us(&dev.pins, 9);
        let want = f64::from(SERVO_MIN_US) + f64::from(SERVO_MAX_US - SERVO_MIN_US) * f64::from(angle) / 180.0;
        assert!((4..=6).contains(&widths.len()), "{angle} deg: {} pulses in 100 ms", widths.len());
        for w in &widths {
            assert!((w - want).abs() <= SERVO_TOLERANCE_US, "{angle} deg: pulse {w} us, want {want} us");
        }
    }
    // A pulse width above 544 is microseconds, as StandardFirmata reads it.
    dev.send(&Message::AnalogIo { pin: 9, value: 1_800 });
    dev.run(SECOND / 20);
    dev.pins.clear();
    dev.keep_pins = true;
    dev.run(SECOND / 10);
    let widths = pulse_widths_us(&dev.pins, 9);
    assert!(!widths.is_empty() && widths.iter().all(|w| (w - 1_800.0).abs() <= SERVO_TOLERANCE_US), "{widths:?}");
}

#[test]
fn digital_write_and_report() {
    let mut dev = booted();
    dev.send(&Message::SetPinMode { pin: 13, mode: PinMode::Output });
    dev.send(&Message::DigitalIo { port: 1, pins: 1 << 5 });
    dev.run(SECOND / 100);
    assert_eq!(dev.board.pin_level(firmata_dev::uno_pin(13).0, 5).ok(), Some(true), "D13 high");
    dev.send(&Message::SetDigitalPinValue { pin: 13, high: false });
    dev.run(SECOND / 100);
    assert_eq!(dev.board.pin_level(firmata_dev::uno_pin(13).0, 5).ok(), Some(false), "D13 low");

    dev.send(&Message::SetPinMode { pin: 4, mode: PinMode::InputPullup });
    dev.send(&Message::ReportDigital { port: 0, enable: true });
    let (_, first) = dev.wait_for(SECOND / 10, |m| matches!(m, Message::DigitalIo { .. })).expect("port 0 report");
    assert_eq!(first, Message::DigitalIo { port: 0, pins: 1 << 4 }, "D4 pulled up");
    // An outside level on D4 and on D7 (an input too, after SET_PIN_MODE) is reported once per
    // change; D13 (an output) never counts.
    dev.send(&Message::SetPinMode { pin: 7, mode: PinMode::Input });
    dev.run(SECOND / 100);
    dev.inbox.clear();
    dev.board.set_pin(firmata_dev::uno_pin(4).0, 4, false).expect("PD4");
    dev.run(SECOND / 100);
    dev.board.set_pin(firmata_dev::uno_pin(7).0, 7, true).expect("PD7");
    dev.run(SECOND / 100);
    dev.run(SECOND / 10);
    let got: Vec<Message> = dev.inbox.drain(..).map(|(_, m)| m).collect();
    assert_eq!(
        got,
        vec![Message::DigitalIo { port: 0, pins: 0 }, Message::DigitalIo { port: 0, pins: 1 << 7 }],
        "one report per change"
    );
}

// Garbage, unknown commands, over-long sysex and random bytes: the robustness harness
// (tests/tests/robust_images.rs, `io_server_firmata`) feeds 100,000 units of them.
