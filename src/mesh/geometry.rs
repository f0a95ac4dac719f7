//! Small geometric helpers shared by the stages: segment–triangle crossing, enclosed volume, the
//! outward planes of a convex polytope's facets.

use glam::DVec3;

/// Where segment p→q crosses triangle `t`, as the parameter along the segment (Möller–Trumbore).
pub fn segment_triangle(p: DVec3, q: DVec3, [a, b, c]: [DVec3; 3]) -> Option<f64> {
    let d = q - p;
    let (e1, e2) = (b - a, c - a);
    let h = d.cross(e2);
    let det = e1.dot(h);
    if det.abs() < 1e-300 {
        return None;
    }
    let f = 1.0 / det;
    let s = p - a;
    let u = f * s.dot(h);
    if !(0.0..=1.0).contains(&u) {
        return None;
    }
    let qv = s.cross(e1);
    let v = f * d.dot(qv);
    if v < 0.0 || u + v > 1.0 {
        return None;
    }
    let t = f * e2.dot(qv);
    (0.0..=1.0).contains(&t).then_some(t)
}

/// The first place segment p→q crosses the surface (`positions`, `triangles`), as the parameter
/// along the segment; `None` if it crosses none. O(triangles).
pub fn first_crossing(
    p: DVec3,
    q: DVec3,
    positions: &[DVec3],
    triangles: &[[u32; 3]],
) -> Option<f64> {
    let u = triangles
        .iter()
        .filter_map(|t| segment_triangle(p, q, t.map(|v| positions[v as usize])))
        .fold(f64::INFINITY, f64::min);
    u.is_finite().then_some(u)
}

/// The signed volume enclosed by `triangles` (divergence theorem: the sum of the signed volumes of
/// the tetrahedra joining each triangle to a reference point, here the first vertex, which keeps the
/// terms small). Positive when the triangles face outwards.
pub fn signed_volume(vertices: &[DVec3], triangles: &[[u32; 3]]) -> f64 {
    let Some(&r) = vertices.first() else {
        return 0.0;
    };
    triangles
        .iter()
        .map(|t| {
            let [a, b, c] = t.map(|v| vertices[v as usize] - r);
            a.dot(b.cross(c))
        })
        .sum::<f64>()
        / 6.0
}

/// The planes (unit normal, offset) of the facets of a convex polytope, each normal turned away
/// from the interior point `inside`. Slivers are left out: their normal is rounding noise, and such a
/// plane could cut the polytope in two.
pub fn outward_planes(
    vertices: &[DVec3],
    triangles: &[[u32; 3]],
    inside: DVec3,
) -> Vec<(DVec3, f64)> {
    triangles
        .iter()
        .filter_map(|t| {
            let [a, b, c] = t.map(|i| vertices[i as usize]);
            let n = (b - a).cross(c - a);
            let longest = (b - a)
                .length_squared()
                .max((c - b).length_squared())
                .max((a - c).length_squared());
            (n.length() > 1e-9 * longest).then(|| {
                let n = n.normalize();
                let n = if n.dot(a - inside) < 0.0 { -n } else { n };
                (n, n.dot(a))
            })
        })
        .collect()
}
