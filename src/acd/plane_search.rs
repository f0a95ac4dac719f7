//! Choosing the cut that resolves a component's knot (its most concave vertex).
//!
//! Candidates are planes through or near the knot, with normals along the component's principal
//! directions, the principal directions of the surface around the knot (the limb axis there), and
//! directions lying in the plane of the hull facet over the knot's pocket. Each candidate is scored
//! by the concavity the resulting pieces keep (the criterion of ACD, Lien & Amato 2008, and of
//! CoACD's plane search, Wei et al. 2022, §5), evaluated without building the pieces: the
//! pieces are found by a search over the vertices that does not cross the chosen loops,
//! and their concavity is measured on a fixed sample of their vertices. Only the winner is cut.
//!
//! A cut resolves the knot when the knot's concavity in its piece at least halves; for a plane
//! through the knot, also its depth in the pieces across the cut, since its pocket lies on both
//! sides (a slanted cut through the crotch puts the knot on the rim of one leg and leaves the
//! pocket beside the other). A plane may cut, with the region nearest the knot, the next nearest
//! when that bounds the same pocket: both legs just below the crotch, each leg's cap an opening of
//! its own. Its area, for the narrowest-neck rule, is then its larger region's.

use super::component::Component;
use super::measure::probe_concavity;
use super::pieces::{virtual_pieces, Handles, Links};
use super::section::{Plane, Section};
use crate::hull::convex_hull_estimate;
use crate::mesh::pca::principal_axes;
use crate::mesh::topology::Edges;
use glam::DVec3;
use rayon::prelude::*;
use std::sync::{Arc, OnceLock};

/// A plane's second-nearest region to the knot is also a candidate to cut with the nearest one
/// when its boundary passes within this multiple of the knot's concavity of the knot: the two then
/// bound one pocket (both legs just below the crotch), and cutting either alone leaves the pocket
/// beside the other.
const SIBLING_REACH: f64 = 2.0;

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
    /// The regions of the section to cut: the one through the knot, and the one beside it when
    /// the two meet at the knot (both legs below the crotch).
    pub regions: Vec<usize>,
    /// The largest region's area.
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

/// How many of the best candidates a cut is attempted with ([`super::tree`]); [`Planes::every`]
/// ranks only that many.
pub const TRIED: usize = 8;

/// The candidate planes around a knot, with their cross-sections (each found once, and shared by
/// the goals at one knot through [`Planes::for_goal`]) and what has been assessed of them (each
/// plane at most once, and its score only when a ranking needs it), so that [`Planes::narrowest`]
/// and [`Planes::every`] share the work.
///
/// The plane through the knot itself passes through vertices and is moved off them
/// ([`Section::new`]), to one side or the other: both sides are candidates (at an inner corner they
/// are different cuts). The other normals point away from the component's centroid, so that a
/// direction's sign does not matter and a rotated component is cut the same way. Planes are kept
/// in order of their cross-section area through the knot, then of their distance from it.
pub struct Planes<'a> {
    search: Search<'a>,
    /// The planes laid (those whose cross-section could be found), with their cross-sections, in
    /// the order laid, and whether each was laid through the knot.
    laid: Vec<(Arc<Section>, bool)>,
    /// The component's edges around each vertex, if its edges connect all its vertices.
    links: Option<Links>,
    /// For [`Goal::OpenHandle`], the component's handle cycles, with `links`.
    handles: Option<Handles>,
    sample: Vec<u32>,
    planes: Vec<Examined>,
    /// The area scale of [`by_area_then_nearness`].
    scale: f64,
}

/// One candidate cut: its plane's cross-section, the regions it cuts (the one through the knot
/// first), the largest of their areas, and its assessment once made.
struct Examined {
    section: Arc<Section>,
    regions: Vec<usize>,
    area: f64,
    /// The plane was laid through the knot (and moved off the vertices by a hair).
    through: bool,
    assessed: OnceLock<Assessed>,
}

impl<'a> Planes<'a> {
    /// The planes of `search` (see [`Planes`]) whose cross-section has a region near the knot.
    pub fn new(search: Search<'a>) -> Planes<'a> {
        let Search {
            component: c,
            edges,
            knot: knot_vertex,
            eps,
            ..
        } = search;
        let knot = c.positions[knot_vertex];
        let extent = crate::mesh::pca::oriented_diagonal(&c.positions);
        let centre = c.centroid();
        let mut planes = Vec::new();
        for n in directions(c, knot_vertex, extent) {
            let n = if n.dot(centre - knot) > 0.0 { -n } else { n };
            planes.push((Plane::through(knot, n), true));
            planes.push((Plane::through(knot, -n), true));
            for o in [0.5, -0.5, 1.0, -1.0, 2.0, -2.0] {
                planes.push((Plane::through(knot + n * (o * 0.02 * extent), n), false));
            }
        }
        let laid = planes
            .par_iter()
            .filter_map(|&(plane, through)| {
                let section = Section::new(c, edges, plane, eps).ok()?;
                Some((Arc::new(section), through))
            })
            .collect();
        let links = Links::new(c.positions.len(), edges).filter(Links::connected);
        Planes::from_laid(search, laid, links)
    }

    /// The same planes for `search`, another goal at the same knot of the same component: their
    /// cross-sections are not found again.
    pub fn for_goal(self, search: Search<'a>) -> Planes<'a> {
        debug_assert!(std::ptr::eq(search.component, self.search.component));
        debug_assert_eq!(search.knot, self.search.knot);
        Planes::from_laid(search, self.laid, self.links)
    }

    /// The knot the planes were laid at.
    pub fn knot(&self) -> usize {
        self.search.knot
    }

    /// The planes `laid` for `search` (the cuts of each: its region nearest the knot, and for
    /// [`Goal::Resolve`] also with the one beside it), ordered by area then nearness.
    fn from_laid(
        search: Search<'a>,
        laid: Vec<(Arc<Section>, bool)>,
        links: Option<Links>,
    ) -> Self {
        let knot = search.component.positions[search.knot];
        let reach = SIBLING_REACH * search.concavity;
        let mut examined: Vec<Examined> = laid
            .par_iter()
            .flat_map_iter(|(section, through)| {
                let near = section.regions_by_nearness(knot);
                let mut sets: Vec<Vec<usize>> =
                    near.first().map(|r| vec![r.0]).into_iter().collect();
                if let Some(&(beside, d)) = near.get(1) {
                    if search.goal == Goal::Resolve && d <= reach {
                        sets.push(vec![near[0].0, beside]);
                    }
                }
                sets.into_iter()
                    .map(|regions| Examined {
                        section: Arc::clone(section),
                        area: (regions.iter())
                            .map(|&k| section.regions[k].area)
                            .fold(0.0, f64::max),
                        regions,
                        through: *through,
                        assessed: OnceLock::new(),
                    })
                    .collect::<Vec<_>>()
            })
            .collect();
        let scale = examined.iter().map(|e| e.area).fold(0.0, f64::max);
        let order = by_area_then_nearness(scale);
        examined.sort_by(|a, b| {
            order(
                (a.area, a.section.plane.signed(knot)),
                (b.area, b.section.plane.signed(knot)),
            )
        });
        let handles = (links.as_ref())
            .filter(|_| search.goal == Goal::OpenHandle)
            .map(|l| Handles::new(l, search.edges));
        Planes {
            search,
            laid,
            links,
            handles,
            sample: sample_vertices(search.component.positions.len()),
            planes: examined,
            scale,
        }
    }

    /// Whether plane `i` surely leaves two pieces (so cannot open a handle): it cuts one loop,
    /// which crosses every handle cycle an even number of times ([`Handles::opened_by`]).
    fn leaves_two(&self, i: usize) -> bool {
        let (Some(handles), e) = (&self.handles, &self.planes[i]) else {
            return false;
        };
        let (&[region], s) = (&e.regions[..], &e.section) else {
            return false;
        };
        let &[l] = &s.regions[region].loops[..] else {
            return false;
        };
        let crossed: Vec<u32> = s.loops[l]
            .iter()
            .map(|&p| s.point_edge[p as usize])
            .collect();
        !handles.opened_by(self.search.edges, &crossed)
    }

    /// The assessment of plane `i`, made on first use.
    fn assessed(&self, i: usize) -> &Assessed {
        let e = &self.planes[i];
        e.assessed.get_or_init(|| {
            let labels = match (&self.links, &e.regions[..]) {
                (Some(links), &[region]) => links.pieces(self.search.edges, &e.section, region),
                _ => virtual_pieces(
                    self.search.component,
                    self.search.edges,
                    &e.section,
                    &e.regions,
                ),
            };
            assess(
                &self.search,
                &e.section,
                &e.regions,
                &labels,
                &self.sample,
                e.through,
            )
        })
    }

    /// Whether plane `i` is a good cut: it leaves no sliver and achieves the goal.
    fn good(&self, i: usize) -> bool {
        if self.search.goal == Goal::OpenHandle && self.leaves_two(i) {
            return false;
        }
        let k = self.assessed(i);
        k.bulk >= MIN_BULK
            && match self.search.goal {
                Goal::Resolve => k.knot().0 <= RESOLVED * self.search.concavity,
                Goal::OpenHandle => k.pieces == 1,
                Goal::Separate { .. } => k.separates,
            }
    }

    /// Assesses planes `i` in parallel (those not assessed yet, nor known to leave two pieces
    /// when a handle is to be opened), with the hull of the knot's piece where [`Planes::good`]
    /// needs it.
    fn assess_all(&self, i: &[usize]) {
        i.par_iter().for_each(|&i| {
            if self.search.goal == Goal::OpenHandle && self.leaves_two(i) {
                return;
            }
            let k = self.assessed(i);
            if k.bulk >= MIN_BULK && self.search.goal == Goal::Resolve {
                k.knot();
            }
        });
    }

    /// Scores planes `i` in parallel (those not scored yet).
    fn score_all(&self, i: &[usize]) {
        i.par_iter().for_each(|&i| {
            self.assessed(i).score();
        });
    }

    fn candidate(&self, i: usize) -> Candidate {
        let (e, k) = (&self.planes[i], self.assessed(i));
        Candidate {
            section: (*e.section).clone(),
            regions: e.regions.clone(),
            area: e.area,
            score: k.score.get().copied().unwrap_or(f64::NAN),
            knot_after: k.knot().0,
            bulk: k.bulk,
            pieces: k.pieces,
            separates: k.separates,
        }
    }

    /// The narrowest good cuts (the narrowest neck through the knot, as the minima rule asks:
    /// Hoffman & Richards 1984, the paper's [20]): those within [`NARROW`] times the least
    /// cross-section area of a good cut, the nearest to the knot first, then (for equal distances)
    /// the one whose pieces are most nearly convex (the criterion of CoACD's plane search, Wei et
    /// al. 2022). Planes are taken in order of area, [`BATCH`] at a time, until one is good and
    /// the areas pass [`NARROW`] times its area, so hulls are built for a handful of planes only:
    /// within a batch, a few at a time (as many as there are threads), and none wider than that
    /// limit (it could neither be among the narrowest nor lower the limit). Empty when no plane
    /// is good.
    pub fn narrowest(&self) -> Vec<Candidate> {
        let mut found: Vec<usize> = Vec::new();
        let mut limit = f64::INFINITY;
        let all: Vec<usize> = (0..self.planes.len()).collect();
        for batch in all.chunks(BATCH) {
            if self.planes[batch[0]].area > limit {
                break;
            }
            for part in batch.chunks(together()) {
                let open: Vec<usize> = part
                    .iter()
                    .copied()
                    .filter(|&i| self.planes[i].area <= limit)
                    .collect();
                self.assess_all(&open);
                let good: Vec<usize> = open.into_iter().filter(|&i| self.good(i)).collect();
                if let Some(least) = good.iter().map(|&i| self.planes[i].area).reduce(f64::min) {
                    limit = limit.min(NARROW * least);
                }
                found.extend(good);
            }
        }
        found.retain(|&i| self.planes[i].area <= limit);
        if found.len() > 1 {
            self.score_all(&found);
        }
        let knot = self.search.component.positions[self.search.knot];
        let order = by_area_then_nearness(self.scale);
        let mut found: Vec<Candidate> = found.into_iter().map(|i| self.candidate(i)).collect();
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
        found
    }

    /// The best [`TRIED`] of every plane: the good cuts by increasing cross-section area, then the
    /// others that leave no sliver, then the rest, each by the largest concavity its pieces keep
    /// (1 − convexity, paper Eq. 4, the hulls taken over the sampled vertices); ties in plane
    /// order. Planes are assessed in order of area only until [`TRIED`] good cuts are found, and
    /// a plane is scored only while its knot's piece alone leaves it a chance to be among the best.
    pub fn every(&self) -> Vec<Candidate> {
        let n = self.planes.len();
        let mut by_area: Vec<usize> = (0..n).collect();
        by_area.sort_by(|&a, &b| self.planes[a].area.total_cmp(&self.planes[b].area));
        let mut best: Vec<usize> = Vec::new();
        for batch in by_area.chunks(together()) {
            self.assess_all(batch);
            best.extend(batch.iter().copied().filter(|&i| self.good(i)));
            if best.len() >= TRIED {
                break;
            }
        }
        best.truncate(TRIED);
        for bulky in [true, false] {
            let want = TRIED - best.len();
            if want == 0 {
                break;
            }
            let class: Vec<usize> = (0..n)
                .filter(|&i| !self.good(i) && (self.assessed(i).bulk >= MIN_BULK) == bulky)
                .collect();
            best.extend(self.least_scores(class, want));
        }
        best.into_iter().map(|i| self.candidate(i)).collect()
    }

    /// Of planes `class` (assessed, in plane order), the `want` of least score, ties in plane
    /// order, in that order. Planes are scored in order of the lower bound their knot's piece
    /// gives, until that bound exceeds the `want`-th least score found.
    fn least_scores(&self, mut class: Vec<usize>, want: usize) -> Vec<usize> {
        class.par_iter().for_each(|&i| {
            self.assessed(i).knot();
        });
        let key = |i: usize| (self.assessed(i).score_at_least(), i);
        class.sort_by(|&a, &b| {
            let (ka, kb) = (key(a), key(b));
            ka.0.total_cmp(&kb.0).then(ka.1.cmp(&kb.1))
        });
        let by_score = |a: &usize, b: &usize| {
            let (sa, sb) = (self.assessed(*a).score(), self.assessed(*b).score());
            sa.total_cmp(&sb).then(a.cmp(b))
        };
        let mut scored: Vec<usize> = Vec::new();
        for batch in class.chunks(together()) {
            if scored.len() >= want {
                let worst = self.assessed(scored[want - 1]).score();
                if key(batch[0]).0.total_cmp(&worst).is_gt() {
                    break;
                }
            }
            self.score_all(batch);
            scored.extend_from_slice(batch);
            scored.sort_by(by_score);
        }
        scored.truncate(want);
        scored
    }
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

/// Planes taken together in order of cross-section area by [`Planes::narrowest`] (its result
/// depends on it).
const BATCH: usize = 6;

/// How many planes are assessed or scored at once (in parallel): one per thread. Results do not
/// depend on it; only how many planes are assessed in vain does.
fn together() -> usize {
    rayon::current_num_threads().max(1)
}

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
pub(super) fn cube_directions() -> impl Iterator<Item = DVec3> {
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

/// What cutting a plane's region through the knot would leave.
struct Assessed {
    /// The smallest piece's volume over area^1.5.
    bulk: f64,
    /// How many pieces.
    pieces: usize,
    /// For [`Goal::Separate`]: the two sides end in different pieces.
    separates: bool,
    /// The knot's piece: its volume, its sampled vertices with the rim, and the knot's index
    /// among them; `None` when they are fewer than 4.
    knot_piece: Option<(f64, Vec<DVec3>, usize)>,
    /// The face normal the knot's concavity is measured along, if any.
    knot_normal: Option<DVec3>,
    /// The knot's concavity in its piece and 1 − convexity of that piece (when its hull has
    /// volume), once computed.
    knot: OnceLock<(f64, Option<f64>)>,
    /// Where the knot is, when the plane runs through it: the pocket around it lies on both sides
    /// of the cut, so it must be resolved in the pieces across the cut too.
    across: Option<DVec3>,
    /// Every other piece.
    others: Vec<Other>,
    /// The largest 1 − convexity among the pieces, once computed.
    score: OnceLock<f64>,
}

/// A piece of a candidate cut other than the knot's.
struct Other {
    /// Its volume.
    volume: f64,
    /// Its sampled vertices with the rim (at least 4 points).
    points: Vec<DVec3>,
    /// The volume of their hull and the depth in it of [`Assessed::across`] (0 without one),
    /// once computed (so [`Other::hull`] is always given the assessment's `across`).
    hull: OnceLock<(f64, f64)>,
}

impl Other {
    /// The volume of the piece's hull, and how deep `knot` lies in it: its distance to the hull's
    /// surface, 0 outside it or without a knot. (Not along the knot's face normal, as its own
    /// piece measures it: across the cut the knot is on the rim, where that ray can run along the
    /// piece's side.)
    fn hull(&self, knot: Option<DVec3>) -> (f64, f64) {
        *self.hull.get_or_init(|| {
            let Ok(hull) = convex_hull_estimate(&self.points) else {
                return (0.0, 0.0);
            };
            let depth = match knot {
                Some(p) if hull.contains(p) => hull.surface_distance(p),
                _ => 0.0,
            };
            (hull.volume(), depth)
        })
    }
}

impl Assessed {
    /// The largest 1 − convexity (paper Eq. 4) among the pieces, their hulls taken over their
    /// sampled vertices and the rim; 0 when no hull has volume.
    fn score(&self) -> f64 {
        *self.score.get_or_init(|| {
            let terms = self.others.iter().filter_map(|o| {
                let hull_volume = o.hull(self.across).0;
                (hull_volume > 0.0).then(|| 1.0 - (o.volume / hull_volume).clamp(0.0, 1.0))
            });
            terms.fold(self.score_at_least(), f64::max)
        })
    }

    /// A lower bound of [`Assessed::score`] known without building the other pieces' hulls.
    fn score_at_least(&self) -> f64 {
        self.knot().1.map_or(0.0, |t| t.max(0.0))
    }

    /// The knot's concavity in its piece (0 when the piece has fewer than 4 sampled points),
    /// or when the plane runs through the knot the greatest of that and its depths in the pieces
    /// across the cut; and 1 − convexity of the knot's piece when its hull (over the sampled
    /// vertices and the rim) has volume.
    fn knot(&self) -> (f64, Option<f64>) {
        *self.knot.get_or_init(|| {
            let across = || match self.across {
                None => 0.0,
                Some(knot) => self
                    .others
                    .iter()
                    .map(|o| o.hull(Some(knot)).1)
                    .fold(0.0, f64::max),
            };
            let Some((volume, pts, probe)) = &self.knot_piece else {
                return (across(), None);
            };
            let (hull_volume, along) =
                probe_concavity(pts, *probe, self.knot_normal).unwrap_or_default();
            let term = (hull_volume > 0.0).then(|| 1.0 - (volume / hull_volume).clamp(0.0, 1.0));
            (along.max(across()), term)
        })
    }
}

/// Examines one cut: the pieces cutting regions `regions` of its section would leave (vertex `v`
/// falling in piece `labels[v]`), their bulk, and the pieces' sampled vertices with the rims they
/// touch, whose hulls [`Assessed::knot`] and [`Assessed::score`] build when asked.
fn assess(
    search: &Search,
    section: &Section,
    regions: &[usize],
    labels: &[u32],
    sample: &[u32],
    through: bool,
) -> Assessed {
    let Search {
        component: c,
        knot: knot_vertex,
        knot_normal,
        goal,
        ..
    } = *search;
    let area = regions
        .iter()
        .map(|&r| section.regions[r].area)
        .fold(0.0, f64::max);
    let separates = match goal {
        Goal::Separate { a, b } => labels[a as usize] != labels[b as usize],
        _ => false,
    };
    let volumes = piece_volumes(c, labels, section);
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
    // Each region's rim, with the pieces it bounds; one region's rim bounds every piece (both
    // sides), so its pieces are not looked up.
    let rims: Vec<(Vec<DVec3>, Option<Vec<u32>>)> = regions
        .iter()
        .map(|&r| {
            let points = section.regions[r]
                .loops
                .iter()
                .flat_map(|&l| section.loops[l].iter());
            let rim = points
                .clone()
                .map(|&p| section.points[p as usize])
                .collect();
            let sides = (regions.len() > 1).then(|| {
                let mut sides: Vec<u32> = points
                    .flat_map(|&p| {
                        let e = &search.edges.edges[section.point_edge[p as usize] as usize];
                        [labels[e.a as usize], labels[e.b as usize]]
                    })
                    .collect();
                sides.sort_unstable();
                sides.dedup();
                sides
            });
            (rim, sides)
        })
        .collect();
    let knot_label = labels[knot_vertex];
    let pieces = groups.len();
    let volume_of = |label: u32| volumes.iter().find(|v| v.0 == label).map_or(0.0, |v| v.1);
    let (mut knot_piece, mut others) = (None, Vec::new());
    for (label, mut pts) in groups {
        // The knot is the last sampled point of its group, before the rims.
        let probe = pts.len() - 1;
        for (rim, sides) in &rims {
            if sides.as_ref().is_none_or(|s| s.contains(&label)) {
                pts.extend_from_slice(rim);
            }
        }
        if pts.len() < 4 {
            continue;
        }
        if label == knot_label {
            knot_piece = Some((volume_of(label), pts, probe));
        } else {
            others.push(Other {
                volume: volume_of(label),
                points: pts,
                hull: OnceLock::new(),
            });
        }
    }
    Assessed {
        bulk,
        pieces,
        separates,
        knot_piece,
        knot_normal,
        knot: OnceLock::new(),
        across: through.then(|| c.positions[knot_vertex]),
        others,
        score: OnceLock::new(),
    }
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
