//! Approximate convex decomposition on reference shapes and on the samples (issue 3's checks).

use glam::{DQuat, DVec3};
use sssrig::acd::{acd, AcdOptions, Decomposition};
use sssrig::mesh::Mesh;
use sssrig::shapes;
use sssrig::solid::{solid, Solid, SolidOptions};

/// Decomposes `mesh` with concavity threshold `t` (relative to the diagonal).
fn decompose(mesh: &Mesh, t: f64) -> (Decomposition, Solid) {
    let s = solid(mesh, &SolidOptions::default()).expect("solid");
    let mut d = s
        .decomposition(mesh.bbox().diagonal())
        .expect("decomposition");
    acd(
        &mut d,
        &AcdOptions {
            concavity: t,
            max_parts: 64,
        },
    )
    .expect("acd");
    d.validate().expect("valid tree");
    (d, s)
}

fn check_leaves(d: &Decomposition, t: f64) {
    for l in d.leaves() {
        assert!(
            d.relative_concavity(l) <= t,
            "leaf {l} keeps concavity {}",
            d.relative_concavity(l)
        );
        assert_eq!(d.parts[l].genus, 0, "leaf {l} has a handle");
    }
    let roots: f64 = d
        .parts
        .iter()
        .filter(|p| p.parent.is_none())
        .map(|p| p.measure.volume)
        .sum();
    let leaves: f64 = d.leaves().iter().map(|&l| d.parts[l].measure.volume).sum();
    assert!(
        (roots - leaves).abs() <= 1e-6 * roots,
        "{leaves} vs {roots}"
    );
}

#[test]
fn a_convex_cube_stays_whole() {
    let (d, _) = decompose(&shapes::cube(), 0.02);
    assert_eq!(d.leaves().len(), 1);
}

#[test]
fn an_l_shape_gives_two_parts() {
    let (d, _) = decompose(&shapes::l_shape(), 0.02);
    check_leaves(&d, 0.02);
    assert_eq!(d.leaves().len(), 2);
}

#[test]
fn a_plus_cross_gives_three_to_five_parts() {
    let (d, _) = decompose(&shapes::plus_cross(), 0.02);
    check_leaves(&d, 0.02);
    let n = d.leaves().len();
    assert!((3..=5).contains(&n), "{n} parts");
}

#[test]
fn a_torus_is_cut_into_genus_zero_parts() {
    let torus = shapes::torus(1.0, 0.3, 48, 16).unwrap();
    let (d, _) = decompose(&torus, 0.05);
    check_leaves(&d, 0.05);
    assert!(d.leaves().len() >= 2);
}

#[test]
fn the_stick_figure_gives_a_part_per_limb_head_and_torso() {
    let (d, _) = decompose(&shapes::stick_figure(), 0.03);
    check_leaves(&d, 0.03);
    let leaves = d.leaves();
    // Each limb's tip (hands at ±x, shins, the top of the head) and the waist lie in different parts.
    let tips = [
        DVec3::new(0.85, 1.42, 0.0),
        DVec3::new(-0.85, 1.42, 0.0),
        DVec3::new(0.17, 0.35, 0.0),
        DVec3::new(-0.17, 0.35, 0.0),
        DVec3::new(0.0, 1.73, 0.0),
        DVec3::new(0.0, 1.1, 0.0),
    ];
    let part_of = |p: DVec3| {
        leaves
            .iter()
            .copied()
            .min_by(|&a, &b| nearest(&d, a, p).total_cmp(&nearest(&d, b, p)))
            .unwrap()
    };
    let mut owners: Vec<usize> = tips.iter().map(|&t| part_of(t)).collect();
    owners.sort_unstable();
    owners.dedup();
    assert_eq!(
        owners.len(),
        tips.len(),
        "limbs, head and torso share parts"
    );
    assert!((7..=12).contains(&leaves.len()), "{} parts", leaves.len());
}

fn nearest(d: &Decomposition, part: usize, p: DVec3) -> f64 {
    d.parts[part]
        .component
        .positions
        .iter()
        .map(|q| q.distance(p))
        .fold(f64::INFINITY, f64::min)
}

#[test]
fn rigid_motion_and_scale_do_not_change_the_decomposition() {
    let base = shapes::l_shape();
    let (d0, _) = decompose(&base, 0.02);
    let r = DQuat::from_euler(glam::EulerRot::XYZ, 0.4, -1.1, 2.0);
    let (s, t) = (3.7, DVec3::new(10.0, -4.0, 2.5));
    let moved: Vec<DVec3> = base.positions().iter().map(|&p| r * p * s + t).collect();
    let mesh = Mesh::new(moved, base.triangles().to_vec()).unwrap();
    let (d1, _) = decompose(&mesh, 0.02);
    assert_eq!(d0.leaves().len(), d1.leaves().len());
    let mut v0: Vec<f64> = d0
        .leaves()
        .iter()
        .map(|&l| d0.parts[l].measure.volume * s.powi(3))
        .collect();
    let mut v1: Vec<f64> = d1
        .leaves()
        .iter()
        .map(|&l| d1.parts[l].measure.volume)
        .collect();
    v0.sort_by(f64::total_cmp);
    v1.sort_by(f64::total_cmp);
    for (a, b) in v0.iter().zip(&v1) {
        assert!((a - b).abs() <= 1e-6 * b.abs().max(1.0), "{a} vs {b}");
    }
}

#[test]
fn every_sample_decomposes_and_every_vertex_is_assigned() {
    for name in [
        "webxr_hand_left",
        "0ad_m_naked",
        "bcn_epileptic",
        "frankie",
        "wuson",
        "stick_figure",
        "plus_cross",
        "torus",
    ] {
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("samples")
            .join(format!("{name}.glb"));
        let model = sssrig::Model::load(&path).unwrap();
        let (d, s) = decompose(&model.mesh, 0.05);
        let leaf = d.leaf_of_solid_vertex();
        assert!(
            leaf.iter().all(|&l| (l as usize) < d.parts.len()),
            "{name}: a solid vertex in no leaf"
        );
        assert!(s.mesh.positions().len() == leaf.len(), "{name}");
    }
}

#[test]
fn cuts_planned_together_are_the_cuts_made_one_after_another() {
    // SSS finds the cuts of a level's parts at once and makes them in order; the tree must be the
    // one splitting the parts in turn gives, opening ids included.
    let mesh = shapes::stick_figure();
    let s = solid(&mesh, &SolidOptions::default()).expect("solid");
    let mut one_by_one = s
        .decomposition(mesh.bbox().diagonal())
        .expect("decomposition");
    let first = one_by_one
        .split(0)
        .expect("split")
        .expect("the root can be cut");
    let mut together = one_by_one.clone();
    for &p in &first {
        one_by_one.split(p).expect("split");
    }
    let plans: Vec<_> = first
        .iter()
        .map(|&p| together.plan_split(p, false).expect("plan"))
        .collect();
    for plan in plans.into_iter().flatten() {
        together.make_split(plan).expect("make");
    }
    assert!(
        one_by_one.parts.len() > 1 + first.len(),
        "the pieces were cut again"
    );
    assert_eq!(one_by_one.parts.len(), together.parts.len());
    assert_eq!(one_by_one.opening_planes, together.opening_planes);
    for (a, b) in one_by_one.parts.iter().zip(&together.parts) {
        assert_eq!(a.parent, b.parent);
        assert_eq!(a.children, b.children);
        assert_eq!(a.cut, b.cut);
        assert_eq!(a.component.triangles, b.component.triangles);
        assert_eq!(a.component.tags, b.component.tags);
        assert_eq!(a.component.positions, b.component.positions);
    }
    together.validate().expect("valid tree");
}

#[test]
fn the_crotch_is_cut_below_both_legs_at_once() {
    // The stick figure's deepest pocket is the crotch. A plane just below it crosses both legs;
    // cutting one leg leaves the pocket beside the other, and a slanted cut through the knot
    // leaves a wedge of the hip on the leg. Both legs are cut by one level plane, each leg's cap
    // an opening of its own.
    let mesh = shapes::stick_figure();
    let s = solid(&mesh, &SolidOptions::default()).expect("solid");
    let mut d = s.decomposition(mesh.bbox().diagonal()).expect("tree");
    let children = d.split(0).expect("split").expect("a cut");
    assert_eq!(children.len(), 3, "body and two legs");
    let cut = d.parts[0].cut.clone().expect("cut");
    assert_eq!(cut.openings.len(), 2);
    assert!(cut.plane.normal.y.abs() > 0.99, "{:?}", cut.plane.normal);
    // At the top of the legs: by the crotch, below it.
    let knot = d.parts[0].measure.knot;
    let height = (cut.plane.normal * cut.plane.offset).y - knot.y;
    assert!(height <= 0.0 && height > -0.05 * d.diagonal, "{height}");
    let volume = |i: usize| d.parts[i].measure.volume;
    let total: f64 = children.iter().map(|&c| volume(c)).sum();
    assert!((total - volume(0)).abs() < 1e-6 * volume(0));
    let mut legs: Vec<usize> = children.clone();
    legs.sort_by(|&a, &b| volume(a).total_cmp(&volume(b)));
    let (a, b, body) = (legs[0], legs[1], legs[2]);
    assert!(volume(a) > 0.9 * volume(b), "the legs are alike");
    // Each leg has one cap (its own opening); the body has both.
    let caps = |i: usize| {
        let mut t: Vec<u32> = d.parts[i].component.tags.clone();
        t.retain(|&t| cut.openings.contains(&t));
        t.sort_unstable();
        t.dedup();
        t
    };
    assert_eq!(caps(a).len(), 1);
    assert_eq!(caps(b).len(), 1);
    assert_ne!(caps(a), caps(b));
    assert_eq!(caps(body).len(), 2);
    for &c in &children {
        d.parts[c].component.validate().expect("closed piece");
    }
}

#[test]
fn a_handle_is_opened_through_its_arch_not_through_the_body() {
    // A block 8 × 4 × 4 cells with a slot two cells deep across its top (the deepest pocket, the
    // knot) and a thin ring (one cell across) on its front face from end to end: genus 1. The
    // narrowest plane through the slot's floor that opens the handle cuts the whole block (the
    // plane x = 3, caps of 2 × 8 cells; the block's two halves then hang on the ring); a cut
    // through one of the ring's legs, eight times narrower, opens it too, and is the one made.
    // (Frankie's proxy at one lattice placement: the body's midplane, then the ring it left
    // halved lengthwise, two spines side by side.)
    let mut cells: Vec<[i32; 3]> = Vec::new();
    for x in 0..8 {
        for y in 0..4 {
            for z in 0..4 {
                if !((3..5).contains(&x) && y >= 2) {
                    cells.push([x, y, z]);
                }
            }
        }
    }
    for z in 4..7 {
        cells.push([0, 1, z]);
        cells.push([7, 1, z]);
    }
    cells.extend((1..7).map(|x| [x, 1, 6]));
    let mesh = shapes::polycube(&cells, 1.0).expect("polycube");
    let s = solid(&mesh, &SolidOptions::default()).expect("solid");
    let mut d = s.decomposition(mesh.bbox().diagonal()).expect("tree");
    assert_eq!(d.parts[0].genus, 1);
    let children = d.split(0).expect("split").expect("a cut");
    let cut = d.parts[0].cut.clone().expect("cut");
    let c = &d.parts[children[0]].component;
    let caps: f64 = (c.triangles.iter().zip(&c.tags))
        .filter(|(_, t)| cut.openings.contains(t))
        .map(|(tri, _)| {
            let [a, b, e] = tri.map(|v| c.positions[v as usize]);
            0.5 * (b - a).cross(e - a).length()
        })
        .sum();
    assert_eq!(children.len(), 1, "opening the handle leaves one piece");
    // Both caps of a cut through one of the ring's legs: 2 × 1 cell; through the block, 2 × 8.
    assert!(caps < 4.0, "the caps' area is {caps}");
    assert_eq!(d.parts[children[0]].genus, 0);
}
