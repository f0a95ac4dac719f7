//! The whole main job in the library: a model → its solid → SSS → joint tree → weights → [`Rig`].

use super::tree::{
    joint_names, joint_tree, rest_rotations, with_branch_roots, with_branch_tips, JointTree, RootAt,
};
use super::weights::{welded_weights, Binding, WeightOptions};
use super::{Joint, Rig, VertexWeights, MAX_INFLUENCES};
use crate::error::{Error, Result};
use crate::mesh::stump::stump;
use crate::mesh::UNUSED;
use crate::solid::{solid, Solid, SolidOptions};
use crate::sss::{sss, SssOptions, SssResult};
use crate::Model;
use glam::DVec3;
use serde::Serialize;
use std::time::Instant;

/// Options of the main job.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RigOptions {
    /// How the closed solid is made.
    pub solid: SolidOptions,
    /// SSS's options (τ, method, measure…).
    pub sss: SssOptions,
    /// Joints joined by bones shorter than this fraction of the bounding-box diagonal are merged
    /// (a chain of short bones into joints about this far apart).
    pub min_bone_length: f64,
    /// Most influences per vertex (1 to 4).
    pub max_influences: usize,
    /// Weight options.
    pub weights: WeightOptions,
}

impl Default for RigOptions {
    fn default() -> Self {
        RigOptions {
            solid: SolidOptions::default(),
            sss: SssOptions::default(),
            min_bone_length: 0.03,
            max_influences: MAX_INFLUENCES,
            weights: WeightOptions::default(),
        }
    }
}

/// Seconds spent in each stage of [`auto_rig`] and what came out.
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct RigReport {
    /// Seconds per stage, in order.
    pub seconds: Vec<(String, f64)>,
    /// How the solid was made.
    pub solid: String,
    /// Where the root was put: beside the `stump` (the flat cut of an asset cut off a larger
    /// body, [`stump`]) or at the hips, by the `centre of mass` ([`RootAt`]).
    pub root: String,
    /// Final components.
    pub components: usize,
    /// Joints in the rig.
    pub joints: usize,
    /// Leaf joints.
    pub leaves: usize,
    /// Original vertices weighted.
    pub vertices_weighted: usize,
}

/// Everything the main job makes, for callers that want more than the rig (previews, reports).
pub struct AutoRig {
    /// The rig.
    pub rig: Rig,
    /// The solid SSS ran on.
    pub solid: Solid,
    /// SSS's result (decomposition, levels, skeletons).
    pub sss: SssResult,
    /// The joint tree behind the rig.
    pub tree: JointTree,
    /// Timings and counts.
    pub report: RigReport,
}

/// Rigs `model`: makes its solid, runs SSS, turns the final skeleton into a joint tree and weighs
/// every original vertex.
pub fn auto_rig(model: &Model, opts: &RigOptions) -> Result<AutoRig> {
    auto_rig_with(model, opts, &mut |_| {})
}

/// [`auto_rig`], calling `on_stage` with the name of each stage as it starts (for progress displays).
pub fn auto_rig_with(
    model: &Model,
    opts: &RigOptions,
    on_stage: &mut dyn FnMut(&str),
) -> Result<AutoRig> {
    let mut report = RigReport::default();
    let mut clock = Instant::now();
    let mut lap = |name: &str, report: &mut RigReport| {
        report
            .seconds
            .push((name.into(), clock.elapsed().as_secs_f64()));
        clock = Instant::now();
    };
    on_stage("making the solid");
    let solid = solid(&model.mesh, &opts.solid)?;
    lap("solid", &mut report);
    on_stage("decomposing and skeletonizing");
    let diagonal = model.mesh.size();
    let result = sss(solid.decomposition(diagonal)?, &opts.sss)?;
    lap("sss", &mut report);
    on_stage("weighing");
    let skeleton = result.skeleton();
    let decomposition = &result.decomposition;
    let min_bone = opts.min_bone_length * diagonal;
    let root_at = match stump(&model.mesh) {
        Some(cut) => RootAt::Stump(cut.centroid),
        None => RootAt::Hips(decomposition.centre_of_mass(&skeleton.parts)),
    };
    let tree = joint_tree(skeleton, min_bone, root_at);
    let tree = with_branch_tips(tree, min_bone, |p| {
        let c = &decomposition.parts[p].component;
        (&c.positions[..], &c.triangles[..])
    });
    let tree = with_branch_roots(tree, min_bone);
    let binding = Binding {
        solid: &solid,
        decomposition,
        skeleton,
        tree: &tree,
    };
    let welded = welded_weights(&model.mesh, &binding, &opts.weights)?;
    let rig = assemble(model, &tree, &welded, opts.max_influences)?;
    lap("weights", &mut report);
    report.solid = format!("{:?}", solid.kind);
    report.root = root_at.label().into();
    report.components = skeleton.parts.len();
    report.joints = rig.joints.len();
    report.leaves = rig.children().iter().filter(|c| c.is_empty()).count();
    report.vertices_weighted = rig.weights.len();
    rig.validate()?;
    Ok(AutoRig {
        rig,
        solid,
        sss: result,
        tree,
        report,
    })
}

/// The rig from the tree and the welded vertices' influences: every original vertex takes its
/// welded vertex's weights (so seams never tear); a vertex no triangle uses follows the nearest
/// joint.
fn assemble(
    model: &Model,
    tree: &JointTree,
    welded: &[super::weights::Influences],
    max: usize,
) -> Result<Rig> {
    if tree.positions.len() > u16::MAX as usize {
        return Err(Error::InvalidInput(
            "more joints than glTF's 16-bit joint indices hold".into(),
        ));
    }
    let names = joint_names(tree);
    let rotations = rest_rotations(tree);
    let joints = (0..tree.positions.len())
        .map(|j| Joint {
            name: names[j].clone(),
            parent: tree.parents[j],
            translation: tree.positions[j],
            rotation: rotations[j],
        })
        .collect();
    let per_welded: Vec<VertexWeights> = welded
        .iter()
        .map(|w| VertexWeights::from_influences(w, max, 0))
        .collect();
    let weights = model
        .mesh
        .original_to_welded()
        .iter()
        .enumerate()
        .map(|(o, &w)| match w {
            UNUSED => VertexWeights::single(nearest_joint(tree, model.scene.positions[o])),
            w => per_welded[w as usize],
        })
        .collect();
    Ok(Rig { joints, weights })
}

fn nearest_joint(tree: &JointTree, p: DVec3) -> u16 {
    (0..tree.positions.len())
        .min_by(|&a, &b| {
            tree.positions[a]
                .distance(p)
                .total_cmp(&tree.positions[b].distance(p))
        })
        .unwrap_or(0) as u16
}
