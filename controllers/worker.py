"""Run a simulation in a separate Python process and hand back what a bake needs, as one .npz.

Blender on Windows can fail to `import mujoco` in its own process (google-deepmind/mujoco#2966). Then the
Blender side starts this worker with Blender's own Python and the extension's site-packages on the path:

    python -c "import <package>.controllers.worker as w; w.main()" < request.json

The request is JSON: {"task", "settings", "trace_rate", "frame_times", "out"}. Progress goes to stderr
as "simulating: N%" lines (after "rehearsing tempo K of M: N%" ones for a juggler choosing its tempo); the
exit status is the command line's (0, 2 bad input, 3 simulation failed).
"""
import dataclasses
import json
import sys

import numpy as np

from .errors import InputError, SimulationError


def rig_to_json(rig):
    return json.dumps(dataclasses.asdict(rig))


def rig_from_json(text):
    from .build import Rig, Shape

    d = json.loads(text)
    shapes = {body: [Shape(**{k: tuple(v) if isinstance(v, list) else v for k, v in s.items()}) for s in lst]
              for body, lst in d["shapes"].items()}
    curves = {k: tuple(v) for k, v in d["curves"].items()}
    return Rig(characters=d["characters"], props=d["props"], shapes=shapes, curves=curves)


def run(request, progress=None):
    """Simulate `request` and write its .npz; the same run as in-process, so the same bytes."""
    from . import tasks
    from .trace import trace_arrays, write_npz

    module = tasks.load(request["task"])
    settings = module.Settings(**request["settings"]).resolved()
    result = tasks.runner(module, settings, request["trace_rate"], request["frame_times"]).run(progress)
    arrays = {f"trace/{k}": v for k, v in trace_arrays(result).items()}
    arrays.update({"frames/xpos": result.frames.xpos[: result.frames.count],
                   "frames/xquat": result.frames.xquat[: result.frames.count],
                   "frames/times": result.frames.times[: result.frames.count],
                   "rig": np.array(rig_to_json(result.scenario.rig)),
                   "body_parents": np.array(result.body_parents),
                   "seconds": np.array(result.scenario.seconds)})
    write_npz(request["out"], arrays)


def main():
    def progress(fraction, stage="simulating"):
        print(f"{stage}: {int(fraction * 100)}%", file=sys.stderr, flush=True)

    try:
        run(json.load(sys.stdin), progress)
    except InputError as e:
        print(f"error: {e}", file=sys.stderr)
        sys.exit(2)
    except SimulationError as e:
        print(f"error: simulation failed: {e}", file=sys.stderr)
        sys.exit(3)
