//! The footprint of one particle's step on a surface: where its pickup and deposit go.
//!
//! A particle in contact touches a patch about one spacing wide. During a step it slides from
//! its last surface point to its current one, so what it exchanges with the surface is spread
//! over the swept strip: the segment lengthened by the footprint width, sampled at points at
//! most one dirt cell apart, weighted smoothly across (a cos² profile, zero at the edges), so
//! trails are continuous and have no hard edges whatever the time step.

use glam::Vec3;

use crate::volume::{DirtVolume, Stencil};

/// Most sample points along and across one footprint (bounds the cost of a fast particle).
const MAX_POINTS_PER_AXIS: usize = 12;

/// Sample points of a footprint and their weights (summing to 1).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Footprint {
    /// `(point, weight)`, weights ≥ 0 summing to 1.
    pub points: Vec<(Vec3, f64)>,
}

impl Footprint {
    /// The strip swept from `from` to `to` (metres) on a surface with unit normal `normal`,
    /// `width_m` wide, sampled at points at most `cell_m` apart.
    pub fn swept(from: Vec3, to: Vec3, normal: Vec3, width_m: f32, cell_m: f32) -> Self {
        let mut out = Self::default();
        out.fill(from, to, normal, width_m, cell_m);
        out
    }

    /// As [`Footprint::swept`], reusing this footprint's storage.
    pub fn fill(&mut self, from: Vec3, to: Vec3, normal: Vec3, width_m: f32, cell_m: f32) {
        self.points.clear();
        let n = normal.normalize_or(Vec3::Y);
        let seg = to - from;
        let along_seg = seg - seg.dot(n) * n;
        let len = along_seg.length();
        let t = if len > 1e-9 {
            along_seg / len
        } else {
            n.any_orthonormal_vector()
        };
        let across = n.cross(t);
        let w = if width_m.is_finite() {
            width_m.max(0.0)
        } else {
            0.0
        };
        let cell = if cell_m.is_finite() && cell_m > 0.0 {
            cell_m
        } else {
            w.max(1e-3)
        };
        if w <= 0.0 || !from.is_finite() || !to.is_finite() {
            self.points.push((to, 1.0));
            return;
        }
        let total_along = len + w;
        let na = ((total_along / cell).ceil() as usize).clamp(1, MAX_POINTS_PER_AXIS);
        let nc = ((w / cell).ceil() as usize).clamp(1, MAX_POINTS_PER_AXIS);
        let start = from - t * (0.5 * w);
        let mut sum = 0.0;
        for a in 0..na {
            let s = (a as f32 + 0.5) / na as f32 * total_along;
            // Lengthwise: the two caps (half a width each) taper, the middle is flat.
            let ga = cap_weight(s, total_along, w);
            for c in 0..nc {
                let u = (c as f32 + 0.5) / nc as f32 - 0.5; // −0.5 .. 0.5 across
                let gc = f64::from((std::f32::consts::PI * u).cos().powi(2));
                let g = ga * gc;
                if g > 0.0 {
                    self.points.push((start + t * s + across * (u * w), g));
                    sum += g;
                }
            }
        }
        if sum > 0.0 {
            self.points.iter_mut().for_each(|(_, g)| *g /= sum);
        } else {
            self.points.clear();
            self.points.push((to, 1.0));
        }
    }
}

impl DirtVolume {
    /// Per footprint point: its stored stencil, the weighted dirt of `channel` and the weighted
    /// surface area there, read with one stencil (the density, the take's shares and the take
    /// itself all use them; three stencils a point were most of the dirt stage's time).
    fn point_reads(&self, channel: usize, footprint: &Footprint) -> Vec<(Stencil, f64, f64)> {
        let area = self.channel_index(crate::AREA_CHANNEL);
        let dirt = &self.channels[channel].amount_kg;
        footprint
            .points
            .iter()
            .map(|&(p, _)| {
                let st = self.stencil(p);
                let (mut m, mut a) = (0.0, 0.0);
                for &(i, w) in &st.0[..st.1] {
                    m += dirt[i] * w;
                }
                if let Some(ac) = area {
                    let data = &self.channels[ac].amount_kg;
                    for &(i, w) in &st.0[..st.1] {
                        a += data[i] * w;
                    }
                }
                (st, m, a)
            })
            .collect()
    }

    /// Surface density of `channel` over `footprint`, kg/m² (its dirt over its surface area,
    /// both weighted by the footprint; see [`DirtVolume::surface_density_kg_m2`]).
    pub fn footprint_density_kg_m2(&self, channel: usize, footprint: &Footprint) -> f64 {
        if channel >= self.channels.len() {
            return 0.0;
        }
        let (mut m, mut a) = (0.0, 0.0);
        for (&(_, g), (_, pm, pa)) in footprint
            .points
            .iter()
            .zip(self.point_reads(channel, footprint))
        {
            m += g * pm;
            a += g * pa;
        }
        let face = f64::from(self.voxel_size_m).powi(2);
        if a > 0.01 * face {
            m / a
        } else if self.channel_index(crate::AREA_CHANNEL).is_none() {
            m / face
        } else {
            0.0
        }
    }

    /// Takes up to `want_kg` of `channel` from `footprint`: each point gives in proportion to
    /// its weight times the surface density there, so the same fraction of the dust goes
    /// everywhere under the footprint (smooth, and never more than a point's stencil holds).
    /// Returns exactly what left the voxels, kg.
    pub fn take_over(&mut self, channel: usize, footprint: &Footprint, want_kg: f64) -> f64 {
        if !(want_kg.is_finite() && want_kg > 0.0) || channel >= self.channels.len() {
            return 0.0;
        }
        let face = f64::from(self.voxel_size_m).powi(2);
        let has_area = self.channel_index(crate::AREA_CHANNEL).is_some();
        let reads = self.point_reads(channel, footprint);
        let shares: Vec<f64> = footprint
            .points
            .iter()
            .zip(&reads)
            .map(|(&(_, g), &(_, m, a))| {
                let a = if has_area { a } else { face };
                if a > 0.01 * face {
                    g * m.max(0.0) / a
                } else {
                    0.0
                }
            })
            .collect();
        let sum: f64 = shares.iter().sum();
        if !(sum > 0.0 && sum.is_finite()) {
            return 0.0;
        }
        let mut taken = 0.0;
        for ((st, _, _), share) in reads.iter().zip(&shares) {
            taken += self.take_from(channel, st, want_kg * share / sum);
        }
        taken
    }

    /// Deposits `kg` of `channel` over `footprint`, in proportion to each point's weight times
    /// the surface area it sees (an even layer in kg/m²; the weights alone where no point sees
    /// any area). Returns the amount added, kg (0 for a bad amount or channel).
    pub fn deposit_over(&mut self, channel: usize, footprint: &Footprint, kg: f64) -> f64 {
        if !(kg.is_finite() && kg > 0.0) || channel >= self.channels.len() {
            return 0.0;
        }
        let areas: Vec<f64> = footprint
            .points
            .iter()
            .zip(self.point_reads(channel, footprint))
            .map(|(&(_, g), (_, _, a))| g * a)
            .collect();
        let sum: f64 = areas.iter().sum();
        let weights: Vec<f64> = if sum > 0.0 {
            areas.iter().map(|a| a / sum).collect()
        } else {
            footprint.points.iter().map(|&(_, g)| g).collect()
        };
        let mut put = 0.0;
        let last = footprint.points.len().saturating_sub(1);
        for (j, (&(p, _), w)) in footprint.points.iter().zip(&weights).enumerate() {
            // The last part is what is left, so the parts add up to `kg` exactly.
            let part = if j == last { kg - put } else { kg * w };
            put += self.deposit_at(channel, p, part);
        }
        put
    }
}

/// The lengthwise weight at `s` along a strip of `total` (a segment lengthened by a footprint
/// `w` wide): a cos² ramp over each half-width cap, 1 in between.
fn cap_weight(s: f32, total: f32, w: f32) -> f64 {
    let half = 0.5 * w;
    let edge = s.min(total - s);
    if edge >= half || half <= 0.0 {
        return 1.0;
    }
    let x = (edge / half).clamp(0.0, 1.0); // 0 at the end, 1 where the flat part starts
    f64::from((0.5 * std::f32::consts::PI * (1.0 - x)).cos().powi(2))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn weights_sum_to_one_and_points_lie_in_the_tangent_plane() {
        let f = Footprint::swept(
            Vec3::ZERO,
            Vec3::new(0.0, -0.02, 0.001),
            Vec3::Z,
            0.01,
            0.0025,
        );
        let sum: f64 = f.points.iter().map(|p| p.1).sum();
        assert!((sum - 1.0).abs() < 1e-12);
        assert!(f.points.iter().all(|(p, w)| *w >= 0.0 && p.z.abs() < 1e-6));
        // Along the fall line from y = 0.005 (half a width above) to y = −0.025.
        let (lo, hi) = f
            .points
            .iter()
            .fold((f32::MAX, f32::MIN), |(a, b), (p, _)| {
                (a.min(p.y), b.max(p.y))
            });
        assert!(
            lo > -0.025 && lo < -0.02 && hi < 0.005 && hi > 0.0,
            "{lo} {hi}"
        );
        // Across: within half a width.
        assert!(f.points.iter().all(|(p, _)| p.x.abs() <= 0.005));
    }

    #[test]
    fn a_resting_particle_covers_its_own_width() {
        let f = Footprint::swept(Vec3::ONE, Vec3::ONE, Vec3::Y, 0.01, 0.0025);
        assert!(f.points.len() >= 9);
        let centre: Vec3 = f.points.iter().map(|(p, w)| *p * *w as f32).sum();
        assert!((centre - Vec3::ONE).length() < 1e-5);
    }

    #[test]
    fn degenerate_input_gives_one_point() {
        let f = Footprint::swept(Vec3::NAN, Vec3::ONE, Vec3::Y, 0.01, 0.0025);
        assert_eq!(f.points, vec![(Vec3::ONE, 1.0)]);
        let f = Footprint::swept(Vec3::ZERO, Vec3::ONE, Vec3::Y, 0.0, 0.0025);
        assert_eq!(f.points.len(), 1);
    }
}
