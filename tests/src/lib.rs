//! Cross-crate physics checks live in `tests/*.rs`.
