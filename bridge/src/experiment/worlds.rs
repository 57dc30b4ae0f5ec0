//! The worlds an experiment file can name in `[world] name = ...`: one line each in [`WORLDS`].

use super::camera_env::{CameraEnv, CameraSetup};
use super::registry::{WorldEntry, WorldSpec};
use std::time::Duration;
use serde::{Deserialize, Serialize};
use tether_emulator::world::alice::{AliceEnv, MazeKind, compact_q_state};
use tether_emulator::world::cartpole::CartPole;
use tether_emulator::world::copy_task::CopyTask;
use tether_emulator::world::crawler::{Conditions, CrawlerEnv};
use tether_emulator::world::epuck::{Arena, EPuckEnv, Speed, Zone};
use tether_emulator::world::frozen_lake::FrozenLake;
use tether_emulator::world::holland_maze::{HollandMaze, MazeConfig};
use tether_emulator::world::qbot::{QbotConfig, QbotEnv};
use tether_emulator::world::taxi::Taxi;
use tether_emulator::world::{Env, EnvError, Observation, Step};

/// Every world a file can name, in the order `tether train --list` shows them.
pub static WORLDS: &[WorldEntry] = &[
    WorldEntry::of::<FrozenLakeSpec>(),
    WorldEntry::of::<TaxiSpec>(),
    WorldEntry::of::<CopySpec>(),
    WorldEntry::of::<MazeConfig>(),
    WorldEntry::of::<AliceSpec>(),
    WorldEntry::of::<CrawlerSpec>(),
    WorldEntry::of::<EPuckSpec>(),
    WorldEntry::of::<super::epuck_wired::EPuckWiredSpec>(),
    WorldEntry::of::<QbotSpec>(),
    WorldEntry::of::<super::qbot_wired::QbotWiredSpec>(),
    WorldEntry::of::<CartPoleSpec>(),
];

/// `qbot`: the Qbot world's own parameters, and where its reward comes from.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct QbotSpec {
    /// The world.
    #[serde(flatten)]
    pub world: QbotConfig,
    /// `world` (the exact displacement the world computes, default) or `camera` (the LED's displacement
    /// as the camera pipeline measures it over iceoryx2).
    #[serde(default = "world_reward", skip_serializing_if = "is_world_reward")]
    pub reward: String,
    /// With `reward = "camera"`: the iceoryx2 service prefix (default: one unique to the run).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub camera_prefix: Option<String>,
    /// With `reward = "camera"`: start `tether-camera --sim` and `tether-reward` as child processes
    /// (default true); false to use a pipeline started by hand (`tether camera --sim --service P`).
    #[serde(default = "spawn_default", skip_serializing_if = "is_spawn_default")]
    pub spawn_camera: bool,
    /// With `reward = "camera"`: seconds to wait for one step's reward before the run fails.
    #[serde(default = "camera_timeout_default", skip_serializing_if = "is_camera_timeout_default")]
    pub camera_timeout_s: f64,
}

// The camera keys are left out of a resolved table while they hold their defaults, so a qbot table
// switched to `qbot-wired` (`--set world.name=qbot-wired`) carries no key that world does not know, and
// the config.toml of a run with the world's reward is what it was before the camera keys existed.
fn is_world_reward(reward: &str) -> bool {
    reward == world_reward()
}
fn is_spawn_default(spawn: &bool) -> bool {
    *spawn == spawn_default()
}
fn is_camera_timeout_default(timeout: &f64) -> bool {
    *timeout == camera_timeout_default()
}
fn world_reward() -> String {
    "world".into()
}
fn spawn_default() -> bool {
    true
}
fn camera_timeout_default() -> f64 {
    crate::reward::source::DEFAULT_TIMEOUT.as_secs_f64()
}

/// Longest wait a file may ask for one step's camera reward, s.
const MAX_CAMERA_TIMEOUT_S: f64 = 3600.0;

impl WorldSpec for QbotSpec {
    const NAME: &'static str = "qbot";
    const ABOUT: &'static str = "the Qbot quadruped of 002: 16 actions (4 bits, c = 3b - 2), positions = 5 | 9, observation = discrete | sensors, step_s, episode_steps, continuous, limit_penalty, reward_per_m, legs = symmetric | long-front-left, slip_noise, camera_lag_s; reward = world | camera (camera_prefix, spawn_camera, camera_timeout_s)";
    fn build(&self, seed: u64) -> Result<Box<dyn Env>, EnvError> {
        let env = QbotEnv::new(self.world, seed)?;
        let bad = |reason: String| EnvError::BadConfig { env: "qbot", reason };
        match self.reward.as_str() {
            "world" => Ok(Box::new(env)),
            "camera" => {
                if !(self.camera_timeout_s.is_finite() && self.camera_timeout_s > 0.0 && self.camera_timeout_s <= MAX_CAMERA_TIMEOUT_S) {
                    return Err(bad(format!("camera_timeout_s {}: use (0, {MAX_CAMERA_TIMEOUT_S}] s", self.camera_timeout_s)));
                }
                let setup = CameraSetup {
                    prefix: self.camera_prefix.clone(),
                    spawn: self.spawn_camera,
                    timeout: Duration::from_secs_f64(self.camera_timeout_s),
                    seed,
                };
                Ok(Box::new(CameraEnv::new(env, &setup)?))
            }
            other => Err(bad(format!("reward {other:?}: use world or camera"))),
        }
    }
}

/// `frozen-lake`: Gymnasium's FrozenLake-v1 on the 4x4 map, 100-step limit.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FrozenLakeSpec {
    /// The ice is slippery (Gymnasium's `is_slippery`, default true): the intended move or either
    /// perpendicular one, a third each.
    #[serde(default = "slippery_default")]
    pub slippery: bool,
}

fn slippery_default() -> bool {
    true
}

impl WorldSpec for FrozenLakeSpec {
    const NAME: &'static str = "frozen-lake";
    const ABOUT: &'static str =
        "Gymnasium FrozenLake-v1 4x4 (16 states, 4 actions); slippery = true | false";
    fn build(&self, seed: u64) -> Result<Box<dyn Env>, EnvError> {
        Ok(Box::new(FrozenLake::new(self.slippery, seed)))
    }
}

/// `cartpole`: Gymnasium's CartPole-v1 (4 sensor readings, 2 actions, 500-step limit); no parameters.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CartPoleSpec {}

impl WorldSpec for CartPoleSpec {
    const NAME: &'static str = "cartpole";
    const ABOUT: &'static str =
        "Gymnasium CartPole-v1 (4 sensor readings: x, x_dot, theta, theta_dot; 2 actions; 500-step limit)";
    fn build(&self, seed: u64) -> Result<Box<dyn Env>, EnvError> {
        Ok(Box::new(CartPole::new(seed)))
    }
}

/// `taxi`: Gymnasium's Taxi-v3 (500 states, 6 actions, 200-step limit); no parameters.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TaxiSpec {}

impl WorldSpec for TaxiSpec {
    const NAME: &'static str = "taxi";
    const ABOUT: &'static str = "Gymnasium Taxi-v3 (500 states, 6 actions, 200-step limit)";
    fn build(&self, seed: u64) -> Result<Box<dyn Env>, EnvError> {
        Ok(Box::new(Taxi::new(seed)))
    }
}

/// `copy`: the algorithmic Copy task (gym's Copy-v0, its length curriculum); no parameters.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CopySpec {}

impl WorldSpec for CopySpec {
    const NAME: &'static str = "copy";
    const ABOUT: &'static str = "gym Copy-v0: copy a tape of symbols, tapes grow as it succeeds (20 actions)";
    fn build(&self, seed: u64) -> Result<Box<dyn Env>, EnvError> {
        Ok(Box::new(CopyTask::new(seed)))
    }
}

impl WorldSpec for MazeConfig {
    const NAME: &'static str = "holland-maze";
    const ABOUT: &'static str =
        "Holland & Snaith's maze 1: 8 percepts, 4 sustained actions (positive_reward, negative_reward, step_cap...)";
    fn build(&self, seed: u64) -> Result<Box<dyn Env>, EnvError> {
        Ok(Box::new(HollandMaze::new(*self, seed)?))
    }
}

/// `epuck`: the e-puck of 004 in its 100 x 60 cm training arena, no firmware: 343 perception states
/// (Table 1 levels of three sensor pairs), 25 motor pairs, equation 9's reward, episodes ending on a
/// crash or after `episode_steps` (800 by default, equation 8's trial).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EPuckSpec {
    /// Steps (32 ms each) before an episode is cut, if the robot has not crashed.
    #[serde(default = "epuck_episode")]
    pub episode_steps: u64,
    /// How equation 9's V counts speed: `absolute` (the paper's |l| + |r|, default) or `forward`
    /// (only forward motion pays; a variant that stops a learner being paid for reversing blind).
    #[serde(default = "epuck_speed")]
    pub speed: String,
    /// `training` (100 x 60 cm, default) or `test` (110 x 100 cm, the paper's test environment).
    #[serde(default = "epuck_arena")]
    pub arena: String,
    /// Radius of the hidden zone, mm (0, the default: no zone). It is placed anew at each reset.
    #[serde(default)]
    pub zone_radius_mm: f64,
    /// Reward for passing through the zone, once an episode.
    #[serde(default = "epuck_zone_reward")]
    pub zone_reward: f64,
}

fn epuck_arena() -> String {
    "training".into()
}

fn epuck_zone_reward() -> f64 {
    1.0
}

/// The e-puck's settings an [`EPuckSpec`] names, checked: what the direct and the wired world are built
/// from.
#[derive(Debug, Clone, PartialEq)]
pub struct EPuckSettings {
    /// The arena.
    pub arena: Arena,
    /// How equation 9's V counts speed.
    pub speed: Speed,
    /// The hidden zone, if any.
    pub zone: Option<Zone>,
    /// Steps before an episode is cut (at least 1).
    pub episode_steps: u64,
}

impl EPuckSpec {
    /// The settings, checked (`env` names the world in errors).
    pub fn settings(&self, env: &'static str) -> Result<EPuckSettings, EnvError> {
        let bad = |reason: String| EnvError::BadConfig { env, reason };
        if self.episode_steps == 0 {
            return Err(bad("episode_steps must be at least 1".into()));
        }
        let speed = match self.speed.as_str() {
            "absolute" => Speed::Absolute,
            "forward" => Speed::Forward,
            other => return Err(bad(format!("speed {other:?}: use absolute or forward"))),
        };
        let arena = Arena::by_name(&self.arena)
            .ok_or_else(|| bad(format!("arena {:?}: use training or test", self.arena)))?;
        let ok = |x: f64| x.is_finite() && x >= 0.0;
        if !ok(self.zone_radius_mm) || !ok(self.zone_reward) {
            return Err(bad("the zone's radius and reward must be finite and >= 0".into()));
        }
        let zone = (self.zone_radius_mm != 0.0)
            .then_some(Zone { radius_mm: self.zone_radius_mm, reward: self.zone_reward });
        Ok(EPuckSettings { arena, speed, zone, episode_steps: self.episode_steps })
    }

    /// The world itself (the registry boxes it; the e-puck's own runners want its fitness).
    pub fn env(&self, seed: u64) -> Result<EPuckEnv, EnvError> {
        let s = self.settings("epuck")?;
        let env = EPuckEnv::in_arena(s.arena, seed).with_episode_steps(s.episode_steps).with_speed(s.speed);
        match s.zone {
            None => Ok(env),
            Some(zone) => env.with_zone(zone),
        }
    }
}

fn epuck_speed() -> String {
    "absolute".into()
}

fn epuck_episode() -> u64 {
    tether_emulator::world::epuck::EPISODE_STEPS
}

impl WorldSpec for EPuckSpec {
    const NAME: &'static str = "epuck";
    const ABOUT: &'static str =
        "the e-puck of 004 in its 100 x 60 cm arena: 343 perception states, 25 motor pairs, eq. 9 reward, crash or episode_steps (800); speed = absolute | forward, arena = training | test (110 x 100 cm), zone_radius_mm, zone_reward";
    fn build(&self, seed: u64) -> Result<Box<dyn Env>, EnvError> {
        Ok(Box::new(self.env(seed)?))
    }
}

/// `qbert-crawler`: the crawler's conditions, and how many actions make an episode (the task goes on
/// forever; the paper's run is 400 random actions, then the learned policy).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CrawlerSpec {
    /// Surface, slope, feet, sled.
    #[serde(flatten)]
    pub conditions: Conditions,
    /// Actions per episode (83 a minute on the robot: 100 is about 72 s).
    #[serde(default = "crawler_episode")]
    pub actions_per_episode: u64,
}

fn crawler_episode() -> u64 {
    100
}

impl WorldSpec for CrawlerSpec {
    const NAME: &'static str = "qbert-crawler";
    const ABOUT: &'static str =
        "the Qbert two-arm crawler: 4 arm states x 4 actions; surface, slope_deg, feet, sled_cargo_g, actions_per_episode";
    fn build(&self, seed: u64) -> Result<Box<dyn Env>, EnvError> {
        let env = CrawlerEnv::new(self.conditions, seed)?;
        Episodic::boxed(Box::new(env), self.actions_per_episode, None)
    }
}

/// `alice`: Alice in the X- or H-maze with no firmware, her four IR readings turned into compact-q's 15
/// states (the task the firmware performs on the chip), 3 actions, the paper's reward.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AliceSpec {
    /// `x` or `h`.
    #[serde(default = "x_maze")]
    pub maze: String,
    /// Learning cycles (200 ms each) per episode: the experiment's "episodes" are minutes by default.
    #[serde(default = "cycles_per_minute")]
    pub cycles_per_episode: u64,
}

fn x_maze() -> String {
    "x".into()
}
fn cycles_per_minute() -> u64 {
    tether_emulator::world::alice::CYCLES_PER_MINUTE
}

impl WorldSpec for AliceSpec {
    const NAME: &'static str = "alice";
    const ABOUT: &'static str =
        "Alice in the X- or H-maze without firmware: compact-q's 15 states, 3 actions (maze = x | h, cycles_per_episode)";
    fn build(&self, seed: u64) -> Result<Box<dyn Env>, EnvError> {
        let kind = MazeKind::from_name(&self.maze).ok_or_else(|| EnvError::BadConfig {
            env: "alice",
            reason: format!("maze {:?}: use x or h", self.maze),
        })?;
        Episodic::boxed(Box::new(AliceEnv::new(kind, seed)), self.cycles_per_episode, Some(alice_state))
    }
}

/// compact-q's 15 states from Alice's four readings (what the firmware computes on the chip).
fn alice_state(obs: &Observation) -> Observation {
    match obs {
        Observation::Sensors(v) if v.len() == 4 => Observation::Discrete(compact_q_state(&[v[0], v[1], v[2], v[3]])),
        other => other.clone(),
    }
}

/// A task that goes on forever (safe wandering, crawling) cut into episodes of a fixed number of steps,
/// with an optional discretisation of its observations. The robot goes on from where it was: only the
/// first reset puts it at its start.
#[derive(Debug)]
struct Episodic {
    env: Box<dyn Env>,
    per_episode: u64,
    steps: u64,
    started: bool,
    discretise: Option<fn(&Observation) -> Observation>,
    last: Observation,
}

impl Episodic {
    /// The wrapped world, boxed for the registry.
    fn boxed(
        env: Box<dyn Env>,
        per_episode: u64,
        discretise: Option<fn(&Observation) -> Observation>,
    ) -> Result<Box<dyn Env>, EnvError> {
        if per_episode == 0 {
            return Err(EnvError::BadConfig { env: env.name(), reason: "an episode needs at least one step".into() });
        }
        Ok(Box::new(Self { env, per_episode, steps: 0, started: false, discretise, last: Observation::Discrete(0) }))
    }

    fn view(&self, obs: &Observation) -> Observation {
        self.discretise.map_or_else(|| obs.clone(), |f| f(obs))
    }
}

impl Env for Episodic {
    fn name(&self) -> &'static str {
        self.env.name()
    }
    fn action_count(&self) -> usize {
        self.env.action_count()
    }
    fn state_count(&self) -> Option<usize> {
        if self.discretise.is_some() { Some(15) } else { self.env.state_count() }
    }
    fn reset(&mut self) -> Observation {
        self.steps = 0;
        if !self.started {
            self.started = true;
            let first = self.env.reset();
            self.last = self.view(&first);
        }
        self.last.clone()
    }
    fn step(&mut self, action: usize) -> Result<Step, EnvError> {
        let mut step = self.env.step(action)?;
        step.observation = self.view(&step.observation);
        self.last = step.observation.clone();
        self.steps += 1;
        step.truncated |= self.steps >= self.per_episode;
        Ok(step)
    }
}
