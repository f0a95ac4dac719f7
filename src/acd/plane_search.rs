//! Choosing the cut that resolves a component's knot (its most concave vertex).
//!
//! Candidates are planes through or near the knot, with normals along the component's principal
//! directions, the principal directions of the surface around the knot (the limb axis there), and
//! directions lying in the plane of the hull facet over the knot's pocket. Each candidate is scored
//! by the concavity the resulting pieces keep (the criterion of ACD, Lien & Amato 2008, and of
//! CoACD's plane search, Wei et al. 2022, §5), evaluated without building the pieces: the
//! pieces are found by a union–find over the vertices that does not join across the chosen loops,
//! and their concavity is measured on a fixed sample of their vertices. Only the winner is cut.

use super::component::Component;
use super::measure::probe_concavity;
use super::section::{Plane, Section};
use crate::mesh::pca::principal_axes;
use crate::mesh::topology::{Edges, UnionFind};
use glam::DVec3;
use rayon::prelude::*;

/// Vertices sampled per component to score candidate cuts.
const SAMPLE: usize = 800;

/// The knot counts as resolved when its concavity in its new piece is at most this share of what
/// it was.
const RESOLVED: f64 = 0.5;

/// A piece whose volume is below this multiple of (cut area)^1.5 is a sliver shaved off the
/// surface, not a part: a limb of radius r and length L has L/(√π r).
pub(super) const MIN_BULK: f64 = 0.25;

/// A scored candidate cut.
#[derive(Clone, Debug)]
pub struct Candidate {
    /// The cross-section by the candidate plane.
    pub section: Section,
    /// The region of the section to cut (the one through the knot).
    pub region: usize,
    /// The region's area.
    pub area: f64,
    /// The largest 1 − convexity (paper Eq. 4) among the pieces the cut would leave, the hulls
    /// taken over a sample of their vertices (NaN when not computed).
    pub score: f64,
    /// The knot's concavity in the piece it would fall in.
    pub knot_after: f64,
    /// The smallest piece's volume over area^1.5 (small for slivers).
    pub bulk: f64,
    /// How many pieces it would leave (1 when it only opens a handle).
    pub pieces: usize,
    /// For [`Goal::Separate`]: the two sides end in different pieces.
    pub separates: bool,
}

/// Candidate planes around the knot, best first: among cuts that leave no sliver, those that
/// resolve the knot (its concavity at least halves) by the smallest cross-section — the narrowest
/// neck through the knot, as the minima rule asks (Hoffman & Richards 1984; the paper's [20]). In
/// a component with a handle ([`Goal::OpenHandle`]), the narrowest cut that opens the handle
/// without separating anything comes first; in an opened ring ([`Goal::Separate`]) the narrowest
/// cut that separates it, so a ring ends as genus-0 parts whose openings close its cycle.
///
/// Every plane's cross-section area is found first (cheap); planes are then examined in order of
/// area, a few at a time, until one achieves the goal and the areas pass [`NARROW`] times its area,
/// so hulls are built for a handful of candidates only; of the narrow ones the nearest to the knot
/// comes first. When none does (unless `scan` is [`Scan::GoodOnly`], which then gives none), or
/// with [`Scan::Exhaustive`], every plane is scored by the largest concavity its pieces keep and the
/// list is ordered by that. Also says whether every plane was scored. `eps` is the distance below
/// which a vertex counts as on a plane.
pub fn candidates(search: &Search, scan: Scan) -> (Vec<Candidate>, bool) {
    let Search {
        component: c,
        edges,
        knot: knot_vertex,
        concavity: before,
        eps,
        goal,
        ..
    } = *search;
    let knot = c.positions[knot_vertex];
    let extent = crate::mesh::pca::oriented_diagonal(&c.positions);
    let sample = sample_vertices(c.positions.len());
    // The plane through the knot itself passes through vertices and is moved off them
    // (Section::new), to one side or the other: both sides are candidates (at an inner corner they
    // are different cuts). The other normals point away from the component's centroid, so that a
    // direction's sign does not matter and a rotated component is cut the same way.
    let centre = c.centroid();
    let mut planes = Vec::new();
    for n in directions(c, knot_vertex, extent) {
        let n = if n.dot(centre - knot) > 0.0 { -n } else { n };
        planes.push(Plane::through(knot, n));
        planes.push(Plane::through(knot, -n));
        for o in [0.5, -0.5, 1.0, -1.0, 2.0, -2.0] {
            planes.push(Plane::through(knot + n * (o * 0.02 * extent), n));
        }
    }
    let mut by_area: Vec<(Plane, f64)> = planes
        .par_iter()
        .filter_map(|&plane| {
            let section = Section::new(c, edges, plane, eps).ok()?;
            let region = section.region_near(knot)?;
            Some((section.plane, section.regions[region].area))
        })
        .collect();
    let order = by_area_then_nearness(by_area.iter().map(|p| p.1).fold(0.0, f64::max));
    by_area.sort_by(|a, b| order((a.1, a.0.signed(knot)), (b.1, b.0.signed(knot))));
    if scan != Scan::Exhaustive {
        let mut found: Vec<Candidate> = Vec::new();
        let mut limit = f64::INFINITY;
        for batch in by_area.chunks(BATCH) {
            if batch[0].1 > limit {
                break;
            }
            let good: Vec<Candidate> = batch
                .par_iter()
                .filter_map(|&(plane, _)| assess(search, plane, &sample, false))
                .filter(|k| good(k, before, goal))
                .collect();
            if let Some(least) = good.iter().map(|k| k.area).reduce(f64::min) {
                limit = limit.min(NARROW * least);
            }
            found.extend(good);
        }
        if !found.is_empty() {
            found.retain(|k| k.area <= limit);
            if found.len() > 1 {
                // Equally narrow cuts: the nearest the knot first, then the one whose pieces are
                // most nearly convex (the criterion of CoACD's plane search, Wei et al. 2022).
                let planes: Vec<Plane> = found.iter().map(|k| k.section.plane).collect();
                found = planes
                    .par_iter()
                    .filter_map(|&p| assess(search, p, &sample, true))
                    .collect();
            }
            found.sort_by(|a, b| {
                let near = order(
                    (0.0, a.section.plane.signed(knot)),
                    (0.0, b.section.plane.signed(knot)),
                );
                let score = if a.score.is_nan() {
                    std::cmp::Ordering::Equal
                } else {
                    a.score.total_cmp(&b.score)
                };
                near.then(score)
            });
            return (found, false);
        }
        if scan == Scan::GoodOnly {
            return (Vec::new(), false);
        }
    }
    let mut all: Vec<Candidate> = by_area
        .par_iter()
        .filter_map(|&(plane, _)| assess(search, plane, &sample, true))
        .collect();
    let rank = |k: &Candidate| -> (u8, f64) {
        match (good(k, before, goal), k.bulk >= MIN_BULK) {
            (true, _) => (0, k.area),
            (false, true) => (1, k.score),
            (false, false) => (2, k.score),
        }
    };
    all.sort_by(|a, b| {
        let (ra, rb) = (rank(a), rank(b));
        ra.0.cmp(&rb.0).then(ra.1.total_cmp(&rb.1))
    });
    (all, true)
}

/// How far [`candidates`] looks.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Scan {
    /// The narrowest cuts that achieve the goal; every plane scored when none does.
    Narrowest,
    /// Only the narrowest cuts that achieve the goal.
    GoodOnly,
    /// Every plane scored.
    Exhaustive,
}

/// What the search for a cut of one component starts from.
#[derive(Clone, Copy, Debug)]
pub struct Search<'a> {
    /// The component.
    pub component: &'a Component,
    /// Its edges.
    pub edges: &'a Edges,
    /// The vertex the cut must resolve (the knot), or where an opened ring is to be cut.
    pub knot: usize,
    /// The face normal its concavity was measured along (see [`super::measure`]), if any.
    pub knot_normal: Option<DVec3>,
    /// Its concavity before the cut.
    pub concavity: f64,
    /// What the cut must achieve.
    pub goal: Goal,
    /// Distance below which a vertex counts as on a plane.
    pub eps: f64,
}

/// What a cut must achieve.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Goal {
    /// Resolve the knot: its concavity at least halves.
    Resolve,
    /// Open a handle: leave one piece of lower genus.
    OpenHandle,
    /// Separate the two sides of a cap held by the same part (an opened ring wrapped around its
    /// own cut): vertices `a` and `b`, one on each side, must end in different pieces.
    Separate {
        /// A vertex of one side.
        a: u32,
        /// A vertex of the other side.
        b: u32,
    },
}

/// Whether a cut is good: it leaves no sliver and achieves `goal`.
fn good(k: &Candidate, before: f64, goal: Goal) -> bool {
    let achieves = match goal {
        Goal::Resolve => k.knot_after <= RESOLVED * before,
        Goal::OpenHandle => k.pieces == 1,
        Goal::Separate { .. } => k.separates,
    };
    k.bulk >= MIN_BULK && achieves
}

/// Orders cuts by cross-section area rounded to a millionth of `scale` (an area), then by the
/// plane's distance from the knot rounded to a millionth of √scale: parallel planes through a prism
/// have one area, planes through the knot one distance, and a rotated copy must not be cut
/// elsewhere because of rounding. (Rounding, not a tolerance, keeps the order total.)
fn by_area_then_nearness(scale: f64) -> impl Fn((f64, f64), (f64, f64)) -> std::cmp::Ordering {
    let unit = (scale * 1e-6).max(f64::MIN_POSITIVE);
    let length = (scale.sqrt() * 1e-6).max(f64::MIN_POSITIVE);
    move |(a, da), (b, db)| {
        let (qa, qb) = ((a / unit).round(), (b / unit).round());
        let (na, nb) = ((da.abs() / length).round(), (db.abs() / length).round());
        qa.total_cmp(&qb).then(na.total_cmp(&nb))
    }
}

/// Cuts whose cross-section is within this factor of the narrowest good one are equally narrow
/// (parallel planes through a prism); among them the one leaving the most convex pieces wins.
const NARROW: f64 = 1.0 + 1e-6;

/// Planes examined together (in parallel) in order of cross-section area.
const BATCH: usize = 6;

/// A deterministic, evenly strided sample of vertex indices.
fn sample_vertices(n: usize) -> Vec<u32> {
    let stride = n.div_ceil(SAMPLE).max(1);
    (0..n as u32).step_by(stride).collect()
}

/// Candidate normals: the normals of the faces around the knot (on a shape with flat sides, the
/// cut that resolves an inner corner continues one of them), the component's principal axes, the
/// principal axes of its surface near the knot, and the 13 symmetry axes of a cube set in the
/// component's principal frame (so they turn with it), without near-duplicates (|cos| > 0.97).
fn directions(c: &Component, knot_vertex: usize, extent: f64) -> Vec<DVec3> {
    let knot = c.positions[knot_vertex];
    let faces = c
        .triangles
        .iter()
        .filter(|t| t.contains(&(knot_vertex as u32)))
        .filter_map(|t| {
            let [a, b, d] = t.map(|v| c.positions[v as usize]);
            (b - a).cross(d - a).try_normalize()
        });
    let faces: Vec<DVec3> = faces.collect();
    let global = principal_axes(&c.positions);
    let frame = glam::DMat3::from_cols(global[0], global[1], global[0].cross(global[1]));
    let near: Vec<DVec3> = c
        .positions
        .iter()
        .copied()
        .filter(|p| p.distance(knot) < 0.15 * extent)
        .collect();
    let local = if near.len() >= 4 {
        principal_axes(&near)
    } else {
        global
    };
    let mut dirs: Vec<DVec3> = Vec::new();
    for d in faces
        .into_iter()
        .chain(global)
        .chain(local)
        .chain(cube_directions().map(|d| frame * d))
    {
        if d.is_finite() && d.length() > 0.5 && dirs.iter().all(|e| e.dot(d).abs() < 0.97) {
            dirs.push(d.normalize());
        }
    }
    dirs
}

/// The 13 directions of a cube's symmetry axes (3 face normals, 6 edge diagonals, 4 body
/// diagonals), as undirected lines. The set maps onto itself when any axis is flipped or two are
/// swapped, so placed in a component's principal frame it does not depend on the signs or the order
/// an eigen-solver gives the axes.
fn cube_directions() -> impl Iterator<Item = DVec3> {
    let axes = [DVec3::X, DVec3::Y, DVec3::Z];
    let edges = [(0, 1), (0, 2), (1, 2)]
        .into_iter()
        .flat_map(move |(i, j)| [axes[i] + axes[j], axes[i] - axes[j]]);
    let corners = [
        DVec3::new(1.0, 1.0, 1.0),
        DVec3::new(1.0, 1.0, -1.0),
        DVec3::new(1.0, -1.0, 1.0),
        DVec3::new(-1.0, 1.0, 1.0),
    ];
    axes.into_iter()
        .chain(edges)
        .chain(corners)
        .map(DVec3::normalize)
}

/// Examines one plane: the pieces cutting the knot's region would leave, their bulk, the knot's
/// concavity in its piece, and (with `score`) the largest concavity of any piece.
fn assess(search: &Search, plane: Plane, sample: &[u32], score: bool) -> Option<Candidate> {
    let Search {
        component: c,
        edges,
        knot: knot_vertex,
        knot_normal,
        eps,
        goal,
        ..
    } = *search;
    let section = Section::new(c, edges, plane, eps).ok()?;
    let region = section.region_near(c.positions[knot_vertex])?;
    let area = section.regions[region].area;
    let labels = virtual_pieces(c, edges, &section, region);
    let separates = match goal {
        Goal::Separate { a, b } => labels[a as usize] != labels[b as usize],
        _ => false,
    };
    let volumes = piece_volumes(c, &labels, &section);
    let bulk = volumes
        .iter()
        .map(|v| v.1 / area.max(f64::MIN_POSITIVE).powf(1.5))
        .fold(f64::INFINITY, f64::min);
    let mut groups: Vec<(u32, Vec<DVec3>)> = Vec::new();
    for &v in sample.iter().chain(std::iter::once(&(knot_vertex as u32))) {
        let l = labels[v as usize];
        match groups.iter_mut().find(|g| g.0 == l) {
            Some(g) => g.1.push(c.positions[v as usize]),
            None => groups.push((l, vec![c.positions[v as usize]])),
        }
    }
    let rim: Vec<DVec3> = section.regions[region]
        .loops
        .iter()
        .flat_map(|&l| section.loops[l].iter().map(|&p| section.points[p as usize]))
        .collect();
    let knot_label = labels[knot_vertex];
    let (mut worst, mut knot_after) = (if score { 0.0f64 } else { f64::NAN }, 0.0);
    for (label, pts) in &groups {
        if !score && *label != knot_label {
            continue;
        }
        let mut pts = pts.clone();
        pts.extend_from_slice(&rim);
        if pts.len() < 4 {
            continue;
        }
        // The knot is the last sampled point of its group, before the rim.
        let probe = pts.len() - rim.len() - 1;
        let (hull_volume, along) = probe_concavity(&pts, probe, knot_normal).unwrap_or_default();
        if score && hull_volume > 0.0 {
            let volume = volumes.iter().find(|v| v.0 == *label).map_or(0.0, |v| v.1);
            worst = worst.max(1.0 - (volume / hull_volume).clamp(0.0, 1.0));
        }
        if *label == knot_label {
            knot_after = along;
        }
    }
    Some(Candidate {
        section,
        region,
        area,
        score: worst,
        knot_after,
        bulk,
        pieces: groups.len(),
        separates,
    })
}

/// The volume of each virtual piece, by label: the divergence theorem over its triangles (a
/// triangle crossing the cut goes to the piece of its first corner) with the reference point on the
/// cut plane, so the caps contribute nothing. Enough to tell slivers from parts. The reference is
/// the mean of the crossing points: the error of a crossing triangle grows with its distance from
/// the reference, and a point such as the plane's foot from the origin would make the estimate
/// change when the model is moved.
fn piece_volumes(c: &Component, labels: &[u32], s: &Section) -> Vec<(u32, f64)> {
    let o = if s.points.is_empty() {
        s.plane.normal * s.plane.offset
    } else {
        s.points.iter().copied().sum::<DVec3>() / s.points.len() as f64
    };
    let mut by_label: Vec<(u32, f64)> = Vec::new();
    for t in &c.triangles {
        let [a, b, d] = t.map(|v| c.positions[v as usize] - o);
        let (l, v) = (labels[t[0] as usize], a.dot(b.cross(d)) / 6.0);
        match by_label.iter_mut().find(|e| e.0 == l) {
            Some(e) => e.1 += v,
            None => by_label.push((l, v)),
        }
    }
    by_label
}

/// The piece each vertex would fall in if `region` were cut: vertices join along every edge except
/// those crossing the region's loops, and each side's cap joins all the vertices it touches.
fn virtual_pieces(c: &Component, edges: &Edges, s: &Section, region: usize) -> Vec<u32> {
    let chosen: Vec<bool> = (0..s.loops.len())
        .map(|l| s.regions[region].loops.contains(&l))
        .collect();
    let mut uf = UnionFind::new(c.positions.len());
    let (mut neg, mut pos): (Option<u32>, Option<u32>) = (None, None);
    for (i, e) in edges.edges.iter().enumerate() {
        let p = s.edge_point[i];
        if p == u32::MAX || !chosen[s.point_loop[p as usize] as usize] {
            uf.union(e.a, e.b);
            continue;
        }
        for v in [e.a, e.b] {
            let rep = if s.positive[v as usize] {
                &mut pos
            } else {
                &mut neg
            };
            match *rep {
                Some(r) => uf.union(r, v),
                None => *rep = Some(v),
            }
        }
    }
    (0..c.positions.len() as u32).map(|v| uf.find(v)).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cube_directions_are_unit_distinct_and_closed_under_axis_flips() {
        let d: Vec<DVec3> = cube_directions().collect();
        assert_eq!(d.len(), 13);
        assert!(d.iter().all(|v| (v.length() - 1.0).abs() < 1e-12));
        for v in &d {
            let flipped = DVec3::new(-v.x, v.y, v.z);
            assert!(
                d.iter().any(|w| w.dot(flipped).abs() > 1.0 - 1e-12),
                "{v} flipped is missing"
            );
        }
    }
}
