//! Skeleton quality Err(C, S) (paper §4.2): penetration, centeredness (Eq. 3, Appendix B) and
//! convexity (Eq. 4). SSS cuts a component again while its error exceeds τ.

use crate::acd::component::{Component, SURFACE};
use crate::acd::measure::Measure;
use crate::mesh::geodesic::EdgeGraph;
use crate::mesh::geometry::segment_triangle;
use crate::mesh::topology;
use crate::skeleton::local::LocalSkeleton;
use glam::DVec3;

/// Which error measure SSS uses.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize)]
pub enum QualityMeasure {
    /// 1 − vol(C)/vol(H_C) (Eq. 4), the paper's choice.
    #[default]
    Convexity,
    /// The share of level-set loops of the geodesic distance from the openings that the skeleton
    /// misses (Eq. 3).
    Centeredness,
    /// Infinite if the skeleton crosses ∂C, else 0.
    Penetration,
}

/// Number of level values sampled for centeredness.
const LEVELS: usize = 8;

/// Err(C, S) for component `c` with measure `m` and local skeleton `s`.
pub fn error(q: QualityMeasure, c: &Component, m: &Measure, s: &LocalSkeleton) -> f64 {
    match q {
        QualityMeasure::Convexity => convexity_error(m),
        QualityMeasure::Penetration => {
            if penetrates(c, s) {
                f64::INFINITY
            } else {
                0.0
            }
        }
        QualityMeasure::Centeredness => centeredness(c, s),
    }
}

/// Err(C) by convexity (Eq. 4): 1 − vol(C)/vol(H(C)); it needs no skeleton.
pub fn convexity_error(m: &Measure) -> f64 {
    1.0 - m.convexity()
}

/// Whether a bone crosses the component's boundary anywhere but at its own ends (bones start on
/// opening caps, which are part of ∂C).
pub fn penetrates(c: &Component, s: &LocalSkeleton) -> bool {
    let size = bbox_diagonal(&c.positions);
    s.bones.iter().any(|&[a, b]| {
        let (p, q) = (s.nodes[a], s.nodes[b]);
        let len = p.distance(q);
        if len <= 1e-12 * size {
            return false;
        }
        let margin = (1e-6 * size / len).min(0.49);
        c.triangles.iter().any(|t| {
            let tri = t.map(|v| c.positions[v as usize]);
            segment_triangle(p, q, tri).is_some_and(|u| u > margin && u < 1.0 - margin)
        })
    })
}

/// Eq. 3: the fraction of connected level-set loops of the geodesic distance from the openings
/// that no bone passes through (Appendix B). A loop counts as passed when a bone crosses the fan
/// triangulation of the loop around its centroid.
pub fn centeredness(c: &Component, s: &LocalSkeleton) -> f64 {
    let dist = geodesic_from_openings(c);
    let max = dist
        .iter()
        .copied()
        .filter(|d| d.is_finite())
        .fold(0.0, f64::max);
    if max <= 0.0 {
        return 0.0;
    }
    let (mut loops, mut missed) = (0usize, 0usize);
    for i in 0..LEVELS {
        let level = max * (i as f64 + 0.5) / LEVELS as f64;
        for contour in level_set(c, &dist, level) {
            loops += 1;
            let centroid = contour.iter().flatten().copied().sum::<DVec3>()
                / (2 * contour.len()).max(1) as f64;
            let hit = s.bones.iter().any(|&[a, b]| {
                contour.iter().any(|&[x, y]| {
                    segment_triangle(s.nodes[a], s.nodes[b], [x, y, centroid]).is_some()
                })
            });
            missed += usize::from(!hit);
        }
    }
    if loops == 0 {
        0.0
    } else {
        missed as f64 / loops as f64
    }
}

/// Geodesic distance (along edges, Dijkstra) from the vertices of the opening caps; from the
/// vertex farthest from the centroid when the component has no opening.
pub fn geodesic_from_openings(c: &Component) -> Vec<f64> {
    let n = c.positions.len();
    let mut seeds: Vec<usize> = (0..c.triangles.len())
        .filter(|&t| c.tags[t] != SURFACE)
        .flat_map(|t| c.triangles[t].map(|v| v as usize))
        .collect();
    if seeds.is_empty() {
        let centre = c.positions.iter().copied().sum::<DVec3>() / n.max(1) as f64;
        let far = (0..n).max_by(|&a, &b| {
            c.positions[a]
                .distance(centre)
                .total_cmp(&c.positions[b].distance(centre))
        });
        seeds.extend(far);
    }
    EdgeGraph::new(&c.positions, &topology::edges(&c.triangles))
        .distances(seeds, None)
        .distance
}

/// The connected components of the iso-contour {dist = level} on the surface, each as its
/// segments (one per crossed triangle).
fn level_set(c: &Component, dist: &[f64], level: f64) -> Vec<Vec<[DVec3; 2]>> {
    let edges = topology::edges(&c.triangles);
    let mut uf = topology::UnionFind::new(c.triangles.len());
    let mut crossed = vec![false; c.triangles.len()];
    let mut segments: Vec<Option<[DVec3; 2]>> = vec![None; c.triangles.len()];
    for (t, tri) in c.triangles.iter().enumerate() {
        let pts: Vec<DVec3> = (0..3)
            .filter_map(|k| {
                let (a, b) = (tri[k] as usize, tri[(k + 1) % 3] as usize);
                let (da, db) = (dist[a], dist[b]);
                ((da < level) != (db < level) && da.is_finite() && db.is_finite()).then(|| {
                    let s = (level - da) / (db - da);
                    c.positions[a].lerp(c.positions[b], s)
                })
            })
            .collect();
        if let [p, q] = pts[..] {
            segments[t] = Some([p, q]);
            crossed[t] = true;
        }
    }
    // Crossed triangles sharing a crossed edge belong to the same contour.
    let mut first_on_edge = vec![u32::MAX; edges.edges.len()];
    for (t, sides) in edges.triangle_edges.iter().enumerate() {
        if !crossed[t] {
            continue;
        }
        for &e in sides {
            let edge = edges.edges[e as usize];
            let (da, db) = (dist[edge.a as usize], dist[edge.b as usize]);
            if (da < level) != (db < level) {
                match first_on_edge[e as usize] {
                    u32::MAX => first_on_edge[e as usize] = t as u32,
                    other => uf.union(other, t as u32),
                }
            }
        }
    }
    let mut groups: std::collections::BTreeMap<u32, Vec<[DVec3; 2]>> = Default::default();
    for (t, seg) in segments.iter().enumerate() {
        if let Some(seg) = seg {
            groups.entry(uf.find(t as u32)).or_default().push(*seg);
        }
    }
    groups.into_values().collect()
}

fn bbox_diagonal(p: &[DVec3]) -> f64 {
    crate::mesh::Aabb::around(p.iter().copied()).map_or(0.0, |b| b.diagonal())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn segment_triangle_hits_inside_and_misses_outside() {
        let t = [DVec3::ZERO, DVec3::X, DVec3::Y];
        let hit = segment_triangle(DVec3::new(0.2, 0.2, -1.0), DVec3::new(0.2, 0.2, 1.0), t);
        assert!((hit.unwrap() - 0.5).abs() < 1e-12);
        assert!(
            segment_triangle(DVec3::new(0.8, 0.8, -1.0), DVec3::new(0.8, 0.8, 1.0), t).is_none()
        );
        assert!(
            segment_triangle(DVec3::new(0.2, 0.2, 0.5), DVec3::new(0.2, 0.2, 1.0), t).is_none()
        );
    }
}
