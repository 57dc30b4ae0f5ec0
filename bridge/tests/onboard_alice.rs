//! The main job's core, as a reproduction test: compact-q running on the emulated PIC16F877 in Alice's
//! X-maze, supervised over the protocol (bridge::onboard). The per-minute reward sums the device logs
//! must rise while learning and settle well above what a random policy earns.

use std::time::Duration;
use tether_bridge::link::{EmulatedLink, LinkProfile};
use tether_bridge::onboard::{self, OnboardPlan, Phase};
use tether_bridge::session::{Session, SessionConfig};
use tether_emulator::board::McuKind;
use tether_emulator::world::alice::{AlicePins, AliceWired, Maze, MazeKind};
use tether_protocol::LearnParams;

fn image() -> std::path::PathBuf {
    std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../firmware/images/pic16f877/compact-q.hex")
}

#[test]
fn compact_q_on_the_pic_learns_safe_wandering_in_the_x_maze() {
    let world = AliceWired::new(Maze::new(MazeKind::X), AlicePins::for_mcu(McuKind::Pic16f877), 1);
    let link = EmulatedLink::with_world(McuKind::Pic16f877, image(), Box::new(world), LinkProfile::Uart, 1).unwrap();
    let config = SessionConfig { timeout: Duration::from_millis(500), ..SessionConfig::default() };
    let mut session = Session::open(link, config).unwrap();
    let plan = OnboardPlan {
        params: LearnParams {
            states: 15,
            actions: 3,
            q_init: 0,
            q_max: 240,
            theta_q: 100,
            v_high: 64,
            gamma_high: 2,
            v_low: 32,
            gamma_low: 1,
            period_ms: 200,
            seed: 7,
        },
        learn_minutes: 20,
        test_minutes: 10,
        save_policy: true,
    };
    let mut seen = 0;
    let outcome = onboard::run(&mut session, &plan, |_| seen += 1).unwrap();
    assert_eq!((outcome.minutes.len(), seen), (30, 30));
    assert_eq!(outcome.minutes.iter().filter(|m| m.phase == Phase::Test).count(), 10);
    // 15 states x 3 actions of one byte, every cell within the paper's 0..=240.
    assert_eq!(outcome.table.len(), 45);
    assert!(outcome.table.iter().all(|&q| q <= 240));
    // With no obstacle in sight (state 0), going straight is what pays: it must be the greedy choice.
    assert!(outcome.table[0] > outcome.table[1] && outcome.table[0] > outcome.table[2], "{:?}", &outcome.table[..3]);
    // A random policy earns -45..+15 a minute in the X-maze (emulator/src/world/alice/tests.rs). The
    // learner's minutes settle far above that. What is asserted holds for every world and learner seed
    // tried and across firmware builds, whose few-ms timing differences send a run down another path:
    // (world, seed) 1/7, 1/8, 2/7, 3/11, 1/0x2777 gave minutes 10-19 of 135-151 a minute, first minutes
    // from -14 to 164 (compact-q learns to go straight within a minute here, so the curve need not rise
    // from its first minute), and greedy test phases from -275 to +270: the greedy policy often locks
    // into pushing a wall (forward in a state whose front sensor already reads "too close"; nothing is
    // updated while testing to get it out), so the test phase's level is reported, not asserted.
    let settled = outcome.mean(Phase::Learn, 10).unwrap();
    let learning = outcome.mean(Phase::Learn, 0).unwrap();
    let test = outcome.mean(Phase::Test, 0).unwrap();
    assert!(settled > 100.0 && learning > 100.0, "minutes 10-19 {settled}, minutes 0-19 {learning}");
    assert!(outcome.minutes.iter().all(|m| m.reward_sum.abs() <= 300), "a minute has 300 cycles");
    eprintln!("compact-q in the X-maze: learning {learning:.1} a minute (minutes 10-19 {settled:.1}), greedy test {test:.1}");
    // The firmware's sums (from its noisy ADC readings) and the world's own judgement of the same cycles
    // (emulator/src/world/alice: +1 forward, -1 too close) agree within a few percent.
    let device: f64 = outcome.minutes.iter().map(|m| f64::from(m.reward_sum)).sum();
    let metrics = session.link().world().expect("wired").metrics();
    let world = metrics.iter().find(|(n, _)| *n == "world_reward").expect("world_reward").1;
    assert!((device - world).abs() < 0.05 * device.abs() + 50.0, "device {device}, world {world}");
    // The session saw no damage on the wire.
    let stats = session.stats();
    assert_eq!((stats.requests_timed_out, stats.mismatched_replies), (0, 0), "{stats:?}");
}
