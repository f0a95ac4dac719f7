//! SSS skeletons on the reference shapes and the samples (issue 4's checks): topology, the paper's
//! Figure 4, handles, robustness to noise and deformation (Table 2), and invariance.

use glam::{DQuat, DVec3};
use sssrig::mesh::{perturb, Mesh};
use sssrig::shapes;
use sssrig::skeleton::compare::distances;
use sssrig::skeleton::{Method, Skeleton};
use sssrig::solid::{solid, SolidKind, SolidOptions};
use sssrig::sss::{sss, SssOptions, SssResult};

fn run(mesh: &Mesh, opts: &SssOptions) -> SssResult {
    run_with(mesh, &SolidOptions::default(), opts)
}

fn run_with(mesh: &Mesh, solid_opts: &SolidOptions, opts: &SssOptions) -> SssResult {
    let s = solid(mesh, solid_opts).expect("solid");
    let r = sss(s.decomposition(mesh.size()).expect("decomposition"), opts).expect("sss");
    r.decomposition.validate().expect("valid tree");
    r
}

fn max_degree(s: &Skeleton) -> usize {
    s.degrees().into_iter().max().unwrap_or(0)
}

#[test]
fn the_stick_figure_has_a_leaf_per_limb_and_one_for_the_head() {
    let r = run(&shapes::stick_figure(), &SssOptions::default());
    let s = r.skeleton();
    assert_eq!(s.leaves(), 5, "leaves");
    assert_eq!(s.connected_components(), 1);
    assert_eq!(s.cycles(), 0);
    // Every level is one connected graph too, one per level, the last the final skeleton (the
    // earlier ones are extracted afterwards, from each level's parts).
    assert!(r.skeletons().iter().all(|k| k.connected_components() == 1));
    assert_eq!(r.skeletons().len(), r.levels.len());
    assert_eq!(r.skeletons().last(), Some(s));
    assert!(
        r.skeletons()[0].joints.len() < s.joints.len(),
        "the coarsest level is coarser"
    );
}

#[test]
fn the_cross_gets_crossing_segments_by_principal_axis_but_not_by_centroids() {
    let cross = shapes::plus_cross();
    let pa = run(&cross, &SssOptions::default());
    let centroid = run(
        &cross,
        &SssOptions {
            method: Method::Centroid,
            ..Default::default()
        },
    );
    // The paper's Figure 4: the same decomposition, a four-way crossing only with the axis.
    assert_eq!(pa.parts().len(), centroid.parts().len());
    assert_eq!(max_degree(pa.skeleton()), 4);
    assert!(max_degree(centroid.skeleton()) <= 2);
    assert_eq!(pa.skeleton().leaves(), 4);
    assert_eq!(centroid.skeleton().leaves(), 2);
}

#[test]
fn the_torus_gets_a_cycle() {
    let torus = shapes::torus(1.0, 0.3, 64, 24).unwrap();
    let r = run(&torus, &SssOptions::default());
    assert!(r.skeleton().cycles() >= 1);
    assert!(r
        .parts()
        .iter()
        .all(|&p| r.decomposition.parts[p].genus == 0));
}

/// A sample's mesh welded by position alone, its split seams left open (this proxy is the one
/// the tests below were written for; zipped, the seams change it, as a lattice shift does).
fn unzipped(name: &str) -> Mesh {
    let model = sssrig::Model::load(&sample(name)).unwrap();
    let (p, t) = (&model.scene.positions, &model.scene.triangles);
    Mesh::welded(p, t, sssrig::mesh::DEFAULT_WELD_TOLERANCE).unwrap()
}

#[test]
fn a_character_keeps_a_cycle_per_handle() {
    // The BCN character's left arm touches its side: the hand rests on the hip and the forearm
    // lies within a voxel or two of the waist. Its own surface keeps them apart (its solid is
    // that surface, zipped, without its eyes and teeth), but a proxy made of it, as of any asset
    // whose surface is not closed, fuses them: it plugs the narrow tunnel between forearm and
    // waist (genus 2 without the plug, depending on the lattice's placement) and keeps the ring
    // through the arm: genus 1. Its first cut opens the ring through the hip, and later cuts
    // split that cap; the cycle must stay at the hip, not be given up for the hand's touch.
    let mesh = unzipped("bcn_epileptic");
    let proxy = SolidOptions {
        max_exact_triangles: 0,
        ..Default::default()
    };
    let s = solid(&mesh, &proxy).unwrap();
    assert!(matches!(s.kind, SolidKind::Proxy { .. }));
    let genus: u32 = s.shells.iter().map(|c| c.genus()).sum();
    assert_eq!(genus, 1);
    let r = sss(
        s.decomposition(mesh.size()).unwrap(),
        &SssOptions::default(),
    )
    .unwrap();
    assert_eq!(r.skeleton().cycles(), genus as usize);
}

#[test]
fn noise_does_not_change_the_topology() {
    // At the defaults the surface filter is on: 0.5% noise would otherwise leave the arms about
    // 70% convex, and they would be cut into link-long pieces (D_O² ≈ 20).
    let base = shapes::stick_figure();
    let r0 = run(&base, &SssOptions::default());
    let amplitude = 0.005 * base.bbox().diagonal();
    for seed in 1u64..=8 {
        let noisy = perturb::noisy(&base, amplitude, &mut perturb::Lcg(seed)).unwrap();
        let r1 = run(&noisy, &SssOptions::default());
        let d = distances(r0.skeleton(), r1.skeleton());
        assert_eq!(d.d_o2, 0, "seed {seed}: D_O = {}, D_O² = {}", d.d_o, d.d_o2);
    }
    // And the filter leaves the clean figure's skeleton as it is.
    let unfiltered = SolidOptions {
        denoise: None,
        ..Default::default()
    };
    let r2 = run_with(&base, &unfiltered, &SssOptions::default());
    assert_eq!(distances(r0.skeleton(), r2.skeleton()).d_o2, 0);
}

#[test]
fn a_posed_copy_has_the_same_topology() {
    let model = sssrig::Model::load(&sample("stick_figure")).unwrap();
    let rigged = sssrig::rig::build::auto_rig(&model, &Default::default()).unwrap();
    let rig = &rigged.rig;
    // Raise the left arm and bend the right one, by rotating the joints nearest the shoulders.
    let nearest = |p: DVec3| {
        (0..rig.joints.len())
            .min_by(|&a, &b| {
                rig.joints[a]
                    .translation
                    .distance(p)
                    .total_cmp(&rig.joints[b].translation.distance(p))
            })
            .unwrap()
    };
    let poses = [
        (
            nearest(DVec3::new(0.4, 1.42, 0.0)),
            DQuat::from_rotation_z(0.5),
        ),
        (
            nearest(DVec3::new(-0.55, 1.42, 0.0)),
            DQuat::from_rotation_y(0.6),
        ),
    ];
    let posed = pose(&model, rig, &poses);
    let r0 = run(&model.mesh, &SssOptions::default());
    let r1 = run(&posed, &SssOptions::default());
    let d = distances(r0.skeleton(), r1.skeleton());
    assert_eq!(d.d_o2, 0, "D_O = {}, D_O² = {}", d.d_o, d.d_o2);
}

/// The welded mesh of `model` skinned by `rig` with joint rotations `poses` (linear blend
/// skinning: each joint's rotation applies about its rest position to its whole subtree).
fn pose(model: &sssrig::Model, rig: &sssrig::rig::Rig, poses: &[(usize, DQuat)]) -> Mesh {
    let n = rig.joints.len();
    let mut world = vec![glam::DMat4::IDENTITY; n];
    for j in 0..n {
        let parent = rig.joints[j]
            .parent
            .map_or(glam::DMat4::IDENTITY, |p| world[p]);
        let local = poses
            .iter()
            .find(|p| p.0 == j)
            .map_or(glam::DMat4::IDENTITY, |&(_, q)| {
                let c = rig.joints[j].translation;
                glam::DMat4::from_translation(c)
                    * glam::DMat4::from_quat(q)
                    * glam::DMat4::from_translation(-c)
            });
        world[j] = parent * local;
    }
    let mut positions = model.mesh.positions().to_vec();
    for (o, &w) in model.mesh.original_to_welded().iter().enumerate() {
        if w == sssrig::mesh::UNUSED {
            continue;
        }
        let p = model.scene.positions[o];
        let weights = rig.weights[o];
        positions[w as usize] = weights
            .influences()
            .map(|(j, x)| world[j as usize].transform_point3(p) * x as f64)
            .sum();
    }
    Mesh::new(positions, model.mesh.triangles().to_vec()).unwrap()
}

#[test]
fn a_turned_copy_of_a_proxy_character_gets_the_turned_proxy() {
    // Open game meshes go through the voxel proxy; its lattice follows the mesh's principal frame,
    // so a turned and scaled character gets the same proxy, turned and scaled (on the world's axes
    // it got another proxy, and the skeleton changed with it). Not for an exactly mirror-symmetric
    // mesh (the 0 A.D. character): no skew tells which way its frame's left-right axis points, and
    // a flipped axis lays the lattice mirrored, which gives another proxy.
    for name in ["bcn_epileptic", "wuson", "frankie"] {
        let model = sssrig::Model::load(&sample(name)).unwrap();
        let r = DQuat::from_euler(glam::EulerRot::XYZ, -0.4, 1.2, 0.3);
        let motion = |p: DVec3| r * p * 2.5 + DVec3::new(1.0, -2.0, 7.0);
        let moved = perturb::mapped(&model.mesh, motion).unwrap();
        // The iso-surface itself, before its simplification (which breaks ties between equal
        // collapse costs by rounding, so the two simplified proxies can differ by a collapse).
        let raw = SolidOptions {
            simplify: 0.0,
            max_exact_triangles: 0,
            ..Default::default()
        };
        let (a, b) = (
            solid(&model.mesh, &raw).unwrap(),
            solid(&moved, &raw).unwrap(),
        );
        assert_eq!(a.mesh.triangles().len(), b.mesh.triangles().len(), "{name}");
        let tolerance = 1e-6 * moved.bbox().diagonal();
        // Every vertex, moved, is a vertex of the other proxy.
        let far = a
            .mesh
            .positions()
            .iter()
            .map(|&p| {
                let q = motion(p);
                b.mesh
                    .positions()
                    .iter()
                    .map(|v| v.distance(q))
                    .fold(f64::INFINITY, f64::min)
            })
            .fold(0.0, f64::max);
        assert!(far <= tolerance, "{name}: a proxy vertex is {far} off");
    }
}

fn sample(name: &str) -> std::path::PathBuf {
    std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("samples")
        .join(format!("{name}.glb"))
}

#[test]
fn rigid_motion_and_scale_move_the_skeleton_with_the_mesh() {
    let base = shapes::stick_figure();
    let r0 = run(&base, &SssOptions::default());
    for (angles, s, t) in [
        ([0.7, 0.2, -1.3], 0.37, DVec3::new(-3.0, 12.0, 0.5)),
        ([1.1, -0.4, 0.3], 2.5, DVec3::new(40.0, -7.0, 3.0)),
        ([-2.2, 0.5, 1.7], 1.0, DVec3::ZERO),
    ] {
        let r = DQuat::from_euler(glam::EulerRot::XYZ, angles[0], angles[1], angles[2]);
        moves_with_the_mesh(&base, &r0, |p| r * p * s + t);
    }
}

/// The skeleton of `base` moved by `motion` is the skeleton `r0` of `base`, moved.
fn moves_with_the_mesh(base: &Mesh, r0: &SssResult, motion: impl Fn(DVec3) -> DVec3) {
    let moved = perturb::mapped(base, &motion).unwrap();
    let r1 = run(&moved, &SssOptions::default());
    let (a, b) = (r0.skeleton(), r1.skeleton());
    assert_eq!(a.joints.len(), b.joints.len(), "joints");
    assert_eq!(a.bones.len(), b.bones.len(), "bones");
    // Each joint, moved, lands on a joint of the moved mesh's skeleton; bones map to bones.
    let tolerance = 1e-4 * moved.bbox().diagonal();
    let image: Vec<usize> = a
        .joints
        .iter()
        .map(|&p| {
            let q = motion(p);
            let (k, d) = b
                .joints
                .iter()
                .enumerate()
                .map(|(k, j)| (k, j.distance(q)))
                .min_by(|x, y| x.1.total_cmp(&y.1))
                .unwrap();
            assert!(
                d <= tolerance,
                "joint {p} moved to {q} has no counterpart (nearest {d})"
            );
            k
        })
        .collect();
    let mut mapped: Vec<[usize; 2]> = a
        .bones
        .iter()
        .map(|&[x, y]| [image[x].min(image[y]), image[x].max(image[y])])
        .collect();
    let mut theirs: Vec<[usize; 2]> = b.bones.iter().map(|&[x, y]| [x.min(y), x.max(y)]).collect();
    mapped.sort_unstable();
    theirs.sort_unstable();
    assert_eq!(mapped, theirs, "the same graph");
}

#[test]
fn every_sample_gives_one_connected_skeleton_per_solid_with_joints_inside() {
    for name in [
        "webxr_hand_left",
        "0ad_m_naked",
        "bcn_epileptic",
        "frankie",
        "wuson",
        "stick_figure",
        "plus_cross",
        "torus",
        "cube",
        "l_shape",
    ] {
        let model = sssrig::Model::load(&sample(name)).unwrap();
        let s = solid(&model.mesh, &Default::default()).unwrap();
        let shells = s.shells.len();
        let r = sss(
            s.decomposition(model.mesh.size()).unwrap(),
            &SssOptions::default(),
        )
        .unwrap();
        let sk = r.skeleton();
        assert_eq!(
            sk.connected_components(),
            shells,
            "{name}: one skeleton per solid"
        );
        let outside = sk
            .joints
            .iter()
            // Inside a closed surface whatever the orientation of its shell: |winding number| = 1.
            .filter(|&&j| sssrig::mesh::winding::winding_number(&s.mesh, j).abs() < 0.5)
            .count();
        eprintln!(
            "{name}: {} joints, {outside} outside the solid",
            sk.joints.len()
        );
        assert_eq!(
            outside,
            0,
            "{name}: {outside} of {} joints outside",
            sk.joints.len()
        );
    }
}

#[test]
fn options_out_of_range_are_refused() {
    let cube = shapes::cube();
    let s = solid(&cube, &Default::default()).unwrap();
    for opts in [
        SssOptions {
            tau: -0.1,
            ..Default::default()
        },
        SssOptions {
            max_concavity: f64::NAN,
            ..Default::default()
        },
        SssOptions {
            min_link: f64::INFINITY,
            ..Default::default()
        },
    ] {
        let e = sss(s.decomposition(cube.size()).unwrap(), &opts).unwrap_err();
        assert!(e.to_string().contains("finite"), "{e}");
    }
}

/// The area of the cut that split part `p` (one side of its caps), if it was split.
fn cut_area(d: &sssrig::acd::Decomposition, p: usize) -> Option<f64> {
    let cut = d.parts[p].cut.as_ref()?;
    let both: f64 = (d.parts[p].children.iter().map(|&c| &d.parts[c].component))
        .flat_map(|c| {
            (c.triangles.iter().zip(&c.tags))
                .filter(|(_, tag)| cut.openings.contains(tag))
                .map(|(t, _)| {
                    let [a, b, e] = t.map(|v| c.positions[v as usize]);
                    0.5 * (b - a).cross(e - a).length()
                })
        })
        .sum();
    Some(both / 2.0)
}

#[test]
fn an_opened_ring_is_cut_across_not_down_the_body() {
    // At these lattice placements BCN's proxy (asked for: its own surface, zipped, is closed)
    // fuses a hand to a hip (a handle); once the handle is
    // opened, the ring it leaves was cut near the point farthest from its cap, the top of the
    // head, where the only planes that part the ring's two sides run down the whole body: cuts of
    // 0.97 to 1.04 vol^(2/3) of the solid. Cut where the ring is narrowest, they are limbs' and
    // the torso's cross-sections.
    let mesh = unzipped("bcn_epileptic");
    let placements = [
        [0.3192, 0.171, 0.0497],
        [0.9575, 0.5131, 0.1491],
        [0.0534, 0.8683, 0.8976],
        [0.9684, 0.8946, 0.1958],
    ];
    for offset in placements {
        let mut opts = SolidOptions {
            max_exact_triangles: 0,
            ..Default::default()
        };
        opts.proxy.offset = offset;
        let d = run_with(&mesh, &opts, &SssOptions::default()).decomposition;
        let whole = d.parts[0].measure.volume.powf(2.0 / 3.0);
        let widest = (0..d.parts.len())
            .filter_map(|p| cut_area(&d, p))
            .fold(0.0, f64::max);
        assert!(
            widest < 0.6 * whole,
            "{offset:?}: a cut of {}",
            widest / whole
        );
    }
}

#[test]
fn a_part_cut_open_can_still_be_cut() {
    // At this lattice placement a first cut opens a handle of Frankie's proxy (genus 2) and
    // leaves both its caps on the part; every later plane crosses them in two loops that touch
    // where it crosses their rim. Those loops were taken for a loop and its hole, so every cut of
    // the part failed to cap, and Frankie's body, head, legs and an arm stayed one part (3 parts
    // in all, 9 joints). No part with Err(C, S) above τ may be left that is not small.
    let model = sssrig::Model::load(&sample("frankie")).unwrap();
    let mut opts = SolidOptions::default();
    opts.proxy.offset = [0.7876, 0.5657, 0.7455];
    let r = run_with(&model.mesh, &opts, &SssOptions::default());
    let d = &r.decomposition;
    let whole: f64 = (d.parts.iter())
        .filter(|p| p.parent.is_none())
        .map(|p| p.measure.volume)
        .sum();
    for &p in r.parts() {
        let share = d.parts[p].measure.volume / whole;
        assert!(
            r.errors[p] <= SssOptions::default().tau || share < 0.03,
            "part {p} ({share:.3} of the volume) has error {:.3}",
            r.errors[p]
        );
    }
}
