//! Where to take the streak figure of a scene: the 30 cm of wall below each sill.
//!
//! Used by `tests/dirt_streaks.rs` and by the `streak_figure` binary, which prints the figure of
//! a finished run from its `scene.ron` and `volume_*.ron` (the README's facade numbers).

use glam::Vec3;
use rainstain_dirt::{DirtVolume, FaceWindow, StreakFigure, streak_figure, surface_samples};
use rainstain_mesh::TriMesh;
use rainstain_scene::{Scene, Shape};

/// How far below a sill the figure is taken, metres (STREAKS.md, issue 12).
pub const BELOW_SILL_M: f32 = 0.3;

/// The windows start this far below the sill's underside, the scene's particle spacing: water
/// touching the underside exchanges dirt over a footprint that wide, so the band just under the
/// sill holds the sill's own drip line (where the water hanging in the corner dries), not
/// the wall's streaks.
fn drip_band_m(scene: &Scene) -> f32 {
    scene.sph.spacing_m
}

/// The windows end this far above the ledge or ground below them, three particle spacings:
/// the drops falling down the wall land there and splash back, and the water pooling in the
/// corner dries there, a band along the foot that is not the sill's streaks (measured on the
/// default facade at a 5 mm SDF: it ran across the whole window, 2–3 cm high, and held the
/// lower floor's figure under 1 while the streaks above it were plainly vertical).
fn foot_band_m(scene: &Scene) -> f32 {
    3.0 * scene.sph.spacing_m
}

/// A window below one sill, on the face of object `object` (index into `scene.objects`).
#[derive(Clone, Debug)]
pub struct SillWindow {
    /// A name for reports (`sill_r0_c1`, or the sill object's name).
    pub name: String,
    /// The object whose face it lies on.
    pub object: usize,
    /// The window.
    pub window: FaceWindow,
}

/// The windows below the sills of `scene`, each from one particle spacing under the sill (its
/// drip band) down: every sill of an untransformed `Facade` (the wall face z = 0, the sill's
/// width, down to the ledge or ground below less its foot band, at most [`BELOW_SILL_M`]), and every object named `sill*` in front of an untransformed `Box` named
/// `wall` (on the wall's front face, below the bounds of the sill's mesh in `meshes`, the
/// scene's object meshes).
pub fn sill_windows(scene: &Scene, meshes: &[TriMesh]) -> Vec<SillWindow> {
    let mut out = Vec::new();
    let wall = scene.objects.iter().position(|o| o.name == "wall");
    for (i, o) in scene.objects.iter().enumerate() {
        match &o.shape {
            Shape::Facade(f) => {
                // The sills and ledges of the facade exactly as `scene_build` lays it out.
                let layout =
                    rainstain_mesh::facade_layout(&rainstain::scene_build::facade_params(f));
                let ledges: Vec<_> = layout
                    .added
                    .iter()
                    .filter(|b| b.name.starts_with("ledge_"))
                    .collect();
                for sill in layout.added.iter().filter(|b| b.name.starts_with("sill_")) {
                    let under = sill.min.y - drip_band_m(scene);
                    // The ledge top or the ground below the sill, whichever is higher.
                    let floor = ledges
                        .iter()
                        .map(|l| l.max.y)
                        .filter(|&y| y < under)
                        .fold(0.0f32, f32::max);
                    let height = BELOW_SILL_M.min(under - floor - foot_band_m(scene));
                    out.push(SillWindow {
                        name: sill.name.clone(),
                        object: i,
                        window: FaceWindow::vertical(
                            Vec3::new(sill.min.x, under, 0.0),
                            Vec3::X,
                            sill.max.x - sill.min.x,
                            height,
                        ),
                    });
                }
            }
            _ if o.name.starts_with("sill") => {
                let (Some(w), Some(Shape::Box(wb)), Some(mesh)) =
                    (wall, wall.map(|w| &scene.objects[w].shape), meshes.get(i))
                else {
                    continue;
                };
                let (lo, hi) = mesh.bounds();
                let under = lo.y - drip_band_m(scene);
                let height = BELOW_SILL_M.min(under - wb.min[1] - foot_band_m(scene));
                out.push(SillWindow {
                    name: o.name.clone(),
                    object: w,
                    window: FaceWindow::vertical(
                        Vec3::new(lo.x, under, wb.max[2]),
                        Vec3::X,
                        hi.x - lo.x,
                        height,
                    ),
                });
            }
            _ => {}
        }
    }
    out
}

/// The insoluble streak figure of `window` on `volume` (kg/m² through
/// [`DirtVolume::surface_density_kg_m2`]).
pub fn figure(volume: &DirtVolume, window: &FaceWindow) -> StreakFigure {
    let Some(ch) = volume.channel_index(rainstain_dirt::INSOLUBLE) else {
        return StreakFigure::default();
    };
    streak_figure(window, |p| {
        volume.surface_density_kg_m2(ch, p, window.normal)
    })
}

/// The insoluble surface density (kg/m²) at every point of `window`'s grid, row by row from
/// the top, as the figure reads it (empty without an insoluble channel).
pub fn window_samples(volume: &DirtVolume, window: &FaceWindow) -> Vec<f64> {
    let Some(ch) = volume.channel_index(rainstain_dirt::INSOLUBLE) else {
        return Vec::new();
    };
    let (cols, rows) = window.grid();
    (0..rows * cols)
        .map(|i| volume.surface_density_kg_m2(ch, window.point(i % cols, i / cols), window.normal))
        .collect()
}

/// The insoluble dust a face with outward unit `normal` starts with under `scene`, kg/m²: the
/// seeding law `floor + base · max(0, n·up)^p` of its `Insoluble` section (0 without one).
pub fn initial_kg_m2(scene: &Scene, normal: Vec3) -> f64 {
    scene
        .dirt
        .iter()
        .find_map(|d| d.get::<rainstain_scene::InsolubleDirt>())
        .map_or(0.0, |d| {
            let up = Vec3::from(d.up).normalize_or(Vec3::Y);
            let c = f64::from(normal.dot(up)).max(0.0);
            f64::from(d.floor_kg_m2) + f64::from(d.base_kg_m2) * c.powf(f64::from(d.exponent_p))
        })
}

/// The streak figure of what the water left on `window`: the insoluble density above the
/// face's starting dust `start_kg_m2`, `max(0, σ − σ₀)`. These are the dark deposit streaks;
/// the light wash stripes of a dusty face (σ below σ₀) read 0 here.
pub fn deposit_figure(volume: &DirtVolume, window: &FaceWindow, start_kg_m2: f64) -> StreakFigure {
    let Some(ch) = volume.channel_index(rainstain_dirt::INSOLUBLE) else {
        return StreakFigure::default();
    };
    streak_figure(window, |p| {
        (volume.surface_density_kg_m2(ch, p, window.normal) - start_kg_m2).max(0.0)
    })
}

/// Gives a volume read from an older run (without an area channel) the area of `mesh`, so
/// its surface density is read the same way as a new one's.
pub fn ensure_area(volume: &mut DirtVolume, mesh: &TriMesh) {
    if volume.channel_index(rainstain_dirt::AREA_CHANNEL).is_none() {
        let samples = surface_samples(mesh, volume.voxel_size_m);
        volume.splat_surface_area(samples.into_iter().map(|s| (s.point, s.area_m2)));
    }
}

/// The streak figure of a whole curved object ([`rainstain_dirt::fall_line_anisotropy`] over
/// its faces steeper than 45°) of what the rain changed: the insoluble density at each vertex
/// of `mesh` in `end` minus the same reading in `start` (the store as seeded), so neither the
/// seeding's dependence on orientation nor the store's sampling counts. The dirt is read at
/// the vertices, so the mesh must be finer than the pattern (a scan such as the bunny; not the
/// procedural facade's few large faces). 0 without an insoluble channel.
pub fn object_fall_line_anisotropy(mesh: &TriMesh, start: &DirtVolume, end: &DirtVolume) -> f64 {
    let read = |v: &DirtVolume| -> Option<Vec<f64>> {
        let field = rainstain::output::DirtField::new(v.clone(), mesh).ok()?;
        rainstain::output::sample_vertex_dirt(&field, mesh)
            .into_iter()
            .find(|c| c.name == rainstain_dirt::INSOLUBLE)
            .map(|c| c.kg_m2)
    };
    let (Some(a), Some(b)) = (read(start), read(end)) else {
        return 0.0;
    };
    let change: Vec<f64> = b.iter().zip(&a).map(|(b, a)| b - a).collect();
    // The fall line: scenes have y up.
    rainstain_dirt::fall_line_anisotropy(&mesh.positions, &mesh.triangles, &change, Vec3::Y, 0.7)
}

/// A copy of the dirt store of the object named `name` in `world` (panics if it has none:
/// for tests).
pub fn volume_of(world: &mut bevy_ecs::world::World, name: &str) -> DirtVolume {
    let mut q = world.query::<(&rainstain_wall::Wall, &DirtVolume)>();
    q.iter(world)
        .find(|(w, _)| w.name == name)
        .map(|(_, v)| v.clone())
        .expect("object has a volume")
}
