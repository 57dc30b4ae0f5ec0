//! The three fixed-size payloads that cross iceoryx2 shared memory between the simulated world (or the
//! learner loop), the camera process, the reward process and the bridge.
//!
//! Every type is `#[repr(C)]`, holds no pointers and no heap data, and derives `ZeroCopySend`, so the
//! bytes a publisher writes into shared memory are the value a subscriber in another process reads.
//! Types carry an explicit `type_name` so that a rename of a Rust module does not change the service's
//! identity (iceoryx2 refuses to connect ports whose payload type names differ).
//!
//! Times are nanoseconds on one clock that the whole pipeline shares: the world's clock in simulation
//! (the times the world stamps its poses with), `CLOCK_MONOTONIC` with a real camera (see
//! [`super::clock::monotonic_ns`]). Publication stamps (`published_ns`) are always `CLOCK_MONOTONIC`,
//! because they measure the pipeline, not the world.
// The ZeroCopySend derive expands to an `unsafe impl`; the derive checks `#[repr(C)]` and that every field
// is itself ZeroCopySend, which is the whole safety argument. Nothing else in this file is unsafe.
#![allow(unsafe_code)]

use iceoryx2::prelude::ZeroCopySend;

/// Width of a camera frame in pixels (the PlayStation Eye's 640 x 480 binned by 4).
pub const FRAME_WIDTH: usize = 160;
/// Height of a camera frame in pixels.
pub const FRAME_HEIGHT: usize = 120;
/// Bytes of one 8-bit grey frame.
pub const FRAME_PIXELS: usize = FRAME_WIDTH * FRAME_HEIGHT;

/// Where a frame came from.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[repr(u8)]
pub enum FrameSource {
    /// Rendered from the simulated robot's pose.
    Simulated = 0,
    /// Captured from a V4L2 camera.
    V4l2 = 1,
}

/// One 8-bit grey camera image, row-major, row 0 at the top.
#[derive(Debug, Clone, Copy, ZeroCopySend)]
#[repr(C)]
#[type_name("tether::reward::Frame")]
pub struct Frame {
    /// Counts frames from 0 for each run of the camera process (a restart starts again at 0).
    pub seq: u64,
    /// When the scene was captured (the pipeline's shared clock, see the module docs).
    pub capture_ns: u64,
    /// `CLOCK_MONOTONIC` when the camera process published the frame.
    pub published_ns: u64,
    /// The pose's sequence number a simulated frame was rendered from (`u64::MAX` for a real camera).
    pub pose_seq: u64,
    /// A [`FrameSource`] as its `u8` value.
    pub source: u8,
    /// Padding, zero.
    pub reserved: [u8; 7],
    /// The pixels, `FRAME_WIDTH * FRAME_HEIGHT` bytes, 0 black and 255 white.
    pub pixels: [u8; FRAME_PIXELS],
}

impl Default for Frame {
    fn default() -> Self {
        Self {
            seq: 0,
            capture_ns: 0,
            published_ns: 0,
            pose_seq: u64::MAX,
            source: FrameSource::Simulated as u8,
            reserved: [0; 7],
            pixels: [0; FRAME_PIXELS],
        }
    }
}

impl Frame {
    /// The grey level at column `x`, row `y`, or `None` outside the image.
    pub fn pixel(&self, x: usize, y: usize) -> Option<u8> {
        (x < FRAME_WIDTH && y < FRAME_HEIGHT).then(|| self.pixels[y * FRAME_WIDTH + x])
    }
}

/// [`RewardSample::flags`] bit: the LED was found and the centroid and position are meaningful.
pub const SAMPLE_VALID: u32 = 1 << 0;
/// [`RewardSample::flags`] bit: `displacement_m` compares with an earlier valid frame of this run of the
/// reward process (clear on its first frame after a (re)start, or when the previous frame had no LED).
pub const SAMPLE_HAS_DISPLACEMENT: u32 = 1 << 1;

/// What the reward process found in one frame.
#[derive(Debug, Clone, Copy, Default, PartialEq, ZeroCopySend)]
#[repr(C)]
#[type_name("tether::reward::RewardSample")]
pub struct RewardSample {
    /// Counts samples from 0 for each run of the reward process.
    pub seq: u64,
    /// The frame's [`Frame::seq`].
    pub frame_seq: u64,
    /// The frame's [`Frame::capture_ns`]: the instant of the world this sample describes.
    pub frame_ns: u64,
    /// The frame's [`Frame::published_ns`], carried so the bridge can measure the pipeline's latency.
    pub frame_published_ns: u64,
    /// `CLOCK_MONOTONIC` when the reward process published this sample.
    pub published_ns: u64,
    /// Centroid of the LED's mask in pixels (x to the right, y down; pixel centres at .5).
    pub centroid_px: [f32; 2],
    /// The centroid through the calibration: metres in the world's plane (x forward, y up).
    pub position_m: [f64; 2],
    /// Forward (x) displacement in metres since the previous valid frame, when
    /// [`SAMPLE_HAS_DISPLACEMENT`] is set; 0 otherwise.
    pub displacement_m: f64,
    /// Pixels in the LED's mask.
    pub mask_pixels: u32,
    /// Frames the reward process never saw between the previous one and this (a gap in `frame_seq`).
    pub frames_skipped: u32,
    /// [`SAMPLE_VALID`] and [`SAMPLE_HAS_DISPLACEMENT`].
    pub flags: u32,
    /// Padding, zero.
    pub reserved: u32,
}

impl RewardSample {
    /// Whether the LED was found in the frame.
    pub fn is_valid(&self) -> bool {
        self.flags & SAMPLE_VALID != 0
    }

    /// Whether [`Self::displacement_m`] is meaningful.
    pub fn has_displacement(&self) -> bool {
        self.flags & SAMPLE_HAS_DISPLACEMENT != 0
    }
}

/// Where the simulated robot's LED is: what a world publishes so the camera process can render it.
#[derive(Debug, Clone, Copy, Default, PartialEq, ZeroCopySend)]
#[repr(C)]
#[type_name("tether::reward::Pose")]
pub struct Pose {
    /// Counts poses from 0 for each publisher.
    pub seq: u64,
    /// The world's time of this pose in nanoseconds (the frame rendered from it is captured then).
    pub time_ns: u64,
    /// LED position forward along the track, metres.
    pub led_x_m: f64,
    /// LED position across the camera's view (up in the image), metres.
    pub led_y_m: f64,
}
