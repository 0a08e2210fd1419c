"""Schedules of user commands, "name:seconds,name:seconds,...", parsed once at the edge."""
import math

from ..errors import InputError


def parse(text, commands, option="--schedule"):
    """[(command, seconds)] from `text`; each command in `commands`, each duration positive and finite."""
    allowed = f'use "{commands[0]}:20,{commands[-1]}:10,..." with commands {"/".join(commands)} and durations > 0 s'
    parts = [p.strip() for p in str(text).split(",")]
    if not text or not all(parts):
        raise InputError(option, text, allowed)
    out = []
    for part in parts:
        name, sep, dur = part.partition(":")
        name = name.strip()
        if not sep or name not in commands:
            raise InputError(option, text, f"{part!r} is not a command with a duration; {allowed}")
        try:
            seconds = float(dur)
        except ValueError:
            raise InputError(option, text, f"{part!r} has no number of seconds; {allowed}") from None
        if not (math.isfinite(seconds) and seconds > 0):
            raise InputError(option, text, f"{part!r} needs a duration > 0; {allowed}")
        out.append((name, seconds))
    return out


def command_at(schedule, t):
    """The command in force at time t (the last one holds after the schedule ends)."""
    end = 0.0
    for name, seconds in schedule:
        end += seconds
        if t < end - 1e-12:
            return name
    return schedule[-1][0]


class Commands:
    """`command_at` for times that only grow (a simulation's ticks): each look-up costs a comparison."""

    def __init__(self, schedule):
        self.schedule, self.index, end = schedule, 0, 0.0
        self.ends = []
        for _, seconds in schedule:
            end += seconds
            self.ends.append(end - 1e-12)

    def at(self, t):
        while self.index < len(self.ends) - 1 and t >= self.ends[self.index]:
            self.index += 1
        return self.schedule[self.index][0]


def to_text(schedule):
    return ",".join(f"{n}:{s:g}" for n, s in schedule)


def fitted(schedule, seconds):
    """The schedule as it runs in a clip of `seconds`: cut at the clip's end, or its last command held."""
    out, t = [], 0.0
    for name, dur in schedule:
        if t + dur >= seconds - 1e-9:
            out.append((name, seconds - t))
            return out
        out.append((name, dur))
        t += dur
    name, dur = out[-1]
    out[-1] = (name, dur + seconds - t)
    return out
