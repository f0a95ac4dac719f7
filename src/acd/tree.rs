//! The decomposition tree: every component with its parent and children, so a caller can stop at
//! any node and every level of refinement is kept (paper §4: each recursion of SSS refines one
//! component; multi-resolution skeletons read the tree level by level).

use super::component::{Component, NO_ORIGIN, SURFACE};
use super::cut::cut;
use super::measure::{measure_with_hull, HullShape, Measure};
use super::plane_search::{Candidate, Goal, Planes, Search, MIN_BULK, TRIED};
use super::section::Plane;
use crate::error::{Error, Result};
use crate::mesh::geodesic::EdgeGraph;
use crate::mesh::topology;
use glam::DVec3;
use rayon::prelude::*;
use std::borrow::Cow;

/// One node of the tree: a component and what is known of it.
#[derive(Clone, Debug)]
pub struct Part {
    /// The parent part; `None` for the root (the whole solid or one free-floating shell of it).
    pub parent: Option<usize>,
    /// The parts it was cut into; empty for a leaf.
    pub children: Vec<usize>,
    /// Cuts between it and its root.
    pub depth: usize,
    /// The closed mesh.
    pub component: Component,
    /// Volume, hull volume, concavity and knot.
    pub measure: Measure,
    /// Its convex hull.
    pub hull: HullShape,
    /// Its edges while it is a leaf (cutting it and extracting its local skeleton need them);
    /// dropped once it is cut.
    pub edges: topology::Edges,
    /// Genus of the closed surface.
    pub genus: u32,
    /// The cut that split it, once split.
    pub cut: Option<Cut>,
}

/// The tag of the caps of the first region of a cut found but not made yet
/// ([`Decomposition::plan_split`]), the next region's one less: no opening has such an id
/// ([`super::component::SURFACE`] is `u32::MAX`).
const PLANNED: u32 = u32::MAX - 1;

/// The tag of the caps of region `k` of a planned cut.
fn planned(k: usize) -> u32 {
    PLANNED - k as u32
}

/// The region `k` whose caps tag `t` marks ([`planned`]) in a planned cut of `regions` regions;
/// `None` for the surface and for the openings of earlier cuts.
fn planned_region(t: u32, regions: usize) -> Option<u32> {
    PLANNED.checked_sub(t).filter(|&k| (k as usize) < regions)
}

/// A cut of a part found by [`Decomposition::plan_split`]: its plane, and its pieces with their
/// facts (caps tagged [`PLANNED`] until the cut is made).
#[derive(Clone, Debug)]
pub struct PlannedSplit {
    part: usize,
    plane: Plane,
    /// How many regions it cuts (each an opening).
    regions: usize,
    pieces: Vec<(Component, Facts)>,
}

/// What a part keeps of its component, found once when it is made.
#[derive(Clone, Debug)]
struct Facts {
    measure: Measure,
    hull: HullShape,
    edges: topology::Edges,
}

impl Facts {
    fn of(c: &Component) -> Result<Facts> {
        let (measure, hull) = measure_with_hull(c)?;
        let edges = topology::edges(&c.triangles);
        Ok(Facts {
            measure,
            hull,
            edges,
        })
    }
}

/// A cut made in a part: its plane and the openings it created (one per region it cut).
#[derive(Clone, Debug, PartialEq)]
pub struct Cut {
    /// The cutting plane; the openings' caps lie in it.
    pub plane: Plane,
    /// The ids of the openings (the tags of their cap triangles).
    pub openings: std::ops::Range<u32>,
}

/// A hierarchical decomposition of a solid.
#[derive(Clone, Debug, Default)]
pub struct Decomposition {
    /// Every part ever made; roots first.
    pub parts: Vec<Part>,
    /// The plane of each opening, by opening id.
    pub opening_planes: Vec<Plane>,
    /// Length of the solid's bounding-box diagonal: concavities are compared relative to it.
    pub diagonal: f64,
    /// Vertex count of the solid (origins of components index it).
    pub solid_vertices: usize,
    /// Cuts that would leave a piece whose oriented diagonal is shorter than this are not made
    /// (SSS sets its minimum link length: such a crumb could not hold a bone). 0 by default.
    pub min_piece: f64,
}

impl Decomposition {
    /// The centre of mass (uniform density) of the parts `parts`: their centroids weighted by
    /// their volumes; their mean position when they have no volume.
    pub fn centre_of_mass(&self, parts: &[usize]) -> DVec3 {
        let (mut sum, mut mass) = (DVec3::ZERO, 0.0);
        for &p in parts {
            let v = self.parts[p].measure.volume.max(0.0);
            sum += self.parts[p].component.centroid() * v;
            mass += v;
        }
        if mass > 0.0 {
            sum / mass
        } else {
            let n = parts.len().max(1) as f64;
            parts
                .iter()
                .map(|&p| self.parts[p].component.centroid())
                .sum::<DVec3>()
                / n
        }
    }

    /// A decomposition with one root part per shell of `roots` (closed, oriented components of one
    /// solid whose vertices are numbered together), none cut yet.
    pub fn new(
        roots: Vec<Component>,
        diagonal: f64,
        solid_vertices: usize,
    ) -> Result<Decomposition> {
        let mut d = Decomposition {
            parts: Vec::new(),
            opening_planes: Vec::new(),
            diagonal,
            solid_vertices,
            min_piece: 0.0,
        };
        for c in roots {
            d.push(c, None)?;
        }
        Ok(d)
    }

    fn push(&mut self, component: Component, parent: Option<usize>) -> Result<usize> {
        let facts = Facts::of(&component)?;
        self.push_measured(component, facts, parent)
    }

    /// Adds `component` (of facts `facts`) as a child of `parent`.
    fn push_measured(
        &mut self,
        component: Component,
        Facts {
            measure,
            hull,
            edges,
        }: Facts,
        parent: Option<usize>,
    ) -> Result<usize> {
        let genus = component.genus_with(&edges);
        let depth = parent.map_or(0, |p| self.parts[p].depth + 1);
        self.parts.push(Part {
            parent,
            children: Vec::new(),
            depth,
            component,
            measure,
            hull,
            edges,
            genus,
            cut: None,
        });
        Ok(self.parts.len() - 1)
    }

    /// The leaves (parts not cut), in creation order.
    pub fn leaves(&self) -> Vec<usize> {
        (0..self.parts.len())
            .filter(|&i| self.parts[i].children.is_empty())
            .collect()
    }

    /// The edges of part `i`'s component: those it keeps while it is a leaf, found again once it
    /// was cut (an earlier level's local skeleton needs them).
    pub fn part_edges(&self, i: usize) -> Cow<'_, topology::Edges> {
        let part = &self.parts[i];
        match part.children.is_empty() {
            true => Cow::Borrowed(&part.edges),
            false => Cow::Owned(topology::edges(&part.component.triangles)),
        }
    }

    /// concave(C) of part `i` relative to the solid's diagonal.
    pub fn relative_concavity(&self, i: usize) -> f64 {
        self.parts[i].measure.concavity / self.diagonal
    }

    /// Cuts leaf `i` at its knot with the best candidate plane (see [`super::plane_search`]) and
    /// returns the new parts; `Ok(None)` if no candidate cut could be made.
    pub fn split(&mut self, i: usize) -> Result<Option<Vec<usize>>> {
        match self.plan_split(i, false)? {
            Some(planned) => self.make_split(planned).map(Some),
            None => Ok(None),
        }
    }

    /// The cut [`Decomposition::split`] would make in leaf `i`, found without changing the
    /// decomposition, so the cuts of several leaves can be found at once (in parallel): the cut of
    /// one leaf does not depend on another's. `Ok(None)` if no candidate cut could be made.
    /// `whole_openings`: only cuts that leave each of the part's openings (but for slivers of
    /// them) on one piece are made ([`halves_an_opening`]).
    pub fn plan_split(&self, i: usize, whole_openings: bool) -> Result<Option<PlannedSplit>> {
        if !self.parts[i].children.is_empty() {
            return Err(Error::Internal(format!("part {i} is already split")));
        }
        let Some((plane, regions, pieces)) = self.find_cut(i, whole_openings)? else {
            return Ok(None);
        };
        let facts = pieces
            .par_iter()
            .map(Facts::of)
            .collect::<Result<Vec<_>>>()?;
        Ok(Some(PlannedSplit {
            part: i,
            plane,
            regions,
            pieces: pieces.into_iter().zip(facts).collect(),
        }))
    }

    /// Makes a cut found by [`Decomposition::plan_split`]: its caps get the next opening id, and
    /// its pieces become the part's children, which are returned.
    pub fn make_split(&mut self, split: PlannedSplit) -> Result<Vec<usize>> {
        let PlannedSplit {
            part: i,
            plane,
            regions,
            pieces,
        } = split;
        if !self.parts[i].children.is_empty() {
            return Err(Error::Internal(format!("part {i} is already split")));
        }
        let first = self.opening_planes.len() as u32;
        self.opening_planes
            .extend(std::iter::repeat_n(plane, regions));
        self.parts[i].cut = Some(Cut {
            plane,
            openings: first..first + regions as u32,
        });
        self.parts[i].edges = topology::Edges::default();
        let mut ids = Vec::with_capacity(pieces.len());
        for (mut piece, facts) in pieces {
            for t in piece.tags.iter_mut() {
                if let Some(k) = planned_region(*t, regions) {
                    *t = first + k;
                }
            }
            ids.push(self.push_measured(piece, facts, Some(i))?);
        }
        self.parts[i].children = ids.clone();
        Ok(ids)
    }

    /// The cut of part `i`, how many regions it cuts and its pieces (caps tagged [`planned`]), if
    /// one can be made. A handle is opened where a cut does that (at the knot, or at another
    /// pocket where that cut is much narrower: [`ELSEWHERE`]), an opened ring separated where it
    /// is narrowest ([`ring_knots`]); otherwise (and for any other part) the knot is resolved, by
    /// the best cut there is; failing that, the next deepest pockets. `whole_openings` as for
    /// [`Decomposition::plan_split`].
    fn find_cut(&self, i: usize, whole_openings: bool) -> Result<Option<FoundCut>> {
        let c = &self.parts[i].component;
        let edges = &self.parts[i].edges;
        let eps = 1e-9 * self.diagonal;
        let m = self.parts[i].measure;
        let mut goals = Vec::with_capacity(2);
        if self.parts[i].genus > 0 {
            goals.push((Goal::OpenHandle, m.knot_vertex, m.knot_normal));
        } else if let Some((a, b)) = self.self_opening(i) {
            goals.push((Goal::Separate { a, b }, self.farthest_from_caps(i), None));
        }
        goals.push((Goal::Resolve, m.knot_vertex, m.knot_normal));
        let search = |goal, knot, knot_normal, concavity| Search {
            component: c,
            edges,
            knot,
            knot_normal,
            concavity,
            goal,
            eps,
        };
        // The cut and the area of its (largest) region; `first` the cut alone.
        let sized = |s: &Search, list| first_cut(s, list, self.min_piece, whole_openings);
        let first = |s: &Search, list| sized(s, list).map(|(found, _)| found);
        // The narrowest cut for `goal` at another knot, with its area.
        let narrowest_at = |goal, knot, concavity| {
            let s = search(goal, knot, None, concavity);
            sized(&s, Planes::new(s).narrowest())
        };
        // The goals at one knot share its planes.
        let mut previous: Option<Planes> = None;
        for (goal, knot, knot_normal) in goals {
            let s = search(goal, knot, knot_normal, m.concavity);
            let planes = match previous.take() {
                Some(planes) if planes.knot() == knot => planes.for_goal(s),
                _ => Planes::new(s),
            };
            let planes = previous.insert(planes);
            let narrowest = planes.narrowest();
            if let Goal::Separate { a, b } = goal {
                // The ring is cut where it is narrowest: near the vertex farthest from its caps or
                // at one of the knots along it; where they are about as narrow (a torus), the
                // first of them, so that the cut does not wander with noise.
                let along = ring_knots(c, edges, a as usize, b as usize).into_iter();
                let found: Vec<(_, f64)> = (sized(&s, narrowest).into_iter())
                    .chain(along.filter_map(|k| narrowest_at(goal, k, m.concavity)))
                    .collect();
                let least = found.iter().map(|f| f.1).fold(f64::INFINITY, f64::min);
                if let Some((found, _)) = found.into_iter().find(|f| f.1 <= NARROWER * least) {
                    return Ok(Some(found));
                }
                continue;
            }
            if goal == Goal::OpenHandle {
                // A handle is cut only where the cut opens it, a ring (above) only where it is
                // separated; when no plane does, the knot is resolved instead (the next goal).
                // The knot's opening cut may run through the whole body (its midplane, leaving
                // one piece held by the handle's bridge, which the next round halves lengthwise):
                // a cut at another pocket that opens the handle through less than [`ELSEWHERE`]
                // of that cross-section is made instead.
                let Some((at_knot, area)) = sized(&s, narrowest) else {
                    continue;
                };
                let elsewhere = (other_knots(c, m.knot_vertex, m.concavity)?.into_iter())
                    .filter_map(|(k, concavity)| narrowest_at(goal, k, concavity))
                    .min_by(|a, b| a.1.total_cmp(&b.1))
                    .filter(|other| other.1 <= ELSEWHERE * area);
                return Ok(Some(elsewhere.map_or(at_knot, |(found, _)| found)));
            }
            // The narrowest good cuts, and when none can be made, the best of every plane.
            if let Some(found) = first(&s, narrowest) {
                return Ok(Some(found));
            }
            if let Some(found) = first(&s, planes.every()) {
                return Ok(Some(found));
            }
        }
        // When nothing resolves the knot, the next deepest pockets elsewhere are tried: a knot
        // that no plane can resolve (a crease between two bulges) must not keep the part from
        // being cut where it can be.
        for (knot, concavity) in other_knots(c, m.knot_vertex, m.concavity)? {
            if let Some((found, _)) = narrowest_at(Goal::Resolve, knot, concavity) {
                return Ok(Some(found));
            }
        }
        Ok(None)
    }

    /// The vertex of part `i` farthest from its caps' centroid: the first place tried for cutting
    /// an opened ring into two arcs.
    fn farthest_from_caps(&self, i: usize) -> usize {
        let c = &self.parts[i].component;
        let caps: Vec<DVec3> = (0..c.triangles.len())
            .filter(|&t| c.tags[t] != super::component::SURFACE)
            .flat_map(|t| c.triangles[t].map(|v| c.positions[v as usize]))
            .collect();
        let centre = caps.iter().copied().sum::<DVec3>() / caps.len().max(1) as f64;
        (0..c.positions.len())
            .max_by(|&a, &b| {
                c.positions[a]
                    .distance(centre)
                    .total_cmp(&c.positions[b].distance(centre))
            })
            .unwrap_or(0)
    }

    /// For every vertex of the solid, the leaf that holds it.
    pub fn leaf_of_solid_vertex(&self) -> Vec<u32> {
        let mut out = vec![u32::MAX; self.solid_vertices];
        for leaf in self.leaves() {
            for &o in &self.parts[leaf].component.origins {
                if o != NO_ORIGIN {
                    out[o as usize] = leaf as u32;
                }
            }
        }
        out
    }

    /// Checks the tree: parents and children agree, every solid vertex is in exactly one leaf, the
    /// leaves' volumes add up to the roots' within `1e-6` relative, and every component is closed.
    pub fn validate(&self) -> Result<()> {
        let fail = |m: String| Err(Error::Internal(format!("Decomposition::validate: {m}")));
        for (i, p) in self.parts.iter().enumerate() {
            if p.children.iter().any(|&c| self.parts[c].parent != Some(i)) {
                return fail(format!("part {i}'s children do not name it as parent"));
            }
            p.component.validate()?;
        }
        let mut count = vec![0u32; self.solid_vertices];
        for leaf in self.leaves() {
            for &o in &self.parts[leaf].component.origins {
                if o != NO_ORIGIN {
                    count[o as usize] += 1;
                }
            }
        }
        if let Some(v) = count.iter().position(|&n| n != 1) {
            return fail(format!("solid vertex {v} is in {} leaves", count[v]));
        }
        let roots: f64 = self
            .parts
            .iter()
            .filter(|p| p.parent.is_none())
            .map(|p| p.measure.volume)
            .sum();
        let leaves: f64 = self
            .leaves()
            .iter()
            .map(|&l| self.parts[l].measure.volume)
            .sum();
        if (roots - leaves).abs() > 1e-6 * roots.abs() {
            return fail(format!(
                "leaf volumes sum to {leaves}, the solid's is {roots}"
            ));
        }
        Ok(())
    }
}

/// Options of [`acd`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AcdOptions {
    /// τ: a leaf is done when concave(C) ≤ τ × the solid's diagonal (paper Eq. 2).
    pub concavity: f64,
    /// Stop when this many leaves exist.
    pub max_parts: usize,
}

impl Default for AcdOptions {
    fn default() -> Self {
        AcdOptions {
            concavity: 0.05,
            max_parts: 64,
        }
    }
}

/// ACD_τ (paper Eq. 2): cut the most concave leaf, again and again, until every leaf has concavity
/// at most τ and genus 0, or `max_parts` leaves exist. A leaf that cannot be cut is left as it is.
pub fn acd(d: &mut Decomposition, opts: &AcdOptions) -> Result<()> {
    let mut stuck = vec![false; d.parts.len()];
    loop {
        stuck.resize(d.parts.len(), false);
        let leaves = d.leaves();
        if leaves.len() >= opts.max_parts {
            return Ok(());
        }
        let needs_cut = |&i: &usize| {
            !stuck[i] && (d.relative_concavity(i) > opts.concavity || d.parts[i].genus > 0)
        };
        let next = leaves
            .iter()
            .copied()
            .filter(needs_cut)
            .max_by(|&a, &b| d.relative_concavity(a).total_cmp(&d.relative_concavity(b)));
        let Some(i) = next else {
            return Ok(());
        };
        if d.split(i)?.is_none() {
            stuck[i] = true;
        }
    }
}

/// Whether a cut into `pieces` (the caps of its `regions` regions tagged [`planned`]) runs through
/// one of the part's openings, leaving at least [`HALF_SHARE`] of its area on each of two pieces:
/// the neighbour across that opening then touches both, and the pieces and it make a ring the
/// solid does not have (a bison's rump cut down its middle, through the opening to its chest,
/// gave two spines side by side).
fn halves_an_opening(pieces: &[Component], regions: usize) -> bool {
    // The area of each old opening's caps on each piece.
    let mut areas: Vec<(u32, Vec<f64>)> = Vec::new();
    for (k, piece) in pieces.iter().enumerate() {
        for (tri, &t) in piece.triangles.iter().zip(&piece.tags) {
            if t == SURFACE || planned_region(t, regions).is_some() {
                continue;
            }
            let [a, b, c] = tri.map(|v| piece.positions[v as usize]);
            let area = 0.5 * (b - a).cross(c - a).length();
            match areas.iter_mut().find(|(u, _)| *u == t) {
                Some((_, per)) => per[k] += area,
                None => {
                    let mut per = vec![0.0; pieces.len()];
                    per[k] = area;
                    areas.push((t, per));
                }
            }
        }
    }
    areas.iter().any(|(_, per)| {
        let total: f64 = per.iter().sum();
        per.iter().filter(|&&a| a >= HALF_SHARE * total).count() >= 2
    })
}

/// The share of an opening's area that each of two pieces must get for
/// [`halves_an_opening`].
const HALF_SHARE: f64 = 0.25;

/// A cut found for a part: its plane, how many regions it cuts, and its pieces (the caps of region
/// k tagged [`planned`]`(k)`).
type FoundCut = (Plane, usize, Vec<Component>);

/// The first of the best [`TRIED`] `candidates` of `search` that can be cut and leaves no sliver,
/// no piece shorter than `min_piece` and, if `whole_openings`, no opening halved
/// ([`halves_an_opening`]): its plane, how many regions it cuts, and its pieces (the
/// caps of region k tagged [`planned`]`(k)`); with the area of the largest region it cuts (the
/// only one, but for [`Goal::Resolve`]).
fn first_cut(
    search: &Search,
    candidates: Vec<Candidate>,
    min_piece: f64,
    whole_openings: bool,
) -> Option<(FoundCut, f64)> {
    for cand in candidates.into_iter().take(TRIED) {
        let caps: Vec<(usize, u32)> = (cand.regions.iter().enumerate())
            .map(|(k, &r)| (r, planned(k)))
            .collect();
        let Ok(pieces) = cut(search.component, search.edges, &cand.section, &caps) else {
            continue;
        };
        let sliver = pieces
            .iter()
            .any(|p| p.volume() < MIN_BULK * cand.area.powf(1.5));
        let crumb = min_piece > 0.0
            && pieces
                .iter()
                .any(|p| crate::mesh::pca::oriented_diagonal(&p.positions) < min_piece);
        if pieces.iter().any(|p| p.volume() <= 0.0) || (sliver && cand.bulk >= MIN_BULK) || crumb {
            continue;
        }
        if whole_openings && halves_an_opening(&pieces, caps.len()) {
            continue;
        }
        return Some(((cand.section.plane, caps.len(), pieces), cand.area));
    }
    None
}

/// Where else than near the vertex farthest from its caps an opened ring (vertices `a` and `b` on
/// the two sides of its cap, [`Goal::Separate`]) may be cut: the vertices at [`RING_KNOTS`] of
/// the way along the shortest surface path from `a` to `b`, which runs around the ring, in that
/// order. The farthest vertex can be the end of a branch off the ring (the head, on a ring closed
/// by a hand on a hip), where the only planes that separate the two sides run through the whole
/// body.
fn ring_knots(c: &Component, edges: &topology::Edges, a: usize, b: usize) -> Vec<usize> {
    let path = EdgeGraph::new(&c.positions, edges).shortest_path(a, b);
    let mut along = vec![0.0];
    for w in path.windows(2) {
        along.push(along[along.len() - 1] + c.positions[w[0]].distance(c.positions[w[1]]));
    }
    let length = along.last().copied().unwrap_or(0.0);
    let mut knots: Vec<usize> = Vec::with_capacity(RING_KNOTS.len());
    for f in RING_KNOTS {
        let at = path.get(along.partition_point(|&x| x < f * length));
        knots.extend(at.filter(|k| !knots.contains(k)));
    }
    knots
}

/// A handle is opened at another pocket than the knot ([`other_knots`]) when the cut there crosses
/// less than this share of the area the knot's own opening cut would: the cut is made at the knot
/// (the paper's §4.1) unless it is clearly the wider. (Frankie's proxy at one lattice placement:
/// 0.019 against the body's midplane, 0.139; at the bison's default placement 0.274 against
/// 0.428, which stays at the knot.)
const ELSEWHERE: f64 = 0.5;

/// The fractions of the way around an opened ring where [`ring_knots`] are, the middle first.
const RING_KNOTS: [f64; 5] = [0.5, 0.35, 0.65, 0.2, 0.8];

/// How much wider than the narrowest cut of an opened ring the first one tried may be and still be
/// taken (near the farthest vertex first, then along the ring from its middle): a torus's
/// cross-sections are all alike, and noise changes their areas by a few percent, which must not
/// move the cut.
const NARROWER: f64 = 1.25;

/// Up to [`OTHER_KNOTS`] more knots of component `c` besides `knot` (of concavity `concavity`):
/// the vertices deepest below its hull, each farther than [`KNOT_SPACING`] of the component's
/// extent from the knots before it and at least [`OTHER_DEPTH`] as deep as the knot; with their
/// depths. They are only computed when the knot cannot be resolved, which is rare.
fn other_knots(c: &Component, knot: usize, concavity: f64) -> Result<Vec<(usize, f64)>> {
    let hull = crate::hull::convex_hull(&c.positions)?;
    let depth = hull.surface_distances(&c.positions);
    let spacing = KNOT_SPACING * crate::mesh::pca::oriented_diagonal(&c.positions);
    let mut order: Vec<usize> = (0..c.positions.len())
        .filter(|&v| depth[v] >= OTHER_DEPTH * concavity)
        .collect();
    order.sort_by(|&a, &b| depth[b].total_cmp(&depth[a]).then(a.cmp(&b)));
    let mut chosen: Vec<(usize, f64)> = Vec::new();
    let mut taken = vec![c.positions[knot]];
    for v in order {
        if chosen.len() == OTHER_KNOTS {
            break;
        }
        let p = c.positions[v];
        if taken.iter().all(|q| q.distance(p) > spacing) {
            taken.push(p);
            chosen.push((v, depth[v]));
        }
    }
    Ok(chosen)
}

/// How many other knots a part tries when its own cannot be resolved.
const OTHER_KNOTS: usize = 4;
/// Other knots lie at least this share of the component's extent from each other and the knot.
const KNOT_SPACING: f64 = 0.1;
/// Other knots are at least this share as deep as the knot.
const OTHER_DEPTH: f64 = 0.25;

#[cfg(test)]
mod tests {
    use super::*;

    /// A box `s` whose top face is a cap of opening 7 and whose −x face is the new cut's cap.
    fn piece(s: DVec3) -> Component {
        let mut c = crate::acd::component::tests::box_component(s);
        for (t, tri) in c.triangles.iter().enumerate() {
            let [a, b, d] = tri.map(|v| c.positions[v as usize]);
            let n = (b - a).cross(d - a).normalize();
            if n.y > 0.9 {
                c.tags[t] = 7;
            } else if n.x < -0.9 {
                c.tags[t] = planned(0);
            }
        }
        c
    }

    #[test]
    fn a_cut_halves_an_opening_when_two_pieces_each_get_a_quarter_of_it() {
        let half = piece(DVec3::new(1.0, 1.0, 1.0));
        assert!(halves_an_opening(&[half.clone(), half.clone()], 1));
        // A sliver of the opening on the second piece (a tenth of it) leaves it whole.
        let sliver = piece(DVec3::new(0.1, 1.0, 1.0));
        assert!(!halves_an_opening(&[half.clone(), sliver], 1));
        // The cut's own caps, on both pieces, are no opening of the part.
        let mut plain = half.clone();
        plain
            .tags
            .iter_mut()
            .filter(|t| **t == 7)
            .for_each(|t| *t = SURFACE);
        assert!(!halves_an_opening(&[plain.clone(), plain], 1));
    }

    #[test]
    fn the_centre_of_mass_weighs_the_parts_by_volume() {
        // A unit cube at the origin and a bar of three cells along x beyond it: (1·0.5 + 3·4.5)/4.
        let part = |cells: &[[i32; 3]]| {
            let mesh = crate::shapes::polycube(cells, 1.0).unwrap();
            Component::from_solid(&mesh).unwrap()
        };
        let cube = part(&[[0, 0, 0]]);
        let bar = part(&[[3, 0, 0], [4, 0, 0], [5, 0, 0]]);
        let d = Decomposition::new(vec![cube, bar], 6.0, 0).unwrap();
        let centre = d.centre_of_mass(&[0, 1]);
        assert!(
            centre.distance(DVec3::new(3.5, 0.5, 0.5)) < 1e-9,
            "{centre}"
        );
        let bar_alone = d.centre_of_mass(&[1]);
        assert!(
            bar_alone.distance(DVec3::new(4.5, 0.5, 0.5)) < 1e-9,
            "{bar_alone}"
        );
    }
}
