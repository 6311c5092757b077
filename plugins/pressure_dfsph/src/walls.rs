//! The domain box's wall faces as DFSPH sees them: Harada's tables per face (the core's), less
//! the wedge two perpendicular faces both count (`rainstain_wall`'s corner table, as the object
//! walls already subtract) and plus the octant three faces all count, with the push the solves
//! need.
//!
//! Why the corner term matters here and not for the core: the per-face sum over-counts ρ by
//! about 3 % of ρ0 along each edge of the tank and 9 % in its corners, for water at rest. The
//! explicit solver answers with a gentle push; DFSPH removes any predicted excess within the
//! step, so it kicks edge particles at about (excess · spacing)/dt, some 1 m/s at dt = 1 ms, which
//! a column at rest never loses.

use glam::Vec3A;
use rainstain_sph::{DomainBox, Kernels};
use rainstain_sph::domain::for_each_near_face;
use rainstain_sph::wall_table::WallTables;
use rainstain_wall::WallCornerTable;

/// One particle's wall terms.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct WallTerms {
    /// What to add to the core's ρ (the core added Σ Z_rho): the wedges two faces both count
    /// taken off, the octant three faces all count put back, kg/m³ (≤ 0).
    pub density_correction: f32,
    /// Σ Z_press(d)·n over the faces, n the inward normal, kg/m⁴: the walls' −Σ m∇W_spiky.
    pub push: Vec3A,
}

/// Most faces within h of a particle (a box has six).
const MAX_FACES: usize = 6;

/// The wall terms of a particle at `x` in `domain` (support radius `h`, particle mass
/// `mass_kg`, the core's kernels `kernels`).
pub fn domain_wall_terms(
    domain: &DomainBox,
    x: Vec3A,
    kernels: &Kernels,
    mass_kg: f32,
    table: &WallTables,
    corner: &WallCornerTable,
) -> WallTerms {
    let h = kernels.h;
    let mut out = WallTerms::default();
    let mut faces = [(0usize, 0.0f32); MAX_FACES];
    let mut n = 0;
    let (mut sum, mut largest) = (0.0f32, 0.0f32);
    for_each_near_face(domain, x, h, |axis, d, sign| {
        out.push[axis] += sign * table.z_press(d);
        let z = table.z_rho(d);
        sum += z;
        largest = largest.max(z);
        faces[n] = (axis, d);
        n += 1;
    });
    if n < 2 {
        return out;
    }
    let mut overlap = 0.0f32;
    for a in 0..n {
        for b in a + 1..n {
            let ((axis_a, da), (axis_b, db)) = (faces[a], faces[b]);
            if axis_a != axis_b {
                // Opposite faces (the same axis) share no wedge.
                overlap += corner.overlap(da, db, 0.0);
            }
        }
    }
    // Three perpendicular faces (a corner of the box): inclusion–exclusion adds back the
    // octant of wall particles all three counted. Its lattice is fixed by the three distances,
    // and within h it holds a handful of points, so it is summed directly. (It is 1.9 % of ρ0
    // for a particle at rest in the corner, where the pairs alone would leave it under-dense.)
    let mut d3 = [f32::INFINITY; 3];
    for &(axis, d) in &faces[..n] {
        d3[axis] = d3[axis].min(d);
    }
    if d3.iter().all(|d| d.is_finite()) {
        overlap -= mass_kg * octant_sum(kernels, table.spacing_m, d3);
    }
    // As the object walls do: never below the nearest face's own share.
    out.density_correction = -overlap.min(sum - largest).max(0.0);
    out
}

/// Σ W_poly6 over the wall lattice behind three perpendicular faces at distances `d` (m), with
/// layers at s/2, 3s/2, … behind each, as in the wall tables; 1/m³.
fn octant_sum(kernels: &Kernels, s: f32, d: [f32; 3]) -> f32 {
    let h = kernels.h;
    let layers = |d: f32| ((h - d.max(0.0)) / s + 0.5).ceil().max(0.0) as usize;
    let mut total = 0.0;
    for a in 0..layers(d[0]) {
        let x = d[0].max(0.0) + (a as f32 + 0.5) * s;
        for b in 0..layers(d[1]) {
            let y = d[1].max(0.0) + (b as f32 + 0.5) * s;
            for c in 0..layers(d[2]) {
                let z = d[2].max(0.0) + (c as f32 + 0.5) * s;
                total += kernels.poly6(x * x + y * y + z * z);
            }
        }
    }
    total
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::Vec3;
    use rainstain_sph::SphParams;

    #[test]
    fn an_edge_loses_the_double_counted_wedge_and_a_face_keeps_its_table() {
        let params = SphParams::default();
        let s = params.spacing_m;
        let table = WallTables::build(&params, 64);
        let corner = WallCornerTable::build(&params);
        let domain = DomainBox::tank(Vec3::ZERO, Vec3::splat(1.0));
        // On one face only: no correction.
        let (k, m) = (params.kernels(), params.particle_mass_kg());
        let face = domain_wall_terms(&domain, Vec3A::new(0.5, 0.5 * s, 0.5), &k, m, &table, &corner);
        assert_eq!(face.density_correction, 0.0);
        assert!(face.push.y > 0.0 && face.push.x == 0.0);
        // On the floor's edge with the x = 0 face: the wedge, about 3 % of ρ0, comes off.
        let edge = domain_wall_terms(
            &domain,
            Vec3A::new(0.5 * s, 0.5 * s, 0.5),
            &k,
            m,
            &table,
            &corner,
        );
        let share = -edge.density_correction / params.rest_density_kg_m3;
        assert!(share > 0.01 && share < 0.06, "{share}");
        // In the corner the octant goes back: less comes off than three edges' worth.
        let c = domain_wall_terms(&domain, Vec3A::splat(0.5 * s), &k, m, &table, &corner);
        let corner_share = -c.density_correction / params.rest_density_kg_m3;
        assert!(corner_share < 3.0 * share - 0.01, "{corner_share} vs {share}");
    }
}

