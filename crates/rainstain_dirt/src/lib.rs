//! Dirt volumes for rainstain: what every dirt model shares.

mod volume;

pub use volume::{DirtChannel, DirtVolume};
