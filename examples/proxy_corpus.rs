//! Measures `watertight_proxy` on the corpus meshes and on large synthetic inputs: triangle counts,
//! shells and genus, closed/manifold, time (median of 5), and how far the input's (welded) vertices
//! are from the proxy — max, mean, share within one voxel — and the proxy's vertices from the
//! input, in voxels of the proxy lattice. "wall ms" is elapsed time, "cpu ms" the CPU time of all
//! threads (medians of five runs).
//!
//! Run: `cargo run --release --example proxy_corpus [FILES...]` (default: the corpus under
//! /work/shared/corpus/unrigged). Environment: `PROXY_RESOLUTION`, `PROXY_CLOSE` override the
//! default options; `PROXY_SYNTHETIC=0` skips the synthetic inputs.

use glam::{DVec3, Vec3};
use parry3d::query::PointQuery;
use parry3d::shape::TriMesh;
use sssrig::mesh::isosurface::{isosurface, Grid};
use sssrig::mesh::proxy::{watertight_proxy, ProxyOptions};
use sssrig::mesh::Mesh;
use std::path::PathBuf;
use std::time::Instant;

fn main() -> anyhow::Result<()> {
    let mut files: Vec<PathBuf> = std::env::args().skip(1).map(PathBuf::from).collect();
    if files.is_empty() {
        let dir = std::fs::read_dir("/work/shared/corpus/unrigged")?;
        files = dir.filter_map(|e| e.ok().map(|e| e.path())).collect();
        files.sort();
    }
    let env = |k: &str, d: usize| {
        std::env::var(k)
            .ok()
            .and_then(|v| v.parse().ok())
            .unwrap_or(d)
    };
    let defaults = ProxyOptions::default();
    let opts = ProxyOptions {
        resolution: env("PROXY_RESOLUTION", defaults.resolution),
        close: env("PROXY_CLOSE", defaults.close),
        ..defaults
    };
    let synthetic = std::env::var("PROXY_SYNTHETIC").map_or(true, |v| v != "0");
    println!(
        "options: {opts:?}, threads: {}",
        rayon::current_num_threads()
    );
    let header = [
        "input",
        "tris",
        "proxy",
        "shells",
        "genus",
        "closed",
        "wall ms",
        "cpu ms",
        "in→max",
        "in→mean",
        "in≤1",
        "out→max",
        "out→mean",
    ];
    println!(
        "{:<22} {:>8} {:>8} {:>6} {:>5} {:>6} {:>8} {:>8} {:>7} {:>7} {:>7} {:>7} {:>7}",
        header[0],
        header[1],
        header[2],
        header[3],
        header[4],
        header[5],
        header[6],
        header[7],
        header[8],
        header[9],
        header[10],
        header[11],
        header[12]
    );
    for f in &files {
        let model = sssrig::Model::load(f)?;
        let name = f
            .file_name()
            .unwrap_or_default()
            .to_string_lossy()
            .into_owned();
        report(&name, &model.mesh, &opts, true)?;
    }
    if !synthetic {
        return Ok(());
    }
    let torus = sssrig::shapes::torus(1.0, 0.35, 250, 200)?;
    report("torus 100k", &torus, &opts, true)?;
    let figure = fine_stick_figure()?;
    report("stick figure fine", &figure, &opts, true)?;
    let sphere = sssrig::shapes::icosphere(1.0, 8)?;
    report("icosphere 1.3M", &sphere, &opts, false)?;
    time_isosurface()?;
    Ok(())
}

/// One line of the table; distances are skipped for huge inputs.
fn report(name: &str, mesh: &Mesh, opts: &ProxyOptions, distances: bool) -> anyhow::Result<()> {
    let (mut times, mut cpu) = (Vec::new(), Vec::new());
    let mut proxy = None;
    for _ in 0..5 {
        let (t, c) = (Instant::now(), cpu_ms());
        proxy = Some(watertight_proxy(mesh, opts)?);
        times.push(t.elapsed().as_secs_f64() * 1e3);
        cpu.push(cpu_ms() - c);
    }
    times.sort_by(f64::total_cmp);
    cpu.sort_by(f64::total_cmp);
    let proxy = proxy.expect("ran five times");
    let f = proxy.facts();
    let manifold = f.closed && f.orientable && f.non_manifold_edges == 0;
    let h = (mesh.bbox().max - mesh.bbox().min).max_element() / opts.resolution as f64;
    let (a, b) = if distances {
        (
            distance_stats(mesh, &proxy, h),
            distance_stats(&proxy, mesh, h),
        )
    } else {
        ([f64::NAN; 3], [f64::NAN; 3])
    };
    println!(
        "{:<22} {:>8} {:>8} {:>6} {:>5} {:>6} {:>8.1} {:>8.1} {:>7.2} {:>7.3} {:>6.1}% {:>7.2} {:>7.3}",
        name,
        mesh.triangles().len(),
        f.triangles,
        f.shells,
        f.genus.map_or("-".into(), |g| g.to_string()),
        if manifold { "yes" } else { "NO" },
        times[2],
        cpu[2],
        a[0],
        a[1],
        a[2] * 100.0,
        b[0],
        b[1]
    );
    Ok(())
}

/// CPU time used so far by all threads of this process, in ms (Linux: the sum of every thread's
/// `/proc/self/task/*/schedstat`), so timings stay meaningful on a loaded machine.
fn cpu_ms() -> f64 {
    let Ok(tasks) = std::fs::read_dir("/proc/self/task") else {
        return f64::NAN;
    };
    let ns: u64 = tasks
        .filter_map(|t| std::fs::read_to_string(t.ok()?.path().join("schedstat")).ok())
        .filter_map(|s| s.split_whitespace().next()?.parse::<u64>().ok())
        .sum();
    ns as f64 / 1e6
}

/// Max and mean distance (in voxels of size `h`) from the vertices of `from` to the surface `to`,
/// and the fraction of them within one voxel.
fn distance_stats(from: &Mesh, to: &Mesh, h: f64) -> [f64; 3] {
    let verts: Vec<Vec3> = to.positions().iter().map(|p| p.as_vec3()).collect();
    let Ok(target) = TriMesh::new(verts, to.triangles().to_vec()) else {
        return [f64::NAN; 3];
    };
    let d: Vec<f64> = from
        .positions()
        .iter()
        .map(|p| {
            let q = p.as_vec3();
            f64::from((target.project_local_point(q, false).point - q).length()) / h
        })
        .collect();
    let max = d.iter().copied().fold(0.0, f64::max);
    let n = d.len() as f64;
    let within = d.iter().filter(|&&x| x <= 1.0).count() as f64;
    [max, d.iter().sum::<f64>() / n, within / n]
}

/// The stick figure with every triangle split in 16 (about 290k triangles, same surface): a large
/// character-shaped input.
fn fine_stick_figure() -> anyhow::Result<Mesh> {
    let fig = sssrig::shapes::stick_figure();
    // Split every triangle in four twice (midpoints, no smoothing): 16× the triangles.
    let mut positions = fig.positions().to_vec();
    let mut tris = fig.triangles().to_vec();
    for _ in 0..2 {
        let mut mid = std::collections::HashMap::new();
        let mut out = Vec::with_capacity(tris.len() * 4);
        for &[a, b, c] in &tris {
            let mut m = |x: u32, y: u32| {
                *mid.entry((x.min(y), x.max(y))).or_insert_with(|| {
                    positions.push((positions[x as usize] + positions[y as usize]) * 0.5);
                    (positions.len() - 1) as u32
                })
            };
            let (ab, bc, ca) = (m(a, b), m(b, c), m(c, a));
            out.extend([[a, ab, ca], [b, bc, ab], [c, ca, bc], [ab, bc, ca]]);
        }
        tris = out;
    }
    Ok(Mesh::new(positions, tris)?)
}

/// Times `isosurface` on spheres sampled on grids of growing size.
fn time_isosurface() -> anyhow::Result<()> {
    for n in [64usize, 128, 256] {
        let cell = 2.0 / (n - 1) as f64;
        let grid = Grid::from_fn(DVec3::splat(-1.0), cell, [n; 3], |p| {
            (p.length() - 0.8) as f32
        })?;
        let mut best = f64::INFINITY;
        let mut tris = 0;
        for _ in 0..3 {
            let t = Instant::now();
            tris = isosurface(&grid, 0.0)?.triangles().len();
            best = best.min(t.elapsed().as_secs_f64() * 1e3);
        }
        println!("isosurface {n}^3 sphere: {tris} triangles, {best:.1} ms");
    }
    Ok(())
}
