//! The host's compact Q-learner is the device's, bit for bit (DESIGN.md, "Bridge"): the committed
//! compact-q image runs in the emulator on a seeded, scripted sensor trajectory; each learning cycle's
//! state (from the script, checked against the firmware's `cq_state` in RAM through the map / ELF
//! symbols) and reward are replayed through [`compact_q::CompactQ`]; the twin must choose the very
//! action the motor pins show at every cycle, and the whole table read back with QTableRead, and the
//! PRNG state in RAM, must equal the twin's. A PolicySave, a power cycle and a PolicyLoad in the
//! middle show the EEPROM keeps everything the learner needs to resume the same sequence.

mod cq_dev;

use tether_bridge::learn::{Learner, Transition};
use tether_bridge::learn::compact_q::{CompactQ, CompactQConfig, alice};
use cq_dev::{Dev, HIT_THRESHOLD, Mcu, OBSTACLE_THRESHOLD, paper_params};
use tether_protocol::Body;

/// splitmix64, the script's generator.
struct Script(u64);
impl Script {
    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
    /// One sensor: clear most of the time, an obstacle sometimes, a wall too close now and then.
    fn level(&mut self) -> u8 {
        let r = self.next() % 100;
        let band = self.next() % 60;
        match r {
            0..=54 => band as u8,                       // 0..59: nothing there
            55..=84 => OBSTACLE_THRESHOLD + band as u8, // 77..136: an obstacle
            _ => HIT_THRESHOLD + band as u8,            // 154..213: too close
        }
    }
    /// The four sensors, kept for a few cycles at a time as a robot's would be.
    fn levels(&mut self) -> [u8; 4] {
        [self.level(), self.level(), self.level(), self.level()]
    }
}

/// Runs `steps` cycles on the script, replaying each through the twin; `prev` is the (state, action)
/// of the cycle before (None right after a start or a load).
fn replay(dev: &mut Dev, twin: &mut CompactQ, script: &mut Script, steps: usize) {
    let mut prev: Option<(usize, usize)> = None;
    let mut levels = script.levels();
    let mut last_steps = dev.c_global("cq_steps");
    for k in 0..steps {
        if k % 3 == 0 {
            levels = script.levels();
        }
        dev.set_sensors(levels);
        let want = dev.marks.len() + 1;
        assert!(
            dev.run_to_mark(want, dev.mcu.cycle_hz()),
            "cycle {k}: no step mark within a second"
        );
        let y = alice::state(levels);
        let steps_now = dev.c_global("cq_steps");
        assert_eq!(
            steps_now,
            last_steps.wrapping_add(1),
            "cycle {k}: one learning cycle per step mark"
        );
        last_steps = steps_now;
        assert_eq!(
            usize::from(dev.c_global("cq_state")),
            y,
            "cycle {k}: the firmware's state"
        );
        if let Some((x, a)) = prev {
            let reward = f64::from(alice::reward(a, levels));
            twin.learn(&Transition {
                state: x,
                action: a,
                reward,
                next_state: y,
                terminal: false,
            })
            .expect("a valid transition");
        }
        let a = twin.select(y).expect("a valid state");
        let shown = dev.motor_action().expect("the motors show an action");
        assert_eq!(
            usize::from(shown),
            a,
            "cycle {k}: the device's action against the twin's (state {y})"
        );
        prev = Some((y, a));
    }
    // Stop before the next cycle would learn from the last action (the host has no reward for it).
    assert_eq!(dev.request(0xF0, Body::LearnStop), Body::Ack);
}

fn assert_same(dev: &mut Dev, twin: &CompactQ, what: &str) {
    let table = dev.read_table(0xF1);
    assert_eq!(table.as_slice(), twin.cells(), "{what}: Q-tables");
    let rng = u16::from_le_bytes([dev.c_global("cq_rand_lo"), dev.c_global("cq_rand_hi")]);
    assert_eq!(rng, twin.rng().state(), "{what}: PRNG states");
}

fn twin_run(mcu: Mcu, period_ms: u16, steps: usize, seed: u32) {
    let (mut dev, _) = Dev::booted(mcu);
    dev.keep_marks = true;
    let mut params = paper_params(seed);
    params.period_ms = period_ms;
    let config = CompactQConfig::from_learn_params(&params);
    assert_eq!(config.learn_params(15, 3, period_ms, seed), params);
    assert_eq!(config, CompactQConfig::default(), "the paper's parameters");
    let mut twin = CompactQ::new(15, 3, config, seed).expect("the paper's shape");
    assert_eq!(dev.request(1, Body::LearnStart { params }), Body::Ack);
    let mut script = Script(u64::from(seed) ^ 0x00C0_FFEE);
    replay(&mut dev, &mut twin, &mut script, steps);
    assert_same(&mut dev, &twin, "after learning");
    let busy = twin.cells().iter().filter(|&&q| q > 0).count();
    assert!(
        busy >= 15,
        "the script reaches much of the table: {:?}",
        twin.cells()
    );
    assert!(
        twin.cells().iter().any(|&q| q >= 100),
        "some cells pass theta_q: {:?}",
        twin.cells()
    );

    // Save, power cycle, load: learning resumes with the same table and the same random sequence.
    assert_eq!(dev.request(2, Body::PolicySave), Body::Ack);
    dev.power_cycle();
    dev.marks.clear();
    assert_eq!(dev.request(3, Body::PolicyLoad), Body::Ack);
    replay(&mut dev, &mut twin, &mut script, steps / 2);
    assert_same(&mut dev, &twin, "after the reload");
    assert!(
        !dev.hw_stack_overflowed(),
        "the PIC's hardware stack overflowed"
    );
}

#[test]
fn pic_table_equals_the_host_twins() {
    twin_run(Mcu::Pic, 200, 1_200, 0x2777_F31E);
}

#[test]
fn avr_table_equals_the_host_twins() {
    // 20 ms cycles keep the 16 MHz run short; the algorithm does not depend on the period.
    twin_run(Mcu::Avr, 20, 1_200, 0x0E01_4D2D);
}
