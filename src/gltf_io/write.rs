//! Writing a rigged asset: the input document with joint nodes, one skin, and `JOINTS_0`/`WEIGHTS_0`
//! on every skinned primitive, following the glTF 2.0 rules for skins (§3.7.3) and the Khronos
//! validator's checks (weights sum to 1, zero weights on joint 0, unique joints, IBMs with a last
//! row of 0 0 0 1, a common root, skinned meshes on root nodes without a transform).

use super::accessor;
use super::binary::{Builder, Data};
use super::load::{data_uri_mime, read_uri, Asset};
use super::scene::{local_transform, PrimitiveInstance, SceneGeometry};
use crate::error::{Error, Result};
use crate::rig::Rig;
use glam::{DMat3, DMat4, DVec3};
use gltf_json::accessor::Type;
use gltf_json::buffer::Target;
use gltf_json::mesh::Semantic;
use gltf_json::validation::{Checked, USize64};
use gltf_json::{Index, Node};
use std::collections::{BTreeMap, HashMap};
use std::io::Write;
use std::path::Path;

/// Writes `asset` rigged with `rig` to `out`: a `.glb`, or a `.gltf` with a `.bin` beside it when
/// the name ends in `.gltf`. `scene` is the geometry read from `asset`; `rig.weights` has one entry
/// per original vertex of it.
///
/// Everything the input had is kept (meshes, materials, textures and images, which are embedded,
/// other nodes, cameras, animations, extensions); an old skin is replaced. The file appears
/// complete or not at all: it is written to a temporary file in the same folder and renamed.
/// Returns warnings (images that could not be embedded, say).
pub fn write_rigged(
    asset: &Asset,
    scene: &SceneGeometry,
    rig: &Rig,
    out: &Path,
) -> Result<Vec<String>> {
    write_rigged_with(asset, scene, rig, out, &WriteOptions::default())
}

/// What [`write_rigged_with`] adds beyond the rig.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct WriteOptions {
    /// Add a clip that bends every joint in turn (see [`super::animation`]).
    pub demo_animation: bool,
}

/// [`write_rigged`] with options.
pub fn write_rigged_with(
    asset: &Asset,
    scene: &SceneGeometry,
    rig: &Rig,
    out: &Path,
    opts: &WriteOptions,
) -> Result<Vec<String>> {
    rig.validate()?;
    let original: usize = scene.instances.iter().map(|i| i.vertex_count).sum();
    if rig.weights.len() != original {
        return Err(Error::InvalidInput(format!(
            "the rig weighs {} vertices but the scene has {original}",
            rig.weights.len()
        )));
    }
    let mut warnings = Vec::new();
    let mut b = Builder {
        root: asset.root.clone(),
        bin: Vec::new(),
    };
    repack_views(asset, &mut b)?;
    embed_images(asset, &mut b, &mut warnings);
    for n in &mut b.root.nodes {
        n.skin = None;
    }
    b.root.skins.clear();
    let scene_index = rigged_scene(&mut b.root);
    let joint_base = push_joints(&mut b.root, rig, scene_index);
    let bind = bind_frame(scene);
    let skin = push_skin(&mut b, rig, joint_base, bind);
    skin_meshes(asset, scene, rig, &mut b, skin, bind, scene_index)?;
    if opts.demo_animation {
        super::animation::push_demo_animation(&mut b, rig, joint_base);
    }
    b.root.asset.generator = Some(match &asset.root.asset.generator {
        Some(g) => format!("sssrig {} (input: {g})", env!("CARGO_PKG_VERSION")),
        None => format!("sssrig {}", env!("CARGO_PKG_VERSION")),
    });
    save(b, out)?;
    Ok(warnings)
}

/// Copies every buffer view into the one output buffer, keeping accessor offsets valid.
fn repack_views(asset: &Asset, b: &mut Builder) -> Result<()> {
    for (i, view) in b.root.buffer_views.iter_mut().enumerate() {
        let data = asset.buffers.get(view.buffer.value());
        let start = view.byte_offset.map_or(0, |o| o.0) as usize;
        let end = start.checked_add(view.byte_length.0 as usize);
        let bytes = match (data, end) {
            (Some(d), Some(end)) if end <= d.len() => &d[start..end],
            _ => {
                return Err(Error::InvalidGltf(format!(
                    "buffer view {i} lies outside its buffer"
                )))
            }
        };
        while b.bin.len() % 16 != 0 {
            b.bin.push(0);
        }
        view.byte_offset = Some(USize64(b.bin.len() as u64));
        view.buffer = Index::new(0);
        b.bin.extend_from_slice(bytes);
    }
    Ok(())
}

/// Moves images referenced by URI into the buffer so the output stands alone.
fn embed_images(asset: &Asset, b: &mut Builder, warnings: &mut Vec<String>) {
    for i in 0..b.root.images.len() {
        let Some(uri) = b.root.images[i].uri.clone() else {
            continue;
        };
        match read_uri(&uri, &asset.base_dir) {
            Ok(bytes) => {
                let mime = data_uri_mime(&uri)
                    .map(str::to_owned)
                    .or_else(|| sniff_mime(&bytes));
                let Some(mime) = mime else {
                    warnings.push(format!("image {i}: unknown image type, kept as a URI"));
                    continue;
                };
                let view = b.push_view(&bytes, None);
                let image = &mut b.root.images[i];
                image.buffer_view = Some(view);
                image.mime_type = Some(gltf_json::image::MimeType(mime));
                image.uri = None;
            }
            Err(m) => warnings.push(format!("image {i}: {m}; kept as a URI")),
        }
    }
}

/// The MIME type of image bytes, from their magic number.
fn sniff_mime(bytes: &[u8]) -> Option<String> {
    let mime = if bytes.starts_with(b"\x89PNG") {
        "image/png"
    } else if bytes.starts_with(&[0xFF, 0xD8]) {
        "image/jpeg"
    } else if bytes.len() > 12 && &bytes[..4] == b"RIFF" && &bytes[8..12] == b"WEBP" {
        "image/webp"
    } else if bytes.starts_with(b"\xABKTX 20") {
        "image/ktx2"
    } else {
        return None;
    };
    Some(mime.to_owned())
}

/// The scene being rigged (the default, else the first; one is made if there is none).
fn rigged_scene(root: &mut gltf_json::Root) -> usize {
    if let Some(s) = root.scene {
        return s.value();
    }
    if root.scenes.is_empty() {
        let mut is_child = vec![false; root.nodes.len()];
        for c in root.nodes.iter().flat_map(|n| n.children.iter().flatten()) {
            is_child[c.value()] = true;
        }
        let nodes = (0..root.nodes.len() as u32)
            .filter(|&i| !is_child[i as usize])
            .map(Index::new)
            .collect();
        let s = root.push(gltf_json::Scene {
            extensions: None,
            extras: Default::default(),
            name: None,
            nodes,
        });
        root.scene = Some(s);
    }
    0
}

/// Adds the joints as nodes (local transforms from their world rest transforms), the root joint as
/// a root node of the scene. Returns the node index of joint 0.
fn push_joints(root: &mut gltf_json::Root, rig: &Rig, scene: usize) -> usize {
    let base = root.nodes.len();
    let children = rig.children();
    for (i, j) in rig.joints.iter().enumerate() {
        let parent_world = j.parent.map_or(DMat4::IDENTITY, |p| rig.joints[p].world());
        let (_, r, t) = (parent_world.inverse() * j.world()).to_scale_rotation_translation();
        let r = r.normalize().as_quat();
        root.nodes.push(Node {
            name: Some(j.name.clone()),
            translation: Some(t.as_vec3().to_array()),
            rotation: Some(gltf_json::scene::UnitQuaternion(r.to_array())),
            children: (!children[i].is_empty()).then(|| {
                children[i]
                    .iter()
                    .map(|&c| Index::new((base + c) as u32))
                    .collect()
            }),
            ..Default::default()
        });
    }
    root.scenes[scene].nodes.push(Index::new(base as u32));
    base
}

/// The common frame the skinned meshes are bound in: the world transform of the instance with the
/// most vertices, among those whose transform can be inverted (a node scaled to zero cannot bind a
/// skin: its inverse bind matrices would be infinite). Meshes drawn with another transform are
/// baked into it.
fn bind_frame(scene: &SceneGeometry) -> DMat4 {
    scene
        .instances
        .iter()
        .filter(|i| invertible(i.world))
        .max_by_key(|i| i.vertex_count)
        .map_or(DMat4::IDENTITY, |i| i.world)
}

/// `m` has a finite inverse, with room to spare for f32 output.
fn invertible(m: DMat4) -> bool {
    let det = m.determinant();
    det.is_finite() && det.abs() > 1e-12 && m.inverse().is_finite()
}

/// Adds the skin: every joint, inverse bind matrices IBM_j = J_j⁻¹ · B so that in the rest pose
/// J_j · IBM_j = B, the bind frame, and the root joint as `skeleton`.
fn push_skin(b: &mut Builder, rig: &Rig, base: usize, bind: DMat4) -> Index<gltf_json::Skin> {
    let ibm: Vec<f32> = rig
        .joints
        .iter()
        .flat_map(|j| {
            let mut m = (j.world().inverse() * bind).as_mat4();
            m.x_axis.w = 0.0;
            m.y_axis.w = 0.0;
            m.z_axis.w = 0.0;
            m.w_axis.w = 1.0;
            m.to_cols_array()
        })
        .collect();
    let ibm = b.push_accessor(Data::F32(&ibm), Type::Mat4, None, false);
    b.root.push(gltf_json::Skin {
        extensions: None,
        extras: Default::default(),
        inverse_bind_matrices: Some(ibm),
        joints: (0..rig.joints.len())
            .map(|j| Index::new((base + j) as u32))
            .collect(),
        name: Some("sssrig".into()),
        skeleton: Some(Index::new(base as u32)),
    })
}

/// Puts every drawn mesh on a skinned root node with the weights of its instances.
fn skin_meshes(
    asset: &Asset,
    scene: &SceneGeometry,
    rig: &Rig,
    b: &mut Builder,
    skin: Index<gltf_json::Skin>,
    bind: DMat4,
    scene_index: usize,
) -> Result<()> {
    let mut by_node: BTreeMap<usize, Vec<&PrimitiveInstance>> = BTreeMap::new();
    for inst in &scene.instances {
        by_node.entry(inst.node).or_default().push(inst);
    }
    let roots: Vec<usize> = b.root.scenes[scene_index]
        .nodes
        .iter()
        .map(|n| n.value())
        .collect();
    let mut claimed = vec![false; b.root.meshes.len()];
    let mut moved: HashMap<usize, usize> = HashMap::new();
    for (&node, insts) in &by_node {
        let mesh = insts[0].mesh;
        let target = if std::mem::replace(&mut claimed[mesh], true) {
            // A copy of the input's mesh: the first instance may already point at baked accessors.
            let copy = asset.root.meshes[mesh].clone();
            b.root.push(copy).value()
        } else {
            mesh
        };
        let to_bind = bind.inverse() * insts[0].world;
        let bake = !to_bind.abs_diff_eq(DMat4::IDENTITY, 1e-9);
        for prim in 0..b.root.meshes[target].primitives.len() {
            let inst = insts.iter().find(|i| i.primitive == prim);
            weigh_primitive(asset, rig, b, target, prim, inst.copied(), insts[0].world)?;
            if bake {
                bake_primitive(asset, b, target, prim, to_bind)?;
            }
        }
        let n = &b.root.nodes[node];
        let identity = local_transform(n, node)?.abs_diff_eq(DMat4::IDENTITY, 1e-12);
        if roots.contains(&node) && identity {
            let n = &mut b.root.nodes[node];
            n.mesh = Some(Index::new(target as u32));
            n.skin = Some(skin);
        } else {
            let n = &mut b.root.nodes[node];
            n.mesh = None;
            let name = format!(
                "{}.skinned",
                n.name.clone().unwrap_or_else(|| format!("node{node}"))
            );
            let weights = n.weights.take();
            let new = b.root.push(Node {
                name: Some(name),
                mesh: Some(Index::new(target as u32)),
                skin: Some(skin),
                weights,
                ..Default::default()
            });
            b.root.scenes[scene_index].nodes.push(new);
            moved.insert(node, new.value());
        }
    }
    unskinned_copies(asset, b, &claimed);
    retarget_morph_animations(&mut b.root, &moved);
    Ok(())
}

/// Nodes outside the rigged scene that draw a mesh now skinned get an unskinned copy of the input's
/// mesh: a skinned mesh on a node without a skin breaks glTF 2.0 §3.7.3 (validator:
/// NODE_SKINNED_MESH_WITHOUT_SKIN).
fn unskinned_copies(asset: &Asset, b: &mut Builder, skinned: &[bool]) {
    let mut copies: HashMap<usize, u32> = HashMap::new();
    for n in 0..b.root.nodes.len() {
        let node = &b.root.nodes[n];
        let Some(m) = node.mesh.map(|m| m.value()) else {
            continue;
        };
        if node.skin.is_some() || !skinned.get(m).copied().unwrap_or(false) {
            continue;
        }
        let copy = *copies
            .entry(m)
            .or_insert_with(|| b.root.push(asset.root.meshes[m].clone()).value() as u32);
        b.root.nodes[n].mesh = Some(Index::new(copy));
    }
}

/// Replaces a primitive's joints and weights with the rig's. Primitives sssrig did not read (points,
/// lines) get full weight on the joint nearest each vertex, so the whole mesh is skinned.
fn weigh_primitive(
    asset: &Asset,
    rig: &Rig,
    b: &mut Builder,
    mesh: usize,
    prim: usize,
    inst: Option<&PrimitiveInstance>,
    world: DMat4,
) -> Result<()> {
    let weights: Vec<crate::rig::VertexWeights> = match inst {
        Some(i) => rig.weights[i.first_vertex..i.first_vertex + i.vertex_count].to_vec(),
        None => nearest_joint_weights(asset, rig, &b.root.meshes[mesh].primitives[prim], world)?,
    };
    let wide = rig.joints.len() > 256;
    let joints_u16: Vec<u16> = weights.iter().flat_map(|w| w.joints).collect();
    let values: Vec<f32> = weights.iter().flat_map(|w| w.weights).collect();
    let joints = if wide {
        b.push_accessor(
            Data::U16(&joints_u16),
            Type::Vec4,
            Some(Target::ArrayBuffer),
            false,
        )
    } else {
        let bytes: Vec<u8> = joints_u16.iter().map(|&j| j as u8).collect();
        b.push_accessor(
            Data::U8(&bytes),
            Type::Vec4,
            Some(Target::ArrayBuffer),
            false,
        )
    };
    let weights = b.push_accessor(
        Data::F32(&values),
        Type::Vec4,
        Some(Target::ArrayBuffer),
        false,
    );
    let attrs = &mut b.root.meshes[mesh].primitives[prim].attributes;
    attrs.retain(|k, _| {
        !matches!(
            k,
            Checked::Valid(Semantic::Joints(_) | Semantic::Weights(_))
        )
    });
    attrs.insert(Checked::Valid(Semantic::Joints(0)), joints);
    attrs.insert(Checked::Valid(Semantic::Weights(0)), weights);
    Ok(())
}

fn nearest_joint_weights(
    asset: &Asset,
    rig: &Rig,
    prim: &gltf_json::mesh::Primitive,
    world: DMat4,
) -> Result<Vec<crate::rig::VertexWeights>> {
    let Some(pos) = prim.attributes.get(&Checked::Valid(Semantic::Positions)) else {
        return Ok(Vec::new());
    };
    let positions = accessor::read_vec3(asset, pos.value())?;
    Ok(positions
        .iter()
        .map(|&p| {
            let p = world.transform_point3(DVec3::from_array(p));
            let nearest = (0..rig.joints.len())
                .min_by(|&a, &b| {
                    let da = rig.joints[a].translation.distance_squared(p);
                    da.total_cmp(&rig.joints[b].translation.distance_squared(p))
                })
                .unwrap_or(0);
            crate::rig::VertexWeights::single(nearest as u16)
        })
        .collect())
}

/// Bakes `m` (mesh space → bind frame) into a primitive's positions, normals, tangents and morph
/// targets, in new accessors: a mesh drawn with its own transform joins the one skin.
fn bake_primitive(
    asset: &Asset,
    b: &mut Builder,
    mesh: usize,
    prim: usize,
    m: DMat4,
) -> Result<()> {
    let linear = DMat3::from_mat4(m);
    let normal = linear.inverse().transpose();
    let p = b.root.meshes[mesh].primitives[prim].clone();
    let mut attributes = p.attributes.clone();
    for (key, acc) in &p.attributes {
        let new = match key {
            Checked::Valid(Semantic::Positions) => Some(bake(
                asset,
                b,
                acc.value(),
                |v| m.transform_point3(v),
                true,
            )?),
            // A singular transform (a zero scale) has no normal matrix: keep the normals.
            Checked::Valid(Semantic::Normals) => Some(bake(
                asset,
                b,
                acc.value(),
                |v| (normal * v).try_normalize().unwrap_or(v),
                false,
            )?),
            Checked::Valid(Semantic::Tangents) => {
                Some(bake_tangents(asset, b, acc.value(), linear)?)
            }
            _ => None,
        };
        if let Some(new) = new {
            attributes.insert(key.clone(), new);
        }
    }
    let mut targets = p.targets.clone();
    for t in targets.iter_mut().flatten() {
        if let Some(a) = t.positions {
            t.positions = Some(bake(asset, b, a.value(), |v| linear * v, true)?);
        }
        if let Some(a) = t.normals {
            let finite_or = |n: DVec3, v| if n.is_finite() { n } else { v };
            t.normals = Some(bake(
                asset,
                b,
                a.value(),
                |v| finite_or(normal * v, v),
                false,
            )?);
        }
        if let Some(a) = t.tangents {
            t.tangents = Some(bake(asset, b, a.value(), |v| linear * v, false)?);
        }
    }
    let out = &mut b.root.meshes[mesh].primitives[prim];
    out.attributes = attributes;
    out.targets = targets;
    Ok(())
}

fn bake(
    asset: &Asset,
    b: &mut Builder,
    acc: usize,
    f: impl Fn(DVec3) -> DVec3,
    bounds: bool,
) -> Result<Index<gltf_json::Accessor>> {
    let v = accessor::read_vec3(asset, acc)?;
    let flat: Vec<f32> = v
        .iter()
        .flat_map(|&x| f(DVec3::from_array(x)).as_vec3().to_array())
        .collect();
    Ok(b.push_accessor(
        Data::F32(&flat),
        Type::Vec3,
        Some(Target::ArrayBuffer),
        bounds,
    ))
}

fn bake_tangents(
    asset: &Asset,
    b: &mut Builder,
    acc: usize,
    linear: DMat3,
) -> Result<Index<gltf_json::Accessor>> {
    let flat = accessor::read_flat(asset, acc)?;
    if flat.components != 4 {
        return Err(Error::InvalidGltf(format!(
            "accessor {acc}: TANGENT is not VEC4"
        )));
    }
    let out: Vec<f32> = flat
        .values
        .chunks_exact(4)
        .flat_map(|t| {
            let t0 = DVec3::new(t[0], t[1], t[2]);
            let xyz = (linear * t0).try_normalize().unwrap_or(t0).as_vec3();
            [xyz.x, xyz.y, xyz.z, t[3] as f32]
        })
        .collect();
    Ok(b.push_accessor(
        Data::F32(&out),
        Type::Vec4,
        Some(Target::ArrayBuffer),
        false,
    ))
}

/// Morph-weight animation channels follow their mesh to its new skinned node.
fn retarget_morph_animations(root: &mut gltf_json::Root, moved: &HashMap<usize, usize>) {
    for anim in &mut root.animations {
        for ch in &mut anim.channels {
            let is_weights = matches!(
                ch.target.path,
                Checked::Valid(gltf_json::animation::Property::MorphTargetWeights)
            );
            if let (true, Some(&new)) = (is_weights, moved.get(&ch.target.node.value())) {
                ch.target.node = Index::new(new as u32);
            }
        }
    }
}

/// Serialises and writes the document atomically: GLB, or glTF JSON plus a `.bin` for `.gltf`.
pub(crate) fn save(mut b: Builder, out: &Path) -> Result<()> {
    let length = b.align();
    let as_gltf = out
        .extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("gltf"));
    let bin_name = out.with_extension("bin");
    let uri = as_gltf.then(|| {
        let name = bin_name
            .file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_default();
        name.replace('%', "%25").replace(' ', "%20")
    });
    b.root.buffers = vec![gltf_json::Buffer {
        byte_length: USize64(length as u64),
        name: None,
        uri,
        extensions: None,
        extras: Default::default(),
    }];
    let json = b
        .root
        .to_vec()
        .map_err(|e| Error::Internal(format!("serialising glTF JSON: {e}")))?;
    if as_gltf {
        // Both files are staged before either is put in place; if the JSON cannot be put in place
        // the .bin just renamed is removed, so no half of the pair is left behind.
        let bin = stage(&bin_name, &b.bin)?;
        let gltf = stage(out, &json)?;
        persist(bin, &bin_name)?;
        persist(gltf, out).inspect_err(|_| {
            let _ = std::fs::remove_file(&bin_name);
        })
    } else {
        let glb = gltf::binary::Glb {
            header: gltf::binary::Header {
                magic: *b"glTF",
                version: 2,
                length: 0,
            },
            json: json.into(),
            bin: Some(b.bin.into()),
        };
        let bytes = glb
            .to_vec()
            .map_err(|e| Error::Internal(format!("writing GLB: {e}")))?;
        if u32::try_from(bytes.len()).is_err() {
            return Err(Error::InvalidInput(
                "the output is larger than the 4 GiB a GLB can hold".into(),
            ));
        }
        write_atomically(out, &bytes)
    }
}

/// Writes `bytes` to a temporary file beside `path`, then renames it into place; a `path` that
/// is a device or a pipe (`-o /dev/null`) is written in place instead.
pub fn write_atomically(path: &Path, bytes: &[u8]) -> Result<()> {
    persist(stage(path, bytes)?, path)
}

/// Output staged for [`persist`]: a temporary file in the target's folder, or, when the target
/// exists and is not a regular file (a device such as `/dev/null`, a named pipe), the bytes
/// themselves, to be written into it: renaming over a device would replace the device by a file.
enum Staged {
    Temporary(tempfile::NamedTempFile),
    InPlace(Vec<u8>),
}

/// Whether `path` exists and is neither a regular file nor a folder.
fn special(path: &Path) -> bool {
    std::fs::metadata(path).is_ok_and(|m| !m.is_file() && !m.is_dir())
}

/// `bytes` staged for `path`: a temporary file in `path`'s folder (deleted if dropped before
/// [`persist`]), or the bytes for a device or pipe.
fn stage(path: &Path, bytes: &[u8]) -> Result<Staged> {
    if special(path) {
        return Ok(Staged::InPlace(bytes.to_vec()));
    }
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d,
        _ => Path::new("."),
    };
    let mut builder = tempfile::Builder::new();
    // Created as any new file is (0666 less the umask), not private as temporary files are: it is
    // the user's output once renamed.
    #[cfg(unix)]
    builder.permissions(std::os::unix::fs::PermissionsExt::from_mode(0o666));
    let mut tmp = builder.tempfile_in(dir).map_err(|e| Error::io(dir, e))?;
    tmp.write_all(bytes).map_err(|e| Error::io(path, e))?;
    Ok(Staged::Temporary(tmp))
}

/// Puts staged output at `path`: renames the temporary file into place (on failure it is
/// deleted), or writes the bytes into the device or pipe.
fn persist(staged: Staged, path: &Path) -> Result<()> {
    match staged {
        Staged::Temporary(tmp) => tmp
            .persist(path)
            .map(drop)
            .map_err(|e| Error::io(path, e.error)),
        Staged::InPlace(bytes) => std::fs::write(path, bytes).map_err(|e| Error::io(path, e)),
    }
}

#[cfg(all(test, unix))]
mod tests {
    use super::*;
    use std::os::unix::fs::FileTypeExt;

    #[test]
    fn writing_to_a_device_leaves_the_device_in_place() {
        // `-o /dev/null` discards the output; renaming a temporary file over it would turn the
        // device into a regular file that every later process on the machine writes into.
        let null = Path::new("/dev/null");
        if !std::fs::metadata(null).is_ok_and(|m| m.file_type().is_char_device()) {
            eprintln!("NOTICE: skipping, /dev/null is not a character device here");
            return;
        }
        write_atomically(null, b"discarded").unwrap();
        assert!(std::fs::metadata(null)
            .unwrap()
            .file_type()
            .is_char_device());
    }

    #[test]
    fn a_regular_file_is_replaced_whole() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("out.json");
        std::fs::write(&path, b"an older and longer content").unwrap();
        write_atomically(&path, b"new").unwrap();
        assert_eq!(std::fs::read(&path).unwrap(), b"new");
        assert_eq!(
            std::fs::read_dir(dir.path()).unwrap().count(),
            1,
            "no temporary left"
        );
    }
}
