//! Skeletons: local skeletons of components (paper §4.1) joined at the opening centroids into the
//! skeleton of a whole decomposition (§4.3), and graph facts about them.

pub mod axis;
pub mod compare;
pub mod local;
pub mod matching;
pub mod prune;

pub use local::{LocalParams, Method};
pub use matching::MatchWeights;

use crate::acd::{Decomposition, Opening};
use glam::DVec3;
use rayon::prelude::*;
use serde::Serialize;

/// What a skeleton node stands for.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
pub enum NodeKind {
    /// The centroid of an opening (index into the skeleton's openings).
    Opening(usize),
    /// A point inside one part (an axis point or its centroid).
    Part(usize),
}

/// A skeleton graph: joints (nodes) and bones (edges), each bone belonging to the part whose local
/// skeleton made it.
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct Skeleton {
    /// Node positions.
    pub joints: Vec<DVec3>,
    /// What each node is.
    pub kinds: Vec<NodeKind>,
    /// Bones as pairs of node indices.
    pub bones: Vec<[usize; 2]>,
    /// The part each bone belongs to.
    pub bone_parts: Vec<usize>,
    /// The parts (decomposition node ids) this skeleton was made from.
    pub parts: Vec<usize>,
    /// The openings between those parts.
    pub openings: Vec<Opening>,
}

impl Skeleton {
    /// Joins the local skeletons of `parts` (a partition of the solid) at their openings' centroids.
    /// `local` extracts the local skeleton of a part given its opening centroids; the parts' are
    /// extracted in parallel, and returned too, in the order of `parts`, each with the opening
    /// centroids it was made for.
    pub fn assemble(
        d: &Decomposition,
        parts: &[usize],
        local: impl Fn(usize, &[DVec3]) -> local::LocalSkeleton + Sync,
    ) -> (Skeleton, Vec<(Vec<DVec3>, local::LocalSkeleton)>) {
        let openings = d.openings(parts);
        let mut s = Skeleton {
            joints: openings.iter().map(|o| o.centroid).collect(),
            kinds: (0..openings.len()).map(NodeKind::Opening).collect(),
            parts: parts.to_vec(),
            ..Default::default()
        };
        let incident: Vec<Vec<usize>> = parts
            .iter()
            .map(|part| {
                (0..openings.len())
                    .filter(|&o| openings[o].components.contains(part))
                    .collect()
            })
            .collect();
        let locals: Vec<(Vec<DVec3>, local::LocalSkeleton)> = parts
            .par_iter()
            .zip(&incident)
            .map(|(&part, incident)| {
                let centroids: Vec<DVec3> =
                    incident.iter().map(|&o| openings[o].centroid).collect();
                let ls = local(part, &centroids);
                (centroids, ls)
            })
            .collect();
        for ((&part, incident), (_, ls)) in parts.iter().zip(&incident).zip(&locals) {
            let global: Vec<usize> = (0..ls.nodes.len())
                .map(|k| {
                    if k < incident.len() {
                        incident[k]
                    } else {
                        s.joints.push(ls.nodes[k]);
                        s.kinds.push(NodeKind::Part(part));
                        s.joints.len() - 1
                    }
                })
                .collect();
            for &[a, b] in &ls.bones {
                if global[a] != global[b] {
                    s.bones.push([global[a], global[b]]);
                    s.bone_parts.push(part);
                }
            }
        }
        s.openings = openings;
        (s, locals)
    }

    /// The degree of every node.
    pub fn degrees(&self) -> Vec<usize> {
        let mut d = vec![0; self.joints.len()];
        for &[a, b] in &self.bones {
            d[a] += 1;
            d[b] += 1;
        }
        d
    }

    /// Nodes of degree 1.
    pub fn leaves(&self) -> usize {
        self.degrees().iter().filter(|&&d| d == 1).count()
    }

    /// Connected components of the graph (isolated nodes count as components).
    pub fn connected_components(&self) -> usize {
        let mut uf = crate::mesh::topology::UnionFind::new(self.joints.len());
        for &[a, b] in &self.bones {
            uf.union(a as u32, b as u32);
        }
        let mut roots: Vec<u32> = (0..self.joints.len() as u32).map(|v| uf.find(v)).collect();
        roots.sort_unstable();
        roots.dedup();
        roots.len()
    }

    /// Independent cycles: E − V + C (the graph's first Betti number).
    pub fn cycles(&self) -> usize {
        (self.bones.len() + self.connected_components()).saturating_sub(self.joints.len())
    }
}
