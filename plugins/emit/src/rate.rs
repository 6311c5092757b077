//! Emission rates: unit conversions and the accumulator that makes emission exact on average for
//! any time step.

use rainstain_sph::SphParams;
use rand::SeedableRng;
use rand_pcg::Pcg64Mcg;
use serde::{Deserialize, Serialize};

/// Seconds in an hour.
pub const SECONDS_PER_HOUR: f64 = 3600.0;

/// Rainfall intensity in mm/h to a water flux (volume per area per time), m/s:
/// `I` mm/h = `I` / 3.6e6 m/s.
pub fn mm_per_hour_to_m_per_s(intensity_mm_per_h: f64) -> f64 {
    intensity_mm_per_h * 1e-3 / SECONDS_PER_HOUR
}

/// Particles per second that carry `intensity_mm_per_h` of rainfall over `area_m2`, when each
/// particle stands for `particle_volume_m3` of water: flux × area / particle volume.
///
/// Returns 0 for a non-positive or non-finite particle volume (nothing sensible can be emitted).
///
/// ```
/// use rainstain_emit::mm_per_hour_to_particles_per_s;
/// // 36 mm/h over 1 m² is 1e-5 m³/s: 10 particles of 1 cm³ per second.
/// let n = mm_per_hour_to_particles_per_s(36.0, 1.0, 1e-6);
/// assert!((n - 10.0).abs() < 1e-9);
/// ```
pub fn mm_per_hour_to_particles_per_s(
    intensity_mm_per_h: f64,
    area_m2: f64,
    particle_volume_m3: f64,
) -> f64 {
    if !(particle_volume_m3.is_finite() && particle_volume_m3 > 0.0) {
        return 0.0;
    }
    mm_per_hour_to_m_per_s(intensity_mm_per_h) * area_m2 / particle_volume_m3
}

/// The inverse of [`mm_per_hour_to_particles_per_s`]: the rainfall, mm/h, that `particles_per_s`
/// particles of `particle_volume_m3` over `area_m2` amount to. 0 for a non-positive area.
pub fn particles_per_s_to_mm_per_hour(
    particles_per_s: f64,
    area_m2: f64,
    particle_volume_m3: f64,
) -> f64 {
    if !(area_m2.is_finite() && area_m2 > 0.0) {
        return 0.0;
    }
    particles_per_s * particle_volume_m3 / area_m2 * 1e3 * SECONDS_PER_HOUR
}

/// The volume of water one particle stands for, m³: particle mass / rest density.
pub fn particle_volume_m3(params: &SphParams) -> f64 {
    params.particle_mass_kg() as f64 / params.rest_density_kg_m3 as f64
}

/// The drops due in one step: how many, and the stretch of simulated time they stand for.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EmitWindow {
    /// Whole particles due now.
    pub count: usize,
    /// Start of the emitted stretch of time, seconds (may lie before `now_s` when catching up).
    pub from_s: f64,
    /// End of the emitted stretch of time, seconds.
    pub to_s: f64,
    /// Simulated time of the step that spawns them, seconds.
    pub now_s: f64,
}

impl EmitWindow {
    /// A window with nothing to emit.
    pub fn empty(now_s: f64) -> Self {
        Self {
            count: 0,
            from_s: now_s,
            to_s: now_s,
            now_s,
        }
    }

    /// How long after `now_s` the drop drawn with `u` ∈ [0, 1) leaves its source, seconds (≥ 0).
    ///
    /// An emitter places such a drop `lead · speed` upstream of the source, so that it passes the
    /// source during the step rather than all drops of a step sitting in one sheet.
    pub fn lead_s(&self, u: f64) -> f64 {
        (self.from_s + u * (self.to_s - self.from_s) - self.now_s).max(0.0)
    }
}

/// Carries the fractional particle count between steps so that the number emitted over any
/// stretch of time is `rate × time` to within one particle, whatever the time steps.
///
/// Each step covers the time from where the previous one stopped up to the end of the current
/// step, `now + dt` (dt being the step's expected length): drops are spawned at the start of the
/// step they belong to. If a step turns out longer than expected, the next one catches up.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct RateAccumulator {
    /// Fraction of a particle carried over, in [0, 1).
    pub carry: f64,
    /// Simulated time up to which particles have been emitted, seconds; `None` before the first
    /// emission.
    pub emitted_until_s: Option<f64>,
}

impl RateAccumulator {
    /// Advances over the step starting at `now_s` of expected length `dt_s`, for an emitter of
    /// `rate_per_s` particles per second active from `start_s` until `stop_s` (`None` = forever).
    /// Returns the whole particles due; a bad rate or dt (non-finite, ≤ 0) emits nothing.
    pub fn advance(
        &mut self,
        rate_per_s: f64,
        start_s: f64,
        stop_s: Option<f64>,
        now_s: f64,
        dt_s: f64,
    ) -> EmitWindow {
        let good = |x: f64| x.is_finite() && x > 0.0;
        if !(good(rate_per_s) && good(dt_s) && now_s.is_finite() && start_s.is_finite()) {
            return EmitWindow::empty(now_s);
        }
        let from = match self.emitted_until_s {
            Some(t) => t.max(start_s),
            // An emitter added mid-run starts now rather than emitting a backlog.
            None => now_s.max(start_s),
        };
        let to = (now_s + dt_s).min(stop_s.unwrap_or(f64::INFINITY));
        let span = to - from;
        if span.is_nan() || span <= 0.0 {
            return EmitWindow::empty(now_s);
        }
        self.emitted_until_s = Some(to);
        self.carry += rate_per_s * span;
        let whole = self.carry.floor();
        self.carry -= whole;
        EmitWindow {
            // `as` saturates: an absurd count is cut by the particle ceiling anyway.
            count: whole as usize,
            from_s: from,
            to_s: to,
            now_s,
        }
    }
}

/// The run-time state every random emitter keeps in its component: the rate accumulator and the
/// random number generator, so that a checkpointed emitter resumes exactly where it was.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct EmissionState {
    /// Fractional particles and the time emitted up to.
    #[serde(default)]
    pub accumulator: RateAccumulator,
    /// The generator, created from the emitter's seed on first use (so the seed may be changed
    /// freely before the first step).
    #[serde(default)]
    pub rng: Option<Pcg64Mcg>,
    /// True once the emitter was found invalid and a warning printed (printed once).
    #[serde(default)]
    pub warned_invalid: bool,
}

impl EmissionState {
    /// The generator, seeded from `seed` if this is its first use.
    pub fn rng(&mut self, seed: u64) -> &mut Pcg64Mcg {
        self.rng
            .get_or_insert_with(|| Pcg64Mcg::seed_from_u64(seed))
    }

    /// Prints the validation error once; returns true when the emitter may emit.
    pub(crate) fn check(&mut self, kind: &str, result: Result<(), String>) -> bool {
        match result {
            Ok(()) => true,
            Err(e) => {
                if !self.warned_invalid {
                    self.warned_invalid = true;
                    eprintln!("warning: {kind} does not emit: {e}");
                }
                false
            }
        }
    }
}

/// Checks a start/stop pair: both finite, stop after start.
pub(crate) fn validate_times(start_s: f64, stop_s: Option<f64>) -> Result<(), String> {
    if !start_s.is_finite() {
        return Err(format!(
            "`start_s` = {start_s}: expected a finite time, seconds"
        ));
    }
    if let Some(stop) = stop_s
        && !(stop.is_finite() && stop > start_s)
    {
        return Err(format!(
            "`stop_s` = {stop}: expected a finite time after start_s = {start_s} s"
        ));
    }
    Ok(())
}

/// Checks that a rate is a finite number > 0.
pub(crate) fn validate_rate(field: &str, rate: f32) -> Result<(), String> {
    if !(rate.is_finite() && rate > 0.0) {
        return Err(format!("`{field}` = {rate}: expected a finite number > 0"));
    }
    Ok(())
}

/// Checks that a vector has finite components.
pub(crate) fn validate_finite(field: &str, v: glam::Vec3) -> Result<(), String> {
    if !v.is_finite() {
        return Err(format!("`{field}` = {v}: expected finite components"));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::Rng;

    #[test]
    fn conversions_round_trip() {
        let n = mm_per_hour_to_particles_per_s(50.0, 2.0, 8e-6);
        assert!((n - 50.0 / 3.6e6 * 2.0 / 8e-6).abs() < 1e-9);
        assert!((particles_per_s_to_mm_per_hour(n, 2.0, 8e-6) - 50.0).abs() < 1e-9);
        assert_eq!(mm_per_hour_to_particles_per_s(50.0, 1.0, 0.0), 0.0);
        assert_eq!(mm_per_hour_to_particles_per_s(50.0, 1.0, f64::NAN), 0.0);
    }

    #[test]
    fn accumulator_is_exact_for_random_steps() {
        let mut acc = RateAccumulator::default();
        let mut rng = Pcg64Mcg::seed_from_u64(1);
        let (mut now, mut total) = (0.0f64, 0usize);
        let rate = 1234.5;
        while now < 10.0 {
            let dt = rng.random_range(1e-5..2e-3);
            let w = acc.advance(rate, 0.0, None, now, dt);
            total += w.count;
            // The real step is sometimes shorter, sometimes longer than expected.
            now += dt * rng.random_range(0.5..1.5);
        }
        let expected = rate * acc.emitted_until_s.unwrap();
        assert!(
            (total as f64 - expected).abs() <= 1.0,
            "{total} vs {expected}"
        );
    }

    #[test]
    fn accumulator_respects_start_and_stop() {
        let mut acc = RateAccumulator::default();
        let dt = 1e-3;
        let mut total = 0;
        for i in 0..3000 {
            let w = acc.advance(1000.0, 0.5, Some(1.5), i as f64 * dt, dt);
            if w.count > 0 {
                assert!(w.to_s > 0.5 && w.from_s < 1.5);
            }
            total += w.count;
        }
        assert!((total as i64 - 1000).abs() <= 1, "{total}");
    }

    #[test]
    fn bad_input_emits_nothing() {
        let mut acc = RateAccumulator::default();
        assert_eq!(acc.advance(f64::NAN, 0.0, None, 0.0, 1e-3).count, 0);
        assert_eq!(acc.advance(-5.0, 0.0, None, 0.0, 1e-3).count, 0);
        assert_eq!(acc.advance(5e6, 0.0, None, 0.0, f64::NAN).count, 0);
        assert_eq!(acc.advance(5e6, 0.0, None, 0.0, 0.0).count, 0);
        assert_eq!(acc, RateAccumulator::default());
    }

    #[test]
    fn an_emitter_added_late_does_not_emit_a_backlog() {
        let mut acc = RateAccumulator::default();
        let w = acc.advance(1000.0, 0.0, None, 5.0, 1e-3);
        assert_eq!(w.count, 1);
        assert_eq!(w.from_s, 5.0);
    }
}
