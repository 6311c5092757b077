//! Building a ready-to-step [`App`] from a [`Scene`]: meshes, SDFs, walls, emitters, dirt.

use std::path::PathBuf;
use std::sync::Arc;

use bevy_app::App;
use glam::{Affine3A, Vec2, Vec3};
use rainstain_dirt::{DirtPlugin, DirtVolumeSettings, Evaporation};
use rainstain_mesh::{
    BoxSdf, FacadeParams, LoadSettings, MeshTransform, TriMesh, box_mesh, facade, ground_slab,
    incline, load_obj, uv_sphere,
};
use rainstain_scene::{DfsphSection, Eos, PressureSolver, Scene, Shape, TimeStep};
use rainstain_sph::{
    DomainBox, EquationOfState, ParticleLimit, SphParams, SphPlugin, TimeStepMode,
};
use rainstain_wall::contacts::SharedSdf;
use rainstain_wall::{Wall, WallParams};

pub use crate::build_error::BuildError;
pub use crate::scene_emitters::{event_seed, spawn_event_emitters};

use crate::build_error::field_err;
use crate::registry::Registry;
use crate::scene_emitters::spawn_emitters;
use crate::wall_sdf::wall_sdf;

/// The SPH parameters of a scene.
pub fn sph_params(scene: &Scene) -> SphParams {
    let s = &scene.sph;
    SphParams {
        spacing_m: s.spacing_m,
        support_radius_m: s.support_radius_m,
        rest_density_kg_m3: s.rest_density_kg_m3,
        stiffness_k: s.stiffness_k,
        equation_of_state: match s.eos {
            Eos::Linear => EquationOfState::Linear,
            Eos::Tait { gamma } => EquationOfState::Tait { gamma },
        },
        viscosity_mu: s.viscosity_mu,
        gravity_m_s2: Vec3::from(s.gravity_m_s2),
        time_step: match s.time_step {
            TimeStep::Adaptive { cfl, max_dt_s } => TimeStepMode::Adaptive { cfl, max_dt_s },
            TimeStep::Fixed { dt_s } => TimeStepMode::Fixed { dt_s },
        },
        ..Default::default()
    }
}

/// The DFSPH solver's settings from `sph.pressure_solver: Dfsph(...)`.
pub fn dfsph_params(d: &DfsphSection) -> rainstain_pressure_dfsph::DfsphParams {
    rainstain_pressure_dfsph::DfsphParams {
        density_tolerance: d.density_tolerance,
        max_density_tolerance: d.max_density_tolerance,
        divergence_tolerance: d.divergence_tolerance,
        min_iterations: d.min_iterations,
        max_iterations: d.max_iterations,
        max_divergence_iterations: d.max_divergence_iterations,
        relaxation: d.relaxation,
        cfl: d.cfl,
        max_dt_s: d.max_dt_s,
    }
}

/// The meshes of the scene's objects, in world coordinates (metres), in scene order.
pub fn object_meshes(scene: &Scene) -> Result<Vec<TriMesh>, BuildError> {
    let mut out = Vec::new();
    for (i, object) in scene.objects.iter().enumerate() {
        let mut mesh = local_mesh(scene, i)?;
        apply_affine(&mut mesh, &object.transform.to_affine());
        if let Some(fit) = &object.fit_into {
            let (lo, hi) = mesh.bounds();
            let t = MeshTransform::fit_into_box(lo, hi, Vec3::from(fit.min), Vec3::from(fit.max))
                .ok_or_else(|| {
                field_err(
                    format!("objects.{i}.fit_into"),
                    "the mesh has no extent to fit into the box",
                )
            })?;
            t.apply(&mut mesh);
        }
        if mesh.triangles.is_empty() {
            return Err(field_err(
                format!("objects.{i}"),
                "the object has no triangles",
            ));
        }
        mesh.name = object.name.clone();
        out.push(mesh);
    }
    Ok(out)
}

fn local_mesh(scene: &Scene, i: usize) -> Result<TriMesh, BuildError> {
    let object = &scene.objects[i];
    Ok(match &object.shape {
        Shape::Mesh(m) => {
            let path: PathBuf = scene.resolve_path(&m.path);
            let settings = LoadSettings {
                merge: m.object.is_none(),
                ..Default::default()
            };
            let (meshes, report) =
                load_obj(&path, &settings).map_err(|source| BuildError::Mesh {
                    object: object.name.clone(),
                    source,
                })?;
            for w in &report.warnings {
                eprintln!("warning: {}: {w}", path.display());
            }
            match &m.object {
                None => meshes.into_iter().next().ok_or_else(|| {
                    field_err(format!("objects.{i}.shape.path"), "the file has no mesh")
                })?,
                Some(name) => meshes
                    .into_iter()
                    .find(|x| &x.name == name)
                    .ok_or_else(|| {
                        field_err(
                            format!("objects.{i}.shape.object"),
                            format!("no object named `{name}` in {}", path.display()),
                        )
                    })?,
            }
        }
        Shape::Facade(f) => {
            let p = facade_params(f);
            let mut m = facade(&p);
            m.name = object.name.clone();
            m
        }
        Shape::Box(b) => box_mesh(Vec3::from(b.min), Vec3::from(b.max)),
        Shape::Sphere(s) => uv_sphere(Vec3::from(s.center), s.radius_m, 48),
        Shape::Incline(s) => incline(s.angle_deg, s.length_m, s.width_m, s.thickness_m),
    })
}

/// Applies an affine map to a mesh, reversing the winding when it mirrors.
fn apply_affine(mesh: &mut TriMesh, a: &Affine3A) {
    for p in &mut mesh.positions {
        *p = a.transform_point3(*p);
    }
    if a.matrix3.determinant() < 0.0 {
        for t in &mut mesh.triangles {
            t.swap(1, 2);
        }
    }
}

/// Builds the app for `scene`: validates it, loads meshes, builds SDFs and spawns walls and
/// emitters. The app is finished and ready for `rainstain::step`. Only the built-in kinds are
/// known ([`Registry::standard`]); [`build_app_with`] takes more.
pub fn build_app(scene: &Scene) -> Result<App, BuildError> {
    build_app_with(scene, &Registry::standard())
}

/// [`build_app`] with the kinds of `registry`: the scene's emitters and dirt models, built-in
/// or a plugin's, are built by their registered kinds, and the app keeps the registry
/// (as a resource) for its checkpoints.
pub fn build_app_with(scene: &Scene, registry: &Registry) -> Result<App, BuildError> {
    let (params, wall_params) = checked_params(scene)?;
    // Before the meshes and SDFs: a format no writer is registered for would fail at the end.
    registry
        .check_output_formats(&scene.outputs.formats)
        .map_err(|(field, message)| field_err(field, message))?;
    if let Some(w) = crate::weather::drain_warning(scene) {
        eprintln!("warning: {w}");
    }
    let domain = DomainBox::open(Vec3::from(scene.domain.min), Vec3::from(scene.domain.max));
    let meshes = object_meshes(scene)?;
    check_inside_domain(&meshes, &domain)?;
    let walls = build_walls(scene, meshes, &domain, params.support_radius_m)?;

    let mut app = App::new();
    app.insert_resource(params.clone());
    app.insert_resource(wall_params);
    app.insert_resource(domain);
    app.insert_resource(ParticleLimit {
        max_particles: scene.sph.max_particles,
        reached: false,
    });
    app.insert_resource(dirt_volume_settings(scene, params.support_radius_m));
    app.insert_resource(rainstain_dirt::ContactParams {
        interval_steps: scene.resolution.dirt_interval_steps,
        ..Default::default()
    });
    app.insert_resource(evaporation(scene));
    if let rainstain_scene::SurfaceTension::Akinci { gamma } = scene.sph.surface_tension {
        app.insert_resource(rainstain_surface_tension::SurfaceTensionParams { gamma });
    }
    add_plugins(&mut app, scene, registry)?;
    app.insert_resource(registry.clone());
    app.init_resource::<crate::weather::WeatherBook>();
    app.finish();
    app.cleanup();

    let world = app.world_mut();
    // Walls first: checkpoints match walls by entity (see `checkpoint::restore`).
    for wall in walls {
        world.spawn(wall);
    }
    spawn_emitters(world, scene, registry)?;
    Ok(app)
}

/// The SPH and wall parameters of `scene`, validated (the error names the scene field).
fn checked_params(scene: &Scene) -> Result<(SphParams, WallParams), BuildError> {
    scene.validate().map_err(BuildError::Invalid)?;
    if scene.sph.particle_mass_kg.is_some() {
        return Err(field_err(
            "sph.particle_mass_kg",
            "not supported: the mass follows from spacing_m and rest_density_kg_m3 so that a \
             rest lattice has the rest density; remove the field",
        ));
    }
    let params = sph_params(scene);
    params
        .validate()
        .map_err(|e| field_err(format!("sph.{}", e.field), e.to_string()))?;
    let wall_params = WallParams {
        adhesion_k_w: scene.wall.adhesion_k_w,
        wall_drag_per_s: scene.wall.drag_per_s,
        impact_friction: scene.wall.impact_friction,
        film_stiffness_ratio: scene.wall.film_stiffness_ratio,
        pinning_mu: scene.wall.pinning_mu,
        ..Default::default()
    };
    wall_params
        .validate()
        .map_err(|e| field_err(format!("wall.{}", e.field), e.to_string()))?;
    Ok((params, wall_params))
}

fn check_inside_domain(meshes: &[TriMesh], domain: &DomainBox) -> Result<(), BuildError> {
    for (i, m) in meshes.iter().enumerate() {
        let (lo, hi) = m.bounds();
        if !(lo.cmpge(domain.min).all() && hi.cmple(domain.max).all()) {
            return Err(field_err(
                format!("objects.{i}"),
                format!(
                    "object `{}` spans {lo:?}..{hi:?} m, not inside the domain {:?}..{:?} m",
                    m.name, domain.min, domain.max
                ),
            ));
        }
    }
    Ok(())
}

/// The plugins of a scene, in the order of `RainstainPlugins` (the order fixes the order of
/// systems that share a set): the core, every registered emitter kind, the walls with the
/// scene's boundary method, the dirt core, the dirt models the scene names, then the optional
/// surface tension.
fn add_plugins(app: &mut App, scene: &Scene, registry: &Registry) -> Result<(), BuildError> {
    app.add_plugins(SphPlugin);
    registry.add_emitter_plugins(app);
    registry
        .add_boundary_method(app, scene.wall.boundary.name())
        .map_err(|message| field_err("wall.boundary", message))?;
    app.add_plugins(DirtPlugin);
    registry
        .add_dirt_models(app, &scene.dirt)
        .map_err(|(field, message)| field_err(field, message))?;
    if let rainstain_scene::SurfaceTension::Akinci { .. } = scene.sph.surface_tension {
        app.add_plugins(rainstain_surface_tension::SurfaceTensionPlugin);
    }
    // Last, so that the default (WCSPH) schedule is the same as without the choice.
    if let PressureSolver::Dfsph(d) = &scene.sph.pressure_solver {
        app.insert_resource(dfsph_params(d));
        app.add_plugins(rainstain_pressure_dfsph::DfsphPlugin);
    }
    Ok(())
}

/// One wall per object and the ground slab. A mesh that is a box's surface (Box objects, the
/// ground slab, the incline, a box from a file) gets the box's exact field ([`BoxSdf`]); any
/// other its SDF at the scene's resolution (see [`wall_sdf`]).
fn build_walls(
    scene: &Scene,
    meshes: Vec<TriMesh>,
    domain: &DomainBox,
    h: f32,
) -> Result<Vec<Wall>, BuildError> {
    let mut walls = Vec::new();
    let mut add = |name: String, field: &str, mesh: TriMesh| -> Result<(), BuildError> {
        let sdf: SharedSdf = match BoxSdf::from_mesh(&mesh) {
            Some(b) => Arc::new(b),
            None => Arc::new(wall_sdf(scene, &mesh, field, h)?.sdf),
        };
        walls.push(Wall {
            name,
            sdf,
            mesh: Some(Arc::new(mesh)),
        });
        Ok(())
    };
    for (i, mesh) in meshes.into_iter().enumerate() {
        add(mesh.name.clone(), &format!("objects.{i}"), mesh)?;
    }
    // The ground is a slab over the domain's footprint rather than an endless plane: as a mesh
    // it gets a dirt volume, so water resting on it evaporates (and leaves its dirt there, as
    // the deposit at a wall's foot), and it is rendered and exported like any object.
    if let Some(g) = &scene.ground {
        let slab = ground_slab(
            Vec2::new(domain.min.x, domain.min.z),
            Vec2::new(domain.max.x, domain.max.z),
            g.height_m,
            4.0 * h,
        );
        add("ground".into(), "ground", slab)?;
    }
    Ok(walls)
}

/// The facade generator's parameters for a scene's `Facade` shape (also what tools that find
/// the sills, such as the streak figure, lay out).
pub fn facade_params(f: &rainstain_scene::FacadeShape) -> FacadeParams {
    FacadeParams {
        width: f.width_m,
        height: f.height_m,
        thickness: f.depth_m,
        columns: f.windows_per_floor,
        rows: f.floors,
        window: Vec2::new(f.window_width_m, f.window_height_m),
        window_recess: f.window_recess_m,
        sill_depth: f.sill_depth_m,
        sill_height: f.sill_thickness_m,
        sill_slope_deg: f.sill_slope_deg,
        window_bottom: f.window_bottom_m,
        sill_overhang: 0.2 * f.window_width_m,
        cornice: Vec2::new(f.cornice_height_m, f.cornice_depth_m),
        ledge: FacadeParams::default().ledge,
    }
}

/// The dirt cell from the particles (issue 12: at most a quarter of the spacing by default),
/// independent of the SDF; the volume reaches `h` beyond the mesh.
fn dirt_volume_settings(scene: &Scene, h: f32) -> DirtVolumeSettings {
    let voxel = (scene.resolution.dirt_cell_fraction * scene.sph.spacing_m).max(1e-4);
    DirtVolumeSettings {
        voxel_size_m: Some(voxel),
        margin_m: Some(h),
    }
}

fn evaporation(scene: &Scene) -> Evaporation {
    match scene.evaporation {
        rainstain_scene::Evaporation::Off => Evaporation {
            enabled: false,
            ..Default::default()
        },
        rainstain_scene::Evaporation::LifetimeS(t) => Evaporation {
            enabled: true,
            lifetime_s: t as f64,
        },
        rainstain_scene::Evaporation::RatePerS(r) => Evaporation {
            enabled: true,
            lifetime_s: 1.0 / r.max(1e-9) as f64,
        },
    }
}
