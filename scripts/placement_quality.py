#!/usr/bin/env python3
"""The corpus quality table over lattice placements.

A proxy (the closed stand-in sssrig makes for an open or messy mesh) is built on a voxel lattice
whose placement against the mesh is arbitrary; parts about a voxel thick or apart come out
differently for different placements, and so can the rig. This rigs every character of
../shared/corpus/unrigged/ with `--lattice-offset` at the default placement and at K - 1 others
(K = 48 unless told; the R3 low-discrepancy sequence, so they spread evenly over the voxel),
scores each with ../shared/tools/score.py, and prints per character the default run, the median,
the mean and the range, and the medians of those over the characters. (Sixteen placements were
too few: Frankie's errors fall in groups far apart, and its median over 16 was 0.118 where over
48 it is 0.089.)

    python3 scripts/placement_quality.py [--placements K] [--out DIR] [-- extra sssrig rig options]

Needs python3 with numpy and a clone of the project with ../shared beside it.
"""
import argparse
import os
import statistics
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
SHARED = os.path.join(ROOT, "..", "shared")
KEYS = ["joints_pred", "cd_j2j_unit", "skin_agreement", "deform_err_diag"]


def placements(k):
    """The default placement, then k - 1 points of the R3 low-discrepancy sequence (M. Roberts,
    2018: the fractional parts of 1/2 + n·(1/g, 1/g², 1/g³), g ≈ 1.2207440846 the positive root
    of x⁴ = x + 1)."""
    g = 1.2207440846057596
    alpha = [1 / g, 1 / g**2, 1 / g**3]
    out = [(0.0, 0.0, 0.0)]
    for n in range(1, k):
        out.append(tuple(round((0.5 + n * a) % 1.0, 4) for a in alpha))
    return out


def score(gt, pred):
    text = subprocess.run(
        [sys.executable, os.path.join(SHARED, "tools", "score.py"), gt, pred],
        check=True, capture_output=True, text=True).stdout
    values = dict(line.split()[:2] for line in text.splitlines() if len(line.split()) >= 2)
    return {k: float(values[k]) for k in KEYS}


def main():
    args_rig = []
    argv = sys.argv[1:]
    if "--" in argv:
        i = argv.index("--")
        argv, args_rig = argv[:i], argv[i + 1:]
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--placements", type=int, default=48)
    p.add_argument("--out", default=os.path.join(ROOT, "target", "placement"))
    a = p.parse_args(argv)
    subprocess.run(["cargo", "build", "--release", "--quiet", "--manifest-path",
                    os.path.join(ROOT, "Cargo.toml")], check=True)
    binary = os.path.join(ROOT, "target", "release", "sssrig")
    os.makedirs(a.out, exist_ok=True)
    rigged = os.path.join(SHARED, "corpus", "rigged")
    names = sorted(f[:-4] for f in os.listdir(rigged) if f.endswith(".glb"))
    offsets = placements(a.placements)
    rows = {}
    for name in names:
        rows[name] = []
        for k, o in enumerate(offsets):
            pred = os.path.join(a.out, f"{name}.{k}.glb")
            subprocess.run([binary, "-q", "rig", os.path.join(SHARED, "corpus", "unrigged", name + ".glb"),
                            "-o", pred, "--lattice-offset", ",".join(map(str, o))] + args_rig,
                           check=True)
            rows[name].append(score(os.path.join(rigged, name + ".glb"), pred))
        print(f"{name}: done", file=sys.stderr)
    print(f"{len(offsets)} placements: " + "; ".join(",".join(map(str, o)) for o in offsets))
    print()
    print("| character | joints: default, median (range) | CD-J2J % median | agreement median "
          "| deform: default | median | mean | best | worst |")
    print("|---|---|---|---|---|---|---|---|---|")
    med = {k: [] for k in ("deform0", "deform", "mean", "j2j", "agree")}
    for name in names:
        r = rows[name]
        col = {k: [x[k] for x in r] for k in KEYS}
        d = col["deform_err_diag"]
        j = col["joints_pred"]
        print(f"| {name} | {j[0]:.0f}, {statistics.median(j):.0f} ({min(j):.0f}–{max(j):.0f}) "
              f"| {100 * statistics.median(col['cd_j2j_unit']):.2f} "
              f"| {statistics.median(col['skin_agreement']):.3f} "
              f"| {d[0]:.4f} | {statistics.median(d):.4f} | {statistics.mean(d):.4f} "
              f"| {min(d):.4f} | {max(d):.4f} |")
        med["deform0"].append(d[0])
        med["deform"].append(statistics.median(d))
        med["mean"].append(statistics.mean(d))
        med["j2j"].append(statistics.median(col["cd_j2j_unit"]))
        med["agree"].append(statistics.median(col["skin_agreement"]))
    print(f"| **median** | | {100 * statistics.median(med['j2j']):.2f} | "
          f"{statistics.median(med['agree']):.3f} | {statistics.median(med['deform0']):.4f} | "
          f"{statistics.median(med['deform']):.4f} | {statistics.median(med['mean']):.4f} | | |")


if __name__ == "__main__":
    main()
