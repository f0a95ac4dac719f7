//! Distances along a surface's edges (Dijkstra's algorithm over the edge graph), and the shortest
//! edge path between two vertices.

use super::topology::Edges;
use glam::DVec3;
use std::cmp::Ordering;
use std::collections::BinaryHeap;

/// Marks a vertex that no search has reached from the seeds (in [`Distances::previous`]), or a
/// seed.
const NONE: usize = usize::MAX;

/// The edge graph of a surface: each vertex's neighbours along `edges`, with the edges' lengths.
pub struct EdgeGraph(Vec<Vec<(usize, f64)>>);

impl EdgeGraph {
    /// The edge graph of `edges` over `positions`.
    pub fn new(positions: &[DVec3], edges: &Edges) -> EdgeGraph {
        let mut around = vec![Vec::new(); positions.len()];
        for e in &edges.edges {
            let (a, b) = (e.a as usize, e.b as usize);
            let w = positions[a].distance(positions[b]);
            around[a].push((b, w));
            around[b].push((a, w));
        }
        EdgeGraph(around)
    }

    /// The distances along edges from the nearest of `seeds` to every vertex (infinite where
    /// none leads), stopping once `target` (if any) is settled.
    pub fn distances(
        &self,
        seeds: impl IntoIterator<Item = usize>,
        target: Option<usize>,
    ) -> Distances {
        let n = self.0.len();
        let mut d = Distances {
            distance: vec![f64::INFINITY; n],
            previous: vec![NONE; n],
        };
        let mut heap = BinaryHeap::new();
        for v in seeds {
            d.distance[v] = 0.0;
            heap.push(Entry(0.0, v));
        }
        while let Some(Entry(at, v)) = heap.pop() {
            if at > d.distance[v] {
                continue;
            }
            if Some(v) == target {
                break;
            }
            for &(u, w) in &self.0[v] {
                if at + w < d.distance[u] {
                    d.distance[u] = at + w;
                    d.previous[u] = v;
                    heap.push(Entry(at + w, u));
                }
            }
        }
        d
    }

    /// The shortest edge path from `from` to `to`, both ends included (empty when none leads).
    pub fn shortest_path(&self, from: usize, to: usize) -> Vec<usize> {
        let d = self.distances([from], Some(to));
        if d.distance[to].is_infinite() {
            return Vec::new();
        }
        let mut path = vec![to];
        while let Some(&v) = path.last().filter(|&&v| v != from) {
            path.push(d.previous[v]);
        }
        path.reverse();
        path
    }
}

/// What [`EdgeGraph::distances`] found.
pub struct Distances {
    /// Each vertex's distance from the nearest seed.
    pub distance: Vec<f64>,
    /// The vertex before each on a shortest path from the seeds.
    previous: Vec<usize>,
}

/// A min-heap entry (distance, vertex).
#[derive(PartialEq)]
struct Entry(f64, usize);

impl Eq for Entry {}

impl Ord for Entry {
    fn cmp(&self, other: &Self) -> Ordering {
        other.0.total_cmp(&self.0).then(other.1.cmp(&self.1))
    }
}

impl PartialOrd for Entry {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mesh::topology;

    #[test]
    fn a_path_around_a_box_runs_along_its_edges() {
        // A unit cube: from a corner to the opposite one, three edges long at most, √2 + 1 at
        // least along a face diagonal then an edge.
        let (positions, triangles) = crate::shapes::cuboid(DVec3::ZERO, DVec3::ONE);
        let g = EdgeGraph::new(&positions, &topology::edges(&triangles));
        let corner = |p: DVec3| {
            positions
                .iter()
                .position(|q| q.distance(p) < 1e-12)
                .unwrap()
        };
        let (a, b) = (corner(DVec3::ZERO), corner(DVec3::ONE));
        let path = g.shortest_path(a, b);
        assert_eq!((path.first(), path.last()), (Some(&a), Some(&b)));
        let length: f64 = path
            .windows(2)
            .map(|w| positions[w[0]].distance(positions[w[1]]))
            .sum();
        let d = g.distances([a], None).distance[b];
        assert!((length - d).abs() < 1e-12, "{length} {d}");
        assert!(d >= 2f64.sqrt() + 1.0 - 1e-12 && d <= 3.0 + 1e-12, "{d}");
        assert_eq!(g.shortest_path(a, a), vec![a]);
    }

    #[test]
    fn nothing_leads_to_another_shell() {
        let (mut positions, mut triangles) = crate::shapes::cuboid(DVec3::ZERO, DVec3::ONE);
        let (p2, t2) = crate::shapes::cuboid(DVec3::splat(3.0), DVec3::splat(4.0));
        let n = positions.len() as u32;
        positions.extend(p2);
        triangles.extend(t2.into_iter().map(|t| t.map(|v| v + n)));
        let g = EdgeGraph::new(&positions, &topology::edges(&triangles));
        assert!(g.shortest_path(0, n as usize).is_empty());
        assert!(g.distances([0], None).distance[n as usize].is_infinite());
    }
}
