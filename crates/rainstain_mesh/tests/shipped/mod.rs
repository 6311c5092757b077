//! The shipped scenes' shapes, shared by this crate's tests.

use std::path::PathBuf;

use glam::{Vec2, Vec3};
use rainstain_mesh::{FacadeParams, LoadSettings, TriMesh, load_obj};

/// The default scene's facade (scenes/default.ron), as `scene_build` maps it.
pub fn shipped_sloped() -> FacadeParams {
    FacadeParams {
        width: 1.2,
        height: 1.6,
        thickness: 0.2,
        columns: 2,
        rows: 2,
        window: Vec2::new(0.3, 0.4),
        window_recess: 0.04,
        sill_depth: 0.03,
        sill_height: 0.03,
        sill_slope_deg: 10.0,
        window_bottom: Some(0.3),
        sill_overhang: 0.2 * 0.3,
        cornice: Vec2::new(0.05, 0.06),
        ledge: FacadeParams::default().ledge,
    }
}

/// `n` points uniformly in the box `lo..hi`, from a fixed stream (`seed` picks another).
#[allow(dead_code)]
pub fn points(lo: Vec3, hi: Vec3, n: usize, seed: u64) -> Vec<Vec3> {
    let mut s: u64 = 0x9E37_79B9_7F4A_7C15 ^ seed;
    let mut r = move || {
        s = s
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (s >> 40) as f32 / (1u64 << 24) as f32
    };
    (0..n)
        .map(|_| lo + (hi - lo) * Vec3::new(r(), r(), r()))
        .collect()
}

/// `../shared/models/<file>` (a bunny), placed as `scenes/bunny.ron` places it: 0.6 m high on
/// the ground. `None`, with a note, where the models are not beside the repository.
#[allow(dead_code)]
pub fn bunny(file: &str) -> Option<TriMesh> {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../../shared/models")
        .join(file);
    if !path.is_file() {
        eprintln!("skipping: ../shared/models not found");
        return None;
    }
    let settings = LoadSettings {
        merge: true,
        fit_into: Some((Vec3::new(-0.35, 0.0, -0.3), Vec3::new(0.35, 0.6, 0.3))),
        ..Default::default()
    };
    Some(load_obj(&path, &settings).unwrap().0.remove(0))
}
