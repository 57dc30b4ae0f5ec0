//! The Qbot quadruped driven through the emulated ATmega328P running the committed io-server-qbot and
//! io-server-qbot9 images: the firmware's Act turns the action's bits into servo pulses, the wired
//! world reads their widths off the pins, and the robot walks as the direct world says it does for
//! the same actions.

use std::path::PathBuf;
use std::time::Duration;
use tether_bridge::link::{EmulatedLink, Link, LinkProfile};
use tether_bridge::session::{Session, SessionConfig};
use tether_emulator::board::McuKind;
use tether_emulator::rng::Rng;
use tether_emulator::world::Env;
use tether_emulator::world::qbot::{Legs, QbotConfig, QbotEnv, QbotWired};

fn image(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../firmware/images/atmega328p")
        .join(name)
}

/// Action of step `t` of the hand-written gait (emulator/src/world/qbot/tests.rs' GAIT): each motor
/// up, up, down two, the hind legs in step, front motor A a third of a cycle ahead of B.
fn gait(t: usize) -> usize {
    const PHASE: [usize; 4] = [1, 1, 0, 2];
    (0..4)
        .map(|j| usize::from((t + PHASE[j]) % 3 != 2) << j)
        .sum()
}

/// How far (degrees) a wired servo may stand from the direct world's angle: the firmware's pulses
/// jitter by a few microseconds (an interrupt delays the Timer1 compare interrupt that ends a pulse),
/// and a servo holds a jittered width while later pulses stay within its 5 us dead band; 11 us is
/// one degree.
const ANGLE_TOLERANCE_DEG: f64 = 1.0;

/// How far (radians) the wired robot's heading may drift from the direct world's. The firmware's
/// servos get their new pulses one after the other (1 to 2.5 ms apart in the 20 ms frame, and a frame
/// later for a channel whose pulse the Act just missed), so the left and the right hind leg never
/// move quite together; the small diagonal load shift this makes turns the body a little each step
/// (up to 0.5 rad a minute of the gait), which the direct world, moving all four at once, does not.
const HEADING_TOLERANCE_RAD: f64 = 0.7;

/// The range-limit penalty of the direct world in these runs, points a motor.
const PENALTY: f64 = 3.0;

fn wired(link: &EmulatedLink) -> &QbotWired {
    link.world()
        .and_then(|w| w.as_any().downcast_ref::<QbotWired>())
        .expect("the qbot world")
}

/// Runs `actions` on both worlds, one every `config.step_s`, and checks that they agree step by step:
/// the firmware's positions and limit mask against the direct world's, the servo angles, the pose.
/// Returns the worst difference of the forward odometers (m) and the wired robot's final pose.
fn agree(
    image_name: &str,
    config: QbotConfig,
    actions: &[usize],
) -> (f64, tether_emulator::world::qbot::Pose) {
    let world = QbotWired::new(&config, 1).expect("a good config");
    let link = EmulatedLink::with_world(
        McuKind::Atmega328p,
        image(image_name),
        Box::new(world),
        LinkProfile::Uart,
        1,
    )
    .expect("the committed image loads");
    let mut s = Session::open(link, SessionConfig::default()).expect("handshake");
    let mut direct = QbotEnv::new(config, 1).expect("a good config");
    direct.reset();
    let period = Duration::from_secs_f64(config.step_s);
    let mut worst = 0.0f64;
    for (t, &a) in actions.iter().enumerate() {
        let started = s.link().now();
        let done = s.act(a as u8).expect("Act");
        assert_eq!(usize::from(done.action), a);
        let before = direct.pose().x;
        let step = direct.step(a).expect("an action of 0..16");
        let rest = (started + period).saturating_sub(s.link().now());
        s.link_mut().pause(rest);
        let obs = s.observe().expect("Observe");
        let positions: Vec<usize> = obs.sensors[..4].iter().map(|&p| usize::from(p)).collect();
        assert_eq!(
            positions,
            direct.positions().0.to_vec(),
            "step {t}: positions"
        );
        // The limit mask counts the motors the direct world's penalty counts.
        let hits = f64::from(obs.sensors[4].count_ones());
        let moved = step.reward + PENALTY * hits;
        assert!(
            (moved - (direct.pose().x - before) * direct.config().reward_per_m).abs() < 1e-9,
            "step {t}: mask {}",
            obs.sensors[4]
        );
        let w = wired(s.link());
        for (wa, da) in w.body().angles().iter().zip(direct.body().angles()) {
            assert!(
                (wa - da).abs() < ANGLE_TOLERANCE_DEG,
                "step {t}: servo angles {:?} vs {:?}, targets {:?} pulses {:?} moving {}",
                w.body().angles(),
                direct.body().angles(),
                w.body().targets(),
                w.pulses_us(),
                w.body().moving()
            );
        }
        let (wp, dp) = (w.pose(), direct.pose());
        let (wo, d_o) = (w.body().odometer(), direct.body().odometer());
        worst = worst.max((wo - d_o).abs());
        assert!(
            (wo - d_o).abs() < 0.005 + 0.12 * d_o.abs(),
            "step {t}: {wo} m forward vs {d_o} m"
        );
        assert!(
            (wp.heading - dp.heading).abs() < HEADING_TOLERANCE_RAD,
            "step {t}: pose {wp:?} vs {dp:?}"
        );
    }
    let w = wired(s.link());
    assert_eq!(
        w.steps(),
        actions.len() as u64,
        "one step-marker toggle per Act"
    );
    assert_eq!(w.bad_pulses(), 0);
    (worst, w.pose())
}

#[test]
fn through_the_firmware_the_gait_walks_as_in_the_direct_world() {
    let exact = QbotConfig {
        slip_noise: 0.0,
        limit_penalty: PENALTY,
        ..QbotConfig::default()
    };
    let actions: Vec<usize> = (0..120).map(gait).collect();
    let (worst, pose) = agree("io-server-qbot.elf", exact, &actions);
    assert!(worst < 0.06, "{worst} m apart at worst");
    // And the camera sees it walk: most of the 0.46 m the direct world makes in the minute.
    assert!(pose.x > 0.3, "{pose:?}");
}

#[test]
fn random_actions_and_limits_agree_on_nine_positions_at_a_quarter_second() {
    let config = QbotConfig {
        positions: 9,
        step_s: 0.25,
        slip_noise: 0.0,
        legs: Legs::LongFrontLeft,
        limit_penalty: PENALTY,
        ..QbotConfig::default()
    };
    let mut dice = Rng::new(3);
    let actions: Vec<usize> = (0..80)
        .map(|t| {
            if t < 40 {
                gait(t)
            } else {
                dice.below(16) as usize
            }
        })
        .collect();
    let (worst, _) = agree("io-server-qbot9.elf", config, &actions);
    assert!(worst < 0.06, "{worst} m apart at worst");
}
