//! The pieces a cut would leave, found without cutting: the piece of every vertex
//! ([`virtual_pieces`], [`Links::pieces`]), and whether a cut along one loop leaves one piece,
//! opening a handle ([`Handles`]).

use super::component::Component;
use super::section::Section;
use crate::mesh::topology::{Edges, UnionFind};

/// Marks "none" in per-edge tables: no crossing point, not a tree edge.
const NONE: u32 = u32::MAX;

/// The piece each vertex would fall in if `regions` were cut: vertices join along every edge
/// except those crossing the regions' loops, and each side's cap of each region joins all the
/// vertices it touches (by union–find; [`Links::pieces`] finds the same faster for one region where
/// the edges connect every vertex).
pub(super) fn virtual_pieces(
    c: &Component,
    edges: &Edges,
    s: &Section,
    regions: &[usize],
) -> Vec<u32> {
    // The position in `regions` of the region holding each loop, if chosen.
    let chosen: Vec<Option<usize>> = (0..s.loops.len())
        .map(|l| {
            regions
                .iter()
                .position(|&r| s.regions[r].loops.contains(&l))
        })
        .collect();
    let mut uf = UnionFind::new(c.positions.len());
    // Per chosen region, a vertex of its negative and of its positive side once met.
    let mut reps: Vec<[Option<u32>; 2]> = vec![[None; 2]; regions.len()];
    for (i, e) in edges.edges.iter().enumerate() {
        let p = s.edge_point[i];
        let Some(k) = (p != NONE)
            .then(|| chosen[s.point_loop[p as usize] as usize])
            .flatten()
        else {
            uf.union(e.a, e.b);
            continue;
        };
        for v in [e.a, e.b] {
            let rep = &mut reps[k][usize::from(s.positive[v as usize])];
            match *rep {
                Some(r) => uf.union(r, v),
                None => *rep = Some(v),
            }
        }
    }
    (0..c.positions.len() as u32).map(|v| uf.find(v)).collect()
}

/// The edges around each vertex (compressed rows): the other end and the edge's index.
pub(super) struct Links {
    offsets: Vec<u32>,
    links: Vec<(u32, u32)>,
}

/// Marks a vertex no search has reached yet.
const UNSEEN: u32 = u32::MAX;

impl Links {
    /// The edges around each of the `n` vertices; `None` when there is no vertex.
    pub(super) fn new(n: usize, edges: &Edges) -> Option<Links> {
        let mut offsets = vec![0u32; n + 1];
        for e in &edges.edges {
            offsets[e.a as usize + 1] += 1;
            offsets[e.b as usize + 1] += 1;
        }
        for v in 0..n {
            offsets[v + 1] += offsets[v];
        }
        let mut fill = offsets.clone();
        let mut links = vec![(0, 0); 2 * edges.edges.len()];
        for (i, e) in edges.edges.iter().enumerate() {
            for (v, w) in [(e.a, e.b), (e.b, e.a)] {
                links[fill[v as usize] as usize] = (w, i as u32);
                fill[v as usize] += 1;
            }
        }
        (n > 0).then_some(Links { offsets, links })
    }

    /// The edges around vertex `v`: the other end and the edge's index.
    pub(super) fn of(&self, v: u32) -> &[(u32, u32)] {
        &self.links[self.offsets[v as usize] as usize..self.offsets[v as usize + 1] as usize]
    }

    /// Whether the edges join every vertex to vertex 0.
    pub(super) fn connected(&self) -> bool {
        let n = self.offsets.len() - 1;
        let mut seen = vec![false; n];
        let mut stack = vec![0u32];
        seen[0] = true;
        let mut count = 1;
        while let Some(v) = stack.pop() {
            for &(w, _) in self.of(v) {
                if !seen[w as usize] {
                    seen[w as usize] = true;
                    count += 1;
                    stack.push(w);
                }
            }
        }
        count == n
    }

    /// The pieces of [`virtual_pieces`] (the same partition, numbered 0 and 1) for a connected
    /// component. The cut leaves at most two pieces, one holding the vertices by the cut on its
    /// positive side, the other those on its negative side (a piece without a vertex by the cut
    /// would have been a component of its own). Both are searched from those vertices at once,
    /// one vertex at a time each, along edges that do not cross the region's loops, until one
    /// search ends (that piece is whole, the other is the rest) or they meet (one piece).
    pub(super) fn pieces(&self, edges: &Edges, s: &Section, region: usize) -> Vec<u32> {
        let n = self.offsets.len() - 1;
        let chosen: Vec<bool> = (0..s.loops.len())
            .map(|l| s.regions[region].loops.contains(&l))
            .collect();
        let cut = |e: u32| {
            let p = s.edge_point[e as usize];
            p != NONE && chosen[s.point_loop[p as usize] as usize]
        };
        let mut label = vec![UNSEEN; n];
        let mut queues: [Vec<u32>; 2] = [Vec::new(), Vec::new()];
        for &l in &s.regions[region].loops {
            for &p in &s.loops[l] {
                let e = &edges.edges[s.point_edge[p as usize] as usize];
                for v in [e.a, e.b] {
                    let side = usize::from(!s.positive[v as usize]);
                    if label[v as usize] == UNSEEN {
                        label[v as usize] = side as u32;
                        queues[side].push(v);
                    }
                }
            }
        }
        let mut next = [0usize; 2];
        loop {
            for side in 0..2 {
                let Some(&v) = queues[side].get(next[side]) else {
                    let whole = side as u32;
                    label.iter_mut().for_each(|l| {
                        if *l != whole {
                            *l = 1 - whole;
                        }
                    });
                    return label;
                };
                next[side] += 1;
                for &(w, e) in self.of(v) {
                    if cut(e) {
                        continue;
                    }
                    match label[w as usize] {
                        UNSEEN => {
                            label[w as usize] = side as u32;
                            queues[side].push(w);
                        }
                        l if l == side as u32 => {}
                        _ => return vec![0; n],
                    }
                }
            }
        }
    }
}

/// The cycles that, with the triangles' boundaries, span every cycle of a connected component's
/// edges (mod 2): on a closed surface of genus g there are 2g of them, around and through each
/// handle. They are the cycles a spanning tree of the vertices closes with the edges that a
/// spanning forest of the triangles (joined across the other edges) leaves over: the tree–cotree
/// construction (Eppstein, "Dynamic generators of topologically embedded graphs", SODA 2003).
///
/// They tell whether a cut along one loop of a cross-section leaves one piece, without a search
/// over the vertices ([`Handles::opened_by`]).
pub(super) struct Handles {
    /// Per edge: its lower end in the tree (the end farther from vertex 0), or [`NONE`] off it.
    below: Vec<u32>,
    /// Per vertex: its position in the tree's depth-first order; its subtree is the vertices from
    /// there up to `end`.
    start: Vec<u32>,
    /// Per vertex: the position after its subtree's last vertex.
    end: Vec<u32>,
    /// The edges left over, each closing one of the cycles with the tree's path between its ends.
    leftover: Vec<u32>,
}

impl Handles {
    /// The cycles of the component whose edges are `edges` (around each vertex: `links`, which
    /// join every vertex).
    pub(super) fn new(links: &Links, edges: &Edges) -> Handles {
        let n = links.offsets.len() - 1;
        let mut below = vec![NONE; edges.edges.len()];
        let (mut start, mut end) = (vec![UNSEEN; n], vec![0u32; n]);
        // The tree: a depth-first search from vertex 0, each vertex with the next link to follow.
        start[0] = 0;
        let mut clock = 1;
        let mut stack: Vec<(u32, usize)> = vec![(0, 0)];
        while let Some(top) = stack.last_mut() {
            let (v, k) = *top;
            let Some(&(w, e)) = links.of(v).get(k) else {
                end[v as usize] = clock;
                stack.pop();
                continue;
            };
            top.1 += 1;
            if start[w as usize] == UNSEEN {
                start[w as usize] = clock;
                clock += 1;
                below[e as usize] = w;
                stack.push((w, 0));
            }
        }
        // The forest of triangles, joined across edges off the tree with two triangles; the other
        // edges off the tree are left over.
        let mut sides = vec![[NONE; 2]; edges.edges.len()];
        for (t, around) in edges.triangle_edges.iter().enumerate() {
            for &e in around {
                let s = &mut sides[e as usize];
                s[usize::from(s[0] != NONE)] = t as u32;
            }
        }
        let mut forest = UnionFind::new(edges.triangle_edges.len());
        let leftover = (0..edges.edges.len() as u32)
            .filter(|&e| {
                let [a, b] = sides[e as usize];
                if below[e as usize] != NONE {
                    return false;
                }
                if edges.edges[e as usize].triangles != 2 || forest.find(a) == forest.find(b) {
                    return true;
                }
                forest.union(a, b);
                false
            })
            .collect();
        Handles {
            below,
            start,
            end,
            leftover,
        }
    }

    /// How many cycles there are (2g on a closed surface of genus g).
    #[cfg(test)]
    pub(super) fn len(&self) -> usize {
        self.leftover.len()
    }

    /// Whether cutting along one loop, which crosses edges `crossed` (each once), leaves the
    /// component in one piece: whether it crosses one of the cycles an odd number of times.
    ///
    /// The crossed edges are a cocycle (a triangle has none or two of them, both on the loop).
    /// The cut leaves two pieces exactly when they are the edges between the two, a coboundary,
    /// which crosses every cycle an even number of times; and a cocycle even on the triangles and
    /// on these cycles is even on every cycle, so is a coboundary (the component is connected).
    /// (The vertices by the loop on one side are joined by edges the loop does not cross, so one
    /// loop leaves at most two pieces.) An edge of the tree lies on the cycle of a left-over edge
    /// when one end of that edge is below it and the other is not.
    pub(super) fn opened_by(&self, edges: &Edges, crossed: &[u32]) -> bool {
        let under = |e: u32, v: u32| {
            let w = self.below[e as usize] as usize;
            (self.start[w]..self.end[w]).contains(&self.start[v as usize])
        };
        self.leftover.iter().any(|&l| {
            let (a, b) = (edges.edges[l as usize].a, edges.edges[l as usize].b);
            let on_cycle = |&&e: &&u32| {
                e == l || (self.below[e as usize] != NONE && under(e, a) != under(e, b))
            };
            crossed.iter().filter(on_cycle).count() % 2 == 1
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::acd::plane_search::cube_directions;
    use crate::acd::Plane;

    #[test]
    fn the_two_sided_search_finds_the_pieces_union_find_finds() {
        let meshes = [
            crate::shapes::torus(1.0, 0.3, 32, 12).unwrap(),
            crate::shapes::plus_cross(),
            crate::shapes::stick_figure(),
        ];
        for mesh in meshes {
            let c = Component::from_solid(&mesh).unwrap();
            let edges = crate::mesh::topology::edges(&c.triangles);
            let links = Links::new(c.positions.len(), &edges).unwrap();
            assert!(links.connected());
            let centre = c.centroid();
            for d in cube_directions() {
                for o in [-0.3, 0.0, 0.2] {
                    let plane = Plane::through(centre + d * o, d);
                    let Ok(s) = Section::new(&c, &edges, plane, 1e-9) else {
                        continue;
                    };
                    for region in 0..s.regions.len() {
                        let a = virtual_pieces(&c, &edges, &s, &[region]);
                        let b = links.pieces(&edges, &s, region);
                        // The same partition: the labels correspond one to one.
                        let distinct = |mut l: Vec<(u32, u32)>| {
                            l.sort_unstable();
                            l.dedup();
                            l.len()
                        };
                        let pairs: Vec<(u32, u32)> = a.iter().copied().zip(b).collect();
                        let n = distinct(pairs.clone());
                        assert_eq!(n, distinct(pairs.iter().map(|p| (p.0, 0)).collect()));
                        assert_eq!(n, distinct(pairs.iter().map(|p| (0, p.1)).collect()));
                    }
                }
            }
        }
    }

    /// A plate with two holes: genus 2.
    fn plate_with_two_holes() -> crate::mesh::Mesh {
        let cells: Vec<[i32; 3]> = (0..5)
            .flat_map(|x| (0..3).map(move |y| [x, y, 0]))
            .filter(|c| *c != [1, 1, 0] && *c != [3, 1, 0])
            .collect();
        crate::shapes::polycube(&cells, 1.0).unwrap()
    }

    #[test]
    fn a_loop_opens_a_handle_exactly_when_the_search_finds_one_piece() {
        let meshes = [
            (crate::shapes::torus(1.0, 0.3, 32, 12).unwrap(), 1),
            (plate_with_two_holes(), 2),
            (crate::shapes::plus_cross(), 0),
            (crate::shapes::stick_figure(), 0),
        ];
        let (mut one, mut two) = (0, 0);
        for (mesh, genus) in meshes {
            let c = Component::from_solid(&mesh).unwrap();
            let edges = crate::mesh::topology::edges(&c.triangles);
            let links = Links::new(c.positions.len(), &edges).unwrap();
            let handles = Handles::new(&links, &edges);
            assert_eq!(handles.len(), 2 * genus);
            let b = crate::mesh::Aabb::around(c.positions.iter().copied()).unwrap();
            let (lo, hi) = (b.min, b.max);
            for d in cube_directions() {
                for t in [0.1, 0.3, 0.5, 0.55, 0.8] {
                    let plane = Plane::through(lo.lerp(hi, t), d);
                    let Ok(s) = Section::new(&c, &edges, plane, 1e-9) else {
                        continue;
                    };
                    for (region, r) in s.regions.iter().enumerate() {
                        let &[l] = &r.loops[..] else {
                            continue;
                        };
                        let crossed: Vec<u32> = s.loops[l]
                            .iter()
                            .map(|&p| s.point_edge[p as usize])
                            .collect();
                        let whole = links.pieces(&edges, &s, region).iter().all(|&p| p == 0);
                        assert_eq!(handles.opened_by(&edges, &crossed), whole);
                        if whole {
                            one += 1;
                        } else {
                            two += 1;
                        }
                    }
                }
            }
        }
        // Both answers occur.
        assert!(
            one > 10 && two > 10,
            "{one} cuts leave one piece, {two} two"
        );
    }
}
