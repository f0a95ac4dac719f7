//! The cross-section of a closed component by a plane: where its edges cross the plane, the loops
//! those crossings form, and the planar regions (an outer loop with its holes) the loops bound.

use super::component::Component;
use crate::error::{Error, Result};
use crate::mesh::topology::Edges;
use glam::{DVec2, DVec3};

/// A plane {p : normal · p = offset} with a unit normal.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Plane {
    /// Unit normal; the positive side is where `normal · p > offset`.
    pub normal: DVec3,
    /// Offset along the normal.
    pub offset: f64,
}

impl Plane {
    /// The plane through `point` with normal `normal` (normalised here).
    pub fn through(point: DVec3, normal: DVec3) -> Plane {
        let normal = normal.normalize();
        Plane {
            normal,
            offset: normal.dot(point),
        }
    }

    /// Signed distance of `p` from the plane.
    pub fn signed(&self, p: DVec3) -> f64 {
        self.normal.dot(p) - self.offset
    }

    /// An orthonormal basis (u, v) of the plane with u × v = normal.
    pub fn basis(&self) -> (DVec3, DVec3) {
        let u = self.normal.any_orthonormal_vector();
        (u, self.normal.cross(u))
    }
}

/// NONE marks "no crossing" in per-edge tables.
const NONE: u32 = u32::MAX;

/// A planar region of the cross-section: an outer loop and the loops of its holes.
#[derive(Clone, Debug)]
pub struct Region {
    /// Indices into [`Section::loops`]: the outer loop first, then the holes.
    pub loops: Vec<usize>,
    /// Area of the region (outer minus holes).
    pub area: f64,
}

/// The cross-section of a component by a plane that passes through no vertex.
#[derive(Clone, Debug)]
pub struct Section {
    /// The plane, nudged off every vertex.
    pub plane: Plane,
    /// Per vertex: on the positive side.
    pub positive: Vec<bool>,
    /// Per edge: index of its crossing point, or `u32::MAX`.
    pub edge_point: Vec<u32>,
    /// Crossing points (on the plane).
    pub points: Vec<DVec3>,
    /// Per crossing point: the edge it lies on.
    pub point_edge: Vec<u32>,
    /// The loops, as cycles of crossing-point indices.
    pub loops: Vec<Vec<u32>>,
    /// Per crossing point: its loop.
    pub point_loop: Vec<u32>,
    /// The regions bounded by the loops.
    pub regions: Vec<Region>,
}

impl Section {
    /// Cuts `c` (whose edges are `edges`) by `plane`, first moving the plane by a small multiple
    /// of `eps` along its normal so that no vertex is within [`CLEARANCE`] `eps` of it (then every
    /// crossing is proper and the loops are simple; two loops touch only where the component
    /// holds two caps of one earlier cut, see [`off_loop`]). The section of the moved plane is
    /// therefore the same section again.
    pub fn new(c: &Component, edges: &Edges, plane: Plane, eps: f64) -> Result<Section> {
        let plane = nudge(c, plane, CLEARANCE * eps)?;
        let positive: Vec<bool> = c.positions.iter().map(|&p| plane.signed(p) > 0.0).collect();
        // The triangles with corners on both sides, and their sides that cross (numbered in the
        // order of the edges).
        let crosses = |e: u32| {
            let e = &edges.edges[e as usize];
            positive[e.a as usize] != positive[e.b as usize]
        };
        let mut crossed: Vec<usize> = Vec::new();
        for (t, tri) in c.triangles.iter().enumerate() {
            let [a, b, d] = tri.map(|v| positive[v as usize]);
            if a != b || b != d {
                crossed.push(t);
            }
        }
        let mut crossing_edges: Vec<u32> = crossed
            .iter()
            .flat_map(|&t| edges.triangle_edges[t])
            .filter(|&e| crosses(e))
            .collect();
        crossing_edges.sort_unstable();
        crossing_edges.dedup();
        let mut edge_point = vec![NONE; edges.edges.len()];
        let mut points = Vec::with_capacity(crossing_edges.len());
        for &i in &crossing_edges {
            let e = &edges.edges[i as usize];
            let (a, b) = (c.positions[e.a as usize], c.positions[e.b as usize]);
            let (sa, sb) = (plane.signed(a), plane.signed(b));
            edge_point[i as usize] = points.len() as u32;
            points.push(crossing(a, b, sa, sb));
        }
        let loops = chain_loops(edges, &crossed, &edge_point, points.len())?;
        let mut point_loop = vec![NONE; points.len()];
        for (l, lp) in loops.iter().enumerate() {
            lp.iter().for_each(|&p| point_loop[p as usize] = l as u32);
        }
        let regions = regions(&plane, &points, &loops);
        Ok(Section {
            plane,
            positive,
            edge_point,
            points,
            point_edge: crossing_edges,
            loops,
            point_loop,
            regions,
        })
    }

    /// The region whose boundary passes nearest to `p` (the region that resolves a knot at `p`).
    pub fn region_near(&self, p: DVec3) -> Option<usize> {
        self.regions_by_nearness(p).first().map(|r| r.0)
    }

    /// Every region with the distance from `p`, projected on the plane, to its boundary, nearest
    /// first (ties in region order).
    pub fn regions_by_nearness(&self, p: DVec3) -> Vec<(usize, f64)> {
        let (u, v) = self.plane.basis();
        let q = DVec2::new(u.dot(p), v.dot(p));
        let dist = |r: &Region| {
            r.loops
                .iter()
                .map(|&l| loop_distance(&self.project(&self.loops[l], u, v), q))
                .fold(f64::INFINITY, f64::min)
        };
        let mut by: Vec<(usize, f64)> = (0..self.regions.len())
            .map(|k| (k, dist(&self.regions[k])))
            .collect();
        by.sort_by(|a, b| a.1.total_cmp(&b.1));
        by
    }

    /// The loop's points in the plane's 2D coordinates.
    pub fn project(&self, lp: &[u32], u: DVec3, v: DVec3) -> Vec<DVec2> {
        lp.iter()
            .map(|&i| {
                let p = self.points[i as usize];
                DVec2::new(u.dot(p), v.dot(p))
            })
            .collect()
    }
}

/// How far (in `eps`) the plane is kept from every vertex. A crossing a hair's breadth from a
/// vertex would leave a sliver of surface (a step a few `eps` high that rays along a flat face
/// would graze for its whole width); putting such crossings at the vertex instead would make
/// crossings on different edges coincide, and the cap's polygon touch itself.
const CLEARANCE: f64 = 100.0;

/// Where edge ab (signed distances sa, sb of opposite signs) crosses the plane.
fn crossing(a: DVec3, b: DVec3, sa: f64, sb: f64) -> DVec3 {
    a + (b - a) * (sa / (sa - sb))
}

/// Moves the plane off the vertices, so that none is within `eps` of it (a vertex on the plane
/// would make a crossing degenerate); an error if 64 moves do not clear it.
fn nudge(c: &Component, mut plane: Plane, eps: f64) -> Result<Plane> {
    let close = |plane: &Plane| c.positions.iter().any(|&p| plane.signed(p).abs() < eps);
    for k in 0..64 {
        if !close(&plane) {
            return Ok(plane);
        }
        // Alternate sides with growing steps so the plane stays where it was asked to be.
        let step = eps * (1.5 + k as f64) * if k % 2 == 0 { 1.0 } else { -1.0 };
        plane.offset += step;
    }
    if close(&plane) {
        return Err(Error::InvalidInput(
            "cross-section: no plane near the one asked for clears the vertices".into(),
        ));
    }
    Ok(plane)
}

/// Links the segments the plane cuts in each of the `crossed` triangles (in increasing order) into
/// closed loops. On a closed manifold every crossing point has exactly two segments.
fn chain_loops(
    edges: &Edges,
    crossed: &[usize],
    edge_point: &[u32],
    n: usize,
) -> Result<Vec<Vec<u32>>> {
    let mut next = vec![[NONE; 2]; n];
    let mut link = |a: u32, b: u32| -> Result<()> {
        for (x, y) in [(a, b), (b, a)] {
            let slot = next[x as usize]
                .iter()
                .position(|&s| s == NONE)
                .ok_or_else(|| {
                    Error::InvalidInput(
                        "cross-section: a crossing point has more than two segments".into(),
                    )
                })?;
            next[x as usize][slot] = y;
        }
        Ok(())
    };
    for &t in crossed {
        let sides = &edges.triangle_edges[t];
        let mut crossings = [NONE; 3];
        let mut count = 0;
        for &e in sides {
            let p = edge_point[e as usize];
            if p != NONE {
                crossings[count] = p;
                count += 1;
            }
        }
        if count == 2 {
            link(crossings[0], crossings[1])?;
        }
    }
    let mut seen = vec![false; n];
    let mut loops = Vec::new();
    for start in 0..n as u32 {
        if seen[start as usize] {
            continue;
        }
        let mut lp = vec![start];
        seen[start as usize] = true;
        let (mut prev, mut at) = (start, next[start as usize][0]);
        while at != start {
            if at == NONE || seen[at as usize] {
                return Err(Error::InvalidInput(
                    "cross-section: an open loop (the mesh is not closed)".into(),
                ));
            }
            seen[at as usize] = true;
            lp.push(at);
            let [x, y] = next[at as usize];
            let step = if x == prev { y } else { x };
            (prev, at) = (at, step);
        }
        loops.push(lp);
    }
    Ok(loops)
}

/// Groups loops into regions by nesting depth: a loop inside an even number of others is an outer
/// boundary; one inside an odd number is a hole of the smallest loop around it. A loop is inside a
/// larger one when its bounding box is and a point of it off the other ([`off_loop`]) is.
fn regions(plane: &Plane, points: &[DVec3], loops: &[Vec<u32>]) -> Vec<Region> {
    let (u, v) = plane.basis();
    let polys: Vec<Vec<DVec2>> = loops
        .iter()
        .map(|lp| {
            lp.iter()
                .map(|&i| DVec2::new(u.dot(points[i as usize]), v.dot(points[i as usize])))
                .collect()
        })
        .collect();
    let areas: Vec<f64> = polys.iter().map(|p| signed_area(p).abs()).collect();
    let boxes: Vec<(DVec2, DVec2)> = polys
        .iter()
        .map(|p| {
            let lo = p.iter().copied().fold(DVec2::INFINITY, DVec2::min);
            (lo, p.iter().copied().fold(DVec2::NEG_INFINITY, DVec2::max))
        })
        .collect();
    let within = |i: usize, j: usize| {
        let ((lo_i, hi_i), (lo_j, hi_j)) = (boxes[i], boxes[j]);
        lo_i.cmpge(lo_j).all()
            && hi_i.cmple(hi_j).all()
            && inside(
                &polys[j],
                off_loop(&polys[i], &polys[j], (hi_j - lo_j).length()),
            )
    };
    let containers: Vec<Vec<usize>> = (0..polys.len())
        .map(|i| {
            (0..polys.len())
                .filter(|&j| j != i && areas[j] > areas[i] && within(i, j))
                .collect()
        })
        .collect();
    let mut region_of = vec![usize::MAX; polys.len()];
    let mut regions = Vec::new();
    for i in 0..polys.len() {
        if containers[i].len() % 2 == 0 {
            region_of[i] = regions.len();
            regions.push(Region {
                loops: vec![i],
                area: areas[i],
            });
        }
    }
    for i in 0..polys.len() {
        if containers[i].len() % 2 == 1 {
            let parent = containers[i]
                .iter()
                .copied()
                .min_by(|&a, &b| areas[a].total_cmp(&areas[b]));
            if let Some(p) = parent.filter(|&p| region_of[p] != usize::MAX) {
                let r = &mut regions[region_of[p]];
                r.loops.push(i);
                r.area -= areas[i];
            }
        }
    }
    regions
}

/// A point of loop `a` that tells whether `a` lies inside loop `b`: its first point off `b` (farther
/// from it than a millionth of `b`'s extent) of up to [`NESTING_SAMPLES`] spread along it, or
/// failing that the farthest of them. Loops of a closed surface's section do not cross, but they
/// can touch: a part cut open by an earlier cut keeps both caps of it, on one plane, so a later
/// plane crosses them in two loops that share the points where it crosses the caps' common rim.
/// Whether a shared point is inside the other loop is rounding noise; a point off it is not.
fn off_loop(a: &[DVec2], b: &[DVec2], extent: f64) -> DVec2 {
    let step = a.len().div_ceil(NESTING_SAMPLES).max(1);
    let mut farthest = (f64::NEG_INFINITY, DVec2::ZERO);
    for &p in a.iter().step_by(step) {
        let d = loop_distance(b, p);
        if d > 1e-6 * extent {
            return p;
        }
        if d > farthest.0 {
            farthest = (d, p);
        }
    }
    farthest.1
}

/// How many points of a loop [`off_loop`] looks at.
const NESTING_SAMPLES: usize = 64;

/// The signed area of a polygon (shoelace formula), positive when counter-clockwise.
pub fn signed_area(p: &[DVec2]) -> f64 {
    let n = p.len();
    (0..n).map(|i| p[i].perp_dot(p[(i + 1) % n])).sum::<f64>() * 0.5
}

/// Even–odd point-in-polygon test.
pub fn inside(poly: &[DVec2], q: DVec2) -> bool {
    let mut inside = false;
    let n = poly.len();
    for i in 0..n {
        let (a, b) = (poly[i], poly[(i + 1) % n]);
        if (a.y > q.y) != (b.y > q.y) {
            let x = a.x + (q.y - a.y) / (b.y - a.y) * (b.x - a.x);
            if x > q.x {
                inside = !inside;
            }
        }
    }
    inside
}

/// Distance from `q` to the closed polyline `poly`.
fn loop_distance(poly: &[DVec2], q: DVec2) -> f64 {
    let n = poly.len();
    (0..n)
        .map(|i| {
            let (a, b) = (poly[i], poly[(i + 1) % n]);
            let ab = b - a;
            let t = if ab.length_squared() > 0.0 {
                ((q - a).dot(ab) / ab.length_squared()).clamp(0.0, 1.0)
            } else {
                0.0
            };
            (a + ab * t).distance(q)
        })
        .fold(f64::INFINITY, f64::min)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::acd::component::tests::box_component;
    use glam::DQuat;

    #[test]
    fn a_box_cut_across_has_one_square_loop() {
        let c = box_component(DVec3::new(1.0, 1.0, 4.0));
        let e = crate::mesh::topology::edges(&c.triangles);
        let s = Section::new(
            &c,
            &e,
            Plane::through(DVec3::new(0.0, 0.0, 2.0), DVec3::Z),
            1e-9,
        )
        .unwrap();
        assert_eq!(s.loops.len(), 1);
        assert_eq!(s.regions.len(), 1);
        assert!((s.regions[0].area - 1.0).abs() < 1e-9);
    }

    #[test]
    fn a_plane_through_vertices_is_nudged_off_them() {
        let c = box_component(DVec3::ONE);
        let e = crate::mesh::topology::edges(&c.triangles);
        let s = Section::new(&c, &e, Plane::through(DVec3::ZERO, DVec3::Z), 1e-9).unwrap();
        assert!(s.plane.offset.abs() > 0.0);
        assert!(c.positions.iter().all(|&p| s.plane.signed(p).abs() >= 1e-9));
    }

    #[test]
    fn loops_that_touch_are_side_by_side_not_nested() {
        // A U and a piece in its notch that shares its floor, as a plane crosses both caps of a
        // part cut open by an earlier cut: the piece's loop starts at a corner of the U's. Turned
        // about the origin, so that rounding puts the shared points on either side of the U.
        for k in 0..32 {
            let turn = DQuat::from_rotation_z(0.37 * k as f64);
            let p = |x: f64, y: f64| turn * DVec3::new(x, y, 0.0);
            let u = [
                (0., 0.),
                (3., 0.),
                (3., 3.),
                (2., 3.),
                (2., 1.),
                (1., 1.),
                (1., 3.),
                (0., 3.),
            ];
            let piece = [(1., 1.), (2., 1.), (1.8, 1.6), (1.2, 1.6)];
            let points: Vec<DVec3> = u.iter().chain(&piece).map(|&(x, y)| p(x, y)).collect();
            let loops = [(0..8).collect(), (8..12).collect()];
            let r = regions(&Plane::through(DVec3::ZERO, DVec3::Z), &points, &loops);
            let mut areas: Vec<f64> = r.iter().map(|r| r.area).collect();
            areas.sort_by(f64::total_cmp);
            assert_eq!(areas.len(), 2, "turn {k}: {areas:?}");
            assert!((areas[0] - 0.48).abs() < 1e-9 && (areas[1] - 7.0).abs() < 1e-9);
        }
    }

    #[test]
    fn nesting_makes_holes() {
        let sq = |r: f64| {
            vec![
                DVec2::new(-r, -r),
                DVec2::new(r, -r),
                DVec2::new(r, r),
                DVec2::new(-r, r),
            ]
        };
        assert!(inside(&sq(2.0), DVec2::ZERO));
        assert!(!inside(&sq(1.0), DVec2::new(1.5, 0.0)));
        assert!((signed_area(&sq(1.0)) - 4.0).abs() < 1e-12);
    }
}
