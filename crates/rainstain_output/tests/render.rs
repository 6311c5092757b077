//! Renderer behaviour: placement, orientation, shading, determinism, robustness.

use glam::{Vec2, Vec3};
use rainstain_dirt::DirtVolume;
use rainstain_mesh::TriMesh;
use rainstain_output::{
    Background, BakeOptions, Camera, DirtField, DirtPalette, Drawable, Paint, RenderOptions,
    RgbImage, Saturation, SheetStyle, Texture, VertexChannel, bake_uv, comparison_sheet, render,
    render_drawables, render_with, write_png,
};

/// An axis-aligned box with 24 vertices (flat faces), CCW seen from outside.
fn cube(min: Vec3, max: Vec3) -> TriMesh {
    let mut m = TriMesh {
        name: "box".into(),
        ..Default::default()
    };
    let c = |x: usize, y: usize, z: usize| {
        Vec3::new([min.x, max.x][x], [min.y, max.y][y], [min.z, max.z][z])
    };
    // Each face: four corners CCW seen from outside.
    let faces = [
        [c(1, 0, 0), c(1, 1, 0), c(1, 1, 1), c(1, 0, 1)], // +x
        [c(0, 0, 0), c(0, 0, 1), c(0, 1, 1), c(0, 1, 0)], // -x
        [c(0, 1, 0), c(0, 1, 1), c(1, 1, 1), c(1, 1, 0)], // +y
        [c(0, 0, 0), c(1, 0, 0), c(1, 0, 1), c(0, 0, 1)], // -y
        [c(0, 0, 1), c(1, 0, 1), c(1, 1, 1), c(0, 1, 1)], // +z
        [c(0, 0, 0), c(0, 1, 0), c(1, 1, 0), c(1, 0, 0)], // -z
    ];
    for f in faces {
        let b = m.positions.len() as u32;
        m.positions.extend_from_slice(&f);
        m.triangles.push([b, b + 1, b + 2]);
        m.triangles.push([b, b + 2, b + 3]);
    }
    m
}

fn sphere(centre: Vec3, r: f32, slices: u32, stacks: u32) -> TriMesh {
    let mut m = TriMesh {
        name: "sphere".into(),
        ..Default::default()
    };
    let mut uvs = Vec::new();
    for j in 0..=stacks {
        let th = std::f32::consts::PI * j as f32 / stacks as f32;
        for i in 0..=slices {
            // The seam's two columns at exactly one position (as an OBJ's shared index gives).
            let ph = std::f32::consts::TAU * (i % slices) as f32 / slices as f32;
            m.positions
                .push(centre + r * Vec3::new(th.sin() * ph.sin(), th.cos(), th.sin() * ph.cos()));
            uvs.push(Vec2::new(
                i as f32 / slices as f32,
                1.0 - j as f32 / stacks as f32,
            ));
        }
    }
    let w = slices + 1;
    for j in 0..stacks {
        for i in 0..slices {
            let (a, b, c, d) = (
                j * w + i,
                j * w + i + 1,
                (j + 1) * w + i + 1,
                (j + 1) * w + i,
            );
            m.triangles.push([a, d, c]);
            m.triangles.push([a, c, b]);
        }
    }
    m.uvs = Some(uvs);
    m
}

fn lum(img: &RgbImage, x: u32, y: u32) -> u32 {
    let p = img.get(x, y).unwrap();
    p[0] as u32 + p[1] as u32 + p[2] as u32
}

const FLAT_BG: [f32; 3] = [0.0, 0.0, 1.0];

fn flat_options() -> RenderOptions {
    RenderOptions {
        background: Background::Flat(FLAT_BG),
        ..Default::default()
    }
}

fn is_bg(img: &RgbImage, x: u32, y: u32) -> bool {
    img.get(x, y) == Some([0, 0, 255])
}

#[test]
fn unit_box_front_view_covers_centre_and_leaves_corners() {
    let m = cube(Vec3::splat(-0.5), Vec3::splat(0.5));
    let cols = vec![Vec3::splat(0.8); m.positions.len()];
    let cam = Camera::front(Vec3::splat(-0.5), Vec3::splat(0.5));
    let img = render_with(&[(&m, &cols)], &cam, 64, 48, &flat_options()).unwrap();
    assert_eq!((img.width, img.height), (64, 48));
    assert!(!is_bg(&img, 32, 24));
    for (x, y) in [(0, 0), (63, 0), (0, 47), (63, 47)] {
        assert!(is_bg(&img, x, y), "corner {x},{y}");
    }
    // The front face is one flat colour (faceted shading, fixed directional lights).
    assert_eq!(img.get(30, 22), img.get(34, 26));
}

#[test]
fn orientation_up_is_up_and_right_is_right() {
    // A small box above-right of the target.
    let m = cube(Vec3::new(0.5, 0.5, -0.1), Vec3::new(0.9, 0.9, 0.1));
    let cols = vec![Vec3::ONE; m.positions.len()];
    let cam = Camera {
        eye: Vec3::new(0.0, 0.0, 5.0),
        target: Vec3::ZERO,
        up: Vec3::Y,
        fov_y_deg: 30.0,
    };
    let img = render_with(&[(&m, &cols)], &cam, 100, 100, &flat_options()).unwrap();
    let mut sum = (0u64, 0u64, 0u64);
    for y in 0..100 {
        for x in 0..100 {
            if !is_bg(&img, x, y) {
                sum = (sum.0 + x as u64, sum.1 + y as u64, sum.2 + 1);
            }
        }
    }
    assert!(sum.2 > 20);
    let (cx, cy) = (sum.0 / sum.2, sum.1 / sum.2);
    assert!(
        cx > 60 && cy < 40,
        "centroid {cx},{cy}: should be upper right"
    );
}

#[test]
fn darker_dirt_gives_darker_pixels_and_lit_side_is_brighter() {
    let m = cube(Vec3::splat(-0.5), Vec3::splat(0.5));
    let n = m.positions.len();
    let cam = Camera::front(Vec3::splat(-0.5), Vec3::splat(0.5));
    let p = DirtPalette {
        insoluble_saturation: Saturation::AmountKg(1.0),
        ..Default::default()
    };
    let colours = |a: f64| {
        p.vertex_colours(
            &[VertexChannel {
                name: "insoluble".into(),
                kg_m2: vec![a; n],
            }],
            n,
        )
    };
    let (clean, dirty) = (colours(0.0), colours(0.7));
    let a = render(&[(&m, &clean)], &cam, 64, 64).unwrap();
    let b = render(&[(&m, &dirty)], &cam, 64, 64).unwrap();
    assert!(lum(&b, 32, 32) + 60 < lum(&a, 32, 32));

    // The key light is upper left: in a three-quarter view the top face is brighter than
    // the right (+x) face.
    let cam = Camera::three_quarter(Vec3::splat(-0.5), Vec3::splat(0.5));
    let img = render_with(&[(&m, &clean)], &cam, 200, 200, &flat_options()).unwrap();
    // Find the top face (first non-background pixel in the centre column) and a pixel on the
    // right face (right of centre, below the middle).
    let top_y = (0..200).find(|&y| !is_bg(&img, 100, y)).unwrap();
    let top = lum(&img, 100, top_y + 10);
    let right = lum(&img, 125, 120);
    assert!(top > right, "top {top} right {right}");
}

#[test]
fn deterministic_across_thread_counts() {
    let m = sphere(Vec3::ZERO, 1.0, 48, 24);
    let cols: Vec<Vec3> = m
        .positions
        .iter()
        .map(|p| Vec3::new(0.5 + 0.5 * p.x, 0.5, 0.5 - 0.5 * p.y))
        .collect();
    let cam = Camera::three_quarter(Vec3::splat(-1.0), Vec3::splat(1.0));
    let one = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .unwrap()
        .install(|| render(&[(&m, &cols)], &cam, 120, 90).unwrap());
    let many = rayon::ThreadPoolBuilder::new()
        .num_threads(3)
        .build()
        .unwrap()
        .install(|| render(&[(&m, &cols)], &cam, 120, 90).unwrap());
    assert_eq!(one, many);
}

#[test]
fn several_objects_and_occlusion() {
    // A red box in front of a green one, both on the view axis.
    let front = cube(Vec3::new(-0.3, -0.3, 0.5), Vec3::new(0.3, 0.3, 0.8));
    let back = cube(Vec3::new(-1.0, -1.0, -0.5), Vec3::new(1.0, 1.0, 0.0));
    let red = vec![Vec3::new(1.0, 0.0, 0.0); front.positions.len()];
    let green = vec![Vec3::new(0.0, 1.0, 0.0); back.positions.len()];
    let cam = Camera::front(Vec3::splat(-1.0), Vec3::splat(1.0));
    // Back object first: the depth test, not the order, must decide.
    let img = render_with(
        &[(&back, &green), (&front, &red)],
        &cam,
        80,
        80,
        &flat_options(),
    )
    .unwrap();
    let img2 = render_with(
        &[(&front, &red), (&back, &green)],
        &cam,
        80,
        80,
        &flat_options(),
    )
    .unwrap();
    let c = img.get(40, 40).unwrap();
    assert!(c[0] > 100 && c[1] < 30, "{c:?}");
    assert_eq!(img2.get(40, 40), img.get(40, 40));
    let g = img.get(40, 20).unwrap();
    assert!(g[1] > 100 && g[0] < 30, "{g:?}");
}

#[test]
fn bad_input_is_an_error_and_near_clipping_does_not_panic() {
    let m = cube(Vec3::splat(-0.5), Vec3::splat(0.5));
    let cols = vec![Vec3::ONE; 3];
    let cam = Camera::front(Vec3::splat(-0.5), Vec3::splat(0.5));
    assert!(render(&[(&m, &cols)], &cam, 10, 10).is_err());
    let cols = vec![Vec3::ONE; m.positions.len()];
    assert!(render(&[(&m, &cols)], &cam, 0, 10).is_err());
    assert!(render(&[(&m, &cols)], &cam, 100_000, 10).is_err());
    let mut bad = m.clone();
    bad.triangles.push([0, 1, 99]);
    assert!(render(&[(&bad, &cols)], &cam, 10, 10).is_err());
    // Camera inside the box: every face straddles or is behind the near plane somewhere.
    let inside = Camera {
        eye: Vec3::new(0.1, 0.0, 0.2),
        target: Vec3::new(0.1, 0.0, -1.0),
        up: Vec3::Y,
        fov_y_deg: 120.0,
    };
    let img = render(&[(&m, &cols)], &inside, 40, 30).unwrap();
    assert!(
        (0..40).all(|x| lum(&img, x, 15) > 0),
        "walls seen from inside everywhere"
    );
    // No objects at all: just background.
    let empty = render(&[], &cam, 8, 8).unwrap();
    assert_eq!(empty.data.len(), 8 * 8 * 3);
}

/// Options under which a pixel shows its surface colour exactly: ambient light only.
fn unlit_options() -> RenderOptions {
    RenderOptions {
        ambient: 1.0,
        key: 0.0,
        fill: 0.0,
        background: Background::Flat([0.0; 3]),
        ..Default::default()
    }
}

/// A 2 m square in the z = 0 plane facing +z, two triangles, UVs over the whole texture.
fn unit_quad() -> TriMesh {
    TriMesh {
        name: "quad".into(),
        positions: vec![
            Vec3::new(-1.0, -1.0, 0.0),
            Vec3::new(1.0, -1.0, 0.0),
            Vec3::new(1.0, 1.0, 0.0),
            Vec3::new(-1.0, 1.0, 0.0),
        ],
        triangles: vec![[0, 1, 2], [0, 2, 3]],
        uvs: Some(vec![
            Vec2::new(0.0, 0.0),
            Vec2::new(1.0, 0.0),
            Vec2::new(1.0, 1.0),
            Vec2::new(0.0, 1.0),
        ]),
    }
}

#[test]
fn a_textured_quad_shows_its_texture_at_texel_resolution() {
    // Two triangles, four vertices, and a 32x32 texture of 8x8 checker cells: vertex colours
    // could not show one cell of it.
    let quad = unit_quad();
    let (dark, light) = (0.25f32, 0.75f32);
    let cell_of = |x: u32, y: u32| (x / 4 + y / 4) % 2;
    let texels: Vec<Vec3> = (0..32 * 32)
        .map(|i| Vec3::splat([dark, light][cell_of(i % 32, i / 32) as usize]))
        .collect();
    let tex = Texture::from_srgb(32, 32, &texels).unwrap();
    let cam = Camera {
        eye: Vec3::new(0.0, 0.0, 3.0),
        target: Vec3::ZERO,
        up: Vec3::Y,
        fov_y_deg: 40.0,
    };
    let px = 256u32;
    let objects = [Drawable {
        mesh: &quad,
        paint: Paint::Texture(&tex),
    }];
    let img = render_drawables(&objects, &cam, px, px, &unlit_options()).unwrap();
    // Pixel centre to (u, v) on the quad: the quad faces the camera, so the map is affine.
    let half = 3.0 * 20f32.to_radians().tan();
    let uv = |x: u32, y: u32| {
        let wx = ((x as f32 + 0.5) / px as f32 * 2.0 - 1.0) * half;
        let wy = (1.0 - (y as f32 + 0.5) / px as f32 * 2.0) * half;
        ((wx + 1.0) / 2.0, (wy + 1.0) / 2.0)
    };
    let byte = |c: f32| (c * 255.0).round() as i32;
    let (mut pure, mut between) = (0, 0);
    for y in 0..px {
        for x in 0..px {
            let (u, v) = uv(x, y);
            if !(0.0..=1.0).contains(&u) || !(0.0..=1.0).contains(&v) {
                continue;
            }
            // Checker cell coordinates (8 cells across, rows from the top as the texels).
            let (cu, cv) = (u * 8.0, (1.0 - v) * 8.0);
            let margin = |c: f32| (c - c.round()).abs();
            let got = img.get(x, y).unwrap()[0] as i32;
            // Bilinear filtering blends the half texel (1/8 cell) round a cell border; a pixel
            // further in shows its cell's colour exactly.
            if margin(cu) > 0.2 && margin(cv) > 0.2 {
                let cell = (cu as u32 + cv as u32) % 2;
                let want = byte([dark, light][cell as usize]);
                assert!((got - want).abs() <= 1, "pixel {x},{y}: {got}, want {want}");
                pure += 1;
            } else if got > byte(dark) + 2 && got < byte(light) - 2 {
                between += 1;
            }
        }
    }
    assert!(pure > 15_000, "{pure} pixels checked");
    assert!(
        between > 1_000,
        "{between} pixels blend across cell borders"
    );
}

#[test]
fn edges_are_antialiased() {
    // A white triangle with a slanted edge on black: the edge pixels take intermediate values,
    // many levels of them (3x3 supersampling: ten levels of coverage).
    let tri = TriMesh {
        name: "tri".into(),
        positions: vec![
            Vec3::new(-1.0, -1.0, 0.0),
            Vec3::new(1.0, -0.6, 0.0),
            Vec3::new(-0.8, 1.0, 0.0),
        ],
        triangles: vec![[0, 1, 2]],
        uvs: None,
    };
    let white = vec![Vec3::ONE; 3];
    let cam = Camera::front(Vec3::splat(-1.0), Vec3::splat(1.0));
    let img = render_with(&[(&tri, &white)], &cam, 128, 128, &unlit_options()).unwrap();
    let mut levels = std::collections::BTreeSet::new();
    for y in 0..128 {
        for x in 0..128 {
            let g = img.get(x, y).unwrap()[0];
            if g > 0 && g < 255 {
                levels.insert(g);
            }
        }
    }
    assert!(levels.len() >= 6, "intermediate levels {levels:?}");
    let hard = render_with(
        &[(&tri, &white)],
        &cam,
        128,
        128,
        &RenderOptions {
            supersample: 1,
            ..unlit_options()
        },
    )
    .unwrap();
    assert!(hard.data.iter().all(|&g| g == 0 || g == 255));
}

/// The largest second difference of the grey level along the middle row, over the central
/// two thirds of the disc.
fn largest_curvature_of_middle_row(img: &RgbImage) -> i32 {
    let y = img.height / 2;
    let row: Vec<i32> = (0..img.width)
        .map(|x| img.get(x, y).unwrap()[1] as i32)
        .collect();
    let lit: Vec<u32> = (0..img.width).filter(|&x| row[x as usize] > 0).collect();
    let (a, b) = (lit[0] as usize, *lit.last().unwrap() as usize);
    let third = (b - a) / 6;
    ((a + third)..(b - third))
        .map(|x| (row[x + 1] - 2 * row[x] + row[x - 1]).abs())
        .max()
        .unwrap()
}

#[test]
fn a_coarse_sphere_shades_smoothly_and_a_creased_one_shows_its_faces() {
    // 24 faces round: 15° between neighbours, steps of tens of levels when shaded flat. The
    // UV seam (duplicated vertices at one position) must not show either.
    // Every triangle with its own three corners (a triangle soup, as many OBJs and per-face
    // subdivisions store a mesh): the renderer welds it as the export does.
    let shared = sphere(Vec3::ZERO, 1.0, 24, 12);
    let s = TriMesh {
        name: "soup".into(),
        positions: (0..shared.triangles.len())
            .flat_map(|t| shared.triangle(t))
            .collect(),
        triangles: (0..shared.triangles.len() as u32)
            .map(|t| [3 * t, 3 * t + 1, 3 * t + 2])
            .collect(),
        uvs: None,
    };
    let grey = vec![Vec3::splat(0.7); s.positions.len()];
    let cam = Camera::front(Vec3::splat(-1.0), Vec3::splat(1.0));
    let options = RenderOptions {
        background: Background::Flat([0.0; 3]),
        ..Default::default()
    };
    let smooth = render_with(&[(&s, &grey)], &cam, 200, 200, &options).unwrap();
    let creased = render_with(
        &[(&s, &grey)],
        &cam,
        200,
        200,
        &RenderOptions {
            crease_angle_deg: 1.0,
            ..options.clone()
        },
    )
    .unwrap();
    let (cs, cc) = (
        largest_curvature_of_middle_row(&smooth),
        largest_curvature_of_middle_row(&creased),
    );
    assert!(cs <= 3, "smooth sphere: second difference {cs} levels");
    assert!(cc >= 10, "faceted sphere: second difference {cc} levels");
}

/// Writes a shaded sphere and box with a dirt gradient to the temp directory for a look.
/// Run with `cargo test --release -p rainstain_output -- --ignored visual_check --nocapture`.
#[test]
#[ignore]
fn visual_check() {
    let s = sphere(Vec3::new(-0.7, 0.0, 0.0), 0.6, 96, 48);
    let b = cube(Vec3::new(0.2, -0.6, -0.5), Vec3::new(1.2, 0.6, 0.5));
    let p = DirtPalette {
        insoluble_saturation: Saturation::AmountKg(1.0),
        soluble_saturation: Saturation::AmountKg(1.0),
        ..Default::default()
    };
    let colour = |m: &TriMesh| {
        // Insoluble dirt increasing downwards, a soluble stain on the +x side.
        let ins = m
            .positions
            .iter()
            .map(|q| ((0.6 - q.y) / 1.2) as f64)
            .collect();
        let sol = m
            .positions
            .iter()
            .map(|q| (q.x.max(0.0) - 0.8).max(0.0) as f64 * 2.5)
            .collect();
        p.vertex_colours(
            &[
                VertexChannel {
                    name: "insoluble".into(),
                    kg_m2: ins,
                },
                VertexChannel {
                    name: "soluble".into(),
                    kg_m2: sol,
                },
            ],
            m.positions.len(),
        )
    };
    let (cs, cb) = (colour(&s), colour(&b));
    let lo = Vec3::new(-1.3, -0.6, -0.6);
    let hi = Vec3::new(1.2, 0.6, 0.6);
    let front = render(&[(&s, &cs), (&b, &cb)], &Camera::front(lo, hi), 512, 384).unwrap();
    let tq = render(
        &[(&s, &cs), (&b, &cb)],
        &Camera::three_quarter(lo, hi),
        512,
        384,
    )
    .unwrap();
    let sheet = comparison_sheet(
        &[(&front, "front"), (&tq, "three-quarter k_w = 100")],
        &SheetStyle::default(),
    );
    let path = std::env::temp_dir().join("rainstain_visual_check.png");
    write_png(&path, &sheet).unwrap();
    println!("wrote {}", path.display());

    // The sphere's dirt baked into its UV layout: dirt grows downwards, a stain towards +x.
    let mut vol = DirtVolume::covering(Vec3::new(-1.4, -0.7, -0.7), Vec3::new(0.0, 0.7, 0.7), 0.05);
    let (ci, cs) = (
        vol.ensure_channel("insoluble"),
        vol.ensure_channel("soluble"),
    );
    for k in 0..vol.dims.z {
        for j in 0..vol.dims.y {
            for i in 0..vol.dims.x {
                let q = vol.voxel_centre(i, j, k);
                let at = glam::UVec3::new(i, j, k);
                vol.set_voxel_kg(ci, at, ((0.6 - q.y) / 1.2).max(0.0) as f64);
                vol.set_voxel_kg(cs, at, (q.x + 0.7).max(0.0) as f64);
            }
        }
    }
    let field = DirtField::new(vol, &s).unwrap();
    let tex = bake_uv(
        &s,
        &field,
        &BakeOptions {
            width: 256,
            height: 128,
            dilate_texels: 4,
        },
    )
    .unwrap()
    .preview(&p);
    let path = std::env::temp_dir().join("rainstain_visual_uv.png");
    write_png(&path, &tex).unwrap();
    println!("wrote {}", path.display());
}

#[test]
fn a_fine_texture_far_away_averages_to_grey_instead_of_aliasing() {
    // A 512² checker of single texels on a 2 m quad seen from 40 m: a pixel spans about 29
    // texels, so point samples alias into a speckle of black and white and the mip pyramid
    // reads the mean. In linear light the mean is 0.5, sRGB byte 188.
    let quad = unit_quad();
    let side = 512u32;
    let texels: Vec<Vec3> = (0..side * side)
        .map(|i| Vec3::splat(((i % side + i / side) % 2) as f32))
        .collect();
    let tex = Texture::from_srgb(side, side, &texels).unwrap();
    let cam = Camera {
        eye: Vec3::new(0.3, 0.2, 40.0),
        target: Vec3::ZERO,
        up: Vec3::Y,
        fov_y_deg: 40.0,
    };
    let objects = [Drawable {
        mesh: &quad,
        paint: Paint::Texture(&tex),
    }];
    let px = 256u32;
    // The quad covers about 17 pixels across the middle of the image: read the middle 8 x 8.
    let stats = |mipmaps: bool| {
        let options = RenderOptions {
            mipmaps,
            ..unlit_options()
        };
        let img = render_drawables(&objects, &cam, px, px, &options).unwrap();
        let v: Vec<f64> = (124..132)
            .flat_map(|y| (124..132).map(move |x| (x, y)))
            .map(|(x, y)| f64::from(img.get(x, y).unwrap()[0]))
            .collect();
        let mean = v.iter().sum::<f64>() / v.len() as f64;
        let var = v.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / v.len() as f64;
        (mean, var)
    };
    let (mean_mip, var_mip) = stats(true);
    let (mean_point, var_point) = stats(false);
    eprintln!(
        "mipmapped: mean {mean_mip:.1} variance {var_mip:.2}; bilinear only: mean {mean_point:.1} variance {var_point:.2}"
    );
    assert!((mean_mip - 188.0).abs() < 3.0, "{mean_mip}");
    assert!(var_mip * 10.0 < var_point, "{var_mip} vs {var_point}");
}
