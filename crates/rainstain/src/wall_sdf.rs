//! Each wall's SDF at the scene's resolution: the node spacing from the particle spacing (or
//! the explicit `resolution.sdf_nodes`), refined where a part is thinner than two nodes, built
//! straight into a narrow-band [`SparseSdf`] ([`SparseSdf::build`]: only the bricks near the
//! surface are computed, so time and memory follow the object's surface area, not its box).
//! (A mesh that is a box takes the box's exact field, [`BoxSdf`](rainstain_mesh::BoxSdf),
//! instead: see `scene_build`.)
//!
//! Thin parts: with the spacing from `sdf_spacing_fraction` (the default), an object whose
//! thinnest part spans fewer than two nodes gets nodes half that part's thickness apart (the
//! whole object, which sparse storage makes affordable), and is refused, naming the object and
//! the thickness, only when that needs more than
//! [`MAX_SPARSE_BUILD_BYTES`](rainstain_mesh::MAX_SPARSE_BUILD_BYTES) to build (or more than
//! [`MAX_SPARSE_AXIS_NODES`](rainstain_mesh::MAX_SPARSE_AXIS_NODES) nodes along its box). The
//! same cap refuses, naming the object, a large object at the default spacing: the memory is
//! about 4 MB per m² of surface at 5 mm nodes and a 3 cm band.
//! Refining rather than refusing: the default is meant to run any scene without leaks and without
//! tuning. Thin means thin over the patch within two nodes of a point ([`thinnest_part`]): an
//! edge blunter than about 45° is not a thin part (the field rounds its tip off, as any
//! corner's), and a sharper one is refined for its thickness two nodes in from the edge, not for
//! its tip. With an explicit `sdf_nodes` the scene has chosen its grid: a thin part is warned
//! about (stderr) and the grid is built as asked.
//!
//! ```
//! use glam::Vec3;
//! use rainstain::{scene::Scene, wall_sdf::wall_sdf};
//!
//! // A slab 7.5 mm thick: 1.5 nodes at the default 5 mm (half the 1 cm spacing)...
//! let slab = rainstain::mesh::box_mesh(Vec3::ZERO, Vec3::new(0.3, 0.0075, 0.3));
//! let built = wall_sdf(&Scene::default(), &slab, "objects.0", 0.02).unwrap();
//! // ... gets nodes half its thickness apart.
//! assert!((built.sdf.cell_m - 0.00375).abs() < 1e-6);
//! assert!(built.refined_from_m.is_some());
//! ```

use rainstain_mesh::{SdfSettings, SparseSdf, ThinPart, TriMesh, thinnest_part};
use rainstain_scene::Scene;

use crate::build_error::{BuildError, field_err};

/// One wall's SDF and how its resolution was chosen.
#[derive(Debug)]
pub struct WallSdf {
    /// The field.
    pub sdf: SparseSdf,
    /// The node spacing the scene asked for, metres, when a thin part made it finer.
    pub refined_from_m: Option<f32>,
    /// A part thinner than two nodes of the spacing asked for, if any.
    pub thin: Option<ThinPart>,
}

/// The SDF of `mesh` (the wall at scene field `field`, e.g. `objects.0`) for support radius
/// `h`: margin `2h`, band `h` + two nodes (every wall term and contact reads within `h`, so
/// they see exact distances).
pub fn wall_sdf(scene: &Scene, mesh: &TriMesh, field: &str, h: f32) -> Result<WallSdf, BuildError> {
    let build = |settings: SdfSettings| SparseSdf::build(mesh, &settings, h, 2.0);
    let settings = SdfSettings {
        margin_m: 2.0 * h,
        ..Default::default()
    };
    let (sdf, refined_from_m, thin) = match scene.resolution.sdf_nodes {
        Some(n) => {
            let sdf = build(SdfSettings {
                max_nodes: n,
                ..settings
            })
            .map_err(|e| field_err(field, e.to_string()))?;
            let thin = thinnest_part(mesh, 2.0 * sdf.cell_m);
            if let Some(t) = thin {
                eprintln!(
                    "warning: {field}: object `{}` has a part {:.1} mm thick (at {:.3?} m), \
                     under two SDF nodes {:.1} mm apart (resolution.sdf_nodes = {n}): particles \
                     may pass through it; {}",
                    mesh.name,
                    1e3 * t.thickness_m,
                    t.at.to_array(),
                    1e3 * sdf.cell_m,
                    sdf_nodes_hint(&sdf, t.thickness_m)
                );
            }
            (sdf, None, thin)
        }
        None => {
            let asked = scene.resolution.sdf_spacing_fraction * scene.sph.spacing_m;
            let thin = thinnest_part(mesh, 2.0 * asked);
            let cell = thin.map_or(asked, |t| 0.5 * t.thickness_m);
            let sdf = build(SdfSettings {
                cell_m: Some(cell),
                ..settings
            })
            .map_err(|e| match thin {
                Some(t) => field_err(
                    field,
                    format!(
                        "object `{}` has a part {:.2} mm thick (at {:.3?} m): two SDF nodes across \
                         it need a spacing of {:.2} mm, too fine for the object's size ({e}); \
                         thicken that part to at least {:.1} mm (two nodes at the spacing asked, \
                         resolution.sdf_spacing_fraction × sph.spacing_m), or make it an object \
                         of its own (the grid is refined per object, and a smaller object needs \
                         less memory)",
                        mesh.name,
                        1e3 * t.thickness_m,
                        t.at.to_array(),
                        1e3 * cell,
                        2e3 * asked
                    ),
                ),
                None => field_err(
                    field,
                    format!(
                        "{e}; raise resolution.sdf_spacing_fraction or sph.spacing_m (coarser \
                         SDF nodes), or split the object into smaller ones"
                    ),
                ),
            })?;
            (sdf, thin.map(|_| asked), thin)
        }
    };
    Ok(WallSdf {
        sdf,
        refined_from_m,
        thin,
    })
}

/// What a scene with an explicit `sdf_nodes` can do about a part `thickness_m` thick on
/// `sdf`: the `sdf_nodes` that puts two nodes across it, where that is allowed.
fn sdf_nodes_hint(sdf: &SparseSdf, thickness_m: f32) -> String {
    // `sdf_nodes` counts nodes along the box's longest side; it is clamped to 4..=1024.
    let side_m = (sdf.dims.max_element() - 1) as f32 * sdf.cell_m;
    let need = (side_m / (0.5 * thickness_m)).ceil() as u64 + 1;
    if need <= 1024 {
        format!(
            "raise resolution.sdf_nodes to {need} (two nodes across it), or remove it to use \
             the default spacing, which refines the grid for thin parts"
        )
    } else {
        "remove resolution.sdf_nodes to use the default spacing, which refines the grid for \
         thin parts (two nodes across this one need more than sdf_nodes' 1024)"
            .to_string()
    }
}
