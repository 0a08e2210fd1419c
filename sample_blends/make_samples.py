"""Regenerate the sample scenes: `make samples` (or .venv/bin/python sample_blends/make_samples.py).

Each sample holds the stage for a task (camera framing it, sun, sky, ground, render settings) and no rig:
`bake TASK --scene sample_blends/TASK.blend --out out/TASK.blend` bakes the rig into a copy of it.
"""
import os
import sys

import bpy

from active_motion.addon import stage

HERE = os.path.dirname(os.path.abspath(__file__))


def make(task):
    bpy.ops.wm.read_factory_settings(use_empty=True)
    scene = bpy.context.scene
    scene.name = f"Active Motion {task.capitalize()}"
    stage.ensure(scene, task)
    scene.render.engine = "CYCLES"
    scene.cycles.device = "CPU"
    scene.cycles.samples = 32
    scene.render.resolution_x, scene.render.resolution_y = 960, 540
    path = os.path.join(HERE, f"{task}.blend")
    bpy.ops.wm.save_as_mainfile(filepath=path, compress=True)
    for leftover in (path + "1",):
        if os.path.exists(leftover):
            os.unlink(leftover)
    print(f"wrote {path}", file=sys.stderr)


if __name__ == "__main__":
    for task in sys.argv[1:] or ["swing", "seesaw", "juggle", "unicycle"]:
        make(task)
