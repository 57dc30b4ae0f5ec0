//! Command-line options shared by the two processes (they must agree on the services and calibration).
use clap::{Args, ValueEnum};
use tether_bridge::reward::{DEFAULT_PREFIX, WaitMode};

use crate::calibration::{
    Calibration, DEFAULT_LEFT_X_M, DEFAULT_METRES_PER_PIXEL, DEFAULT_TOP_Y_M,
};

/// Which iceoryx2 services to use.
#[derive(Debug, Clone, Args)]
pub struct ServiceArgs {
    /// Prefix of the iceoryx2 services: <PREFIX>/pose, <PREFIX>/frames, <PREFIX>/rewards. Every process
    /// of one pipeline (the world, tether-camera, tether-reward, the bridge) must use the same.
    #[arg(long, default_value = DEFAULT_PREFIX)]
    pub service: String,
}

/// Where the image lies in the world's plane (the camera looks orthogonally at the robot's track).
#[derive(Debug, Clone, Copy, Args)]
pub struct CalibrationArgs {
    /// Metres per pixel of the 160 x 120 frame (measure a known length on the track, divide by pixels).
    #[arg(long, default_value_t = DEFAULT_METRES_PER_PIXEL)]
    pub metres_per_pixel: f64,
    /// World x (forward, metres) at the frame's left edge.
    #[arg(long, default_value_t = DEFAULT_LEFT_X_M, allow_negative_numbers = true)]
    pub left_x: f64,
    /// World y (up, metres) at the frame's top edge.
    #[arg(long, default_value_t = DEFAULT_TOP_Y_M, allow_negative_numbers = true)]
    pub top_y: f64,
}

impl CalibrationArgs {
    /// The calibration, or what is wrong with it.
    pub fn calibration(&self) -> Result<Calibration, crate::CameraError> {
        if !(self.metres_per_pixel.is_finite() && self.metres_per_pixel > 0.0) {
            return Err(crate::CameraError::Parameter {
                name: "--metres-per-pixel",
                value: self.metres_per_pixel,
                expected: "a positive number",
            });
        }
        for (name, value) in [("--left-x", self.left_x), ("--top-y", self.top_y)] {
            if !value.is_finite() {
                return Err(crate::CameraError::Parameter {
                    name,
                    value,
                    expected: "a finite number",
                });
            }
        }
        Ok(Calibration {
            metres_per_pixel: self.metres_per_pixel,
            left_x_m: self.left_x,
            top_y_m: self.top_y,
        })
    }
}

/// How a process waits for its input.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, ValueEnum)]
pub enum Wait {
    /// Sleep on the iceoryx2 event until the producer notifies (little CPU, tens of microseconds more).
    #[default]
    Blocking,
    /// Spin on the subscriber (lowest latency, one core busy).
    Busy,
}

impl From<Wait> for WaitMode {
    fn from(w: Wait) -> Self {
        match w {
            Wait::Blocking => WaitMode::Blocking,
            Wait::Busy => WaitMode::BusyPoll,
        }
    }
}
