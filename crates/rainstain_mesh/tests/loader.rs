//! OBJ loading: good files, every error, degenerate triangles, merge, UVs, garbage.

use std::io::Write;
use std::path::PathBuf;

use glam::Vec3;
use rainstain_mesh::{LoadSettings, MeshError, MeshTransform, load_obj, load_obj_bytes};

fn write(text: &[u8]) -> (tempfile::TempDir, PathBuf) {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("test.obj");
    std::fs::File::create(&path)
        .unwrap()
        .write_all(text)
        .unwrap();
    (dir, path)
}

const TWO_OBJECTS: &str = "\
o first
v 0 0 0
v 1 0 0
v 0 1 0
vt 0 0
vt 1 0
vt 0 1
f 1/1 2/2 3/3
o second
v 0 0 1
v 1 0 1
v 1 1 1
v 0 1 1
f 4 5 6 7
";

#[test]
fn loads_objects_separately_and_merged() {
    let (_d, path) = write(TWO_OBJECTS.as_bytes());
    let (meshes, report) = load_obj(&path, &LoadSettings::default()).unwrap();
    assert_eq!(meshes.len(), 2);
    assert_eq!(meshes[0].name, "first");
    assert_eq!(meshes[0].triangles.len(), 1);
    assert!(meshes[0].uvs.as_ref().is_some_and(|u| u.len() == 3));
    // The quad is triangulated (tobj's default would not).
    assert_eq!(meshes[1].triangles.len(), 2);
    assert!(meshes[1].uvs.is_none());
    assert_eq!(report.degenerate_dropped, 0);

    let merged = LoadSettings {
        merge: true,
        ..Default::default()
    };
    let (meshes, report) = load_obj(&path, &merged).unwrap();
    assert_eq!(meshes.len(), 1);
    assert_eq!(meshes[0].name, "test");
    assert_eq!(meshes[0].triangles.len(), 3);
    assert_eq!(meshes[0].positions.len(), 7);
    assert!(report.warnings.iter().any(|w| w.contains("UVs dropped")));
}

#[test]
fn missing_file() {
    let err = load_obj("/definitely/not/here.obj", &LoadSettings::default()).unwrap_err();
    assert!(matches!(err, MeshError::Missing { .. }), "{err}");
    assert!(err.to_string().contains("/definitely/not/here.obj"));
}

#[test]
fn unparseable() {
    let (_d, path) = write(b"v 0 0 0\nv 1 zero 0\nv 0 1 0\nf 1 2 3\n");
    let err = load_obj(&path, &LoadSettings::default()).unwrap_err();
    assert!(matches!(err, MeshError::Parse { .. }), "{err}");
    let msg = err.to_string();
    assert!(msg.contains("test.obj") && msg.contains("parse"), "{msg}");
}

#[test]
fn no_triangles() {
    let (_d, path) = write(b"# nothing\nv 0 0 0\nv 1 0 0\n");
    let err = load_obj(&path, &LoadSettings::default()).unwrap_err();
    assert!(matches!(err, MeshError::NoTriangles { .. }), "{err}");
    assert!(err.to_string().contains("test.obj"));
}

#[test]
fn only_degenerate_triangles_is_no_triangles() {
    let (_d, path) = write(b"v 0 0 0\nv 1 0 0\nv 2 0 0\nf 1 2 3\nf 1 1 2\n");
    let err = load_obj(&path, &LoadSettings::default()).unwrap_err();
    assert!(
        matches!(err, MeshError::NoTriangles { degenerate: 2, .. }),
        "{err}"
    );
}

#[test]
fn degenerate_triangles_are_dropped_and_reported() {
    let (_d, path) = write(b"v 0 0 0\nv 1 0 0\nv 0 1 0\nv 2 0 0\nf 1 2 3\nf 1 2 4\n");
    let (meshes, report) = load_obj(&path, &LoadSettings::default()).unwrap();
    assert_eq!(meshes[0].triangles.len(), 1);
    assert_eq!(report.degenerate_dropped, 1);
    assert!(report.warnings[0].contains("test.obj"));
}

#[test]
fn non_finite_vertex_is_named_one_based() {
    for bad in ["nan", "inf", "-inf", "1e39"] {
        let text = format!("v 0 0 0\nv 1 0 0\nv 0 {bad} 0\nf 1 2 3\n");
        let (_d, path) = write(text.as_bytes());
        let err = load_obj(&path, &LoadSettings::default()).unwrap_err();
        assert!(
            matches!(err, MeshError::NonFiniteVertex { vertex: 3, .. }),
            "{bad}: {err}"
        );
        assert!(err.to_string().contains("vertex 3"));
    }
}

#[test]
fn out_of_range_index() {
    let (_d, path) = write(b"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 9\n");
    let err = load_obj(&path, &LoadSettings::default()).unwrap_err();
    // tobj itself rejects it (FaceVertexOutOfBounds); either variant names the file.
    assert!(
        matches!(
            err,
            MeshError::Parse { .. } | MeshError::IndexOutOfRange { .. }
        ),
        "{err}"
    );
    assert!(err.to_string().contains("test.obj"), "{err}");
}

#[test]
fn transform_overflow_is_an_error_not_a_panic() {
    let (_d, path) = write(b"v 0 0 0\nv 1e30 0 0\nv 0 1 0\nf 1 2 3\n");
    let s = LoadSettings {
        transform: Some(MeshTransform {
            scale: Vec3::splat(1e9),
            ..Default::default()
        }),
        ..Default::default()
    };
    let err = load_obj(&path, &s).unwrap_err();
    assert!(
        matches!(err, MeshError::NonFiniteAfterTransform { vertex: 2, .. }),
        "{err}"
    );
}

#[test]
fn huge_scale_and_fit() {
    let (_d, path) =
        write(b"v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n");
    let s = LoadSettings {
        transform: Some(MeshTransform {
            scale: Vec3::splat(1e9),
            ..Default::default()
        }),
        fit_into: Some((Vec3::new(-1.0, 0.0, -1.0), Vec3::new(1.0, 4.0, 1.0))),
        ..Default::default()
    };
    let (meshes, _) = load_obj(&path, &s).unwrap();
    let (lo, hi) = meshes[0].bounds();
    assert!(
        (lo - Vec3::new(-1.0, 0.0, -1.0)).abs().max_element() < 1e-5,
        "{lo}"
    );
    assert!(
        (hi - Vec3::new(1.0, 2.0, 1.0)).abs().max_element() < 1e-5,
        "{hi}"
    );
}

#[test]
fn garbage_never_panics() {
    let mut seed = 0x1234_5678_u32;
    let mut next = || {
        seed ^= seed << 13;
        seed ^= seed >> 17;
        seed ^= seed << 5;
        seed
    };
    let samples: Vec<Vec<u8>> = (0..200)
        .map(|n| {
            if n % 2 == 0 {
                (0..(next() % 300)).map(|_| next() as u8).collect()
            } else {
                // Plausible-looking OBJ soup.
                let words = [
                    "v", "f", "vt", "o", "g", "1", "-1", "0", "1e38", "nan", "/", "\n", " ", "3/",
                    "99", "-7",
                ];
                (0..(next() % 80))
                    .flat_map(|_| {
                        let w = words[(next() as usize) % words.len()];
                        format!("{w} ").into_bytes()
                    })
                    .collect()
            }
        })
        .collect();
    for bytes in samples {
        let _ = load_obj_bytes(
            &bytes,
            std::path::Path::new("fuzz.obj"),
            &LoadSettings::default(),
        );
    }
}
