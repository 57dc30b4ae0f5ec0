//! The camera reward over iceoryx2 shared memory: the payloads the camera pipeline exchanges, the bridge's
//! [`RewardSource`] fed by it, and the [`PosePublisher`] a simulated world shows its robot to the camera with.
//!
//! ```text
//!  world loop ──Pose──▶ tether-camera ──Frame──▶ tether-reward ──RewardSample──▶ CameraReward (bridge)
//!  (PosePublisher)      (--sim render, or V4L2)  (threshold + centroid)          reward_for_step(t)
//! ```
//!
//! The processes are separate so a crash of one is survived by the others: iceoryx2 reclaims a dead
//! process' shared memory when the next node is created, a restarted publisher is connected to the
//! existing subscribers, and each publisher keeps its newest sample for late subscribers.
pub mod clock;
pub mod error;
pub mod health;
pub mod link;
pub mod payload;
pub mod pose;
pub mod services;
pub mod source;

pub use error::RewardError;
pub use health::{HealthEvent, StaleReason};
pub use link::CameraLink;
pub use payload::{
    FRAME_HEIGHT, FRAME_PIXELS, FRAME_WIDTH, Frame, FrameSource, Pose, RewardSample,
};
pub use pose::PosePublisher;
pub use services::{DEFAULT_PREFIX, Inbox, IpcNode, Outbox, Services, Topic};
pub use source::{CameraReward, RewardConfig, RewardSource, SourceStats, StepReward, WaitMode};
