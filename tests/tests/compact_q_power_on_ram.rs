//! compact-q with undefined power-on RAM: on silicon the PIC16F877's general-purpose registers are
//! unknown after power-on (datasheet Table 2-1) and sdcc's pic14 start-up sets only the variables
//! with initial values, so every other variable the firmware reads must get its first value from
//! init code. The committed images boot here with RAM filled 0xFF, 0xA5 and seeded patterns (and
//! again after a power cycle); each must answer every supervision request, learn, and give the very
//! transcript — replies, actions at every learning cycle, table, PRNG state, reward minutes — that
//! the image gives with RAM cleared, as the emulator does by default.

mod cq_dev;

use cq_dev::{Dev, HIT_THRESHOLD, Mcu, OBSTACLE_THRESHOLD, paper_params};
use tether_emulator::power_on_ram::PowerOnRam;
use tether_emulator::rng::Rng;
use tether_protocol::Body;

/// The RAM patterns tried against cleared RAM.
const PATTERNS: [PowerOnRam; 5] = [
    PowerOnRam::Fill(0xFF),
    PowerOnRam::Fill(0xA5),
    PowerOnRam::Seeded(1),
    PowerOnRam::Seeded(0x2777_F31E),
    PowerOnRam::Seeded(0xDEAD_BEEF),
];

/// Learning cycles of 1 s: 60 make a minute of reward record (RewardStatsRead has something to show)
/// while the emulated time stays short.
const PERIOD_MS: u16 = 1_000;
const LEARN_STEPS: usize = 400;
const EXPLOIT_STEPS: usize = 10;
const RESUME_STEPS: usize = 40;

/// One sensor reading: clear, an obstacle, or a wall too close.
fn level(rng: &mut Rng) -> u8 {
    let band = rng.below(60) as u8;
    match rng.below(100) {
        0..=54 => band,
        55..=84 => OBSTACLE_THRESHOLD + band,
        _ => HIT_THRESHOLD + band,
    }
}

/// Runs `steps` learning cycles on scripted sensors; each cycle's (state, action) goes into `log`.
fn steps(dev: &mut Dev, rng: &mut Rng, steps: usize, log: &mut Vec<String>) {
    for k in 0..steps {
        let levels = [level(rng), level(rng), level(rng), level(rng)];
        dev.set_sensors(levels);
        let want = dev.marks.len() + 1;
        assert!(
            dev.run_to_mark(want, 2 * dev.mcu.cycle_hz()),
            "{}: cycle {k}: no step mark",
            log[0]
        );
        log.push(format!(
            "step {k}: state {} action {:?}",
            dev.c_global("cq_state"),
            dev.motor_action()
        ));
    }
}

/// Sends a request and logs its reply.
fn ask(dev: &mut Dev, log: &mut Vec<String>, seq: u8, body: Body) {
    let reply = dev.request(seq, body.clone());
    log.push(format!("{body:?} -> {reply:?}"));
}

/// Every supervision request, learning, exploiting, a save, a power cycle and a load.
/// Returns the log and the table learnt.
fn transcript(mcu: Mcu, ram: PowerOnRam) -> (Vec<String>, Vec<u8>) {
    let mut log = vec![format!("{mcu:?} with {ram} RAM")];
    let mut dev = Dev::with_ram(mcu, ram);
    dev.keep_marks = true;
    let id = dev.wait_frame(mcu.cycle_hz());
    log.push(format!("boot: {:?}", id.map(|r| r.msg)));
    for k in 0..4u32 {
        ask(
            &mut dev,
            &mut log,
            k as u8 + 1,
            Body::Ping {
                host_time_us: 1_000 + k,
            },
        );
    }
    ask(&mut dev, &mut log, 5, Body::IdentityRequest);
    ask(
        &mut dev,
        &mut log,
        6,
        Body::QTableRead { offset: 0, len: 32 },
    );
    ask(
        &mut dev,
        &mut log,
        7,
        Body::RewardStatsRead { first_minute: 0 },
    );
    ask(&mut dev, &mut log, 8, Body::LearnStop);
    ask(&mut dev, &mut log, 9, Body::PolicyLoad);
    let mut params = paper_params(0x2777_F31E);
    params.period_ms = PERIOD_MS;
    ask(&mut dev, &mut log, 10, Body::LearnStart { params });
    let mut rng = Rng::new(0x00C0_FFEE);
    steps(&mut dev, &mut rng, LEARN_STEPS, &mut log);
    ask(&mut dev, &mut log, 11, Body::LearnStop);
    steps(&mut dev, &mut rng, EXPLOIT_STEPS, &mut log);
    let learnt = dev.read_table(12);
    log.push(format!("table {learnt:?}"));
    log.push(format!(
        "prng {:02x}{:02x}",
        dev.c_global("cq_rand_hi"),
        dev.c_global("cq_rand_lo")
    ));
    ask(
        &mut dev,
        &mut log,
        13,
        Body::RewardStatsRead { first_minute: 0 },
    );
    ask(&mut dev, &mut log, 14, Body::PolicySave);
    log.push(format!("after the power cycle: {:?}", dev.power_cycle()));
    dev.marks.clear();
    ask(&mut dev, &mut log, 15, Body::Ping { host_time_us: 7 });
    ask(
        &mut dev,
        &mut log,
        16,
        Body::RewardStatsRead { first_minute: 0 },
    );
    ask(&mut dev, &mut log, 17, Body::PolicyLoad);
    steps(&mut dev, &mut rng, RESUME_STEPS, &mut log);
    ask(&mut dev, &mut log, 18, Body::LearnStop);
    log.push(format!("table {:?}", dev.read_table(19)));
    log.push(format!("unasked frames: {:?}", dev.inbox));
    log.push(format!("watchdog resets {}", dev.watchdog_resets()));
    assert!(
        !dev.hw_stack_overflowed(),
        "{ram}: the PIC's hardware stack overflowed"
    );
    (log, learnt)
}

fn same_as_cleared_ram(mcu: Mcu) {
    let (want, learnt) = transcript(mcu, PowerOnRam::Zero);
    let busy = learnt.iter().filter(|&&q| q > 0).count();
    assert!(busy >= 10, "the cleared-RAM run learns: {learnt:?}");
    for ram in PATTERNS {
        let (got, _) = transcript(mcu, ram);
        for (i, (w, g)) in want.iter().zip(&got).enumerate().skip(1) {
            assert_eq!(
                g, w,
                "{mcu:?} with {ram} RAM, line {i}, against cleared RAM"
            );
        }
        assert_eq!(got.len(), want.len(), "{mcu:?} with {ram} RAM");
    }
}

#[test]
fn pic_runs_the_same_from_any_power_on_ram() {
    same_as_cleared_ram(Mcu::Pic);
}

#[test]
fn avr_runs_the_same_from_any_power_on_ram() {
    same_as_cleared_ram(Mcu::Avr);
}
