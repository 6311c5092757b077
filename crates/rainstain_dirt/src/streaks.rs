//! The streak figure of `STREAKS.md`: how much longer than wide the dirt pattern on a vertical
//! face is.
//!
//! The dirt of a face (kg/m²) is resampled onto a regular grid (2 mm by default), each row's
//! mean is subtracted (so the overall darkening from top to bottom does not count), and the
//! normalised autocorrelation of the rest is computed along the fall line (between rows) and
//! across it (between columns). The lag at which it first falls to 1/e is the correlation
//! length in that direction; their ratio is the streak anisotropy. Spots and noise give about
//! 1, streaks many times longer than wide give 8 or more. The coefficient of variation
//! (standard deviation over mean of the raw samples) tells a patterned face from an even one,
//! whose anisotropy is only that of noise.
//!
//! ```
//! use glam::Vec3;
//! use rainstain_dirt::{FaceWindow, streak_figure};
//! // Vertical stripes 1 cm wide, 2 cm apart, on the face z = 0 (x across, y up).
//! let face = FaceWindow::vertical(Vec3::new(-0.1, 0.3, 0.0), Vec3::X, 0.2, 0.3);
//! let fig = streak_figure(&face, |p| if (p.x * 50.0).rem_euclid(1.0) < 0.5 { 0.02 } else { 0.0 });
//! assert!(fig.anisotropy() > 8.0 && fig.cv > 0.2);
//! // Blotches: a checkerboard of 1 cm squares is as long as it is wide.
//! let fig = streak_figure(&face, |p| {
//!     let (i, j) = ((p.x * 100.0).floor() as i64, (p.y * 100.0).floor() as i64);
//!     if (i + j) % 2 == 0 { 0.02 } else { 0.0 }
//! });
//! assert!(fig.anisotropy() < 1.5);
//! ```

use glam::Vec3;
use serde::{Deserialize, Serialize};

/// A rectangle on a face where the streak figure is taken: it starts at its top-left corner
/// and extends `width_m` along `across` and `height_m` along `down` (the fall line).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct FaceWindow {
    /// The top-left corner, on the surface, metres.
    pub top_left: Vec3,
    /// Unit vector across the fall line (horizontal, in the face).
    pub across: Vec3,
    /// Unit vector down the fall line (in the face).
    pub down: Vec3,
    /// Extent across, metres.
    pub width_m: f32,
    /// Extent down, metres.
    pub height_m: f32,
    /// Grid cell of the resampling, metres (STREAKS.md: 2 mm).
    pub cell_m: f32,
    /// The face's outward unit normal (for stores that need it to read the right side).
    pub normal: Vec3,
}

impl FaceWindow {
    /// The grid cell of `STREAKS.md`, metres.
    pub const CELL_M: f32 = 0.002;

    /// A window on a vertical face: `top_left` on the surface, `across` horizontal in the face,
    /// the fall line straight down (−Y), a 2 mm grid. The normal is `across × down` flipped to
    /// point out of a face whose `across` runs left to right seen from outside.
    pub fn vertical(top_left: Vec3, across: Vec3, width_m: f32, height_m: f32) -> Self {
        let across = across.normalize_or(Vec3::X);
        let down = -Vec3::Y;
        Self {
            top_left,
            across,
            down,
            width_m,
            height_m,
            cell_m: Self::CELL_M,
            normal: down.cross(across).normalize_or(Vec3::Z),
        }
    }

    /// The same window on another grid cell, metres.
    pub fn with_cell(mut self, cell_m: f32) -> Self {
        self.cell_m = cell_m;
        self
    }

    /// Columns and rows of the resampling grid (at least 2 each).
    pub fn grid(&self) -> (usize, usize) {
        let n = |extent: f32| ((extent / self.cell_m.max(1e-6)).floor() as usize).max(2);
        (n(self.width_m), n(self.height_m))
    }

    /// The centre of grid cell (column `c`, row `r`), metres.
    pub fn point(&self, c: usize, r: usize) -> Vec3 {
        self.top_left
            + self.across * ((c as f32 + 0.5) * self.cell_m)
            + self.down * ((r as f32 + 0.5) * self.cell_m)
    }
}

/// The streak figure of one face window.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct StreakFigure {
    /// The 1/e autocorrelation length along the fall line, metres (capped at half the window).
    pub along_m: f64,
    /// The 1/e autocorrelation length across the fall line, metres (capped at half the window).
    pub across_m: f64,
    /// Standard deviation over mean of the raw samples (0 when the mean is 0).
    pub cv: f64,
    /// Mean surface density over the window, kg/m².
    pub mean_kg_m2: f64,
    /// Grid columns × rows sampled.
    pub samples: (usize, usize),
}

impl StreakFigure {
    /// `along_m / across_m`: about 1 for spots and noise, 8 or more for streaks (0 for an
    /// even face, whose residual has no variance).
    pub fn anisotropy(&self) -> f64 {
        if self.across_m > 0.0 {
            self.along_m / self.across_m
        } else {
            0.0
        }
    }
}

impl std::fmt::Display for StreakFigure {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "along {:.1} mm / across {:.1} mm = {:.2}, CV {:.2} (mean {:.3e} kg/m², {}×{} samples)",
            self.along_m * 1e3,
            self.across_m * 1e3,
            self.anisotropy(),
            self.cv,
            self.mean_kg_m2,
            self.samples.0,
            self.samples.1
        )
    }
}

/// The streak figure of `window`, reading the surface density (kg/m²) with `density_kg_m2` at
/// each grid point. See the module docs.
pub fn streak_figure(window: &FaceWindow, density_kg_m2: impl Fn(Vec3) -> f64) -> StreakFigure {
    let (cols, rows) = window.grid();
    let samples: Vec<Option<f64>> = (0..rows * cols)
        .map(|i| Some(density_kg_m2(window.point(i % cols, i / cols))))
        .collect();
    grid_figure(cols, rows, window.cell_m, &samples)
}

/// The streak figure of a grid of `cols` × `rows` samples (kg/m², row by row from the top, rows
/// along the fall line) `cell_m` apart, where `None` marks a point off the surface being measured
/// (a chart of a curved object: [`streak_figure`] is the case where every point is on it). The
/// row means, the variance and the autocorrelation use only the points present (a pair counts
/// only when both ends are), so a hole in the chart is neither a dark nor a light spot. A
/// non-finite reading counts as 0, as in [`streak_figure`].
pub fn grid_figure(cols: usize, rows: usize, cell_m: f32, samples: &[Option<f64>]) -> StreakFigure {
    assert_eq!(samples.len(), cols * rows, "one sample per grid point");
    let raw: Vec<Option<f64>> = samples
        .iter()
        .map(|v| v.map(|v| if v.is_finite() { v } else { 0.0 }))
        .collect();
    let present = raw.iter().flatten().count();
    if present == 0 {
        return StreakFigure {
            samples: (cols, rows),
            ..StreakFigure::default()
        };
    }
    let n = present as f64;
    let mean = raw.iter().flatten().sum::<f64>() / n;
    let var_raw = raw
        .iter()
        .flatten()
        .map(|v| (v - mean) * (v - mean))
        .sum::<f64>()
        / n;
    let cv = if mean.abs() > 0.0 {
        var_raw.sqrt() / mean.abs()
    } else {
        0.0
    };
    // Residual: each row minus the mean of its points present.
    let mut res = raw;
    for row in res.chunks_mut(cols) {
        let k = row.iter().flatten().count();
        if k == 0 {
            continue;
        }
        let m = row.iter().flatten().sum::<f64>() / k as f64;
        row.iter_mut().flatten().for_each(|v| *v -= m);
    }
    let at = |c: usize, r: usize| res[r * cols + c];
    // The sum of products and the number of pairs, over pairs with both ends present.
    let pair = |acc: &mut (f64, usize), a: Option<f64>, b: Option<f64>| {
        if let (Some(a), Some(b)) = (a, b) {
            acc.0 += a * b;
            acc.1 += 1;
        }
    };
    let cell = f64::from(cell_m);
    // Normalised autocorrelation at lag k (mean product over the overlap / variance).
    let correlation_length = |steps: usize, lagged: &dyn Fn(usize) -> (f64, usize)| -> f64 {
        let (c0, n0) = lagged(0);
        // A residual at the rounding level of the raw values is no pattern.
        if n0 == 0 || c0 / n0 as f64 <= 1e-20 * (mean * mean + var_raw) {
            return 0.0;
        }
        let var = c0 / n0 as f64;
        let target = (-1.0f64).exp();
        let max_lag = (steps / 2).max(1);
        let mut prev = 1.0;
        for k in 1..=max_lag {
            let (s, m) = lagged(k);
            let rho = if m > 0 { s / m as f64 / var } else { 0.0 };
            if rho <= target {
                // Linear interpolation between lags k−1 and k.
                let t = (prev - target) / (prev - rho).max(1e-300);
                return ((k - 1) as f64 + t) * cell;
            }
            prev = rho;
        }
        max_lag as f64 * cell
    };
    let along = correlation_length(rows, &|k| {
        let mut acc = (0.0, 0);
        for r in 0..rows.saturating_sub(k) {
            for c in 0..cols {
                pair(&mut acc, at(c, r), at(c, r + k));
            }
        }
        acc
    });
    let across = correlation_length(cols, &|k| {
        let mut acc = (0.0, 0);
        for r in 0..rows {
            for c in 0..cols.saturating_sub(k) {
                pair(&mut acc, at(c, r), at(c + k, r));
            }
        }
        acc
    });
    StreakFigure {
        along_m: along,
        across_m: across,
        cv,
        mean_kg_m2: mean,
        samples: (cols, rows),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn window() -> FaceWindow {
        FaceWindow::vertical(Vec3::new(0.0, 0.3, 0.0), Vec3::X, 0.2, 0.3)
    }

    #[test]
    fn an_even_face_has_no_figure() {
        let f = streak_figure(&window(), |_| 0.01);
        assert_eq!(f.anisotropy(), 0.0);
        assert!(f.cv < 1e-12);
        assert!((f.mean_kg_m2 - 0.01).abs() < 1e-15);
    }

    #[test]
    fn a_vertical_gradient_does_not_count() {
        // Darker towards the bottom, but the same in every column: no streaks.
        let f = streak_figure(&window(), |p| 0.3 - f64::from(p.y));
        assert!(f.cv > 0.2);
        assert_eq!(f.anisotropy(), 0.0, "{f}");
    }

    #[test]
    fn lengths_match_an_analytic_pattern() {
        // Gaussian bumps on a lattice, 1/e half-width wx across and wy along: the
        // autocorrelation of a Gaussian of σ is a Gaussian of σ√2.
        let (sx, sy) = (0.003f64, 0.03f64);
        let bump = |p: Vec3| {
            let (x, y) = (f64::from(p.x), f64::from(p.y));
            let dx = (x / 0.02).fract() * 0.02 - 0.01;
            let dy = (y / 0.2).fract() * 0.2 - 0.1;
            (-(dx * dx) / (2.0 * sx * sx) - (dy * dy) / (2.0 * sy * sy)).exp()
        };
        let f = streak_figure(&window().with_cell(0.0005), bump);
        // 1/e of exp(−l²/(4σ²)) is at l = 2σ; removing the row mean (the bumps' average over a
        // row) makes the residual fall faster, so somewhat less than that.
        assert!(f.across_m > 0.5 * sx && f.across_m < 2.0 * sx, "{f}");
        assert!(f.along_m > 0.5 * sy && f.along_m < 2.0 * sy, "{f}");
        assert!(f.anisotropy() > 5.0, "{f}");
    }

    #[test]
    fn holes_in_a_grid_are_left_out() {
        // Stripes 1 cm wide with every third row and a block missing: still streaks, and the
        // same lengths as the full grid; an even face with holes has no figure.
        let (cols, rows) = (100, 150);
        let stripe = |c: usize| if c % 10 < 5 { 0.02 } else { 0.0 };
        let full: Vec<_> = (0..cols * rows).map(|i| Some(stripe(i % cols))).collect();
        let holed: Vec<_> = (0..cols * rows)
            .map(|i| {
                let (c, r) = (i % cols, i / cols);
                (r % 3 != 0 && !(20..40).contains(&c)).then_some(stripe(c))
            })
            .collect();
        let (f, h) = (
            grid_figure(cols, rows, 0.002, &full),
            grid_figure(cols, rows, 0.002, &holed),
        );
        assert!(h.anisotropy() > 8.0, "{h}");
        assert!(
            (h.across_m - f.across_m).abs() < 0.2 * f.across_m,
            "{h} vs {f}"
        );
        let even: Vec<_> = holed.iter().map(|v| v.map(|_| 0.01)).collect();
        assert_eq!(grid_figure(cols, rows, 0.002, &even).anisotropy(), 0.0);
        assert_eq!(
            grid_figure(2, 2, 0.002, &[None; 4]),
            StreakFigure {
                samples: (2, 2),
                ..StreakFigure::default()
            }
        );
    }

    #[test]
    fn dashes_are_not_streaks() {
        // Dashes 2 cm long, 1.6 cm apart across: what main made below the facade sills.
        let dash = |p: Vec3| {
            let (i, j) = ((p.x / 0.016).floor() as i64, (p.y / 0.02).floor() as i64);
            if (i * 7 + j * 3).rem_euclid(5) < 2 {
                1.0
            } else {
                0.0
            }
        };
        let f = streak_figure(&window(), dash);
        assert!(f.anisotropy() < 2.0, "{f}");
    }
}

/// The streak figure of a curved surface, where no flat window fits (the bunny's chest):
/// the dirt's gradient across the fall line against its gradient along it.
///
/// Per triangle whose face is at least `min_steepness` (0..1, the horizontal share of its
/// normal; 0.7 = steeper than 45°) the linear interpolation of the per-vertex densities
/// `kg_m2` has one gradient g in the face's plane; with d the fall line in that plane and
/// a = n × d the direction across it, the figure is `sqrt(Σ A (g·a)² / Σ A (g·d)²)` over the
/// triangles' areas A. For a pattern with correlation lengths L_along and L_across the
/// gradients scale as 1/L, so this is about L_along / L_across: about 1 for spots, large for
/// streaks, like [`StreakFigure::anisotropy`]. 0 when nothing varies.
///
/// ```
/// use glam::Vec3;
/// use rainstain_dirt::fall_line_anisotropy;
/// // A vertical square (the plane z = 0) on a 21×21 grid, stripes along y: vary in x only.
/// let n = 21;
/// let pos: Vec<Vec3> = (0..n * n)
///     .map(|i| Vec3::new((i % n) as f32 * 0.01, (i / n) as f32 * 0.01, 0.0))
///     .collect();
/// let mut tris = Vec::new();
/// for j in 0..n - 1 {
///     for i in 0..n - 1 {
///         let v = (j * n + i) as u32;
///         tris.push([v, v + 1, v + n as u32 + 1]);
///         tris.push([v, v + n as u32 + 1, v + n as u32]);
///     }
/// }
/// let stripes: Vec<f64> = pos.iter().map(|p| (p.x * 300.0).sin() as f64 + 0.01 * p.y as f64).collect();
/// assert!(fall_line_anisotropy(&pos, &tris, &stripes, Vec3::Y, 0.7) > 8.0);
/// let spots: Vec<f64> = pos.iter().map(|p| ((p.x * 300.0).sin() * (p.y * 300.0).sin()) as f64).collect();
/// assert!((fall_line_anisotropy(&pos, &tris, &spots, Vec3::Y, 0.7) - 1.0).abs() < 0.3);
/// ```
pub fn fall_line_anisotropy(
    positions: &[Vec3],
    triangles: &[[u32; 3]],
    kg_m2: &[f64],
    up: Vec3,
    min_steepness: f32,
) -> f64 {
    let up = up.try_normalize().unwrap_or(Vec3::Y);
    let (mut across, mut along) = (0.0f64, 0.0f64);
    for t in triangles {
        let idx = t.map(|i| i as usize);
        if idx
            .iter()
            .any(|&i| i >= positions.len() || i >= kg_m2.len())
        {
            continue;
        }
        let [p0, p1, p2] = idx.map(|i| positions[i]);
        let (e1, e2) = (p1 - p0, p2 - p0);
        let cross = e1.cross(e2);
        let double_area = cross.length();
        if !(double_area > 0.0) {
            continue;
        }
        let n = cross / double_area;
        // Steep enough: the normal's horizontal share (1 on a vertical face).
        if (1.0 - n.dot(up).powi(2)).max(0.0).sqrt() < min_steepness {
            continue;
        }
        let (Some(d), s) = ((n * n.dot(up) - up).try_normalize(), idx.map(|i| kg_m2[i])) else {
            continue;
        };
        if !s.iter().all(|v| v.is_finite()) {
            continue;
        }
        let a = n.cross(d);
        // Gradient of the linear interpolant: g = ((s1−s0) (e2×n) + (s2−s0) (n×e1)) / |e1×e2|.
        let g = (e2.cross(n).as_dvec3() * (s[1] - s[0]) + n.cross(e1).as_dvec3() * (s[2] - s[0]))
            / f64::from(double_area);
        let w = 0.5 * f64::from(double_area);
        across += w * g.dot(a.as_dvec3()).powi(2);
        along += w * g.dot(d.as_dvec3()).powi(2);
    }
    if along > 0.0 {
        (across / along).sqrt()
    } else {
        0.0
    }
}
