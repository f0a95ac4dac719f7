//! The mesh model: one welded triangle mesh for the whole character, with a map back to every
//! original vertex, and the facts about its surface (shells, holes, genus, volume).
//!
//! The paper (§3) works on a polyhedron P given by its boundary ∂P; this is ∂P.

pub mod decimate;
pub mod denoise;
pub mod geodesic;
pub mod geometry;
pub mod isosurface;
pub mod nearest;
pub mod pca;
pub mod perturb;
pub mod proxy;
pub mod stump;
pub mod topology;
pub mod weld;
pub mod winding;
pub mod zip;

use crate::error::{Error, Result};
use glam::DVec3;
use serde::Serialize;
pub use topology::{Edge, Edges, VertexTriangles};
pub use weld::{DEFAULT_WELD_TOLERANCE, UNUSED};

/// An axis-aligned bounding box.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Aabb {
    /// The smallest corner.
    pub min: DVec3,
    /// The largest corner.
    pub max: DVec3,
}

impl Aabb {
    /// The box around `points`, or `None` if there are none.
    pub fn around(points: impl IntoIterator<Item = DVec3>) -> Option<Aabb> {
        let mut it = points.into_iter();
        let first = it.next()?;
        Some(it.fold(
            Aabb {
                min: first,
                max: first,
            },
            |b, p| Aabb {
                min: b.min.min(p),
                max: b.max.max(p),
            },
        ))
    }

    /// The length of the diagonal.
    pub fn diagonal(&self) -> f64 {
        (self.max - self.min).length()
    }

    /// The centre.
    pub fn center(&self) -> DVec3 {
        (self.min + self.max) * 0.5
    }
}

/// A triangle mesh with welded vertices and a map from the original (unwelded) vertices to them.
///
/// Invariants (checked by [`Mesh::validate`]): positions are finite; every triangle has three
/// distinct in-range corners; every vertex is used by some triangle; every original vertex maps to a
/// vertex or to [`UNUSED`].
#[derive(Clone, Debug)]
pub struct Mesh {
    positions: Vec<DVec3>,
    triangles: Vec<[u32; 3]>,
    original_to_welded: Vec<u32>,
}

impl Mesh {
    /// A mesh from positions and triangles as given, without welding. Triangles with a repeated
    /// corner are dropped and unused vertices removed; the original vertices are the given ones.
    pub fn new(positions: Vec<DVec3>, triangles: Vec<[u32; 3]>) -> Result<Mesh> {
        let identity = (0..positions.len() as u32).collect();
        Mesh::build(positions, triangles, identity)
    }

    /// Welds `positions` (the original vertices) by position and builds the mesh of `triangles`
    /// (indices into `positions`). Vertices closer than `tolerance` times the bounding-box diagonal
    /// become one, so copies made at UV or normal seams join the surface again.
    pub fn welded(positions: &[DVec3], triangles: &[[u32; 3]], tolerance: f64) -> Result<Mesh> {
        check_positions(positions)?;
        let used = triangles.iter().flatten().map(|&v| v as usize);
        let bbox = Aabb::around(used.filter_map(|v| positions.get(v).copied()))
            .ok_or_else(|| Error::NoGeometry("the mesh has no triangles".into()))?;
        let (welded, map) = weld::weld_positions(positions, tolerance * bbox.diagonal());
        let tris = triangles
            .iter()
            .map(|t| index_tri(t, &map, positions.len()))
            .collect::<Result<Vec<_>>>()?;
        Mesh::build(welded, tris, map)
    }

    /// Drops degenerate triangles and unused vertices, remapping `to_vertex` (original → vertex).
    fn build(positions: Vec<DVec3>, triangles: Vec<[u32; 3]>, to_vertex: Vec<u32>) -> Result<Mesh> {
        check_positions(&positions)?;
        let n = positions.len();
        let mut triangles: Vec<[u32; 3]> = triangles
            .into_iter()
            .map(|t| {
                if t.iter().any(|&v| v as usize >= n) {
                    Err(Error::InvalidInput(format!(
                        "triangle {t:?} has a corner beyond {n} vertices"
                    )))
                } else {
                    Ok(t)
                }
            })
            .filter(|t| {
                t.as_ref()
                    .map_or(true, |t| t[0] != t[1] && t[1] != t[2] && t[0] != t[2])
            })
            .collect::<Result<_>>()?;
        if triangles.is_empty() {
            return Err(Error::NoGeometry(
                "every triangle is degenerate or there are none".into(),
            ));
        }
        let mut new_index = vec![UNUSED; n];
        let mut kept = Vec::new();
        for t in &mut triangles {
            for v in t.iter_mut() {
                if new_index[*v as usize] == UNUSED {
                    new_index[*v as usize] = kept.len() as u32;
                    kept.push(positions[*v as usize]);
                }
                *v = new_index[*v as usize];
            }
        }
        let original_to_welded = to_vertex
            .into_iter()
            .map(|v| {
                if v == UNUSED {
                    UNUSED
                } else {
                    new_index[v as usize]
                }
            })
            .collect();
        Ok(Mesh {
            positions: kept,
            triangles,
            original_to_welded,
        })
    }

    /// The vertex positions.
    pub fn positions(&self) -> &[DVec3] {
        &self.positions
    }

    /// The triangles, as indices into [`Mesh::positions`].
    pub fn triangles(&self) -> &[[u32; 3]] {
        &self.triangles
    }

    /// For each original vertex, its welded vertex or [`UNUSED`].
    pub fn original_to_welded(&self) -> &[u32] {
        &self.original_to_welded
    }

    /// The three corner positions of triangle `t`.
    pub fn corners(&self, t: usize) -> [DVec3; 3] {
        self.triangles[t].map(|v| self.positions[v as usize])
    }

    /// The bounding box of the vertices.
    pub fn bbox(&self) -> Aabb {
        Aabb::around(self.positions.iter().copied()).expect("a mesh has at least one triangle")
    }

    /// The mesh's size: the diagonal of its box aligned with its principal directions. Unlike the
    /// axis-aligned diagonal it does not change when the mesh is rotated, so every length sssrig
    /// makes relative to it (concavity, link and bone lengths) turns with the mesh.
    pub fn size(&self) -> f64 {
        pca::oriented_diagonal(&self.positions)
    }

    /// The edges with their triangle counts (O(n log n)).
    pub fn edges(&self) -> Edges {
        topology::edges(&self.triangles)
    }

    /// The triangles around each vertex (O(n)).
    pub fn vertex_triangles(&self) -> VertexTriangles {
        VertexTriangles::new(self.positions.len(), &self.triangles)
    }

    /// The facts `sssrig inspect` prints: counts, shells, holes, genus and volume.
    pub fn facts(&self) -> MeshFacts {
        MeshFacts::of(self)
    }

    /// Checks the invariants listed on [`Mesh`]; an error names the first one broken.
    pub fn validate(&self) -> Result<()> {
        let fail = |m: String| Err(Error::Internal(format!("Mesh::validate: {m}")));
        let n = self.positions.len();
        if let Some(p) = self.positions.iter().find(|p| !p.is_finite()) {
            return fail(format!("non-finite position {p}"));
        }
        let mut used = vec![false; n];
        for (i, t) in self.triangles.iter().enumerate() {
            if t.iter().any(|&v| v as usize >= n) || t[0] == t[1] || t[1] == t[2] || t[0] == t[2] {
                return fail(format!(
                    "triangle {i} = {t:?} is out of range or degenerate"
                ));
            }
            t.iter().for_each(|&v| used[v as usize] = true);
        }
        if let Some(v) = used.iter().position(|u| !u) {
            return fail(format!("vertex {v} is used by no triangle"));
        }
        if let Some(o) = self
            .original_to_welded
            .iter()
            .position(|&w| w != UNUSED && w as usize >= n)
        {
            return fail(format!("original vertex {o} maps beyond the vertices"));
        }
        Ok(())
    }
}

fn check_positions(positions: &[DVec3]) -> Result<()> {
    match positions.iter().position(|p| !p.is_finite()) {
        Some(i) => Err(Error::BadGeometry(format!(
            "vertex {i} has a non-finite position {}",
            positions[i]
        ))),
        None => Ok(()),
    }
}

fn index_tri(t: &[u32; 3], map: &[u32], n: usize) -> Result<[u32; 3]> {
    let mut out = [0; 3];
    for k in 0..3 {
        let v = t[k] as usize;
        if v >= n {
            return Err(Error::InvalidInput(format!(
                "triangle corner {v} is beyond {n} vertices"
            )));
        }
        out[k] = map[v];
    }
    Ok(out)
}

/// The facts about one shell (a piece of surface connected across edges).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ShellFacts {
    /// Triangles in the shell.
    pub triangles: usize,
    /// Vertices in the shell.
    pub vertices: usize,
    /// Every edge of the shell has exactly two triangles.
    pub closed: bool,
    /// Genus from the Euler characteristic V − E + F = 2 − 2g, for a closed orientable shell.
    pub genus: Option<u32>,
    /// Enclosed volume (divergence theorem over the consistently oriented triangles), if closed.
    pub volume: Option<f64>,
}

/// The facts about a whole mesh, as `sssrig inspect` prints them.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct MeshFacts {
    /// Welded vertices.
    pub vertices: usize,
    /// Triangles (degenerate ones dropped).
    pub triangles: usize,
    /// Original (unwelded) vertices, as the file stores them.
    pub original_vertices: usize,
    /// Connected shells (triangles joined across edges).
    pub shells: usize,
    /// Holes: cycles of boundary edges.
    pub boundary_loops: usize,
    /// Edges shared by more than two triangles.
    pub non_manifold_edges: usize,
    /// Every shell is closed.
    pub closed: bool,
    /// The triangles can be oriented consistently.
    pub orientable: bool,
    /// Sum of the genus of the closed shells; `None` if no shell is closed.
    pub genus: Option<u32>,
    /// The bounding box.
    pub bbox: Aabb,
    /// Sum of the closed shells' volumes, if the whole mesh is closed.
    pub volume: Option<f64>,
    /// Each shell, in order of its first triangle.
    pub shell_list: Vec<ShellFacts>,
}

impl MeshFacts {
    fn of(mesh: &Mesh) -> MeshFacts {
        let edges = mesh.edges();
        let tris = mesh.triangles();
        let (shell_of, shell_count) = topology::shells(tris, &edges);
        let (flip, conflicts) = topology::orientation(tris, &edges);
        let mut shells = vec![ShellAccumulator::default(); shell_count];
        for (t, tri) in tris.iter().enumerate() {
            let s = &mut shells[shell_of[t] as usize];
            s.triangles += 1;
            let [a, b, c] = mesh.corners(t);
            let v = a.dot(b.cross(c)) / 6.0;
            s.volume += if flip[t] { -v } else { v };
            tri.iter().for_each(|&v| s.vertices.push(v));
        }
        for e in &edges.edges {
            let s = &mut shells[shell_of[e.first_triangle as usize] as usize];
            s.edges += 1;
            s.open |= e.triangles != 2;
        }
        for &t in &conflicts {
            shells[shell_of[t as usize] as usize].non_orientable = true;
        }
        let orientable = conflicts.is_empty();
        let shell_list: Vec<ShellFacts> =
            shells.into_iter().map(ShellAccumulator::finish).collect();
        let closed = shell_list.iter().all(|s| s.closed);
        let genus = shell_list
            .iter()
            .filter_map(|s| s.genus)
            .fold(None, |acc: Option<u32>, g| Some(acc.unwrap_or(0) + g));
        MeshFacts {
            vertices: mesh.positions().len(),
            triangles: tris.len(),
            original_vertices: mesh.original_to_welded().len(),
            shells: shell_count,
            boundary_loops: topology::boundary_loops(tris, &edges).len(),
            non_manifold_edges: edges.edges.iter().filter(|e| e.triangles > 2).count(),
            closed,
            orientable,
            genus,
            bbox: mesh.bbox(),
            volume: closed.then(|| shell_list.iter().filter_map(|s| s.volume).sum()),
            shell_list,
        }
    }
}

#[derive(Clone, Default)]
struct ShellAccumulator {
    triangles: usize,
    edges: usize,
    vertices: Vec<u32>,
    open: bool,
    non_orientable: bool,
    volume: f64,
}

impl ShellAccumulator {
    fn finish(mut self) -> ShellFacts {
        let orientable = !self.non_orientable;
        self.vertices.sort_unstable();
        self.vertices.dedup();
        let closed = !self.open;
        let euler = self.vertices.len() as i64 - self.edges as i64 + self.triangles as i64;
        let genus = (closed && orientable && euler <= 2 && euler % 2 == 0)
            .then(|| ((2 - euler) / 2) as u32);
        ShellFacts {
            triangles: self.triangles,
            vertices: self.vertices.len(),
            closed,
            genus,
            volume: (closed && orientable).then(|| self.volume.abs()),
        }
    }
}

/// The facts as a few lines of text, for `sssrig inspect`.
pub fn facts_text(f: &MeshFacts) -> String {
    let opt = |v: Option<String>| v.unwrap_or_else(|| "-".into());
    let [x0, y0, z0] = f.bbox.min.to_array();
    let [x1, y1, z1] = f.bbox.max.to_array();
    format!(
        "vertices            {} (welded from {})\n\
         triangles           {}\n\
         shells              {}\n\
         boundary loops      {}\n\
         non-manifold edges  {}\n\
         closed              {}\n\
         genus               {}\n\
         volume              {}\n\
         bbox                [{x0:.6}, {y0:.6}, {z0:.6}] .. [{x1:.6}, {y1:.6}, {z1:.6}]\n",
        f.vertices,
        f.original_vertices,
        f.triangles,
        f.shells,
        f.boundary_loops,
        f.non_manifold_edges,
        if f.closed { "yes" } else { "no" },
        opt(f.genus.map(|g| g.to_string())),
        opt(f.volume.map(|v| format!("{v:.6}"))),
    )
}
