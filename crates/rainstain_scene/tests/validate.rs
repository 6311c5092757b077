//! Each validation rule triggers, naming the field and the limit.

use rainstain_scene::{Scene, SceneError};

/// Applies the overrides to the (valid) default scene and returns the validation errors.
fn errors(overrides: &[&str]) -> Vec<SceneError> {
    let mut scene = Scene::default_scene();
    scene.validate().expect("the default scene is valid");
    for o in overrides {
        scene.apply_override(o).unwrap_or_else(|e| panic!("{e}"));
    }
    scene.validate().err().unwrap_or_default()
}

/// Asserts that the overrides give an error on `field` whose message contains `needle`.
#[track_caller]
fn rejects(overrides: &[&str], field: &str, needle: &str) {
    let errors = errors(overrides);
    let found = errors
        .iter()
        .any(|e| e.field() == Some(field) && e.to_string().contains(needle));
    let all: Vec<String> = errors.iter().map(ToString::to_string).collect();
    assert!(
        found,
        "{overrides:?}: expected an error on `{field}` containing {needle:?}, got {all:#?}"
    );
}

#[track_caller]
fn accepts(overrides: &[&str]) {
    let errors: Vec<String> = errors(overrides).iter().map(ToString::to_string).collect();
    assert!(errors.is_empty(), "{overrides:?}: {errors:#?}");
}

#[test]
fn message_format_names_field_and_limit() {
    let e = &errors(&["sph.support_radius_m=0"])[0];
    assert_eq!(e.field(), Some("sph.support_radius_m"));
    assert_eq!(e.to_string(), "sph.support_radius_m: must be > 0, got 0");
}

#[test]
fn all_errors_are_reported() {
    let e = errors(&["sph.spacing_m=-1", "threads=0", "duration_s=0"]);
    assert!(e.len() >= 3, "{e:?}");
}

#[test]
fn run_settings() {
    rejects(&["duration_s=0"], "duration_s", "must be > 0");
    rejects(&["threads=0"], "threads", ">= 1");
    accepts(&["threads=1"]);
    rejects(&["domain.min.1=2"], "domain", "on y min = 2 >= max = 1.85");
    rejects(&["domain.max.0=-0.75"], "domain", "on x");
    rejects(
        &["resolution.sdf_nodes=7"],
        "resolution.sdf_nodes",
        "8 ..= 1024",
    );
    accepts(&["resolution.sdf_nodes=8"]);
    rejects(
        &["resolution.sdf_nodes=4096"],
        "resolution.sdf_nodes",
        "got 4096",
    );
    accepts(&["resolution.sdf_nodes=None"]);
    rejects(
        &["resolution.sdf_spacing_fraction=0"],
        "resolution.sdf_spacing_fraction",
        "must be > 0 and <= 1",
    );
    rejects(
        &["resolution.sdf_spacing_fraction=1.5"],
        "resolution.sdf_spacing_fraction",
        "got 1.5",
    );
    accepts(&["resolution.sdf_spacing_fraction=1"]);
    accepts(&["resolution.sdf_spacing_fraction=0.25"]);
    rejects(
        &["resolution.dirt_cell_fraction=0"],
        "resolution.dirt_cell_fraction",
        "(0, 1]",
    );
    rejects(
        &["resolution.dirt_cell_fraction=1.5"],
        "resolution.dirt_cell_fraction",
        "got 1.5",
    );
    accepts(&["resolution.dirt_cell_fraction=0.125"]);
    // The removed field: refused in a scene file with what to write instead, and `--set`
    // lists the field that replaced it.
    let mut old = Scene::default_scene();
    old.resolution.dirt_voxel_ratio = Some(1.0);
    let e = old.validate().err().unwrap_or_default();
    assert!(
        e.iter().any(|e| {
            let s = e.to_string();
            s.contains("resolution.dirt_voxel_ratio") && s.contains("dirt_cell_fraction: F")
        }),
        "{e:?}"
    );
    let set = Scene::default_scene()
        .apply_override("resolution.dirt_voxel_ratio=1")
        .unwrap_err();
    assert!(set.to_string().contains("dirt_cell_fraction"), "{set}");
    rejects(
        &["ground.height_m=-1"],
        "ground.height_m",
        "inside the domain",
    );
}

#[test]
fn non_finite_numbers_anywhere() {
    rejects(&["sph.stiffness_k=NaN"], "sph.stiffness_k", "finite");
    rejects(
        &["objects.0.transform.translation.2=inf"],
        "objects.0.transform.translation.2",
        "finite",
    );
    rejects(
        &["emitters.0.wind_m_s.0=-inf"],
        "emitters.0.wind_m_s.0",
        "finite",
    );
    rejects(
        &["emitters.0.intensity=MmPerHour(NaN)"],
        "emitters.0.intensity.0",
        "finite",
    );
    rejects(
        &["outputs.timelapse_every_s=NaN"],
        "outputs.timelapse_every_s",
        "finite",
    );
}

#[test]
fn sph_parameters() {
    rejects(
        &["sph.support_radius_m=-0.02"],
        "sph.support_radius_m",
        "> 0",
    );
    rejects(&["sph.spacing_m=0"], "sph.spacing_m", "> 0");
    rejects(
        &["sph.spacing_m=0.02"],
        "sph.spacing_m",
        "< sph.support_radius_m = 0.02",
    );
    rejects(
        &["sph.rest_density_kg_m3=0"],
        "sph.rest_density_kg_m3",
        "> 0",
    );
    rejects(
        &["sph.particle_mass_kg=-0.001"],
        "sph.particle_mass_kg",
        "> 0",
    );
    accepts(&["sph.particle_mass_kg=0.001"]);
    rejects(&["sph.stiffness_k=0"], "sph.stiffness_k", "> 0");
    rejects(&["sph.viscosity_mu=-1"], "sph.viscosity_mu", ">= 0");
    accepts(&["sph.viscosity_mu=0"]);
    rejects(&["sph.eos=Tait(gamma: 0.5)"], "sph.eos.gamma", ">= 1");
    rejects(&["sph.max_particles=0"], "sph.max_particles", "> 0");
    rejects(
        &["sph.time_step=Adaptive(cfl: 1.5)"],
        "sph.time_step.cfl",
        "got 1.5",
    );
    rejects(
        &["sph.time_step=Adaptive(cfl: 0)"],
        "sph.time_step.cfl",
        "got 0",
    );
    rejects(
        &["sph.time_step=Adaptive(max_dt_s: 0)"],
        "sph.time_step.max_dt_s",
        "> 0",
    );
    rejects(
        &["sph.time_step=Fixed(dt_s: -1)"],
        "sph.time_step.dt_s",
        "> 0",
    );
}

#[test]
fn fixed_time_step_bounds() {
    // h = 0.02, k = 200: CFL bound 0.4 h / c = 5.66e-4 s.
    accepts(&["sph.time_step=Fixed(dt_s: 0.0005)"]);
    rejects(
        &["sph.time_step=Fixed(dt_s: 0.0006)"],
        "sph.time_step.dt_s",
        "CFL bound",
    );
    // A soft fluid passes CFL; gravity then bounds dt by 0.25 sqrt(h / |g|).
    rejects(
        &[
            "sph.stiffness_k=0.0001",
            "sph.viscosity_mu=0",
            "sph.time_step=Fixed(dt_s: 0.02)",
        ],
        "sph.time_step.dt_s",
        "force bound 0.25 sqrt(h / |g|) = 1.129e-2 s",
    );
    accepts(&[
        "sph.stiffness_k=0.0001",
        "sph.viscosity_mu=0",
        "sph.time_step=Fixed(dt_s: 0.011)",
    ]);
    // Without gravity nor CFL trouble, a large viscosity bounds dt.
    rejects(
        &[
            "sph.stiffness_k=0.0001",
            "sph.gravity_m_s2=[0, 0, 0]",
            "sph.viscosity_mu=100",
            "sph.time_step=Fixed(dt_s: 0.001)",
        ],
        "sph.time_step.dt_s",
        "viscous bound",
    );
    let scene = Scene::default_scene();
    assert!((scene.sph.stable_dt_s() - 0.4 * 0.02 / 200f32.sqrt()).abs() < 1e-9);
}

#[test]
fn wall() {
    rejects(&["wall.adhesion_k_w=-1"], "wall.adhesion_k_w", ">= 0");
    accepts(&["wall.adhesion_k_w=0"]);
    rejects(
        &["wall.impact_friction=1.5"],
        "wall.impact_friction",
        "0 ..= 1",
    );
}

#[test]
fn objects() {
    rejects(
        &["objects.0.transform.scale.1=0"],
        "objects.0.transform.scale.1",
        "> 0",
    );
    rejects(
        &["objects.0.transform.scale=-1"],
        "objects.0.transform.scale.0",
        "mirroring",
    );
    rejects(
        &["objects.0.transform.translation=[10, 0, 0]"],
        "objects.0.transform",
        "entirely outside the domain",
    );
    // Partly outside is allowed (particles there are removed anyway).
    accepts(&["objects.0.transform.translation=[0.5, 0, 0]"]);
    rejects(
        &["objects.0.fit_into=(min: [0, 0, 0], max: [0.5, 0, 0.5])"],
        "objects.0.fit_into",
        "on y min = 0 >= max = 0",
    );
    rejects(
        &["objects.0.fit_into=(min: [5, 0, 0], max: [6, 1, 1])"],
        "objects.0.fit_into",
        "entirely outside the domain",
    );
    // A mesh without a fit box is not checked against the domain (that needs the mesh).
    accepts(&[
        "objects.0.shape=Mesh(path: \"m.obj\")",
        "objects.0.transform.translation=[10, 0, 0]",
    ]);
    rejects(&["objects.0.shape=Mesh()"], "objects.0.shape.path", "OBJ");
    rejects(
        &["objects.0.shape=Box(min: [0, 0, 0], max: [0.1, 0.1, 0])"],
        "objects.0.shape",
        "on z",
    );
    rejects(
        &["objects.0.shape=Sphere(radius_m: 0)"],
        "objects.0.shape.radius_m",
        "> 0",
    );
    rejects(
        &["objects.0.shape=Incline(angle_deg: 90)"],
        "objects.0.shape.angle_deg",
        "0 ..< 90",
    );
    rejects(
        &["objects.0.shape=Incline(thickness_m: 0)"],
        "objects.0.shape.thickness_m",
        "> 0",
    );
    rejects(
        &["objects.0.shape.width_m=0"],
        "objects.0.shape.width_m",
        "> 0",
    );
    rejects(
        &["objects.0.shape.windows_per_floor=4"],
        "objects.0.shape.windows_per_floor",
        "do not fit",
    );
    rejects(
        &["objects.0.shape.floors=4"],
        "objects.0.shape.floors",
        "do not fit",
    );
    rejects(
        &["objects.0.shape.window_recess_m=0.3"],
        "objects.0.shape.window_recess_m",
        "< shape.depth_m",
    );
    rejects(
        &["objects.0.shape.sill_depth_m=-0.1"],
        "objects.0.shape.sill_depth_m",
        ">= 0",
    );
}

#[test]
fn rain_that_emits_nothing() {
    rejects(
        &["emitters.0.area_max=[-0.6, 0.25]"],
        "emitters.0.area_min",
        "on x",
    );
    rejects(
        &["emitters.0.intensity=MmPerHour(0)"],
        "emitters.0.intensity",
        "MmPerHour(0)",
    );
    rejects(
        &["emitters.0.intensity=DropsPerSecondPerM2(-5)"],
        "emitters.0.intensity",
        "emits nothing",
    );
    rejects(
        &["emitters.0.stop_s=0"],
        "emitters.0.stop_s",
        "> start_s = 0",
    );
    rejects(
        &["emitters.0.start_s=4", "emitters.0.stop_s=None"],
        "emitters.0.start_s",
        "after the end of the run",
    );
    rejects(&["emitters.0.start_s=-1"], "emitters.0.start_s", ">= 0");
    rejects(
        &["emitters.0.height_m=3"],
        "emitters.0.height_m",
        "outside the domain",
    );
    rejects(
        &["emitters.0.area_min=[5, 5]", "emitters.0.area_max=[6, 6]"],
        "emitters.0.area_min",
        "entirely outside",
    );
    rejects(
        &["emitters.0.drop_speed_m_s=-1"],
        "emitters.0.drop_speed_m_s",
        ">= 0",
    );
}

#[test]
fn other_emitters_that_emit_nothing() {
    rejects(
        &["emitters=[Point(position: [0, 5, 0.3])]"],
        "emitters.0.position",
        "outside the domain",
    );
    rejects(
        &["emitters=[Point(position: [0, 1, 0.3], rate_drops_per_s: 0)]"],
        "emitters.0.rate_drops_per_s",
        "> 0",
    );
    accepts(&["emitters=[Point(position: [0, 1, 0.3])]"]);
    rejects(
        &["emitters=[DripLine(from: [0, 5, 0], to: [1, 5, 0])]"],
        "emitters.0.from",
        "entirely outside",
    );
    accepts(&["emitters=[DripLine(from: [-2, 1, 0.3], to: [2, 1, 0.3])]"]);
    rejects(
        &["emitters=[DripLine(rate_drops_per_s: -1)]"],
        "emitters.0.rate_drops_per_s",
        "> 0",
    );
    rejects(
        &["emitters=[DripLine(start_s: 2, stop_s: 1)]"],
        "emitters.0.stop_s",
        "> start_s",
    );
    rejects(
        &["emitters=[Block(min: [0, 0, 0], max: [0.005, 0.1, 0.1])]"],
        "emitters.0.max",
        "thinner than sph.spacing_m",
    );
    rejects(
        &["emitters=[Block(min: [0, 0, 0], max: [0.1, 0, 0.1])]"],
        "emitters.0.min",
        "on y",
    );
    rejects(
        &["emitters=[Block(min: [5, 5, 5], max: [6, 6, 6])]"],
        "emitters.0.min",
        "entirely outside",
    );
    rejects(
        &[
            "sph.max_particles=100",
            "emitters=[Block(min: [0, 0, 0], max: [0.1, 0.1, 0.1])]",
        ],
        "emitters.0.max",
        "1000 particles, more than sph.max_particles = 100",
    );
    rejects(
        &["emitters=[Block(at_s: 10)]"],
        "emitters.0.at_s",
        "after the end of the run",
    );
}

#[test]
fn dirt_and_evaporation() {
    rejects(&["dirt.0.base_kg_m2=-1"], "dirt.0.base_kg_m2", ">= 0");
    rejects(&["dirt.0.up=[0, 0, 0]"], "dirt.0.up", "non-zero");
    rejects(&["dirt.0.capacity_kg=0"], "dirt.0.capacity_kg", "> 0");
    rejects(&["dirt.0.pickup_per_m=-2"], "dirt.0.pickup_per_m", ">= 0");
    rejects(
        &["dirt.1.concentration_kg_m3=0"],
        "dirt.1.concentration_kg_m3",
        "> 0",
    );
    rejects(&["dirt.1.transfer_per_s=0"], "dirt.1.transfer_per_s", "> 0");
    rejects(&["evaporation=LifetimeS(0)"], "evaporation", "> 0");
    rejects(&["evaporation=RatePerS(-1)"], "evaporation", "> 0");
    accepts(&["evaporation=Off"]);
}

#[test]
fn weather() {
    rejects(
        &["weather.events=0"],
        "weather.events",
        "must be in 1 ..= 10000",
    );
    rejects(&["weather.events=10001"], "weather.events", "got 10001");
    rejects(
        &["weather.dry_spell_days=-1"],
        "weather.dry_spell_days",
        ">= 0",
    );
    rejects(
        &["weather.initial_dust_days=0"],
        "weather.initial_dust_days",
        "> 0",
    );
    accepts(&["weather=(events: 4, dry_spell_days: 0)"]);
}

#[test]
fn cameras_and_outputs() {
    rejects(
        &["cameras=[(fov_y_deg: 180)]"],
        "cameras.0.fov_y_deg",
        "0 <..< 180",
    );
    rejects(
        &["cameras=[(eye: [1, 1, 1], target: [1, 1, 1])]"],
        "cameras.0.target",
        "differ",
    );
    rejects(
        &["cameras=[(eye: [0, 2, 0], target: [0, 0, 0], up: [0, 1, 0])]"],
        "cameras.0.up",
        "parallel",
    );
    accepts(&["cameras=[(), (name: \"top\", eye: [0, 3, 0.01])]"]);
    rejects(&["outputs.image_px=8"], "outputs.image_px", "16 ..= 16384");
    rejects(
        &["outputs.texture_px=100"],
        "outputs.texture_px",
        "512 ..= 8192",
    );
    rejects(
        &["outputs.particles_every_steps=0"],
        "outputs.particles_every_steps",
        "> 0",
    );
    rejects(
        &["outputs.timelapse_every_s=0"],
        "outputs.timelapse_every_s",
        "> 0",
    );
    rejects(
        &["outputs.checkpoint_every_s=0"],
        "outputs.checkpoint_every_s",
        "> 0",
    );
}

#[test]
fn the_pressure_solver_parses_and_its_settings_name_their_field() {
    accepts(&["sph.pressure_solver=Dfsph()"]);
    accepts(&["sph.pressure_solver=Dfsph(density_tolerance: 0.0005, max_dt_s: 0.002)"]);
    accepts(&[
        "sph.pressure_solver=Dfsph()",
        "sph.pressure_solver.max_iterations=20",
    ]);
    rejects(
        &["sph.pressure_solver=Dfsph(density_tolerance: 1.5)"],
        "sph.pressure_solver.density_tolerance",
        "must be a fraction in (0, 1)",
    );
    rejects(
        &["sph.pressure_solver=Dfsph(min_iterations: 5, max_iterations: 3)"],
        "sph.pressure_solver.min_iterations",
        "must be <= max_iterations = 3",
    );
    rejects(
        &["sph.pressure_solver=Dfsph(relaxation: 0)"],
        "sph.pressure_solver.relaxation",
        "must be in (0, 1]",
    );
    rejects(
        &["sph.pressure_solver=Dfsph(max_dt_s: -1)"],
        "sph.pressure_solver.max_dt_s",
        "must be a finite number > 0",
    );
    // A misspelt field or solver is a parse error that names it.
    let mut scene = Scene::default_scene();
    let e = scene
        .apply_override("sph.pressure_solver=Dfsph(tolerance: 0.001)")
        .unwrap_err();
    assert!(e.to_string().contains("tolerance"), "{e}");
    let e = scene
        .apply_override("sph.pressure_solver=Iisph()")
        .unwrap_err();
    assert!(e.to_string().contains("Dfsph"), "{e}");
    // The default stays the core's solver.
    assert_eq!(
        Scene::default_scene().sph.pressure_solver,
        rainstain_scene::PressureSolver::default()
    );
    assert!(matches!(
        Scene::default_scene().sph.pressure_solver,
        rainstain_scene::PressureSolver::Wcsph(_)
    ));
}
