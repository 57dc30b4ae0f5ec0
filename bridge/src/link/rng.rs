//! The seeded PRNG the link profiles and fault injection use: the emulator crate's, so every part of
//! a run draws from one definition.

pub use tether_emulator::rng::Rng;
