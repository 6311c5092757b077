//! Divergence-free SPH (Bender & Koschier 2015, "Divergence-free smoothed particle
//! hydrodynamics"; 2017, "Divergence-free SPH for incompressible and viscous fluids") for
//! rainstain: an implicit pressure solver that swaps in for the core's equation of state
//! (WCSPH), as a plugin.
//!
//! Each step, in the core's stage order (grid → density → forces → integrate):
//!
//! 1. density stage: the core's poly6 density with the walls' share, then the factor α_i
//!    ([`alpha`]) and the domain walls' gradient terms;
//! 2. forces stage: dt from the velocity CFL ([`time_step`]), the divergence-free solve on the
//!    step's velocities ([`divergence`]), the other forces (viscosity, walls, gravity, plugins)
//!    as usual, then the constant-density solve on v* = v + dt·a ([`density_solver`]), which
//!    hands the integrator the acceleration that ends the step at the corrected v*.
//!
//! Both solves are Jacobi iterations of two passes over the neighbours ([`passes`]); the
//! stopping test is a fixed-order sum, so results are the same for any number of threads.
//! The domain box's wall faces act like Bender & Koschier's static boundary: Harada's wall
//! weights give their density (less the wedges two faces both count, [`walls`]) and its
//! gradient stands for the walls' Σ m∇W in the rate and, mirroring κ_i, in the push. Object
//! walls (`rainstain_wall`) add their density in the density stage, but their gradient terms
//! are not in the solves: with DFSPH, objects hold the fluid by their collision projection
//! alone (and their wall-pressure force reads a pressure of zero: the solve writes it after).
//!
//! **Status: experimental.** The dam break runs (the bench's `--solver dfsph`) and every solve
//! converges, but the issue's target is not met: a water column at rest does not come to rest
//! (its lattice breaks up in the first steps and a jitter of about 0.2 m/s stays; see the
//! ignored test `a_column_at_rest_stays_at_rest`), and the dam break's largest measured
//! density error is several per cent, above the 1 % asked, although the solves' predicted
//! error is within their tolerance. What was measured on the way is in the README ("Speed and
//! memory", DFSPH) and in the docs of [`passes`] and [`passes::WALL_MIRROR`].
//!
//! ```
//! use bevy_app::App;
//! use glam::Vec3;
//! use rainstain_pressure_dfsph::{DfsphParams, DfsphPlugin, DfsphStats};
//! use rainstain_sph::prelude::*;
//!
//! let mut app = App::new();
//! app.insert_resource(DomainBox::tank(Vec3::ZERO, Vec3::splat(0.2)));
//! app.add_plugins((SphPlugin, DfsphPlugin));
//! app.insert_resource(DfsphParams { density_tolerance: 0.001, ..Default::default() });
//! app.finish();
//! app.cleanup();
//! let world = app.world_mut();
//! // A 5 × 5 × 5 block on the floor, on the rest spacing (0.02 m).
//! for i in 0..125 {
//!     let c = Vec3::new((i % 5) as f32, (i / 25) as f32, ((i / 5) % 5) as f32);
//!     world.spawn((FluidParticle, Position((c + 0.5) * 0.02)));
//! }
//! for _ in 0..50 {
//!     rainstain_sph::step(world).unwrap();
//! }
//! let stats = world.resource::<DfsphStats>();
//! assert_eq!(stats.steps, 50);
//! assert!(stats.density_error <= 0.001, "the solve reached its tolerance");
//! assert!(world.resource::<SimClock>().dt_s > 0.001, "steps far above the sound-speed CFL");
//! ```

pub mod alpha;
pub mod density_solver;
pub mod divergence;
pub mod params;
pub mod passes;
pub mod plugin;
pub mod state;
pub mod time_step;
pub mod walls;
pub mod warm_start;

pub use alpha::compute_alpha_factors;
pub use density_solver::solve_density;
pub use divergence::solve_divergence;
pub use params::DfsphParams;
pub use plugin::DfsphPlugin;
pub use state::{DfsphState, DfsphStats};
pub use time_step::{choose_dfsph_time_step, dfsph_dt};
