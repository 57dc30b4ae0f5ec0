//! `epuck-wired`: the e-puck of 004 driven through its firmware. The learner's action goes to the
//! emulated ATmega328P running the committed io-server-epuck image as an `Act` over the protocol, the
//! firmware sets the wheels' PWM duty and direction pins, and the wired world ([`EPuckWired`]) moves the
//! robot by what it reads off the pins and puts the IR readings on the ADC. The observation is the
//! firmware's `Observation`: eight 10-bit readings, each the e-puck's reading / 4, multiplied back by
//! [`ADC_STEP`] before the paper's perception levels are applied, so a state differs from the direct
//! world's only where a reading lies within one ADC step (4 counts) above a level's threshold.
//!
//! The same task as the direct `epuck` world (equation 9's reward from the wheel speeds and the eight
//! readings, the zone, crash or cap, eq. 7-8 fitness), stepped as the world steps: one Act at the start
//! of each 32 ms step, the Observe just after it ends. The experimenter is the host's part: it draws the
//! start poses (and the zone) from the world's seeded generator as the direct world does, carries the
//! robot there, watches for a body touching a wall (a crash, as in the direct world) and for the zone.

use super::registry::WorldSpec;
use super::worlds::{EPuckSettings, EPuckSpec};
use crate::link::{EmulatedLink, Link, LinkProfile};
use crate::session::{Session, SessionConfig};
use serde::{Deserialize, Serialize};
use std::time::Duration;
use tether_emulator::avr::Atmega328p;
use tether_emulator::board::Board;
use tether_emulator::image::{Image, MemoryLimits};
use tether_emulator::world::epuck::wired::ADC_STEP;
use tether_emulator::world::epuck::{
    ACTIONS, EPuckEnv, EPuckPins, EPuckWired, Episode, Fitness, SENSORS, STATES, state_of,
};
use tether_emulator::world::{Env, EnvError, Observation, Rig, Step};

/// The world's name in experiment files.
pub const NAME: &str = "epuck-wired";
/// The committed image.
const IMAGE: &[u8] = include_bytes!("../../../firmware/images/atmega328p/io-server-epuck.hex");
/// Where it lives, for messages.
const IMAGE_PATH: &str = "firmware/images/atmega328p/io-server-epuck.hex";
/// How long after a step's end the host sends its Observe, s: the world has set the ADC by then.
const AFTER_STEP_S: f64 = 1e-4;

/// `[world]` of `epuck-wired`: the keys of `epuck`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(transparent)]
pub struct EPuckWiredSpec(pub EPuckSpec);

impl WorldSpec for EPuckWiredSpec {
    const NAME: &'static str = NAME;
    const ABOUT: &'static str = "the e-puck of 004 through io-server-epuck on the emulated ATmega328P (PWM wheels, IR on the ADC); the epuck keys";
    fn build(&self, seed: u64) -> Result<Box<dyn Env>, EnvError> {
        Ok(Box::new(EPuckWiredEnv::new(self.0.settings(NAME)?, seed)?))
    }
}

fn device(e: impl std::fmt::Display) -> EnvError {
    EnvError::Device { env: NAME, reason: e.to_string() }
}

/// The e-puck behind its firmware, as an [`Env`].
#[derive(Debug)]
pub struct EPuckWiredEnv {
    session: Session<EmulatedLink>,
    readings: [f64; SENSORS],
    episode: Episode,
    /// Steps in which the world saw other than one Act (none when the host keeps to the steps).
    missed: u64,
    /// A device failure during a reset, reported by the next step.
    broken: Option<String>,
}

impl EPuckWiredEnv {
    /// The robot of `settings` behind the committed io-server-epuck image; `seed` drives start poses and
    /// sensor noise (the direct world's sequence for the same seed) and the link's timing.
    pub fn new(settings: EPuckSettings, seed: u64) -> Result<Self, EnvError> {
        let image = Image::parse(IMAGE, MemoryLimits::ATMEGA328P).map_err(device)?;
        let mut board = Atmega328p::new();
        board.load_flash(&image.flash).map_err(device)?;
        let world = EPuckWired::new(settings.arena.clone(), EPuckPins::IO_SERVER, seed);
        let rig = Rig::wired(Box::new(board), Box::new(world)).map_err(device)?;
        let link = EmulatedLink::over_rig(rig, IMAGE_PATH, LinkProfile::Uart, seed);
        let session = Session::open(link, SessionConfig::default()).map_err(device)?;
        let episode = Episode::new(settings.episode_steps, settings.speed, settings.zone);
        Ok(Self {
            session,
            readings: [0.0; SENSORS],
            episode,
            missed: 0,
            broken: None,
        })
    }

    /// The wired world (pose, contact, speeds, readings on the ADC).
    pub fn world(&self) -> Option<&EPuckWired> {
        self.session.link().world().and_then(|w| w.as_any().downcast_ref::<EPuckWired>())
    }

    fn world_mut(&mut self) -> Result<&mut EPuckWired, EnvError> {
        self.session
            .link_mut()
            .rig_mut()
            .world_mut()
            .and_then(|w| w.as_any_mut())
            .and_then(|w| w.downcast_mut::<EPuckWired>())
            .ok_or_else(|| device("the rig has no e-puck world"))
    }

    /// The session (link, counters).
    pub fn session(&self) -> &Session<EmulatedLink> {
        &self.session
    }

    /// The last readings, ps0..ps7, on the e-puck's scale (the firmware's times [`ADC_STEP`]).
    pub fn readings(&self) -> [f64; SENSORS] {
        self.readings
    }

    /// Steps in which the world saw no Act or more than one (0 for a run that kept to the steps).
    pub fn missed_steps(&self) -> u64 {
        self.missed
    }

    /// Equations 7-8 for the episode so far.
    pub fn fitness(&self) -> Fitness {
        self.episode.fitness()
    }

    /// Let emulated time run to just past the end of the world's current step.
    fn wait_for_step_end(&mut self) -> Result<(), EnvError> {
        let end = self.world().map(EPuckWired::next_step_cycle).ok_or_else(|| device("no e-puck world"))?;
        let hz = self.session.link().rig().cycle_hz().max(1) as f64;
        let now = self.session.link().rig().cycles();
        let wait_s = end.saturating_sub(now) as f64 / hz + AFTER_STEP_S;
        self.session.link_mut().pause(Duration::from_secs_f64(wait_s));
        Ok(())
    }

    /// The firmware's eight readings, back on the e-puck's scale.
    fn read(&mut self) -> Result<[f64; SENSORS], EnvError> {
        let obs = self.session.observe().map_err(device)?;
        if obs.sensors.len() != SENSORS {
            return Err(device(format!(
                "{} sensors in an Observation, not {SENSORS}: is this io-server-epuck?",
                obs.sensors.len()
            )));
        }
        Ok(std::array::from_fn(|i| f64::from(obs.sensors[i]) * ADC_STEP))
    }

    /// The experimenter's reset: a start (and the zone) drawn as the direct world draws them, the robot
    /// carried there, its first readings taken when the world's step ends.
    fn restart(&mut self) -> Result<(), EnvError> {
        let with_zone = self.episode.has_zone();
        let world = self.world_mut()?;
        let (p, heading) = world.random_pose();
        let centre = with_zone.then(|| world.random_pose().0);
        world.place(p, heading);
        self.episode.start(centre);
        self.wait_for_step_end()?;
        self.readings = self.read()?;
        Ok(())
    }
}

impl Env for EPuckWiredEnv {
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
        self.episode.start(None);
        if let Err(e) = self.restart() {
            // The next step reports it.
            self.broken = Some(e.to_string());
            self.readings = [0.0; SENSORS];
        }
        Observation::Discrete(state_of(&self.readings))
    }

    fn step(&mut self, action: usize) -> Result<Step, EnvError> {
        let (left, right) =
            EPuckEnv::motors_for(action).ok_or(EnvError::BadAction { env: NAME, action, count: ACTIONS })?;
        if let Some(reason) = self.broken.take() {
            return Err(device(reason));
        }
        if self.episode.is_over() {
            return Err(EnvError::EpisodeOver { env: NAME });
        }
        // ACTIONS is 25: the action fits the wire's byte.
        self.session.act(action as u8).map_err(device)?;
        self.wait_for_step_end()?;
        self.readings = self.read()?;
        let world = self.world().ok_or_else(|| device("no e-puck world"))?;
        let one_act = world.last_step_markers() == 1;
        let contact = world.robot().contact();
        let position = world.robot().position();
        self.missed += u64::from(!one_act);
        Ok(self.episode.end_step((left, right), &self.readings, contact, position))
    }

    fn score(&self) -> Option<f64> {
        Some(self.fitness().total())
    }
}
