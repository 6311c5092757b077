//! No bleed through thin parts (issue 12 item 2): dust deposited along a path on the top of a
//! slab two dirt cells thick is not read, nor taken, on its underside, whatever the slab's
//! offset inside the grid.

use glam::Vec3;
use rainstain_dirt::{DirtVolume, Footprint, INSOLUBLE, surface_samples};
use rainstain_mesh::box_mesh;

#[test]
fn a_slab_two_cells_thick_keeps_its_sides_apart() {
    let cell = 0.0025f32;
    for offset in [0.0f32, 0.25, 0.5, 0.8] {
        let y0 = 0.05 + offset * cell;
        let (lo, hi) = (
            Vec3::new(0.0, y0, 0.0),
            Vec3::new(0.1, y0 + 2.0 * cell, 0.1),
        );
        let slab = box_mesh(lo, hi);
        let mut v = DirtVolume::around_mesh(&slab, 0.01, cell).unwrap();
        let dust = v.ensure_channel(INSOLUBLE);
        let samples = surface_samples(&slab, cell);
        v.splat_surface_area(samples.iter().map(|s| (s.point, s.area_m2)));
        // A particle sliding 3 cm across the middle of the top face, 1 cm wide.
        let path = Footprint::swept(
            Vec3::new(0.035, hi.y, 0.05),
            Vec3::new(0.065, hi.y, 0.05),
            Vec3::Y,
            0.01,
        );
        let put = v.deposit_over(dust, &path, 1e-6);
        assert!((v.total_kg(dust) - put).abs() < 1e-18 && put > 0.0);
        let top = v.surface_density_kg_m2(dust, Vec3::new(0.05, hi.y, 0.05), Vec3::Y);
        let under = v.surface_density_kg_m2(dust, Vec3::new(0.05, lo.y, 0.05), -Vec3::Y);
        // 1 µg over about 4 cm × 1 cm: a few mg/m² on top.
        assert!(top > 1e-3, "offset {offset}: top {top:e}");
        assert!(
            under <= 1e-6 * top,
            "offset {offset}: {under:e} bled through ({top:e} on top)"
        );
        // Water sliding along the underside takes nothing of it.
        let below = Footprint::swept(
            Vec3::new(0.035, lo.y, 0.05),
            Vec3::new(0.065, lo.y, 0.05),
            -Vec3::Y,
            0.01,
        );
        assert!(v.footprint_density_kg_m2(dust, &below) <= 1e-6 * top);
        assert!(v.take_over(dust, &below, 1e-6) <= 1e-6 * put);
    }
}
