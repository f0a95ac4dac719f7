//! Robustness of the SSS skeleton, like the paper's Table 2 (§5; issue 7): D_O and D_O²
//! (`sssrig::skeleton::compare`) between the skeleton of a model and the skeleton of
//!
//! - **noise**: a copy with every vertex moved along its normal by up to 0.5% of the bounding-box
//!   diagonal (uniform in ±0.5%), at the defaults (the surface filter on); and the same copy and
//!   the original both skeletonized with the filter off (`--no-denoise`);
//! - **pose**: a copy with every joint of a skin turned about a random axis by up to ±15° (uniform),
//!   the mesh moved by linear blend skinning;
//! - **motion**: a copy rotated about a random axis, scaled by 0.5 to 2 and moved;
//! - **placement**: the same mesh with the proxy's lattice moved by a random fraction of a voxel
//!   along each axis (`--lattice-offset`; a mesh that needs no proxy does not change);
//!
//! each made with several seeds, and the share of runs with D_O² = 0.
//!
//! ```sh
//! cargo run --release --example robustness [-- --seeds 5] [--only frankie,stick_figure] [--corpus DIR]
//! ```
//!
//! The models are `samples/*.glb` and the corpus characters `DIR/unrigged/NAME.glb` (DIR defaults to
//! `../shared/corpus`; without it the corpus rows are skipped with a note). A sample that is the same
//! file as a corpus one is left to the corpus row. The skin that poses a model is, in this order: the
//! artist's (`DIR/rigged/NAME.glb`, in its bind pose, for a corpus character), the file's own if it is
//! skinned, else the rig sssrig makes for it. The skeleton is SSS's with the defaults, as
//! `sssrig skeleton` makes it.

use glam::{DMat4, DQuat, DVec3};
use gltf_json::mesh::{Primitive, Semantic};
use gltf_json::validation::Checked;
use sssrig::gltf_io::accessor;
use sssrig::mesh::perturb::{self, Lcg};
use sssrig::mesh::{Mesh, UNUSED};
use sssrig::rig::build::auto_rig;
use sssrig::skeleton::compare::distances;
use sssrig::skeleton::Skeleton;
use sssrig::Model;
use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::time::Instant;

/// Noise amplitude, as a share of the bounding-box diagonal.
const NOISE: f64 = 0.005;
/// The largest turn of a joint when posing, in degrees.
const MAX_TURN_DEGREES: f64 = 15.0;

fn main() -> anyhow::Result<()> {
    let args = Args::parse()?;
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let models = models(root, &args)?;
    println!(
        "| model | triangles | joints | copy | posed with | runs | D_O median | D_O max | D_O² median | D_O² max | D_O² = 0 |"
    );
    println!("|---|---:|---:|---|---|---:|---:|---:|---:|---:|---:|");
    let mut totals: HashMap<Kind, (usize, usize)> = HashMap::new();
    for m in &models {
        let start = Instant::now();
        for row in rows(m, args.seeds)? {
            let t = totals.entry(row.copy).or_default();
            t.0 += row.d.len();
            t.1 += row.d.iter().filter(|d| d.1 == 0).count();
            row.print();
        }
        eprintln!("{}: {:.1} s", m.name, start.elapsed().as_secs_f64());
    }
    println!();
    println!("| copy | runs | D_O² = 0 |");
    println!("|---|---:|---:|");
    for copy in Kind::ALL {
        if let Some(&(runs, zero)) = totals.get(&copy) {
            println!("| {} | {runs} | {} |", copy.name(), share(zero, runs));
        }
    }
    Ok(())
}

/// The command line: `--seeds N`, `--only a,b`, `--corpus DIR`.
struct Args {
    seeds: u64,
    only: Option<Vec<String>>,
    corpus: PathBuf,
}

impl Args {
    fn parse() -> anyhow::Result<Args> {
        let mut a = Args {
            seeds: 5,
            only: None,
            corpus: Path::new(env!("CARGO_MANIFEST_DIR")).join("../shared/corpus"),
        };
        let mut it = std::env::args().skip(1);
        while let Some(flag) = it.next() {
            let mut value = || {
                it.next()
                    .ok_or_else(|| anyhow::anyhow!("{flag} needs a value"))
            };
            match flag.as_str() {
                "--seeds" => a.seeds = value()?.parse()?,
                "--only" => a.only = Some(value()?.split(',').map(String::from).collect()),
                "--corpus" => a.corpus = PathBuf::from(value()?),
                _ => anyhow::bail!(
                    "unknown argument {flag}; use --seeds N, --only a,b, --corpus DIR"
                ),
            }
        }
        Ok(a)
    }

    fn wants(&self, name: &str) -> bool {
        self.only
            .as_ref()
            .is_none_or(|o| o.iter().any(|n| n == name))
    }
}

/// A model of the table: its file and, for a corpus character, the artist's rigged file.
struct ModelFile {
    name: String,
    file: PathBuf,
    artist: Option<PathBuf>,
}

/// The samples (less those that are a corpus file) and the corpus characters, by name.
fn models(root: &Path, args: &Args) -> anyhow::Result<Vec<ModelFile>> {
    let corpus = glbs(&args.corpus.join("unrigged")).unwrap_or_default();
    let artists = glbs(&args.corpus.join("rigged")).unwrap_or_default();
    if corpus.is_empty() {
        eprintln!(
            "note: no corpus at {}: its rows are skipped",
            args.corpus.display()
        );
    }
    let corpus_bytes: Vec<Vec<u8>> = corpus
        .iter()
        .chain(&artists)
        .map(std::fs::read)
        .collect::<Result<_, _>>()?;
    let mut out = Vec::new();
    for file in glbs(&root.join("samples"))? {
        if corpus_bytes.contains(&std::fs::read(&file)?) {
            continue;
        }
        out.push(ModelFile {
            name: stem(&file),
            file,
            artist: None,
        });
    }
    for file in corpus {
        let artist = args.corpus.join("rigged").join(file.file_name().unwrap());
        out.push(ModelFile {
            name: stem(&file),
            artist: artist.is_file().then_some(artist),
            file,
        });
    }
    out.retain(|m| args.wants(&m.name));
    Ok(out)
}

fn glbs(dir: &Path) -> std::io::Result<Vec<PathBuf>> {
    let mut v: Vec<PathBuf> = std::fs::read_dir(dir)?
        .map(|e| e.map(|e| e.path()))
        .collect::<Result<_, _>>()?;
    v.retain(|p| p.extension().is_some_and(|e| e == "glb"));
    v.sort();
    Ok(v)
}

fn stem(p: &Path) -> String {
    p.file_stem().unwrap().to_string_lossy().into_owned()
}

/// The perturbed copies.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
enum Kind {
    Noise,
    /// The noisy copy and the original skeletonized with the surface filter off (`--no-denoise`).
    NoiseUnfiltered,
    Pose,
    Motion,
    /// The same mesh, the proxy's lattice moved by a fraction of a voxel.
    Placement,
}

impl Kind {
    const ALL: [Kind; 5] = [
        Kind::Noise,
        Kind::NoiseUnfiltered,
        Kind::Pose,
        Kind::Motion,
        Kind::Placement,
    ];

    fn name(self) -> &'static str {
        match self {
            Kind::Noise => "noise 0.5% along normals",
            Kind::NoiseUnfiltered => "the same noise, --no-denoise",
            Kind::Pose => "posed ±15° per joint",
            Kind::Motion => "rotated and scaled",
            Kind::Placement => "the proxy's lattice moved",
        }
    }
}

/// One row of the table: (D_O, D_O²) of every run that finished, and the runs that failed.
struct Row {
    model: String,
    triangles: usize,
    joints: usize,
    copy: Kind,
    posed_with: &'static str,
    d: Vec<(usize, usize)>,
    failed: usize,
}

impl Row {
    fn print(&self) {
        let (o, o2): (Vec<usize>, Vec<usize>) = self.d.iter().copied().unzip();
        let zero = o2.iter().filter(|&&x| x == 0).count();
        let failed = match self.failed {
            0 => String::new(),
            n => format!(" ({n} failed)"),
        };
        println!(
            "| {} | {} | {} | {} | {} | {}{failed} | {} | {} | {} | {} | {} |",
            self.model,
            self.triangles,
            self.joints,
            self.copy.name(),
            if self.copy == Kind::Pose {
                self.posed_with
            } else {
                ""
            },
            self.d.len(),
            median(&o),
            max(&o),
            median(&o2),
            max(&o2),
            share(zero, self.d.len())
        );
    }
}

/// The three rows of a model, each over `seeds` seeds.
fn rows(m: &ModelFile, seeds: u64) -> anyhow::Result<Vec<Row>> {
    let model = Model::load(&m.file)?;
    let original = skeleton(&model.mesh)?;
    let unfiltered = skeleton_with(&model.mesh, false, [0.0; 3])?;
    // The posed copies are made from the artist's file when there is one, and compared with the
    // skeleton of that file in its bind pose (the same mesh as the unrigged one, to float rounding).
    let (posing, skin, posed_with) = match &m.artist {
        Some(f) => {
            let artist = Model::load(f)?;
            let skin = Skin::of_file(&artist)?;
            (artist, skin, "the artist's skin")
        }
        None if model.scene.was_skinned() => {
            (model.clone(), Skin::of_file(&model)?, "its own skin")
        }
        None => (model.clone(), Skin::of_sssrig(&model)?, "sssrig's rig"),
    };
    let pose_original = if m.artist.is_some() {
        let rest = skeleton(&posing.mesh)?;
        let d = distances(&original, &rest);
        eprintln!(
            "{}: the artist's file in its bind pose against the unrigged file: D_O = {}, D_O² = {}",
            m.name, d.d_o, d.d_o2
        );
        rest
    } else {
        original.clone()
    };
    let diagonal = model.mesh.bbox().diagonal();
    let (mut out, mut moves) = (Vec::new(), Vec::new());
    for copy in Kind::ALL {
        let mut row = Row {
            model: m.name.clone(),
            triangles: model.mesh.triangles().len(),
            joints: original.joints.len(),
            copy,
            posed_with,
            d: Vec::new(),
            failed: 0,
        };
        for seed in 1..=seeds {
            let mut rng = Lcg(seed);
            let mut offset = [0.0; 3];
            let (base, copied) = match copy {
                Kind::Noise => (
                    &original,
                    perturb::noisy(&model.mesh, NOISE * diagonal, &mut rng),
                ),
                Kind::NoiseUnfiltered => (
                    &unfiltered,
                    perturb::noisy(&model.mesh, NOISE * diagonal, &mut rng),
                ),
                Kind::Pose => (&pose_original, skin.posed(&posing, &mut rng)),
                Kind::Motion => (&original, moved(&model.mesh, diagonal, &mut rng)),
                Kind::Placement => {
                    offset = [0; 3].map(|_| 0.5 + 0.5 * rng.next_signed());
                    (&original, Ok(model.mesh.clone()))
                }
            };
            if let (Kind::Pose, Ok(c)) = (copy, &copied) {
                moves.push(mean_move(&posing.mesh, c) / diagonal);
            }
            match copied.and_then(|c| skeleton_with(&c, copy != Kind::NoiseUnfiltered, offset)) {
                Ok(s) => {
                    let d = distances(base, &s);
                    row.d.push((d.d_o, d.d_o2));
                }
                Err(e) => {
                    eprintln!("{} {} seed {seed}: {e}", m.name, copy.name());
                    row.failed += 1;
                }
            }
        }
        out.push(row);
    }
    eprintln!(
        "{}: posing moved the vertices by {:.2}% of the diagonal on average",
        m.name,
        100.0 * moves.iter().sum::<f64>() / moves.len().max(1) as f64
    );
    Ok(out)
}

/// SSS's skeleton of `mesh` with the default options (as `sssrig skeleton` makes it).
fn skeleton(mesh: &Mesh) -> sssrig::Result<Skeleton> {
    skeleton_with(mesh, true, [0.0; 3])
}

/// The same, with the surface filter as the defaults have it if `filtered`, else off
/// (`sssrig skeleton --no-denoise`), and the proxy's lattice moved by `offset` voxels
/// (`--lattice-offset`).
fn skeleton_with(mesh: &Mesh, filtered: bool, offset: [f64; 3]) -> sssrig::Result<Skeleton> {
    let mut opts = sssrig::solid::SolidOptions::default();
    if !filtered {
        opts.denoise = None;
    }
    opts.proxy.offset = offset;
    let solid = sssrig::solid::solid(mesh, &opts)?;
    let decomposition = solid.decomposition(mesh.size())?;
    let result = sssrig::sss::sss(decomposition, &Default::default())?;
    Ok(result.skeleton().clone())
}

/// The mean distance between the vertices of `a` and `b` (the same mesh, moved).
fn mean_move(a: &Mesh, b: &Mesh) -> f64 {
    let d: f64 = a
        .positions()
        .iter()
        .zip(b.positions())
        .map(|(p, q)| p.distance(*q))
        .sum();
    d / a.positions().len() as f64
}

/// A unit axis drawn from `rng` (uniform in the cube, then normalised; near-zero draws redrawn).
fn axis(rng: &mut Lcg) -> DVec3 {
    loop {
        let v = DVec3::new(rng.next_signed(), rng.next_signed(), rng.next_signed());
        if v.length() > 0.1 {
            return v.normalize();
        }
    }
}

/// `mesh` turned about a random axis by up to ±180°, scaled by 2^[−1, 1] and moved by up to a
/// diagonal along each axis.
fn moved(mesh: &Mesh, diagonal: f64, rng: &mut Lcg) -> sssrig::Result<Mesh> {
    let turn = DQuat::from_axis_angle(axis(rng), std::f64::consts::PI * rng.next_signed());
    let scale = 2f64.powf(rng.next_signed());
    let shift = DVec3::new(rng.next_signed(), rng.next_signed(), rng.next_signed()) * diagonal;
    perturb::mapped(mesh, |p| turn * p * scale + shift)
}

/// Joints to pose a model with: rest frames in the model's space, parents, and the influences on
/// every original vertex of the model's scene.
struct Skin {
    rest: Vec<DMat4>,
    parents: Vec<Option<usize>>,
    influences: Vec<Vec<(usize, f64)>>,
}

impl Skin {
    /// The rig sssrig makes for `model`.
    fn of_sssrig(model: &Model) -> anyhow::Result<Skin> {
        let rig = auto_rig(model, &Default::default())?.rig;
        Ok(Skin {
            rest: rig.joints.iter().map(|j| j.world()).collect(),
            parents: rig.joints.iter().map(|j| j.parent).collect(),
            influences: rig
                .weights
                .iter()
                .map(|w| {
                    w.influences()
                        .map(|(j, x)| (j as usize, x as f64))
                        .collect()
                })
                .collect(),
        })
    }

    /// The skins of `model`'s file: its joints (over all skins) at their bind pose, the inverse of
    /// their inverse bind matrices, which is the space `Model::load` reads a skinned mesh in.
    fn of_file(model: &Model) -> anyhow::Result<Skin> {
        let gltf = &model.asset.root;
        let mut joint = HashMap::new();
        let mut skin = Skin {
            rest: Vec::new(),
            parents: Vec::new(),
            influences: vec![Vec::new(); model.scene.positions.len()],
        };
        let mut nodes = Vec::new();
        for s in &gltf.skins {
            let ibms = match s.inverse_bind_matrices {
                Some(a) => accessor::read(&model.asset, a.value())?,
                None => Vec::new(),
            };
            for (k, node) in s.joints.iter().enumerate() {
                let ibm = ibms
                    .get(k)
                    .map_or(DMat4::IDENTITY, |m| DMat4::from_cols_slice(m));
                joint.entry(node.value()).or_insert_with(|| {
                    nodes.push(node.value());
                    skin.rest.push(ibm.inverse());
                    skin.rest.len() - 1
                });
            }
        }
        let mut node_parent = vec![None; gltf.nodes.len()];
        for (i, n) in gltf.nodes.iter().enumerate() {
            for c in n.children.iter().flatten() {
                node_parent[c.value()] = Some(i);
            }
        }
        // A joint's parent is its nearest ancestor node that is a joint.
        skin.parents = nodes
            .iter()
            .map(|&n| {
                std::iter::successors(node_parent[n], |&p| node_parent[p])
                    .find_map(|p| joint.get(&p).copied())
            })
            .collect();
        for inst in &model.scene.instances {
            let Some(s) = gltf.nodes[inst.node].skin else {
                continue; // an unskinned mesh stays where it is
            };
            let s = &gltf.skins[s.value()];
            let prim = &gltf.meshes[inst.mesh].primitives[inst.primitive];
            for set in 0.. {
                let (Some(j), Some(w)) = (
                    attribute(prim, Semantic::Joints(set)),
                    attribute(prim, Semantic::Weights(set)),
                ) else {
                    break;
                };
                let (j, w) = (
                    accessor::read(&model.asset, j)?,
                    accessor::read(&model.asset, w)?,
                );
                for (v, (js, ws)) in j.iter().zip(&w).take(inst.vertex_count).enumerate() {
                    for (&k, &x) in js.iter().zip(ws).filter(|p| *p.1 > 0.0) {
                        let node = s.joints.get(k as usize).ok_or_else(|| {
                            anyhow::anyhow!("joint index {k} beyond the skin's joints")
                        })?;
                        skin.influences[inst.first_vertex + v].push((joint[&node.value()], x));
                    }
                }
            }
        }
        Ok(skin)
    }

    /// `model`'s welded mesh with every joint turned about a random axis by up to
    /// ±[`MAX_TURN_DEGREES`] in its own frame (turns composed down the tree), skinned by linear
    /// blend skinning. Vertices without influence stay put.
    fn posed(&self, model: &Model, rng: &mut Lcg) -> sssrig::Result<Mesh> {
        let limit = MAX_TURN_DEGREES.to_radians();
        let turns: Vec<DQuat> = (0..self.rest.len())
            .map(|_| DQuat::from_axis_angle(axis(rng), limit * rng.next_signed()))
            .collect();
        let mut posed: Vec<Option<DMat4>> = vec![None; self.rest.len()];
        for j in 0..self.rest.len() {
            self.pose_joint(j, &turns, &mut posed);
        }
        // The move of each joint from rest to pose.
        let moves: Vec<DMat4> = posed
            .iter()
            .zip(&self.rest)
            .map(|(p, r)| p.unwrap() * r.inverse())
            .collect();
        let mut positions = model.mesh.positions().to_vec();
        for (o, &w) in model.mesh.original_to_welded().iter().enumerate() {
            let influences = &self.influences[o];
            let total: f64 = influences.iter().map(|i| i.1).sum();
            if w == UNUSED || total <= 0.0 {
                continue;
            }
            let p = model.scene.positions[o];
            positions[w as usize] = influences
                .iter()
                .map(|&(j, x)| moves[j].transform_point3(p) * x)
                .sum::<DVec3>()
                / total;
        }
        Mesh::new(positions, model.mesh.triangles().to_vec())
    }

    /// The posed frame of joint `j` (its parent's first): the parent's posed frame, then the joint's
    /// rest offset from its parent, then its own turn.
    fn pose_joint(&self, j: usize, turns: &[DQuat], posed: &mut [Option<DMat4>]) -> DMat4 {
        if let Some(m) = posed[j] {
            return m;
        }
        let offset = match self.parents[j] {
            Some(p) => self.pose_joint(p, turns, posed) * self.rest[p].inverse() * self.rest[j],
            None => self.rest[j],
        };
        let m = offset * DMat4::from_quat(turns[j]);
        posed[j] = Some(m);
        m
    }
}

fn attribute(prim: &Primitive, semantic: Semantic) -> Option<usize> {
    prim.attributes
        .get(&Checked::Valid(semantic))
        .map(|a| a.value())
}

fn median(v: &[usize]) -> String {
    let mut s = v.to_vec();
    s.sort_unstable();
    match s.len() {
        0 => "–".into(),
        n if n % 2 == 1 => s[n / 2].to_string(),
        n => format!("{}", (s[n / 2 - 1] + s[n / 2]) as f64 / 2.0),
    }
}

fn max(v: &[usize]) -> String {
    v.iter().max().map_or("–".into(), |m| m.to_string())
}

fn share(part: usize, whole: usize) -> String {
    if whole == 0 {
        "–".into()
    } else {
        format!(
            "{part}/{whole} ({:.0}%)",
            100.0 * part as f64 / whole as f64
        )
    }
}
