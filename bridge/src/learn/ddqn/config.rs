//! The `[learner]` table of `name = "ddqn"`: every parameter with a default that suits the quadruped
//! (4 inputs in [0, 1], 16 actions, a few thousand steps of real or emulated time), so a file names
//! only what it changes. CartPole's settings are in experiments/cartpole-ddqn.toml.

use crate::learn::{LearnError, Schedule};
use serde::{Deserialize, Serialize};

/// How the target network follows the online one.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "kebab-case", deny_unknown_fields)]
pub enum TargetUpdate {
    /// Copy the online network every `period` updates (DQN's hard update).
    Hard {
        /// Gradient updates between copies.
        period: u64,
    },
    /// After every update, `target = tau * online + (1 - tau) * target` (Polyak averaging).
    Soft {
        /// Weight of the online network, in (0, 1].
        tau: f64,
    },
}

/// Parameters of the Dueling Double DQN learner.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DdqnConfig {
    /// Widths of the trunk's hidden layers (ReLU after each); the value and advantage heads follow.
    #[serde(default = "hidden")]
    pub hidden: Vec<usize>,
    /// Adam's step size.
    #[serde(default = "lr")]
    pub lr: f64,
    /// Adam's L2 weight decay (0: plain Adam; note candle's `ParamsAdamW` would default to 0.01).
    #[serde(default)]
    pub weight_decay: f64,
    /// Adam's epsilon.
    #[serde(default = "adam_eps")]
    pub adam_eps: f64,
    /// Discount factor.
    #[serde(default = "gamma")]
    pub gamma: f64,
    /// Transitions per gradient update.
    #[serde(default = "batch")]
    pub batch: usize,
    /// Capacity of the replay buffer (the oldest transition is overwritten when it is full).
    #[serde(default = "buffer")]
    pub buffer: usize,
    /// Steps of experience before the first update (all of them explore at epsilon's schedule).
    #[serde(default = "learning_starts")]
    pub learning_starts: u64,
    /// Steps between updates.
    #[serde(default = "one")]
    pub train_freq: u64,
    /// Gradient updates each time one is due.
    #[serde(default = "one")]
    pub gradient_steps: u64,
    /// How the target network follows.
    #[serde(default = "target")]
    pub target: TargetUpdate,
    /// Huber loss threshold: quadratic below it, linear above (PyTorch's `smooth_l1_loss` with beta 1).
    #[serde(default = "huber")]
    pub huber_delta: f64,
    /// Largest L2 norm of the whole gradient (clipped as `torch.nn.utils.clip_grad_norm_` does); 0: none.
    #[serde(default = "max_grad_norm")]
    pub max_grad_norm: f64,
    /// Probability of a random action, by steps taken.
    #[serde(default = "epsilon")]
    pub epsilon: Schedule,
    /// Save the replay buffer with each checkpoint, so a resumed run continues exactly as an unbroken
    /// one; false saves only the networks, optimiser and counters, and a resumed run refills its buffer
    /// (no updates until it holds `learning_starts` transitions again).
    #[serde(default = "yes")]
    pub save_replay: bool,
    /// `cpu` (default) or `cuda` (GPU 0; needs tether built with `--features cuda`).
    #[serde(default = "cpu")]
    pub device: String,
}

/// Most hidden layers or units accepted: bounds the memory a file can ask for.
pub const MAX_LAYER: usize = 1 << 14;
/// Largest replay buffer accepted (transitions).
pub const MAX_BUFFER: usize = 1 << 26;

fn hidden() -> Vec<usize> {
    vec![64, 64]
}
fn lr() -> f64 {
    1e-3
}
fn adam_eps() -> f64 {
    1e-8
}
fn gamma() -> f64 {
    0.95
}
fn batch() -> usize {
    64
}
fn buffer() -> usize {
    50_000
}
fn learning_starts() -> u64 {
    500
}
fn one() -> u64 {
    1
}
fn target() -> TargetUpdate {
    TargetUpdate::Hard { period: 250 }
}
fn huber() -> f64 {
    1.0
}
fn max_grad_norm() -> f64 {
    10.0
}
fn epsilon() -> Schedule {
    Schedule::Linear {
        start: 1.0,
        end: 0.05,
        steps: 5_000,
    }
}
fn yes() -> bool {
    true
}
fn cpu() -> String {
    "cpu".into()
}

impl Default for DdqnConfig {
    fn default() -> Self {
        Self {
            hidden: hidden(),
            lr: lr(),
            weight_decay: 0.0,
            adam_eps: adam_eps(),
            gamma: gamma(),
            batch: batch(),
            buffer: buffer(),
            learning_starts: learning_starts(),
            train_freq: one(),
            gradient_steps: one(),
            target: target(),
            huber_delta: huber(),
            max_grad_norm: max_grad_norm(),
            epsilon: epsilon(),
            save_replay: true,
            device: cpu(),
        }
    }
}

fn bad(name: &'static str, value: f64, why: &'static str) -> LearnError {
    LearnError::BadParameter { name, value, why }
}

impl DdqnConfig {
    /// Refuse what the algorithm cannot use, naming the parameter.
    pub fn validate(&self) -> Result<(), LearnError> {
        if self.hidden.is_empty() || self.hidden.len() > MAX_LAYER {
            return Err(bad(
                "hidden",
                self.hidden.len() as f64,
                "one hidden layer or more",
            ));
        }
        if let Some(&w) = self.hidden.iter().find(|&&w| w == 0 || w > MAX_LAYER) {
            return Err(bad("hidden", w as f64, "each layer has 1 to 16384 units"));
        }
        let positive = |v: f64| v.is_finite() && v > 0.0;
        if !positive(self.lr) {
            return Err(bad("lr", self.lr, "a step size > 0"));
        }
        if !(self.weight_decay.is_finite() && self.weight_decay >= 0.0) {
            return Err(bad("weight_decay", self.weight_decay, ">= 0"));
        }
        if !positive(self.adam_eps) {
            return Err(bad("adam_eps", self.adam_eps, "> 0"));
        }
        if !(0.0..=1.0).contains(&self.gamma) {
            return Err(bad("gamma", self.gamma, "in [0, 1]"));
        }
        if self.batch == 0 || self.batch > self.buffer {
            return Err(bad(
                "batch",
                self.batch as f64,
                "at least 1 and at most the buffer's capacity",
            ));
        }
        if self.buffer > MAX_BUFFER {
            return Err(bad(
                "buffer",
                self.buffer as f64,
                "at most 2^26 transitions",
            ));
        }
        if self.train_freq == 0 {
            return Err(bad("train_freq", 0.0, "at least 1 step between updates"));
        }
        if self.gradient_steps == 0 {
            return Err(bad("gradient_steps", 0.0, "at least 1"));
        }
        match self.target {
            TargetUpdate::Hard { period: 0 } => {
                return Err(bad("target.period", 0.0, "at least 1 update"));
            }
            TargetUpdate::Soft { tau } if !(tau > 0.0 && tau <= 1.0) => {
                return Err(bad("target.tau", tau, "in (0, 1]"));
            }
            _ => {}
        }
        if !positive(self.huber_delta) {
            return Err(bad("huber_delta", self.huber_delta, "> 0"));
        }
        if !(self.max_grad_norm.is_finite() && self.max_grad_norm >= 0.0) {
            return Err(bad(
                "max_grad_norm",
                self.max_grad_norm,
                ">= 0 (0: no clipping)",
            ));
        }
        let (lo, hi) = self.epsilon.range();
        if !(0.0..=1.0).contains(&lo) || !(0.0..=1.0).contains(&hi) {
            return Err(bad(
                "epsilon",
                lo.min(hi),
                "a probability schedule, within [0, 1]",
            ));
        }
        if self.device != "cpu" && self.device != "cuda" {
            return Err(bad("device", 0.0, "cpu or cuda"));
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn defaults_validate_and_bad_values_name_their_parameter() {
        DdqnConfig::default().validate().unwrap();
        let cases: Vec<(DdqnConfig, &str)> = vec![
            (
                DdqnConfig {
                    hidden: vec![],
                    ..Default::default()
                },
                "hidden",
            ),
            (
                DdqnConfig {
                    hidden: vec![64, 0],
                    ..Default::default()
                },
                "hidden",
            ),
            (
                DdqnConfig {
                    lr: f64::NAN,
                    ..Default::default()
                },
                "lr",
            ),
            (
                DdqnConfig {
                    gamma: 1.5,
                    ..Default::default()
                },
                "gamma",
            ),
            (
                DdqnConfig {
                    batch: 100,
                    buffer: 50,
                    ..Default::default()
                },
                "batch",
            ),
            (
                DdqnConfig {
                    target: TargetUpdate::Soft { tau: 0.0 },
                    ..Default::default()
                },
                "target.tau",
            ),
            (
                DdqnConfig {
                    device: "tpu".into(),
                    ..Default::default()
                },
                "device",
            ),
            (
                DdqnConfig {
                    epsilon: Schedule::Constant { value: 2.0 },
                    ..Default::default()
                },
                "epsilon",
            ),
        ];
        for (c, name) in cases {
            match c.validate() {
                Err(LearnError::BadParameter { name: n, .. }) => assert_eq!(n, name),
                other => panic!("{name}: {other:?}"),
            }
        }
    }

    #[test]
    fn a_table_with_only_some_keys_takes_the_defaults() {
        let c: DdqnConfig =
            toml::from_str("lr = 0.01\ntarget = { kind = \"soft\", tau = 0.005 }").unwrap();
        assert_eq!(c.lr, 0.01);
        assert_eq!(c.target, TargetUpdate::Soft { tau: 0.005 });
        assert_eq!(c.hidden, vec![64, 64]);
        assert!(toml::from_str::<DdqnConfig>("learning_rate = 0.01").is_err());
    }
}
