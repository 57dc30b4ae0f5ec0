//! `qbot-wired`: the Qbot quadruped driven through its firmware. The learner's action goes to the
//! emulated ATmega328P running the committed io-server-qbot (5 grid positions) or io-server-qbot9
//! image as an `Act` over the protocol, the firmware turns its bits into servo pulses, and the wired
//! world ([`QbotWired`]) moves the robot by the pulse widths it reads off the pins. The observation is
//! the firmware's `Observation` (the four positions and the limit mask), the reward the LED's
//! displacement along the rig as the camera shows it, less the range-limit penalty: the same task as
//! the direct `qbot` world, with the firmware's timing (the servos' pulses one after another in the
//! 20 ms frame, the UART's round trips) in the loop.

use super::registry::WorldSpec;
use crate::link::{EmulatedLink, Link, LinkProfile};
use crate::session::{Session, SessionConfig};
use serde::{Deserialize, Serialize};
use std::time::Duration;
use tether_emulator::avr::Atmega328p;
use tether_emulator::image::{Image, MemoryLimits};
use tether_emulator::world::qbot::camera::LaggedCamera;
use tether_emulator::world::qbot::task::ACTIONS;
use tether_emulator::world::qbot::{ObservationKind, Positions, QbotConfig, QbotWired};
use tether_emulator::world::{Env, EnvError, Observation, Rig, Step};

/// The world's name in experiment files.
pub const NAME: &str = "qbot-wired";
/// The image with 5 grid positions a motor.
const IMAGE_5: &[u8] = include_bytes!("../../../firmware/images/atmega328p/io-server-qbot.hex");
/// The image with 9.
const IMAGE_9: &[u8] = include_bytes!("../../../firmware/images/atmega328p/io-server-qbot9.hex");
/// How often the camera samples the LED while a step runs, s.
const CAMERA_SAMPLE_S: f64 = 0.01;
/// How long the experimenter's reset waits for the servos after re-centring them, s.
const RESET_SETTLE_S: f64 = 0.5;
/// A wait shorter than this (s) is done: the link's clock counts whole board cycles, so a smaller
/// pause might not move it at all.
const MIN_WAIT_S: f64 = 1e-6;
/// Servo channels, and the Observation sensor that holds the limit mask after them.
const CHANNELS: usize = 4;

/// `[world]` of `qbot-wired`: the same keys as `qbot` (positions 5 or 9, the committed images).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
#[serde(transparent)]
pub struct QbotWiredSpec(pub QbotConfig);

impl WorldSpec for QbotWiredSpec {
    const NAME: &'static str = NAME;
    const ABOUT: &'static str = "the Qbot quadruped through io-server-qbot / qbot9 on the emulated ATmega328P (the qbot keys; positions = 5 | 9)";
    fn build(&self, seed: u64) -> Result<Box<dyn Env>, EnvError> {
        Ok(Box::new(QbotWiredEnv::new(self.0, seed)?))
    }
}

/// The quadruped behind its firmware, as an [`Env`].
#[derive(Debug)]
pub struct QbotWiredEnv {
    config: QbotConfig,
    session: Session<EmulatedLink>,
    positions: Positions,
    camera: LaggedCamera,
    steps: u64,
    started: bool,
}

fn device(e: impl std::fmt::Display) -> EnvError {
    EnvError::Device {
        env: NAME,
        reason: e.to_string(),
    }
}

impl QbotWiredEnv {
    /// The robot of `config` behind the image for its grid; `seed` drives the footing noise and the
    /// link's timing.
    pub fn new(config: QbotConfig, seed: u64) -> Result<Self, EnvError> {
        config.check()?;
        let (bytes, name) = match config.positions {
            5 => (IMAGE_5, "firmware/images/atmega328p/io-server-qbot.hex"),
            9 => (IMAGE_9, "firmware/images/atmega328p/io-server-qbot9.hex"),
            n => {
                return Err(EnvError::BadConfig {
                    env: NAME,
                    reason: format!(
                        "positions {n}: the firmware images have 5 (io-server-qbot) or 9 (io-server-qbot9)"
                    ),
                });
            }
        };
        let image = Image::parse(bytes, MemoryLimits::ATMEGA328P).map_err(device)?;
        let mut board = Atmega328p::new();
        board.load_flash(&image.flash).map_err(device)?;
        let world = QbotWired::new(&config, seed)?;
        let rig = Rig::wired(Box::new(board), Box::new(world)).map_err(device)?;
        let link = EmulatedLink::over_rig(rig, name, LinkProfile::Uart, seed);
        let session = Session::open(link, SessionConfig::default()).map_err(device)?;
        let positions = Positions::middle(config.positions);
        Ok(Self {
            config,
            session,
            positions,
            camera: LaggedCamera::new(config.camera_lag_s),
            steps: 0,
            started: false,
        })
    }

    /// The wired world (pose, servo angles, pulses).
    pub fn world(&self) -> Option<&QbotWired> {
        self.session
            .link()
            .world()
            .and_then(|w| w.as_any().downcast_ref::<QbotWired>())
    }

    fn world_mut(&mut self) -> Option<&mut QbotWired> {
        self.session
            .link_mut()
            .rig_mut()
            .world_mut()?
            .as_any_mut()?
            .downcast_mut::<QbotWired>()
    }

    fn now_s(&self) -> f64 {
        self.session.link().now().as_secs_f64()
    }

    fn led_x(&self) -> f64 {
        self.world().map_or(0.0, |w| w.pose().x)
    }

    /// Let emulated time run to `until_s`, the camera sampling the LED.
    fn wait_until(&mut self, until_s: f64) {
        loop {
            let now = self.now_s();
            if now + MIN_WAIT_S >= until_s {
                break;
            }
            let dt = (until_s - now).min(CAMERA_SAMPLE_S);
            self.session.link_mut().pause(Duration::from_secs_f64(dt));
            let (t, x) = (self.now_s(), self.led_x());
            self.camera.record(t, x);
        }
    }

    /// The firmware's positions and limit mask.
    fn read(&mut self) -> Result<(Positions, u16), EnvError> {
        let obs = self.session.observe().map_err(device)?;
        if obs.sensors.len() <= CHANNELS {
            return Err(device(format!(
                "{} sensors in an Observation, not 5: is this io-server-qbot?",
                obs.sensors.len()
            )));
        }
        let mut p = [0usize; CHANNELS];
        for (j, v) in p.iter_mut().enumerate() {
            *v = usize::from(obs.sensors[j]);
            if *v >= self.config.positions {
                return Err(device(format!(
                    "motor {j} at position {v} of {}",
                    self.config.positions
                )));
            }
        }
        Ok((Positions(p), obs.sensors[CHANNELS]))
    }

    fn observe(&self) -> Observation {
        let n = self.config.positions;
        match self.config.observation {
            ObservationKind::Discrete => Observation::Discrete(self.positions.index(n)),
            ObservationKind::Sensors => Observation::Sensors(self.positions.unit(n)),
        }
    }

    /// The experimenter's reset: the motors driven back to the middle, the robot carried back to the
    /// start of the rig.
    fn recentre(&mut self) -> Result<(), EnvError> {
        let n = self.config.positions;
        for a in self.positions.path_to(Positions::middle(n), n) {
            self.session.act(a as u8).map_err(device)?;
        }
        let until = self.now_s() + RESET_SETTLE_S;
        self.wait_until(until);
        let (p, _) = self.read()?;
        self.positions = p;
        if let Some(w) = self.world_mut() {
            w.place_at_start();
        }
        let t = self.now_s();
        self.camera.restart(t, 0.0);
        Ok(())
    }
}

impl Env for QbotWiredEnv {
    fn name(&self) -> &'static str {
        NAME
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
    fn reset(&mut self) -> Observation {
        self.steps = 0;
        if !(self.config.continuous && self.started) {
            // A device that fails here fails the next step too, which reports it.
            let _ = self.recentre();
        }
        self.started = true;
        self.observe()
    }
    fn step(&mut self, action: usize) -> Result<Step, EnvError> {
        if action >= ACTIONS {
            return Err(EnvError::BadAction {
                env: NAME,
                action,
                count: ACTIONS,
            });
        }
        let start = self.now_s();
        let before = self.camera.seen(start);
        self.session.act(action as u8).map_err(device)?;
        self.wait_until(start + self.config.step_s);
        let (p, mask) = self.read()?;
        self.positions = p;
        self.steps += 1;
        let seen = self.camera.seen(self.now_s());
        let reward = (seen - before) * self.config.reward_per_m
            - self.config.limit_penalty * f64::from(mask.count_ones());
        Ok(Step {
            observation: self.observe(),
            reward,
            terminated: false,
            truncated: self.steps >= self.config.episode_steps,
        })
    }
}
