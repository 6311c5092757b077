//! See the `examples/` files.
