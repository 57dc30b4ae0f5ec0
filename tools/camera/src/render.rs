//! The simulated camera: renders the LED on the robot's back from the pose the world publishes, the way
//! the thesis' PlayStation Eye saw it: a bright Gaussian blob on a dark, noisy background, smeared along
//! the motion during the exposure. Deterministic: the same seed and pose stream give the same pixels.
use tether_bridge::reward::{FRAME_HEIGHT, FRAME_PIXELS, FRAME_WIDTH, Pose};
use tether_emulator::rng::Rng;

use crate::calibration::Calibration;

/// Default background grey level (a dim room).
pub const DEFAULT_BACKGROUND: f64 = 20.0;
/// Default sensor noise, standard deviation in grey levels.
pub const DEFAULT_NOISE_SIGMA: f64 = 6.0;
/// Default LED blob radius (Gaussian sigma) in pixels.
pub const DEFAULT_LED_SIGMA_PX: f64 = 1.2;
/// Default LED peak brightness before the sensor saturates at 255 (an LED over-exposes its core).
pub const DEFAULT_LED_PEAK: f64 = 600.0;
/// Default exposure in nanoseconds of the world's time (motion blur spans this much of the path).
pub const DEFAULT_EXPOSURE_NS: u64 = 16_000_000;
/// Positions along the path averaged for motion blur.
const BLUR_SAMPLES: usize = 8;
/// The blob is drawn out to this many sigmas; beyond, it is below one grey level.
const BLOB_REACH_SIGMAS: f64 = 4.0;
/// The brightest a pixel gets.
const WHITE: f64 = 255.0;

/// How the simulated camera renders.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SimConfig {
    /// Seed of the sensor noise.
    pub seed: u64,
    /// Where the image lies in the world.
    pub calibration: Calibration,
    /// Background grey level.
    pub background: f64,
    /// Noise standard deviation in grey levels.
    pub noise_sigma: f64,
    /// LED blob sigma in pixels.
    pub led_sigma_px: f64,
    /// LED peak brightness (saturates at 255).
    pub led_peak: f64,
    /// Exposure in the world's nanoseconds.
    pub exposure_ns: u64,
}

impl Default for SimConfig {
    fn default() -> Self {
        Self {
            seed: 0,
            calibration: Calibration::default(),
            background: DEFAULT_BACKGROUND,
            noise_sigma: DEFAULT_NOISE_SIGMA,
            led_sigma_px: DEFAULT_LED_SIGMA_PX,
            led_peak: DEFAULT_LED_PEAK,
            exposure_ns: DEFAULT_EXPOSURE_NS,
        }
    }
}

/// Renders frames from poses; remembers the previous pose for motion blur.
#[derive(Debug, Clone)]
pub struct SimCamera {
    config: SimConfig,
    previous: Option<Pose>,
}

impl SimCamera {
    /// A camera rendering with `config`.
    pub fn new(config: SimConfig) -> Self {
        Self {
            config,
            previous: None,
        }
    }

    /// Renders `pose` into `out`; the noise depends only on the seed and the pose's time, so a world that
    /// publishes the same poses at the same times gets the same pixels, however many poses came before.
    pub fn render(&mut self, pose: &Pose, out: &mut [u8; FRAME_PIXELS]) {
        let c = &self.config;
        let mut rng = Rng::new(c.seed).fork(pose.time_ns);
        let path = self.blur_path(pose);
        let sigma = c.led_sigma_px.max(f64::MIN_POSITIVE);
        let reach = BLOB_REACH_SIGMAS * sigma;
        let (mut x0, mut x1, mut y0, mut y1) = (f64::MAX, f64::MIN, f64::MAX, f64::MIN);
        for &(x, y) in &path {
            x0 = x0.min(x - reach);
            x1 = x1.max(x + reach);
            y0 = y0.min(y - reach);
            y1 = y1.max(y + reach);
        }
        let weight = c.led_peak / path.len() as f64;
        let inv_two_var = 1.0 / (2.0 * sigma * sigma);
        for (row, line) in out
            .chunks_exact_mut(FRAME_WIDTH)
            .enumerate()
            .take(FRAME_HEIGHT)
        {
            let cy = row as f64 + 0.5;
            for (col, px) in line.iter_mut().enumerate() {
                let cx = col as f64 + 0.5;
                let mut level = c.background + c.noise_sigma * rng.normal();
                if cx >= x0 && cx <= x1 && cy >= y0 && cy <= y1 {
                    level += weight
                        * path
                            .iter()
                            .map(|&(x, y)| {
                                (-((cx - x).powi(2) + (cy - y).powi(2)) * inv_two_var).exp()
                            })
                            .sum::<f64>();
                }
                *px = level.round().clamp(0.0, WHITE) as u8;
            }
        }
        self.previous = Some(*pose);
    }

    /// The LED's image positions during the exposure ending at the pose, interpolated from the previous
    /// pose (the world moves the robot linearly between poses, as far as the camera can tell).
    fn blur_path(&self, pose: &Pose) -> [(f64, f64); BLUR_SAMPLES] {
        let cal = &self.config.calibration;
        let now = cal.to_pixels(pose.led_x_m, pose.led_y_m);
        let mut path = [now; BLUR_SAMPLES];
        let Some(prev) = self.previous.filter(|p| p.time_ns < pose.time_ns) else {
            return path;
        };
        let before = cal.to_pixels(prev.led_x_m, prev.led_y_m);
        let span = (pose.time_ns - prev.time_ns) as f64;
        for (j, point) in path.iter_mut().enumerate() {
            let back = self.config.exposure_ns as f64 * j as f64 / (BLUR_SAMPLES - 1) as f64;
            // Fraction of the way from the pose back to the previous one; before that, it stood there.
            let f = (back / span).min(1.0);
            *point = (
                now.0 + (before.0 - now.0) * f,
                now.1 + (before.1 - now.1) * f,
            );
        }
        path
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::track::Tracker;

    /// Well above background and noise: light from the LED.
    const LIT: u8 = 60;

    fn pose(seq: u64, t_ms: u64, x: f64) -> Pose {
        Pose {
            seq,
            time_ns: t_ms * 1_000_000,
            led_x_m: x,
            led_y_m: 0.0,
        }
    }

    #[test]
    fn the_led_is_found_where_the_pose_puts_it() {
        let mut cam = SimCamera::new(SimConfig {
            seed: 3,
            ..SimConfig::default()
        });
        let mut frame = Box::new([0u8; FRAME_PIXELS]);
        cam.render(&pose(0, 0, 0.3), &mut frame);
        let d = Tracker::default().find(&frame).unwrap();
        let (x, y) = Calibration::default().to_world(d.centroid_px.0, d.centroid_px.1);
        assert!((x - 0.3).abs() < 0.002 && y.abs() < 0.002, "{x} {y}");
    }

    #[test]
    fn same_seed_same_pixels_other_seed_other_noise() {
        let render = |seed| {
            let mut cam = SimCamera::new(SimConfig {
                seed,
                ..SimConfig::default()
            });
            let mut frame = Box::new([0u8; FRAME_PIXELS]);
            cam.render(&pose(0, 0, 0.1), &mut frame);
            cam.render(&pose(1, 40, 0.12), &mut frame);
            frame
        };
        assert_eq!(render(7), render(7));
        assert_ne!(render(7), render(8));
    }

    #[test]
    fn motion_blur_smears_the_led_back_along_the_path() {
        let mut cam = SimCamera::new(SimConfig::default());
        let mut frame = Box::new([0u8; FRAME_PIXELS]);
        let lit = |f: &[u8; FRAME_PIXELS]| f.iter().filter(|&&p| p >= LIT).count();
        cam.render(&pose(0, 0, 0.0), &mut frame);
        let still = Tracker::default().find(&frame).unwrap();
        let still_lit = lit(&frame);
        // 5 cm (5 px) in 16 ms: the whole exposure is blurred; the centroid lags half-way back.
        cam.render(&pose(1, 16, 0.05), &mut frame);
        let moving = Tracker::default().find(&frame).unwrap();
        assert!(
            lit(&frame) > still_lit + 4,
            "the light is not spread: {} vs {still_lit}",
            lit(&frame)
        );
        let lag = 0.05 / 0.01 / 2.0;
        assert!(
            (still.centroid_px.0 + 5.0 - lag - moving.centroid_px.0).abs() < 0.5,
            "{moving:?}"
        );
    }
}
