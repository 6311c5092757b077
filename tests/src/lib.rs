//! Cross-crate physics checks live in `tests/*.rs`.
pub mod chart;
pub mod streaks;
