//! The domain box's wall faces as DFSPH sees them: Harada's tables per face (the core's), less
//! the wedge two perpendicular faces both count (`rainstain_wall`'s corner table, as the object
//! walls already subtract) and plus the octant three faces all count, with its gradient.
//!
//! Why the corner term matters here and not for the core: the per-face sum over-counts ρ by
//! about 3 % of ρ0 along each edge of the tank and 9 % in its corners, for water at rest. The
//! explicit solver answers with a gentle push; DFSPH removes any predicted excess within the
//! step, so it kicks edge particles at about (excess · spacing)/dt, some 1 m/s at dt = 1 ms, which
//! a column at rest never loses.

use glam::Vec3A;
use rainstain_sph::domain::for_each_near_face;
use rainstain_sph::wall_table::WallTables;
use rainstain_sph::{DomainBox, Kernels};
use rainstain_wall::WallCornerTable;

/// One particle's wall terms.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct WallTerms {
    /// What to add to the core's ρ (the core added Σ Z_rho): the wedges two faces both count
    /// taken off, the octant three faces all count put back, kg/m³ (≤ 0).
    pub density_correction: f32,
    /// ∇ of the walls' density Σ Z_rho − Σ wedges + octant at the particle, kg/m⁴ (it points
    /// into the walls): what the solves use as the walls' Σ m∇W, for the rate and, mirrored,
    /// for the push. Taking it from the density itself keeps the corners consistent: the
    /// faces' Z_press tables know nothing of the wedges, and with them the predicted rate of a
    /// corner particle was twice its measured change (the crate's consistency test).
    pub gradient: Vec3A,
}

/// Most faces within h of a particle (a box has six).
const MAX_FACES: usize = 6;

/// The walls' density at distances `faces` (axis, distance in metres), kg/m³.
fn walls_density(
    faces: &[(usize, f32)],
    kernels: &Kernels,
    mass_kg: f32,
    table: &WallTables,
    corner: &WallCornerTable,
) -> f32 {
    let mut sum = 0.0f32;
    for (a, &(axis_a, da)) in faces.iter().enumerate() {
        sum += table.z_rho(da);
        for &(axis_b, db) in &faces[a + 1..] {
            if axis_a != axis_b {
                // Opposite faces (the same axis) share no wedge.
                sum -= corner.overlap(da, db, 0.0);
            }
        }
    }
    // Three perpendicular faces (a corner of the box): inclusion–exclusion adds back the
    // octant of wall particles all three counted. Its lattice is fixed by the three distances,
    // and within h it holds a handful of points, so it is summed directly. (About 0.3 % of ρ0
    // for a particle at rest in the corner, which still reads 1.9 % under-dense: the pair table
    // averages the wedge along its edge, which a corner particle is not.)
    let mut d3 = [f32::INFINITY; 3];
    for &(axis, d) in faces {
        d3[axis] = d3[axis].min(d);
    }
    if d3.iter().all(|d| d.is_finite()) {
        sum += mass_kg * octant_sum(kernels, table.spacing_m, d3);
    }
    sum
}

/// The wall terms of a particle at `x` in `domain` (the core's kernels `kernels`, particle
/// mass `mass_kg`).
pub fn domain_wall_terms(
    domain: &DomainBox,
    x: Vec3A,
    kernels: &Kernels,
    mass_kg: f32,
    table: &WallTables,
    corner: &WallCornerTable,
) -> WallTerms {
    let h = kernels.h;
    let mut faces = [(0usize, 0.0f32, 0.0f32); MAX_FACES];
    let mut n = 0;
    for_each_near_face(domain, x, h, |axis, d, sign| {
        faces[n] = (axis, d, sign);
        n += 1;
    });
    let mut out = WallTerms::default();
    if n == 0 {
        return out;
    }
    let mut at = [(0usize, 0.0f32); MAX_FACES];
    for (k, &(axis, d, _)) in faces[..n].iter().enumerate() {
        at[k] = (axis, d);
    }
    let rho = |at: &[(usize, f32)]| walls_density(at, kernels, mass_kg, table, corner);
    let full = rho(&at[..n]);
    let per_face: f32 = at[..n].iter().map(|&(_, d)| table.z_rho(d)).sum();
    let largest = at[..n]
        .iter()
        .map(|&(_, d)| table.z_rho(d))
        .fold(0.0f32, f32::max);
    // As the object walls do: never below the nearest face's own share.
    out.density_correction = full.max(largest) - per_face;
    // Centred differences along each face's normal (a quarter of a table cell), one face's
    // distance at a time; at d < ε one-sided (the tables are flat inside the wall).
    let eps = h / 256.0;
    for k in 0..n {
        let (lo, hi) = ((at[k].1 - eps).max(0.0), at[k].1 + eps);
        let mut probe = at;
        probe[k].1 = hi;
        let up = rho(&probe[..n]);
        probe[k].1 = lo;
        let down = rho(&probe[..n]);
        let (axis, _, sign) = faces[k];
        // d grows along the inward normal n = sign·e_axis.
        out.gradient[axis] += sign * (up - down) / (hi - lo);
    }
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
        let face = domain_wall_terms(
            &domain,
            Vec3A::new(0.5, 0.5 * s, 0.5),
            &k,
            m,
            &table,
            &corner,
        );
        assert_eq!(face.density_correction, 0.0);
        let slope = (table.z_rho(0.6 * s) - table.z_rho(0.4 * s)) / (0.2 * s);
        assert!(face.gradient.x == 0.0 && face.gradient.z == 0.0);
        assert!(
            (face.gradient.y - slope).abs() < 0.05 * slope.abs(),
            "{face:?} {slope}"
        );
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
        // Leaving the edge along x (away from the x = 0 face) lowers the walls' density.
        assert!(edge.gradient.x < 0.0 && edge.gradient.y < 0.0);
        // In the corner the octant goes back: less comes off than three edges' worth.
        let c = domain_wall_terms(&domain, Vec3A::splat(0.5 * s), &k, m, &table, &corner);
        let corner_share = -c.density_correction / params.rest_density_kg_m3;
        assert!(
            corner_share < 3.0 * share && corner_share > 2.5 * share,
            "{corner_share} vs {share}"
        );
    }
}
