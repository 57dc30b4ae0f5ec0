//! One file per subcommand; each `Cmd`'s doc comment is its `--help` text.
use clap::{Parser, Subcommand};

mod budget;
mod camera;
mod compare;
mod device;
mod emulate;
mod eval;
mod firmata;
mod identify;
mod monitor;
mod ping;
mod ports;
mod progress;
mod sweep;
mod train;
mod world;

/// tether connects reinforcement learners on a PC to small robots' microcontrollers over serial links, and
/// runs the same experiments against a cycle-exact emulator of the microcontroller with no hardware at all.
///
/// A device is either a serial port (`--port /dev/ttyUSB0`, `/dev/ttyACM0`, `/dev/rfcomm0`) or an
/// emulated board running the very image you flash (`--device emulated:atmega328p:<image.elf>`); every
/// command above the link behaves the same for both.
#[derive(Debug, Parser)]
#[command(
    name = "tether",
    version,
    after_help = "Examples:\n  \
    tether emulate --image emulator/tests/corpus/elf/crc-Os.elf     run firmware, UART on stdout\n  \
    tether identify --device emulated:atmega328p:firmware/images/atmega328p/io-server-alice.elf\n  \
    tether ping --port /dev/ttyACM0                                 round trips next to the wire limit\n  \
    tether budget firmware/images/atmega328p/io-server-alice.elf     flash / RAM like the Arduino IDE\n  \
    tether world --world alice-x-maze --policy reflex                watch Alice drive in her maze\n  \
    tether train                                                    the default experiment into runs/\n  \
    tether sweep experiments/frozen-lake-q.toml --seeds 3           its [sweep] grid, on every core\n  \
    tether camera --sim                                             camera reward processes (iceoryx2)\n  \
    tether compare experiments/epuck-episodic.toml experiments/epuck-relational.toml   side by side\n\n\
    Each command's --help is its manual."
)]
pub struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Debug, Subcommand)]
enum Command {
    Train(train::Cmd),
    Eval(eval::Cmd),
    Sweep(sweep::Cmd),
    Compare(compare::Cmd),
    Emulate(emulate::Cmd),
    Budget(budget::Cmd),
    Ports(ports::Cmd),
    Identify(identify::Cmd),
    Ping(ping::Cmd),
    Monitor(monitor::Cmd),
    World(world::Cmd),
    Camera(camera::Cmd),
}

impl Cli {
    /// Run the chosen subcommand.
    pub fn run(self) -> anyhow::Result<()> {
        match self.command {
            Command::Train(cmd) => cmd.run(),
            Command::Eval(cmd) => cmd.run(),
            Command::Sweep(cmd) => cmd.run(),
            Command::Compare(cmd) => cmd.run(),
            Command::Emulate(cmd) => cmd.run(),
            Command::Budget(cmd) => cmd.run(),
            Command::Ports(cmd) => cmd.run(),
            Command::Identify(cmd) => cmd.run(),
            Command::Ping(cmd) => cmd.run(),
            Command::Monitor(cmd) => cmd.run(),
            Command::World(cmd) => cmd.run(),
            Command::Camera(cmd) => cmd.run(),
        }
    }
}
