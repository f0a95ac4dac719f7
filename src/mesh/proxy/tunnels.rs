//! Plugging the proxy's narrow tunnels: the handles that only a lattice placement makes.
//!
//! Where two surfaces of a character come within a voxel or two (lips, a mouth slit, a hand
//! against a thigh) the proxy may or may not keep a tunnel between them, depending on how the
//! lattice falls; each tunnel is a handle that SSS must cut (it accepts a part only at genus 0,
//! [`crate::sss::sss`]), so the parts and the skeleton changed with sub-voxel shifts. Here every
//! tunnel that a morphological closing of radius `r` would fill is spanned by a thin plug, and
//! nothing else changes: no gap is webbed, no pocket is filled.
//!
//! The solid is the set of nodes where the field is negative: marching tetrahedra on the Kuhn
//! triangulation (see [`crate::mesh::isosurface`]) bound the region where the piecewise-linear
//! field is negative, which retracts onto the full subcomplex on those nodes, so its topology is
//! decided on the nodes' links. The link of a node is the 2-sphere of its 14
//! Kuhn neighbours (± the seven nonzero 0/1 offsets), 36 edges and 24 triangles, and the part of
//! it in the solid tells what adding the node does: a connected part with Euler characteristic 1
//! (a disc: the node is *simple*) changes nothing, a connected part with χ ≤ 0 (an annulus) closes
//! a tunnel or seals a pocket, a part in two or more pieces joins separate surfaces (a web, a new
//! handle). (A connected proper subcomplex of the 2-sphere with χ = 1 is contractible; adding a
//! node changes the solid's χ by 1 − χ of its link's part. Simple points: T. Y. Kong and A.
//! Rosenfeld, "Digital topology: introduction and survey", CVGIP 48, 1989.)
//!
//! 1. Grow: the nodes a closing of radius `r` adds, nearest to the solid first, join it when their
//!    link's part is connected with χ ≤ 1 (never a web).
//! 2. Thin back: added nodes that are simple leave again, last added first, until none is; what
//!    stays is a plug one node or so thick across each closed tunnel and pocket mouth.
//! 3. A pocket the plugs sealed (non-solid nodes the border no longer reaches) gets its last-added
//!    plug node beside it opened, and thinning back goes on, until no pocket is sealed: a pocket's
//!    cap is undone, a tunnel's plug is not.

use super::edt;
use super::lattice::Lattice;
use rayon::prelude::*;
use std::collections::HashMap;

/// Plugs every tunnel through `solid` that a closing of radius `r` voxels would fill (see the
/// module doc); returns the nodes made solid.
pub(super) fn plug(lattice: &Lattice, solid: &mut [bool], r: usize) -> Vec<usize> {
    let link = Link::new(lattice);
    let r2 = (r * r) as f32;
    // Both only compared with r²: exact up to it is enough.
    let near = edt::squared_distance_within(lattice, |i| solid[i], r2);
    let open = edt::squared_distance_within(lattice, |i| near[i] > r2, r2);
    let mut closed: Vec<(f32, usize)> = (0..lattice.len())
        .into_par_iter()
        .filter(|&i| !solid[i] && open[i] > r2)
        .map(|i| (near[i], i))
        .collect();
    if closed.is_empty() {
        return Vec::new();
    }
    closed.sort_unstable_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
    let mut added = Vec::new();
    // Two passes: a node refused for want of a neighbour added later gets a second look.
    for _ in 0..2 {
        for &(_, i) in &closed {
            if !solid[i] {
                let (chi, connected) = link.part(i, solid);
                if connected && chi <= 1 {
                    solid[i] = true;
                    added.push(i);
                }
            }
        }
    }
    loop {
        thin_back(&link, solid, &added);
        added.retain(|&i| solid[i]);
        if added.is_empty() {
            return added;
        }
        let sealed = sealed_pockets(&link, solid, &added);
        if sealed.is_empty() {
            return added;
        }
        // Each sealed pocket lies beside a plug node (its search began there): the last added of
        // them is opened, so every round removes a node and the loop ends.
        let rank: HashMap<usize, usize> = added.iter().enumerate().map(|(k, &i)| (i, k)).collect();
        for beside in sealed {
            if let Some(last) = beside.into_iter().filter_map(|i| rank.get(&i)).max() {
                solid[added[*last]] = false;
            }
        }
    }
}

/// Removes the nodes of `added` that are simple, last added first, until none is.
fn thin_back(link: &Link, solid: &mut [bool], added: &[usize]) {
    loop {
        let mut changed = false;
        for &i in added.iter().rev() {
            if solid[i] {
                solid[i] = false;
                let (chi, connected) = link.part(i, solid);
                if connected && chi == 1 {
                    changed = true;
                } else {
                    solid[i] = true;
                }
            }
        }
        if !changed {
            return;
        }
    }
}

/// For each connected set of non-solid nodes beside `plugs` that the lattice's border does not
/// reach, the solid nodes beside it.
///
/// Each set is searched best-first, nearest to the border first, and given up as soon as it
/// reaches the border or a node already known to: the open outside is left after a short walk,
/// a pocket is walked whole.
fn sealed_pockets(link: &Link, solid: &[bool], plugs: &[usize]) -> Vec<Vec<usize>> {
    use std::cmp::Reverse;
    let lattice = &link.lattice;
    let to_border = |i: usize| {
        let c = lattice.coords(i);
        (0..3)
            .map(|a| c[a].min(lattice.dims[a] - 1 - c[a]))
            .min()
            .unwrap_or(0)
    };
    // Per node: 0 unseen, 1 known to reach the border, else the search (from 2) that saw it.
    let mut mark = vec![0u32; lattice.len()];
    let mut sealed = Vec::new();
    let mut search = 1;
    for seed in plugs.iter().flat_map(|&p| link.neighbours(p)) {
        if solid[seed] || mark[seed] != 0 {
            continue;
        }
        search += 1;
        mark[seed] = search;
        let mut seen = vec![seed];
        let mut beside = Vec::new();
        let mut queue = std::collections::BinaryHeap::from([(Reverse(to_border(seed)), seed)]);
        let mut out = false;
        'walk: while let Some((Reverse(d), i)) = queue.pop() {
            if d == 0 {
                out = true;
                break;
            }
            for j in link.neighbours(i) {
                match (solid[j], mark[j]) {
                    (true, _) => beside.push(j),
                    (false, 1) => {
                        out = true;
                        break 'walk;
                    }
                    (false, m) if m != search => {
                        mark[j] = search;
                        seen.push(j);
                        queue.push((Reverse(to_border(j)), j));
                    }
                    _ => {}
                }
            }
        }
        if out {
            for i in seen {
                mark[i] = 1;
            }
        } else {
            sealed.push(beside);
        }
    }
    sealed
}

/// The link of a node of `lattice` in the Kuhn triangulation: its 14 neighbours, and the pairs and
/// triples of them that span an edge or a triangle with it (those mutually joined by Kuhn edges:
/// the triangulation is a flag complex).
struct Link {
    lattice: Lattice,
    offsets: [[i64; 3]; 14],
    /// The index steps to the neighbours, for nodes off the lattice's border.
    steps: [isize; 14],
    edges: Vec<(usize, usize)>,
    triangles: Vec<(usize, usize, usize)>,
}

impl Link {
    fn new(lattice: &Lattice) -> Link {
        let offsets: [[i64; 3]; 14] = std::array::from_fn(|k| {
            let m = k / 2 + 1;
            let sign = if k % 2 == 0 { 1 } else { -1 };
            [m & 1, (m >> 1) & 1, (m >> 2) & 1].map(|x| sign * x as i64)
        });
        // Two offsets are joined when they differ by ± a nonzero 0/1 vector.
        let joined = |a: usize, b: usize| {
            let d: [i64; 3] = std::array::from_fn(|x| offsets[a][x] - offsets[b][x]);
            d != [0; 3]
                && (d.iter().all(|x| (0..=1).contains(x)) || d.iter().all(|x| (-1..=0).contains(x)))
        };
        let mut edges = Vec::new();
        let mut triangles = Vec::new();
        for a in 0..14 {
            for b in (a + 1..14).filter(|&b| joined(a, b)) {
                edges.push((a, b));
                triangles.extend(
                    (b + 1..14)
                        .filter(|&c| joined(a, c) && joined(b, c))
                        .map(|c| (a, b, c)),
                );
            }
        }
        let steps = offsets.map(|o| {
            (0..3)
                .map(|a| o[a] as isize * lattice.stride(a) as isize)
                .sum()
        });
        Link {
            lattice: *lattice,
            offsets,
            steps,
            edges,
            triangles,
        }
    }

    /// The neighbour of node `c` at offset `o`, if it is on the lattice.
    fn at(lattice: &Lattice, c: [usize; 3], o: [i64; 3]) -> Option<usize> {
        let mut n = [0; 3];
        for a in 0..3 {
            n[a] = usize::try_from(c[a] as i64 + o[a])
                .ok()
                .filter(|&x| x < lattice.dims[a])?;
        }
        Some(lattice.index(n))
    }

    /// The neighbours of node `i`, `None` off the lattice.
    fn around(&self, i: usize) -> [Option<usize>; 14] {
        let c = self.lattice.coords(i);
        if (0..3).all(|a| c[a] > 0 && c[a] + 1 < self.lattice.dims[a]) {
            self.steps.map(|s| Some(i.wrapping_add_signed(s)))
        } else {
            self.offsets.map(|o| Link::at(&self.lattice, c, o))
        }
    }

    /// The neighbours of node `i` that are on the lattice.
    fn neighbours(&self, i: usize) -> impl Iterator<Item = usize> + '_ {
        self.around(i).into_iter().flatten()
    }

    /// The Euler characteristic of the part of node `i`'s link in `solid` (off the lattice counts
    /// as not solid), and whether that part is connected and not empty.
    fn part(&self, i: usize, solid: &[bool]) -> (i64, bool) {
        let m = self.around(i).map(|j| j.is_some_and(|j| solid[j]));
        let vertices = m.iter().filter(|&&x| x).count() as i64;
        let mut root: [usize; 14] = std::array::from_fn(|k| k);
        fn find(root: &mut [usize; 14], mut x: usize) -> usize {
            while root[x] != x {
                root[x] = root[root[x]];
                x = root[x];
            }
            x
        }
        let (mut edges, mut pieces) = (0, vertices);
        for &(a, b) in self.edges.iter().filter(|&&(a, b)| m[a] && m[b]) {
            edges += 1;
            let (ra, rb) = (find(&mut root, a), find(&mut root, b));
            if ra != rb {
                root[ra] = rb;
                pieces -= 1;
            }
        }
        let triangles = (self.triangles.iter())
            .filter(|&&(a, b, c)| m[a] && m[b] && m[c])
            .count() as i64;
        (vertices - edges + triangles, pieces == 1)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::DVec3;

    fn lattice(n: usize) -> Lattice {
        Lattice {
            origin: DVec3::ZERO,
            h: 1.0,
            dims: [n; 3],
        }
    }

    /// χ of the full subcomplex of the Kuhn triangulation on the solid nodes: each node with the
    /// simplices it is the lowest corner of (the link's simplices at non-negative offsets).
    fn euler(l: &Lattice, solid: &[bool]) -> i64 {
        let link = Link::new(l);
        let up: Vec<usize> = (0..14)
            .filter(|&k| link.offsets[k].iter().all(|&x| x >= 0))
            .collect();
        let is_up = |k: usize| up.contains(&k);
        let mut chi = 0;
        for i in (0..l.len()).filter(|&i| solid[i]) {
            let c = l.coords(i);
            let s = |k: usize| Link::at(l, c, link.offsets[k]).is_some_and(|j| solid[j]);
            chi += 1;
            chi -= up.iter().filter(|&&k| s(k)).count() as i64;
            chi += (link.edges.iter())
                .filter(|&&(a, b)| is_up(a) && is_up(b) && s(a) && s(b))
                .count() as i64;
            chi -= (link.triangles.iter())
                .filter(|&&(a, b, c)| is_up(a) && is_up(b) && is_up(c) && s(a) && s(b) && s(c))
                .count() as i64;
        }
        chi
    }

    /// A lattice of side `n` whose solid nodes are those where `f` holds.
    fn solid(n: usize, f: impl Fn([usize; 3]) -> bool) -> (Lattice, Vec<bool>) {
        let l = lattice(n);
        let s = (0..l.len()).map(|i| f(l.coords(i))).collect();
        (l, s)
    }

    /// A slab 4 nodes thick (z in 8..12) across the lattice but its margin, with a square hole
    /// `w` nodes wide through it, and optionally a floor under the hole (a pocket).
    fn slab_with_hole(w: usize, floor: bool) -> (Lattice, Vec<bool>) {
        solid(24, move |[x, y, z]| {
            let inner = |v: usize| (3..21).contains(&v);
            let hole = |v: usize| (12 - w / 2..12 - w / 2 + w).contains(&v);
            let slab = inner(x) && inner(y) && (8..12).contains(&z);
            slab && !(hole(x) && hole(y) && (!floor || z > 8))
        })
    }

    #[test]
    fn the_link_is_a_sphere() {
        let (l, s) = solid(3, |_| true);
        let link = Link::new(&l);
        assert_eq!((link.edges.len(), link.triangles.len()), (36, 24));
        assert_eq!(link.part(l.index([1, 1, 1]), &s), (2, true));
        assert_eq!(euler(&l, &s), 1);
    }

    #[test]
    fn a_narrow_tunnel_is_plugged_a_wide_one_is_not() {
        for (w, plugged) in [(1, true), (2, true), (8, false)] {
            let (l, mut s) = slab_with_hole(w, false);
            assert_eq!(euler(&l, &s), 0, "a slab with a hole is a solid torus");
            let before = s.clone();
            let added = plug(&l, &mut s, 2);
            assert!(added.iter().all(|&i| !before[i] && s[i]));
            assert!((0..l.len()).all(|i| s[i] == before[i] || added.contains(&i)));
            assert_eq!(euler(&l, &s), if plugged { 1 } else { 0 }, "hole {w} wide");
            assert_eq!(added.is_empty(), !plugged);
            // A plug spans the hole thinly: about one layer of the hole's nodes.
            assert!(
                added.len() <= 2 * w * w,
                "hole {w} wide: {} nodes added",
                added.len()
            );
        }
    }

    #[test]
    fn a_pocket_is_not_filled() {
        let (l, mut s) = slab_with_hole(2, true);
        assert_eq!(euler(&l, &s), 1);
        assert!(plug(&l, &mut s, 2).is_empty());
    }

    /// Whether every non-solid node beside the solid reaches the border.
    fn no_pocket_sealed(l: &Lattice, s: &[bool]) -> bool {
        let all: Vec<usize> = (0..l.len()).filter(|&i| s[i]).collect();
        sealed_pockets(&Link::new(l), s, &all).is_empty()
    }

    #[test]
    fn a_pocket_behind_a_narrow_neck_is_not_sealed() {
        // A block hollowed out by a bottle: a wide cavity, open through a neck 2 nodes wide. The
        // closing fills the neck, not the cavity: plugging it would seal the cavity.
        let (l, mut s) = solid(24, |[x, y, z]| {
            let within = |v: usize, a: usize, b: usize| (a..b).contains(&v);
            let block = within(x, 3, 21) && within(y, 3, 21) && within(z, 4, 21);
            let cavity = within(x, 8, 16) && within(y, 8, 16) && within(z, 8, 14);
            let neck = within(x, 11, 13) && within(y, 11, 13) && z >= 14;
            block && !cavity && !neck
        });
        assert_eq!(euler(&l, &s), 1);
        let before = s.clone();
        plug(&l, &mut s, 2);
        assert_eq!(euler(&l, &s), 1);
        assert!(no_pocket_sealed(&l, &s));
        // The neck is a tunnel when the cavity has a second one, on the other side.
        let mut s = before;
        for z in 4..8 {
            for (x, y) in [(11, 11), (11, 12), (12, 11), (12, 12)] {
                s[l.index([x, y, z])] = false;
            }
        }
        assert_eq!(euler(&l, &s), 0);
        plug(&l, &mut s, 2);
        assert_eq!(euler(&l, &s), 1, "one neck plugged");
        assert!(no_pocket_sealed(&l, &s));
    }

    #[test]
    fn the_link_tells_a_plug_from_a_bridge() {
        let (l, mut s) = solid(3, |_| false);
        let link = Link::new(&l);
        let centre = l.index([1, 1, 1]);
        // Solid on two opposite sides only: adding the centre would join them.
        s[l.index([0, 1, 1])] = true;
        s[l.index([2, 1, 1])] = true;
        assert_eq!(link.part(centre, &s), (2, false));
        // A ring of solid around the centre in the z = 1 plane: adding it closes a tunnel.
        for (x, y) in [(0, 0), (1, 0), (2, 1), (2, 2), (1, 2), (0, 1)] {
            s[l.index([x, y, 1])] = true;
        }
        let (chi, connected) = link.part(centre, &s);
        assert!(connected && chi <= 0, "{chi}");
    }

    #[test]
    fn a_gap_between_fingers_is_not_webbed() {
        // Two bars two nodes apart, joined at one end: a U, no tunnel.
        let (l, mut s) = solid(24, |[x, y, z]| {
            let bar = (4..8).contains(&x) || (10..14).contains(&x);
            (4..20).contains(&y) && (8..12).contains(&z) && ((4..14).contains(&x) && y < 8 || bar)
        });
        assert_eq!(euler(&l, &s), 1);
        assert!(plug(&l, &mut s, 2).is_empty());
        // Two bars apart: no tunnel either, and no bridge.
        let (l, mut s) = solid(24, |[x, y, z]| {
            ((4..8).contains(&x) || (10..14).contains(&x))
                && (4..20).contains(&y)
                && (8..12).contains(&z)
        });
        assert_eq!(euler(&l, &s), 2);
        assert!(plug(&l, &mut s, 2).is_empty());
    }

    /// The number of connected sets of nodes where `member` holds (joined along Kuhn edges).
    fn pieces(l: &Lattice, member: impl Fn(usize) -> bool) -> usize {
        let link = Link::new(l);
        let mut seen = vec![false; l.len()];
        let mut count = 0;
        for seed in 0..l.len() {
            if seen[seed] || !member(seed) {
                continue;
            }
            count += 1;
            seen[seed] = true;
            let mut stack = vec![seed];
            while let Some(i) = stack.pop() {
                for j in link.neighbours(i) {
                    if !seen[j] && member(j) {
                        seen[j] = true;
                        stack.push(j);
                    }
                }
            }
        }
        count
    }

    proptest::proptest! {
        #![proptest_config(proptest::prelude::ProptestConfig::with_cases(64))]

        /// Whatever the solid (a union of boxes, so with tunnels, gaps and pockets of every width),
        /// the plugs only add nodes, join no two pieces of it, close no pocket and open no tunnel:
        /// the solid's χ (pieces − tunnels + cavities) can only grow, by the tunnels plugged.
        #[test]
        fn plugs_join_nothing_and_seal_nothing(
            boxes in proptest::collection::vec(
                (2usize..14, 2usize..14, 2usize..14, 1usize..6, 1usize..6, 1usize..6),
                1..8,
            ),
            holes in proptest::collection::vec(
                (2usize..14, 2usize..14, 2usize..14, 1usize..4, 1usize..4, 1usize..4),
                0..6,
            ),
        ) {
            let inside = |list: &[(usize, usize, usize, usize, usize, usize)], c: [usize; 3]| {
                list.iter().any(|&(x, y, z, a, b, d)| {
                    (x..x + a).contains(&c[0]) && (y..y + b).contains(&c[1]) && (z..z + d).contains(&c[2])
                })
            };
            let (l, mut s) = solid(20, |c| inside(&boxes, c) && !inside(&holes, c));
            let before = s.clone();
            let (chi, solids, gaps) = (euler(&l, &s), pieces(&l, |i| s[i]), pieces(&l, |i| !s[i]));
            let added = plug(&l, &mut s, 2);
            proptest::prop_assert!((0..l.len()).all(|i| s[i] == (before[i] || added.contains(&i))));
            proptest::prop_assert_eq!(pieces(&l, |i| s[i]), solids);
            proptest::prop_assert_eq!(pieces(&l, |i| !s[i]), gaps);
            proptest::prop_assert!(euler(&l, &s) >= chi);
        }
    }
}
