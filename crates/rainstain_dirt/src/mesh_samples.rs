//! Area samples of a mesh's exposed surface: what seeding and the area channel splat.

use std::collections::HashMap;
use std::sync::Arc;

use bevy_ecs::prelude::*;
use glam::Vec3;
use rainstain_mesh::{SignedDistance, TriMesh, WindingTree};
use rayon::prelude::*;

/// Most sub-triangles per triangle edge, so a huge triangle cannot stall the start.
const MAX_SUBDIVISIONS: u32 = 2048;

/// One piece of surface: its centroid (metres), unit outward normal and area (m²).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SurfaceSample {
    /// Centroid, metres.
    pub point: Vec3,
    /// Unit outward normal of its triangle.
    pub normal: Vec3,
    /// Area, m².
    pub area_m2: f64,
}

/// Sub-triangles per edge of a coarse sub-triangle: the buried test runs once per coarse
/// sub-triangle (edges up to `BURIED_TEST_SPLIT × max_edge_m`, a brick of the dirt store), not
/// per sample: at a quarter of the spacing it was 16× the winding queries, minutes of setup.
const BURIED_TEST_SPLIT: u32 = 4;

/// How one triangle is split: `m` sub-triangles per edge, in `mc` coarse cells per edge.
#[derive(Clone, Copy, Debug)]
struct Split {
    a: Vec3,
    u: Vec3,
    v: Vec3,
    normal: Vec3,
    part_m2: f64,
    m: u32,
    mc: u32,
    /// Index of this triangle's first coarse flag in [`ExposedSurface::buried`].
    first_flag: usize,
}

impl Split {
    /// Flag index (within the triangle) of the up or down half of coarse cell (`ci`, `cj`).
    fn flag(&self, ci: u32, cj: u32, up: bool) -> usize {
        ((ci * self.mc + cj) * 2 + u32::from(!up)) as usize
    }

    /// The point whose winding number says whether that half is buried.
    fn probe(&self, ci: u32, cj: u32, up: bool, offset_m: f32) -> Vec3 {
        let k = BURIED_TEST_SPLIT as f32;
        let corner = self.a + (self.u * ci as f32 + self.v * cj as f32) * k;
        let f = if up { 1.0 / 3.0 } else { 2.0 / 3.0 };
        corner + (self.u + self.v) * (k * f) + self.normal * offset_m
    }
}

/// The exposed surface of a mesh split into sub-triangles with edges at most `max_edge_m`:
/// which of them lie on the outside. Faces buried inside the solid (a merged mesh of
/// overlapping parts, like the facade's boxes) are left out: a point just off such a face, on
/// its outer side, is still inside the solid (winding number > ½), water never reaches it.
/// That test is made per coarse sub-triangle of `BURIED_TEST_SPLIT`² samples, for all of
/// them in parallel, once: the area splat and the seeding read the same
/// [`ExposedSurface`] ([`ExposedSurfaces`]) and stream its samples in one fixed order.
#[derive(Clone, Debug)]
pub struct ExposedSurface {
    splits: Vec<Split>,
    /// Per triangle, per coarse cell, its up and down halves: buried.
    buried: Vec<bool>,
}

impl ExposedSurface {
    /// Splits every triangle of `mesh` and tests which coarse sub-triangles are buried.
    pub fn new(mesh: &TriMesh, max_edge_m: f32) -> Self {
        Self::with_field(mesh, max_edge_m, None)
    }

    /// As [`ExposedSurface::new`], asking `field` (the wall's SDF of the same mesh) first:
    /// where it proves a probe's side ([`SignedDistance::proven_inside`]: a node nearer the
    /// probe than to the surface, or an exact field) no winding query is made. For a closed
    /// mesh the answer is the same; at the default 2.5 mm store it spares most of the queries
    /// (and their `atan2`s), which were most of a scene's start-up.
    pub fn with_field(
        mesh: &TriMesh,
        max_edge_m: f32,
        field: Option<&(dyn SignedDistance + Send + Sync)>,
    ) -> Self {
        let valid = |t: usize| {
            mesh.triangles[t]
                .iter()
                .all(|&i| (i as usize) < mesh.positions.len())
        };
        let k = BURIED_TEST_SPLIT;
        let coarse_edge = max_edge_m * k as f32;
        let mut splits = Vec::new();
        let mut flags = 0usize;
        for t in (0..mesh.triangles.len()).filter(|&t| valid(t)) {
            let [a, b, c] = mesh.triangle(t);
            let cross = (b - a).cross(c - a);
            let area = 0.5 * f64::from(cross.length());
            let Some(normal) = cross.try_normalize() else {
                continue;
            };
            if !(area > 0.0 && area.is_finite()) {
                continue;
            }
            let edge = (b - a).length().max((c - b).length()).max((a - c).length());
            let mc = ((edge / coarse_edge).ceil() as u32).clamp(1, MAX_SUBDIVISIONS / k);
            let m = mc * k;
            splits.push(Split {
                a,
                u: (b - a) / m as f32,
                v: (c - a) / m as f32,
                normal,
                part_m2: area / f64::from(m * m),
                m,
                mc,
                first_flag: flags,
            });
            flags += (mc * mc * 2) as usize;
        }
        let soup: Vec<[Vec3; 3]> = (0..mesh.triangles.len())
            .filter(|&t| valid(t))
            .map(|t| mesh.triangle(t))
            .collect();
        let winding = WindingTree::new(soup, 2.0);
        let offset_m = 0.25 * coarse_edge;
        // Each flag is a pure function of its index, so the split over threads cannot change
        // the result. Only the halves a sub-triangle lies in are tested: the cells with
        // ci + cj < mc, the down half only below the diagonal (ci + cj < mc − 1).
        let mut buried = vec![false; flags];
        buried
            .par_iter_mut()
            .with_min_len(256)
            .enumerate()
            .for_each(|(g, flag)| {
                let s = &splits[splits.partition_point(|s| s.first_flag <= g) - 1];
                let local = (g - s.first_flag) as u32;
                let (cell, up) = (local / 2, local.is_multiple_of(2));
                let (ci, cj) = (cell / s.mc, cell % s.mc);
                let needed = if up {
                    ci + cj < s.mc
                } else {
                    ci + cj + 1 < s.mc
                };
                if needed {
                    let probe = s.probe(ci, cj, up, offset_m);
                    *flag = match field.and_then(|f| f.proven_inside(probe)) {
                        Some(inside) => inside,
                        None => winding.winding(probe) > 0.5,
                    };
                }
            });
        Self { splits, buried }
    }

    /// Calls `f` with every exposed sample, triangle by triangle, in a fixed order.
    pub fn for_each_sample(&self, mut f: impl FnMut(SurfaceSample)) {
        let k = BURIED_TEST_SPLIT;
        for s in &self.splits {
            let buried = &self.buried[s.first_flag..s.first_flag + (s.mc * s.mc * 2) as usize];
            let (u, v, m) = (s.u, s.v, s.m);
            for i in 0..m {
                for j in 0..(m - i) {
                    let corner = s.a + u * i as f32 + v * j as f32;
                    let (ci, cj, l) = (i / k, j / k, i % k + j % k);
                    // The "up" sub-triangle at (i, j), then the "down" one beside it; each lies
                    // in the up half of its coarse cell when its centroid does.
                    if !buried[s.flag(ci, cj, l < k)] {
                        f(SurfaceSample {
                            point: corner + (u + v) / 3.0,
                            normal: s.normal,
                            area_m2: s.part_m2,
                        });
                    }
                    if i + j + 1 < m && !buried[s.flag(ci, cj, l + 1 < k)] {
                        f(SurfaceSample {
                            point: corner + (u + v) * (2.0 / 3.0),
                            normal: s.normal,
                            area_m2: s.part_m2,
                        });
                    }
                }
            }
        }
    }
}

/// The exposed samples of `mesh` at `max_edge_m` ([`ExposedSurface`]), collected.
pub fn surface_samples(mesh: &TriMesh, max_edge_m: f32) -> Vec<SurfaceSample> {
    let mut out = Vec::new();
    ExposedSurface::new(mesh, max_edge_m).for_each_sample(|s| out.push(s));
    out
}

/// Every wall's [`ExposedSurface`] at its volume's voxel size, made once for the area splat
/// and the seeding (the winding queries are most of a scene's start-up).
#[derive(Resource, Default, Debug)]
pub struct ExposedSurfaces {
    by_wall: HashMap<(Entity, u32), Arc<ExposedSurface>>,
}

impl ExposedSurfaces {
    /// The exposed surface of `wall`'s `mesh` at `max_edge_m`, made on first use (asking
    /// `field`, the wall's SDF, first: [`ExposedSurface::with_field`]).
    pub fn get_or_make(
        &mut self,
        wall: Entity,
        mesh: &TriMesh,
        field: Option<&(dyn SignedDistance + Send + Sync)>,
        max_edge_m: f32,
    ) -> Arc<ExposedSurface> {
        self.by_wall
            .entry((wall, max_edge_m.to_bits()))
            .or_insert_with(|| Arc::new(ExposedSurface::with_field(mesh, max_edge_m, field)))
            .clone()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rainstain_mesh::box_mesh;

    /// A block with a chimney through its top (a quarter of the block's top is buried).
    fn house() -> TriMesh {
        let block = box_mesh(Vec3::ZERO, Vec3::ONE);
        let chimney = box_mesh(Vec3::new(0.25, 0.5, 0.25), Vec3::new(0.75, 1.5, 0.75));
        TriMesh::merged("house", &[block, chimney])
    }

    fn samples_on(threads: usize, mesh: &TriMesh) -> Vec<SurfaceSample> {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        pool.install(|| surface_samples(mesh, 0.02))
    }

    #[test]
    fn the_samples_do_not_depend_on_the_thread_count_and_leave_buried_faces_out() {
        let mesh = house();
        let (one, two) = (samples_on(1, &mesh), samples_on(2, &mesh));
        assert_eq!(one, two);
        // Exposed: the block's six faces less the buried quarter of its top (5.75 m²), the
        // chimney's four sides above the block (4 × 0.5 × 0.5) and its top (0.25).
        let area: f64 = one.iter().map(|s| s.area_m2).sum();
        assert!((area - 7.0).abs() < 0.05, "exposed area {area} m²");
    }

    #[test]
    fn the_wall_sdf_proves_most_probes_and_changes_no_flag() {
        let mesh = house();
        let settings = rainstain_mesh::SdfSettings {
            cell_m: Some(0.05),
            margin_m: 0.1,
            ..Default::default()
        };
        let sdf = rainstain_mesh::SparseSdf::build(&mesh, &settings, 0.1, 2.0).unwrap();
        let (plain, proved) = (
            ExposedSurface::new(&mesh, 0.02),
            ExposedSurface::with_field(&mesh, 0.02, Some(&sdf)),
        );
        assert_eq!(plain.buried, proved.buried);
        assert!(plain.buried.iter().any(|&b| b) && plain.buried.iter().any(|&b| !b));
        // Probes are a quarter of a coarse edge (2 cm) off the surface, nodes 5 cm apart: a
        // node farther from the surface than from the probe proves most of them.
        let probes: Vec<Vec3> = plain
            .splits
            .iter()
            .flat_map(|s| (0..s.mc * s.mc).map(move |c| s.probe(c / s.mc, c % s.mc, true, 0.02)))
            .collect();
        let proven = probes
            .iter()
            .filter(|&&p| sdf.proven_inside(p).is_some())
            .count();
        assert!(
            proven * 10 > probes.len() * 6,
            "{proven} of {}",
            probes.len()
        );
    }

    #[test]
    fn a_wall_surface_is_made_once_per_voxel_size() {
        let mesh = house();
        let mut cache = ExposedSurfaces::default();
        let wall = Entity::from_raw_u32(7).unwrap();
        let a = cache.get_or_make(wall, &mesh, None, 0.05);
        let b = cache.get_or_make(wall, &mesh, None, 0.05);
        let c = cache.get_or_make(wall, &mesh, None, 0.1);
        assert!(Arc::ptr_eq(&a, &b) && !Arc::ptr_eq(&a, &c));
    }
}
