//! Principal component analysis of point sets: the principal directions of a spread of points,
//! and a size that does not change when the points are moved rigidly (unlike an axis-aligned box).

use glam::{DAffine3, DMat3, DVec3};

/// The eigenvectors of the covariance of `points`, largest spread first (PCA).
pub fn principal_axes(points: &[DVec3]) -> [DVec3; 3] {
    let n = points.len().max(1) as f64;
    let mean = points.iter().copied().sum::<DVec3>() / n;
    let mut cov = DMat3::ZERO;
    for &p in points {
        let d = p - mean;
        cov += DMat3::from_cols(d * d.x, d * d.y, d * d.z);
    }
    symmetric_eigenvectors(cov * (1.0 / n))
}

/// The mean of `points` weighted by `weights` and their weighted covariance about it; `None` when
/// the weights do not sum to a positive number.
pub fn weighted_covariance(points: &[DVec3], weights: &[f64]) -> Option<(DVec3, DMat3)> {
    let total: f64 = weights.iter().sum();
    if total.is_nan() || total <= 0.0 {
        return None;
    }
    let mean = points
        .iter()
        .zip(weights)
        .map(|(&p, &w)| p * w)
        .sum::<DVec3>()
        / total;
    let mut cov = DMat3::ZERO;
    for (&p, &w) in points.iter().zip(weights) {
        let d = p - mean;
        cov += DMat3::from_cols(d * (d.x * w), d * (d.y * w), d * (d.z * w));
    }
    Some((mean, cov * (1.0 / total)))
}

/// Eigenvectors of a symmetric 3×3 matrix by cyclic Jacobi rotations, sorted by decreasing
/// eigenvalue (Golub & Van Loan, Matrix Computations, §8.5).
pub fn symmetric_eigenvectors(m: DMat3) -> [DVec3; 3] {
    let mut a = m;
    let mut v = DMat3::IDENTITY;
    for _ in 0..50 {
        let off = a.x_axis.y.abs() + a.x_axis.z.abs() + a.y_axis.z.abs();
        if off <= 1e-15 * (a.x_axis.x.abs() + a.y_axis.y.abs() + a.z_axis.z.abs()) || off == 0.0 {
            break;
        }
        for (p, q) in [(0, 1), (0, 2), (1, 2)] {
            let apq = a.col(q)[p];
            if apq == 0.0 {
                continue;
            }
            let theta = (a.col(q)[q] - a.col(p)[p]) / (2.0 * apq);
            let t = theta.signum() / (theta.abs() + (theta * theta + 1.0).sqrt());
            let t = if theta == 0.0 { 1.0 } else { t };
            let c = 1.0 / (t * t + 1.0).sqrt();
            let s = t * c;
            let mut j = DMat3::IDENTITY;
            *j.col_mut(p) = DVec3::ZERO;
            *j.col_mut(q) = DVec3::ZERO;
            j.col_mut(p)[p] = c;
            j.col_mut(p)[q] = -s;
            j.col_mut(q)[p] = s;
            j.col_mut(q)[q] = c;
            a = j.transpose() * a * j;
            v *= j;
        }
    }
    let mut order = [0usize, 1, 2];
    order.sort_by(|&i, &k| a.col(k)[k].total_cmp(&a.col(i)[i]));
    order.map(|i| v.col(i))
}

/// The rigid map that takes `points` to their principal frame: the mean to the origin and the
/// principal directions (largest spread first) to x, y and z. Each direction points the way the
/// points are skewed (the third moment along it is not negative), z completes a right-handed
/// frame; so a rotated and moved copy of the points has the same image, up to rounding (and up
/// to the choice the points leave open: equal spreads, or no skew along a direction of symmetry).
pub fn principal_frame(points: &[DVec3]) -> DAffine3 {
    let n = points.len().max(1) as f64;
    let mean = points.iter().copied().sum::<DVec3>() / n;
    let [a, b, _] = principal_axes(points);
    let skewed = |d: DVec3| {
        let third: f64 = points.iter().map(|&p| d.dot(p - mean).powi(3)).sum();
        if third < 0.0 {
            -d
        } else {
            d
        }
    };
    let (x, y) = (skewed(a), skewed(b));
    let rotation = DMat3::from_cols(x, y, x.cross(y)).transpose();
    DAffine3::from_mat3_translation(rotation, -(rotation * mean))
}

/// The diagonal of the box around `points` aligned with their principal directions: a size that is
/// the same after any rotation, translation (and scales with uniform scale).
pub fn oriented_diagonal(points: &[DVec3]) -> f64 {
    oriented_extents(points).length()
}

/// The sides of the box around `points` aligned with their principal directions, along the
/// largest spread first (zero for no points).
pub fn oriented_extents(points: &[DVec3]) -> DVec3 {
    let axes = principal_axes(points);
    let mut lo = DVec3::INFINITY;
    let mut hi = DVec3::NEG_INFINITY;
    for &p in points {
        let q = DVec3::new(axes[0].dot(p), axes[1].dot(p), axes[2].dot(p));
        lo = lo.min(q);
        hi = hi.max(q);
    }
    if lo.is_finite() && hi.is_finite() {
        hi - lo
    } else {
        DVec3::ZERO
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn eigenvectors_of_a_diagonal_matrix_are_the_axes_by_size() {
        let m = DMat3::from_diagonal(DVec3::new(1.0, 3.0, 2.0));
        let [a, b, c] = symmetric_eigenvectors(m);
        assert!(
            a.abs().distance(DVec3::Y) < 1e-9
                && b.abs().distance(DVec3::Z) < 1e-9
                && c.abs().distance(DVec3::X) < 1e-9
        );
    }

    #[test]
    fn eigenvectors_of_a_rotated_spread_follow_the_rotation() {
        let r = glam::DQuat::from_euler(glam::EulerRot::XYZ, 0.3, -0.7, 1.1);
        let pts: Vec<DVec3> = (0..200)
            .map(|i| {
                let t = i as f64 / 199.0 - 0.5;
                r * DVec3::new(10.0 * t, (i % 7) as f64 * 0.1, (i % 3) as f64 * 0.01)
            })
            .collect();
        let [a, _, _] = principal_axes(&pts);
        assert!(a.dot(r * DVec3::X).abs() > 0.999);
    }

    #[test]
    fn a_turned_and_moved_copy_has_the_same_principal_image() {
        // A skewed spread (a cone of points) so every direction has a sign.
        let pts: Vec<DVec3> = (0..500)
            .map(|i| {
                let t = (i as f64 / 499.0).powi(2);
                let a = i as f64 * 2.399;
                DVec3::new(5.0 * t, t * a.cos() * 1.5, t * a.sin() * 0.7 + 0.1 * t * t)
            })
            .collect();
        let r = glam::DQuat::from_euler(glam::EulerRot::XYZ, 2.3, -0.7, 1.9);
        let moved: Vec<DVec3> = pts
            .iter()
            .map(|&p| r * p + DVec3::new(4.0, -9.0, 2.0))
            .collect();
        let (f, g) = (principal_frame(&pts), principal_frame(&moved));
        for (p, q) in pts.iter().zip(&moved) {
            assert!(f.transform_point3(*p).distance(g.transform_point3(*q)) < 1e-9);
        }
        assert!(f.matrix3.determinant() > 0.0);
    }

    #[test]
    fn the_oriented_diagonal_ignores_rotation() {
        let pts: Vec<DVec3> = (0..100)
            .map(|i| DVec3::new((i % 10) as f64 * 3.0, (i / 10) as f64, (i % 3) as f64 * 0.5))
            .collect();
        let r = glam::DQuat::from_euler(glam::EulerRot::XYZ, 0.5, 1.0, -0.3);
        let moved: Vec<DVec3> = pts.iter().map(|&p| r * p + DVec3::splat(7.0)).collect();
        assert!((oriented_diagonal(&pts) - oriented_diagonal(&moved)).abs() < 1e-9);
    }
}
