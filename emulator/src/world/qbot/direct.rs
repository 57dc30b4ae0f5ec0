//! Qbot driven directly by a learner ([`Env`]): an action sets the four servo targets, the world runs
//! one step period, and the reward is the LED's displacement along the rig in camera points, less the
//! range-limit penalty.

use super::body::{Body, BodyState, PHYSICS_DT_S, Pose};
use super::camera::LaggedCamera;
use super::task::{ACTIONS, ObservationKind, Positions, QbotConfig};
use crate::rng::Rng;
use crate::world::env::{Env, EnvError, Observation, Step};
use serde::{Deserialize, Serialize};

/// A checkpoint of the world between episodes: everything a continuous run carries on with.
#[derive(Debug, Clone, Serialize, Deserialize)]
struct Saved {
    world: String,
    config: QbotConfig,
    body: BodyState,
    positions: Positions,
    started: bool,
    limit_hits: u64,
    now_s: f64,
    camera: Vec<(f64, f64)>,
}

/// Stream of the world's generator the footing noise draws from (forked off the seed).
pub const FOOTING_STREAM: u64 = 0x0B07;

/// The Qbot quadruped as a direct [`Env`].
#[derive(Debug, Clone)]
pub struct QbotEnv {
    config: QbotConfig,
    body: Body,
    positions: Positions,
    steps: u64,
    started: bool,
    /// Motors driven against a range limit, over the whole run.
    limit_hits: u64,
    /// Emulated time since the world was built, s.
    now_s: f64,
    camera: LaggedCamera,
}

impl QbotEnv {
    /// The robot of `config`; `seed` drives its footing noise.
    pub fn new(config: QbotConfig, seed: u64) -> Result<Self, EnvError> {
        config.check()?;
        let positions = Positions::middle(config.positions);
        let body = Body::new(
            config.legs,
            positions.degrees(config.positions),
            Rng::new(seed).fork(FOOTING_STREAM),
            config.slip_noise,
        );
        Ok(Self {
            config,
            body,
            positions,
            steps: 0,
            started: false,
            limit_hits: 0,
            now_s: 0.0,
            camera: LaggedCamera::new(config.camera_lag_s),
        })
    }

    /// The configuration.
    pub fn config(&self) -> &QbotConfig {
        &self.config
    }

    /// Where the LED on the robot's back is (x along the rig, y across it, metres) and its heading:
    /// what a camera renderer draws.
    pub fn pose(&self) -> Pose {
        self.body.pose()
    }

    /// The body (joint angles, loads).
    pub fn body(&self) -> &Body {
        &self.body
    }

    /// The motors' grid positions.
    pub fn positions(&self) -> Positions {
        self.positions
    }

    /// Steps since the episode began.
    pub fn steps(&self) -> u64 {
        self.steps
    }

    /// Motors driven against the end of their range so far.
    pub fn limit_hits(&self) -> u64 {
        self.limit_hits
    }

    fn observe(&self) -> Observation {
        let n = self.config.positions;
        match self.config.observation {
            ObservationKind::Discrete => Observation::Discrete(self.positions.index(n)),
            ObservationKind::Sensors => Observation::Sensors(self.positions.unit(n)),
        }
    }

    /// Run the physics for `seconds` (it rests once the servos have arrived).
    fn settle(&mut self, seconds: f64) {
        let end = self.now_s + seconds;
        let n = (seconds / PHYSICS_DT_S).round() as u64;
        for i in 1..=n {
            if !self.body.moving() {
                break;
            }
            self.body.step(PHYSICS_DT_S);
            self.camera
                .record(self.now_s + i as f64 * PHYSICS_DT_S, self.body.pose().x);
        }
        self.now_s = end;
        self.camera.record(end, self.body.pose().x);
    }

    /// Where the camera shows the LED along the rig now (the pose `camera_lag_s` ago), m.
    pub fn camera_x(&self) -> f64 {
        self.camera.seen(self.now_s)
    }
}

impl Env for QbotEnv {
    fn name(&self) -> &'static str {
        super::NAME
    }
    fn action_count(&self) -> usize {
        ACTIONS
    }
    fn state_count(&self) -> Option<usize> {
        match self.config.observation {
            ObservationKind::Discrete => Some(self.config.state_count()),
            ObservationKind::Sensors => None,
        }
    }
    /// The robot at the start of the rig, motors centred; in a continuous run, after the first
    /// episode, where it is.
    fn reset(&mut self) -> Observation {
        self.steps = 0;
        if !(self.config.continuous && self.started) {
            self.positions = Positions::middle(self.config.positions);
            let deg = self.positions.degrees(self.config.positions);
            for (c, d) in deg.iter().enumerate() {
                self.body.command(c, *d);
            }
            self.settle(1.0);
            self.body.place_at_start();
            self.camera.restart(self.now_s, 0.0);
        }
        self.started = true;
        self.observe()
    }
    fn save(&self) -> Option<serde_json::Value> {
        let saved = Saved {
            world: super::NAME.into(),
            config: self.config,
            body: self.body.state(),
            positions: self.positions,
            started: self.started,
            limit_hits: self.limit_hits,
            now_s: self.now_s,
            camera: self.camera.samples(),
        };
        serde_json::to_value(saved).ok()
    }
    fn load(&mut self, saved: &serde_json::Value) -> Result<(), EnvError> {
        let bad = |reason: &str| EnvError::BadConfig {
            env: super::NAME,
            reason: reason.into(),
        };
        let s: Saved = serde_json::from_value(saved.clone())
            .map_err(|_| bad("the checkpoint is not a qbot world's"))?;
        if s.world != super::NAME || s.config != self.config {
            return Err(bad(
                "the checkpoint is of another world (or of this one with other parameters)",
            ));
        }
        if s.positions.0.iter().any(|&p| p >= self.config.positions) || !s.now_s.is_finite() {
            return Err(bad(
                "the checkpoint's motor positions or time are out of range",
            ));
        }
        let mut camera = self.camera.clone();
        camera
            .restore(&s.camera)
            .ok_or_else(|| bad("the checkpoint's camera samples are damaged"))?;
        let mut body = self.body.clone();
        body.restore(&s.body)
            .ok_or_else(|| bad("the checkpoint's body is out of range"))?;
        self.body = body;
        self.camera = camera;
        self.positions = s.positions;
        self.started = s.started;
        self.limit_hits = s.limit_hits;
        self.now_s = s.now_s;
        self.steps = 0;
        Ok(())
    }
    fn step(&mut self, action: usize) -> Result<Step, EnvError> {
        let n = self.config.positions;
        let Some((next, hits)) = self.positions.apply(action, n) else {
            return Err(EnvError::BadAction {
                env: self.name(),
                action,
                count: ACTIONS,
            });
        };
        let before = self.camera_x();
        self.positions = next;
        for (c, d) in next.degrees(n).iter().enumerate() {
            self.body.command(c, *d);
        }
        self.settle(self.config.step_s);
        self.steps += 1;
        self.limit_hits += u64::from(hits);
        let moved = self.camera_x() - before;
        let reward = moved * self.config.reward_per_m - self.config.limit_penalty * f64::from(hits);
        Ok(Step {
            observation: self.observe(),
            reward,
            terminated: false,
            truncated: self.steps >= self.config.episode_steps,
        })
    }
}
