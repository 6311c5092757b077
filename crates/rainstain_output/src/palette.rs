//! Dirt amounts to colours.
//!
//! The mapping, per point, with `t_i` and `t_s` the insoluble and soluble amounts divided by
//! their saturation amounts, clamped to `[0, 1]` and raised to the channel's response exponent
//! (`insoluble_response`, `soluble_response`; below 1 lifts thin deposits, such as rain streaks,
//! next to the thick dust of the faces looking up; 1 is linear). With
//! `insoluble_visible_kg_m2 = Some(v)` the insoluble response is logarithmic instead,
//! `t_i = ln(1 + a / v) / ln(1 + s / v)` for an amount `a` and saturation `s`: a deposit
//! well below `v` barely shows, and every tenfold more above it darkens by about the same step,
//! so streaks a fiftieth of a sill's dust read clearly next to it:
//!
//! ```text
//! c = clean
//! c = lerp(c, soluble_colour,   soluble_opacity   * t_s)   // a translucent stain
//! c = lerp(c, insoluble_colour, insoluble_opacity * t_i)   // dust lies on top of stains
//! ```
//!
//! Colours are display (sRGB-encoded) values in `[0, 1]`; the blend happens in that space
//! because it is what an artist picking the colours sees. The saturation amount of each channel
//! is either a fixed amount or a percentile of the nonzero values being coloured (the default,
//! the 99th percentile, so a few extreme voxels do not wash everything else out).

use glam::Vec3;
use serde::{Deserialize, Serialize};

use crate::VertexChannel;

/// At which amount a channel's colour saturates.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub enum Saturation {
    /// The given percentile (0..=1, for example 0.99) of the nonzero amounts being coloured.
    Percentile(f64),
    /// A fixed amount, kg/m² (surface density).
    AmountKg(f64),
}

/// How dirt is coloured: clean surface colour, dirt colours and saturation amounts.
/// Every field has a default, so a scene may set only some of them.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct DirtPalette {
    /// The clean surface, sRGB in 0..1 (default light stone).
    pub clean: [f32; 3],
    /// Fully saturated insoluble dirt (default dark brown-grey).
    pub insoluble_colour: [f32; 3],
    /// Fully saturated soluble stain (default rust brown).
    pub soluble_colour: [f32; 3],
    /// How far a saturated insoluble amount moves the colour towards `insoluble_colour`, 0..1.
    pub insoluble_opacity: f32,
    /// How far a saturated soluble amount moves the colour towards `soluble_colour`, 0..1.
    pub soluble_opacity: f32,
    /// The channel coloured as insoluble dirt.
    pub insoluble_channel: String,
    /// The channel coloured as soluble stain.
    pub soluble_channel: String,
    /// Saturation of the insoluble channel.
    pub insoluble_saturation: Saturation,
    /// Saturation of the soluble channel.
    pub soluble_saturation: Saturation,
    /// Response exponent of the insoluble channel: `t_i = clamp(amount / saturation)^this`
    /// (default 0.5: a deposit a quarter of the saturation amount shows half as dark; 1 is
    /// linear; non-positive or non-finite values count as 1).
    pub insoluble_response: f32,
    /// Response exponent of the soluble channel (default 0.7), as `insoluble_response`.
    pub soluble_response: f32,
    /// When set, the insoluble response is logarithmic with this visibility amount, kg/m²
    /// (see the module docs), and `insoluble_response` is not used. Default none.
    pub insoluble_visible_kg_m2: Option<f64>,
}

impl Default for DirtPalette {
    fn default() -> Self {
        Self {
            clean: [0.80, 0.78, 0.74],
            insoluble_colour: [0.13, 0.12, 0.11],
            soluble_colour: [0.45, 0.33, 0.22],
            insoluble_opacity: 0.92,
            soluble_opacity: 0.6,
            insoluble_channel: "insoluble".into(),
            soluble_channel: "soluble".into(),
            insoluble_saturation: Saturation::Percentile(0.99),
            soluble_saturation: Saturation::Percentile(0.99),
            insoluble_response: 0.5,
            soluble_response: 0.7,
            insoluble_visible_kg_m2: None,
        }
    }
}

/// A palette with its saturation amounts fixed for one set of values (see
/// [`DirtPalette::resolve`]), ready to colour points one by one.
#[derive(Clone, Debug, PartialEq)]
pub struct ResolvedPalette {
    clean: Vec3,
    insoluble: Vec3,
    soluble: Vec3,
    insoluble_opacity: f32,
    soluble_opacity: f32,
    insoluble_response: f32,
    soluble_response: f32,
    /// The logarithmic response, if any: its visibility amount v, kg/m² (positive), and
    /// `ln(1 + saturation / v)`, fixed once here rather than for every point coloured.
    insoluble_log: Option<(f64, f64)>,
    /// Saturation amounts, kg/m² (always positive).
    pub insoluble_kg: f64,
    /// Saturation amounts, kg/m² (always positive).
    pub soluble_kg: f64,
}

impl DirtPalette {
    /// Fixes the saturation amounts for coloring `insoluble` and `soluble` amounts (either may
    /// be empty when the channel is absent).
    pub fn resolve(&self, insoluble: &[f64], soluble: &[f64]) -> ResolvedPalette {
        let insoluble_kg = saturation_amount(self.insoluble_saturation, insoluble);
        ResolvedPalette {
            clean: Vec3::from(self.clean),
            insoluble: Vec3::from(self.insoluble_colour),
            soluble: Vec3::from(self.soluble_colour),
            insoluble_opacity: self.insoluble_opacity.clamp(0.0, 1.0),
            soluble_opacity: self.soluble_opacity.clamp(0.0, 1.0),
            insoluble_response: response(self.insoluble_response),
            soluble_response: response(self.soluble_response),
            insoluble_log: self
                .insoluble_visible_kg_m2
                .filter(|v| v.is_finite() && *v > 0.0)
                .map(|v| (v, (insoluble_kg / v).ln_1p())),
            insoluble_kg,
            soluble_kg: saturation_amount(self.soluble_saturation, soluble),
        }
    }

    /// Colours each vertex from per-vertex channels (as from
    /// [`sample_vertex_dirt`](crate::sample_vertex_dirt)). Missing channels count as clean;
    /// `vertex_count` gives the length when no channel is present.
    pub fn vertex_colours(&self, channels: &[VertexChannel], vertex_count: usize) -> Vec<Vec3> {
        let find = |name: &str| {
            channels
                .iter()
                .find(|c| c.name == name)
                .map(|c| c.kg_m2.as_slice())
                .unwrap_or(&[])
        };
        let ins = find(&self.insoluble_channel);
        let sol = find(&self.soluble_channel);
        let r = self.resolve(ins, sol);
        (0..vertex_count)
            .map(|i| {
                r.colour(
                    ins.get(i).copied().unwrap_or(0.0),
                    sol.get(i).copied().unwrap_or(0.0),
                )
            })
            .collect()
    }
}

impl ResolvedPalette {
    /// The sRGB colour (0..1) of a point with the given amounts, kg/m².
    pub fn colour(&self, insoluble_kg: f64, soluble_kg: f64) -> Vec3 {
        let t = |a: f64, s: f64, e: f32| {
            let t = (a / s) as f32;
            if t.is_finite() {
                t.clamp(0.0, 1.0).powf(e)
            } else {
                0.0
            }
        };
        let ts = t(soluble_kg, self.soluble_kg, self.soluble_response);
        let ti = match self.insoluble_log {
            Some((v, full)) => {
                let l = ((insoluble_kg / v).ln_1p() / full) as f32;
                if l.is_finite() {
                    l.clamp(0.0, 1.0)
                } else {
                    0.0
                }
            }
            None => t(insoluble_kg, self.insoluble_kg, self.insoluble_response),
        };
        let c = self.clean.lerp(self.soluble, self.soluble_opacity * ts);
        c.lerp(self.insoluble, self.insoluble_opacity * ti)
    }
}

/// A usable response exponent: positive and finite, else 1 (linear).
fn response(e: f32) -> f32 {
    if e.is_finite() && e > 0.0 { e } else { 1.0 }
}

/// The amount at which a channel saturates; 1 when there is nothing to scale by, so that the
/// division in [`ResolvedPalette::colour`] is always defined.
fn saturation_amount(s: Saturation, values: &[f64]) -> f64 {
    let a = match s {
        Saturation::AmountKg(a) => a,
        Saturation::Percentile(p) => {
            let mut nz: Vec<f64> = values
                .iter()
                .copied()
                .filter(|v| v.is_finite() && *v > 0.0)
                .collect();
            if nz.is_empty() {
                return 1.0;
            }
            nz.sort_by(f64::total_cmp);
            let p = if p.is_finite() {
                p.clamp(0.0, 1.0)
            } else {
                0.99
            };
            // Nearest-rank percentile: deterministic and never interpolates past the data.
            let rank = ((p * nz.len() as f64).ceil() as usize).clamp(1, nz.len());
            nz[rank - 1]
        }
    };
    if a.is_finite() && a > 0.0 { a } else { 1.0 }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn clean_is_clean_and_dirt_is_darker() {
        let p = DirtPalette::default();
        let r = p.resolve(&[1.0], &[]);
        let clean = r.colour(0.0, 0.0);
        assert!((clean - Vec3::from(p.clean)).abs().max_element() < 1e-6);
        let half = r.colour(0.5, 0.0);
        let full = r.colour(1.0, 0.0);
        let over = r.colour(10.0, 0.0);
        assert!(half.element_sum() < clean.element_sum());
        assert!(full.element_sum() < half.element_sum());
        assert_eq!(full, over, "saturates");
        let stain = r.colour(0.0, 1.0);
        assert!(stain.x > stain.z, "soluble stain is warm");
    }

    #[test]
    fn percentile_ignores_zeros_and_outliers() {
        let mut v = vec![0.0; 1000];
        v.extend((1..=100).map(|i| i as f64));
        assert_eq!(saturation_amount(Saturation::Percentile(0.99), &v), 99.0);
        assert_eq!(saturation_amount(Saturation::Percentile(0.5), &[]), 1.0);
        assert_eq!(saturation_amount(Saturation::AmountKg(-1.0), &[]), 1.0);
    }

    #[test]
    fn ron_round_trip_with_defaults() {
        let p: DirtPalette =
            ron::from_str("(insoluble_saturation: AmountKg(0.002), clean: (1.0, 1.0, 1.0))")
                .unwrap();
        assert_eq!(p.insoluble_saturation, Saturation::AmountKg(0.002));
        assert_eq!(p.soluble_channel, "soluble");
        let s = ron::to_string(&p).unwrap();
        assert_eq!(ron::from_str::<DirtPalette>(&s).unwrap(), p);
    }

    #[test]
    fn response_exponent_lifts_thin_deposits_and_keeps_the_ends() {
        let linear = DirtPalette {
            insoluble_response: 1.0,
            ..Default::default()
        };
        let lifted = DirtPalette {
            insoluble_response: 0.5,
            ..Default::default()
        };
        let (l, s) = (linear.resolve(&[1.0], &[]), lifted.resolve(&[1.0], &[]));
        assert_eq!(l.colour(0.0, 0.0), s.colour(0.0, 0.0));
        assert_eq!(l.colour(1.0, 0.0), s.colour(1.0, 0.0));
        assert!(s.colour(0.25, 0.0).element_sum() < l.colour(0.25, 0.0).element_sum());
        let bad = DirtPalette {
            insoluble_response: f32::NAN,
            ..Default::default()
        };
        assert_eq!(
            bad.resolve(&[1.0], &[]).colour(0.25, 0.0),
            l.colour(0.25, 0.0)
        );
    }

    #[test]
    fn logarithmic_response_shows_thin_deposits_and_keeps_the_ends() {
        let power = DirtPalette::default();
        let log = DirtPalette {
            insoluble_visible_kg_m2: Some(0.01),
            ..Default::default()
        };
        let (p, l) = (power.resolve(&[1.0], &[]), log.resolve(&[1.0], &[]));
        assert_eq!(l.colour(0.0, 0.0), p.colour(0.0, 0.0), "clean stays clean");
        assert_eq!(l.colour(1.0, 0.0), p.colour(1.0, 0.0), "saturation stays");
        assert_eq!(l.colour(2.0, 0.0), l.colour(1.0, 0.0));
        // A deposit a fiftieth of saturation: about ln 3 / ln 101 = 0.24 of the way, against
        // sqrt(0.02) = 0.14 with the default power response.
        let darkening = |r: &ResolvedPalette| {
            (r.colour(0.0, 0.0) - r.colour(0.02, 0.0)).element_sum()
                / (r.colour(0.0, 0.0) - r.colour(1.0, 0.0)).element_sum()
        };
        assert!((darkening(&l) - 0.238).abs() < 0.01, "{}", darkening(&l));
        assert!(darkening(&l) > 1.5 * darkening(&p));
        // Each tenfold step above the visibility amount darkens by about the same step.
        let at = |a: f64| (l.colour(0.0, 0.0) - l.colour(a, 0.0)).element_sum();
        let (d1, d2) = (at(0.1) - at(0.01), at(1.0) - at(0.1));
        assert!((d1 / d2 - 1.0).abs() < 0.25, "{d1} {d2}");
    }

    #[test]
    fn vertex_colours_follow_channels() {
        let p = DirtPalette::default();
        let ch = vec![VertexChannel {
            name: "insoluble".into(),
            kg_m2: vec![0.0, 1.0],
        }];
        let c = p.vertex_colours(&ch, 2);
        assert!(c[1].element_sum() < c[0].element_sum());
        assert_eq!(p.vertex_colours(&[], 3).len(), 3);
    }
}
