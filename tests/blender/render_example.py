"""Renders the README's picture of the add-on at work: a sample rigged by "Auto-Rig (SSS)", at rest and
posed, with its bones drawn through the see-through skin (Workbench, headless).

  blender -b --factory-startup --python tests/blender/render_example.py -- \
      --zip ADDON.zip --binary target/release/sssrig --sample samples/NAME.glb --out docs/blender_autorig.png

The pose is for a T-posed character facing the camera: the arms come down by --angle degrees and one
leg swings out by a third of that (a leg turned at the first bone off a branching joint, its hip; an
arm at the next, its shoulder: the first bone of an arm is its clavicle, from the chest).
"""
import argparse
import math
import os
import sys

import bpy
import numpy
from mathutils import Matrix, Vector

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import test_addon as common  # noqa: E402


def args():
    argv = sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else sys.argv[1:]
    p = argparse.ArgumentParser()
    p.add_argument("--zip", required=True)
    p.add_argument("--binary", required=True)
    p.add_argument("--sample", required=True)
    p.add_argument("--out", required=True)
    p.add_argument("--angle", type=float, default=55.0)
    p.add_argument("--size", type=int, default=480, help="height of each panel in pixels")
    return p.parse_args(argv)


def limb_roots(arm):
    """The first bones of limbs: chains of at least three bones without a branch, hanging off a joint
    that branches."""
    def chain_length(b):
        n = 1
        while len(b.children) == 1:
            b, n = b.children[0], n + 1
        return n if not b.children else 0

    return [c for b in arm.data.bones if len(b.children) > 1 for c in b.children if chain_length(c) >= 3]


def pose(arm, angle):
    """Lowers the arms by `angle` and swings the first leg out by a third of it, in the picture's plane
    (about Blender's Y, the camera's axis): a leg's first bone turns about its head, an arm's second
    (the shoulder; the first runs from the chest, a clavicle). Arms and legs are told apart by the
    line from a limb's first joint to its end."""
    legs = 0
    for bone in limb_roots(arm):
        end = bone
        while end.children:
            end = end.children[0]
        # The limb's way from its first joint to its end: its first bone may leave sideways (a hip).
        d = (end.tail_local - bone.head_local).normalized()
        if abs(d.x) > 0.7:  # an arm held out: turn it down at the shoulder
            turn = math.copysign(angle, d.x)
            bone = bone.children[0]
        elif d.z < -0.7 and legs == 0:  # the first leg: swing it out
            legs += 1
            turn = -math.copysign(angle / 3, bone.head_local.x)
        else:
            continue
        rest = bone.matrix_local.to_3x3()
        local = rest.inverted() @ Matrix.Rotation(math.radians(turn), 3, "Y") @ rest
        pb = arm.pose.bones[bone.name]
        pb.rotation_mode = "QUATERNION"
        pb.rotation_quaternion = local.to_quaternion()
    bpy.context.view_layer.update()


def bone_mesh(arm, name):
    """A mesh of thin octahedra, one per bone in its current pose, to draw the skeleton in a render."""
    verts, faces = [], []
    for pb in arm.pose.bones:
        m = arm.matrix_world @ pb.matrix
        length = pb.length
        w = 0.1 * length
        local = [(0, 0, 0), (w, 0.2 * length, w), (-w, 0.2 * length, w), (-w, 0.2 * length, -w),
                 (w, 0.2 * length, -w), (0, length, 0)]
        base = len(verts)
        verts += [m @ Vector(p) for p in local]
        faces += [(base, base + i, base + 1 + i % 4) for i in range(1, 5)]
        faces += [(base + 5, base + 1 + i % 4, base + i) for i in range(1, 5)]
    me = bpy.data.meshes.new(name)
    me.from_pydata(verts, [], faces)
    mat = bpy.data.materials.new(name)
    mat.diffuse_color = (1.0, 0.45, 0.05, 1.0)
    me.materials.append(mat)
    obj = bpy.data.objects.new(name, me)
    bpy.context.scene.collection.objects.link(obj)
    obj.show_in_front = True
    return obj


def frame_camera(scene, objs, aspect):
    """An orthographic camera looking at the character from the front (glTF +Z is Blender -Y)."""
    pts = [o.matrix_world @ Vector(c) for o in objs for c in o.bound_box]
    lo = Vector([min(p[i] for p in pts) for i in range(3)])
    hi = Vector([max(p[i] for p in pts) for i in range(3)])
    centre, size = (lo + hi) / 2, hi - lo
    cam_data = bpy.data.cameras.new("Camera")
    cam_data.type = "ORTHO"
    cam_data.ortho_scale = 1.15 * max(size.z, size.x / aspect)  # the frame is taller than wide
    cam = bpy.data.objects.new("Camera", cam_data)
    scene.collection.objects.link(cam)
    cam.matrix_world = Matrix.Translation(centre - Vector((0, 3 * max(size) + 1, 0))) @ \
        Matrix.Rotation(math.pi / 2, 4, "X")
    cam_data.clip_end = 10 * max(size) + 10
    scene.camera = cam


def setup_render(scene, height):
    scene.render.engine = "BLENDER_WORKBENCH"
    scene.render.resolution_x = int(height * 0.8)
    scene.render.resolution_y = height
    scene.render.resolution_percentage = 100
    scene.render.film_transparent = False
    shading = scene.display.shading
    shading.light = "STUDIO"
    shading.color_type = "MATERIAL"
    shading.show_xray = True
    shading.xray_alpha = 0.55
    shading.show_cavity = False
    scene.display.render_aa = "8"
    scene.view_settings.view_transform = "Standard"  # saved pixels as rendered, not Filmic-mapped again
    scene.render.image_settings.file_format = "PNG"
    scene.render.image_settings.color_mode = "RGB"
    world = bpy.data.worlds.new("World")
    world.color = (0.92, 0.92, 0.92)
    scene.world = world


def render_panel(scene, path):
    scene.render.filepath = path
    bpy.ops.render.render(write_still=True)
    img = bpy.data.images.load(path)
    px = numpy.array(img.pixels[:], dtype=numpy.float32).reshape(img.size[1], img.size[0], 4)
    bpy.data.images.remove(img)
    os.remove(path)
    return px


def save_side_by_side(scene, panels, path):
    gap = numpy.ones((panels[0].shape[0], 8, 4), dtype=numpy.float32)
    joined = numpy.concatenate([panels[0], gap, panels[1]], axis=1)
    img = bpy.data.images.new("panels", joined.shape[1], joined.shape[0])
    img.pixels = joined.ravel()
    scene.render.image_settings.compression = 100
    img.save_render(path, scene=scene)


def main():
    opts = args()
    common.ARGS = argparse.Namespace(zip=opts.zip, install="legacy", fake="", binary=opts.binary,
                                     samples=os.path.dirname(opts.sample), only="")
    common.MODULE = common.install()
    common.set_binary(os.path.abspath(opts.binary))
    common.clean_scene()
    obj = common.import_sample(os.path.basename(opts.sample))
    res = bpy.ops.object.sssrig_auto_rig()
    assert "FINISHED" in res, res
    arm = obj.parent
    arm.hide_render = True
    scene = bpy.context.scene
    setup_render(scene, opts.size)
    rest_bones = bone_mesh(arm, "Bones")
    frame_camera(scene, [obj], 0.8)
    out = os.path.abspath(opts.out)
    rest = render_panel(scene, out + ".rest.png")
    bpy.data.objects.remove(rest_bones)
    pose(arm, opts.angle)
    bone_mesh(arm, "PosedBones")
    posed = render_panel(scene, out + ".posed.png")
    save_side_by_side(scene, [rest, posed], out)
    print(f"RENDER {out} bones={len(arm.data.bones)} vertices={len(obj.data.vertices)}", flush=True)


try:
    main()
    code = 0
except Exception:
    import traceback
    traceback.print_exc()
    code = 1
sys.stdout.flush()
os._exit(code)
