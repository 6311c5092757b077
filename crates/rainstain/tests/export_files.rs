//! The exported files as an artist gets them: the default facade and spot (a mesh with UVs),
//! with dust laid as the insoluble model lays it, written by `write_outputs` and read back with
//! the `gltf` crate; the Khronos validator checks every `.glb` where it is installed
//! (`npm ci` in `tools/gltf-validator`), and the test says when it skips it.

use std::path::{Path, PathBuf};
use std::process::Command;

use rainstain::export::{dirty_surface, paint_surface, palette_for, write_outputs};
use rainstain::scene_build::object_meshes;
use rainstain_dirt::DirtVolume;
use rainstain_mesh::TriMesh;
use rainstain_output::{open_edge_count, uv_overlap, weld_for_export};
use rainstain_scene::Scene;

/// Dust on the faces looking up, `base · (n·y)²` kg/m², plus a vertical streak at x ∈ [0, 0.05],
/// deposited at surface points through the volume's stencil as the dirt models do.
fn dusty_volume(mesh: &TriMesh, voxel_m: f32) -> DirtVolume {
    let mut v = DirtVolume::around_mesh(mesh, 2.0 * voxel_m, voxel_m).unwrap();
    let c = v.ensure_channel("insoluble");
    let step = 0.25 * voxel_m;
    for t in 0..mesh.triangles.len() {
        let [a, b, p] = mesh.triangle(t);
        let normal = (b - a).cross(p - a).normalize_or_zero();
        let longest = (b - a).length().max((p - b).length()).max((a - p).length());
        let n = ((longest / step).ceil() as u32).max(1);
        let share = 0.5 * mesh.double_area(t) / f64::from(n * n);
        let (e1, e2) = ((b - a) / n as f32, (p - a) / n as f32);
        for j in 0..n {
            for i in 0..(n - j) {
                let q = a + e1 * (i as f32 + 1.0 / 3.0) + e2 * (j as f32 + 1.0 / 3.0);
                let up = f64::from(normal.y.max(0.0)).powi(2);
                let streak = if (0.0..0.05).contains(&q.x) {
                    0.01
                } else {
                    0.0
                };
                v.deposit_at(c, q, (0.05 * up + streak) * share);
            }
        }
    }
    v
}

fn write(scene: &Scene, mesh: &TriMesh, dir: &Path) -> Vec<PathBuf> {
    let voxel = mesh_voxel(mesh);
    let surface = dirty_surface(mesh, dusty_volume(mesh, voxel), scene.outputs.dense_mesh).unwrap();
    write_outputs(scene, dir, &[surface], &palette_for(scene)).unwrap()
}

/// About the default scene's dirt voxel: the longest side over 64.
fn mesh_voxel(mesh: &TriMesh) -> f32 {
    let (lo, hi) = mesh.bounds();
    (hi - lo).max_element() / 64.0
}

/// Runs the Khronos validator on `glb`; `None` when it is not installed.
fn khronos_validator(glb: &Path) -> Option<serde_json::Value> {
    let tool = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../tools/gltf-validator");
    if !tool.join("node_modules/gltf-validator").is_dir() {
        eprintln!(
            "SKIPPED the Khronos glTF validator: not installed (cd tools/gltf-validator && npm ci)"
        );
        return None;
    }
    let out = match Command::new("node")
        .arg(tool.join("validate.mjs"))
        .arg(glb)
        .output()
    {
        Ok(o) => o,
        Err(e) => {
            eprintln!("SKIPPED the Khronos glTF validator: node does not run ({e})");
            return None;
        }
    };
    let text = String::from_utf8_lossy(&out.stdout);
    Some(serde_json::from_str(text.trim()).unwrap_or_else(|e| panic!("{e}: {text}")))
}

fn check_glb(glb: &Path, expect_texture: bool) -> usize {
    let (doc, buffers, images) = gltf::import(glb).unwrap();
    let prim = doc.meshes().next().unwrap().primitives().next().unwrap();
    let reader = prim.reader(|b| Some(&buffers[b.index()]));
    let vertices = reader.read_positions().unwrap().count();
    assert!(reader.read_normals().is_some());
    let has_uv = reader.read_tex_coords(0).is_some();
    let base = doc
        .materials()
        .next()
        .unwrap()
        .pbr_metallic_roughness()
        .base_color_texture();
    assert_eq!(has_uv, expect_texture);
    assert_eq!(base.is_some(), expect_texture, "base colour texture");
    assert_eq!(images.is_empty(), !expect_texture);
    if let Some(report) = khronos_validator(glb) {
        eprintln!("{report}");
        assert_eq!(report["errors"], 0, "{report}");
        assert_eq!(report["warnings"], 0, "{report}");
    }
    vertices
}

#[test]
fn the_default_facade_exports_its_own_topology_compactly() {
    let scene = Scene::default_scene();
    let mesh = object_meshes(&scene).unwrap().remove(0);
    let dir = tempfile::tempdir().unwrap();
    let files = write(&scene, &mesh, dir.path());
    let glb = dir.path().join("dirt.glb");
    assert!(files.contains(&glb));
    let size = std::fs::metadata(&glb).unwrap().len();
    eprintln!("facade dirt.glb: {size} bytes");
    assert!(size < 5 << 20, "{size} bytes");
    // The facade has no UVs of its own: it gets automatic ones, and the textures.
    let vertices = check_glb(&glb, true);
    // The input's triangles, with at most three corners each (welded: far fewer).
    eprintln!(
        "facade: {vertices} vertices, {} triangles",
        mesh.triangles.len()
    );
    assert!(vertices <= 3 * mesh.triangles.len(), "{vertices} vertices");
    for f in [
        "facade_mask_insoluble.png",
        "facade_mask_insoluble.exr",
        "facade_masks.json",
        "facade_uv.obj",
        "facade_dirt_texture.png",
    ] {
        assert!(
            files.contains(&dir.path().join(f)),
            "{f} missing from {files:?}"
        );
    }
    let sidecar: serde_json::Value =
        serde_json::from_slice(&std::fs::read(dir.path().join("facade_masks.json")).unwrap())
            .unwrap();
    let ins = &sidecar["channels"]["insoluble"];
    let (full, max) = (
        ins["full_scale_kg_m2"].as_f64().unwrap(),
        ins["max_kg_m2"].as_f64().unwrap(),
    );
    // Nothing clips, and the scale is the maximum rounded up to two digits. (The maximum is
    // under the up faces' 0.05 kg/m²: in the coarse volume the thin sills share their voxels
    // with their vertical faces, which dilutes the density read there.)
    assert!(
        full >= max && full <= 1.1 * max && max > 0.01,
        "{full} {max}"
    );
    // The GLB names its mesh as the files are named and carries the same full scale, so a
    // material can be built from the file alone.
    let g = gltf::Gltf::open(&glb).unwrap();
    assert_eq!(g.meshes().next().unwrap().name(), Some("facade"));
    let mat = g.materials().next().unwrap();
    let extras: serde_json::Value =
        serde_json::from_str(mat.extras().as_ref().unwrap().get()).unwrap();
    assert_eq!(extras["rainstain_mask_full_scale_kg_m2"]["insoluble"], full);
}

#[test]
fn the_quantized_facade_is_smaller_and_valid() {
    let mut scene = Scene::default_scene();
    scene.outputs.png = false;
    scene.outputs.texture_px = 512;
    let mesh = object_meshes(&scene).unwrap().remove(0);
    let plain = tempfile::tempdir().unwrap();
    write(&scene, &mesh, plain.path());
    scene.outputs.glb_quantized = true;
    let dir = tempfile::tempdir().unwrap();
    write(&scene, &mesh, dir.path());
    let glb = dir.path().join("dirt.glb");
    let bytes = std::fs::read(&glb).unwrap();
    // The gltf crate (1.4) refuses a required extension it does not know: read it unvalidated.
    let g = gltf::Gltf::from_slice_without_validation(&bytes).unwrap();
    let q = g.blob.as_ref().unwrap().len();
    let full = gltf::Gltf::from_slice(&std::fs::read(plain.path().join("dirt.glb")).unwrap())
        .unwrap()
        .blob
        .unwrap()
        .len();
    eprintln!("facade binary chunk: {full} bytes, {q} quantized");
    assert!(q < full, "{q} vs {full}");
    assert!(
        g.extensions_required()
            .any(|e| e == "KHR_mesh_quantization")
    );
    let prim = g.meshes().next().unwrap().primitives().next().unwrap();
    let pos = prim.get(&gltf::Semantic::Positions).unwrap();
    assert_eq!(pos.data_type(), gltf::accessor::DataType::U16);
    if let Some(report) = khronos_validator(&glb) {
        eprintln!("{report}");
        assert_eq!(report["errors"], 0, "{report}");
        assert_eq!(report["warnings"], 0, "{report}");
    }
}

#[test]
fn the_dense_remesh_is_watertight_where_the_input_is() {
    let mut scene = Scene::default_scene();
    scene.outputs.dense_mesh = true;
    scene.outputs.png = false;
    scene.outputs.uv_texture = false;
    let mesh = object_meshes(&scene).unwrap().remove(0);
    let surface = dirty_surface(&mesh, dusty_volume(&mesh, mesh_voxel(&mesh)), true).unwrap();
    assert!(surface.mesh.triangles.len() > 50 * mesh.triangles.len());
    assert_eq!(open_edge_count(&surface.mesh), open_edge_count(&mesh));
    let dir = tempfile::tempdir().unwrap();
    write_outputs(&scene, dir.path(), &[surface], &palette_for(&scene)).unwrap();
    check_glb(&dir.path().join("dirt.glb"), false);
}

#[test]
fn spot_keeps_its_uvs_and_gets_a_texture() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../../shared/models/spot.obj");
    if !path.exists() {
        eprintln!("SKIPPED: {} is missing", path.display());
        return;
    }
    let (mut meshes, _) =
        rainstain_mesh::load_obj(&path, &rainstain_mesh::LoadSettings::default()).unwrap();
    let mesh = meshes.remove(0);
    let mut scene = Scene::default_scene();
    scene.outputs.png = false;
    scene.outputs.texture_px = 512;
    let dir = tempfile::tempdir().unwrap();
    write(&scene, &mesh, dir.path());
    let vertices = check_glb(&dir.path().join("dirt.glb"), true);
    // Its own UVs hold a bake (no texel claimed twice), so they are kept; 10 triangles reach
    // past the square (u down to -0.052), which the warning says.
    let surface = dirty_surface(&mesh, dusty_volume(&mesh, mesh_voxel(&mesh)), false).unwrap();
    let painted = paint_surface(&surface, 512, &palette_for(&scene)).unwrap();
    assert!(!painted.automatic_uvs);
    assert_eq!(painted.mesh.uvs, surface.mesh.uvs);
    let note = painted.uv_note.unwrap_or_default();
    assert!(
        note.contains("10 of 5856 triangles have UVs outside"),
        "{note}"
    );
    // Welded: one vertex per distinct (position, UV) corner, plus the copies that keep
    // creases sharper than 40° crisp (5 % here).
    eprintln!(
        "spot: {vertices} vertices for {} (position, UV) pairs",
        mesh.positions.len()
    );
    assert!(
        vertices * 10 <= mesh.positions.len() * 11,
        "{vertices} vertices"
    );
}

#[test]
fn overlapping_uvs_are_replaced_by_automatic_ones() {
    // A 20 cm box whose six faces all map onto the whole UV square, as a tiling texture would.
    let cube = weld_for_export(
        &rainstain_mesh::box_mesh(glam::Vec3::ZERO, glam::Vec3::splat(0.2)),
        40.0,
    );
    let normals = cube.vertex_normals();
    let uvs = cube
        .positions
        .iter()
        .zip(&normals)
        .map(|(p, n)| {
            let q = *p / 0.2;
            match n.abs().max_position() {
                0 => glam::Vec2::new(q.y, q.z),
                1 => glam::Vec2::new(q.z, q.x),
                _ => glam::Vec2::new(q.x, q.y),
            }
        })
        .collect();
    let mut tiled = cube.clone();
    tiled.uvs = Some(uvs);
    // Five faces over the first, less the texel centres on the faces' diagonals.
    assert!(uv_overlap(&tiled, 512).texels > 5 * 511 * 511);
    let mut scene = Scene::default_scene();
    scene.outputs.png = false;
    scene.outputs.texture_px = 512;
    let surface = dirty_surface(&tiled, dusty_volume(&tiled, 0.01), false).unwrap();
    let painted = paint_surface(&surface, 512, &palette_for(&scene)).unwrap();
    assert!(painted.automatic_uvs);
    let note = painted.uv_note.clone().unwrap_or_default();
    assert!(note.contains("12 of 12 triangles share"), "{note}");
    assert!(uv_overlap(&painted.mesh, 512).is_clean());
    // What is written fits the automatic UVs: the OBJ and the GLB carry them.
    let dir = tempfile::tempdir().unwrap();
    write_outputs(&scene, dir.path(), &[surface], &palette_for(&scene)).unwrap();
    let (obj, _) = rainstain_mesh::load_obj(
        &dir.path().join("box_uv.obj"),
        &rainstain_mesh::LoadSettings::default(),
    )
    .unwrap();
    assert!(uv_overlap(&obj[0], 512).is_clean());
    check_glb(&dir.path().join("dirt.glb"), true);
    let (doc, buffers, _) = gltf::import(dir.path().join("dirt.glb")).unwrap();
    let prim = doc.meshes().next().unwrap().primitives().next().unwrap();
    let reader = prim.reader(|b| Some(&buffers[b.index()]));
    let glb_uvs: Vec<glam::Vec2> = reader
        .read_tex_coords(0)
        .unwrap()
        .into_f32()
        .map(|[u, v]| glam::Vec2::new(u, 1.0 - v))
        .collect();
    assert_eq!(Some(glb_uvs), painted.mesh.uvs);
}
