//! The main job's chain end to end: compact-q on the emulated PIC16F877, wired to Alice in the
//! X-maze, supervised over tether's protocol through the in-process link: 20 emulated minutes of
//! learning, the robot put back at the start, 10 of exploiting, the per-minute sums read from the
//! device's EEPROM record and checked against the world's own judgement of the same cycles.
//!
//! The image comes from the compact-q branch (firmware/images/pic16f877/compact-q.hex); until it is
//! merged the test is ignored. Run it with another image through `TETHER_COMPACT_Q_HEX=<path>`.

use std::path::PathBuf;
use std::time::Duration;
use tether_bridge::link::{EmulatedLink, LinkProfile};
use tether_bridge::session::{Session, SessionConfig};
use tether_emulator::board::McuKind;
use tether_emulator::world::alice::{AlicePins, AliceWired, Maze, MazeKind};
use tether_protocol::LearnParams;

/// The paper's parameters (section 5): 15 states x 3 actions, cells 0..240, theta_Q 100, the step
/// discount 2 / 1 / 0 at v(y) >= 64 / >= 32, 200 ms cycles.
fn paper(seed: u32) -> LearnParams {
    LearnParams {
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
        seed,
    }
}

fn image() -> PathBuf {
    std::env::var_os("TETHER_COMPACT_Q_HEX")
        .map(PathBuf::from)
        .unwrap_or_else(|| {
            PathBuf::from(env!("CARGO_MANIFEST_DIR"))
                .join("../firmware/images/pic16f877/compact-q.hex")
        })
}

fn world_reward(s: &Session<EmulatedLink>) -> f64 {
    let m = s.link().world().expect("wired").metrics();
    m.iter()
        .find(|(n, _)| *n == "world_reward")
        .expect("world_reward")
        .1
}

#[test]
#[ignore = "needs firmware/images/pic16f877/compact-q.hex from the compact-q branch (or TETHER_COMPACT_Q_HEX)"]
fn compact_q_on_the_emulated_pic_learns_safe_wandering_in_the_x_maze() {
    const SEED: u32 = 2;
    let world = AliceWired::new(
        Maze::new(MazeKind::X),
        AlicePins::for_mcu(McuKind::Pic16f877),
        u64::from(SEED),
    );
    let link = EmulatedLink::with_world(
        McuKind::Pic16f877,
        image(),
        Box::new(world),
        LinkProfile::Uart,
        1,
    )
    .expect("compact-q image");
    let mut s = Session::open(link, SessionConfig::default()).expect("handshake");
    assert_eq!(s.info().firmware, "compact-q");
    s.learn_start(paper(SEED)).expect("LearnStart");
    for _ in 0..20 {
        s.poll(Duration::from_secs(60)).expect("learning");
    }
    s.learn_stop().expect("LearnStop");
    let learned_world = world_reward(&s);
    let world = s
        .link_mut()
        .rig_mut()
        .world_mut()
        .and_then(|w| w.as_any_mut())
        .expect("world");
    world
        .downcast_mut::<AliceWired>()
        .expect("Alice")
        .alice_mut()
        .put_at_start();
    for _ in 0..10 {
        s.poll(Duration::from_secs(60)).expect("testing");
    }
    let mut sums: Vec<i16> = Vec::new();
    loop {
        let stats = s.reward_stats(sums.len() as u16).expect("RewardStatsRead");
        if stats.sums.is_empty() {
            break;
        }
        sums.extend(&stats.sums);
    }
    println!("compact-q, X-maze, seed {SEED}: per-minute sums {sums:?}");
    assert!(sums.len() >= 29, "{sums:?}");
    let mean = |v: &[i16]| v.iter().map(|x| f64::from(*x)).sum::<f64>() / v.len() as f64;
    // The random policy earns about -11 a minute here (emulator world::alice tests): learning is far
    // above it from the third minute on, and the first minute is the worst of the learning phase.
    let (first, late) = (f64::from(sums[0]), mean(&sums[10..20]));
    assert!(
        late > 100.0 && late > first + 30.0,
        "first {first}, minutes 11..20 {late}: {sums:?}"
    );
    assert!(sums[..20].iter().all(|m| *m > 0), "{sums:?}");
    // The firmware's sums (noisy ADC readings) and the world's judgement of the same cycles agree
    // within a few percent.
    let device: f64 = sums[..20].iter().map(|x| f64::from(*x)).sum();
    assert!(
        (device - learned_world).abs() < 0.05 * device.abs() + 50.0,
        "device {device}, world {learned_world}"
    );
}
