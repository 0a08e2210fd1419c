"""Simulate in a subprocess of Blender's own Python when `import mujoco` fails in Blender itself.

Blender on Windows is known to fail `import mujoco` in its process (google-deepmind/mujoco#2966). The
same core then runs in a child Python with Blender's `sys.path` (which holds the extension's
site-packages and so the bundled wheels); it writes one .npz that `RemoteResult` reads back with the
attributes a bake needs. `ACTIVE_MOTION_SUBPROCESS=1` forces this path (the tests use it).
"""
import json
import os
import subprocess
import sys
import tempfile
import threading
from types import SimpleNamespace

import numpy as np

from ..controllers.errors import InputError, SimulationError

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
PACKAGE = __package__.rpartition(".")[0]


def in_process_ok():
    """True when the simulation can run in this process (mujoco imports and nothing forces a child)."""
    if os.environ.get("ACTIVE_MOTION_SUBPROCESS") == "1":
        return False
    try:
        import mujoco  # noqa: F401
    except ImportError:
        return False
    return True


class SubprocessRunner:
    """The Runner's interface (advance, done, fraction, stage, result) over a child process."""

    def __init__(self, task, settings, trace_rate, frame_times, seconds):
        self.task, self.seconds = task, seconds
        self.scn = SimpleNamespace(seconds=seconds, task=task)
        fd, self.out = tempfile.mkstemp(suffix=".npz")
        os.close(fd)
        request = {"task": task, "settings": settings, "trace_rate": trace_rate,
                   "frame_times": list(frame_times), "out": self.out}
        env = dict(os.environ, PYTHONPATH=os.pathsep.join([os.path.dirname(ROOT), *sys.path]))
        code = f"import {os.path.basename(ROOT)}.controllers.worker as w; w.main()"
        self.proc = subprocess.Popen([sys.executable, "-c", code], stdin=subprocess.PIPE,
                                     stderr=subprocess.PIPE, text=True, env=env)
        self.proc.stdin.write(json.dumps(request))
        self.proc.stdin.close()
        self.fraction, self.errors = 0.0, []
        self.stage, self.stage_fraction = "simulating", 0.0   # the child's progress lines say (Staged)
        self._reader = threading.Thread(target=self._read, daemon=True)
        self._reader.start()

    def _read(self):
        for line in self.proc.stderr:
            stage, colon, pct = line.strip().partition(": ")
            if colon and (stage == "simulating" or stage.startswith("rehearsing ")):
                # a try of the rehearsal covers the clip and may be the bake, so it moves the bar too (Staged)
                self.stage, self.fraction = stage, float(pct.rstrip("%")) / 100.0
                if stage != "simulating":
                    self.stage_fraction = self.fraction
            elif line.strip():
                self.errors.append(line.strip())

    @property
    def done(self):
        return self.proc.poll() is not None

    def advance(self, events=None):
        """Wait for the child: to the end (events None), or a moment (the modal operator's tick)."""
        try:
            self.proc.wait(timeout=None if events is None else 0.005)
        except subprocess.TimeoutExpired:
            pass
        return self.fraction

    def run(self, progress=None):
        self.proc.wait()
        return self.result()

    def cancel(self):
        self.proc.kill()
        self.proc.wait()
        self._cleanup()

    def result(self):
        self.proc.wait()
        self._reader.join()
        try:
            message = next((e for e in reversed(self.errors) if "error:" in e), "; ".join(self.errors[-3:]))
            if self.proc.returncode == 2:
                raise InputError("settings", self.task, message.partition("error: ")[2] or message)
            if self.proc.returncode != 0:
                raise SimulationError(message or f"the simulation process exited {self.proc.returncode}")
            return RemoteResult(self.out)
        finally:
            self._cleanup()

    def _cleanup(self):
        if os.path.exists(self.out):
            os.unlink(self.out)


class RemoteResult:
    """What `sim.Result` offers a bake, read from the worker's .npz."""

    def __init__(self, path):
        from ..controllers.worker import rig_from_json

        with np.load(path, allow_pickle=False) as z:
            data = {k: z[k] for k in z.files}
        arrays = {k.split("/", 1)[1]: v for k, v in data.items() if k.startswith("trace/")}
        self.meta = json.loads(str(arrays.pop("meta")))
        self.mjcf = str(arrays.pop("mjcf"))
        self.events = json.loads(str(arrays.pop("events")))
        self.body_parents = [int(p) for p in data["body_parents"]]
        times = data["frames/times"]
        self.frames = SimpleNamespace(xpos=data["frames/xpos"], xquat=data["frames/xquat"], times=times,
                                      count=len(times))
        self.trace = SimpleNamespace(arrays=lambda: arrays)
        self.scenario = SimpleNamespace(task=self.meta["task"], rig=rig_from_json(str(data["rig"])),
                                        seconds=float(data["seconds"]))
