//! Building a ready-to-step [`App`] from a [`Scene`]: meshes, SDFs, walls, emitters, dirt.

use std::path::PathBuf;
use std::sync::Arc;

use bevy_app::{App, PluginGroup, PluginGroupBuilder};
use glam::{Affine3A, Vec2, Vec3};
use rainstain_dirt::{DirtVolumeSettings, Evaporation};
use rainstain_dirt_insoluble::{InsolubleDirtPlugin, InsolubleParams};
use rainstain_dirt_soluble::{SolubleDirtPlugin, SolubleParams};
use rainstain_emit::{BlockEmitter, DripLineEmitter, PointEmitter, RainEmitter, RainIntensity};
use rainstain_mesh::{
    FacadeParams, LoadSettings, MeshTransform, SdfSettings, TriMesh, box_mesh, facade, ground_slab,
    incline, load_obj, uv_sphere,
};
use rainstain_scene::{
    BoundaryMethod, DirtModel, EmitterSection, Eos, Intensity, Scene, Shape, TimeStep,
};
use rainstain_sph::{DomainBox, EquationOfState, ParticleLimit, SphParams, TimeStepMode};
use rainstain_wall::{Wall, WallParams, WallWeightsPlugin};

use crate::RainstainPlugins;
use crate::registry::Registry;

/// Why a scene could not be turned into an app.
#[derive(Debug, thiserror::Error)]
pub enum BuildError {
    /// The scene failed validation (every problem, one per line).
    #[error("{}", .0.iter().map(|e| e.to_string()).collect::<Vec<_>>().join("\n"))]
    Invalid(Vec<rainstain_scene::SceneError>),
    /// A mesh file could not be used.
    #[error("object `{object}`: {source}")]
    Mesh {
        /// The scene object.
        object: String,
        /// What the loader said (it names the file).
        source: rainstain_mesh::MeshError,
    },
    /// Something about one field.
    #[error("{field}: {message}")]
    Field {
        /// The scene field, e.g. `objects.0.shape.object`.
        field: String,
        /// What is wrong.
        message: String,
    },
}

fn field_err(field: impl Into<String>, message: impl Into<String>) -> BuildError {
    BuildError::Field {
        field: field.into(),
        message: message.into(),
    }
}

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

/// A seed per emitter, mixed from the scene seed (splitmix64), so emitters are independent.
fn emitter_seed(scene_seed: u64, index: usize) -> u64 {
    let mut z = scene_seed.wrapping_add(0x9E37_79B9_7F4A_7C15u64.wrapping_mul(index as u64 + 1));
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// Builds the app for `scene`: validates it, loads meshes, builds SDFs and spawns walls and
/// emitters. The app is finished and ready for `rainstain::step`. Only the built-in kinds are
/// known ([`Registry::standard`]); [`build_app_with`] takes more.
pub fn build_app(scene: &Scene) -> Result<App, BuildError> {
    build_app_with(scene, &Registry::standard())
}

/// [`build_app`] with the kinds of `registry`: the scene's `Plugin(kind: ...)` emitters and
/// dirt models are built by the registered kinds, and the app keeps the registry (as a
/// resource) for its checkpoints.
pub fn build_app_with(scene: &Scene, registry: &Registry) -> Result<App, BuildError> {
    let (params, wall_params) = checked_params(scene)?;
    let domain = DomainBox::open(Vec3::from(scene.domain.min), Vec3::from(scene.domain.max));
    let meshes = object_meshes(scene)?;
    check_inside_domain(&meshes, &domain)?;
    let (walls, sdf_cell) = build_walls(scene, meshes, &domain, params.support_radius_m)?;

    let mut app = App::new();
    app.insert_resource(params.clone());
    app.insert_resource(wall_params);
    app.insert_resource(domain);
    app.insert_resource(ParticleLimit {
        max_particles: scene.sph.max_particles,
        reached: false,
    });
    app.insert_resource(dirt_volume_settings(
        scene,
        sdf_cell,
        params.support_radius_m,
    ));
    insert_dirt_model_params(&mut app, scene, &params);
    app.insert_resource(evaporation(scene));
    if let rainstain_scene::SurfaceTension::Akinci { gamma } = scene.sph.surface_tension {
        app.insert_resource(rainstain_surface_tension::SurfaceTensionParams { gamma });
    }
    app.add_plugins(plugins_for(scene));
    add_registered_kinds(&mut app, scene, registry)?;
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

/// The plugins of a scene: the standard group with the scene's boundary method, without the
/// dirt models it does not name.
fn plugins_for(scene: &Scene) -> PluginGroupBuilder {
    let mut plugins = RainstainPlugins.build();
    if scene.wall.boundary == BoundaryMethod::BoundaryParticles {
        plugins = plugins
            .disable::<WallWeightsPlugin>()
            .add(rainstain_boundary_particles::BoundaryParticlesPlugin);
    }
    if let rainstain_scene::SurfaceTension::Akinci { .. } = scene.sph.surface_tension {
        plugins = plugins.add(rainstain_surface_tension::SurfaceTensionPlugin);
    }
    if insoluble_section(scene).is_none() {
        plugins = plugins.disable::<InsolubleDirtPlugin>();
    }
    if soluble_section(scene).is_none() {
        plugins = plugins.disable::<SolubleDirtPlugin>();
    }
    plugins
}

fn insoluble_section(scene: &Scene) -> Option<&rainstain_scene::InsolubleDirt> {
    scene.dirt.iter().find_map(|d| match d {
        DirtModel::Insoluble(x) => Some(x),
        _ => None,
    })
}

fn soluble_section(scene: &Scene) -> Option<&rainstain_scene::SolubleDirt> {
    scene.dirt.iter().find_map(|d| match d {
        DirtModel::Soluble(x) => Some(x),
        _ => None,
    })
}

/// One wall per object (its SDF at the scene's resolution) and the ground slab, with the
/// finest SDF cell, metres.
fn build_walls(
    scene: &Scene,
    meshes: Vec<TriMesh>,
    domain: &DomainBox,
    h: f32,
) -> Result<(Vec<Wall>, f32), BuildError> {
    let mut sdf_cell = f32::INFINITY;
    let settings = SdfSettings {
        max_nodes: scene.resolution.sdf_nodes,
        margin_m: 2.0 * h,
        ..Default::default()
    };
    let mut walls = Vec::new();
    for (i, mesh) in meshes.into_iter().enumerate() {
        let sdf = rainstain_mesh::SdfGrid::build(&mesh, &settings)
            .map_err(|e| field_err(format!("objects.{i}"), e.to_string()))?;
        sdf_cell = sdf_cell.min(sdf.cell_m);
        walls.push(Wall {
            name: mesh.name.clone(),
            sdf: Arc::new(sdf),
            mesh: Some(Arc::new(mesh)),
        });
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
        let sdf = rainstain_mesh::SdfGrid::build(&slab, &settings)
            .map_err(|e| field_err("ground", e.to_string()))?;
        walls.push(Wall {
            name: "ground".into(),
            sdf: Arc::new(sdf),
            mesh: Some(Arc::new(slab)),
        });
    }
    Ok((walls, sdf_cell))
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

/// Dirt voxels at least as fine as the SDF and half the support radius `h`.
fn dirt_volume_settings(scene: &Scene, sdf_cell: f32, h: f32) -> DirtVolumeSettings {
    let voxel = (sdf_cell.min(0.5 * h) * scene.resolution.dirt_voxel_ratio).max(1e-4);
    DirtVolumeSettings {
        voxel_size_m: Some(voxel),
        margin_m: Some(h),
    }
}

/// The parameters of the dirt models the scene names.
fn insert_dirt_model_params(app: &mut App, scene: &Scene, params: &SphParams) {
    if let Some(d) = insoluble_section(scene) {
        app.insert_resource(InsolubleParams {
            base_kg_m2: d.base_kg_m2 as f64,
            floor_kg_m2: d.floor_kg_m2 as f64,
            exponent: d.exponent_p as f64,
            up: Vec3::from(d.up),
            pickup_per_m: d.pickup_per_m as f64,
            capacity_kg: d.capacity_kg as f64,
            deposit_speed_m_s: d.deposit_speed_m_s,
            deposit_per_s: d.deposit_per_s as f64,
        });
    }
    if let Some(d) = soluble_section(scene) {
        app.insert_resource(SolubleParams {
            concentration_kg_per_kg: d.concentration_kg_m3 as f64
                / params.rest_density_kg_m3 as f64,
            transfer_per_s: d.transfer_per_s as f64,
        });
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

/// The registered dirt models the scene names, and the plugins of the registered emitter
/// kinds it uses (once per kind).
fn add_registered_kinds(
    app: &mut App,
    scene: &Scene,
    registry: &Registry,
) -> Result<(), BuildError> {
    for (i, d) in scene.dirt.iter().enumerate() {
        if let DirtModel::Plugin(p) = d {
            let kind = registry
                .need_dirt_model(&p.kind)
                .map_err(|e| field_err(format!("dirt.{i}.kind"), e))?;
            kind.build(app, &p.params)
                .map_err(|e| field_err(format!("dirt.{i}.params"), e))?;
        }
    }
    let mut added: Vec<&str> = Vec::new();
    for (i, e) in scene.emitters.iter().enumerate() {
        if let EmitterSection::Plugin(p) = e {
            let kind = registry
                .need_emitter(&p.kind)
                .map_err(|e| field_err(format!("emitters.{i}.kind"), e))?;
            if !added.contains(&kind.name) {
                added.push(kind.name);
                kind.add_plugin(app);
            }
        }
    }
    Ok(())
}

/// The seed of rain event `event` (0-based): the scene's own for the first, so that a run of
/// one event is the plain run; mixed from it and the index (splitmix64) for the others.
pub fn event_seed(scene_seed: u64, event: u32) -> u64 {
    if event == 0 {
        scene_seed
    } else {
        emitter_seed(scene_seed ^ 0x5EED_0F_E4E7_u64, event as usize)
    }
}

/// Spawns one emitter entity per scene emitter for the first rain event.
fn spawn_emitters(
    world: &mut bevy_ecs::world::World,
    scene: &Scene,
    registry: &Registry,
) -> Result<(), BuildError> {
    spawn_event_emitters(world, scene, registry, 0)
}

/// Spawns one emitter entity per scene emitter for rain event `event` (0-based), each with
/// its own seed from [`event_seed`]; the built-in emitters' times count from the event's
/// start, `event × duration_s` (a plugin emitter's parameters are its own: it gets the
/// event's seed, its times are read as the run's).
pub fn spawn_event_emitters(
    world: &mut bevy_ecs::world::World,
    scene: &Scene,
    registry: &Registry,
    event: u32,
) -> Result<(), BuildError> {
    let offset = f64::from(event) * f64::from(scene.duration_s);
    let scene_seed = event_seed(scene.seed, event);
    for (i, e) in scene.emitters.iter().enumerate() {
        let seed = emitter_seed(scene_seed, i);
        let times = |start: f32, stop: Option<f32>| {
            (
                offset + f64::from(start),
                stop.map(|s| offset + f64::from(s)),
            )
        };
        match e {
            EmitterSection::Rain(r) => {
                let (start, stop) = times(r.start_s, r.stop_s);
                let intensity = match r.intensity {
                    Intensity::MmPerHour(x) => RainIntensity::MmPerHour(x),
                    Intensity::DropsPerSecondPerM2(x) => RainIntensity::DropsPerSecondPerM2(x),
                };
                world.spawn(
                    RainEmitter::new(
                        Vec2::from(r.area_min),
                        Vec2::from(r.area_max),
                        r.height_m,
                        intensity,
                        seed,
                    )
                    .with_drop_speed(r.drop_speed_m_s)
                    .with_wind(Vec3::from(r.wind_m_s))
                    .with_times(start, stop),
                );
            }
            EmitterSection::DripLine(d) => {
                let (start, stop) = times(d.start_s, d.stop_s);
                world.spawn(
                    DripLineEmitter::new(
                        Vec3::from(d.from),
                        Vec3::from(d.to),
                        d.rate_drops_per_s,
                        seed,
                    )
                    .with_velocity(Vec3::from(d.velocity_m_s))
                    .with_times(start, stop),
                );
            }
            EmitterSection::Point(p) => {
                let (start, stop) = times(p.start_s, p.stop_s);
                world.spawn(
                    PointEmitter::new(
                        Vec3::from(p.position),
                        p.rate_drops_per_s,
                        Vec3::from(p.velocity_m_s),
                        seed,
                    )
                    .with_times(start, stop),
                );
            }
            EmitterSection::Block(b) => {
                world.spawn(
                    BlockEmitter::new(Vec3::from(b.min), Vec3::from(b.max))
                        .with_velocity(Vec3::from(b.velocity_m_s))
                        .with_time(offset + f64::from(b.at_s)),
                );
            }
            EmitterSection::Plugin(p) => registry
                .need_emitter(&p.kind)
                .and_then(|kind| kind.spawn(world, &p.params, seed))
                .map_err(|e| field_err(format!("emitters.{i}.params"), e))?,
        }
    }
    Ok(())
}
