//! Fuzzed inputs: nasty scene files and meshes must give `Ok` or a clear `Err`, never a panic.
//!
//! A fixed corpus (empty, binary garbage, huge and tiny numbers, NaN and infinity, inverted
//! domains, truncations of the default scene, deep nesting, broken OBJ files) plus a few
//! thousand pseudo-random inputs from a seeded LCG, so that every run tries the same inputs.
//! Every call runs under `catch_unwind`; a panic fails the test and names the input.

use std::panic::{AssertUnwindSafe, catch_unwind};
use std::path::Path;

use glam::Vec3;
use rainstain::scene::Scene;
use rainstain_mesh::{LoadSettings, MeshTransform, SdfGrid, SdfSettings, load_obj_bytes};

/// Knuth's MMIX LCG; the high bits are the good ones.
struct Lcg(u64);

impl Lcg {
    fn next_u64(&mut self) -> u64 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        self.0
    }
    fn byte(&mut self) -> u8 {
        (self.next_u64() >> 56) as u8
    }
    fn below(&mut self, n: usize) -> usize {
        ((self.next_u64() >> 33) % n as u64) as usize
    }
    fn bytes(&mut self, max_len: usize) -> Vec<u8> {
        let n = self.below(max_len + 1);
        (0..n).map(|_| self.byte()).collect()
    }
    fn pick<'a>(&mut self, xs: &[&'a str]) -> &'a str {
        xs[self.below(xs.len())]
    }
}

/// Shows an input in a failure message (short and printable).
fn show(input: &[u8]) -> String {
    let head: Vec<u8> = input.iter().copied().take(160).collect();
    let mut s = format!("{:?}", String::from_utf8_lossy(&head));
    if input.len() > head.len() {
        s.push_str(&format!(" … ({} bytes)", input.len()));
    }
    s
}

/// Runs `f`, turning a panic into a readable failure that names the input.
fn no_panic<T>(what: &str, input: &[u8], f: impl FnOnce() -> T) -> T {
    match catch_unwind(AssertUnwindSafe(f)) {
        Ok(v) => v,
        Err(p) => {
            let msg = p
                .downcast_ref::<String>()
                .cloned()
                .or_else(|| p.downcast_ref::<&str>().map(|s| s.to_string()))
                .unwrap_or_default();
            panic!("{what} panicked on {}: {msg}", show(input))
        }
    }
}

/// What happened to one scene text.
#[derive(Debug, PartialEq)]
enum SceneOutcome {
    ParseError(String),
    Invalid(Vec<String>),
    Valid,
}

/// Parses and (if it parses) validates `text`; also tries a few overrides on a parsed scene.
fn scene_outcome(text: &str) -> SceneOutcome {
    let bytes = text.as_bytes();
    let parsed = no_panic("Scene::from_str", bytes, || {
        Scene::from_str(text, "fuzz.ron")
    });
    match parsed {
        Err(e) => {
            let msg = e.to_string();
            assert!(
                msg.starts_with("fuzz.ron"),
                "the parse error names the file: {msg:?} for {}",
                show(bytes)
            );
            SceneOutcome::ParseError(msg)
        }
        Ok(scene) => {
            let checked = no_panic("Scene::validate", bytes, || scene.validate());
            match checked {
                Ok(()) => SceneOutcome::Valid,
                Err(errors) => {
                    assert!(
                        !errors.is_empty(),
                        "an empty error list for {}",
                        show(bytes)
                    );
                    SceneOutcome::Invalid(errors.iter().map(|e| e.to_string()).collect())
                }
            }
        }
    }
}

fn default_ron() -> String {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../scenes/default.ron");
    std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

/// Inputs whose parse result does not matter, only that nothing panics.
fn garbage_corpus() -> Vec<Vec<u8>> {
    let mut v: Vec<Vec<u8>> = vec![
        b"".to_vec(),
        b" ".to_vec(),
        b"\n\n\n".to_vec(),
        b"\0".to_vec(),
        b"\0\0\0\0\0\0\0\0".to_vec(),
        b"\xff\xfe\xfd".to_vec(),
        b"\x89PNG\r\n\x1a\n\0\0\0\rIHDR".to_vec(),
        b"\xef\xbb\xbf(name: \"bom\")".to_vec(),
        b"(".to_vec(),
        b")".to_vec(),
        b"()".to_vec(),
        b"(,)".to_vec(),
        b"[]".to_vec(),
        b"{}".to_vec(),
        b"\"".to_vec(),
        b"\"unterminated".to_vec(),
        b"r#\"".to_vec(),
        b"/*".to_vec(),
        b"/* /* */".to_vec(),
        b"//".to_vec(),
        b"(name: \"\\u{d800}\")".to_vec(),
        b"(name: \"\\u{110000}\")".to_vec(),
        b"(name: \"\\x\")".to_vec(),
        b"(name: 'a')".to_vec(),
        b"(seed: 18446744073709551616)".to_vec(),
        b"(seed: -1)".to_vec(),
        b"(seed: 0x)".to_vec(),
        b"(seed: 1e400)".to_vec(),
        b"(threads: 99999999999999999999999)".to_vec(),
        b"(duration_s: 1e39)".to_vec(),
        b"(duration_s: 1e-45)".to_vec(),
        b"(duration_s: -0)".to_vec(),
        b"(duration_s: -0.0)".to_vec(),
        b"(duration_s: 1e-400)".to_vec(),
        b"(duration_s: 0x1p3)".to_vec(),
        b"(duration_s: 1_000)".to_vec(),
        b"(duration_s: .)".to_vec(),
        b"(duration_s: -)".to_vec(),
        b"(duration_s: e5)".to_vec(),
        b"(duration_s: 1e)".to_vec(),
        b"(duration_s: NaN)".to_vec(),
        b"(duration_s: inf)".to_vec(),
        b"(duration_s: -inf)".to_vec(),
        b"(duration_s: infinity)".to_vec(),
        b"(duration_s: nan)".to_vec(),
        b"(resolution: (sdf_nodes: 4294967296))".to_vec(),
        b"(resolution: (sdf_nodes: 0, dirt_cell_fraction: 1e-45))".to_vec(),
        b"(sph: (max_particles: 18446744073709551615))".to_vec(),
        b"(objects: [(shape: Box(min: [0, 0, 0], max: [0, 0, 0]))])".to_vec(),
        b"(objects: [(shape: Mesh(path: \"\"))])".to_vec(),
        b"(objects: [(shape: Mesh(path: \"/dev/null\"))])".to_vec(),
        b"(objects: [(shape: Mesh(path: \"\\0\"))])".to_vec(),
        b"(objects: [(shape: Sphere(centre: [0, 0, 0], radius_m: -1))])".to_vec(),
        b"(objects: [(shape: Nope())])".to_vec(),
        b"(objects: [(shape: ())])".to_vec(),
        b"(emitters: [Rain()])".to_vec(),
        b"(emitters: [Rain(intensity: MmPerHour(NaN))])".to_vec(),
        b"(emitters: [Rain(area_min: [1e39, 1e39], area_max: [-1e39, -1e39])])".to_vec(),
        b"(emitters: [Point(rate_drops_per_s: inf)])".to_vec(),
        b"(emitters: [Block(min: [0, 0, 0], max: [1e30, 1e30, 1e30])])".to_vec(),
        b"(dirt: [Insoluble(exponent_p: -inf), Soluble(concentration_kg_m3: NaN)])".to_vec(),
        b"(evaporation: LifetimeS(-0))".to_vec(),
        b"(cameras: [(eye: [0, 0, 0], target: [0, 0, 0])])".to_vec(),
        b"(outputs: (image_px: 0))".to_vec(),
        b"(outputs: (image_px: 4294967295))".to_vec(),
        b"(name: \"a\", name: \"b\")".to_vec(),
        b"(unknown_field: 1)".to_vec(),
        b"#![enable(unwrap_newtypes)] (name: \"x\")".to_vec(),
        b"#![enable(nonsense)] ()".to_vec(),
        b"#![".to_vec(),
        "(name: \"ünïcødé 🌧\")".as_bytes().to_vec(),
        "(name: \"\u{202e}\", duration_s: ١)".as_bytes().to_vec(),
    ];
    // Deeply nested brackets of every kind, and long flat lists.
    for depth in [64usize, 200, 1_000, 10_000, 100_000] {
        for (open, close) in [("[", "]"), ("(", ")"), ("{", "}"), ("Some(", ")")] {
            v.push(format!("{}{}", open.repeat(depth), close.repeat(depth)).into_bytes());
            v.push(open.repeat(depth).into_bytes());
            v.push(format!("(objects: {})", open.repeat(depth)).into_bytes());
            v.push(
                format!(
                    "(domain: (min: {}0{}))",
                    open.repeat(depth),
                    close.repeat(depth)
                )
                .into_bytes(),
            );
        }
    }
    v.push(format!("(objects: [{}])", "(),".repeat(10_000)).into_bytes());
    v.push(format!("(name: \"{}\")", "x".repeat(1 << 20)).into_bytes());
    v.push(format!("(seed: {})", "9".repeat(100_000)).into_bytes());
    v.push(format!("(duration_s: 0.{}1)", "0".repeat(100_000)).into_bytes());
    v
}

#[test]
fn scene_parser_survives_garbage() {
    for input in garbage_corpus() {
        let text = String::from_utf8_lossy(&input);
        let _ = scene_outcome(&text);
    }
}

#[test]
fn scene_parser_survives_random_bytes() {
    let mut rng = Lcg(0x5eed_0001);
    let alphabet: &[u8] = b"()[]{},:\"'#!-+.0123456789eE_ \n\tabcdefghijklmnopqrstuvwxyzNIS\\/*";
    for i in 0..20_000 {
        let bytes = if i % 2 == 0 {
            rng.bytes(200)
        } else {
            // Bytes from RON's own alphabet reach deeper into the parser.
            let n = rng.below(300);
            (0..n)
                .map(|_| alphabet[rng.below(alphabet.len())])
                .collect()
        };
        let text = String::from_utf8_lossy(&bytes);
        let _ = scene_outcome(&text);
    }
}

/// Random edits of the default scene: every outcome is fine as long as nothing panics. A few
/// valid mutants are built into apps and stepped.
#[test]
fn scene_parser_survives_mutations_of_the_default_scene() {
    let base = default_ron().into_bytes();
    let mut rng = Lcg(0x5eed_0002);
    let tokens = [
        "NaN",
        "inf",
        "-inf",
        "1e39",
        "-1e39",
        "1e-45",
        "-0",
        "0",
        "-1",
        "[",
        "]",
        "(",
        ")",
        ",",
        "\"",
        "Some(",
        "None",
        "1e400",
        "18446744073709551616",
        "",
        ":",
    ];
    let mut valid = 0;
    for _ in 0..3000 {
        let mut bytes = base.clone();
        for _ in 0..1 + rng.below(3) {
            let at = rng.below(bytes.len());
            match rng.below(3) {
                0 => {
                    let end = (at + 1 + rng.below(8)).min(bytes.len());
                    bytes.drain(at..end);
                }
                1 => bytes[at] = rng.byte(),
                _ => {
                    let t = rng.pick(&tokens).as_bytes();
                    bytes.splice(at..at, t.iter().copied());
                }
            }
        }
        let text = String::from_utf8_lossy(&bytes);
        if scene_outcome(&text) == SceneOutcome::Valid {
            valid += 1;
            // A few valid mutants are built into apps too, at the coarsest SDF.
            if valid <= 12 {
                let mut scene = Scene::from_str(&text, "fuzz.ron").unwrap();
                scene.resolution.sdf_nodes = Some(rainstain::scene::MIN_SDF_NODES);
                let built = no_panic("build_app", text.as_bytes(), || {
                    rainstain::build_app(&scene)
                });
                if let Ok(mut app) = built {
                    no_panic("rainstain::step", text.as_bytes(), || {
                        for _ in 0..3 {
                            if rainstain::step(app.world_mut()).is_err() {
                                break;
                            }
                        }
                    });
                }
            }
        }
    }
    // Most single edits land in comments or leave a valid scene; some must still parse.
    assert!(
        valid > 0,
        "no mutated scene was valid: the harness is broken"
    );
}

#[test]
fn truncated_default_scene_never_panics() {
    let text = default_ron();
    assert!(
        matches!(scene_outcome(&text), SceneOutcome::Valid),
        "the default scene is valid"
    );
    let mut cut = 0;
    while cut < text.len() {
        let mut at = cut;
        while !text.is_char_boundary(at) {
            at -= 1;
        }
        let outcome = scene_outcome(&text[..at]);
        // Cutting the closing parenthesis off can never leave a complete scene.
        assert!(
            matches!(outcome, SceneOutcome::ParseError(_)),
            "truncated at byte {at}: {outcome:?}"
        );
        cut += 97;
    }
}

fn invalid_errors(text: &str) -> Vec<String> {
    match scene_outcome(text) {
        SceneOutcome::Invalid(errors) => errors,
        other => panic!("expected validation to reject {text:?}, got {other:?}"),
    }
}

#[test]
fn validation_rejects_bad_numbers_and_inverted_domains() {
    // The domain turned inside out, on one axis and on all three.
    for text in [
        "(domain: (min: [1, 1, 1], max: [0, 0, 0]))",
        "(domain: (min: [-1, 2, -1], max: [1, 1, 1]))",
        "(domain: (min: [0, 0, 0], max: [0, 1, 1]))",
    ] {
        let errors = invalid_errors(text);
        assert!(
            errors.iter().any(|e| e.contains("domain")),
            "{text}: {errors:?}"
        );
    }
    // NaN and infinities, wherever they are.
    for (text, field) in [
        ("(duration_s: NaN)", "duration_s"),
        ("(duration_s: inf)", "duration_s"),
        ("(duration_s: -inf)", "duration_s"),
        ("(domain: (min: [NaN, 0, 0], max: [1, 1, 1]))", "domain"),
        ("(domain: (min: [0, 0, 0], max: [inf, 1, 1]))", "domain"),
        ("(sph: (spacing_m: NaN))", "sph.spacing_m"),
        ("(sph: (support_radius_m: inf))", "sph.support_radius_m"),
        ("(ground: (height_m: NaN))", "ground"),
    ] {
        let errors = invalid_errors(text);
        assert!(
            errors.iter().any(|e| e.contains(field)),
            "{text}: expected an error naming `{field}`, got {errors:?}"
        );
    }
    // Numbers at the edges of f32: 1e39 overflows to infinity, 1e-45 and -0 are no durations.
    for text in [
        "(duration_s: 1e39)",
        "(duration_s: 1e-46)",
        "(duration_s: -0)",
        "(duration_s: -0.0)",
    ] {
        match scene_outcome(text) {
            SceneOutcome::Valid => panic!("{text} was accepted"),
            SceneOutcome::ParseError(_) | SceneOutcome::Invalid(_) => {}
        }
    }
    // A spacing of 1e-45 m passes `Scene::validate` (it is > 0 and < h) but h / spacing = 2e43
    // cannot be simulated: building the app must refuse it (`SphParams::validate` does).
    let scene = Scene::from_str("(sph: (spacing_m: 1e-45))", "fuzz.ron").unwrap();
    let built = no_panic("build_app", b"(sph: (spacing_m: 1e-45))", || {
        rainstain::build_app(&scene)
    });
    let e = built.expect_err("a spacing of 1e-45 m builds no app");
    assert!(
        e.to_string().contains("spacing_m") || e.to_string().contains("support_radius_m"),
        "{e}"
    );
    // The default scene with its domain inverted and a NaN: both reported.
    let mut scene = Scene::from_str(&default_ron(), "default.ron").unwrap();
    scene.domain.min = [2.0; 3];
    scene.duration_s = f32::NAN;
    let errors: Vec<String> = scene
        .validate()
        .unwrap_err()
        .iter()
        .map(|e| e.to_string())
        .collect();
    assert!(errors.iter().any(|e| e.contains("domain")), "{errors:?}");
    assert!(
        errors.iter().any(|e| e.contains("duration_s")),
        "{errors:?}"
    );
}

#[test]
fn overrides_survive_garbage() {
    let base = Scene::from_str(&default_ron(), "default.ron").unwrap();
    let mut specs: Vec<String> = [
        "",
        "=",
        "==",
        "a",
        "a=",
        "=1",
        ".=1",
        "..=1",
        "duration_s=",
        "duration_s=NaN",
        "duration_s=inf",
        "duration_s=1e39",
        "duration_s=-0",
        "duration_s=(",
        "domain.min=[",
        "domain.min=[NaN, NaN, NaN]",
        "domain.min.7=1",
        "domain.min.18446744073709551616=1",
        "emitters.99.height_m=1",
        "emitters.-1.height_m=1",
        "emitters.0=",
        "emitters.0=Nope()",
        "objects.0.shape=Box(min: [1,1,1], max: [0,0,0])",
        "sph.time_step=Fixed(dt_s: NaN)",
        "name=\"\\u{d800}\"",
        "seed=-1",
        "seed=99999999999999999999",
        "outputs.image_px=0",
        "dirt.0=Soluble(concentration_kg_m3: inf)",
        "\0=\0",
    ]
    .iter()
    .map(|s| s.to_string())
    .collect();
    specs.push(format!("domain.min={}", "[".repeat(10_000)));
    specs.push(format!("{}=1", "a.".repeat(10_000)));
    let mut rng = Lcg(0x5eed_0003);
    let alphabet = b"abdeimnostu_.=0123456789[](),: NaN-";
    for _ in 0..5000 {
        let n = rng.below(40);
        specs.push(
            (0..n)
                .map(|_| alphabet[rng.below(alphabet.len())] as char)
                .collect(),
        );
    }
    for spec in specs {
        let mut scene = base.clone();
        let applied = no_panic("Scene::apply_override", spec.as_bytes(), || {
            scene.apply_override(&spec)
        });
        if applied.is_ok() {
            let _ = no_panic("Scene::validate after an override", spec.as_bytes(), || {
                scene.validate()
            });
        }
    }
}

#[test]
fn building_an_app_from_a_bad_scene_is_an_error() {
    for text in [
        "(domain: (min: [1, 1, 1], max: [0, 0, 0]))",
        "(duration_s: NaN)",
        "(objects: [(shape: Mesh(path: \"/nonexistent/fuzz/nothing.obj\"))])",
        "(objects: [(shape: Box(min: [1, 1, 1], max: [0, 0, 0]))])",
    ] {
        let scene = no_panic("Scene::from_str", text.as_bytes(), || {
            Scene::from_str(text, "fuzz.ron")
        })
        .unwrap_or_else(|e| panic!("{text}: {e}"));
        let built = no_panic("build_app", text.as_bytes(), || {
            rainstain::build_app(&scene)
        });
        match built {
            Ok(_) => panic!("{text}: an app was built"),
            Err(e) => assert!(!e.to_string().is_empty()),
        }
    }
}

// ---------------------------------------------------------------------------------------------
// Meshes

const OBJ_PATH: &str = "fuzz/corpus/nasty-mesh.obj";

fn sdf_settings() -> SdfSettings {
    SdfSettings {
        max_nodes: 16,
        margin_m: 0.05,
        ..Default::default()
    }
}

/// Loads `bytes` as an OBJ file and builds the SDF of every mesh. `Err` carries the message.
fn mesh_outcome(bytes: &[u8], settings: &LoadSettings) -> Result<usize, String> {
    let path = Path::new(OBJ_PATH);
    let loaded = no_panic("load_obj_bytes", bytes, || {
        load_obj_bytes(bytes, path, settings)
    });
    let (meshes, report) = match loaded {
        Ok(x) => x,
        Err(e) => {
            let msg = e.to_string();
            assert!(
                msg.contains(OBJ_PATH),
                "the load error names the file: {msg:?} for {}",
                show(bytes)
            );
            return Err(msg);
        }
    };
    for w in &report.warnings {
        assert!(w.contains(OBJ_PATH), "the warning names the file: {w:?}");
    }
    assert!(!meshes.is_empty(), "Ok with no meshes for {}", show(bytes));
    let mut built = 0;
    for m in &meshes {
        assert!(
            !m.triangles.is_empty(),
            "a mesh with no triangles for {}",
            show(bytes)
        );
        assert!(
            m.positions.iter().all(|p| p.is_finite()),
            "non-finite vertices got through for {}",
            show(bytes)
        );
        let n = m.positions.len();
        assert!(
            m.triangles.iter().flatten().all(|&i| (i as usize) < n),
            "an index out of range got through for {}",
            show(bytes)
        );
        let sdf = no_panic("SdfGrid::build", bytes, || {
            SdfGrid::build(m, &sdf_settings())
        });
        match sdf {
            Ok(g) => {
                let d = no_panic("SdfGrid::distance", bytes, || {
                    g.distance_and_normal(Vec3::ZERO)
                });
                assert!(!d.0.is_nan(), "NaN distance for {}", show(bytes));
                built += 1;
            }
            Err(e) => {
                let msg = e.to_string();
                assert!(
                    msg.contains(&m.name),
                    "the SDF error names the mesh `{}`: {msg:?}",
                    m.name
                );
                return Err(msg);
            }
        }
    }
    Ok(built)
}

fn load(bytes: &[u8]) -> Result<usize, String> {
    mesh_outcome(bytes, &LoadSettings::default())
}

#[test]
fn mesh_loader_rejects_empty_and_garbage_files() {
    for bytes in [
        &b""[..],
        b" ",
        b"\n",
        b"\0\0\0\0",
        b"\xff\xfe\xfd\xfc",
        b"\x89PNG\r\n\x1a\n\0\0\0\rIHDR",
        b"solid ascii-stl\nfacet normal 0 0 1\nendsolid\n",
        b"# only a comment\n",
        b"o empty\n",
        b"v 0 0 0\nv 1 0 0\nv 0 1 0\n",
        b"f\n",
        b"vt 0 0\nvn 0 0 1\n",
        b"mtllib missing.mtl\nusemtl x\n",
    ] {
        let r = load(bytes);
        assert!(r.is_err(), "{} loaded: {r:?}", show(bytes));
    }
}

#[test]
fn mesh_loader_reports_bad_vertices_and_faces() {
    // NaN and infinite coordinates: the error names the file and the 1-based `v` line.
    for (bytes, vertex) in [
        (&b"v 0 0 0\nv nan 0 0\nv 0 1 0\nf 1 2 3\n"[..], 2),
        (b"v 0 0 0\nv 1 0 0\nv 0 inf 0\nf 1 2 3\n", 3),
        (b"v NaN NaN NaN\nv 1 0 0\nv 0 1 0\nf 1 2 3\n", 1),
        (b"v 0 0 0\nv 1 0 0\nv 0 1 -inf\nf 1 2 3\n", 3),
        (b"v 0 0 0\nv 1 0 0\nv 0 1 1e39\nf 1 2 3\n", 3),
    ] {
        let msg = load(bytes).expect_err(&show(bytes));
        assert!(
            msg.contains(&format!("vertex {vertex}")),
            "{msg:?} should name vertex {vertex}"
        );
    }
    // Faces pointing at vertices that do not exist, or with too few of them.
    for bytes in [
        &b"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 4\n"[..],
        b"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 99999999999999999999\n",
        b"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 4294967296\n",
        b"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 18446744073709551615\n",
        b"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 0 1 2\n",
        b"v 0 0 0\nv 1 0 0\nv 0 1 0\nf -4 -2 -1\n",
        b"v 0 0 0\nv 1 0 0\nv 0 1 0\nf -9223372036854775808 1 2\n",
        b"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2\n",
        b"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1\n",
        b"v 0 0 0\nv 1 0 0\nv 0 1 0\nf\n",
        b"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 x\n",
        b"v 0 0 0\nv 1 0 0\nf 1 2 3\n",
        b"f 1 2 3\n",
        b"v 0 0\nv 1 0\nv 0 1\nf 1 2 3\n",
        b"v\nv\nv\nf 1 2 3\n",
    ] {
        let r = load(bytes);
        assert!(r.is_err(), "{} loaded: {r:?}", show(bytes));
    }
    // Texture and normal indices that point nowhere: the positions are fine, so loading may
    // succeed, but then without made-up UVs.
    for bytes in [
        &b"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1/1 2/2 3/3\n"[..],
        b"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1/9 2/9 3/9\n",
        b"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1//9 2//9 3//9\n",
        b"v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nf 1/1 2/2 3/3\n",
    ] {
        let path = Path::new(OBJ_PATH);
        let loaded = no_panic("load_obj_bytes", bytes, || {
            load_obj_bytes(bytes, path, &LoadSettings::default())
        });
        match loaded {
            Ok((meshes, _)) => {
                for m in &meshes {
                    if let Some(uvs) = &m.uvs {
                        assert_eq!(uvs.len(), m.positions.len(), "{}", show(bytes));
                        assert!(uvs.iter().all(|uv| uv.is_finite()), "{}", show(bytes));
                    }
                }
            }
            Err(e) => assert!(e.to_string().contains(OBJ_PATH), "{e}"),
        }
    }
}

#[test]
fn degenerate_and_extreme_meshes_are_handled() {
    // Only zero-area triangles: an error that says so.
    let zero_area = b"v 0 0 0\nv 1 0 0\nv 2 0 0\nv 0 0 0\nf 1 2 3\nf 1 1 1\nf 1 4 2\n";
    let msg = load(zero_area).expect_err("no usable triangle");
    assert!(msg.contains("degenerate"), "{msg}");

    // One triangle: an open sheet, but a valid mesh and SDF.
    assert_eq!(load(b"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n"), Ok(1));

    // A cube at every scale from 1e-30 to 3e38: an SDF or a clear error, no panic.
    let cube = |s: f64| {
        let mut t = String::new();
        for i in 0..8 {
            let c = |b| if i & b == 0 { 0.0 } else { s };
            t.push_str(&format!("v {} {} {}\n", c(1), c(2), c(4)));
        }
        for f in [
            [1, 3, 4, 2],
            [5, 6, 8, 7],
            [1, 2, 6, 5],
            [3, 7, 8, 4],
            [1, 5, 7, 3],
            [2, 4, 8, 6],
        ] {
            t.push_str(&format!("f {} {} {} {}\n", f[0], f[1], f[2], f[3]));
        }
        t.into_bytes()
    };
    assert_eq!(load(&cube(1.0)), Ok(1));
    for s in [1e-30, 1e-9, 1e-3, 1e9, 1e18, 1e30, 3e38] {
        println!("cube of {s} m: {:?}", load(&cube(s)));
    }
    // Where it builds, the SDF of a big or small cube still knows inside from outside (deep
    // inside, outside the narrow band, the distance is only an estimate at 16 nodes).
    for s in [1e-6f32, 1e-3, 1e3, 1e9, 1e18] {
        let path = Path::new(OBJ_PATH);
        let (meshes, _) = load_obj_bytes(&cube(s as f64), path, &LoadSettings::default()).unwrap();
        let settings = SdfSettings {
            margin_m: 0.25 * s,
            ..sdf_settings()
        };
        let g = SdfGrid::build(&meshes[0], &settings).unwrap();
        let inside = g.distance(Vec3::splat(0.5 * s));
        let outside = g.distance(Vec3::new(0.5 * s, 1.2 * s, 0.5 * s));
        println!("cube of {s} m: centre {inside}, above {outside}");
        assert!(
            inside < 0.0 && outside > 0.0,
            "cube of {s} m: {inside} {outside}"
        );
        assert!(
            (inside + 0.5 * s).abs() < 0.15 * s && (outside - 0.2 * s).abs() < 0.05 * s,
            "cube of {s} m: {inside} {outside}"
        );
    }
    // A mesh scaled by 1e9 when loading, and by more than f32 can hold.
    for scale in [1e9f32, 1e30, 1e38, f32::MAX, 0.0, -1.0, f32::MIN_POSITIVE] {
        let settings = LoadSettings {
            transform: Some(MeshTransform {
                scale: Vec3::splat(scale),
                ..Default::default()
            }),
            ..Default::default()
        };
        println!("scale {scale}: {:?}", mesh_outcome(&cube(1.0), &settings));
    }
    let settings = LoadSettings {
        transform: Some(MeshTransform {
            scale: Vec3::splat(1e30),
            ..Default::default()
        }),
        ..Default::default()
    };
    let big = b"v 0 0 0\nv 1e10 0 0\nv 0 1e10 0\nf 1 2 3\n";
    let msg = mesh_outcome(big, &settings).expect_err("1e40 does not fit in f32");
    assert!(msg.contains("not finite"), "{msg}");
    // Fitting into a box with no extent, or an inverted or non-finite one.
    for fit in [
        (Vec3::ZERO, Vec3::ZERO),
        (Vec3::ONE, Vec3::ZERO),
        (Vec3::ZERO, Vec3::splat(f32::INFINITY)),
        (Vec3::splat(f32::NAN), Vec3::ONE),
        (Vec3::splat(-3e38), Vec3::splat(3e38)),
    ] {
        let settings = LoadSettings {
            fit_into: Some(fit),
            merge: true,
            ..Default::default()
        };
        println!(
            "fit into {fit:?}: {:?}",
            mesh_outcome(&cube(1.0), &settings)
        );
    }
}

#[test]
fn mesh_loader_survives_random_bytes_and_random_obj_text() {
    let mut rng = Lcg(0x5eed_0004);
    for _ in 0..10_000 {
        let bytes = rng.bytes(300);
        let _ = load(&bytes);
    }
    // OBJ-shaped text: records with plausible and implausible fields.
    let records = [
        "v", "v", "v", "f", "f", "vt", "vn", "o", "g", "s", "usemtl", "l", "p", "#",
    ];
    let fields = [
        "0",
        "1",
        "-1",
        "2",
        "3",
        "0.5",
        "1e9",
        "-1e9",
        "1e39",
        "1e-45",
        "-0",
        "nan",
        "inf",
        "4294967296",
        "99999999999999999999",
        "1/1",
        "1//1",
        "1/1/1",
        "-2/-2",
        "//",
        "/",
        "x",
        "",
    ];
    let mut loaded = 0;
    for _ in 0..10_000 {
        let mut text = String::new();
        if rng.below(2) == 0 {
            // A good tetrahedron first, so that the random records hit the later checks.
            text.push_str("v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\n");
        }
        for _ in 0..rng.below(24) {
            text.push_str(rng.pick(&records));
            for _ in 0..rng.below(6) {
                text.push(' ');
                text.push_str(rng.pick(&fields));
            }
            text.push(if rng.below(10) == 0 { '\r' } else { '\n' });
        }
        if load(text.as_bytes()).is_ok() {
            loaded += 1;
        }
    }
    assert!(loaded > 0, "no random OBJ loaded: the harness is broken");
}
