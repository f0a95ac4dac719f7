//! Comparing skeletons by graph edit distance, as the paper's robustness tests do (§5, Table 2):
//! D_O counts every node and edge insertion or removal (unit costs, Bunke & Kandel 2000, the
//! paper's [11]); D_O² leaves out the insertion and removal of degree-2 nodes, which do not change
//! a skeleton's topology.
//!
//! D_O² is the exact edit distance between the *reduced* graphs (degree-2 chains contracted into
//! single edges), found by branch and bound over node mappings. D_O extends the best mapping of
//! the reduced graphs to the chains: a chain with k interior nodes matched to one with k′ costs
//! 2·|k − k′| (a node and an edge per extra interior node), an unmatched chain 2·k on top of its
//! reduced edge. That is the edit distance over the mappings that respect the topology, an upper
//! bound of the unrestricted one (which is NP-hard to compute).

use super::Skeleton;
use std::collections::BTreeMap;

/// A multigraph with the degree-2 chains of a skeleton contracted: each edge remembers how many
/// interior nodes its chain had.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Reduced {
    /// Number of nodes (the skeleton's nodes of degree ≠ 2, or one node for a bare cycle).
    pub nodes: usize,
    /// Edges (a, b, interior nodes), a ≤ b.
    pub edges: Vec<(usize, usize, usize)>,
}

/// Contracts the degree-2 chains of `s`.
pub fn reduce(s: &Skeleton) -> Reduced {
    let n = s.joints.len();
    let mut adj = vec![Vec::new(); n];
    for (i, &[a, b]) in s.bones.iter().enumerate() {
        adj[a].push((b, i));
        adj[b].push((a, i));
    }
    let keep: Vec<bool> = adj.iter().map(|l| l.len() != 2).collect();
    let mut index = vec![usize::MAX; n];
    let mut nodes = 0;
    for v in 0..n {
        if keep[v] {
            index[v] = nodes;
            nodes += 1;
        }
    }
    let mut used = vec![false; s.bones.len()];
    let mut edges = Vec::new();
    for v in (0..n).filter(|&v| keep[v]) {
        for &(next, bone) in &adj[v] {
            if used[bone] {
                continue;
            }
            let (end, interior) = walk(&adj, &keep, &mut used, v, next, bone);
            let (a, b) = (index[v].min(index[end]), index[v].max(index[end]));
            edges.push((a, b, interior));
        }
    }
    // Cycles made only of degree-2 nodes: one node with a loop each.
    for v in 0..n {
        if let Some(&(next, bone)) = adj[v].iter().find(|&&(_, b)| !used[b]) {
            let (_, interior) = walk(&adj, &keep, &mut used, v, next, bone);
            edges.push((nodes, nodes, interior));
            nodes += 1;
        }
    }
    edges.sort_unstable();
    Reduced { nodes, edges }
}

/// Follows a chain from `start` through degree-2 nodes; returns its end and interior count.
fn walk(
    adj: &[Vec<(usize, usize)>],
    keep: &[bool],
    used: &mut [bool],
    start: usize,
    mut at: usize,
    bone: usize,
) -> (usize, usize) {
    let mut interior = 0;
    used[bone] = true;
    while !keep[at] && at != start {
        interior += 1;
        match adj[at].iter().find(|&&(_, b)| !used[b]) {
            Some(&(next, b)) => {
                used[b] = true;
                at = next;
            }
            None => break,
        }
    }
    (at, interior)
}

/// Both distances between two skeletons.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Distances {
    /// D_O: every node and edge operation.
    pub d_o: usize,
    /// D_O²: without operations on degree-2 nodes.
    pub d_o2: usize,
}

/// Graphs larger than this (reduced nodes) are compared by a greedy mapping, not exactly.
pub const EXACT_LIMIT: usize = 14;

/// D_O and D_O² between `a` and `b`.
pub fn distances(a: &Skeleton, b: &Skeleton) -> Distances {
    let (ra, rb) = (reduce(a), reduce(b));
    let (d_o2, map) = best_mapping(&ra, &rb);
    Distances {
        d_o: d_o2 + chain_cost(&ra, &rb, &map),
        d_o2,
    }
}

/// Edge multiplicities between node pairs.
fn multiplicity(r: &Reduced) -> BTreeMap<(usize, usize), usize> {
    let mut m = BTreeMap::new();
    for &(a, b, _) in &r.edges {
        *m.entry((a, b)).or_insert(0) += 1;
    }
    m
}

/// The cost of the edit that maps node i of `a` to `map[i]` of `b` (or deletes it): unmatched
/// nodes on either side plus the edge multiplicities that differ.
fn mapping_cost(a: &Reduced, b: &Reduced, map: &[Option<usize>]) -> usize {
    let (ma, mb) = (multiplicity(a), multiplicity(b));
    let matched = map.iter().flatten().count();
    let mut cost = (a.nodes - matched) + (b.nodes - matched);
    let mut image: BTreeMap<(usize, usize), usize> = BTreeMap::new();
    for (&(x, y), &k) in &ma {
        match (map[x], map[y]) {
            (Some(u), Some(v)) => *image.entry((u.min(v), u.max(v))).or_insert(0) += k,
            _ => cost += k,
        }
    }
    for key in image
        .keys()
        .chain(mb.keys())
        .collect::<std::collections::BTreeSet<_>>()
    {
        let (ka, kb) = (
            image.get(key).copied().unwrap_or(0),
            mb.get(key).copied().unwrap_or(0),
        );
        cost += ka.abs_diff(kb);
    }
    cost
}

/// How many partial mappings the exact search may examine before it settles for the best found (an
/// upper bound, as the greedy mapping is): a pair of skeletons whose bound stays weak (the hand's
/// and a posed copy's, once) took the search seven minutes, and stops within this after about a
/// minute with the same distances.
pub const SEARCH_BUDGET: usize = 40_000_000;

/// The node mapping of least edit cost: exact by branch and bound up to [`EXACT_LIMIT`] nodes
/// (within [`SEARCH_BUDGET`] steps), else greedy by degree.
fn best_mapping(a: &Reduced, b: &Reduced) -> (usize, Vec<Option<usize>>) {
    let greedy = greedy_mapping(a, b);
    let mut best = (mapping_cost(a, b, &greedy), greedy);
    if a.nodes.max(b.nodes) <= EXACT_LIMIT {
        let mut map = vec![None; a.nodes];
        let mut taken = vec![false; b.nodes];
        let mut budget = SEARCH_BUDGET;
        search(a, b, 0, &mut map, &mut taken, &mut best, &mut budget);
    }
    best
}

fn search(
    a: &Reduced,
    b: &Reduced,
    i: usize,
    map: &mut Vec<Option<usize>>,
    taken: &mut Vec<bool>,
    best: &mut (usize, Vec<Option<usize>>),
    budget: &mut usize,
) {
    if *budget == 0 {
        return;
    }
    *budget -= 1;
    if lower_bound(a, b, i, map) >= best.0 {
        return;
    }
    if i == a.nodes {
        let c = mapping_cost(a, b, map);
        if c < best.0 {
            *best = (c, map.clone());
        }
        return;
    }
    for j in 0..b.nodes {
        if !taken[j] {
            taken[j] = true;
            map[i] = Some(j);
            search(a, b, i + 1, map, taken, best, budget);
            taken[j] = false;
        }
    }
    map[i] = None;
    search(a, b, i + 1, map, taken, best, budget);
}

/// A lower bound on the cost of any completion of the first `i` assignments: the node operations
/// already forced (the deleted nodes, and the nodes of `b` that can no longer all be matched) and
/// the edge operations already final (among assigned nodes and their images).
fn lower_bound(a: &Reduced, b: &Reduced, i: usize, map: &[Option<usize>]) -> usize {
    let deleted = map[..i].iter().filter(|m| m.is_none()).count();
    let nodes = deleted + (b.nodes + deleted).saturating_sub(a.nodes);
    let image: Vec<usize> = map[..i].iter().flatten().copied().collect();
    let mut edges = 0;
    let mut counts: BTreeMap<(usize, usize), (usize, usize)> = BTreeMap::new();
    for &(x, y, _) in &a.edges {
        if x >= i || y >= i {
            continue;
        }
        match (map[x], map[y]) {
            (Some(u), Some(v)) => counts.entry((u.min(v), u.max(v))).or_default().0 += 1,
            _ => edges += 1,
        }
    }
    for &(u, v, _) in &b.edges {
        if image.contains(&u) && image.contains(&v) {
            counts.entry((u, v)).or_default().1 += 1;
        }
    }
    edges += counts.values().map(|&(x, y)| x.abs_diff(y)).sum::<usize>();
    nodes + edges
}

/// Nodes paired by decreasing degree (ties by index).
fn greedy_mapping(a: &Reduced, b: &Reduced) -> Vec<Option<usize>> {
    let degree = |r: &Reduced| {
        let mut d = vec![0usize; r.nodes];
        for &(x, y, _) in &r.edges {
            d[x] += 1;
            d[y] += 1;
        }
        d
    };
    let (da, db) = (degree(a), degree(b));
    let mut oa: Vec<usize> = (0..a.nodes).collect();
    let mut ob: Vec<usize> = (0..b.nodes).collect();
    oa.sort_by_key(|&v| (std::cmp::Reverse(da[v]), v));
    ob.sort_by_key(|&v| (std::cmp::Reverse(db[v]), v));
    let mut map = vec![None; a.nodes];
    for (k, &v) in oa.iter().enumerate() {
        map[v] = ob.get(k).copied();
    }
    map
}

/// The degree-2 part of D_O: interior-node differences along matched chains, and the interior
/// nodes (with one edge each) of unmatched chains.
fn chain_cost(a: &Reduced, b: &Reduced, map: &[Option<usize>]) -> usize {
    let mut pool: Vec<(usize, usize, usize, bool)> =
        b.edges.iter().map(|&(x, y, k)| (x, y, k, false)).collect();
    let mut cost = 0;
    for &(x, y, k) in &a.edges {
        let image = match (map[x], map[y]) {
            (Some(u), Some(v)) => Some((u.min(v), u.max(v))),
            _ => None,
        };
        let partner = image.and_then(|(u, v)| {
            pool.iter_mut()
                .filter(|e| !e.3 && e.0 == u && e.1 == v)
                .min_by_key(|e| e.2.abs_diff(k))
        });
        match partner {
            Some(e) => {
                e.3 = true;
                cost += 2 * e.2.abs_diff(k);
            }
            None => cost += 2 * k,
        }
    }
    cost + pool.iter().filter(|e| !e.3).map(|e| 2 * e.2).sum::<usize>()
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::DVec3;

    fn graph(n: usize, bones: &[[usize; 2]]) -> Skeleton {
        Skeleton {
            joints: vec![DVec3::ZERO; n],
            kinds: vec![super::super::NodeKind::Part(0); n],
            bones: bones.to_vec(),
            bone_parts: vec![0; bones.len()],
            ..Default::default()
        }
    }

    #[test]
    fn subdividing_a_bone_costs_d_o_but_not_d_o2() {
        let star = graph(4, &[[0, 1], [0, 2], [0, 3]]);
        let longer = graph(5, &[[0, 1], [0, 2], [0, 4], [4, 3]]);
        let d = distances(&star, &longer);
        assert_eq!(d.d_o2, 0);
        assert_eq!(d.d_o, 2);
        assert_eq!(distances(&star, &star), Distances { d_o: 0, d_o2: 0 });
    }

    #[test]
    fn an_extra_limb_costs_a_node_and_an_edge() {
        let star = graph(4, &[[0, 1], [0, 2], [0, 3]]);
        let five = graph(5, &[[0, 1], [0, 2], [0, 3], [0, 4]]);
        assert_eq!(distances(&star, &five).d_o2, 2);
    }

    #[test]
    fn a_ring_reduces_to_a_loop() {
        let ring = graph(4, &[[0, 1], [1, 2], [2, 3], [3, 0]]);
        let r = reduce(&ring);
        assert_eq!((r.nodes, r.edges.len()), (1, 1));
        assert_eq!(r.edges[0].2, 3);
    }
}
