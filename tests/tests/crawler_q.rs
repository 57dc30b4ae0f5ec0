//! The committed crawler-q image (firmware/images/atmega328p/crawler-q.elf) in the emulated ATmega328P,
//! wired through a `Rig` to the Qbert crawler world: it learns for 400 actions with its red LED on,
//! streams its Q-table over the 9600-baud UART as QTableChunk frames, then turns green and crawls
//! forward with the cycle it learned.

use tether_bridge::learn::crawler::DeviceTableAssembler;
use tether_emulator::avr::Atmega328p;
use tether_emulator::board::Board;
use tether_emulator::image::{Image, MemoryLimits};
use tether_emulator::world::Rig;
use tether_emulator::world::crawler::task::{LEARNING_ACTIONS, policy_cycle};
use tether_emulator::world::crawler::{Conditions, CrawlerWorld, Surface};
use tether_protocol::{Body, Envelope, ErrorCode, HostDecoder, MAX_FRAME, PinMode, encode};
use tether_tests::repo_root;

const HZ: u64 = 16_000_000;
/// Cycles run between two looks at the UART and the LEDs: 50 ms.
const CHUNK: u64 = HZ / 20;
/// The firmware's action period, ms.
const PERIOD_MS: u64 = 723;

struct Dev {
    rig: Rig,
    decoder: HostDecoder,
    frames: Vec<(u64, Envelope)>,
    undecodable: usize,
}

impl Dev {
    fn new(c: Conditions, seed: u64, adc0_volts: f64) -> Self {
        let path = repo_root().join("firmware/images/atmega328p/crawler-q.elf");
        let image = Image::load(&path, MemoryLimits::ATMEGA328P)
            .unwrap_or_else(|e| panic!("{}: {e} (build it: make -C firmware/crawler-q images)", path.display()));
        let mut board = Atmega328p::new();
        board.load_flash(&image.flash).unwrap();
        Board::set_adc_voltage(&mut board, 0, adc0_volts).unwrap();
        let world = CrawlerWorld::new(c, seed).unwrap();
        let rig = Rig::wired(Box::new(board), Box::new(world)).unwrap();
        Self { rig, decoder: HostDecoder::new(), frames: Vec::new(), undecodable: 0 }
    }

    fn world(&self) -> &CrawlerWorld {
        self.rig.world().unwrap().as_any().downcast_ref::<CrawlerWorld>().unwrap()
    }

    fn run_until(&mut self, cycle: u64) {
        let mut out = Vec::new();
        let mut edges = Vec::new();
        while self.rig.cycles() < cycle {
            let to = (self.rig.cycles() + CHUNK).min(cycle);
            self.rig.run_until(to).unwrap();
            self.rig.drain_uart_output(&mut out);
            self.rig.drain_pin_edges(&mut edges);
            edges.clear();
            for (c, b) in out.drain(..) {
                match self.decoder.push_envelope(b) {
                    Some(Ok(env)) => self.frames.push((c, env)),
                    Some(Err(_)) => self.undecodable += 1,
                    None => {}
                }
            }
        }
    }

    fn send(&mut self, env: &Envelope) {
        let mut wire = [0u8; MAX_FRAME];
        let n = encode(env, &mut wire).unwrap();
        self.rig.push_uart_input(&wire[..n]);
    }

    /// Every complete table streamed so far, in order, put together as the bridge does.
    fn tables(&self) -> Vec<[i32; 16]> {
        let mut asm = DeviceTableAssembler::default();
        let mut tables = Vec::new();
        for (_, env) in &self.frames {
            if let Body::QTableChunk { offset, total, values } = &env.body
                && let Some(t) = asm.push(*offset, *total, values).expect("crawler-q's chunks fit its table")
            {
                tables.push(std::array::from_fn(|i| t.values[i] as i32));
            }
        }
        tables
    }
}

impl Dev {
    /// Runs until the green LED comes on (at most `limit_s` emulated seconds); the second it did.
    fn learn(&mut self, limit_s: u64) -> u64 {
        for s in 1..=limit_s {
            self.run_until(s * HZ);
            if self.world().leds() == (false, true) {
                return s;
            }
        }
        panic!("still learning after {limit_s} s");
    }
}

/// The last second learning may take: 400 actions, the tables on the wire, and some slack.
const LEARNING_LIMIT_S: u64 = 320;

fn greedy(table: &[i32; 16]) -> [usize; 4] {
    std::array::from_fn(|s| {
        let row = &table[4 * s..4 * s + 4];
        (0..4).fold(0, |best, a| if row[a] > row[best] { a } else { best })
    })
}

#[test]
fn crawler_q_learns_a_forward_cycle_on_linoleum_and_streams_its_table() {
    let mut dev = Dev::new(Conditions::flat(Surface::Linoleum), 1, 0.0);
    dev.run_until(HZ);
    let (_, first) = &dev.frames[0];
    match &first.body {
        Body::Identity { firmware, .. } => assert_eq!(firmware.as_str(), "crawler-q"),
        other => panic!("first frame {other:?}"),
    }
    assert_eq!(dev.tables(), vec![[0; 16]], "the empty table comes right after Identity");
    assert_eq!(dev.world().leds(), (true, false), "red while learning");
    assert!((dev.rig.uart_baud() - 9615.0).abs() < 1.0, "9600 baud: {}", dev.rig.uart_baud());

    // Ask for part of the table mid-run; a read past its end is refused.
    dev.run_until(20 * HZ);
    dev.send(&Envelope { seq: 250, body: Body::QTableRead { offset: 8, len: 8 } });
    dev.send(&Envelope { seq: 251, body: Body::QTableRead { offset: 60, len: 8 } });
    dev.run_until(21 * HZ);
    let replies: Vec<&Body> = dev.frames.iter().filter(|(_, e)| e.seq >= 250).map(|(_, e)| &e.body).collect();
    assert!(
        matches!(replies[0], Body::QTableChunk { offset: 8, total: 64, values } if values.len() == 8),
        "{replies:?}"
    );
    assert!(matches!(replies[1], Body::Error { .. }), "{replies:?}");

    // 400 actions of 723 ms, plus the table's 83 ms on the wire every 4 actions.
    let expected_s = (LEARNING_ACTIONS as u64 * PERIOD_MS + LEARNING_ACTIONS as u64 / 4 * 83) / 1000;
    let mut learning_s = 0;
    for s in 21..expected_s + 10 {
        dev.run_until(s * HZ);
        if dev.world().leds() == (false, true) {
            learning_s = s;
            break;
        }
        assert_eq!(dev.world().leds(), (true, false), "red until done, at {s} s");
    }
    assert!(learning_s + 3 >= expected_s, "green after {learning_s} s, expected about {expected_s} s");
    let tables = dev.tables();
    // The empty table, one every 4 actions, and the final one.
    assert_eq!(tables.len(), 1 + LEARNING_ACTIONS / 4 + 1, "tables streamed");
    let last = *tables.last().unwrap();
    let policy = greedy(&last);
    println!("crawler-q on linoleum: table {last:?}, policy {policy:?}");
    assert_eq!((policy[0], policy[2]), (2, 3), "the paper's paddle of the right arm: {policy:?}");
    for start in 0..4 {
        let mut cycle = policy_cycle(&policy, start);
        cycle.sort_unstable();
        assert_eq!(cycle, vec![0, 2], "{policy:?} from {start} settles in {cycle:?}, not the paper's cycle");
    }
    assert!(last[2] > 0 && last[2 * 4 + 3] > 0, "the cycle's values are positive: {last:?}");
    assert_eq!(dev.undecodable, 0);

    // Exploiting: forward, about as fast as the world says the cycle goes.
    let d0 = dev.world().body().distance_m();
    dev.run_until((learning_s + 20) * HZ);
    let moved = dev.world().body().distance_m() - d0;
    assert!(moved > 0.2, "20 s of the learned cycle moved {moved} m");
    assert!(dev.world().bad_pulses() == 0 && dev.world().max_encoder_lag() < 20);
}

/// The learned table's greedy values summed over the states (the paper's Figure 7 row).
fn greedy_sum(table: &[i32; 16]) -> i64 {
    let policy = greedy(table);
    (0..4).map(|s| i64::from(table[4 * s + policy[s]])).sum()
}

#[test]
fn crawler_q_values_are_lower_uphill_and_with_a_heavy_sled() {
    let mut sums = Vec::new();
    for (name, c) in [
        ("decline", Conditions::hill(-6.0)),
        ("flat", Conditions::hill(0.0)),
        ("incline", Conditions::hill(6.0)),
        ("sled 20 g", Conditions::sled(20.0)),
        ("sled 200 g", Conditions::sled(200.0)),
    ] {
        let mut dev = Dev::new(c, 2, 0.0);
        dev.learn(LEARNING_LIMIT_S);
        let last = *dev.tables().last().unwrap();
        let policy = greedy(&last);
        println!("crawler-q, {name}: policy {policy:?}, greedy Q sum {}, table {last:?}", greedy_sum(&last));
        assert_eq!((policy[0], policy[2]), (2, 3), "{name}: {policy:?}");
        sums.push(greedy_sum(&last));
    }
    assert!(sums[0] > sums[1] && sums[1] > sums[2], "decline, flat, incline: {sums:?}");
    assert!(sums[3] > 2 * sums[4], "sleds of 20 and 200 g: {sums:?}");
}

#[test]
fn garbage_on_the_line_while_learning_is_answered_and_learning_goes_on() {
    // A different ADC0 voltage is a different seed: another run of random actions.
    let mut dev = Dev::new(Conditions::flat(Surface::Carpet), 3, 2.5);
    let mut dice = tether_emulator::rng::Rng::new(77);
    let mut asked = 0;
    for second in 2..60u64 {
        dev.run_until(second * HZ);
        let mut noise: Vec<u8> = (0..20).map(|_| dice.below(256) as u8).collect();
        noise.push(0);
        dev.rig.push_uart_input(&noise);
        let mut wire = [0u8; MAX_FRAME];
        let n = encode(&Envelope { seq: 200, body: Body::QTableRead { offset: 32, len: 32 } }, &mut wire).unwrap();
        // A frame with one byte flipped, then the good one.
        let mut bad = wire[..n].to_vec();
        bad[1] ^= 0x40;
        dev.rig.push_uart_input(&bad);
        dev.rig.push_uart_input(&wire[..n]);
        dev.send(&Envelope { seq: 201, body: Body::SetPinMode { pin: 3, mode: PinMode::Output } });
        asked += 1;
    }
    dev.run_until(62 * HZ);
    // The table reports' own seq reaches 200 only after about 100 tables (some 290 s).
    let replies: Vec<Envelope> = dev.frames.iter().map(|(_, e)| e.clone()).collect();
    let chunk_reply = |e: &Envelope| {
        e.seq == 200 && matches!(&e.body, Body::QTableChunk { offset: 32, values, .. } if values.len() == 32)
    };
    let refusal = |e: &Envelope| e.seq == 201 && e.body == Body::Error { code: ErrorCode::UnknownMessage };
    let answered = replies.iter().filter(|e| chunk_reply(e)).count();
    let refused = replies.iter().filter(|e| refusal(e)).count();
    assert_eq!((answered, refused), (asked, asked), "every good request answered");
    assert!(replies.iter().any(|e| matches!(e.body, Body::Error { .. }) && e.seq == 0), "garbage got errors");
    let done = dev.learn(LEARNING_LIMIT_S);
    let last = *dev.tables().last().unwrap();
    let policy = greedy(&last);
    assert_eq!((policy[0], policy[2]), (2, 3), "{policy:?} after {done} s");
    // One Identity: the program never restarted.
    let identities = dev.frames.iter().filter(|(_, e)| matches!(e.body, Body::Identity { .. })).count();
    assert_eq!(identities, 1);
}
