//! The `sssrig` command line: a thin layer over the library.

use anyhow::Context;
use clap::{Args, Parser, Subcommand, ValueEnum};
use sssrig::rig::build::{auto_rig_with, RigOptions};
use sssrig::Model;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

#[derive(Parser)]
#[command(
    name = "sssrig",
    version,
    about = "Auto-rig glTF characters by simultaneous shape decomposition and skeletonization"
)]
struct Cli {
    /// Print nothing but errors.
    #[arg(short, long, global = true)]
    quiet: bool,
    /// Print more: the stages and their times.
    #[arg(short, long, global = true)]
    verbose: bool,
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Print facts about a glTF file's mesh: vertices, triangles, shells, holes, genus, volume.
    Inspect {
        /// A .glb or .gltf file.
        file: PathBuf,
        /// Print JSON instead of text.
        #[arg(long)]
        json: bool,
    },
    /// Cut the model into nearly convex components (approximate convex decomposition).
    Decompose {
        /// A .glb or .gltf file.
        input: PathBuf,
        /// Largest concavity a component may keep, relative to the bounding-box diagonal.
        #[arg(long, default_value_t = 0.05)]
        concavity: f64,
        /// Stop at this many components.
        #[arg(long, default_value_t = 64)]
        max_parts: usize,
        /// Write the components as separately coloured meshes (.glb or .gltf).
        #[arg(short, long)]
        output: Option<PathBuf>,
        /// Write the decomposition tree and its openings as JSON.
        #[arg(long)]
        json: Option<PathBuf>,
        /// Write a picture of the components.
        #[arg(long)]
        preview: Option<PathBuf>,
    },
    /// Extract the SSS skeleton (and its levels) and write it as JSON.
    Skeleton {
        /// A .glb or .gltf file.
        input: PathBuf,
        /// Write the skeleton as JSON (to stdout without it).
        #[arg(short, long)]
        output: Option<PathBuf>,
        /// Write a picture of the components and the skeleton.
        #[arg(long)]
        preview: Option<PathBuf>,
        /// Draw every level of refinement in the preview, side by side.
        #[arg(long)]
        levels: bool,
        #[command(flatten)]
        sss: SssArgs,
    },
    /// Rig a character: write it with a skeleton and skin weights. With a folder as input, rig every
    /// .glb/.gltf in it into the output folder.
    Rig {
        /// A .glb or .gltf file, or a folder of them.
        input: PathBuf,
        /// The rigged file (.glb, or .gltf with a .bin beside it), or a folder.
        #[arg(short, long)]
        output: PathBuf,
        #[command(flatten)]
        sss: SssArgs,
        /// Merge joints joined by bones shorter than this fraction of the bounding-box diagonal
        /// (a chain of short bones into joints about this far apart).
        #[arg(long, default_value_t = 0.03)]
        min_bone_length: f64,
        /// Most joints influencing one vertex (1 to 4).
        #[arg(long, default_value_t = 4, value_parser = clap::value_parser!(u8).range(1..=4))]
        max_influences: u8,
        /// Write a picture of the rig over the mesh, weights shown as colours.
        #[arg(long)]
        preview: Option<PathBuf>,
        /// Write timings and counts as JSON.
        #[arg(long)]
        report: Option<PathBuf>,
        /// Add a short clip that bends every joint in turn.
        #[arg(long)]
        demo_animation: bool,
        /// Also write the joints and the weights of every vertex, at its position, as JSON (the
        /// Blender add-on reads it to map weights onto Blender's own vertices exactly).
        #[arg(long)]
        weights_json: Option<PathBuf>,
    },
}

/// The SSS options shared by `skeleton` and `rig`.
#[derive(Args, Clone, Copy)]
struct SssArgs {
    /// τ: the largest acceptable skeleton error of a component.
    #[arg(long, default_value_t = 0.3)]
    tau: f64,
    /// How a component's local skeleton is extracted.
    #[arg(long, value_enum, default_value_t = MethodArg::PrincipalAxis)]
    method: MethodArg,
    /// How a skeleton's quality is measured.
    #[arg(long, value_enum, default_value_t = MeasureArg::Convexity)]
    measure: MeasureArg,
    /// A component deeper than this (its concavity over the bounding-box diagonal) is cut even
    /// when its error is within τ (by a cut that leaves its openings whole), so thin limbs and
    /// tails get bones; 0 leaves only τ (the paper).
    #[arg(long, default_value_t = 0.03)]
    max_concavity: f64,
    /// Do not filter surface noise out before the decomposition (it is filtered by default; flat
    /// faces and sharp edges are kept exactly).
    #[arg(long)]
    no_denoise: bool,
    /// Filter surface noise out before the decomposition: the default (kept so that scripts that
    /// ask for it still run).
    #[arg(long, hide = true, conflicts_with = "no_denoise")]
    denoise: bool,
    /// Shift the voxel lattice of the proxy (the closed stand-in made for open or messy meshes) by
    /// these fractions of a voxel along its three axes (the mesh's principal axes), each in 0..=1.
    /// Parts about a voxel thick or apart come out differently for different placements, and so
    /// can the rig.
    #[arg(long, value_parser = parse_offset, default_value = "0,0,0")]
    lattice_offset: [f64; 3],
}

/// Three comma-separated numbers in 0..=1.
fn parse_offset(s: &str) -> Result<[f64; 3], String> {
    let v: Vec<f64> = s
        .split(',')
        .map(|x| x.trim().parse::<f64>())
        .collect::<Result<_, _>>()
        .map_err(|e| format!("{e}"))?;
    match v[..] {
        [x, y, z] if v.iter().all(|o| (0.0..=1.0).contains(o)) => Ok([x, y, z]),
        _ => Err("expected three numbers in 0..=1, as X,Y,Z".into()),
    }
}

#[derive(Clone, Copy, ValueEnum)]
enum MethodArg {
    PrincipalAxis,
    Centroid,
}

#[derive(Clone, Copy, ValueEnum)]
enum MeasureArg {
    Convexity,
    Centeredness,
    Penetration,
}

impl SssArgs {
    fn options(&self) -> sssrig::sss::SssOptions {
        use sssrig::quality::QualityMeasure;
        use sssrig::skeleton::Method;
        sssrig::sss::SssOptions {
            tau: self.tau,
            method: match self.method {
                MethodArg::PrincipalAxis => Method::PrincipalAxis,
                MethodArg::Centroid => Method::Centroid,
            },
            measure: match self.measure {
                MeasureArg::Convexity => QualityMeasure::Convexity,
                MeasureArg::Centeredness => QualityMeasure::Centeredness,
                MeasureArg::Penetration => QualityMeasure::Penetration,
            },
            max_concavity: self.max_concavity,
            ..Default::default()
        }
    }

    fn solid_options(&self) -> sssrig::solid::SolidOptions {
        let defaults = sssrig::solid::SolidOptions::default();
        sssrig::solid::SolidOptions {
            denoise: (!self.no_denoise).then(Default::default),
            proxy: sssrig::mesh::proxy::ProxyOptions {
                offset: self.lattice_offset,
                ..defaults.proxy
            },
            ..defaults
        }
    }
}

/// The last panic's message: kept, not printed, because the library catches some panics of the
/// crates it wraps (the hull's parry fallback) and goes on; only a panic that reaches `main` is
/// reported.
static LAST_PANIC: std::sync::Mutex<Option<String>> = std::sync::Mutex::new(None);

fn main() -> ExitCode {
    let cli = Cli::parse();
    std::panic::set_hook(Box::new(|info| {
        let msg = info
            .payload()
            .downcast_ref::<&str>()
            .map(|s| s.to_string())
            .or_else(|| info.payload().downcast_ref::<String>().cloned())
            .unwrap_or_default();
        let at = info
            .location()
            .map(|l| format!(" at {}:{}", l.file(), l.line()))
            .unwrap_or_default();
        if let Ok(mut last) = LAST_PANIC.lock() {
            *last = Some(format!("{msg}{at}"));
        }
    }));
    match std::panic::catch_unwind(|| run(cli)) {
        Ok(Ok(())) => ExitCode::SUCCESS,
        Ok(Err(e)) => {
            eprintln!("sssrig: {}", one_line(&e));
            ExitCode::FAILURE
        }
        Err(_) => {
            // A panic is a bug: one line and a distinct exit code instead of a backtrace.
            let msg = LAST_PANIC
                .lock()
                .ok()
                .and_then(|m| m.clone())
                .unwrap_or_default();
            eprintln!("sssrig: internal error (please report): {msg}");
            ExitCode::from(70)
        }
    }
}

/// How much to print.
#[derive(Clone, Copy)]
struct Talk {
    quiet: bool,
    verbose: bool,
}

impl Talk {
    fn warn(&self, w: &str) {
        if !self.quiet {
            eprintln!("sssrig: warning: {w}");
        }
    }
}

fn run(cli: Cli) -> anyhow::Result<()> {
    let talk = Talk {
        quiet: cli.quiet,
        verbose: cli.verbose && !cli.quiet,
    };
    match cli.command {
        Command::Inspect { file, json } => inspect(&file, json, talk),
        Command::Decompose {
            input,
            concavity,
            max_parts,
            output,
            json,
            preview,
        } => decompose(
            &input,
            concavity,
            max_parts,
            [output.as_deref(), json.as_deref(), preview.as_deref()],
            talk,
        ),
        Command::Skeleton {
            input,
            output,
            preview,
            levels,
            sss,
        } => skeleton(
            &input,
            output.as_deref(),
            preview.as_deref(),
            levels,
            sss,
            talk,
        ),
        Command::Rig {
            input,
            output,
            sss,
            min_bone_length,
            max_influences,
            preview,
            report,
            demo_animation,
            weights_json,
        } => {
            let job = RigJob {
                weights_json,
                options: RigOptions {
                    sss: sss.options(),
                    solid: sss.solid_options(),
                    min_bone_length,
                    max_influences: max_influences as usize,
                    ..Default::default()
                },
                preview,
                report,
                demo_animation,
                talk,
            };
            if input.is_dir() {
                sssrig_cli_batch::rig_folder(&input, &output, &job)
            } else {
                job.rig_file(&input, &output, true)
            }
        }
    }
}

/// Loads a model, telling the user what was skipped.
fn load(file: &Path, talk: Talk) -> anyhow::Result<Model> {
    let model = Model::load(file).with_context(|| format!("{}", file.display()))?;
    for w in &model.scene.warnings {
        talk.warn(w);
    }
    Ok(model)
}

fn inspect(file: &Path, json: bool, talk: Talk) -> anyhow::Result<()> {
    let model = load(file, talk)?;
    let facts = model.mesh.facts();
    if json {
        println!("{}", serde_json::to_string_pretty(&facts)?);
    } else {
        print!("{}", sssrig::mesh::facts_text(&facts));
    }
    Ok(())
}

fn decompose(
    input: &Path,
    concavity: f64,
    max_parts: usize,
    [output, json, preview]: [Option<&Path>; 3],
    talk: Talk,
) -> anyhow::Result<()> {
    let model = load(input, talk)?;
    let opts = sssrig::acd::AcdOptions {
        concavity,
        max_parts,
    };
    let solid = sssrig::solid::solid(&model.mesh, &Default::default())
        .with_context(|| format!("{}", input.display()))?;
    let mut d = solid.decomposition(model.mesh.size())?;
    sssrig::acd::acd(&mut d, &opts).with_context(|| format!("{}", input.display()))?;
    let leaves = d.leaves();
    if let Some(out) = output {
        let parts: Vec<sssrig::gltf_io::Part> = leaves
            .iter()
            .enumerate()
            .map(|(i, &l)| {
                let c = &d.parts[l].component;
                let [r, g, b] = sssrig::preview::palette(i).map(|x| (x as f32 / 255.0).powf(2.2));
                sssrig::gltf_io::Part {
                    name: format!("component_{l}"),
                    positions: &c.positions,
                    triangles: &c.triangles,
                    color: [r, g, b, 1.0],
                }
            })
            .collect();
        sssrig::gltf_io::write_parts(&parts, out)?;
    }
    if let Some(path) = preview {
        let scene = sssrig::preview::decomposition_scene(&d, &leaves, None)?;
        let views = [
            sssrig::preview::View::Front,
            sssrig::preview::View::Side,
            sssrig::preview::View::Top,
        ];
        let img = sssrig::preview::render_views(
            &scene,
            &views,
            sssrig::preview::TILE,
            sssrig::preview::TILE,
        );
        sssrig::preview::save_png(&img, path)?;
    }
    if let Some(path) = json {
        let doc = sssrig::report::DecompositionJson::new(&d, &leaves);
        sssrig::gltf_io::write_atomically(path, serde_json::to_string_pretty(&doc)?.as_bytes())?;
    }
    if !talk.quiet {
        let cuts = d.parts.iter().filter(|p| p.cut.is_some()).count();
        println!("{} components from {cuts} cuts", leaves.len());
    }
    Ok(())
}

fn skeleton(
    input: &Path,
    output: Option<&Path>,
    preview: Option<&Path>,
    levels: bool,
    sss: SssArgs,
    talk: Talk,
) -> anyhow::Result<()> {
    let model = load(input, talk)?;
    let solid = sssrig::solid::solid(&model.mesh, &sss.solid_options())
        .with_context(|| format!("{}", input.display()))?;
    let d = solid.decomposition(model.mesh.size())?;
    let result =
        sssrig::sss::sss(d, &sss.options()).with_context(|| format!("{}", input.display()))?;
    let doc = sssrig::report::SkeletonJson::new(result.skeletons());
    let text = serde_json::to_string_pretty(&doc)?;
    match output {
        Some(path) => sssrig::gltf_io::write_atomically(path, text.as_bytes())?,
        None => println!("{text}"),
    }
    if let Some(path) = preview {
        let img = sssrig::preview::levels_figure(
            &result.decomposition,
            &result.levels,
            result.skeletons(),
            levels,
        )?;
        sssrig::preview::save_png(&img, path)?;
    }
    Ok(())
}

/// One rigging job's settings, shared by every file of a folder.
struct RigJob {
    weights_json: Option<PathBuf>,
    options: RigOptions,
    preview: Option<PathBuf>,
    report: Option<PathBuf>,
    demo_animation: bool,
    talk: Talk,
}

impl RigJob {
    /// Rigs one file; `single` shows a spinner with the stage names on a terminal.
    fn rig_file(&self, input: &Path, output: &Path, single: bool) -> anyhow::Result<()> {
        let model = load(input, self.talk)?;
        let bar = (single && !self.talk.quiet)
            .then(sssrig_cli_batch::spinner)
            .flatten();
        let verbose = self.talk.verbose;
        let mut on_stage = |stage: &str| {
            if let Some(b) = &bar {
                b.set_message(stage.to_string());
            }
            if verbose {
                eprintln!("sssrig: {stage}");
            }
        };
        let result = auto_rig_with(&model, &self.options, &mut on_stage)
            .with_context(|| format!("{}", input.display()))?;
        on_stage("writing");
        let write = sssrig::gltf_io::WriteOptions {
            demo_animation: self.demo_animation,
        };
        let warnings = sssrig::gltf_io::write_rigged_with(
            &model.asset,
            &model.scene,
            &result.rig,
            output,
            &write,
        )?;
        if let Some(b) = bar {
            b.finish_and_clear();
        }
        warnings.iter().for_each(|w| self.talk.warn(w));
        if let Some(path) = &self.preview {
            let img = sssrig::preview::rig_figure(
                &model.scene.positions,
                &model.scene.triangles,
                &result.rig.weights,
                &result.rig,
            )?;
            sssrig::preview::save_png(&img, &sidecar(path, input, single, ".png"))?;
        }
        if let Some(path) = &self.weights_json {
            let doc = sssrig::report::RigJson::new(&result.rig, &model.mesh);
            sssrig::gltf_io::write_atomically(
                &sidecar(path, input, single, ".weights.json"),
                serde_json::to_string(&doc)?.as_bytes(),
            )?;
        }
        if let Some(path) = &self.report {
            let text = serde_json::to_string_pretty(&result.report)?;
            sssrig::gltf_io::write_atomically(
                &sidecar(path, input, single, ".report.json"),
                text.as_bytes(),
            )?;
        }
        if self.talk.verbose {
            for (stage, s) in &result.report.seconds {
                eprintln!("sssrig: {stage}: {s:.3} s");
            }
        }
        if !self.talk.quiet && single {
            println!(
                "{}: {} joints ({} leaves), {} components, {} vertices weighted",
                output.display(),
                result.report.joints,
                result.report.leaves,
                result.report.components,
                result.report.vertices_weighted
            );
        }
        Ok(())
    }
}

/// For a folder job the given path is a folder, and each file gets `<stem><suffix>` in it.
fn sidecar(path: &Path, input: &Path, single: bool, suffix: &str) -> PathBuf {
    if single {
        return path.to_path_buf();
    }
    let stem = input
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_default();
    path.join(format!("{stem}{suffix}"))
}

/// Rigging a folder of files in parallel, and the progress display.
mod sssrig_cli_batch {
    use super::RigJob;
    use indicatif::{ProgressBar, ProgressStyle};
    use rayon::prelude::*;
    use std::io::IsTerminal;
    use std::path::{Path, PathBuf};

    /// A spinner on stderr, if stderr is a terminal.
    pub fn spinner() -> Option<ProgressBar> {
        if !std::io::stderr().is_terminal() {
            return None;
        }
        let b = ProgressBar::new_spinner();
        b.enable_steady_tick(std::time::Duration::from_millis(120));
        Some(b)
    }

    /// Rigs every .glb/.gltf of `input` into `output` (created if needed) in parallel; a failing
    /// file does not stop the others; prints a summary and fails if any file failed.
    pub fn rig_folder(input: &Path, output: &Path, job: &RigJob) -> anyhow::Result<()> {
        let files = gltf_files(input)?;
        std::fs::create_dir_all(output)
            .map_err(|e| anyhow::anyhow!("{}: {e}", output.display()))?;
        for dir in [&job.preview, &job.report, &job.weights_json]
            .into_iter()
            .flatten()
        {
            std::fs::create_dir_all(dir).map_err(|e| anyhow::anyhow!("{}: {e}", dir.display()))?;
        }
        let bar = (!job.talk.quiet && std::io::stderr().is_terminal()).then(|| {
            let b = ProgressBar::new(files.len() as u64);
            if let Ok(style) = ProgressStyle::with_template("{bar:30} {pos}/{len} {msg}") {
                b.set_style(style);
            }
            b
        });
        let results: Vec<(PathBuf, anyhow::Result<()>)> = files
            .par_iter()
            .map(|f| {
                let name = f.file_name().map(PathBuf::from).unwrap_or_default();
                let out = output.join(name).with_extension("glb");
                let r = job.rig_file(f, &out, false);
                if let Some(b) = &bar {
                    b.inc(1);
                }
                (f.clone(), r)
            })
            .collect();
        if let Some(b) = bar {
            b.finish_and_clear();
        }
        let failed = results.iter().filter(|r| r.1.is_err()).count();
        if !job.talk.quiet {
            for (f, r) in &results {
                match r {
                    Ok(()) => println!("ok     {}", f.display()),
                    Err(e) => {
                        let (name, m) = (f.display().to_string(), crate::one_line(e));
                        if m.starts_with(&name) {
                            println!("failed {m}");
                        } else {
                            println!("failed {name}: {m}");
                        }
                    }
                }
            }
            println!("{} rigged, {failed} failed", results.len() - failed);
        }
        match failed {
            0 => Ok(()),
            n => Err(anyhow::anyhow!("{n} of {} files failed", results.len())),
        }
    }

    /// The .glb and .gltf files of a folder, sorted by name.
    fn gltf_files(dir: &Path) -> anyhow::Result<Vec<PathBuf>> {
        let mut files: Vec<PathBuf> = std::fs::read_dir(dir)
            .map_err(|e| anyhow::anyhow!("{}: {e}", dir.display()))?
            .filter_map(|e| e.ok().map(|e| e.path()))
            .filter(|p| {
                p.extension().is_some_and(|e| {
                    e.eq_ignore_ascii_case("glb") || e.eq_ignore_ascii_case("gltf")
                })
            })
            .collect();
        files.sort();
        if files.is_empty() {
            anyhow::bail!("{}: no .glb or .gltf files", dir.display());
        }
        Ok(files)
    }
}

/// The error and its causes on one line, each said once (an I/O error names its file and carries
/// the operating system's message, which the chain would otherwise repeat).
fn one_line(e: &anyhow::Error) -> String {
    let mut line = String::new();
    for cause in e.chain() {
        let m = cause.to_string();
        if line.contains(&m) {
            continue;
        }
        if m.contains(&line) {
            line = m;
        } else {
            line = format!("{line}: {m}");
        }
    }
    line
}
