#!/usr/bin/env python3
"""Which artist joints cost the most in score.py's pose test.

    python3 scripts/deform_by_joint.py ARTIST.glb PREDICTED.glb [--top 8] [--poses 4]

score.py's deform error turns every artist joint at once. This turns one artist joint at a time
(the same seeded random rotations, the same map of predicted joints to artist joints, the same rule
that only the first predicted joint of each mapped chain turns) and prints, for the joints whose
turn alone moves the two skins apart the most, the mean vertex distance over the diagonal and the
predicted joints mapped to that joint. It uses score.py's own functions, from ../shared/tools.
"""
import argparse
import os
import sys

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "shared", "tools"))
import rigio  # noqa: E402
import score  # noqa: E402


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("artist")
    ap.add_argument("predicted")
    ap.add_argument("--top", type=int, default=8)
    ap.add_argument("--poses", type=int, default=4)
    a = ap.parse_args()
    g, p = rigio.load_rig(a.artist), rigio.load_rig(a.predicted)
    diag = float(np.linalg.norm(g.verts.max(0) - g.verts.min(0)))
    same = len(p.verts) == len(g.verts) and np.abs(p.verts - g.verts).max() <= 1e-4 * diag
    corr = np.arange(len(g.verts)) if same else score.nearest_index(g.verts, p.verts)
    gs = score.Skel(g, score.deforming_subset(g))
    ps = score.Skel(p, score.deforming_subset(p))
    m = score.map_pred_to_gt(ps, gs, diag)
    vg, vp, wg, wp = g.verts, p.verts[corr], gs.weights, ps.weights[corr]
    first = np.array([ps.parents[i] < 0 or m[ps.parents[i]] != m[i] for i in range(len(ps.pos))])
    cost = np.zeros(len(gs.pos))
    for k in range(a.poses):
        q = score.random_pose(len(gs.pos), k, 30.0)
        for j in range(len(gs.pos)):
            one = np.repeat(np.eye(3)[None], len(gs.pos), axis=0)
            one[j] = q[j]
            sg = score.fk(gs.pos, gs.parents, one)
            sp = score.fk(ps.pos, ps.parents, one[m], apply=first)
            moved = score.lbs(vg, wg, sg) - score.lbs(vp, wp, sp)
            cost[j] += np.linalg.norm(moved, axis=1).mean() / diag / a.poses
    print(f"{os.path.basename(a.predicted)}: sum over artist joints {cost.sum():.4f}")
    for j in np.argsort(-cost)[: a.top]:
        mapped = [ps.names[i] for i in range(len(ps.pos)) if m[i] == j]
        print(f"  {gs.names[j]:32s} {cost[j]:.4f}  mapped: {', '.join(mapped) or '-'}")


if __name__ == "__main__":
    main()
