//! The principal frame of a point set: its principal axes (PCA), the extent along each, and the
//! affine map that takes the set into the box [-1, 1]³.
//!
//! The convex hull commutes with invertible affine maps, so the hull can be computed in this
//! whitened frame, where a thin slab or a point set far from the origin is as well conditioned as a
//! unit cube, and its vertices and triangles carried back to the original points unchanged.

use glam::{DMat3, DVec3};

/// Points per chunk in the chunked (order-fixed, hence deterministic) sums.
const CHUNK: usize = 4096;

/// The principal frame of a non-empty point set.
#[derive(Clone, Copy, Debug)]
pub struct Frame {
    /// The centre of the bounding box; the local coordinates are taken from here.
    pub origin: DVec3,
    /// Orthonormal, right-handed principal axes, sorted by decreasing extent.
    pub axes: [DVec3; 3],
    /// The middle of the range of the local coordinate along each axis.
    pub mid: [f64; 3],
    /// The range (max − min) of the local coordinate along each axis, decreasing.
    pub range: [f64; 3],
}

impl Frame {
    /// The frame of `points` (non-empty, finite).
    pub fn of(points: &[DVec3]) -> Frame {
        let origin = bbox_center(points);
        let axes = principal_axes(points, origin);
        let (lo, hi) = coordinate_ranges(points, origin, &axes);
        let mut order = [0usize, 1, 2];
        order.sort_by(|&a, &b| (hi[b] - lo[b]).total_cmp(&(hi[a] - lo[a])));
        let mut axes = order.map(|k| axes[k]);
        if axes[0].cross(axes[1]).dot(axes[2]) < 0.0 {
            axes[2] = -axes[2];
        }
        let (lo, hi) = coordinate_ranges(points, origin, &axes);
        Frame {
            origin,
            axes,
            mid: [0, 1, 2].map(|k| 0.5 * (lo[k] + hi[k])),
            range: [0, 1, 2].map(|k| hi[k] - lo[k]),
        }
    }

    /// The largest extent (the range along the first axis).
    pub fn size(&self) -> f64 {
        self.range[0]
    }

    /// The local coordinates of `p` (along the axes, from the origin).
    pub fn local(&self, p: DVec3) -> DVec3 {
        let d = p - self.origin;
        DVec3::new(
            d.dot(self.axes[0]),
            d.dot(self.axes[1]),
            d.dot(self.axes[2]),
        )
    }

    /// `p` in the whitened frame, where the set fills [-1, 1] along every axis of non-zero range.
    pub fn whiten(&self, p: DVec3) -> DVec3 {
        let l = self.local(p);
        let w = |k: usize| {
            let half = 0.5 * self.range[k];
            if half > 0.0 {
                (l[k] - self.mid[k]) / half
            } else {
                0.0
            }
        };
        DVec3::new(w(0), w(1), w(2))
    }
}

fn bbox_center(points: &[DVec3]) -> DVec3 {
    let (lo, hi) = points.iter().fold((points[0], points[0]), |(lo, hi), &p| {
        (lo.min(p), hi.max(p))
    });
    lo * 0.5 + hi * 0.5
}

/// The eigenvectors of the covariance of `points` about `origin`.
fn principal_axes(points: &[DVec3], origin: DVec3) -> [DVec3; 3] {
    use rayon::prelude::*;
    let partial: Vec<[f64; 9]> = points
        .par_chunks(CHUNK)
        .map(|chunk| second_moments(chunk, origin))
        .collect();
    let mut m = [0.0; 9];
    for p in &partial {
        m.iter_mut().zip(p).for_each(|(a, b)| *a += b);
    }
    let n = points.len() as f64;
    let mean = DVec3::new(m[0], m[1], m[2]) / n;
    let (xx, yy, zz) = (m[3] / n, m[4] / n, m[5] / n);
    let (xy, xz, yz) = (m[6] / n, m[7] / n, m[8] / n);
    let cov = DMat3::from_cols(
        DVec3::new(xx, xy, xz) - mean * mean.x,
        DVec3::new(xy, yy, yz) - mean * mean.y,
        DVec3::new(xz, yz, zz) - mean * mean.z,
    );
    symmetric_eigenvectors(cov)
}

/// Σx, Σy, Σz, Σx², Σy², Σz², Σxy, Σxz, Σyz of `points − origin`.
fn second_moments(points: &[DVec3], origin: DVec3) -> [f64; 9] {
    let mut m = [0.0; 9];
    for &p in points {
        let d = p - origin;
        let v = [
            d.x,
            d.y,
            d.z,
            d.x * d.x,
            d.y * d.y,
            d.z * d.z,
            d.x * d.y,
            d.x * d.z,
            d.y * d.z,
        ];
        m.iter_mut().zip(v).for_each(|(a, b)| *a += b);
    }
    m
}

/// The smallest and largest local coordinate along each axis.
fn coordinate_ranges(points: &[DVec3], origin: DVec3, axes: &[DVec3; 3]) -> (DVec3, DVec3) {
    use rayon::prelude::*;
    let local = |p: &DVec3| {
        let d = *p - origin;
        DVec3::new(d.dot(axes[0]), d.dot(axes[1]), d.dot(axes[2]))
    };
    let first = local(&points[0]);
    points
        .par_iter()
        .with_min_len(CHUNK)
        .map(|p| {
            let l = local(p);
            (l, l)
        })
        .reduce(|| (first, first), |a, b| (a.0.min(b.0), a.1.max(b.1)))
}

/// The eigenvectors (unit columns) of a symmetric 3×3 matrix, by cyclic Jacobi rotations
/// (Golub & Van Loan, *Matrix Computations*, §8.5). Always returns an orthonormal basis.
pub fn symmetric_eigenvectors(m: DMat3) -> [DVec3; 3] {
    let mut a = m.to_cols_array_2d();
    let mut v = DMat3::IDENTITY.to_cols_array_2d();
    for _sweep in 0..32 {
        let off = a[0][1].abs() + a[0][2].abs() + a[1][2].abs();
        let diag = a[0][0].abs() + a[1][1].abs() + a[2][2].abs();
        if off.is_nan() || off <= f64::EPSILON * 1e-3 * diag {
            break;
        }
        for (p, q) in [(0, 1), (0, 2), (1, 2)] {
            jacobi_rotate(&mut a, &mut v, p, q);
        }
    }
    let basis = [0, 1, 2].map(|k| DVec3::from_array(v[k]));
    if basis.iter().all(|b| b.is_finite()) {
        basis
    } else {
        [DVec3::X, DVec3::Y, DVec3::Z]
    }
}

/// One Jacobi rotation zeroing `a[p][q]`; `v` accumulates the rotations (columns = eigenvectors).
fn jacobi_rotate(a: &mut [[f64; 3]; 3], v: &mut [[f64; 3]; 3], p: usize, q: usize) {
    let apq = a[p][q];
    if apq == 0.0 {
        return;
    }
    let theta = (a[q][q] - a[p][p]) / (2.0 * apq);
    let t = theta.signum() / (theta.abs() + (theta * theta + 1.0).sqrt());
    let c = 1.0 / (t * t + 1.0).sqrt();
    let s = t * c;
    for row in a.iter_mut() {
        let (akp, akq) = (row[p], row[q]);
        row[p] = c * akp - s * akq;
        row[q] = s * akp + c * akq;
    }
    rotate_rows(a, p, q, c, s);
    rotate_rows(v, p, q, c, s);
}

/// Replaces rows `p` and `q` of `m` by their rotation by the angle of cosine `c` and sine `s`.
fn rotate_rows(m: &mut [[f64; 3]; 3], p: usize, q: usize, c: f64, s: f64) {
    let (mp, mq) = (m[p], m[q]);
    m[p] = std::array::from_fn(|k| c * mp[k] - s * mq[k]);
    m[q] = std::array::from_fn(|k| s * mp[k] + c * mq[k]);
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn eigenvectors_diagonalise_a_symmetric_matrix() {
        let m = DMat3::from_cols(
            DVec3::new(4.0, 1.0, 0.5),
            DVec3::new(1.0, 3.0, -0.7),
            DVec3::new(0.5, -0.7, 1.0),
        );
        let e = symmetric_eigenvectors(m);
        for i in 0..3 {
            assert!((e[i].length() - 1.0).abs() < 1e-12);
            let mv = m * e[i];
            let lambda = mv.dot(e[i]);
            assert!(
                (mv - e[i] * lambda).length() < 1e-10,
                "{i}: {mv} vs {}",
                e[i]
            );
            for j in 0..i {
                assert!(e[i].dot(e[j]).abs() < 1e-12);
            }
        }
    }

    #[test]
    fn frame_of_a_flat_box_sorts_extents_and_whitens_into_the_unit_box() {
        let pts: Vec<DVec3> = (0..8)
            .map(|i| {
                DVec3::new(
                    (i & 1) as f64 * 4.0,
                    (i >> 1 & 1) as f64,
                    (i >> 2) as f64 * 0.01,
                )
            })
            .map(|p| p + DVec3::new(1e6, -3.0, 7.0))
            .collect();
        let f = Frame::of(&pts);
        assert!((f.range[0] - 4.0).abs() < 1e-9);
        assert!((f.range[1] - 1.0).abs() < 1e-9);
        assert!((f.range[2] - 0.01).abs() < 1e-9);
        assert!(f.axes[0].cross(f.axes[1]).dot(f.axes[2]) > 0.999);
        for p in &pts {
            let w = f.whiten(*p);
            assert!(w.abs().max_element() <= 1.0 + 1e-9, "{w}");
        }
    }
}
