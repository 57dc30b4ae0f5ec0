//! Pixels to metres: the camera looks orthogonally at the plane the robot walks in (as in the thesis'
//! rig), so one scale and one origin map the image onto the world.
use tether_bridge::reward::{FRAME_HEIGHT, FRAME_WIDTH};

/// Default scale: the 160-pixel-wide frame spans 1.6 m of track.
pub const DEFAULT_METRES_PER_PIXEL: f64 = 0.01;
/// Default world x at the image's left edge: the robot starts 0.2 m into the view and walks right.
pub const DEFAULT_LEFT_X_M: f64 = -0.2;
/// Default world y at the image's top edge: the view is centred on y = 0.
pub const DEFAULT_TOP_Y_M: f64 = FRAME_HEIGHT as f64 * DEFAULT_METRES_PER_PIXEL / 2.0;

/// Where the image lies in the world's plane.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Calibration {
    /// Metres per pixel, the same both ways (square pixels, orthogonal view).
    pub metres_per_pixel: f64,
    /// World x (forward) at the left edge of the image.
    pub left_x_m: f64,
    /// World y (up) at the top edge of the image.
    pub top_y_m: f64,
}

impl Default for Calibration {
    fn default() -> Self {
        Self {
            metres_per_pixel: DEFAULT_METRES_PER_PIXEL,
            left_x_m: DEFAULT_LEFT_X_M,
            top_y_m: DEFAULT_TOP_Y_M,
        }
    }
}

impl Calibration {
    /// The image point (x right, y down, in pixels; pixel centres at .5) of a world point.
    pub fn to_pixels(&self, x_m: f64, y_m: f64) -> (f64, f64) {
        (
            (x_m - self.left_x_m) / self.metres_per_pixel,
            (self.top_y_m - y_m) / self.metres_per_pixel,
        )
    }

    /// The world point of an image point.
    pub fn to_world(&self, x_px: f64, y_px: f64) -> (f64, f64) {
        (
            self.left_x_m + x_px * self.metres_per_pixel,
            self.top_y_m - y_px * self.metres_per_pixel,
        )
    }

    /// The world's x range the image covers.
    pub fn x_range_m(&self) -> (f64, f64) {
        (
            self.left_x_m,
            self.left_x_m + FRAME_WIDTH as f64 * self.metres_per_pixel,
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pixels_and_world_round_trip() {
        let c = Calibration::default();
        let (px, py) = c.to_pixels(0.35, -0.1);
        assert!(
            (px - 55.0).abs() < 1e-9 && (py - 70.0).abs() < 1e-9,
            "{px} {py}"
        );
        let (x, y) = c.to_world(px, py);
        assert!((x - 0.35).abs() < 1e-12 && (y + 0.1).abs() < 1e-12);
    }
}
