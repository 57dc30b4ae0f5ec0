//! tether-camera: the two processes of the camera reward, over iceoryx2 shared memory.
//!
//! `tether-camera` publishes 160 x 120 grey [`Frame`](tether_bridge::reward::Frame)s, captured from a V4L2
//! camera ([`v4l2`]) or rendered from the simulated robot's [`Pose`](tether_bridge::reward::Pose)
//! ([`render`]: an LED blob with sensor noise, motion blur and the camera's lag, deterministic for a seed).
//! `tether-reward` finds the LED in each frame ([`track`]: threshold mask and centroid, like the thesis'
//! OpenCV function), maps it to metres ([`calibration`]) and publishes
//! [`RewardSample`](tether_bridge::reward::RewardSample)s, which the bridge's
//! [`CameraReward`](tether_bridge::reward::CameraReward) turns into step rewards.
#![deny(missing_docs)]

pub mod calibration;
pub mod cli;
pub mod error;
pub mod parent;
pub mod render;
pub mod reward;
pub mod stats;
pub mod track;
pub mod v4l2;

pub use calibration::Calibration;
pub use error::CameraError;
