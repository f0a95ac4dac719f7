//! A component of a decomposition: a closed triangle mesh that remembers which of its triangles are
//! caps of openings and which vertices come from the solid being decomposed.

use crate::error::{Error, Result};
use crate::mesh::topology;
use crate::mesh::Mesh;
use glam::DVec3;

/// Tag of a triangle that belongs to the surface of the solid (not to a cap).
pub const SURFACE: u32 = u32::MAX;

/// Marks a vertex created by a cut (it is no vertex of the solid).
pub const NO_ORIGIN: u32 = u32::MAX;

/// A closed, oriented triangle mesh: a piece of the solid (paper §3, a C_i of D(P)).
///
/// Each triangle carries a tag: [`SURFACE`], or the id of the opening whose cap it belongs to. Each
/// vertex carries its origin: its index in the solid, or [`NO_ORIGIN`] for points made by cuts.
#[derive(Clone, Debug, Default)]
pub struct Component {
    /// Vertex positions.
    pub positions: Vec<DVec3>,
    /// Outward-oriented triangles.
    pub triangles: Vec<[u32; 3]>,
    /// Per triangle: [`SURFACE`] or an opening id.
    pub tags: Vec<u32>,
    /// Per vertex: the solid's vertex it is, or [`NO_ORIGIN`].
    pub origins: Vec<u32>,
}

impl Component {
    /// The whole solid as one component: every triangle is surface, every vertex its own origin.
    ///
    /// Fails unless the mesh is closed, manifold and consistently oriented, and orients it outward
    /// (positive volume).
    pub fn from_solid(mesh: &Mesh) -> Result<Component> {
        let mut c = Component {
            positions: mesh.positions().to_vec(),
            triangles: mesh.triangles().to_vec(),
            tags: vec![SURFACE; mesh.triangles().len()],
            origins: (0..mesh.positions().len() as u32).collect(),
        };
        c.check_closed()?;
        if c.volume() < 0.0 {
            c.triangles.iter_mut().for_each(|t| t.swap(1, 2));
        }
        Ok(c)
    }

    /// Signed volume by the divergence theorem: Σ a·(b×c)/6 over the triangles (positive when
    /// oriented outward).
    pub fn volume(&self) -> f64 {
        let p = &self.positions;
        self.triangles
            .iter()
            .map(|t| p[t[0] as usize].dot(p[t[1] as usize].cross(p[t[2] as usize])))
            .sum::<f64>()
            / 6.0
    }

    /// The centroid of the solid (centre of mass of uniform density), from the same tetrahedra as
    /// the volume.
    pub fn centroid(&self) -> DVec3 {
        let p = &self.positions;
        let (mut sum, mut vol) = (DVec3::ZERO, 0.0);
        for t in &self.triangles {
            let [a, b, c] = t.map(|v| p[v as usize]);
            let v = a.dot(b.cross(c));
            sum += (a + b + c) * (v / 4.0);
            vol += v;
        }
        if vol.abs() > 0.0 {
            sum / vol
        } else {
            p.iter().copied().sum::<DVec3>() / p.len().max(1) as f64
        }
    }

    /// Genus from the Euler characteristic V − E + F = 2 − 2g of the closed surface.
    pub fn genus(&self) -> u32 {
        self.genus_with(&topology::edges(&self.triangles))
    }

    /// [`Component::genus`], given the component's edges.
    pub fn genus_with(&self, edges: &topology::Edges) -> u32 {
        let e = edges.edges.len() as i64;
        let euler = self.positions.len() as i64 - e + self.triangles.len() as i64;
        ((2 - euler).max(0) / 2) as u32
    }

    /// Checks that every edge has exactly two triangles running it in opposite directions.
    pub fn check_closed(&self) -> Result<()> {
        let edges = topology::edges(&self.triangles);
        match edges
            .edges
            .iter()
            .find(|e| e.triangles != 2 || e.forward != 1)
        {
            Some(e) => Err(Error::InvalidInput(format!(
                "component is not a closed oriented manifold: edge {}-{} has {} triangles",
                e.a, e.b, e.triangles
            ))),
            None => Ok(()),
        }
    }

    /// Checks the invariants: indices in range, one tag per triangle, one origin per vertex, closed.
    pub fn validate(&self) -> Result<()> {
        let n = self.positions.len() as u32;
        let bad = self.triangles.iter().any(|t| t.iter().any(|&v| v >= n))
            || self.tags.len() != self.triangles.len()
            || self.origins.len() != self.positions.len();
        if bad {
            return Err(Error::Internal(
                "component: indices, tags or origins inconsistent".into(),
            ));
        }
        self.check_closed()
    }

    /// The component as a plain mesh (for writing and measuring).
    pub fn to_mesh(&self) -> Result<Mesh> {
        Mesh::new(self.positions.clone(), self.triangles.clone())
    }
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;

    /// A closed axis-aligned box [0,sx]×[0,sy]×[0,sz], outward oriented, 8 vertices.
    pub fn box_component(s: DVec3) -> Component {
        let (positions, triangles) = crate::shapes::cuboid(DVec3::ZERO, s);
        let n = triangles.len();
        Component {
            positions,
            triangles,
            tags: vec![SURFACE; n],
            origins: (0..8).collect(),
        }
    }

    #[test]
    fn box_volume_centroid_genus() {
        let c = box_component(DVec3::new(1.0, 2.0, 3.0));
        c.validate().unwrap();
        assert!((c.volume() - 6.0).abs() < 1e-12);
        assert!(c.centroid().distance(DVec3::new(0.5, 1.0, 1.5)) < 1e-12);
        assert_eq!(c.genus(), 0);
    }
}
