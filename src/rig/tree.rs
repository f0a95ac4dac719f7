//! From a skeleton graph to a joint tree: short bones merged, cycles broken at the weakest link,
//! separate pieces attached, a root chosen, branches of one bone given a tip, every branch given a
//! joint of its own, joints oriented and named.

use crate::mesh::geometry::first_crossing;
use crate::mesh::topology::UnionFind;
use crate::mesh::Aabb;
use crate::skeleton::{NodeKind, Skeleton};
use glam::{DQuat, DVec3};
use std::collections::{BTreeMap, VecDeque};

/// A joint tree before weights: positions, parents, and for each joint the parts whose bones start
/// at it.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct JointTree {
    /// World positions; joint 0 is the root, parents come first.
    pub positions: Vec<DVec3>,
    /// Parent of each joint (`None` for the root).
    pub parents: Vec<Option<usize>>,
    /// For each joint, the skeleton node it came from (a merged joint: its representative; a tip:
    /// its leaf's; a branch's own joint: its branch joint's).
    pub nodes: Vec<usize>,
    /// For each joint, the parts whose bones it starts (the bone runs to a child).
    pub bone_parts: Vec<Vec<usize>>,
    /// For each joint, the part of the bone from its parent to it (`usize::MAX` for the root, for
    /// bones that link separate pieces and for the short bones to a branch's own joint: no part's
    /// weights follow those).
    pub edge_part: Vec<usize>,
    /// For each skeleton node, its joint.
    pub joint_of_node: Vec<usize>,
    /// The skeleton's openings where a cycle was broken (the tree does not cross them), ascending.
    pub broken: Vec<usize>,
}

/// A bone of the skeleton graph after merging: its two ends, its part and its strength (the area
/// of the opening it crosses; bones inside a part are unbreakable).
#[derive(Clone, Copy, Debug)]
struct Edge {
    a: usize,
    b: usize,
    part: usize,
    strength: f64,
    /// The opening whose area is the strength.
    opening: Option<usize>,
}

/// Builds the joint tree of `s`. Nodes joined by bones shorter than `min_bone` are merged into
/// groups about `min_bone` wide at most (opening centroids keep their place: joints belong where
/// parts meet); cycles are broken by keeping a maximum spanning tree by strength; separate pieces
/// are linked at their closest joints; the root is placed as `root` asks ([`choose_root`]).
pub fn joint_tree(s: &Skeleton, min_bone: f64, root: RootAt) -> JointTree {
    let (rep, positions) = merge_short(s, min_bone);
    let edges = merged_edges(s, &rep);
    let nodes: Vec<usize> = {
        let mut v: Vec<usize> = rep.clone();
        v.sort_unstable();
        v.dedup();
        v
    };
    let kept = spanning_tree(&nodes, &edges);
    let mut in_tree = vec![false; edges.len()];
    kept.iter().for_each(|&i| in_tree[i] = true);
    let mut broken: Vec<usize> = (0..edges.len())
        .filter(|&i| !in_tree[i])
        .filter_map(|i| edges[i].opening)
        .collect();
    broken.sort_unstable();
    broken.dedup();
    let mut tree_edges: Vec<Edge> = kept.into_iter().map(|i| edges[i]).collect();
    link_pieces(&nodes, &positions, &mut tree_edges);
    let adjacency = adjacency(&tree_edges);
    let root = choose_root(&nodes, &positions, root, min_bone);
    JointTree {
        broken,
        ..orient(root, &positions, &adjacency, &rep, s.joints.len())
    }
}

/// Gives a tip to every leaf whose bone leaves a branch joint. Skin weights follow the joint that
/// starts a bone, so such a branch of one bone (0 A.D.'s head, left on its chest by SSS: the §4.1
/// chain runs from the arms' junction up into the neck) has no joint of its own: its region turns
/// with the branch joint, and so with the limbs beside it, and its leaf carries nothing. The tip
/// is where the line from the branch joint through the leaf leaves the leaf's part (`surface`
/// gives a part's closed mesh: positions and outward triangles); the leaf then starts a bone and
/// carries the region beyond it. No tip is made nearer than `min_bone` to the leaf.
pub fn with_branch_tips<'a>(
    mut t: JointTree,
    min_bone: f64,
    surface: impl Fn(usize) -> (&'a [DVec3], &'a [[u32; 3]]),
) -> JointTree {
    let children: Vec<usize> = children_of(&t.parents).iter().map(Vec::len).collect();
    for leaf in (0..children.len()).filter(|&j| children[j] == 0) {
        let (Some(parent), part) = (t.parents[leaf], t.edge_part[leaf]) else {
            continue;
        };
        if children[parent] < 2 || part == usize::MAX {
            continue;
        }
        let Some(tip) = exit_point(t.positions[parent], t.positions[leaf], surface(part)) else {
            continue;
        };
        if tip.distance(t.positions[leaf]) < min_bone {
            continue;
        }
        t.positions.push(tip);
        t.parents.push(Some(leaf));
        t.nodes.push(t.nodes[leaf]);
        t.bone_parts.push(Vec::new());
        t.bone_parts[leaf].push(part);
        t.edge_part.push(part);
    }
    t
}

/// Gives every branch leaving a branch joint (two children or more) a joint of its own, `min_bone`
/// along its first bone (at most half way), which starts that bone: an arm then turns about its
/// own joint beside the chest (a clavicle), a leg about its own hip, and the spine above the
/// pelvis about its own, each without the branches beside it. Without them the branch joint
/// started all those bones, so the region round it (both shoulders and the neck) carried one
/// joint and turned together. The branch joint keeps its place and starts only the short bones
/// to the new joints, which carry no weight.
pub fn with_branch_roots(mut t: JointTree, min_bone: f64) -> JointTree {
    for (j, children) in children_of(&t.parents).iter().enumerate() {
        if children.len() < 2 {
            continue;
        }
        for &c in children {
            let k = t.positions.len();
            let (pj, pc) = (t.positions[j], t.positions[c]);
            let along = min_bone.min(0.5 * pj.distance(pc));
            t.positions.push(pj + (pc - pj).normalize_or_zero() * along);
            t.parents.push(Some(j));
            t.nodes.push(t.nodes[j]);
            let part = t.edge_part[c];
            t.bone_parts.push(if part == usize::MAX {
                Vec::new()
            } else {
                vec![part]
            });
            t.edge_part.push(usize::MAX);
            t.parents[c] = Some(k);
        }
        t.bone_parts[j].clear();
    }
    renumber(t)
}

/// The same tree numbered breadth-first from joint 0, its root, so parents come first.
fn renumber(t: JointTree) -> JointTree {
    if t.positions.is_empty() {
        return t;
    }
    let children = children_of(&t.parents);
    let mut order = vec![0];
    let mut i = 0;
    while i < order.len() {
        order.extend(children[order[i]].iter().copied());
        i += 1;
    }
    let mut new_of = vec![0; t.positions.len()];
    for (k, &v) in order.iter().enumerate() {
        new_of[v] = k;
    }
    JointTree {
        positions: order.iter().map(|&v| t.positions[v]).collect(),
        parents: order
            .iter()
            .map(|&v| t.parents[v].map(|p| new_of[p]))
            .collect(),
        nodes: order.iter().map(|&v| t.nodes[v]).collect(),
        bone_parts: order.iter().map(|&v| t.bone_parts[v].clone()).collect(),
        edge_part: order.iter().map(|&v| t.edge_part[v]).collect(),
        joint_of_node: t.joint_of_node.iter().map(|&j| new_of[j]).collect(),
        broken: t.broken,
    }
}

/// The children of each joint, in joint order.
fn children_of(parents: &[Option<usize>]) -> Vec<Vec<usize>> {
    let mut children = vec![Vec::new(); parents.len()];
    for (c, p) in parents.iter().enumerate() {
        if let Some(p) = *p {
            children[p].push(c);
        }
    }
    children
}

/// Where the ray from `from` through `at` (inside the closed surface) first leaves it past `at`.
fn exit_point(
    from: DVec3,
    at: DVec3,
    (positions, triangles): (&[DVec3], &[[u32; 3]]),
) -> Option<DVec3> {
    let dir = (at - from).try_normalize()?;
    let reach = Aabb::around(positions.iter().copied())?.diagonal();
    let end = at + dir * reach;
    first_crossing(at, end, positions, triangles).map(|u| at.lerp(end, u))
}

/// Merges nodes joined by bones shorter than `min_bone`, shortest bones first, while the two
/// groups a bone joins have centres (mean node positions) closer than `min_bone`: a cluster of
/// nodes becomes one joint, a long chain of short bones joints about `min_bone` apart (merged
/// whole, a thigh cut into short axis links became one joint spanning it). Returns each node's
/// representative and the representatives' positions (indexed by node).
fn merge_short(s: &Skeleton, min_bone: f64) -> (Vec<usize>, Vec<DVec3>) {
    let n = s.joints.len();
    let mut uf = UnionFind::new(n);
    let mut order: Vec<usize> = (0..s.bones.len()).collect();
    order.sort_by(|&a, &b| length(s, a).total_cmp(&length(s, b)));
    // Each group's sum of positions and size, at its union-find root.
    let mut sum: Vec<(DVec3, f64)> = s.joints.iter().map(|&p| (p, 1.0)).collect();
    for b in order {
        let [x, y] = s.bones[b];
        if length(s, b) >= min_bone {
            break;
        }
        let (rx, ry) = (uf.find(x as u32), uf.find(y as u32));
        if rx == ry {
            continue;
        }
        let (a, c) = (sum[rx as usize], sum[ry as usize]);
        if (a.0 / a.1).distance(c.0 / c.1) < min_bone {
            uf.union(rx, ry);
            let r = uf.find(rx) as usize;
            sum[r] = (a.0 + c.0, a.1 + c.1);
        }
    }
    let mut groups: BTreeMap<u32, Vec<usize>> = BTreeMap::new();
    for v in 0..n {
        groups.entry(uf.find(v as u32)).or_default().push(v);
    }
    let mut rep = vec![0; n];
    let mut positions = s.joints.clone();
    for members in groups.values() {
        let openings: Vec<usize> = members
            .iter()
            .copied()
            .filter(|&m| matches!(s.kinds[m], NodeKind::Opening(_)))
            .collect();
        let chosen = if openings.is_empty() {
            members
        } else {
            &openings
        };
        let p = chosen.iter().map(|&m| s.joints[m]).sum::<DVec3>() / chosen.len() as f64;
        let r = members[0];
        positions[r] = p;
        members.iter().for_each(|&m| rep[m] = r);
    }
    (rep, positions)
}

fn length(s: &Skeleton, b: usize) -> f64 {
    let [x, y] = s.bones[b];
    s.joints[x].distance(s.joints[y])
}

/// The bones between distinct representatives, with their strengths.
fn merged_edges(s: &Skeleton, rep: &[usize]) -> Vec<Edge> {
    let opening = |node: usize| match s.kinds[node] {
        NodeKind::Opening(o) => s.openings.get(o).map(|x| (x.area, o)),
        NodeKind::Part(_) => None,
    };
    let mut out: Vec<Edge> = Vec::new();
    for (i, &[x, y]) in s.bones.iter().enumerate() {
        let (a, b) = (rep[x], rep[y]);
        if a == b
            || out
                .iter()
                .any(|e| (e.a == a && e.b == b) || (e.a == b && e.b == a))
        {
            continue;
        }
        let weakest = match (opening(x), opening(y)) {
            (Some(p), Some(q)) => Some(if q.0 < p.0 { q } else { p }),
            (p, q) => p.or(q),
        };
        out.push(Edge {
            a,
            b,
            part: s.bone_parts[i],
            strength: weakest.map_or(f64::INFINITY, |w| w.0),
            opening: weakest.map(|w| w.1),
        });
    }
    out
}

/// The joint tree's bones (indices into `edges`): Kruskal's maximum spanning forest by strength
/// (ties by bone order, so the result is deterministic), in which a cycle loses its weakest bone,
/// unless another spanning forest has fewer branch joints ([`fewest_branches`]).
fn spanning_tree(nodes: &[usize], edges: &[Edge]) -> Vec<usize> {
    let kept = kruskal(nodes, edges);
    fewest_branches(nodes, edges, &kept).unwrap_or(kept)
}

/// Kruskal's maximum spanning forest of `edges` by strength: the indices of the edges kept.
fn kruskal(nodes: &[usize], edges: &[Edge]) -> Vec<usize> {
    let max = nodes.iter().copied().max().map_or(0, |m| m + 1);
    let mut uf = UnionFind::new(max);
    let mut order: Vec<usize> = (0..edges.len()).collect();
    order.sort_by(|&a, &b| {
        edges[b]
            .strength
            .total_cmp(&edges[a].strength)
            .then(a.cmp(&b))
    });
    let mut kept = Vec::new();
    for i in order {
        let e = edges[i];
        if uf.find(e.a as u32) != uf.find(e.b as u32) {
            uf.union(e.a as u32, e.b as u32);
            kept.push(i);
        }
    }
    kept
}

/// How much stronger than the weakest bone of its detour a bone [`fewest_branches`] drops may be
/// (in opening area; 4 is twice the radius). A hand fused to a hip makes a contact opening a few
/// times its wrist's (the bison's beard fused to its chest: 2.6 times); where more was dropped,
/// the tree hung a chest from a hip through an arm (BCN at some lattice placements: 5 to 65
/// times), breaking the spine to save a branch joint.
const MAX_DETOUR: f64 = 4.0;

/// The most ways of dropping bones from cycles that [`fewest_branches`] tries.
const MAX_DROPS: usize = 20_000;

/// Among the spanning forests that drop as many breakable bones (openings) on cycles as `tree`
/// does and have fewer branch joints (three bones or more) than it, the one that drops the least
/// strength (then the first in bone order), provided no bone it drops is more than [`MAX_DETOUR`]
/// times as strong as the weakest bone of the path that replaces it. A cycle of the skeleton is a
/// handle of the solid, and where the proxy made one by fusing a hand to a hip, the contact's
/// opening can be larger than the wrist's: the strongest tree then hangs the hand from the hip, a
/// branch joint more than the arm ending in its hand. `None` when no forest has fewer branch
/// joints, or when there are more than [`MAX_DROPS`] ways to try.
fn fewest_branches(nodes: &[usize], edges: &[Edge], tree: &[usize]) -> Option<Vec<usize>> {
    let drop = edges.len() - tree.len();
    if drop == 0 {
        return None;
    }
    let candidates: Vec<usize> = cycle_bones(edges, tree)
        .into_iter()
        .filter(|&i| edges[i].strength.is_finite())
        .collect();
    if candidates.len() < drop || choose(candidates.len(), drop) > MAX_DROPS {
        return None;
    }
    let max = nodes.iter().copied().max().map_or(0, |m| m + 1);
    let branches = |kept: &[bool]| -> Option<usize> {
        let mut uf = UnionFind::new(max);
        let mut degree = vec![0usize; max];
        for (e, _) in edges.iter().zip(kept).filter(|(_, &k)| k) {
            if uf.find(e.a as u32) == uf.find(e.b as u32) {
                return None;
            }
            uf.union(e.a as u32, e.b as u32);
            degree[e.a] += 1;
            degree[e.b] += 1;
        }
        Some(degree.iter().filter(|&&d| d >= 3).count())
    };
    let mut kept = vec![false; edges.len()];
    tree.iter().for_each(|&i| kept[i] = true);
    let start = branches(&kept)?;
    let mut best: Option<(f64, Vec<usize>)> = None;
    let mut combo: Vec<usize> = (0..drop).collect();
    loop {
        let mut kept = vec![true; edges.len()];
        combo.iter().for_each(|&c| kept[candidates[c]] = false);
        if branches(&kept).is_some_and(|b| b < start) {
            let lost: f64 = combo.iter().map(|&c| edges[candidates[c]].strength).sum();
            let dropped: Vec<usize> = combo.iter().map(|&c| candidates[c]).collect();
            if best.as_ref().is_none_or(|(l, _)| lost < *l)
                && detours_within_reach(edges, &kept, &dropped)
            {
                best = Some((lost, combo.clone()));
            }
        }
        if !next_combination(&mut combo, candidates.len()) {
            break;
        }
    }
    let dropped: Vec<usize> = best?.1.iter().map(|&c| candidates[c]).collect();
    Some((0..edges.len()).filter(|i| !dropped.contains(i)).collect())
}

/// The edges on some cycle of the graph of `edges`: those `tree` (a spanning forest of it) left
/// out, and the tree's edges on the path between the ends of each.
fn cycle_bones(edges: &[Edge], tree: &[usize]) -> Vec<usize> {
    let around = around(edges, tree.iter().copied());
    let mut in_tree = vec![false; edges.len()];
    tree.iter().for_each(|&i| in_tree[i] = true);
    let mut on = vec![false; edges.len()];
    for (i, e) in edges.iter().enumerate().filter(|&(i, _)| !in_tree[i]) {
        on[i] = true;
        tree_path(&around, e.a, e.b).for_each(|k| on[k] = true);
    }
    (0..edges.len()).filter(|&i| on[i]).collect()
}

/// The edges of a forest by node: each node's neighbours, with the edge to each.
fn around(edges: &[Edge], forest: impl Iterator<Item = usize>) -> Around {
    let mut around = Around::new();
    for i in forest {
        around.entry(edges[i].a).or_default().push((edges[i].b, i));
        around.entry(edges[i].b).or_default().push((edges[i].a, i));
    }
    around
}

/// A forest's edges by node ([`around`]).
type Around = BTreeMap<usize, Vec<(usize, usize)>>;

/// The edges on the forest's path from `from` to `to` (none when they are not joined), by a search
/// that remembers the edge into each node.
fn tree_path(around: &Around, from: usize, to: usize) -> impl Iterator<Item = usize> + '_ {
    let mut came: BTreeMap<usize, (usize, usize)> = BTreeMap::new();
    let mut stack = vec![from];
    came.insert(from, (usize::MAX, usize::MAX));
    while let Some(v) = stack.pop() {
        for &(u, k) in around.get(&v).into_iter().flatten() {
            if let std::collections::btree_map::Entry::Vacant(slot) = came.entry(u) {
                slot.insert((v, k));
                stack.push(u);
            }
        }
    }
    let mut v = came.contains_key(&to).then_some(to);
    std::iter::from_fn(move || {
        let (from, k) = *came.get(&v?)?;
        v = (from != usize::MAX).then_some(from);
        v.map(|_| k)
    })
}

/// Whether every bone `dropped` from the forest `kept` is at most [`MAX_DETOUR`] times as strong
/// as the weakest bone of the path that joins its ends in `kept` (the detour the tree takes
/// instead of it).
fn detours_within_reach(edges: &[Edge], kept: &[bool], dropped: &[usize]) -> bool {
    let around = around(edges, (0..edges.len()).filter(|&i| kept[i]));
    dropped.iter().all(|&d| {
        let weakest = tree_path(&around, edges[d].a, edges[d].b)
            .map(|k| edges[k].strength)
            .fold(f64::INFINITY, f64::min);
        edges[d].strength <= MAX_DETOUR * weakest
    })
}

/// The number of ways to choose `k` of `n`, saturating.
fn choose(n: usize, k: usize) -> usize {
    (0..k.min(n)).fold(1usize, |c, i| c.saturating_mul(n - i) / (i + 1))
}

/// Steps `c` (increasing indices below `n`) to the next combination in lexicographic order;
/// false after the last.
fn next_combination(c: &mut [usize], n: usize) -> bool {
    let k = c.len();
    let Some(i) = (0..k).rev().find(|&i| c[i] < n - k + i) else {
        return false;
    };
    c[i] += 1;
    for j in i + 1..k {
        c[j] = c[j - 1] + 1;
    }
    true
}

/// Joins separate pieces (free-floating shells) to the rest by a bone between their closest
/// joints, largest piece first, so the rig is one tree. Such a bone belongs to no part.
fn link_pieces(nodes: &[usize], positions: &[DVec3], edges: &mut Vec<Edge>) {
    let max = nodes.iter().copied().max().map_or(0, |m| m + 1);
    loop {
        let mut uf = UnionFind::new(max);
        edges.iter().for_each(|e| uf.union(e.a as u32, e.b as u32));
        let mut pieces: BTreeMap<u32, Vec<usize>> = BTreeMap::new();
        nodes
            .iter()
            .for_each(|&n| pieces.entry(uf.find(n as u32)).or_default().push(n));
        if pieces.len() <= 1 {
            return;
        }
        let mut list: Vec<Vec<usize>> = pieces.into_values().collect();
        list.sort_by_key(|p| std::cmp::Reverse(p.len()));
        let (main, rest) = list.split_first().expect("two pieces at least");
        let best = rest
            .iter()
            .flat_map(|piece| {
                piece
                    .iter()
                    .flat_map(|&b| main.iter().map(move |&a| (a, b)))
            })
            .min_by(|&(a, b), &(c, d)| {
                positions[a]
                    .distance(positions[b])
                    .total_cmp(&positions[c].distance(positions[d]))
            });
        if let Some((a, b)) = best {
            edges.push(Edge {
                a,
                b,
                part: usize::MAX,
                strength: 0.0,
                opening: None,
            });
        }
    }
}

fn adjacency(edges: &[Edge]) -> BTreeMap<usize, Vec<(usize, usize)>> {
    let mut adj: BTreeMap<usize, Vec<(usize, usize)>> = BTreeMap::new();
    for e in edges {
        adj.entry(e.a).or_default().push((e.b, e.part));
        adj.entry(e.b).or_default().push((e.a, e.part));
    }
    adj
}

/// Where a rig's root goes.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum RootAt {
    /// At the hips of a body with this centre of mass.
    Hips(DVec3),
    /// At the stump of an asset cut off a larger body (a hand cut off at its wrist), the cut's
    /// centroid given ([`crate::mesh::stump`]).
    Stump(DVec3),
}

impl RootAt {
    /// What [`super::build::RigReport`] says of it: `centre of mass` or `stump`.
    pub fn label(self) -> &'static str {
        match self {
            RootAt::Hips(_) => "centre of mass",
            RootAt::Stump(_) => "stump",
        }
    }
}

/// The root. An animator's rig hangs the limbs from the hips, near the body's centre of mass, so
/// that turning a spine joint turns the body above it and not the legs; the graph's own centre
/// (the node least far from every other) lies in the torso's middle, and rooted there a
/// character's spine ran downward to its legs. For [`RootAt::Hips`], of the nodes about as near
/// the centre of mass as the nearest (within one shortest bone `min_bone` more), the lowest
/// (glTF's up is +Y): the centre of mass of a standing body lies a little above its hips, and
/// which spine node is nearest it changed with sub-voxel shifts of the proxy's lattice, rooting 0
/// A.D.'s rig at its hip or one joint up (the README's placements table). For [`RootAt::Stump`],
/// the node nearest the cut. Ties go to the first node.
fn choose_root(nodes: &[usize], positions: &[DVec3], at: RootAt, min_bone: f64) -> usize {
    let centre = match at {
        RootAt::Hips(c) | RootAt::Stump(c) => c,
    };
    let off = |n: usize| positions[n].distance(centre);
    let Some(nearest) = first_least(nodes.iter().copied(), off) else {
        return 0;
    };
    if let RootAt::Stump(_) = at {
        return nearest;
    }
    let reach = off(nearest) + min_bone;
    let near = nodes.iter().copied().filter(|&n| off(n) <= reach);
    first_least(near, |n| positions[n].y).unwrap_or(nearest)
}

/// The node of least `key`, ties to the first.
fn first_least(nodes: impl Iterator<Item = usize>, key: impl Fn(usize) -> f64) -> Option<usize> {
    nodes.min_by(|&a, &b| key(a).total_cmp(&key(b)).then(a.cmp(&b)))
}

/// Numbers the joints breadth-first from the root (parents before children, children in node
/// order) and records which parts' bones each joint starts.
fn orient(
    root: usize,
    positions: &[DVec3],
    adj: &BTreeMap<usize, Vec<(usize, usize)>>,
    rep: &[usize],
    n: usize,
) -> JointTree {
    let mut t = JointTree::default();
    let mut index: BTreeMap<usize, usize> = BTreeMap::new();
    let mut queue = VecDeque::from([(root, None, usize::MAX)]);
    while let Some((v, parent, edge_part)) = queue.pop_front() {
        if index.contains_key(&v) {
            continue;
        }
        let j = t.positions.len();
        index.insert(v, j);
        t.positions.push(positions[v]);
        t.parents.push(parent);
        t.nodes.push(v);
        t.bone_parts.push(Vec::new());
        t.edge_part.push(edge_part);
        let mut next: Vec<(usize, usize)> = adj.get(&v).cloned().unwrap_or_default();
        next.sort_unstable();
        for (u, part) in next {
            if !index.contains_key(&u) {
                if part != usize::MAX && !t.bone_parts[j].contains(&part) {
                    t.bone_parts[j].push(part);
                }
                queue.push_back((u, Some(j), part));
            }
        }
    }
    t.joint_of_node = (0..n)
        .map(|v| index.get(&rep[v]).copied().unwrap_or(0))
        .collect();
    t
}

/// World rotations with each joint's local +Y toward its child (the child with the most
/// descendants when there are several); a leaf keeps its parent's rotation. Each rotation is the
/// parent's turned by the shortest arc, so rolls do not twist along a chain.
pub fn rest_rotations(t: &JointTree) -> Vec<DQuat> {
    let n = t.positions.len();
    let children = children_of(&t.parents);
    let mut size = vec![1usize; n];
    for j in (0..n).rev() {
        if let Some(p) = t.parents[j] {
            size[p] += size[j];
        }
    }
    let mut rot = vec![DQuat::IDENTITY; n];
    for j in 0..n {
        let parent_rot = t.parents[j].map_or(DQuat::IDENTITY, |p| rot[p]);
        let main = children[j]
            .iter()
            .copied()
            .max_by_key(|&c| (size[c], std::cmp::Reverse(c)));
        rot[j] = match main {
            Some(c) => {
                let dir = (t.positions[c] - t.positions[j]).normalize_or_zero();
                if dir == DVec3::ZERO {
                    parent_rot
                } else {
                    let from = parent_rot * DVec3::Y;
                    (DQuat::from_rotation_arc(from, dir) * parent_rot).normalize()
                }
            }
            None => parent_rot,
        };
    }
    rot
}

/// Names that say where each joint is: `root`, then for every chain leaving a branching joint the
/// direction it leaves in (`up`, `down`, `left`, `right`, `front`, `back`; the character's left is
/// +X, as glTF characters face +Z), nested with `.`, and the joint's place along the chain:
/// `up_1`, `up_2`, `up.left_1`… Repeated labels get `a`, `b`… so every name is unique.
pub fn joint_names(t: &JointTree) -> Vec<String> {
    let n = t.positions.len();
    let child_count: Vec<usize> = children_of(&t.parents).iter().map(Vec::len).collect();
    let mut chain = vec![String::new(); n];
    let mut step = vec![0usize; n];
    let mut names = vec![String::new(); n];
    let mut used = std::collections::HashSet::new();
    for j in 0..n {
        let Some(p) = t.parents[j] else {
            names[j] = "root".into();
            used.insert(names[j].clone());
            continue;
        };
        if child_count[p] == 1 && t.parents[p].is_some() {
            chain[j] = chain[p].clone();
            step[j] = step[p] + 1;
        } else {
            let word = direction_word(t.positions[j] - t.positions[p]);
            let base = if chain[p].is_empty() {
                word.to_string()
            } else {
                format!("{}.{word}", chain[p])
            };
            chain[j] = unique_label(&base, &mut used);
            step[j] = 1;
        }
        names[j] = format!("{}_{}", chain[j], step[j]);
    }
    names
}

fn unique_label(base: &str, used: &mut std::collections::HashSet<String>) -> String {
    let label = std::iter::once(base.to_string())
        .chain((b'a'..=b'z').map(|c| format!("{base}{}", c as char)))
        .chain((1..).map(|k| format!("{base}{k}")))
        .find(|l| !used.contains(l))
        .unwrap_or_else(|| base.to_string());
    used.insert(label.clone());
    label
}

fn direction_word(d: DVec3) -> &'static str {
    let a = d.abs();
    if a.y >= a.x && a.y >= a.z {
        if d.y >= 0.0 {
            "up"
        } else {
            "down"
        }
    } else if a.x >= a.z {
        if d.x >= 0.0 {
            "left"
        } else {
            "right"
        }
    } else if d.z >= 0.0 {
        "front"
    } else {
        "back"
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::acd::Opening;

    /// A skeleton of one part: `joints`, with `bones` between them.
    fn skeleton(joints: Vec<DVec3>, bones: Vec<[usize; 2]>) -> Skeleton {
        Skeleton {
            kinds: vec![NodeKind::Part(0); joints.len()],
            bone_parts: vec![0; bones.len()],
            joints,
            bones,
            parts: vec![0],
            openings: Vec::new(),
        }
    }

    #[test]
    fn a_branch_of_one_bone_gets_a_tip_and_a_longer_one_does_not() {
        // A chest, the box [-1, 1] x [-1, 3] x [-1, 1]: from its junction (joint 0) a head of one
        // bone up to joint 1, and an arm of two bones (joints 2 and 3) along +x.
        let (positions, triangles) =
            crate::shapes::cuboid(DVec3::new(-1.0, -1.0, -1.0), DVec3::new(1.0, 3.0, 1.0));
        let tree = JointTree {
            positions: vec![DVec3::ZERO, DVec3::Y * 1.5, DVec3::X * 0.5, DVec3::X * 0.9],
            parents: vec![None, Some(0), Some(0), Some(2)],
            nodes: vec![0, 1, 2, 3],
            bone_parts: vec![vec![0], Vec::new(), vec![0], Vec::new()],
            edge_part: vec![usize::MAX, 0, 0, 0],
            joint_of_node: vec![0, 1, 2, 3],
            broken: Vec::new(),
        };
        let t = with_branch_tips(tree.clone(), 0.1, |_| (&positions[..], &triangles[..]));
        assert_eq!(t.positions.len(), 5);
        assert_eq!(t.parents[4], Some(1));
        assert!(
            t.positions[4].distance(DVec3::Y * 3.0) < 1e-9,
            "{}",
            t.positions[4]
        );
        assert_eq!((t.edge_part[4], &t.bone_parts[1]), (0, &vec![0]));
        // A tip nearer than the minimum bone is not made.
        let t = with_branch_tips(tree, 2.0, |_| (&positions[..], &triangles[..]));
        assert_eq!(t.positions.len(), 4);
    }

    #[test]
    fn every_branch_of_a_branch_joint_gets_a_joint_of_its_own_beside_it() {
        // A root with a bone up (part 0) and a chain of two bones along +x (parts 1, 2).
        let tree = JointTree {
            positions: vec![DVec3::ZERO, DVec3::Y * 2.0, DVec3::X * 0.6, DVec3::X * 2.0],
            parents: vec![None, Some(0), Some(0), Some(2)],
            nodes: vec![0, 1, 2, 3],
            bone_parts: vec![vec![0, 1], Vec::new(), vec![2], Vec::new()],
            edge_part: vec![usize::MAX, 0, 1, 2],
            joint_of_node: vec![0, 1, 2, 3],
            broken: Vec::new(),
        };
        let t = with_branch_roots(tree, 0.5);
        assert_eq!(t.positions.len(), 6);
        for (j, p) in t.parents.iter().enumerate() {
            assert!(p.is_none_or(|p| p < j), "parents come first");
        }
        // The root starts only the two new bones, which carry no part.
        let own: Vec<usize> = (0..6).filter(|&j| t.parents[j] == Some(0)).collect();
        assert_eq!(own.len(), 2);
        assert!(t.bone_parts[0].is_empty());
        let at = |p: DVec3| {
            (0..6)
                .find(|&j| t.positions[j].distance(p) < 1e-12)
                .unwrap()
        };
        // min_bone along the bone up; half way along the shorter bone to x = 0.6.
        let (up, side) = (at(DVec3::Y * 0.5), at(DVec3::X * 0.3));
        assert!(own.contains(&up) && own.contains(&side));
        assert_eq!((t.edge_part[up], &t.bone_parts[up]), (usize::MAX, &vec![0]));
        assert_eq!(
            (t.edge_part[side], &t.bone_parts[side]),
            (usize::MAX, &vec![1])
        );
        assert_eq!(t.parents[at(DVec3::X * 0.6)], Some(side));
        assert_eq!(t.parents[at(DVec3::X * 2.0)], Some(at(DVec3::X * 0.6)));
        assert_eq!(t.joint_of_node[3], at(DVec3::X * 2.0));
    }

    #[test]
    fn a_chain_of_short_bones_keeps_joints_along_it() {
        // 21 nodes a quarter apart: 5 long, every bone shorter than the minimum of 1.
        let s = skeleton(
            (0..21).map(|i| DVec3::X * (0.25 * i as f64)).collect(),
            (1..21).map(|i| [i - 1, i]).collect(),
        );
        let t = joint_tree(&s, 1.0, RootAt::Hips(DVec3::ZERO));
        assert!(t.positions.len() >= 3, "{:?}", t.positions);
        for (v, &j) in t.joint_of_node.iter().enumerate() {
            assert!(s.joints[v].distance(t.positions[j]) < 1.0, "node {v}");
        }
        let xs = || t.positions.iter().map(|p| p.x);
        assert!(xs().fold(f64::INFINITY, f64::min) < 1.0);
        assert!(xs().fold(0.0, f64::max) > 4.0);
    }

    #[test]
    fn a_body_is_rooted_at_its_hips_and_a_stump_at_its_cut() {
        // Hips at the origin with a leg down each side, a spine node 0.6 up, a chest 1.2 up: the
        // centre of mass 0.35 up is nearer the spine node (0.25) than the hips (0.35), both
        // within a shortest bone (0.3) of the nearest.
        let s = skeleton(
            vec![
                DVec3::ZERO,
                DVec3::new(-0.3, -1.0, 0.0),
                DVec3::new(0.3, -1.0, 0.0),
                DVec3::Y * 0.6,
                DVec3::Y * 1.2,
            ],
            vec![[0, 1], [0, 2], [0, 3], [3, 4]],
        );
        let centre = DVec3::Y * 0.35;
        let hips = joint_tree(&s, 0.3, RootAt::Hips(centre));
        assert_eq!(hips.positions[0], DVec3::ZERO, "{:?}", hips.positions);
        assert_eq!(hips.parents[0], None);
        // Further than a shortest bone beyond the nearest, the hips are not reached.
        let far = joint_tree(&s, 0.05, RootAt::Hips(centre));
        assert_eq!(far.positions[0], DVec3::Y * 0.6);
        // A stump's root is the node nearest its cut.
        let stump = joint_tree(&s, 0.3, RootAt::Stump(centre));
        assert_eq!(stump.positions[0], DVec3::Y * 0.6);
    }

    #[test]
    fn a_cluster_of_close_nodes_is_one_joint() {
        // A centre and four nodes 0.3 round it, the minimum 1.
        let around = [DVec3::X, DVec3::Y, -DVec3::X, -DVec3::Z].map(|d| d * 0.3);
        let s = skeleton(
            std::iter::once(DVec3::ZERO).chain(around).collect(),
            (1..5).map(|i| [0, i]).collect(),
        );
        let t = joint_tree(&s, 1.0, RootAt::Hips(DVec3::ZERO));
        assert_eq!(t.positions.len(), 1, "{:?}", t.positions);
    }

    /// A figure whose hand touches its hip. Parts: 0 pelvis, 1 chest, 2 arm, 3 hand, 4 hip, 5 and
    /// 6 legs; openings (numbered as listed) between chest and pelvis (0.05), chest and arm
    /// (0.03), the wrist (0.001), the contact of hand and hip (`contact`), and three of 0.03.
    fn hand_on_hip(contact: f64) -> Skeleton {
        let at = |x: f64, y: f64| DVec3::new(x, y, 0.0);
        let parts = [
            (0, at(0.0, 0.0)),
            (1, at(0.0, 2.0)),
            (2, at(1.5, 1.0)),
            (3, at(1.5, -0.5)),
        ];
        let parts = parts
            .into_iter()
            .chain([(4, at(0.5, -0.5)), (5, at(0.5, -2.5))]);
        let parts: Vec<(usize, DVec3)> = parts.chain([(6, at(-0.5, -2.5))]).collect();
        // (parts joined, centroid, area)
        let openings = [
            ([0, 1], at(0.0, 1.0), 0.05),
            ([1, 2], at(1.0, 2.0), 0.03),
            ([2, 3], at(1.5, 0.0), 0.001),
            ([3, 4], at(1.0, -0.5), contact),
            ([4, 0], at(0.3, -0.2), 0.03),
            ([4, 5], at(0.5, -1.5), 0.03),
            ([0, 6], at(-0.5, -1.0), 0.03),
        ];
        let n = parts.len();
        let mut s = Skeleton {
            joints: parts.iter().map(|p| p.1).collect(),
            kinds: parts.iter().map(|p| NodeKind::Part(p.0)).collect(),
            parts: (0..n).collect(),
            ..Default::default()
        };
        for (k, &(sides, centroid, area)) in openings.iter().enumerate() {
            s.joints.push(centroid);
            s.kinds.push(NodeKind::Opening(k));
            s.openings.push(Opening {
                cut: k as u32,
                components: sides,
                centroid,
                area,
                normal: DVec3::X,
                loops: Vec::new(),
            });
            for part in sides {
                s.bones.push([part, n + k]);
                s.bone_parts.push(part);
            }
        }
        s
    }

    #[test]
    fn a_cycle_made_by_a_hand_on_a_hip_is_broken_at_the_contact_not_at_the_wrist() {
        // The contact (0.003) is larger than the wrist (0.001).
        let s = hand_on_hip(0.003);
        let t = joint_tree(&s, 1e-3, RootAt::Hips(DVec3::ZERO));
        // The hand's way to the root runs up its arm, not through the hip.
        let (hand, hip) = (t.joint_of_node[3], t.joint_of_node[4]);
        let mut j = hand;
        while let Some(p) = t.parents[j] {
            assert_ne!(p, hip, "the hand hangs from the hip");
            j = p;
        }
        assert_eq!(t.positions.len(), s.joints.len());
        // The weights must not blend across the contact (opening 3): it is listed as broken.
        assert_eq!(t.broken, vec![3]);
    }

    #[test]
    fn a_torso_or_a_hip_is_not_dropped_to_save_a_branch_joint() {
        // A contact wider than the torso (0.06): dropping the torso (0.05) or the hip's opening to
        // the pelvis (0.03) instead of the wrist (0.001) saves branch joints, but hangs the chest
        // or a leg from the hand.
        let s = hand_on_hip(0.06);
        let t = joint_tree(&s, 1e-3, RootAt::Hips(DVec3::ZERO));
        let hand = t.joint_of_node[3];
        for part in [1, 4] {
            let mut j = t.joint_of_node[part];
            while let Some(p) = t.parents[j] {
                assert_ne!(p, hand, "part {part} hangs from the hand");
                j = p;
            }
        }
        assert_eq!(t.broken, vec![2], "the wrist is broken");
    }
}
