//! The committed compact-q images (firmware/compact-q) in the emulator: Identity and Ping, learning
//! when started, exploiting when stopped, the policy's save / load round trip through EEPROM, the
//! per-minute reward sums, and the PIC's 8-level hardware stack never overflowing.

mod cq_dev;

use cq_dev::{Dev, HIT_THRESHOLD, Mcu, OBSTACLE_THRESHOLD, paper_params};
use tether_protocol::{Body, ErrorCode, Mcu as WireMcu};

const CLEAR: u8 = 20;
const NEAR: u8 = OBSTACLE_THRESHOLD + 10;
const HIT: u8 = HIT_THRESHOLD + 10;

fn identity_and_ping(mcu: Mcu) {
    let (mut dev, boot) = Dev::booted(mcu);
    assert_eq!(boot.seq, 0);
    let Body::Identity {
        firmware,
        mcu: wire_mcu,
        max_frame,
        capabilities,
        ..
    } = boot.body.clone()
    else {
        panic!("boot frame: {boot:?}");
    };
    assert_eq!(firmware.as_str(), "compact-q");
    assert_eq!(
        wire_mcu,
        if mcu == Mcu::Pic {
            WireMcu::Pic16f877
        } else {
            WireMcu::Atmega328p
        }
    );
    assert_eq!(max_frame, 26);
    assert_eq!(capabilities, 0x38);
    assert_eq!(dev.request(5, Body::IdentityRequest), boot.body);
    let Body::Pong {
        host_time_us,
        device_time_us,
    } = dev.request(
        6,
        Body::Ping {
            host_time_us: 0xDEAD_BEEF,
        },
    )
    else {
        panic!("no Pong");
    };
    assert_eq!(host_time_us, 0xDEAD_BEEF);
    let now_us = dev.cycles() * 1_000_000 / mcu.cycle_hz();
    assert!(
        device_time_us as u64 <= now_us && device_time_us as u64 + 20_000 > now_us,
        "{device_time_us} vs {now_us}"
    );
    assert!(!dev.hw_stack_overflowed());
}

#[test]
fn pic_identity_and_ping() {
    identity_and_ping(Mcu::Pic);
}

#[test]
fn avr_identity_and_ping() {
    identity_and_ping(Mcu::Avr);
}

/// A corridor for the tests: the wall ahead is `distance` steps away; forward brings it one closer,
/// a turn faces open space again. The front sensor reads [`CLEAR`] far away, [`NEAR`] at 2 steps and
/// [`HIT`] at 1 or less; the side and rear sensors see nothing. The best policy goes forward while
/// the front is clear and turns when it is near: 7 cycles of every 8 forward.
struct Corridor {
    distance: u8,
}

impl Corridor {
    const OPEN: u8 = 9;
    fn levels(&self) -> [u8; 4] {
        let front = match self.distance {
            0..=1 => HIT,
            2 => NEAR,
            _ => CLEAR,
        };
        [front, CLEAR, CLEAR, CLEAR]
    }
    fn act(&mut self, action: u8) {
        self.distance = if action == 0 {
            self.distance.saturating_sub(1)
        } else {
            Self::OPEN
        };
    }
}

/// Runs `steps` learning cycles in the corridor (sensors set after each step-marker edge, so the
/// next cycle reads them) and returns each cycle's reward as the firmware computes it (the host's
/// prediction from the levels and the action before).
fn run_corridor(
    dev: &mut Dev,
    world: &mut Corridor,
    steps: usize,
    prev: &mut Option<u8>,
) -> Vec<i8> {
    let mut rewards = Vec::with_capacity(steps);
    for _ in 0..steps {
        let levels = world.levels();
        dev.set_sensors(levels);
        let want = dev.marks.len() + 1;
        assert!(
            dev.run_to_mark(want, dev.mcu.cycle_hz()),
            "a learning cycle within a second"
        );
        if let Some(a) = *prev {
            rewards.push(tether_bridge_reward(a, levels));
        }
        let action = dev
            .motor_action()
            .expect("the motors show an action after each cycle");
        world.act(action);
        *prev = Some(action);
    }
    rewards
}

/// What a uniformly random policy earns in a minute of the corridor (fixed seed, host only).
fn random_policy_minute(steps: usize) -> i16 {
    let mut world = Corridor {
        distance: Corridor::OPEN,
    };
    let mut x: u64 = 0x9E37_79B9_7F4A_7C15;
    let mut prev = None;
    let mut sum = 0i16;
    for _ in 0..steps {
        let levels = world.levels();
        if let Some(a) = prev {
            sum += i16::from(tether_bridge_reward(a, levels));
        }
        x ^= x << 13;
        x ^= x >> 7;
        x ^= x << 17;
        let a = (x % 3) as u8;
        world.act(a);
        prev = Some(a);
    }
    sum
}

/// The reward rule of firmware/compact-q/README.md.
fn tether_bridge_reward(action: u8, levels: [u8; 4]) -> i8 {
    if levels[..3].iter().any(|&l| l >= HIT_THRESHOLD) {
        -1
    } else if action == 0 {
        1
    } else {
        0
    }
}

fn learn_exploit_and_stats(mcu: Mcu, period_ms: u16) {
    let (mut dev, _) = Dev::booted(mcu);
    dev.keep_marks = true;
    let steps_per_minute = usize::from(60_000 / period_ms);
    let mut params = paper_params(0x5EED_0001);
    params.period_ms = period_ms;
    assert_eq!(dev.request(1, Body::LearnStart { params }), Body::Ack);
    let mut world = Corridor {
        distance: Corridor::OPEN,
    };
    let mut prev = None;
    // Two minutes of learning, then one of exploiting.
    let mut rewards = run_corridor(&mut dev, &mut world, 2 * steps_per_minute, &mut prev);
    assert_eq!(dev.request(2, Body::LearnStop), Body::Ack);
    let table_at_stop = dev.read_table(3);
    rewards.extend(run_corridor(
        &mut dev,
        &mut world,
        steps_per_minute + 1,
        &mut prev,
    ));
    // Exploiting changes nothing in the table.
    assert_eq!(dev.read_table(4), table_at_stop);
    // The straight move won in the open (state 0); the punishment taught the near wall (state 1) to
    // turn.
    let row = |s: usize| &table_at_stop[s * 3..s * 3 + 3];
    assert!(
        row(0)[0] > row(0)[1] && row(0)[0] > row(0)[2],
        "open corridor: {:?}",
        row(0)
    );
    assert!(
        row(1)[0] < row(1)[1].max(row(1)[2]),
        "wall near: {:?}",
        row(1)
    );

    // Per-minute sums: exactly what the host counted, minute by minute.
    let Body::RewardStats {
        first_minute,
        total_minutes,
        sums,
    } = dev.request(5, Body::RewardStatsRead { first_minute: 0 })
    else {
        panic!("no RewardStats");
    };
    assert_eq!((first_minute, total_minutes), (0, 3));
    let host: Vec<i16> = rewards
        .chunks(steps_per_minute)
        .take(3)
        .map(|m| m.iter().map(|&r| i16::from(r)).sum())
        .collect();
    assert_eq!(sums.as_slice(), host.as_slice());
    // Exploiting the learned policy earns close to the corridor's best (7 of every 8 cycles forward:
    // 262 a minute at 200 ms) and far more than a random policy does.
    let best = (steps_per_minute * 7 / 8) as i16;
    let random = random_policy_minute(steps_per_minute);
    assert!(
        sums[2] >= best - best / 10 && sums[2] > random + best / 3,
        "minutes {sums:?}, best {best}, random {random}"
    );
    // The sums are in EEPROM (0x40 on, i16 little-endian) and survive a power cycle.
    let ee = dev.eeprom();
    assert_eq!(ee[0x3F], 3);
    for (i, s) in host.iter().enumerate() {
        assert_eq!(i16::from_le_bytes([ee[0x40 + 2 * i], ee[0x41 + 2 * i]]), *s);
    }
    dev.power_cycle();
    let Body::RewardStats {
        total_minutes,
        sums: after,
        ..
    } = dev.request(6, Body::RewardStatsRead { first_minute: 1 })
    else {
        panic!("no RewardStats after the power cycle");
    };
    assert_eq!((total_minutes, after.as_slice()), (3, &host[1..]));
    assert!(
        !dev.hw_stack_overflowed(),
        "the PIC's hardware stack overflowed"
    );
}

#[test]
fn pic_learns_exploits_and_keeps_minute_sums() {
    learn_exploit_and_stats(Mcu::Pic, 200);
}

#[test]
fn avr_learns_exploits_and_keeps_minute_sums() {
    // 16 MHz: three emulated minutes at 200 ms would be 2.9 G cycles; 50 ms cycles make a minute
    // 1,200 cycles of the same algorithm.
    learn_exploit_and_stats(Mcu::Avr, 50);
}

fn save_load_round_trip(mcu: Mcu) {
    let (mut dev, _) = Dev::booted(mcu);
    dev.keep_marks = true;
    // Nothing saved yet.
    assert_eq!(
        dev.request(1, Body::PolicyLoad),
        Body::Error {
            code: ErrorCode::OutOfRange
        }
    );
    let mut params = paper_params(77);
    params.period_ms = 50;
    assert_eq!(dev.request(2, Body::LearnStart { params }), Body::Ack);
    let mut world = Corridor {
        distance: Corridor::OPEN,
    };
    let mut prev = None;
    run_corridor(&mut dev, &mut world, 300, &mut prev);
    assert_eq!(dev.request(3, Body::LearnStop), Body::Ack);
    let learned = dev.read_table(4);
    assert!(learned.iter().any(|&q| q > 0));
    assert_eq!(dev.request(5, Body::PolicySave), Body::Ack);
    let ee = dev.eeprom();
    assert_eq!(ee[0], 0xC5, "policy magic");
    assert_eq!(&ee[0x0C..0x0C + 45], &learned[..]);
    assert_eq!(u16::from_le_bytes([ee[8], ee[9]]), 50);
    // A fresh start wipes the table; PolicyLoad brings the saved one back.
    assert_eq!(dev.request(6, Body::LearnStart { params }), Body::Ack);
    assert_eq!(dev.read_table(7), vec![0; 45]);
    assert_eq!(dev.request(8, Body::LearnStop), Body::Ack);
    assert_eq!(dev.request(9, Body::PolicyLoad), Body::Ack);
    assert_eq!(dev.request(10, Body::LearnStop), Body::Ack);
    assert_eq!(dev.read_table(11), learned);
    // And after a power cycle.
    dev.power_cycle();
    assert_eq!(dev.read_table(12), vec![0; 45]);
    assert_eq!(dev.request(13, Body::PolicyLoad), Body::Ack);
    assert_eq!(dev.request(14, Body::LearnStop), Body::Ack);
    assert_eq!(dev.read_table(15), learned);
    assert!(!dev.hw_stack_overflowed());
}

#[test]
fn pic_policy_save_load_round_trip() {
    save_load_round_trip(Mcu::Pic);
}

#[test]
fn avr_policy_save_load_round_trip() {
    save_load_round_trip(Mcu::Avr);
}

#[test]
fn out_of_range_requests_are_refused() {
    let (mut dev, _) = Dev::booted(Mcu::Pic);
    let bad = |f: fn(&mut tether_protocol::LearnParams)| {
        let mut p = paper_params(1);
        f(&mut p);
        Body::LearnStart { params: p }
    };
    for (i, body) in [
        bad(|p| p.states = 16),
        bad(|p| p.actions = 4),
        bad(|p| p.q_init = 241),
        bad(|p| p.period_ms = 19),
        bad(|p| p.period_ms = 60_001),
        Body::QTableRead { offset: 46, len: 1 },
        Body::QTableRead { offset: 0, len: 33 },
    ]
    .into_iter()
    .enumerate()
    {
        assert_eq!(
            dev.request(i as u8, body),
            Body::Error {
                code: ErrorCode::OutOfRange
            }
        );
    }
    // Not a compact-q request.
    assert_eq!(
        dev.request(20, Body::Observe),
        Body::Error {
            code: ErrorCode::UnknownMessage
        }
    );
    // The end of the table: fewer cells than asked.
    let Body::QTableChunk {
        offset: 40,
        total: 45,
        values,
    } = dev.request(
        21,
        Body::QTableRead {
            offset: 40,
            len: 32,
        },
    )
    else {
        panic!("no chunk at 40");
    };
    assert_eq!(values.as_slice(), &[0; 5]);
    let Body::RewardStats {
        first_minute: 9,
        total_minutes: 0,
        sums,
    } = dev.request(22, Body::RewardStatsRead { first_minute: 9 })
    else {
        panic!("no RewardStats from minute 9");
    };
    assert!(sums.is_empty());
}

fn step_budget(mcu: Mcu) {
    let (mut dev, _) = Dev::booted(mcu);
    dev.set_sensors([NEAR, CLEAR, HIT, NEAR]);
    assert_eq!(
        dev.request(
            1,
            Body::LearnStart {
                params: paper_params(5)
            }
        ),
        Body::Ack
    );
    let mut cycles = dev.step_cycles(40);
    cycles.sort_unstable();
    let period = mcu.cycle_hz() / 5; // 200 ms
    let (min, median, max) = (
        cycles[0],
        cycles[cycles.len() / 2],
        cycles[cycles.len() - 1],
    );
    eprintln!(
        "{mcu:?}: cq_step {min} / {median} / {max} cycles (min / median / max), {:.2} % of the 200 ms cycle at most",
        max as f64 * 100.0 / period as f64
    );
    // The budget CI holds every image to: a step within half its period (and far within, here).
    assert!(
        max * 20 < period,
        "a learning cycle's work takes {max} of {period} cycles"
    );
    assert!(!dev.hw_stack_overflowed());
}

#[test]
fn pic_step_fits_the_cycle() {
    step_budget(Mcu::Pic);
}

#[test]
fn avr_step_fits_the_cycle() {
    step_budget(Mcu::Avr);
}

/// The receive path per byte: `cq_rx_byte` (COBS, CRC, store) on the bytes of LearnStart frames.
/// On the PIC at 19200 baud a byte arrives every 520 instruction cycles; the receive interrupt takes
/// it off the USART into the ring, so the decoder need only keep up on average, but it does so
/// with room to spare byte by byte.
fn rx_byte_budget(mcu: Mcu) {
    let (mut dev, _) = Dev::booted(mcu);
    let mut cycles = Vec::new();
    for seed in 0..4u32 {
        // A frame of 19 to 23 bytes with the learner idle: every byte goes through cq_rx_byte.
        dev.send(&tether_protocol::Envelope {
            seq: 1,
            body: Body::LearnStart {
                params: paper_params(seed.wrapping_mul(0x9E37_79B9)),
            },
        });
        cycles.extend(dev.function_cycles("cq_rx_byte", 15));
        assert!(dev.wait_frame(mcu.cycle_hz()).is_some(), "an Ack");
        assert_eq!(dev.request(2, Body::LearnStop), Body::Ack);
    }
    cycles.sort_unstable();
    let (median, max) = (cycles[cycles.len() / 2], cycles[cycles.len() - 1]);
    eprintln!(
        "{mcu:?}: cq_rx_byte {} / {median} / {max} cycles (min / median / max of {})",
        cycles[0],
        cycles.len()
    );
    assert!(
        max * 2 < mcu.byte_cycles(),
        "a received byte costs {max} of the {} cycles a byte takes",
        mcu.byte_cycles()
    );
}

#[test]
fn pic_receive_path_keeps_up_with_19200_baud() {
    rx_byte_budget(Mcu::Pic);
}

#[test]
fn avr_receive_path_keeps_up_with_115200_baud() {
    rx_byte_budget(Mcu::Avr);
}
