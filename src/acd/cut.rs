//! Applying a cut: split a closed component along the loops of the chosen cross-section regions
//! (one, or the few that meet at a knot, such as both legs below the crotch), cap both sides of each
//! with the region's polygon, and return the connected pieces.
//!
//! Only the chosen regions' loops are cut, so a plane that also crosses an unrelated limb leaves
//! that limb whole (the rule of ACD for polyhedra: resolve the knot, not everything the plane
//! meets; Lien & Amato, CAGD 2008, and CoACD, Wei et al. 2022, §4 for the capping).

use super::component::{Component, NO_ORIGIN};
use super::section::{signed_area, Section};
use crate::error::{Error, Result};
use crate::mesh::topology::{Edges, UnionFind};
use glam::{DVec2, DVec3};

const NONE: u32 = u32::MAX;

/// The largest share of a cap's area its triangles may cover twice (see [`Work::cap`]).
const MAX_FOLD: f64 = 0.01;

/// Cuts `c` along regions `caps` of `section`, each (region, opening) tagging that region's caps
/// with its opening. Returns the pieces (for one region, two when the cut separates and one when it
/// only opens a handle), each closed and outward oriented.
pub fn cut(
    c: &Component,
    edges: &Edges,
    section: &Section,
    caps: &[(usize, u32)],
) -> Result<Vec<Component>> {
    let mut loops = Vec::new();
    for &(region, _) in caps {
        let r = section
            .regions
            .get(region)
            .ok_or_else(|| Error::Internal("cut: no such region".into()))?;
        loops.extend_from_slice(&r.loops);
    }
    let mut work = Work::new(c, edges, section, &loops);
    work.split_triangles();
    for &(region, opening) in caps {
        let r = &section.regions[region];
        work.cap(&r.loops, opening, r.area)?;
    }
    let pieces = work.pieces();
    for p in &pieces {
        p.check_closed()?;
    }
    Ok(pieces)
}

/// The mesh being cut: the component's vertices plus two copies (one per side) of each crossing
/// point of the chosen loops.
struct Work<'a> {
    c: &'a Component,
    edges: &'a Edges,
    s: &'a Section,
    positions: Vec<DVec3>,
    origins: Vec<u32>,
    triangles: Vec<[u32; 3]>,
    tags: Vec<u32>,
    /// Per crossing point: its vertex on the positive and on the negative side, if its loop is cut.
    copies: Vec<[u32; 2]>,
}

impl<'a> Work<'a> {
    fn new(c: &'a Component, edges: &'a Edges, s: &'a Section, loops: &[usize]) -> Work<'a> {
        let mut positions = c.positions.clone();
        let mut origins = c.origins.clone();
        let mut copies = vec![[NONE; 2]; s.points.len()];
        for &l in loops {
            for &p in &s.loops[l] {
                let base = positions.len() as u32;
                copies[p as usize] = [base, base + 1];
                positions.extend([s.points[p as usize]; 2]);
                origins.extend([NO_ORIGIN; 2]);
            }
        }
        Work {
            c,
            edges,
            s,
            positions,
            origins,
            triangles: Vec::with_capacity(c.triangles.len() + 64),
            tags: Vec::with_capacity(c.triangles.len() + 64),
            copies,
        }
    }

    /// The copy of crossing point `p` on side `positive`.
    fn copy(&self, p: u32, positive: bool) -> u32 {
        self.copies[p as usize][if positive { 0 } else { 1 }]
    }

    fn push(&mut self, t: [u32; 3], tag: u32) {
        self.triangles.push(t);
        self.tags.push(tag);
    }

    /// Splits every triangle the chosen loops cross into one triangle on the lone vertex's side and
    /// two on the other, keeping the winding; other triangles are kept whole.
    fn split_triangles(&mut self) {
        for t in 0..self.c.triangles.len() {
            let tri = self.c.triangles[t];
            let tag = self.c.tags[t];
            let point_on = |k: usize| self.s.edge_point[self.edges.triangle_edges[t][k] as usize];
            let cut_here =
                (0..3).any(|k| point_on(k) != NONE && self.copies[point_on(k) as usize][0] != NONE);
            if !cut_here {
                self.push(tri, tag);
                continue;
            }
            // Rotate so that corner 0 is alone on its side: sides 0 (x→y) and 2 (z→x) are crossed.
            let side = |v: u32| self.s.positive[v as usize];
            let k = (0..3).find(|&k| {
                side(tri[k]) != side(tri[(k + 1) % 3]) && side(tri[k]) != side(tri[(k + 2) % 3])
            });
            let Some(k) = k else {
                self.push(tri, tag);
                continue;
            };
            let (x, y, z) = (tri[k], tri[(k + 1) % 3], tri[(k + 2) % 3]);
            let (pxy, pzx) = (point_on(k), point_on((k + 2) % 3));
            let lone = side(x);
            let (a, b) = (self.copy(pxy, lone), self.copy(pzx, lone));
            self.push([x, a, b], tag);
            let (a, b) = (self.copy(pxy, !lone), self.copy(pzx, !lone));
            // Split the quad a–y–z–b along its shorter diagonal.
            let p = &self.positions;
            if p[a as usize].distance_squared(p[z as usize])
                <= p[y as usize].distance_squared(p[b as usize])
            {
                self.push([a, y, z], tag);
                self.push([a, z, b], tag);
            } else {
                self.push([a, y, b], tag);
                self.push([y, z, b], tag);
            }
        }
    }

    /// Triangulates the region (outer loop and holes) with earcut and adds it twice: facing +n on
    /// the negative side's copies, facing −n on the positive side's.
    fn cap(&mut self, loops: &[usize], opening: u32, area: f64) -> Result<()> {
        let (u, v) = self.s.plane.basis();
        let ring_points: Vec<u32> = loops
            .iter()
            .flat_map(|&l| self.s.loops[l].iter().copied())
            .collect();
        let flat: Vec<[f64; 2]> = ring_points
            .iter()
            .map(|&p| {
                let q = self.s.points[p as usize];
                [u.dot(q), v.dot(q)]
            })
            .collect();
        // Points within a hair of the one before (two edges crossing the plane at nearly one
        // point, around a sliver triangle) are left to `restore_dropped`: earcut can mistake such
        // a pair for a crossing of the polygon.
        let extent = flat
            .iter()
            .fold(0.0f64, |m, p| m.max(p[0].abs()).max(p[1].abs()));
        let hair = 1e-9 * extent;
        let mut kept: Vec<u32> = Vec::with_capacity(flat.len());
        let mut holes = Vec::new();
        let lengths: Vec<u32> = loops
            .iter()
            .map(|&l| self.s.loops[l].len() as u32)
            .collect();
        let mut start = 0u32;
        for &len in &lengths {
            let first = kept.len();
            for i in start..start + len {
                let q = DVec2::from_array(flat[i as usize]);
                let near = |j: u32| DVec2::from_array(flat[j as usize]).distance(q) <= hair;
                let repeats = kept[first..].last().is_some_and(|&j| near(j))
                    || (i + 1 == start + len && kept.get(first).is_some_and(|&j| near(j)));
                if !repeats {
                    kept.push(i);
                }
            }
            if kept.len() - first < 3 {
                kept.truncate(first);
            } else if first > 0 {
                holes.push(first as u32);
            }
            start += len;
        }
        let mut tris: Vec<u32> = Vec::new();
        earcut::Earcut::new().earcut(kept.iter().map(|&i| flat[i as usize]), &holes, &mut tris);
        tris.iter_mut().for_each(|i| *i = kept[*i as usize]);
        let tris = restore_dropped(tris, &lengths);
        let two_d = |i: u32| DVec2::from_array(flat[i as usize]);
        let covered: f64 = tris
            .chunks_exact(3)
            .map(|t| signed_area(&[two_d(t[0]), two_d(t[1]), two_d(t[2])]).abs())
            .sum();
        if tris.is_empty() || !covers(covered, area) {
            return Err(Error::InvalidInput(format!(
                "capping covered {covered:e} of a region of area {area:e}"
            )));
        }
        // Earcut winds every triangle alike; their summed area tells which way (one sign for all,
        // since a sliver's own area is rounding noise). In the (u, v) basis, counter-clockwise
        // means facing +n.
        let ccw = tris
            .chunks_exact(3)
            .map(|t| signed_area(&[two_d(t[0]), two_d(t[1]), two_d(t[2])]))
            .sum::<f64>()
            >= 0.0;
        for t in tris.chunks_exact(3) {
            let [i, j, k] = [t[0], t[1], t[2]].map(|i| ring_points[i as usize]);
            let (i, j) = if ccw { (i, j) } else { (j, i) };
            let neg = [
                self.copy(i, false),
                self.copy(j, false),
                self.copy(k, false),
            ];
            let pos = [self.copy(j, true), self.copy(i, true), self.copy(k, true)];
            self.push(neg, opening);
            self.push(pos, opening);
        }
        Ok(())
    }

    /// The connected pieces (across shared vertices, caps included), each with its own compact
    /// vertex numbering.
    fn pieces(self) -> Vec<Component> {
        let n = self.positions.len();
        let mut uf = UnionFind::new(n);
        for t in &self.triangles {
            uf.union(t[0], t[1]);
            uf.union(t[1], t[2]);
        }
        let mut piece_of_root = vec![NONE; n];
        let mut pieces: Vec<Component> = Vec::new();
        let mut local = vec![NONE; n];
        for (t, tri) in self.triangles.iter().enumerate() {
            let root = uf.find(tri[0]) as usize;
            if piece_of_root[root] == NONE {
                piece_of_root[root] = pieces.len() as u32;
                pieces.push(Component::default());
            }
            let piece = &mut pieces[piece_of_root[root] as usize];
            let mapped = tri.map(|v| {
                if local[v as usize] == NONE {
                    local[v as usize] = piece.positions.len() as u32;
                    piece.positions.push(self.positions[v as usize]);
                    piece.origins.push(self.origins[v as usize]);
                }
                local[v as usize]
            });
            piece.triangles.push(mapped);
            piece.tags.push(self.tags[t]);
        }
        pieces
    }
}

/// Whether cap triangles of total (unsigned) area `covered` cap a region of area `area`. Covering
/// less leaves a hole. Covering a little more is a fold: a ring that crosses itself by a hair, where
/// a noisy surface folds over itself, has no cap without one (up to [`MAX_FOLD`]).
fn covers(covered: f64, area: f64) -> bool {
    let hair = 1e-6 * area.max(f64::MIN_POSITIVE) + 1e-12;
    area - covered <= hair && covered - area <= hair + MAX_FOLD * area
}

/// Puts back into the cap the ring points left out of its triangulation. Earcut drops a point that
/// repeats its neighbour or lies on the line through its neighbours (common on the flat, gridded sides of
/// voxel proxies and boxes); the cap's edge then skips a point that the split sides hold, and
/// the piece would not be closed. Each cap triangle (a, b, c) whose side a → b skips ring points
/// p₁ … p_k (all dropped) is replaced by the fan (a, p₁, c), (p₁, p₂, c), …, (p_k, b, c): the same
/// area, now with every ring edge. `lengths` are the rings' lengths, in earcut's order.
fn restore_dropped(tris: Vec<u32>, lengths: &[u32]) -> Vec<u32> {
    let total: u32 = lengths.iter().sum();
    let mut used = vec![false; total as usize];
    tris.iter().for_each(|&i| used[i as usize] = true);
    if used.iter().all(|&u| u) {
        return tris;
    }
    // Ring of each point: its first index and length.
    let mut ring = Vec::with_capacity(total as usize);
    let mut start = 0;
    for &len in lengths {
        ring.extend(std::iter::repeat_n((start, len), len as usize));
        start += len;
    }
    let next = |i: u32| {
        let (s, len) = ring[i as usize];
        s + (i - s + 1) % len
    };
    // The dropped points from a forward to b, if a reaches b through dropped points only.
    let skipped = |a: u32, b: u32| -> Option<Vec<u32>> {
        if ring[a as usize] != ring[b as usize] {
            return None;
        }
        let mut path = Vec::new();
        let mut at = next(a);
        while at != b {
            if used[at as usize] || at == a {
                return None;
            }
            path.push(at);
            at = next(at);
        }
        (!path.is_empty()).then_some(path)
    };
    let mut out = Vec::with_capacity(tris.len() + 3 * (total as usize));
    for t in tris.chunks_exact(3) {
        let mut fan = None;
        for k in 0..3 {
            let (a, b, c) = (t[k], t[(k + 1) % 3], t[(k + 2) % 3]);
            // The side a → b runs along the ring either forward or backward.
            if let Some(p) = skipped(a, b) {
                fan = Some((a, b, c, p));
            } else if let Some(mut p) = skipped(b, a) {
                p.reverse();
                fan = Some((a, b, c, p));
            }
            if fan.is_some() {
                break;
            }
        }
        match fan {
            Some((a, b, c, p)) => {
                let chain: Vec<u32> = std::iter::once(a).chain(p).chain([b]).collect();
                for w in chain.windows(2) {
                    out.extend([w[0], w[1], c]);
                }
            }
            None => out.extend_from_slice(t),
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::acd::component::tests::box_component;
    use crate::acd::component::SURFACE;
    use crate::acd::section::Plane;

    #[test]
    fn a_cap_may_fold_by_a_hair_but_not_leave_a_hole() {
        let area = 0.0214;
        assert!(covers(area, area));
        assert!(covers(area * (1.0 + 1e-9), area));
        // The noisy stick figure's left arm: 0.2% more than its region.
        assert!(covers(0.021418, 0.021373));
        assert!(!covers(area * 1.02, area), "a fold of 2%");
        assert!(!covers(area * 0.999, area), "a hole of 0.1%");
    }

    #[test]
    fn a_cut_whose_rim_has_collinear_points_is_capped_closed() {
        // A bar of unit cells: its sides are grids, so the rim of a cut across it runs through
        // collinear points (which earcut leaves out) on every side.
        let cells: Vec<[i32; 3]> = (0..6).map(|i| [i % 3, i / 3, 0]).collect();
        let bar = crate::shapes::polycube(&cells, 1.0).unwrap();
        let c = Component::from_solid(&bar).unwrap();
        let e = crate::mesh::topology::edges(&c.triangles);
        let s = Section::new(
            &c,
            &e,
            Plane::through(DVec3::new(1.5, 0.0, 0.0), DVec3::X),
            1e-9,
        )
        .unwrap();
        let pieces = cut(&c, &e, &s, &[(0, 3)]).unwrap();
        assert_eq!(pieces.len(), 2);
        let total: f64 = pieces.iter().map(Component::volume).sum();
        assert!((total - 6.0).abs() < 1e-9, "{total}");
        pieces.iter().for_each(|p| p.validate().unwrap());
    }

    #[test]
    fn dropped_ring_points_come_back_as_a_fan() {
        // A square ring 0-1-2-3-4-5 with 1 and 4 on its sides, triangulated without them.
        let tris = restore_dropped(vec![0, 2, 3, 0, 3, 5], &[6]);
        let mut sides: Vec<(u32, u32)> = tris
            .chunks_exact(3)
            .flat_map(|t| (0..3).map(move |k| (t[k], t[(k + 1) % 3])))
            .collect();
        sides.sort_unstable();
        for i in 0..6u32 {
            let (a, b) = (i, (i + 1) % 6);
            assert!(
                sides.contains(&(a, b)) || sides.contains(&(b, a)),
                "ring edge {a}-{b}"
            );
        }
        assert_eq!(tris.len(), 4 * 3);
    }

    #[test]
    fn a_box_cut_in_two_keeps_its_volume_and_every_vertex() {
        let c = box_component(DVec3::new(1.0, 1.0, 4.0));
        let e = crate::mesh::topology::edges(&c.triangles);
        let s = Section::new(
            &c,
            &e,
            Plane::through(DVec3::new(0.3, 0.3, 1.0), DVec3::new(0.2, 0.1, 1.0)),
            1e-9,
        )
        .unwrap();
        let region = s.region_near(DVec3::new(0.0, 0.0, 1.0)).unwrap();
        let pieces = cut(&c, &e, &s, &[(region, 7)]).unwrap();
        assert_eq!(pieces.len(), 2);
        let total: f64 = pieces.iter().map(Component::volume).sum();
        assert!((total - 4.0).abs() < 1e-9, "{total}");
        for p in &pieces {
            p.validate().unwrap();
            assert!(p.volume() > 0.0);
            assert!(p.tags.contains(&7) && p.tags.contains(&SURFACE));
        }
        let mut origins: Vec<u32> = pieces
            .iter()
            .flat_map(|p| p.origins.iter().copied())
            .filter(|&o| o != NO_ORIGIN)
            .collect();
        origins.sort_unstable();
        assert_eq!(origins, (0..8).collect::<Vec<_>>());
    }
}
