//! The stump: the flat cap where an asset was cut off a larger body (a hand's wrist, a bust's neck).
//!
//! Not in the paper, which has no root. An animator roots such an asset where it was cut (the
//! wrist of a hand, as WebXR's hand joints do), not at its centre of mass; the modeller's cut is the
//! one large flat face of an otherwise rounded surface. A whole character has none: its only flat
//! faces (soles, a box's sides) come in pairs of equal size, or are small.

use super::topology::UnionFind;
use super::Mesh;
use glam::DVec3;
use rayon::prelude::*;

/// Two triangles across an edge lie in one smooth region when their normals differ by less than
/// this many degrees; a sharper edge is a crease.
pub const CREASE_DEGREES: f64 = 40.0;

/// A region is flat when its area vector is at least this fraction of its area (|Σ aₜ nₜ| / Σ aₜ:
/// 1 for a plane; 0.97 is a ridge of two halves tilted 14° each way, or a spherical cap 20° round
/// at its rim).
pub const FLATNESS: f64 = 0.97;

/// A stump covers at least this fraction of the surface's area.
pub const STUMP_SHARE: f64 = 0.02;

/// A stump is at least this many times larger than any other flat region.
pub const STUMP_DOMINANCE: f64 = 4.0;

/// A flat region of the surface: edge-connected triangles bounded by creases, nearly in one plane.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FlatRegion {
    /// Its area.
    pub area: f64,
    /// Its area-weighted centroid.
    pub centroid: DVec3,
    /// Its mean normal (unit, outward for an outward-oriented surface).
    pub normal: DVec3,
}

/// The flat regions of `mesh`, largest first. Triangles are joined across manifold edges (two
/// triangles) whose dihedral is under [`CREASE_DEGREES`]; a region is kept when it is
/// [`FLATNESS`] flat and has no boundary or non-manifold edge inside or around it (a single-sided
/// card or ground plane is not a cap). Linear in the triangles but for the edge sort.
pub fn flat_regions(mesh: &Mesh) -> Vec<FlatRegion> {
    regions_and_area(mesh).0
}

/// [`flat_regions`] and the whole surface's area.
fn regions_and_area(mesh: &Mesh) -> (Vec<FlatRegion>, f64) {
    let n = mesh.triangles().len();
    let edges = mesh.edges();
    // each triangle's area vector (area times unit normal) and area
    let vectors: Vec<DVec3> = (0..n)
        .into_par_iter()
        .map(|t| {
            let [a, b, c] = mesh.corners(t);
            (b - a).cross(c - a) * 0.5
        })
        .collect();
    let areas: Vec<f64> = vectors.par_iter().map(|v| v.length()).collect();
    let cos_crease = CREASE_DEGREES.to_radians().cos();
    let mut uf = UnionFind::new(n);
    let mut open = vec![false; n];
    for (t, sides) in edges.triangle_edges.iter().enumerate() {
        for &e in sides {
            let edge = &edges.edges[e as usize];
            let u = edge.first_triangle as usize;
            if edge.triangles != 2 {
                open[t] = true;
            } else if u != t && vectors[t].dot(vectors[u]) >= cos_crease * areas[t] * areas[u] {
                uf.union(t as u32, u as u32);
            }
        }
    }
    // regions numbered in order of their first triangle; per region: area, area vector, moment
    // (area-weighted centroid times area), and whether an open edge touches it
    let mut region = vec![u32::MAX; n];
    let mut sums: Vec<(f64, DVec3, DVec3, bool)> = Vec::new();
    for t in 0..n {
        let root = uf.find(t as u32) as usize;
        if region[root] == u32::MAX {
            region[root] = sums.len() as u32;
            sums.push((0.0, DVec3::ZERO, DVec3::ZERO, false));
        }
        let [a, b, c] = mesh.corners(t);
        let s = &mut sums[region[root] as usize];
        s.0 += areas[t];
        s.1 += vectors[t];
        s.2 += (a + b + c) / 3.0 * areas[t];
        s.3 |= open[t];
    }
    let mut regions: Vec<FlatRegion> = sums
        .into_iter()
        .filter(|&(area, vector, _, open)| {
            !open && area > 0.0 && vector.length() >= FLATNESS * area
        })
        .map(|(area, vector, moment, _)| FlatRegion {
            area,
            centroid: moment / area,
            normal: vector.normalize(),
        })
        .collect();
    regions.sort_by(|a, b| {
        let (p, q) = (a.centroid, b.centroid);
        (b.area.total_cmp(&a.area))
            .then(p.x.total_cmp(&q.x))
            .then(p.y.total_cmp(&q.y))
            .then(p.z.total_cmp(&q.z))
    });
    (regions, areas.iter().sum())
}

/// The stump of `mesh`: its largest flat region when that covers at least [`STUMP_SHARE`] of the
/// surface and is [`STUMP_DOMINANCE`] times larger than the next flat region; `None` otherwise.
pub fn stump(mesh: &Mesh) -> Option<FlatRegion> {
    let (regions, total) = regions_and_area(mesh);
    let largest = *regions.first()?;
    let next = regions.get(1).map_or(0.0, |r| r.area);
    (largest.area >= STUMP_SHARE * total && largest.area >= STUMP_DOMINANCE * next)
        .then_some(largest)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mesh::perturb::mapped;
    use crate::shapes::{cuboid, icosphere};
    use glam::{DAffine3, DQuat};
    use proptest::prelude::*;

    /// The solid of revolution about +Y of `profile` ((radius, height) from bottom to top, a zero
    /// radius closing that end in one vertex), with 24 vertices to a ring, outward.
    fn revolved(profile: &[(f64, f64)]) -> Mesh {
        let n = 24u32;
        let mut positions = Vec::new();
        let mut rings: Vec<Vec<u32>> = Vec::new();
        for &(r, y) in profile {
            let first = positions.len() as u32;
            if r == 0.0 {
                positions.push(DVec3::new(0.0, y, 0.0));
                rings.push(vec![first; n as usize]);
            } else {
                for i in 0..n {
                    let a = std::f64::consts::TAU * f64::from(i) / f64::from(n);
                    positions.push(DVec3::new(r * a.cos(), y, r * a.sin()));
                }
                rings.push((first..first + n).collect());
            }
        }
        let mut triangles = Vec::new();
        for w in rings.windows(2) {
            for i in 0..n as usize {
                let j = (i + 1) % n as usize;
                let (a0, a1, b0, b1) = (w[0][i], w[0][j], w[1][i], w[1][j]);
                if a0 != a1 {
                    triangles.push([a0, b0, a1]);
                }
                if b0 != b1 {
                    triangles.push([a1, b0, b1]);
                }
            }
        }
        Mesh::new(positions, triangles).unwrap()
    }

    /// A finger: a cylinder of radius 1 and height 2 cut flat at the bottom, domed on top; or, given
    /// `top`, ending in a flat disc of that radius on a cone (55° from the axis) in place of the dome.
    fn finger(top: Option<f64>) -> Mesh {
        let mut profile = vec![(0.0, 0.0), (1.0, 0.0), (1.0, 1.0), (1.0, 2.0)];
        match top {
            None => profile.extend([(0.92, 2.38), (0.71, 2.71), (0.38, 2.92), (0.0, 3.0)]),
            Some(r) => {
                let h = 2.0 + 0.8 * (1.0 - r) / 0.55;
                if r < 1.0 {
                    profile.push((r, h));
                }
                profile.push((0.0, h));
            }
        }
        revolved(&profile)
    }

    #[test]
    fn a_box_has_six_flat_regions_and_no_stump() {
        let (positions, triangles) = cuboid(DVec3::ZERO, DVec3::new(2.0, 1.0, 1.0));
        let m = Mesh::new(positions, triangles).unwrap();
        let regions = flat_regions(&m);
        assert_eq!(regions.len(), 6);
        // the largest two are the 2 x 1 faces, equal: no face stands out
        assert!((regions[0].area - 2.0).abs() < 1e-12 && (regions[1].area - 2.0).abs() < 1e-12);
        assert!(stump(&m).is_none());
    }

    #[test]
    fn a_finger_cut_flat_has_its_stump_at_the_cut() {
        assert!(flat_regions(&icosphere(1.0, 3).unwrap()).is_empty());
        let s = stump(&finger(None)).expect("the cut is a stump");
        // the disc of the cut, about the origin, facing down (a 24-gon of radius 1)
        let disc = 12.0 * (std::f64::consts::TAU / 24.0).sin();
        assert!(s.centroid.length() < 1e-9, "{s:?}");
        assert!(s.normal.dot(DVec3::NEG_Y) > 1.0 - 1e-9, "{s:?}");
        assert!((s.area - disc).abs() < 1e-9, "{s:?}");
    }

    #[test]
    fn two_equal_cuts_make_no_stump_and_a_smaller_second_cut_does() {
        // flat at both ends: two equal discs, neither is where the body was cut off
        assert!(stump(&finger(Some(1.0))).is_none());
        // a second cut of under a quarter of the first's area leaves the first the stump
        let s = stump(&finger(Some(0.45))).expect("the larger cut stands out");
        assert!(s.normal.dot(DVec3::NEG_Y) > 0.999, "{s:?}");
    }

    #[test]
    fn a_single_sided_card_is_not_a_cap() {
        let positions = vec![
            DVec3::new(0.0, 0.0, 0.0),
            DVec3::new(1.0, 0.0, 0.0),
            DVec3::new(1.0, 0.0, 1.0),
            DVec3::new(0.0, 0.0, 1.0),
        ];
        let m = Mesh::new(positions, vec![[0, 2, 1], [0, 3, 2]]).unwrap();
        assert!(flat_regions(&m).is_empty());
        assert!(stump(&m).is_none());
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(32))]
        /// The stump of a turned, scaled and moved finger (scales from a thousandth to a
        /// thousand) is the finger's stump turned, scaled and moved.
        #[test]
        fn the_stump_follows_a_turn_a_scale_and_a_move(
            axis in (-1.0f64..1.0, -1.0f64..1.0, -1.0f64..1.0),
            angle in -3.1f64..3.1,
            log_scale in -3.0f64..3.0,
            shift in (-100.0f64..100.0, -100.0f64..100.0, -100.0f64..100.0),
        ) {
            let axis = DVec3::new(axis.0, axis.1, axis.2);
            prop_assume!(axis.length() > 0.1);
            let turn = DQuat::from_axis_angle(axis.normalize(), angle);
            let scale = 10f64.powf(log_scale);
            let motion = DAffine3::from_scale_rotation_translation(
                DVec3::splat(scale),
                turn,
                DVec3::new(shift.0, shift.1, shift.2),
            );
            let moved = mapped(&finger(None), |p| motion.transform_point3(p)).unwrap();
            let s = stump(&moved).expect("the moved cut is a stump");
            let expected = motion.transform_point3(DVec3::ZERO);
            let size = scale + expected.length();
            prop_assert!(s.centroid.distance(expected) < 1e-9 * size, "{s:?}");
            prop_assert!(s.normal.dot(turn * DVec3::NEG_Y) > 1.0 - 1e-9, "{s:?}");
            let disc = 12.0 * (std::f64::consts::TAU / 24.0).sin();
            prop_assert!((s.area / (scale * scale) - disc).abs() < 1e-6, "{s:?}");
        }
    }
}
