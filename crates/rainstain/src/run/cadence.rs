//! When the run loop writes something on the way: checkpoints and time-lapse frames every so
//! many simulated seconds, particle frames every so many steps.

use rainstain_scene::Outputs;

/// Something done every `every_s` simulated seconds, first at the first multiple of it after
/// the time the run starts (or resumes) at.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Cadence {
    every_s: f64,
    next_s: f64,
}

impl Cadence {
    /// `None` unless `every_s` is finite and > 0.
    pub fn new(every_s: Option<f32>, now_s: f64) -> Option<Self> {
        let every_s = every_s
            .map(f64::from)
            .filter(|&e| e.is_finite() && e > 0.0)?;
        Some(Self {
            every_s,
            next_s: next_multiple(now_s, every_s),
        })
    }

    /// Whether it is due at `now_s`; if it is, the next time is the multiple after `now_s`.
    pub fn due(&mut self, now_s: f64) -> bool {
        if now_s < self.next_s {
            return false;
        }
        self.next_s = next_multiple(now_s, self.every_s);
        true
    }
}

/// The first multiple of `every` after `t`, seconds.
fn next_multiple(t: f64, every: f64) -> f64 {
    ((t / every).floor() + 1.0) * every
}

/// The cadences of one run, from the scene's `outputs`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Cadences {
    /// Checkpoints.
    pub checkpoint: Option<Cadence>,
    /// Time-lapse frames.
    pub timelapse: Option<Cadence>,
    /// Particle frames every this many steps.
    pub particles_every_steps: Option<u64>,
}

impl Cadences {
    /// The cadences of `outputs` for a run starting at `now_s`.
    pub fn new(outputs: &Outputs, now_s: f64) -> Self {
        Self {
            checkpoint: Cadence::new(outputs.checkpoint_every_s, now_s),
            timelapse: Cadence::new(outputs.timelapse_every_s, now_s),
            particles_every_steps: outputs
                .particles_every_steps
                .filter(|&n| n > 0)
                .map(u64::from),
        }
    }

    /// Whether `step` writes a particle frame.
    pub fn particles_due(&self, step: u64) -> bool {
        self.particles_every_steps
            .is_some_and(|n| step.is_multiple_of(n))
    }
}

/// `Some(c)` with `c.due(now)`, as a plain bool.
pub fn due(cadence: &mut Option<Cadence>, now_s: f64) -> bool {
    cadence.as_mut().is_some_and(|c| c.due(now_s))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn due_once_per_multiple_and_never_without_a_period() {
        let mut c = Cadence::new(Some(0.5), 0.0).unwrap();
        let hits: Vec<f64> = [0.2, 0.49, 0.5, 0.7, 1.2, 1.6, 1.61]
            .into_iter()
            .filter(|&t| c.due(t))
            .collect();
        assert_eq!(hits, vec![0.5, 1.2, 1.6]);
        assert!(Cadence::new(Some(0.0), 0.0).is_none());
        assert!(Cadence::new(Some(f32::NAN), 0.0).is_none());
        assert!(Cadence::new(None, 0.0).is_none());
    }

    #[test]
    fn a_resumed_run_starts_after_its_time() {
        let mut c = Cadence::new(Some(0.5), 1.25).unwrap();
        assert!(!c.due(1.4));
        assert!(c.due(1.5));
    }
}
