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
            col.prop(settings, name)
        self.layout.operator(f"active_motion.simulate_{self.task}", icon="PLAY")


class ACTIVE_MOTION_PT_swing(TaskPanel, bpy.types.Panel):
    bl_label = "Swing"
    bl_idname = "ACTIVE_MOTION_PT_swing"
    task = "swing"
    fields = ("schedule", "start_angle", "seconds", "fps", "height", "mass", "variation", "seed")


CLASSES = [ACTIVE_MOTION_PT_main, ACTIVE_MOTION_PT_swing]
