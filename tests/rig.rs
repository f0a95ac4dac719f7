//! The main job (issue 5): `auto_rig` and `sssrig rig` on the samples. The weights are a partition
//! of unity with at most the allowed influences, equal on welded vertices, on every vertex; the
//! joint tree is one tree with +Y toward the child; posing one joint by 45° (linear blend skinning
//! computed here) moves its limb and leaves the other limbs where they were; every rigged sample
//! passes the Khronos validator, as .glb and as .gltf, with the demo clip too; the same input gives
//! the same bytes, on any number of threads.

mod common;

use common::{sample, samples, sssrig};
use glam::{DMat4, DQuat, DVec3};
use sssrig::rig::build::{auto_rig, RigOptions};
use sssrig::rig::Rig;
use sssrig::Model;
use std::path::Path;

/// Every sample the project bundles (all of `samples/*.glb`).
fn sample_names() -> Vec<String> {
    let mut names: Vec<String> = std::fs::read_dir(samples())
        .expect("samples/")
        .filter_map(|e| {
            let p = e.ok()?.path();
            (p.extension()? == "glb").then(|| p.file_stem()?.to_str().map(str::to_owned))?
        })
        .collect();
    names.sort();
    names
}

fn rig_of(name: &str, opts: &RigOptions) -> (Model, Rig) {
    let model = Model::load(&sample(&format!("{name}.glb"))).expect("sample loads");
    let rig = auto_rig(&model, opts)
        .unwrap_or_else(|e| panic!("{name}: {e}"))
        .rig;
    (model, rig)
}

/// The weights: one entry per original vertex, each non-negative, at most `max` non-zero, summing
/// to 1; vertices welded together carry the same weights.
fn check_weights(name: &str, model: &Model, rig: &Rig, max: usize) {
    assert_eq!(
        rig.weights.len(),
        model.scene.positions.len(),
        "{name}: every vertex weighted"
    );
    for (v, w) in rig.weights.iter().enumerate() {
        assert!(
            w.weights.iter().all(|&x| x >= 0.0),
            "{name}: vertex {v} {w:?}"
        );
        let sum: f32 = w.weights.iter().sum();
        assert!(
            (sum - 1.0).abs() <= 1e-5,
            "{name}: vertex {v} sums to {sum}"
        );
        let used = w.weights.iter().filter(|&&x| x > 0.0).count();
        assert!((1..=max).contains(&used), "{name}: vertex {v} has {used}");
    }
    let mut first = vec![None; model.mesh.positions().len()];
    for (v, &welded) in model.mesh.original_to_welded().iter().enumerate() {
        match first[welded as usize] {
            None => first[welded as usize] = Some(v),
            Some(u) => assert_eq!(
                rig.weights[u], rig.weights[v],
                "{name}: welded vertices {u} and {v} differ"
            ),
        }
    }
}

/// The tree: joint 0 the only root, every joint reachable from it once (no cycle); a joint's +Y
/// points at one of its children, a leaf keeps its parent's orientation.
fn check_tree(name: &str, rig: &Rig) {
    rig.validate().unwrap_or_else(|e| panic!("{name}: {e}"));
    let children = rig.children();
    let mut seen = vec![false; rig.joints.len()];
    let mut stack = vec![0usize];
    while let Some(j) = stack.pop() {
        assert!(!seen[j], "{name}: joint {j} reached twice");
        seen[j] = true;
        stack.extend(&children[j]);
    }
    assert!(seen.iter().all(|&s| s), "{name}: a joint is unreachable");
    for (j, joint) in rig.joints.iter().enumerate() {
        let y = joint.rotation * DVec3::Y;
        if children[j].is_empty() {
            if let Some(p) = joint.parent {
                let parent = rig.joints[p].rotation;
                assert!(
                    joint.rotation.dot(parent).abs() > 1.0 - 1e-9,
                    "{name}: leaf {j} does not keep its parent's orientation"
                );
            }
            continue;
        }
        let best = children[j]
            .iter()
            .filter_map(|&c| (rig.joints[c].translation - joint.translation).try_normalize())
            .map(|d| d.dot(y))
            .fold(f64::NEG_INFINITY, f64::max);
        assert!(
            best > 1.0 - 1e-6,
            "{name}: joint {j}'s +Y is off every child ({best})"
        );
    }
}

#[test]
fn every_sample_gets_a_partition_of_unity_and_one_tree() {
    for name in sample_names() {
        let (model, rig) = rig_of(&name, &RigOptions::default());
        eprintln!(
            "{name}: {} joints, {} vertices",
            rig.joints.len(),
            rig.weights.len()
        );
        check_weights(&name, &model, &rig, 4);
        check_tree(&name, &rig);
    }
}

#[test]
fn fewer_influences_can_be_asked_for() {
    for max in [1, 2] {
        let opts = RigOptions {
            max_influences: max,
            ..Default::default()
        };
        let (model, rig) = rig_of("stick_figure", &opts);
        check_weights("stick_figure", &model, &rig, max);
    }
}

/// Linear blend skinning of every original vertex with joint `k` turned by `turn` about its rest
/// position (its whole subtree goes with it; the other joints' skinning matrices are the identity).
fn posed(model: &Model, rig: &Rig, k: usize, turn: DQuat) -> Vec<DVec3> {
    let pivot = rig.joints[k].translation;
    let motion =
        DMat4::from_translation(pivot) * DMat4::from_quat(turn) * DMat4::from_translation(-pivot);
    let mut moves = vec![false; rig.joints.len()];
    for j in 0..rig.joints.len() {
        moves[j] = j == k || rig.joints[j].parent.is_some_and(|p| moves[p]);
    }
    model
        .scene
        .positions
        .iter()
        .zip(&rig.weights)
        .map(|(&p, w)| {
            // p + Σ w_j (M_j p − p): the same as Σ w_j M_j p, without the rounding of the f32
            // weights' sum, so a vertex no moving joint influences stays exactly where it was.
            p + w
                .influences()
                .filter(|&(j, _)| moves[j as usize])
                .map(|(_, x)| (motion.transform_point3(p) - p) * x as f64)
                .sum::<DVec3>()
        })
        .collect()
}

/// The joint with the most weight over the vertices of `pts` that `keep` selects.
fn dominant_joint(pts: &[DVec3], rig: &Rig, keep: &dyn Fn(&DVec3) -> bool) -> usize {
    let mut votes = vec![0.0; rig.joints.len()];
    for (_, w) in pts.iter().zip(&rig.weights).filter(|(p, _)| keep(p)) {
        w.influences()
            .for_each(|(j, x)| votes[j as usize] += x as f64);
    }
    (0..votes.len())
        .max_by(|&a, &b| votes[a].total_cmp(&votes[b]))
        .unwrap_or(0)
}

/// The first joint of the limb that ends at joint `j`: its ancestor (or itself) whose parent is
/// a branch joint (two children or more), where the limb leaves the body.
fn limb_root(rig: &Rig, mut j: usize) -> usize {
    let children = |p: usize| rig.joints.iter().filter(|c| c.parent == Some(p)).count();
    while let Some(p) = rig.joints[j].parent.filter(|&p| children(p) < 2) {
        j = p;
    }
    j
}

/// The bounding box of `pts`.
fn bounds(pts: &[DVec3]) -> sssrig::mesh::Aabb {
    sssrig::mesh::Aabb::around(pts.iter().copied()).expect("a sample has vertices")
}

/// The joint nearest `p` at rest.
fn nearest_joint(rig: &Rig, p: DVec3) -> usize {
    let d = |j: usize| rig.joints[j].translation.distance(p);
    (0..rig.joints.len())
        .min_by(|&a, &b| d(a).total_cmp(&d(b)))
        .expect("a rig has joints")
}

/// How far the vertices of `pts` that `keep` selects moved to `moved`: the least and the most.
fn moved_range(pts: &[DVec3], moved: &[DVec3], keep: &dyn Fn(&DVec3) -> bool) -> (f64, f64) {
    pts.iter()
        .zip(moved)
        .filter(|(p, _)| keep(p))
        .map(|(p, q)| p.distance(*q))
        .fold((f64::INFINITY, 0.0f64), |(lo, hi), d| {
            (lo.min(d), hi.max(d))
        })
}

#[test]
fn turning_the_shoulder_moves_that_arm_and_no_other_limb() {
    let (model, rig) = rig_of("stick_figure", &RigOptions::default());
    let pts = &model.scene.positions;
    let bbox = bounds(pts);
    let (lo, hi) = (bbox.min, bbox.max);
    // The arms run along ±x at shoulder height; the shoulder joint is the one nearest the point a
    // third of the way out along the left arm.
    let arm_y = {
        let hand: Vec<f64> = pts
            .iter()
            .filter(|p| p.x > 0.9 * hi.x)
            .map(|p| p.y)
            .collect();
        hand.iter().sum::<f64>() / hand.len() as f64
    };
    let shoulder = DVec3::new(0.3 * hi.x, arm_y, 0.0);
    let k = nearest_joint(&rig, shoulder);
    let moved = posed(&model, &rig, k, DQuat::from_rotation_z(45f64.to_radians()));
    let moves = |keep: &dyn Fn(&DVec3) -> bool| moved_range(pts, &moved, keep);
    let hand = moves(&|p| p.x > 0.9 * hi.x).0;
    let reach = hi.x - rig.joints[k].translation.x;
    // Every vertex of the hand turns with the arm: a 45° turn moves it by 2·r·sin(22.5°).
    assert!(
        hand > 0.5 * reach,
        "the hand moved only {hand} (reach {reach})"
    );
    let other_arm = moves(&|p| p.x < 0.5 * lo.x).1;
    let legs = moves(&|p| p.y < lo.y + 0.3 * (hi.y - lo.y)).1;
    assert!(other_arm == 0.0, "the other arm moved by {other_arm}");
    assert!(legs == 0.0, "the legs moved by {legs}");
}

#[test]
fn the_head_of_a_character_turns_without_its_arms() {
    // 0 A.D.'s head and chest are one part, whose chain ends at the junction where the arms
    // leave; the head is a dead end past it. Turning the head's limb, from the joint where it
    // leaves the junction, must turn the top of the head and no hand.
    let (model, rig) = rig_of("0ad_m_naked", &RigOptions::default());
    let pts = &model.scene.positions;
    let bbox = bounds(pts);
    let crown = |p: &DVec3| p.y > bbox.max.y - 0.03 * (bbox.max.y - bbox.min.y);
    let k = limb_root(&rig, dominant_joint(pts, &rig, &crown));
    let moved = posed(&model, &rig, k, DQuat::from_rotation_x(45f64.to_radians()));
    let hand = |p: &DVec3| p.x.abs() > 0.8 * bbox.max.x.max(-bbox.min.x);
    let hands = moved_range(pts, &moved, &hand).1;
    // Every vertex of the crown turns with the head: at least a third of the 2·r·sin(22.5°) a
    // vertex at the top would move, turned whole.
    let full = 2.0 * (bbox.max.y - rig.joints[k].translation.y) * 22.5f64.to_radians().sin();
    let least = moved_range(pts, &moved, &crown).0;
    assert!(
        least > full / 3.0,
        "the crown moved only {least} (a full turn: {full})"
    );
    assert!(hands == 0.0, "turning the head moved a hand by {hands}");
}

#[test]
fn each_finger_of_the_hand_turns_alone_or_with_the_whole_palm() {
    // The hand's middle, ring and little fingers once hung from the middle finger's base: turning
    // it turned all three. A joint that turns two of the four fingers must be the palm's.
    let (model, rig) = rig_of("webxr_hand_left", &RigOptions::default());
    let pts = &model.scene.positions;
    let bbox = bounds(pts);
    let wrist = DVec3::new(
        0.5 * (bbox.min.x + bbox.max.x),
        bbox.max.y,
        0.5 * (bbox.min.z + bbox.max.z),
    );
    let mut tips = farthest_points(pts, &model.scene.triangles, wrist, 6);
    assert_eq!(tips.len(), 5, "the hand has five tips: {tips:?}");
    // The thumb is the shortest reach from the wrist.
    tips.sort_by(|&a, &b| pts[b].distance(wrist).total_cmp(&pts[a].distance(wrist)));
    let fingers = &tips[..4];
    for k in 0..rig.joints.len() {
        let moved = posed(&model, &rig, k, DQuat::from_rotation_x(45f64.to_radians()));
        let turned = fingers.iter().filter(|&&v| moved[v] != pts[v]).count();
        assert!(
            turned <= 1 || turned == 4,
            "joint {} turns {turned} of the four fingers",
            rig.joints[k].name
        );
    }
}

#[test]
fn a_hand_cut_off_at_its_wrist_turns_about_its_wrist() {
    // The hand's mesh ends in a flat cap at the wrist, where it was cut off an arm. A hand is
    // rooted there (WebXR's hand joints are): turning the root turns the hand about its wrist, and
    // the wrist stays put. Rooted at its centre of mass, in the palm, the wrist swung round it.
    let (model, rig) = rig_of("webxr_hand_left", &RigOptions::default());
    let pts = &model.scene.positions;
    let bbox = bounds(pts);
    let (lo, hi) = (bbox.min, bbox.max);
    let root = (0..rig.joints.len())
        .find(|&j| rig.joints[j].parent.is_none())
        .expect("a root");
    let moved = posed(
        &model,
        &rig,
        root,
        DQuat::from_rotation_x(45f64.to_radians()),
    );
    let at_wrist = |p: &DVec3| p.y > hi.y - 0.05 * (hi.y - lo.y);
    let (_, wrist_moved) = moved_range(pts, &moved, &at_wrist);
    let (_, tips_moved) = moved_range(pts, &moved, &|p: &DVec3| p.y < lo.y + 0.05 * (hi.y - lo.y));
    // about the wrist's centre its rim moves by its radius's worth, the fingertips by the hand's
    assert!(
        wrist_moved < 0.25 * tips_moved,
        "the wrist moved {wrist_moved}, the fingertips {tips_moved}"
    );
}

#[test]
fn a_hand_resting_on_the_hip_is_skinned_to_its_arm_or_the_hip_not_a_blend() {
    // BCN's left hand touches its hip; a proxy fuses them (BCN's own surface, zipped, is closed
    // and needs none, so one is asked for here, as any asset whose surface is not closed gets) and
    // the rig breaks that cycle at the contact. The skin must not blend across the contact: around
    // the hand, each vertex follows the arm wholly or not at all. The arm is the limb of the joint
    // that most weighs the skin round the lower body's outermost point, the left wrist (the region
    // round the hand holds more thigh than hand, so its own dominant joint is the thigh's).
    let mut proxy = RigOptions::default();
    proxy.solid.max_exact_triangles = 0;
    // Welded by position alone, its split seams left open: the proxy this test was written for
    // (zipped, the seams change it, as a lattice shift does).
    let mut model = Model::load(&sample("bcn_epileptic.glb")).unwrap();
    let (p, t) = (&model.scene.positions, &model.scene.triangles);
    model.mesh = sssrig::mesh::Mesh::welded(p, t, sssrig::mesh::DEFAULT_WELD_TOLERANCE).unwrap();
    let rig = auto_rig(&model, &proxy).unwrap().rig;
    let pts = &model.scene.positions;
    let bbox = bounds(pts);
    let (lo, hi) = (bbox.min, bbox.max);
    let low = |p: &DVec3| p.y < lo.y + 0.55 * (hi.y - lo.y);
    let near_hand = |p: &DVec3| p.x > 0.6 * hi.x && low(p);
    let wrist = (pts.iter().filter(|p| low(p)))
        .copied()
        .max_by(|a, b| a.x.total_cmp(&b.x))
        .unwrap();
    let reach = 0.03 * (hi.y - lo.y);
    let arm = limb_root(
        &rig,
        dominant_joint(pts, &rig, &|p| p.distance(wrist) < reach),
    );
    let in_arm = |mut j: usize| loop {
        if j == arm {
            break true;
        }
        match rig.joints[j].parent {
            Some(p) => j = p,
            None => break false,
        }
    };
    let (mut whole, mut blended) = (0, 0);
    for (_, w) in pts.iter().zip(&rig.weights).filter(|(p, _)| near_hand(p)) {
        let on_arm: f32 = w
            .influences()
            .filter(|&(j, _)| in_arm(j as usize))
            .map(|(_, x)| x)
            .sum();
        if on_arm > 0.99 {
            whole += 1;
        } else if on_arm > 0.01 {
            blended += 1;
        }
    }
    assert!(whole > 100, "only {whole} vertices follow the arm");
    assert_eq!(blended, 0, "{blended} vertices blend the arm into the hip");
}

/// The vertices farther from `from` than every vertex within `hops` edges of them on the surface
/// (vertices at one position counted as one), one per position: the tips of a shape's limbs.
fn farthest_points(pts: &[DVec3], triangles: &[[u32; 3]], from: DVec3, hops: usize) -> Vec<usize> {
    let key = |p: DVec3| [p.x.to_bits(), p.y.to_bits(), p.z.to_bits()];
    let mut at = std::collections::HashMap::new();
    let welded: Vec<usize> = (0..pts.len())
        .map(|v| *at.entry(key(pts[v])).or_insert(v))
        .collect();
    let mut around = vec![Vec::new(); pts.len()];
    for t in triangles {
        for (i, j) in [(0, 1), (1, 2), (2, 0)] {
            let (a, b) = (welded[t[i] as usize], welded[t[j] as usize]);
            around[a].push(b);
            around[b].push(a);
        }
    }
    let far = |v: usize| pts[v].distance(from);
    (0..pts.len())
        .filter(|&v| welded[v] == v && !around[v].is_empty())
        .filter(|&v| {
            let (mut seen, mut ring) = (vec![v], vec![v]);
            for _ in 0..hops {
                ring = ring
                    .iter()
                    .flat_map(|&u| around[u].iter().copied())
                    .filter(|u| !seen.contains(u))
                    .collect();
                ring.sort_unstable();
                ring.dedup();
                seen.extend(&ring);
            }
            seen.iter().all(|&u| far(u) <= far(v))
        })
        .collect()
}

#[test]
fn a_characters_spine_turns_the_body_above_it_not_the_legs() {
    // The rig hangs from the hips, near the centre of mass: rooted in the middle of 0 A.D.'s
    // torso, the spine joint below the chest was the first of the legs' chain and turned them.
    let (model, rig) = rig_of("0ad_m_naked", &RigOptions::default());
    let pts = &model.scene.positions;
    let bbox = bounds(pts);
    let (lo, hi) = (bbox.min, bbox.max);
    let height = hi.y - lo.y;
    let waist = DVec3::new(
        0.5 * (lo.x + hi.x),
        lo.y + 0.63 * height,
        0.5 * (lo.z + hi.z),
    );
    let k = nearest_joint(&rig, waist);
    let moved = posed(&model, &rig, k, DQuat::from_rotation_x(30f64.to_radians()));
    let crown = moved_range(pts, &moved, &|p| p.y > hi.y - 0.03 * height).0;
    let feet = moved_range(pts, &moved, &|p| p.y < lo.y + 0.03 * height).1;
    assert!(crown > 0.1 * height, "the crown moved only {crown}");
    assert!(feet == 0.0, "turning the spine moved a foot by {feet}");
}

#[test]
fn each_arm_turns_about_a_joint_of_its_own_beside_the_chest() {
    // The joint where the arms and the neck meet used to start all their first bones: the skin
    // from the chest to each shoulder went with it, both sides and the neck at once.
    let (model, rig) = rig_of("stick_figure", &RigOptions::default());
    let pts = &model.scene.positions;
    let bbox = bounds(pts);
    let (lo, hi) = (bbox.min, bbox.max);
    let hand = dominant_joint(pts, &rig, &|p| p.x > 0.9 * hi.x);
    let arm = limb_root(&rig, hand);
    let chest = rig.joints[arm]
        .parent
        .expect("the arm hangs from the chest");
    let (at, from) = (rig.joints[arm].translation, rig.joints[chest].translation);
    let min_bone = RigOptions::default().min_bone_length * bbox.diagonal();
    assert!(
        at.distance(from) <= min_bone * (1.0 + 1e-9),
        "the arm's first joint is {} from the chest's",
        at.distance(from)
    );
    let moved = posed(
        &model,
        &rig,
        arm,
        DQuat::from_rotation_z(30f64.to_radians()),
    );
    let moves = |keep: &dyn Fn(&DVec3) -> bool| moved_range(pts, &moved, keep);
    // The skin half way from the chest to the hand's joint turns with the arm, and no other limb.
    let mid = 0.5 * (from.x + rig.joints[hand].translation.x);
    let upper_arm = moves(&|p| (p.x - mid).abs() < 0.02 * hi.x).0;
    assert!(upper_arm > 0.0, "the upper arm did not turn");
    let other_arm = moves(&|p| p.x < 0.5 * lo.x).1;
    let head = moves(&|p| p.y > hi.y - 0.05 * (hi.y - lo.y)).1;
    assert!(other_arm == 0.0, "the other arm moved by {other_arm}");
    assert!(head == 0.0, "the head moved by {head}");
}

fn validate(file: &Path) {
    if let Some(v) = common::validator() {
        v.validate(file).assert_clean(&file.display().to_string());
    }
}

fn run_ok(args: &[&str]) {
    let out = sssrig(args);
    assert!(
        out.status.success(),
        "sssrig {args:?} failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
}

#[test]
fn every_rigged_sample_passes_the_validator_and_the_folder_run_reports_each() {
    let dir = common::tempdir();
    let out = dir.path().join("rigged");
    let o = sssrig(&[
        "rig",
        samples().to_str().unwrap(),
        "-o",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    for name in sample_names() {
        let file = out.join(format!("{name}.glb"));
        assert!(file.is_file(), "{} missing", file.display());
        validate(&file);
        let doc = gltf::Gltf::open(&file).expect("re-reads");
        assert_eq!(doc.skins().count(), 1, "{name}: one skin");
    }
}

#[test]
fn gltf_output_demo_clip_and_report_are_valid() {
    let dir = common::tempdir();
    let gltf_out = dir.path().join("figure.gltf");
    let report = dir.path().join("report.json");
    let input = sample("stick_figure.glb");
    run_ok(&[
        "rig",
        input.to_str().unwrap(),
        "-o",
        gltf_out.to_str().unwrap(),
        "--demo-animation",
        "--report",
        report.to_str().unwrap(),
        "-q",
    ]);
    assert!(
        dir.path().join("figure.bin").is_file(),
        "the .bin beside it"
    );
    validate(&gltf_out);
    let (doc, _, _) = gltf::import(&gltf_out).expect("re-reads with its buffer");
    let skin = doc.skins().next().expect("a skin");
    assert_eq!(doc.animations().count(), 1, "the demo clip");
    let r: serde_json::Value =
        serde_json::from_slice(&std::fs::read(&report).unwrap()).expect("report JSON");
    assert_eq!(r["joints"].as_u64(), Some(skin.joints().count() as u64));
    for key in ["seconds", "components", "leaves", "vertices_weighted"] {
        assert!(!r[key].is_null(), "report has {key}: {r}");
    }
}

#[test]
fn the_same_input_gives_the_same_bytes_whatever_the_threads() {
    // The bison's proxy is simplified in slabs in parallel and its cuts planned in parallel: the
    // output must not depend on how many threads did the work.
    let dir = common::tempdir();
    let input = sample("wuson.glb");
    let outs: Vec<Vec<u8>> = [None, Some("1"), Some("3")]
        .iter()
        .enumerate()
        .map(|(k, threads)| {
            let p = dir.path().join(format!("{k}.glb"));
            let mut run = std::process::Command::new(env!("CARGO_BIN_EXE_sssrig"));
            run.args([
                "rig",
                input.to_str().unwrap(),
                "-o",
                p.to_str().unwrap(),
                "-q",
            ]);
            if let Some(n) = threads {
                run.env("RAYON_NUM_THREADS", n);
            }
            let out = run.output().expect("the sssrig binary runs");
            assert!(
                out.status.success(),
                "{}",
                String::from_utf8_lossy(&out.stderr)
            );
            std::fs::read(p).unwrap()
        })
        .collect();
    assert!(outs[0] == outs[1], "all threads and one differ");
    assert!(outs[0] == outs[2], "all threads and three differ");
}

#[test]
fn the_proxy_lattice_can_be_placed_elsewhere_and_a_bad_placement_is_refused() {
    let dir = common::tempdir();
    let input = samples().join("frankie.glb");
    let (input, at) = (input.to_str().unwrap(), |f: &str| dir.path().join(f));
    let here = at("default.glb");
    run_ok(&["rig", input, "-o", here.to_str().unwrap()]);
    let moved = at("moved.glb");
    let report = at("moved.json");
    run_ok(&[
        "rig",
        input,
        "-o",
        moved.to_str().unwrap(),
        "--lattice-offset",
        "0.5,0.25,0.75",
        "--report",
        report.to_str().unwrap(),
    ]);
    validate(&moved);
    let report: serde_json::Value =
        serde_json::from_slice(&std::fs::read(&report).unwrap()).unwrap();
    assert!(report["solid"].as_str().unwrap().starts_with("Proxy"));
    // Another placement gives another proxy, so another rig.
    assert_ne!(
        std::fs::read(&here).unwrap(),
        std::fs::read(&moved).unwrap()
    );
    for bad in ["1.5,0,0", "0,0", "a,b,c", "-0.1,0,0"] {
        let out_file = at("bad.glb");
        let out = sssrig(&[
            "rig",
            input,
            "-o",
            out_file.to_str().unwrap(),
            &format!("--lattice-offset={bad}"),
        ]);
        assert!(!out.status.success(), "{bad} was taken");
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(err.contains("--lattice-offset"), "{bad}: {err}");
        assert!(!out_file.exists(), "{bad}: an output was written");
    }
}
