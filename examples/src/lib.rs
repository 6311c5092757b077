//! See the `examples/` files.

pub mod moss;

pub mod embed;
pub mod registry;
pub mod sprinkler;
