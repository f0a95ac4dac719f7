//! How the watertight proxy's resolution drives the cost and the result of the decomposition, on
//! the four corpus characters in `samples/` that are open as modelled (each made into a proxy):
//! proxy triangles, seconds of the solid, of ACD with its defaults and of SSS with its defaults,
//! and the parts and leaves each gives.
//!
//! ```sh
//! cargo run --release --example proxy_resolution
//! ```

use std::time::Instant;
fn main() {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    for name in ["0ad_m_naked", "bcn_epileptic", "frankie", "wuson"] {
        let model = sssrig::Model::load(&root.join(format!("samples/{name}.glb"))).unwrap();
        for (res, simplify) in [
            (96usize, 0.0),
            (96, 0.25),
            (96, 0.5),
            (96, 1.0),
            (64, 0.0),
            (48, 0.0),
        ] {
            let mut so = sssrig::solid::SolidOptions::default();
            so.proxy.resolution = res;
            so.simplify = simplify;
            // The proxy whatever the mesh (0 A.D. and BCN, zipped, are closed and need none).
            so.max_exact_triangles = 0;
            let t = Instant::now();
            let s = sssrig::solid::solid(&model.mesh, &so).unwrap();
            let ts = t.elapsed().as_secs_f64();
            let mut d = s.decomposition(model.mesh.size()).unwrap();
            let t = Instant::now();
            sssrig::acd::acd(&mut d, &Default::default()).unwrap();
            let ta = t.elapsed().as_secs_f64();
            let t = Instant::now();
            let r = sssrig::sss::sss(
                s.decomposition(model.mesh.size()).unwrap(),
                &Default::default(),
            )
            .unwrap();
            let tsss = t.elapsed().as_secs_f64();
            println!("{name} res {res} simplify {simplify}: proxy tris {} solid {ts:.2}s acd {ta:.2}s leaves {} | sss {tsss:.2}s parts {} leaves {}", s.mesh.triangles().len(), d.leaves().len(), r.skeleton().parts.len(), r.skeleton().leaves());
        }
    }
}
