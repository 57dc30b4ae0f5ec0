//! The reward process' logic, apart from its loop: one frame in, one [`RewardSample`] out.
use tether_bridge::reward::payload::{SAMPLE_HAS_DISPLACEMENT, SAMPLE_VALID};
use tether_bridge::reward::{Frame, RewardSample};

use crate::calibration::Calibration;
use crate::track::Tracker;

/// Turns frames into reward samples: finds the LED, maps it to metres, differences it with the last one.
#[derive(Debug, Clone)]
pub struct RewardTracker {
    tracker: Tracker,
    calibration: Calibration,
    seq: u64,
    previous_x_m: Option<f64>,
    last_frame_seq: Option<u64>,
}

impl RewardTracker {
    /// A tracker with these parameters; its sample numbers start at 0.
    pub fn new(tracker: Tracker, calibration: Calibration) -> Self {
        Self {
            tracker,
            calibration,
            seq: 0,
            previous_x_m: None,
            last_frame_seq: None,
        }
    }

    /// Fills `out` with what `frame` shows; `published_ns` is stamped by the caller just before sending.
    pub fn sample(&mut self, frame: &Frame, out: &mut RewardSample) {
        let frames_skipped = match self.last_frame_seq {
            Some(last) if frame.seq > last.saturating_add(1) => frame.seq - last - 1,
            // The camera restarted: what it saw in between is unknown, so no displacement spans it.
            Some(last) if frame.seq <= last => {
                self.previous_x_m = None;
                0
            }
            _ => 0,
        };
        self.last_frame_seq = Some(frame.seq);
        *out = RewardSample {
            seq: self.seq,
            frame_seq: frame.seq,
            frame_ns: frame.capture_ns,
            frame_published_ns: frame.published_ns,
            frames_skipped: u32::try_from(frames_skipped).unwrap_or(u32::MAX),
            ..RewardSample::default()
        };
        self.seq += 1;
        match self.tracker.find(&frame.pixels) {
            Ok(d) => {
                let (x, y) = self.calibration.to_world(d.centroid_px.0, d.centroid_px.1);
                out.centroid_px = [d.centroid_px.0 as f32, d.centroid_px.1 as f32];
                out.position_m = [x, y];
                out.mask_pixels = d.pixels;
                out.flags = SAMPLE_VALID;
                if let Some(prev) = self.previous_x_m {
                    out.displacement_m = x - prev;
                    out.flags |= SAMPLE_HAS_DISPLACEMENT;
                }
                self.previous_x_m = Some(x);
            }
            Err(miss) => {
                out.mask_pixels = match miss {
                    crate::track::Miss::TooFew(n) | crate::track::Miss::TooMany(n) => n,
                };
                self.previous_x_m = None;
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::render::{SimCamera, SimConfig};
    use tether_bridge::reward::Pose;

    #[test]
    fn displacement_follows_the_led_and_gaps_are_counted() {
        let mut cam = SimCamera::new(SimConfig::default());
        let mut rt = RewardTracker::new(Tracker::default(), Calibration::default());
        let mut frame = Box::new(Frame::default());
        let mut s = RewardSample::default();
        for (i, seq) in [0u64, 1, 4].into_iter().enumerate() {
            cam.render(
                &Pose {
                    seq,
                    time_ns: seq * 1_000_000_000,
                    led_x_m: 0.1 * i as f64,
                    led_y_m: 0.0,
                },
                &mut frame.pixels,
            );
            frame.seq = seq;
            rt.sample(&frame, &mut s);
        }
        assert!(s.is_valid() && s.has_displacement());
        assert!((s.displacement_m - 0.1).abs() < 0.003, "{s:?}");
        assert_eq!(s.frames_skipped, 2);
        assert_eq!(s.seq, 2);
    }

    #[test]
    fn a_dark_frame_is_an_invalid_sample_and_breaks_the_displacement_chain() {
        let mut rt = RewardTracker::new(Tracker::default(), Calibration::default());
        let mut s = RewardSample::default();
        rt.sample(&Frame::default(), &mut s);
        assert!(!s.is_valid() && !s.has_displacement());
    }
}
