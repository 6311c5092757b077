//! Triangle meshes for rainstain: loading, validation, transforms, procedural shapes and signed
//! distance fields. All lengths are metres.
//!
//! ```
//! use glam::Vec3;
//! use rainstain_mesh::{SdfGrid, SdfSettings, SignedDistance, box_mesh};
//!
//! // A 1 m cube and its SDF with 0.2 m of margin, 32 nodes along the longest axis.
//! let cube = box_mesh(Vec3::ZERO, Vec3::ONE);
//! assert!(cube.is_watertight() && cube.signed_volume() > 0.0);
//! let settings = SdfSettings { max_nodes: 32, margin_m: 0.2, ..Default::default() };
//! let sdf = SdfGrid::build(&cube, &settings).unwrap();
//! let (d, n) = sdf.distance_and_normal(Vec3::new(0.5, 1.1, 0.5));
//! assert!((d - 0.1).abs() < 0.01);        // 10 cm above the top face
//! assert!(n.dot(Vec3::Y) > 0.99);          // normal points up, into the fluid
//! assert!(sdf.distance(Vec3::splat(0.5)) < 0.0); // the centre is inside
//! ```
//!
//! OBJ files: [`load_obj`] with [`LoadSettings`] (merge objects, [`MeshTransform`],
//! fit into a box). Shapes: [`box_mesh`], [`uv_sphere`], [`ground_slab`], [`incline`],
//! [`facade`] (one solid from boxes, [`BoxSolid`]). Walls: [`Plane`], [`BoxInterior`], [`BoxSdf`], [`SdfUnion`], all [`SignedDistance`].
//! Sampled fields: the dense [`SdfGrid`], and the narrow-band [`SparseSdf`], built straight
//! from a mesh ([`SparseSdf::build`]: time and memory follow the surface, not the box) or
//! packed from a grid.

mod box_solid;
mod error;
mod facade;
mod loader;
mod sdf;
mod shapes;
mod transform;
mod trimesh;

pub use box_solid::{BoxSolid, NamedBox};
pub use error::MeshError;
pub use facade::{FacadeParams, facade, facade_layout};
pub use loader::{LoadReport, LoadSettings, load_obj, load_obj_bytes};
pub use sdf::{
    BoxInterior, BoxSdf, MAX_AXIS_NODES, MAX_SPARSE_AXIS_NODES, MAX_SPARSE_BUILD_BYTES,
    MAX_TOTAL_NODES, Plane, SdfError, SdfGrid, SdfSettings, SdfUnion, SignedDistance, SparseSdf,
    ThinPart, WindingTree, point_segment_dist2, point_triangle_dist2, ray_triangle, thinnest_part,
};
pub use shapes::{box_mesh, ground_slab, incline, uv_sphere};
pub use transform::MeshTransform;
pub use trimesh::TriMesh;
