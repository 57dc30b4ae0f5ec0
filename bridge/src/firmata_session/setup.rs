//! What a Firmata session told its board to be (pin modes, servo ranges, outputs, reporting,
//! sampling interval), kept so it can be told again after a reconnect: Firmata boards forget it
//! all when they reset, and an Uno resets whenever its port is reopened.

use std::collections::BTreeMap;
use tether_protocol::firmata::Message;

/// Which setting a message sets; a later message with the same key replaces it.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
enum Key {
    Mode(u8),
    ServoRange(u8),
    DigitalPin(u8),
    DigitalPort(u8),
    AnalogOut(u8),
    ReportAnalog(u8),
    ReportDigital(u8),
    Sampling,
}

/// The last message of each setting, with the order they were last sent in. Bounded by the pins a
/// Firmata message can name (at most a few hundred entries), however long the run.
#[derive(Debug, Clone, Default)]
pub(super) struct Setup {
    settings: BTreeMap<Key, (u64, Message)>,
    sent: u64,
}

impl Setup {
    /// Keeps `message` if it sets something the board forgets on reset; queries are not kept.
    pub fn record(&mut self, message: &Message) {
        let key = match *message {
            Message::SetPinMode { pin, .. } => Key::Mode(pin),
            Message::ServoConfig { pin, .. } => Key::ServoRange(pin),
            Message::SetDigitalPinValue { pin, .. } => Key::DigitalPin(pin),
            Message::DigitalIo { port, .. } => Key::DigitalPort(port),
            Message::AnalogIo { pin, .. } | Message::ExtendedAnalog { pin, .. } => {
                Key::AnalogOut(pin)
            }
            Message::ReportAnalog { pin, .. } => Key::ReportAnalog(pin),
            Message::ReportDigital { port, .. } => Key::ReportDigital(port),
            Message::SamplingInterval { .. } => Key::Sampling,
            _ => return,
        };
        self.sent += 1;
        self.settings.insert(key, (self.sent, message.clone()));
    }

    /// The kept messages in the order they were last sent, so a mode set after a write still
    /// follows it when replayed.
    pub fn replay(&self) -> Vec<Message> {
        let mut kept: Vec<&(u64, Message)> = self.settings.values().collect();
        kept.sort_by_key(|(order, _)| *order);
        kept.into_iter().map(|(_, m)| m.clone()).collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use tether_protocol::firmata::PinMode;

    #[test]
    fn the_last_of_each_setting_replays_in_sending_order() {
        let mut setup = Setup::default();
        setup.record(&Message::SetPinMode {
            pin: 9,
            mode: PinMode::Servo,
        });
        setup.record(&Message::AnalogIo { pin: 9, value: 10 });
        setup.record(&Message::CapabilityQuery);
        setup.record(&Message::SetPinMode {
            pin: 3,
            mode: PinMode::Output,
        });
        setup.record(&Message::AnalogIo { pin: 9, value: 90 });
        assert_eq!(
            setup.replay(),
            vec![
                Message::SetPinMode {
                    pin: 9,
                    mode: PinMode::Servo
                },
                Message::SetPinMode {
                    pin: 3,
                    mode: PinMode::Output
                },
                Message::AnalogIo { pin: 9, value: 90 },
            ]
        );
    }
}
