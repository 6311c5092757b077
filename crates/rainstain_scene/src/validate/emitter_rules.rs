//! The checks of the built-in emitter sections, one `impl` per kind, beside each other so that
//! a new built-in kind's checks go here too. A plugin's kind implements [`EmitterRules`]
//! beside its section struct.

use super::{Checker, fmt3};
use crate::Scene;
use crate::schema::{
    Aabb, BlockSection, DripLineSection, Intensity, PointSection, RainSection, SectionValue,
};

/// What [`Scene::validate`] and the run need of an emitter's section struct: its times and
/// its own rules. Every kind implements it; the defaults suit a kind that emits from the
/// start of each event to its end and whose builder checks everything itself
/// (`impl EmitterRules for SprinklerSection {}`).
pub trait EmitterRules: SectionValue {
    /// When it starts, seconds of the event. Default `0`.
    fn start_s(&self) -> f32 {
        0.0
    }
    /// When it stops, seconds; `None` = at the end of the run (a block emits once, at its
    /// start). Default `None`.
    fn stop_s(&self) -> Option<f32> {
        None
    }
    /// The stop that must come after the start (none for a block: it emits once).
    fn timed_stop_s(&self) -> Option<f32> {
        self.stop_s()
    }
    /// Whether it emits once, at its start, rather than over a time (a block). Default
    /// `false`.
    fn emits_once(&self) -> bool {
        false
    }
    /// Adds the broken rules of the section at `at` (`emitters.3`) of `scene` to `c`.
    /// Default: none.
    fn check(&self, scene: &Scene, at: &str, c: &mut Checker) {
        let _ = (scene, at, c);
    }
}

/// The times of a section with `start_s` and `stop_s` fields.
macro_rules! timed_by_start_and_stop {
    () => {
        fn start_s(&self) -> f32 {
            self.start_s
        }

        fn stop_s(&self) -> Option<f32> {
            self.stop_s
        }
    };
}

impl Scene {
    fn check_timing(
        &self,
        c: &mut Checker,
        at: &str,
        start_field: &str,
        start: f32,
        stop: Option<f32>,
    ) {
        c.non_negative(&format!("{at}.{start_field}"), start);
        if start.is_finite() && self.duration_s.is_finite() && start >= self.duration_s {
            c.fail(
                format!("{at}.{start_field}"),
                format!(
                    "the emitter starts at {start} s, at or after the end of the run \
                     (duration_s = {} s), so it emits nothing",
                    self.duration_s
                ),
            );
        }
        if let Some(stop) = stop.filter(|s| s.is_finite() && start.is_finite() && *s <= start) {
            c.fail(
                format!("{at}.stop_s"),
                format!("must be > start_s = {start} (the emitter emits nothing), got {stop}"),
            );
        }
    }

    fn check_inside(&self, c: &mut Checker, field: &str, p: [f32; 3]) {
        if p.iter().all(|v| v.is_finite()) && !self.domain.contains(p) {
            c.fail(
                field,
                format!(
                    "{} is outside the domain {} .. {}: the emitter emits nothing",
                    fmt3(p),
                    fmt3(self.domain.min),
                    fmt3(self.domain.max)
                ),
            );
        }
    }
}

impl EmitterRules for RainSection {
    timed_by_start_and_stop!();

    fn check(&self, scene: &Scene, at: &str, c: &mut Checker) {
        let f = |name: &str| format!("{at}.{name}");
        let d = &scene.domain;
        scene.check_timing(c, at, "start_s", self.start_s(), self.timed_stop_s());
        c.ordered(&f("area_min"), &self.area_min, &self.area_max);
        let v = self.intensity.value();
        if v.is_finite() && v <= 0.0 {
            let unit = match self.intensity {
                Intensity::MmPerHour(_) => "MmPerHour",
                Intensity::DropsPerSecondPerM2(_) => "DropsPerSecondPerM2",
            };
            c.fail(
                f("intensity"),
                format!("must be > 0 (the rain emits nothing), got {unit}({v})"),
            );
        }
        c.non_negative(&f("drop_speed_m_s"), self.drop_speed_m_s);
        let (y0, y1) = (d.min[1], d.max[1]);
        if self.height_m.is_finite() && (self.height_m < y0 || self.height_m > y1) {
            c.fail(
                f("height_m"),
                format!(
                    "{} m is outside the domain's y range {y0} ..= {y1}: the rain emits nothing",
                    self.height_m
                ),
            );
        }
        let area = Aabb {
            min: [self.area_min[0], d.min[1], self.area_min[1]],
            max: [self.area_max[0], d.max[1], self.area_max[1]],
        };
        let finite = self
            .area_min
            .iter()
            .chain(&self.area_max)
            .all(|v| v.is_finite());
        if finite && self.area_m2() > 0.0 && !area.overlaps(d.min, d.max) {
            c.fail(
                f("area_min"),
                format!(
                    "the rain rectangle [{}, {}] .. [{}, {}] (x, z) is entirely outside \
                     the domain: the rain emits nothing",
                    self.area_min[0], self.area_min[1], self.area_max[0], self.area_max[1]
                ),
            );
        }
    }
}

impl EmitterRules for DripLineSection {
    timed_by_start_and_stop!();

    fn check(&self, scene: &Scene, at: &str, c: &mut Checker) {
        let f = |name: &str| format!("{at}.{name}");
        let d = &scene.domain;
        scene.check_timing(c, at, "start_s", self.start_s(), self.timed_stop_s());
        c.positive(&f("rate_drops_per_s"), self.rate_drops_per_s);
        let finite = self.from.iter().chain(&self.to).all(|v| v.is_finite());
        if finite && !segment_meets_box(self.from, self.to, d.min, d.max) {
            c.fail(
                f("from"),
                format!(
                    "the segment {} .. {} is entirely outside the domain: the drip line \
                     emits nothing",
                    fmt3(self.from),
                    fmt3(self.to)
                ),
            );
        }
    }
}

impl EmitterRules for PointSection {
    timed_by_start_and_stop!();

    fn check(&self, scene: &Scene, at: &str, c: &mut Checker) {
        let f = |name: &str| format!("{at}.{name}");
        scene.check_timing(c, at, "start_s", self.start_s(), self.timed_stop_s());
        c.positive(&f("rate_drops_per_s"), self.rate_drops_per_s);
        scene.check_inside(c, &f("position"), self.position);
    }
}

impl EmitterRules for BlockSection {
    fn start_s(&self) -> f32 {
        self.at_s
    }

    fn stop_s(&self) -> Option<f32> {
        Some(self.at_s)
    }

    fn timed_stop_s(&self) -> Option<f32> {
        None
    }

    fn emits_once(&self) -> bool {
        true
    }

    fn check(&self, scene: &Scene, at: &str, c: &mut Checker) {
        let f = |name: &str| format!("{at}.{name}");
        let d = &scene.domain;
        scene.check_timing(c, at, "at_s", self.start_s(), self.timed_stop_s());
        c.ordered(&f("min"), &self.min, &self.max);
        let bx = Aabb {
            min: self.min,
            max: self.max,
        };
        let finite = self.min.iter().chain(&self.max).all(|v| v.is_finite());
        if finite && !bx.overlaps(d.min, d.max) {
            c.fail(
                f("min"),
                format!(
                    "the block {} .. {} is entirely outside the domain: it emits nothing",
                    fmt3(self.min),
                    fmt3(self.max)
                ),
            );
        }
        let s = scene.sph.spacing_m;
        let ordered = (0..3).all(|i| self.min[i] < self.max[i]);
        if finite && ordered && s > 0.0 {
            let n = self.particle_count(s);
            if n == 0 {
                c.fail(
                    f("max"),
                    format!(
                        "the block is thinner than sph.spacing_m = {s} m on some axis: \
                         it emits no particle"
                    ),
                );
            } else if n > scene.sph.max_particles as u64 {
                c.fail(
                    f("max"),
                    format!(
                        "the block holds {n} particles, more than sph.max_particles = {}",
                        scene.sph.max_particles
                    ),
                );
            }
        }
    }
}

/// Whether the segment a–b meets the box (slab clipping).
fn segment_meets_box(a: [f32; 3], b: [f32; 3], min: [f32; 3], max: [f32; 3]) -> bool {
    let (mut t0, mut t1) = (0.0f32, 1.0f32);
    for i in 0..3 {
        let d = b[i] - a[i];
        if d == 0.0 {
            if a[i] < min[i] || a[i] > max[i] {
                return false;
            }
            continue;
        }
        let (mut lo, mut hi) = ((min[i] - a[i]) / d, (max[i] - a[i]) / d);
        if lo > hi {
            core::mem::swap(&mut lo, &mut hi);
        }
        t0 = t0.max(lo);
        t1 = t1.min(hi);
        if t0 > t1 {
            return false;
        }
    }
    true
}

#[cfg(test)]
mod tests {
    use super::segment_meets_box;

    #[test]
    fn segment_box() {
        let (lo, hi) = ([0.0; 3], [1.0; 3]);
        assert!(segment_meets_box([0.5; 3], [0.6; 3], lo, hi));
        assert!(segment_meets_box([-1.0, 0.5, 0.5], [2.0, 0.5, 0.5], lo, hi));
        assert!(!segment_meets_box([2.0; 3], [3.0; 3], lo, hi));
        assert!(!segment_meets_box(
            [-1.0, 2.0, 0.5],
            [2.0, 2.0, 0.5],
            lo,
            hi
        ));
    }
}
