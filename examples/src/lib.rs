//! See the `examples/` files.

pub mod moss;
