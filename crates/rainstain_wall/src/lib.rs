//! Walls for rainstain: objects as signed distance fields, Harada wall weights, adhesion and
//! collision.

pub mod components;

pub use components::Wall;
