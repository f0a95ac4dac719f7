//! Convex hulls of point sets and the concavity measures the SSS paper builds on.
//!
//! - [`convex_hull`] computes the hull H_C of a component's vertices; it never panics and copes
//!   with flat, collinear, duplicate, nearly coincident, tiny and huge-coordinate input.
//! - [`Hull::surface_distances`] gives the distance of points to the hull surface, hence the
//!   paper's concavity (§3 defines "the concavity of a vertex x of C as the distance from x to the
//!   convex hull surface of C", and concave(C) as the maximum over the vertices) via
//!   [`concavity`].
//! - [`Hull::volume`] and [`convexity`] give Eq. 4 of §4.2, convexity(C) = vol(C) / vol(H_C), and
//!   [`Hull::centroid`] the centre of mass of H_C the principal-axis skeleton starts from (§4.1).
//!
//! # How a hull is computed
//!
//! The points are put in their principal frame (PCA) and whitened into [-1, 1]³ (the hull commutes
//! with affine maps, so this only improves conditioning). With extents r₀ ≥ r₁ ≥ r₂ along the
//! principal axes, the set is
//! - a **point** if r₀ is at the rounding level of the coordinates (64 ulp),
//! - a **segment** if r₁ ≤ [`FLAT_RATIO`] · r₀,
//! - **flat** if r₂ ≤ [`FLAT_RATIO`] · r₀ (the convex polygon is found in f64 in the principal
//!   plane),
//! - otherwise **solid**. The points surely inside the hull of 64 extreme points are dropped
//!   (Akl–Toussaint), then the methods of [`ATTEMPTS`] run in turn until one gives a hull that
//!   checks: our f64 quickhull (`quickhull.rs`), parry's `try_convex_hull` (f32) inside
//!   [`std::panic::catch_unwind`], then both again on points merged (welded) or jittered at
//!   coarser and coarser scales. Each result is matched back to the f64 input points and checked:
//!   closed and consistently outward (Euler's formula, every edge once each way), positive volume,
//!   locally convex within [`Hull::tolerance`], no folded edge, and every input point inside within
//!   the tolerance. [`HullKind::Solid`] records which method succeeded and after how many failures.
//!
//! Parry is not the first method because its f32 arithmetic cannot separate nearly coincident
//! points: on random lattice sets with near-duplicates (noise 1e-10..1e-4 of the extent) up to 3 %
//! of the cases still failed after parry and its jittered retries (a jittered hull folds once it is
//! mapped back to the real points); and its running time grows with points × hull vertices when
//! most points are on the hull (2 s for 100k points on a sphere). Over the 6000 adversarial sets of
//! `adversarial_sweep_long` (`tests.rs`) the f64 quickhull passed on its own in all but about
//! 0.6 % of the cases, parry took over for those, and no set failed.
//!
//! Planes of slivers (triangles less than 1e-6 thick in the whitened frame) are not trusted: they
//! are left out of the convexity check and of the interior distances.
//!
//! Everything is deterministic: the same points give the same hull, bit for bit, on any thread
//! count. A panic inside parry (caught) still prints its message through the panic hook.

mod check;
mod exterior;
mod frame;
mod order;
mod planar;
mod planes;
mod quickhull;
mod solid;

use crate::error::{Error, Result};
#[cfg(test)]
use exterior::point_triangle_distance;
use exterior::{closest_point_on_segment, TriangleBvh};
use frame::Frame;
use glam::DVec3;
use planes::PlaneTree;
use rayon::prelude::*;
pub use solid::{SolidMethod, ATTEMPTS};
use std::sync::OnceLock;

/// Principal extents at or below this fraction of the largest one count as zero: a set whose
/// second extent is this thin is a segment, whose third extent is this thin is flat.
pub const FLAT_RATIO: f64 = 1e-7;

/// The tolerance of a solid hull, as a fraction of the largest extent, before the displacement of
/// the method ([`SolidMethod::displacement`]) is added. Parry computes in f32 on the whitened
/// points, so a point within about 1e-7 of the extent of a facet may be taken as inside or outside;
/// this leaves a margin of ten (the f64 quickhull is far more precise).
pub const SOLID_TOLERANCE: f64 = 1e-6;

/// Coordinates beyond this magnitude are refused (their squares would overflow).
const MAX_COORDINATE: f64 = 1e150;

/// Which kind of hull a point set has, and how it was found.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum HullKind {
    /// A full-dimensional polytope: [`Hull::triangles`] are a closed, outward, convex surface.
    Solid {
        /// The method that gave the hull.
        method: SolidMethod,
        /// How many methods of [`ATTEMPTS`] failed before it (an error, a panic in parry, or a
        /// result that did not check); 0 normally.
        retries: u32,
    },
    /// A flat set: the vertices are the convex polygon (counter-clockwise about its normal) and the
    /// triangles a fan over it, once on each side, so the surface is closed (a flattened pillow,
    /// non-manifold along the fan's diagonals) and of volume 0.
    Flat,
    /// A collinear set: the two end points as vertices, no triangles.
    Segment,
    /// Coincident points: one vertex, no triangles.
    Point,
}

/// The convex hull of a point set: vertices (input points, f64), outward triangles, measures and
/// the queries the SSS concavity needs.
#[derive(Clone, Debug)]
pub struct Hull {
    vertices: Vec<DVec3>,
    sources: Vec<u32>,
    triangles: Vec<[u32; 3]>,
    kind: HullKind,
    tolerance: f64,
    volume: f64,
    area: f64,
    centroid: DVec3,
    planes: PlaneTree,
    /// The principal frame of the input points.
    frame: Frame,
    bvh: OnceLock<TriangleBvh>,
}

/// The convex hull of `points` (see the module documentation for the method and the degenerate
/// cases). Errors: no points ([`Error::InvalidInput`]); a non-finite coordinate or one beyond 1e150
/// ([`Error::BadGeometry`]); every attempt of parry failing ([`Error::Internal`], not expected).
pub fn convex_hull(points: &[DVec3]) -> Result<Hull> {
    hull_of(points, Check::Full)
}

/// [`convex_hull`] without the final check that every input point lies inside the result (about
/// a fifth of the time). For estimates, such as scoring many candidate cuts, where a rare bad hull
/// costs a worse choice and not a wrong result; the hulls that results are made of use
/// [`convex_hull`].
pub fn convex_hull_estimate(points: &[DVec3]) -> Result<Hull> {
    hull_of(points, Check::ShapeOnly)
}

/// How much of a solid hull is checked before it is accepted.
#[derive(Clone, Copy, PartialEq, Eq)]
enum Check {
    /// Closed, convex, unfolded, positive volume, and holding every input point.
    Full,
    /// All but holding every input point.
    ShapeOnly,
}

fn hull_of(points: &[DVec3], check: Check) -> Result<Hull> {
    check_input(points)?;
    let frame = Frame::of(points);
    let max_abs = points
        .iter()
        .fold(0.0f64, |m, p| m.max(p.abs().max_element()));
    let rounding = 64.0 * f64::EPSILON * max_abs;
    let size = frame.size();
    if size <= rounding {
        return Ok(Hull::point(points, &frame, rounding));
    }
    if frame.range[1] <= FLAT_RATIO * size {
        return Ok(Hull::segment(points, &frame, rounding));
    }
    if frame.range[2] <= FLAT_RATIO * size {
        return Ok(Hull::flat(points, &frame, rounding));
    }
    Hull::solid(points, &frame, rounding, check)
}

fn check_input(points: &[DVec3]) -> Result<()> {
    if points.is_empty() {
        return Err(Error::InvalidInput("the convex hull of no points".into()));
    }
    match points
        .iter()
        .position(|p| !p.is_finite() || p.abs().max_element() > MAX_COORDINATE)
    {
        Some(i) => Err(Error::BadGeometry(format!(
            "point {i} = {} is not finite or beyond {MAX_COORDINATE:e}",
            points[i]
        ))),
        None => Ok(()),
    }
}

impl Hull {
    fn point(points: &[DVec3], frame: &Frame, rounding: f64) -> Hull {
        let tol = 2.0 * frame.size() + rounding;
        Hull::degenerate(points, vec![0], Vec::new(), HullKind::Point, tol, frame)
    }

    fn segment(points: &[DVec3], frame: &Frame, rounding: f64) -> Hull {
        let (a, b) = planar::segment(points, frame);
        let r = frame.range;
        let tol = 2.0 * (r[1] + r[2]) + 1e-9 * r[0] + rounding;
        Hull::degenerate(
            points,
            vec![a, b],
            Vec::new(),
            HullKind::Segment,
            tol,
            frame,
        )
    }

    fn flat(points: &[DVec3], frame: &Frame, rounding: f64) -> Hull {
        let polygon = planar::polygon(points, frame);
        if polygon.len() < 3 {
            return Hull::segment(points, frame, rounding);
        }
        let k = polygon.len() as u32;
        let triangles = (1..k - 1)
            .flat_map(|i| [[0, i, i + 1], [0, i + 1, i]])
            .collect();
        let tol = frame.range[2] + 1e-9 * frame.size() + rounding;
        Hull::degenerate(points, polygon, triangles, HullKind::Flat, tol, frame)
    }

    fn degenerate(
        points: &[DVec3],
        sources: Vec<u32>,
        triangles: Vec<[u32; 3]>,
        kind: HullKind,
        tolerance: f64,
        frame: &Frame,
    ) -> Hull {
        let vertices: Vec<DVec3> = sources.iter().map(|&i| points[i as usize]).collect();
        let area = triangles.iter().map(|t| triangle_area(&vertices, t)).sum();
        let centroid = match kind {
            HullKind::Flat => polygon_centroid(&vertices),
            _ => vertices.iter().sum::<DVec3>() / vertices.len() as f64,
        };
        Hull {
            planes: PlaneTree::new(&[], &[], &[], centroid),
            frame: *frame,
            vertices,
            sources,
            triangles,
            kind,
            tolerance,
            volume: 0.0,
            area,
            centroid,
            bvh: OnceLock::new(),
        }
    }

    fn solid(points: &[DVec3], frame: &Frame, rounding: f64, check: Check) -> Result<Hull> {
        let prepared = solid::Prepared::new(points, frame);
        let survivors: Vec<DVec3> = prepared
            .survivors
            .iter()
            .map(|&i| points[i as usize])
            .collect();
        let mut failures = Vec::new();
        for (attempt, &method) in ATTEMPTS.iter().enumerate() {
            let Some(candidate) = prepared.attempt(method) else {
                failures.push(format!("{method:?} failed"));
                continue;
            };
            let kind = HullKind::Solid {
                method,
                retries: attempt as u32,
            };
            let tol = (SOLID_TOLERANCE + method.displacement()) * frame.size() + rounding;
            let hull = Hull::from_candidate(points, candidate, kind, tol, frame);
            match hull.check_solid().and_then(|()| match check {
                Check::Full => hull.check_contains(&survivors),
                Check::ShapeOnly => Ok(()),
            }) {
                Ok(()) => return Ok(hull),
                Err(e) => failures.push(format!("{method:?}: {e}")),
            }
        }
        Err(Error::Internal(format!(
            "convex hull of {} points failed: {}",
            points.len(),
            failures.join("; ")
        )))
    }

    fn from_candidate(
        points: &[DVec3],
        candidate: solid::Candidate,
        kind: HullKind,
        tolerance: f64,
        frame: &Frame,
    ) -> Hull {
        let sources = candidate.vertices;
        let vertices: Vec<DVec3> = sources.iter().map(|&i| points[i as usize]).collect();
        let mut triangles = candidate.triangles;
        if check::signed_volume(&vertices, &triangles) < 0.0 {
            triangles.iter_mut().for_each(|t| t.swap(1, 2));
        }
        let (volume, centroid) = solid_moments(&vertices, &triangles);
        let area = triangles.iter().map(|t| triangle_area(&vertices, t)).sum();
        let normals = check::facet_normals(&vertices, &triangles, |p| frame.whiten(p));
        Hull {
            planes: PlaneTree::new(&vertices, &triangles, &normals, centroid),
            frame: *frame,
            vertices,
            sources,
            triangles,
            kind,
            tolerance,
            volume,
            area,
            centroid,
            bvh: OnceLock::new(),
        }
    }

    /// The hull's vertices: input points, in f64.
    pub fn vertices(&self) -> &[DVec3] {
        &self.vertices
    }

    /// For each hull vertex, the index of the input point it is.
    pub fn source_indices(&self) -> &[u32] {
        &self.sources
    }

    /// The triangles, as indices into [`Hull::vertices`], counter-clockwise seen from outside (see
    /// [`HullKind`] for the flat, segment and point cases).
    pub fn triangles(&self) -> &[[u32; 3]] {
        &self.triangles
    }

    /// What kind of hull this is and how it was found.
    pub fn kind(&self) -> HullKind {
        self.kind
    }

    /// The dimension of the hull: 3 (solid), 2 (flat), 1 (segment) or 0 (point).
    pub fn dimension(&self) -> usize {
        match self.kind {
            HullKind::Solid { .. } => 3,
            HullKind::Flat => 2,
            HullKind::Segment => 1,
            HullKind::Point => 0,
        }
    }

    /// The absolute distance within which every input point is inside the hull (checked for solid
    /// hulls, guaranteed by construction for the others): [`SOLID_TOLERANCE`] of the largest extent
    /// (more after jittered retries) for a solid hull, the thickness of the set for flat and
    /// collinear ones.
    pub fn tolerance(&self) -> f64 {
        self.tolerance
    }

    /// The volume of the hull (divergence theorem over its triangles); 0 unless solid.
    pub fn volume(&self) -> f64 {
        self.volume
    }

    /// The surface area: the sum of the triangle areas (twice the polygon's area for a flat hull, as
    /// the limit of a thin slab; 0 for a segment or a point).
    pub fn area(&self) -> f64 {
        self.area
    }

    /// The centre of mass of the solid hull (of uniform density); for a flat hull the centroid of
    /// the polygon's area, for a segment its middle, for a point the point. The paper's §4.1 places
    /// the principal axis PA(H_C) through this point.
    pub fn centroid(&self) -> DVec3 {
        self.centroid
    }

    /// Whether `p` lies in the hull, allowing [`Hull::tolerance`].
    pub fn contains(&self, p: DVec3) -> bool {
        match self.kind {
            HullKind::Solid { .. } => self
                .planes
                .nearest(p)
                .is_some_and(|(d, _)| d >= -self.tolerance),
            _ => self.surface_distance(p) <= self.tolerance,
        }
    }

    /// The Euclidean distance from `p` to the hull's surface (unsigned, for points inside or
    /// outside; for a flat, segment or point hull, the distance to that set). NaN if `p` is not
    /// finite.
    ///
    /// For a solid hull, let d be the least signed distance from `p` to a facet plane (positive
    /// inside; found with a cone tree over the facet normals, see `planes.rs`). Inside, the distance
    /// is d exactly. Outside by at most [`Hull::tolerance`] (points the hull
    /// [contains](Hull::contains), such as its own vertices up to rounding) it is |d|, the largest
    /// plane violation, a lower bound exact near a facet. Farther outside, parry's BVH finds a
    /// nearest triangle in f32 and a descent over neighbouring triangles in f64 the nearest one.
    pub fn surface_distance(&self, p: DVec3) -> f64 {
        if !p.is_finite() {
            return f64::NAN;
        }
        match self.kind {
            HullKind::Solid { .. } => match self.planes.nearest(p) {
                Some((d, _)) if d >= -self.tolerance => d.abs(),
                _ => self.exterior_distance(p),
            },
            HullKind::Flat => self.exterior_distance(p),
            HullKind::Segment => {
                let [a, b] = [self.vertices[0], self.vertices[1]];
                (closest_point_on_segment(p, a, b) - p).length()
            }
            HullKind::Point => (self.vertices[0] - p).length(),
        }
    }

    /// [`Hull::surface_distance`] of every point, in parallel (queries run in Morton order of the
    /// points, for cache locality; the result is in input order).
    pub fn surface_distances(&self, points: &[DVec3]) -> Vec<f64> {
        let order = order::coherent_order(points);
        let sorted: Vec<f64> = order
            .par_iter()
            .with_min_len(256)
            .map(|&i| self.surface_distance(points[i as usize]))
            .collect();
        let mut out = vec![0.0; points.len()];
        for (&i, d) in order.iter().zip(sorted) {
            out[i as usize] = d;
        }
        out
    }

    /// The distance to the nearest triangle, found by the BVH.
    fn exterior_distance(&self, p: DVec3) -> f64 {
        let bvh = self.bvh.get_or_init(|| {
            let (origin, scale) = (self.frame.origin, self.frame.size());
            TriangleBvh::new(&self.vertices, &self.triangles, origin, scale)
        });
        bvh.distance(p, &self.vertices, &self.triangles)
    }

    /// Checks that the hull is what [`HullKind`] says (for a solid hull: closed, consistently
    /// outward, locally convex within the tolerance and of positive volume) and that every one of
    /// `points` is inside within [`Hull::tolerance`]. The error names the first failure.
    pub fn validate(&self, points: &[DVec3]) -> Result<()> {
        let structure = match self.kind {
            HullKind::Solid { .. } => self.check_solid(),
            HullKind::Flat => self.check_flat(),
            HullKind::Segment | HullKind::Point => Ok(()),
        };
        structure
            .and_then(|()| self.check_contains(points))
            .map_err(|e| Error::Internal(format!("Hull::validate: {e}")))
    }

    fn check_solid(&self) -> std::result::Result<(), String> {
        let twin = check::twins(&self.triangles, self.vertices.len())?;
        let normals =
            check::facet_normals(&self.vertices, &self.triangles, |p| self.frame.whiten(p));
        check::locally_convex(
            &self.vertices,
            &self.triangles,
            &normals,
            &twin,
            self.tolerance,
        )?;
        let whitened: Vec<DVec3> = self
            .vertices
            .iter()
            .map(|&p| self.frame.whiten(p))
            .collect();
        check::no_folds(&whitened, &self.triangles, &twin)?;
        if self.volume.is_nan() || self.volume <= 0.0 {
            return Err(format!("the volume {} is not positive", self.volume));
        }
        Ok(())
    }

    /// Checks the polygon of a flat hull: counter-clockwise and convex (each vertex at most the
    /// tolerance right of the line through the two before it), in the principal plane it was found
    /// in.
    fn check_flat(&self) -> std::result::Result<(), String> {
        let k = self.vertices.len();
        if k < 3 || self.triangles.len() != 2 * (k - 2) {
            return Err(format!(
                "a flat hull of {k} vertices and {} triangles",
                self.triangles.len()
            ));
        }
        let local: Vec<glam::DVec2> = self
            .vertices
            .iter()
            .map(|&p| self.frame.local(p).truncate())
            .collect();
        for i in 0..k {
            let [a, b, c] = [0, 1, 2].map(|j| local[(i + j) % k]);
            let left = (b - a).normalize_or_zero().perp_dot(c - b);
            if left.is_nan() || left < -self.tolerance {
                return Err(format!(
                    "the polygon turns the wrong way at vertex {}",
                    (i + 1) % k
                ));
            }
        }
        Ok(())
    }

    fn check_contains(&self, points: &[DVec3]) -> std::result::Result<(), String> {
        let outside = order::coherent_order(points)
            .par_iter()
            .with_min_len(256)
            .filter(|&&i| !self.contains(points[i as usize]))
            .min()
            .map(|&i| i as usize);
        match outside {
            Some(i) => Err(format!(
                "point {i} = {} is {:e} outside (tolerance {:e})",
                points[i],
                self.surface_distance(points[i]),
                self.tolerance
            )),
            None => Ok(()),
        }
    }
}

fn triangle_area(vertices: &[DVec3], t: &[u32; 3]) -> f64 {
    let [a, b, c] = t.map(|v| vertices[v as usize]);
    0.5 * (b - a).cross(c - a).length()
}

/// The volume and centre of mass of the solid bounded by outward `triangles`: the tetrahedra
/// joining each triangle to the first vertex r, of signed volume Vₜ and centroid (r + a + b + c)/4.
fn solid_moments(vertices: &[DVec3], triangles: &[[u32; 3]]) -> (f64, DVec3) {
    let r = vertices[0];
    let (six_volume, weighted) = triangles.iter().fold((0.0, DVec3::ZERO), |(v, m), t| {
        let [a, b, c] = t.map(|i| vertices[i as usize] - r);
        let w = a.dot(b.cross(c));
        (v + w, m + (a + b + c) * w)
    });
    let centroid = if six_volume > 0.0 {
        r + weighted / (4.0 * six_volume)
    } else {
        vertices.iter().sum::<DVec3>() / vertices.len() as f64
    };
    (six_volume / 6.0, centroid)
}

/// The centroid of the area of a convex polygon (a fan of triangles from the first vertex).
fn polygon_centroid(vertices: &[DVec3]) -> DVec3 {
    let r = vertices[0];
    let (area, moment) = vertices[1..]
        .windows(2)
        .fold((0.0, DVec3::ZERO), |(s, m), w| {
            let a = 0.5 * (w[0] - r).cross(w[1] - r).length();
            (s + a, m + (r + w[0] + w[1]) * (a / 3.0))
        });
    if area > 0.0 {
        moment / area
    } else {
        vertices.iter().sum::<DVec3>() / vertices.len() as f64
    }
}

/// The concavity measures of a component's vertices against its hull (paper §3).
#[derive(Clone, Debug, PartialEq)]
pub struct Concavity {
    /// concave(x) for every vertex x: its distance to the hull surface ([`Hull::surface_distance`]).
    pub values: Vec<f64>,
    /// concave(C) = maxₓ concave(x) (0 for no vertices; NaN values are ignored).
    pub max: f64,
    /// The vertex attaining the maximum (the lowest index among ties): the most concave feature,
    /// where ACD cuts (paper §3); `None` when there are no finite values.
    pub knot: Option<usize>,
}

/// The concavity of every point against `hull` and the maximum with its argmax (paper §3 defines
/// "the concavity of a vertex x of C as the distance from x to the convex hull surface of C and the
/// concavity of C as the maximum concavity of its vertices").
pub fn concavity(points: &[DVec3], hull: &Hull) -> Concavity {
    let values = hull.surface_distances(points);
    let mut knot = None;
    let mut max = 0.0;
    for (i, &v) in values.iter().enumerate() {
        if !v.is_nan() && (knot.is_none() || v > max) {
            knot = Some(i);
            max = v;
        }
    }
    Concavity { values, max, knot }
}

/// The convexity of a component of volume `component_volume` with hull `hull`, paper §4.2 Eq. 4:
/// convexity(C) = vol(C) / vol(H_C). `None` if the hull has no volume.
pub fn convexity(component_volume: f64, hull: &Hull) -> Option<f64> {
    (hull.volume() > 0.0).then(|| component_volume / hull.volume())
}

/// The signed volume enclosed by a closed triangle mesh (divergence theorem: the sum of the signed
/// volumes of the tetrahedra joining each triangle to a reference point, here the first triangle's
/// first corner); positive when the triangles wind counter-clockwise seen from outside. Only
/// meaningful for a closed, consistently oriented mesh. Errors if a corner is out of range.
pub fn mesh_volume(positions: &[DVec3], triangles: &[[u32; 3]]) -> Result<f64> {
    if let Some(t) = triangles
        .iter()
        .find(|t| t.iter().any(|&v| v as usize >= positions.len()))
    {
        return Err(Error::InvalidInput(format!(
            "triangle {t:?} has a corner beyond {} positions",
            positions.len()
        )));
    }
    let Some(first) = triangles.first() else {
        return Ok(0.0);
    };
    let r = positions[first[0] as usize];
    let six: f64 = triangles
        .iter()
        .map(|t| {
            let [a, b, c] = t.map(|v| positions[v as usize] - r);
            a.dot(b.cross(c))
        })
        .sum();
    Ok(six / 6.0)
}

#[cfg(test)]
mod tests;
