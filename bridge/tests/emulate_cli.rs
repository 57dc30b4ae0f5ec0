//! `tether emulate` as a user runs it: the binary on committed corpus programs, checking stdout (the UART
//! bytes alone), the JSON dump, the EEPROM file, the stop flags and the errors.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};
use tether_emulator::image::{AddressSpace, Image, MemoryLimits};

fn corpus(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../emulator/tests/corpus").join(name)
}

fn tether(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_tether"))
        .arg("emulate")
        .args(args)
        .stdin(std::process::Stdio::null())
        .output()
        .expect("running tether")
}

fn tmp(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("tether-cli-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir.join(name)
}

fn json(path: &Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

/// Where eeprom.c's `ee_init` array lives in EEPROM (the linker chooses).
fn ee_init_offset(elf: &Path) -> usize {
    let image = Image::load(elf, MemoryLimits::ATMEGA328P).unwrap();
    let sym = image.symbol("ee_init").unwrap();
    assert_eq!(sym.space, AddressSpace::Eeprom);
    sym.address as usize
}

/// SHA-256 of 1024 erased (0xFF) bytes: an EEPROM nothing wrote.
const ERASED_EEPROM_SHA256: &str = "5f4ecdb7b71c3e403983fe405cddcdc2f2576b655fdb3e80d94a6f7c32e58bc2";

#[test]
fn runs_an_elf_with_uart_on_stdout_and_writes_the_dump() {
    let dump = tmp("crc.json");
    let elf = corpus("elf/crc-Os.elf");
    let out = tether(&["--mcu", "atmega328p", "--image", elf.to_str().unwrap(), "--json", dump.to_str().unwrap()]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    assert_eq!(out.stdout, std::fs::read(corpus("golden/crc-Os.txt")).unwrap());
    let v = json(&dump);
    assert_eq!(v["stop"], "sleep_cli");
    assert!(v["cycles"].as_u64().unwrap() > 9_000);
    assert_eq!(v["regs"].as_array().unwrap().len(), 32);
    assert_eq!(v["sp"].as_u64().unwrap() & !0x0FFF, 0, "SP inside the data space");
    assert_eq!(v["sram_sha256"].as_str().unwrap().len(), 64);
    assert_eq!(v["eeprom_sha256"], ERASED_EEPROM_SHA256);
    assert!(v.get("sram").is_none(), "memory bytes only with --dump-memory");
}

#[test]
fn hex_image_runs_the_same_as_its_elf() {
    let hex = corpus("elf/crc-Os.hex");
    let out = tether(&["--image", hex.to_str().unwrap()]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    assert_eq!(out.stdout, std::fs::read(corpus("golden/crc-Os.txt")).unwrap());
}

#[test]
fn dump_memory_writes_sram_and_eeprom_bytes() {
    let dump = tmp("eeprom.json");
    let elf = corpus("elf/eeprom-Os.elf");
    let out = tether(&["--image", elf.to_str().unwrap(), "--json", dump.to_str().unwrap(), "--dump-memory"]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let v = json(&dump);
    assert_eq!(v["sram"].as_str().unwrap().len(), 2 * 2048);
    let eeprom = v["eeprom"].as_str().unwrap();
    assert_eq!(eeprom.len(), 2 * 1024);
    // eeprom.c overwrote ee_init[0] with 0xa5; ee_init[1] is still 0x22.
    let at = 2 * ee_init_offset(&elf);
    assert_eq!(&eeprom[at..at + 4], "a522");
}

#[test]
fn eeprom_file_survives_a_power_cycle() {
    let file = tmp("policy.eep");
    let _ = std::fs::remove_file(&file);
    let elf = corpus("elf/eeprom-Os.elf");
    let args = ["--image", elf.to_str().unwrap(), "--eeprom", file.to_str().unwrap()];
    let first = tether(&args);
    assert!(first.status.success(), "{}", String::from_utf8_lossy(&first.stderr));
    assert!(String::from_utf8_lossy(&first.stdout).starts_with("sum=64\n"));
    let saved = std::fs::read(&file).unwrap();
    assert_eq!(saved.len(), 1024);
    assert_eq!(saved[ee_init_offset(&elf)], 0xa5);
    // Second boot: ee_init[0] is now 0xa5 instead of 0x11, so the sum read at start-up changes.
    let second = tether(&args);
    assert!(String::from_utf8_lossy(&second.stdout).starts_with("sum=f8\n"), "{}", String::from_utf8_lossy(&second.stdout));
}

#[test]
fn until_symbol_stops_before_the_function_runs() {
    let dump = tmp("until.json");
    let elf = corpus("elf/crc-Os.elf");
    let out = tether(&["--image", elf.to_str().unwrap(), "--until-symbol", "report", "--json", dump.to_str().unwrap()]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    assert!(out.stdout.is_empty(), "report() prints; nothing before it does");
    let v = json(&dump);
    assert_eq!(v["stop"], "symbol");
    let unknown = tether(&["--image", elf.to_str().unwrap(), "--until-symbol", "no_such_fn"]);
    assert!(!unknown.status.success());
    assert!(String::from_utf8_lossy(&unknown.stderr).contains("no symbol named no_such_fn"));
}

#[test]
fn max_cycles_stops_at_the_first_boundary_past_it() {
    let dump = tmp("max.json");
    let elf = corpus("elf/sleep-Os.elf");
    let out = tether(&["--image", elf.to_str().unwrap(), "--max-cycles", "100000", "--json", dump.to_str().unwrap()]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let v = json(&dump);
    assert_eq!(v["stop"], "max_cycles");
    let cycles = v["cycles"].as_u64().unwrap();
    assert!((100_000..100_010).contains(&cycles), "{cycles}");
}

#[test]
fn errors_are_clear() {
    let elf = corpus("elf/crc-Os.elf");
    let pic = tether(&["--mcu", "pic16f877", "--image", elf.to_str().unwrap()]);
    assert!(!pic.status.success());
    // An AVR ELF is no PIC16F877 HEX file: the check of --mcu against the image says so.
    let err = String::from_utf8_lossy(&pic.stderr);
    assert!(err.contains("--mcu pic16f877 does not fit the image") && err.contains("is an ELF"), "{err}");
    let missing = tether(&["--image", "/nonexistent.elf"]);
    assert!(!missing.status.success());
    assert!(String::from_utf8_lossy(&missing.stderr).contains("/nonexistent.elf"));
    let too_big = tmp("big.eep");
    std::fs::write(&too_big, vec![0u8; 4096]).unwrap();
    let eep = tether(&["--image", elf.to_str().unwrap(), "--eeprom", too_big.to_str().unwrap()]);
    assert!(!eep.status.success());
    assert!(String::from_utf8_lossy(&eep.stderr).contains("EEPROM"));
    let not_avr = tether(&["--image", "/bin/sh"]);
    assert!(!not_avr.status.success());
    assert!(String::from_utf8_lossy(&not_avr.stderr).contains("not AVR"));
}

#[test]
fn an_emulator_error_names_pc_and_opcode() {
    // A program of one SPM (0x95E8), which the emulator does not run: the error must say where and what.
    let hex = tmp("spm.hex");
    std::fs::write(&hex, ":02000000E89581\n:00000001FF\n").unwrap();
    let out = tether(&["--image", hex.to_str().unwrap()]);
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr).to_lowercase();
    assert!(err.contains("95e8"), "{err}");
    assert!(err.contains("0x0000") || err.contains("pc 0") || err.contains("address 0"), "{err}");
}

#[test]
fn stdin_goes_to_the_uart_input() {
    use std::io::Write;
    let elf = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures/echo.elf");
    // The firmware waits for RXC0 in a polling loop, which is skipped to each 1 ms chunk's end, so
    // emulated time runs far ahead of wall time until stdin's thread delivers the bytes: the limit is a
    // backstop (20 G cycles, a few seconds of wall time spent waiting), not a budget; the run ends at '.'.
    let mut child = Command::new(env!("CARGO_BIN_EXE_tether"))
        .args(["emulate", "--max-cycles", "20000000000", "--image"])
        .arg(&elf)
        .stdin(std::process::Stdio::piped())
        .stdout(std::process::Stdio::piped())
        .spawn()
        .expect("tether");
    child.stdin.take().unwrap().write_all(b"hello, tether.").unwrap();
    let out = child.wait_with_output().unwrap();
    assert!(out.status.success());
    assert_eq!(String::from_utf8_lossy(&out.stdout), "HELLO, TETHER.");
}

#[test]
fn pic16f877_usart_goes_to_stdout() {
    let hex = Path::new(env!("CARGO_MANIFEST_DIR")).join("../emulator/tests/pic_corpus/usart.hex");
    let out = tether(&["--mcu", "pic16f877", "--image", hex.to_str().unwrap(), "--until-symbol", "done", "--bench"]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    assert_eq!(out.stdout, b"Hi PIC\r\n");
    assert!(String::from_utf8_lossy(&out.stderr).contains("4221 instruction cycles"));
    let bad = tether(&["--mcu", "pic16f877", "--image", hex.to_str().unwrap(), "--until-symbol", "nope"]);
    assert!(!bad.status.success());
    assert!(String::from_utf8_lossy(&bad.stderr).contains("no label named nope"));
}

/// An sdcc program (firmware/pic14/hello, built with tools/build-sdcc-pic14.sh): gplink's listing has no
/// symbol table, so --until-symbol finds `_done` in the gplink map beside the image.
#[test]
fn pic16f877_sdcc_hello_stops_at_a_map_symbol() {
    let hex = Path::new(env!("CARGO_MANIFEST_DIR")).join("../firmware/pic14/hello/hello.hex");
    let out = tether(&["--mcu", "pic16f877", "--image", hex.to_str().unwrap(), "--until-symbol", "_done", "--bench"]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    assert_eq!(out.stdout, b"hello\n");
    assert!(String::from_utf8_lossy(&out.stderr).contains("3615 instruction cycles"));
    let bad = tether(&["--mcu", "pic16f877", "--image", hex.to_str().unwrap(), "--until-symbol", "done"]);
    assert!(!bad.status.success());
    assert!(String::from_utf8_lossy(&bad.stderr).contains("no label named done"));
}

/// The paper's Table 1 program (firmware/pic14/table1): the PIC measures its own float and integer
/// operations with TMR1 and prints the cycles; tether must print what gpsim printed (table1.expected).
#[test]
fn pic16f877_table1_measures_what_gpsim_measured() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../firmware/pic14/table1");
    let hex = dir.join("table1.hex");
    let out = tether(&["--mcu", "pic16f877", "--image", hex.to_str().unwrap(), "--until-symbol", "_done"]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let expected = std::fs::read(dir.join("table1.expected")).unwrap();
    assert_eq!(String::from_utf8_lossy(&out.stdout), String::from_utf8_lossy(&expected));
}

/// The Firmata image's analog reports (0xE0 | pin, 7-bit LSB, 7-bit MSB) of A0 in `out`.
fn a0_reports(out: &[u8]) -> Vec<u16> {
    out.windows(3)
        .filter(|w| w[0] == 0xE0 && w[1] < 0x80 && w[2] < 0x80)
        .map(|w| u16::from(w[1]) | u16::from(w[2]) << 7)
        .collect()
}

/// Runs io-server-firmata for 100 emulated seconds with `adc` args, asking it to report A0.
///
/// stdin reaches the UART from a thread, in wall time, while the sleeping firmware races through emulated
/// time (~5 G cycles/s): 1 emulated second once ended before the two bytes arrived on a loaded machine. 100 s
/// lasts ~0.3 s of wall time, ample for the bytes; the reports' values, not their count, are checked.
fn firmata_a0(adc: &[&str]) -> Vec<u16> {
    use std::io::Write;
    let elf = Path::new(env!("CARGO_MANIFEST_DIR")).join("../firmware/images/atmega328p/io-server-firmata.elf");
    let mut child = Command::new(env!("CARGO_BIN_EXE_tether"))
        .args(["emulate", "--image", elf.to_str().unwrap(), "--max-cycles", "1600000000"])
        .args(adc)
        .stdin(std::process::Stdio::piped())
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .expect("running tether");
    // REPORT_ANALOG for pin 0, on.
    child.stdin.take().unwrap().write_all(&[0xC0, 0x01]).unwrap();
    let out = child.wait_with_output().unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    a0_reports(&out.stdout)
}

#[test]
fn adc_sets_the_voltage_the_firmware_reads() {
    // 5 V reference: counts = volts / 5 * 1023.
    for (arg, want) in [("0=2.5", 511.5), ("0=1.0", 204.6)] {
        let reports = firmata_a0(&["--adc", "1=4.0", "--adc", arg]);
        assert!(!reports.is_empty(), "no A0 report with --adc {arg}");
        for v in reports {
            assert!((f64::from(v) - want).abs() <= 1.0, "--adc {arg} read as {v}");
        }
    }
    // Without --adc the pin reads 0 V.
    let reports = firmata_a0(&[]);
    assert!(!reports.is_empty() && reports.iter().all(|&v| v == 0), "{reports:?}");
}

#[test]
fn adc_rejects_a_bad_channel_or_voltage() {
    let elf = corpus("elf/crc-Os.elf");
    for (arg, says) in [
        ("8=1.0", "ADC channel \"8\": use 0..=7"),
        ("x=1.0", "ADC channel \"x\""),
        ("0=abc", "voltage \"abc\" is not a number"),
        ("0=9", "voltage 9 is outside 0..=5.5 V"),
        ("0=NaN", "outside"),
        ("2.5", "is not CH=VOLTS"),
    ] {
        let out = tether(&["--image", elf.to_str().unwrap(), "--adc", arg]);
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(!out.status.success(), "--adc {arg} accepted");
        assert!(err.contains(says), "--adc {arg}: {err}");
        assert!(out.stdout.is_empty(), "--adc {arg} ran the program");
    }
}

#[test]
fn realtime_is_speed_one_and_the_pty_flags_need_their_partners() {
    let elf = corpus("elf/crc-Os.elf");
    let elf = elf.to_str().unwrap();
    let out = tether(&["--image", elf, "--pty", "--realtime", "--speed", "2"]);
    assert!(!out.status.success());
    assert!(String::from_utf8_lossy(&out.stderr).contains("cannot be used with"), "{}", String::from_utf8_lossy(&out.stderr));
    let out = tether(&["--image", elf, "--no-reset-on-open"]);
    assert!(!out.status.success());
    assert!(String::from_utf8_lossy(&out.stderr).contains("--pty"), "{}", String::from_utf8_lossy(&out.stderr));
    let help = tether(&["--help"]);
    let help = String::from_utf8_lossy(&help.stdout);
    for flag in ["--realtime", "--no-reset-on-open", "--adc <CH=VOLTS>", "DTR"] {
        assert!(help.contains(flag), "help lacks {flag}");
    }
}

fn pic_corpus(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../emulator/tests/pic_corpus").join(name)
}

/// With neither listing nor map beside the image, --until-symbol reads gpsim's .cod file.
#[test]
fn pic16f877_until_symbol_falls_back_to_the_cod_file() {
    let dir = tmp("cod-only");
    std::fs::create_dir_all(&dir).unwrap();
    for ext in ["hex", "cod"] {
        std::fs::copy(pic_corpus(&format!("usart.{ext}")), dir.join(format!("usart.{ext}"))).unwrap();
    }
    let hex = dir.join("usart.hex");
    let out = tether(&["--mcu", "pic16f877", "--image", hex.to_str().unwrap(), "--until-symbol", "done", "--bench"]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    assert_eq!(out.stdout, b"Hi PIC\r\n");
    assert!(String::from_utf8_lossy(&out.stderr).contains("4221 instruction cycles"));
    let bad = tether(&["--mcu", "pic16f877", "--image", hex.to_str().unwrap(), "--until-symbol", "nope"]);
    let err = String::from_utf8_lossy(&bad.stderr);
    assert!(!bad.status.success() && err.contains("no label named nope") && err.contains("usart.cod"), "{err}");
    std::fs::remove_file(dir.join("usart.cod")).unwrap();
    let none = tether(&["--mcu", "pic16f877", "--image", hex.to_str().unwrap(), "--until-symbol", "done"]);
    assert!(!none.status.success());
    assert!(String::from_utf8_lossy(&none.stderr).contains(".map or .cod"), "{}", String::from_utf8_lossy(&none.stderr));
}

/// The PIC16F877's JSON dump at `done` holds what gpsim reached there: the corpus's `.expect` files are
/// gpsim's final states (cycles, W, STATUS, FSR, PCLATH, the 368 RAM bytes).
#[test]
fn pic16f877_json_dump_agrees_with_gpsims_final_state() {
    for name in ["pgmread", "indirect", "capture"] {
        let hex = pic_corpus(&format!("{name}.hex"));
        let dump = tmp(&format!("{name}-pic.json"));
        let out = tether(&[
            "--mcu", "pic16f877", "--image", hex.to_str().unwrap(), "--until-symbol", "done",
            "--json", dump.to_str().unwrap(), "--dump-memory",
        ]);
        assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
        let v = json(&dump);
        let expect = std::fs::read_to_string(pic_corpus(&format!("{name}.expect"))).unwrap();
        let mut ram = String::new();
        for line in expect.lines() {
            let mut parts = line.split_whitespace();
            match (parts.next(), parts.next()) {
                (Some("cycles"), Some(n)) => assert_eq!(v["cycles"].as_u64(), n.parse().ok(), "{name} cycles"),
                (Some(k @ ("w" | "status" | "fsr" | "pclath")), Some(x)) => {
                    assert_eq!(v[k].as_u64(), u64::from_str_radix(x, 16).ok(), "{name} {k}")
                }
                (Some("ram"), Some(_)) => parts.for_each(|b| ram.push_str(b)),
                _ => {}
            }
        }
        assert_eq!(v["stop"], "symbol");
        assert_eq!(v["ram"].as_str(), Some(ram.as_str()), "{name} RAM");
        assert_eq!(v["ram_sha256"].as_str().map(str::len), Some(64));
        assert_eq!(v["eeprom"].as_str().map(str::len), Some(512), "256 EEPROM bytes");
        assert_eq!(v["stack"].as_array().map(Vec::len), Some(0), "{name} returns from all its calls");
    }
}

/// `--ram-fill`: power-on RAM is undefined on a chip. The sdcc test programs set every variable they
/// read, so they print the same from any RAM; and the fill is there for the first instruction.
#[test]
fn pic16f877_ram_fill_changes_ram_not_the_programs_output() {
    let pic14 = Path::new(env!("CARGO_MANIFEST_DIR")).join("../firmware/pic14");
    for (program, want) in [
        ("hello/hello.hex", b"hello\n".to_vec()),
        ("table1/table1.hex", std::fs::read(pic14.join("table1/table1.expected")).unwrap()),
    ] {
        let hex = pic14.join(program);
        for fill in ["zero", "0xFF", "0xA5", "seed:1", "seed:0x2777"] {
            let out = tether(&["--mcu", "pic16f877", "--image", hex.to_str().unwrap(), "--until-symbol", "_done", "--ram-fill", fill]);
            assert!(out.status.success(), "{program} {fill}: {}", String::from_utf8_lossy(&out.stderr));
            assert_eq!(String::from_utf8_lossy(&out.stdout), String::from_utf8_lossy(&want), "{program} with --ram-fill {fill}");
        }
    }
    let hex = pic14.join("hello/hello.hex");
    let ram = |fill: &str| {
        let dump = tmp(&format!("ram-fill-{fill}.json"));
        let args = ["--mcu", "pic16f877", "--image", hex.to_str().unwrap(), "--max-cycles", "1", "--ram-fill", fill];
        let out = tether(&[&args[..], &["--json", dump.to_str().unwrap(), "--dump-memory"]].concat());
        assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
        json(&dump)["ram"].as_str().unwrap().to_owned()
    };
    assert!(ram("zero").chars().all(|c| c == '0'));
    assert!(ram("0xA5").as_bytes().chunks(2).all(|b| b == b"a5"));
    let (one, two) = (ram("seed:1"), ram("seed:2"));
    assert_ne!(one, two);
    assert_eq!(one, ram("seed:1"), "a seed gives the same RAM each run");
    let bad = tether(&["--mcu", "pic16f877", "--image", hex.to_str().unwrap(), "--ram-fill", "0x1FF"]);
    assert!(!bad.status.success());
    assert!(String::from_utf8_lossy(&bad.stderr).contains("want zero, a byte"));
}

/// Without --mcu the MCU comes from the image: gpasm's HEX sets the PIC's configuration word.
#[test]
fn the_mcu_is_read_from_the_image() {
    let hex = Path::new(env!("CARGO_MANIFEST_DIR")).join("../emulator/tests/pic_corpus/usart.hex");
    let out = tether(&["--image", hex.to_str().unwrap(), "--until-symbol", "done"]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    assert_eq!(out.stdout, b"Hi PIC\r\n");
    let wrong = tether(&["--mcu", "atmega328p", "--image", hex.to_str().unwrap()]);
    let err = String::from_utf8_lossy(&wrong.stderr);
    assert!(err.contains("--mcu atmega328p does not fit the image") && err.contains("PIC16F877"), "{err}");
}
