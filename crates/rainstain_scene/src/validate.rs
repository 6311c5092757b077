//! `Scene::validate`: the rules a scene must keep before a run starts. Each error names the
//! field (as a `--set` path) and the limit it breaks. What needs a loaded mesh (a mesh outside
//! the domain, a mesh that is not watertight) is checked at load time, not here.

mod dirt_rules;
mod emitter_rules;
mod output_rules;

pub use dirt_rules::DirtRules;
pub use emitter_rules::EmitterRules;
pub use output_rules::OutputRules;

use crate::schema::{Aabb, EmitterSection, Eos, Evaporation, Object, Shape, TimeStep};
use crate::tree::Node;
use crate::{Scene, SceneError};

/// The smallest SDF grid resolution accepted.
pub const MIN_SDF_NODES: u32 = 8;
/// The largest SDF grid resolution accepted (1024³ floats are 4 GiB).
pub const MAX_SDF_NODES: u32 = 1024;

/// The broken rules found so far; each kind's checks ([`EmitterRules::check`],
/// [`DirtRules::check`]) add to it. A rule on a number that is not finite is left to the
/// finiteness check, which names it already.
pub struct Checker {
    errors: Vec<SceneError>,
}

impl Checker {
    /// Field `field` (a `--set` path such as `emitters.0.rate`) breaks a rule: `message` says
    /// which and what was found.
    pub fn fail(&mut self, field: impl Into<String>, message: impl Into<String>) {
        self.errors.push(SceneError::invalid(field, message));
    }

    /// `v` must be > 0.
    pub fn positive(&mut self, field: &str, v: f32) {
        if v.is_finite() && v <= 0.0 {
            self.fail(field, format!("must be > 0, got {v}"));
        }
    }

    /// `v` must be >= 0.
    pub fn non_negative(&mut self, field: &str, v: f32) {
        if v.is_finite() && v < 0.0 {
            self.fail(field, format!("must be >= 0, got {v}"));
        }
    }

    /// `min` < `max` on every axis (3 axes x, y, z, or 2 axes x, z).
    pub fn ordered(&mut self, field: &str, min: &[f32], max: &[f32]) {
        const AXES: [&str; 3] = ["x", "y", "z"];
        for i in 0..min.len() {
            if min[i].is_finite() && max[i].is_finite() && min[i] >= max[i] {
                let axis = if min.len() == 2 {
                    ["x", "z"][i]
                } else {
                    AXES[i]
                };
                self.fail(
                    field,
                    format!(
                        "min must be < max on every axis, but on {axis} min = {} >= max = {}",
                        min[i], max[i]
                    ),
                );
            }
        }
    }
}

fn fmt3(v: [f32; 3]) -> String {
    format!("[{}, {}, {}]", v[0], v[1], v[2])
}

fn norm(v: [f32; 3]) -> f32 {
    (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt()
}

impl Scene {
    /// Checks every rule and returns all broken ones, each naming the field (as a `--set`
    /// path) and the limit (an empty scene is valid). Rules: positive sizes, densities, masses,
    /// stiffness and times; `spacing_m < support_radius_m`; a fixed time step within the CFL,
    /// force and viscous bounds ([`Sph::stable_dt_s`](crate::Sph::stable_dt_s)); min < max for
    /// every box; emitters that emit something (area, rate, start/stop, inside the domain);
    /// analytic objects and fit boxes that meet the domain; finite numbers everywhere;
    /// `threads >= 1`; `resolution.sdf_nodes` in 8 ..= 1024 when set;
    /// `resolution.sdf_spacing_fraction` in (0, 1]. What needs a loaded mesh (a mesh
    /// outside the domain, one that is not watertight) is left to load time.
    ///
    /// ```
    /// let mut scene = rainstain_scene::Scene::default();
    /// scene.sph.support_radius_m = -1.0;
    /// let errors = scene.validate().unwrap_err();
    /// assert!(errors[0].to_string().starts_with("sph.support_radius_m: must be > 0"));
    /// ```
    pub fn validate(&self) -> Result<(), Vec<SceneError>> {
        let mut c = Checker { errors: Vec::new() };
        self.check_finite(&mut c);
        self.check_run(&mut c);
        self.check_sph(&mut c);
        self.check_wall(&mut c);
        for (i, o) in self.objects.iter().enumerate() {
            self.check_object(&mut c, &format!("objects.{i}"), o);
        }
        for (i, e) in self.emitters.iter().enumerate() {
            self.check_emitter(&mut c, &format!("emitters.{i}"), e);
        }
        self.check_dirt(&mut c);
        self.check_weather(&mut c);
        self.check_outputs(&mut c);
        if c.errors.is_empty() {
            Ok(())
        } else {
            Err(c.errors)
        }
    }

    /// Every number anywhere in the scene must be finite.
    fn check_finite(&self, c: &mut Checker) {
        let Ok(tree) = Node::from_value(self) else {
            return;
        };
        tree.for_each_leaf(&mut String::new(), &mut |path, text| {
            if matches!(text, "NaN" | "inf" | "-inf") {
                c.fail(path, format!("must be a finite number, got {text}"));
            }
        });
    }

    fn check_run(&self, c: &mut Checker) {
        c.positive("duration_s", self.duration_s);
        if self.threads == Some(0) {
            c.fail("threads", "must be >= 1 (or None for one per core), got 0");
        }
        c.ordered("domain", &self.domain.min, &self.domain.max);
        if let Some(n) = self.resolution.sdf_nodes
            && !(MIN_SDF_NODES..=MAX_SDF_NODES).contains(&n)
        {
            c.fail(
                "resolution.sdf_nodes",
                format!("must be in {MIN_SDF_NODES} ..= {MAX_SDF_NODES} (or None), got {n}"),
            );
        }
        let f = self.resolution.sdf_spacing_fraction;
        if f.is_finite() && !(f > 0.0 && f <= 1.0) {
            c.fail(
                "resolution.sdf_spacing_fraction",
                format!("must be > 0 and <= 1 (the SDF node spacing over sph.spacing_m), got {f}"),
            );
        }
        let f = self.resolution.dirt_cell_fraction;
        if !(f.is_finite() && f > 0.0 && f <= 1.0) {
            c.fail(
                "resolution.dirt_cell_fraction",
                format!("must be in (0, 1] (the dirt cell over sph.spacing_m), got {f}"),
            );
        }
        let k = self.resolution.dirt_interval_steps;
        if !(1..=16).contains(&k) {
            c.fail(
                "resolution.dirt_interval_steps",
                format!("must be 1 ..= 16 (fluid steps per dirt exchange), got {k}"),
            );
        }
        if let Some(r) = self.resolution.dirt_voxel_ratio {
            c.fail(
                "resolution.dirt_voxel_ratio",
                format!(
                    "was removed (got {r}); the dirt cell no longer follows the SDF: write \
                     `dirt_cell_fraction: F` (the cell over sph.spacing_m, default 0.25)"
                ),
            );
        }
        if let Some(g) = &self.ground {
            let (lo, hi) = (self.domain.min[1], self.domain.max[1]);
            if g.height_m.is_finite() && (g.height_m < lo || g.height_m >= hi) {
                c.fail(
                    "ground.height_m",
                    format!(
                        "the ground plane must lie inside the domain's y range {lo} ..< {hi}, got {}",
                        g.height_m
                    ),
                );
            }
        }
    }

    fn check_sph(&self, c: &mut Checker) {
        let s = &self.sph;
        let h = s.support_radius_m;
        c.positive("sph.spacing_m", s.spacing_m);
        c.positive("sph.support_radius_m", h);
        if h > 0.0 && s.spacing_m > 0.0 && s.spacing_m >= h {
            c.fail(
                "sph.spacing_m",
                format!(
                    "must be < sph.support_radius_m = {h} (a particle needs neighbours), got {}",
                    s.spacing_m
                ),
            );
        }
        c.positive("sph.rest_density_kg_m3", s.rest_density_kg_m3);
        if let crate::SurfaceTension::Akinci { gamma } = s.surface_tension {
            c.non_negative("sph.surface_tension.gamma", gamma);
        }
        if let crate::PressureSolver::Dfsph(d) = &s.pressure_solver {
            check_dfsph(c, d);
        }
        if let Some(m) = s.particle_mass_kg {
            c.positive("sph.particle_mass_kg", m);
        }
        c.positive("sph.stiffness_k", s.stiffness_k);
        c.non_negative("sph.viscosity_mu", s.viscosity_mu);
        if let Eos::Tait { gamma } = s.eos
            && gamma.is_finite()
            && gamma < 1.0
        {
            c.fail("sph.eos.gamma", format!("must be >= 1, got {gamma}"));
        }
        if s.max_particles == 0 {
            c.fail("sph.max_particles", "must be > 0, got 0");
        }
        match s.time_step {
            TimeStep::Adaptive { cfl, max_dt_s } => {
                if cfl.is_finite() && (cfl <= 0.0 || cfl > 1.0) {
                    c.fail(
                        "sph.time_step.cfl",
                        format!("must be in 0 <.. 1, got {cfl}"),
                    );
                }
                c.positive("sph.time_step.max_dt_s", max_dt_s);
            }
            TimeStep::Fixed { dt_s } => {
                c.positive("sph.time_step.dt_s", dt_s);
                self.check_fixed_dt(c, dt_s);
            }
        }
    }

    fn check_fixed_dt(&self, c: &mut Checker, dt: f32) {
        let s = &self.sph;
        let h = s.support_radius_m;
        if !(dt > 0.0 && h > 0.0 && s.stiffness_k > 0.0 && s.rest_density_kg_m3 > 0.0) {
            return; // the inputs are already reported
        }
        let field = "sph.time_step.dt_s";
        let sound = s.speed_of_sound_m_s();
        let cfl = 0.4 * h / sound;
        if dt > cfl {
            c.fail(
                field,
                format!(
                    "{dt} s breaks the CFL bound 0.4 h / c = 0.4 × {h} / {sound:.3} = {cfl:.3e} s \
                     (c = sqrt(sph.stiffness_k))"
                ),
            );
        }
        let g = s.gravity_magnitude();
        if g > 0.0 {
            let force = 0.25 * (h / g).sqrt();
            if dt > force {
                c.fail(
                    field,
                    format!("{dt} s breaks the force bound 0.25 sqrt(h / |g|) = {force:.3e} s"),
                );
            }
        }
        if s.viscosity_mu > 0.0 {
            let visc = 0.125 * h * h * s.rest_density_kg_m3 / s.viscosity_mu;
            if dt > visc {
                c.fail(
                    field,
                    format!("{dt} s breaks the viscous bound 0.125 h² rho_0 / mu = {visc:.3e} s"),
                );
            }
        }
    }

    fn check_wall(&self, c: &mut Checker) {
        c.non_negative("wall.adhesion_k_w", self.wall.adhesion_k_w);
        c.non_negative("wall.drag_per_s", self.wall.drag_per_s);
        c.non_negative("wall.film_stiffness_ratio", self.wall.film_stiffness_ratio);
        c.non_negative("wall.pinning_mu", self.wall.pinning_mu);
        let f = self.wall.impact_friction;
        if f.is_finite() && !(0.0..=1.0).contains(&f) {
            c.fail(
                "wall.impact_friction",
                format!("must be in 0 ..= 1, got {f}"),
            );
        }
    }

    fn check_object(&self, c: &mut Checker, at: &str, o: &Object) {
        let f = |name: &str| format!("{at}.{name}");
        match &o.shape {
            Shape::Mesh(m) => {
                if m.path.trim().is_empty() {
                    c.fail(f("shape.path"), "a Mesh needs the path of an OBJ file");
                }
            }
            Shape::Facade(s) => {
                for (name, v) in [
                    ("width_m", s.width_m),
                    ("height_m", s.height_m),
                    ("depth_m", s.depth_m),
                    ("window_width_m", s.window_width_m),
                    ("window_height_m", s.window_height_m),
                ] {
                    c.positive(&f(&format!("shape.{name}")), v);
                }
                for (name, v) in [
                    ("window_recess_m", s.window_recess_m),
                    ("sill_depth_m", s.sill_depth_m),
                    ("sill_thickness_m", s.sill_thickness_m),
                    ("cornice_depth_m", s.cornice_depth_m),
                    ("cornice_height_m", s.cornice_height_m),
                ] {
                    c.non_negative(&f(&format!("shape.{name}")), v);
                }
                let across = s.windows_per_floor as f32 * s.window_width_m;
                if s.width_m > 0.0 && across >= s.width_m {
                    c.fail(
                        f("shape.windows_per_floor"),
                        format!(
                            "{} windows of {} m do not fit in a facade {} m wide",
                            s.windows_per_floor, s.window_width_m, s.width_m
                        ),
                    );
                }
                let up = s.floors as f32 * s.window_height_m;
                if s.height_m > 0.0 && up >= s.height_m {
                    c.fail(
                        f("shape.floors"),
                        format!(
                            "{} floors of {} m windows do not fit in a facade {} m high",
                            s.floors, s.window_height_m, s.height_m
                        ),
                    );
                }
                if !(0.0..45.0).contains(&s.sill_slope_deg) {
                    c.fail(
                        f("shape.sill_slope_deg"),
                        format!("must be in 0 ..< 45 degrees, got {}", s.sill_slope_deg),
                    );
                }
                if let Some(b) = s.window_bottom_m {
                    let band = (s.height_m - s.cornice_height_m) / s.floors.max(1) as f32;
                    let room = band - s.window_height_m;
                    if !(b >= s.sill_thickness_m && b <= room) {
                        c.fail(
                            f("shape.window_bottom_m"),
                            format!(
                                "must leave the sill ({} m) and the window ({} m) inside a floor \
                                 band of {band} m: \
                                 between {} and {room}, got {b}",
                                s.sill_thickness_m, s.window_height_m, s.sill_thickness_m
                            ),
                        );
                    }
                }
                if s.depth_m > 0.0 && s.window_recess_m >= s.depth_m {
                    c.fail(
                        f("shape.window_recess_m"),
                        format!(
                            "must be < shape.depth_m = {}, got {}",
                            s.depth_m, s.window_recess_m
                        ),
                    );
                }
            }
            Shape::Box(b) => c.ordered(&f("shape"), &b.min, &b.max),
            Shape::Sphere(s) => c.positive(&f("shape.radius_m"), s.radius_m),
            Shape::Incline(s) => {
                if s.angle_deg.is_finite() && !(0.0..90.0).contains(&s.angle_deg) {
                    c.fail(
                        f("shape.angle_deg"),
                        format!("must be in 0 ..< 90, got {}", s.angle_deg),
                    );
                }
                c.positive(&f("shape.length_m"), s.length_m);
                c.positive(&f("shape.width_m"), s.width_m);
                c.positive(&f("shape.thickness_m"), s.thickness_m);
            }
        }
        for (i, &s) in o.transform.scale.iter().enumerate() {
            if s.is_finite() && s <= 0.0 {
                c.fail(
                    f(&format!("transform.scale.{i}")),
                    format!("must be > 0 (mirroring is not supported), got {s}"),
                );
            }
        }
        if let Some(fit) = &o.fit_into {
            c.ordered(&f("fit_into"), &fit.min, &fit.max);
        }
        if let Some(bounds) = o.world_bounds() {
            self.check_overlaps_domain(c, at, o, &bounds);
        }
    }

    fn check_overlaps_domain(&self, c: &mut Checker, at: &str, o: &Object, b: &Aabb) {
        let finite = b.min.iter().chain(&b.max).all(|v| v.is_finite());
        if finite && !b.overlaps(self.domain.min, self.domain.max) {
            let (field, what) = if o.fit_into.is_some() {
                (
                    format!("{at}.fit_into"),
                    "the fit_into box (plus translation)",
                )
            } else {
                (format!("{at}.transform"), "the transformed shape")
            };
            c.fail(
                field,
                format!(
                    "{what} spans {} .. {}, entirely outside the domain {} .. {}",
                    fmt3(b.min),
                    fmt3(b.max),
                    fmt3(self.domain.min),
                    fmt3(self.domain.max)
                ),
            );
        }
    }

    fn check_emitter(&self, c: &mut Checker, at: &str, e: &EmitterSection) {
        e.rules().check(self, at, c);
    }

    fn check_dirt(&self, c: &mut Checker) {
        for (i, m) in self.dirt.iter().enumerate() {
            m.rules().check(&format!("dirt.{i}"), c);
            // A model is one plugin: listed twice, the second would be built over the first.
            let kind = m.kind();
            let first = self.dirt.iter().position(|d| d.kind() == kind);
            if let Some(j) = first.filter(|&j| j < i) {
                c.fail(
                    format!("dirt.{i}"),
                    format!("`{kind}` is listed already as dirt.{j}: list each dirt model once"),
                );
            }
        }
        match self.evaporation {
            Evaporation::Off => {}
            Evaporation::LifetimeS(t) => c.positive("evaporation", t),
            Evaporation::RatePerS(r) => c.positive("evaporation", r),
        }
    }

    fn check_weather(&self, c: &mut Checker) {
        let w = &self.weather;
        if !(1..=crate::MAX_EVENTS).contains(&w.events) {
            c.fail(
                "weather.events",
                format!(
                    "must be in 1 ..= {} (rain events), got {}",
                    crate::MAX_EVENTS,
                    w.events
                ),
            );
        }
        c.non_negative("weather.dry_spell_days", w.dry_spell_days);
        c.positive("weather.initial_dust_days", w.initial_dust_days);
    }

    fn check_outputs(&self, c: &mut Checker) {
        for (i, cam) in self.cameras.iter().enumerate() {
            let f = |name: &str| format!("cameras.{i}.{name}");
            let fov = cam.fov_y_deg;
            if fov.is_finite() && (fov <= 0.0 || fov >= 180.0) {
                c.fail(f("fov_y_deg"), format!("must be in 0 <..< 180, got {fov}"));
            }
            let dir = [0, 1, 2].map(|a| cam.target[a] - cam.eye[a]);
            let dn = norm(dir);
            let un = norm(cam.up);
            if dn == 0.0 {
                c.fail(f("target"), "must differ from eye");
            } else if un == 0.0 {
                c.fail(f("up"), "must be a non-zero direction");
            } else if dn.is_finite() && un.is_finite() {
                let cross = [
                    dir[1] * cam.up[2] - dir[2] * cam.up[1],
                    dir[2] * cam.up[0] - dir[0] * cam.up[2],
                    dir[0] * cam.up[1] - dir[1] * cam.up[0],
                ];
                if norm(cross) <= 1e-6 * dn * un {
                    c.fail(f("up"), "must not be parallel to the view direction");
                }
            }
        }
        let o = &self.outputs;
        if !(16..=16384).contains(&o.image_px) {
            c.fail(
                "outputs.image_px",
                format!("must be in 16 ..= 16384, got {}", o.image_px),
            );
        }
        if !(512..=8192).contains(&o.texture_px) {
            c.fail(
                "outputs.texture_px",
                format!("must be in 512 ..= 8192, got {}", o.texture_px),
            );
        }
        for (i, f) in o.formats.iter().enumerate() {
            let at = format!("outputs.formats.{i}");
            f.rules().check(&at, c);
            // A format writes its files under its own names: listed twice, the second would
            // overwrite the first.
            let kind = f.kind();
            let first = o.formats.iter().position(|g| g.kind() == kind);
            if let Some(j) = first.filter(|&j| j < i) {
                c.fail(
                    at,
                    format!(
                        "`{kind}` is listed already as outputs.formats.{j}: list each output \
                         format once"
                    ),
                );
            }
        }
        if o.particles_every_steps == Some(0) {
            c.fail(
                "outputs.particles_every_steps",
                "must be > 0 (or None for never), got 0",
            );
        }
        if let Some(t) = o.timelapse_every_s {
            c.positive("outputs.timelapse_every_s", t);
        }
        if let Some(t) = o.checkpoint_every_s {
            c.positive("outputs.checkpoint_every_s", t);
        }
    }
}

/// `sph.pressure_solver: Dfsph(...)`.
fn check_dfsph(c: &mut Checker, d: &crate::DfsphSection) {
    let field = |name: &str| format!("sph.pressure_solver.{name}");
    for (name, v) in [
        ("density_tolerance", d.density_tolerance),
        ("max_density_tolerance", d.max_density_tolerance),
        ("divergence_tolerance", d.divergence_tolerance),
    ] {
        if !(v > 0.0 && v < 1.0) {
            c.fail(
                field(name),
                format!("must be a fraction in (0, 1), e.g. 0.001 for 0.1 %, got {v}"),
            );
        }
    }
    if d.max_iterations == 0 {
        c.fail(field("max_iterations"), "must be >= 1, got 0");
    }
    if d.min_iterations > d.max_iterations {
        c.fail(
            field("min_iterations"),
            format!(
                "must be <= max_iterations = {}, got {}",
                d.max_iterations, d.min_iterations
            ),
        );
    }
    if !(d.relaxation > 0.0 && d.relaxation <= 1.0) {
        c.fail(
            field("relaxation"),
            format!("must be in (0, 1], got {}", d.relaxation),
        );
    }
    if !(d.cfl > 0.0 && d.cfl <= 1.0) {
        c.fail(field("cfl"), format!("must be in (0, 1], got {}", d.cfl));
    }
    if !(d.max_dt_s.is_finite() && d.max_dt_s > 0.0) {
        c.fail(
            field("max_dt_s"),
            format!("must be a finite number > 0, got {}", d.max_dt_s),
        );
    }
}
