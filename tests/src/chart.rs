//! The streak figure of a curved scanned object (issue 12 item 6): its steep faces unrolled
//! into a chart, on which `STREAKS.md`'s figure is taken as on a flat facade.
//!
//! No flat window fits the bunny's chest, and reading the dirt at the mesh's vertices
//! ([`crate::streaks::object_fall_line_anisotropy`]) sees the store's layering more than the
//! streaks. So the surface is unrolled about a vertical axis: a horizontal ray from the axis at
//! height y and angle θ meets the object's outermost surface there (what a viewer level with
//! it sees), and the chart's point (arc length R·θ across, height down) reads the dirt at
//! that hit. On a vertical surface facing the axis's outward ray at radius R the chart keeps
//! both lengths, its columns are fall lines and its 2 mm grid is a 2 mm grid on the surface;
//! elsewhere a cell is longer on the surface (across by the surface's radius over R and by the
//! turn of its normal from the ray, down by the face's tilt: up to 1.4× at the 45° kept), and
//! the fall line leans off the column only where a face is both tilted and turned from the
//! ray. Points that do not meet such a surface are left out of the figure
//! ([`rainstain_dirt::grid_figure`]): no hit, a face flatter than 45° (tops and undersides),
//! or one seen at a grazing angle (where a step across the chart is a long way along the
//! surface).

use glam::{Vec2, Vec3};
use rainstain_dirt::{DirtVolume, StreakFigure, grid_figure};
use rainstain_mesh::{TriMesh, ray_triangle};

/// Faces whose normal's vertical share |n·y| is at least this are left out: flatter than 45°.
pub const MAX_UP: f32 = 0.7;

/// Hits where the face's horizontal normal is more than 60° from the ray are left out: there
/// one 2 mm step across the chart is more than 4 mm along the surface.
pub const MIN_FACING: f32 = 0.5;

/// A rectangle of the unrolled surface: `width_m` of arc at `radius_m` centred on the angle
/// `centre_rad` about the vertical axis through `axis` (0 = +z, the front camera's side;
/// π/2 = +x), from height `top_m` down `height_m`, on a grid of `cell_m`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CylinderChart {
    /// The axis, (x, z) in metres.
    pub axis: Vec2,
    /// The angle of the chart's centre column, radians.
    pub centre_rad: f32,
    /// The radius at which the chart's arc length is measured, metres.
    pub radius_m: f32,
    /// Arc length across at `radius_m`, metres.
    pub width_m: f32,
    /// Height of the top edge, metres.
    pub top_m: f32,
    /// Extent down the fall line, metres.
    pub height_m: f32,
    /// Grid cell, metres (STREAKS.md: 2 mm).
    pub cell_m: f32,
}

impl CylinderChart {
    /// Columns and rows of the grid (at least 2 each).
    pub fn grid(&self) -> (usize, usize) {
        let n = |extent: f32| ((extent / self.cell_m.max(1e-6)).floor() as usize).max(2);
        (n(self.width_m), n(self.height_m))
    }

    /// The ray of column `c`, row `r`: its origin on the axis and its horizontal unit direction.
    pub fn ray(&self, c: usize, r: usize) -> (Vec3, Vec3) {
        let s = (c as f32 + 0.5) * self.cell_m - 0.5 * self.width_m;
        let theta = self.centre_rad + s / self.radius_m.max(1e-6);
        let y = self.top_m - (r as f32 + 0.5) * self.cell_m;
        (
            Vec3::new(self.axis.x, y, self.axis.y),
            Vec3::new(theta.sin(), 0.0, theta.cos()),
        )
    }

    /// The surface point of every grid point, row by row from the top (`None` where the chart
    /// leaves it out: see the module docs).
    pub fn points(&self, mesh: &TriMesh) -> Vec<Option<Vec3>> {
        let (cols, rows) = self.grid();
        let index = RowIndex::new(mesh, self.top_m - self.height_m, self.top_m, self.cell_m);
        (0..rows * cols)
            .map(|i| {
                let (o, d) = self.ray(i % cols, i / cols);
                let (t, n) = index.outermost_hit(mesh, o, d)?;
                let horizontal = Vec2::new(n.x, n.z).length();
                let facing = n.dot(d).abs() >= MIN_FACING * horizontal;
                (n.y.abs() < MAX_UP && facing).then_some(o + d * t)
            })
            .collect()
    }

    /// The chart of `mesh` between the angles `from_deg` and `to_deg` (degrees, 0 = +z,
    /// 90 = +x) about the vertical axis through the centre of its bounds, from `top_m` down to
    /// `bottom_m`; its radius is the median distance of the centre column's hits, so that the
    /// grid cell is `cell_m` on the surface there. `None` if the centre column meets nothing.
    pub fn arc(
        mesh: &TriMesh,
        (from_deg, to_deg): (f32, f32),
        (top_m, bottom_m): (f32, f32),
        cell_m: f32,
    ) -> Option<Self> {
        let (lo, hi) = mesh.bounds();
        let c = 0.5 * (lo + hi);
        // Width 0 first: column 0 is then the centre column (less half a cell).
        let mut chart = Self {
            axis: Vec2::new(c.x, c.z),
            centre_rad: 0.5 * (from_deg + to_deg).to_radians(),
            radius_m: 1.0,
            width_m: 0.0,
            top_m,
            height_m: top_m - bottom_m,
            cell_m,
        };
        let index = RowIndex::new(mesh, bottom_m, top_m, cell_m);
        let mut radii: Vec<f32> = (0..chart.grid().1)
            .filter_map(|r| {
                let (o, d) = chart.ray(0, r);
                index.outermost_hit(mesh, o, d).map(|(t, _)| t)
            })
            .collect();
        if radii.is_empty() {
            return None;
        }
        radii.sort_by(f32::total_cmp);
        chart.radius_m = radii[radii.len() / 2];
        chart.width_m = (to_deg - from_deg).to_radians() * chart.radius_m;
        Some(chart)
    }
}

/// The charts the reports use on a scanned object: `all`, the whole steep surface unrolled
/// (360°, from 2 mm above the top down to the ground), for looking at; and on the bunny
/// (0.6 m tall) its `chest` and `paws` ([`bunny_charts`]).
pub fn named_charts(mesh: &TriMesh) -> Vec<(&'static str, CylinderChart)> {
    let (lo, hi) = mesh.bounds();
    let cell = rainstain_dirt::FaceWindow::CELL_M;
    let all = CylinderChart::arc(mesh, (-180.0, 180.0), (hi.y + 0.002, lo.y), cell);
    let mut out: Vec<_> = all.map(|c| ("all", c)).into_iter().collect();
    if (hi.y - lo.y - 0.6).abs() < 0.01 {
        out.extend(bunny_charts(mesh));
    }
    out
}

/// The bunny's chest and front paws, for `scenes/bunny.ron`'s fit (0.6 m tall, centred on the
/// y axis, the head towards −x and a little +z: −60° to −75° round from +z).
///
/// `chest`: the steep surface under the head, −90° to −45°, from 0.27 m down to 0.10 m (above
/// the paws). The chin's flat underside, which the chart leaves out, reaches down to 0.285 m;
/// like the sill windows (`streaks::sill_windows`), the chart starts one particle spacing
/// (1 cm) below it, since the water hanging under the chin dries in a band of blotches there,
/// not streaks (measured on the 4 s k_w 10000 run: from 0.30 m the figure is 1.4 of blotches,
/// from 0.28 m 4.9, from 0.27 or 0.25 m 9-10; the chart at 0.205 m). The front camera sees it
/// from the side.
///
/// `paws`: −110° to −30°, from 0.09 m down to 4 mm above the ground (where the ground's store
/// meets the bunny's): the band where the water reaching the ground pools and dries against
/// the body. Its pattern is a tide line along the foot, long across, not a streak.
pub fn bunny_charts(mesh: &TriMesh) -> Vec<(&'static str, CylinderChart)> {
    let cell = rainstain_dirt::FaceWindow::CELL_M;
    let chest = CylinderChart::arc(mesh, (-90.0, -45.0), (0.27, 0.10), cell);
    let paws = CylinderChart::arc(mesh, (-110.0, -30.0), (0.09, 0.004), cell);
    [("chest", chest), ("paws", paws)]
        .into_iter()
        .filter_map(|(n, c)| Some((n, c?)))
        .collect()
}

/// What the rain changed on a chart: the streak figure of the change, and how strong it is.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ChartChange {
    /// `STREAKS.md`'s figure of the change (its `cv` is over the mean change, which is near 0
    /// where as much was washed as left: use [`ChartChange::contrast`] for the strength).
    pub figure: StreakFigure,
    /// Standard deviation of the change over the chart's points, kg/m².
    pub std_kg_m2: f64,
    /// Mean starting dust over the chart's points, kg/m².
    pub start_kg_m2: f64,
}

impl ChartChange {
    /// The change's standard deviation over the starting dust: the share of the dust the rain
    /// moved into a pattern (0 where it changed nothing, and then the figure is noise's).
    pub fn contrast(&self) -> f64 {
        if self.start_kg_m2 > 0.0 {
            self.std_kg_m2 / self.start_kg_m2
        } else {
            0.0
        }
    }
}

impl std::fmt::Display for ChartChange {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "{}; std {:.3e} kg/m² = {:.3} of the starting {:.3e} kg/m²",
            self.figure,
            self.std_kg_m2,
            self.contrast(),
            self.start_kg_m2
        )
    }
}

/// The streak figure on `chart` of what the rain changed: the insoluble density (kg/m²) at each
/// chart point in `end` minus the same reading in `start`. The change, not the dirt: the
/// seeding follows the face's tilt, so on a curved body the starting dust is itself a pattern
/// of the body's shape, and the change keeps both what the water washed off (the light wash
/// at k_w 100) and what it left (the dark streaks). Default (all 0) without an insoluble
/// channel.
pub fn change_figure(
    chart: &CylinderChart,
    mesh: &TriMesh,
    start: &DirtVolume,
    end: &DirtVolume,
) -> ChartChange {
    let Some((before, change)) = readings(chart, mesh, start, end) else {
        return ChartChange::default();
    };
    let (cols, rows) = chart.grid();
    let mean = |v: &[Option<f64>]| {
        let n = v.iter().flatten().count().max(1) as f64;
        v.iter().flatten().sum::<f64>() / n
    };
    let m = mean(&change);
    let var = change
        .iter()
        .flatten()
        .map(|v| (v - m) * (v - m))
        .sum::<f64>()
        / change.iter().flatten().count().max(1) as f64;
    ChartChange {
        figure: grid_figure(cols, rows, chart.cell_m, &change),
        std_kg_m2: var.sqrt(),
        start_kg_m2: mean(&before),
    }
}

/// The change (kg/m²) at every chart point, row by row from the top (`None` off the chart's
/// surface; empty without an insoluble channel in both stores).
pub fn change_samples(
    chart: &CylinderChart,
    mesh: &TriMesh,
    start: &DirtVolume,
    end: &DirtVolume,
) -> Vec<Option<f64>> {
    readings(chart, mesh, start, end).map_or_else(Vec::new, |(_, change)| change)
}

/// The insoluble density in `start` and its change to `end` at every chart point (kg/m²).
type Readings = (Vec<Option<f64>>, Vec<Option<f64>>);

fn readings(
    chart: &CylinderChart,
    mesh: &TriMesh,
    start: &DirtVolume,
    end: &DirtVolume,
) -> Option<Readings> {
    let a = start.channel_index(rainstain_dirt::INSOLUBLE)?;
    let b = end.channel_index(rainstain_dirt::INSOLUBLE)?;
    let (before, change) = chart
        .points(mesh)
        .into_iter()
        .map(|p| {
            p.map(|p| {
                let s = start.surface_density_kg_m2(a, p, Vec3::ZERO);
                (s, end.surface_density_kg_m2(b, p, Vec3::ZERO) - s)
            })
            .unzip()
        })
        .unzip();
    Some((before, change))
}

/// The triangles of `mesh` by horizontal slab, so that a horizontal ray tests only the few
/// that reach its height.
struct RowIndex {
    bottom_m: f32,
    slab_m: f32,
    slabs: Vec<Vec<u32>>,
}

impl RowIndex {
    fn new(mesh: &TriMesh, bottom_m: f32, top_m: f32, cell_m: f32) -> Self {
        // Slabs of a few cells: a bunny row holds some hundreds of triangles.
        let slab_m = (4.0 * cell_m).max(1e-4);
        let count = (((top_m - bottom_m) / slab_m).ceil() as usize).max(1);
        let mut slabs = vec![Vec::new(); count];
        for (t, _) in mesh.triangles.iter().enumerate() {
            let p = mesh.triangle(t);
            let (lo, hi) = (
                p[0].y.min(p[1].y).min(p[2].y),
                p[0].y.max(p[1].y).max(p[2].y),
            );
            if hi < bottom_m || lo > top_m {
                continue;
            }
            let first = (((lo - bottom_m) / slab_m).floor().max(0.0) as usize).min(count - 1);
            let last = (((hi - bottom_m) / slab_m).floor().max(0.0) as usize).min(count - 1);
            for s in &mut slabs[first..=last] {
                s.push(t as u32);
            }
        }
        Self {
            bottom_m,
            slab_m,
            slabs,
        }
    }

    /// The farthest hit of the ray `o + t d` (t > 0) on the mesh: t and the face's unit normal.
    fn outermost_hit(&self, mesh: &TriMesh, o: Vec3, d: Vec3) -> Option<(f32, Vec3)> {
        let s = ((o.y - self.bottom_m) / self.slab_m).floor();
        if s < 0.0 || s as usize >= self.slabs.len() {
            return None;
        }
        let mut best: Option<(f32, Vec3)> = None;
        for &t in &self.slabs[s as usize] {
            let [p0, p1, p2] = mesh.triangle(t as usize);
            let Some(hit) = ray_triangle(o, d, &[p0, p1, p2]).filter(|&t| t > 0.0) else {
                continue;
            };
            if best.is_none_or(|b| hit > b.0) {
                best = Some((hit, (p1 - p0).cross(p2 - p0).normalize_or_zero()));
            }
        }
        best
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A vertical cylinder of radius 0.2 m, 0.6 m high, about the y axis, in `n` facets.
    fn cylinder(n: usize) -> TriMesh {
        let mut positions = Vec::new();
        for i in 0..n {
            let a = i as f32 / n as f32 * std::f32::consts::TAU;
            for y in [0.0, 0.6] {
                positions.push(Vec3::new(0.2 * a.sin(), y, 0.2 * a.cos()));
            }
        }
        let mut triangles = Vec::new();
        for i in 0..n as u32 {
            let j = (i + 1) % n as u32;
            triangles.push([2 * i, 2 * j, 2 * i + 1]);
            triangles.push([2 * j, 2 * j + 1, 2 * i + 1]);
        }
        TriMesh {
            name: "cylinder".into(),
            positions,
            triangles,
            uvs: None,
        }
    }

    #[test]
    fn a_cylinder_unrolls_to_its_own_lengths() {
        let mesh = cylinder(400);
        let chart = CylinderChart::arc(&mesh, (-14.3, 14.3), (0.5, 0.2), 0.002).unwrap();
        assert!((chart.radius_m - 0.2).abs() < 1e-3, "{chart:?}");
        let points = chart.points(&mesh);
        assert!(points.iter().all(Option::is_some));
        let (cols, _) = chart.grid();
        // Neighbouring columns are one cell apart on the surface, rows one cell apart in height.
        let (p, q) = (points[0].unwrap(), points[1].unwrap());
        assert!(((p - q).length() - 0.002).abs() < 1e-4);
        let p2 = points[cols].unwrap();
        assert!(((p - p2).length() - 0.002).abs() < 1e-5);
        assert!((p.y - 0.499).abs() < 1e-5);
    }

    #[test]
    fn stripes_down_a_cylinder_are_streaks_and_blotches_are_not() {
        let mesh = cylinder(400);
        let chart = CylinderChart::arc(&mesh, (-21.5, 21.5), (0.55, 0.15), 0.002).unwrap();
        let (cols, rows) = chart.grid();
        let points = chart.points(&mesh);
        let figure = |f: &dyn Fn(Vec3) -> f64| {
            let s: Vec<_> = points.iter().map(|p| p.map(f)).collect();
            grid_figure(cols, rows, chart.cell_m, &s)
        };
        // Stripes 1 cm wide down the cylinder: every 0.1 rad of angle.
        let stripes = figure(&|p| {
            if (p.x.atan2(p.z) / 0.1).rem_euclid(1.0) < 0.5 {
                0.02
            } else {
                0.0
            }
        });
        assert!(stripes.anisotropy() > 8.0, "{stripes}");
        let blotches = figure(&|p| {
            let (i, j) = (
                (p.x.atan2(p.z) / 0.05).floor() as i64,
                (p.y * 100.0).floor() as i64,
            );
            if (i + j) % 2 == 0 { 0.02 } else { 0.0 }
        });
        assert!(blotches.anisotropy() < 1.5, "{blotches}");
    }

    #[test]
    fn flat_tops_are_left_out() {
        // The cylinder's caps are not in the mesh; a ray above it meets nothing.
        let mesh = cylinder(64);
        let chart = CylinderChart {
            axis: Vec2::ZERO,
            centre_rad: 0.0,
            radius_m: 0.2,
            width_m: 0.1,
            top_m: 0.7,
            height_m: 0.2,
            cell_m: 0.01,
        };
        let points = chart.points(&mesh);
        let (cols, _) = chart.grid();
        // Rows above 0.6 m are empty, the rest hit the wall.
        assert!(points[..cols * 10].iter().all(Option::is_none));
        assert!(points[cols * 10..].iter().all(Option::is_some));
    }
}
