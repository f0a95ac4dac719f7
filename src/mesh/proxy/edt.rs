//! Exact Euclidean distance transform of a node set, in lattice units, by three separable passes
//! of the lower envelope of parabolas (P. Felzenszwalb and D. Huttenlocher, "Distance transforms
//! of sampled functions", Theory of Computing 8, 2012). Linear in the number of nodes. Where only
//! distances up to a few nodes matter, [`squared_distance_within`] replaces the envelopes along y
//! and z by minima over a short window.

use super::lattice::Lattice;
use rayon::prelude::*;

/// The squared distance (in nodes) from every node to the nearest node where `seed` holds, or
/// infinity if there is none.
pub(super) fn squared_distance(lattice: &Lattice, seed: impl Fn(usize) -> bool + Sync) -> Vec<f32> {
    let [nx, ny, nz] = lattice.dims;
    let mut d = along_x(lattice, seed);
    d.par_chunks_mut(nx * ny)
        .for_each_init(Scratch::default, |s, plane| s.transform_columns(plane, nx));
    // Along z the lines are far apart in memory: each xz slab (one y) is gathered row by row,
    // transformed along its columns, then copied back plane by plane.
    let slabs: Vec<Vec<f32>> = (0..ny)
        .into_par_iter()
        .map_init(Scratch::default, |s, j| {
            let mut slab = Vec::with_capacity(nx * nz);
            for k in 0..nz {
                let row = nx * (j + ny * k);
                slab.extend_from_slice(&d[row..row + nx]);
            }
            s.transform_columns(&mut slab, nx);
            slab
        })
        .collect();
    d.par_chunks_mut(nx * ny)
        .enumerate()
        .for_each(|(k, plane)| {
            for (j, row) in plane.chunks_mut(nx).enumerate() {
                row.copy_from_slice(&slabs[j][nx * k..nx * (k + 1)]);
            }
        });
    d
}

/// The squared distance (in nodes) from every node to the nearest node where `seed` holds, where
/// that is at most `limit`; elsewhere some value greater than `limit` (possibly infinity).
///
/// Only seeds within `⌊√limit⌋` nodes along y and z can be that close, so the passes along y and z
/// are minima over that window: a few operations per node, on whole rows at once.
pub(super) fn squared_distance_within(
    lattice: &Lattice,
    seed: impl Fn(usize) -> bool + Sync,
    limit: f32,
) -> Vec<f32> {
    let [nx, ny, _] = lattice.dims;
    let reach = f64::from(limit).sqrt().floor().max(0.0) as usize;
    let mut d = along_x(lattice, seed);
    d.par_chunks_mut(nx * ny)
        .for_each_init(Vec::new, |copy, plane| {
            copy.clear();
            copy.extend_from_slice(plane);
            window_min(plane, copy, 0, nx, reach);
        });
    let mut out = d.clone();
    out.par_chunks_mut(nx * ny)
        .enumerate()
        .for_each(|(k, plane)| window_min(plane, &d, k, nx * ny, reach));
    out
}

/// Sets each row of `out` (rows `width` long, row `first` of `src` on) to the least, over the
/// rows `first + r + o` of `src` with `|o| ≤ reach`, of that row plus `o²`.
fn window_min(out: &mut [f32], src: &[f32], first: usize, width: usize, reach: usize) {
    let rows = src.len() / width;
    for (r, o) in out.chunks_mut(width).enumerate() {
        let r = first + r;
        o.copy_from_slice(&src[r * width..(r + 1) * width]);
        for step in 1..=reach {
            let add = (step * step) as f32;
            for n in [r.checked_sub(step), Some(r + step).filter(|&n| n < rows)]
                .into_iter()
                .flatten()
            {
                for (v, &x) in o.iter_mut().zip(&src[n * width..(n + 1) * width]) {
                    let y = x + add;
                    if y < *v {
                        *v = y;
                    }
                }
            }
        }
    }
}

/// The first pass: along x every parabola has height 0 at a seed, so the lower envelope is the
/// squared distance to the nearest seed of the row, found by two sweeps.
fn along_x(lattice: &Lattice, seed: impl Fn(usize) -> bool + Sync) -> Vec<f32> {
    let nx = lattice.dims[0];
    let mut d = vec![0.0f32; lattice.len()];
    d.par_chunks_mut(nx)
        .enumerate()
        .for_each(|(row, line)| nearest_seed(line, |i| seed(row * nx + i)));
    d
}

/// Sets `line[q]` to the squared distance from `q` to the nearest `p` where `seed(p)` holds
/// (infinity if there is none).
fn nearest_seed(line: &mut [f32], seed: impl Fn(usize) -> bool) {
    let mut last = None;
    for (q, v) in line.iter_mut().enumerate() {
        if seed(q) {
            last = Some(q);
        }
        *v = last.map_or(f32::INFINITY, |p| squared(q - p));
    }
    let mut next = None;
    for q in (0..line.len()).rev() {
        if line[q] == 0.0 {
            next = Some(q);
        } else if let Some(p) = next {
            line[q] = line[q].min(squared(p - q));
        }
    }
}

/// `d²` as the nearest `f32`.
fn squared(d: usize) -> f32 {
    (exact(d) * exact(d)) as f32
}

/// Buffers for the one-dimensional transform: the line, and the parabolas of its lower envelope.
#[derive(Default)]
struct Scratch {
    line: Vec<f32>,
    envelope: Vec<Parabola>,
}

/// The parabola `(q − apex)² + value` of a lower envelope, lowest from `bound` on.
#[derive(Clone, Copy, Default)]
struct Parabola {
    apex: usize,
    value: f64,
    /// `value + apex²`.
    height: f64,
    bound: f64,
}

impl Scratch {
    /// Transforms each column of `block`, whose rows are `width` long.
    fn transform_columns(&mut self, block: &mut [f32], width: usize) {
        let height = block.len() / width;
        for i in 0..width {
            self.line.clear();
            self.line
                .extend(block[i..].iter().step_by(width).take(height).copied());
            if self.transform_line() {
                for (b, &v) in block[i..].iter_mut().step_by(width).zip(&self.line) {
                    *b = v;
                }
            }
        }
    }

    /// Replaces `line[q]` by `min_p (q − p)² + line[p]` over the finite entries `p`; returns false
    /// (leaving the line as it is) if it has none.
    fn transform_line(&mut self) -> bool {
        let env = &mut self.envelope;
        env.resize(self.line.len(), Parabola::default());
        // The envelope is env[..top].
        let mut top = 0;
        for (q, &fq) in self.line.iter().enumerate() {
            if !fq.is_finite() {
                continue;
            }
            let value = f64::from(fq);
            let at = exact(q);
            let height = value + at * at;
            let mut bound = f64::NEG_INFINITY;
            while top > 0 {
                let last = &env[top - 1];
                bound = (height - last.height) / (2.0 * (at - exact(last.apex)));
                if bound <= last.bound {
                    top -= 1;
                    bound = f64::NEG_INFINITY;
                } else {
                    break;
                }
            }
            env[top] = Parabola {
                apex: q,
                value,
                height,
                bound,
            };
            top += 1;
        }
        if top == 0 {
            return false;
        }
        let mut k = 0;
        for (q, v) in self.line.iter_mut().enumerate() {
            let at = exact(q);
            while k + 1 < top && env[k + 1].bound < at {
                k += 1;
            }
            let dq = at - exact(env[k].apex);
            *v = (dq * dq + env[k].value) as f32;
        }
        true
    }
}

/// `i` as an `f64`, exactly (lines are shorter than 2³²).
fn exact(i: usize) -> f64 {
    f64::from(i as u32)
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::DVec3;
    use proptest::prelude::*;

    fn brute(l: &Lattice, seeds: &[bool]) -> Vec<f32> {
        (0..l.len())
            .map(|i| {
                let a = l.coords(i);
                (0..l.len())
                    .filter(|&j| seeds[j])
                    .map(|j| {
                        let b = l.coords(j);
                        (0..3).map(|k| (a[k].abs_diff(b[k]) as f32).powi(2)).sum()
                    })
                    .fold(f32::INFINITY, f32::min)
            })
            .collect()
    }

    proptest! {
        #[test]
        fn matches_brute_force(
            seeds in proptest::collection::vec(proptest::bool::weighted(0.05), 6 * 5 * 7),
        ) {
            let l = Lattice { origin: DVec3::ZERO, h: 1.0, dims: [6, 5, 7] };
            let fast = squared_distance(&l, |i| seeds[i]);
            prop_assert_eq!(fast, brute(&l, &seeds));
        }

        #[test]
        fn within_a_limit_matches_brute_force(
            seeds in proptest::collection::vec(proptest::bool::weighted(0.02), 9 * 8 * 7),
            limit in 0.0..20.0f32,
        ) {
            let l = Lattice { origin: DVec3::ZERO, h: 1.0, dims: [9, 8, 7] };
            let near = squared_distance_within(&l, |i| seeds[i], limit);
            for (n, b) in near.into_iter().zip(brute(&l, &seeds)) {
                if b <= limit {
                    prop_assert_eq!(n, b);
                } else {
                    prop_assert!(n > limit);
                }
            }
        }
    }
}
