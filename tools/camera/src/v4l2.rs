//! Frames from a real camera through V4L2 (pure Rust ioctls, no libv4l), binned to 160 x 120 grey.
//!
//! Asks the driver for YUYV at 320 x 240 (which the PlayStation Eye and every UVC webcam offer) or takes
//! 8-bit GREY; whatever size the driver settles on is box-filtered down to the frame's 160 x 120, using
//! the luma only (the LED is the brightest thing in view, colour adds nothing).
use std::path::{Path, PathBuf};

use linuxvideo::Device;
use linuxvideo::format::{PixFormat, PixelFormat};
use linuxvideo::stream::ReadStream;
use tether_bridge::reward::clock::monotonic_ns;
use tether_bridge::reward::{FRAME_HEIGHT, FRAME_PIXELS, FRAME_WIDTH};

use crate::error::CameraError;

/// The size asked of the driver (it may pick another; any size at least 160 x 120 works).
const REQUEST_WIDTH: u32 = 320;
/// See [`REQUEST_WIDTH`].
const REQUEST_HEIGHT: u32 = 240;
/// 8-bit luma only.
const GREY: PixelFormat = PixelFormat::from_fourcc(*b"GREY");

/// How the luma of a pixel sits in a row of the driver's buffer.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Layout {
    /// Pixels per row.
    pub width: usize,
    /// Rows.
    pub height: usize,
    /// Bytes from one row to the next.
    pub bytes_per_line: usize,
    /// Bytes from one pixel's luma to the next (2 for YUYV, 1 for GREY).
    pub luma_stride: usize,
}

/// An open V4L2 camera, streaming.
pub struct V4l2Camera {
    path: PathBuf,
    stream: ReadStream,
    layout: Layout,
}

impl std::fmt::Debug for V4l2Camera {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("V4l2Camera")
            .field("path", &self.path)
            .field("layout", &self.layout)
            .finish_non_exhaustive()
    }
}

impl V4l2Camera {
    /// Opens `path` (for example `/dev/video0`) and starts streaming.
    pub fn open(path: &Path) -> Result<Self, CameraError> {
        let open_err = |source| CameraError::Open {
            path: path.to_owned(),
            source,
        };
        let device = Device::open(path).map_err(open_err)?;
        let capture = device
            .video_capture(PixFormat::new(
                REQUEST_WIDTH,
                REQUEST_HEIGHT,
                PixelFormat::YUYV,
            ))
            .map_err(|e| CameraError::Unsupported {
                path: path.to_owned(),
                what: format!("no video capture in YUYV or GREY ({e})"),
            })?;
        let format = capture.format();
        let luma_stride = match format.pixel_format() {
            PixelFormat::YUYV => 2,
            GREY => 1,
            other => {
                return Err(CameraError::Unsupported {
                    path: path.to_owned(),
                    what: format!("the driver offers {other}, this program reads YUYV or GREY"),
                });
            }
        };
        let layout = Layout {
            width: format.width() as usize,
            height: format.height() as usize,
            bytes_per_line: format.bytes_per_line() as usize,
            luma_stride,
        };
        if layout.width < FRAME_WIDTH || layout.height < FRAME_HEIGHT {
            return Err(CameraError::Unsupported {
                path: path.to_owned(),
                what: format!(
                    "{} x {} is smaller than {FRAME_WIDTH} x {FRAME_HEIGHT}",
                    layout.width, layout.height
                ),
            });
        }
        let stream = capture
            .into_stream()
            .map_err(|source| CameraError::Capture {
                path: path.to_owned(),
                source,
            })?;
        Ok(Self {
            path: path.to_owned(),
            stream,
            layout,
        })
    }

    /// The driver's format.
    pub fn layout(&self) -> Layout {
        self.layout
    }

    /// Waits for the next frame, bins it into `out`, and returns when it was dequeued (`CLOCK_MONOTONIC`).
    pub fn capture(&mut self, out: &mut [u8; FRAME_PIXELS]) -> Result<u64, CameraError> {
        let layout = self.layout;
        self.stream
            .dequeue(|buf| {
                bin_luma(&buf, layout, out);
                Ok(())
            })
            .map_err(|source| CameraError::Capture {
                path: self.path.clone(),
                source,
            })?;
        Ok(monotonic_ns())
    }
}

/// Box-filters the luma of a `layout` image in `data` down to 160 x 120. Bytes past the end of a short
/// buffer (a truncated frame) read as black rather than panicking.
pub fn bin_luma(data: &[u8], layout: Layout, out: &mut [u8; FRAME_PIXELS]) {
    for (oy, line) in out
        .chunks_exact_mut(FRAME_WIDTH)
        .enumerate()
        .take(FRAME_HEIGHT)
    {
        let (y0, y1) = (
            oy * layout.height / FRAME_HEIGHT,
            (oy + 1) * layout.height / FRAME_HEIGHT,
        );
        for (ox, px) in line.iter_mut().enumerate() {
            let (x0, x1) = (
                ox * layout.width / FRAME_WIDTH,
                (ox + 1) * layout.width / FRAME_WIDTH,
            );
            let (mut sum, mut n) = (0u32, 0u32);
            for y in y0..y1.max(y0 + 1) {
                for x in x0..x1.max(x0 + 1) {
                    sum += u32::from(
                        data.get(y * layout.bytes_per_line + x * layout.luma_stride)
                            .copied()
                            .unwrap_or(0),
                    );
                    n += 1;
                }
            }
            *px = u8::try_from(sum / n.max(1)).unwrap_or(u8::MAX);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn yuyv_320x240_bins_2x2_luma_only() {
        let layout = Layout {
            width: 320,
            height: 240,
            bytes_per_line: 640,
            luma_stride: 2,
        };
        let mut data = vec![128u8; 640 * 240]; // chroma 128 everywhere
        for y in 0..240 {
            for x in 0..320 {
                data[y * 640 + x * 2] = if (100..104).contains(&x) && (50..54).contains(&y) {
                    250
                } else {
                    10
                };
            }
        }
        let mut out = Box::new([0u8; FRAME_PIXELS]);
        bin_luma(&data, layout, &mut out);
        assert_eq!(out[25 * FRAME_WIDTH + 50], 250);
        assert_eq!(out[26 * FRAME_WIDTH + 51], 250);
        assert_eq!(out[0], 10);
        assert_eq!(out.iter().filter(|&&p| p == 250).count(), 4);
    }

    #[test]
    fn a_short_buffer_reads_black() {
        let layout = Layout {
            width: 160,
            height: 120,
            bytes_per_line: 160,
            luma_stride: 1,
        };
        let mut out = Box::new([7u8; FRAME_PIXELS]);
        bin_luma(&[200; 10], layout, &mut out);
        assert_eq!(out[9], 200);
        assert_eq!(out[10], 0);
    }

    #[test]
    fn a_missing_device_says_what_to_do() {
        let err = V4l2Camera::open(Path::new("/dev/video-tether-none")).unwrap_err();
        let text = err.to_string();
        assert!(
            text.contains("no V4L2 camera at /dev/video-tether-none") && text.contains("--sim"),
            "{text}"
        );
    }
}
