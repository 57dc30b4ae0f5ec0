//! The ground under the crawler and what rides on it: surface, slope and sled.
//!
//! The coefficients are assumptions chosen to put the paper's surfaces in its order (its Figure 7:
//! linoleum gives the largest Q-values, carpet, rubber track and concrete similar ones, turf by far the
//! smallest), not measurements.

use serde::{Deserialize, Serialize};

/// A surface of the paper's experiments (its Figure 5; grass is left out: there the robot did not move).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
#[non_exhaustive]
pub enum Surface {
    /// Linoleum floor: the best grip for rubber feet, the easiest rolling.
    Linoleum,
    /// Low-pile carpet: good grip, the wheel sinks a little.
    Carpet,
    /// White concrete (also the hill of the incline and decline runs).
    Concrete,
    /// Rubber running track.
    Track,
    /// Artificial turf on rubber pellets: soft, the wheel drags and the feet slip unpredictably.
    Turf,
}

/// What the physics needs to know about a surface.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Grip {
    /// Friction coefficient of a rubber foot on the surface.
    pub foot_mu: f64,
    /// Rolling-resistance coefficient of the trailing wheel.
    pub rolling: f64,
    /// Friction coefficient of the sled's foam bottom.
    pub sled_mu: f64,
    /// Spread (one standard deviation) of a stroke's footing factor: how unpredictable the ground is.
    pub footing_spread: f64,
    /// Share of a foot's sweep the ground keeps: the rest is lost to the ground giving way (carpet pile,
    /// turf pellets) or to the foot creeping on grit (concrete). The paper's surface differences at
    /// equal policies come mostly from this.
    pub traction: f64,
}

impl Surface {
    /// Every surface, in the paper's table order.
    pub const ALL: [Surface; 5] =
        [Surface::Linoleum, Surface::Carpet, Surface::Concrete, Surface::Track, Surface::Turf];

    /// The name used in experiment files and reports (`linoleum`, `rubber-track` is `track`).
    pub const fn name(self) -> &'static str {
        match self {
            Surface::Linoleum => "linoleum",
            Surface::Carpet => "carpet",
            Surface::Concrete => "concrete",
            Surface::Track => "track",
            Surface::Turf => "turf",
        }
    }

    /// The assumed coefficients (see the module docs).
    pub const fn grip(self) -> Grip {
        match self {
            Surface::Linoleum => {
                Grip { foot_mu: 0.95, rolling: 0.03, sled_mu: 0.32, footing_spread: 0.05, traction: 1.0 }
            }
            Surface::Carpet => {
                Grip { foot_mu: 0.85, rolling: 0.08, sled_mu: 0.45, footing_spread: 0.08, traction: 0.75 }
            }
            Surface::Concrete => {
                Grip { foot_mu: 0.90, rolling: 0.05, sled_mu: 0.40, footing_spread: 0.08, traction: 0.69 }
            }
            Surface::Track => {
                Grip { foot_mu: 0.85, rolling: 0.07, sled_mu: 0.50, footing_spread: 0.08, traction: 0.73 }
            }
            Surface::Turf => Grip { foot_mu: 0.55, rolling: 0.20, sled_mu: 0.60, footing_spread: 0.45, traction: 0.20 },
        }
    }
}

/// Which feet the arms wear: the paper's rubber feet, or bare plastic (its sled runs).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize, Default)]
#[serde(rename_all = "kebab-case")]
pub enum Feet {
    /// Rubber feet (every run but the sled's).
    #[default]
    Rubber,
    /// The rubber removed: plastic on the ground grips about half as well.
    Plastic,
}

/// Grip of plastic feet relative to rubber ones (assumed).
pub const PLASTIC_GRIP: f64 = 0.35;
/// Share of the sweep plastic feet keep relative to rubber ones: they creep on the floor (assumed).
pub const PLASTIC_TRACTION: f64 = 0.4;

/// Mass of the paper's empty aluminium sled, kg.
pub const SLED_MASS_KG: f64 = 0.058;
/// Lightest and heaviest cargo the paper's sled carried, grams (20, 50, 80 and 200 g).
pub const SLED_CARGO_RANGE_G: (f64, f64) = (20.0, 200.0);
/// Steepest slope accepted, degrees (the paper's hill is 6 degrees; beyond this the model's
/// assumption that resting feet hold the robot would no longer hold).
pub const MAX_SLOPE_DEG: f64 = 15.0;

/// One experimental condition: surface, slope, feet and sled.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Conditions {
    /// The ground.
    pub surface: Surface,
    /// Slope along the direction of travel in degrees: positive uphill (incline), negative downhill.
    #[serde(default)]
    pub slope_deg: f64,
    /// The feet.
    #[serde(default)]
    pub feet: Feet,
    /// Cargo on the sled in grams (20 to 200), or none: no sled at all.
    #[serde(default)]
    pub sled_cargo_g: Option<f64>,
    /// The paper's control: the robot hangs in the air, its arms move but nothing touches the ground.
    #[serde(default)]
    pub suspended: bool,
}

impl Conditions {
    /// Flat ground of `surface`, rubber feet, no sled.
    pub const fn flat(surface: Surface) -> Self {
        Self { surface, slope_deg: 0.0, feet: Feet::Rubber, sled_cargo_g: None, suspended: false }
    }

    /// The paper's sled runs: linoleum, plastic feet, the sled with `cargo_g` grams.
    pub const fn sled(cargo_g: f64) -> Self {
        Self {
            surface: Surface::Linoleum,
            slope_deg: 0.0,
            feet: Feet::Plastic,
            sled_cargo_g: Some(cargo_g),
            suspended: false,
        }
    }

    /// The paper's hill: concrete at `slope_deg` (6 up, -6 down).
    pub const fn hill(slope_deg: f64) -> Self {
        Self { surface: Surface::Concrete, slope_deg, feet: Feet::Rubber, sled_cargo_g: None, suspended: false }
    }

    /// The paper's control run: suspended, so no action moves the robot.
    pub const fn suspended() -> Self {
        Self { surface: Surface::Linoleum, slope_deg: 0.0, feet: Feet::Rubber, sled_cargo_g: None, suspended: true }
    }

    /// Why these conditions cannot be simulated, if they cannot.
    pub fn invalid(&self) -> Option<String> {
        if !self.slope_deg.is_finite() || self.slope_deg.abs() > MAX_SLOPE_DEG {
            return Some(format!("slope {} degrees is outside -{MAX_SLOPE_DEG}..{MAX_SLOPE_DEG}", self.slope_deg));
        }
        if let Some(g) = self.sled_cargo_g {
            let (lo, hi) = SLED_CARGO_RANGE_G;
            if !(lo..=hi).contains(&g) {
                return Some(format!("sled cargo {g} g is outside {lo}..{hi} g (the paper's sled)"));
            }
        }
        None
    }

    /// Mass dragged on the sled (sled and cargo), kg; 0 without a sled.
    pub fn sled_kg(&self) -> f64 {
        self.sled_cargo_g.map_or(0.0, |g| SLED_MASS_KG + g / 1000.0)
    }

    /// The share of a sweep the feet keep on this ground (see [`Grip::traction`]).
    pub fn traction(&self) -> f64 {
        let t = self.surface.grip().traction;
        match self.feet {
            Feet::Rubber => t,
            Feet::Plastic => t * PLASTIC_TRACTION,
        }
    }

    /// The foot friction coefficient with these feet.
    pub fn foot_mu(&self) -> f64 {
        let mu = self.surface.grip().foot_mu;
        match self.feet {
            Feet::Rubber => mu,
            Feet::Plastic => mu * PLASTIC_GRIP,
        }
    }
}
