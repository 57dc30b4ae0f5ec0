//! Errors of the camera and reward processes.
use std::path::PathBuf;

/// What can go wrong capturing, rendering or tracking frames.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum CameraError {
    /// The V4L2 device could not be opened.
    #[error(
        "no V4L2 camera at {}: {source} (plug one in, check `ls /dev/video*` and membership of the video group, \
         or run `tether-camera --sim` to render frames from the simulated robot's pose)",
        path.display()
    )]
    Open {
        /// The device path.
        path: PathBuf,
        /// The OS error.
        source: std::io::Error,
    },
    /// The device opened but is not a camera this program can read.
    #[error("{} is not a usable capture device: {what}", path.display())]
    Unsupported {
        /// The device path.
        path: PathBuf,
        /// What is missing.
        what: String,
    },
    /// Capturing a frame failed.
    #[error("capturing from {}: {source}", path.display())]
    Capture {
        /// The device path.
        path: PathBuf,
        /// The OS error.
        source: std::io::Error,
    },
    /// A calibration or tracking parameter is out of range.
    #[error("{name} = {value} is out of range: {expected}")]
    Parameter {
        /// The parameter.
        name: &'static str,
        /// Its value.
        value: f64,
        /// What it should be.
        expected: &'static str,
    },
}
