//! Qbert, the two-arm crawler of 003_a4ae4521bd628815.txt (Desatnik, Kubicek, Wang): two servo arms with
//! spring knees pull a body that trails a wheel with a 600-pulse encoder; it learns to crawl forward.
//!
//! # The contact model (assumed, quasi-static, stepped every millisecond)
//!
//! * Each servo slews at 300 degrees a second towards its commanded angle; an arm's foot sits
//!   `ARM_LENGTH_M * sin(a)` (5 cm) along the body from its shoulder, `a` the arm's forward angle,
//!   +-30 degrees for the 60 / 120 degree servo positions: a sweep moves the foot 5 cm.
//! * The knee is a one-way joint (the paper's revolute joint with a return spring): a leg swept back
//!   (a **stroke**) is rigid, plants its foot and pushes the body forward by the foot's sweep, less slip;
//!   the feet slip more as the load nears their grip (gain `1 - (load / grip)^2`). The load is the
//!   wheel's rolling resistance, the sled's friction, the drag of the other (folded) foot and the
//!   gravity along a slope; downhill, a negative load lengthens the stroke (the paper's "large strides").
//! * A leg swept forward (a **reach**) folds but still drags its foot: unless the other leg stands behind
//!   its shoulder (a strut against being pushed back) or is pushing, the body is dragged back by part of
//!   the sweep (more uphill, less with a heavy sled that resists). So the arm sequence decides the
//!   progress: paddling one arm while the other stands back as an anchor crawls; reaching with the other
//!   arm forward gives back much of what the stroke gained, and a random sequence barely moves.
//! * A resting robot does not slide, even on the 6 degree hill (its feet and wheel hold it).
//! * Each sweep draws a footing factor around 1 (the surface's spread; on turf wide enough that a stroke
//!   now and then pushes the robot back, as the paper saw).
//! * The encoder wheel trails on the right: a one-sided stroke yaws the body, so the wheel rolls 10 %
//!   more than the centre for a right stroke and 10 % less for a left one.
//!
//! Surfaces, slopes and sleds are in [`surface`]; the 4 x 4 task and the pin map in [`task`]; the world
//! runs directly ([`CrawlerEnv`]) or behind the emulated ATmega328P ([`CrawlerWorld`]).

pub mod body;
pub mod direct;
pub mod encoder;
pub mod surface;
pub mod task;
pub mod wired;

pub use direct::CrawlerEnv;
pub use surface::{Conditions, Feet, Surface};
pub use wired::CrawlerWorld;
