//! The voxel lattice of a proxy: nodes spaced `h` apart, indexed x fastest like
//! [`crate::mesh::isosurface::Grid`].

use glam::DVec3;
use rayon::prelude::*;

/// Nodes `origin + h * (i, j, k)` for `0 <= (i, j, k) < dims`.
#[derive(Clone, Copy, Debug)]
pub(super) struct Lattice {
    pub origin: DVec3,
    pub h: f64,
    pub dims: [usize; 3],
}

impl Lattice {
    /// The number of nodes.
    pub fn len(&self) -> usize {
        self.dims.iter().product()
    }

    /// The index of node `c`.
    pub fn index(&self, c: [usize; 3]) -> usize {
        c[0] + self.dims[0] * (c[1] + self.dims[1] * c[2])
    }

    /// The lattice coordinates of node `i`.
    pub fn coords(&self, i: usize) -> [usize; 3] {
        let [nx, ny, _] = self.dims;
        [i % nx, (i / nx) % ny, i / (nx * ny)]
    }

    /// The position of node `c`.
    pub fn position(&self, c: [usize; 3]) -> DVec3 {
        self.origin + self.h * DVec3::from(c.map(|x| x as f64))
    }

    /// The stride between neighbours along `axis`.
    pub fn stride(&self, axis: usize) -> usize {
        self.dims[..axis].iter().product()
    }

    /// The node indices along `axis` whose coordinate lies in `[lo, hi]`, clamped to the lattice;
    /// `None` if there are none.
    pub fn span(&self, axis: usize, lo: f64, hi: f64) -> Option<(usize, usize)> {
        let inv = 1.0 / self.h;
        let a = ceil((lo - self.origin[axis]) * inv)?.max(0);
        let b = floor((hi - self.origin[axis]) * inv)?.min(self.dims[axis] as i64 - 1);
        (a <= b).then_some((a as usize, b as usize))
    }

    /// The up to 26 nodes around node `i` (sharing a face, an edge or a corner of a voxel).
    pub fn neighbours26(&self, i: usize) -> impl Iterator<Item = usize> + '_ {
        let c = self.coords(i);
        let inner = (0..3).all(|a| c[a] > 0 && c[a] + 1 < self.dims[a]);
        let (sy, sz) = (self.dims[0], self.dims[0] * self.dims[1]);
        (0..27).filter(|&m| m != 13).filter_map(move |m| {
            if inner {
                // (i + dx + dy·sy + dz·sz) with each of dx, dy, dz in -1..=1, without wrapping.
                return Some(i + m % 3 + (m / 3) % 3 * sy + m / 9 * sz - 1 - sy - sz);
            }
            let mut n = [0; 3];
            for (a, d) in [m % 3, (m / 3) % 3, m / 9].into_iter().enumerate() {
                n[a] = (c[a] + d).checked_sub(1).filter(|&x| x < self.dims[a])?;
            }
            Some(self.index(n))
        })
    }

    /// The up to six neighbours of node `i` along axis edges not marked in `blocked` (bit `a` of a
    /// node: its edge to the +`a` neighbour).
    pub fn edge_neighbours<'a>(
        &'a self,
        i: usize,
        blocked: &'a [u8],
    ) -> impl Iterator<Item = usize> + 'a {
        let c = self.coords(i);
        (0..3).flat_map(move |a| {
            let s = self.stride(a);
            let up = (c[a] + 1 < self.dims[a] && blocked[i] & (1 << a) == 0).then(|| i + s);
            let down = (c[a] > 0 && blocked[i - s] & (1 << a) == 0).then(|| i - s);
            [up, down].into_iter().flatten()
        })
    }

    /// The nodes within one step (of the 26 directions) of a node of `set`: three passes of a
    /// three-wide maximum along the axes, linear in the number of nodes (along y and z on whole
    /// rows at once).
    pub fn dilate(&self, set: &[bool]) -> Vec<bool> {
        let [nx, ny, _] = self.dims;
        let mut along_x = set.to_vec();
        along_x
            .par_chunks_mut(nx)
            .zip(set.par_chunks(nx))
            .for_each(|(out, row)| {
                for i in 0..nx {
                    out[i] = row[i.saturating_sub(1)..(i + 2).min(nx)].contains(&true);
                }
            });
        let mut along_y = along_x.clone();
        along_y
            .par_chunks_mut(nx * ny)
            .zip(along_x.par_chunks(nx * ny))
            .for_each(|(out, plane)| or_neighbour_rows(out, plane, 0, nx));
        let mut along_z = along_y.clone();
        along_z
            .par_chunks_mut(nx * ny)
            .enumerate()
            .for_each(|(k, out)| or_neighbour_rows(out, &along_y, k, nx * ny));
        along_z
    }

    /// The lattice coordinates of the node nearest to `p`, clamped to the lattice.
    pub fn nearest_node(&self, p: DVec3) -> [usize; 3] {
        let q = (p - self.origin) / self.h;
        std::array::from_fn(|a| {
            let x = q[a].round();
            if x.is_finite() {
                x.clamp(0.0, (self.dims[a] - 1) as f64) as usize
            } else {
                0
            }
        })
    }
}

/// Ors into each row of `out` (rows `width` long, row `first` of `src` on, where it starts as a
/// copy of them) the rows of `src` just before and after it.
fn or_neighbour_rows(out: &mut [bool], src: &[bool], first: usize, width: usize) {
    let rows = src.len() / width;
    for (r, o) in out.chunks_mut(width).enumerate() {
        let r = first + r;
        for n in [r.checked_sub(1), Some(r + 1).filter(|&n| n < rows)]
            .into_iter()
            .flatten()
        {
            for (v, &x) in o.iter_mut().zip(&src[n * width..(n + 1) * width]) {
                *v |= x;
            }
        }
    }
}

/// `x.floor()` as an integer without a library call, `None` for values out of ±2^52 or NaN.
fn floor(x: f64) -> Option<i64> {
    if x.is_nan() || x.abs() >= 4.5e15 {
        return None;
    }
    let i = x as i64;
    Some(if (i as f64) > x { i - 1 } else { i })
}

/// `x.ceil()` as an integer without a library call, `None` for values out of ±2^52 or NaN.
fn ceil(x: f64) -> Option<i64> {
    floor(-x).map(|i| -i)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn indices_coords_and_spans_agree() {
        let l = Lattice {
            origin: DVec3::new(-1.0, 0.0, 2.0),
            h: 0.5,
            dims: [4, 5, 6],
        };
        assert_eq!(l.len(), 120);
        for i in [0, 7, 33, 119] {
            assert_eq!(l.index(l.coords(i)), i);
        }
        assert_eq!(l.stride(2), 20);
        assert_eq!(l.span(0, -0.8, 0.1), Some((1, 2)));
        assert_eq!(l.span(0, -5.0, 9.0), Some((0, 3)));
        assert_eq!(l.span(0, 5.0, 9.0), None);
        assert_eq!(l.span(0, -0.9, -0.6), None);
        assert_eq!(l.span(0, f64::NAN, 1.0), None);
        for x in [-2.5, -2.0, -0.1, 0.0, 0.3, 7.0, 7.9] {
            assert_eq!(floor(x), Some(x.floor() as i64));
            assert_eq!(ceil(x), Some(x.ceil() as i64));
        }
        assert_eq!(l.nearest_node(DVec3::new(9.0, 0.8, -3.0)), [3, 2, 0]);
        assert_eq!(l.neighbours26(l.index([1, 1, 1])).count(), 26);
        let mut one = vec![false; l.len()];
        one[l.index([2, 2, 2])] = true;
        let grown = l.dilate(&one);
        let expect: Vec<bool> = (0..l.len())
            .map(|i| l.neighbours26(l.index([2, 2, 2])).any(|n| n == i) || one[i])
            .collect();
        assert_eq!(grown, expect);
        assert_eq!(l.neighbours26(0).count(), 7);
        assert!(l.neighbours26(l.index([3, 4, 5])).all(|n| n < l.len()));
    }
}
