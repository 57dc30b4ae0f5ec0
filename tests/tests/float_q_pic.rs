//! The whole float-q (firmware/float-q, committed image `float-q`: fq_learn.c on compact-q's main
//! loop, wire path and board layer, fq_float.asm's binary32 helpers and exp) on the emulated
//! PIC16F877 in Alice's world, over the protocol as a host drives it: Identity and Ping; learning
//! from a LearnStart, every action the motors show equal to the Rust twin's (tests/tests/fq_twin)
//! choice and the table QTableRead returns equal to the twin's bit for bit; exploiting after a
//! LearnStop; the policy through EEPROM with PolicySave, a power cycle and PolicyLoad; the
//! per-minute reward sums; requests that come in while a learning step runs (the step holds the
//! frame buffer as float scratch, so a step waits for a frame's end); the start-up's initial values;
//! the 8-level hardware stack never overflowing.

mod cq_dev;
mod fq_twin;

use cq_dev::{Dev, HIT_THRESHOLD, Mcu, OBSTACLE_THRESHOLD};
use fq_twin::{ACTIONS, STATES, Twin};
use tether_emulator::rng::Rng;
use tether_protocol::{Body, Envelope, LearnParams, MAX_FRAME, encode};
use tether_tests::repo_root;

const CLEAR: u8 = 20;
const NEAR: u8 = OBSTACLE_THRESHOLD + 10;
const HIT: u8 = HIT_THRESHOLD + 10;
/// The table's bytes (45 binary32 cells) and the largest chunk.
const TABLE_BYTES: u16 = 180;
const CHUNK: u8 = 32;
/// float-q's parameters (fq_learn.h): beta 0.2 in theta_q, tau 0.5 in v_high.
const BETA_PCT: u8 = 20;
const TAU_PCT: u8 = 50;
const SEED: u32 = 0x2777_5EED;
/// Learning cycles a minute at 200 ms.
const STEPS_PER_MINUTE: usize = 300;

fn params() -> LearnParams {
    LearnParams {
        states: 15,
        actions: 3,
        q_init: 0,
        q_max: 240,
        theta_q: BETA_PCT,
        v_high: TAU_PCT,
        gamma_high: 2,
        v_low: 32,
        gamma_low: 1,
        period_ms: 200,
        seed: SEED,
    }
}

/// The twin of `cq_seed`'s fold of LearnStart's seed.
fn folded(seed: u32) -> u16 {
    (seed as u16) ^ ((seed >> 16) as u16)
}

/// Alice in a corridor whose wall ahead is `distance` steps away (forward brings it closer, a turn
/// faces open space), the side and rear sensors seeing obstacles at random (the sides never close
/// enough to be punished): every one of the 15 states comes up.
struct World {
    distance: u8,
    rng: Rng,
}

impl World {
    const OPEN: u8 = 6;
    fn levels(&mut self) -> [u8; 4] {
        let front = match self.distance {
            0..=1 => HIT,
            2 => NEAR,
            _ => CLEAR,
        };
        let mut side = || if self.rng.below(3) == 0 { NEAR } else { CLEAR };
        let (fl, fr, rear) = (side(), side(), side());
        [front, fl, fr, rear]
    }
    fn act(&mut self, action: u8) {
        self.distance = if action == 0 {
            self.distance.saturating_sub(1)
        } else {
            Self::OPEN
        };
    }
}

/// cq_main.c's `sense`: the state of four readings and the reward of the action before.
fn state_and_reward(levels: [u8; 4], prev_action: u8) -> (usize, i8) {
    let mut s = 0;
    for (bit, &l) in levels.iter().enumerate() {
        if l >= OBSTACLE_THRESHOLD {
            s |= 1 << bit;
        }
    }
    if s == 15 {
        s = 7;
    }
    let r = if levels[..3].iter().any(|&l| l >= HIT_THRESHOLD) {
        -1
    } else if prev_action == 0 {
        1
    } else {
        0
    };
    (s, r)
}

/// Runs `steps` learning (or, `learning` false, exploiting) cycles, each action checked against the
/// twin's; returns the rewards the firmware counted.
fn run_steps(
    dev: &mut Dev,
    world: &mut World,
    twin: &mut Twin,
    prev: &mut Option<(usize, u8)>,
    steps: usize,
    learning: bool,
) -> Vec<i8> {
    let mut rewards = Vec::new();
    for step in 0..steps {
        let levels = world.levels();
        dev.set_sensors(levels);
        let want = dev.marks.len() + 1;
        assert!(
            dev.run_to_mark(want, Mcu::Pic.cycle_hz()),
            "a learning cycle within a second"
        );
        let (y, r) = state_and_reward(levels, prev.map_or(0, |p| p.1));
        if let Some((x, a)) = *prev {
            if learning {
                twin.update(x, usize::from(a), r, y);
            }
            rewards.push(r);
        }
        let want_action = if learning {
            twin.select(y)
        } else {
            twin.greedy(y)
        };
        let action = dev.motor_action().expect("the motors show an action");
        assert_eq!(
            usize::from(action),
            want_action,
            "step {step}: the action in state {y} (learning {learning})"
        );
        world.act(action);
        *prev = Some((y, action));
    }
    rewards
}

/// The table over the protocol: 180 bytes in chunks of 32.
fn read_table(dev: &mut Dev, seq: u8) -> Vec<u8> {
    let mut bytes = Vec::new();
    let mut offset = 0u16;
    while offset < TABLE_BYTES {
        match dev.request(seq, Body::QTableRead { offset, len: CHUNK }) {
            Body::QTableChunk {
                offset: o,
                total,
                values,
            } => {
                assert_eq!((o, total), (offset, TABLE_BYTES));
                assert_eq!(
                    values.len(),
                    usize::from(CHUNK).min(usize::from(TABLE_BYTES - offset))
                );
                bytes.extend_from_slice(&values);
                offset += values.len() as u16;
            }
            other => panic!("QTableRead at {offset}: {other:?}"),
        }
    }
    bytes
}

fn cells(bytes: &[u8]) -> Vec<f32> {
    bytes
        .chunks(4)
        .map(|c| f32::from_le_bytes([c[0], c[1], c[2], c[3]]))
        .collect()
}

#[test]
fn float_q_learns_in_alices_world_as_its_twin_and_keeps_its_policy() {
    let (mut dev, boot) = Dev::booted_pic("float-q");
    let Body::Identity {
        firmware,
        max_frame,
        capabilities,
        ram_bytes,
        ..
    } = boot.body.clone()
    else {
        panic!("boot frame: {boot:?}");
    };
    assert_eq!(firmware.as_str(), "float-q");
    // Its largest request, LearnStart (21 decoded bytes), COBS code and delimiter.
    assert_eq!((max_frame, capabilities, ram_bytes), (23, 0x38, 368));
    // fq_start.asm copied the initial values (cq_period_ms 200, the PRNG's 0xACE1).
    assert_eq!(
        (dev.ram("_cq_period_ms", 0), dev.ram("_cq_period_ms", 1)),
        (200, 0)
    );
    assert_eq!(
        (dev.c_global("cq_rand_lo"), dev.c_global("cq_rand_hi")),
        (0xE1, 0xAC)
    );
    assert_eq!(dev.request(1, Body::IdentityRequest), boot.body);
    assert!(matches!(
        dev.request(2, Body::Ping { host_time_us: 7 }),
        Body::Pong {
            host_time_us: 7,
            ..
        }
    ));

    dev.keep_marks = true;
    assert_eq!(
        dev.request(3, Body::LearnStart { params: params() }),
        Body::Ack
    );
    let mut twin = Twin::new(BETA_PCT, TAU_PCT, 0, folded(SEED));
    let mut world = World {
        distance: World::OPEN,
        rng: Rng::new(0xF10A7),
    };
    let mut prev = None;
    // Two minutes of learning (the first cycle has no reward yet).
    let mut rewards = run_steps(
        &mut dev,
        &mut world,
        &mut twin,
        &mut prev,
        2 * STEPS_PER_MINUTE + 1,
        true,
    );
    assert_eq!(dev.request(4, Body::LearnStop), Body::Ack);
    let table = read_table(&mut dev, 5);
    assert_eq!(
        table,
        twin.bytes(),
        "the device's table is the twin's, bit for bit"
    );
    let mut visited = [false; STATES];
    // Exploiting: greedy, the table unchanged.
    rewards.extend(run_steps(
        &mut dev,
        &mut world,
        &mut twin,
        &mut prev,
        STEPS_PER_MINUTE,
        false,
    ));
    assert_eq!(read_table(&mut dev, 6), table);

    // It learned: forward in most of the open states, a turn in most with the wall near (two
    // minutes; the rarer side patterns are seen a few times only).
    let q = cells(&table);
    let row = |s: usize| &q[s * ACTIONS..s * ACTIONS + ACTIONS];
    for (s, seen) in visited.iter_mut().enumerate() {
        *seen = row(s).iter().any(|&v| v != 0.0);
    }
    let open: Vec<usize> = (0..STATES).filter(|s| s & 1 == 0 && visited[*s]).collect();
    let near: Vec<usize> = (0..STATES).filter(|s| s & 1 == 1 && visited[*s]).collect();
    assert!(
        open.len() >= 6 && near.len() >= 6,
        "states seen: {visited:?}"
    );
    let forward = open.iter().filter(|&&s| twin.greedy(s) == 0).count();
    let turn = near.iter().filter(|&&s| twin.greedy(s) != 0).count();
    assert!(
        forward * 4 >= open.len() * 3 && turn * 4 >= near.len() * 3,
        "forward in {forward} of {} open states, a turn in {turn} of {} near ones: {q:?}",
        open.len(),
        near.len()
    );

    // The per-minute sums: what the host counted.
    let Body::RewardStats {
        first_minute,
        total_minutes,
        sums,
    } = dev.request(7, Body::RewardStatsRead { first_minute: 0 })
    else {
        panic!("no RewardStats");
    };
    let host: Vec<i16> = rewards
        .chunks(STEPS_PER_MINUTE)
        .take(3)
        .map(|m| m.iter().map(|&r| i16::from(r)).sum())
        .collect();
    assert_eq!((first_minute, total_minutes), (0, 3));
    assert_eq!(sums.as_slice(), host.as_slice());
    assert!(
        sums[2] > sums[0],
        "exploiting earns more than the first minute of learning: {sums:?}"
    );

    // The policy through EEPROM: magic 0xF5, the parameters, the table at 0x0C (fq_learn.h).
    assert_eq!(dev.request(8, Body::PolicySave), Body::Ack);
    let ee = dev.eeprom();
    assert_eq!(ee[0], 0xF5);
    assert_eq!(&ee[1..5], &[0, 240, BETA_PCT, TAU_PCT]);
    assert_eq!(&ee[0x0C..0xC0], table.as_slice());
    dev.power_cycle();
    dev.keep_marks = true;
    dev.marks.clear();
    // After the power cycle the table is q_init's again, until PolicyLoad.
    assert!(read_table(&mut dev, 9).iter().all(|&b| b == 0));
    assert_eq!(dev.request(10, Body::PolicyLoad), Body::Ack);
    assert_eq!(read_table(&mut dev, 11), table);
    // Learning resumed (from the loaded table): the cycles of a learning step.
    let step_cycles = dev.step_cycles(30);
    assert!(
        !dev.hw_stack_overflowed(),
        "the hardware stack overflowed (peak {})",
        dev.max_hw_stack
    );
    let mut sorted = step_cycles.clone();
    sorted.sort_unstable();
    println!(
        "float-q on the PIC16F877: {} learning and {} exploiting cycles as the twin chose, the table \
         bit for bit; one learning cycle (cq_step) {} / {} / {} cycles (min / median / max of 30), {:.1} % of the \
         200 ms cycle at most; hardware stack peak {} of 8; minute sums {sums:?}",
        2 * STEPS_PER_MINUTE + 1,
        STEPS_PER_MINUTE,
        sorted[0],
        sorted[sorted.len() / 2],
        sorted[sorted.len() - 1],
        100.0 * sorted[sorted.len() - 1] as f64 / 200_000.0,
        dev.max_hw_stack
    );
    assert!(dev.max_hw_stack <= 8);
    assert!(sorted[sorted.len() - 1] < 100_000, "{sorted:?}");
}

/// Requests sent at every phase of the learning cycle: each is answered, none lost to the receive
/// ring (24 bytes) while a learning step runs, and a step due while a frame comes in waits for it
/// (the cycle count keeps its pace).
#[test]
fn requests_during_learning_steps_are_all_answered() {
    let (mut dev, _) = Dev::booted_pic("float-q");
    dev.keep_marks = true;
    dev.set_sensors([CLEAR, NEAR, CLEAR, CLEAR]);
    assert_eq!(
        dev.request(1, Body::LearnStart { params: params() }),
        Body::Ack
    );
    let mut rng = Rng::new(0xBEE);
    let start = dev.cycles();
    for i in 0..60u8 {
        // Somewhere in the next 200 ms cycle.
        dev.run(rng.below(200_000));
        let seq = i.wrapping_add(2);
        if i % 3 == 0 {
            // The largest request, restarting the run.
            let mut p = params();
            p.seed = u32::from(i) * 0x0101_0101 + 0x8000_0000;
            p.period_ms = 200;
            assert_eq!(dev.request(seq, Body::LearnStart { params: p }), Body::Ack);
        } else {
            match dev.request(
                seq,
                Body::QTableRead {
                    offset: 148,
                    len: CHUNK,
                },
            ) {
                Body::QTableChunk {
                    offset: 148,
                    total: 180,
                    values,
                } => {
                    assert_eq!(values.len(), 32);
                }
                other => panic!("{other:?}"),
            }
        }
    }
    assert_eq!(dev.c_global("hal_rx_lost"), 0, "bytes lost to the ring");
    let cycles = dev.cycles() - start;
    let steps = dev.marks.len() as u64;
    assert!(
        steps + 25 >= cycles / 200_000 && steps > 0,
        "{steps} learning cycles in {cycles} cycles"
    );
    assert!(!dev.hw_stack_overflowed());
}

/// firmware/float-q/test/learn-start.frame, the scripted host of `tether budget --run` in
/// firmware/float-q/README.md, is this test's LearnStart (seq 1) as the host encodes it.
#[test]
fn the_budget_runs_learn_start_frame_is_this_tests() {
    let file = std::fs::read(repo_root().join("firmware/float-q/test/learn-start.frame"))
        .expect("the frame file");
    let mut wire = [0u8; MAX_FRAME];
    let n = encode(
        &Envelope {
            seq: 1,
            body: Body::LearnStart { params: params() },
        },
        &mut wire,
    )
    .expect("encodes");
    assert_eq!(file, &wire[..n]);
}

/// A frame that stops half way (noise, or a host cut off) holds the learning steps back for 2 to 3
/// timer ticks at most, then is forgotten: the steps go on and the next request is answered.
#[test]
fn a_frame_that_stops_half_way_does_not_stop_the_learning() {
    let (mut dev, _) = Dev::booted_pic("float-q");
    dev.keep_marks = true;
    dev.set_sensors([CLEAR, CLEAR, CLEAR, CLEAR]);
    assert_eq!(dev.request(1, Body::LearnStart { params: params() }), Body::Ack);
    // Five bytes of a frame, no delimiter, then silence for two seconds.
    dev.send_raw(&[0x05, 0x11, 0x22, 0x33, 0x44]);
    let before = dev.marks.len();
    dev.run(2 * Mcu::Pic.cycle_hz());
    let steps = dev.marks.len() - before;
    assert!((9..=11).contains(&steps), "{steps} learning cycles in 2 s");
    assert!(matches!(
        dev.request(2, Body::Ping { host_time_us: 9 }),
        Body::Pong { host_time_us: 9, .. }
    ));
    assert_eq!(dev.c_global("hal_rx_lost"), 0);
}

/// A request whose first byte is read just as a learning step ends is answered: the step gate times a
/// stalled frame from the step's end (`CQ_STEP_DONE`), not from its last look before the step, 28 ms
/// (nearly 3 ticks) earlier, which forgot that byte and answered the rest as a bad frame (found by the
/// robustness harness, `tests/tests/robust_images.rs`).
#[test]
fn a_request_read_as_a_step_ends_is_answered() {
    let (mut dev, _) = Dev::booted_pic("float-q");
    dev.set_sensors([CLEAR, CLEAR, CLEAR, CLEAR]);
    assert_eq!(
        dev.request(1, Body::LearnStart { params: params() }),
        Body::Ack
    );
    let byte = Mcu::Pic.byte_cycles();
    // Its first byte complete from 1,000 cycles before the next step's end (the next step starts
    // 200 ms after this one, and takes 27,537 to 28,095 cycles) to 500 after, 25 cycles apart.
    for i in 0..60u64 {
        let step = dev.step_cycles(1)[0];
        let lead = 200_000 - step + 27_800 + i * 25 - 1_000 - byte;
        dev.run(lead);
        let seq = 2 + i as u8;
        assert!(
            matches!(
                dev.request(seq, Body::Ping { host_time_us: seq.into() }),
                Body::Pong { host_time_us, .. } if host_time_us == u32::from(seq)
            ),
            "the Ping sent {lead} cycles after a step's end"
        );
    }
    assert_eq!(dev.c_global("hal_rx_lost"), 0);
}
