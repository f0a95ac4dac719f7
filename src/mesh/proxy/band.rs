//! The narrow band: for every lattice node within a margin of the surface, the exact distance to
//! the nearest triangle and which triangle that is; and one ring of nodes beyond, with the nearest
//! of their neighbours' nearest triangles.

use super::lattice::Lattice;
use crate::mesh::Mesh;
use glam::{DVec2, DVec3};
use rayon::prelude::*;
use std::sync::atomic::{AtomicU64, Ordering};

/// Nearest-triangle distances of the nodes near the surface.
///
/// Each entry packs the distance (as `f32` bits, which order like the numbers for non-negative
/// values) above the triangle index, so one atomic minimum keeps both.
pub(super) struct Band {
    packed: Vec<u64>,
}

impl Band {
    /// The distance from node `i` to the surface, if it is in the band.
    pub fn distance(&self, i: usize) -> Option<f64> {
        let p = self.packed[i];
        (p != u64::MAX).then(|| f64::from(f32::from_bits((p >> 32) as u32)))
    }

    /// The triangle nearest to node `i`, if it is in the band.
    pub fn triangle(&self, i: usize) -> Option<usize> {
        let p = self.packed[i];
        (p != u64::MAX).then_some((p & 0xffff_ffff) as usize)
    }

    /// Adds the ring of nodes around the band (26 neighbours), each with the nearest of its band
    /// neighbours' nearest triangles: an upper bound of its distance, exact where the nearest
    /// triangle does not change across one voxel. Costs the band's size, in parallel.
    pub fn grow(&mut self, mesh: &Mesh, lattice: &Lattice) {
        let inner: Vec<bool> = self.packed.par_iter().map(|&p| p != u64::MAX).collect();
        let near = lattice.dilate(&inner);
        let ring: Vec<usize> = (0..self.packed.len())
            .into_par_iter()
            .filter(|&j| near[j] && !inner[j])
            .collect();
        let values: Vec<u64> = ring
            .par_iter()
            .map(|&j| self.nearest_of_neighbours(mesh, lattice, j))
            .collect();
        for (&j, v) in ring.iter().zip(values) {
            self.packed[j] = v;
        }
    }

    /// The packed distance from node `j` to the nearest of its neighbours' nearest triangles.
    fn nearest_of_neighbours(&self, mesh: &Mesh, lattice: &Lattice, j: usize) -> u64 {
        let p = lattice.position(lattice.coords(j));
        let (mut tried, mut count) = ([0; 26], 0);
        let mut best = u64::MAX;
        for t in lattice.neighbours26(j).filter_map(|n| self.triangle(n)) {
            if !tried[..count].contains(&t) {
                tried[count] = t;
                count += 1;
                best = best.min(pack((closest_point(p, mesh.corners(t)) - p).length(), t));
            }
        }
        best
    }
}

/// A distance and a triangle index in one `u64` that orders by distance first.
fn pack(distance: f64, triangle: usize) -> u64 {
    (u64::from((distance as f32).to_bits()) << 32) | triangle as u64
}

/// The band of nodes within `margin` of `mesh`.
///
/// Each triangle visits only the nodes within `margin` of both its plane and its bounding sphere,
/// so the cost is about the number of triangles plus the number of band nodes; triangles run in
/// parallel and meet through atomic minima.
pub(super) fn nearest_band(mesh: &Mesh, lattice: &Lattice, margin: f64) -> Band {
    let cells: Vec<AtomicU64> = (0..lattice.len())
        .map(|_| AtomicU64::new(u64::MAX))
        .collect();
    (0..mesh.triangles().len()).into_par_iter().for_each(|t| {
        let tri = mesh.corners(t);
        for_nodes_near(lattice, tri, margin, |node, p| {
            let d = (closest_point(p, tri) - p).length();
            if d <= margin {
                let packed = pack(d, t);
                let cell = &cells[node];
                if packed < cell.load(Ordering::Relaxed) {
                    cell.fetch_min(packed, Ordering::Relaxed);
                }
            }
        });
    });
    Band {
        packed: cells.into_iter().map(AtomicU64::into_inner).collect(),
    }
}

/// Calls `visit(node index, node position)` for a superset of the nodes within `margin` of the
/// triangle: the nodes within `margin` of its plane and of its bounding sphere grown by `margin`,
/// found line by line along the normal's dominant axis.
fn for_nodes_near(
    lattice: &Lattice,
    [a, b, c]: [DVec3; 3],
    margin: f64,
    mut visit: impl FnMut(usize, DVec3),
) {
    let centre = (a + b + c) / 3.0;
    let reach = [a, b, c]
        .iter()
        .map(|&p| (p - centre).length())
        .fold(0.0, f64::max)
        + margin;
    let n = (b - a).cross(c - a);
    let w = n.abs().max_position();
    let (u, v) = ((w + 1) % 3, (w + 2) % 3);
    let planar = n[w].abs() > 1e-12 * reach * reach;
    let half = margin * n.length() / n[w].abs();
    let footprint = planar.then(|| Footprint::new([a, b, c].map(|p| DVec2::new(p[u], p[v]))));
    let Some(su) = lattice.span(u, centre[u] - reach, centre[u] + reach) else {
        return;
    };
    let (stride_u, stride_v, stride_w) = (lattice.stride(u), lattice.stride(v), lattice.stride(w));
    for iu in su.0..=su.1 {
        let pu = lattice.origin[u] + lattice.h * iu as f64;
        let ru2 = reach * reach - (pu - centre[u]).powi(2);
        let rv = ru2.max(0.0).sqrt();
        let Some(sv) = lattice.span(v, centre[v] - rv, centre[v] + rv) else {
            continue;
        };
        for iv in sv.0..=sv.1 {
            let pv = lattice.origin[v] + lattice.h * iv as f64;
            if footprint
                .as_ref()
                .is_some_and(|f| !f.near(DVec2::new(pu, pv), margin))
            {
                continue;
            }
            let rw = (ru2 - (pv - centre[v]).powi(2)).max(0.0).sqrt();
            let (mut w_lo, mut w_hi) = (centre[w] - rw, centre[w] + rw);
            if planar {
                // The plane n·(p − a) = 0 crosses this line at w0; the band is margin·|n|/|n_w| wide.
                let w0 = a[w] - (n[u] * (pu - a[u]) + n[v] * (pv - a[v])) / n[w];
                w_lo = w_lo.max(w0 - half);
                w_hi = w_hi.min(w0 + half);
            }
            let Some(sw) = lattice.span(w, w_lo, w_hi) else {
                continue;
            };
            let mut p = DVec3::ZERO;
            p[u] = pu;
            p[v] = pv;
            let base = iu * stride_u + iv * stride_v;
            for iw in sw.0..=sw.1 {
                p[w] = lattice.origin[w] + lattice.h * iw as f64;
                visit(base + iw * stride_w, p);
            }
        }
    }
}

/// A triangle projected along the normal's dominant axis, as three edge lines with inward unit
/// normals: a node's line can come within `margin` of the triangle only if its foot is within
/// `margin` of every edge line (the projection does not lengthen distances).
struct Footprint {
    normals: [DVec2; 3],
    offsets: [f64; 3],
}

impl Footprint {
    fn new(p: [DVec2; 3]) -> Footprint {
        let turn = (p[1] - p[0]).perp_dot(p[2] - p[0]).signum();
        let normals: [DVec2; 3] =
            std::array::from_fn(|k| (p[(k + 1) % 3] - p[k]).perp().normalize_or_zero() * turn);
        let offsets = std::array::from_fn(|k| normals[k].dot(p[k]));
        Footprint { normals, offsets }
    }

    /// Whether `q` is inside the triangle grown by `margin` across each edge.
    fn near(&self, q: DVec2, margin: f64) -> bool {
        (0..3).all(|k| self.normals[k].dot(q) - self.offsets[k] >= -margin)
    }
}

/// The point of triangle `[a, b, c]` nearest to `p`, by the Voronoi regions of its vertices, edges
/// and face (C. Ericson, *Real-Time Collision Detection*, 2005, §5.1.5). Degenerate triangles
/// fall back to their nearest edge.
pub(crate) fn closest_point(p: DVec3, [a, b, c]: [DVec3; 3]) -> DVec3 {
    let (ab, ac, ap) = (b - a, c - a, p - a);
    let (d1, d2) = (ab.dot(ap), ac.dot(ap));
    if d1 <= 0.0 && d2 <= 0.0 {
        return a;
    }
    let bp = p - b;
    let (d3, d4) = (ab.dot(bp), ac.dot(bp));
    if d3 >= 0.0 && d4 <= d3 {
        return b;
    }
    let cp = p - c;
    let (d5, d6) = (ab.dot(cp), ac.dot(cp));
    if d6 >= 0.0 && d5 <= d6 {
        return c;
    }
    let (vc, vb, va) = (d1 * d4 - d3 * d2, d5 * d2 - d1 * d6, d3 * d6 - d5 * d4);
    let q = if vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0 {
        a + ab * (d1 / (d1 - d3))
    } else if vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0 {
        a + ac * (d2 / (d2 - d6))
    } else if va <= 0.0 && d4 >= d3 && d5 >= d6 {
        b + (c - b) * ((d4 - d3) / ((d4 - d3) + (d5 - d6)))
    } else {
        let denom = 1.0 / (va + vb + vc);
        a + ab * (vb * denom) + ac * (vc * denom)
    };
    if q.is_finite() {
        q
    } else {
        nearest_on_edges(p, [a, b, c])
    }
}

/// The point of the three edges of the triangle nearest to `p`.
fn nearest_on_edges(p: DVec3, [a, b, c]: [DVec3; 3]) -> DVec3 {
    let on_segment = |s: DVec3, e: DVec3| {
        let d = e - s;
        let len2 = d.length_squared();
        let t = if len2 > 0.0 {
            ((p - s).dot(d) / len2).clamp(0.0, 1.0)
        } else {
            0.0
        };
        s + d * t
    };
    [on_segment(a, b), on_segment(b, c), on_segment(c, a)]
        .into_iter()
        .min_by(|x, y| {
            (*x - p)
                .length_squared()
                .total_cmp(&(*y - p).length_squared())
        })
        .unwrap_or(a)
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    fn brute_closest(p: DVec3, t: [DVec3; 3]) -> f64 {
        // Dense barycentric sampling plus the edges: an upper bound close to the true distance.
        let mut best = (nearest_on_edges(p, t) - p).length();
        let n = 60;
        for i in 0..=n {
            for j in 0..=n - i {
                let (u, v) = (i as f64 / n as f64, j as f64 / n as f64);
                let q = t[0] + (t[1] - t[0]) * u + (t[2] - t[0]) * v;
                best = best.min((q - p).length());
            }
        }
        best
    }

    fn v3() -> impl Strategy<Value = DVec3> {
        (-2.0..2.0f64, -2.0..2.0f64, -2.0..2.0f64).prop_map(|(x, y, z)| DVec3::new(x, y, z))
    }

    proptest! {
        #[test]
        fn closest_point_is_no_farther_than_any_sample(p in v3(), a in v3(), b in v3(), c in v3()) {
            let d = (closest_point(p, [a, b, c]) - p).length();
            prop_assert!(d.is_finite());
            let brute = brute_closest(p, [a, b, c]);
            let spacing = ((b - a).length() + (c - a).length()) / 60.0;
            prop_assert!(d <= brute + 1e-9);
            prop_assert!(d >= brute - spacing - 1e-9);
        }
    }

    #[test]
    fn degenerate_triangles_use_their_edges() {
        let (a, b) = (DVec3::ZERO, DVec3::X);
        let q = closest_point(DVec3::new(0.5, 1.0, 0.0), [a, b, b]);
        assert!((q - DVec3::new(0.5, 0.0, 0.0)).length() < 1e-12);
        let q = closest_point(DVec3::Y, [a, a, a]);
        assert_eq!(q, a);
    }
}
