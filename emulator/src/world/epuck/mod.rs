//! The e-puck of the relational Q-learning paper (004_97e26140aa8600e7.txt, section 4): a 70 mm
//! differential-drive robot with eight IR proximity sensors (six on the front half, two at the back),
//! learning to wander its 100 x 60 cm training arena without touching the walls (and tested in its
//! 110 x 100 cm test arena), rewarded for passing a hidden zone.
//!
//! The files: [`body`] (wheels, the sensors' placement and distance-to-reading curve), [`arena`] (the
//! walls of both arenas), [`perception`] (the paper's Table 1 levels and the packed state index), [`direct`] (the
//! [`Env`](crate::world::Env): actions, the reward of equation 9 and the zone, episodes, fitness), [`episode`]
//! (a step's end, reward and fitness, shared by both worlds), [`wired`]
//! (the same robot behind io-server-epuck on an emulated ATmega328P: PWM wheels, IR readings on the ADC). Rays and walls come from
//! [`alice::geometry`](crate::world::alice::geometry). Every run is deterministic for its seed.

pub mod arena;
pub mod body;
pub mod direct;
pub mod episode;
pub mod perception;
pub mod wired;

pub use arena::Arena;
pub use body::{EPuck, SENSOR_ANGLES, SENSORS};
pub use direct::{
    ACTIONS, EPISODE_STEPS, EPuckEnv, FITNESS_TRIALS, Fitness, MOTOR_CHOICES, STEP_S, Speed, Zone,
    gain, trial_gain,
};
pub use episode::Episode;
pub use perception::{LEVELS, Level, STATES, state_of};
pub use wired::{EPuckPins, EPuckWired};

#[cfg(test)]
mod tests;
