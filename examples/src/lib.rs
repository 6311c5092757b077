//! See the `examples/` files.

pub mod moss;

pub mod dirt_csv;
pub mod embed;
pub mod registry;
pub mod sprinkler;
