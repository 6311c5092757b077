//! Integrate stage, constrain: the leak check. A step's path that goes *through* a wall is
//! caught, counted and undone.
//!
//! The collision alone looks at the end of the step. That misses two ways through a thin wall:
//! the path crosses it whole and ends outside on the far side, or it ends inside past the wall's
//! middle, where the nearest surface (and so the push out) is the far one. Both are leaks: the
//! particle comes out behind the wall. The check here walks the path of the step from its start
//! `x0 = x − v dt` (symplectic Euler moved the particle by exactly `v dt`) to its end:
//!
//! * The start distance `d0` is a free ball: with `d0 > |x − x0|` no surface lies on the path
//!   (the common case, one comparison, no SDF lookup).
//! * Otherwise the path is marched like a sphere tracer: from each sample the next is `|d|`
//!   farther (no surface is nearer than that), but at least `min_step` (a quarter spacing, or
//!   1/64 of the path). A wall at least `min_step` thick cannot be stepped over; thin-part
//!   validation keeps every part at least two SDF nodes (one spacing at the default resolution)
//!   thick.
//! * A leak is either a path that enters a solid more than `depth_tol` deep and leaves it again,
//!   or a path that ends inside with the end's normal facing away from the entry face's
//!   (`n_end · n_entry < −0.5`: the push out would exit on the far side). A grazing cut through a
//!   convex edge (shallow, or with the two normals at about 90°) is not a leak.
//!
//! A leaking particle goes back to the last free point before the wall (bisected along the path),
//! where the collision then pushes it to the skin and removes its velocity into the wall.

use glam::{Vec3, Vec3A};

use crate::contacts::{SharedSdf, nearest_wall};

/// How finely the path is checked and what counts as going through.
#[derive(Clone, Copy, Debug)]
pub struct PathCheck {
    /// Smallest step of the march along the path, metres.
    pub min_step_m: f32,
    /// A path that re-emerges counts as a leak only if it went at least this deep, metres.
    pub depth_tol_m: f32,
}

/// Samples at most per path (a path longer than 64 `min_step`s takes longer steps).
const MAX_SAMPLES: u32 = 256;
/// Bisection steps to find the last free point before the wall.
const BISECTIONS: u32 = 8;

/// Where the path from `x0` to `x1` went through a wall: the last free point before it, or
/// `None` if it did not. `d0` is the signed distance at `x0`; `(d1, n1)` at `x1`.
#[inline]
pub fn leak_back_point(
    sdfs: &[SharedSdf],
    check: PathCheck,
    x0: Vec3A,
    x1: Vec3A,
    d0: f32,
    d1: f32,
    n1: Vec3,
) -> Option<Vec3A> {
    let seg = x1 - x0;
    let len = seg.length();
    // A start inside (an unresolved crevice, a particle emitted in a solid) has no side to go
    // back to; the collision handles it as before.
    let moved = len > 0.0 && len.is_finite();
    let started_outside = d0 >= 0.0; // false for NaN too
    if !moved || !started_outside || d0 > 1.02 * len {
        return None;
    }
    let dir = seg / len;
    let min_step = check.min_step_m.max(len / 64.0);
    let sample = |t: f32| nearest_wall(sdfs, Vec3::from(x0 + dir * t)).1;
    let (mut t, mut d) = (0.0f32, d0);
    let mut t_free = 0.0f32;
    let mut entry: Option<f32> = None;
    let mut deepest = 0.0f32;
    let mut reemerged = false;
    for _ in 0..MAX_SAMPLES {
        if d < 0.0 {
            entry.get_or_insert(t);
            deepest = deepest.max(-d);
        } else if entry.is_some() {
            reemerged = true;
            break;
        } else {
            t_free = t;
        }
        if t >= len {
            break;
        }
        t = (t + d.abs().max(min_step)).min(len);
        d = if t >= len { d1 } else { sample(t) };
        if d.is_nan() {
            return None;
        }
    }
    let t_in = entry?;
    // Last free point: bisect between the last free sample and the first one inside.
    let (mut lo, mut hi) = (t_free, t_in);
    for _ in 0..BISECTIONS {
        let mid = 0.5 * (lo + hi);
        if sample(mid) >= 0.0 {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    let back = x0 + dir * lo;
    let leaked = if reemerged {
        deepest >= check.depth_tol_m
    } else {
        // Ends inside: a leak if the push out (along n1) would exit through the far face.
        let (_, _, n_entry) = nearest_wall(sdfs, Vec3::from(x0 + dir * hi));
        n1.dot(n_entry) < -0.5
    };
    leaked.then_some(back)
}

#[cfg(test)]
mod tests {
    use super::*;
    use rainstain_mesh::{SdfGrid, SdfSettings, box_mesh};
    use std::sync::Arc;

    /// A wall 2 cm thick (x in 0..0.02), as an SDF grid with 2.5 mm nodes.
    fn thin_wall() -> Vec<SharedSdf> {
        let mesh = box_mesh(Vec3::new(0.0, -0.2, -0.2), Vec3::new(0.02, 0.2, 0.2));
        let s = SdfSettings {
            max_nodes: 200,
            margin_m: 0.04,
            ..Default::default()
        };
        vec![Arc::new(SdfGrid::build(&mesh, &s).unwrap())]
    }

    const CHECK: PathCheck = PathCheck {
        min_step_m: 0.0025,
        depth_tol_m: 0.0025,
    };

    fn run(sdfs: &[SharedSdf], x0: Vec3A, x1: Vec3A) -> Option<Vec3A> {
        let d0 = nearest_wall(sdfs, Vec3::from(x0)).1;
        let (_, d1, n1) = nearest_wall(sdfs, Vec3::from(x1));
        leak_back_point(sdfs, CHECK, x0, x1, d0, d1, n1)
    }

    #[test]
    fn a_path_through_the_wall_goes_back_before_it() {
        let w = thin_wall();
        // Whole crossing, ending outside behind the wall.
        let back = run(&w, Vec3A::new(-0.01, 0.0, 0.0), Vec3A::new(0.03, 0.0, 0.0)).unwrap();
        assert!(back.x <= 0.0 && back.x > -0.002, "{back:?}");
        // Ending inside past the middle: the push out would exit at x = 0.02.
        let back = run(
            &w,
            Vec3A::new(-0.005, 0.0, 0.0),
            Vec3A::new(0.015, 0.0, 0.0),
        )
        .unwrap();
        assert!(back.x <= 0.0 && back.x > -0.002, "{back:?}");
    }

    #[test]
    fn ordinary_steps_and_shallow_penetrations_are_not_leaks() {
        let w = thin_wall();
        // Far from the wall.
        assert_eq!(
            run(&w, Vec3A::new(-0.05, 0.0, 0.0), Vec3A::new(-0.04, 0.0, 0.0)),
            None
        );
        // Ends inside before the middle: the collision's push goes back the way it came.
        assert_eq!(
            run(
                &w,
                Vec3A::new(-0.005, 0.0, 0.0),
                Vec3A::new(0.004, 0.0, 0.0)
            ),
            None
        );
        // Along the face, at the skin.
        assert_eq!(
            run(
                &w,
                Vec3A::new(-0.0025, 0.0, 0.0),
                Vec3A::new(-0.0025, 0.0, 0.01)
            ),
            None
        );
    }
}
