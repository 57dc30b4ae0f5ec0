//! Alice's behaviour as a whole: in the mazes, through both fronts, on both MCUs.

use super::*;
use crate::avr::Atmega328p;
use crate::board::Board;
use crate::pic14::Pic16f877;
use crate::rng::Rng;
use crate::world::{Env, Observation, Rig};

fn sensors(o: &Observation) -> [f64; 4] {
    match o {
        Observation::Sensors(v) => [v[0], v[1], v[2], v[3]],
        Observation::Discrete(_) => panic!("Alice observes sensors"),
    }
}

#[test]
fn driving_forward_from_the_centre_reaches_the_north_wall_stops_and_is_punished() {
    let mut env = AliceEnv::new(MazeKind::X, 1);
    let first = sensors(&env.reset());
    assert_eq!(
        state_of(&first),
        0,
        "nothing in range at the centre: {first:?}"
    );
    // 189 mm to go (200 to the wall less the 11 mm radius) at 8 mm a cycle.
    let mut rewards = Vec::new();
    for _ in 0..40 {
        rewards.push(env.step(FORWARD).unwrap().reward);
    }
    let pose = env.alice().pose();
    let gap = maze::X_CORRIDOR_MM / 2.0 + maze::X_ARM_MM - pose.position.y;
    assert!(
        (drive::BODY_RADIUS_MM..drive::BODY_RADIUS_MM + 0.1).contains(&gap),
        "{gap} mm from the wall"
    );
    assert_eq!(env.alice().body().contacts, 1);
    // +1 while free, then -1 from the cycle the front sensor crosses the hit threshold (about 10 mm).
    let free = rewards.iter().take_while(|r| **r == 1.0).count();
    assert!(
        (20..=23).contains(&free),
        "{free} rewarded cycles: {rewards:?}"
    );
    assert!(rewards[free..].iter().all(|r| *r == -1.0), "{rewards:?}");
    let last = env.readings();
    assert!(state_of(&last) & 1 == 1 && too_close(&last));
    // Turning away from the wall lifts the punishment within a few cycles; reset goes back to the start.
    let mut r = -1.0;
    for _ in 0..4 {
        r = env.step(TURN_LEFT).unwrap().reward;
    }
    assert_eq!(r, 0.0);
    sensors(&env.reset());
    assert_eq!(env.alice().pose(), env.alice().maze().start);
    assert!(env.step(3).is_err());
}

fn trajectory(kind: MazeKind, seed: u64) -> Vec<[f64; 4]> {
    let mut env = AliceEnv::new(kind, seed);
    env.reset();
    let mut dice = Rng::new(99);
    (0..300)
        .map(|_| sensors(&env.step(dice.below(3) as usize).unwrap().observation))
        .collect()
}

#[test]
fn a_seed_gives_the_same_run_and_another_seed_another() {
    for kind in [MazeKind::X, MazeKind::H] {
        assert_eq!(trajectory(kind, 7), trajectory(kind, 7));
        assert_ne!(trajectory(kind, 7), trajectory(kind, 8));
    }
}

/// Reward per minute of a policy over `minutes` (300 cycles each), mean of the minutes.
fn reward_per_minute(
    kind: MazeKind,
    seed: u64,
    minutes: u64,
    mut policy: impl FnMut(&[f64; 4]) -> usize,
) -> f64 {
    let mut env = AliceEnv::new(kind, seed);
    let mut obs = sensors(&env.reset());
    let mut total = 0.0;
    for _ in 0..minutes * CYCLES_PER_MINUTE {
        let step = env.step(policy(&obs)).unwrap();
        total += step.reward;
        obs = sensors(&step.observation);
    }
    total / minutes as f64
}

/// The baseline a learner must beat: uniformly random actions, and a hand-written reflex (forward
/// unless a front sensor sees an obstacle, then turn away from it) that shows how much is to be had.
/// Means over four seeds of five minutes each (one seed's ten minutes ranged over -44..+27 in the
/// X-maze and -142..-116 in the H-maze over seeds 0..7).
#[test]
fn a_random_policy_earns_far_less_than_a_reflex_in_both_mazes() {
    const MINUTES: u64 = 5;
    const SEEDS: u64 = 4;
    let reflex = |r: &[f64; 4]| {
        let s = state_of(r);
        match (s & 1 != 0, s & 2 != 0, s & 4 != 0) {
            (false, false, false) => FORWARD,
            (_, true, false) => TURN_RIGHT,
            _ => TURN_LEFT,
        }
    };
    for (kind, random_range, reflex_min) in [
        (MazeKind::X, -45.0..15.0, 250.0),
        (MazeKind::H, -150.0..-100.0, -10.0),
    ] {
        let (mut random, mut good) = (0.0, 0.0);
        for seed in 0..SEEDS {
            let mut dice = Rng::new(1000 + seed);
            random +=
                reward_per_minute(kind, seed, MINUTES, |_| dice.below(3) as usize) / SEEDS as f64;
            good += reward_per_minute(kind, seed, MINUTES, reflex) / SEEDS as f64;
        }
        println!(
            "{}: random {random:.1} / min, reflex {good:.1} / min (of 300)",
            kind.name()
        );
        assert!(
            random_range.contains(&random),
            "{}: random policy {random}",
            kind.name()
        );
        assert!(
            good > reflex_min && good > random + 100.0,
            "{}: reflex {good}",
            kind.name()
        );
    }
}

/// PIC16F877: RB0..RB3 outputs, RB0 and RB2 high (both motors forward), then spin.
const PIC_FORWARD: [u16; 6] = [
    0x1683, // bsf STATUS, RP0
    0x0186, // clrf TRISB
    0x1283, // bcf STATUS, RP0
    0x3005, // movlw 0x05
    0x0086, // movwf PORTB
    0x2805, // goto $
];
/// XT oscillator, watchdog off (firmware/pic14's default config word).
const PIC_CONFIG: u16 = 0x3F71;

/// ATmega328P: the same on PB0..PB3.
const AVR_FORWARD: [u16; 5] = [
    0xE10F, // ldi r16, 0x1F
    0xB904, // out DDRB, r16
    0xE005, // ldi r16, 0x05
    0xB905, // out PORTB, r16
    0xCFFF, // rjmp .-2
];

fn wired_boards() -> Vec<Box<dyn Board>> {
    let mut pic = Pic16f877::new();
    pic.load_flash(&PIC_FORWARD).unwrap();
    pic.set_config(PIC_CONFIG);
    let mut avr = Atmega328p::new();
    let bytes: Vec<u8> = AVR_FORWARD.iter().flat_map(|w| w.to_le_bytes()).collect();
    avr.load_flash(&bytes).unwrap();
    vec![Box::new(pic), Box::new(avr)]
}

#[test]
fn firmware_driving_both_motors_forward_takes_alice_to_the_wall_on_either_mcu() {
    let mut ends = Vec::new();
    for board in wired_boards() {
        let mcu = board.mcu();
        let world = AliceWired::new(Maze::new(MazeKind::X), AlicePins::for_mcu(mcu), 3);
        let mut rig = Rig::wired(board, Box::new(world)).unwrap();
        let hz = rig.cycle_hz();
        rig.run_until(hz).unwrap(); // one second: 40 mm
        let alice = rig
            .world()
            .unwrap()
            .as_any()
            .downcast_ref::<AliceWired>()
            .unwrap()
            .alice()
            .clone();
        let y = alice.pose().position.y;
        assert!((38.0..41.0).contains(&y), "{mcu:?}: {y} mm after 1 s");
        rig.run_until(6 * hz).unwrap();
        let world = rig.world().unwrap();
        let metrics: std::collections::HashMap<_, _> = world.metrics().into_iter().collect();
        assert_eq!(metrics["contacts"], 1.0, "{mcu:?}");
        assert!(
            metrics["forward_s"] > 5.9 && metrics["contact_s"] > 1.0,
            "{mcu:?}: {metrics:?}"
        );
        assert_eq!(metrics["steps"], 0.0);
        ends.push(metrics["y_mm"]);
        // The runner can put her back at the start between phases.
        let w = rig
            .world_mut()
            .unwrap()
            .as_any_mut()
            .unwrap()
            .downcast_mut::<AliceWired>()
            .unwrap();
        w.alice_mut().put_at_start();
        assert_eq!(w.alice().pose(), w.alice().maze().start);
    }
    assert!(ends.iter().all(|y| (y - 189.0).abs() < 0.1), "{ends:?}");
}

#[test]
fn the_wired_world_puts_the_sensor_voltages_on_the_adc() {
    // No program: the motors stay off and the robot at the H-maze start, 40 mm above the bottom wall
    // and 25 mm from the side walls: the front-left and front-right sensors see the walls, the front
    // one looks up the leg, the rear one sees the bottom wall 29 mm behind.
    let mut pic = Pic16f877::new();
    pic.set_config(PIC_CONFIG);
    let mut world = AliceWired::new(Maze::new(MazeKind::H), AlicePins::default(), 5);
    let expected = world.alice().true_readings();
    assert!(
        expected[1] > 1.0 && expected[2] > 1.0 && expected[0] < 0.5 && expected[3] > 0.5,
        "{expected:?}"
    );
    crate::world::WiredWorld::attach(&mut world, &mut pic).unwrap();
    let on_adc = &pic.io().adc.inputs;
    for ch in 0..4 {
        // Within five standard deviations of the noise.
        assert!(
            (on_adc[ch] - expected[ch]).abs() < 5.0 * robot::SENSOR_NOISE_V,
            "AN{ch}: {} vs {}",
            on_adc[ch],
            expected[ch]
        );
    }
    assert_eq!(
        &on_adc[4..],
        &[0.0; 4],
        "channels the robot does not use stay as they were"
    );
    // A tick refreshes them with new noise.
    let before = *on_adc;
    crate::world::WiredWorld::tick(&mut world, &mut pic, 0.005, &[]).unwrap();
    assert_ne!(pic.io().adc.inputs, before);
}
