//! The shipped scenes' shapes, shared by this crate's tests.

use glam::Vec2;
use rainstain_mesh::FacadeParams;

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
