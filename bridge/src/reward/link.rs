//! A learner loop's one handle on the simulated camera pipeline: it publishes the world's poses and
//! receives the rewards, and keeps serving poses to a restarted camera while it waits for a reward.
use super::error::RewardError;
use super::pose::PosePublisher;
use super::services::Services;
use super::source::{CameraReward, RewardConfig, RewardSource, StepReward};

/// [`PosePublisher`] and [`CameraReward`] together, for a simulated world.
#[derive(Debug)]
pub struct CameraLink {
    /// Publish the world's LED pose here (at each step's end at least).
    pub pose: PosePublisher,
    /// The reward source (health events, counters, baseline).
    pub reward: CameraReward,
}

impl CameraLink {
    /// Opens both ends on `services`; node names are `<node_prefix>-world` and `<node_prefix>-reward`.
    pub fn connect(
        services: &Services,
        node_prefix: &str,
        config: RewardConfig,
    ) -> Result<Self, RewardError> {
        Ok(Self {
            pose: PosePublisher::connect(services, &format!("{node_prefix}-world"))?,
            reward: CameraReward::connect(services, &format!("{node_prefix}-reward"), config)?,
        })
    }
}

impl RewardSource for CameraLink {
    fn reward_for_step(&mut self, step_end_ns: u64) -> Result<StepReward, RewardError> {
        let pose = &self.pose;
        self.reward
            .reward_for_step_tending(step_end_ns, &mut || pose.keep_connected())
    }
}
