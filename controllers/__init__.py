"""The bpy-free core of Active Motion: bodies, models, servos, state machines, the runner and the trace.

Only numpy and mujoco are imported here, never bpy, so everything below runs and tests without Blender.
"""
__version__ = "0.1.0"
