//! Simultaneous shape decomposition and skeletonization (paper Algorithms 4.1 and 4.2).
//!
//! Starting from the whole solid, every component whose local skeleton is not good enough
//! (Err(C, S) > τ, §4.2) is cut at its most concave feature (ACD, §3) and its pieces are examined
//! in turn. Each round of the recursion is a level: the partition of the solid at that level and
//! its skeleton S_k, from the coarsest S_0 to the final S_N (multi-resolution skeletons).

use crate::acd::tree::PlannedSplit;
use crate::acd::Decomposition;
use crate::error::Result;
use crate::quality::{self, QualityMeasure};
use crate::skeleton::local::{local_skeleton, ComponentShape, LocalParams, LocalSkeleton, Method};
use crate::skeleton::{MatchWeights, Skeleton};
use glam::DVec3;
use rayon::prelude::*;
use std::collections::HashMap;
use std::sync::OnceLock;

/// Options of SSS; the defaults are the paper's (principal axis, convexity, τ = 0.3).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SssOptions {
    /// τ: the largest acceptable Err(C, S).
    pub tau: f64,
    /// How local skeletons are extracted.
    pub method: Method,
    /// How their quality is measured.
    pub measure: QualityMeasure,
    /// Minimum link length along a principal axis, relative to the solid's diagonal.
    pub min_link: f64,
    /// Weights of the opening matching (Appendix A).
    pub weights: MatchWeights,
    /// Stop refining when this many parts exist.
    pub max_parts: usize,
    /// Parts smaller than this fraction of the solid's volume are accepted as they are.
    pub min_volume: f64,
    /// A part whose concavity (§3: its deepest vertex's distance to its hull) exceeds this fraction
    /// of the solid's diagonal is cut even when Err(C, S) ≤ τ: a thin limb or a tail adds little
    /// hull volume, so the convexity alone lets it through. Such a part is cut only where the cut
    /// leaves each of its openings whole ([`Decomposition::plan_split`]). 0 turns the bound off
    /// (the paper's rule).
    pub max_concavity: f64,
}

impl Default for SssOptions {
    fn default() -> Self {
        SssOptions {
            tau: 0.3,
            method: Method::PrincipalAxis,
            measure: QualityMeasure::Convexity,
            min_link: 0.08,
            weights: MatchWeights::default(),
            max_parts: 96,
            min_volume: 2e-4,
            max_concavity: 0.03,
        }
    }
}

/// A part whose oriented diagonal is shorter than this many minimum links is not cut. Its cut
/// would have to leave two pieces each at least a link long; across the corpus at 48 lattice
/// placements (`python3 scripts/placement_quality.py`), 361 of the 374 searches of parts 1 to 1.5
/// links long found no such cut, and the 13 cuts found moved no rig's deformation error by more
/// than 0.0008, while the searches in vain took an eighth of Frankie's SSS time.
const SHORT_LINKS: f64 = 1.5;

/// The result of SSS: the decomposition tree, the partition at each level, and the final
/// skeleton; every level's skeleton on demand ([`SssResult::skeletons`]).
#[derive(Clone, Debug)]
pub struct SssResult {
    /// Every part ever made.
    pub decomposition: Decomposition,
    /// The parts of each level, coarsest first.
    pub levels: Vec<Vec<usize>>,
    /// Err(C, S) of each part when it was examined (by part id; NaN if never examined).
    pub errors: Vec<f64>,
    /// The skeleton of the last level.
    last: Skeleton,
    /// The options the skeletons are extracted with.
    opts: SssOptions,
    /// The skeleton of each level, once made.
    skeletons: OnceLock<Vec<Skeleton>>,
}

impl SssResult {
    /// The final skeleton S_N.
    pub fn skeleton(&self) -> &Skeleton {
        &self.last
    }

    /// The skeleton of each level, coarsest first (the paper's multi-resolution skeletons; the
    /// last is [`SssResult::skeleton`]). With the convexity measure SSS itself needs only the
    /// final one, so the others are extracted on the first call, from the parts of each level as
    /// they were then (a part's component and openings never change once it is made).
    pub fn skeletons(&self) -> &[Skeleton] {
        self.skeletons.get_or_init(|| {
            let (earlier, _) = self.levels.split_at(self.levels.len() - 1);
            let mut made = LocalCache::default();
            (earlier.iter())
                .map(|parts| level_skeleton(&self.decomposition, parts, &self.opts, &mut made))
                .chain(std::iter::once(self.last.clone()))
                .collect()
        })
    }

    /// The final parts.
    pub fn parts(&self) -> &[usize] {
        self.levels.last().expect("SSS yields at least one level")
    }
}

/// Runs SSS on the roots of `d` (Algorithm 4.2 with the chosen extraction and measure).
pub fn sss(mut d: Decomposition, opts: &SssOptions) -> Result<SssResult> {
    let finite = |x: f64| x.is_finite() && x >= 0.0;
    if !(finite(opts.tau) && finite(opts.max_concavity) && finite(opts.min_link)) {
        return Err(crate::error::Error::InvalidInput(format!(
            "τ, the concavity bound and the minimum link must be finite and not negative, got {}, {} and {}",
            opts.tau, opts.max_concavity, opts.min_link
        )));
    }
    d.min_piece = opts.min_link * d.diagonal;
    let total: f64 = d
        .parts
        .iter()
        .filter(|p| p.parent.is_none())
        .map(|p| p.measure.volume)
        .sum();
    let mut made = LocalCache::default();
    let mut frontier: Vec<usize> = (0..d.parts.len())
        .filter(|&i| d.parts[i].parent.is_none())
        .collect();
    let mut done = vec![false; d.parts.len()];
    let mut levels = Vec::new();
    // Only the paper's other measures judge a part by its local skeleton: with them every
    // level's skeleton is made as SSS goes (and kept); with convexity only the last one is.
    let judged_by_skeleton = opts.measure != QualityMeasure::Convexity;
    let mut skeletons = Vec::new();
    let mut errors = vec![f64::NAN; d.parts.len()];
    loop {
        if judged_by_skeleton {
            skeletons.push(level_skeleton(&d, &frontier, opts, &mut made));
        }
        levels.push(frontier.clone());
        done.resize(d.parts.len(), false);
        errors.resize(d.parts.len(), f64::NAN);
        // Which parts are good enough (Algorithm 4.2), then the cuts of all the others, found at
        // once (one part's cut does not depend on another's) and made in the frontier's order, so
        // opening ids and results are as if the parts were cut one after another.
        let mut cut_it = vec![false; frontier.len()];
        let mut only_deep = vec![false; frontier.len()];
        for (k, &p) in frontier.iter().enumerate() {
            let part = &d.parts[p];
            let err = match judged_by_skeleton {
                true => quality::error(opts.measure, &part.component, &part.measure, &made[&p].1),
                false => quality::convexity_error(&part.measure),
            };
            errors[p] = err;
            if done[p] {
                continue;
            }
            // A part shorter than a link cannot hold a bone of its own: cutting it would only
            // cluster joints (a foot, a sliver at a crotch, a piece of a thin arm). Nor can a part
            // shorter than [`SHORT_LINKS`] links be cut into two pieces a link long each (the
            // crumb rule of `Decomposition::min_piece`) but rarely: it is kept whole unsearched.
            let short = crate::mesh::pca::oriented_diagonal(&part.component.positions)
                < SHORT_LINKS * d.min_piece;
            let small = part.measure.volume < opts.min_volume * total || short;
            let closed_up = part.genus == 0 && !d.has_self_opening(p);
            let deep = opts.max_concavity > 0.0 && d.relative_concavity(p) > opts.max_concavity;
            cut_it[k] = !((err <= opts.tau && closed_up && !deep) || small);
            only_deep[k] = cut_it[k] && err <= opts.tau && closed_up;
        }
        // A part good enough by the paper's measure and cut for its deep pocket alone is cut only
        // where the cut leaves each of its openings whole (else it keeps its shape).
        let mut planned: Vec<Option<Result<Option<PlannedSplit>>>> = frontier
            .par_iter()
            .enumerate()
            .map(|(k, &p)| cut_it[k].then(|| d.plan_split(p, only_deep[k])))
            .collect();
        let mut next = Vec::with_capacity(frontier.len() * 2);
        let mut changed = false;
        for (k, &p) in frontier.iter().enumerate() {
            let room = d.leaves().len() < opts.max_parts;
            let Some(plan) = planned[k].take().filter(|_| room) else {
                done[p] = true;
                next.push(p);
                continue;
            };
            match plan? {
                Some(split) => {
                    changed = true;
                    next.extend(d.make_split(split)?);
                }
                None => {
                    done[p] = true;
                    next.push(p);
                }
            }
        }
        if !changed {
            break;
        }
        frontier = next;
    }
    let last = match skeletons.last() {
        Some(last) => last.clone(),
        None => level_skeleton(&d, &frontier, opts, &mut made),
    };
    Ok(SssResult {
        decomposition: d,
        levels,
        errors,
        last,
        opts: *opts,
        skeletons: match judged_by_skeleton {
            true => OnceLock::from(skeletons),
            false => OnceLock::new(),
        },
    })
}

/// Each part's last local skeleton, with the opening centroids it was made for (a part keeps its
/// openings from level to level until a neighbour's cut splits one of them, so most local
/// skeletons are made once).
type LocalCache = HashMap<usize, (Vec<DVec3>, LocalSkeleton)>;

/// The skeleton of a partition; the local skeleton of each of its parts is left in `made`.
fn level_skeleton(
    d: &Decomposition,
    parts: &[usize],
    opts: &SssOptions,
    made: &mut LocalCache,
) -> Skeleton {
    let params = LocalParams {
        method: opts.method,
        min_link: opts.min_link * d.diagonal,
        weights: opts.weights,
    };
    let (mut skeleton, made_now) = Skeleton::assemble(d, parts, |p, openings| match made.get(&p) {
        Some((o, local)) if o.as_slice() == openings => local.clone(),
        _ => {
            let part = &d.parts[p];
            let edges = d.part_edges(p);
            let shape = ComponentShape {
                centroid: part.component.centroid(),
                hull_centroid: part.hull.centroid,
                hull: (&part.hull.vertices, &part.hull.triangles),
                openings,
                component: &part.component,
                edges: &edges,
            };
            local_skeleton(&shape, &params)
        }
    });
    made.extend(parts.iter().copied().zip(made_now));
    let surface = |p: usize| d.parts[p].component.positions.clone();
    skeleton.prune_spurs(surface);
    skeleton.merge_junctions(surface);
    skeleton
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::solid::{solid, SolidOptions};

    /// The skeletons of earlier levels made after SSS are those SSS made as it went (it makes
    /// them as it goes when a measure judges parts by their skeletons).
    #[test]
    fn levels_extracted_afterwards_are_the_levels_made_on_the_way() {
        let mesh = crate::shapes::stick_figure();
        let solid = solid(&mesh, &SolidOptions::default()).unwrap();
        let opts = SssOptions {
            measure: QualityMeasure::Centeredness,
            ..SssOptions::default()
        };
        let r = sss(solid.decomposition(mesh.size()).unwrap(), &opts).unwrap();
        assert!(r.levels.len() > 2, "levels: {}", r.levels.len());
        let mut afterwards = r.clone();
        afterwards.skeletons = OnceLock::new();
        assert_eq!(afterwards.skeletons(), r.skeletons());
    }
}
