//! Worlds by name, as a command line or an experiment file names them (`--world alice-x-maze`).

use super::WiredWorld;
use super::alice::{AlicePins, AliceWired, Maze, MazeKind};
use super::crawler::{Conditions, CrawlerWorld, Surface};
use super::epuck::{Arena, EPuckPins, EPuckWired};
use super::qbot::{Legs, QbotConfig, QbotWired};
use crate::board::McuKind;

/// The names [`wired_world`] knows, for help texts and error messages.
pub const WIRED_WORLDS: &[&str] =
    &["alice-x-maze", "alice-h-maze", "qbert-crawler", "qbot", "qbot9", "qbot9-long-leg", "epuck"];

/// The world called `name`, wired with its default pin map for `mcu`; `seed` drives its noise.
/// `None` for a name it does not know (see [`WIRED_WORLDS`]).
pub fn wired_world(name: &str, mcu: McuKind, seed: u64) -> Option<Box<dyn WiredWorld>> {
    if name == "qbert-crawler" {
        // The paper's best surface, flat; other conditions are built with `CrawlerWorld::new`.
        let world = CrawlerWorld::new(Conditions::flat(Surface::Linoleum), seed).ok()?;
        return Some(Box::new(world));
    }
    // The quadruped behind io-server's qbot (5 positions) or qbot9 image; other settings are built
    // with `QbotWired::new`.
    let qbot = |positions, legs| {
        let config = QbotConfig { positions, legs, ..QbotConfig::default() };
        QbotWired::new(&config, seed).ok().map(|w| Box::new(w) as Box<dyn WiredWorld>)
    };
    match name {
        // The e-puck behind io-server-epuck, in its training arena; the test arena is built with
        // `EPuckWired::new`.
        "epuck" => {
            return Some(Box::new(EPuckWired::new(Arena::training(), EPuckPins::IO_SERVER, seed)));
        }
        "qbot" => return qbot(5, Legs::Symmetric),
        "qbot9" => return qbot(9, Legs::Symmetric),
        "qbot9-long-leg" => return qbot(9, Legs::LongFrontLeft),
        _ => {}
    }
    let kind = name.strip_prefix("alice-").and_then(MazeKind::from_name)?;
    Some(Box::new(AliceWired::new(
        Maze::new(kind),
        AlicePins::for_mcu(mcu),
        seed,
    )))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_listed_name_builds_a_world_of_that_name_and_others_none() {
        for name in WIRED_WORLDS {
            let w = wired_world(name, McuKind::Pic16f877, 1).unwrap();
            assert_eq!(w.name(), *name);
        }
        assert!(
            wired_world("x-maze", McuKind::Pic16f877, 1).is_none(),
            "the robot is part of the name"
        );
        assert!(wired_world("qbert-carpet", McuKind::Atmega328p, 1).is_none());
    }
}
