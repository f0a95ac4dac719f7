//! Zipping split seams: a character modelled in pieces (a foot on a leg, a head on a neck) often
//! has the pieces' rims at almost the same place but not quite, farther apart than welding merges
//! (game exporters round each piece's vertices on their own). The surface then has holes along
//! every such seam, and a solid can only be made of it by a voxel proxy, which depends on where
//! its lattice falls. Zipping merges boundary vertices that lie much closer to each other than to
//! their neighbours along the boundary, so such seams close and the surface is the solid itself.

use super::topology::{self, UnionFind};
use super::weld::neighbour_cells;
use super::{Mesh, UNUSED};
use crate::error::Result;
use glam::DVec3;
use rustc_hash::FxHashMap;

/// Two boundary vertices are zipped only when closer than this fraction of the bounding-box
/// diagonal (0 A.D.'s feet lie up to 1.0e-4 of it from its legs' rims, BCN's head 2e-6 from its
/// neck, an 18-triangle cap of Frankie's 6.5e-4 from the body)…
pub const ZIP_DIAGONAL: f64 = 2e-3;

/// …and closer than this fraction of the shortest boundary edge at either of them, so a rim is
/// zipped to a rim alike and never across a narrow hole or along its own boundary.
pub const ZIP_EDGE: f64 = 0.25;

/// `mesh` with its split seams zipped, and how many vertices the zip removed (0 returns the mesh as
/// it was, without a copy). Boundary vertices (on an edge of one triangle) are merged, transitively, with every
/// boundary vertex within [`ZIP_DIAGONAL`] of the diagonal and [`ZIP_EDGE`] of the shortest
/// boundary edge at either one, at the mean of their positions; the map back to the original
/// vertices follows. The zip is not made (the mesh comes back as it was) when it would collapse a
/// triangle or add a non-manifold edge: then the seams are not alike on both sides, and the proxy
/// deals with them. A hash grid finds the pairs in expected O(n).
pub fn zip_seams(mesh: Mesh) -> Result<(Mesh, usize)> {
    let edges = mesh.edges();
    let p = mesh.positions();
    // The shortest boundary edge at each boundary vertex (infinite elsewhere).
    let mut shortest = vec![f64::INFINITY; p.len()];
    for e in edges.edges.iter().filter(|e| e.triangles == 1) {
        let l = p[e.a as usize].distance(p[e.b as usize]);
        for v in [e.a, e.b] {
            shortest[v as usize] = shortest[v as usize].min(l);
        }
    }
    let cell = ZIP_DIAGONAL * mesh.bbox().diagonal();
    if cell <= 0.0 {
        return Ok((mesh, 0));
    }
    let key = |q: DVec3| (q / cell).floor().as_i64vec3().to_array();
    let mut grid: FxHashMap<[i64; 3], Vec<u32>> = FxHashMap::default();
    let boundary = (0..p.len() as u32).filter(|&v| shortest[v as usize].is_finite());
    for v in boundary.clone() {
        grid.entry(key(p[v as usize])).or_default().push(v);
    }
    let mut groups = UnionFind::new(p.len());
    let mut zipped = 0;
    for v in boundary {
        let pv = p[v as usize];
        for c in neighbour_cells(key(pv)) {
            for &w in grid.get(&c).into_iter().flatten() {
                let reach = cell.min(ZIP_EDGE * shortest[v as usize].min(shortest[w as usize]));
                if w > v && pv.distance(p[w as usize]) < reach && groups.find(v) != groups.find(w) {
                    groups.union(v, w);
                    zipped += 1;
                }
            }
        }
    }
    if zipped == 0 {
        return Ok((mesh, 0));
    }
    let root: Vec<u32> = (0..p.len() as u32).map(|v| groups.find(v)).collect();
    let triangles: Vec<[u32; 3]> = mesh
        .triangles()
        .iter()
        .map(|t| t.map(|v| root[v as usize]))
        .collect();
    if triangles
        .iter()
        .any(|t| t[0] == t[1] || t[1] == t[2] || t[0] == t[2])
    {
        return Ok((mesh, 0));
    }
    let non_manifold = |e: &topology::Edges| e.edges.iter().filter(|e| e.triangles > 2).count();
    if non_manifold(&topology::edges(&triangles)) > non_manifold(&edges) {
        return Ok((mesh, 0));
    }
    // Each group at its mean position (the root's slot; other slots stay unused and are dropped).
    let mut sum = vec![DVec3::ZERO; p.len()];
    let mut count = vec![0u32; p.len()];
    for (v, &r) in root.iter().enumerate() {
        sum[r as usize] += p[v];
        count[r as usize] += 1;
    }
    let positions = (0..p.len())
        .map(|v| {
            if count[v] > 0 {
                sum[v] / count[v] as f64
            } else {
                p[v]
            }
        })
        .collect();
    let to_vertex = mesh
        .original_to_welded()
        .iter()
        .map(|&v| {
            if v == UNUSED {
                UNUSED
            } else {
                root[v as usize]
            }
        })
        .collect();
    Ok((Mesh::build(positions, triangles, to_vertex)?, zipped))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Two unit squares side by side in the plane z = 0, each of two triangles, the second's left
    /// side `gap` to the right of the first's right side.
    fn two_squares(gap: f64) -> Mesh {
        let positions = vec![
            DVec3::new(0.0, 0.0, 0.0),
            DVec3::new(1.0, 0.0, 0.0),
            DVec3::new(1.0, 1.0, 0.0),
            DVec3::new(0.0, 1.0, 0.0),
            DVec3::new(1.0 + gap, 0.0, 0.0),
            DVec3::new(2.0, 0.0, 0.0),
            DVec3::new(2.0, 1.0, 0.0),
            DVec3::new(1.0 + gap, 1.0, 0.0),
        ];
        let triangles = vec![[0, 1, 2], [0, 2, 3], [4, 5, 6], [4, 6, 7]];
        Mesh::new(positions, triangles).unwrap()
    }

    #[test]
    fn a_split_seam_is_zipped_and_the_map_follows() {
        let (zipped, removed) = zip_seams(two_squares(1e-4)).unwrap();
        assert_eq!(removed, 2);
        assert_eq!(zipped.positions().len(), 6);
        let edges = zipped.edges();
        let inner = edges.edges.iter().filter(|e| e.triangles == 2).count();
        assert_eq!(inner, 3, "the two diagonals and the zipped seam");
        let map = zipped.original_to_welded();
        assert_eq!(map[1], map[4]);
        assert_eq!(map[2], map[7]);
        let seam = zipped.positions()[map[1] as usize];
        assert!((seam.x - (1.0 + 0.5e-4)).abs() < 1e-12, "at the mean");
    }

    #[test]
    fn rims_apart_or_across_a_narrow_hole_stay_open() {
        assert_eq!(
            zip_seams(two_squares(0.0)).unwrap().1,
            2,
            "coincident rims zip"
        );
        // 0.3 apart: beyond 2e-3 of the diagonal (2.2).
        assert_eq!(zip_seams(two_squares(0.3)).unwrap().1, 0);
        // A sliver 0.004 wide whose short sides are 0.004 long: its long sides are within the
        // diagonal's bound of each other but not within a quarter of an edge.
        let sliver = Mesh::new(
            vec![
                DVec3::ZERO,
                DVec3::new(0.004, 0.0, 0.0),
                DVec3::new(0.004, 1.0, 0.0),
                DVec3::new(0.0, 1.0, 0.0),
                DVec3::new(0.0, 2.0, 0.0),
            ],
            vec![[0, 1, 2], [0, 2, 3], [3, 2, 4]],
        )
        .unwrap();
        assert_eq!(zip_seams(sliver).unwrap().1, 0);
    }

    #[test]
    fn a_zip_that_would_make_a_non_manifold_edge_is_not_made() {
        // Three separate triangles whose bottom sides lie 1e-5 apart: zipped, one edge would
        // have three triangles.
        let mut positions = Vec::new();
        let mut triangles = Vec::new();
        for k in 0..3 {
            let (z, n) = (k as f64 * 1e-5, positions.len() as u32);
            positions.extend([
                DVec3::new(0.0, 0.0, z),
                DVec3::new(1.0, 0.0, z),
                DVec3::new(0.5, 1.0, k as f64),
            ]);
            triangles.push([n, n + 1, n + 2]);
        }
        let m = Mesh::new(positions, triangles).unwrap();
        let (same, removed) = zip_seams(m.clone()).unwrap();
        assert_eq!(removed, 0);
        assert_eq!(same.positions().len(), m.positions().len());
    }
}
