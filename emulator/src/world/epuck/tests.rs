//! The e-puck world: sensors, perceptions, reward, episodes, determinism.

use super::arena::Arena;
use super::body::{EPuck, RANGE_MM};
use super::direct::{ACTIONS, EPISODE_STEPS, EPuckEnv, MOTOR_CHOICES, Speed, gain, trial_gain};
use super::perception::{Level, STATES, groups, state_of, unpack};
use crate::world::alice::geometry::Vec2;
use crate::world::{Env, EnvError, Observation};

/// The action driving both wheels at `speed` (one of the choices).
fn straight(speed: f64) -> usize {
    let i = MOTOR_CHOICES.iter().position(|&m| m == speed).unwrap();
    i * MOTOR_CHOICES.len() + i
}

#[test]
fn levels_follow_table_1() {
    let cases = [
        (0.0, Level::Nowhere),
        (50.0, Level::Nowhere),
        (51.0, Level::Feel),
        (300.0, Level::Feel),
        (301.0, Level::VeryFar),
        (500.0, Level::VeryFar),
        (1000.0, Level::Far),
        (1001.0, Level::Near),
        (2000.0, Level::Near),
        (3000.0, Level::VeryNear),
        (3001.0, Level::Crashed),
        (4095.0, Level::Crashed),
    ];
    for (reading, level) in cases {
        assert_eq!(Level::of(reading), level, "reading {reading}");
    }
    for s in 0..STATES {
        let [l, f, r] = unpack(s).unwrap();
        let mut readings = [0.0; 8];
        let mid = |lv: Level| [0.0, 100.0, 400.0, 700.0, 1500.0, 2500.0, 3500.0][lv.index()];
        (readings[5], readings[7], readings[1]) = (mid(l), mid(f), mid(r));
        assert_eq!(state_of(&readings), s);
    }
    assert_eq!(unpack(STATES), None);
}

#[test]
fn reading_falls_to_nowhere_at_the_range() {
    assert_eq!(EPuck::reading_at(0.0), 4095.0);
    assert!(Level::of(EPuck::reading_at(RANGE_MM)) == Level::Nowhere);
    assert!(Level::of(EPuck::reading_at(RANGE_MM - 20.0)) > Level::Nowhere);
    assert_eq!(EPuck::reading_at(RANGE_MM + 1.0), 0.0);
    let mut last = f64::INFINITY;
    for d in 0..80 {
        let r = EPuck::reading_at(f64::from(d));
        assert!(r < last);
        last = r;
    }
}

#[test]
fn driving_straight_at_a_wall_raises_the_front_level_until_it_crashes() {
    let mut env = EPuckEnv::in_arena(Arena::open_box(1000.0, 600.0), 3);
    // Facing +x, 400 mm from the east wall, in the middle of the box.
    let Observation::Discrete(s0) = env.reset_at(Vec2::new(600.0, 300.0), 0.0) else {
        panic!()
    };
    assert_eq!(unpack(s0).unwrap(), [Level::Nowhere; 3]);
    let mut seen = vec![Level::Nowhere];
    let mut crashed = false;
    for _ in 0..EPISODE_STEPS {
        let step = env.step(straight(500.0)).unwrap();
        let front = groups(&env.readings())[1];
        assert!(
            front >= *seen.last().unwrap() || front >= Level::Near,
            "front fell back to {front:?}"
        );
        if front != *seen.last().unwrap() {
            seen.push(front);
        }
        if step.terminated {
            crashed = true;
            break;
        }
    }
    assert!(crashed, "never crashed; levels seen {seen:?}");
    // Every level from NOWHERE to at least NEAR was passed on the way in (64 mm/s, 2 mm a step).
    for level in [
        Level::Nowhere,
        Level::Feel,
        Level::VeryFar,
        Level::Far,
        Level::Near,
    ] {
        assert!(seen.contains(&level), "skipped {level:?}: {seen:?}");
    }
    assert_eq!(
        env.step(straight(500.0)),
        Err(EnvError::EpisodeOver { env: "epuck" })
    );
}

#[test]
fn left_and_right_sensors_see_mirror_images() {
    // A wall on the robot's left, then the same wall on its right: the left and right groups swap.
    let left_wall = Vec2::new(500.0, 600.0 - 35.0 - 30.0);
    let right_wall = Vec2::new(500.0, 35.0 + 30.0);
    let mut a = EPuckEnv::in_arena(Arena::open_box(1000.0, 600.0), 9);
    a.reset_at(left_wall, 0.0);
    let [l1, f1, r1] = groups(&a.readings());
    a.reset_at(right_wall, 0.0);
    let [l2, f2, r2] = groups(&a.readings());
    assert!(l1 >= Level::Far, "left sees {l1:?}");
    assert_eq!(r1, Level::Nowhere);
    assert_eq!((l1, f1, r1), (r2, f2, l2));
    // Turning: the wheel pair swapped turns the other way by the same amount.
    let mut spin = EPuckEnv::in_arena(Arena::open_box(1000.0, 600.0), 1);
    spin.reset_at(Vec2::new(500.0, 300.0), 1.0);
    spin.step(4).unwrap(); // left -500, right 500
    let ccw = spin.robot().heading() - 1.0;
    spin.reset_at(Vec2::new(500.0, 300.0), 1.0);
    spin.step(20).unwrap(); // left 500, right -500
    let cw = spin.robot().heading() - 1.0;
    assert!(ccw > 0.0 && (ccw + cw).abs() < 1e-9, "ccw {ccw} cw {cw}");
}

#[test]
fn the_reward_is_equation_9() {
    let quiet = [0.0; 8];
    assert!((trial_gain(500.0, 500.0, &quiet) - 0.5).abs() < 1e-12);
    // Spinning in place: V = 0.5, dV = 0.5 (speeds are normalised by the e-puck's 1000, not 500).
    assert!((trial_gain(-500.0, 500.0, &quiet) - 0.5 * (1.0 - 0.5f64.sqrt())).abs() < 1e-12);
    assert!(trial_gain(-500.0, 500.0, &quiet) < trial_gain(200.0, 200.0, &quiet));
    assert!((trial_gain(300.0, 200.0, &quiet) - 0.25 * (1.0 - 0.05f64.sqrt())).abs() < 1e-12);
    let mut near = quiet;
    near[3] = 4095.0;
    assert_eq!(trial_gain(500.0, 500.0, &near), 0.0);
    for a in 0..ACTIONS {
        let (l, r) = EPuckEnv::motors_for(a).unwrap();
        let t = trial_gain(l, r, &quiet);
        assert!((0.0..=1.0).contains(&t));
    }
    assert_eq!(EPuckEnv::motors_for(ACTIONS), None);
    // Reversing pays as going forward does under the paper's |speed|, and nothing under the variant.
    assert_eq!(
        trial_gain(-500.0, -500.0, &quiet),
        trial_gain(500.0, 500.0, &quiet)
    );
    assert_eq!(gain(Speed::Forward, -500.0, -500.0, &quiet), 0.0);
    assert_eq!(
        gain(Speed::Forward, 500.0, 500.0, &quiet),
        trial_gain(500.0, 500.0, &quiet)
    );
}

#[test]
fn bad_actions_are_errors_and_runs_repeat_for_a_seed() {
    let mut env = EPuckEnv::new(1);
    env.reset();
    assert!(matches!(env.step(ACTIONS), Err(EnvError::BadAction { .. })));
    let run = |seed: u64| {
        let mut env = EPuckEnv::new(seed);
        let mut trace = Vec::new();
        for episode in 0..5u64 {
            trace.push(format!("{:?}", env.reset()));
            for k in 0..EPISODE_STEPS {
                let step = env
                    .step(((k * 7 + episode) % ACTIONS as u64) as usize)
                    .unwrap();
                trace.push(format!("{step:?}"));
                if step.terminated || step.truncated {
                    break;
                }
            }
        }
        trace
    };
    assert_eq!(run(5), run(5));
    assert_ne!(run(5), run(6));
    // A checkpoint between episodes continues the same sequence.
    let mut a = EPuckEnv::new(8);
    a.reset();
    let saved = a.save().unwrap();
    let first = a.reset();
    let mut b = EPuckEnv::new(99);
    b.load(&saved).unwrap();
    assert_eq!(b.reset(), first);
}

#[test]
fn starts_are_free_and_inside_the_arena() {
    let mut env = EPuckEnv::new(2);
    for _ in 0..200 {
        env.reset();
        let p = env.robot().position();
        assert!(
            env.robot().arena().is_free(p, 35.0 + RANGE_MM),
            "start {p:?}"
        );
        assert_eq!(groups(&env.readings()), [Level::Nowhere; 3]);
    }
}

#[test]
fn the_test_arena_is_110_by_100_cm_with_obstacles_and_free_starts() {
    let arena = Arena::test();
    assert_eq!((arena.width, arena.depth), (1100.0, 1000.0));
    assert_eq!(arena.blocks.len(), 3);
    // Inside a block is never free; the open middle of the right half is.
    assert!(!arena.is_free(Vec2::new(350.0, 300.0), 0.0));
    assert!(arena.is_free(Vec2::new(950.0, 200.0), RANGE_MM));
    assert!(Arena::by_name("test").is_some() && Arena::by_name("maze").is_none());
    let mut env = EPuckEnv::in_arena(Arena::test(), 4);
    for _ in 0..20 {
        env.reset();
        let p = env.robot().position();
        assert!(env.robot().arena().is_free(p, RANGE_MM), "start {p:?}");
    }
}

#[test]
fn the_hidden_zone_pays_once_per_episode_and_counts_in_the_fitness() {
    use super::direct::{Fitness, Zone};
    let zone = Zone { radius_mm: 2000.0, reward: 3.0 };
    assert!(EPuckEnv::new(1).with_zone(Zone { radius_mm: f64::NAN, reward: 1.0 }).is_err());
    let mut env = EPuckEnv::new(1).with_zone(zone).unwrap();
    env.reset();
    assert!(env.zone_centre().is_some());
    // A zone larger than the arena: the first step is inside, and pays the zone's reward once.
    let forward = straight(200.0);
    let first = env.step(forward).unwrap();
    let second = env.step(forward).unwrap();
    let t = |s: &crate::world::Step| s.reward;
    assert!(t(&first) > 3.0 && t(&second) < 1.0, "{} {}", t(&first), t(&second));
    let f = env.fitness();
    assert!(f.zone);
    // Equation 8: the gains over the trial's 800 steps (the zone's reward is not a gain).
    let gains = t(&first) - 3.0 + t(&second);
    assert!((f.s - gains / 800.0).abs() < 1e-12);
    assert_eq!(env.score(), Some(f.total()));
    assert_eq!(Fitness::of_trials(&[f; 4]), 4.0 * f.total());
    // A new episode forgets the pass; with a zone of radius 0 nothing is ever passed.
    env.reset();
    assert!(!env.fitness().zone);
    let mut none = EPuckEnv::new(1).with_zone(Zone { radius_mm: 0.0, reward: 3.0 }).unwrap();
    none.reset();
    assert!(none.step(forward).unwrap().reward < 1.0);
    // Without a zone the start poses are those of a world that never had one.
    let (mut a, mut b) = (EPuckEnv::new(9), EPuckEnv::new(9));
    a.reset();
    b.reset();
    assert_eq!(a.robot().position(), b.robot().position());
}
