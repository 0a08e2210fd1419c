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


def outcome(task, events):
    """(summary, warnings) of a finished run from its events, for the command line's done line and the
    operator's report: ("", []) for a task without an `outcome` of its own."""
    own = getattr(load(task), "outcome", None)
    return own(events) if own else ("", [])


def available():
    import importlib.util

    return [t for t in TASKS if importlib.util.find_spec(f".{t}", __name__) is not None]
