//! `tether budget` as CI runs it: the Arduino-style lines on committed corpus programs (numbers checked
//! against avr-size), the JSON shape, the limits' exit status, the planner, and bad files.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// Exit status of a run over a limit (`tether budget`'s EXIT_OVER_BUDGET).
const OVER_BUDGET: i32 = 3;

fn file(rel: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../emulator/tests").join(rel)
}

fn budget(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_tether"))
        .arg("budget")
        .args(args)
        .env("RUST_BACKTRACE", "0")
        .output()
        .expect("running tether")
}

fn ok(out: &Output) -> String {
    assert!(out.status.success(), "status {:?}, stderr {}", out.status, String::from_utf8_lossy(&out.stderr));
    String::from_utf8(out.stdout.clone()).unwrap()
}

fn stderr(out: &Output) -> String {
    String::from_utf8_lossy(&out.stderr).into_owned()
}

fn json(out: &Output) -> serde_json::Value {
    serde_json::from_str(&ok(out)).unwrap()
}

fn tmp(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("tether-budget-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir.join(name)
}

/// (corpus ELF, flash, RAM, EEPROM) as `avr-size -C --mcu=atmega328p emulator/tests/corpus/elf/<P>.elf`
/// prints them (Program, Data, EEPROM) with binutils-avr 2.26 on the committed files.
const AVR_SIZE: [(&str, u32, u32, u32); 6] = [
    ("crc-Os", 804, 442, 0),
    ("eeprom-Os", 822, 426, 26),
    ("float-O2", 3258, 464, 0),
    ("qsort-O0", 2702, 550, 0),
    ("progmem-Os", 898, 422, 0),
    ("timers-O2", 802, 424, 0),
];

#[test]
fn arduino_lines_match_avr_size_on_the_corpus() {
    for (name, flash, ram, eeprom) in AVR_SIZE {
        let elf = file(&format!("corpus/elf/{name}.elf"));
        let text = ok(&budget(&[elf.to_str().unwrap()]));
        let mut lines = text.lines();
        let sketch = format!(
            "Sketch uses {} bytes ({}%) of program storage space. Maximum is 32,256 bytes.",
            group(flash),
            flash * 100 / 32_256
        );
        let globals = format!(
            "Global variables use {ram} bytes ({}%) of dynamic memory, leaving {} bytes for local variables. \
             Maximum is 2,048 bytes.",
            ram * 100 / 2048,
            group(2048 - ram)
        );
        assert_eq!(lines.next(), Some(sketch.as_str()), "{name}");
        assert_eq!(lines.next(), Some(globals.as_str()), "{name}");
        let v = json(&budget(&["--json", elf.to_str().unwrap()]));
        assert_eq!(v["static"]["flash"]["used"], flash, "{name}");
        assert_eq!(v["static"]["ram"]["used"], ram, "{name}");
        assert_eq!(v["static"]["eeprom"]["used"], eeprom, "{name}");
    }
}

/// The exact lines for one program, as a snapshot.
#[test]
fn crc_report_snapshot() {
    let text = ok(&budget(&[file("corpus/elf/crc-Os.elf").to_str().unwrap(), "--top", "3"]));
    let expected = "\
Sketch uses 804 bytes (2%) of program storage space. Maximum is 32,256 bytes.
Global variables use 442 bytes (21%) of dynamic memory, leaving 1,606 bytes for local variables. Maximum is 2,048 bytes.

memory       used       of      %  made of
flash         804   32,256   2.5%  .text 764 + .data 40
              804   32,768   2.5%  the full flash, with no bootloader
RAM           442    2,048  21.6%  .data 40 + .bss 402 + .noinit 0
EEPROM          0    1,024   0.0%  .eeprom

largest symbols
   bytes  kind     section    address  name
     400  object   .bss        0x012a  out_buf
     358  function .text       0x0192  main
     112  function .text       0x00ce  out_kv
";
    assert_eq!(text, expected);
}

fn group(n: u32) -> String {
    if n >= 1000 { format!("{},{:03}", n / 1000, n % 1000) } else { n.to_string() }
}

#[test]
fn json_shape() {
    let v = json(&budget(&["--json", "--top", "4", file("corpus/elf/eeprom-Os.elf").to_str().unwrap()]));
    assert!(v["image"].as_str().unwrap().ends_with("eeprom-Os.elf"));
    assert!(v["run"].is_null());
    assert_eq!(v["over"], serde_json::json!([]));
    let s = &v["static"];
    assert_eq!(s["mcu"], "atmega328p");
    assert_eq!(s["format"], "elf");
    assert_eq!(s["flash"]["total"], 32_256);
    assert_eq!(s["flash_full"]["total"], 32_768);
    assert_eq!(s["ram"]["total"], 2048);
    assert_eq!(s["eeprom"]["total"], 1024);
    assert_eq!(s["sections"]["text"], 798);
    assert_eq!(s["sections"]["data"], 24);
    assert_eq!(s["sections"]["bss"], 402);
    assert_eq!(s["sections"]["eeprom"], 26);
    let largest = s["largest"].as_array().unwrap();
    assert_eq!(largest.len(), 4);
    for key in ["name", "size", "kind", "space", "section", "address"] {
        assert!(largest[0].get(key).is_some(), "largest[0] lacks {key}");
    }
    let sizes: Vec<u64> = largest.iter().map(|x| x["size"].as_u64().unwrap()).collect();
    assert!(sizes.windows(2).all(|w| w[0] >= w[1]), "largest first: {sizes:?}");
    assert_eq!(largest[0]["name"], "out_buf");
    assert_eq!(largest[0]["section"], ".bss");
}

#[test]
fn hex_reports_flash_only_and_says_why() {
    let text = ok(&budget(&[file("corpus/elf/crc-Os.hex").to_str().unwrap()]));
    assert!(text.starts_with("Sketch uses 804 bytes (2%) of program storage space. Maximum is 32,256 bytes.\n"));
    assert!(!text.contains("Global variables"), "{text}");
    assert!(text.contains("no sections"), "{text}");
    let v = json(&budget(&["--json", file("corpus/elf/crc-Os.hex").to_str().unwrap()]));
    assert_eq!(v["static"]["format"], "hex");
    assert!(v["static"]["ram"].is_null());
    assert!(v["static"]["note"].as_str().unwrap().contains("ELF"));
}

#[test]
fn limits_exit_3_and_name_what_is_over() {
    let elf = file("corpus/elf/crc-Os.elf");
    let elf = elf.to_str().unwrap();
    ok(&budget(&[elf, "--max-flash", "90%", "--max-ram", "75%"]));
    // 442 B of 2,048 is 21.6 %: 20 % allows 409 B, 33 too many.
    let out = budget(&[elf, "--max-ram", "20%"]);
    assert_eq!(out.status.code(), Some(OVER_BUDGET));
    assert!(String::from_utf8_lossy(&out.stdout).starts_with("Sketch uses"), "the report is still printed");
    let err = stderr(&out);
    assert!(err.contains("RAM is over its limit: 21.6% against --max-ram 20%, 33 bytes more than the 409 bytes allowed"), "{err}");
    assert!(!err.contains("flash"), "{err}");
    // Both over: both named. 804 of 32,256 is 2.49 %: 2 % allows 645 B.
    let out = budget(&[elf, "--max-ram", "20%", "--max-flash", "2%"]);
    assert_eq!(out.status.code(), Some(OVER_BUDGET));
    let err = stderr(&out);
    assert!(err.contains("flash is over its limit: 2.5% against --max-flash 2%, 159 bytes more than the 645 bytes allowed"), "{err}");
    assert!(err.contains("RAM is over"), "{err}");
    // The JSON lists them too.
    let out = budget(&[elf, "--json", "--max-ram", "20%"]);
    assert_eq!(out.status.code(), Some(OVER_BUDGET));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["over"][0]["resource"], "ram");
    assert_eq!(v["over"][0]["used"], 442);
    assert_eq!(v["over"][0]["allowed"], 409);
    // A bad percentage is a usage error (clap's 2), not a pass.
    let out = budget(&[elf, "--max-ram", "lots"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(stderr(&out).contains("not a percentage"));
}

#[test]
fn truncated_and_foreign_files_are_clear_errors() {
    let whole = std::fs::read(file("corpus/elf/crc-Os.elf")).unwrap();
    for cut in [10, 300, whole.len() - 100] {
        let path = tmp(&format!("cut-{cut}.elf"));
        std::fs::write(&path, &whole[..cut]).unwrap();
        let out = budget(&[path.to_str().unwrap()]);
        assert_eq!(out.status.code(), Some(1));
        assert!(stderr(&out).contains("the ELF file is truncated"), "cut at {cut}: {}", stderr(&out));
    }
    let hex = std::fs::read(file("corpus/elf/crc-Os.hex")).unwrap();
    let last_line = hex[..hex.len() - 1].iter().rposition(|&b| b == b'\n').unwrap() + 1;
    let path = tmp("no-eof.hex");
    std::fs::write(&path, &hex[..last_line]).unwrap();
    let out = budget(&[path.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(1));
    assert!(stderr(&out).contains("no end-of-file record"), "{}", stderr(&out));
    let path = tmp("text.elf");
    std::fs::write(&path, b"hello").unwrap();
    assert!(stderr(&budget(&[path.to_str().unwrap()])).contains("not an ELF or Intel HEX file"));
    assert!(stderr(&budget(&["/nonexistent/x.elf"])).contains("cannot read /nonexistent/x.elf"));
}

#[test]
fn planner_cases() {
    let plan = |args: &[&str]| json(&budget(&[&["plan", "--json"], args].concat()));
    let p = plan(&["--states", "15", "--actions", "3", "--cell", "u8", "--mcu", "pic16f877"]);
    assert_eq!(p["table_bytes"], 45);
    assert_eq!(p["ram"]["fits"], true);
    assert_eq!(p["ram"]["left"], 323);
    assert_eq!(p["eeprom"]["fits"], true);
    assert_eq!(p["ram_layout"][0]["bytes"], 45);
    let p = plan(&["--states", "1419857", "--actions", "4", "--cell", "f32", "--mcu", "atmega328p"]);
    assert_eq!(p["table_bytes"], 22_717_712u64);
    assert_eq!(p["ram"]["fits"], false);
    assert_eq!(p["eeprom"]["fits"], false);
    assert_eq!(p["sparse"]["entry_bytes"], 19);
    let p = plan(&["--states", "200", "--actions", "4", "--cell", "f32", "--mcu", "pic16f877"]);
    assert_eq!(p["table_bytes"], 3200);
    assert_eq!(p["ram"]["fits"], false);
    assert_eq!(p["ram"]["short"], 3200 - 368);

    let text = ok(&budget(&["plan", "--states", "1419857", "--actions", "4", "--cell", "f32"]));
    assert!(text.contains("fits nowhere on the device"), "{text}");
    assert!(text.contains("sparse"), "{text}");
    let text = ok(&budget(&["plan", "--states", "15", "--actions", "3", "--cell", "u8", "--mcu", "pic16f877"]));
    assert!(text.starts_with("15 states x 3 actions x u8 (1 B) = 45 bytes on the pic16f877\n"), "{text}");
    assert!(text.contains("RAM     fits: 323 of 368 B left"), "{text}");

    let out = budget(&["plan", "--states", "200", "--actions", "4", "--cell", "f32", "--mcu", "pic16f877", "--require-fit", "ram"]);
    assert_eq!(out.status.code(), Some(OVER_BUDGET));
    assert!(stderr(&out).contains("does not fit RAM"));
    for bad in [["--cell", "f64"], ["--mcu", "z80"]] {
        let out = budget(&[&["plan", "--states", "4", "--actions", "4"][..], &bad[..]].concat());
        assert_eq!(out.status.code(), Some(1), "{bad:?}");
    }
    let out = budget(&["plan", "--states", "0", "--actions", "4"]);
    assert!(stderr(&out).contains("at least one state"));
}

#[test]
fn help_is_a_manual() {
    let text = ok(&budget(&["--help"]));
    for needle in ["Sketch uses", "32,256", "--max-ram", "painted", "--step-pin", "exit status", "plan"] {
        assert!(text.contains(needle), "--help lacks {needle:?}");
    }
    let text = ok(&budget(&["plan", "--help"]));
    for needle in ["1,419,857", "15 x 3 u8", "gpr2", "Qbert", "e-puck", "625 x 16"] {
        assert!(text.contains(needle), "plan --help lacks {needle:?}");
    }
}

#[test]
fn run_reports_steps_stack_uart_and_eeprom_of_the_step_firmware() {
    let elf = file("budget/elf/step.elf");
    let elf = elf.to_str().unwrap();
    let v = json(&budget(&[elf, "--json", "--run", "--seconds", "2", "--step-pin", "PB5", "--period", "10ms"]));
    let r = &v["run"];
    assert_eq!(r["end"], "sleep_cli", "step.c ends with cli; sleep after 40 steps");
    let steps = &r["steps"]["step_cycles"];
    assert_eq!(steps["count"], 40);
    let periods = &r["steps"]["period_cycles"];
    assert_eq!(periods["count"], 39);
    assert_eq!(periods["min"], 160_000, "Timer1 CTC every 2,500 x 64 cycles");
    assert_eq!(periods["max"], 160_000);
    assert_eq!(r["steps"]["control_period_cycles"], 160_000);
    // The four work sizes make four step lengths; the longest (crunch(800) plus UART) is under 2 ms.
    let (min, max) = (steps["min"].as_u64().unwrap(), steps["max"].as_u64().unwrap());
    assert!(min < max && max < 32_000, "{min} {max}");
    assert_eq!(r["eeprom_writes"], 4);
    assert_eq!(r["watchdog_resets"], 0);
    assert_eq!(r["uart"]["bytes_out"], 160);
    // dig() recurses 8 deep with a 16-byte local a level: the peak holds 8 x 16 bytes at least.
    let stack = &r["stack"];
    let peak = stack["peak_bytes"].as_u64().unwrap();
    assert!((8 * 16..400).contains(&peak), "{peak}");
    assert!(stack["peak_bytes_sampled"].as_u64().unwrap() <= peak);
    assert_eq!(stack["overflow"], false);
    assert_eq!(stack["margin_bytes"].as_u64().unwrap() + peak, 2048 - 9, "globals 9 B, the rest stack or free");

    let text = ok(&budget(&[elf, "--run", "--step-pin", "PB5", "--period", "10ms", "--max-step", "50%"]));
    assert!(text.contains("steps on PB5: 40 steps"), "{text}");
    assert!(text.contains("EEPROM writes: 4"), "{text}");
    let worst = r["steps"]["worst_step_percent"].as_f64().unwrap();
    let tight = format!("{}%", (worst / 2.0).floor());
    let out = budget(&[elf, "--run", "--step-pin", "PB5", "--period", "10ms", "--max-step", &tight]);
    assert_eq!(out.status.code(), Some(OVER_BUDGET));
    assert!(stderr(&out).contains("longest control step is over its limit"), "{}", stderr(&out));
    assert_eq!(r["steps"]["pin"], "PB5");
    assert_eq!(r["steps"]["mark"], "pulse");
    // Read as toggle marks, each of the 80 edges starts a step: 79 intervals, the shortest of which is
    // the shortest pulse, and the pulse plus the gap after it make one period.
    let t = json(&budget(&[elf, "--json", "--run", "--step-pin", "PB5", "--period", "10ms", "--step-mark", "toggle"]));
    let ts = &t["run"]["steps"];
    assert_eq!(ts["step_cycles"]["count"], 79);
    assert_eq!(ts["step_cycles"]["min"], steps["min"]);
    assert_eq!(ts["step_cycles"]["max"].as_u64().unwrap() + steps["min"].as_u64().unwrap(), 160_000);
    assert!(ts["duty_percent"].is_null());
    // --max-step without a run is a usage error.
    assert_eq!(budget(&[elf, "--max-step", "50%"]).status.code(), Some(2));
}

#[test]
fn run_with_a_scripted_host_and_until_a_symbol() {
    // echo.elf upper-cases each byte it receives and ends after echoing '.'.
    let script = tmp("host.txt");
    std::fs::write(&script, b"hello world.").unwrap();
    let echo = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures/echo.elf");
    let v = json(&budget(&[
        echo.to_str().unwrap(), "--json", "--run", "--uart-input", script.to_str().unwrap(), "--uart-input-at", "1ms",
    ]));
    assert_eq!(v["run"]["end"], "sleep_cli");
    assert_eq!(v["run"]["uart"]["bytes_in"], 12);
    assert_eq!(v["run"]["uart"]["bytes_out"], 12);
    assert_eq!(v["run"]["uart"]["dropped"], serde_json::json!([0, 0, 0]));
    // A host at 9600 baud against the firmware's 115200 gives garbage and no '.', so it runs to the limit.
    let v = json(&budget(&[
        echo.to_str().unwrap(), "--json", "--run", "--seconds", "0.05", "--uart-input", script.to_str().unwrap(),
        "--uart-input-baud", "9600",
    ]));
    assert_eq!(v["run"]["end"], "time");

    let crc = file("corpus/elf/crc-Os.elf");
    let v = json(&budget(&[crc.to_str().unwrap(), "--json", "--run", "--until-symbol", "report"]));
    assert_eq!(v["run"]["end"], "symbol");
    assert_eq!(v["run"]["uart"]["bytes_out"], 0, "crc.c prints only from report()");
    let out = budget(&[crc.to_str().unwrap(), "--run", "--until-symbol", "nosuch"]);
    assert_eq!(out.status.code(), Some(1));
    assert!(stderr(&out).contains("no symbol named nosuch"));
    let out = budget(&[file("corpus/elf/crc-Os.hex").to_str().unwrap(), "--run"]);
    assert_eq!(out.status.code(), Some(1));
    assert!(stderr(&out).contains("use the ELF file"), "{}", stderr(&out));
}

#[test]
fn a_paced_host_sends_one_frame_a_period() {
    // Three "frames" (each ends with 0x00): echo.elf echoes every byte and stops after the '.'.
    let script = tmp("paced.bin");
    std::fs::write(&script, b"a\0b\0.\0").unwrap();
    let echo = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures/echo.elf");
    let v = json(&budget(&[
        echo.to_str().unwrap(), "--json", "--run", "--uart-input", script.to_str().unwrap(), "--uart-input-at", "1ms",
        "--uart-input-every", "5ms",
    ]));
    let r = &v["run"];
    assert_eq!(r["end"], "sleep_cli");
    assert_eq!(r["uart"]["bytes_in"], 6, "bytes handed to the line");
    assert_eq!(r["uart"]["bytes_out"], 5, "a, 0, b, 0, '.': the firmware stops before the last 0");
    // The '.' frame goes at 1 + 2 x 5 = 11 ms (176,000 cycles, to the 1,000-cycle batch), then takes two
    // byte times (2 x 1,360 cycles at 117,647 baud) in and the echo about one out.
    let cycles = r["cycles"].as_u64().unwrap();
    assert!((176_000..182_000).contains(&cycles), "{cycles}");
}

/// A PIC16F877 image from sdcc + gplink (firmware/pic14/table1): program words from the HEX, RAM per bank
/// from the map beside it, and `--run`'s hardware-stack peak; the limits work in words.
#[test]
fn pic16f877_image_report_with_the_hardware_stack() {
    let hex = Path::new(env!("CARGO_MANIFEST_DIR")).join("../firmware/pic14/table1/table1.hex");
    let hex = hex.to_str().unwrap();
    let text = ok(&budget(&["--mcu", "pic16f877", hex, "--run", "--until-symbol", "_done"]));
    // The words the map's code sections take (checked by hand against table1.map's Section Info).
    assert!(text.starts_with("Program uses 5,737 words (70%) of program memory. Maximum is 8,192 words."), "{text}");
    assert!(text.contains("Data uses 282 bytes (76%) of RAM, leaving 86 bytes."), "{text}");
    assert!(text.contains("hardware stack: peak 3 of 8 levels (5 never used)"), "{text}");
    assert!(text.contains("ended by --until-symbol reached"), "{text}");
    let j = json(&budget(&["--mcu", "pic16f877", hex, "--json", "--run", "--seconds", "0.1"]));
    assert_eq!(j["static"]["program_words"]["used"], 5737);
    assert_eq!(j["run"]["stack"]["overflows"], 0);
    let over = budget(&["--mcu", "pic16f877", hex, "--max-flash", "50%", "--max-ram", "90%"]);
    assert_eq!(over.status.code(), Some(OVER_BUDGET));
    assert!(stderr(&over).contains("1,641 words more than the 4,096 words allowed"), "{}", stderr(&over));
    let bad_pin = budget(&["--mcu", "pic16f877", hex, "--run", "--step-pin", "PB4"]);
    assert!(stderr(&bad_pin).contains("write it like RB4"));
    let bad_symbol = budget(&["--mcu", "pic16f877", hex, "--run", "--until-symbol", "done"]);
    assert!(stderr(&bad_symbol).contains("no label named done (C functions are `_name`)"), "{}", stderr(&bad_symbol));
}

/// Without --mcu the MCU comes from the image: a gplink HEX (it sets the PIC's configuration word) is
/// the PIC16F877's, an ELF or avr-gcc HEX the ATmega328P's; a --mcu that does not fit it is refused.
#[test]
fn the_mcu_is_read_from_the_image_and_a_wrong_one_refused() {
    let images = Path::new(env!("CARGO_MANIFEST_DIR")).join("../firmware/images");
    let pic = images.join("pic16f877/io-server-alice.hex");
    let avr = images.join("atmega328p/io-server-alice.hex");
    let (pic, avr) = (pic.to_str().unwrap(), avr.to_str().unwrap());
    assert!(ok(&budget(&[pic])).starts_with("Program uses "), "a PIC image is read as one");
    assert!(ok(&budget(&[avr])).starts_with("Sketch uses "), "an AVR image is read as one");
    let wrong = budget(&["--mcu", "atmega328p", pic]);
    assert_ne!(wrong.status.code(), Some(0));
    assert!(stderr(&wrong).contains("--mcu atmega328p does not fit the image"), "{}", stderr(&wrong));
    assert!(stderr(&wrong).contains("looks like an image for the PIC16F877"), "{}", stderr(&wrong));
    let wrong = budget(&["--mcu", "pic16f877", avr]);
    assert!(stderr(&wrong).contains("--mcu pic16f877 does not fit the image"), "{}", stderr(&wrong));
}

/// io-server-epuck (firmware/io-server/robots/epuck.h): the Arduino lines of the committed image, as
/// `avr-size` gives them (text 7,924 + data 48 of flash; data 48 + bss and noinit 361 of RAM).
#[test]
fn io_server_epuck_static_lines() {
    let elf = Path::new(env!("CARGO_MANIFEST_DIR")).join("../firmware/images/atmega328p/io-server-epuck.elf");
    let text = ok(&budget(&[elf.to_str().unwrap()]));
    let mut lines = text.lines();
    assert_eq!(
        lines.next(),
        Some("Sketch uses 7,972 bytes (24%) of program storage space. Maximum is 32,256 bytes.")
    );
    assert_eq!(
        lines.next(),
        Some(
            "Global variables use 409 bytes (19%) of dynamic memory, leaving 1,639 bytes for local variables. \
             Maximum is 2,048 bytes."
        )
    );
    let v = json(&budget(&["--json", elf.to_str().unwrap()]));
    assert_eq!(v["static"]["flash"]["used"], 7_972);
    assert_eq!(v["static"]["ram"]["used"], 409);
}

/// `tether budget` on every committed image (the ELF of an AVR one, the HEX of a PIC one): the two
/// Arduino-style lines, and within the chip (docs/BUDGET.md, "Every committed image").
#[test]
fn every_committed_image_has_its_static_lines() {
    let images = Path::new(env!("CARGO_MANIFEST_DIR")).join("../firmware/images");
    let mut seen = 0;
    for (mcu, ext, first) in [("atmega328p", "elf", "Sketch uses "), ("pic16f877", "hex", "Program uses ")] {
        let mut files: Vec<_> = std::fs::read_dir(images.join(mcu))
            .unwrap()
            .map(|e| e.unwrap().path())
            .filter(|p| p.extension().is_some_and(|e| e == ext))
            .collect();
        files.sort();
        for file in files {
            let path = file.to_str().unwrap();
            let text = ok(&budget(&[path]));
            let mut lines = text.lines();
            assert!(lines.next().is_some_and(|l| l.starts_with(first)), "{path}: {text}");
            assert!(lines.next().is_some_and(|l| l.contains("leaving")), "{path}: {text}");
            let v = json(&budget(&["--json", path]));
            let program = if mcu == "pic16f877" { "program_words" } else { "flash" };
            for part in [program, "ram"] {
                let (used, total) = (v["static"][part]["used"].as_u64(), v["static"][part]["total"].as_u64());
                assert!(used.is_some() && used <= total, "{path}: {part} {used:?} of {total:?}");
            }
            seen += 1;
        }
    }
    assert!(seen >= 14, "{seen} images");
}
