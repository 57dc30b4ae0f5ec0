//! The differential suite: every corpus program runs to `done` in gpsim (Debian's 0.31) and in tether;
//! cycles, W, STATUS, FSR, PCLATH and all 368 bytes of RAM must agree. Known differences where gpsim
//! departs from the datasheet are listed in `pic_corpus/PROVENANCE.md` and handled here by name.
//! Fails (never skips) when gpsim is missing. `PIC_BLESS=1` rewrites the `.expect` files from gpsim
//! (adding tether's cycle count for programs with a known difference). Run with `cargo test -p tether-emulator --test
//! pic_gpsim_diff -- --ignored`.

mod pic_common;
use pic_common::*;

#[test]
#[ignore = "oracle: needs gpsim, run from .ci/run"]
fn corpus_matches_gpsim() {
    let mut failures = Vec::new();
    for name in PROGRAMS {
        let gpsim = run_gpsim(name);
        let (tether, _) = run_tether(name);
        let (gpsim, tether) = if let Some((delta, why)) = known_difference(name) {
            let got = tether.cycles as i64 - gpsim.cycles as i64;
            assert_eq!(got, delta, "{name}: tether {} cycles, gpsim {}; the known difference ({why}) is {delta}", tether.cycles, gpsim.cycles);
            (gpsim.without_cycles(), tether.without_cycles())
        } else {
            (gpsim, tether)
        };
        if gpsim != tether {
            failures.push(format!("{name}:\n--- gpsim\n{}--- tether\n{}", gpsim.to_text(), tether.to_text()));
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

#[test]
#[ignore = "oracle: needs gpsim, run from .ci/run"]
fn committed_expectations_are_gpsims() {
    for name in PROGRAMS {
        let gpsim = run_gpsim(name);
        let path = corpus_dir().join(format!("{name}.expect"));
        let text = std::fs::read_to_string(&path).unwrap_or_default();
        if std::env::var_os("PIC_BLESS").is_some() {
            let mut text = gpsim.to_text();
            if known_difference(name).is_some() {
                text.push_str(&format!("tether_cycles {}\n", run_tether(name).0.cycles));
            }
            std::fs::write(&path, text).expect("write expectation");
            continue;
        }
        assert_eq!(FinalState::from_text(&text), Some(gpsim), "{name}: {} is not what gpsim gives", path.display());
    }
}

#[test]
#[ignore = "oracle: needs gpsim, run from .ci/run"]
fn benchmark_image_agrees_with_gpsim() {
    // docs/BENCHMARKS.md times this image in both; it must be the same work in both.
    let limit = 200_000_000;
    let gpsim = run_gpsim_in(&bench_dir(), "qbench", limit);
    let (tether, _) = run_tether_in(&bench_dir(), "qbench", limit);
    assert_eq!(gpsim.cycles, 104_334_339);
    assert_eq!(tether, gpsim);
}

#[test]
#[ignore = "oracle: needs gpsim, run from .ci/run"]
fn usart_output_matches_gpsim() {
    // gpsim shows no serial line in batch mode; `tools/gpsim-usart` logs the bytes handed to TXREG,
    // which is what goes out on RC6. tether's bytes are the ones whose stop bit has ended by `done`
    // (every corpus program that transmits waits for TRMT first).
    let script = corpus_dir().join("../../../tools/gpsim-usart");
    for name in PROGRAMS {
        let out = std::process::Command::new(&script)
            .arg(corpus_dir().join(format!("{name}.cod")))
            .arg("done")
            .stdin(std::process::Stdio::null())
            .output()
            .expect("tools/gpsim-usart runs (needs gpsim and python3)");
        assert!(out.status.success(), "{name}: {}", String::from_utf8_lossy(&out.stderr));
        let (_, mut board) = run_tether(name);
        let ours: Vec<u8> = board.uart_output().map(|(_, b)| b).collect();
        assert_eq!(ours, out.stdout, "{name}: the bytes sent");
    }
}
