//! Openings: where two components of a decomposition meet, made by the cuts (paper §4.1: the
//! local skeletons connect at the opening centroids).
//!
//! Each cut caps both sides with the same polygon and tags those cap triangles with the cut's
//! opening id. When a component is cut again, a cap may be cut too; so the openings between the
//! components of any partition are found from the caps themselves: the parts that hold the two
//! sides of a cap are paired by the overlap of their pieces of it.

use super::component::Component;
use super::tree::Decomposition;
use crate::mesh::topology;
use glam::{DVec2, DVec3};
use serde::Serialize;
use std::collections::BTreeMap;

/// An opening between two components.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Opening {
    /// The cut that made it (the tag of its cap triangles).
    pub cut: u32,
    /// The two parts it joins: the one on the negative side of the cut plane first.
    pub components: [usize; 2],
    /// Area-weighted centroid of the opening's polygon.
    pub centroid: DVec3,
    /// Area of the polygon.
    pub area: f64,
    /// The cut plane's normal (from the first component toward the second).
    pub normal: DVec3,
    /// The polygon's boundary loops.
    pub loops: Vec<Vec<DVec3>>,
}

/// One part's share of one cap: its triangles of that cap.
struct CapPiece {
    part: usize,
    /// The part lies on the negative side of the cut plane (its cap faces +n).
    negative: bool,
    triangles: Vec<[DVec3; 3]>,
}

impl Decomposition {
    /// The openings between the parts of `parts`, which should be a partition of the solid (the
    /// leaves, or one level of the tree). Caps whose two sides are not both in `parts` are left out.
    pub fn openings(&self, parts: &[usize]) -> Vec<Opening> {
        let mut caps: BTreeMap<u32, Vec<CapPiece>> = BTreeMap::new();
        for &p in parts {
            for piece in cap_pieces(self, p) {
                caps.entry(piece.0).or_default().push(piece.1);
            }
        }
        let (mut whole, mut shared) = (Vec::new(), Vec::new());
        for (cut, pieces) in caps {
            let normal = self.opening_planes[cut as usize].normal;
            let (neg, pos): (Vec<&CapPiece>, Vec<&CapPiece>) =
                pieces.iter().partition(|c| c.negative);
            let split = neg.len() > 1 || pos.len() > 1;
            for a in &neg {
                for (b, tris) in overlaps(a, &pos, normal) {
                    let o = opening(cut, [a.part, b], &tris, normal);
                    if split {
                        shared.push(o)
                    } else {
                        whole.push(o)
                    }
                }
            }
        }
        keep_tree_of_shared(parts, whole, shared, |cut| self.opened_a_ring(cut))
    }

    /// Whether cut `cut` opened a ring: one piece it made holds both sides of its cap, so the
    /// cap closes a cycle of the shape (a handle) and is not a bridge between two pieces.
    fn opened_a_ring(&self, cut: u32) -> bool {
        let Some(made) = self
            .parts
            .iter()
            .find(|p| p.cut.as_ref().is_some_and(|c| c.openings.contains(&cut)))
        else {
            return false;
        };
        made.children.iter().any(|&child| {
            self.cap_sides(child)
                .get(&cut)
                .is_some_and(|s| s.0 > 0.0 && s.1 > 0.0)
        })
    }

    /// Per cap of part `p` (by cut): the area of its triangles facing along the cut plane's normal
    /// and against it, and a vertex of each side.
    fn cap_sides(&self, p: usize) -> BTreeMap<u32, (f64, f64, u32, u32)> {
        let c = &self.parts[p].component;
        let mut sides: BTreeMap<u32, (f64, f64, u32, u32)> = BTreeMap::new();
        for (t, &tag) in c.tags.iter().enumerate() {
            if tag == super::component::SURFACE {
                continue;
            }
            let [a, b, d] = c.triangles[t].map(|v| c.positions[v as usize]);
            let n = (b - a).cross(d - a);
            let facing = n.dot(self.opening_planes[tag as usize].normal);
            let e = sides.entry(tag).or_default();
            if facing > 0.0 {
                e.0 += 0.5 * n.length();
                e.2 = c.triangles[t][0];
            } else if facing < 0.0 {
                e.1 += 0.5 * n.length();
                e.3 = c.triangles[t][0];
            }
        }
        sides
    }
}

impl Decomposition {
    /// Whether part `p` holds both sides of one of its caps, and that cap is a real cross-section
    /// of the part (area at least [`SELF_OPENING`] × vol^⅔): an opened ring still wrapped around its
    /// cut, whose skeleton cannot show the ring's cycle yet. A cut through a thin bridge (an arm
    /// touching the hip) leaves a small cap and does not count.
    pub fn has_self_opening(&self, p: usize) -> bool {
        self.self_opening(p).is_some()
    }

    /// The self-opening of part `p` ([`Decomposition::has_self_opening`]) as a vertex on each of
    /// its two sides.
    pub fn self_opening(&self, p: usize) -> Option<(u32, u32)> {
        let least = SELF_OPENING * self.parts[p].measure.volume.max(0.0).powf(2.0 / 3.0);
        self.cap_sides(p)
            .values()
            .filter(|e| e.0.min(e.1) >= least)
            .max_by(|x, y| x.0.min(x.1).total_cmp(&y.0.min(y.1)))
            .map(|e| (e.2, e.3))
    }
}

/// How large, relative to vol^⅔ of its part, a cap held on both sides must be to count as an
/// opened ring ([`Decomposition::has_self_opening`]).
pub const SELF_OPENING: f64 = 0.05;

/// Keeps every opening of a cap that was never cut again, and of the pieces of caps that were cut
/// again (a later cut through an earlier cap leaves both new parts touching the old neighbour)
/// those that join parts the whole caps and the larger pieces have not joined, or that belong to
/// the maximum spanning forest of all the openings by area. The first rule drops the slivers a
/// re-cut cap adds beside larger links; the second keeps a piece that is a stronger link than a
/// whole cap on its cycle (the palm's piece to a finger base that only touches its neighbour at a
/// web), leaving that cycle for the rig to break at its weakest opening. The cap of a cut that
/// opened a ring (`opened_a_ring`) closes the handle's cycle: its largest piece is kept as if it
/// were whole, so the cycle stays where the ring was opened.
fn keep_tree_of_shared(
    parts: &[usize],
    mut whole: Vec<Opening>,
    mut shared: Vec<Opening>,
    opened_a_ring: impl Fn(u32) -> bool,
) -> Vec<Opening> {
    shared.sort_by(|a, b| b.area.total_cmp(&a.area));
    // Largest first, so the first piece seen of each cap is its largest.
    let mut seen = std::collections::BTreeSet::new();
    let (rings, pieces): (Vec<Opening>, Vec<Opening>) = shared
        .into_iter()
        .partition(|o| seen.insert(o.cut) && opened_a_ring(o.cut));
    whole.extend(rings);
    let index = |p: usize| parts.iter().position(|&q| q == p).unwrap_or(0) as u32;
    let ends = |o: &Opening| [index(o.components[0]), index(o.components[1])];
    let mut uf = topology::UnionFind::new(parts.len());
    for o in &whole {
        joins(&mut uf, ends(o));
    }
    let mut keep: Vec<bool> = pieces.iter().map(|o| joins(&mut uf, ends(o))).collect();
    // Whole caps before pieces of equal area (the sort is stable).
    let mut by_area: Vec<(f64, [u32; 2], Option<usize>)> =
        whole.iter().map(|o| (o.area, ends(o), None)).collect();
    by_area.extend(
        pieces
            .iter()
            .enumerate()
            .map(|(i, o)| (o.area, ends(o), Some(i))),
    );
    by_area.sort_by(|x, y| y.0.total_cmp(&x.0));
    let mut uf = topology::UnionFind::new(parts.len());
    for (_, e, piece) in by_area {
        if let (true, Some(i)) = (joins(&mut uf, e), piece) {
            keep[i] = true;
        }
    }
    let mut out = whole;
    out.extend(
        pieces
            .into_iter()
            .zip(keep)
            .filter(|(_, k)| *k)
            .map(|(o, _)| o),
    );
    out
}

/// Joins `a` and `b` in `uf`; whether they were apart.
fn joins(uf: &mut topology::UnionFind, [a, b]: [u32; 2]) -> bool {
    let apart = uf.find(a) != uf.find(b);
    uf.union(a, b);
    apart
}

/// The caps of part `p`, grouped by cut.
fn cap_pieces(d: &Decomposition, p: usize) -> Vec<(u32, CapPiece)> {
    let c: &Component = &d.parts[p].component;
    let mut by_cut: BTreeMap<u32, Vec<[DVec3; 3]>> = BTreeMap::new();
    for (t, &tag) in c.tags.iter().enumerate() {
        if tag != super::component::SURFACE {
            by_cut
                .entry(tag)
                .or_default()
                .push(c.triangles[t].map(|v| c.positions[v as usize]));
        }
    }
    by_cut
        .into_iter()
        .map(|(cut, triangles)| {
            let n = d.opening_planes[cut as usize].normal;
            let facing: f64 = triangles
                .iter()
                .map(|[a, b, c]| (*b - *a).cross(*c - *a).dot(n))
                .sum();
            (
                cut,
                CapPiece {
                    part: p,
                    negative: facing > 0.0,
                    triangles,
                },
            )
        })
        .collect()
}

/// Which positive-side pieces each triangle of `a` lies on (by its centroid), as triangle lists.
fn overlaps(a: &CapPiece, pos: &[&CapPiece], normal: DVec3) -> Vec<(usize, Vec<[DVec3; 3]>)> {
    if let [b] = pos {
        return vec![(b.part, a.triangles.clone())];
    }
    let flat = in_plane(normal);
    let mut found: BTreeMap<usize, Vec<[DVec3; 3]>> = BTreeMap::new();
    for t in &a.triangles {
        let q = flat((t[0] + t[1] + t[2]) / 3.0);
        let owner = pos
            .iter()
            .find(|b| b.triangles.iter().any(|s| in_triangle(q, s.map(flat))));
        if let Some(b) = owner {
            found.entry(b.part).or_default().push(*t);
        }
    }
    found.into_iter().collect()
}

/// Coordinates in a plane with unit normal `normal` (an orthonormal basis of it).
fn in_plane(normal: DVec3) -> impl Fn(DVec3) -> DVec2 + Copy {
    let u = normal.any_orthonormal_vector();
    let v = normal.cross(u);
    move |p| DVec2::new(u.dot(p), v.dot(p))
}

fn in_triangle(q: DVec2, [a, b, c]: [DVec2; 3]) -> bool {
    let d1 = (b - a).perp_dot(q - a);
    let d2 = (c - b).perp_dot(q - b);
    let d3 = (a - c).perp_dot(q - c);
    (d1 >= 0.0 && d2 >= 0.0 && d3 >= 0.0) || (d1 <= 0.0 && d2 <= 0.0 && d3 <= 0.0)
}

/// The opening made of cap triangles `tris`.
fn opening(cut: u32, components: [usize; 2], tris: &[[DVec3; 3]], normal: DVec3) -> Opening {
    let (mut area, mut sum) = (0.0, DVec3::ZERO);
    for [a, b, c] in tris {
        let w = 0.5 * (*b - *a).cross(*c - *a).length();
        area += w;
        sum += (*a + *b + *c) * (w / 3.0);
    }
    let centroid = if area > 0.0 {
        on_the_polygon(sum / area, tris, normal)
    } else {
        tris.iter().map(|t| t[0]).sum::<DVec3>() / tris.len().max(1) as f64
    };
    Opening {
        cut,
        components,
        centroid,
        area,
        normal,
        loops: boundary(tris),
    }
}

/// `centroid` if it lies on the polygon of `tris` (seen along `normal`); otherwise, for a polygon
/// that bends round it (a crescent, or two lobes joined by a neck), the centroid of the polygon's
/// triangle nearest to it. The skeleton joins parts there, so it must be inside the solid, and the
/// polygon's boundary is on the solid's surface.
fn on_the_polygon(centroid: DVec3, tris: &[[DVec3; 3]], normal: DVec3) -> DVec3 {
    let flat = in_plane(normal);
    let q = flat(centroid);
    if tris.iter().any(|t| in_triangle(q, t.map(flat))) {
        return centroid;
    }
    let middle = |t: &[DVec3; 3]| (t[0] + t[1] + t[2]) / 3.0;
    tris.iter()
        .map(middle)
        .min_by(|a, b| {
            (flat(*a) - q)
                .length_squared()
                .total_cmp(&(flat(*b) - q).length_squared())
        })
        .unwrap_or(centroid)
}

/// The boundary loops of a set of triangles, as positions.
fn boundary(tris: &[[DVec3; 3]]) -> Vec<Vec<DVec3>> {
    let flat: Vec<DVec3> = tris.iter().flatten().copied().collect();
    let size = crate::mesh::Aabb::around(flat.iter().copied()).map_or(0.0, |b| b.diagonal());
    let (points, map) = crate::mesh::weld::weld_positions(&flat, 1e-12 * size);
    let triangles: Vec<[u32; 3]> = map.chunks_exact(3).map(|c| [c[0], c[1], c[2]]).collect();
    let edges = topology::edges(&triangles);
    topology::boundary_loops(&triangles, &edges)
        .into_iter()
        .map(|l| l.into_iter().map(|v| points[v as usize]).collect())
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The two triangles of the square [x0, x1] × [y0, y1] at z = 0.
    fn square(x0: f64, y0: f64, x1: f64, y1: f64) -> [[DVec3; 3]; 2] {
        let p = |x, y| DVec3::new(x, y, 0.0);
        [
            [p(x0, y0), p(x1, y0), p(x1, y1)],
            [p(x0, y0), p(x1, y1), p(x0, y1)],
        ]
    }

    #[test]
    fn an_opening_is_joined_at_its_centroid_or_on_it_when_it_bends_round_that() {
        let square_cap: Vec<[DVec3; 3]> = square(0.0, 0.0, 2.0, 1.0).to_vec();
        let o = opening(0, [0, 1], &square_cap, DVec3::Z);
        assert!((o.centroid - DVec3::new(1.0, 0.5, 0.0)).length() < 1e-12);
        assert!((o.area - 2.0).abs() < 1e-12);

        // A U: its area centroid (1.5, 9.5/7) is in the notch between the arms.
        let u_cap: Vec<[DVec3; 3]> = [
            square(0.0, 0.0, 1.0, 3.0),
            square(1.0, 0.0, 2.0, 1.0),
            square(2.0, 0.0, 3.0, 3.0),
        ]
        .concat();
        let o = opening(0, [0, 1], &u_cap, DVec3::Z);
        let flat = |p: DVec3| DVec2::new(p.x, p.y);
        assert!(u_cap
            .iter()
            .any(|t| in_triangle(flat(o.centroid), t.map(flat))));
        assert!(o.centroid.y < 1.0, "{}", o.centroid);
        assert!((o.area - 7.0).abs() < 1e-12);
    }

    /// An opening of cut `cut` between parts `a` and `b` with area `area` (no polygon).
    fn link(cut: u32, a: usize, b: usize, area: f64) -> Opening {
        Opening {
            cut,
            components: [a, b],
            centroid: DVec3::ZERO,
            area,
            normal: DVec3::Z,
            loops: Vec::new(),
        }
    }

    #[test]
    fn a_re_cut_caps_piece_stays_when_stronger_than_a_whole_cap_on_its_cycle() {
        // A palm (0) cut from three finger bases, which later cuts split at two webs: the middle
        // (1) touches the ring (2), the ring the little finger (3). Cut 4's cap is shared by the
        // three bases; each piece is larger than the webs.
        let webs = vec![link(7, 1, 2, 0.15), link(8, 2, 3, 0.17)];
        let pieces = vec![
            link(4, 0, 1, 0.76),
            link(4, 0, 2, 0.43),
            link(4, 0, 3, 0.65),
        ];
        let kept = keep_tree_of_shared(&[0, 1, 2, 3], webs, pieces, |_| false);
        for finger in 1..4 {
            assert!(
                kept.iter()
                    .any(|o| o.cut == 4 && o.components == [0, finger]),
                "the palm keeps its link to base {finger}"
            );
        }
        assert_eq!(
            kept.len(),
            5,
            "the webs stay too: the rig breaks the cycles"
        );

        // A sliver of a re-cut cap beside a larger whole cap joining the same parts goes.
        let whole = vec![link(5, 1, 2, 0.5)];
        let pieces = vec![link(3, 0, 1, 0.9), link(3, 0, 2, 0.01)];
        let kept = keep_tree_of_shared(&[0, 1, 2], whole, pieces, |_| false);
        assert_eq!(kept.len(), 2);
        assert!(!kept.iter().any(|o| o.components == [0, 2]));
    }
}
