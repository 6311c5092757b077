//! The paper's rain: drops at uniformly random points of a horizontal rectangle, falling
//! straight down or slanted by wind.

use bevy_app::{App, Plugin};
use bevy_ecs::prelude::*;
use glam::{Vec2, Vec3};
use rand::Rng;
use serde::{Deserialize, Serialize};

use crate::emitter::{EmitStep, Emitter, add_emitter};
use crate::rate::{
    EmissionState, EmitWindow, mm_per_hour_to_particles_per_s, validate_finite, validate_times,
};

/// How much rain falls.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub enum RainIntensity {
    /// Millimetres of water per hour, as weather reports give it (heavy rain: 10–50 mm/h).
    /// Converted with the particle volume (mass / ρ0): with the default 2 cm spacing a particle
    /// holds about 8 cm³, so 50 mm/h is under 2 drops/s/m² — simulations usually exaggerate it.
    MmPerHour(f32),
    /// SPH particles per second per m² of the rectangle.
    DropsPerSecondPerM2(f32),
}

impl RainIntensity {
    /// The number as given, whatever its unit.
    pub fn value(&self) -> f32 {
        match *self {
            RainIntensity::MmPerHour(v) | RainIntensity::DropsPerSecondPerM2(v) => v,
        }
    }

    /// Particles per second per m², for particles of `particle_volume_m3`.
    pub fn drops_per_s_per_m2(&self, particle_volume_m3: f64) -> f64 {
        match *self {
            RainIntensity::MmPerHour(mm_h) => {
                mm_per_hour_to_particles_per_s(mm_h as f64, 1.0, particle_volume_m3)
            }
            RainIntensity::DropsPerSecondPerM2(n) => n as f64,
        }
    }
}

/// Uniform random rain over a horizontal rectangle (x–z), at height `height_m`.
///
/// Each drop starts at a uniformly random x–z point of the rectangle with velocity
/// `(0, −drop_speed, 0) + wind`. Its height is randomised within one step's fall above the
/// rectangle (`y + u · fall speed · dt`, u uniform in [0, 1)), standing for the moment within
/// the step at which it crosses the rectangle, so that the drops of a step do not fall as a sheet.
///
/// Wind-driven rain: the rectangle stays the one given (drops *start* inside it and then drift
/// with the wind), so for slanted rain to cover an object the rectangle should be placed upwind,
/// shifted by about `wind / fall speed × height above the object`.
#[derive(Component, Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct RainEmitter {
    /// Corner of the rectangle, `(x, z)` metres.
    pub area_min: Vec2,
    /// Opposite corner, `(x, z)` metres, greater than `area_min` on both axes.
    pub area_max: Vec2,
    /// Height y of the rectangle, metres.
    pub height_m: f32,
    /// How much rain falls.
    pub intensity: RainIntensity,
    /// Initial falling speed of a drop along −y, m/s (≥ 0); gravity then accelerates it.
    pub drop_speed_m_s: f32,
    /// Wind velocity added to every new drop, m/s (zero: vertical rain).
    pub wind_m_s: Vec3,
    /// When the rain starts, seconds of simulated time.
    pub start_s: f64,
    /// When it stops, seconds; `None` = never.
    pub stop_s: Option<f64>,
    /// Seed of this emitter's random numbers.
    pub seed: u64,
    /// Run-time state (accumulator, generator); leave at its default.
    #[serde(default)]
    pub state: EmissionState,
}

impl RainEmitter {
    /// Vertical rain over `[area_min, area_max]` (x–z, metres) at `height_m`, falling at 4 m/s,
    /// from time 0 on.
    pub fn new(
        area_min: Vec2,
        area_max: Vec2,
        height_m: f32,
        intensity: RainIntensity,
        seed: u64,
    ) -> Self {
        Self {
            area_min,
            area_max,
            height_m,
            intensity,
            drop_speed_m_s: 4.0,
            wind_m_s: Vec3::ZERO,
            start_s: 0.0,
            stop_s: None,
            seed,
            state: EmissionState::default(),
        }
    }

    /// With this initial falling speed, m/s.
    pub fn with_drop_speed(mut self, drop_speed_m_s: f32) -> Self {
        self.drop_speed_m_s = drop_speed_m_s;
        self
    }

    /// With this wind velocity, m/s.
    pub fn with_wind(mut self, wind_m_s: Vec3) -> Self {
        self.wind_m_s = wind_m_s;
        self
    }

    /// Slanted rain: a horizontal wind along `direction_xz` (x, z; need not be normalised) such
    /// that new drops fall at `angle_rad` from the vertical: |wind| = drop speed · tan(angle).
    /// A zero direction leaves the rain vertical.
    pub fn with_slant(mut self, direction_xz: Vec2, angle_rad: f32) -> Self {
        let d = direction_xz.normalize_or_zero() * self.drop_speed_m_s * angle_rad.tan();
        self.wind_m_s = Vec3::new(d.x, 0.0, d.y);
        self
    }

    /// Active from `start_s` until `stop_s` (seconds; `None` = never stops).
    pub fn with_times(mut self, start_s: f64, stop_s: Option<f64>) -> Self {
        self.start_s = start_s;
        self.stop_s = stop_s;
        self
    }

    /// The rectangle's area, m² (0 when inverted).
    pub fn area_m2(&self) -> f64 {
        let d = (self.area_max - self.area_min).max(Vec2::ZERO);
        d.x as f64 * d.y as f64
    }

    /// The velocity of a new drop, m/s: the fall plus the wind.
    pub fn drop_velocity(&self) -> Vec3 {
        Vec3::new(0.0, -self.drop_speed_m_s, 0.0) + self.wind_m_s
    }

    /// Particles per second over the whole rectangle, for particles of `particle_volume_m3`.
    pub fn particles_per_s(&self, particle_volume_m3: f64) -> f64 {
        self.intensity.drops_per_s_per_m2(particle_volume_m3) * self.area_m2()
    }

    /// Checks every field; the error names the first bad one.
    pub fn validate(&self) -> Result<(), String> {
        if !(self.area_min.is_finite() && self.area_max.is_finite()) {
            return Err(format!(
                "`area_min` = {}, `area_max` = {}: expected finite corners, metres",
                self.area_min, self.area_max
            ));
        }
        for (axis, lo, hi) in [
            ("x", self.area_min.x, self.area_max.x),
            ("z", self.area_min.y, self.area_max.y),
        ] {
            if hi <= lo {
                return Err(format!(
                    "`area_max.{axis}` = {hi}: expected more than area_min.{axis} = {lo} \
                     (the rectangle has no area)"
                ));
            }
        }
        if !self.height_m.is_finite() {
            return Err(format!(
                "`height_m` = {}: expected a finite height, metres",
                self.height_m
            ));
        }
        let v = self.intensity.value();
        if !(v.is_finite() && v > 0.0) {
            return Err(format!(
                "`intensity` = {:?}: expected a finite number > 0",
                self.intensity
            ));
        }
        if !(self.drop_speed_m_s.is_finite() && self.drop_speed_m_s >= 0.0) {
            return Err(format!(
                "`drop_speed_m_s` = {}: expected a finite speed ≥ 0, m/s (downward)",
                self.drop_speed_m_s
            ));
        }
        validate_finite("wind_m_s", self.wind_m_s)?;
        validate_times(self.start_s, self.stop_s)
    }

    /// Advances the emitter over the step that starts at `now_s` and is expected to last `dt_s`:
    /// how many drops are due.
    pub fn advance(&mut self, now_s: f64, dt_s: f64, particle_volume_m3: f64) -> EmitWindow {
        let rate = self.particles_per_s(particle_volume_m3);
        self.state
            .accumulator
            .advance(rate, self.start_s, self.stop_s, now_s, dt_s)
    }

    /// Draws `n` drops of `window`, appending `(position m, velocity m/s)` to `out`.
    pub fn sample_drops(&mut self, window: &EmitWindow, n: usize, out: &mut Vec<(Vec3, Vec3)>) {
        let v = self.drop_velocity();
        let fall = (-v.y).max(0.0) as f64;
        let (lo, size) = (self.area_min, self.area_max - self.area_min);
        let y = self.height_m as f64;
        let rng = self.state.rng(self.seed);
        out.reserve(n);
        for _ in 0..n {
            let (ux, uz, ut): (f32, f32, f64) = (rng.random(), rng.random(), rng.random());
            let xz = lo + Vec2::new(ux, uz) * size;
            let h = (y + fall * window.lead_s(ut)) as f32;
            out.push((Vec3::new(xz.x, h, xz.y), v));
        }
    }
}

impl Emitter for RainEmitter {
    type Plan = EmitWindow;

    fn plan(&mut self, step: &EmitStep) -> Option<(usize, EmitWindow)> {
        let valid = self.validate();
        if !self.state.check("RainEmitter", valid) {
            return None;
        }
        let window = self.advance(step.now_s, step.dt_s, step.particle_volume_m3);
        Some((window.count, window))
    }

    fn sample(&mut self, window: EmitWindow, n: usize, _: &EmitStep, out: &mut Vec<(Vec3, Vec3)>) {
        self.sample_drops(&window, n, out);
    }
}

/// Adds the [`RainEmitter`] to the emit stage ([`add_emitter`]).
#[derive(Default)]
pub struct RainEmitterPlugin;

impl Plugin for RainEmitterPlugin {
    fn build(&self, app: &mut App) {
        add_emitter::<RainEmitter>(app);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rate::particle_volume_m3;
    use crate::test_util::*;
    #[allow(unused_imports)]
    use rainstain_sph::prelude::*;

    /// 1000 drops/s over the unit square at 1 m.
    fn rain(seed: u64) -> RainEmitter {
        RainEmitter::new(
            Vec2::splat(-0.5),
            Vec2::splat(0.5),
            1.0,
            RainIntensity::DropsPerSecondPerM2(1000.0),
            seed,
        )
    }

    #[test]
    fn rate_is_right_for_a_fixed_dt() {
        let mut app = app(fixed_params(), RainEmitterPlugin);
        let w = app.world_mut();
        w.spawn(rain(1));
        run_until(w, 1.0);
        // The last step emitted for [t, t + dt): 1 s in all.
        assert_close(emitted(w) as f64, 1000.0, 0.02);
        assert!((emitted(w) as i64 - 1000).abs() <= 1, "{}", emitted(w));
    }

    #[test]
    fn rate_is_right_for_a_varying_dt() {
        let mut app = app(fixed_params(), RainEmitterPlugin);
        let w = app.world_mut();
        w.spawn(rain(2));
        let mut i = 0u64;
        while w.resource::<SimClock>().time_s < 1.0 {
            // dt between 1e-4 and 5e-4 s in an irregular pattern.
            let dt = 1e-4 + 4e-4 * ((i * 7919) % 13) as f32 / 12.0;
            w.resource_mut::<SphParams>().time_step = TimeStepMode::Fixed { dt_s: dt };
            rainstain_sph::step(w).unwrap();
            i += 1;
        }
        assert_close(emitted(w) as f64, 1000.0, 0.02);
    }

    #[test]
    fn rate_is_right_with_the_adaptive_dt() {
        let mut app = app(SphParams::default(), RainEmitterPlugin);
        let w = app.world_mut();
        w.spawn(rain(3));
        run_until(w, 1.0);
        assert_close(emitted(w) as f64, 1000.0, 0.02);
    }

    #[test]
    fn mm_per_hour_uses_the_particle_volume() {
        let params = SphParams::default();
        let vol = particle_volume_m3(&params);
        let r = RainEmitter::new(
            Vec2::ZERO,
            Vec2::new(2.0, 0.5),
            1.0,
            RainIntensity::MmPerHour(50.0),
            0,
        );
        let want = 50.0 / 3.6e6 * 1.0 / vol;
        assert!((r.particles_per_s(vol) - want).abs() < 1e-9 * want);
        // One particle is close to one lattice cell of water.
        let cell = (params.spacing_m as f64).powi(3);
        assert!((vol / cell - 1.0).abs() < 0.1, "{vol} vs {cell}");
    }

    #[test]
    fn drops_start_in_the_rectangle_and_band_with_the_velocity() {
        let mut app = app(fixed_params(), RainEmitterPlugin);
        let w = app.world_mut();
        let wind = Vec3::new(1.0, 0.0, 0.5);
        let mut r = rain(4).with_wind(wind).with_drop_speed(5.0);
        r.intensity = RainIntensity::DropsPerSecondPerM2(400_000.0);
        let (lo, hi) = (r.area_min, r.area_max);
        w.spawn(r);
        let drops = spawn_once(w, crate::emit::<RainEmitter>);
        assert_eq!(drops.len(), 200);
        let band = 5.0 * DT_S;
        let (mut ymin, mut ymax) = (f32::MAX, f32::MIN);
        for (p, v) in &drops {
            assert!(
                p.x >= lo.x && p.x < hi.x && p.z >= lo.y && p.z < hi.y,
                "{p}"
            );
            assert!(p.y >= 1.0 && p.y <= 1.0 + band * 1.0001, "{p}");
            assert_eq!(*v, Vec3::new(0.0, -5.0, 0.0) + wind);
            ymin = ymin.min(p.y);
            ymax = ymax.max(p.y);
        }
        assert!(ymax - ymin > 0.8 * band, "heights are spread over the band");
    }

    #[test]
    fn slant_sets_a_horizontal_wind() {
        let r = rain(0)
            .with_drop_speed(4.0)
            .with_slant(Vec2::new(0.0, 2.0), std::f32::consts::FRAC_PI_4);
        assert!((r.wind_m_s - Vec3::new(0.0, 0.0, 4.0)).length() < 1e-5);
        let v = r.drop_velocity();
        assert!((v.z / -v.y - 1.0).abs() < 1e-5, "45°");
    }

    fn sample(seed: u64, steps: usize) -> Vec<(Vec3, Vec3)> {
        let mut r = rain(seed);
        let mut out = Vec::new();
        for i in 0..steps {
            let wdw = r.advance(i as f64 * 1e-3, 1e-3, 1e-6);
            r.sample_drops(&wdw, wdw.count, &mut out);
        }
        out
    }

    #[test]
    fn same_seed_same_drops_different_seed_different_drops() {
        let a = sample(11, 50);
        assert_eq!(a.len(), 50);
        assert_eq!(a, sample(11, 50));
        let b = sample(12, 50);
        assert_eq!(b.len(), a.len());
        assert!(a.iter().zip(&b).all(|(x, y)| x.0 != y.0));
    }

    #[test]
    fn same_seed_same_run() {
        let run = |seed| {
            let mut app = app(fixed_params(), RainEmitterPlugin);
            let w = app.world_mut();
            w.spawn(rain(seed));
            run_until(w, 0.05);
            particles(w)
        };
        let a = run(5);
        assert!(a.len() > 40);
        assert_eq!(a, run(5));
        assert_ne!(a, run(6));
    }

    #[test]
    fn a_deserialised_emitter_resumes_exactly() {
        let mut r = rain(9);
        let mut out = Vec::new();
        for i in 0..7 {
            let wdw = r.advance(i as f64 * 1.3e-3, 1.3e-3, 1e-6);
            r.sample_drops(&wdw, wdw.count, &mut out);
        }
        let json = serde_json::to_string(&r).unwrap();
        let mut copy: RainEmitter = serde_json::from_str(&json).unwrap();
        assert_eq!(copy, r);
        let (mut a, mut b) = (Vec::new(), Vec::new());
        for i in 7..20 {
            let wa = r.advance(i as f64 * 1.3e-3, 1.3e-3, 1e-6);
            r.sample_drops(&wa, wa.count, &mut a);
            let wb = copy.advance(i as f64 * 1.3e-3, 1.3e-3, 1e-6);
            copy.sample_drops(&wb, wb.count, &mut b);
        }
        assert!(!a.is_empty());
        assert_eq!(a, b);
    }

    #[test]
    fn rain_starts_and_stops_on_time() {
        let mut app = app(fixed_params(), RainEmitterPlugin);
        let w = app.world_mut();
        w.spawn(rain(7).with_times(0.05, Some(0.15)));
        run_until(w, 0.05 - 2.0 * DT_S as f64);
        assert_eq!(emitted(w), 0, "not before start_s");
        run_until(w, 0.15);
        let at_stop = emitted(w);
        assert!((at_stop as i64 - 100).abs() <= 1, "{at_stop}");
        run_until(w, 0.3);
        assert_eq!(emitted(w), at_stop, "nothing after stop_s");
    }

    #[test]
    fn the_particle_ceiling_is_respected() {
        let mut app = app(fixed_params(), RainEmitterPlugin);
        let w = app.world_mut();
        w.resource_mut::<ParticleLimit>().max_particles = 30;
        w.spawn(rain(8));
        w.spawn(rain(9));
        for _ in 0..200 {
            rainstain_sph::step(w).unwrap();
            assert!(w.query::<&FluidParticle>().iter(w).count() <= 30);
        }
        assert_eq!(emitted(w), 30);
        assert!(w.resource::<ParticleLimit>().reached);
    }

    #[test]
    fn validation_names_the_field() {
        let cases: Vec<(RainEmitter, &str)> = vec![
            (
                RainEmitter {
                    area_max: Vec2::new(-0.5, 0.5),
                    ..rain(0)
                },
                "area_max.x",
            ),
            (
                RainEmitter {
                    area_max: Vec2::new(0.5, -0.6),
                    ..rain(0)
                },
                "area_max.z",
            ),
            (
                RainEmitter {
                    area_min: Vec2::new(f32::NAN, 0.0),
                    ..rain(0)
                },
                "area_min",
            ),
            (
                RainEmitter {
                    intensity: RainIntensity::MmPerHour(0.0),
                    ..rain(0)
                },
                "intensity",
            ),
            (
                RainEmitter {
                    intensity: RainIntensity::DropsPerSecondPerM2(f32::INFINITY),
                    ..rain(0)
                },
                "intensity",
            ),
            (rain(0).with_drop_speed(-1.0), "drop_speed_m_s"),
            (rain(0).with_wind(Vec3::new(0.0, f32::NAN, 0.0)), "wind_m_s"),
            (rain(0).with_times(1.0, Some(1.0)), "stop_s"),
            (rain(0).with_times(f64::NAN, None), "start_s"),
            (
                RainEmitter {
                    height_m: f32::INFINITY,
                    ..rain(0)
                },
                "height_m",
            ),
        ];
        for (r, field) in cases {
            let e = r.validate().unwrap_err();
            assert!(e.contains(&format!("`{field}`")), "{field}: {e}");
        }
        rain(0).validate().unwrap();
    }

    #[test]
    fn an_invalid_emitter_emits_nothing_and_does_not_panic() {
        let mut app = app(fixed_params(), RainEmitterPlugin);
        let w = app.world_mut();
        w.spawn(rain(0).with_drop_speed(f32::NAN));
        run_until(w, 0.01);
        assert_eq!(emitted(w), 0);
    }
}
