//! The procedural building facade: a wall with recessed windows, a sill under each window, a
//! ledge between floors and a cornice on top, built as one closed solid ([`BoxSolid`]).

use glam::{Vec2, Vec3};

use crate::{BoxSolid, NamedBox, TriMesh};

/// How far the cornice reaches past the wall's sides, metres.
const CORNICE_SIDE_M: f32 = 0.05;

/// Dimensions of a building facade (metres). The wall's front face is the plane z = 0 facing
/// +z, its base at y = 0, centred on x = 0; everything that sticks out goes +z.
#[derive(Clone, Debug, PartialEq)]
pub struct FacadeParams {
    /// Wall width along x.
    pub width: f32,
    /// Wall height along y.
    pub height: f32,
    /// Wall thickness along z (the wall occupies -thickness..0).
    pub thickness: f32,
    /// Window columns and rows.
    pub columns: u32,
    /// Number of window rows (floors).
    pub rows: u32,
    /// Window opening size (x, y).
    pub window: Vec2,
    /// How far the glass (the back of each window opening) sits behind the front face;
    /// 0 = no recess. Less than `thickness`.
    pub window_recess: f32,
    /// How far sills stick out of the wall.
    pub sill_depth: f32,
    /// Sill height (its vertical thickness).
    pub sill_height: f32,
    /// How steeply each sill's top (and the recess floor behind it) falls towards its front
    /// edge, degrees; 0 = flat. Real sills slope (about 10°) so that they shed water over
    /// their front edge instead of holding it against the glass.
    pub sill_slope_deg: f32,
    /// Height of each window's bottom (the sill top at the glass) above its floor line,
    /// metres; `None` centres the window in its floor band.
    pub window_bottom: Option<f32>,
    /// Extra sill width beyond the window on each side.
    pub sill_overhang: f32,
    /// Cornice (top band) height and depth; either 0 = no cornice.
    pub cornice: Vec2,
    /// Ledge (band between floors) height and depth.
    pub ledge: Vec2,
}

impl Default for FacadeParams {
    fn default() -> Self {
        Self {
            width: 4.0,
            height: 3.0,
            thickness: 0.3,
            columns: 3,
            rows: 2,
            window: Vec2::new(0.7, 0.8),
            window_recess: 0.05,
            sill_depth: 0.12,
            sill_height: 0.05,
            sill_slope_deg: 10.0,
            window_bottom: None,
            sill_overhang: 0.06,
            cornice: Vec2::new(0.15, 0.2),
            ledge: Vec2::new(0.08, 0.06),
        }
    }
}

/// The facade's parts as boxes: `added` = wall, sills (`sill_r{row}_c{col}`, under each
/// window), ledges (`ledge_{row}`, between floors) and the cornice; `cut` = the window
/// recesses (`window_r{row}_c{col}`, from the front face back by `window_recess`).
pub fn facade_layout(p: &FacadeParams) -> BoxSolid {
    let hw = p.width * 0.5;
    let mut s = BoxSolid::default();
    s.added.push(NamedBox::new(
        "wall",
        Vec3::new(-hw, 0.0, -p.thickness),
        Vec3::new(hw, p.height, 0.0),
    ));
    let rows = p.rows.max(1);
    let cols = p.columns.max(1);
    let floor_h = (p.height - p.cornice.x) / rows as f32;
    let col_w = p.width / cols as f32;
    for r in 0..rows {
        let bottom = r as f32 * floor_h + window_bottom(p, floor_h);
        for c in 0..cols {
            let cx = -hw + (c as f32 + 0.5) * col_w;
            let half = p.window.x * 0.5 + p.sill_overhang;
            // The sill reaches into the wall so it stays attached however the wall is cut.
            s.added.push(NamedBox::new(
                format!("sill_r{r}_c{c}"),
                Vec3::new(cx - half, bottom - p.sill_height, -p.thickness * 0.5),
                Vec3::new(cx + half, bottom, p.sill_depth),
            ));
            if p.window_recess > 0.0 {
                s.cut.push(NamedBox::new(
                    format!("window_r{r}_c{c}"),
                    Vec3::new(cx - p.window.x * 0.5, bottom, -p.window_recess),
                    Vec3::new(cx + p.window.x * 0.5, bottom + p.window.y, 0.0),
                ));
            }
        }
        if r > 0 {
            let y = r as f32 * floor_h;
            s.added.push(NamedBox::new(
                format!("ledge_{r}"),
                Vec3::new(-hw, y - p.ledge.x * 0.5, -p.thickness * 0.5),
                Vec3::new(hw, y + p.ledge.x * 0.5, p.ledge.y),
            ));
        }
    }
    if p.cornice.x > 0.0 && p.cornice.y > 0.0 {
        s.added.push(NamedBox::new(
            "cornice",
            Vec3::new(-hw - CORNICE_SIDE_M, p.height - p.cornice.x, -p.thickness),
            Vec3::new(hw + CORNICE_SIDE_M, p.height, p.cornice.y),
        ));
    }
    s
}

/// Height of a window's bottom above its floor line: as given, or centred in the band.
fn window_bottom(p: &FacadeParams, floor_h: f32) -> f32 {
    p.window_bottom
        .unwrap_or((floor_h - p.window.y) * 0.5)
        .clamp(0.0, (floor_h - p.window.y).max(0.0))
}

/// The facade as one closed, outward mesh named `facade`: the outer surface of
/// [`facade_layout`], with no buried or coplanar faces and vertices shared between faces;
/// then each sill's top, with the recess floor behind it, tilted by `sill_slope_deg` so it
/// falls towards the front edge.
pub fn facade(p: &FacadeParams) -> TriMesh {
    let layout = facade_layout(p);
    let mut mesh = layout.mesh("facade");
    let fall = p.sill_slope_deg.to_radians().tan();
    if fall.is_finite() && fall > 0.0 {
        for sill in layout.added.iter().filter(|b| b.name.starts_with("sill_")) {
            tilt_sill_top(&mut mesh, sill, p.window_recess.max(0.0), fall);
        }
    }
    mesh
}

/// Lowers every vertex on the plane of `sill`'s top, within its width and from the glass
/// (`recess` behind the front face) forward, by `fall` per metre in front of the glass. The
/// shear is a function of position alone, so faces sharing a vertex stay closed and planar
/// faces stay planar (the wall's front face and the recess sides only move in their planes).
fn tilt_sill_top(mesh: &mut TriMesh, sill: &NamedBox, recess: f32, fall: f32) {
    const EPS: f32 = 1e-5;
    let top = sill.max.y;
    for v in &mut mesh.positions {
        let on_top = (v.y - top).abs() < EPS
            && v.x > sill.min.x - EPS
            && v.x < sill.max.x + EPS
            && v.z > -recess - EPS;
        if on_top {
            v.y -= fall * (v.z + recess).max(0.0);
        }
    }
}
