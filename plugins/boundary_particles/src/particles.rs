//! The boundary particles (a resource): positions sorted in their own static grid, their
//! volume-based masses ψ, and per step each fluid slot's boundary neighbours.

use bevy_ecs::prelude::*;
use glam::Vec3A;
use rainstain_sph::{FluidArrays, NeighbourGrid, SphParams};
use rainstain_wall::Wall;
use rayon::prelude::*;

use crate::sampling::sample_mesh_surface;

/// Boundary particles of every mesh [`Wall`] (Akinci et al. 2012), sorted by their own grid.
///
/// Walls without a mesh (analytic planes, the domain box) get no particles: they only collide.
#[derive(Resource, Debug, Default, Clone)]
pub struct BoundaryParticles {
    /// Positions in grid order, metres.
    pub position: Vec<Vec3A>,
    /// ψ_b = ρ0 / Σ_b' W_poly6(x_b − x_b'), the mass-like weight of each, kg.
    pub psi_kg: Vec<f32>,
    /// The static grid over the positions (sorted once, queried per fluid particle).
    pub grid: NeighbourGrid,
    /// What they were built for: (spacing, h, ρ0, wall entities).
    key: Option<(f32, f32, f32, Vec<Entity>)>,
}

impl BoundaryParticles {
    /// Samples `meshes` at `params.spacing_m` and computes ψ.
    pub fn build<'a>(
        params: &SphParams,
        meshes: impl IntoIterator<Item = &'a rainstain_mesh::TriMesh>,
    ) -> Self {
        let h = params.support_radius_m;
        let raw: Vec<Vec3A> = meshes
            .into_iter()
            .flat_map(|m| sample_mesh_surface(m, params.spacing_m))
            .map(Vec3A::from)
            .collect();
        let mut grid = NeighbourGrid::default();
        grid.sort(&raw, h);
        let position: Vec<Vec3A> = grid.order.iter().map(|&i| raw[i as usize]).collect();
        let kernels = params.kernels();
        let rho0 = params.rest_density_kg_m3;
        let psi_kg = position
            .par_iter()
            .with_min_len(1024)
            .map(|&p| {
                let mut sum = 0.0;
                grid.for_each_within(&position, p, h, |j| {
                    sum += kernels.poly6((position[j] - p).length_squared());
                });
                // The point itself is always within h, so sum > 0.
                rho0 / sum.max(f32::MIN_POSITIVE)
            })
            .collect();
        Self {
            position,
            psi_kg,
            grid,
            key: None,
        }
    }

    /// Number of boundary particles.
    pub fn len(&self) -> usize {
        self.position.len()
    }

    /// True with none.
    pub fn is_empty(&self) -> bool {
        self.position.is_empty()
    }

    /// Bytes held (positions, ψ, grid).
    pub fn heap_bytes(&self) -> usize {
        self.position.capacity() * std::mem::size_of::<Vec3A>()
            + self.psi_kg.capacity() * 4
            + self.grid.heap_bytes()
    }
}

/// Per fluid slot, the boundary particles within h (compressed rows), rebuilt every step.
#[derive(Resource, Debug, Default, Clone)]
pub struct BoundaryNeighbours {
    start: Vec<u32>,
    list: Vec<u32>,
}

impl BoundaryNeighbours {
    /// The boundary particles (indices into [`BoundaryParticles`]) within h of fluid slot `i`.
    #[inline]
    pub fn of(&self, i: usize) -> &[u32] {
        match (self.start.get(i), self.start.get(i + 1)) {
            (Some(&a), Some(&b)) => &self.list[a as usize..b as usize],
            _ => &[],
        }
    }

    /// Number of fluid slots.
    pub fn len(&self) -> usize {
        self.start.len().saturating_sub(1)
    }

    /// True with no slots.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Bytes held.
    pub fn heap_bytes(&self) -> usize {
        4 * (self.start.capacity() + self.list.capacity())
    }
}

/// Rebuilds [`BoundaryParticles`] when the mesh walls or the fluid's spacing, h or ρ0 change
/// (once at start-up in practice).
pub fn update_boundary_particles(
    walls: Query<(Entity, &Wall)>,
    params: Res<SphParams>,
    mut particles: ResMut<BoundaryParticles>,
) {
    let entities: Vec<Entity> = walls
        .iter()
        .filter(|(_, w)| w.mesh.is_some())
        .map(|(e, _)| e)
        .collect();
    let key = (
        params.spacing_m,
        params.support_radius_m,
        params.rest_density_kg_m3,
        entities,
    );
    if particles.key.as_ref() == Some(&key) {
        return;
    }
    let meshes = walls.iter().filter_map(|(_, w)| w.mesh.as_deref());
    *particles = BoundaryParticles::build(&params, meshes);
    particles.key = Some(key);
}

/// Finds each fluid slot's boundary neighbours (in parallel; fixed chunks, fixed order).
pub fn find_boundary_neighbours(
    params: Res<SphParams>,
    particles: Res<BoundaryParticles>,
    arrays: Res<FluidArrays>,
    mut neighbours: ResMut<BoundaryNeighbours>,
) {
    const CHUNK: usize = 2048;
    let h = params.support_radius_m;
    let n = arrays.len();
    let parts: Vec<(Vec<u32>, Vec<u32>)> = (0..n.div_ceil(CHUNK))
        .into_par_iter()
        .map(|c| {
            let range = c * CHUNK..((c + 1) * CHUNK).min(n);
            let mut counts = Vec::with_capacity(range.len());
            let mut list = Vec::new();
            for i in range {
                let before = list.len();
                particles
                    .grid
                    .for_each_within(&particles.position, arrays.position[i], h, |j| {
                        list.push(j as u32)
                    });
                counts.push((list.len() - before) as u32);
            }
            (counts, list)
        })
        .collect();
    let nb = &mut *neighbours;
    nb.start.clear();
    nb.start.push(0);
    nb.list.clear();
    let mut total = 0u32;
    for (counts, list) in parts {
        for c in counts {
            total += c;
            nb.start.push(total);
        }
        nb.list.extend_from_slice(&list);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::Vec3;
    use rainstain_mesh::box_mesh;

    #[test]
    fn psi_gives_rest_density_at_a_flat_face() {
        // Akinci's normalisation: a point on the surface (in the middle of a big flat face)
        // sees ρ0 from the boundary particles alone.
        let params = SphParams {
            spacing_m: 0.01,
            support_radius_m: 0.02,
            ..Default::default()
        };
        let cube = box_mesh(Vec3::ZERO, Vec3::new(0.4, 0.2, 0.4));
        let bp = BoundaryParticles::build(&params, [&cube]);
        assert!(bp.len() > 1000);
        let kernels = params.kernels();
        let p = Vec3A::new(0.2, 0.2, 0.2);
        let mut rho = 0.0;
        bp.grid.for_each_within(&bp.position, p, 0.02, |j| {
            rho += bp.psi_kg[j] * kernels.poly6((bp.position[j] - p).length_squared());
        });
        let rho0 = params.rest_density_kg_m3;
        assert!((rho - rho0).abs() < 0.05 * rho0, "on the surface: {rho}");
        assert!(bp.psi_kg.iter().all(|&m| m > 0.0 && m.is_finite()));
    }
}
