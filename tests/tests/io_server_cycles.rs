//! Cycles io-server spends per request type, measured in the emulator on the committed alice image
//! (the figures of docs/BENCHMARKS.md, "io-server on the ATmega328P"):
//!
//! * `handle`: from entering `io_handle_frame` (the decoder has just reported a good frame) to
//!   entering `io_send` (the reply is ready to encode): decode, the work itself, filling the reply;
//! * `encode+send`: from `io_send` to the reply's last byte on the wire (encoding, then the UART);
//! * `turnaround`: from the end of the request's last byte to the start of the reply's first byte.
//!
//! `cargo test -p tether-tests --test io_server_cycles -- --nocapture` prints the table.

mod io_dev;

use io_dev::{BYTE_CYCLES, Dev};
use tether_emulator::avr::RunStop;
use tether_protocol::{Body, Envelope, HostDecoder, MAX_FRAME, PinMode, ServoValue, encode};

fn measure(dev: &mut Dev, seq: u8, body: Body) -> (u64, u64, u64, usize, usize) {
    let handle = dev.function("io_handle_frame");
    let send = dev.function("io_send");
    dev.run(16_000 * 30); // settle: pending output out, the core asleep
    let mut wire = [0u8; MAX_FRAME];
    let n = encode(&Envelope { seq, body: body.clone() }, &mut wire).expect("encodes");
    let t0 = dev.board.cycles();
    dev.send_raw(&wire[..n]);
    let limit = t0 + 16_000_000;
    assert_eq!(dev.board.run_until_pc(handle, limit).expect("runs"), RunStop::PcReached, "{body:?}");
    let c0 = dev.board.cycles();
    assert_eq!(dev.board.run_until_pc(send, limit).expect("runs"), RunStop::PcReached, "{body:?}");
    let c1 = dev.board.cycles();
    dev.collect();
    // The reply, through a host decoder of its own: the first and last bytes' cycles.
    let mut dec = HostDecoder::new();
    let mut first = None;
    let mut len = 0;
    loop {
        assert!(dev.board.cycles() < limit, "no reply to {body:?}");
        dev.board.run_for(BYTE_CYCLES).expect("runs");
        let out: Vec<(u64, u8)> = dev.board.uart_output().collect();
        for (cycle, byte) in out {
            first.get_or_insert(cycle);
            len += 1;
            if let Some(reply) = dec.push_envelope(byte) {
                assert_eq!(reply.expect("decodable reply").seq, seq);
                let request_end = t0 + n as u64 * BYTE_CYCLES;
                let reply_start = first.unwrap_or(cycle) - BYTE_CYCLES;
                return (c1 - c0, cycle - c1, reply_start.saturating_sub(request_end), n, len);
            }
        }
    }
}

#[test]
fn cycles_per_request_type() {
    let (mut dev, _) = Dev::booted("alice");
    assert_eq!(dev.request(1, Body::ServoConfig { pin: 9, min_pulse_us: 1_000, max_pulse_us: 2_000 }), Body::Ack);
    let requests = [
        ("IdentityRequest", Body::IdentityRequest),
        ("Ping", Body::Ping { host_time_us: 123_456_789 }),
        ("SetPinMode", Body::SetPinMode { pin: 12, mode: PinMode::Output }),
        ("DigitalWrite", Body::DigitalWrite { pin: 12, high: true }),
        ("DigitalRead", Body::DigitalRead { pin: 11 }),
        ("AnalogRead", Body::AnalogRead { channel: 2 }),
        ("AnalogWrite", Body::AnalogWrite { pin: 5, value: 100 }),
        ("SamplingInterval", Body::SamplingInterval { interval_ms: 100 }),
        ("ServoConfig", Body::ServoConfig { pin: 10, min_pulse_us: 1_000, max_pulse_us: 2_000 }),
        ("ServoWrite", Body::ServoWrite { pin: 9, value: ServoValue::Angle(90) }),
        ("CapabilityQuery", Body::CapabilityQuery),
        ("Observe", Body::Observe),
        ("Act", Body::Act { action: 0 }),
        ("RewardStatsRead", Body::RewardStatsRead { first_minute: 0 }),
        ("Act (out of range)", Body::Act { action: 9 }),
    ];
    println!("| request | bytes in | bytes out | handle (cycles) | encode + send (cycles) | turnaround (cycles) |");
    println!("|---|---:|---:|---:|---:|---:|");
    for (i, (name, body)) in requests.into_iter().enumerate() {
        let (handle, send, turnaround, n_in, n_out) = measure(&mut dev, 10 + i as u8, body);
        println!("| {name} | {n_in} | {n_out} | {handle} | {send} | {turnaround} |");
        // A request is handled in well under the 20 ms servo frame, the ADC's 104 us a conversion
        // included; the UART (1,360 cycles a byte) is most of the rest.
        assert!(handle < 20_000, "{name}: {handle} cycles");
        assert!(send >= (n_out as u64 - 1) * BYTE_CYCLES, "{name}: the reply cannot leave faster than the wire");
    }
}
