//! Property tests (proptest) of the input paths: no input, however hostile, panics the scene
//! parser, the mesh loader or the SDF builder; and whatever parses, validates or is refused
//! with a message.

use std::path::Path;

use proptest::prelude::*;
use rainstain_mesh::{LoadSettings, SdfGrid, SdfSettings, load_obj_bytes};
use rainstain_scene::Scene;

/// Pieces of scene syntax, so the generator reaches past the first token.
fn scene_text() -> impl Strategy<Value = String> {
    let token = prop_oneof![
        Just("(".to_string()),
        Just(")".to_string()),
        Just("[".to_string()),
        Just("]".to_string()),
        Just(",".to_string()),
        Just(":".to_string()),
        Just("sph".to_string()),
        Just("spacing_m".to_string()),
        Just("domain".to_string()),
        Just("min".to_string()),
        Just("objects".to_string()),
        Just("Mesh(path: \"x.obj\")".to_string()),
        Just("Rain".to_string()),
        Just("emitters".to_string()),
        Just("NaN".to_string()),
        Just("inf".to_string()),
        Just("1e39".to_string()),
        Just("-0.0".to_string()),
        any::<f32>().prop_map(|f| f.to_string()),
        any::<i64>().prop_map(|i| i.to_string()),
        "[a-z_]{1,12}",
        "\"[^\"]{0,8}\"",
    ];
    prop::collection::vec(token, 0..40).prop_map(|v| v.join(" "))
}

fn obj_text() -> impl Strategy<Value = String> {
    let line = prop_oneof![
        (any::<f32>(), any::<f32>(), any::<f32>()).prop_map(|(a, b, c)| format!("v {a} {b} {c}")),
        (-5i64..20, -5i64..20, -5i64..20).prop_map(|(a, b, c)| format!("f {a} {b} {c}")),
        (0i64..9, 0i64..9).prop_map(|(a, b)| format!("f {a} {b}")),
        Just("o part".to_string()),
        Just("vt 0.5 0.5".to_string()),
        Just("f 1/1 2/2 3/3".to_string()),
        "[ -~]{0,20}",
    ];
    prop::collection::vec(line, 0..30).prop_map(|v| v.join("\n"))
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 400, ..ProptestConfig::default() })]

    #[test]
    fn the_scene_parser_never_panics(text in scene_text()) {
        if let Ok(scene) = Scene::from_str(&text, "fuzz.ron") {
            let _ = scene.validate();
        }
    }

    #[test]
    fn the_scene_parser_never_panics_on_bytes(bytes in prop::collection::vec(any::<u8>(), 0..200)) {
        let text = String::from_utf8_lossy(&bytes);
        if let Ok(scene) = Scene::from_str(&text, "fuzz.ron") {
            let _ = scene.validate();
        }
    }

    #[test]
    fn overrides_never_panic(path in "[a-z_.0-9]{0,30}", value in scene_text()) {
        let mut scene = Scene::default_scene();
        let _ = scene.apply_override(&format!("{path}={value}"));
    }

    #[test]
    fn meshes_load_or_fail_with_the_file_name(text in obj_text(), scale in prop_oneof![Just(1.0f32), Just(1e9), Just(1e-9)]) {
        let path = Path::new("fuzz_mesh.obj");
        match load_obj_bytes(text.as_bytes(), path, &LoadSettings { merge: true, ..Default::default() }) {
            Ok((meshes, _)) => {
                for mut m in meshes {
                    for p in &mut m.positions {
                        *p *= scale;
                    }
                    let settings = SdfSettings { max_nodes: 12, margin_m: 0.1 * scale, ..Default::default() };
                    let _ = SdfGrid::build(&m, &settings);
                }
            }
            Err(e) => prop_assert!(e.to_string().contains("fuzz_mesh.obj"), "{}", e),
        }
    }
}
