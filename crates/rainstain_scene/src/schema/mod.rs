//! The typed scene schema. Every struct is `#[serde(deny_unknown_fields, default)]`: every field
//! may be left out (it takes the default documented on it) and a misspelt field is an error.
//!
//! Units are SI throughout: metres, seconds, kilograms (kg/m³ for densities, kg/m² for surface
//! dirt), degrees only where a name ends in `_deg`. The frame is right-handed with +Y up.

mod dirt;
mod emitter;
mod kind;
mod object;
mod output;
mod pressure_solver;
mod sph;
mod surface_tension;
mod wall;
mod weather;

pub use dirt::{Evaporation, InsolubleDirt, SolubleDirt};
pub use emitter::{BlockSection, DripLineSection, Intensity, PointSection, RainSection};
pub(crate) use kind::clone_as;
pub use kind::{
    DirtModel, EmitterSection, IntoKindBox, KindList, OutputFormat, Section, SectionValue,
};
pub use object::{
    Aabb, BoxShape, FacadeShape, Ground, InclineShape, MeshShape, Object, Shape, SphereShape,
    Transform,
};
pub use output::{Camera, Outputs};
pub use pressure_solver::{DfsphSection, PressureSolver, WcsphSection};
pub use sph::{Eos, Sph, TimeStep};
pub use surface_tension::SurfaceTension;
pub use wall::{BoundaryMethod, WallSection};
pub use weather::{MAX_EVENTS, Weather};

use std::path::PathBuf;

use serde::{Deserialize, Serialize};

use crate::serde_util::vec3;

/// A whole simulation: what is simulated, for how long, and what is written afterwards.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Scene {
    /// A name for the run, used in output file names and stats. Default `"untitled"`.
    pub name: String,
    /// Seed of every random choice (emitter positions, evaporation): a run is reproducible from
    /// it, whatever the thread count. Default `0`.
    pub seed: u64,
    /// Simulated time of one rain event, seconds (the run simulates `weather.events` of
    /// them). Default `2.0`.
    pub duration_s: f32,
    /// Worker threads; `None` (default) = one per core. `Some(0)` is an error.
    pub threads: Option<usize>,
    /// The simulation box; particles leaving it are removed. Default `[-1, -0.1, -1]..[1, 2, 1]`.
    pub domain: Domain,
    /// Resolution of the SDF and dirt grids.
    pub resolution: Resolution,
    /// The fluid (SPH) parameters.
    pub sph: Sph,
    /// How the fluid meets the objects: boundary method, adhesion, drag, impact friction.
    pub wall: WallSection,
    /// The static objects rain falls on. Default: none.
    pub objects: Vec<Object>,
    /// An optional horizontal ground plane. Default `None`.
    pub ground: Option<Ground>,
    /// Where water comes from. Default: none.
    pub emitters: Vec<EmitterSection>,
    /// The dirt models, each a plugin. Default: none.
    pub dirt: Vec<DirtModel>,
    /// How water particles disappear from surfaces. Default `Off`.
    pub evaporation: Evaporation,
    /// Rain events and the dry spells between them. Default: one event.
    pub weather: Weather,
    /// Render cameras; empty (default) = a front and a three-quarter view framing the objects.
    pub cameras: Vec<Camera>,
    /// What is written after the run.
    pub outputs: Outputs,
    /// The folder relative paths in the scene (mesh files) are resolved against: the scene file's
    /// folder when loaded with [`Scene::from_path`], `None` otherwise (= the working directory).
    /// Not part of the file.
    #[serde(skip)]
    pub base_dir: Option<PathBuf>,
    /// The kinds `emitters` and `dirt` were read with and overrides are read with (the
    /// built-in ones unless read with [`Scene::from_str_with`]). Not part of the file.
    #[serde(skip)]
    pub kinds: crate::SceneKinds,
}

impl Default for Scene {
    fn default() -> Self {
        Self {
            name: "untitled".into(),
            seed: 0,
            duration_s: 2.0,
            threads: None,
            domain: Domain::default(),
            resolution: Resolution::default(),
            sph: Sph::default(),
            wall: WallSection::default(),
            objects: Vec::new(),
            ground: None,
            emitters: Vec::new(),
            dirt: Vec::new(),
            evaporation: Evaporation::default(),
            weather: Weather::default(),
            cameras: Vec::new(),
            outputs: Outputs::default(),
            base_dir: None,
            kinds: crate::SceneKinds::built_in(),
        }
    }
}

impl Scene {
    /// Resolves a path written in the scene (a mesh file) against [`Scene::base_dir`].
    pub fn resolve_path(&self, path: &str) -> PathBuf {
        match &self.base_dir {
            Some(dir) => dir.join(path),
            None => PathBuf::from(path),
        }
    }

    /// Simulated time of the whole run, seconds: `weather.events × duration_s`.
    pub fn total_duration_s(&self) -> f64 {
        f64::from(self.weather.events.max(1)) * f64::from(self.duration_s)
    }

    /// The same scene with another [`Scene::base_dir`].
    pub fn with_base_dir(mut self, dir: Option<PathBuf>) -> Self {
        self.base_dir = dir;
        self
    }
}

/// The axis-aligned simulation box, metres.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Domain {
    /// Lower corner, metres. Default `[-1.0, -0.1, -1.0]`.
    #[serde(with = "vec3")]
    pub min: [f32; 3],
    /// Upper corner, metres; every component must exceed `min`'s. Default `[1.0, 2.0, 1.0]`.
    #[serde(with = "vec3")]
    pub max: [f32; 3],
}

impl Default for Domain {
    fn default() -> Self {
        Self {
            min: [-1.0, -0.1, -1.0],
            max: [1.0, 2.0, 1.0],
        }
    }
}

impl Domain {
    /// Whether `p` lies inside the box (boundary included).
    pub fn contains(&self, p: [f32; 3]) -> bool {
        (0..3).all(|i| p[i] >= self.min[i] && p[i] <= self.max[i])
    }
}

/// Resolution of the signed distance field and of the dirt store around the objects.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Resolution {
    /// SDF node spacing as a fraction of `sph.spacing_m`: `0.5` = two nodes per particle
    /// spacing. > 0 and <= 1. Used unless `sdf_nodes` is set; an object with a part thinner
    /// than two nodes gets finer nodes (see `rainstain::build_app`). Default `0.5`.
    pub sdf_spacing_fraction: f32,
    /// Explicit override: SDF grid nodes along the longest side of each object's bounding box
    /// (the paper's 64³), the other sides at the same cell size, 8 ..= 1024. When set it wins
    /// over `sdf_spacing_fraction`, and thin parts only warn. Default `None`.
    pub sdf_nodes: Option<u32>,
    /// The dirt cell (the edge of a voxel of the sparse dirt store) as a fraction of the
    /// particle spacing `sph.spacing_m`, independent of the SDF. In `(0, 1]`. Default `0.25`
    /// (2.5 mm at the default 1 cm spacing).
    pub dirt_cell_fraction: f32,
    /// The dirt exchange (contacts, wash, stain, evaporation) runs every this many fluid
    /// steps, over the path and time of those steps at once, 1 ..= 16. Default `4`.
    pub dirt_interval_steps: u32,
    /// Removed: the dirt cell was `min(SDF cell, h/2) × dirt_voxel_ratio`. A scene that still
    /// sets it is refused with what to write instead ([`Resolution::dirt_cell_fraction`]).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub dirt_voxel_ratio: Option<f32>,
}

impl Default for Resolution {
    fn default() -> Self {
        Self {
            sdf_spacing_fraction: 0.5,
            sdf_nodes: None,
            dirt_cell_fraction: 0.25,
            dirt_interval_steps: 4,
            dirt_voxel_ratio: None,
        }
    }
}
