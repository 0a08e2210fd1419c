"""Settings on the Scene (`scene.active_motion.<task>`), one PropertyGroup per task, mirroring the CLI."""
import bpy
from bpy.props import BoolProperty, EnumProperty, FloatProperty, IntProperty, PointerProperty, StringProperty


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


def _rider(side, default_height=1.28, default_mass=25.8):
    return (FloatProperty(name=f"{side} Height", description=f"The {side.lower()} rider's height in metres",
                          default=default_height, soft_min=0.9, soft_max=2.2, unit="LENGTH"),
            FloatProperty(name=f"{side} Mass", description=f"The {side.lower()} rider's mass in kg",
                          default=default_mass, soft_min=12.0, soft_max=160.0))


class SeesawSettings(CommonSettings, bpy.types.PropertyGroup):
    seconds: FloatProperty(name="Seconds", description="Clip length in simulated seconds (0 < S <= 3600)",
                           default=30.0, min=0.0, soft_min=1.0, max=3600.0)
    extension: FloatProperty(name="Extension", description="Knee extension of both riders, 0 (none) to 1 "
                             "(full): it sets the height of the bounce", default=0.5, min=0.0, max=1.0)
    per_rider: BoolProperty(name="Per Rider", description="Give each rider an extension of their own")
    extension_left: FloatProperty(name="Left Extension", default=0.5, min=0.0, max=1.0,
                                  description="Knee extension of the left rider")
    extension_right: FloatProperty(name="Right Extension", default=0.5, min=0.0, max=1.0,
                                   description="Knee extension of the right rider")
    variation: FloatProperty(name="Variation", description="Seeded variation of each push, so no two "
                             "bounces are alike (0 none, 1 most)", default=0.0, min=0.0, max=1.0)
    height_left: _rider("Left")[0]
    mass_left: _rider("Left")[1]
    height_right: _rider("Right")[0]
    mass_right: _rider("Right")[1]


class UnicycleSettings(CommonSettings, bpy.types.PropertyGroup):
    seconds: FloatProperty(name="Seconds", description="Clip length in simulated seconds (0 < S <= 3600)",
                           default=15.0, min=0.0, soft_min=1.0, max=3600.0)
    mode: EnumProperty(name="Mode", default="POSITION", items=[
        ("POSITION", "Position", "Ride to a target position"),
        ("VELOCITY", "Velocity", "Hold a target speed"),
        ("SCHEDULE", "Schedule", "Switch between position and velocity targets over time")])
    target_x: FloatProperty(name="Target X", description="Position control: ride to x metres from the start",
                            default=5.0, unit="LENGTH")
    target_speed: FloatProperty(name="Target Speed", description="Velocity control: hold this speed, m/s "
                                "(at most 3 either way)", default=1.0, soft_min=-3.0, soft_max=3.0)
    schedule: StringProperty(name="Schedule", default="x=3:8,v=-0.5:8",
                             description='Targets with durations in seconds, e.g. "x=5:10,v=1.0:10"')
    max_speed: FloatProperty(name="Max Speed", description="The fastest position control may ride, m/s",
                             default=1.0, min=0.0, soft_max=3.0)
    drive: EnumProperty(name="Drive", default="legs", items=[
        ("legs", "Legs", "The legs push the pedals (no motor at the hub)"),
        ("hub", "Hub Motor", "A torque source at the wheel, the legs placed kinematically (for comparison)")])
    height: FloatProperty(name="Rider Height", description="The rider's height in metres", default=1.75,
                          soft_min=0.9, soft_max=2.2, unit="LENGTH")
    mass: FloatProperty(name="Rider Mass", description="The rider's mass in kg", default=75.0,
                        soft_min=12.0, soft_max=160.0)


class JuggleSettings(CommonSettings, bpy.types.PropertyGroup):
    seconds: FloatProperty(name="Seconds", description="Clip length in simulated seconds (0 < S <= 3600)",
                           default=30.0, min=0.0, soft_min=1.0, max=3600.0)
    mode: EnumProperty(name="Mode", default="PATTERN", items=[
        ("PATTERN", "Pattern", "Juggle one pattern"),
        ("SCHEDULE", "Schedule", "Change patterns over time")])
    pattern: StringProperty(name="Pattern", default="cascade",
                            description="cascade, shower, fountain, or a vanilla siteswap such as 531 or 441")
    schedule: StringProperty(name="Schedule", default="cascade:15,shower:15,fountain:15,cascade:15",
                             description='Patterns with durations in seconds, e.g. "cascade:15,shower:15"')
    # dwell and flight start at the cascade's own timing (juggle_patterns.TIMING), so ticking either box
    # alone leaves the default pattern as it juggles: a dwell of 0.45 s with its own flight dropped two
    # balls within 1.5 s
    use_dwell: BoolProperty(name="Set Dwell", description="Set the dwell time instead of the pattern's own")
    dwell: FloatProperty(name="Dwell", description="Seconds a ball stays in the hand (the cascade's own: 0.26)",
                         default=0.26, min=0.0, soft_max=1.0, unit="TIME_ABSOLUTE")
    use_flight: BoolProperty(name="Set Flight", description="Set the flight time instead of the pattern's own")
    flight: FloatProperty(name="Flight", description="Seconds of flight of the pattern's average throw (the "
                          "cascade's own: 0.52)", default=0.52, min=0.0, soft_max=2.0, unit="TIME_ABSOLUTE")
    height: FloatProperty(name="Juggler Height", description="The juggler's height in metres", default=1.75,
                          soft_min=0.9, soft_max=2.2, unit="LENGTH")
    mass: FloatProperty(name="Juggler Mass", description="The juggler's mass in kg", default=75.0,
                        soft_min=12.0, soft_max=160.0)
    variation: FloatProperty(name="Variation", description="Seeded scatter of each throw's aim and height, "
                             "so no two throws are alike (0 none, 1 most)", default=0.0, min=0.0, max=1.0)


def _swing_fields(s):
    return {"seconds": s.seconds, "schedule": s.schedule, "start_angle": s.start_angle,
            "height": s.height, "mass": s.mass, "variation": s.variation, "seed": s.seed}


def _seesaw_fields(s):
    out = {"seconds": s.seconds, "extension": s.extension, "variation": s.variation, "seed": s.seed,
           "height_left": s.height_left, "mass_left": s.mass_left,
           "height_right": s.height_right, "mass_right": s.mass_right}
    if s.per_rider:
        out.update(extension_left=s.extension_left, extension_right=s.extension_right)
    return out


def _unicycle_fields(s):
    out = {"seconds": s.seconds, "max_speed": s.max_speed, "drive": s.drive,
           "height": s.height, "mass": s.mass, "seed": s.seed}
    key, value = {"POSITION": ("target_x", s.target_x), "VELOCITY": ("target_speed", s.target_speed),
                  "SCHEDULE": ("schedule", s.schedule)}[s.mode]
    out[key] = value
    return out


def _juggle_fields(s):
    out = {"seconds": s.seconds, "height": s.height, "mass": s.mass, "variation": s.variation, "seed": s.seed}
    out["pattern" if s.mode == "PATTERN" else "schedule"] = (
        s.pattern if s.mode == "PATTERN" else s.schedule)
    if s.use_dwell:
        out["dwell"] = s.dwell
    if s.use_flight:
        out["flight"] = s.flight
    return out


#: task -> the core's Settings fields from its PropertyGroup, as a plain dict (the core may run in another
#: process). Plain functions, not methods: bpy 4.2's module crashes at exit on a PropertyGroup with methods.
CORE_FIELDS = {"swing": _swing_fields, "seesaw": _seesaw_fields, "unicycle": _unicycle_fields,
               "juggle": _juggle_fields}


def core_fields(task, settings):
    return CORE_FIELDS[task](settings)


class ActiveMotionSettings(bpy.types.PropertyGroup):
    swing: PointerProperty(type=SwingSettings)
    seesaw: PointerProperty(type=SeesawSettings)
    unicycle: PointerProperty(type=UnicycleSettings)
    juggle: PointerProperty(type=JuggleSettings)


def register_scene():
    bpy.types.Scene.active_motion = PointerProperty(type=ActiveMotionSettings)


def unregister_scene():
    del bpy.types.Scene.active_motion


CLASSES = [SwingSettings, SeesawSettings, UnicycleSettings, JuggleSettings, ActiveMotionSettings]
