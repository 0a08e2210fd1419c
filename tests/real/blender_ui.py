"""Helpers for the pilot: a windowed Blender with the driver in it, and the virtual screen (xdotool, import).

Runs inside the chroot's virtual screen (`real-blender x11 python3 tests/real/pilot.py ...`), with the
system Python 3.13 and no third-party packages.
"""
import json
import os
import signal
import subprocess
import time

DRIVER = os.path.join(os.path.dirname(os.path.abspath(__file__)), "driver.py")


class Failure(Exception):
    """A check failed; the message says what was expected and what was seen."""


def wait_until(what, probe, timeout, interval=0.05):
    """Call probe() until it returns something truthy; that value, or Failure after `timeout` seconds."""
    end = time.time() + timeout
    last = None
    while True:
        last = probe()
        if last:
            return last
        if time.time() > end:
            raise Failure(f"timed out after {timeout:g} s waiting for {what}")
        time.sleep(interval)


class Blender:
    """One windowed Blender with the driver, and the file protocol to ask it things."""

    def __init__(self, io, log, env, blend=None, geometry=(0, 0, 1600, 900), extra=()):
        self.io, self.log_path, self.n = io, log, 0
        os.makedirs(io, exist_ok=True)
        for name in os.listdir(io):
            os.unlink(os.path.join(io, name))
        cmd = ["blender", "-p", *map(str, geometry)]
        cmd += [blend] if blend else []
        cmd += ["--python", DRIVER, "--", "--io", io, *extra]
        self.log = open(log, "w")
        self.proc = subprocess.Popen(cmd, stdout=self.log, stderr=subprocess.STDOUT,
                                     env=dict(os.environ, **env), start_new_session=True)
        self.started = time.time()

    def alive(self):
        return self.proc.poll() is None

    def ask(self, op, timeout=30, **args):
        """Run one driver command; its result (Failure if the driver reports an error or never answers)."""
        self.n += 1
        cmd = os.path.join(self.io, f"cmd-{self.n:04d}.json")
        reply = os.path.join(self.io, f"reply-{self.n:04d}.json")
        with open(cmd + ".tmp", "w") as f:
            json.dump({"op": op, "args": args}, f)
        os.replace(cmd + ".tmp", cmd)

        def answered():
            if not self.alive():
                raise Failure(f"Blender exited (status {self.proc.returncode}) before answering {op!r}; "
                              f"log {self.log_path}:\n{self.tail()}")
            return os.path.exists(reply)

        wait_until(f"the driver to answer {op!r}", answered, timeout, interval=0.01)
        with open(reply) as f:
            data = json.load(f)
        if not data["ok"]:
            raise Failure(f"driver command {op!r} failed: {data['error']}\n{data.get('traceback', '')}")
        return data["result"]

    def wait_state(self, what, predicate, timeout):
        """Poll the driver's state until predicate(state) holds; that state."""
        return wait_until(what, lambda: (lambda s: s if predicate(s) else None)(self.ask("state")), timeout)

    def tail(self, n=30):
        self.log.flush()
        try:
            with open(self.log_path, errors="replace") as f:
                return "".join(f.readlines()[-n:])
        except OSError:
            return ""

    def wait_exit(self, timeout):
        try:
            return self.proc.wait(timeout)
        except subprocess.TimeoutExpired:
            raise Failure(f"Blender did not quit within {timeout:g} s") from None

    def kill(self):
        """End this Blender (only the process group this object started)."""
        if self.alive():
            os.killpg(self.proc.pid, signal.SIGTERM)
            try:
                self.proc.wait(10)
            except subprocess.TimeoutExpired:
                os.killpg(self.proc.pid, signal.SIGKILL)
                self.proc.wait()
        self.log.close()


class Screen:
    """The virtual X screen: pointer, keys and screenshots, in Blender's window coordinates.

    Blender's regions are given with the origin at the window's bottom left; X puts it at the top left.
    """

    def __init__(self, window):
        self.win = window  # the driver's {"x", "y", "width", "height"} of Blender's window
        self.origin = self._window_origin()

    @staticmethod
    def _window_origin():
        """Where X put Blender's window (no window manager: normally 0,0)."""
        out = subprocess.run(["xdotool", "search", "--onlyvisible", "--name", "Blender", "getwindowgeometry"],
                             capture_output=True, text=True).stdout
        for line in out.splitlines():
            line = line.strip()
            if line.startswith("Position:"):
                x, y = line.split()[1].split(",")
                return int(x), int(y)
        return 0, 0

    def to_x(self, x, y):
        """Blender window coordinates (origin bottom left) to X screen coordinates (origin top left)."""
        return int(round(self.origin[0] + x)), int(round(self.origin[1] + self.win["height"] - y))

    def move(self, x, y):
        sx, sy = self.to_x(x, y)
        subprocess.run(["xdotool", "mousemove", str(sx), str(sy)], check=True)

    def click(self, x, y):
        sx, sy = self.to_x(x, y)
        subprocess.run(["xdotool", "mousemove", str(sx), str(sy), "click", "1"], check=True)

    def wheel(self, x, y, down=True, clicks=1):
        """Mouse wheel over (x, y): X buttons 5 (down) and 4 (up)."""
        sx, sy = self.to_x(x, y)
        subprocess.run(["xdotool", "mousemove", str(sx), str(sy), "click", "--repeat", str(clicks),
                        "--delay", "30", "5" if down else "4"], check=True)

    def key(self, keys, x, y):
        """Keys go to the window under the pointer (there is no window manager to give focus)."""
        sx, sy = self.to_x(x, y)
        subprocess.run(["xdotool", "mousemove", str(sx), str(sy), "key", "--clearmodifiers", keys], check=True)

    @staticmethod
    def shot(path, crop=None):
        """A screenshot of the whole screen; crop = (x, y, width, height) in X screen coordinates."""
        os.makedirs(os.path.dirname(path), exist_ok=True)
        cmd = ["import", "-window", "root"]
        if crop:
            x, y, w, h = crop
            cmd += ["-crop", f"{w}x{h}+{x}+{y}", "+repage"]
        subprocess.run(cmd + [path], check=True)
        return path

    def region_box(self, r, pad=0):
        """X screen box (x, y, width, height) of a region given in Blender window coordinates."""
        sx, sy = self.to_x(r["x"], r["y"] + r["height"])
        return (max(0, sx - pad), max(0, sy - pad), r["width"] + 2 * pad, r["height"] + 2 * pad)


def stack(parts, path):
    """Paste screenshots [(png, y_offset)] of one scrolled region into one tall image at `path`."""
    height = max(off + int(subprocess.run(["identify", "-format", "%h", png], capture_output=True, text=True,
                                          check=True).stdout) for png, off in parts)
    width = subprocess.run(["identify", "-format", "%w", parts[0][0]], capture_output=True, text=True,
                           check=True).stdout
    cmd = ["convert", "-size", f"{width}x{height}", "xc:black"]
    for png, off in parts:
        cmd += [png, "-geometry", f"+0+{off}", "-composite"]
    subprocess.run(cmd + [path], check=True)
    return path


def mean_abs_diff(a, b):
    """How different two same-sized images are (ImageMagick's mean absolute error, 0..1)."""
    out = subprocess.run(["compare", "-metric", "MAE", a, b, "null:"], capture_output=True, text=True)
    text = (out.stderr or out.stdout).strip()
    try:
        return float(text.split("(")[1].rstrip(")"))
    except (IndexError, ValueError):
        raise Failure(f"could not compare {a} and {b}: {text}") from None
