//! Measuring a component: its volume, its hull's volume, and its concavity.
//!
//! The paper (§3) takes the concavity of a vertex as its distance to the convex hull surface. That
//! distance is zero for every point on a face of the hull, and on shapes with flat sides (an L or a
//! cross cut from a slab) the deepest inner corners lie on the hull's front and back faces, so the
//! whole shape measures as convex although its hull is much larger. For such a component (every
//! vertex within [`FLAT`] of the hull, yet the hull [`ROOMY`] larger than the component), the
//! vertices on the hull are measured as in ACD for polyhedra (Lien & Amato, CAGD 2008, §4,
//! "straight-line concavity"): the distance from each along the outward normals of its faces to the
//! hull's boundary, the depth of the pocket below its bridge. Every other component keeps the
//! paper's distance. (Rays are used only there: along a nearly flat surface a ray can graze a face
//! for its whole width, measuring a pocket that is not there.)

use super::component::Component;
use crate::error::{Error, Result};
use crate::hull::{convex_hull, convex_hull_estimate, Hull};
use crate::mesh::geometry::outward_planes;
use glam::DVec3;
use rayon::prelude::*;

/// Concavities below this fraction of the hull's radius count as none.
pub const FLAT: f64 = 1e-3;
/// A hull at least this much larger than its component (by volume) has a pocket somewhere.
pub const ROOMY: f64 = 1.02;
/// Faces lower than this fraction of the hull's radius (twice the area over the longest side) are
/// slivers, left out of the straight-line concavity.
const SLIVER: f64 = 1e-4;

/// The facts ACD and SSS need about a component.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Measure {
    /// vol(C).
    pub volume: f64,
    /// vol(H_C).
    pub hull_volume: f64,
    /// concave(C), absolute (same unit as the positions).
    pub concavity: f64,
    /// The most concave vertex (the knot).
    pub knot: DVec3,
    /// Its index in the component.
    pub knot_vertex: usize,
    /// The face normal along which its concavity was measured, when it lies on the hull's surface
    /// (else its concavity is its distance to the hull).
    pub knot_normal: Option<DVec3>,
}

impl Measure {
    /// convexity(C) = vol(C)/vol(H_C) (paper §4.2, Eq. 4).
    pub fn convexity(&self) -> f64 {
        if self.hull_volume > 0.0 {
            (self.volume / self.hull_volume).clamp(0.0, 1.0)
        } else {
            1.0
        }
    }
}

/// A component's convex hull H_C as a mesh: what its local skeleton is made from (§4.1).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct HullShape {
    /// The hull's vertices.
    pub vertices: Vec<DVec3>,
    /// Its outward triangles.
    pub triangles: Vec<[u32; 3]>,
    /// Its centre of mass.
    pub centroid: DVec3,
}

/// Measures `c` (see the module documentation for the concavity).
pub fn measure(c: &Component) -> Result<Measure> {
    measure_with_hull(c).map(|(m, _)| m)
}

/// [`measure`], and the hull it measured against.
pub fn measure_with_hull(c: &Component) -> Result<(Measure, HullShape)> {
    let hull = convex_hull(&c.positions)?;
    let plain = hull.surface_distances(&c.positions);
    let radius = hull
        .vertices()
        .iter()
        .map(|v| v.distance(hull.centroid()))
        .fold(0.0, f64::max);
    let mut best = (f64::NEG_INFINITY, 0usize, None);
    for (i, &d) in plain.iter().enumerate() {
        if d > best.0 {
            best = (d, i, None);
        }
    }
    let flat_sided = best.0 <= FLAT * radius && hull.volume() > ROOMY * c.volume();
    if flat_sided {
        if let Some(ray) = deepest_ray(c, &plain, &facet_planes(&hull), 1e-6 * radius, radius) {
            best = ray;
        }
    }
    let (concavity, knot, knot_normal) = best;
    if !concavity.is_finite() {
        return Err(Error::BadGeometry("a component without vertices".into()));
    }
    let measure = Measure {
        volume: c.volume(),
        hull_volume: hull.volume(),
        concavity,
        knot: c.positions[knot],
        knot_vertex: knot,
        knot_normal,
    };
    let shape = HullShape {
        vertices: hull.vertices().to_vec(),
        triangles: hull.triangles().to_vec(),
        centroid: hull.centroid(),
    };
    Ok((measure, shape))
}

/// The deepest straight-line concavity of the vertices on the hull (plain distance at most
/// `on_hull`): (depth, vertex, the face normal it was measured along).
fn deepest_ray(
    c: &Component,
    plain: &[f64],
    planes: &[(DVec3, f64)],
    on_hull: f64,
    on_hull_radius: f64,
) -> Option<(f64, usize, Option<DVec3>)> {
    (0..c.triangles.len())
        .into_par_iter()
        .filter_map(|t| {
            let tri = c.triangles[t];
            let [a, b, d] = tri.map(|v| c.positions[v as usize]);
            let cross = (b - a).cross(d - a);
            // A sliver face (a step a hair high, left where a cut passed just off a vertex) has
            // no pocket under it; a ray along its normal would graze the flat face beside it.
            let longest = (b - a).length().max((d - b).length()).max((a - d).length());
            if cross.length() < SLIVER * on_hull_radius * longest {
                return None;
            }
            let n = cross.try_normalize()?;
            (0..3)
                .filter(|&k| plain[tri[k] as usize] <= on_hull)
                .map(|k| {
                    (
                        exit_distance(planes, c.positions[tri[k] as usize], n),
                        tri[k] as usize,
                    )
                })
                .max_by(|x, y| x.0.total_cmp(&y.0).then(y.1.cmp(&x.1)))
                .map(|(depth, v)| (depth, v, Some(n)))
        })
        .reduce_with(|x, y| {
            if y.0 > x.0 || (y.0 == x.0 && y.1 < x.1) {
                y
            } else {
                x
            }
        })
}

/// The outward planes (unit normal, offset) of a hull's facets, slivers left out.
pub fn facet_planes(hull: &Hull) -> Vec<(DVec3, f64)> {
    outward_planes(hull.vertices(), hull.triangles(), hull.centroid())
}

/// How far the ray from `p` along `d` runs before leaving the convex polytope of `planes` (0 if
/// `p` is on or outside its boundary).
pub fn exit_distance(planes: &[(DVec3, f64)], p: DVec3, d: DVec3) -> f64 {
    planes
        .iter()
        .filter_map(|&(n, off)| {
            let along = n.dot(d);
            (along > 1e-12).then(|| (off - n.dot(p)) / along)
        })
        .fold(f64::INFINITY, f64::min)
        .clamp(0.0, f64::MAX)
}

/// The volume of the convex hull of `points`, and the concavity of `points[probe]` against it as
/// [`measure`] takes it: along `normal` if given, else its distance to the hull's surface.
pub fn probe_concavity(
    points: &[DVec3],
    probe: usize,
    normal: Option<DVec3>,
) -> Result<(f64, f64)> {
    let hull = convex_hull_estimate(points)?;
    let at = match normal {
        Some(n) => exit_distance(&facet_planes(&hull), points[probe], n),
        None => hull.surface_distance(points[probe]),
    };
    Ok((hull.volume(), at))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_box_has_no_concavity_and_an_l_has_its_inner_corner() {
        let boxy = crate::acd::component::tests::box_component(DVec3::new(1.0, 2.0, 3.0));
        assert!(measure(&boxy).unwrap().concavity < 1e-9);
        let l = crate::shapes::l_shape();
        let c = Component::from_solid(&l).unwrap();
        let m = measure(&c).unwrap();
        // The inner corner of the L sits below the bridge across the notch: depth 1/√2 along the
        // faces' normals is at least what a unit notch leaves.
        assert!(m.concavity > 0.5, "{}", m.concavity);
    }
}
