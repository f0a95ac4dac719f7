//! The full-dimensional hull: whiten the points, drop the points that are surely interior, then
//! try the methods of [`ATTEMPTS`] in turn: our f64 quickhull, parry's quickhull (f32) under
//! `catch_unwind`, then both again on merged or jittered points.
//!
//! Every method gives triangles over input indices, so a hull's vertices are always input points in
//! f64 (parry returns copies of the points it was given; they are matched back by their bits).

use super::check;
use super::frame::Frame;
use super::quickhull::quickhull;
use glam::{DVec3, Vec3};
use parry3d::transformation::try_convex_hull;
use rayon::prelude::*;
use std::collections::HashMap;

/// How one attempt computed a solid hull (see [`ATTEMPTS`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum SolidMethod {
    /// Our f64 quickhull (`quickhull.rs`) on the whitened points welded at `weld` (a fraction of the
    /// half-extent along each principal axis).
    Quickhull {
        /// The weld distance, in whitened units.
        weld: f64,
    },
    /// Parry's quickhull (f32) on the whitened points, exact f32 duplicates removed.
    Parry,
    /// Parry on the whitened points merged on a grid of spacing `jitter` and moved by up to
    /// `jitter` along each axis (fixed seed).
    ParryJittered {
        /// The jitter amplitude, in whitened units.
        jitter: f64,
    },
}

impl SolidMethod {
    /// How far (whitened units) this method may move or merge points: the tolerance grows by it.
    pub fn displacement(&self) -> f64 {
        match *self {
            SolidMethod::Quickhull { weld } => weld,
            SolidMethod::Parry => 0.0,
            SolidMethod::ParryJittered { jitter } => 2.0 * jitter,
        }
    }
}

/// The methods tried in turn until one gives a hull that checks: the f64 quickhull, parry, then
/// coarser and coarser merging of nearby points (clusters of nearly coincident points make facets
/// too small for a reliable plane).
pub const ATTEMPTS: [SolidMethod; 6] = [
    SolidMethod::Quickhull { weld: 1e-9 },
    SolidMethod::Parry,
    SolidMethod::Quickhull { weld: 1e-6 },
    SolidMethod::ParryJittered { jitter: 1e-5 },
    SolidMethod::Quickhull { weld: 1e-4 },
    SolidMethod::Quickhull { weld: 1e-2 },
];

/// Directions for the extreme points of the prefilter (Akl–Toussaint heuristic).
const DIRECTIONS: usize = 64;

/// Points per chunk in the deterministic parallel reductions.
const CHUNK: usize = 4096;

/// Margin (whitened units) by which a point must be inside the prefilter polytope to be dropped.
const MARGIN: f64 = 1e-6;

/// A hull found by parry, over the input points.
#[derive(Clone, Debug)]
pub struct Candidate {
    /// The input index of each hull vertex.
    pub vertices: Vec<u32>,
    /// The triangles, as indices into `vertices`, outward by parry's convention.
    pub triangles: Vec<[u32; 3]>,
}

/// The whitened points and the indices of those that may be hull vertices.
pub struct Prepared {
    whitened: Vec<DVec3>,
    /// Indices of the points kept by the prefilter, increasing.
    pub survivors: Vec<u32>,
}

impl Prepared {
    /// Whitens `points` in `frame` and drops the points strictly inside the hull of their extreme
    /// points along [`DIRECTIONS`] directions (none of them can be a hull vertex).
    pub fn new(points: &[DVec3], frame: &Frame) -> Prepared {
        let whitened: Vec<DVec3> = points
            .par_iter()
            .with_min_len(CHUNK)
            .map(|&p| frame.whiten(p))
            .collect();
        let survivors = prefilter(&whitened);
        Prepared {
            whitened,
            survivors,
        }
    }

    /// Runs `method` on the survivors; `None` if it failed (or parry panicked or gave points it was
    /// not given).
    pub fn attempt(&self, method: SolidMethod) -> Option<Candidate> {
        match method {
            SolidMethod::Parry => self.parry(0.0),
            SolidMethod::ParryJittered { jitter } => self.parry(jitter),
            SolidMethod::Quickhull { weld } => self.quickhull64(weld),
        }
    }

    fn parry(&self, amplitude: f64) -> Option<Candidate> {
        let ids = if amplitude > 0.0 {
            dedup_snapped(&self.whitened, &self.survivors, amplitude)
        } else {
            dedup_f32(&self.whitened, &self.survivors)
        };
        let input: Vec<Vec3> = ids
            .iter()
            .map(|&i| jittered(self.whitened[i as usize], i, amplitude).as_vec3())
            .collect();
        run_parry(&input, &ids)
    }

    fn quickhull64(&self, weld: f64) -> Option<Candidate> {
        let points: Vec<DVec3> = self
            .survivors
            .iter()
            .map(|&i| self.whitened[i as usize])
            .collect();
        let (points, map) = if crate::mesh::weld::any_within(&points, weld) {
            crate::mesh::weld::weld_positions(&points, weld)
        } else {
            let n = points.len() as u32;
            (points, (0..n).collect())
        };
        let mut ids = vec![u32::MAX; points.len()];
        for (i, &w) in map.iter().enumerate().rev() {
            ids[w as usize] = self.survivors[i];
        }
        let triangles = quickhull(&points).ok()?;
        Some(compact(&ids, triangles))
    }
}

/// The candidate of `triangles` over points whose input indices are `ids`, keeping only the points
/// the triangles use (in order of first use).
fn compact(ids: &[u32], triangles: Vec<[u32; 3]>) -> Candidate {
    let mut new_index = vec![u32::MAX; ids.len()];
    let mut vertices = Vec::new();
    let triangles = triangles
        .into_iter()
        .map(|t| {
            t.map(|v| {
                if new_index[v as usize] == u32::MAX {
                    new_index[v as usize] = vertices.len() as u32;
                    vertices.push(ids[v as usize]);
                }
                new_index[v as usize]
            })
        })
        .collect();
    Candidate {
        vertices,
        triangles,
    }
}

/// Parry's hull of `input` (the points of input indices `ids`), matched back to `ids`.
fn run_parry(input: &[Vec3], ids: &[u32]) -> Option<Candidate> {
    if input.len() < 4 {
        return None;
    }
    let (points, triangles) = std::panic::catch_unwind(|| try_convex_hull(input))
        .ok()?
        .ok()?;
    let mut position: HashMap<[u32; 3], u32> = HashMap::with_capacity(input.len());
    for (p, &id) in input.iter().zip(ids) {
        position.entry(p.to_array().map(f32::to_bits)).or_insert(id);
    }
    let vertices: Vec<u32> = points
        .iter()
        .map(|p| position.get(&p.to_array().map(f32::to_bits)).copied())
        .collect::<Option<_>>()?;
    let mut sorted = vertices.clone();
    sorted.sort_unstable();
    if sorted.windows(2).any(|w| w[0] == w[1]) {
        return None;
    }
    Some(Candidate {
        vertices,
        triangles,
    })
}

/// `ids` without points whose f32 whitened coordinates repeat (the lowest index stays).
fn dedup_f32(whitened: &[DVec3], ids: &[u32]) -> Vec<u32> {
    let key = |i: u32| whitened[i as usize].as_vec3().to_array().map(f32::to_bits);
    dedup_by_key(ids, key)
}

/// `ids` with one point (the lowest index) per cell of the grid of spacing `amplitude`.
fn dedup_snapped(whitened: &[DVec3], ids: &[u32], amplitude: f64) -> Vec<u32> {
    let key = |i: u32| {
        let q = (whitened[i as usize] / amplitude).round();
        [q.x as i64, q.y as i64, q.z as i64]
    };
    dedup_by_key(ids, key)
}

fn dedup_by_key<K: Ord + Copy>(ids: &[u32], key: impl Fn(u32) -> K) -> Vec<u32> {
    let mut keyed: Vec<(K, u32)> = ids.iter().map(|&i| (key(i), i)).collect();
    keyed.sort_unstable();
    keyed.dedup_by(|a, b| a.0 == b.0);
    let mut out: Vec<u32> = keyed.into_iter().map(|(_, i)| i).collect();
    out.sort_unstable();
    out
}

/// `w` moved by up to `amplitude` along each axis, by a hash of (point, amplitude): the same for any
/// run and any order of the points.
fn jittered(w: DVec3, index: u32, amplitude: f64) -> DVec3 {
    if amplitude == 0.0 {
        return w;
    }
    let seed = (u64::from(index) << 16) ^ amplitude.to_bits() ^ 0x5353_5352_4947;
    let u = |k: u64| unit_hash(seed.wrapping_mul(3).wrapping_add(k)) * 2.0 - 1.0;
    w + DVec3::new(u(0), u(1), u(2)) * amplitude
}

/// A hash of `x` in [0, 1) (SplitMix64's finaliser).
fn unit_hash(x: u64) -> f64 {
    let mut z = x.wrapping_add(0x9E37_79B9_7F4A_7C15);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
}

/// The indices of the points that are not strictly inside the hull of the extreme points (all of
/// them if that hull cannot be had).
fn prefilter(whitened: &[DVec3]) -> Vec<u32> {
    let all = || (0..whitened.len() as u32).collect();
    if whitened.len() < 4 * DIRECTIONS {
        return all();
    }
    let extremes = extreme_points(whitened);
    let Some(planes) = extreme_hull_planes(whitened, &extremes) else {
        return all();
    };
    let centre = extremes
        .iter()
        .map(|&i| whitened[i as usize])
        .sum::<DVec3>()
        / extremes.len() as f64;
    let inner = planes
        .iter()
        .map(|(n, o)| o - n.dot(centre))
        .fold(f64::INFINITY, f64::min)
        - MARGIN;
    let keep = |w: &DVec3| {
        (*w - centre).length() >= inner && planes.iter().any(|(n, o)| o - n.dot(*w) <= MARGIN)
    };
    let mut kept: Vec<u32> = whitened
        .par_iter()
        .with_min_len(CHUNK)
        .enumerate()
        .filter(|(_, w)| keep(w))
        .map(|(i, _)| i as u32)
        .collect();
    kept.extend_from_slice(&extremes);
    kept.sort_unstable();
    kept.dedup();
    kept
}

/// The point furthest along each of [`DIRECTIONS`] directions spread over the sphere (a Fibonacci
/// lattice), lowest index among ties; sorted, without repeats.
fn extreme_points(whitened: &[DVec3]) -> Vec<u32> {
    let dirs: [DVec3; DIRECTIONS] = std::array::from_fn(fibonacci_direction);
    let (dx, dy, dz) = (dirs.map(|d| d.x), dirs.map(|d| d.y), dirs.map(|d| d.z));
    // Every point against every direction, as `d.dot(w)` computes it: the directions innermost
    // and the update without a branch (`keep` is all ones where the old maximum stays), so that
    // the compiler takes several directions at once.
    let partial: Vec<([f64; DIRECTIONS], [u64; DIRECTIONS])> = whitened
        .par_chunks(CHUNK)
        .enumerate()
        .map(|(c, chunk)| {
            let base = (c * CHUNK) as u64;
            let mut value = [f64::NEG_INFINITY; DIRECTIONS];
            let mut index = [0u64; DIRECTIONS];
            for (i, w) in chunk.iter().enumerate() {
                let i = base + i as u64;
                for k in 0..DIRECTIONS {
                    let v = dx[k] * w.x + dy[k] * w.y + dz[k] * w.z;
                    let keep = u64::from(v > value[k]).wrapping_sub(1);
                    value[k] = f64::from_bits((value[k].to_bits() & keep) | (v.to_bits() & !keep));
                    index[k] = (index[k] & keep) | (i & !keep);
                }
            }
            (value, index)
        })
        .collect();
    let mut best = [(f64::NEG_INFINITY, 0u64); DIRECTIONS];
    for (value, index) in &partial {
        for k in 0..DIRECTIONS {
            if value[k] > best[k].0 {
                best[k] = (value[k], index[k]);
            }
        }
    }
    let mut ids: Vec<u32> = best.into_iter().map(|(_, i)| i as u32).collect();
    ids.sort_unstable();
    ids.dedup();
    ids
}

/// Direction `k` of a Fibonacci lattice of [`DIRECTIONS`] points on the unit sphere.
fn fibonacci_direction(k: usize) -> DVec3 {
    let golden = std::f64::consts::PI * (3.0 - 5f64.sqrt());
    let z = 1.0 - 2.0 * (k as f64 + 0.5) / DIRECTIONS as f64;
    let r = (1.0 - z * z).sqrt();
    let phi = golden * k as f64;
    DVec3::new(r * phi.cos(), r * phi.sin(), z)
}

/// The facet planes (outward unit normal, offset) of the hull of the extreme points, in the whitened
/// frame, if parry gives a valid convex polytope for them without slivers (leaving a sliver's plane
/// out would let points outside the polytope pass as inside).
fn extreme_hull_planes(whitened: &[DVec3], extremes: &[u32]) -> Option<Vec<(DVec3, f64)>> {
    let input: Vec<Vec3> = extremes
        .iter()
        .map(|&i| whitened[i as usize].as_vec3())
        .collect();
    let hull = run_parry(&input, extremes)?;
    let vertices: Vec<DVec3> = hull
        .vertices
        .iter()
        .map(|&i| whitened[i as usize])
        .collect();
    let twin = check::twins(&hull.triangles, vertices.len()).ok()?;
    let normals = check::facet_normals(&vertices, &hull.triangles, |p| p);
    check::locally_convex(&vertices, &hull.triangles, &normals, &twin, MARGIN).ok()?;
    let volume = check::signed_volume(&vertices, &hull.triangles);
    if volume.is_nan() || volume <= 0.0 {
        return None;
    }
    hull.triangles
        .iter()
        .zip(&normals)
        .map(|(t, n)| {
            let n = (*n)?;
            Some((n, n.dot(vertices[t[0] as usize])))
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn prefilter_keeps_every_vertex_of_the_hull_of_a_ball() {
        let n = 20_000;
        let pts: Vec<DVec3> = (0..n as u64)
            .map(|i| {
                let d = DVec3::new(unit_hash(3 * i), unit_hash(3 * i + 1), unit_hash(3 * i + 2));
                d * 2.0 - 1.0
            })
            .filter(|p| p.length() <= 1.0)
            .collect();
        let frame = Frame::of(&pts);
        let prep = Prepared::new(&pts, &frame);
        assert!(
            prep.survivors.len() < pts.len() / 2,
            "{}",
            prep.survivors.len()
        );
        let all: Vec<u32> = (0..pts.len() as u32).collect();
        let input: Vec<Vec3> = all
            .iter()
            .map(|&i| prep.whitened[i as usize].as_vec3())
            .collect();
        let full = run_parry(&input, &all).unwrap();
        let kept: std::collections::HashSet<u32> = prep.survivors.iter().copied().collect();
        assert!(full.vertices.iter().all(|v| kept.contains(v)));
    }

    #[test]
    fn dedup_keeps_the_lowest_index_of_each_group() {
        let w = [
            DVec3::ZERO,
            DVec3::X,
            DVec3::ZERO,
            DVec3::new(1.0 + 1e-9, 0.0, 0.0),
        ];
        assert_eq!(dedup_f32(&w, &[0, 1, 2, 3]), vec![0, 1]);
        assert_eq!(dedup_snapped(&w, &[1, 2, 3], 1e-6), vec![1, 2]);
    }

    #[test]
    fn jitter_is_bounded_and_deterministic() {
        let w = DVec3::new(0.3, -0.2, 0.9);
        let a = jittered(w, 17, 1e-4);
        assert_eq!(a, jittered(w, 17, 1e-4));
        assert!((a - w).abs().max_element() <= 1e-4);
        assert_ne!(a, jittered(w, 18, 1e-4));
    }
}
