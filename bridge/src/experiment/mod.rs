//! Experiments: TOML files that say what to run (a world, a learner, a budget, an evaluation phase, a
//! target), the runners that run them into a run directory, and sweeps of parameters and seeds.
//!
//! # The experiment file
//!
//! Every table and key is checked (`deny_unknown_fields`); an error names the file, the line and the
//! key, and says what to do. `config.toml` in a run directory is the same file with every default filled
//! in, and can be given to `tether train` again.
//!
//! ```toml
//! name = "frozen-lake-q"       # required: names the run directory (letters, digits, - _ .)
//! description = "..."          # optional, one line
//! seed = 1                     # default 0: the world's, the learner's and the evaluation's seeds derive from it
//! kind = "direct"              # "direct" (default): the host learner drives an Env;
//!                              # "on-device": the MCU's learner, supervised over the protocol
//!
//! [world]                      # required
//! name = "frozen-lake"         # a registered world (`tether train --list`)
//! slippery = true              # ... and that world's own parameters
//!
//! [learner]                    # required
//! name = "q-learning"          # a registered learner
//! alpha = 0.1                  # ... and its parameters (for q-learning: QConfig)
//! gamma = 0.99
//! [learner.exploration]
//! policy = "boltzmann"         # or "epsilon-greedy" with `epsilon = <schedule>`
//! temperature = { kind = "exponential", start = 1.0, end = 0.05, rate = 0.9999 }
//!                              # schedules: constant {value}, linear {start, end, steps},
//!                              # exponential {start, end, rate}
//!
//! [budget]                     # the first limit reached ends learning; at least one
//! episodes = 10000
//! steps = 200000
//! minutes = 20.0               # emulated minutes: on-device kinds only
//!
//! [eval]                       # the test phase after learning
//! episodes = 1000              # default 1000; 0 skips it
//! minutes = 10.0               # on-device kinds
//! greedy = true                # default: act on the learned policy without exploring
//!
//! [target]                     # optional: the figure to reach, as the paper states it
//! metric = "eval.success_rate" # eval.success_rate | eval.mean_return | train.success_rate | train.mean_return
//! value = 0.74
//! source = "..."
//! tolerance = 0.1              # how far below value still counts as reached (default 0)
//!
//! [log]
//! steps = "all"                # steps.csv: "all" (a line per step) or "episode-ends" (long runs)
//! window = 100                 # episodes in the moving averages
//! checkpoint_every = 1000      # episodes between checkpoints
//! plots = true
//!
//! [device]                     # on-device kinds (and worlds behind an MCU)
//! mcu = "pic16f877"            # atmega328p | pic16f877
//! image = "firmware/images/pic16f877/compact-q.hex"
//! link = "emulated"            # or a serial port
//! profile = "uart"             # emulated link profile: uart | usb-cdc | ftdi | hc05
//! baud = 19200
//!
//! [sweep]                      # what `tether sweep FILE` runs with no --grid
//! seeds = 10
//! [sweep.grid]
//! alpha = [0.01, 0.1, 0.5]     # keys as `--set` takes them
//! temperature = [0.1, 0.5, 1.0]
//! ```
//!
//! # Kinds
//!
//! [`Kind`] is the extension point for new ways of running: [`kinds::create`] and [`kinds::resume`]
//! pick the runner (a [`kinds::Run`]) from it: `direct` ([`direct`]) and `on-device` ([`on_device`]:
//! the MCU's own learner supervised over the protocol, budget and evaluation in emulated minutes).

pub mod agent;
pub mod camera_env;
pub mod checkpoint;
pub mod compare;
pub mod config;
pub mod curve;
pub mod defaults;
pub mod device_learner;
pub mod direct;
pub mod error;
pub mod epuck_wired;
pub mod eval;
pub mod fonts;
pub mod kinds;
pub mod learners;
pub mod load;
pub mod minutes;
pub mod monitor;
pub mod on_device;
pub mod overrides;
pub mod plot;
pub mod qbot_wired;
pub mod registry;
pub mod rundir;
pub mod source;
pub mod summary;
pub mod sweep;
pub mod worlds;

pub use config::{Budget, Choice, Eval, Experiment, Kind, Log, Metric, StepLog, Target};
pub use error::{ExperimentError, Location};
pub use load::{load_file, load_str};
#[cfg(test)]
mod load_tests;
