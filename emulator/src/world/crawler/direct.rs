//! The crawler driven directly by a learner ([`Env`]): an action moves one arm, the world runs one
//! action period, and the reward is the encoder's velocity over it, in counts per second, as the
//! paper's Arduino program computes it (encoder difference over the `millis()` difference).

use super::body::{Arm, Body};
use super::encoder::{counts_of, quarter_of};
use super::surface::Conditions;
use super::task::{self, ACTION_PERIOD_S, ACTION_TABLE, ACTIONS, STATES};
use crate::rng::Rng;
use crate::world::env::{Env, EnvError, Observation, Step};

/// Physics step of the direct world, s.
pub const PHYSICS_DT_S: f64 = 1e-3;
/// Stream of the world's generator the footing draws from (forked off the seed).
const FOOTING_STREAM: u64 = 0xC4A1;

/// The Qbert crawler as a direct [`Env`]. It never terminates: the paper's runs are one long episode.
#[derive(Debug, Clone)]
pub struct CrawlerEnv {
    body: Body,
    seed: u64,
    counts: i64,
    steps: u64,
}

impl CrawlerEnv {
    /// The crawler in `conditions`; `seed` drives the footing of each stroke.
    pub fn new(conditions: Conditions, seed: u64) -> Result<Self, EnvError> {
        if let Some(reason) = conditions.invalid() {
            return Err(EnvError::BadConfig { env: "qbert-crawler", reason });
        }
        let body = Body::new(conditions, Rng::new(seed).fork(FOOTING_STREAM));
        let mut env = Self { body, seed, counts: 0, steps: 0 };
        env.reset();
        Ok(env)
    }

    /// The body (distance, angles).
    pub fn body(&self) -> &Body {
        &self.body
    }

    /// Encoder counts since the start (encoder.c's quadrature convention, 1,200 a revolution).
    pub fn counts(&self) -> i64 {
        self.counts
    }

    /// Actions taken since the last reset.
    pub fn steps(&self) -> u64 {
        self.steps
    }

    /// The state the arms are in now.
    pub fn state(&self) -> usize {
        task::state_of(self.body.target(Arm::Left), self.body.target(Arm::Right))
    }

    fn settle(&mut self, seconds: f64) {
        let n = (seconds / PHYSICS_DT_S).round() as u64;
        for _ in 0..n {
            self.body.step(PHYSICS_DT_S);
        }
        self.counts = counts_of(quarter_of(self.body.wheel_m()));
    }
}

impl Env for CrawlerEnv {
    fn name(&self) -> &'static str {
        "qbert-crawler"
    }
    fn action_count(&self) -> usize {
        ACTIONS
    }
    fn state_count(&self) -> Option<usize> {
        Some(STATES)
    }
    /// A fresh robot at the start line, both arms back (state 0), as the firmware starts it.
    fn reset(&mut self) -> Observation {
        let conditions = *self.body.conditions();
        self.body = Body::new(conditions, Rng::new(self.seed).fork(FOOTING_STREAM));
        self.body.command(Arm::Left, ACTION_TABLE[0].1);
        self.body.command(Arm::Right, ACTION_TABLE[3].1);
        self.settle(ACTION_PERIOD_S);
        // The start-up arm motion is not part of the run.
        self.body.reset_travel();
        self.counts = 0;
        self.steps = 0;
        Observation::Discrete(self.state())
    }
    fn step(&mut self, action: usize) -> Result<Step, EnvError> {
        let Some((arm, deg)) = ACTION_TABLE.get(action).copied() else {
            return Err(EnvError::BadAction { env: self.name(), action, count: ACTIONS });
        };
        let before = self.counts;
        self.body.command(arm, deg);
        self.settle(ACTION_PERIOD_S);
        self.steps += 1;
        let reward = (self.counts - before) as f64 / ACTION_PERIOD_S;
        Ok(Step { observation: Observation::Discrete(self.state()), reward, terminated: false, truncated: false })
    }
}
