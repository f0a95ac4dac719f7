//! Simplification of a closed manifold mesh by edge collapses ordered by the quadric error metric
//! (Garland & Heckbert, "Surface simplification using quadric error metrics", SIGGRAPH 1997).
//!
//! The voxel proxy (see [`super::proxy`]) spends most of its triangles on flat and gently curved
//! skin: a 96-voxel proxy of a character has 50–75k triangles, and the decomposition's cost grows
//! with them. Collapsing edges while the moved vertex stays within a fraction of a voxel of every
//! plane it came from keeps the shape the decomposition sees and removes most of those triangles.
//!
//! Each vertex carries the quadric of the planes of its original triangles (one unit-weight plane
//! per incident triangle, so the error of a point is the sum of its squared distances to them and
//! bounds its distance to each). An edge u–v collapses to the point that minimises the summed
//! quadric (or the better of u, v and their midpoint when that is ill-conditioned). A collapse is
//! taken only if it keeps the surface closed and manifold — the link condition: u and v share
//! exactly the two neighbours opposite their edge, and neither of those is left with fewer than
//! three neighbours — and turns no surviving triangle by more than about 70° or into a sliver.
//! Collapses are taken cheapest first (a binary heap, stale entries skipped by per-vertex
//! versions), so the result is deterministic and the work is O(n log n).
//!
//! A large mesh is simplified in slabs first, in parallel: runs of vertex indices (slabs of space
//! for the proxy, whose iso-surface numbers its vertices plane by plane), each taking only the
//! collapses whose two vertices have all their triangles inside it. Every such collapse is one the
//! whole mesh allows, as its rings are whole there. The whole mesh then takes what is left, the
//! seams between the slabs mostly. The slabs depend on the mesh alone, so the result does not
//! depend on the number of threads.

use super::Mesh;
use crate::error::Result;
use glam::{DMat3, DVec3};
use rayon::prelude::*;
use std::cmp::Reverse;
use std::collections::BinaryHeap;

/// A symmetric 4×4 quadric Σ (n·p + d)² over planes (n, d), stored as its upper triangle.
#[derive(Clone, Copy, Debug, Default)]
struct Quadric([f64; 10]);

impl Quadric {
    fn plane(n: DVec3, d: f64) -> Quadric {
        Quadric([
            n.x * n.x,
            n.x * n.y,
            n.x * n.z,
            n.x * d,
            n.y * n.y,
            n.y * n.z,
            n.y * d,
            n.z * n.z,
            n.z * d,
            d * d,
        ])
    }

    fn add(&self, o: &Quadric) -> Quadric {
        Quadric(std::array::from_fn(|i| self.0[i] + o.0[i]))
    }

    /// Σ (n·p + d)².
    fn error(&self, p: DVec3) -> f64 {
        let q = &self.0;
        let (x, y, z) = (p.x, p.y, p.z);
        (q[0] * x * x + 2.0 * q[1] * x * y + 2.0 * q[2] * x * z + 2.0 * q[3] * x)
            + (q[4] * y * y + 2.0 * q[5] * y * z + 2.0 * q[6] * y)
            + (q[7] * z * z + 2.0 * q[8] * z)
            + q[9]
    }

    /// The point minimising the quadric, if its 3×3 part is well conditioned.
    fn minimum(&self) -> Option<DVec3> {
        let q = &self.0;
        let a = DMat3::from_cols(
            DVec3::new(q[0], q[1], q[2]),
            DVec3::new(q[1], q[4], q[5]),
            DVec3::new(q[2], q[5], q[7]),
        );
        let det = a.determinant();
        // det is the product of the eigenvalues; their sum is the trace. A nearly flat or nearly
        // cylindrical neighbourhood has a tiny eigenvalue: the minimum then slides far along it.
        let trace = q[0] + q[4] + q[7];
        if det.abs() <= 1e-6 * trace.powi(3) {
            return None;
        }
        let p = a.inverse() * DVec3::new(-q[3], -q[6], -q[8]);
        p.is_finite().then_some(p)
    }
}

/// The smallest cosine between a triangle's normal before and after a collapse (about 70°).
const MIN_TURN_COS: f64 = 0.35;

/// The smallest quality 4√3·area / Σ side² (1 for an equilateral triangle) a collapse may leave.
const MIN_QUALITY: f64 = 0.05;

/// Simplifies the closed manifold `mesh` by edge collapses while each moved vertex stays within
/// `max_error` of the planes of the triangles it replaces (see the module doc). Returns the mesh
/// unchanged if `max_error` is not positive. The result is closed and manifold when the input is.
pub fn decimate(mesh: &Mesh, max_error: f64) -> Result<Mesh> {
    if max_error.is_nan() || max_error <= 0.0 {
        return Ok(mesh.clone());
    }
    let limit = max_error * max_error;
    let (positions, triangles) = (mesh.positions(), mesh.triangles());
    let quadrics = vertex_quadrics(positions, triangles);
    let slabs = slabs(positions.len(), triangles.len());
    let (positions, triangles, quadrics) = if slabs.len() == 1 {
        (positions.to_vec(), triangles.to_vec(), quadrics)
    } else {
        insides_of_slabs(positions, triangles, &quadrics, &slabs, limit)
    };
    // The whole mesh: after the slabs, only their seams (and collapses a slab's border kept from
    // being taken) are left to do.
    let mut s = State::new(positions, triangles, quadrics, None);
    s.collapse_all(limit);
    s.finish()
}

/// Each slab's inside simplified, the slabs in parallel: the mesh after it, with its vertices'
/// quadrics. Vertices of triangles that cross from one slab to another are locked.
fn insides_of_slabs(
    positions: &[DVec3],
    triangles: &[[u32; 3]],
    quadrics: &[Quadric],
    slabs: &[std::ops::Range<u32>],
    limit: f64,
) -> (Vec<DVec3>, Vec<[u32; 3]>, Vec<Quadric>) {
    let slab_of = |v: u32| slabs.partition_point(|r| r.end <= v);
    let mut own = vec![Vec::new(); slabs.len()];
    let mut seams = Vec::new();
    let mut locked = vec![false; positions.len()];
    for t in triangles {
        let k = slab_of(t[0]);
        if t.iter().all(|&v| slabs[k].contains(&v)) {
            own[k].push(t.map(|v| v - slabs[k].start));
        } else {
            seams.push(*t);
            t.iter().for_each(|&v| locked[v as usize] = true);
        }
    }
    let insides: Vec<State> = slabs
        .par_iter()
        .zip(own)
        .map(|(r, own)| {
            let r = r.start as usize..r.end as usize;
            let mut s = State::new(
                positions[r.clone()].to_vec(),
                own,
                quadrics[r.clone()].to_vec(),
                Some(locked[r].to_vec()),
            );
            s.collapse_all(limit);
            s
        })
        .collect();
    let n = positions.len();
    let (mut positions, mut quadrics) = (Vec::with_capacity(n), Vec::with_capacity(n));
    let mut triangles = seams;
    for (s, r) in insides.into_iter().zip(slabs) {
        let live = s.live_triangles();
        triangles.extend(live.map(|t| t.map(|v| v + r.start)));
        positions.extend(s.positions);
        quadrics.extend(s.quadric);
    }
    (positions, triangles, quadrics)
}

/// A mesh is cut into one slab per this many of its triangles (at most [`MAX_SLABS`]); a smaller
/// one is simplified whole, as one slab.
const SLAB_TRIANGLES: usize = 4096;

/// The most slabs a mesh is cut into: enough for a few cores, few enough that the seams between
/// them stay a small share of the work.
const MAX_SLABS: usize = 8;

/// The vertex index ranges simplified apart: equal runs of vertex indices, so for a mesh built
/// along a lattice (the proxy's iso-surface numbers its vertices plane by plane) slabs of space.
/// They depend only on the mesh, never on the number of threads, so the result does not either.
fn slabs(vertices: usize, triangles: usize) -> Vec<std::ops::Range<u32>> {
    let k = (triangles / SLAB_TRIANGLES).clamp(1, MAX_SLABS);
    (0..k)
        .map(|i| (vertices * i / k) as u32..(vertices * (i + 1) / k) as u32)
        .collect()
}

/// Each vertex's quadric: one unit-weight plane per triangle around it, summed in triangle order.
fn vertex_quadrics(positions: &[DVec3], triangles: &[[u32; 3]]) -> Vec<Quadric> {
    let mut quadric = vec![Quadric::default(); positions.len()];
    for tri in triangles {
        let [a, b, c] = tri.map(|v| positions[v as usize]);
        let normal = (b - a).cross(c - a).normalize_or_zero();
        let q = Quadric::plane(normal, -normal.dot(a));
        for &v in tri {
            quadric[v as usize] = quadric[v as usize].add(&q);
        }
    }
    quadric
}

/// The queued collapses, cheapest first: a binary heap of those up to a cost bound, and the dearer
/// ones unsorted beside it, moved into the heap (the stale ones dropped) only when the heap runs
/// out. The heap stays small enough for the caches, and most stale entries never enter it.
struct Queue {
    heap: BinaryHeap<Entry>,
    /// The heap holds the entries whose cost (as bits) is at most this, `later` the others.
    bound: Option<u64>,
    later: Vec<Entry>,
}

/// The least share of the entries waiting that is moved into the heap when it runs out.
const MOVED: usize = 4;

impl Queue {
    fn new(entries: Vec<Entry>) -> Queue {
        Queue {
            heap: BinaryHeap::new(),
            bound: None,
            later: entries,
        }
    }

    fn push(&mut self, e: Entry) {
        if self.bound.is_some_and(|b| e.0 .0 <= b) {
            self.heap.push(e);
        } else {
            self.later.push(e);
        }
    }

    /// The cheapest entry that is `fresh` (stale entries may be dropped unseen).
    fn pop(&mut self, fresh: impl Fn(&Entry) -> bool) -> Option<Entry> {
        loop {
            while let Some(e) = self.heap.pop() {
                if fresh(&e) {
                    return Some(e);
                }
            }
            self.later.retain(|e| fresh(e));
            if self.later.is_empty() {
                return None;
            }
            let k = (self.later.len() / MOVED).min(self.later.len() - 1);
            let bound = self.later.select_nth_unstable_by_key(k, |e| e.0 .0).1 .0 .0;
            self.bound = Some(bound);
            let heap = &mut self.heap;
            self.later.retain(|&e| {
                let now = e.0 .0 <= bound;
                if now {
                    heap.push(e);
                }
                !now
            });
        }
    }
}

/// The live triangles around each vertex, in no particular order: each vertex's in one run of a
/// shared buffer (so a vertex's triangles sit together in memory and no vertex owns an
/// allocation). A run that outgrows its room moves to the end of the buffer with twice the room.
struct Rings {
    /// Per vertex: where its run starts, how long it is and how long it may grow in place.
    runs: Vec<Run>,
    slots: Vec<u32>,
}

#[derive(Clone, Copy)]
struct Run {
    start: u32,
    len: u32,
    room: u32,
}

impl Rings {
    /// Rings with room for `count[v]` triangles around each vertex `v`, and some to spare.
    fn with_room(count: &[u32]) -> Rings {
        let mut start = 0u32;
        let runs = count
            .iter()
            .map(|&c| {
                let room = c + c / 2 + 2;
                let run = Run {
                    start,
                    len: 0,
                    room,
                };
                start += room;
                run
            })
            .collect();
        Rings {
            runs,
            slots: vec![0; start as usize],
        }
    }

    fn of(&self, v: u32) -> &[u32] {
        let r = self.runs[v as usize];
        &self.slots[r.start as usize..(r.start + r.len) as usize]
    }

    fn len(&self, v: u32) -> usize {
        self.runs[v as usize].len as usize
    }

    fn push(&mut self, v: u32, t: u32) {
        let r = &mut self.runs[v as usize];
        if r.len == r.room {
            let start = self.slots.len() as u32;
            self.slots
                .extend_from_within(r.start as usize..(r.start + r.len) as usize);
            r.room *= 2;
            self.slots.resize((start + r.room) as usize, 0);
            r.start = start;
        }
        self.slots[(r.start + r.len) as usize] = t;
        r.len += 1;
    }

    /// Removes triangle `t` from around `v`, if it is there.
    fn remove(&mut self, v: u32, t: u32) {
        let r = &mut self.runs[v as usize];
        let run = &mut self.slots[r.start as usize..(r.start + r.len) as usize];
        if let Some(i) = run.iter().position(|&x| x == t) {
            run[i] = run[run.len() - 1];
            r.len -= 1;
        }
    }

    /// Empties the run of `v` into `out`.
    fn take(&mut self, v: u32, out: &mut Vec<u32>) {
        out.clear();
        out.extend_from_slice(self.of(v));
        self.runs[v as usize].len = 0;
    }
}

struct State {
    positions: Vec<DVec3>,
    triangles: Vec<[u32; 3]>,
    alive: Vec<bool>,
    /// Triangles around each vertex (live ones only).
    around: Rings,
    /// Scratch for the triangles moved by a collapse.
    moved: Vec<u32>,
    quadric: Vec<Quadric>,
    /// Vertices whose edges stay (those on a seam between slabs), if any.
    locked: Option<Vec<bool>>,
    version: Vec<u32>,
    /// Scratch marks for the link condition, and the last stamp used.
    mark: Vec<u32>,
    stamp: u32,
}

type Entry = Reverse<(u64, u32, u32, u32, u32)>;

impl State {
    /// The state of the mesh of `triangles` over `positions`, whose vertices carry `quadric`;
    /// edges at a vertex marked in `locked` are never collapsed.
    fn new(
        positions: Vec<DVec3>,
        triangles: Vec<[u32; 3]>,
        quadric: Vec<Quadric>,
        locked: Option<Vec<bool>>,
    ) -> State {
        let n = positions.len();
        let mut count = vec![0u32; n];
        for &v in triangles.iter().flatten() {
            count[v as usize] += 1;
        }
        let mut around = Rings::with_room(&count);
        for (t, tri) in triangles.iter().enumerate() {
            for &v in tri {
                around.push(v, t as u32);
            }
        }
        State {
            alive: vec![true; triangles.len()],
            positions,
            triangles,
            around,
            moved: Vec::new(),
            quadric,
            locked,
            version: vec![0; n],
            mark: vec![0; n],
            stamp: 0,
        }
    }

    /// Takes every collapse cheaper than `limit` that [`State::can_collapse`] allows, cheapest
    /// first.
    fn collapse_all(&mut self, limit: f64) {
        // Collapses dearer than the limit are never taken, and the cheaper ones all come first,
        // so they are not queued at all.
        let first: Vec<Entry> = self
            .edges()
            .par_iter()
            .filter_map(|&(a, b)| self.entry(a, b, limit))
            .collect();
        let mut queue = Queue::new(first);
        let mut around = Vec::new();
        while let Some(Reverse((_, a, b, _, _))) = queue.pop(|e| self.fresh(e)) {
            let p = self.target(a, b).0;
            if self.can_collapse(a, b, p) {
                self.collapse(a, b, p);
                self.neighbours(a, &mut around);
                for &w in &around {
                    if let Some(e) = self.entry(a, w, limit) {
                        queue.push(e);
                    }
                }
            }
        }
    }

    /// Whether the vertices of entry `e` are as they were when it was queued.
    fn fresh(&self, e: &Entry) -> bool {
        let (_, a, b, va, vb) = e.0;
        self.version[a as usize] == va && self.version[b as usize] == vb
    }

    /// Every edge once, as (smaller, larger) vertex.
    fn edges(&self) -> Vec<(u32, u32)> {
        super::topology::edge_ends(&self.triangles)
    }

    /// The collapse point of edge a–b and its error.
    fn target(&self, a: u32, b: u32) -> (DVec3, f64) {
        let q = self.quadric[a as usize].add(&self.quadric[b as usize]);
        let (pa, pb) = (self.positions[a as usize], self.positions[b as usize]);
        let candidates = q.minimum().into_iter().chain([pa, pb, (pa + pb) * 0.5]);
        let mut best = (pa, f64::INFINITY);
        for p in candidates {
            let e = q.error(p).max(0.0);
            if e < best.1 {
                best = (p, e);
            }
        }
        best
    }

    /// The queue entry of the collapse of edge a–b, unless its error exceeds `limit`.
    fn entry(&self, a: u32, b: u32, limit: f64) -> Option<Entry> {
        let (a, b) = (a.min(b), a.max(b));
        if self
            .locked
            .as_ref()
            .is_some_and(|l| l[a as usize] || l[b as usize])
        {
            return None;
        }
        let cost = self.target(a, b).1;
        (cost <= limit).then(|| {
            Reverse((
                cost.to_bits(),
                a,
                b,
                self.version[a as usize],
                self.version[b as usize],
            ))
        })
    }

    /// The neighbours of `v` into `n`, increasing.
    fn neighbours(&self, v: u32, n: &mut Vec<u32>) {
        n.clear();
        n.extend(
            self.around
                .of(v)
                .iter()
                .flat_map(|&t| self.triangles[t as usize])
                .filter(|&w| w != v),
        );
        n.sort_unstable();
        n.dedup();
    }

    fn can_collapse(&mut self, a: u32, b: u32, p: DVec3) -> bool {
        // The link condition, counted with stamps: mark b's neighbours, then count a's distinct
        // neighbours that carry the mark.
        self.stamp += 2;
        let (in_b, seen) = (self.stamp, self.stamp + 1);
        let mark = &mut self.mark;
        for &t in self.around.of(b) {
            for w in self.triangles[t as usize] {
                mark[w as usize] = in_b;
            }
        }
        let mut shared = [u32::MAX; 2];
        let mut count = 0;
        for &t in self.around.of(a) {
            for w in self.triangles[t as usize] {
                if w == a || w == b || mark[w as usize] != in_b {
                    continue;
                }
                mark[w as usize] = seen;
                if count < 2 {
                    shared[count] = w;
                }
                count += 1;
            }
        }
        // On a closed manifold a vertex has as many neighbours as triangles around it.
        if count != 2 || shared.iter().any(|&w| self.around.len(w) <= 3) {
            return false;
        }
        for &t in self.around.of(a).iter().chain(self.around.of(b)) {
            let tri = self.triangles[t as usize];
            if tri.contains(&a) && tri.contains(&b) {
                continue;
            }
            let old = tri.map(|v| self.positions[v as usize]);
            let new = tri.map(|v| {
                if v == a || v == b {
                    p
                } else {
                    self.positions[v as usize]
                }
            });
            let (n0, n1) = (normal(old), normal(new));
            if n1.length_squared() == 0.0
                || n0.normalize_or_zero().dot(n1.normalize()) < MIN_TURN_COS
                || quality(new, n1) < MIN_QUALITY
            {
                return false;
            }
        }
        true
    }

    /// Collapses b into a, which moves to `p`.
    fn collapse(&mut self, a: u32, b: u32, p: DVec3) {
        let mut moved = std::mem::take(&mut self.moved);
        self.around.take(b, &mut moved);
        for &t in &moved {
            let tri = &mut self.triangles[t as usize];
            if tri.contains(&a) {
                self.alive[t as usize] = false;
                for v in *tri {
                    if v != b {
                        self.around.remove(v, t);
                    }
                }
            } else {
                tri.iter_mut().filter(|v| **v == b).for_each(|v| *v = a);
                self.around.push(a, t);
            }
        }
        self.moved = moved;
        self.positions[a as usize] = p;
        self.quadric[a as usize] = self.quadric[a as usize].add(&self.quadric[b as usize]);
        self.version[a as usize] += 1;
        self.version[b as usize] += 1;
    }

    /// The triangles not collapsed away.
    fn live_triangles(&self) -> impl Iterator<Item = [u32; 3]> + '_ {
        self.triangles
            .iter()
            .zip(&self.alive)
            .filter_map(|(&t, &alive)| alive.then_some(t))
    }

    fn finish(self) -> Result<Mesh> {
        let kept = self.live_triangles().collect();
        Mesh::new(self.positions, kept)
    }
}

fn normal([a, b, c]: [DVec3; 3]) -> DVec3 {
    (b - a).cross(c - a)
}

/// The quality 4√3·area / Σ side² of triangle `t`, whose [`normal`] is `n`.
fn quality(t: [DVec3; 3], n: DVec3) -> f64 {
    let [a, b, c] = t;
    let sides = (b - a).length_squared() + (c - b).length_squared() + (a - c).length_squared();
    if sides == 0.0 {
        return 0.0;
    }
    2.0 * 3f64.sqrt() * n.length() / sides
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mesh::geometry::signed_volume;
    use crate::shapes;

    fn facts_ok(m: &Mesh) {
        let f = m.facts();
        assert!(
            f.closed && f.non_manifold_edges == 0 && f.orientable,
            "{f:?}"
        );
    }

    #[test]
    fn a_finely_split_cube_comes_back_to_few_triangles_and_the_same_volume() {
        let cells: Vec<[i32; 3]> = (0..64).map(|i| [i % 4, i / 4 % 4, i / 16]).collect();
        let cube = shapes::polycube(&cells, 0.25).unwrap();
        let before = cube.triangles().len();
        let d = decimate(&cube, 1e-6).unwrap();
        facts_ok(&d);
        assert!(
            d.triangles().len() <= before / 10,
            "{} of {before}",
            d.triangles().len()
        );
        let v = signed_volume(d.positions(), d.triangles());
        assert!((v - 1.0).abs() < 1e-9, "volume {v}");
    }

    #[test]
    fn a_sphere_keeps_its_shape_within_the_error() {
        // 5,120 triangles are simplified whole; 81,920 in eight slabs, which interleave (the
        // icosphere numbers its vertices edge by edge, not by place).
        for subdivisions in [4, 6] {
            let sphere = shapes::icosphere(1.0, subdivisions).unwrap();
            let err = 0.01;
            let d = decimate(&sphere, err).unwrap();
            facts_ok(&d);
            assert!(
                d.triangles().len() * 2 < sphere.triangles().len(),
                "{} of {}",
                d.triangles().len(),
                sphere.triangles().len()
            );
            for p in d.positions() {
                let r = p.length();
                assert!((r - 1.0).abs() < 2.0 * err, "radius {r}");
            }
            assert_eq!(d.facts().genus, Some(0));
        }
    }

    #[test]
    fn a_torus_keeps_its_genus() {
        let torus = shapes::torus(1.0, 0.3, 64, 24).unwrap();
        let d = decimate(&torus, 0.02).unwrap();
        facts_ok(&d);
        assert_eq!(d.facts().genus, Some(1));
        assert!(d.triangles().len() < torus.triangles().len());
    }

    #[test]
    fn the_queue_gives_the_fresh_entries_cheapest_first() {
        let hash = |i: u64| i.wrapping_mul(0x9E37_79B9_7F4A_7C15) >> 40;
        let entry = |i: u64| Reverse((hash(i) % 500, (hash(i + 7) % 5) as u32, i as u32, 0, 0));
        let fresh = |e: &Entry| e.0 .2 % 7 != 3;
        let mut queue = Queue::new((0..3000).map(entry).collect());
        let mut heap: BinaryHeap<Entry> = (0..3000).map(entry).collect();
        for i in 3000..6000 {
            // Pushes between pops, cheaper and dearer than what has been taken.
            let (e, h) = (
                queue.pop(fresh),
                std::iter::from_fn(|| heap.pop()).find(fresh),
            );
            assert_eq!(e, h);
            queue.push(entry(i));
            heap.push(entry(i));
        }
        let rest: Vec<Entry> = std::iter::from_fn(|| queue.pop(fresh)).collect();
        let expected: Vec<Entry> = std::iter::from_fn(|| heap.pop()).filter(fresh).collect();
        assert_eq!(rest, expected);
    }

    #[test]
    fn a_mesh_simplified_in_slabs_stays_closed_within_the_error_whatever_the_threads() {
        // 32,768 triangles: eight slabs along the ring, so seams cut it in eight places.
        let (major, minor, err) = (1.0, 0.3, 0.01);
        let torus = shapes::torus(major, minor, 256, 64).unwrap();
        assert_eq!(
            slabs(torus.positions().len(), torus.triangles().len()).len(),
            8
        );
        let on = |threads| {
            let pool = rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .unwrap();
            pool.install(|| decimate(&torus, err).unwrap())
        };
        let (one, two) = (on(1), on(2));
        assert_eq!(one.triangles(), two.triangles());
        assert_eq!(one.positions(), two.positions());
        facts_ok(&one);
        assert_eq!(one.facts().genus, Some(1));
        assert!(one.triangles().len() * 4 < torus.triangles().len());
        for p in one.positions() {
            let ring = DVec3::new(p.x, 0.0, p.z).normalize() * major;
            let r = (*p - ring).length();
            assert!((r - minor).abs() < 2.0 * err, "tube radius {r}");
        }
    }

    #[test]
    fn no_error_allowed_leaves_the_mesh_as_it_is() {
        let sphere = shapes::icosphere(1.0, 2).unwrap();
        let d = decimate(&sphere, 0.0).unwrap();
        assert_eq!(d.triangles(), sphere.triangles());
    }
}
