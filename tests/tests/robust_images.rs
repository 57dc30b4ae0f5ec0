//! Every committed firmware image through the robustness harness (tests/tests/robust/mod.rs): a long
//! seeded hostile stream in its own wire, no reset, no hang, no stack overflow, no store outside its
//! data, every valid request answered correctly, its error counts as injected.
//!
//! CI: `cargo test -p tether-tests --test robust_images` (100,000 units per image). A long run:
//! `TETHER_ROBUST_FRAMES=1000000 cargo test -p tether-tests --release --test robust_images -- --nocapture`
//! (figures in docs/BUDGET.md, "Robustness"). One image: name its test (`-- compact_q_pic`).
//!
//! Adding an image is one line: its test name, its file under firmware/images/, and its wire.

mod robust;

use robust::{Wire, compact_q, io_server, quiet};

robust_images! {
    io_server_alice: "atmega328p/io-server-alice.elf", Wire::IoServer(io_server::ALICE);
    io_server_qbert: "atmega328p/io-server-qbert.elf", Wire::IoServer(io_server::QBERT);
    io_server_qbot: "atmega328p/io-server-qbot.elf", Wire::IoServer(io_server::QBOT);
    io_server_qbot9: "atmega328p/io-server-qbot9.elf", Wire::IoServer(io_server::QBOT9);
    io_server_epuck: "atmega328p/io-server-epuck.elf", Wire::IoServer(io_server::EPUCK);
    io_server_firmata: "atmega328p/io-server-firmata.elf", Wire::Firmata;
    crawler_q: "atmega328p/crawler-q.elf", Wire::CrawlerQ;
    compact_q_avr: "atmega328p/compact-q.elf", Wire::CompactQ(compact_q::AVR);
    compact_q_pic: "pic16f877/compact-q.hex", Wire::CompactQ(compact_q::PIC);
    float_q_pic: "pic16f877/float-q.hex", Wire::CompactQ(compact_q::FLOAT_Q_PIC);
    io_server_alice_pic: "pic16f877/io-server-alice.hex", Wire::IoServer(io_server::ALICE_PIC);
    float_q_ops_pic: "pic16f877/float-q-ops.hex", Wire::Quiet(quiet::FLOAT_Q_OPS);
    float_q_bench_pic: "pic16f877/float-q-bench.hex", Wire::Quiet(quiet::FLOAT_Q_BENCH);
}
