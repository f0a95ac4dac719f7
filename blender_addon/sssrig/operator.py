"""The "Auto-Rig (SSS)" operator and its menu entries.

From the UI (`invoke`) it runs modal: every selected mesh is written to a temporary .glb, then the
binary runs on each in turn while a timer polls it, the status bar shows the progress, and Esc kills it.
Nothing in the scene changes until every run has succeeded. From a script or in background mode
(`execute`) the same steps run to the end synchronously. A failure is one error report with the
binary's message; the scene is left as it was.
"""
import time
import traceback

import bpy
from bpy.props import BoolProperty, EnumProperty, FloatProperty, IntProperty

from . import build, cli, glb, preferences, rigdata

POLL_SECONDS = 0.1


def _mesh_targets(context):
    return [o for o in context.selected_objects if o.type == "MESH"]


class Pending:
    """One selected object on its way through the binary."""

    def __init__(self, obj, job):
        self.name = obj.name
        self.job = job
        self.evaluated_positions = None  # as written to the job's input
        self.rig = None  # RigData, once the job has succeeded


class SSSRIG_OT_auto_rig(bpy.types.Operator):
    """Rig the selected mesh objects with sssrig: an armature, vertex groups, an Armature modifier"""

    bl_idname = "object.sssrig_auto_rig"
    bl_label = "Auto-Rig (SSS)"
    bl_options = {"REGISTER", "UNDO"}

    tau: FloatProperty(
        name="Tau", default=0.3, min=0.0, soft_max=1.0, precision=3,
        description="The largest acceptable skeleton error of a component: a component whose "
                    "skeleton is worse is cut further (smaller: more bones)")
    method: EnumProperty(
        name="Method", default="principal-axis",
        items=[("principal-axis", "Principal Axis", "A component's local skeleton follows its principal axis"),
               ("centroid", "Centroid", "A component's local skeleton joins its openings to its centroid")])
    measure: EnumProperty(
        name="Quality Measure", default="convexity",
        description="How a skeleton's quality is measured",
        items=[("convexity", "Convexity", "How far the component is from its convex hull"),
               ("centeredness", "Centeredness", "How far the skeleton is from the component's middle"),
               ("penetration", "Penetration", "How much of the skeleton leaves the component")])
    max_concavity: FloatProperty(
        name="Maximum Concavity", default=0.03, min=0.0, soft_max=0.5, precision=3,
        description="Cut a component whose deepest pocket is more than this fraction of the "
                    "bounding-box diagonal, even within Tau, so thin limbs get bones (0: Tau alone)")
    min_bone_length: FloatProperty(
        name="Minimum Bone Length", default=0.03, min=0.0, soft_max=0.5, precision=3,
        description="Merge joints joined by bones shorter than this fraction of the bounding-box diagonal")
    max_influences: IntProperty(
        name="Maximum Influences", default=4, min=1, max=4,
        description="Most bones that move one vertex")
    denoise: BoolProperty(
        name="Denoise", default=True,
        description="Filter surface noise out before the decomposition (for scans; sharp edges are kept)")

    @classmethod
    def poll(cls, context):
        return context.mode == "OBJECT" and bool(_mesh_targets(context))

    def params(self):
        return cli.Params(self.tau, self.method, self.measure, self.min_bone_length, self.max_influences,
                          self.max_concavity, self.denoise)

    # -- the steps shared by execute and modal --------------------------------------------------

    def prepare(self, context):
        """Writes every selected mesh to its job's folder; returns the Pending list (jobs not started)."""
        binary = cli.find_binary(preferences.binary_path(context))
        targets = _mesh_targets(context)
        if not targets:
            raise cli.RigError("select a mesh object")
        depsgraph = context.evaluated_depsgraph_get()
        pending = []
        try:
            for obj in targets:
                job = cli.Job(binary, self.params(), obj.name)
                pending.append(Pending(obj, job))
                pending[-1].evaluated_positions = glb.write_evaluated(obj, depsgraph, job.input_path)
        except OSError as e:
            _close(pending)
            raise cli.RigError(f"could not write the temporary mesh: {e}") from None
        return pending

    def collect(self, item):
        """After `item`'s job has ended: its RigData, or RigError with the binary's message."""
        if item.job.error is not None:  # name the object, not the temporary file
            message = item.job.error.replace(item.job.input_path + ": ", "")
            raise cli.RigError(f"{item.name}: {message.replace(item.job.input_path, item.name)}")
        try:
            item.rig = rigdata.load(item.job.weights_path)
        except cli.RigError as e:
            raise cli.RigError(f"{item.name}: {e}") from None
        for w in item.job.warnings():
            self.report({"WARNING"}, f"{item.name}: {w}")

    def apply(self, context, pending):
        """Rigs every object; if one fails, the ones already rigged are put back and RigError raised."""
        done = []
        try:
            for item in pending:
                obj = bpy.data.objects.get(item.name)
                if obj is None or obj.type != "MESH":
                    raise cli.RigError(f"{item.name} was removed while sssrig ran")
                done.append(build.rig_object(context, obj, item.rig, item.evaluated_positions))
        except Exception as e:
            for arm, snapshot in reversed(done):
                snapshot.undo(arm)
            if isinstance(e, cli.RigError):
                raise
            traceback.print_exc()
            raise cli.RigError(f"rigging failed in Blender: {e}") from None
        return [arm for arm, _ in done]

    def finish_report(self, arms, seconds):
        bones = sum(len(a.data.bones) for a in arms)
        names = ", ".join(a.name for a in arms)
        self.report({"INFO"}, f"Auto-Rig (SSS): {names} ({bones} bones) in {seconds:.1f} s")

    # -- synchronous ---------------------------------------------------------------------------

    def execute(self, context):
        start = time.monotonic()
        pending = []
        try:
            pending = self.prepare(context)
            for item in pending:
                item.job.start()
                item.job.wait()
                self.collect(item)
            arms = self.apply(context, pending)
        except cli.RigError as e:
            self.report({"ERROR"}, str(e))
            return {"CANCELLED"}
        finally:
            _close(pending)
        self.finish_report(arms, time.monotonic() - start)
        return {"FINISHED"}

    # -- modal ---------------------------------------------------------------------------------

    def invoke(self, context, event):
        if bpy.app.background or context.window is None:
            return self.execute(context)
        try:
            self._pending = self.prepare(context)
        except cli.RigError as e:
            self.report({"ERROR"}, str(e))
            return {"CANCELLED"}
        self._index = 0
        self._start = time.monotonic()
        self._pending[0].job.start()
        wm = context.window_manager
        self._timer = wm.event_timer_add(POLL_SECONDS, window=context.window)
        wm.modal_handler_add(self)
        wm.progress_begin(0, len(self._pending))
        self.show_status(context)
        return {"RUNNING_MODAL"}

    def show_status(self, context, note=""):
        item = self._pending[min(self._index, len(self._pending) - 1)]
        count = len(self._pending)
        line = note or item.job.last_line()
        spinner = "|/-\\"[int(item.job.elapsed() / POLL_SECONDS / 2) % 4]
        text = (f"Auto-Rig (SSS) {spinner} {item.name} ({self._index + 1}/{count}), "
                f"{item.job.elapsed():.0f} s" + (f": {line}" if line else "") + "   Esc: cancel")
        context.workspace.status_text_set(text)
        context.window_manager.progress_update(self._index)

    def end_modal(self, context, kill=False):
        """Removes the timer and the status text; kills runs still going (`kill`) and removes folders."""
        wm = context.window_manager
        if self._timer is not None:
            wm.event_timer_remove(self._timer)
            self._timer = None
            wm.progress_end()
            if context.workspace is not None:
                context.workspace.status_text_set(None)
        for item in self._pending:
            if kill:
                item.job.cancel()
            item.job.close()

    def cancel(self, context):
        """Blender calls this when it drops the modal operator (a file is loaded, Blender quits)."""
        self.end_modal(context, kill=True)

    def modal(self, context, event):
        if event.type == "ESC" and event.value == "PRESS":
            self.end_modal(context, kill=True)
            self.report({"INFO"}, "Auto-Rig (SSS) cancelled; nothing was changed")
            return {"CANCELLED"}
        if event.type != "TIMER":
            return {"PASS_THROUGH"}
        try:
            return self.step(context)
        except Exception as e:  # a RigError, or a bug: either way one report and a clean stop
            if not isinstance(e, cli.RigError):
                traceback.print_exc()
            self.end_modal(context, kill=True)
            self.report({"ERROR"}, str(e))
            return {"CANCELLED"}

    def step(self, context):
        """One timer tick: polls the running job, starts the next, and applies all when done."""
        if self._index < len(self._pending):
            item = self._pending[self._index]
            if not item.job.poll():
                self.show_status(context)
                return {"PASS_THROUGH"}
            self.collect(item)
            self._index += 1
            if self._index < len(self._pending):
                self._pending[self._index].job.start()
                self.show_status(context)
                return {"PASS_THROUGH"}
        if context.mode != "OBJECT":
            self.show_status(context, "done; back in Object Mode it is applied")
            return {"PASS_THROUGH"}
        arms = self.apply(context, self._pending)
        self.end_modal(context)
        self.finish_report(arms, time.monotonic() - self._start)
        return {"FINISHED"}


def _close(pending):
    for item in pending:
        item.job.close()


def menu_entry(self, context):
    self.layout.separator()
    self.layout.operator(SSSRIG_OT_auto_rig.bl_idname, icon="ARMATURE_DATA")


MENUS = ("VIEW3D_MT_object", "VIEW3D_MT_object_context_menu")


def register_menus():
    for name in MENUS:
        getattr(bpy.types, name).append(menu_entry)


def unregister_menus():
    for name in MENUS:
        getattr(bpy.types, name).remove(menu_entry)
