//! The learners an `on-device` experiment runs on the chip, as `[learner]` names them: their keys, the
//! `LearnStart` each sends, the firmware that runs it, and how its `QTableRead` bytes read as values.
//!
//! * `compact-q`: the paper's integer learner (firmware/compact-q), one byte a cell.
//! * `float-q`: the paper's floating-point comparison (firmware/float-q): Boltzmann selection at
//!   temperature `tau`, learning rate `beta`, gamma 0.9; a cell is an IEEE-754 binary32, little-endian.
//!   LearnParams has only byte fields, so beta and tau travel in hundredths in `theta_q` and `v_high`
//!   (firmware/float-q/README.md, "beta and tau").

use crate::learn::compact_q::CompactQConfig;
use serde::{Deserialize, Serialize};
use tether_protocol::LearnParams;

/// The learners that run on a device, as `[learner] name` gives them.
pub const ON_DEVICE_LEARNERS: &[&str] = &["compact-q", "float-q"];
/// Each on-device learner with its keys, for `tether train --list`.
pub const ABOUT: &[(&str, &str)] = &[
    ("compact-q", "firmware/compact-q, the paper's integer learner: q_init, q_max, theta_q, v_high, gamma_high, v_low, gamma_low, period_ms"),
    ("float-q", "firmware/float-q, the paper's float comparison (Boltzmann, gamma 0.9): beta (0.2), tau (0.5), q_init, period_ms"),
];
/// Alice's table: 15 states x 3 actions (the paper's robot, both learners).
pub const STATES: u8 = 15;
/// Alice's actions.
pub const ACTIONS: u8 = 3;

/// `[learner]` of an on-device `compact-q`: the paper's parameters (section 5) and the control period.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct CompactQDevice {
    /// Initial value of every cell.
    pub q_init: u8,
    /// Ceiling of a cell (240).
    pub q_max: u8,
    /// A cell at or above this gets no discounted future term (100).
    pub theta_q: u8,
    /// `v(y)` at or above this gives `gamma_high` (64).
    pub v_high: u8,
    /// Future term when `v(y) >= v_high` (2).
    pub gamma_high: u8,
    /// `v(y)` at or above this gives `gamma_low` (32).
    pub v_low: u8,
    /// Future term when `v_low <= v(y) < v_high` (1).
    pub gamma_low: u8,
    /// The learning cycle in ms (200: the paper's 5 Hz).
    pub period_ms: u16,
}

impl Default for CompactQDevice {
    fn default() -> Self {
        let c = CompactQConfig::default();
        Self {
            q_init: c.q_init,
            q_max: c.q_max,
            theta_q: c.theta_q,
            v_high: c.v_high,
            gamma_high: c.gamma_high,
            v_low: c.v_low,
            gamma_low: c.gamma_low,
            period_ms: 200,
        }
    }
}

impl CompactQDevice {
    fn config(&self) -> CompactQConfig {
        CompactQConfig {
            q_init: self.q_init,
            q_max: self.q_max,
            theta_q: self.theta_q,
            v_high: self.v_high,
            gamma_high: self.gamma_high,
            v_low: self.v_low,
            gamma_low: self.gamma_low,
        }
    }
}

/// `[learner]` of an on-device `float-q`: the paper's float comparison (beta 0.2, tau 0.5 by default).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct FloatQDevice {
    /// Learning rate, 0.01 ..= 2.55 in steps of 0.01.
    pub beta: f64,
    /// Boltzmann temperature, 0 ..= 2.55 in steps of 0.01 (0: greedy).
    pub tau: f64,
    /// Initial value of every cell (a whole number).
    pub q_init: u8,
    /// The learning cycle in ms (200: the paper's 5 Hz).
    pub period_ms: u16,
}

impl Default for FloatQDevice {
    fn default() -> Self {
        Self { beta: 0.2, tau: 0.5, q_init: 0, period_ms: 200 }
    }
}

/// `x` in hundredths as the wire's byte, if it is one (`low` the least allowed).
fn hundredths(x: f64, low: u8) -> Option<u8> {
    let h = (x * 100.0).round();
    (x.is_finite() && h >= f64::from(low) && h <= 255.0 && (x * 100.0 - h).abs() < 1e-6).then_some(h as u8)
}

impl FloatQDevice {
    fn check(self) -> Result<Self, String> {
        if hundredths(self.beta, 1).is_none() {
            return Err(format!("beta = {} must be 0.01 ..= 2.55 in steps of 0.01 (it is sent in hundredths)", self.beta));
        }
        if hundredths(self.tau, 0).is_none() {
            return Err(format!("tau = {} must be 0 ..= 2.55 in steps of 0.01 (it is sent in hundredths)", self.tau));
        }
        Ok(self)
    }
}

/// An on-device learner with its parameters.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum DeviceLearner {
    /// firmware/compact-q.
    CompactQ(CompactQDevice),
    /// firmware/float-q.
    FloatQ(FloatQDevice),
}

impl DeviceLearner {
    /// The learner `name` with the `[learner]` keys `params` (the rest defaults); an unknown name or key,
    /// or a value out of range, is refused with what to write.
    pub fn from_params(name: &str, params: toml::Table) -> Result<Self, String> {
        let keys = |e: toml::de::Error| format!("[learner] {name}: {}", e.message());
        match name {
            "compact-q" => Ok(Self::CompactQ(toml::Value::Table(params).try_into().map_err(keys)?)),
            "float-q" => {
                let spec: FloatQDevice = toml::Value::Table(params).try_into().map_err(keys)?;
                Ok(Self::FloatQ(spec.check().map_err(|e| format!("[learner] float-q: {e}"))?))
            }
            _ => Err(format!("no on-device learner is called `{name}`: use one of {}", ON_DEVICE_LEARNERS.join(", "))),
        }
    }

    /// Every key with its value, defaults included (for the run's config.toml).
    pub fn table(&self) -> toml::Table {
        match self {
            Self::CompactQ(c) => toml::Table::try_from(c),
            Self::FloatQ(f) => toml::Table::try_from(f),
        }
        .unwrap_or_default()
    }

    /// The firmware's name in its Identity.
    pub fn firmware(&self) -> &'static str {
        match self {
            Self::CompactQ(_) => "compact-q",
            Self::FloatQ(_) => "float-q",
        }
    }

    /// The learning cycle, ms.
    pub fn period_ms(&self) -> u16 {
        match self {
            Self::CompactQ(c) => c.period_ms,
            Self::FloatQ(f) => f.period_ms,
        }
    }

    /// The LearnStart parameters for Alice's 15 x 3 table and `seed`.
    pub fn learn_params(&self, seed: u32) -> LearnParams {
        match self {
            Self::CompactQ(c) => c.config().learn_params(STATES, ACTIONS, c.period_ms, seed),
            Self::FloatQ(f) => {
                // q_max, gamma_high, v_low, gamma_low are compact-q's and unused by float-q; q_max only
                // has to be at least q_init (the shared check).
                let c = CompactQConfig {
                    q_init: f.q_init,
                    q_max: f.q_init.max(CompactQConfig::default().q_max),
                    theta_q: hundredths(f.beta, 1).unwrap_or(20),
                    v_high: hundredths(f.tau, 0).unwrap_or(50),
                    ..CompactQConfig::default()
                };
                c.learn_params(STATES, ACTIONS, f.period_ms, seed)
            }
        }
    }

    /// The table's values from the bytes of `QTableRead`; `None` when their number does not fit the
    /// learner's cells.
    pub fn values(&self, bytes: &[u8]) -> Option<Vec<f64>> {
        let cells = usize::from(STATES) * usize::from(ACTIONS);
        match self {
            Self::CompactQ(_) => (bytes.len() == cells).then(|| bytes.iter().map(|&v| f64::from(v)).collect()),
            Self::FloatQ(_) => (bytes.len() == 4 * cells).then(|| {
                bytes.chunks_exact(4).map(|b| f64::from(f32::from_le_bytes([b[0], b[1], b[2], b[3]]))).collect()
            }),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn params(text: &str) -> toml::Table {
        text.parse().unwrap()
    }

    #[test]
    fn float_q_sends_beta_and_tau_in_hundredths() {
        let l = DeviceLearner::from_params("float-q", params("beta = 0.35\ntau = 0")).unwrap();
        let p = l.learn_params(7);
        assert_eq!((p.theta_q, p.v_high, p.q_init, p.period_ms, p.seed), (35, 0, 0, 200, 7));
        assert!(p.q_max >= p.q_init);
        let d = DeviceLearner::from_params("float-q", toml::Table::new()).unwrap().learn_params(1);
        assert_eq!((d.theta_q, d.v_high), (20, 50), "the paper's beta 0.2, tau 0.5");
    }

    #[test]
    fn bad_parameters_say_what_to_write() {
        let e = DeviceLearner::from_params("float-q", params("beta = 0.005")).unwrap_err();
        assert!(e.contains("beta = 0.005 must be 0.01 ..= 2.55"), "{e}");
        let e = DeviceLearner::from_params("float-q", params("tau = 3.0")).unwrap_err();
        assert!(e.contains("tau = 3 must be"), "{e}");
        let e = DeviceLearner::from_params("float-q", params("theta_q = 20")).unwrap_err();
        assert!(e.contains("[learner] float-q") && e.contains("theta_q"), "{e}");
        let e = DeviceLearner::from_params("q", toml::Table::new()).unwrap_err();
        assert!(e.contains("use one of compact-q, float-q"), "{e}");
    }

    #[test]
    fn a_float_q_table_reads_as_binary32_little_endian() {
        let l = DeviceLearner::FloatQ(FloatQDevice::default());
        let mut bytes = vec![0u8; 180];
        bytes[4..8].copy_from_slice(&1.5f32.to_le_bytes());
        let v = l.values(&bytes).unwrap();
        assert_eq!((v.len(), v[0], v[1]), (45, 0.0, 1.5));
        assert_eq!(l.values(&bytes[..45]), None, "45 bytes are compact-q's table");
        let c = DeviceLearner::CompactQ(CompactQDevice::default());
        assert_eq!(c.values(&[7; 45]).unwrap()[44], 7.0);
        assert_eq!(c.values(&bytes), None);
    }
}
