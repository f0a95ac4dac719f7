//! Perturbed copies of a mesh, as the paper's robustness tests make them (§5, Table 2): noise along
//! the vertex normals, and any map of the vertices (a rotation and a uniform scale, say). Seeded,
//! so a copy can be made again.

use super::Mesh;
use crate::error::Result;
use glam::DVec3;

/// Area-weighted vertex normals of `m`, of unit length (zero where every triangle around the
/// vertex is degenerate).
pub fn vertex_normals(m: &Mesh) -> Vec<DVec3> {
    let mut n = vec![DVec3::ZERO; m.positions().len()];
    for (t, corners) in m.triangles().iter().enumerate() {
        let [a, b, c] = m.corners(t);
        let f = (b - a).cross(c - a);
        corners.iter().for_each(|&v| n[v as usize] += f);
    }
    n.into_iter().map(DVec3::normalize_or_zero).collect()
}

/// A deterministic generator of numbers in [−1, 1] (a 64-bit linear congruential generator; its
/// state is the seed).
#[derive(Clone, Debug)]
pub struct Lcg(pub u64);

impl Lcg {
    /// The next number, uniform in [−1, 1].
    pub fn next_signed(&mut self) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        ((self.0 >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0
    }
}

/// `m` with every vertex moved along its normal by `amplitude` times a number drawn from `rng`.
pub fn noisy(m: &Mesh, amplitude: f64, rng: &mut Lcg) -> Result<Mesh> {
    let moved = m
        .positions()
        .iter()
        .zip(vertex_normals(m))
        .map(|(&p, n)| p + n * (amplitude * rng.next_signed()))
        .collect();
    Mesh::new(moved, m.triangles().to_vec())
}

/// `m` with every vertex mapped by `f` (in vertex order) and the same triangles.
pub fn mapped(m: &Mesh, f: impl FnMut(DVec3) -> DVec3) -> Result<Mesh> {
    Mesh::new(
        m.positions().iter().copied().map(f).collect(),
        m.triangles().to_vec(),
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::shapes;

    #[test]
    fn noise_moves_each_vertex_along_its_normal_within_the_amplitude() {
        let cube = shapes::cube();
        let normals = vertex_normals(&cube);
        let moved = noisy(&cube, 0.01, &mut Lcg(7)).unwrap();
        for ((&p, &q), &n) in cube.positions().iter().zip(moved.positions()).zip(&normals) {
            let d = q - p;
            assert!(d.length() <= 0.01 + 1e-12);
            assert!(d.cross(n).length() <= 1e-12, "along the normal");
        }
        let again = noisy(&cube, 0.01, &mut Lcg(7)).unwrap();
        assert_eq!(moved.positions(), again.positions(), "seeded");
    }

    #[test]
    fn a_cube_corner_normal_points_out_along_the_diagonal() {
        let cube = shapes::cube();
        for (&p, &n) in cube.positions().iter().zip(&vertex_normals(&cube)) {
            assert!(n.dot(p.normalize()) > 0.5, "{p} has normal {n}");
        }
    }
}
