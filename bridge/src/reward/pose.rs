//! What a simulated world's loop calls to show its robot to the camera process.
use super::clock::seconds_to_ns;
use super::error::RewardError;
use super::payload::Pose;
use super::services::{IpcNode, Outbox, Services, node};

/// Publishes the LED's position; `tether-camera --sim` renders one frame from every pose it gets.
///
/// Any world can feed it: call [`PosePublisher::publish`] with the world's time and the LED's position
/// whenever the camera should take a picture, at the end of each step at least (the bridge asks for the
/// reward at a step's end), and more often for motion blur and a realistic frame rate.
#[derive(Debug)]
pub struct PosePublisher {
    // Declared before the node: ports go before the node that made them.
    outbox: Outbox<Pose>,
    node: IpcNode,
    seq: u64,
}

impl PosePublisher {
    /// Opens `services`' pose topic with a node of its own named `node_name`.
    pub fn connect(services: &Services, node_name: &str) -> Result<Self, RewardError> {
        let node = node(node_name)?;
        let outbox = services.outbox::<Pose>(&node)?;
        Ok(Self {
            outbox,
            node,
            seq: 0,
        })
    }

    /// Publishes the LED at (`led_x_m`, `led_y_m`) metres at the world's `time_ns`; returns the pose sent.
    pub fn publish(
        &mut self,
        time_ns: u64,
        led_x_m: f64,
        led_y_m: f64,
    ) -> Result<Pose, RewardError> {
        let pose = Pose {
            seq: self.seq,
            time_ns,
            led_x_m,
            led_y_m,
        };
        self.outbox.send_with(|slot| *slot = pose)?;
        self.seq += 1;
        Ok(pose)
    }

    /// [`Self::publish`] with the world's time in seconds (as the worlds of `tether-emulator` keep it).
    pub fn publish_at_seconds(
        &mut self,
        time_s: f64,
        led: (f64, f64),
    ) -> Result<Pose, RewardError> {
        self.publish(seconds_to_ns(time_s), led.0, led.1)
    }

    /// Hands a (re)started camera the newest pose: call this while the world waits (the bridge's
    /// [`super::CameraLink`] does it while waiting for a reward).
    pub fn keep_connected(&self) -> Result<(), RewardError> {
        self.outbox.keep_connected()
    }

    /// Cameras subscribed now (0 while `tether-camera --sim` is not running).
    pub fn subscribers(&self) -> usize {
        self.outbox.subscribers()
    }

    /// This publisher's node (to list or clean up iceoryx2 state).
    pub fn node(&self) -> &IpcNode {
        &self.node
    }
}
