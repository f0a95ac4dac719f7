#!/usr/bin/env python3
"""sssrig beside its peers, on the same meshes, in one run (issue 7, "peers side by side").

    python3 scripts/bench_peers.py [--repeat 3] [--meshes frankie,wuson,...] [--only acd,heat,cgal]
                                   [--out DIR] [--json FILE] [--no-build]

For every mesh, back to back (the machine's speed drifts, so only figures of one run are compared):

- sssrig: the wall time of the whole `sssrig rig` process, and its stage seconds from `--report`.
- acd:  `sssrig decompose` beside CoACD with its defaults, through scripts/bench_acd.py (which runs
        ../shared/peers/acd_peers.sh): decompose's whole process against CoACD's library call.
- heat: Blender's bone heat (../shared/peers/blender_autoweights.sh --merge) given the skeleton
        sssrig made: the joints of sssrig's rigged output (world bind positions and parents) become
        the wrapper's skeleton JSON. Its heat_seconds (the operator alone) is set against sssrig's
        `weights` stage. Where the corpus has the artist's rig, both rigs are scored with
        ../shared/tools/score.py (skin agreement, skin L1, deformation error), so the weights are
        compared on one skeleton.
- cgal: CGAL's mean curvature flow skeleton (../shared/peers/cgal_skel.sh), which needs a closed
        mesh: the input goes through make_watertight.sh first (the generated character is closed
        already and has its own .off). Its extraction seconds are set against sssrig's whole rig of
        the original mesh, and of the closed copy too (the mesh CGAL was given). With cgal, the
        three run in turn (rig, CGAL, rig of the closed copy, --repeat times, after one CGAL run
        not counted that checks the mesh), and those rig runs are sssrig's row.

Meshes: the five corpus characters (../shared/corpus/unrigged), samples/stick_figure.glb, and the
peers' capsule `character` (made by make_character.sh into DIR). Each peer script installs what it
needs the first time (apt, a venv and a g++ build under $PEERS_CACHE, default /var/tmp/peers-cache).
Without numpy in the Python that runs it, the script runs itself again under the peers' venv.
A time is the median over --repeat runs. Prints Markdown tables; writes every figure to JSON
(default DIR/bench_peers.json). Progress goes to stderr.
"""
import argparse, json, os, platform, re, statistics, subprocess, sys, time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
SHARED = os.path.join(ROOT, "..", "shared")
PEERS = os.path.join(SHARED, "peers")
TOOLS = os.path.join(SHARED, "tools")
CORPUS = os.path.join(SHARED, "corpus")
BINARY = os.path.join(ROOT, "target", "release", "sssrig")
PEERS_CACHE = os.environ.get("PEERS_CACHE", "/var/tmp/peers-cache")
MESHES = ["0ad_m_naked", "bcn_epileptic", "frankie", "webxr_hand_left", "wuson", "stick_figure",
          "character"]
PEER_TOOLS = ["acd", "heat", "cgal"]

sys.path.insert(0, os.path.join(ROOT, "scripts"))
import bench_acd  # noqa: E402  (its sssrig() and coacd() measure the decomposition row)


def log(msg):
    print(f"[bench_peers] {msg}", file=sys.stderr, flush=True)


def fields(line):
    """The key=value pairs of a peer's result line (values may be quoted)."""
    return {k: v.strip("'\"") for k, v in re.findall(r"(\w+)=('[^']*'|\"[^\"]*\"|\S+)", line)}


def result_line(stdout, prefix):
    lines = [l for l in stdout.splitlines() if l.startswith(prefix)]
    return fields(lines[-1]) if lines else None


def timed(cmd):
    start = time.perf_counter()
    p = subprocess.run(cmd, capture_output=True, text=True)
    return p, time.perf_counter() - start


def median(xs):
    xs = [x for x in xs if x is not None]
    return statistics.median(xs) if xs else None


def mesh_plan(names, out):
    """(name, input glb, artist rig or None, closed .off made by the mesh's maker or None)."""
    plan = []
    for n in names:
        if os.path.isfile(n):
            name = os.path.splitext(os.path.basename(n))[0]
            plan.append((name, n, None, None))
        elif n == "stick_figure":
            plan.append((n, os.path.join(ROOT, "samples", "stick_figure.glb"), None, None))
        elif n == "character":
            d = os.path.join(out, "character")
            if not os.path.isfile(os.path.join(d, "character.glb")):
                log("making the peers' capsule character")
                subprocess.run(["bash", os.path.join(PEERS, "make_character.sh"), d], check=True,
                               stdout=subprocess.DEVNULL)
            plan.append((n, os.path.join(d, "character.glb"), None, os.path.join(d, "character.off")))
        else:
            rigged = os.path.join(CORPUS, "rigged", n + ".glb")
            plan.append((n, os.path.join(CORPUS, "unrigged", n + ".glb"),
                         rigged if os.path.isfile(rigged) else None, None))
    return plan


def sssrig_rig(mesh, out_glb, repeat):
    """Median wall time of `sssrig rig`, the median of each stage of its report, and the rig's size."""
    return merged_rigs([rig_once(mesh, out_glb) for _ in range(repeat)])


def rig_once(mesh, out_glb):
    """One `sssrig rig` process: its wall time and its report."""
    report = out_glb[:-4] + "_report.json"
    p, wall = timed([BINARY, "-q", "rig", mesh, "-o", out_glb, "--report", report])
    if p.returncode != 0:
        raise RuntimeError(p.stderr.strip())
    return wall, json.load(open(report))


def merged_rigs(runs):
    walls, stages = [w for w, _ in runs], {}
    for _, r in runs:
        for stage, s in r["seconds"]:
            stages.setdefault(stage, []).append(s)
    r = runs[-1][1]
    return {"rig_s": median(walls), "rig_runs": walls,
            "stages_s": {k: median(v) for k, v in stages.items()},
            "joints": r["joints"], "components": r["components"], "solid": r["solid"]}


def triangles(mesh):
    p = subprocess.run([BINARY, "inspect", mesh, "--json"], check=True, capture_output=True, text=True)
    return json.loads(p.stdout)["triangles"]


def skeleton_json(rigged_glb, out_json):
    """Writes the joint tree of a rigged glb (world bind positions, parents first) in the format of
    blender_autoweights.sh; returns the number of joints."""
    sys.path.insert(0, TOOLS)
    import rigio  # numpy, as score.py needs it too
    r = rigio.load_rig(rigged_glb)
    heads = rigio.joint_positions(r)
    children = rigio.children_lists(list(r.parents))
    order = [j for j, p in enumerate(r.parents) if p < 0]
    for j in order:  # grows while it is walked: breadth first, so a parent precedes its children
        order.extend(children[j])
    index = {j: i for i, j in enumerate(order)}
    joints = [{"name": r.names[j], "parent": index[r.parents[j]] if r.parents[j] >= 0 else -1,
               "head": [float(c) for c in heads[j]]} for j in order]
    with open(out_json, "w") as f:
        json.dump({"joints": joints}, f, indent=1)
    return len(joints)


def bone_heat(mesh, skeleton, out_glb, repeat):
    """Blender's bone heat on `mesh` with `skeleton`: medians of heat_seconds, total_seconds and the
    process, the RIG line's counts. --merge welds glTF's seam copies (without it bone heat sees the
    mesh cut into islands at every UV seam)."""
    heat, total, walls, rig = [], [], [], None
    for _ in range(repeat):
        p, wall = timed(["bash", os.path.join(PEERS, "blender_autoweights.sh"), "--merge", "rig",
                         mesh, skeleton, out_glb])
        rig = result_line(p.stdout, "RIG ")
        if rig is None:
            raise RuntimeError(f"exit {p.returncode}: {p.stderr.strip()[-300:]}")
        heat.append(float(rig["heat_seconds"]))
        total.append(float(rig["total_seconds"]))
        walls.append(wall)
    return {"heat_s": median(heat), "heat_runs": heat, "total_s": median(total),
            "process_s": median(walls), "bones": int(rig["bones"]),
            "vertices": int(rig["mesh_vertices"]), "unweighted": int(rig["unweighted_vertices"]),
            "max_influences": int(rig["max_influences"]),
            "out": out_glb if rig.get("out") not in (None, "none") else None}


SCORE_KEYS = ["skin_agreement", "skin_l1", "skin_precision", "skin_recall", "deform_err_diag",
              "pred_unweighted_verts"]


def score(gt, pred):
    p = subprocess.run([sys.executable, os.path.join(TOOLS, "score.py"), gt, pred, "--json"],
                       capture_output=True, text=True)
    if p.returncode != 0:
        return {"error": p.stderr.strip()[-300:]}
    s = json.loads(p.stdout.splitlines()[-1])
    return {k: s.get(k) for k in SCORE_KEYS}


WELDED_OFF = """
import sys, trimesh
m = trimesh.load(sys.argv[1], force="mesh", process=False)
m.merge_vertices(merge_tex=True, merge_norm=True)
if not m.is_watertight:
    sys.exit(3)
m.export(sys.argv[2])
"""


def closed_inputs(mesh, closed_off, work):
    """The closed meshes CGAL may be given, best first, as (how, .off, .glb of it or None when it is
    the input mesh itself): the maker's .off; the input welded, if that is closed; the input remeshed
    by make_watertight.sh."""
    if closed_off:
        yield "maker's .off", closed_off, None
        return
    name = os.path.splitext(os.path.basename(mesh))[0]
    python = os.path.join(PEERS_CACHE, "venv", "bin", "python")  # the peers' venv, with trimesh
    off = os.path.join(work, name + "_welded.off")
    if os.path.isfile(python) and subprocess.run([python, "-c", WELDED_OFF, mesh, off],
                                                 capture_output=True).returncode == 0:
        yield "input, welded", off, None
    off, glb = os.path.join(work, name + "_closed.off"), os.path.join(work, name + "_closed.glb")
    p = subprocess.run(["bash", os.path.join(PEERS, "make_watertight.sh"), mesh, off],
                       capture_output=True, text=True)
    if p.returncode != 0:
        raise RuntimeError(f"make_watertight: {p.stderr.strip()[-300:]}")
    subprocess.run([python, os.path.join(PEERS, "to_glb.py"), off, glb], check=True,
                   capture_output=True)
    yield "make_watertight.sh", off, glb


def cgal_once(closed_off, out_txt):
    """One run of CGAL's skeleton: its result line and the process's wall time."""
    p, wall = timed(["bash", os.path.join(PEERS, "cgal_skel.sh"), closed_off, out_txt])
    r = result_line(p.stdout, "CGAL_SKEL ")
    if r is None or "error" in r:
        raise RuntimeError((r or {}).get("error") or p.stderr.strip()[-300:])
    return r, wall


def merged_cgal(runs):
    r = runs[-1][0]
    return {"seconds": median([float(x["seconds"]) for x, _ in runs]),
            "runs": [float(x["seconds"]) for x, _ in runs],
            "load_s": median([float(x["load_seconds"]) for x, _ in runs]),
            "process_s": median([w for _, w in runs]), "triangles": int(r["triangles"]),
            "skeleton_vertices": int(r["skeleton_vertices"]),
            "branch_points": int(r["branch_points"]), "end_points": int(r["end_points"])}


def paired(mesh, rigged, closed_off, closed_glb, closed_rigged, out_txt, repeat):
    """sssrig's rig of the mesh, CGAL on its closed copy and sssrig's rig of that copy (when it is
    another mesh), each run once in turn, `repeat` times: a drift of the machine's speed then
    touches both sides of a ratio alike."""
    rigs, cgals, closed = [], [], []
    for _ in range(repeat):
        rigs.append(rig_once(mesh, rigged))
        cgals.append(cgal_once(closed_off, out_txt))
        if closed_glb:
            closed.append(rig_once(closed_glb, closed_rigged))
    return merged_rigs(rigs), merged_cgal(cgals), merged_rigs(closed) if closed else None


def attempt(row, key, fn, *args):
    try:
        row[key] = fn(*args)
    except Exception as e:  # a peer failing on one mesh is a result, not the end of the run
        row[key] = {"error": str(e)}
        log(f"{row['mesh']}: {key} failed: {e}")


def bench_mesh(name, mesh, gt, closed_off, tools, repeat, out):
    work = os.path.join(out, name)
    os.makedirs(work, exist_ok=True)
    row = {"mesh": name, "input": mesh, "triangles": triangles(mesh)}
    rigged = os.path.join(work, name + "_sssrig.glb")
    if "cgal" in tools:
        log(f"{name}: sssrig rig in turn with CGAL on a closed mesh")
        row["cgal"] = {"error": "no closed mesh"}
        try:
            for how, off, glb in closed_inputs(mesh, closed_off, work):
                try:
                    # One run to see that CGAL takes this mesh (not counted).
                    cgal_once(off, os.path.join(work, name + "_cgal.txt"))
                except RuntimeError as e:
                    row["cgal"] = {"error": str(e), "input": how}
                    log(f"{name}: cgal on {how} failed: {e}")
                    continue
                row["sssrig"], row["cgal"], closed = paired(
                    mesh, rigged, off, glb, os.path.join(work, name + "_closed_sssrig.glb"),
                    os.path.join(work, name + "_cgal.txt"), repeat)
                row["cgal"]["input"] = how
                if closed:
                    row["sssrig_closed"] = closed
                break
        except Exception as e:
            row["cgal"] = {"error": str(e)}
            log(f"{name}: cgal failed: {e}")
    if "sssrig" not in row:
        log(f"{name}: sssrig rig")
        row["sssrig"] = sssrig_rig(mesh, rigged, repeat)
    if "acd" in tools:
        log(f"{name}: sssrig decompose, CoACD")
        s, leaves = bench_acd.sssrig(mesh, repeat, os.path.join(work, name + "_parts.json"))
        row["decompose"] = {"seconds": s, "parts": leaves}
        attempt(row, "coacd", lambda: dict(zip(["seconds", "parts", "triangles"],
                                               bench_acd.coacd(mesh, repeat))))
    if "heat" in tools:
        log(f"{name}: bone heat on sssrig's skeleton")
        skel = os.path.join(work, name + "_sssrig_skeleton.json")
        skeleton_json(rigged, skel)
        attempt(row, "heat", bone_heat, mesh, skel, os.path.join(work, name + "_heat.glb"), repeat)
        if gt:
            row["score_sssrig"] = score(gt, rigged)
            if row["heat"].get("out"):
                row["score_heat"] = score(gt, row["heat"]["out"])
    return row


def ratio(a, b):
    return a / b if a is not None and b else None


def ratios(row):
    """peer seconds / sssrig seconds (> 1: sssrig is faster)."""
    g = lambda k, f: row.get(k, {}).get(f)
    closed = row.get("sssrig_closed", row["sssrig"])["rig_s"]
    return {"coacd_vs_decompose": ratio(g("coacd", "seconds"), g("decompose", "seconds")),
            "heat_vs_weights": ratio(g("heat", "heat_s"), row["sssrig"]["stages_s"].get("weights")),
            "cgal_vs_rig": ratio(g("cgal", "seconds"), row["sssrig"]["rig_s"]),
            "cgal_vs_rig_closed": ratio(g("cgal", "seconds"), closed) if "cgal" in row else None}


def fmt(x, digits=2):
    if x is None:
        return "–"
    return f"{x:.{digits}f}" if isinstance(x, float) else str(x)


def secs(row, key, field):
    """A time of the row, to 3 significant digits; "fails" where that peer failed."""
    part = row.get(key)
    if part is None:
        return "–"
    if "error" in part:
        return "fails"
    return f"{part[field]:.3g}"


def speed_table(rows):
    out = ["| mesh | triangles | sssrig rig s | decompose s | CoACD s | CoACD ÷ decompose "
           "| weights s | bone heat s | heat ÷ weights | CGAL s | CGAL's mesh (triangles) "
           "| CGAL ÷ rig | sssrig rig of CGAL's mesh s | CGAL ÷ that |",
           "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---|---:|---:|---:|"]
    for r in rows:
        q, c = r["ratios"], r.get("cgal", {})
        cmesh = f"{c['input']} ({c['triangles']})" if "triangles" in c else c.get("input", "–")
        same = r.get("sssrig_closed", r["sssrig"] if "seconds" in c else None)
        out.append(f"| {r['mesh']} | {r['triangles']} | {secs(r, 'sssrig', 'rig_s')} "
                   f"| {secs(r, 'decompose', 'seconds')} | {secs(r, 'coacd', 'seconds')} "
                   f"| {fmt(q['coacd_vs_decompose'], 1)} "
                   f"| {secs(r['sssrig'], 'stages_s', 'weights')} | {secs(r, 'heat', 'heat_s')} "
                   f"| {fmt(q['heat_vs_weights'], 1)} | {secs(r, 'cgal', 'seconds')} | {cmesh} "
                   f"| {fmt(q['cgal_vs_rig'])} | {secs({'x': same}, 'x', 'rig_s') if same else '–'} "
                   f"| {fmt(q['cgal_vs_rig_closed'])} |")
    return "\n".join(out)


def quality_table(rows):
    out = ["| mesh | joints | bone heat: vertices, unweighted | skin agreement sssrig / heat "
           "| skin L1 sssrig / heat | skin precision sssrig / heat | skin recall sssrig / heat "
           "| deform_err_diag sssrig / heat |",
           "|---|---:|---:|---:|---:|---:|---:|---:|"]
    for r in rows:
        h = r.get("heat")
        if h is None:
            continue
        a, b = r.get("score_sssrig", {}), r.get("score_heat", {})
        pair = lambda k: f"{fmt(a.get(k), 3)} / {fmt(b.get(k), 3)}" if a else "no artist rig"
        hv = f"{h['vertices']}, {h['unweighted']}" if "vertices" in h else "fails"
        out.append(f"| {r['mesh']} | {r['sssrig']['joints']} | {hv} | {pair('skin_agreement')} "
                   f"| {pair('skin_l1')} | {pair('skin_precision')} | {pair('skin_recall')} "
                   f"| {pair('deform_err_diag')} |")
    return "\n".join(out)


def aims(rows):
    def aim(key, bound, text):
        xs = [r["ratios"][key] for r in rows if r["ratios"][key] is not None]
        if not xs:
            return None
        met = sum(x >= bound for x in xs)
        return {"aim": text, "bound": bound, "met": met, "of": len(xs), "median": statistics.median(xs),
                "min": min(xs), "max": max(xs)}
    found = [aim("coacd_vs_decompose", 50, "decomposition at least 50× faster than CoACD"),
             aim("heat_vs_weights", 1, "weights faster than bone heat"),
             aim("cgal_vs_rig", 1, "whole rig faster than CGAL's skeleton alone"),
             aim("cgal_vs_rig_closed", 1,
                 "whole rig of the mesh CGAL was given faster than CGAL's skeleton")]
    return [a for a in found if a]


def with_numpy():
    """Runs this script again under the peers' venv (made, with numpy, if need be) when this
    Python has no numpy: the scorer and the skeleton export (../shared/tools) need it, and the
    script is to install what it needs itself on a fresh machine."""
    try:
        import numpy  # noqa: F401
        return
    except ImportError:
        pass
    python = os.path.join(PEERS_CACHE, "venv", "bin", "python")
    log(f"no numpy in {sys.executable}: running under {python}")
    subprocess.run(["bash", "-c", f'. "{PEERS}/_common.sh" && ensure_venv numpy=numpy'], check=True)
    os.execv(python, [python, os.path.abspath(__file__), *sys.argv[1:]])


def main():
    with_numpy()
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--meshes", default=",".join(MESHES),
                    help="comma-separated: corpus names, stick_figure, character, or .glb paths")
    ap.add_argument("--only", default=",".join(PEER_TOOLS), help="peers to run: acd,heat,cgal")
    ap.add_argument("--out", default=os.path.join(os.environ.get("TMPDIR", "/tmp"), "sssrig-peers"))
    ap.add_argument("--json", help="default OUT/bench_peers.json")
    ap.add_argument("--no-build", action="store_true")
    a = ap.parse_args()
    tools = [t for t in a.only.split(",") if t]
    unknown = set(tools) - set(PEER_TOOLS)
    if unknown:
        ap.error(f"unknown peers {sorted(unknown)}; choose from {PEER_TOOLS}")
    os.makedirs(a.out, exist_ok=True)
    if not a.no_build:
        subprocess.run(["cargo", "build", "--release", "--quiet", "--manifest-path",
                        os.path.join(ROOT, "Cargo.toml")], check=True)
    rows = []
    for name, mesh, gt, closed_off in mesh_plan([m for m in a.meshes.split(",") if m], a.out):
        row = bench_mesh(name, mesh, gt, closed_off, tools, a.repeat, a.out)
        row["ratios"] = ratios(row)
        rows.append(row)
        print(json.dumps(row), file=sys.stderr, flush=True)
    found = aims(rows)
    doc = {"machine": {"cpus": os.cpu_count(), "platform": platform.platform()},
           "date": time.strftime("%Y-%m-%d %H:%M:%S"), "repeat": a.repeat, "tools": tools,
           "rows": rows, "aims": found}
    path = a.json or os.path.join(a.out, "bench_peers.json")
    with open(path, "w") as f:
        json.dump(doc, f, indent=1)
    print(f"Peers beside sssrig, median of {a.repeat} run(s), seconds; a ratio is the peer's time over "
          f"sssrig's (above 1: sssrig is faster).\n")
    print(speed_table(rows))
    if "heat" in tools:
        print("\nThe same skeleton (sssrig's) weighted by sssrig and by bone heat, scored against the "
              "artist's rig:\n")
        print(quality_table(rows))
    print("\n| aim | met on | median ratio | range |\n|---|---:|---:|---:|")
    for x in found:
        print(f"| {x['aim']} | {x['met']} of {x['of']} | {x['median']:.2f} | "
              f"{x['min']:.2f}–{x['max']:.2f} |")
    print(f"\nJSON: {path}")


if __name__ == "__main__":
    sys.exit(main())
