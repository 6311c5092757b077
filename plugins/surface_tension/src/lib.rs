//! Cohesion and surface tension for rainstain: Akinci, Akinci & Teschner 2013, "Versatile
//! surface tension and adhesion for SPH fluids" (the model SPlisHSPlasH and salva ship).
//!
//! Without it the fluid has no tension at all (negative pressure is clamped), so water on a
//! wall spreads into a film of loose particles. With it, water gathers into drops and
//! rivulets, which is what draws long streaks.
//!
//! Each step, in the forces stage after the fluid viscosity:
//!
//! | system | what |
//! | --- | --- |
//! | [`compute_surface_normals`] | n_i = h Σ_j (m/ρ_j) ∇W_ij ([`SurfaceNormals`]) |
//! | [`apply_surface_tension`] | a_i −= γ Σ_j K_ij (m C(r) x̂_ij + n_i − n_j), K_ij = 2ρ0/(ρ_i+ρ_j) |
//!
//! C(r) is Akinci's cohesion spline ([`CohesionKernel`]): attractive from 0.23 h to h,
//! repulsive closer. The wall adhesion stays the paper's k_w (`rainstain_wall`); Akinci's own
//! boundary adhesion is not used.
//!
//! **What γ means.** Akinci's γ has no consistent SI unit (it scales a force density in one
//! term and an acceleration in the other), so what matters is the surface tension σ it
//! produces. Measured at the shipped resolution (spacing 1 cm, h = 2 cm, k = 200 m²/s²,
//! μ = 0.5 Pa·s) by `tests/tests/water_surface_tension.rs` (a 6×6×6 cube of water in zero
//! gravity): from the Laplace pressure of the rounded drop, Δp = 2σ/R, γ = 0.1 (the rain scenes' value) stands for
//! σ ≈ 2.7 N/m (real water: 0.072 N/m; at 1 cm particles the rain scenes need an
//! exaggerated σ so that a few particles hold together as a drop, as real drops of a few
//! millimetres do). σ grows linearly with γ.
//!
//! Swap it like the boundary methods: `RainstainPlugins.build().add(SurfaceTensionPlugin)`
//! (the scene field `sph.surface_tension: Akinci(gamma: 0.1)` does this), leave it out, or add
//! another model in its place.
//!
//! ```
//! use bevy_app::App;
//! use glam::Vec3;
//! use rainstain_sph::prelude::*;
//! use rainstain_surface_tension::{SurfaceTensionParams, SurfaceTensionPlugin};
//!
//! let mut app = App::new();
//! app.insert_resource(SphParams { gravity_m_s2: Vec3::ZERO, ..Default::default() });
//! app.insert_resource(SurfaceTensionParams { gamma: 1.0 });
//! app.add_plugins((SphPlugin, SurfaceTensionPlugin));
//! app.finish();
//! app.cleanup();
//! let world = app.world_mut();
//! // Two particles 1.5 cm apart (h = 2 cm) attract each other.
//! world.spawn((FluidParticle, Position(Vec3::ZERO), Velocity(Vec3::ZERO)));
//! world.spawn((FluidParticle, Position(Vec3::new(0.015, 0.0, 0.0)), Velocity(Vec3::ZERO)));
//! for _ in 0..20 {
//!     rainstain_sph::step(world).unwrap();
//! }
//! let mut xs: Vec<f32> = world.query::<&Position>().iter(world).map(|p| p.0.x).collect();
//! xs.sort_by(f32::total_cmp);
//! assert!(xs[1] - xs[0] < 0.015, "they moved closer: {xs:?}");
//! ```

pub mod force;
pub mod kernel;
pub mod normals;
pub mod params;
pub mod plugin;

pub use force::apply_surface_tension;
pub use kernel::CohesionKernel;
pub use normals::{SurfaceNormals, compute_surface_normals};
pub use params::{DEFAULT_GAMMA, SurfaceTensionParams};
pub use plugin::SurfaceTensionPlugin;
