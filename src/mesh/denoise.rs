//! Feature-preserving denoising of a closed surface by bilateral normal filtering (Zheng, Fu, Au
//! and Tai, "Bilateral normal filtering for mesh denoising", IEEE TVCG 17(10), 2011).
//!
//! SSS judges a component by its convexity vol(C)/vol(H_C) (paper §4.2, Eq. 4). Noise on the
//! surface pushes the hull out by the noise's height everywhere, so a thin limb with a rough skin
//! measures far less convex than the same limb smooth, and cutting it cannot help: every piece
//! keeps the rough skin. The paper's robustness test (§5, Table 2) moves vertices along their
//! normals; this filter takes that noise out before the decomposition while it keeps sharp edges
//! (a polycube stays a polycube): face normals are averaged with their neighbours' weighted by
//! how close the faces are and how alike their normals are, then the vertices are moved to fit the
//! filtered normals. Only positions change; the triangles stay as they are.

use super::topology::VertexTriangles;
use super::Mesh;
use crate::error::Result;
use glam::DVec3;
use rayon::prelude::*;

/// Parameters of the filter.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DenoiseOptions {
    /// Rounds of normal filtering (Zheng et al. Eq. 6); 0 turns the filter off.
    pub normal_rounds: usize,
    /// Rounds of the vertex update that fits the positions to the filtered normals (Eq. 11).
    pub vertex_rounds: usize,
    /// σ_r, the range width: how unlike two unit normals may be (their distance) and still be
    /// averaged. Edges sharper than about 2·asin(σ_r) keep their normals.
    pub sigma_normal: f64,
}

impl Default for DenoiseOptions {
    fn default() -> Self {
        DenoiseOptions {
            normal_rounds: 6,
            vertex_rounds: 12,
            sigma_normal: 0.35,
        }
    }
}

/// The positions of `mesh` after bilateral normal filtering with `opts`. The spatial width σ_s is
/// the mean edge length (Zheng et al. take the mean distance between neighbouring faces'
/// centroids, which is proportional to it), so the result moves with
/// the mesh under rotations, translations and uniform scaling.
pub fn denoise(mesh: &Mesh, opts: &DenoiseOptions) -> Result<Vec<DVec3>> {
    let triangles = mesh.triangles();
    let mut positions = mesh.positions().to_vec();
    if opts.normal_rounds == 0 || triangles.is_empty() {
        return Ok(positions);
    }
    let around = mesh.vertex_triangles();
    let neighbours = face_neighbourhoods(triangles, &around);
    let faces = Faces::of(&positions, triangles);
    let sigma_s = mean_edge_length(mesh);
    if sigma_s.is_nan() || sigma_s <= 0.0 {
        return Ok(positions);
    }
    let spatial = -0.5 / (sigma_s * sigma_s);
    let range = -0.5 / (opts.sigma_normal * opts.sigma_normal);
    let mut normals = faces.normals.clone();
    for _ in 0..opts.normal_rounds {
        normals = (0..triangles.len())
            .into_par_iter()
            .map(|f| {
                let n = normals[f];
                if n == DVec3::ZERO {
                    return n;
                }
                neighbours[f]
                    .iter()
                    .map(|&g| {
                        let g = g as usize;
                        let ws = (faces.centroids[f].distance_squared(faces.centroids[g])
                            * spatial)
                            .exp();
                        let wr = (n.distance_squared(normals[g]) * range).exp();
                        let wr = if wr < NEGLIGIBLE { 0.0 } else { wr };
                        normals[g] * (faces.areas[g] * ws * wr)
                    })
                    .sum::<DVec3>()
                    .normalize_or_zero()
            })
            .collect();
    }
    // A face whose normal the filter kept (a flat face, or one by a sharp edge) keeps it exactly,
    // and a vertex all of whose faces did stays where it is: a polycube comes out bit for bit.
    for (n, &original) in normals.iter_mut().zip(&faces.normals) {
        if n.distance_squared(original) < KEPT * KEPT {
            *n = original;
        }
    }
    let fixed: Vec<bool> = (0..positions.len())
        .map(|v| {
            around
                .of(v as u32)
                .iter()
                .all(|&f| normals[f as usize] == faces.normals[f as usize])
        })
        .collect();
    for _ in 0..opts.vertex_rounds {
        let centroids: Vec<DVec3> = triangles
            .par_iter()
            .map(|t| t.iter().map(|&v| positions[v as usize]).sum::<DVec3>() / 3.0)
            .collect();
        positions = (0..positions.len())
            .into_par_iter()
            .map(|v| {
                let x = positions[v];
                if fixed[v] {
                    return x;
                }
                let fs = around.of(v as u32);
                let moved: DVec3 = fs
                    .iter()
                    .map(|&f| {
                        let n = normals[f as usize];
                        n * n.dot(centroids[f as usize] - x)
                    })
                    .sum();
                x + moved / fs.len().max(1) as f64
            })
            .collect();
    }
    Ok(positions)
}

/// A range weight below this is taken as zero: the faces are across a feature.
const NEGLIGIBLE: f64 = 1e-3;

/// A filtered normal this close to the face's own is the face's own.
const KEPT: f64 = 1e-9;

/// Unit normals, centroids and areas of the triangles.
struct Faces {
    normals: Vec<DVec3>,
    centroids: Vec<DVec3>,
    areas: Vec<f64>,
}

impl Faces {
    fn of(positions: &[DVec3], triangles: &[[u32; 3]]) -> Faces {
        let (mut normals, mut centroids, mut areas) = (
            Vec::with_capacity(triangles.len()),
            Vec::with_capacity(triangles.len()),
            Vec::with_capacity(triangles.len()),
        );
        for t in triangles {
            let [a, b, c] = t.map(|v| positions[v as usize]);
            let n = (b - a).cross(c - a);
            normals.push(n.normalize_or_zero());
            areas.push(0.5 * n.length());
            centroids.push((a + b + c) / 3.0);
        }
        Faces {
            normals,
            centroids,
            areas,
        }
    }
}

/// For each face, the faces sharing a vertex with it (itself included), each once.
fn face_neighbourhoods(triangles: &[[u32; 3]], around: &VertexTriangles) -> Vec<Vec<u32>> {
    triangles
        .par_iter()
        .map(|t| {
            let mut n: Vec<u32> = t
                .iter()
                .flat_map(|&v| around.of(v).iter().copied())
                .collect();
            n.sort_unstable();
            n.dedup();
            n
        })
        .collect()
}

/// The mean edge length of `mesh`.
fn mean_edge_length(mesh: &Mesh) -> f64 {
    let edges = mesh.edges().edges;
    let p = mesh.positions();
    let sum: f64 = edges
        .iter()
        .map(|e| p[e.a as usize].distance(p[e.b as usize]))
        .sum();
    sum / edges.len().max(1) as f64
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mesh::perturb::{mapped, noisy, Lcg};
    use crate::shapes;
    use glam::DQuat;

    fn max_move(a: &[DVec3], b: &[DVec3]) -> f64 {
        a.iter()
            .zip(b)
            .map(|(p, q)| p.distance(*q))
            .fold(0.0, f64::max)
    }

    #[test]
    fn a_polycube_keeps_its_edges() {
        for m in [shapes::cube(), shapes::l_shape(), shapes::plus_cross()] {
            let out = denoise(&m, &DenoiseOptions::default()).unwrap();
            assert_eq!(out, m.positions());
        }
    }

    #[test]
    fn noise_along_the_normals_is_mostly_taken_out() {
        let sphere = shapes::icosphere(1.0, 4).unwrap();
        let rough = noisy(&sphere, 0.02, &mut Lcg(3)).unwrap();
        let out = denoise(&rough, &DenoiseOptions::default()).unwrap();
        let off = |p: &[DVec3]| p.iter().map(|q| (q.length() - 1.0).abs()).sum::<f64>();
        assert!(off(&out) < 0.3 * off(rough.positions()));
    }

    #[test]
    fn it_moves_with_the_mesh() {
        let rough = noisy(&shapes::stick_figure(), 0.01, &mut Lcg(5)).unwrap();
        let q = DQuat::from_euler(glam::EulerRot::XYZ, 0.3, -1.1, 0.7);
        let t = DVec3::new(3.0, -2.0, 5.0);
        let moved = mapped(&rough, |p| q * (p * 2.5) + t).unwrap();
        let a = denoise(&rough, &DenoiseOptions::default()).unwrap();
        let b = denoise(&moved, &DenoiseOptions::default()).unwrap();
        let back: Vec<DVec3> = b.iter().map(|&p| q.inverse() * (p - t) / 2.5).collect();
        assert!(max_move(&a, &back) < 1e-9);
    }

    #[test]
    fn zero_rounds_leave_the_mesh_as_it_is() {
        let m = shapes::stick_figure();
        let off = DenoiseOptions {
            normal_rounds: 0,
            ..Default::default()
        };
        assert_eq!(denoise(&m, &off).unwrap(), m.positions());
    }
}
