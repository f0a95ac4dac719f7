//! A watertight stand-in for a messy triangle mesh: closed, manifold and outward-oriented, in the
//! input's frame, following the input surface to within about one voxel.
//!
//! Real characters are open (holes at the neck or sleeves), made of many shells (eyes, teeth,
//! buckles, limbs pushed into the body), non-manifold or self-intersecting; the paper's
//! decomposition (§3) needs a polyhedron. The proxy is built on a voxel lattice:
//!
//! 1. the exact distance from every node within a voxel of the surface to its nearest triangle,
//!    and one more ring of nodes from their neighbours' nearest triangles (the band);
//! 2. the lattice edges that the surface crosses;
//! 3. a morphological closing by `close` voxels: the nodes within `close` voxels of the band are
//!    closed, the outside is flood-filled from the border around them and grown back by `close`
//!    (exact distance transforms); band nodes whose step away from the surface leads to the
//!    grown-back outside are opened too, since it stops short of the surface by up to √3 voxels;
//! 4. the closing's fills — connected closed nodes that the border reaches without the closing —
//!    are kept only where they seal an interior behind a hole: the generalised winding number at
//!    the fill's deepest node is at least 1/2. Fills between separate parts (two legs, fingers, a
//!    hand at the hip) are opened again, so the closing seals holes without webbing gaps;
//! 5. the outside proper: a flood fill from the border through open nodes along edges the surface
//!    does not cross — so no node is misplaced, however close to the surface it is;
//! 6. a signed distance: minus the band distance inside, plus outside; where the surface has the
//!    outside on both sides (an open sheet, a part thinner than a voxel) it is thickened to a slab
//!    of half-width √3/2 voxels instead of vanishing; then a light binomial blur, which removes
//!    one-node tunnels and specks where surfaces come within a voxel of each other;
//! 7. the tunnels that a closing by `close` voxels would fill get a thin plug across
//!    ([`tunnels`]): where two surfaces come within a voxel or two (lips, a hand on a thigh)
//!    whether a tunnel is left between them depends on how the lattice falls, and each one is a
//!    handle the decomposition would have to cut. No gap is webbed and no pocket filled;
//! 8. [`isosurface`] of that field at 0, without the shells that enclose less than one voxel.
//!
//! Shells inside or touching others (or closer than about a voxel) merge into one solid;
//! free-floating shells stay separate. Everything is linear in triangles plus voxels, except the
//! winding numbers (at most 16 of them, each over blocks of triangles), an edge sort of the input
//! when one is needed and a sort of the nodes a closing adds, for the plugs.

pub(crate) mod band;
mod crossings;
mod edt;
mod flood;
mod lattice;
mod seal;
mod tunnels;
mod winding;

use crate::error::{Error, Result};
use crate::mesh::isosurface::{isosurface, Grid};
use crate::mesh::{topology, Aabb, Mesh};
use band::Band;
use glam::DVec3;
use lattice::Lattice;
use rayon::prelude::*;

/// Half the diagonal of a voxel, in voxels: every point of a voxel is this close to its centre node,
/// so the nodes this close to the surface hold every voxel it passes through.
const SURFACE_BAND: f64 = 0.866_025_4;

/// How far from the surface (in voxels) distances are computed exactly. One more ring of nodes gets
/// them from its neighbours' nearest triangles, which covers both ends of any lattice-cell diagonal
/// (√3 voxels) that the surface crosses.
const BAND_MARGIN: f64 = 1.0;

/// The most lattice nodes a proxy may use (2^26, about 400³): some 50 bytes each, so about 3 GB.
pub const MAX_LATTICE: usize = 1 << 26;

/// The distance (in voxels) taken for nodes beyond the band and its ring.
const FAR: f64 = 2.0;

/// How much further than `close` (in voxels) the grown-back outside may reach into the band, so that
/// outside nodes near the surface are not lost to the closing (on a plane, a node's distance to the
/// flood-filled outside exceeds `close` by up to about √3 voxels).
const REACH_SLACK: f64 = 1.75;

/// How far (in voxels) past its nearest surface point a band node looks for solid, to tell the
/// outer side of a solid's skin from an open sheet.
const PROBE_DEPTH: f64 = 1.0;

/// The field value (in voxels, negative: inside) given to the nodes of a tunnel's plug. Their open
/// neighbours lie within a voxel or so of the surface, so the plug comes out a fraction of a voxel
/// thick.
const PLUG_DEPTH: f64 = 0.25;

/// The resolution, closing and lattice placement of [`watertight_proxy`].
///
/// Defaults: `resolution` 96 and `close` 2. At 96 voxels along the longest side a 1.8 m character
/// gets 1.9 cm voxels: limbs are several voxels thick, fingers about one, and the proxy of a 100k
/// triangle mesh takes a fraction of a second. A closing of 2 voxels seals holes up to about 5
/// voxels wide (≈ 10 cm at that scale: a neck, a sleeve or an eye socket left open) that lead into
/// an interior. Since fills are kept only where they seal an interior, a wider closing does not web
/// fingers or glue limbs, but each cap sags deeper into its hole (by up to `close` voxels) and the
/// lattice grows by the padding.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ProxyOptions {
    /// Voxels along the longest side of the input's bounding box (at least 2, at most 2048, and the
    /// padded lattice at most [`MAX_LATTICE`] nodes).
    pub resolution: usize,
    /// Voxels of morphological closing: holes up to about `2 · (close + 0.87)` voxels wide that lead
    /// into an interior are sealed, and tunnels that a closing this wide fills are plugged.
    pub close: usize,
    /// The lattice's placement: a shift of every node along the input's three axes, in voxels
    /// (each in 0..=1; 0 puts the nodes half a voxel off the bounding box's sides). Parts about a
    /// voxel thick, or closer than a voxel to each other, come out differently for different
    /// placements; the README's quality table is also measured over several ("Over lattice
    /// placements").
    pub offset: [f64; 3],
}

impl Default for ProxyOptions {
    fn default() -> Self {
        ProxyOptions {
            resolution: 96,
            close: 2,
            offset: [0.0; 3],
        }
    }
}

/// A closed, manifold, consistently outward-oriented stand-in for `mesh` (see the module doc for
/// the method).
///
/// The result is the iso-surface of a signed distance on a lattice of `opts.resolution` voxels
/// along the longest side of the input's bounding box. It lies in the input's frame; where the
/// input bounds a solid it follows the surface to a fraction of a voxel (the final blur moves a
/// sphere of radius ρ inward by about h²/(2ρ) for voxel size h), open sheets become slabs about
/// 1.7 voxels thick, sealed holes get caps that sag into them by up to `close` voxels and narrow
/// tunnels get plugs a fraction of a voxel thick. Fails on a zero-size input or options out of
/// range.
pub fn watertight_proxy(mesh: &Mesh, opts: &ProxyOptions) -> Result<Mesh> {
    let lattice = lattice_around(&mesh.bbox(), opts)?;
    let mut band = band::nearest_band(mesh, &lattice, BAND_MARGIN * lattice.h);
    band.grow(mesh, &lattice);
    let blocked = crossings::blocked_edges(mesh, &lattice);
    let (outside, grown) = outside(mesh, &lattice, &band, &blocked, opts.close);
    let mut field = blur(
        &lattice,
        signed_field(mesh, &lattice, &band, &outside, &grown),
    );
    plug_tunnels(&lattice, &mut field, opts.close);
    let grid = Grid::new(lattice.origin, lattice.h, lattice.dims, field)?;
    drop_specks(isosurface(&grid, 0.0)?, lattice.h.powi(3))
}

/// Makes the nodes of [`tunnels::plug`]'s plugs, across the tunnels that a closing of `close`
/// voxels would fill, solid: [`PLUG_DEPTH`] voxels inside.
fn plug_tunnels(lattice: &Lattice, field: &mut [f32], close: usize) {
    let mut solid: Vec<bool> = field.iter().map(|&f| f < 0.0).collect();
    for i in tunnels::plug(lattice, &mut solid, close) {
        field[i] = (-PLUG_DEPTH * lattice.h) as f32;
    }
}

/// The lattice over `bbox` with `resolution` voxels along its longest side and `close + 3` voxels
/// of padding on every side, so the border is far from the surface and its closing. Nodes sit half
/// a voxel off the box's sides, so the flat sides common in real and test meshes do not pass
/// exactly through nodes, then move by `opts.offset` voxels.
fn lattice_around(bbox: &Aabb, opts: &ProxyOptions) -> Result<Lattice> {
    if !(2..=2048).contains(&opts.resolution)
        || opts.close > opts.resolution
        || !opts.offset.iter().all(|o| (0.0..=1.0).contains(o))
    {
        return Err(Error::InvalidInput(format!(
            "proxy resolution must be in 2..=2048, close at most the resolution and the lattice \
             offsets in 0..=1, got {opts:?}"
        )));
    }
    let size = bbox.max - bbox.min;
    let longest = size.max_element();
    if !(longest > 0.0 && longest.is_finite()) {
        return Err(Error::BadGeometry(
            "the mesh has zero size, it has no proxy".into(),
        ));
    }
    let h = longest / opts.resolution as f64;
    let pad = opts.close + 3;
    let dims = [0, 1, 2].map(|a| (size[a] / h - 1e-9).ceil().max(0.0) as usize + 2 + 2 * pad);
    if dims.iter().product::<usize>() > MAX_LATTICE {
        return Err(Error::InvalidInput(format!(
            "a {dims:?} proxy lattice is too large; lower the resolution"
        )));
    }
    Ok(Lattice {
        origin: bbox.min + (DVec3::from(opts.offset) - DVec3::splat(pad as f64 + 0.5)) * h,
        h,
        dims,
    })
}

/// The outside nodes: reachable from the border along edges the surface does not cross, through
/// nodes the closing leaves open (steps 3 to 5 of the module doc); and the squared distance (in
/// voxels) from every node to the nodes within √3/2 voxels of the surface.
fn outside(
    mesh: &Mesh,
    lattice: &Lattice,
    band: &Band,
    blocked: &[u8],
    close: usize,
) -> (Vec<bool>, Vec<f32>) {
    let skin = |i: usize| {
        band.distance(i)
            .is_some_and(|d| d <= SURFACE_BAND * lattice.h)
    };
    let r2 = (close * close) as f32;
    // The flood fill of the exterior (serial) runs beside the closing.
    let (exterior, (grown, mut open)) = rayon::join(
        || flood::from_border(lattice, |_| true, Some(blocked)),
        || {
            let grown = edt::squared_distance(lattice, skin);
            let far = flood::from_border(lattice, |i| grown[i] > r2, None);
            let slack2 = (close as f64 + REACH_SLACK).powi(2) as f32;
            // Only compared with r2 and slack2 (which is larger): exact up to slack2 is enough.
            let back = edt::squared_distance_within(lattice, |i| far[i], slack2);
            let mut open: Vec<bool> = back.iter().map(|&b| b <= r2).collect();
            open_band_slack(mesh, lattice, band, |i| back[i] <= slack2, &mut open);
            (grown, open)
        },
    );
    seal::open_unsealing_fills(mesh, lattice, blocked, &exterior, &grown, &mut open);
    (
        flood::from_border(lattice, |i| open[i], Some(blocked)),
        grown,
    )
}

/// Opens the closed band nodes within `slack` of the outside whose step away from their nearest
/// surface point leads to an open node. Farther nodes go first, so the outer band nodes decide the
/// inner ones and what stays closed is what the closing filled, with the band between it and the
/// surface (never a closed shell cut off by an open layer).
fn open_band_slack(
    mesh: &Mesh,
    lattice: &Lattice,
    band: &Band,
    slack: impl Fn(usize) -> bool + Sync,
    open: &mut [bool],
) {
    let mut candidates: Vec<(f64, usize)> = (0..lattice.len())
        .into_par_iter()
        .filter(|&i| !open[i] && slack(i))
        .filter_map(|i| Some((band.distance(i)?, i)))
        .collect();
    candidates.sort_unstable_by(|a, b| b.0.total_cmp(&a.0));
    // The steps depend on the band alone: found once, in parallel.
    let steps: Vec<[Option<usize>; 2]> = candidates
        .par_iter()
        .map(|&(_, i)| away_steps(mesh, lattice, band, i))
        .collect();
    for _ in 0..2 {
        for (&(_, i), steps) in candidates.iter().zip(&steps) {
            if !open[i] && steps.iter().flatten().any(|&j| open[j]) {
                open[i] = true;
            }
        }
    }
}

/// The neighbours of band node `i` one step (rounded to the 26 directions) away from its nearest
/// surface point, or on both sides of that triangle for a node on the surface.
fn away_steps(mesh: &Mesh, lattice: &Lattice, band: &Band, i: usize) -> [Option<usize>; 2] {
    let Some(t) = band.triangle(i) else {
        return [None, None];
    };
    let tri = mesh.corners(t);
    let c = lattice.coords(i);
    let node = lattice.position(c);
    let away = node - band::closest_point(node, tri);
    if away.length() > 1e-6 * lattice.h {
        return [step(lattice, c, away.normalize()), None];
    }
    let n = (tri[1] - tri[0]).cross(tri[2] - tri[0]).normalize_or_zero();
    [step(lattice, c, n), step(lattice, c, -n)]
}

/// The node one step from `c` along the unit vector `dir` rounded to the 26 directions, if it is
/// another node of the lattice.
fn step(lattice: &Lattice, c: [usize; 3], dir: DVec3) -> Option<usize> {
    let mut n = [0; 3];
    for a in 0..3 {
        n[a] = usize::try_from(c[a] as i64 + dir[a].round() as i64)
            .ok()
            .filter(|&x| x < lattice.dims[a])?;
    }
    (n != c).then(|| lattice.index(n))
}

/// The signed field whose zero set is the proxy (step 6 of the module doc), in world units. Beyond
/// the band and its ring, distances are estimated from `grown`, the squared distance in voxels to
/// the nodes within √3/2 voxels of the surface.
fn signed_field(
    mesh: &Mesh,
    lattice: &Lattice,
    band: &Band,
    outside: &[bool],
    grown: &[f32],
) -> Vec<f32> {
    let h = lattice.h;
    let floor = 1e-3 * h;
    (0..lattice.len())
        .into_par_iter()
        .map(|i| {
            let far = (f64::from(grown[i]).sqrt() + 0.5).max(FAR) * h;
            let d = band.distance(i).unwrap_or(far);
            let value = if !outside[i] {
                -d.max(floor)
            } else if open_sheet(mesh, lattice, band, outside, i) {
                d - SURFACE_BAND * h
            } else {
                d.max(floor)
            };
            value as f32
        })
        .collect()
}

/// The field smoothed by the binomial kernel (1, 2, 1)/4 along each axis (border nodes kept): it
/// removes tunnels and specks one node wide that the labels leave where surfaces come within a
/// voxel of each other. It adds about (h²/4)·∇²f, so it keeps planes exactly and moves a surface
/// inward by about h²(κ₁ + κ₂)/4 for principal curvatures κ₁, κ₂.
fn blur(lattice: &Lattice, field: Vec<f32>) -> Vec<f32> {
    let [nx, ny, nz] = lattice.dims;
    let blend = |out: &mut [f32], before: &[f32], at: &[f32], after: &[f32]| {
        for (((o, &b), &a), &c) in out.iter_mut().zip(before).zip(at).zip(after) {
            *o = 0.25 * b + 0.5 * a + 0.25 * c;
        }
    };
    let mut along_x = field.clone();
    along_x
        .par_chunks_mut(nx)
        .zip(field.par_chunks(nx))
        .for_each(|(out, row)| {
            if nx > 2 {
                blend(&mut out[1..nx - 1], row, &row[1..], &row[2..]);
            }
        });
    let mut along_y = along_x.clone();
    along_y
        .par_chunks_mut(nx * ny)
        .zip(along_x.par_chunks(nx * ny))
        .for_each(|(out, plane)| {
            for j in 1..ny.saturating_sub(1) {
                let row = |j: usize| &plane[nx * j..nx * (j + 1)];
                blend(
                    &mut out[nx * j..nx * (j + 1)],
                    row(j - 1),
                    row(j),
                    row(j + 1),
                );
            }
        });
    let mut along_z = along_y.clone();
    let plane = |k: usize| &along_y[nx * ny * k..nx * ny * (k + 1)];
    along_z
        .par_chunks_mut(nx * ny)
        .enumerate()
        .filter(|&(k, _)| k > 0 && k + 1 < nz)
        .for_each(|(k, out)| blend(out, plane(k - 1), plane(k), plane(k + 1)));
    along_z
}

/// Whether the surface nearest to outside node `i` (in the band) has the outside behind it too:
/// a probe [`PROBE_DEPTH`] voxels past the nearest surface point (away from the node, or along both
/// normals for a node on the surface) lands nearest to an outside node.
fn open_sheet(mesh: &Mesh, lattice: &Lattice, band: &Band, outside: &[bool], i: usize) -> bool {
    let Some(t) = band.triangle(i) else {
        return false;
    };
    let tri = mesh.corners(t);
    let node = lattice.position(lattice.coords(i));
    let foot = band::closest_point(node, tri);
    let depth = PROBE_DEPTH * lattice.h;
    let away = foot - node;
    let probes: Vec<DVec3> = if away.length() > 1e-6 * lattice.h {
        vec![foot + away.normalize() * depth]
    } else {
        let n = (tri[1] - tri[0]).cross(tri[2] - tri[0]).normalize_or_zero();
        vec![foot + n * depth, foot - n * depth]
    };
    probes.iter().all(|&p| nearest_outside(lattice, outside, p))
}

/// Whether the node nearest to `p` is outside.
fn nearest_outside(lattice: &Lattice, outside: &[bool], p: DVec3) -> bool {
    outside[lattice.index(lattice.nearest_node(p))]
}

/// `mesh` without its shells that enclose less than `min_volume` (either orientation): specks of a
/// single node or two, which the lattice cannot represent. The iso-surface is vertex-manifold, so
/// its shells are the classes of triangles joined through vertices (union–find, near-linear).
fn drop_specks(mesh: Mesh, min_volume: f64) -> Result<Mesh> {
    let tris = mesh.triangles();
    let mut sets = topology::UnionFind::new(mesh.positions().len());
    for &[a, b, c] in tris {
        sets.union(a, b);
        sets.union(a, c);
    }
    let mut volume = vec![0.0; mesh.positions().len()];
    for (t, &[a, ..]) in tris.iter().enumerate() {
        let [p, q, r] = mesh.corners(t);
        volume[sets.find(a) as usize] += p.dot(q.cross(r)) / 6.0;
    }
    let small =
        |v: u32, sets: &mut topology::UnionFind| volume[sets.find(v) as usize].abs() < min_volume;
    if !tris.iter().any(|t| small(t[0], &mut sets)) {
        return Ok(mesh);
    }
    let kept = tris
        .iter()
        .filter(|t| !small(t[0], &mut sets))
        .copied()
        .collect();
    Mesh::new(mesh.positions().to_vec(), kept)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::shapes;
    use glam::{DQuat, DVec3};
    use proptest::prelude::*;
    use std::f64::consts::PI;

    fn moved(mesh: &Mesh, f: impl Fn(DVec3) -> DVec3) -> Mesh {
        let p = mesh.positions().iter().map(|&p| f(p)).collect();
        Mesh::new(p, mesh.triangles().to_vec()).unwrap()
    }

    fn union(meshes: &[Mesh]) -> Mesh {
        let (mut p, mut t) = (Vec::new(), Vec::new());
        for m in meshes {
            let base = p.len() as u32;
            p.extend_from_slice(m.positions());
            t.extend(m.triangles().iter().map(|tri| tri.map(|v| v + base)));
        }
        Mesh::new(p, t).unwrap()
    }

    fn without(mesh: &Mesh, drop: impl Fn([DVec3; 3]) -> bool) -> Mesh {
        let t = (0..mesh.triangles().len())
            .filter(|&t| !drop(mesh.corners(t)))
            .map(|t| mesh.triangles()[t])
            .collect();
        Mesh::new(mesh.positions().to_vec(), t).unwrap()
    }

    fn signed_volume(mesh: &Mesh) -> f64 {
        crate::mesh::geometry::signed_volume(mesh.positions(), mesh.triangles())
    }

    /// The proxy, checked closed, manifold and outward; returns it with (shells, genus, volume).
    fn proxy(mesh: &Mesh, resolution: usize, close: usize) -> (Mesh, usize, u32, f64) {
        let p = watertight_proxy(
            mesh,
            &ProxyOptions {
                resolution,
                close,
                ..Default::default()
            },
        )
        .unwrap();
        p.validate().unwrap();
        let f = p.facts();
        assert!(
            f.closed && f.orientable && f.non_manifold_edges == 0,
            "{f:?}"
        );
        let v = signed_volume(&p);
        assert!(v > 0.0);
        (p, f.shells, f.genus.unwrap(), v)
    }

    #[test]
    fn a_box_missing_a_side_is_sealed_by_a_wide_closing() {
        let open = without(&shapes::cube(), |t| t.iter().all(|p| p.y > 0.49));
        assert!(!open.facts().closed);
        let (_, shells, genus, v) = proxy(&open, 16, 16);
        assert_eq!((shells, genus), (1, 0));
        // The closing's ball sags into the missing side a little: a few percent of the volume.
        assert!(v > 0.9 && v < 1.02, "volume {v}");
    }

    #[test]
    fn a_small_hole_is_sealed_at_the_default_closing() {
        // A cube of 24³ cells whose top face has one cell (4 voxels wide at 96) removed.
        let cells: Vec<[i32; 3]> = (0..24)
            .flat_map(|i| (0..24).flat_map(move |j| (0..24).map(move |k| [i, j, k])))
            .collect();
        let cube = shapes::polycube(&cells, 1.0 / 24.0).unwrap();
        let hole = |p: DVec3| {
            p.y > 0.999
                && (11.0..=12.0).contains(&(p.x * 24.0))
                && (11.0..=12.0).contains(&(p.z * 24.0))
        };
        let open = without(&cube, |t| t.iter().all(|&p| hole(p)));
        assert_eq!(open.facts().boundary_loops, 1);
        let (_, shells, genus, v) = proxy(&open, 96, 2);
        assert_eq!((shells, genus), (1, 0));
        assert!((v - 1.0).abs() < 0.02, "volume {v}");
    }

    #[test]
    fn interpenetrating_boxes_merge_and_distant_ones_stay_apart() {
        let a = shapes::cube();
        let b = moved(&a, |p| p + DVec3::new(0.5, 0.3, 0.2));
        let (_, shells, genus, v) = proxy(&union(&[a.clone(), b]), 64, 2);
        assert_eq!((shells, genus), (1, 0));
        let exact = 2.0 - 0.5 * 0.7 * 0.8;
        assert!((v / exact - 1.0).abs() < 0.02, "volume {v} vs {exact}");
        let far = moved(&a, |p| p + DVec3::new(3.0, 0.0, 0.0));
        let (_, shells, genus, v) = proxy(&union(&[a, far]), 64, 2);
        assert_eq!((shells, genus), (2, 0));
        assert!((v / 2.0 - 1.0).abs() < 0.03, "volume {v}");
    }

    #[test]
    fn a_sphere_inside_a_sphere_is_one_solid() {
        let outer = shapes::icosphere(1.0, 4).unwrap();
        let inner = moved(&shapes::icosphere(0.3, 2).unwrap(), |p| p + DVec3::X * 0.2);
        let (_, shells, genus, v) = proxy(&union(&[outer.clone(), inner]), 64, 2);
        assert_eq!((shells, genus), (1, 0));
        assert!((v / signed_volume(&outer) - 1.0).abs() < 0.02);
    }

    #[test]
    fn a_closed_surface_is_followed_to_a_fraction_of_a_voxel() {
        let sphere = shapes::icosphere(1.0, 5).unwrap();
        let (p, _, _, v) = proxy(&sphere, 96, 2);
        let h = 2.0 / 96.0;
        let worst = p
            .positions()
            .iter()
            .map(|q| (q.length() - 1.0).abs())
            .fold(0.0, f64::max);
        assert!(worst < 0.25 * h, "worst {} voxels", worst / h);
        assert!((v / (4.0 / 3.0 * PI) - 1.0).abs() < 0.01);
    }

    #[test]
    fn a_sphere_is_followed_at_every_placement_of_the_lattice() {
        let sphere = shapes::icosphere(1.0, 4).unwrap();
        let h = 2.0 / 48.0;
        let mut seen: Vec<Vec<DVec3>> = Vec::new();
        for offset in [[0.0; 3], [0.5; 3], [0.25, 0.75, 0.1], [1.0, 0.0, 0.6]] {
            let opts = ProxyOptions {
                resolution: 48,
                offset,
                ..Default::default()
            };
            let p = watertight_proxy(&sphere, &opts).unwrap();
            let f = p.facts();
            assert_eq!((f.shells, f.genus), (1, Some(0)), "offset {offset:?}");
            let worst = p
                .positions()
                .iter()
                .map(|q| (q.length() - 1.0).abs())
                .fold(0.0, f64::max);
            assert!(
                worst < 0.4 * h,
                "offset {offset:?}: worst {} voxels",
                worst / h
            );
            // The lattice moved: its iso-surface's vertices are not those of another placement.
            assert!(!seen.iter().any(|s| s.as_slice() == p.positions()));
            seen.push(p.positions().to_vec());
        }
    }

    #[test]
    fn an_open_sheet_becomes_a_thin_slab() {
        let sheet = without(&shapes::cube(), |t| !t.iter().all(|p| p.y > 0.49));
        let (p, shells, genus, _) = proxy(&sheet, 32, 2);
        assert_eq!((shells, genus), (1, 0));
        let b = p.bbox();
        let h = 1.0 / 32.0;
        let thick = (b.max.y - b.min.y) / h;
        assert!(thick < 2.0 && thick > 1.0, "{thick} voxels thick");
        assert!((b.max.x - b.min.x - 1.0).abs() < 2.0 * h);
    }

    #[test]
    fn bad_options_and_zero_size_are_errors() {
        let c = shapes::cube();
        for (resolution, close) in [(0, 0), (1, 0), (5000, 0), (8, 9), (1024, 0)] {
            assert!(watertight_proxy(
                &c,
                &ProxyOptions {
                    resolution,
                    close,
                    ..Default::default()
                }
            )
            .is_err());
        }
        for offset in [[-0.1, 0.0, 0.0], [0.0, 1.5, 0.0], [0.0, 0.0, f64::NAN]] {
            let opts = ProxyOptions {
                offset,
                ..Default::default()
            };
            assert!(matches!(
                watertight_proxy(&c, &opts),
                Err(Error::InvalidInput(_))
            ));
        }
        let dot = Mesh::new(vec![DVec3::ONE; 3], vec![[0, 1, 2]]).unwrap();
        assert!(matches!(
            watertight_proxy(&dot, &ProxyOptions::default()),
            Err(Error::BadGeometry(_))
        ));
    }

    #[test]
    fn close_parts_are_not_webbed_by_the_closing() {
        // Two long bars 3 voxels apart at resolution 64: the closing (2 voxels) spans the gap, but
        // the fill seals no interior, so it is opened again.
        let bar = moved(&shapes::cube(), |p| p * DVec3::new(0.25, 1.0, 0.25));
        let gap = 3.0 / 64.0;
        let other = moved(&bar, |p| p + DVec3::X * (0.25 + gap));
        let (_, shells, genus, _) = proxy(&union(&[bar, other]), 64, 2);
        assert_eq!((shells, genus), (2, 0));
    }

    #[test]
    fn a_narrow_tunnel_is_plugged_at_every_placement_and_a_wide_one_kept() {
        // Tori whose holes are 2 and 21 voxels across at resolution 64.
        for (minor, genus) in [(0.94, 0), (0.5, 1)] {
            let torus = shapes::torus(1.0, minor, 96, 48).unwrap();
            for k in 0..8 {
                let offset = [0.37 * k as f64, 0.61 * k as f64, 0.13 * k as f64].map(|x| x % 1.0);
                let opts = ProxyOptions {
                    resolution: 64,
                    offset,
                    ..Default::default()
                };
                let f = watertight_proxy(&torus, &opts).unwrap().facts();
                assert!(f.closed && f.orientable && f.non_manifold_edges == 0);
                assert_eq!(
                    (f.shells, f.genus),
                    (1, Some(genus)),
                    "minor {minor}, {offset:?}"
                );
            }
        }
    }

    #[test]
    fn an_inside_out_box_with_a_hole_is_still_sealed() {
        let cube = without(&shapes::cube(), |t| t.iter().all(|p| p.y > 0.49));
        let inverted = Mesh::new(
            cube.positions().to_vec(),
            cube.triangles()
                .iter()
                .map(|&[a, b, c]| [a, c, b])
                .collect(),
        )
        .unwrap();
        let (_, shells, genus, v) = proxy(&inverted, 16, 16);
        assert_eq!((shells, genus), (1, 0));
        assert!(v > 0.9 && v < 1.02, "volume {v}");
    }

    #[test]
    fn specks_are_dropped() {
        let big = shapes::cube();
        let speck = moved(&shapes::cube(), |p| p * 0.01 + DVec3::X * 3.0);
        let both = union(&[big, speck]);
        assert_eq!(drop_specks(both.clone(), 1e-3).unwrap().facts().shells, 1);
        assert_eq!(drop_specks(both, 1e-9).unwrap().facts().shells, 2);
    }

    fn torus_and_ball() -> Mesh {
        let torus = shapes::torus(1.0, 0.35, 48, 24).unwrap();
        let ball = moved(&shapes::icosphere(0.5, 3).unwrap(), |p| {
            p + DVec3::new(0.0, 0.0, 3.2)
        });
        union(&[torus, ball])
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(24))]
        /// Boxes at any offset and size relative to the lattice (faces on, near or between nodes)
        /// give one closed shell of the union's volume.
        #[test]
        fn overlapping_boxes_anywhere_give_one_solid(
            offset in (0.0..1.0f64, 0.0..1.0f64, 0.0..1.0f64),
            size in 0.3..1.0f64,
            resolution in 8usize..40,
        ) {
            let a = shapes::cube();
            let b = moved(&a, |p| p * size + DVec3::from(offset) * 0.5);
            let (_, shells, genus, v) = proxy(&union(&[a, b.clone()]), resolution, 2);
            prop_assert_eq!((shells, genus), (1, 0));
            let lo = b.bbox().min.max(DVec3::splat(-0.5));
            let hi = b.bbox().max.min(DVec3::splat(0.5));
            let overlap = (hi - lo).max(DVec3::ZERO).element_product();
            let exact = 1.0 + size.powi(3) - overlap;
            // A shift of half a voxel over the whole surface (at most the two boxes' areas).
            let h = (1.0f64).max(size + offset.0.max(offset.1).max(offset.2)) / resolution as f64;
            let area = 6.0 * (1.0 + size * size);
            prop_assert!((v - exact).abs() < 0.5 * h * area, "volume {} vs {}", v, exact);
        }
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(32))]
        /// Any triangle soup (crossing, open, degenerate, duplicated) gives a closed, manifold,
        /// outward proxy or a clean error, never a panic, wherever the lattice is placed.
        #[test]
        fn any_soup_gives_a_closed_manifold(
            corners in proptest::collection::vec((-1.0..1.0f64, -1.0..1.0f64, -1.0..1.0f64), 3..60),
            resolution in 4usize..24,
            close in 0usize..4,
            offset in (0.0..=1.0f64, 0.0..=1.0f64, 0.0..=1.0f64),
        ) {
            let p: Vec<DVec3> = corners.iter().map(|&c| DVec3::from(c)).collect();
            let t: Vec<[u32; 3]> =
                (0..p.len() as u32 / 3).map(|i| [3 * i, 3 * i + 1, 3 * i + 2]).collect();
            let Ok(soup) = Mesh::new(p, t) else { return Ok(()) };
            let offset = [offset.0, offset.1, offset.2];
            match watertight_proxy(&soup, &ProxyOptions { resolution, close, offset }) {
                Ok(proxy) => {
                    proxy.validate().unwrap();
                    let f = proxy.facts();
                    prop_assert!(f.closed && f.orientable && f.non_manifold_edges == 0);
                    prop_assert!(signed_volume(&proxy) > 0.0);
                }
                Err(e) => {
                    let expected = matches!(e, Error::NoGeometry(_) | Error::BadGeometry(_));
                    prop_assert!(expected, "{}", e);
                }
            }
        }
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(12))]
        /// A rigid motion and uniform scale of the input move and scale the proxy: same shells and
        /// genus, volume times s³.
        #[test]
        fn proxies_follow_similarity_transforms(
            axis in (-1.0..1.0f64, -1.0..1.0f64, -1.0..1.0f64),
            angle in 0.0..PI,
            shift in (-5.0..5.0f64, -5.0..5.0f64, -5.0..5.0f64),
            scale in 0.05..20.0f64,
        ) {
            let input = torus_and_ball();
            let (_, shells, genus, v0) = proxy(&input, 64, 2);
            prop_assert_eq!((shells, genus), (2, 1));
            let axis = DVec3::from(axis).try_normalize().unwrap_or(DVec3::Z);
            let q = DQuat::from_axis_angle(axis, angle);
            let t = DVec3::from(shift);
            let input = moved(&input, |p| q * p * scale + t);
            let (_, shells2, genus2, v) = proxy(&input, 64, 2);
            prop_assert_eq!((shells2, genus2), (shells, genus));
            let ratio = v / (v0 * scale.powi(3));
            prop_assert!((ratio - 1.0).abs() < 0.03, "volume ratio {}", ratio);
        }
    }
}
