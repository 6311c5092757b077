//! The Stanford bunny (about 70k triangles) at 1024 px: timing and a sanity check.
//! Run with `cargo test --release -p rainstain_output --test bunny -- --ignored --nocapture`.

use std::time::Instant;

use glam::Vec3;
use rainstain_mesh::TriMesh;
use rainstain_output::{Camera, DirtPalette, VertexChannel, render, write_png};

const BUNNY: &str = "/work/shared/models/stanford-bunny.obj";

fn load(path: &str) -> Option<TriMesh> {
    let (models, _) = tobj::load_obj(
        path,
        &tobj::LoadOptions {
            triangulate: true,
            single_index: true,
            ..Default::default()
        },
    )
    .ok()?;
    let mut mesh = TriMesh::default();
    for m in models {
        let base = mesh.positions.len() as u32;
        mesh.positions.extend(
            m.mesh
                .positions
                .chunks_exact(3)
                .map(|p| Vec3::new(p[0], p[1], p[2])),
        );
        mesh.triangles.extend(
            m.mesh
                .indices
                .chunks_exact(3)
                .map(|t| [t[0] + base, t[1] + base, t[2] + base]),
        );
    }
    Some(mesh)
}

#[test]
#[ignore]
fn bunny_1024() {
    let Some(mesh) = load(BUNNY) else {
        eprintln!("{BUNNY} not found, skipping");
        return;
    };
    let (lo, hi) = mesh.bounds();
    // Dirt: more towards the bottom, as a stand-in for a run's result.
    let ins: Vec<f64> = mesh
        .positions
        .iter()
        .map(|p| ((hi.y - p.y) / (hi.y - lo.y)) as f64)
        .collect();
    let ch = [VertexChannel {
        name: "insoluble".into(),
        kg_m2: ins,
    }];
    let colours = DirtPalette::default().vertex_colours(&ch, mesh.positions.len());
    let cam = Camera::three_quarter(lo, hi);
    let _warm = render(&[(&mesh, &colours)], &cam, 256, 256).unwrap();
    let mut best = f64::INFINITY;
    let mut img = None;
    for _ in 0..3 {
        let t = Instant::now();
        img = Some(render(&[(&mesh, &colours)], &cam, 1024, 1024).unwrap());
        best = best.min(t.elapsed().as_secs_f64());
    }
    let img = img.unwrap();
    println!(
        "bunny: {} triangles, 1024x1024 with 2x2 supersampling: best of 3 {:.1} ms ({} rayon threads)",
        mesh.triangles.len(),
        best * 1e3,
        rayon::current_num_threads()
    );
    let path = std::env::temp_dir().join("rainstain_bunny.png");
    write_png(&path, &img).unwrap();
    println!("wrote {}", path.display());
    let centre = img.get(512, 512).unwrap();
    assert!(centre[0] > 40, "the bunny covers the centre: {centre:?}");
}
