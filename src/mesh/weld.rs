//! Welding: merge vertices that share a position, so UV and normal seams do not split the surface.

use glam::DVec3;
use rustc_hash::FxHashMap;

/// Marks an original vertex that no triangle uses, so it has no welded vertex.
pub const UNUSED: u32 = u32::MAX;

/// The default welding tolerance, as a fraction of the bounding-box diagonal.
pub const DEFAULT_WELD_TOLERANCE: f64 = 1e-6;

/// Welds `positions` by position: two vertices closer than `tolerance` (absolute) become one.
///
/// Returns the welded positions and, for every input vertex, the index of its welded vertex. The
/// welded vertex of a cluster sits where the cluster's first input vertex was, so the result does not
/// depend on the order in which clusters are visited. A hash grid of cell size `tolerance` finds the
/// candidates in expected O(n).
pub fn weld_positions(positions: &[DVec3], tolerance: f64) -> (Vec<DVec3>, Vec<u32>) {
    if tolerance.is_nan() || tolerance <= 0.0 {
        return weld_exact(positions);
    }
    let key = |p: DVec3| -> [i64; 3] {
        let q = p / tolerance;
        [q.x.floor() as i64, q.y.floor() as i64, q.z.floor() as i64]
    };
    // Each cell holds the head of a list of welded vertices, chained through `next`.
    let mut head: FxHashMap<[i64; 3], u32> = FxHashMap::default();
    head.reserve(positions.len());
    let mut next: Vec<u32> = Vec::new();
    let mut welded: Vec<DVec3> = Vec::new();
    let mut map = Vec::with_capacity(positions.len());
    let tol2 = tolerance * tolerance;
    for &p in positions {
        let k = key(p);
        let found = neighbour_cells(k).find_map(|cell| {
            let mut w = *head.get(&cell)?;
            loop {
                if welded[w as usize].distance_squared(p) <= tol2 {
                    return Some(w);
                }
                w = next[w as usize];
                if w == UNUSED {
                    return None;
                }
            }
        });
        let index = found.unwrap_or_else(|| {
            let w = welded.len() as u32;
            welded.push(p);
            next.push(head.insert(k, w).unwrap_or(UNUSED));
            w
        });
        map.push(index);
    }
    (welded, map)
}

/// Whether two of `positions` are within `tolerance` of each other (by the test
/// [`weld_positions`] makes, so when this is false it welds nothing), found by a sweep along x.
/// True for a tolerance that is not positive, where welding merges equal positions.
pub fn any_within(positions: &[DVec3], tolerance: f64) -> bool {
    if tolerance.is_nan() || tolerance <= 0.0 {
        return true;
    }
    let tol2 = tolerance * tolerance;
    let mut by_x: Vec<DVec3> = positions.to_vec();
    by_x.sort_unstable_by(|a, b| a.x.total_cmp(&b.x));
    (0..by_x.len()).any(|i| {
        let p = by_x[i];
        // The squared distance is at least its x term, which grows along the sweep.
        by_x[i + 1..]
            .iter()
            .take_while(|q| (q.x - p.x) * (q.x - p.x) <= tol2)
            .any(|q| q.distance_squared(p) <= tol2)
    })
}

/// The 27 cells around `k` (wrapping at the integer range's ends, which no finite model reaches).
pub(crate) fn neighbour_cells(k: [i64; 3]) -> impl Iterator<Item = [i64; 3]> {
    (0..27).map(move |i| {
        let d = [i % 3 - 1, (i / 3) % 3 - 1, i / 9 - 1];
        [
            k[0].wrapping_add(d[0]),
            k[1].wrapping_add(d[1]),
            k[2].wrapping_add(d[2]),
        ]
    })
}

/// Welds only bit-identical positions.
fn weld_exact(positions: &[DVec3]) -> (Vec<DVec3>, Vec<u32>) {
    let mut seen: FxHashMap<[u64; 3], u32> = FxHashMap::default();
    let mut welded = Vec::new();
    let map = positions
        .iter()
        .map(|p| {
            let key = p.to_array().map(|c| (c + 0.0).to_bits());
            *seen.entry(key).or_insert_with(|| {
                welded.push(*p);
                welded.len() as u32 - 1
            })
        })
        .collect();
    (welded, map)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn seam_copies_merge_and_distinct_points_stay() {
        let p = [
            DVec3::ZERO,
            DVec3::X,
            DVec3::new(1e-9, 0.0, 0.0),
            DVec3::new(0.5, 0.0, 0.0),
            DVec3::X,
        ];
        let (w, map) = weld_positions(&p, 1e-6);
        assert_eq!(w.len(), 3);
        assert_eq!(map, vec![0, 1, 0, 2, 1]);
    }

    #[test]
    fn any_within_finds_the_pairs_welding_merges() {
        let p = [DVec3::ZERO, DVec3::X, DVec3::new(0.5, 1e-7, 0.0)];
        assert!(!any_within(&p, 1e-6));
        let q = [DVec3::X, DVec3::ZERO, DVec3::new(1e-7, 1e-7, 0.0)];
        assert!(any_within(&q, 1e-6));
        assert!(any_within(&p, 0.0));
        assert_eq!(weld_positions(&p, 1e-6).0.len(), 3);
        assert_eq!(weld_positions(&q, 1e-6).0.len(), 2);
    }

    #[test]
    fn zero_tolerance_welds_identical_points_only() {
        let p = [DVec3::X, DVec3::new(1.0 + 1e-15, 0.0, 0.0), DVec3::X];
        assert_eq!(weld_positions(&p, 0.0).1, vec![0, 1, 0]);
    }

    #[test]
    fn neighbours_across_cell_borders_merge() {
        let t = 1e-3;
        let p = [DVec3::splat(t * 0.9999), DVec3::splat(t * 1.0001)];
        let (w, _) = weld_positions(&p, t);
        assert_eq!(w.len(), 1);
    }
}
