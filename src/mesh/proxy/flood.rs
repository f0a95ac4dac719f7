//! Flood fill of the lattice from its border, along the six axis edges.

use super::lattice::Lattice;
use rayon::prelude::*;

/// The nodes reachable from the border through nodes where `open` holds, stepping along axis edges
/// not marked in `blocked` (bit `a` of a node: its edge to the +`a` neighbour; `None` blocks
/// nothing). A scan-line fill: each seed grows to a whole run along x, whose neighbouring rows
/// give the next seeds. Linear in the number of nodes.
pub(super) fn from_border(
    lattice: &Lattice,
    open: impl Fn(usize) -> bool + Sync,
    blocked: Option<&[u8]>,
) -> Vec<bool> {
    let mut state: Vec<u8> = (0..lattice.len())
        .into_par_iter()
        .map(|i| if open(i) { OPEN } else { CLOSED })
        .collect();
    match blocked {
        Some(b) => fill(lattice, &mut state, |i, axis| b[i] & (1 << axis) == 0),
        None => fill(lattice, &mut state, |_, _| true),
    }
    state.into_par_iter().map(|s| s == REACHED).collect()
}

/// The states of a node during a fill.
const CLOSED: u8 = 0;
const OPEN: u8 = 1;
const REACHED: u8 = 2;

/// Marks `REACHED` the `OPEN` nodes of `state` that the border reaches along the edges where
/// `free(node, axis)` holds (the edge from the node to its +`axis` neighbour).
fn fill(lattice: &Lattice, state: &mut [u8], free: impl Fn(usize, usize) -> bool) {
    let [nx, ny, nz] = lattice.dims;
    let mut seeds: Vec<(usize, usize, usize)> = Vec::new();
    for k in 0..nz {
        for j in 0..ny {
            let face = k == 0 || k + 1 == nz || j == 0 || j + 1 == ny;
            let step = if face { 1 } else { (nx - 1).max(1) };
            seeds.extend((0..nx).step_by(step).map(|i| (i, j, k)));
        }
    }
    while let Some((i, j, k)) = seeds.pop() {
        let row = nx * (j + ny * k);
        if state[row + i] != OPEN {
            continue;
        }
        let (mut lo, mut hi) = (i, i);
        while lo > 0 && free(row + lo - 1, 0) && state[row + lo - 1] == OPEN {
            lo -= 1;
        }
        while hi + 1 < nx && free(row + hi, 0) && state[row + hi + 1] == OPEN {
            hi += 1;
        }
        state[row + lo..=row + hi].fill(REACHED);
        for (axis, dj, dk, up) in [
            (1, 1, 0, true),
            (1, 1, 0, false),
            (2, 0, 1, true),
            (2, 0, 1, false),
        ] {
            let (jj, kk) = if up {
                (j + dj, k + dk)
            } else {
                match (j.checked_sub(dj), k.checked_sub(dk)) {
                    (Some(jj), Some(kk)) => (jj, kk),
                    _ => continue,
                }
            };
            if jj >= ny || kk >= nz {
                continue;
            }
            let next = nx * (jj + ny * kk);
            let mut fresh = true;
            for x in lo..=hi {
                let edge = if up { row + x } else { next + x };
                let n = next + x;
                let ok = state[n] == OPEN && free(edge, axis);
                if ok && fresh {
                    seeds.push((x, jj, kk));
                }
                // The seed's run covers the next node only through a free x edge.
                fresh = !ok || !free(n, 0);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::DVec3;
    use proptest::prelude::*;

    /// A plain breadth-first fill, node by node.
    fn simple(l: &Lattice, open: &[bool], blocked: &[u8]) -> Vec<bool> {
        let mut reached = vec![false; l.len()];
        let mut queue: Vec<usize> = (0..l.len())
            .filter(|&i| {
                open[i] && (0..3).any(|a| l.coords(i)[a] == 0 || l.coords(i)[a] + 1 == l.dims[a])
            })
            .collect();
        queue.iter().for_each(|&i| reached[i] = true);
        while let Some(i) = queue.pop() {
            for n in l.edge_neighbours(i, blocked) {
                if open[n] && !reached[n] {
                    reached[n] = true;
                    queue.push(n);
                }
            }
        }
        reached
    }

    proptest! {
        #[test]
        fn scan_lines_reach_what_a_plain_fill_reaches(
            open in proptest::collection::vec(proptest::bool::weighted(0.7), 7 * 6 * 5),
            blocked in proptest::collection::vec(0u8..8, 7 * 6 * 5),
        ) {
            let l = Lattice { origin: DVec3::ZERO, h: 1.0, dims: [7, 6, 5] };
            let fast = from_border(&l, |i| open[i], Some(&blocked));
            prop_assert_eq!(fast, simple(&l, &open, &blocked));
        }
    }

    #[test]
    fn walls_and_blocked_edges_stop_the_fill() {
        let l = Lattice {
            origin: DVec3::ZERO,
            h: 1.0,
            dims: [5, 5, 5],
        };
        // A closed shell of closed nodes around the centre node.
        let centre = l.index([2, 2, 2]);
        let shell = |i: usize| {
            let c = l.coords(i);
            (0..3).all(|a| (1..=3).contains(&c[a])) && i != centre
        };
        let r = from_border(&l, |i| !shell(i), None);
        assert!(!r[centre] && r[0]);
        // Open nodes everywhere, but the centre's six edges blocked.
        let mut b = vec![0u8; l.len()];
        b[centre] = 0b111;
        for a in 0..3 {
            b[centre - l.stride(a)] |= 1 << a;
        }
        let r = from_border(&l, |_| true, Some(&b));
        assert!(!r[centre]);
        assert_eq!(r.iter().filter(|&&x| x).count(), l.len() - 1);
    }
}
