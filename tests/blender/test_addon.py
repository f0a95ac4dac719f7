"""The add-on's tests, in real Blender, headless. Run by tests/blender/run.sh, or directly:

  blender -b --factory-startup --python tests/blender/test_addon.py -- ARGS      (Blender 3.4+)
  python tests/blender/test_addon.py ARGS                                       (PyPI bpy 4.2+)

ARGS: --zip ADDON.zip --install legacy|extension --fake tests/blender/fake_sssrig.py
      [--binary target/release/sssrig] [--samples samples] [--only NAME,...]

It installs the zip the way a user would (Preferences > Add-ons > Install, or as an extension), then
runs each test on a fresh scene. Tests that need the real binary are skipped without --binary. The
last line is `blender-addon (VERSION, INSTALL): N passed, N failed`; the exit status is 1 if any failed.
"""
import argparse
import json
import math
import os
import subprocess
import sys
import tempfile
import time
import traceback

import bpy
from mathutils import Matrix, Vector

# Debian's Blender 3.4 glTF importer uses np.bool, which Debian 12's NumPy 1.24 removed.
import numpy

if "bool" not in numpy.__dict__:
    numpy.bool = bool

OP = "sssrig_auto_rig"
TESTS = []


def test(fn):
    TESTS.append(fn)
    return fn


class Skip(Exception):
    pass


def args():
    argv = sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else sys.argv[1:]
    p = argparse.ArgumentParser()
    p.add_argument("--zip", required=True)
    p.add_argument("--install", choices=["legacy", "extension"], required=True)
    p.add_argument("--fake", required=True)
    p.add_argument("--binary", default="")
    p.add_argument("--samples", default="samples")
    p.add_argument("--only", default="")
    return p.parse_args(argv)


ARGS = None
MODULE = None  # the add-on's module name once installed


# -- installing --------------------------------------------------------------------------------

def install():
    """Installs and enables the zip; returns the add-on's module name."""
    if ARGS.install == "extension":
        res = bpy.ops.extensions.package_install_files(filepath=ARGS.zip, repo="user_default",
                                                       enable_on_install=True)
        module = "bl_ext.user_default.sssrig"
    else:
        res = bpy.ops.preferences.addon_install(filepath=ARGS.zip, overwrite=True)
        module = "sssrig"
        bpy.ops.preferences.addon_enable(module=module)
    assert "FINISHED" in res, res
    assert module in bpy.context.preferences.addons, [a.module for a in bpy.context.preferences.addons]
    return module


def addon():
    return sys.modules[MODULE]


def addon_folder():
    return os.path.dirname(addon().__file__)


def set_binary(path):
    bpy.context.preferences.addons[MODULE].preferences.binary = path


def use_fake(mode="chain", record=None):
    set_binary(ARGS.fake)
    os.environ["SSSRIG_FAKE_MODE"] = mode
    if record:
        os.environ["SSSRIG_FAKE_ARGS"] = record
    else:
        os.environ.pop("SSSRIG_FAKE_ARGS", None)


def need_binary():
    if not ARGS.binary:
        raise Skip("no --binary")
    set_binary(ARGS.binary)


# -- scenes ------------------------------------------------------------------------------------

def clean_scene():
    for o in list(bpy.data.objects):
        bpy.data.objects.remove(o)
    for coll in (bpy.data.meshes, bpy.data.armatures, bpy.data.materials, bpy.data.images,
                 bpy.data.textures, bpy.data.actions):
        for block in list(coll):
            coll.remove(block)
    for c in list(bpy.context.scene.collection.children):
        bpy.data.collections.remove(c)
    bpy.context.view_layer.update()


def select_only(objs):
    for o in bpy.context.scene.objects:
        o.select_set(False)
    for o in objs:
        o.select_set(True)
    bpy.context.view_layer.objects.active = objs[0] if objs else None


def import_sample(name):
    """Imports samples/NAME and returns its largest mesh object, selected and active."""
    path = os.path.join(ARGS.samples, name)
    if not os.path.isfile(path):
        raise Skip(f"{path} is not there")
    res = bpy.ops.import_scene.gltf(filepath=os.path.abspath(path))
    assert "FINISHED" in res, res
    meshes = [o for o in bpy.context.scene.objects if o.type == "MESH"]
    shapes = {pb.custom_shape for o in bpy.context.scene.objects if o.type == "ARMATURE"
              for pb in o.pose.bones if pb.custom_shape}
    meshes = [o for o in meshes if o not in shapes]
    assert meshes, f"no mesh in {name}"
    obj = max(meshes, key=lambda o: len(o.data.vertices))
    select_only([obj])
    return obj


def capsule(name="Capsule", length=2.0, radius=0.25):
    """A closed, watertight limb-like mesh along Z (a cylinder with many rings), with a UV map and a
    material, made with bmesh so the test does not depend on the sample files."""
    import bmesh
    bm = bmesh.new()
    bmesh.ops.create_cone(bm, cap_ends=True, segments=16, radius1=radius, radius2=radius, depth=length)
    bmesh.ops.subdivide_edges(bm, edges=[e for e in bm.edges if abs(e.verts[0].co.z - e.verts[1].co.z) > 1e-6],
                              cuts=11, use_grid_fill=True)
    bmesh.ops.triangulate(bm, faces=bm.faces)
    me = bpy.data.meshes.new(name)
    bm.to_mesh(me)
    bm.free()
    me.uv_layers.new(name="UVMap")
    me.materials.append(bpy.data.materials.new(name + "Material"))
    obj = bpy.data.objects.new(name, me)
    bpy.context.scene.collection.objects.link(obj)
    select_only([obj])
    return obj


def scene_state():
    """Everything the operator may change, to compare before and after a run that must change nothing."""
    out = {"objects": sorted(o.name for o in bpy.data.objects),
           "armatures": sorted(a.name for a in bpy.data.armatures),
           "selected": sorted(o.name for o in bpy.context.selected_objects),
           "active": getattr(bpy.context.view_layer.objects.active, "name", None)}
    for o in bpy.data.objects:
        out[o.name] = {
            "parent": getattr(o.parent, "name", None),
            "world": [round(v, 6) for row in o.matrix_world for v in row],
            "modifiers": [(m.name, m.type) for m in o.modifiers],
            "groups": [g.name for g in o.vertex_groups],
            "vertices": len(o.data.vertices) if o.type == "MESH" else None,
        }
    return out


def run_op(**params):
    """Runs the operator as a script does; returns (result, error message or None)."""
    try:
        return getattr(bpy.ops.object, OP)(**params), None
    except RuntimeError as e:
        return {"CANCELLED"}, str(e)


def assert_failed_cleanly(before, expected):
    res, err = run_op()
    assert err is not None, f"no error report (returned {res})"
    assert expected in err, f"report {err!r} does not contain {expected!r}"
    assert "Traceback" not in err, err
    after = scene_state()
    assert after == before, f"scene changed:\n{before}\n{after}"
    return err


# -- checks on a rigged object ------------------------------------------------------------------

def the_armature(obj):
    arms = [o for o in bpy.data.objects if o.type == "ARMATURE"]
    assert len(arms) == 1, [a.name for a in arms]
    arm = arms[0]
    assert obj.parent == arm, obj.parent
    mods = [m for m in obj.modifiers if m.type == "ARMATURE"]
    assert len(mods) == 1 and mods[0].object == arm, mods
    assert obj.modifiers[0] == mods[0], "the Armature modifier is not first"
    return arm


def assert_all_weighted(obj, max_influences=4):
    unweighted = [v.index for v in obj.data.vertices if not any(g.weight > 0 for g in v.groups)]
    assert not unweighted, f"{len(unweighted)} of {len(obj.data.vertices)} vertices in no group"
    for v in obj.data.vertices:
        weights = [g.weight for g in v.groups if g.weight > 0]
        assert abs(sum(weights) - 1) < 1e-3, f"vertex {v.index}: weights {weights} do not sum to 1"
        assert len(weights) <= max_influences, f"vertex {v.index}: {len(weights)} influences"
    bones = {b.name for b in the_armature(obj).data.bones}
    assert {g.name for g in obj.vertex_groups} <= bones


def evaluated_positions(obj):
    dg = bpy.context.evaluated_depsgraph_get()
    ev = obj.evaluated_get(dg)
    me = ev.to_mesh()
    co = [ev.matrix_world @ v.co for v in me.vertices]
    ev.to_mesh_clear()
    return co


def subtree(bone):
    return [bone] + list(bone.children_recursive)


def limb_weights(obj, bones):
    """Per vertex, its total weight on the groups of `bones`."""
    idx = {obj.vertex_groups[b.name].index for b in bones if b.name in obj.vertex_groups}
    return [sum(g.weight for g in v.groups if g.group in idx) for v in obj.data.vertices]


def limbs(obj, arm):
    """The bones whose subtree holds between 3% and 60% of the weight (limbs, not the body): the
    smallest and the largest such limb."""
    n = len(obj.data.vertices)
    shares = []
    for b in arm.data.bones:
        if b.parent is not None:
            share = sum(limb_weights(obj, subtree(b))) / n
            if 0.03 <= share <= 0.6:
                shares.append((share, b.name))
    assert shares, "no bone carries a limb (3%..60% of the weight)"
    return [arm.data.bones[min(shares)[1]], arm.data.bones[max(shares)[1]]]


def assert_pose_moves_limb(obj, arm):
    """Turning one limb's bone moves the vertices weighted to that limb and leaves the others; for
    the smallest and the largest limb."""
    return [assert_pose_moves(obj, arm, bone) for bone in limbs(obj, arm)]


def assert_pose_moves(obj, arm, bone):
    weights = limb_weights(obj, subtree(bone))
    rest = evaluated_positions(obj)
    pb = arm.pose.bones[bone.name]
    pb.rotation_mode = "XYZ"
    pb.rotation_euler = (math.radians(60), 0.0, math.radians(30))
    bpy.context.view_layer.update()
    posed = evaluated_positions(obj)
    pb.rotation_euler = (0.0, 0.0, 0.0)
    bpy.context.view_layer.update()
    size = max((max(c[k] for c in rest) - min(c[k] for c in rest)) for k in range(3))
    eps = 1e-6 * size
    moved = [(p - r).length > eps for p, r in zip(posed, rest)]
    # The limb's vertices near the joint itself barely move, so count the weighted ones that moved.
    on_limb = [i for i, w in enumerate(weights) if w > 0.5]
    off_limb = [i for i, w in enumerate(weights) if w == 0.0]
    moved_on = sum(moved[i] for i in on_limb)
    moved_off = [i for i in off_limb if moved[i]]
    assert moved_on >= 0.9 * len(on_limb), f"{bone.name}: {moved_on} of {len(on_limb)} limb vertices moved"
    assert not moved_off, f"{bone.name}: {len(moved_off)} of {len(off_limb)} other vertices moved"
    return f"posing {bone.name} moved {moved_on} of its {len(on_limb)} vertices, none of the other {len(off_limb)}"


def uv_signature(obj):
    out = []
    for layer in obj.data.uv_layers:
        flat = [0.0] * (2 * len(layer.data))
        layer.data.foreach_get("uv", flat)
        out.append((layer.name, round(sum(flat), 4), len(flat)))
    return out


def expected_joints(obj, params):
    """Runs the binary directly on the object's mesh (as the add-on writes it): its joints."""
    with tempfile.TemporaryDirectory() as d:
        glb_path = os.path.join(d, "in.glb")
        addon().glb.write_evaluated(obj, bpy.context.evaluated_depsgraph_get(), glb_path)
        w = os.path.join(d, "w.json")
        cmd = addon().cli.rig_command(ARGS.binary, glb_path, os.path.join(d, "out.glb"), w, params)
        subprocess.run([a for a in cmd if a != "-v"] + ["-q"], check=True, capture_output=True)
        with open(w) as f:
            return json.load(f)["joints"]


def assert_bones_match(arm, joints):
    """Each bone has its joint's name and head, and where its tail lies along the joint's rest +Y,
    its roll puts the bone's Z axis on the joint's +Z (glTF (x, y, z) is Blender (x, -z, y))."""
    rotate = addon().rigdata.quat_rotate
    to_blender = addon().rigdata.gltf_to_blender
    assert sorted(b.name for b in arm.data.bones) == sorted(j["name"] for j in joints)
    rolled = 0
    for j in joints:
        bone = arm.data.bones[j["name"]]
        assert (bone.head_local - Vector(to_blender(j["head"]))).length < 1e-5, bone.name
        parent = bone.parent.name if bone.parent else None
        assert parent == (joints[j["parent"]]["name"] if j["parent"] is not None else None), bone.name
        axes = bone.matrix_local.to_3x3()
        y = Vector(to_blender(rotate(j["rotation"], (0, 1, 0))))
        if axes.col[1].dot(y) > 0.9999:
            z = Vector(to_blender(rotate(j["rotation"], (0, 0, 1))))
            assert axes.col[2].dot(z) > 0.9999, f"{bone.name}: Z axis {axes.col[2]}, joint's {z}"
            rolled += 1
    assert rolled >= len(joints) // 2, f"only {rolled} of {len(joints)} bones run along their joint's +Y"
    return rolled


def rig_and_check(obj, **params):
    """Runs the operator on `obj` and checks the rig; returns a summary."""
    materials = [m.name if m else None for m in obj.data.materials]
    uvs = uv_signature(obj)
    keys = [k.name for k in obj.data.shape_keys.key_blocks] if obj.data.shape_keys else []
    others = [(m.name, m.type) for m in obj.modifiers]
    world = obj.matrix_world.copy()
    nverts = len(obj.data.vertices)
    t = time.perf_counter()
    res, err = run_op(**params)
    seconds = time.perf_counter() - t
    assert err is None and "FINISHED" in res, (res, err)
    arm = the_armature(obj)
    assert_all_weighted(obj, params.get("max_influences", 4))
    assert [m.name if m else None for m in obj.data.materials] == materials
    assert uv_signature(obj) == uvs, "UVs changed"
    assert ([k.name for k in obj.data.shape_keys.key_blocks] if obj.data.shape_keys else []) == keys
    assert [(m.name, m.type) for m in obj.modifiers][1:] == others, "other modifiers changed"
    assert len(obj.data.vertices) == nverts
    assert all(abs(a - b) < 1e-5 for ra, rb in zip(world, obj.matrix_world) for a, b in zip(ra, rb)), \
        "the object moved"
    return arm, seconds


# -- tests with the real binary -----------------------------------------------------------------

def check_sample(name):
    need_binary()
    obj = import_sample(name)
    obj.shape_key_add(name="Basis")
    obj.shape_key_add(name="Key")
    obj.modifiers.new(name="Triangulate", type="TRIANGULATE")
    cli = addon().cli
    joints = expected_joints(obj, cli.Params())
    arm, seconds = rig_and_check(obj)
    assert len(arm.data.bones) == len(joints), f"{len(arm.data.bones)} bones for {len(joints)} joints"
    rolled = assert_bones_match(arm, joints)
    poses = assert_pose_moves_limb(obj, arm)
    return (f"{name}: {len(obj.data.vertices)} vertices, {len(joints)} bones ({rolled} rolls checked), "
            f"{seconds:.2f} s; " + "; ".join(poses))


@test
def rig_webxr_hand():
    return check_sample("webxr_hand_left.glb")


@test
def rig_stick_figure():
    return check_sample("stick_figure.glb")


@test
def rig_capsule_with_parent_and_params():
    """A generated mesh under a moved parent, with the redo-panel parameters set."""
    need_binary()
    obj = capsule()
    empty = bpy.data.objects.new("Holder", None)
    bpy.context.scene.collection.objects.link(empty)
    empty.matrix_world = Matrix.Translation((1.0, 2.0, 0.5)) @ Matrix.Rotation(0.4, 4, "Z")
    obj.parent = empty
    select_only([obj])
    params = dict(tau=0.2, method="centroid", measure="centeredness", min_bone_length=0.05, max_influences=2)
    joints = expected_joints(obj, addon().cli.Params(**params))
    arm, seconds = rig_and_check(obj, **params)
    assert len(arm.data.bones) == len(joints)
    assert_bones_match(arm, joints)
    return f"capsule: {len(joints)} bones, {seconds:.2f} s"


@test
def broken_mesh_reports_binary_message():
    need_binary()
    me = bpy.data.meshes.new("Sliver")
    me.from_pydata([(0, 0, 0), (1, 0, 0), (2, 0, 0)], [], [(0, 1, 2)])  # one zero-area triangle
    obj = bpy.data.objects.new("Sliver", me)
    bpy.context.scene.collection.objects.link(obj)
    select_only([obj])
    before = scene_state()
    err = assert_failed_cleanly(before, "sssrig: ")
    return f"report: {err.strip()}"


# -- tests with the fake binary (error paths, parameters, cancelling) ------------------------------

@test
def menus_and_preferences():
    entries = addon().operator.menu_entry
    for name in ("VIEW3D_MT_object", "VIEW3D_MT_object_context_menu"):
        assert entries in getattr(bpy.types, name)._dyn_ui_initialize(), f"not in {name}"
    prefs = bpy.context.preferences.addons[MODULE].preferences
    assert hasattr(prefs, "binary")
    rna = getattr(bpy.ops.object, OP).get_rna_type().properties
    for p in ("tau", "method", "measure", "max_concavity", "min_bone_length", "max_influences", "denoise"):
        assert p in rna, p
    return f"preferences keyed on {MODULE}"


@test
def binary_missing():
    capsule()
    before = scene_state()
    set_binary("/nonexistent/sssrig")
    assert_failed_cleanly(before, "sssrig binary not found at '/nonexistent/sssrig'")
    set_binary("")
    saved = os.environ["PATH"]
    os.environ["PATH"] = os.path.dirname(sys.executable)
    try:
        assert_failed_cleanly(before, "sssrig binary not found on PATH")
    finally:
        os.environ["PATH"] = saved
    return "reported, scene unchanged"


@test
def binary_error_message():
    capsule()
    use_fake("fail")
    assert_failed_cleanly(scene_state(), "the mesh is broken (fake)")
    return "reported, scene unchanged"


@test
def malformed_weights_file():
    capsule()
    use_fake("garbage")
    assert_failed_cleanly(scene_state(), "could not read the weights file")
    return "reported, scene unchanged"


@test
def second_object_failing_changes_nothing():
    """Two selected meshes, the second of which the binary fails on: neither is rigged."""
    a = capsule("A")
    b = capsule("B")
    select_only([a, b])
    use_fake("chain")
    b.data.clear_geometry()  # no vertices: the fake fails on it
    err = assert_failed_cleanly(scene_state(), "no vertices (fake)")
    return f"report: {err.strip()}"


@test
def fake_chain_rig_and_parameters():
    obj = capsule()
    record = os.path.join(tempfile.gettempdir(), "sssrig-fake-args.json")
    use_fake("chain", record)
    arm, _ = rig_and_check(obj, tau=0.125, method="centroid", measure="penetration", min_bone_length=0.5,
                           max_influences=3)
    with open(record) as f:
        argv = json.load(f)["argv"]
    for flag, value in (("--tau", "0.125"), ("--method", "centroid"), ("--measure", "penetration"),
                        ("--min-bone-length", "0.5"), ("--max-influences", "3")):
        assert argv[argv.index(flag) + 1] == value, (flag, argv)
    assert len(arm.data.bones) == 3
    bone = arm.data.bones["chain_1"]
    assert (bone.head_local - bone.parent.tail_local).length < 1e-6 and bone.use_connect
    along = (bone.tail_local - bone.head_local).normalized()
    assert abs(along.z) > 0.999, f"the chain runs along the capsule (Blender Z), not {along}"
    # the fake's rotation is the identity in glTF: the joint's +Z is glTF +Z, which is Blender -Y
    z_axis = bone.matrix_local.to_3x3().col[2]
    assert (z_axis - Vector((0, -1, 0))).length < 1e-5, f"roll: the bone's Z axis is {z_axis}"
    assert_pose_moves_limb(obj, arm)
    return "parameters passed, chain rigged"


@test
def generative_modifier_and_shape_keys_kept():
    """A Subdivision modifier gives the binary more vertices than the object has: weights still reach
    every vertex (nearest entries blended), and the modifier and the shape keys are kept."""
    obj = capsule()
    obj.shape_key_add(name="Basis")
    key = obj.shape_key_add(name="Bulge")
    key.value = 0.5
    obj.modifiers.new(name="Subdivision", type="SUBSURF").levels = 1
    use_fake("chain")
    arm, _ = rig_and_check(obj)
    assert [m.type for m in obj.modifiers] == ["ARMATURE", "SUBSURF"]
    obj.modifiers["Subdivision"].show_viewport = False  # compare the object's own vertices when posed
    assert_pose_moves_limb(obj, arm)
    return f"{len(obj.data.vertices)} vertices weighted from the subdivided mesh"


@test
def two_objects_two_rigs():
    a, b = capsule("A"), capsule("B")
    b.location.x = 3.0
    select_only([a, b])
    use_fake("chain")
    res, err = run_op()
    assert err is None and "FINISHED" in res, err
    assert a.parent is not None and b.parent is not None and a.parent != b.parent
    assert sorted(o.name for o in bpy.data.objects if o.type == "ARMATURE") == ["A_rig", "B_rig"]
    assert sorted(o.name for o in bpy.context.selected_objects) == ["A", "B"], "selection not restored"
    return "A_rig, B_rig"


@test
def weights_file_checks():
    """Malformed weights files are RigErrors (one line for the report), never other exceptions."""
    rigdata, RigError = addon().rigdata, addon().cli.RigError
    joint = {"name": "root", "parent": None, "head": [0, 0, 0], "tail": [0, 1, 0], "rotation": [0, 0, 0, 1]}
    vertex = {"position": [0, 0, 0], "joints": [0], "weights": [1.0]}
    bad = [[], {}, {"joints": [joint]}, {"joints": [], "vertices": [vertex]},
           {"joints": [dict(joint, parent=0)], "vertices": [vertex]},
           {"joints": [joint, dict(joint, name="b", parent=5)], "vertices": [vertex]},
           {"joints": [joint, dict(joint)], "vertices": [vertex]},
           {"joints": [dict(joint, head=[0, "x", 0])], "vertices": [vertex]},
           {"joints": [dict(joint, tail=[0, float("nan"), 0])], "vertices": [vertex]},
           {"joints": [joint], "vertices": [dict(vertex, joints=[1])]},
           {"joints": [joint], "vertices": [dict(vertex, weights=[-1.0])]},
           {"joints": [joint], "vertices": [dict(vertex, weights=[])]}]
    for doc in bad:
        try:
            rigdata.parse(doc)
        except RigError:
            continue
        raise AssertionError(f"accepted {doc}")
    rig = rigdata.parse({"joints": [joint], "vertices": [dict(vertex, position=[1, 2, 3])]})
    assert rig.positions[0] == (1.0, -3.0, 2.0), "glTF (x, y, z) is Blender (x, -z, y)"
    assert rig.joints[0].z_axis == (0.0, -1.0, 0.0), rig.joints[0].z_axis
    return f"{len(bad)} malformed files refused"


@test
def job_cancel_kills_and_cleans():
    cli = addon().cli
    os.environ["SSSRIG_FAKE_MODE"] = "sleep"
    job = cli.Job(ARGS.fake, cli.Params(), "x")
    open(job.input_path, "wb").close()
    job.start()
    time.sleep(0.3)
    assert not job.poll(), "the sleeping fake ended"
    proc = job._proc
    job.cancel()
    assert proc.poll() is not None, "the process still runs"
    assert not os.path.exists(job.folder), "the temporary folder is left"
    return "killed, folder removed"


@test
def job_reports_stages():
    """The real binary names its stages on stderr, which the status bar shows while it runs."""
    need_binary()
    cli = addon().cli
    obj = capsule()
    job = cli.Job(ARGS.binary, cli.Params(), obj.name)
    try:
        addon().glb.write_evaluated(obj, bpy.context.evaluated_depsgraph_get(), job.input_path)
        job.start()
        while not job.poll():
            time.sleep(0.005)
        assert job.error is None, job.error
        stages = [l[len("sssrig: "):] for l in job.stderr_lines if l.startswith("sssrig: ")]
        assert stages, job.stderr_lines
    finally:
        job.close()
    return f"stages: {', '.join(stages[:4])}"


@test
def nothing_written_into_addon_folder():
    def listing():
        return sorted(os.path.relpath(os.path.join(r, f), addon_folder())
                      for r, _d, fs in os.walk(addon_folder()) for f in fs if "__pycache__" not in r)
    before = listing()
    capsule()
    use_fake("chain")
    res, err = run_op()
    assert err is None, err
    assert listing() == before, (before, listing())
    return f"{len(before)} files, unchanged"


def main():
    global ARGS, MODULE
    ARGS = args()
    passed, failed, skipped = 0, 0, 0
    flavour = f"Blender {bpy.app.version_string}, {ARGS.install}"
    try:
        MODULE = install()
    except Exception:
        traceback.print_exc()
        print(f"blender-addon ({flavour}): 0 passed, 1 failed")
        return 1
    only = set(filter(None, ARGS.only.split(",")))
    for fn in TESTS:
        if only and fn.__name__ not in only:
            continue
        clean_scene()
        t = time.perf_counter()
        try:
            note = fn()
            passed += 1
            print(f"ok    {fn.__name__} ({time.perf_counter() - t:.2f} s): {note}", flush=True)
        except Skip as e:
            skipped += 1
            print(f"skip  {fn.__name__}: {e}", flush=True)
        except Exception:
            failed += 1
            print(f"FAIL  {fn.__name__}", flush=True)
            traceback.print_exc()
            sys.stderr.flush()
    print(f"blender-addon ({flavour}): {passed} passed, {failed} failed, {skipped} skipped", flush=True)
    return 1 if failed else 0


if __name__ == "__main__":
    code = main()
    sys.stdout.flush()
    sys.stderr.flush()
    os._exit(code)  # `blender --python` ignores sys.exit
