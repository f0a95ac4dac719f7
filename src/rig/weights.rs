//! Skin weights from the components: a vertex of component C follows C's bones, and across each
//! opening the weights blend into the neighbour's over a band proportional to the opening's size,
//! measured along the surface (so a leg never pulls the other leg, nor a finger the thigh). No
//! blend crosses an opening where the joint tree broke a cycle (a hand resting on a hip): the tree
//! does not link the two sides there, so neither pulls the other. A vertex takes the part of the
//! solid's surface nearest it, except that a piece of skin the mesh joins only to parts the tree
//! was torn from there goes with them ([`mend_fragments`]: the fingers of a hand the proxy fused
//! to a thigh).

use super::tree::JointTree;
use crate::acd::opening::Opening;
use crate::acd::Decomposition;
use crate::error::{Error, Result};
use crate::mesh::nearest::NearestSurface;
use crate::mesh::topology::{UnionFind, VertexTriangles};
use crate::mesh::Mesh;
use crate::skeleton::{NodeKind, Skeleton};
use crate::solid::Solid;
use glam::DVec3;
use rayon::prelude::*;
use rustc_hash::FxHashMap;
use std::collections::BinaryHeap;

/// Options of the weights.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WeightOptions {
    /// Half-width of the blend across an opening, as a multiple of the opening's radius
    /// √(area/π).
    pub band: f64,
}

impl Default for WeightOptions {
    fn default() -> Self {
        WeightOptions { band: 1.0 }
    }
}

/// Influences (joint, weight) of one vertex, not yet truncated to four.
pub type Influences = Vec<(u16, f64)>;

/// What the weights are computed from.
pub struct Binding<'a> {
    /// The solid SSS decomposed.
    pub solid: &'a Solid,
    /// The decomposition.
    pub decomposition: &'a Decomposition,
    /// The final skeleton (its parts are the final partition).
    pub skeleton: &'a Skeleton,
    /// The joint tree made from it.
    pub tree: &'a JointTree,
}

/// The influences of every vertex of `mesh` (the welded input mesh).
pub fn welded_weights(mesh: &Mesh, b: &Binding, opts: &WeightOptions) -> Result<Vec<Influences>> {
    let labels = solid_labels(b)?;
    let bones = PartBones::new(b);
    let bands: Vec<f64> = b
        .skeleton
        .openings
        .iter()
        .map(|o| opts.band * (o.area / std::f64::consts::PI).sqrt())
        .collect();
    // Where the joint tree crosses each opening; no blend (and no flood) where it broke a cycle.
    let mut crossed = vec![true; b.skeleton.openings.len()];
    b.tree.broken.iter().for_each(|&k| crossed[k] = false);
    let floods = || {
        let graph = SurfaceGraph::new(&b.solid.mesh, &labels);
        (0..b.skeleton.openings.len())
            .into_par_iter()
            .map(|k| {
                if crossed[k] {
                    opening_distances(&graph, &b.skeleton.openings[k], &labels, bands[k])
                } else {
                    FxHashMap::default()
                }
            })
            .collect::<Vec<FxHashMap<u32, f64>>>()
    };
    // A proxy's nearest-surface hierarchy builds on one thread while the floods run on the others;
    // a solid that shares the mesh's vertices builds none, and the join's wake-up would only cost.
    let (locate, distances) = if b.solid.shares_vertices {
        (Locator::new(b.solid, mesh), floods())
    } else {
        rayon::join(|| Locator::new(b.solid, mesh), floods)
    };
    let locate = locate?;
    let at_opening: Vec<[Influences; 2]> = b
        .skeleton
        .openings
        .iter()
        .map(|o| o.components.map(|p| bones.influences(p, o.centroid)))
        .collect();
    let located: Vec<([u32; 3], [f64; 3])> = (0..mesh.positions().len())
        .into_par_iter()
        .map(|v| locate.at(v, mesh.positions()[v]))
        .collect();
    let mut parts: Vec<usize> = (located.iter())
        .map(|(corners, bary)| labels[corners[bary_max(bary)] as usize])
        .collect();
    // Parts the tree does not link: every opening between them is one where it broke a cycle.
    let pairs = |keep: bool| -> std::collections::HashSet<(usize, usize)> {
        (b.skeleton.openings.iter().zip(&crossed))
            .filter(|(_, &c)| c == keep)
            .flat_map(|(o, _)| [o.components, [o.components[1], o.components[0]]])
            .map(|[x, y]| (x, y))
            .collect()
    };
    let (kept, broken) = (pairs(true), pairs(false));
    if !broken.is_empty() {
        mend_fragments(mesh.triangles(), &mut parts, |x, y| {
            broken.contains(&(x, y)) && !kept.contains(&(x, y))
        });
    }
    let out = (0..mesh.positions().len())
        .into_par_iter()
        .map(|v| {
            let x = mesh.positions()[v];
            let (corners, bary) = located[v];
            let part = parts[v];
            let mut w: Influences = bones.influences(part, x);
            let mut blends: Vec<(f64, &Influences)> = Vec::new();
            for (k, o) in b.skeleton.openings.iter().enumerate() {
                let Some(side) = o.components.iter().position(|&c| c == part) else {
                    continue;
                };
                if o.components[0] == o.components[1] || !crossed[k] {
                    continue;
                }
                let g: f64 = (0..3)
                    .map(|i| bary[i] * distances[k].get(&corners[i]).copied().unwrap_or(bands[k]))
                    .sum();
                if g < bands[k] {
                    let s = g / bands[k];
                    blends.push((
                        0.5 * (1.0 - s * s * (3.0 - 2.0 * s)),
                        &at_opening[k][1 - side],
                    ));
                }
            }
            let total: f64 = blends.iter().map(|b| b.0).sum();
            let scale = if total > 0.75 { 0.75 / total } else { 1.0 };
            let keep = 1.0 - total * scale;
            w.iter_mut().for_each(|e| e.1 *= keep);
            for (alpha, other) in blends {
                w.extend(other.iter().map(|&(j, x)| (j, x * alpha * scale)));
            }
            w
        })
        .collect();
    Ok(out)
}

/// Gives each stray piece of a part's skin to the part it belongs with. A vertex takes the part of
/// the solid's surface nearest it, and where the solid fuses surfaces that only touch (a proxy
/// joins a hand resting on a thigh, and a cut across the palm gives the fingers to the thigh's
/// side), the mesh's own edges run from that part into one that the joint tree was `torn` from
/// (it broke a cycle at every opening between them): posed, the skin would tear there. A piece
/// of a part's vertices that the mesh's edges join whose every edge out leads to parts torn from
/// its own takes the part most of them lead to; a piece with some edge to another part, or none
/// out at all (a shell of its own), keeps its part, and of two such pieces that lead to each other
/// only the smaller moves.
fn mend_fragments(
    triangles: &[[u32; 3]],
    parts: &mut [usize],
    torn: impl Fn(usize, usize) -> bool,
) {
    let ends = crate::mesh::topology::edge_ends(triangles);
    let mut piece = UnionFind::new(parts.len());
    for &(a, b) in &ends {
        if parts[a as usize] == parts[b as usize] {
            piece.union(a, b);
        }
    }
    let piece_of: Vec<u32> = (0..parts.len() as u32).map(|v| piece.find(v)).collect();
    let mut size = vec![0usize; parts.len()];
    piece_of.iter().for_each(|&p| size[p as usize] += 1);
    // Per piece: whether an edge out leads to a part not torn from its own, and the torn parts
    // and pieces the others lead to.
    #[derive(Default)]
    struct Leads {
        elsewhere: bool,
        parts: FxHashMap<usize, u32>,
        pieces: Vec<u32>,
    }
    let mut leads: FxHashMap<u32, Leads> = FxHashMap::default();
    for &(a, b) in &ends {
        let (pa, pb) = (parts[a as usize], parts[b as usize]);
        if pa == pb {
            continue;
        }
        for (v, w, from, to) in [(a, b, pa, pb), (b, a, pb, pa)] {
            let entry = leads.entry(piece_of[v as usize]).or_default();
            if torn(from, to) {
                *entry.parts.entry(to).or_insert(0) += 1;
                entry.pieces.push(piece_of[w as usize]);
            } else {
                entry.elsewhere = true;
            }
        }
    }
    let strays: FxHashMap<u32, usize> = (leads.iter())
        .filter(|(_, l)| !l.elsewhere)
        .filter_map(|(&p, l)| {
            let to = (l.parts.iter()).max_by(|a, b| a.1.cmp(b.1).then(b.0.cmp(a.0)));
            to.map(|(&part, _)| (p, part))
        })
        .collect();
    // Two strays that lead only to each other (a shell the tree was torn across) would trade
    // parts: the smaller goes, the larger stays.
    let key = |p: u32| (size[p as usize], p);
    let new_part: FxHashMap<u32, usize> = (strays.iter())
        .filter(|(&p, _)| {
            (leads[&p].pieces.iter()).all(|&q| !strays.contains_key(&q) || key(q) > key(p))
        })
        .map(|(&p, &to)| (p, to))
        .collect();
    for (v, part) in parts.iter_mut().enumerate() {
        if let Some(&to) = new_part.get(&piece_of[v]) {
            *part = to;
        }
    }
}

fn bary_max(b: &[f64; 3]) -> usize {
    (0..3).max_by(|&i, &j| b[i].total_cmp(&b[j])).unwrap_or(0)
}

/// For every vertex of the solid, the part of the final partition that holds it.
fn solid_labels(b: &Binding) -> Result<Vec<usize>> {
    let mut labels = vec![usize::MAX; b.solid.mesh.positions().len()];
    for &p in &b.skeleton.parts {
        for &o in &b.decomposition.parts[p].component.origins {
            if o != crate::acd::component::NO_ORIGIN {
                labels[o as usize] = p;
            }
        }
    }
    match labels.iter().position(|&l| l == usize::MAX) {
        Some(v) => Err(Error::Internal(format!("solid vertex {v} is in no part"))),
        None => Ok(labels),
    }
}

/// The solid's surface as the distance floods walk it: the triangles around each vertex, and the
/// edges (in their triangles' order) whose ends lie in different parts.
struct SurfaceGraph<'a> {
    positions: &'a [DVec3],
    triangles: &'a [[u32; 3]],
    around: VertexTriangles,
    /// Edges (start, end) from part to part, as the triangles list them.
    across: Vec<[u32; 2]>,
}

impl<'a> SurfaceGraph<'a> {
    fn new(mesh: &'a Mesh, labels: &[usize]) -> SurfaceGraph<'a> {
        let across = mesh
            .triangles()
            .iter()
            .flat_map(|t| (0..3).map(move |i| [t[i], t[(i + 1) % 3]]))
            .filter(|&[u, v]| labels[u as usize] != labels[v as usize])
            .collect();
        SurfaceGraph {
            positions: mesh.positions(),
            triangles: mesh.triangles(),
            around: mesh.vertex_triangles(),
            across,
        }
    }

    /// The edges at `x`, each as (other end, the end it starts from in its triangle's order).
    fn edges_at(&self, x: u32) -> impl Iterator<Item = (u32, u32)> + '_ {
        self.around.of(x).iter().flat_map(move |&t| {
            let t = self.triangles[t as usize];
            let i = t.iter().position(|&c| c == x).unwrap_or(0);
            let (next, prev) = (t[(i + 1) % 3], t[(i + 2) % 3]);
            [(next, x), (prev, prev)]
        })
    }
}

/// Geodesic distance (along the solid's edges) from the cut of opening `k`, within the two parts
/// it joins and up to `band`: the sources are the ends of the edges that cross from one part to the
/// other near the opening, starting at their distance from the opening's plane. An edge is walked
/// when both its ends are in the two parts and the end it starts from (in its triangle's order) is
/// within `reach + band` of the centroid, `reach` being the opening's extent and `band` more.
fn opening_distances(
    g: &SurfaceGraph,
    o: &Opening,
    labels: &[usize],
    band: f64,
) -> FxHashMap<u32, f64> {
    let [pa, pb] = o.components;
    let p = g.positions;
    let reach = o
        .loops
        .iter()
        .flatten()
        .map(|q| q.distance(o.centroid))
        .fold(0.0, f64::max)
        * 1.25
        + band;
    let inside = |v: u32| labels[v as usize] == pa || labels[v as usize] == pb;
    let mut dist: FxHashMap<u32, f64> = FxHashMap::default();
    let mut heap = BinaryHeap::new();
    for &[u, v] in &g.across {
        let from_centroid = p[u as usize].distance(o.centroid);
        if !inside(u) || !inside(v) || from_centroid > reach.min(reach + band) {
            continue;
        }
        for x in [u, v] {
            let d0 = o.normal.dot(p[x as usize] - o.centroid).abs();
            if d0 < *dist.get(&x).unwrap_or(&f64::INFINITY) {
                dist.insert(x, d0);
                heap.push(Entry(d0, x));
            }
        }
    }
    let walked =
        |u: u32, start: u32| inside(u) && p[start as usize].distance(o.centroid) <= reach + band;
    while let Some(Entry(d, v)) = heap.pop() {
        if d > dist[&v] || d > band {
            continue;
        }
        for (u, _) in g.edges_at(v).filter(|&(u, start)| walked(u, start)) {
            let nd = d + p[v as usize].distance(p[u as usize]);
            if nd < *dist.get(&u).unwrap_or(&f64::INFINITY) && nd <= band {
                dist.insert(u, nd);
                heap.push(Entry(nd, u));
            }
        }
    }
    dist
}

#[derive(PartialEq)]
struct Entry(f64, u32);

impl Eq for Entry {}

impl Ord for Entry {
    fn cmp(&self, other: &Self) -> std::cmp::Ordering {
        other.0.total_cmp(&self.0).then(other.1.cmp(&self.1))
    }
}

impl PartialOrd for Entry {
    fn partial_cmp(&self, other: &Self) -> Option<std::cmp::Ordering> {
        Some(self.cmp(other))
    }
}

/// The bones of each part: (joint that starts the bone, segment).
struct PartBones {
    /// Indexed by the decomposition's part.
    bones: Vec<Vec<(u16, DVec3, DVec3)>>,
    /// A length that keeps 1/d finite on a bone.
    soft: f64,
}

impl PartBones {
    fn new(b: &Binding) -> PartBones {
        let t = b.tree;
        let mut bones: Vec<Vec<(u16, DVec3, DVec3)>> =
            vec![Vec::new(); b.decomposition.parts.len()];
        for c in 0..t.positions.len() {
            if let (Some(j), part) = (t.parents[c], t.edge_part[c]) {
                if part != usize::MAX {
                    bones[part].push((j as u16, t.positions[j], t.positions[c]));
                }
            }
        }
        // A part left without bones (all merged away) follows the joints at its openings.
        for &p in &b.skeleton.parts {
            if bones[p].is_empty() {
                let joints: Vec<(u16, DVec3, DVec3)> = (0..b.skeleton.joints.len())
                    .filter(|&n| match b.skeleton.kinds[n] {
                        NodeKind::Opening(o) => b.skeleton.openings[o].components.contains(&p),
                        NodeKind::Part(q) => q == p,
                    })
                    .map(|n| {
                        let j = t.joint_of_node[n];
                        (j as u16, t.positions[j], t.positions[j])
                    })
                    .collect();
                bones[p] = joints;
            }
        }
        PartBones {
            bones,
            soft: 0.01 * b.decomposition.diagonal,
        }
    }

    /// Part `p`'s influences at `x`: each bone weighted by 1/(d² + soft²)², d the distance to the
    /// bone, normalised (a smooth nearest-bone rule).
    fn influences(&self, p: usize, x: DVec3) -> Influences {
        let Some(list) = self.bones.get(p).filter(|l| !l.is_empty()) else {
            return vec![(0, 1.0)];
        };
        let mut w: Influences = list
            .iter()
            .map(|&(j, a, b)| {
                let d2 = segment_distance(x, a, b).powi(2) + self.soft * self.soft;
                (j, 1.0 / (d2 * d2))
            })
            .collect();
        let total: f64 = w.iter().map(|e| e.1).sum();
        w.iter_mut().for_each(|e| e.1 /= total);
        w
    }
}

/// Distance from `x` to the segment ab.
pub fn segment_distance(x: DVec3, a: DVec3, b: DVec3) -> f64 {
    let ab = b - a;
    let len2 = ab.length_squared();
    let t = if len2 > 0.0 {
        ((x - a).dot(ab) / len2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    x.distance(a + ab * t)
}

/// Where each welded vertex sits on the solid: itself when the solid shares the mesh's vertices,
/// else the nearest point of the proxy.
enum Locator {
    Shared,
    Nearest(Box<NearestSurface>),
}

impl Locator {
    fn new(solid: &Solid, mesh: &Mesh) -> Result<Locator> {
        if solid.shares_vertices {
            if solid.mesh.positions().len() < mesh.positions().len() {
                return Err(Error::Internal(
                    "solid has fewer vertices than the mesh it shares".into(),
                ));
            }
            Ok(Locator::Shared)
        } else {
            Ok(Locator::Nearest(Box::new(NearestSurface::new(
                &solid.mesh,
            )?)))
        }
    }

    /// The solid vertices and barycentric weights of welded vertex `v` at `x`.
    fn at(&self, v: usize, x: DVec3) -> ([u32; 3], [f64; 3]) {
        match self {
            Locator::Shared => ([v as u32; 3], [1.0, 0.0, 0.0]),
            Locator::Nearest(s) => {
                let at = s.locate(x);
                (s.corners(at.triangle), at.barycentric)
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_piece_joined_only_to_parts_torn_from_its_own_goes_with_them() {
        // A strip of five columns of two vertices (parts 0, 0, 1, 2, 2), and a triangle of part 2
        // on its own. The tree was torn from 1 to 2, not from 0 to 1.
        let mut triangles: Vec<[u32; 3]> = (0..4u32)
            .flat_map(|i| {
                [
                    [2 * i, 2 * i + 2, 2 * i + 1],
                    [2 * i + 1, 2 * i + 2, 2 * i + 3],
                ]
            })
            .collect();
        triangles.push([10, 11, 12]);
        // And a fan of four triangles round vertex 13 whose centre and one rim vertex are part 1,
        // the other three part 2: the two pieces lead only to each other; the smaller goes.
        triangles.extend([[13, 14, 15], [13, 15, 16], [13, 16, 17], [13, 17, 14]]);
        let mut parts = vec![0, 0, 0, 0, 1, 1, 2, 2, 2, 2, 2, 2, 2, 1, 1, 2, 2, 2];
        let torn = |a: usize, b: usize| a.min(b) == 1 && a.max(b) == 2;
        mend_fragments(&triangles, &mut parts, torn);
        assert_eq!(parts[..13], [0, 0, 0, 0, 1, 1, 1, 1, 1, 1, 2, 2, 2]);
        assert_eq!(parts[13..], [2; 5]);
    }
}
