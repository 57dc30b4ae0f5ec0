//! `tether world`: watch a simulated robot drive, directly or behind emulated firmware.
use anyhow::{Context, Result, bail};
use std::time::Duration;
use tether_bridge::link::{DeviceSpec, LinkProfile};
use tether_emulator::rng::Rng;
use tether_emulator::world::Env;
use tether_emulator::world::alice::{
    self, AliceEnv, AliceWired, CYCLES_PER_MINUTE, MazeKind, Sensor, trace,
};

/// Drive Alice in the X-maze or the H-maze and draw her path as text.
///
/// Without --device a built-in policy drives her directly, 200 ms cycle by cycle, with no firmware:
/// `random` (uniform actions: the baseline a learner must beat), `reflex` (forward unless a front
/// sensor sees a wall, then turn away from it), or `forward`. Each minute prints the paper's reward
/// sum (+1 a forward cycle, -1 a cycle ending too close to a wall; 300 at most).
///
/// With --device emulated:pic16f877:IMAGE.hex (or emulated:atmega328p:IMAGE) the firmware drives
/// her: its motor pins (port B bits 0..3: left forward, left back, right forward, right back) move her
/// wheels and her four IR sensors (front, front-left, front-right, rear) are on ADC channels 0..3, as
/// compact-q's pin map has them. Nothing is sent to the firmware: an image that waits for a host's
/// command before moving stays still (`tether train` supervises compact-q).
///
/// Example: tether world --world alice-h-maze --policy reflex --minutes 2
#[derive(Debug, clap::Args)]
pub struct Cmd {
    /// The world: alice-x-maze or alice-h-maze.
    #[arg(long, default_value = "alice-x-maze")]
    world: String,
    /// Without --device: who drives, random, reflex or forward.
    #[arg(long, default_value = "reflex", value_parser = ["random", "reflex", "forward"])]
    policy: String,
    /// Emulated minutes to run (at most 600).
    #[arg(long, default_value_t = 1.0)]
    minutes: f64,
    /// Seed of the sensor noise, the wheel jitter and the random policy.
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Firmware to drive her instead of a policy: emulated:pic16f877:IMAGE.hex or
    /// emulated:atmega328p:IMAGE.
    #[arg(long, value_name = "emulated:MCU:IMAGE")]
    device: Option<String>,
    /// Width of the picture in characters.
    #[arg(long, default_value_t = 72)]
    columns: usize,
}

/// The longest run accepted, minutes: ten hours, Alice's battery life.
const MAX_MINUTES: f64 = 600.0;
/// The widest picture drawn.
const MAX_COLUMNS: usize = 400;

impl Cmd {
    /// Run it.
    pub fn run(self) -> Result<()> {
        if !(self.minutes.is_finite() && self.minutes > 0.0 && self.minutes <= MAX_MINUTES) {
            bail!(
                "--minutes {}: give a number of emulated minutes above 0 and at most {MAX_MINUTES}",
                self.minutes
            );
        }
        if self.columns > MAX_COLUMNS {
            bail!("--columns {}: at most {MAX_COLUMNS}", self.columns);
        }
        let kind = self
            .world
            .strip_prefix("alice-")
            .and_then(MazeKind::from_name)
            .with_context(|| {
                format!(
                    "--world {}: the worlds are alice-x-maze and alice-h-maze",
                    self.world
                )
            })?;
        match &self.device {
            None => self.direct(kind),
            Some(device) => self.wired(device),
        }
    }

    fn direct(&self, kind: MazeKind) -> Result<()> {
        let mut env = AliceEnv::new(kind, self.seed);
        let mut dice = Rng::new(self.seed).fork(u64::from(u32::MAX));
        let mut obs = readings(&env.reset());
        let cycles = (self.minutes * CYCLES_PER_MINUTE as f64).round() as u64;
        let mut minute_sum = 0.0;
        println!(
            "{} driven by the {} policy for {} emulated minutes (seed {}):",
            env.name(),
            self.policy,
            self.minutes,
            self.seed
        );
        for k in 1..=cycles {
            let action = match self.policy.as_str() {
                "random" => dice.below(alice::ACTIONS as u64) as usize,
                "forward" => alice::FORWARD,
                _ => alice::reflex(&obs),
            };
            let step = env.step(action)?;
            minute_sum += step.reward;
            obs = readings(&step.observation);
            if k % CYCLES_PER_MINUTE == 0 || k == cycles {
                println!(
                    "  minute {:>3}: reward {minute_sum:>5} of {}",
                    k.div_ceil(CYCLES_PER_MINUTE),
                    CYCLES_PER_MINUTE
                );
                minute_sum = 0.0;
            }
        }
        let a = env.alice();
        print!(
            "{}",
            trace::render(a.maze(), a.trail().points(), self.columns)
        );
        println!("{}", summary(&a.metrics()));
        Ok(())
    }

    fn wired(&self, device: &str) -> Result<()> {
        let spec =
            DeviceSpec::emulated(device, LinkProfile::Uart, self.seed)?.with_world(&self.world)?;
        let mut link = spec
            .open_emulated()?
            .context("--device names an emulated board")?;
        let whole = Duration::from_secs_f64(self.minutes * 60.0);
        let mut left = whole;
        let mut minute = 0;
        println!(
            "{} driven by {device} for {} emulated minutes:",
            self.world, self.minutes
        );
        while !left.is_zero() {
            let chunk = left.min(Duration::from_secs(60));
            tether_bridge::link::Link::pause(&mut link, chunk);
            left -= chunk;
            minute += 1;
            let m = link.world().context("the world")?.metrics();
            println!("  minute {minute:>3}: {}", summary(&m));
        }
        let world = link
            .world()
            .and_then(|w| w.as_any().downcast_ref::<AliceWired>())
            .context("Alice")?;
        let a = world.alice();
        print!(
            "{}",
            trace::render(a.maze(), a.trail().points(), self.columns)
        );
        let r = a.true_readings();
        let named: Vec<String> = Sensor::ALL
            .iter()
            .map(|s| format!("{s:?} {:.2} V", r[*s as usize]))
            .collect();
        println!("sensors now: {}", named.join(", "));
        Ok(())
    }
}

fn readings(o: &tether_emulator::world::Observation) -> [f64; 4] {
    match o {
        tether_emulator::world::Observation::Sensors(v) if v.len() == 4 => [v[0], v[1], v[2], v[3]],
        _ => [0.0; 4],
    }
}

/// The figures a user reads: where she is, how far she went, how often she touched a wall.
fn summary(m: &[(&'static str, f64)]) -> String {
    let get = |name: &str| m.iter().find(|(n, _)| *n == name).map_or(0.0, |(_, v)| *v);
    let mut s = format!(
        "at ({:.0}, {:.0}) mm heading {:.0} deg, {:.0} mm driven, {} wall contacts ({:.1} s against walls)",
        get("x_mm"),
        get("y_mm"),
        get("heading_deg"),
        get("distance_mm"),
        get("contacts"),
        get("contact_s")
    );
    if m.iter().any(|(n, _)| *n == "steps") {
        s.push_str(&format!(
            ", {} marked cycles, world reward {}",
            get("steps"),
            get("world_reward")
        ));
    }
    s
}
