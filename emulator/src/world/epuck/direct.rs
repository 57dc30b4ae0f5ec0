//! The e-puck driven directly by a learner ([`Env`]), the paper's task (section 4.2).
//!
//! * Action: a pair of motor choices (left, right) from [`MOTOR_CHOICES`] = {-500, -100, 200, 300, 500}
//!   steps/s (-64.4 .. 64.4 mm/s), 25 actions, `left_index * 5 + right_index`, held for one 32 ms step.
//! * Observation: [`Observation::Discrete`], the packed perception state of
//!   [`state_of`](super::perception::state_of), 343 states.
//! * Reward: the trial gain of equation 9, `T = V (1 - sqrt(dV)) (1 - i)`, each term normalised to 0..1
//!   as in Floreano and Mondada's fitness the paper takes it from: `V = (|l| + |r|) / 2000`,
//!   `dV = |l - r| / 2000`, `i` = the most active of the eight sensors / 4095 ([`trial_gain`]).
//! * Episodes: the paper's Figure 6 measures steps per episode, and a robot that fulfils the task is
//!   "moved from its initial position" to repeat it: an episode ends (terminated) when a used sensor
//!   reads CRASHED or the body meets a wall, and is cut (truncated) after [`EPISODE_STEPS`] = 800 steps,
//!   the trial length of equation 8 (or another cap, [`EPuckEnv::with_episode_steps`]). A reset puts the robot at a random free pose (seeded) at least
//!   the sensor range from every wall.
//! * The hidden zone (section 4.2, [`Zone`], off unless [`EPuckEnv::with_zone`]): a disc placed at a
//!   random free spot at each reset, which no sensor sees; the first step of an episode that ends
//!   inside it adds the zone's reward (the zone term of the reward).
//! * Fitness (equations 7-8, [`Fitness`]): per episode (one trial), `S = sum of T / 800` and
//!   `Delta` = whether the zone was passed; equation 7's fitness is the sum of `S + Delta` over four
//!   trials ([`Fitness::of_trials`]).

use super::arena::Arena;
use super::body::{DIAMETER_MM, EPuck, MAX_SPEED, RANGE_MM, READING_MAX, SENSORS};
use super::episode::Episode;
use super::perception::{STATES, state_of};
use crate::rng::Rng;
use crate::world::alice::geometry::Vec2;
use crate::world::env::{rng_checkpoint, rng_from_checkpoint};
use crate::world::{Env, EnvError, Observation, Step};

/// One simulation step, s (the paper's Webots step).
pub const STEP_S: f64 = 0.032;
/// Steps before an episode is cut (equation 8's 800 steps a trial).
pub const EPISODE_STEPS: u64 = 800;
/// The motor values a learner chooses from, steps/s.
pub const MOTOR_CHOICES: [f64; 5] = [-500.0, -100.0, 200.0, 300.0, 500.0];
/// Number of actions: every (left, right) pair of [`MOTOR_CHOICES`].
pub const ACTIONS: usize = MOTOR_CHOICES.len() * MOTOR_CHOICES.len();
/// Tries at a random start pose before falling back to [`FALLBACK_START`].
const START_TRIES: usize = 1000;
/// A pose known to be free in any arena at least 250 mm wide and deep.
pub(super) const FALLBACK_START: Vec2 = Vec2::new(125.0, 125.0);
/// The world's name.
const NAME: &str = "epuck";
/// Trials that make equation 7's fitness.
pub const FITNESS_TRIALS: usize = 4;

/// The hidden zone: a disc on the floor the robot is rewarded for passing through.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Zone {
    /// Radius, mm.
    pub radius_mm: f64,
    /// Reward added on the step the robot first enters it in an episode.
    pub reward: f64,
}

/// Equations 7-8 for one trial (an episode).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Fitness {
    /// Equation 8: the trial's gains `T` summed and divided by the trial's 800 steps.
    pub s: f64,
    /// Equation 7's `Delta`: the robot passed through the zone.
    pub zone: bool,
}

impl Fitness {
    /// `S + Delta`, the trial's share of equation 7.
    pub fn total(self) -> f64 {
        self.s + f64::from(u8::from(self.zone))
    }

    /// Equation 7: the sum of `S + Delta` over consecutive trials (the paper's four).
    pub fn of_trials(trials: &[Fitness]) -> f64 {
        trials.iter().map(|f| f.total()).sum()
    }
}

/// Equation 9's trial gain for wheel speeds `left`, `right` (steps/s) and the eight readings.
pub fn trial_gain(left: f64, right: f64, readings: &[f64; SENSORS]) -> f64 {
    gain(Speed::Absolute, left, right, readings)
}

/// How equation 9's `V` counts the wheels' speeds.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Speed {
    /// The paper's words: the sum of the absolute speeds, so reversing pays as well as going forward
    /// (and with the back sensors unused, a learner may learn to reverse blind).
    #[default]
    Absolute,
    /// Only forward motion pays: `V = max(0, l + r) / 2000` (a variant, not the paper's).
    Forward,
}

/// Equation 9's trial gain with `V` counted as `speed` says.
pub fn gain(speed: Speed, left: f64, right: f64, readings: &[f64; SENSORS]) -> f64 {
    let v = match speed {
        Speed::Absolute => (left.abs() + right.abs()) / (2.0 * MAX_SPEED),
        Speed::Forward => (left + right).max(0.0) / (2.0 * MAX_SPEED),
    };
    let dv = ((left - right).abs() / (2.0 * MAX_SPEED)).min(1.0);
    let i = readings.iter().copied().fold(0.0, f64::max) / READING_MAX;
    v * (1.0 - dv.sqrt()) * (1.0 - i)
}

/// The e-puck in an arena as an [`Env`].
#[derive(Debug, Clone)]
pub struct EPuckEnv {
    robot: EPuck,
    readings: [f64; SENSORS],
    episode: Episode,
}

impl EPuckEnv {
    /// The robot in the training arena; `seed` drives start poses and sensor noise.
    pub fn new(seed: u64) -> Self {
        Self::in_arena(Arena::training(), seed)
    }

    /// The robot in `arena`.
    pub fn in_arena(arena: Arena, seed: u64) -> Self {
        let robot = EPuck::new(arena, FALLBACK_START, 0.0, Rng::new(seed));
        Self {
            robot,
            readings: [0.0; SENSORS],
            episode: Episode::new(EPISODE_STEPS, Speed::Absolute, None),
        }
    }

    /// The same world with the hidden zone (placed anew at every [`Env::reset`]; a radius or reward
    /// that is not a finite number >= 0 is refused).
    pub fn with_zone(mut self, zone: Zone) -> Result<Self, EnvError> {
        let ok = |x: f64| x.is_finite() && x >= 0.0;
        if !ok(zone.radius_mm) || !ok(zone.reward) {
            return Err(EnvError::BadConfig { env: NAME, reason: "the zone's radius and reward must be finite and >= 0".into() });
        }
        self.episode.zone = Some(zone);
        Ok(self)
    }

    /// Where the zone is this episode (none without a zone, or before the first reset).
    pub fn zone_centre(&self) -> Option<Vec2> {
        self.episode.zone_centre()
    }

    /// Equations 7-8 for the episode so far.
    pub fn fitness(&self) -> Fitness {
        self.episode.fitness()
    }

    /// The same world with episodes cut after `steps` steps instead of [`EPISODE_STEPS`] (at least 1):
    /// a longer cap makes steps per episode tell a robot that avoids walls from one that is lucky.
    pub fn with_episode_steps(mut self, steps: u64) -> Self {
        self.episode.limit = steps.max(1);
        self
    }

    /// The same world with equation 9's `V` counted as `speed` says ([`Speed::Absolute`] by default).
    pub fn with_speed(mut self, speed: Speed) -> Self {
        self.episode.speed = speed;
        self
    }

    /// The robot.
    pub fn robot(&self) -> &EPuck {
        &self.robot
    }

    /// Put the robot at a pose (for tests and demonstrations) and start an episode there.
    pub fn reset_at(&mut self, position: Vec2, heading: f64) -> Observation {
        self.robot.place(position, heading);
        self.readings = self.robot.read_sensors();
        self.episode.start(None);
        Observation::Discrete(state_of(&self.readings))
    }

    /// The last readings, ps0..ps7.
    pub fn readings(&self) -> [f64; SENSORS] {
        self.readings
    }

    /// The wheel speeds of an action, steps/s.
    pub fn motors_for(action: usize) -> Option<(f64, f64)> {
        let n = MOTOR_CHOICES.len();
        (action < ACTIONS).then(|| (MOTOR_CHOICES[action / n], MOTOR_CHOICES[action % n]))
    }

    fn random_start(&mut self) -> (Vec2, f64) {
        random_pose(&mut self.robot)
    }
}

/// A random free pose for `robot` (at least the sensor range from every wall), drawn from its noise
/// generator: where a reset puts it, and where the hidden zone goes. The wired world's experimenter
/// draws with it too, so both worlds see the same starts for a seed.
pub fn random_pose(robot: &mut EPuck) -> (Vec2, f64) {
    let margin = DIAMETER_MM / 2.0 + RANGE_MM;
    let (w, d) = (robot.arena().width, robot.arena().depth);
    for _ in 0..START_TRIES {
        let rng = robot.rng_mut();
        let p = Vec2::new(rng.unit() * w, rng.unit() * d);
        let heading = rng.unit() * std::f64::consts::TAU;
        if robot.arena().is_free(p, margin) {
            return (p, heading);
        }
    }
    (FALLBACK_START, 0.0)
}

impl Env for EPuckEnv {
    fn name(&self) -> &'static str {
        NAME
    }

    fn action_count(&self) -> usize {
        ACTIONS
    }

    fn state_count(&self) -> Option<usize> {
        Some(STATES)
    }

    fn reset(&mut self) -> Observation {
        let (p, heading) = self.random_start();
        if self.episode.has_zone() {
            // Drawn only with a zone, so worlds without one keep their sequence of start poses.
            let (centre, _) = self.random_start();
            self.episode.start(Some(centre));
        }
        self.reset_at(p, heading)
    }

    fn step(&mut self, action: usize) -> Result<Step, EnvError> {
        let (left, right) = Self::motors_for(action).ok_or(EnvError::BadAction {
            env: NAME,
            action,
            count: ACTIONS,
        })?;
        if self.episode.is_over() {
            return Err(EnvError::EpisodeOver { env: NAME });
        }
        self.robot.drive(left, right, STEP_S);
        self.readings = self.robot.read_sensors();
        Ok(self.episode.end_step((left, right), &self.readings, self.robot.contact(), self.robot.position()))
    }

    fn score(&self) -> Option<f64> {
        Some(self.fitness().total())
    }

    fn save(&self) -> Option<serde_json::Value> {
        Some(rng_checkpoint(NAME, self.robot.rng()))
    }

    fn load(&mut self, saved: &serde_json::Value) -> Result<(), EnvError> {
        *self.robot.rng_mut() = rng_from_checkpoint(NAME, saved)?;
        self.episode.end();
        Ok(())
    }
}
