//! Automatic UVs of the project's test models (`../shared/models`, skipped when missing): no
//! texel is claimed by two triangles at the default 2048² texture with its 8-texel gutter.
//! The closed bunny's base once folded over itself (2,282 texels claimed twice).

use std::path::Path;
use std::time::Instant;

use rainstain_mesh::{LoadSettings, load_obj};
use rainstain_output::{
    DEFAULT_CREASE_DEG, auto_uvs, open_edge_count, uv_overlap, weld_for_export,
};

fn unwrap_without_overlap(file: &str) {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../../shared/models")
        .join(file);
    if !path.exists() {
        eprintln!("SKIPPED: {} is missing", path.display());
        return;
    }
    let (mut meshes, _) = load_obj(&path, &LoadSettings::default()).unwrap();
    let mut mesh = meshes.remove(0);
    mesh.uvs = None;
    let welded = weld_for_export(&mesh, DEFAULT_CREASE_DEG);
    let t = Instant::now();
    let m = auto_uvs(&welded, 2048, 8).unwrap();
    let overlap = uv_overlap(&m, 2048);
    eprintln!(
        "{file}: {} triangles, {} vertices unwrapped in {:.2} s, {} texels claimed twice",
        m.triangles.len(),
        m.positions.len(),
        t.elapsed().as_secs_f64(),
        overlap.texels
    );
    assert!(
        overlap.is_clean(),
        "{} texels claimed twice",
        overlap.texels
    );
    assert_eq!(open_edge_count(&m), open_edge_count(&welded));
}

#[test]
fn the_closed_bunny_unwraps_without_overlap() {
    unwrap_without_overlap("stanford-bunny-closed.obj");
}

#[test]
fn spot_unwraps_without_overlap() {
    unwrap_without_overlap("spot.obj");
}
