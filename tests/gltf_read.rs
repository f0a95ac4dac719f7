//! Reading glTF: every container and buffer form, every triangle mode, sparse and quantized
//! accessors, node transforms, instancing, skipped primitives and skinned input; the mesh facts
//! compared with values known by construction.

mod common;

use common::builder::*;
use common::shapes::{self, Shape};
use serde_json::json;
use sssrig::mesh::{Mesh, MeshFacts, DEFAULT_WELD_TOLERANCE};
use std::path::Path;

const EPS: f64 = 1e-5;

fn facts(path: &Path) -> MeshFacts {
    let model = sssrig::Model::load(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    model.mesh.validate().expect("a valid mesh");
    model.mesh.facts()
}

fn close(a: f64, b: f64) -> bool {
    (a - b).abs() <= EPS * (1.0 + b.abs())
}

fn assert_bbox(f: &MeshFacts, min: [f64; 3], max: [f64; 3]) {
    let (lo, hi) = (f.bbox.min.to_array(), f.bbox.max.to_array());
    for k in 0..3 {
        assert!(
            close(lo[k], min[k]) && close(hi[k], max[k]),
            "bbox {lo:?}..{hi:?}, want {min:?}..{max:?}"
        );
    }
}

/// The facts of a closed unit cube, however it was stored.
fn assert_unit_cube(f: &MeshFacts) {
    assert_eq!((f.vertices, f.triangles, f.shells), (8, 12, 1), "{f:?}");
    assert!(f.closed && f.orientable, "{f:?}");
    assert_eq!((f.boundary_loops, f.non_manifold_edges), (0, 0));
    assert_eq!(f.genus, Some(0));
    assert!(
        close(f.volume.expect("closed"), 1.0),
        "volume {:?}",
        f.volume
    );
    assert_bbox(f, [0.0; 3], [1.0; 3]);
}

fn cube_builder() -> GltfBuilder {
    let (p, i) = shapes::unit_cube();
    GltfBuilder::triangles(&p, &i)
}

#[test]
fn glb_cube_has_the_facts_of_a_unit_cube() {
    let dir = common::tempdir();
    let path = dir.path().join("cube.glb");
    cube_builder().write_glb(&path);
    let f = facts(&path);
    assert_unit_cube(&f);
    assert_eq!(f.original_vertices, 8);
}

#[test]
fn gltf_with_an_external_bin_whose_name_needs_percent_encoding() {
    let dir = common::tempdir();
    let path = dir.path().join("cube.gltf");
    let bin = "my cube #1 (100%).bin";
    cube_builder().write_gltf(&path, bin);
    assert!(dir.path().join(bin).is_file());
    let json: serde_json::Value = serde_json::from_slice(&std::fs::read(&path).unwrap()).unwrap();
    assert_eq!(
        json["buffers"][0]["uri"],
        "my%20cube%20%231%20%28100%25%29.bin"
    );
    assert_unit_cube(&facts(&path));
}

#[test]
fn gltf_with_a_data_uri_buffer() {
    let dir = common::tempdir();
    let path = dir.path().join("cube.gltf");
    cube_builder().write_gltf_embedded(&path);
    assert_eq!(common::listing(dir.path()), vec!["cube.gltf"]);
    assert_unit_cube(&facts(&path));
}

#[test]
fn unindexed_triangles() {
    let dir = common::tempdir();
    let mut b = GltfBuilder::new();
    let prim = b.primitive(&shapes::unindexed(&shapes::unit_cube()), None, TRIANGLES);
    let mesh = b.mesh(vec![prim]);
    let node = b.node(json!({"mesh": mesh}));
    b.scene(&[node]);
    let path = dir.path().join("soup.glb");
    b.write_glb(&path);
    let f = facts(&path);
    assert_unit_cube(&f);
    assert_eq!(f.original_vertices, 36);
}

/// A mesh of one primitive per face list, each in `mode`, indexed or not.
fn faces_asset(faces: &[Vec<[f32; 3]>], mode: u32, indexed: bool) -> GltfBuilder {
    let mut b = GltfBuilder::new();
    let prims = faces
        .iter()
        .map(|f| {
            let idx: Vec<u32> = (0..f.len() as u32).collect();
            b.primitive(f, indexed.then_some(&idx[..]), mode)
        })
        .collect();
    let mesh = b.mesh(prims);
    let node = b.node(json!({"mesh": mesh}));
    b.scene(&[node]);
    b
}

#[test]
fn triangle_strips_and_fans_indexed_or_not() {
    let dir = common::tempdir();
    for (name, faces, mode) in [
        ("strip", shapes::cube_strips(), TRIANGLE_STRIP),
        ("fan", shapes::cube_fans(), TRIANGLE_FAN),
    ] {
        for indexed in [true, false] {
            let path = dir.path().join(format!("{name}-{indexed}.glb"));
            faces_asset(&faces, mode, indexed).write_glb(&path);
            let f = facts(&path);
            assert_unit_cube(&f);
            assert_eq!(f.original_vertices, 24, "{name}");
        }
    }
}

#[test]
fn a_longer_strip_alternates_its_winding() {
    // One strip zig-zagging over a 1 × 3 band of the plane z = 0: 8 vertices, 6 triangles, all
    // facing the same way, so the surface is orientable with one boundary loop.
    let dir = common::tempdir();
    let strip: Vec<[f32; 3]> = (0..8)
        .map(|i| [(i / 2) as f32, (i % 2) as f32, 0.0])
        .collect();
    let path = dir.path().join("band.glb");
    faces_asset(&[strip], TRIANGLE_STRIP, false).write_glb(&path);
    let f = facts(&path);
    assert_eq!((f.vertices, f.triangles, f.boundary_loops), (8, 6, 1));
    assert!(f.orientable && !f.closed);
    assert_eq!((f.genus, f.volume), (None, None));
}

#[test]
fn sparse_accessor_replaces_base_values() {
    let dir = common::tempdir();
    let (mut p, i) = shapes::unit_cube();
    p[7] = [5.0, 5.0, 5.0]; // wrong in the base data, corrected by the sparse values
    let mut b = GltfBuilder::triangles(&p, &i);
    let idx = b.view(&7u16.to_le_bytes(), None);
    let values: Vec<u8> = [1.0f32, 1.0, 1.0]
        .iter()
        .flat_map(|v| v.to_le_bytes())
        .collect();
    let val = b.view(&values, None);
    b.json["accessors"][0]["sparse"] = json!({"count": 1,
        "indices": {"bufferView": idx, "componentType": UNSIGNED_SHORT},
        "values": {"bufferView": val}});
    b.json["accessors"][0]["max"] = json!([1.0, 1.0, 1.0]);
    let path = dir.path().join("sparse.glb");
    b.write_glb(&path);
    assert_unit_cube(&facts(&path));
}

#[test]
fn sparse_accessor_without_base_data() {
    let dir = common::tempdir();
    let (p, i) = shapes::unit_cube();
    let mut b = GltfBuilder::triangles(&p, &i);
    // Vertices 1..8 come from sparse values; vertex 0 stays at the implicit zero.
    let indices: Vec<u8> = (1..8u8).collect();
    let idx = b.view(&indices, None);
    let values: Vec<u8> = p[1..]
        .iter()
        .flatten()
        .flat_map(|v| v.to_le_bytes())
        .collect();
    let val = b.view(&values, None);
    let acc = &mut b.json["accessors"][0];
    acc.as_object_mut().unwrap().remove("bufferView");
    acc["sparse"] = json!({"count": 7,
        "indices": {"bufferView": idx, "componentType": UNSIGNED_BYTE},
        "values": {"bufferView": val}});
    let path = dir.path().join("sparse-only.glb");
    b.write_glb(&path);
    assert_unit_cube(&facts(&path));
}

#[test]
fn khr_mesh_quantization_normalized_short_positions() {
    // The cube [−1, 1]³ stored as normalized shorts (±32767 ↦ ±1), scaled by ½ and moved by ½ in
    // its node: the unit cube again.
    let dir = common::tempdir();
    let (p, i) = shapes::unit_cube();
    let mut b = GltfBuilder::new();
    let shorts: Vec<u8> = p
        .iter()
        .flat_map(|v| {
            let mut e: Vec<u8> = v
                .iter()
                .flat_map(|&c| (if c > 0.5 { 32767i16 } else { -32767 }).to_le_bytes())
                .collect();
            e.extend_from_slice(&[0, 0]); // each element padded to 8 bytes (§3.6.2.4)
            e
        })
        .collect();
    let view = b.view(&shorts, Some(ARRAY_BUFFER));
    b.json["bufferViews"][view]["byteStride"] = json!(8);
    let pos = b.push(
        "accessors",
        json!({"bufferView": view, "componentType": SHORT, "normalized": true,
        "count": 8, "type": "VEC3", "min": [-32767, -32767, -32767], "max": [32767, 32767, 32767]}),
    );
    let ind = b.indices(&i);
    let mesh = b.mesh(vec![
        json!({"attributes": {"POSITION": pos}, "indices": ind}),
    ]);
    let node =
        b.node(json!({"mesh": mesh, "scale": [0.5, 0.5, 0.5], "translation": [0.5, 0.5, 0.5]}));
    b.scene(&[node]);
    b.uses_extension("KHR_mesh_quantization", true);
    let path = dir.path().join("quantized.glb");
    b.write_glb(&path);
    assert_unit_cube(&facts(&path));
}

#[test]
fn nested_node_transforms_give_world_positions() {
    // grandparent: matrix translating by (0, 0, 5); parent: rotation of 90° about z then
    // translation (10, 0, 0); child: scale 2. The cube [0, 1]³ becomes [0, 2]³, rotated to
    // x ∈ [−2, 0], y ∈ [0, 2], moved to x ∈ [8, 10], z ∈ [5, 7]; its volume is 8.
    let dir = common::tempdir();
    let mut b = cube_builder();
    b.json["nodes"][0]["scale"] = json!([2.0, 2.0, 2.0]);
    let h = std::f32::consts::FRAC_1_SQRT_2;
    let parent = b.node(
        json!({"children": [0], "rotation": [0.0, 0.0, h, h], "translation": [10.0, 0.0, 0.0]}),
    );
    let mut m = [0.0f32; 16];
    (m[0], m[5], m[10], m[15], m[14]) = (1.0, 1.0, 1.0, 1.0, 5.0);
    let grand = b.node(json!({"children": [parent], "matrix": m}));
    b.scene(&[grand]);
    let path = dir.path().join("nested.glb");
    b.write_glb(&path);
    let f = facts(&path);
    assert_eq!((f.vertices, f.triangles), (8, 12));
    assert!(close(f.volume.unwrap(), 8.0), "{:?}", f.volume);
    assert_bbox(&f, [8.0, 0.0, 5.0], [10.0, 2.0, 7.0]);
}

#[test]
fn several_meshes_and_primitives() {
    // Mesh 0: two primitives, a cube and a cube moved by 3 in x; mesh 1: a torus far away.
    let dir = common::tempdir();
    let (p, i) = shapes::unit_cube();
    let (tp, ti) = shapes::torus(16, 8, 2.0, 0.5);
    let mut b = GltfBuilder::new();
    let a = b.primitive(&p, Some(&i), TRIANGLES);
    let c = b.primitive(
        &shapes::translated(&p, [3.0, 0.0, 0.0]),
        Some(&i),
        TRIANGLES,
    );
    let t = b.primitive(
        &shapes::translated(&tp, [0.0, 0.0, 10.0]),
        Some(&ti),
        TRIANGLES,
    );
    let m0 = b.mesh(vec![a, c]);
    let m1 = b.mesh(vec![t]);
    let n0 = b.node(json!({"mesh": m0}));
    let n1 = b.node(json!({"mesh": m1}));
    b.scene(&[n0, n1]);
    let path = dir.path().join("several.glb");
    b.write_glb(&path);
    let f = facts(&path);
    assert_eq!(f.shells, 3);
    assert_eq!(f.vertices, 8 + 8 + 16 * 8);
    assert_eq!(f.triangles, 12 + 12 + 2 * 16 * 8);
    assert!(f.closed);
    assert_eq!(f.genus, Some(1), "two spheres and a torus");
    let genera: Vec<_> = f.shell_list.iter().map(|s| s.genus).collect();
    assert_eq!(genera, vec![Some(0), Some(0), Some(1)]);
}

#[test]
fn a_mesh_drawn_by_two_nodes_counts_twice() {
    let dir = common::tempdir();
    let mut b = cube_builder();
    let second = b.node(json!({"mesh": 0, "translation": [5.0, 0.0, 0.0]}));
    b.scene(&[0, second]);
    let path = dir.path().join("instanced.glb");
    b.write_glb(&path);
    let model = sssrig::Model::load(&path).unwrap();
    assert_eq!(model.scene.instances.len(), 2);
    let f = model.mesh.facts();
    assert_eq!(
        (f.vertices, f.triangles, f.shells, f.original_vertices),
        (16, 24, 2, 16)
    );
    assert!(close(f.volume.unwrap(), 2.0));
    assert_bbox(&f, [0.0; 3], [6.0, 1.0, 1.0]);
}

#[test]
fn points_and_lines_are_skipped_with_a_warning() {
    let dir = common::tempdir();
    let (p, i) = shapes::unit_cube();
    let mut b = GltfBuilder::new();
    let tri = b.primitive(&p, Some(&i), TRIANGLES);
    let points = b.primitive(&[[9.0, 9.0, 9.0], [8.0, 8.0, 8.0]], None, POINTS);
    let lines = b.primitive(&[[-9.0, 0.0, 0.0], [-8.0, 0.0, 0.0]], None, LINES);
    let mesh = b.mesh(vec![tri, points, lines]);
    let node = b.node(json!({"mesh": mesh}));
    b.scene(&[node]);
    let path = dir.path().join("mixed.glb");
    b.write_glb(&path);
    let out = common::sssrig(&["inspect", "--json", path.to_str().unwrap()]);
    assert!(out.status.success());
    let warnings = common::stderr_lines(&out);
    assert_eq!(warnings.len(), 2, "{warnings:?}");
    assert!(
        warnings[0].contains("warning") && warnings[0].contains("Points"),
        "{warnings:?}"
    );
    assert!(
        warnings[1].contains("warning") && warnings[1].contains("Lines"),
        "{warnings:?}"
    );
    let f = facts(&path);
    assert_unit_cube(&f);
}

#[test]
fn only_points_is_an_error_not_a_mesh() {
    let dir = common::tempdir();
    let mut b = GltfBuilder::new();
    let points = b.primitive(&[[9.0, 9.0, 9.0], [8.0, 8.0, 8.0]], None, POINTS);
    let mesh = b.mesh(vec![points]);
    let node = b.node(json!({"mesh": mesh}));
    b.scene(&[node]);
    let path = dir.path().join("points.glb");
    b.write_glb(&path);
    let err = sssrig::Model::load(&path).unwrap_err();
    assert!(err.to_string().contains("no triangle"), "{err}");
}

#[test]
fn the_default_scene_is_read_not_the_first() {
    let dir = common::tempdir();
    let mut b = cube_builder();
    let (tp, ti) = shapes::torus(12, 6, 2.0, 0.5);
    let prim = b.primitive(&tp, Some(&ti), TRIANGLES);
    let mesh = b.mesh(vec![prim]);
    let torus = b.node(json!({"mesh": mesh}));
    b.json["scenes"] = json!([{"nodes": [0]}, {"nodes": [torus]}]);
    b.json["scene"] = json!(1);
    let path = dir.path().join("scenes.glb");
    b.write_glb(&path);
    let f = facts(&path);
    assert_eq!((f.vertices, f.genus), (72, Some(1)));
}

#[test]
fn torus_has_genus_one() {
    let dir = common::tempdir();
    let (p, i) = shapes::torus(24, 12, 1.0, 0.3);
    let path = dir.path().join("torus.glb");
    GltfBuilder::triangles(&p, &i).write_glb(&path);
    let f = facts(&path);
    assert_eq!((f.vertices, f.triangles, f.shells), (288, 576, 1));
    assert!(f.closed);
    assert_eq!(f.genus, Some(1));
    // Its faces are planar trapezoids, so it is a ring of 24 wedges joining regular 12-gons of
    // area A = (m/2) r² sin(2π/m), centroid at distance R from the axis; each wedge holds
    // sin(2π/n) R A (Pappus's theorem for the chordal segment), in all V = n sin(2π/n) R A.
    use std::f64::consts::TAU;
    let (n, m, big, small) = (24.0, 12.0, 1.0, 0.3f64);
    let area = m / 2.0 * small * small * (TAU / m).sin();
    let want = n * (TAU / n).sin() * big * area;
    let v = f.volume.unwrap();
    assert!((v - want).abs() < 1e-5 * want, "volume {v}, want {want}");
}

#[test]
fn cube_split_at_uv_seams_welds_to_eight_vertices() {
    let dir = common::tempdir();
    let (p, i) = shapes::seam_cube();
    let (normals, uvs, _) = shapes::seam_cube_attributes();
    let mut b = GltfBuilder::triangles(&p, &i);
    let n = b.vec3(&normals);
    let uv_flat: Vec<f32> = uvs.iter().flatten().copied().collect();
    let t = b.floats(&uv_flat, "VEC2", Some(ARRAY_BUFFER));
    b.json["meshes"][0]["primitives"][0]["attributes"]["NORMAL"] = json!(n);
    b.json["meshes"][0]["primitives"][0]["attributes"]["TEXCOORD_0"] = json!(t);
    let path = dir.path().join("seams.glb");
    b.write_glb(&path);
    let model = sssrig::Model::load(&path).unwrap();
    let f = model.mesh.facts();
    assert_eq!(f.original_vertices, 24);
    assert_unit_cube(&f);
    // Every welded vertex is the corner its three seam copies share.
    let map = model.mesh.original_to_welded();
    for (o, &w) in map.iter().enumerate() {
        let welded = model.mesh.positions()[w as usize].as_vec3().to_array();
        assert_eq!(welded, p[o], "original vertex {o}");
    }
}

#[test]
fn open_box_has_one_boundary_loop() {
    let dir = common::tempdir();
    let (p, i) = shapes::open_box();
    let path = dir.path().join("open.glb");
    GltfBuilder::triangles(&p, &i).write_glb(&path);
    let f = facts(&path);
    assert_eq!(
        (f.vertices, f.triangles, f.shells, f.boundary_loops),
        (8, 10, 1, 1)
    );
    assert!(!f.closed);
    assert_eq!((f.genus, f.volume), (None, None));
}

#[test]
fn a_fin_makes_a_non_manifold_edge() {
    let dir = common::tempdir();
    let (p, i): Shape = shapes::fin();
    let path = dir.path().join("fin.glb");
    GltfBuilder::triangles(&p, &i).write_glb(&path);
    let f = facts(&path);
    assert_eq!((f.vertices, f.triangles, f.non_manifold_edges), (5, 3, 1));
    assert!(!f.closed);
}

#[test]
fn inspect_json_has_the_keys_of_the_issue() {
    let dir = common::tempdir();
    let path = dir.path().join("cube.glb");
    cube_builder().write_glb(&path);
    let j = common::inspect_json(&path);
    for key in [
        "vertices",
        "triangles",
        "shells",
        "boundary_loops",
        "non_manifold_edges",
        "closed",
        "genus",
        "bbox",
        "volume",
    ] {
        assert!(j.get(key).is_some(), "missing key {key} in {j}");
    }
    assert_eq!(j["vertices"], 8);
    assert_eq!(j["triangles"], 12);
    assert_eq!(j["shells"], 1);
    assert_eq!(j["boundary_loops"], 0);
    assert_eq!(j["non_manifold_edges"], 0);
    assert_eq!(j["closed"], true);
    assert_eq!(j["genus"], 0);
    assert_eq!(j["bbox"]["min"], json!([0.0, 0.0, 0.0]));
    assert_eq!(j["bbox"]["max"], json!([1.0, 1.0, 1.0]));
    assert!((j["volume"].as_f64().unwrap() - 1.0).abs() < 1e-9);
}

#[test]
fn inspect_json_has_nulls_for_an_open_mesh() {
    let dir = common::tempdir();
    let (p, i) = shapes::open_box();
    let path = dir.path().join("open.glb");
    GltfBuilder::triangles(&p, &i).write_glb(&path);
    let j = common::inspect_json(&path);
    assert_eq!(j["genus"], serde_json::Value::Null);
    assert_eq!(j["volume"], serde_json::Value::Null);
    assert_eq!(j["closed"], false);
    assert_eq!(j["boundary_loops"], 1);
}

#[test]
fn inspect_text_names_each_fact() {
    let out = common::sssrig(&["inspect", "samples/webxr_hand_left.glb"]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = String::from_utf8(out.stdout).unwrap();
    for word in [
        "vertices",
        "triangles",
        "shells",
        "boundary loops",
        "non-manifold",
        "closed",
        "genus",
        "volume",
        "bbox",
    ] {
        assert!(text.contains(word), "no {word} in:\n{text}");
    }
}

#[test]
fn an_already_skinned_input_is_read_in_its_bind_pose_with_a_note() {
    let out = common::sssrig(&["inspect", "--json", "samples/wuson_rigged.glb"]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let notes = common::stderr_lines(&out);
    assert_eq!(notes.len(), 1, "{notes:?}");
    assert!(
        notes[0].contains("skinned") && notes[0].contains("bind pose"),
        "{notes:?}"
    );
    // The rigged and the unrigged wuson are the same mesh: same facts.
    let rigged: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let plain = common::inspect_json(&common::sample("wuson.glb"));
    for key in [
        "vertices",
        "triangles",
        "shells",
        "boundary_loops",
        "non_manifold_edges",
        "closed",
    ] {
        assert_eq!(rigged[key], plain[key], "{key}");
    }
    let model = sssrig::Model::load(&common::sample("wuson_rigged.glb")).unwrap();
    assert!(model.scene.was_skinned());
}

/// The facts the corpus build script recorded for each sample (`samples/corpus.json`), computed
/// with other tools.
#[test]
fn samples_match_the_corpus_facts() {
    let corpus: serde_json::Value =
        serde_json::from_slice(&std::fs::read(common::sample("corpus.json")).unwrap()).unwrap();
    for entry in corpus.as_array().unwrap() {
        let name = entry["file"].as_str().unwrap();
        // The corpus welds by position alone; `Model` zips split seams too (`mesh::zip`).
        let model = sssrig::Model::load(&common::sample(name)).unwrap();
        let (positions, triangles) = (&model.scene.positions, &model.scene.triangles);
        let welded = Mesh::welded(positions, triangles, DEFAULT_WELD_TOLERANCE).unwrap();
        let f = welded.facts();
        assert_eq!(
            f.triangles as u64,
            entry["tris"].as_u64().unwrap(),
            "{name} triangles"
        );
        assert_eq!(
            f.original_vertices as u64,
            entry["verts"].as_u64().unwrap(),
            "{name} vertices"
        );
        let welded = entry["welded_verts"].as_u64().unwrap() as f64;
        assert!(
            (f.vertices as f64 - welded).abs() <= 0.01 * welded,
            "{name}: {} welded vertices, corpus {welded}",
            f.vertices
        );
        assert_eq!(
            f.closed,
            entry["watertight"].as_bool().unwrap(),
            "{name} closed"
        );
        if f.closed {
            assert_eq!(f.boundary_loops, 0);
        }
        for (k, (lo, hi)) in f
            .bbox
            .min
            .to_array()
            .iter()
            .zip(f.bbox.max.to_array())
            .enumerate()
        {
            let (elo, ehi) = (
                entry["bbox_min"][k].as_f64().unwrap(),
                entry["bbox_max"][k].as_f64().unwrap(),
            );
            assert!(
                (lo - elo).abs() < 1e-4 && (hi - ehi).abs() < 1e-4,
                "{name} bbox axis {k}"
            );
        }
    }
}

#[test]
fn pieces_modelled_apart_are_zipped_at_their_seams() {
    // 0 A.D.'s feet are shells of their own whose rims lie up to 1e-4 of the diagonal from its
    // legs' (farther than welding merges); BCN's head, shirt and trousers likewise. Zipped, 0 A.D.
    // is one shell with one hole (a slit on the crown) and BCN's body one closed shell (its eyes
    // and teeth stay shells of their own).
    let oad = facts(&common::sample("0ad_m_naked.glb"));
    assert_eq!((oad.shells, oad.boundary_loops), (1, 1));
    let bcn = facts(&common::sample("bcn_epileptic.glb"));
    assert_eq!((bcn.shells, bcn.boundary_loops), (4, 3));
    let body = bcn.shell_list.iter().max_by_key(|s| s.triangles).unwrap();
    assert!(body.closed, "BCN's body is closed once zipped");
    assert_eq!(
        body.triangles,
        1966 + 1724 + 1124,
        "shirt, head and trousers"
    );
    for f in [&oad, &bcn] {
        assert_eq!(f.non_manifold_edges, 0);
        assert!(f.orientable);
    }
}
