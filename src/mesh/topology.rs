//! Adjacency of a triangle mesh: edges, vertex fans, shells, boundary loops and orientation.
//!
//! Everything here is computed from the triangle list alone (no positions), in O(n log n) at most.

use std::collections::HashMap;

/// An undirected edge and the triangles around it.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Edge {
    /// The smaller vertex index.
    pub a: u32,
    /// The larger vertex index.
    pub b: u32,
    /// How many triangles contain the edge: 1 on a boundary, 2 inside a manifold surface, more where
    /// the surface is non-manifold.
    pub triangles: u32,
    /// How many of those triangles run the edge from `a` to `b`; a consistently oriented manifold edge
    /// has exactly one.
    pub forward: u32,
    /// The first triangle (lowest index) that contains the edge.
    pub first_triangle: u32,
}

/// The edges of a mesh and, for every triangle corner, the edge that starts at that corner (corner
/// `k` of triangle `t` starts the side `t[k] → t[(k+1)%3]`).
#[derive(Clone, Debug, Default)]
pub struct Edges {
    /// Every undirected edge once, sorted by `(a, b)`.
    pub edges: Vec<Edge>,
    /// For each triangle, the index in `edges` of its three sides (side k joins corners k and k+1).
    pub triangle_edges: Vec<[u32; 3]>,
}

/// Finds every edge of `triangles` with the number of triangles around it (linear, but for sorting
/// the few sides at each vertex).
pub fn edges(triangles: &[[u32; 3]]) -> Edges {
    let sides = sides_by_edge(triangles);
    let mut edges = Vec::new();
    let mut triangle_edges = vec![[0u32; 3]; triangles.len()];
    let mut i = 0;
    while i < sides.len() {
        let key = sides[i].0;
        let (a, b) = ((key >> 32) as u32, key as u32);
        let mut edge = Edge {
            a,
            b,
            triangles: 0,
            forward: 0,
            first_triangle: sides[i].1 / 3,
        };
        while i < sides.len() && sides[i].0 == key {
            let corner = sides[i].1;
            let (t, k) = ((corner / 3) as usize, (corner % 3) as usize);
            triangle_edges[t][k] = edges.len() as u32;
            edge.triangles += 1;
            if triangles[t][k] == a {
                edge.forward += 1;
            }
            i += 1;
        }
        edges.push(edge);
    }
    Edges {
        edges,
        triangle_edges,
    }
}

/// Every undirected edge of `triangles` once, as (smaller, larger) vertex, in increasing order.
pub fn edge_ends(triangles: &[[u32; 3]]) -> Vec<(u32, u32)> {
    let mut ends: Vec<(u32, u32)> = sides_by_edge(triangles)
        .into_iter()
        .map(|(key, _)| ((key >> 32) as u32, key as u32))
        .collect();
    ends.dedup();
    ends
}

/// Every triangle side as (edge key, corner): the key is `(a << 32) | b` for the edge's smaller and
/// larger vertex a and b, the corner `3t + k` for side k of triangle t. In increasing order (the
/// pairs are distinct): by a counting sort on a, then a sort of each vertex's few sides.
fn sides_by_edge(triangles: &[[u32; 3]]) -> Vec<(u64, u32)> {
    let n = triangles
        .iter()
        .flatten()
        .max()
        .map_or(0, |&m| m as usize + 1);
    let ends = |t: &[u32; 3], k: usize| {
        let (u, v) = (t[k], t[(k + 1) % 3]);
        (u.min(v), u.max(v))
    };
    let mut start = vec![0u32; n + 1];
    for t in triangles {
        for k in 0..3 {
            start[ends(t, k).0 as usize + 1] += 1;
        }
    }
    for v in 0..n {
        start[v + 1] += start[v];
    }
    let mut fill = start.clone();
    let mut sides = vec![(0u64, 0u32); triangles.len() * 3];
    for (i, t) in triangles.iter().enumerate() {
        for k in 0..3 {
            let (a, b) = ends(t, k);
            let slot = &mut fill[a as usize];
            sides[*slot as usize] = ((u64::from(a) << 32) | u64::from(b), (i * 3 + k) as u32);
            *slot += 1;
        }
    }
    for v in 0..n {
        sides[start[v] as usize..start[v + 1] as usize].sort_unstable();
    }
    sides
}

/// For every vertex, the triangles that use it, stored compactly (CSR).
#[derive(Clone, Debug)]
pub struct VertexTriangles {
    offsets: Vec<u32>,
    triangles: Vec<u32>,
}

impl VertexTriangles {
    /// Builds the vertex → triangles table for `vertex_count` vertices in O(n).
    pub fn new(vertex_count: usize, triangles: &[[u32; 3]]) -> Self {
        let mut offsets = vec![0u32; vertex_count + 1];
        for tri in triangles {
            for &v in tri {
                offsets[v as usize + 1] += 1;
            }
        }
        for i in 0..vertex_count {
            offsets[i + 1] += offsets[i];
        }
        let mut fill = offsets.clone();
        let mut list = vec![0u32; triangles.len() * 3];
        for (t, tri) in triangles.iter().enumerate() {
            for &v in tri {
                list[fill[v as usize] as usize] = t as u32;
                fill[v as usize] += 1;
            }
        }
        VertexTriangles {
            offsets,
            triangles: list,
        }
    }

    /// The triangles around vertex `v`.
    pub fn of(&self, v: u32) -> &[u32] {
        let v = v as usize;
        &self.triangles[self.offsets[v] as usize..self.offsets[v + 1] as usize]
    }
}

/// A union–find forest over `n` items with path halving and union by size.
#[derive(Clone, Debug)]
pub struct UnionFind {
    parent: Vec<u32>,
    size: Vec<u32>,
}

impl UnionFind {
    /// `n` singleton sets.
    pub fn new(n: usize) -> Self {
        UnionFind {
            parent: (0..n as u32).collect(),
            size: vec![1; n],
        }
    }

    /// The representative of `x`'s set.
    pub fn find(&mut self, mut x: u32) -> u32 {
        while self.parent[x as usize] != x {
            let grand = self.parent[self.parent[x as usize] as usize];
            self.parent[x as usize] = grand;
            x = grand;
        }
        x
    }

    /// Merges the sets of `a` and `b`.
    pub fn union(&mut self, a: u32, b: u32) {
        let (mut a, mut b) = (self.find(a), self.find(b));
        if a == b {
            return;
        }
        if self.size[a as usize] < self.size[b as usize] {
            std::mem::swap(&mut a, &mut b);
        }
        self.parent[b as usize] = a;
        self.size[a as usize] += self.size[b as usize];
    }
}

/// Labels every triangle with its shell: triangles that share an edge are in the same shell (two
/// pieces touching at a single vertex stay apart). Shells are numbered 0.. in order of their first
/// triangle. Returns the labels and the shell count.
pub fn shells(triangles: &[[u32; 3]], edges: &Edges) -> (Vec<u32>, usize) {
    let mut uf = UnionFind::new(triangles.len());
    for (t, sides) in edges.triangle_edges.iter().enumerate() {
        for &e in sides {
            uf.union(t as u32, edges.edges[e as usize].first_triangle);
        }
    }
    let mut number: HashMap<u32, u32> = HashMap::new();
    let labels = (0..triangles.len() as u32)
        .map(|t| {
            let root = uf.find(t);
            let next = number.len() as u32;
            *number.entry(root).or_insert(next)
        })
        .collect();
    (labels, number.len())
}

/// Counts the boundary loops: cycles of edges that have exactly one triangle.
///
/// Boundary half-edges are chained head to tail within their shell (layers of a tail that share
/// the vertices of their rims keep a loop each); where a vertex starts several of them in one
/// shell (two holes touching at a vertex) each is used once, so touching holes count separately.
pub fn boundary_loops(triangles: &[[u32; 3]], edges: &Edges) -> Vec<Vec<u32>> {
    let (shell, _) = shells(triangles, edges);
    let mut next: HashMap<(u32, u32), Vec<u32>> = HashMap::new();
    let mut starts = Vec::new();
    for (t, tri) in triangles.iter().enumerate() {
        for k in 0..3 {
            if edges.edges[edges.triangle_edges[t][k] as usize].triangles == 1 {
                next.entry((tri[k], shell[t]))
                    .or_default()
                    .push(tri[(k + 1) % 3]);
                starts.push((tri[k], shell[t]));
            }
        }
    }
    let mut loops = Vec::new();
    for (start, s) in starts {
        let Some(first) = next.get_mut(&(start, s)).and_then(|l| l.pop()) else {
            continue;
        };
        let mut lp = vec![start];
        let mut at = first;
        while at != start {
            lp.push(at);
            match next.get_mut(&(at, s)).and_then(|l| l.pop()) {
                Some(n) => at = n,
                None => break, // an open chain (inconsistent orientation): count what we have
            }
        }
        loops.push(lp);
    }
    loops
}

/// Orients every shell consistently where it can: returns, for each triangle, whether to flip it so
/// that neighbours across each two-triangle edge run that edge in opposite directions, and the
/// triangles where the walk met a contradiction (none if every shell is orientable).
///
/// The first triangle of each shell keeps its winding; a breadth-first walk over manifold edges
/// decides the others.
pub fn orientation(triangles: &[[u32; 3]], edges: &Edges) -> (Vec<bool>, Vec<u32>) {
    let n = triangles.len();
    let mut edge_tris: Vec<[u32; 2]> = vec![[u32::MAX; 2]; edges.edges.len()];
    for t in 0..n {
        for k in 0..3 {
            let e = edges.triangle_edges[t][k] as usize;
            if edges.edges[e].triangles == 2 {
                let slot = if edge_tris[e][0] == u32::MAX { 0 } else { 1 };
                edge_tris[e][slot] = t as u32;
            }
        }
    }
    let runs_forward = |t: usize, e: usize| {
        triangles[t]
            .iter()
            .position(|&v| v == edges.edges[e].a)
            .is_some_and(|k| triangles[t][(k + 1) % 3] == edges.edges[e].b)
    };
    let mut flip = vec![false; n];
    let mut seen = vec![false; n];
    let mut conflicts = Vec::new();
    let mut queue = std::collections::VecDeque::new();
    for seed in 0..n {
        if seen[seed] {
            continue;
        }
        seen[seed] = true;
        queue.push_back(seed);
        while let Some(t) = queue.pop_front() {
            for k in 0..3 {
                let e = edges.triangle_edges[t][k] as usize;
                let [t0, t1] = edge_tris[e];
                if t1 == u32::MAX {
                    continue;
                }
                let other = if t0 as usize == t { t1 } else { t0 } as usize;
                let same_direction = runs_forward(t, e) == runs_forward(other, e);
                let want = flip[t] ^ same_direction;
                if !seen[other] {
                    seen[other] = true;
                    flip[other] = want;
                    queue.push_back(other);
                } else if flip[other] != want {
                    conflicts.push(t as u32);
                }
            }
        }
    }
    (flip, conflicts)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn tetra() -> Vec<[u32; 3]> {
        vec![[0, 2, 1], [0, 1, 3], [1, 2, 3], [2, 0, 3]]
    }

    #[test]
    fn closed_tetrahedron_has_six_two_sided_consistent_edges() {
        let e = edges(&tetra());
        assert_eq!(e.edges.len(), 6);
        assert!(e.edges.iter().all(|e| e.triangles == 2 && e.forward == 1));
        assert!(boundary_loops(&tetra(), &e).is_empty());
    }

    #[test]
    fn open_tetrahedron_has_one_loop_of_three() {
        let tris = &tetra()[1..];
        let e = edges(tris);
        let loops = boundary_loops(tris, &e);
        assert_eq!(loops.len(), 1);
        assert_eq!(loops[0].len(), 3);
    }

    #[test]
    fn layers_sharing_rim_vertices_keep_a_loop_each() {
        // Two open cones (a tail's layers): the second's rim runs through the first's four rim
        // vertices and four of its own, so the two rims share vertices but no edge. The triangles
        // are listed so that a walk free to change layers at a shared vertex would.
        let a: Vec<[u32; 3]> = (0..4).map(|i| [i, (i + 1) % 4, 10]).collect();
        let rim = [0, 4, 1, 5, 2, 6, 3, 7];
        let b: Vec<[u32; 3]> = (0..8).map(|i| [rim[i], rim[(i + 1) % 8], 11]).collect();
        let tris = [&a[..1], &b[..3], &a[1..], &b[3..]].concat();
        let e = edges(&tris);
        let (shell, count) = shells(&tris, &e);
        assert_eq!(count, 2);
        let mut lengths = Vec::new();
        for l in boundary_loops(&tris, &e) {
            let of = |v: u32| {
                (tris.iter().zip(&shell))
                    .filter(move |(t, _)| t.contains(&v))
                    .map(|(_, &s)| s)
            };
            let own = if l.contains(&4) { 1 } else { 0 };
            assert!(l.iter().all(|&v| of(v).any(|s| s == own)), "{l:?}");
            assert_eq!(l.len(), [4, 8][own as usize], "{l:?}");
            lengths.push(l.len());
        }
        lengths.sort_unstable();
        assert_eq!(lengths, [4, 8]);
    }

    #[test]
    fn orientation_flips_the_odd_triangle() {
        let mut tris = tetra();
        tris[2] = [1, 3, 2];
        let e = edges(&tris);
        let (flip, conflicts) = orientation(&tris, &e);
        assert!(conflicts.is_empty());
        assert_eq!(flip, vec![false, false, true, false]);
    }

    #[test]
    fn shells_split_disjoint_pieces() {
        // The third triangle shares an edge with the first; the fourth only a vertex.
        let tris = vec![[0, 1, 2], [3, 4, 5], [2, 1, 6], [6, 7, 8]];
        let (labels, n) = shells(&tris, &edges(&tris));
        assert_eq!(n, 3);
        assert_eq!(labels, vec![0, 1, 0, 2]);
    }
}
