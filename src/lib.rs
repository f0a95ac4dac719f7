//! # sssrig
//!
//! Automatic rigging of glTF characters by *Simultaneous Shape Decomposition and Skeletonization*
//! (J.-M. Lien and N. M. Amato, Texas A&M TR05-015, 2005; "the paper" in these docs).
//!
//! The data flows one way:
//! glTF → [`mesh::Mesh`] (welded, with a map back to every original vertex) → decomposition →
//! skeleton → [`rig::Rig`] (joint tree and weights) → glTF.
#![warn(missing_docs)]

pub mod acd;
pub mod error;
pub mod gltf_io;
pub mod hull;
pub mod mesh;
pub mod preview;
pub mod quality;
pub mod report;
pub mod rig;
pub mod shapes;
pub mod skeleton;
pub mod solid;
pub mod sss;

pub use error::{Error, Result};

use std::path::Path;

/// A character as read from a glTF file: the asset (to write back), the scene's triangles over the
/// original vertices, and the welded mesh.
#[derive(Clone, Debug)]
pub struct Model {
    /// The glTF document and buffers.
    pub asset: gltf_io::Asset,
    /// The drawn triangle primitives in world space.
    pub scene: gltf_io::SceneGeometry,
    /// The welded mesh of the whole scene.
    pub mesh: mesh::Mesh,
}

impl Model {
    /// Reads a `.glb` or `.gltf` file and welds its scene into one mesh (vertices closer than
    /// [`mesh::DEFAULT_WELD_TOLERANCE`] of the bounding-box diagonal merge, and split seams are
    /// zipped: [`mesh::zip::zip_seams`]).
    pub fn load(path: &Path) -> Result<Model> {
        let asset = gltf_io::load(path)?;
        Model::from_asset(asset)
    }

    /// Builds the model of an already loaded asset.
    pub fn from_asset(asset: gltf_io::Asset) -> Result<Model> {
        let scene = gltf_io::scene_geometry(&asset)?;
        let mesh = mesh::Mesh::welded(
            &scene.positions,
            &scene.triangles,
            mesh::DEFAULT_WELD_TOLERANCE,
        )?;
        let (mesh, _) = mesh::zip::zip_seams(mesh)?;
        if mesh.bbox().diagonal() <= 0.0 {
            return Err(Error::BadGeometry("the model has zero size".into()));
        }
        Ok(Model { asset, scene, mesh })
    }
}
