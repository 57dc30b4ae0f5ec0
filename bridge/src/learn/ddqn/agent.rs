//! The learner: acting epsilon-greedily, storing transitions, and the double-DQN update.

use super::adam::Adam;
use super::config::{DdqnConfig, TargetUpdate};
use super::net::DuelingNet;
use super::replay::{Batch, Replay};
use super::tensors::{LEARNER, be};
use crate::learn::features::check_input;
use crate::learn::{FeatureLearner, FeatureTransition, LearnError, Rng};
use candle_core::{D, Device, Tensor};
use std::path::Path;

/// Stream of the learner's seed that draws the initial parameters (exploration and sampling use the
/// seed's own sequence).
const INIT_STREAM: u64 = 1;

/// The Dueling Double DQN learner.
#[derive(Debug)]
pub struct Ddqn {
    pub(super) config: DdqnConfig,
    pub(super) device: Device,
    pub(super) online: DuelingNet,
    pub(super) target: DuelingNet,
    pub(super) adam: Adam,
    pub(super) replay: Replay,
    pub(super) rng: Rng,
    /// Transitions learned from (epsilon's clock).
    pub(super) steps: u64,
    /// Gradient updates made.
    pub(super) updates: u64,
    /// Transitions the buffer must hold before updates (re-)start: `learning_starts` after a resume
    /// without the buffer, else 0.
    pub(super) refill: u64,
    /// The last update's loss, for reports.
    pub(super) last_loss: Option<f64>,
}

/// The device a configuration names.
fn device(name: &str) -> Result<Device, LearnError> {
    match name {
        "cuda" => Device::new_cuda(0).map_err(|e| LearnError::Backend {
            learner: LEARNER,
            reason: format!("cannot open CUDA device 0 ({e}): build tether with `--features cuda` on a machine with the CUDA toolkit, or use device = \"cpu\""),
        }),
        _ => Ok(Device::Cpu),
    }
}

impl Ddqn {
    /// A learner for inputs of `inputs` numbers and `actions` actions, seeded by `seed`.
    pub fn new(
        inputs: usize,
        actions: usize,
        config: DdqnConfig,
        seed: u64,
    ) -> Result<Self, LearnError> {
        config.validate()?;
        if inputs == 0 {
            return Err(LearnError::BadInput {
                width: 0,
                expected: 1,
            });
        }
        if actions == 0 {
            return Err(LearnError::BadAction {
                action: 0,
                actions: 0,
            });
        }
        let device = device(&config.device)?;
        let rng = Rng::new(seed);
        let mut init = rng.fork(INIT_STREAM);
        let online = DuelingNet::new(inputs, &config.hidden, actions, &mut init, &device)?;
        let target = online.clone_detached()?;
        let adam = Adam::new(
            &online.vars(),
            config.lr,
            config.adam_eps,
            config.weight_decay,
            config.max_grad_norm,
        )?;
        let replay = Replay::new(inputs, config.buffer);
        Ok(Self {
            config,
            device,
            online,
            target,
            adam,
            replay,
            rng,
            steps: 0,
            updates: 0,
            refill: 0,
            last_loss: None,
        })
    }

    /// Gradient updates made so far.
    pub fn updates(&self) -> u64 {
        self.updates
    }

    /// The last update's loss (None before the first).
    pub fn last_loss(&self) -> Option<f64> {
        self.last_loss
    }

    /// The online network's Q-values for one observation.
    pub fn q_values(&self, observation: &[f64]) -> Result<Vec<f32>, LearnError> {
        check_input(self.online.shape(), observation)?;
        let x: Vec<f32> = observation.iter().map(|&v| v as f32).collect();
        let x = Tensor::from_vec(x, (1, observation.len()), &self.device).map_err(be)?;
        let q = self.online.forward(&x).map_err(be)?;
        q.squeeze(0).map_err(be)?.to_vec1::<f32>().map_err(be)
    }

    /// The probability of a random action now.
    pub fn epsilon(&self) -> f64 {
        self.config.epsilon.at(self.steps)
    }

    /// One gradient update on a sampled batch; returns the loss.
    pub fn update(&mut self) -> Result<f64, LearnError> {
        if self.replay.is_empty() {
            return Err(LearnError::Backend {
                learner: LEARNER,
                reason: "no transition to learn from yet".into(),
            });
        }
        let batch = self
            .replay
            .sample(self.config.batch, &mut self.rng, &self.device)?;
        let loss = self.loss(&batch).map_err(be)?;
        let grads = loss.backward().map_err(be)?;
        self.adam.step(&self.online.vars(), &grads)?;
        self.updates += 1;
        match self.config.target {
            TargetUpdate::Hard { period } if self.updates % period == 0 => {
                self.target.follow(&self.online, 1.0)?
            }
            TargetUpdate::Hard { .. } => {}
            TargetUpdate::Soft { tau } => self.target.follow(&self.online, tau)?,
        }
        let loss = f64::from(loss.to_scalar::<f32>().map_err(be)?);
        self.last_loss = Some(loss);
        Ok(loss)
    }

    /// The Huber loss of the online Q(s, a) against `r + gamma * (1 - terminal) * Q_target(s', argmax_a'
    /// Q_online(s', a'))`, the targets held constant.
    fn loss(&self, b: &Batch) -> candle_core::Result<Tensor> {
        let q = self
            .online
            .forward(&b.observations)?
            .gather(&b.actions, 1)?
            .squeeze(1)?;
        let best = self
            .online
            .forward(&b.next_observations)?
            .detach()
            .argmax_keepdim(D::Minus1)?;
        let next_q = self
            .target
            .forward(&b.next_observations)?
            .detach()
            .gather(&best, 1)?
            .squeeze(1)?;
        let live = b.terminals.affine(-1.0, 1.0)?;
        let y = (&b.rewards + (next_q * live)?.affine(self.config.gamma, 0.0)?)?.detach();
        huber(&(q - y)?, self.config.huber_delta)
    }

    fn argmax(q: &[f32]) -> usize {
        // The first of equal values, as torch.argmax does.
        let mut best = 0;
        for (i, v) in q.iter().enumerate() {
            if *v > q[best] {
                best = i;
            }
        }
        best
    }
}

/// Mean Huber loss of the errors `d`: `0.5 d^2` where `|d| <= delta`, `delta (|d| - 0.5 delta)` beyond
/// (PyTorch's `smooth_l1_loss` for delta = 1), as `0.5 m^2 + delta (|d| - m)` with `m = min(|d|, delta)`.
pub fn huber(d: &Tensor, delta: f64) -> candle_core::Result<Tensor> {
    let a = d.abs()?;
    let m = a.minimum(delta)?;
    let quad = m.sqr()?.affine(0.5, 0.0)?;
    let lin = (a - &m)?.affine(delta, 0.0)?;
    (quad + lin)?.mean_all()
}

impl FeatureLearner for Ddqn {
    fn name(&self) -> &'static str {
        LEARNER
    }
    fn shape(&self) -> (usize, usize) {
        self.online.shape()
    }
    fn select(&mut self, observation: &[f64]) -> Result<usize, LearnError> {
        check_input(self.shape(), observation)?;
        if self.rng.chance(self.epsilon()) {
            return Ok(self.rng.below(self.shape().1 as u64) as usize);
        }
        self.greedy(observation)
    }
    fn greedy(&mut self, observation: &[f64]) -> Result<usize, LearnError> {
        Ok(Self::argmax(&self.q_values(observation)?))
    }
    fn learn(&mut self, t: &FeatureTransition<'_>) -> Result<(), LearnError> {
        let shape = self.shape();
        check_input(shape, t.observation)?;
        check_input(shape, t.next_observation)?;
        if t.action >= shape.1 {
            return Err(LearnError::BadAction {
                action: t.action,
                actions: shape.1,
            });
        }
        if !t.reward.is_finite() {
            return Err(LearnError::BadParameter {
                name: "reward",
                value: t.reward,
                why: "a finite reward",
            });
        }
        self.replay.push(
            t.observation,
            t.action,
            t.reward,
            t.next_observation,
            t.terminal,
        );
        self.steps += 1;
        let ready = self.steps >= self.config.learning_starts
            && self.replay.len() as u64 >= self.refill
            && self.replay.len() >= self.config.batch;
        if ready && self.steps % self.config.train_freq == 0 {
            for _ in 0..self.config.gradient_steps {
                self.update()?;
            }
        }
        Ok(())
    }
    fn save(&self, dir: &Path) -> Result<serde_json::Value, LearnError> {
        super::files::save(self, dir)
    }
    fn load(&mut self, dir: &Path, saved: &serde_json::Value) -> Result<(), LearnError> {
        super::files::load(self, dir, saved)
    }
}
