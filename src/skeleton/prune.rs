//! Cleaning the assembled graph of what the order of the cuts, not the shape, put there.
//!
//! Spurs: short dead ends of axis points inside one part that the principal-axis rules leave where
//! a part's axis runs past its openings beside one of them (the rim of a pelvis next to a thigh's
//! cut). A dead end is a spur when its length is less than [`SPUR`] times the part's half-thickness
//! at the joint it hangs from and its end lies nearer to one of the part's openings than to that
//! joint: the limb leaving there serves that region already. Dead ends that reach an opening, are
//! long, or end away from every opening stay: the last are what §4.1 extends the chain for, the
//! part's reach beyond its openings (a head on a chest that no cut separated, 0 A.D.'s; a hump).
//!
//! Split junctions: where three or more limbs meet one part (a chest), the Appendix A matching
//! puts their openings on axis points of its own choosing, and a small change of the shape decides
//! whether they join at one branch joint or at two a little apart. Two branch joints of one part
//! closer to each other, along the graph, than the part is thick (the smallest side of its
//! principal box) lie in one junction of the shape and become one joint, so the graph's topology
//! follows the shape (the robustness test of the paper's §5, Table 2, counts branch joints) —
//! unless the limbs of each leave it away from the other (or square to the line between them):
//! then they are two junctions in series, the shoulders and the hips of a squat trunk.

use super::{NodeKind, Skeleton};
use glam::DVec3;

/// A dead end shorter than this many half-thicknesses of its part, ending beside an opening, is a
/// spur.
pub const SPUR: f64 = 1.5;

/// A bone of one of two branch joints leaves between them when its far end projects on the line
/// between them more than this share of the way in from its own joint. The shoulders' joint of a
/// squat trunk carries arms that leave it square to the spine: at one lattice placement of
/// Frankie's proxy an arm's end projected 0.995 of the way from the hips (a hair short of its
/// joint), and the shoulders and hips became one joint carrying all six limbs. The stick
/// figure's chest, split by the matching into two joints on a slant, has its neck 0.24 of the way
/// in from its joint.
const BETWEEN: f64 = 0.1;

impl Skeleton {
    /// Removes spurs (see the module documentation); `surface(part)` gives the vertices of a part,
    /// to measure its thickness. Node indices are kept compact and in order.
    pub fn prune_spurs(&mut self, surface: impl Fn(usize) -> Vec<DVec3>) {
        loop {
            let Some(chain) = self.find_spur(&surface) else {
                return;
            };
            self.remove_nodes(&chain);
        }
    }

    /// Merges split junctions (see the module documentation) into one joint at their midpoint;
    /// `surface(part)` gives the vertices of a part. A merge that would close or open a cycle is
    /// not made.
    pub fn merge_junctions(&mut self, surface: impl Fn(usize) -> Vec<DVec3>) {
        let mut skip = Vec::new();
        loop {
            let Some((a, chain, b)) = self.find_split_junction(&surface, &skip) else {
                return;
            };
            let mut merged = self.clone();
            merged.contract(a, &chain, b);
            if merged.cycles() == self.cycles() {
                *self = merged;
            } else {
                skip.push((a.min(b), a.max(b)));
            }
        }
    }

    /// Two branch nodes `a` and `b` of one part joined by a chain of degree-2 nodes of that part
    /// (`chain`, from `a`'s side) shorter than the part's thickness.
    fn find_split_junction(
        &self,
        surface: &impl Fn(usize) -> Vec<DVec3>,
        skip: &[(usize, usize)],
    ) -> Option<(usize, Vec<usize>, usize)> {
        let adjacency = self.adjacency();
        for a in (0..self.joints.len()).filter(|&v| adjacency[v].len() >= 3) {
            let NodeKind::Part(part) = self.kinds[a] else {
                continue;
            };
            for &first in &adjacency[a] {
                let (chain, b, length) = self.walk(&adjacency, a, first, part);
                if b <= a
                    || adjacency[b].len() < 3
                    || self.kinds[b] != NodeKind::Part(part)
                    || skip.contains(&(a, b))
                {
                    continue;
                }
                let thickness = crate::mesh::pca::oriented_extents(&surface(part)).min_element();
                if length < thickness && !self.in_series(&adjacency, a, &chain, b) {
                    return Some((a, chain, b));
                }
            }
        }
        None
    }

    /// Whether branch nodes `a` and `b`, joined by `chain`, are two junctions one after the other
    /// (shoulders and hips on a short trunk) rather than one split by the matching: no other bone
    /// of `a` or `b` leaves between the two (its far end projects on the line from `a` to `b`
    /// inside the segment between them, more than [`BETWEEN`] of the way in from its joint).
    /// Where a split junction's limbs meet, some of them leave between the two; a limb that
    /// leaves its joint square to the line (an arm beside the shoulders' joint) does not.
    fn in_series(&self, adjacency: &[Vec<usize>], a: usize, chain: &[usize], b: usize) -> bool {
        let (pa, pb) = (self.joints[a], self.joints[b]);
        let ab = pb - pa;
        let along = |w: usize| (self.joints[w] - pa).dot(ab) / ab.length_squared();
        let toward_b = chain.first().copied().unwrap_or(b);
        let toward_a = chain.last().copied().unwrap_or(a);
        let others =
            |v: usize, inner: usize| adjacency[v].iter().copied().filter(move |&w| w != inner);
        others(a, toward_b).all(|w| along(w) <= BETWEEN)
            && others(b, toward_a).all(|w| along(w) >= 1.0 - BETWEEN)
    }

    /// Replaces `a`, the nodes of `chain` and `b` by one node at the midpoint of `a` and `b`
    /// (in `a`'s place), keeping every other bone of `b` on it.
    fn contract(&mut self, a: usize, chain: &[usize], b: usize) {
        self.joints[a] = 0.5 * (self.joints[a] + self.joints[b]);
        let gone = |v: usize| chain.contains(&v) || v == b;
        let mut seen: Vec<[usize; 2]> = Vec::new();
        let (mut bones, mut parts) = (Vec::new(), Vec::new());
        for (&[u, v], &p) in self.bones.iter().zip(&self.bone_parts) {
            let (u, v) = (if u == b { a } else { u }, if v == b { a } else { v });
            let key = [u.min(v), u.max(v)];
            if u == v || chain.contains(&u) || chain.contains(&v) || seen.contains(&key) {
                continue;
            }
            seen.push(key);
            bones.push([u, v]);
            parts.push(p);
        }
        (self.bones, self.bone_parts) = (bones, parts);
        let removed: Vec<usize> = (0..self.joints.len()).filter(|&v| gone(v)).collect();
        self.remove_nodes(&removed);
    }

    /// The nodes of one spur (leaf first, the joint it hangs from excluded).
    fn find_spur(&self, surface: &impl Fn(usize) -> Vec<DVec3>) -> Option<Vec<usize>> {
        let adjacency = self.adjacency();
        for leaf in (0..self.joints.len()).filter(|&v| adjacency[v].len() == 1) {
            let NodeKind::Part(part) = self.kinds[leaf] else {
                continue;
            };
            let (inner, at, length) = self.walk(&adjacency, leaf, adjacency[leaf][0], part);
            let chain: Vec<usize> = std::iter::once(leaf).chain(inner).collect();
            if adjacency[at].len() < 3 || self.kinds[at] != NodeKind::Part(part) {
                continue;
            }
            let radius = surface(part)
                .iter()
                .map(|q| q.distance(self.joints[at]))
                .fold(f64::INFINITY, f64::min);
            if length < SPUR * radius && self.beside_opening(leaf, at, part) {
                return Some(chain);
            }
        }
        None
    }

    /// Whether `leaf` lies nearer to one of `part`'s openings (an opening node joined by a bone of
    /// the part) than to `at`, the joint its dead end hangs from: it ends where a limb leaves the
    /// part, whose bone serves that region already.
    fn beside_opening(&self, leaf: usize, at: usize, part: usize) -> bool {
        let reach = self.joints[leaf].distance(self.joints[at]);
        self.bones
            .iter()
            .zip(&self.bone_parts)
            .filter(|&(_, &p)| p == part)
            .flat_map(|(bone, _)| *bone)
            .filter(|&v| matches!(self.kinds[v], NodeKind::Opening(_)))
            .any(|v| self.joints[v].distance(self.joints[leaf]) < reach)
    }

    /// Walks from `from` through `first` along degree-2 nodes of `part`: the nodes passed, the node
    /// where the walk stops, and the length walked.
    fn walk(
        &self,
        adjacency: &[Vec<usize>],
        from: usize,
        first: usize,
        part: usize,
    ) -> (Vec<usize>, usize, f64) {
        let (mut chain, mut length) = (Vec::new(), 0.0);
        let (mut prev, mut at) = (from, first);
        while adjacency[at].len() == 2 && self.kinds[at] == NodeKind::Part(part) {
            length += self.joints[prev].distance(self.joints[at]);
            chain.push(at);
            let next = if adjacency[at][0] == prev {
                adjacency[at][1]
            } else {
                adjacency[at][0]
            };
            (prev, at) = (at, next);
        }
        length += self.joints[prev].distance(self.joints[at]);
        (chain, at, length)
    }

    fn adjacency(&self) -> Vec<Vec<usize>> {
        let mut adj = vec![Vec::new(); self.joints.len()];
        for &[a, b] in &self.bones {
            adj[a].push(b);
            adj[b].push(a);
        }
        adj
    }

    /// Drops `nodes` and their bones, renumbering the rest.
    fn remove_nodes(&mut self, nodes: &[usize]) {
        let mut new_index = vec![usize::MAX; self.joints.len()];
        let mut k = 0;
        for (v, slot) in new_index.iter_mut().enumerate() {
            if !nodes.contains(&v) {
                *slot = k;
                k += 1;
            }
        }
        let keep = |v: &usize| new_index[*v] != usize::MAX;
        let mut joints = Vec::with_capacity(k);
        let mut kinds = Vec::with_capacity(k);
        for v in (0..self.joints.len()).filter(keep) {
            joints.push(self.joints[v]);
            kinds.push(self.kinds[v]);
        }
        let mut bones = Vec::new();
        let mut bone_parts = Vec::new();
        for (i, &[a, b]) in self.bones.iter().enumerate() {
            if keep(&a) && keep(&b) {
                bones.push([new_index[a], new_index[b]]);
                bone_parts.push(self.bone_parts[i]);
            }
        }
        (self.joints, self.kinds, self.bones, self.bone_parts) = (joints, kinds, bones, bone_parts);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_short_dead_end_beside_an_opening_goes_and_others_stay() {
        // One part, 0.3 from its surface at its junction node 1 (the origin): node 0 is an opening
        // just below it, where a limb leaves; from node 1 run a long dead end (to node 2), a short
        // one ending beside the opening (node 3, 0.1 from it, 0.32 from node 1) and a short one
        // ending away from it (node 4, a head on a chest: 0.36 from node 1, 0.58 from the opening).
        let p = |x: f64, y: f64| DVec3::new(x, y, 0.0);
        let mut s = Skeleton {
            joints: vec![
                p(0.0, -0.3),
                p(0.0, 0.0),
                p(2.0, 0.0),
                p(0.1, -0.3),
                p(-0.3, 0.2),
            ],
            kinds: vec![
                NodeKind::Opening(0),
                NodeKind::Part(0),
                NodeKind::Part(0),
                NodeKind::Part(0),
                NodeKind::Part(0),
            ],
            bones: vec![[0, 1], [1, 2], [1, 3], [1, 4]],
            bone_parts: vec![0; 4],
            ..Default::default()
        };
        let surface = |_| vec![p(0.0, 0.3), p(0.0, -0.3)];
        s.prune_spurs(surface);
        assert_eq!(
            s.joints,
            vec![p(0.0, -0.3), p(0.0, 0.0), p(2.0, 0.0), p(-0.3, 0.2)]
        );
        assert_eq!(s.bones, vec![[0, 1], [1, 2], [1, 3]]);
    }

    /// A chest: one part whose two branch joints, 0.2 apart, carry an arm each; the neck and the
    /// spine leave from them too.
    fn chest(gap: f64) -> Skeleton {
        let p = |x: f64, y: f64| DVec3::new(x, y, 0.0);
        let h = gap / 2.0;
        Skeleton {
            joints: vec![
                p(-h, 0.0),
                p(h, 0.0),
                p(-1.0, 0.0),
                p(1.0, 0.0),
                p(0.0, 1.0),
                p(0.0, -1.0),
            ],
            kinds: vec![NodeKind::Part(0); 6],
            bones: vec![[0, 1], [0, 2], [1, 3], [0, 4], [1, 5]],
            bone_parts: vec![0; 5],
            ..Default::default()
        }
    }

    fn slab(half_thickness: f64) -> Vec<DVec3> {
        let mut v = Vec::new();
        for x in [-1.0, 1.0] {
            for y in [-1.0, 1.0] {
                for z in [-half_thickness, half_thickness] {
                    v.push(DVec3::new(x, y, z));
                }
            }
        }
        v
    }

    #[test]
    fn branch_joints_closer_than_the_part_is_thick_become_one() {
        let mut s = chest(0.2);
        s.merge_junctions(|_| slab(0.15));
        assert_eq!(s.joints.len(), 5);
        assert_eq!(s.degrees().into_iter().max(), Some(4));
        assert_eq!(s.joints[0], DVec3::ZERO);
        assert_eq!(s.leaves(), 4);
    }

    #[test]
    fn branch_joints_farther_apart_stay_two() {
        let mut s = chest(0.5);
        s.merge_junctions(|_| slab(0.15));
        assert_eq!(s.joints.len(), 6);
        assert_eq!(s.bones.len(), 5);
    }

    #[test]
    fn junctions_whose_limbs_leave_away_from_each_other_stay_two() {
        // A squat trunk: the shoulders' limbs all leave on one side, the hips' on the other
        // (unlike the chest's neck and spine, which leave between its branch joints).
        let p = |x: f64, y: f64| DVec3::new(x, y, 0.0);
        let mut s = Skeleton {
            joints: vec![
                p(0.0, 0.1),
                p(0.0, -0.1),
                p(-1.0, 0.15),
                p(1.0, 0.15),
                p(0.0, 1.0),
                p(-0.5, -1.0),
                p(0.5, -1.0),
            ],
            kinds: vec![NodeKind::Part(0); 7],
            bones: vec![[0, 1], [0, 2], [0, 3], [0, 4], [1, 5], [1, 6]],
            bone_parts: vec![0; 6],
            ..Default::default()
        };
        s.merge_junctions(|_| slab(0.15));
        assert_eq!(s.joints.len(), 7);
        // An arm leaving the shoulders square to the spine, its end a little nearer the hips than
        // the shoulders' joint, still leaves away from the hips.
        s.joints[2] = p(-1.0, 0.09);
        s.merge_junctions(|_| slab(0.15));
        assert_eq!(s.joints.len(), 7);
        // One limb of the shoulders leaving between the two makes it one junction again.
        s.joints[2] = p(-1.0, 0.0);
        s.merge_junctions(|_| slab(0.15));
        assert_eq!(s.joints.len(), 6);
    }

    #[test]
    fn a_merge_that_would_break_a_cycle_is_not_made() {
        // Two branch joints joined twice (a short ring): contracting one path would fold the other.
        let p = |x: f64, y: f64| DVec3::new(x, y, 0.0);
        let mut s = Skeleton {
            joints: vec![
                p(-0.1, 0.0),
                p(0.1, 0.0),
                p(0.0, 0.05),
                p(-1.0, 0.0),
                p(1.0, 0.0),
            ],
            kinds: vec![NodeKind::Part(0); 5],
            bones: vec![[0, 1], [0, 2], [2, 1], [0, 3], [1, 4]],
            bone_parts: vec![0; 5],
            ..Default::default()
        };
        let before = s.cycles();
        s.merge_junctions(|_| slab(0.3));
        assert_eq!(s.cycles(), before);
    }
}
