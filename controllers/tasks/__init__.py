"""One module per task, each with its settings, its model builder and its controller."""
import importlib

TASKS = ("swing", "seesaw", "juggle", "unicycle")


def load(task):
    """The module of `task` (raises InputError for an unknown or not yet available task)."""
    from ..errors import InputError

    if task not in TASKS:
        raise InputError("TASK", task, f"choose one of {', '.join(TASKS)}")
    try:
        return importlib.import_module(f".{task}", __name__)
    except ModuleNotFoundError as e:
        if e.name and e.name.endswith(f"tasks.{task}"):
            raise InputError("TASK", task, "this task is not built yet; available: "
                             + ", ".join(available())) from None
        raise


def outcome(task, events, meta=None):
    """(summary, warnings) of a finished run from its events (and its meta), for the command line's done
    line and the operator's report: ("", []) for a task without an `outcome` of its own."""
    own = getattr(load(task), "outcome", None)
    return own(events, meta) if own else ("", [])


def runner(module, settings, trace_rate=200.0, frame_times=()):
    """The run of resolved `settings` for the task `module`: a Runner, or for a task that simulates before
    it knows its scenario (`scenario_steps`: the juggler's rehearsal) a staged.Staged, which makes those
    runs in steps too, so progress and Esc cover them."""
    from ..sim import Runner
    from ..staged import Staged

    steps = getattr(module, "scenario_steps", None)
    if steps is None:
        return Runner(module.scenario(settings), trace_rate, frame_times)
    return Staged(steps(settings), trace_rate, frame_times)


def available():
    import importlib.util

    return [t for t in TASKS if importlib.util.find_spec(f".{t}", __name__) is not None]
