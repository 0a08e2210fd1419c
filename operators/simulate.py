"""Simulate <Task>: modal in a window (status-bar progress, Esc cancels and changes nothing), straight to
the end under `bpy.app.background`. The scene is touched only once the simulation has finished, in one
step, so one undo removes the whole bake.
"""
import time

import bpy


class SimulateTask:
    bl_options = {"REGISTER", "UNDO"}
    task = ""

    def _runner(self, context):
        from ..addon import properties, remote
        from ..addon.cli import frame_times_for
        from ..controllers.errors import InputError

        settings = getattr(context.scene.active_motion, self.task)
        if not 0 < settings.fps <= 1000:
            raise InputError("fps", settings.fps, "frames per second, 0 < F <= 1000")
        self.fps = settings.fps
        fields = properties.core_fields(self.task, settings)
        frames = frame_times_for(settings.seconds, settings.fps)
        if not remote.in_process_ok():
            return remote.SubprocessRunner(self.task, fields, settings.trace_rate, frames, settings.seconds)
        from ..controllers.tasks import load, runner

        module = load(self.task)
        return runner(module, module.Settings(**fields).resolved(), settings.trace_rate, frames)

    def _start(self, context):
        from ..controllers.errors import InputError

        try:
            self.runner = self._runner(context)
        except InputError as e:
            self.report({"ERROR"}, f"Simulate {self.task.capitalize()}: {e}")
            return False
        return True

    def _finish(self, context):
        from ..addon.bake import bake_result

        result = self.runner.result()   # a subprocess's bad input or failure raises here, before any change
        if context.object is not None and context.object.mode != "OBJECT":
            bpy.ops.object.mode_set(mode="OBJECT")
        bake_result(result, self.fps, context.scene)
        self._report_outcome(result)

    def _report_outcome(self, result):
        """The bake's one-line report: what the task did, as a warning where it went wrong (dropped balls)."""
        from ..controllers.tasks import outcome

        summary, warnings = outcome(self.task, result.events, result.meta)
        text = f"Baked {self.task}: {self.runner.scn.seconds:g} s" + (f", {summary}" if summary else "")
        if warnings:
            self.report({"WARNING"}, f"{text}; " + "; ".join(warnings))
        else:
            self.report({"INFO"}, text)

    def execute(self, context):
        from ..controllers.errors import SimulationError

        if not self._start(context):
            return {"CANCELLED"}
        try:
            self.runner.advance()
        except SimulationError as e:
            self.report({"ERROR"}, f"Simulation failed: {e}")
            return {"CANCELLED"}
        return self._end(context)

    def _end(self, context):
        from ..controllers.errors import InputError, SimulationError

        try:
            self._finish(context)
        except InputError as e:
            self.report({"ERROR"}, f"Simulate {self.task.capitalize()}: {e}")
            return {"CANCELLED"}
        except SimulationError as e:
            self.report({"ERROR"}, f"Simulation failed: {e}")
            return {"CANCELLED"}
        return {"FINISHED"}

    def invoke(self, context, event):
        if bpy.app.background:
            return self.execute(context)
        if not self._start(context):
            return {"CANCELLED"}
        from ..addon import preferences

        prefs = preferences.get(context)
        self.tick = (prefs.tick_ms if prefs else 60) / 1000.0
        wm = context.window_manager
        self.timer = wm.event_timer_add(0.01, window=context.window)
        wm.progress_begin(0, 100)
        wm.modal_handler_add(self)
        self._status(context, 0.0)
        return {"RUNNING_MODAL"}

    def modal(self, context, event):
        from ..controllers.errors import SimulationError

        if event.type == "ESC":
            self._cleanup(context)
            if hasattr(self.runner, "cancel"):
                self.runner.cancel()
            self.report({"WARNING"}, f"Simulate {self.task.capitalize()} cancelled; nothing changed")
            return {"CANCELLED"}
        if event.type != "TIMER":
            return {"PASS_THROUGH"}
        try:
            fraction = self._work()
        except SimulationError as e:
            self._cleanup(context)
            self.report({"ERROR"}, f"Simulation failed: {e}")
            return {"CANCELLED"}
        self._status(context, fraction)
        if not self.runner.done:
            return {"RUNNING_MODAL"}
        self._cleanup(context)
        return self._end(context)

    def _work(self):
        start = time.perf_counter()
        fraction = self.runner.fraction
        while not self.runner.done and time.perf_counter() - start < self.tick:
            fraction = self.runner.advance(200)
        return fraction

    def _status(self, context, fraction):
        context.window_manager.progress_update(int(fraction * 100))
        if context.workspace is not None:
            context.workspace.status_text_set(f"{self._stage(fraction)} (Esc to cancel)")

    def _stage(self, fraction):
        """What the status bar says runs: "Simulating juggle: 40%", or "Juggle: rehearsing tempo 1 of 20: 40%"
        while the juggler tries its tempo (staged.Staged): the try that keeps every ball is the bake."""
        stage = getattr(self.runner, "stage", "simulating")
        if stage == "simulating":
            return f"Simulating {self.task}: {fraction * 100:.0f}%"
        return f"{self.task.capitalize()}: {stage}: {self.runner.stage_fraction * 100:.0f}%"

    def _cleanup(self, context):
        wm = context.window_manager
        wm.event_timer_remove(self.timer)
        wm.progress_end()
        if context.workspace is not None:
            context.workspace.status_text_set(None)


class ACTIVE_MOTION_OT_simulate_swing(SimulateTask, bpy.types.Operator):
    """Simulate the child pumping the swing and bake it into keyframed actions"""
    bl_idname = "active_motion.simulate_swing"
    bl_label = "Simulate Swing"
    task = "swing"


class ACTIVE_MOTION_OT_simulate_seesaw(SimulateTask, bpy.types.Operator):
    """Simulate two riders bouncing the seesaw and bake them into keyframed actions"""
    bl_idname = "active_motion.simulate_seesaw"
    bl_label = "Simulate Seesaw"
    task = "seesaw"


class ACTIVE_MOTION_OT_simulate_unicycle(SimulateTask, bpy.types.Operator):
    """Simulate the rider balancing and pedalling the unicycle and bake it into keyframed actions"""
    bl_idname = "active_motion.simulate_unicycle"
    bl_label = "Simulate Unicycle"
    task = "unicycle"


class ACTIVE_MOTION_OT_simulate_juggle(SimulateTask, bpy.types.Operator):
    """Simulate the juggler catching and throwing the balls and bake it into keyframed actions"""
    bl_idname = "active_motion.simulate_juggle"
    bl_label = "Simulate Juggle"
    task = "juggle"


CLASSES = [ACTIVE_MOTION_OT_simulate_swing, ACTIVE_MOTION_OT_simulate_seesaw, ACTIVE_MOTION_OT_simulate_juggle,
           ACTIVE_MOTION_OT_simulate_unicycle]
