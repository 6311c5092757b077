//! Generalized winding number (Jacobson et al. 2013) with the Barnes-Hut style tree of
//! Barill et al. 2018 ("Fast winding numbers"), first-order (dipole) far field.
//!
//! The winding number is 1 inside a closed outward mesh, 0 outside, and degrades gracefully
//! (~0.5 across a hole) for open meshes, which is why it gives the sign for open scans.

use glam::Vec3;

const LEAF: usize = 8;
const INV_4PI: f32 = 1.0 / (4.0 * std::f32::consts::PI);

#[derive(Clone, Copy, Debug)]
struct Node {
    /// Area-weighted centroid of the triangles below.
    center: Vec3,
    /// Sum of the triangles' area vectors (½ (b-a)×(c-a)): the dipole moment.
    area: Vec3,
    /// Radius around `center` that contains all triangles below.
    radius: f32,
    /// Leaf: first triangle in `order`; inner: index of the left child (right = left + 1).
    first: u32,
    /// Leaf: number of triangles; inner: 0.
    count: u32,
}

/// A tree over a triangle soup for fast winding-number queries.
pub struct WindingTree {
    nodes: Vec<Node>,
    tris: Vec<[Vec3; 3]>,
    /// Far-field acceptance: a node is approximated when `dist > beta * radius`.
    beta: f32,
}

impl WindingTree {
    /// Builds the tree. `beta` ≥ 1; 2 is Barill's default (larger = more accurate, slower).
    pub fn new(tris: Vec<[Vec3; 3]>, beta: f32) -> Self {
        let mut order: Vec<u32> = (0..tris.len() as u32).collect();
        let cents: Vec<Vec3> = tris.iter().map(|t| (t[0] + t[1] + t[2]) / 3.0).collect();
        let mut nodes = Vec::with_capacity(2 * tris.len() / LEAF + 2);
        nodes.push(dummy());
        build(&mut nodes, 0, &mut order, 0, &cents, &tris);
        let tris = order.iter().map(|&i| tris[i as usize]).collect();
        Self {
            nodes,
            tris,
            beta: beta.max(1.0),
        }
    }

    /// The generalized winding number at `q` (about 1 inside, 0 outside).
    pub fn winding(&self, q: Vec3) -> f32 {
        if self.tris.is_empty() {
            return 0.0;
        }
        let mut stack = [0u32; 64];
        let mut top = 1usize;
        let mut sum = 0.0f32;
        while top > 0 {
            top -= 1;
            let n = self.nodes[stack[top] as usize];
            let d = n.center - q;
            let d2 = d.length_squared();
            let r = self.beta * n.radius;
            // Median splits keep the depth ~log2(n) so the stack cannot fill up; if it ever
            // did, the far-field estimate is used rather than panicking.
            if d2 > r * r || (n.count == 0 && top + 2 > stack.len()) {
                if d2 > 0.0 {
                    sum += d.dot(n.area) / (d2 * d2.sqrt()) * INV_4PI;
                }
            } else if n.count > 0 {
                let (s, e) = (n.first as usize, (n.first + n.count) as usize);
                for t in self.tris.get(s..e).unwrap_or(&[]) {
                    sum += solid_angle(t[0] - q, t[1] - q, t[2] - q) * INV_4PI;
                }
            } else {
                stack[top] = n.first;
                stack[top + 1] = n.first + 1;
                top += 2;
            }
        }
        sum
    }
}

fn dummy() -> Node {
    Node {
        center: Vec3::ZERO,
        area: Vec3::ZERO,
        radius: 0.0,
        first: 0,
        count: 0,
    }
}

/// Fills `nodes[at]` for triangles `order[..]` (starting at `offset` in the final order).
fn build(
    nodes: &mut Vec<Node>,
    at: usize,
    order: &mut [u32],
    offset: usize,
    cents: &[Vec3],
    tris: &[[Vec3; 3]],
) {
    let mut area = Vec3::ZERO;
    let mut weighted = Vec3::ZERO;
    let mut wsum = 0.0f32;
    let (mut lo, mut hi) = (Vec3::splat(f32::INFINITY), Vec3::splat(f32::NEG_INFINITY));
    for &i in order.iter() {
        let t = &tris[i as usize];
        let a = 0.5 * (t[1] - t[0]).cross(t[2] - t[0]);
        let w = a.length();
        area += a;
        weighted += cents[i as usize] * w;
        wsum += w;
        for p in t {
            lo = lo.min(*p);
            hi = hi.max(*p);
        }
    }
    let center = if wsum > 0.0 {
        weighted / wsum
    } else {
        (lo + hi) * 0.5
    };
    // Farthest bbox corner bounds every triangle point.
    let radius = (center - lo).abs().max((hi - center).abs()).length();
    if order.len() <= LEAF {
        nodes[at] = Node {
            center,
            area,
            radius,
            first: offset as u32,
            count: order.len() as u32,
        };
        return;
    }
    let ext = hi - lo;
    let axis = if ext.x >= ext.y && ext.x >= ext.z {
        0
    } else if ext.y >= ext.z {
        1
    } else {
        2
    };
    let mid = order.len() / 2;
    order.select_nth_unstable_by(mid, |&a, &b| {
        cents[a as usize][axis].total_cmp(&cents[b as usize][axis])
    });
    let left = nodes.len();
    nodes.push(dummy());
    nodes.push(dummy());
    nodes[at] = Node {
        center,
        area,
        radius,
        first: left as u32,
        count: 0,
    };
    let (l, r) = order.split_at_mut(mid);
    build(nodes, left, l, offset, cents, tris);
    build(nodes, left + 1, r, offset + mid, cents, tris);
}

/// Signed solid angle of triangle (a, b, c) seen from the origin (Van Oosterom & Strackee);
/// positive when the origin is behind the counter-clockwise face.
#[inline]
fn solid_angle(a: Vec3, b: Vec3, c: Vec3) -> f32 {
    let (la, lb, lc) = (a.length(), b.length(), c.length());
    let num = a.dot(b.cross(c));
    let den = la * lb * lc + a.dot(b) * lc + a.dot(c) * lb + b.dot(c) * la;
    2.0 * num.atan2(den)
}
