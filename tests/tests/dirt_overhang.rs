//! The underside of an overhang (the lower half of a sphere) that water runs along gets soluble
//! stain comparable to the top of the same path: the surface-point deposit fixes the paper's
//! under-dirtied downward faces (§5).

mod dirt_common;

use dirt_common::*;
use glam::Vec3;
use rainstain_dirt::{DirtVolume, SOLUBLE};
use rainstain_mesh::uv_sphere;

/// Soluble kg in the voxels of the path side (x > 0) whose direction from the centre has a
/// vertical component in `[lo, hi]`, within `shell` metres of the surface.
fn band(v: &DirtVolume, centre: Vec3, radius: f32, lo: f32, hi: f32) -> f64 {
    let c = v.channel_index(SOLUBLE).unwrap();
    let shell = 1.5 * v.voxel_size_m;
    v.stored_voxels(c)
        .filter(|(at, _)| {
            let r = v.voxel_centre(at.x, at.y, at.z) - centre;
            let n = r.normalize_or_zero();
            r.x > 0.0 && (r.length() - radius).abs() < shell && n.y >= lo && n.y <= hi
        })
        .map(|(_, kg)| kg)
        .sum()
}

#[test]
fn underside_of_an_overhang_is_stained_like_its_top() {
    let mut app = app(10000.0, 0.005);
    let world = app.world_mut();
    world.insert_resource(rainstain_sph::DomainBox::open(
        Vec3::new(-0.3, -0.1, -0.3),
        Vec3::new(0.3, 0.5, 0.3),
    ));
    let (centre, radius) = (Vec3::new(0.0, 0.15, 0.0), 0.1);
    let sphere = spawn_mesh_wall(world, uv_sphere(centre, radius, 48), 0.005);
    spawn_drip(
        world,
        Vec3::new(0.02, 0.27, -0.01),
        Vec3::new(0.04, 0.27, 0.01),
        40.0,
        1.0,
    );
    // 2.6 s: with the wall drag the water needs about a second to reach the underside, which
    // then gathers stain for as long as the top did before.
    let report = run_checked(world, 2.6);
    let v = world.get::<DirtVolume>(sphere).unwrap();
    let top = band(v, centre, radius, 0.2, 0.8);
    let under = band(v, centre, radius, -0.8, -0.2);
    println!("report {report:?}");
    println!(
        "soluble: top of the path {top:.4e} kg, underside {under:.4e} kg, ratio {:.3}",
        under / top
    );
    assert!(top > 0.0 && under > 0.0);
    assert!(
        under / top > 0.5 && under / top < 2.0,
        "ratio {}",
        under / top
    );
    assert_eq!(report.soluble_decreases, 0);
}
