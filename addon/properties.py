"""Settings on the Scene (`scene.active_motion.<task>`), one PropertyGroup per task, mirroring the CLI."""
import bpy
from bpy.props import FloatProperty, IntProperty, PointerProperty, StringProperty


class CommonSettings:
    """Fields every task has (the command line's common options)."""
    seconds: FloatProperty(name="Seconds", description="Clip length in simulated seconds (0 < S <= 3600)",
                           default=40.0, min=0.0, soft_min=1.0, max=3600.0, unit="NONE")
    fps: FloatProperty(name="FPS", description="Frames per second of the baked action", default=24.0,
                       min=0.0, soft_min=1.0, max=1000.0)
    seed: IntProperty(name="Seed", description="Seed for every random choice: same seed, same motion",
                      default=0, min=0)
    trace_rate: FloatProperty(name="Trace Rate", description="Samples per second kept for set-point curves",
                              default=200.0, min=1.0, max=1000.0)


class SwingSettings(CommonSettings, bpy.types.PropertyGroup):
    schedule: StringProperty(name="Schedule", default="pump:20,coast:10,pump:10",
                             description='Pump and coast commands with durations in seconds, e.g. "pump:20,coast:10"')
    start_angle: FloatProperty(name="Start Angle", description="Initial swing angle in degrees (-80 to 80), "
                               "released from rest", default=10.0, soft_min=-80.0, soft_max=80.0)
    height: FloatProperty(name="Child Height", description="The child's height in metres (an 8-year-old is 1.28)",
                          default=1.28, soft_min=0.9, soft_max=2.2, unit="LENGTH")
    mass: FloatProperty(name="Child Mass", description="The child's mass in kg (an 8-year-old is 25.8)",
                        default=25.8, soft_min=12.0, soft_max=160.0)
    variation: FloatProperty(name="Variation", description="Seeded variation of the postures from one pump "
                             "to the next (0 none, 1 most)", default=0.0, min=0.0, max=1.0)

    def core_fields(self):
        """The core's Settings fields (a plain dict: the core may run in another process)."""
        return {"seconds": self.seconds, "schedule": self.schedule, "start_angle": self.start_angle,
                "height": self.height, "mass": self.mass, "variation": self.variation, "seed": self.seed}


class ActiveMotionSettings(bpy.types.PropertyGroup):
    swing: PointerProperty(type=SwingSettings)


def register_scene():
    bpy.types.Scene.active_motion = PointerProperty(type=ActiveMotionSettings)


def unregister_scene():
    del bpy.types.Scene.active_motion


CLASSES = [SwingSettings, ActiveMotionSettings]
