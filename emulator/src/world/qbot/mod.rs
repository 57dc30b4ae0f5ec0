//! Qbot, the quadruped of 002_1399245238a6bee6.txt (the Qbot thesis), that learns to walk on a rig
//! with an off-board camera tracking an LED on its back.
//!
//! # The robot
//!
//! Four independent servo channels ([`geometry`]): one single-link hind leg on each side, and two
//! motors of the parallel (five-bar) mechanism that both front legs share (lateral symmetry: each
//! front channel drives the matching servo of the left and the right leg). Each joint is limited to a
//! collision-free range; the task ([`task`]) moves every motor each step by `c = 3b - 2` grid
//! positions from the action's bit `b`, shows the positions to the learner (state index or values in
//! [0, 1]) and pays the LED's displacement along the rig.
//!
//! # The gait model (assumed: quasi-static, stepped every 2 ms while a servo moves)
//!
//! * **Servos** slew at 375 degrees a second (the MG995's 0.16 s per 60 degrees) to their targets.
//! * **Loads** ([`contact`]): the rigid chassis rests on a compliant floor on its four feet and, when
//!   the front feet are folded up above it, on a PLA chest skid. Force and moment balance about the
//!   centre of mass, with the floor's compliance sharing the load among the contacts, give each
//!   contact's share of the weight: a foot the body is lifted off carries nothing; a hind leg swept
//!   away from the vertical is shorter and hands its load to the other diagonal.
//! * **Motion** ([`body`]): a foot moves relative to the body as its joints turn; the body moves on the
//!   floor (forward, sideways, turning) so that the contacts slip as little as possible, each weighted
//!   by its load times its grip (rubber feet 0.8, the chest 0.25). A loaded foot swept back therefore
//!   pushes the body forward; a foot swept forward while unloaded (lifted, or on the short side of the
//!   diagonal) costs little; the same foot swept forward while loaded pulls the body back.
//! * **Only coordinated sequences walk.** The body's motion over a path of joint angles is a line
//!   integral of the loads times the feet's motion; along any path that one motor moves back and forth
//!   alone it retraces itself exactly (the loads are taken at the middle of each physics step), so a
//!   single leg paddling, whatever its rhythm, goes nowhere. Progress needs a loop in the joint space
//!   of two or more motors: the front pair lifting, swinging, lowering and pushing, or the hind legs
//!   trading the load between diagonals while they sweep.
//! * **Camera**: the reward is the LED's displacement along the rig as the camera shows it, which
//!   may lag the robot (`camera_lag_s`, [`camera`]): with a lag longer than the step, a step is paid
//!   for the motion of the one before.
//! * **Heading**: unequal pushes on the left and right turn the body; the reward counts the LED's
//!   motion along the rig, so a robot that turns away earns less, as the thesis' camera saw it.
//! * **Noise**: each physics step's motion is scaled by `1 + slip_noise * N(0, 1)` from the world's
//!   seeded generator; the run is deterministic for its seed, and exact with `slip_noise = 0`.
//! * **The longer front-left leg** ([`geometry::Legs::LongFrontLeft`]) stands that foot lower and
//!   further forward: the body rolls and pitches onto it and the loads shift, but a gait still walks.
//!
//! The world runs directly ([`QbotEnv`]) or behind the emulated ATmega328P running io-server's qbot
//! pin map ([`QbotWired`]), where the servo targets are the pulse widths the firmware makes (the
//! bridge's `qbot-wired` experiment world drives that board over the protocol).
//!
//! A camera renderer is fed from [`QbotEnv::pose`] / [`QbotWired::pose`]: the LED's x along the rig
//! (the camera's horizontal axis), y across it, in metres, and the heading.

pub mod body;
pub mod camera;
pub mod contact;
pub mod direct;
pub mod geometry;
pub mod task;
pub mod wired;

#[cfg(test)]
mod tests;

pub use body::{Body, Pose};
pub use direct::QbotEnv;
pub use geometry::Legs;
pub use task::{ObservationKind, Positions, QbotConfig};
pub use wired::QbotWired;

/// The world's name, as experiment files and logs give it.
pub const NAME: &str = "qbot";
