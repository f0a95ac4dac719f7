//! The closed solid that SSS decomposes, made from a real mesh (issue: "real meshes are not
//! closed"): the mesh itself when it is a clean closed surface, the mesh with its small holes
//! filled when that is enough, either of these once the shells inside its closed shells (eyes in
//! a head) are left out, and otherwise a watertight voxel proxy. In the proxy, shells inside or
//! touching others merge into the solid around them; free-floating shells stay separate solids.

use crate::acd::component::Component;
use crate::error::Result;
use crate::mesh::decimate::decimate;
use crate::mesh::denoise::{denoise, DenoiseOptions};
use crate::mesh::pca::principal_frame;
use crate::mesh::perturb::mapped;
use crate::mesh::proxy::{watertight_proxy, ProxyOptions};
use crate::mesh::winding::winding_number_of;
use crate::mesh::{topology, Aabb, Mesh, MeshFacts};
use glam::DVec3;
use rayon::prelude::*;
use serde::Serialize;

/// How the solid was made.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
pub enum SolidKind {
    /// The input mesh, already a clean closed surface (but for any shells inside its closed
    /// shells, which are left out).
    Exact,
    /// The input mesh with its holes filled (each by a fan around the hole's centroid), shells
    /// inside its closed shells left out.
    HolesFilled {
        /// Holes filled.
        holes: usize,
    },
    /// A watertight voxel proxy of the input.
    Proxy {
        /// Voxels along the longest side of the bounding box.
        resolution: usize,
    },
}

/// Options for making the solid.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SolidOptions {
    /// A hole whose perimeter is at most this fraction of the bounding-box diagonal is filled.
    pub max_hole: f64,
    /// A closed input with more triangles than this is replaced by the proxy (the decomposition's
    /// cost then depends on the proxy's resolution, not the input's size).
    pub max_exact_triangles: usize,
    /// Options of the proxy.
    pub proxy: ProxyOptions,
    /// The proxy is simplified ([`decimate`]) while every moved vertex stays within this many
    /// voxels of the planes it replaces; 0 keeps the iso-surface as it is.
    pub simplify: f64,
    /// The filter that takes surface noise out of a solid made from the input's own surface (on by
    /// default: flat faces and sharp edges come out exactly, a clean curved surface moves a
    /// little; noise of 0.5% of the diagonal otherwise leaves thin limbs about 70% convex and
    /// they are cut into pieces); `None` leaves the surface as it is. The rig binds the input's
    /// own vertices either way.
    pub denoise: Option<DenoiseOptions>,
}

impl Default for SolidOptions {
    fn default() -> Self {
        SolidOptions {
            max_hole: 0.3,
            max_exact_triangles: 60_000,
            proxy: ProxyOptions::default(),
            simplify: 0.25,
            denoise: Some(DenoiseOptions::default()),
        }
    }
}

/// The solid: a closed, manifold, outward-oriented surface, and its shells as components.
#[derive(Clone, Debug)]
pub struct Solid {
    /// The closed surface (its vertices are the components' origins).
    pub mesh: Mesh,
    /// One component per shell.
    pub shells: Vec<Component>,
    /// How it was made.
    pub kind: SolidKind,
    /// The input mesh's vertices are the first vertices of `mesh` (true unless it is a proxy).
    pub shares_vertices: bool,
}

impl Solid {
    /// A decomposition with one root per shell, not cut yet; concavities are relative to
    /// `diagonal` (the input's bounding-box diagonal, so results do not depend on units).
    pub fn decomposition(&self, diagonal: f64) -> Result<crate::acd::Decomposition> {
        crate::acd::Decomposition::new(self.shells.clone(), diagonal, self.mesh.positions().len())
    }
}

/// Makes the solid of `mesh`.
pub fn solid(mesh: &Mesh, opts: &SolidOptions) -> Result<Solid> {
    if mesh.triangles().len() <= opts.max_exact_triangles {
        if let Some(solid) = closed_as_it_is(mesh, opts, true)? {
            return Ok(solid);
        }
        // Eyes, teeth and a tongue inside a closed head add no volume: without them the surface
        // may be closed as it is (the rig binds them to the nearest solid surface).
        if let Some(body) = without_inner_shells(mesh) {
            if let Some(solid) = closed_as_it_is(&body, opts, false)? {
                return Ok(solid);
            }
        }
    }
    // The voxel lattice is laid along the mesh's principal frame, not the world's axes, so a
    // turned copy of the mesh gets the same proxy, turned (the paper's invariance, §5 Table 2).
    let frame = principal_frame(mesh.positions());
    let local = mapped(mesh, |p| frame.transform_point3(p))?;
    let proxy = watertight_proxy(&local, &opts.proxy)?;
    let bbox = local.bbox();
    let voxel = (bbox.max - bbox.min).max_element() / opts.proxy.resolution as f64;
    let proxy = decimate(&proxy, opts.simplify * voxel)?;
    let back = frame.inverse();
    let proxy = mapped(&proxy, |p| back.transform_point3(p))?;
    finish(
        proxy,
        SolidKind::Proxy {
            resolution: opts.proxy.resolution,
        },
        false,
    )
}

/// The solid of `mesh` itself when it is a clean closed surface whose shells lie apart, or is one
/// once its small holes are filled; `None` otherwise. `shares_vertices`: `mesh`'s vertices are the
/// input's.
fn closed_as_it_is(
    mesh: &Mesh,
    opts: &SolidOptions,
    shares_vertices: bool,
) -> Result<Option<Solid>> {
    let facts = mesh.facts();
    if clean(&facts) && closed_shells_apart(mesh) {
        return finish(
            smoothed(mesh.clone(), opts)?,
            SolidKind::Exact,
            shares_vertices,
        )
        .map(Some);
    }
    if facts.non_manifold_edges == 0 && facts.orientable {
        if let Some((filled, holes)) = fill_holes(mesh, opts.max_hole * mesh.size()) {
            if clean(&filled.facts()) && closed_shells_apart(&filled) {
                let kind = SolidKind::HolesFilled { holes };
                return finish(smoothed(filled, opts)?, kind, shares_vertices).map(Some);
            }
        }
    }
    Ok(None)
}

/// `mesh` with its surface noise filtered out ([`denoise`]) when the options ask for it; the proxy
/// needs no filter, its voxels are coarser than the noise.
fn smoothed(mesh: Mesh, opts: &SolidOptions) -> Result<Mesh> {
    match &opts.denoise {
        Some(filter) => Mesh::new(denoise(&mesh, filter)?, mesh.triangles().to_vec()),
        None => Ok(mesh),
    }
}

fn clean(f: &MeshFacts) -> bool {
    f.closed && f.non_manifold_edges == 0 && f.orientable
}

fn finish(mesh: Mesh, kind: SolidKind, shares_vertices: bool) -> Result<Solid> {
    let shells = split_shells(&mesh)?;
    Ok(Solid {
        mesh,
        shells,
        kind,
        shares_vertices,
    })
}

/// Whether no two shells' bounding boxes overlap: nested or interpenetrating shells (eyes in a
/// head, a belt through a body) need the proxy to become one solid.
fn closed_shells_apart(mesh: &Mesh) -> bool {
    let boxes = shell_boxes(mesh);
    for i in 0..boxes.len() {
        for j in i + 1..boxes.len() {
            let (a, b) = (boxes[i], boxes[j]);
            if a.min.cmple(b.max).all() && b.min.cmple(a.max).all() {
                return false;
            }
        }
    }
    true
}

fn shell_boxes(mesh: &Mesh) -> Vec<Aabb> {
    let edges = mesh.edges();
    let (label, count) = topology::shells(mesh.triangles(), &edges);
    let mut boxes: Vec<Option<Aabb>> = vec![None; count];
    for (t, &s) in label.iter().enumerate() {
        for p in mesh.corners(t) {
            let b = boxes[s as usize].get_or_insert(Aabb { min: p, max: p });
            b.min = b.min.min(p);
            b.max = b.max.max(p);
        }
    }
    boxes.into_iter().flatten().collect()
}

/// Fills every boundary loop with a fan around its centroid if all loops are at most `max`
/// long; returns the filled mesh (the original vertices first) and how many holes were filled.
fn fill_holes(mesh: &Mesh, max: f64) -> Option<(Mesh, usize)> {
    let edges = mesh.edges();
    let loops = topology::boundary_loops(mesh.triangles(), &edges);
    if loops.is_empty() {
        return None;
    }
    let p = mesh.positions();
    let perimeter = |l: &[u32]| {
        (0..l.len())
            .map(|i| p[l[i] as usize].distance(p[l[(i + 1) % l.len()] as usize]))
            .sum::<f64>()
    };
    if loops.iter().any(|l| l.len() < 3 || perimeter(l) > max) {
        return None;
    }
    let mut positions = p.to_vec();
    let mut triangles = mesh.triangles().to_vec();
    for l in &loops {
        let c = positions.len() as u32;
        positions.push(l.iter().map(|&v| p[v as usize]).sum::<DVec3>() / l.len() as f64);
        // Boundary half-edges run a → b in their triangle; the fan runs them b → a.
        for i in 0..l.len() {
            triangles.push([l[(i + 1) % l.len()], l[i], c]);
        }
    }
    let count = loops.len();
    Mesh::new(positions, triangles).ok().map(|m| (m, count))
}

/// `mesh` without the shells that lie inside its closed shells (eyes, teeth, a tongue in a head):
/// a shell goes when at least half of its vertices (of up to [`INNER_SAMPLES`] spread over it) lie
/// inside another shell that is closed and consistently oriented (winding number above ½).
/// `None` when no shell goes, or the mesh has more than [`MAX_INNER_SHELLS`] shells (the test costs
/// samples × the triangles of the closed shells whose boxes hold them).
fn without_inner_shells(mesh: &Mesh) -> Option<Mesh> {
    let (label, count) = topology::shells(mesh.triangles(), &mesh.edges());
    if !(2..=MAX_INNER_SHELLS).contains(&count) {
        return None;
    }
    let mut shells: Vec<Vec<[u32; 3]>> = vec![Vec::new(); count];
    for (tri, &s) in mesh.triangles().iter().zip(&label) {
        shells[s as usize].push(*tri);
    }
    let closed: Vec<bool> = (shells.iter())
        .map(|t| (topology::edges(t).edges.iter()).all(|e| e.triangles == 2 && e.forward == 1))
        .collect();
    let p = mesh.positions();
    // A point outside a closed shell's box has winding number 0 about it: only the shells whose
    // box holds the point are summed over.
    let boxes: Vec<Option<Aabb>> = (shells.iter().zip(&closed))
        .map(|(t, &closed)| {
            closed
                .then(|| Aabb::around(t.iter().flatten().map(|&v| p[v as usize])))
                .flatten()
        })
        .collect();
    let holds =
        |o: usize, q: DVec3| boxes[o].is_some_and(|b| q.cmpge(b.min).all() && q.cmple(b.max).all());
    let inner: Vec<bool> = (0..count)
        .into_par_iter()
        .map(|s| {
            let mut verts: Vec<u32> = shells[s].iter().flatten().copied().collect();
            verts.sort_unstable();
            verts.dedup();
            let step = verts.len().div_ceil(INNER_SAMPLES);
            let sample: Vec<DVec3> = verts.iter().step_by(step).map(|&v| p[v as usize]).collect();
            let inside = |q: DVec3| {
                (0..count).any(|o| {
                    o != s && holds(o, q) && winding_number_of(p, &shells[o], q).abs() > 0.5
                })
            };
            // At least half inside; the count stops as soon as that is settled either way.
            let need = sample.len().div_ceil(2);
            let (mut yes, mut no) = (0, 0);
            for &q in &sample {
                if yes >= need || no > sample.len() - need {
                    break;
                }
                if inside(q) {
                    yes += 1;
                } else {
                    no += 1;
                }
            }
            yes >= need
        })
        .collect();
    if !inner.contains(&true) {
        return None;
    }
    let kept = (0..count)
        .filter(|&s| !inner[s])
        .flat_map(|s| shells[s].iter().copied());
    Mesh::new(p.to_vec(), kept.collect()).ok()
}

/// How many vertices of a shell [`without_inner_shells`] tests.
const INNER_SAMPLES: usize = 32;

/// Above this many shells [`without_inner_shells`] does not look for inner ones.
const MAX_INNER_SHELLS: usize = 64;

/// One component per shell of a closed mesh, origins numbered as the mesh's vertices.
fn split_shells(mesh: &Mesh) -> Result<Vec<Component>> {
    let edges = mesh.edges();
    let (label, count) = topology::shells(mesh.triangles(), &edges);
    let mut local = vec![u32::MAX; mesh.positions().len()];
    let mut shells = vec![Component::default(); count];
    for (t, tri) in mesh.triangles().iter().enumerate() {
        let c = &mut shells[label[t] as usize];
        let mapped = tri.map(|v| {
            if local[v as usize] == u32::MAX {
                local[v as usize] = c.positions.len() as u32;
                c.positions.push(mesh.positions()[v as usize]);
                c.origins.push(v);
            }
            local[v as usize]
        });
        c.triangles.push(mapped);
        c.tags.push(crate::acd::component::SURFACE);
    }
    for c in &mut shells {
        c.check_closed()?;
        if c.volume() < 0.0 {
            c.triangles.iter_mut().for_each(|t| t.swap(1, 2));
        }
    }
    Ok(shells)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::shapes::cuboid;

    /// A unit box with, as shells of their own, a closed small box inside it and an open one (a
    /// box without its top) inside or beside it.
    fn box_with_eyes(open_inside: bool) -> Mesh {
        let (mut p, mut t) = cuboid(DVec3::ZERO, DVec3::ONE);
        let mut add = |(q, s): (Vec<DVec3>, Vec<[u32; 3]>), drop_last: usize| {
            let n = p.len() as u32;
            p.extend(q);
            t.extend(s[..s.len() - drop_last].iter().map(|f| f.map(|v| v + n)));
        };
        add(cuboid(DVec3::splat(0.2), DVec3::splat(0.3)), 0);
        let x = if open_inside { 0.6 } else { 1.5 };
        add(
            cuboid(DVec3::new(x, 0.6, 0.6), DVec3::new(x + 0.1, 0.7, 0.7)),
            2,
        );
        Mesh::new(p, t).unwrap()
    }

    #[test]
    fn shells_inside_a_closed_shell_are_left_out_of_its_solid() {
        let s = solid(&box_with_eyes(true), &SolidOptions::default()).unwrap();
        assert_eq!(s.kind, SolidKind::Exact);
        assert!(
            !s.shares_vertices,
            "the input's vertices are not all the solid's"
        );
        assert_eq!(s.shells.len(), 1);
        assert!((s.shells[0].volume() - 1.0).abs() < 1e-9);
    }

    #[test]
    fn a_shell_outside_stays() {
        // The open box beside the big one is kept (its hole filled); the closed one inside goes.
        let s = solid(&box_with_eyes(false), &SolidOptions::default()).unwrap();
        assert_eq!(s.kind, SolidKind::HolesFilled { holes: 1 });
        assert_eq!(s.shells.len(), 2);
    }
}
