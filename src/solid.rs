//! The closed solid that SSS decomposes, made from a real mesh (issue: "real meshes are not
//! closed"): the mesh itself when it is a clean closed surface, the mesh with its small holes
//! filled when that is enough, and otherwise a watertight voxel proxy. Shells inside or touching
//! others (eyes in a head) merge into the solid around them in the proxy; free-floating shells
//! stay separate solids.

use crate::acd::component::Component;
use crate::error::Result;
use crate::mesh::decimate::decimate;
use crate::mesh::denoise::{denoise, DenoiseOptions};
use crate::mesh::pca::principal_frame;
use crate::mesh::perturb::mapped;
use crate::mesh::proxy::{watertight_proxy, ProxyOptions};
use crate::mesh::{topology, Aabb, Mesh, MeshFacts};
use glam::DVec3;
use serde::Serialize;

/// How the solid was made.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
pub enum SolidKind {
    /// The input mesh, already a clean closed surface.
    Exact,
    /// The input mesh with its holes filled (each by a fan around the hole's centroid).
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
    let facts = mesh.facts();
    let small = mesh.triangles().len() <= opts.max_exact_triangles;
    if small && clean(&facts) && closed_shells_apart(mesh) {
        return finish(smoothed(mesh.clone(), opts)?, SolidKind::Exact, true);
    }
    if small && facts.non_manifold_edges == 0 && facts.orientable {
        if let Some((filled, holes)) = fill_holes(mesh, opts.max_hole * mesh.size()) {
            if clean(&filled.facts()) && closed_shells_apart(&filled) {
                return finish(
                    smoothed(filled, opts)?,
                    SolidKind::HolesFilled { holes },
                    true,
                );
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
