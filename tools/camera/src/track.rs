//! Finding the LED: a threshold mask and the centroid of what it keeps, like the thesis' OpenCV function
//! (mask the white light, take the mask's first moments).
use tether_bridge::reward::{FRAME_HEIGHT, FRAME_PIXELS, FRAME_WIDTH};

use crate::error::CameraError;

/// Default grey level at and above which a pixel is LED light.
pub const DEFAULT_THRESHOLD: u8 = 200;
/// Fewest mask pixels that count as the LED (fewer is a hot pixel or noise).
pub const DEFAULT_MIN_PIXELS: u32 = 3;
/// Largest share of the frame the mask may cover (more is a lamp, the sun, an over-exposed frame).
pub const DEFAULT_MAX_FRACTION: f64 = 0.05;

/// Threshold-and-centroid LED finder.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tracker {
    threshold: u8,
    min_pixels: u32,
    max_pixels: u32,
}

/// Where the LED is in a frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Detection {
    /// Centroid in pixels (x right, y down, pixel centres at .5).
    pub centroid_px: (f64, f64),
    /// Pixels in the mask.
    pub pixels: u32,
}

/// Why no LED was found.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Miss {
    /// Fewer mask pixels than the minimum.
    TooFew(u32),
    /// More mask pixels than the maximum.
    TooMany(u32),
}

impl Default for Tracker {
    fn default() -> Self {
        Self::new(DEFAULT_THRESHOLD, DEFAULT_MIN_PIXELS, DEFAULT_MAX_FRACTION).unwrap_or(Self {
            threshold: DEFAULT_THRESHOLD,
            min_pixels: DEFAULT_MIN_PIXELS,
            max_pixels: FRAME_PIXELS as u32,
        })
    }
}

impl Tracker {
    /// A tracker keeping pixels >= `threshold`, accepting masks of `min_pixels` up to `max_fraction` of
    /// the frame.
    pub fn new(threshold: u8, min_pixels: u32, max_fraction: f64) -> Result<Self, CameraError> {
        if !(max_fraction > 0.0 && max_fraction <= 1.0) {
            return Err(CameraError::Parameter {
                name: "max_fraction",
                value: max_fraction,
                expected: "in (0, 1]",
            });
        }
        if min_pixels == 0 {
            return Err(CameraError::Parameter {
                name: "min_pixels",
                value: 0.0,
                expected: "at least 1",
            });
        }
        let max_pixels = (max_fraction * FRAME_PIXELS as f64).floor() as u32;
        Ok(Self {
            threshold,
            min_pixels,
            max_pixels: max_pixels.max(min_pixels),
        })
    }

    /// The LED in `pixels` (a row-major 160 x 120 grey frame), or why not.
    pub fn find(&self, pixels: &[u8; FRAME_PIXELS]) -> Result<Detection, Miss> {
        let (mut count, mut sum_x, mut sum_y) = (0u32, 0u64, 0u64);
        for (row, line) in pixels
            .chunks_exact(FRAME_WIDTH)
            .enumerate()
            .take(FRAME_HEIGHT)
        {
            for (col, &level) in line.iter().enumerate() {
                if level >= self.threshold {
                    count += 1;
                    sum_x += col as u64;
                    sum_y += row as u64;
                }
            }
        }
        if count < self.min_pixels {
            return Err(Miss::TooFew(count));
        }
        if count > self.max_pixels {
            return Err(Miss::TooMany(count));
        }
        let n = f64::from(count);
        // +0.5: the centroid of pixel (c, r) is at its centre, so a one-pixel LED at column 0 is at x = 0.5.
        Ok(Detection {
            centroid_px: (sum_x as f64 / n + 0.5, sum_y as f64 / n + 0.5),
            pixels: count,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn frame_with(points: &[(usize, usize)], level: u8) -> Box<[u8; FRAME_PIXELS]> {
        let mut f = Box::new([10u8; FRAME_PIXELS]);
        for &(x, y) in points {
            f[y * FRAME_WIDTH + x] = level;
        }
        f
    }

    #[test]
    fn centroid_of_a_square_is_its_centre() {
        let pts: Vec<_> = (40..44)
            .flat_map(|x| (60..64).map(move |y| (x, y)))
            .collect();
        let d = Tracker::default().find(&frame_with(&pts, 250)).unwrap();
        assert_eq!(d.pixels, 16);
        assert_eq!(d.centroid_px, (42.0, 62.0));
    }

    #[test]
    fn dim_light_and_floods_are_misses() {
        let pts: Vec<_> = (40..44)
            .flat_map(|x| (60..64).map(move |y| (x, y)))
            .collect();
        assert_eq!(
            Tracker::default().find(&frame_with(&pts, 150)),
            Err(Miss::TooFew(0))
        );
        let all: Vec<_> = (0..FRAME_WIDTH)
            .flat_map(|x| (0..FRAME_HEIGHT).map(move |y| (x, y)))
            .collect();
        assert_eq!(
            Tracker::default().find(&frame_with(&all, 255)),
            Err(Miss::TooMany(FRAME_PIXELS as u32))
        );
    }

    #[test]
    fn bad_parameters_are_errors() {
        assert!(Tracker::new(200, 0, 0.1).is_err());
        assert!(Tracker::new(200, 3, 0.0).is_err());
        assert!(Tracker::new(200, 3, f64::NAN).is_err());
    }
}
