"""The command line, shared by `python -m active_motion` and `blender -b -c active_motion`.

    bake TASK [options]                       simulate, then write --trace and/or --out
    render BLEND --frame N --out PNG          a Cycles (CPU) still of a baked scene

Exit 0 when done, 2 for bad input (an `error:` line naming the option, the value and what is allowed;
nothing written), 3 when the simulation failed (nothing written). bpy is imported only when --out or
`render` needs it.
"""
import argparse
import math
import os
import sys

from ..controllers import tasks
from ..controllers.errors import InputError, SimulationError


class ArgumentParser(argparse.ArgumentParser):
    def error(self, message):
        self.print_usage(sys.stderr)
        print(f"{self.prog}: error: {message}", file=sys.stderr)
        raise SystemExit(2)


def _number(kind):
    def parse(text):
        try:
            value = kind(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"{text!r} is not a {kind.__name__}") from None
        return value
    return parse


def build_parser():
    ap = ArgumentParser(prog="active_motion", description="Active Motion: physically simulated characters.")
    verbs = ap.add_subparsers(dest="verb", required=True, parser_class=ArgumentParser)
    bake = verbs.add_parser("bake", help="simulate a task and bake it")
    by_task = bake.add_subparsers(dest="task", required=True, metavar="TASK", parser_class=ArgumentParser)
    for name in tasks.available():
        module = tasks.load(name)
        p = by_task.add_parser(name, help=(module.__doc__ or "").splitlines()[0])
        _common(p, module)
        for flag, field, kind, text in module.OPTIONS:
            p.add_argument(flag, dest=field, type=_number(kind) if kind in (int, float) else kind,
                           default=argparse.SUPPRESS, help=text)
    render = verbs.add_parser("render", help="render one frame of a baked scene with Cycles on the CPU")
    render.add_argument("blend")
    render.add_argument("--frame", type=_number(int), required=True)
    render.add_argument("--out", required=True, help="the PNG to write")
    render.add_argument("--samples", type=_number(int), default=32, help="Cycles samples (1..4096)")
    render.add_argument("--size", default="960x540", help="WIDTHxHEIGHT in pixels")
    return ap


def _common(p, module):
    p.add_argument("--seconds", type=_number(float), default=argparse.SUPPRESS,
                   help="clip length in simulated seconds, 0 < S <= 3600")
    p.add_argument("--fps", type=_number(float), default=24.0, help="frames per second of the baked action")
    p.add_argument("--seed", type=_number(int), default=0, help="seed for every random choice")
    p.add_argument("--out", help="save the baked scene to this .blend")
    p.add_argument("--scene", help="bake into a copy of this .blend (a sample scene) instead of an empty one")
    p.add_argument("--trace", help="write the trace (numpy .npz) here")
    p.add_argument("--trace-rate", type=_number(float), default=200.0, help="trace samples per second")


def main(argv=None):
    args = build_parser().parse_args(sys.argv[1:] if argv is None else argv)
    try:
        if args.verb == "bake":
            return bake(args)
        return render(args)
    except InputError as e:
        print(f"active_motion: error: {e}", file=sys.stderr)
        return 2
    except SimulationError as e:
        print(f"active_motion: error: simulation failed: {e}", file=sys.stderr)
        return 3


def settings_from(args, module):
    fields = {f for _, f, _, _ in module.OPTIONS} | {"seconds"}
    given = {k: v for k, v in vars(args).items() if k in fields}
    return module.Settings(seed=args.seed, **given)


def check_outputs(args):
    from ..controllers.trace import check_writable

    if not (math.isfinite(args.fps) and 0 < args.fps <= 1000):
        raise InputError("--fps", args.fps, "frames per second, 0 < F <= 1000")
    if args.trace:
        if not args.trace.endswith(".npz"):
            raise InputError("--trace", args.trace, "the trace is a numpy .npz file; end the path with .npz")
        check_writable(args.trace, "--trace")
    if args.out:
        if not args.out.endswith(".blend"):
            raise InputError("--out", args.out, "the scene is a .blend file; end the path with .blend")
        check_writable(args.out, "--out")
        _need_bpy("--out")
    if args.scene and not args.out:
        raise InputError("--scene", args.scene, "a scene to bake into needs --out to save the result")
    if args.scene and not (os.path.isfile(args.scene) and args.scene.endswith(".blend")):
        raise InputError("--scene", args.scene, "an existing .blend file")


def _need_bpy(option):
    try:
        import bpy  # noqa: F401
    except ImportError:
        raise InputError(option, "bpy", "this needs Blender's Python module (pip install bpy, or run inside "
                                        "Blender: blender -b -c active_motion ...)") from None


def _progress(fraction, stage="simulating"):
    """A line on stderr per percent of the stage now running: "simulating: N%", and before it, for a
    juggler rehearsing its tempo, "rehearsing tempo K of M: N%" (at a timing given, "rehearsing try K of 4";
    for a schedule, "rehearsing try K of M")."""
    line = f"{stage}: {int(fraction * 100)}%"
    if line != getattr(_progress, "last", None):
        _progress.last = line
        print(line, file=sys.stderr, flush=True)


def bake(args):
    from ..controllers.trace import trace_arrays, write_npz

    module = tasks.load(args.task)
    settings = settings_from(args, module).resolved()
    check_outputs(args)
    frame_times = frame_times_for(settings.seconds, args.fps) if args.out else ()
    result = tasks.runner(module, settings, args.trace_rate, frame_times).run(_progress)
    scenario = result.scenario
    if args.out:
        from . import bake as blender_bake

        blender_bake.bake_to_file(result, args.out, args.fps, args.scene)
    if args.trace:
        write_npz(args.trace, trace_arrays(result))
    summary, warnings = tasks.outcome(args.task, result.events, result.meta)
    print(f"done: {args.task}, {scenario.seconds:g} s" + (f", {summary}" if summary else "")
          + (f", scene {args.out}" if args.out else "") + (f", trace {args.trace}" if args.trace else ""),
          file=sys.stderr)
    for warning in warnings:
        print(f"warning: {warning}", file=sys.stderr)
    return 0


def frame_times_for(seconds, fps):
    n = int(math.floor(seconds * fps + 1e-9)) + 1
    return [f / fps for f in range(n)]


def render(args):
    from . import render as blender_render

    if not os.path.isfile(args.blend):
        raise InputError("BLEND", args.blend, "no such .blend file")
    if not args.out.endswith(".png"):
        raise InputError("--out", args.out, "the picture is a .png file; end the path with .png")
    from ..controllers.trace import check_writable

    check_writable(args.out, "--out")
    if not 1 <= args.samples <= 4096:
        raise InputError("--samples", args.samples, "Cycles samples from 1 to 4096")
    size = blender_render.parse_size(args.size)
    _need_bpy("render")
    blender_render.render(args.blend, args.frame, args.out, args.samples, size)
    print(f"done: {args.out}", file=sys.stderr)
    return 0
