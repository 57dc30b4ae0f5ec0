//! Dueling Double DQN on candle: a dueling MLP ([`net`]), double-DQN targets (the online network picks
//! the next action, the target network scores it), Huber loss, Adam with gradient-norm clipping
//! ([`adam`]), a replay buffer ([`replay`]), hard or soft target updates, an epsilon schedule, learning
//! starts and a train frequency, all from the experiment file ([`config`]).
//!
//! Runs on the CPU by default; `device = "cuda"` with tether built `--features cuda` runs it on GPU 0.
//! Deterministic for a seed on the CPU: the parameters are drawn from our [`crate::learn::Rng`], as are
//! exploration and replay sampling, and candle's CPU kernels are deterministic (its matmuls at these
//! sizes stay below gemm's threading threshold, so they run on one thread; `RAYON_NUM_THREADS=1` makes
//! larger ones single-threaded too, which measures fastest here, docs/BENCHMARKS.md).
//!
//! A checkpoint writes the networks, the optimiser's moments and (if `save_replay`) the replay buffer as
//! safetensors files into the run directory ([`files`]), each stamped with the step count so that files
//! and checkpoint.json are known to belong together.

pub mod adam;
pub mod agent;
pub mod config;
pub mod files;
pub mod net;
pub mod replay;
pub mod tensors;

pub use agent::Ddqn;
pub use config::{DdqnConfig, TargetUpdate};
