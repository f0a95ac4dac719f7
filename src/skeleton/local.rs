//! Local skeletons of one component (paper §4.1): by its centroid, or by the principal axis of
//! its convex hull with the openings matched to axis points (Appendix A).

use super::axis::{clip, principal_axis, Line};
use super::matching::{optimal_matching, MatchWeights};
use crate::acd::component::SURFACE;
use crate::acd::section::{inside, signed_area, Plane, Region, Section};
use crate::acd::Component;
use crate::mesh::geometry::{first_crossing, outward_planes, segment_triangle};
use crate::mesh::pca::{symmetric_eigenvectors, weighted_covariance};
use crate::mesh::proxy::band::closest_point;
use crate::mesh::topology::Edges;
use crate::mesh::winding::winding_number_of;
use crate::mesh::Aabb;
use glam::{DMat3, DVec2, DVec3};

/// How a component's local skeleton is extracted (paper §4.1).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize)]
pub enum Method {
    /// Openings linked to axis points of PA(H_C), chosen by the matching of Appendix A.
    #[default]
    PrincipalAxis,
    /// Openings linked to the component's centroid.
    Centroid,
}

/// What the extraction needs to know about a component.
#[derive(Clone, Debug)]
pub struct ComponentShape<'a> {
    /// Centre of mass of the component.
    pub centroid: DVec3,
    /// Centre of mass of its convex hull H_C.
    pub hull_centroid: DVec3,
    /// The hull's vertices and outward triangles.
    pub hull: (&'a [DVec3], &'a [[u32; 3]]),
    /// The opening centroids on its boundary.
    pub openings: &'a [DVec3],
    /// The component itself: closed and outward (axis joints are centred in its cross-sections,
    /// and joints that fall outside it are moved in).
    pub component: &'a Component,
    /// The component's edges (its cross-sections are found along them).
    pub edges: &'a Edges,
}

/// Parameters of the extraction.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LocalParams {
    /// The method.
    pub method: Method,
    /// Desired minimum link length along the axis (absolute): sets k, the number of axis points.
    pub min_link: f64,
    /// The matching score's weights.
    pub weights: MatchWeights,
}

/// A local skeleton: nodes and bones. Nodes 0..openings are the opening centroids in the order
/// given; the others are axis points or the centroid.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct LocalSkeleton {
    /// Node positions.
    pub nodes: Vec<DVec3>,
    /// Bones as pairs of node indices.
    pub bones: Vec<[usize; 2]>,
}

/// Extracts the local skeleton of a component.
pub fn local_skeleton(shape: &ComponentShape, p: &LocalParams) -> LocalSkeleton {
    let mut local = match (p.method, shape.openings.is_empty()) {
        (_, true) => axis_only(shape, p),
        (Method::Centroid, false) => by_centroid(shape),
        (Method::PrincipalAxis, false) => by_axis(shape, p),
    };
    // The opening centroids are shared with the neighbours and stay; the component's own joints
    // (an axis point, a slab or mass centroid of a bent part) must lie inside it.
    for node in &mut local.nodes[shape.openings.len()..] {
        *node = inside_point(
            *node,
            &shape.component.positions,
            &shape.component.triangles,
        );
    }
    local
}

/// `p` if it lies inside the closed surface (`positions`, `triangles`), else the middle of the
/// chord that enters the surface at the point nearest `p` and runs straight on inward: a point of
/// the medial region near `p` (on a bent or hollow part the centroid can fall outside, where no
/// joint belongs). O(triangles).
pub fn inside_point(p: DVec3, positions: &[DVec3], triangles: &[[u32; 3]]) -> DVec3 {
    if triangles.is_empty() || winding_number_of(positions, triangles, p) > 0.5 {
        return p;
    }
    let corners = |t: &[u32; 3]| t.map(|v| positions[v as usize]);
    let Some((t, q)) = triangles
        .iter()
        .map(|t| (t, closest_point(p, corners(t))))
        .min_by(|a, b| a.1.distance_squared(p).total_cmp(&b.1.distance_squared(p)))
    else {
        return p;
    };
    // On the surface, inward is against the nearest face's outward normal.
    let Some(inward) = (q - p).try_normalize().or_else(|| {
        let [a, b, c] = corners(t);
        (a - b).cross(c - a).try_normalize()
    }) else {
        return p;
    };
    let reach = Aabb::around(positions.iter().copied()).map_or(0.0, |b| b.diagonal());
    let start = q + inward * (1e-9 * reach);
    let end = q + inward * reach;
    first_crossing(start, end, positions, triangles).map_or(p, |exit| start.lerp(end, 0.5 * exit))
}

/// Centroid method: every opening centroid linked to the component's centroid.
fn by_centroid(shape: &ComponentShape) -> LocalSkeleton {
    let n = shape.openings.len();
    let mut nodes = shape.openings.to_vec();
    nodes.push(shape.centroid);
    LocalSkeleton {
        nodes,
        bones: (0..n).map(|i| [i, n]).collect(),
    }
}

/// The principal axis of a component's hull, clipped to the hull, with its k evenly spaced points.
#[derive(Clone, Debug, PartialEq)]
pub struct Axis {
    /// PA(H_C) through the hull's centre of mass.
    pub line: Line,
    /// The k points P, in order along the line.
    pub points: Vec<DVec3>,
    /// Their parameters along the line (0 at the centre of mass).
    pub ts: Vec<f64>,
    /// Half the clipped length: how far the hull reaches along the axis.
    pub half_length: f64,
    /// RMS distance of the hull's surface from the axis: how thick the part is.
    pub thickness: f64,
}

impl Axis {
    /// The spacing of the axis points (half the axis's length if there is only one).
    fn link(&self) -> f64 {
        match self.ts.as_slice() {
            [a, b, ..] => b - a,
            _ => self.half_length,
        }
    }
}

/// PA(H_C) through the hull's centre of mass, clipped to the hull, and its k evenly spaced
/// points, k ≥ 3 so the axis always has two ends and a middle.
///
/// A squat part (see [`squat`]) takes its axis from its openings instead, through the same
/// centre: the line between them when it has two, their principal direction when they clearly
/// have one ([`clear_direction`]). Its hull is about as wide every way, so PA points wherever the
/// hull happens to bulge (a bison's trunk slice, taller than it is long, got a PA from its hump
/// down to its belly; the stick figure's pelvis one from a hip up to the waist), and the chain
/// along it between openings that lie on another line zig-zags or leaves the midline.
pub fn axis_points(shape: &ComponentShape, min_link: f64) -> Option<Axis> {
    let (samples, weights) = surface_samples(shape.hull.0, shape.hull.1);
    let dir = principal_axis(&samples, &weights)?.direction;
    let axis = axis_along(shape, dir, min_link, &samples, &weights)?;
    if !squat(&axis) {
        return Some(axis);
    }
    let across = match shape.openings {
        [a, b] => (*b - *a).normalize_or_zero(),
        o => clear_direction(o, (&samples, &weights)).unwrap_or(DVec3::ZERO),
    };
    if across == DVec3::ZERO {
        return Some(axis);
    }
    axis_along(shape, across, min_link, &samples, &weights).or(Some(axis))
}

/// The principal direction of the opening centroids `points` when they clearly have one: their
/// spread along it at least [`CLEAR_SPREAD`] times their spread along the second, and a larger
/// ratio than the hull's surface `hull` (samples, weights) has, so a hull that decides its axis
/// better keeps it. It points away from the first opening.
fn clear_direction(points: &[DVec3], hull: (&[DVec3], &[f64])) -> Option<DVec3> {
    if points.len() < 3 {
        return None;
    }
    // The main direction of a covariance, and how many times more the points spread along it
    // than along the second.
    let main = |cov: DMat3| {
        let [d, e, _] = symmetric_eigenvectors(cov);
        (d, d.dot(cov * d) / e.dot(cov * e).max(f64::MIN_POSITIVE))
    };
    let (mean, cov) = weighted_covariance(points, &vec![1.0; points.len()])?;
    let (d, ratio) = main(cov);
    let (_, hull_ratio) = main(weighted_covariance(hull.0, hull.1)?.1);
    if ratio < CLEAR_SPREAD.max(hull_ratio) {
        return None;
    }
    Some(if (points[0] - mean).dot(d) > 0.0 {
        -d
    } else {
        d
    })
}

/// How many times their spread along the second principal direction a squat part's openings must
/// spread along the first to give it its axis: the stick figure's waist and two hips spread 2.62
/// times more up than across (its hull's surface 1.13), 0 A.D.'s shoulders and waist 1.25 (the hull
/// 1.55; a chest is about as wide as it is high).
const CLEAR_SPREAD: f64 = 2.0;

/// A part is squat when half its length along its axis is under twice its thickness.
fn squat(axis: &Axis) -> bool {
    axis.half_length < 2.0 * axis.thickness
}

/// The axis along `dir` through the hull's centre of mass, clipped to the hull, with its points
/// and the thickness of the hull's surface `samples` around it.
fn axis_along(
    shape: &ComponentShape,
    dir: DVec3,
    min_link: f64,
    samples: &[DVec3],
    weights: &[f64],
) -> Option<Axis> {
    let (verts, tris) = shape.hull;
    let line = Line {
        point: shape.hull_centroid,
        direction: dir,
    };
    let (t0, t1) = clip(&line, &outward_planes(verts, tris, shape.hull_centroid))?;
    let len = t1 - t0;
    let k = if min_link > 0.0 {
        ((len / min_link).floor() as usize).saturating_sub(1)
    } else {
        3
    };
    let k = k.clamp(3, 64);
    let ts: Vec<f64> = (1..=k)
        .map(|i| t0 + len * i as f64 / (k + 1) as f64)
        .collect();
    let total: f64 = weights.iter().sum();
    let spread: f64 = samples
        .iter()
        .zip(weights)
        .map(|(&q, &w)| w * line.distance(q).powi(2))
        .sum();
    Some(Axis {
        line,
        points: ts.iter().map(|&t| line.at(t)).collect(),
        ts,
        half_length: 0.5 * len,
        thickness: (spread / total.max(f64::MIN_POSITIVE)).sqrt(),
    })
}

/// A component without openings: the chain of its axis points.
fn axis_only(shape: &ComponentShape, p: &LocalParams) -> LocalSkeleton {
    let n = shape.openings.len();
    let mut nodes = shape.openings.to_vec();
    match axis_points(shape, p.min_link) {
        Some(axis) => nodes.extend(centred(
            &axis,
            &(0..axis.points.len()).collect::<Vec<_>>(),
            shape,
        )),
        None => nodes.extend([shape.centroid, shape.centroid]),
    }
    let bones = (n + 1..nodes.len()).map(|i| [i - 1, i]).collect();
    LocalSkeleton { nodes, bones }
}

/// Principal-axis method (§4.1, Figure 5): opening centroids linked to the matched axis points P′,
/// P′ chained along the axis through the axis points between them; if P′ lies on one side of the
/// centre c, the chain is extended to the end of the axis on the other side; if P′ is c alone, to
/// both ends — when the part reaches out along its axis (half its length at least twice its
/// thickness, like the bar of the paper's Figure 4); a squat part whose openings all meet at c (a
/// pelvis, a foot) keeps c alone, so it grows no spurs that are not limbs. A chain with openings
/// at both ends runs on past an end where openings meet when the part goes on there ([`beyond`]).
fn by_axis(shape: &ComponentShape, p: &LocalParams) -> LocalSkeleton {
    let Some(axis) = axis_points(shape, p.min_link) else {
        return by_centroid(shape);
    };
    let (pts, ts) = (&axis.points, &axis.ts);
    let n = shape.openings.len();
    // Link lengths are measured in the part's own axis length: against a unit as large as the
    // whole solid, sending the two ends' openings of a shin to one middle point would cost less
    // than the second axis point it saves (s2), and the leg would fold back on itself.
    let assigned = optimal_matching(shape.openings, pts, p.weights, 2.0 * axis.half_length);
    let mut used: Vec<usize> = assigned.clone();
    used.sort_unstable();
    used.dedup();
    let centre = ts
        .iter()
        .enumerate()
        .min_by(|a, b| a.1.abs().total_cmp(&b.1.abs()))
        .map_or(0, |(i, _)| i);
    let last = pts.len() - 1;
    let mut chain = used.clone();
    if used == [centre] {
        if !squat(&axis) {
            chain = vec![0, centre, last];
        }
    } else if used.iter().all(|&i| i <= centre) && used.iter().any(|&i| i < centre) {
        chain.push(last);
    } else if used.iter().all(|&i| i >= centre) && used.iter().any(|&i| i > centre) {
        chain.insert(0, 0);
    }
    chain.dedup();
    // The chain runs through every axis point between its ends: links are then at most the
    // minimum link length the axis was divided by (§4.1), so long parts get inner joints.
    let (lo, hi) = (chain[0], chain[chain.len() - 1]);
    let chain: Vec<usize> = (lo..=hi).collect();
    let mut nodes = shape.openings.to_vec();
    let node_of = |axis_index: usize, chain: &[usize]| {
        n + chain.iter().position(|&c| c == axis_index).unwrap_or(0)
    };
    nodes.extend(centred(&axis, &chain, shape));
    let mut bones: Vec<[usize; 2]> = (0..n).map(|o| [o, node_of(assigned[o], &chain)]).collect();
    bones.extend((1..chain.len()).map(|i| [n + i - 1, n + i]));
    // A part that reaches out along its axis past the junction of its openings (a trunk's head
    // past the shoulders) gets a dead end there, as a part whose openings all lie on one side of
    // its centre does; a squat one does not (it would grow a spur across a wrist).
    if !squat(&axis) {
        for (end, node, sign) in [(lo, n, -1.0), (hi, n + chain.len() - 1, 1.0)] {
            if !used.contains(&end) {
                continue;
            }
            if let Some(q) = beyond(&axis, nodes[node], sign, shape) {
                nodes.push(q);
                bones.push([node, nodes.len() - 1]);
            }
        }
    }
    LocalSkeleton { nodes, bones }
}

/// Where the part goes on past a chain end that openings meet (`from`, the end's node) along its
/// axis (`sign` −1 towards the axis's start, +1 towards its end): the centroid of the
/// cross-section half way to where the line from `from` along the axis leaves the part, when that
/// is at least a link away (0 A.D.'s head, 0.51 past its shoulders' junction, links 0.41), the
/// line leaves through the surface, not an opening's cap, and no opening lies ahead of `from`
/// (there the part goes on into a neighbour, whose own skeleton serves it); `None` otherwise.
/// This extends §4.1's rule (a chain whose matched points all lie on one side of the centre runs
/// on to the axis's end) to chains with openings at both ends.
fn beyond(axis: &Axis, from: DVec3, sign: f64, shape: &ComponentShape) -> Option<DVec3> {
    let (c, link) = (shape.component, axis.link());
    let dir = axis.line.direction * sign;
    // An opening ahead: the part goes on into a neighbour, whose own skeleton serves it.
    if shape.openings.iter().any(|&o| (o - from).dot(dir) > 0.0) {
        return None;
    }
    let reach = 2.0 * axis.half_length + link;
    let to = from + dir * reach;
    let (exit, tag) = c
        .triangles
        .iter()
        .zip(&c.tags)
        .filter_map(|(t, &tag)| {
            segment_triangle(from, to, t.map(|v| c.positions[v as usize])).map(|u| (u, tag))
        })
        .min_by(|a, b| a.0.total_cmp(&b.0))?;
    let exit = exit * reach;
    if exit < link || tag != SURFACE {
        return None;
    }
    let p = from + dir * (0.5 * exit);
    section_centre(shape, p, dir).or(Some(p))
}

/// The axis points `chain` moved to the centroid of the component's cross-section through each,
/// perpendicular to the axis (of the region that holds the point, else the nearest one); where the
/// plane misses the component, to the centroid of the surface vertices in the slab of the axis
/// around the point (one link wide), else left on the axis. On a straight part that barely moves
/// them; on a bent one (an arc, whose principal axis is a chord through empty space) it brings them
/// back into the part. Cross-sections do not depend on how finely the surface is tessellated.
fn centred(axis: &Axis, chain: &[usize], shape: &ComponentShape) -> Vec<DVec3> {
    let link = axis.link();
    chain
        .iter()
        .map(|&i| {
            let p = axis.points[i];
            section_centre(shape, p, axis.line.direction)
                .or_else(|| slab_centroid(axis, axis.ts[i], link, &shape.component.positions))
                .unwrap_or(p)
        })
        .collect()
}

/// The centroid of the region holding `p` (else the nearest) of the component's cross-section
/// through `p` perpendicular to `normal`; `None` where the plane misses the component.
fn section_centre(shape: &ComponentShape, p: DVec3, normal: DVec3) -> Option<DVec3> {
    let c = shape.component;
    let eps = 1e-9 * Aabb::around(c.positions.iter().copied()).map_or(0.0, |b| b.diagonal());
    Section::new(c, shape.edges, Plane::through(p, normal), eps)
        .ok()
        .and_then(|s| section_centroid(&s, p))
}

/// The area centroid of the region of section `s` that holds `p` (else the nearest region): outer
/// loop minus holes, by the shoelace moments.
fn section_centroid(s: &Section, p: DVec3) -> Option<DVec3> {
    let (u, v) = s.plane.basis();
    let q = DVec2::new(u.dot(p), v.dot(p));
    let polys = |r: &Region| -> Vec<Vec<DVec2>> {
        r.loops
            .iter()
            .map(|&l| s.project(&s.loops[l], u, v))
            .collect()
    };
    let region = s
        .regions
        .iter()
        .find(|r| {
            let ps = polys(r);
            inside(&ps[0], q) && !ps[1..].iter().any(|h| inside(h, q))
        })
        .or_else(|| s.region_near(p).map(|k| &s.regions[k]))?;
    let (mut area, mut moment) = (0.0, DVec2::ZERO);
    for (k, poly) in polys(region).iter().enumerate() {
        let a = signed_area(poly);
        // The outer loop counts positively, holes negatively, whatever their orientation.
        let sign = if (k == 0) == (a > 0.0) { 1.0 } else { -1.0 };
        let n = poly.len();
        let m: DVec2 = (0..n)
            .map(|j| {
                let (x, y) = (poly[j], poly[(j + 1) % n]);
                (x + y) * x.perp_dot(y)
            })
            .sum::<DVec2>()
            / 6.0;
        area += sign * a;
        moment += sign * m;
    }
    if area.abs() <= f64::MIN_POSITIVE {
        return None;
    }
    let c = moment / area;
    Some(u * c.x + v * c.y + s.plane.normal * s.plane.offset)
}

/// The centroid of the vertices whose axis parameter is within half a link of `t`.
fn slab_centroid(axis: &Axis, t: f64, link: f64, positions: &[DVec3]) -> Option<DVec3> {
    let (sum, n) = positions
        .iter()
        .filter(|&&q| (axis.line.parameter(q) - t).abs() <= 0.5 * link)
        .fold((DVec3::ZERO, 0usize), |(s, n), &q| (s + q, n + 1));
    (n > 0).then(|| sum / n as f64)
}

/// Points spread over the hull's surface with area weights, for fitting PA: each triangle split
/// into n² equal ones (n from its longest side against [`SAMPLE_SPACING`] of the hull's size, at
/// most [`MAX_SPLIT`]), three points in each. Three points a triangle integrate a squared distance
/// exactly but not a distance, so with one triangle each the sum PA minimises changed with the way
/// a flat facet (a cut's cap) happened to be triangulated, which rounding decides: on the stick
/// figure, five turned copies had joints up to 1.2e-3 of the diagonal from where the original's
/// moved; split, under 2e-5 (`tests/sss.rs` checks three motions to 1e-4).
fn surface_samples(verts: &[DVec3], tris: &[[u32; 3]]) -> (Vec<DVec3>, Vec<f64>) {
    let size = Aabb::around(verts.iter().copied()).map_or(0.0, |b| b.diagonal());
    let spacing = SAMPLE_SPACING * size;
    let mut pts = Vec::with_capacity(tris.len() * 3);
    let mut w = Vec::with_capacity(tris.len() * 3);
    for t in tris {
        let [a, b, c] = t.map(|i| verts[i as usize]);
        let longest = (b - a).length().max((c - b).length()).max((a - c).length());
        let n = if spacing > 0.0 {
            ((longest / spacing).ceil() as usize).clamp(1, MAX_SPLIT)
        } else {
            1
        };
        let weight = 0.5 * (b - a).cross(c - a).length() / (3 * n * n) as f64;
        let (u, v) = ((b - a) / n as f64, (c - a) / n as f64);
        let at = |i: usize, j: usize| a + u * i as f64 + v * j as f64;
        let mut sample = |p: [DVec3; 3]| {
            for (x, y, z) in [(4.0, 1.0, 1.0), (1.0, 4.0, 1.0), (1.0, 1.0, 4.0)] {
                pts.push((p[0] * x + p[1] * y + p[2] * z) / 6.0);
                w.push(weight);
            }
        };
        for i in 0..n {
            for j in 0..n - i {
                sample([at(i, j), at(i + 1, j), at(i, j + 1)]);
                if i + j + 2 <= n {
                    sample([at(i + 1, j), at(i + 1, j + 1), at(i, j + 1)]);
                }
            }
        }
    }
    (pts, w)
}

/// The spacing of PA's samples on a hull's surface, as a share of the hull's diagonal.
const SAMPLE_SPACING: f64 = 1.0 / 32.0;

/// The most pieces a side of a hull triangle is split into for PA's samples.
const MAX_SPLIT: usize = 3;

#[cfg(test)]
mod tests {
    use super::*;
    use crate::acd::component::tests::box_component;
    use crate::mesh::topology::edges;

    /// The local skeleton of box `c` with `openings`, by the principal axis, links of `min_link`.
    fn skeleton_of(c: &Component, openings: &[DVec3], min_link: f64) -> LocalSkeleton {
        let e = edges(&c.triangles);
        let shape = ComponentShape {
            centroid: c.centroid(),
            hull_centroid: c.centroid(),
            hull: (&c.positions, &c.triangles),
            openings,
            component: c,
            edges: &e,
        };
        let params = LocalParams {
            method: Method::PrincipalAxis,
            min_link,
            weights: MatchWeights::default(),
        };
        local_skeleton(&shape, &params)
    }

    #[test]
    fn a_squat_part_chains_its_two_openings_along_the_line_between_them() {
        // A box nearly as deep and high as it is long: PA runs along x, but its openings sit
        // across it, on the bottom and top faces, one towards each end.
        let c = box_component(DVec3::new(1.0, 0.9, 0.8));
        let openings = [DVec3::new(0.2, 0.0, 0.4), DVec3::new(0.8, 0.9, 0.4)];
        let local = skeleton_of(&c, &openings, 0.1);
        assert!(local.nodes.len() > 3, "{:?}", local.nodes);
        // Its own nodes stay near that line (cross-sections of a box clipped unevenly move them a
        // little); along PA they would sit up to a quarter of the box away from it.
        let between = Line {
            point: openings[0],
            direction: (openings[1] - openings[0]).normalize(),
        };
        for p in &local.nodes {
            let d = between.distance(*p);
            assert!(d < 0.1, "{p:?} is {d} off the line between the openings");
        }
    }

    #[test]
    fn a_squat_part_takes_the_clear_line_of_its_openings_and_only_a_clear_one() {
        // A pelvis: wider than high, its waist above the middle and a hip at each side below.
        // Its hull's PA runs across it or corner to corner; the openings spread three times more up
        // than across.
        let c = box_component(DVec3::new(0.4, 0.36, 0.2));
        let pelvis = [
            DVec3::new(0.2, 0.36, 0.1),
            DVec3::new(0.08, 0.0, 0.1),
            DVec3::new(0.32, 0.0, 0.1),
        ];
        let local = skeleton_of(&c, &pelvis, 0.05);
        for p in &local.nodes[3..] {
            assert!((p.x - 0.2).abs() < 0.01, "{p:?} is off the midline");
        }
        // Openings in the middles of the four sides spread about as much each way: no clear line,
        // the part keeps its hull's axis.
        let cross = [
            DVec3::new(0.0, 0.18, 0.1),
            DVec3::new(0.4, 0.18, 0.1),
            DVec3::new(0.2, 0.0, 0.1),
            DVec3::new(0.2, 0.36, 0.1),
        ];
        let (samples, weights) = surface_samples(&c.positions, &c.triangles);
        assert_eq!(clear_direction(&cross, (&samples, &weights)), None);
        let up = clear_direction(&pelvis, (&samples, &weights)).expect("a clear line");
        assert!(up.y.abs() > 0.999, "{up:?}");
    }
}
