"""The 3D viewport's sidebar tab "Active Motion", one section per task."""
import bpy


class ACTIVE_MOTION_PT_main(bpy.types.Panel):
    bl_label = "Active Motion"
    bl_idname = "ACTIVE_MOTION_PT_main"
    bl_space_type = "VIEW_3D"
    bl_region_type = "UI"
    bl_category = "Active Motion"

    def draw(self, context):
        self.layout.label(text="Physically simulated characters")


class TaskPanel:
    bl_space_type = "VIEW_3D"
    bl_region_type = "UI"
    bl_category = "Active Motion"
    bl_parent_id = "ACTIVE_MOTION_PT_main"
    task = ""
    fields = ()

    def draw(self, context):
        settings = getattr(context.scene.active_motion, self.task)
        col = self.layout.column(align=True)
        for name in self.fields:
            if self.shown(settings, name):
                col.prop(settings, name)
        self.layout.operator(f"active_motion.simulate_{self.task}", icon="PLAY")

    def shown(self, settings, name):
        return True


class ACTIVE_MOTION_PT_swing(TaskPanel, bpy.types.Panel):
    bl_label = "Swing"
    bl_idname = "ACTIVE_MOTION_PT_swing"
    task = "swing"
    fields = ("schedule", "start_angle", "seconds", "fps", "height", "mass", "variation", "seed")


class ACTIVE_MOTION_PT_seesaw(TaskPanel, bpy.types.Panel):
    bl_label = "Seesaw"
    bl_idname = "ACTIVE_MOTION_PT_seesaw"
    task = "seesaw"
    fields = ("extension", "per_rider", "extension_left", "extension_right", "seconds", "fps",
              "height_left", "mass_left", "height_right", "mass_right", "variation", "seed")

    def shown(self, settings, name):
        return settings.per_rider or name not in ("extension_left", "extension_right")


class ACTIVE_MOTION_PT_unicycle(TaskPanel, bpy.types.Panel):
    bl_label = "Unicycle"
    bl_idname = "ACTIVE_MOTION_PT_unicycle"
    task = "unicycle"
    fields = ("mode", "target_x", "target_speed", "schedule", "max_speed", "drive", "seconds", "fps",
              "height", "mass", "seed")
    BY_MODE = {"target_x": "POSITION", "target_speed": "VELOCITY", "schedule": "SCHEDULE"}

    def shown(self, settings, name):
        return self.BY_MODE.get(name, settings.mode) == settings.mode


class ACTIVE_MOTION_PT_juggle(TaskPanel, bpy.types.Panel):
    bl_label = "Juggle"
    bl_idname = "ACTIVE_MOTION_PT_juggle"
    task = "juggle"
    fields = ("mode", "pattern", "schedule", "use_dwell", "dwell", "use_flight", "flight", "seconds", "fps",
              "height", "mass", "variation", "seed")

    def shown(self, settings, name):
        if name in ("pattern", "schedule"):
            return (name == "pattern") == (settings.mode == "PATTERN")
        return {"dwell": settings.use_dwell, "flight": settings.use_flight}.get(name, True)


CLASSES = [ACTIVE_MOTION_PT_main, ACTIVE_MOTION_PT_swing, ACTIVE_MOTION_PT_seesaw, ACTIVE_MOTION_PT_juggle,
           ACTIVE_MOTION_PT_unicycle]
