//! `sph.surface_tension`: cohesion of the water (drops and rivulets).

use serde::{Deserialize, Serialize};

/// The fluid's cohesion and surface tension model.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize, Default)]
pub enum SurfaceTension {
    /// No cohesion: a free surface only feels the (clamped) pressure. The default.
    #[default]
    Off,
    /// Akinci, Akinci & Teschner 2013 (cohesion kernel and curvature term, the
    /// `rainstain_surface_tension` plugin). `gamma` is Akinci's coefficient γ, >= 0; at 1 cm
    /// spacing and h = 2 cm, `gamma: 0.1` (the rain scenes' value) stands for the surface
    /// tension sigma measured by the plugin's zero-gravity test (see its crate docs).
    Akinci {
        /// Akinci's γ (a coefficient; 0 = off).
        gamma: f32,
    },
}
