//! The scene as it was run, self-contained, for `OUT/scene.ron` and checkpoints.

use rainstain_scene::{Scene, Shape};

/// The scene as it was run, self-contained: no base folder, mesh paths absolute (so
/// `rainstain render` and `--resume` find the meshes from anywhere).
pub fn scene_as_run(scene: &Scene) -> Scene {
    let mut saved = scene.clone();
    saved.base_dir = None;
    for object in &mut saved.objects {
        if let Shape::Mesh(m) = &mut object.shape {
            let abs = scene.resolve_path(&m.path);
            m.path = std::fs::canonicalize(&abs)
                .unwrap_or(abs)
                .display()
                .to_string();
        }
    }
    saved
}
