//! The principal axis (paper §3): the line ℓ minimising Σ_x dist(x, ℓ) over a point set — the sum
//! of distances, not of squared distances — and its use on a component's convex hull (§4.1).

use crate::mesh::pca::{symmetric_eigenvectors, weighted_covariance};
use glam::DVec3;

/// A line through `point` along the unit vector `direction`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Line {
    /// A point on the line.
    pub point: DVec3,
    /// Unit direction.
    pub direction: DVec3,
}

impl Line {
    /// Distance from `p` to the line.
    pub fn distance(&self, p: DVec3) -> f64 {
        let d = p - self.point;
        (d - self.direction * d.dot(self.direction)).length()
    }

    /// The parameter t of the point of the line nearest to `p` (point + t·direction).
    pub fn parameter(&self, p: DVec3) -> f64 {
        (p - self.point).dot(self.direction)
    }

    /// The point at parameter `t`.
    pub fn at(&self, t: f64) -> DVec3 {
        self.point + self.direction * t
    }
}

/// The weighted least-squares line (weighted mean and the covariance's main eigenvector).
fn least_squares_line(points: &[DVec3], weights: &[f64]) -> Option<Line> {
    let (mean, cov) = weighted_covariance(points, weights)?;
    let direction = symmetric_eigenvectors(cov)[0];
    (direction.length() > 0.5).then(|| Line {
        point: mean,
        direction: direction.normalize(),
    })
}

/// The principal axis of `points` weighted by `weights`: minimises Σ w·dist(x, ℓ), by iteratively
/// reweighted least squares from the PCA line (each pass reweights by 1/dist, Weiszfeld-style).
/// The direction's sign is made canonical (see `canonical`) so results do not depend on the sign an
/// eigen-solver returns.
pub fn principal_axis(points: &[DVec3], weights: &[f64]) -> Option<Line> {
    let mut line = least_squares_line(points, weights)?;
    let distances = |l: &Line, out: &mut Vec<f64>| {
        out.clear();
        out.extend(points.iter().map(|&p| l.distance(p)));
    };
    let cost = |d: &[f64]| d.iter().zip(weights).map(|(&d, &w)| w * d).sum::<f64>();
    let (mut at, mut next_at) = (Vec::with_capacity(points.len()), Vec::new());
    distances(&line, &mut at);
    let scale = at
        .iter()
        .copied()
        .fold(0.0, f64::max)
        .max(f64::MIN_POSITIVE);
    let floor = 1e-6 * scale;
    let mut best = cost(&at);
    let mut w = Vec::with_capacity(points.len());
    for _ in 0..30 {
        w.clear();
        w.extend(at.iter().zip(weights).map(|(&d, &w)| w / d.max(floor)));
        let Some(next) = least_squares_line(points, &w) else {
            break;
        };
        distances(&next, &mut next_at);
        let c = cost(&next_at);
        if c >= best * (1.0 - 1e-9) {
            break;
        }
        (line, best) = (next, c);
        std::mem::swap(&mut at, &mut next_at);
    }
    Some(canonical(line, points, weights))
}

/// Flips the direction so that the points' third moment along it is positive (the longer tail
/// ahead), a sign that turns with the points rather than with the world's axes.
fn canonical(mut l: Line, points: &[DVec3], weights: &[f64]) -> Line {
    let skew: f64 = points
        .iter()
        .zip(weights)
        .map(|(&p, &w)| w * l.parameter(p).powi(3))
        .sum();
    if skew < 0.0 {
        l.direction = -l.direction;
    }
    l
}

/// The part of `line` inside the convex polytope {x : n·x ≤ d for every (n, d)}: the parameter
/// interval [t0, t1], or `None` if the line misses it.
pub fn clip(line: &Line, planes: &[(DVec3, f64)]) -> Option<(f64, f64)> {
    let (mut t0, mut t1) = (f64::NEG_INFINITY, f64::INFINITY);
    for &(n, d) in planes {
        let along = n.dot(line.direction);
        let room = d - n.dot(line.point);
        if along.abs() < 1e-15 {
            if room < 0.0 {
                return None;
            }
        } else if along > 0.0 {
            t1 = t1.min(room / along);
        } else {
            t0 = t0.max(room / along);
        }
    }
    (t0.is_finite() && t1.is_finite() && t0 <= t1).then_some((t0, t1))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn l1_axis_ignores_an_outlier_that_tilts_the_least_squares_line() {
        let mut pts: Vec<DVec3> = (0..50).map(|i| DVec3::new(i as f64, 0.0, 0.0)).collect();
        pts.push(DVec3::new(25.0, 40.0, 0.0));
        let w = vec![1.0; pts.len()];
        let ls = least_squares_line(&pts, &w).unwrap();
        let l1 = principal_axis(&pts, &w).unwrap();
        assert!(l1.direction.dot(DVec3::X) > ls.direction.dot(DVec3::X).abs());
        assert!(l1.direction.dot(DVec3::X) > 0.999);
    }

    #[test]
    fn clipping_to_a_cube() {
        let planes: Vec<(DVec3, f64)> = [
            DVec3::X,
            -DVec3::X,
            DVec3::Y,
            -DVec3::Y,
            DVec3::Z,
            -DVec3::Z,
        ]
        .map(|n| (n, 1.0))
        .to_vec();
        let line = Line {
            point: DVec3::ZERO,
            direction: DVec3::X,
        };
        assert_eq!(clip(&line, &planes), Some((-1.0, 1.0)));
        let miss = Line {
            point: DVec3::new(0.0, 2.0, 0.0),
            direction: DVec3::X,
        };
        assert_eq!(clip(&miss, &planes), None);
    }
}
