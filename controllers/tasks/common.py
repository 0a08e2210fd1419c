"""Checks every task's settings share (validated once, at the edge)."""
import math

from ..errors import InputError


def check_seconds(seconds):
    if not (isinstance(seconds, (int, float)) and math.isfinite(seconds) and 0 < seconds <= 3600):
        raise InputError("--seconds", seconds, "a clip length in seconds, 0 < S <= 3600")
    return float(seconds)


def check_range(option, value, lo, hi, what):
    """`value` must be a finite number in [lo, hi]; `what` says what it is (for the message)."""
    if not (isinstance(value, (int, float)) and math.isfinite(value) and lo <= value <= hi):
        raise InputError(option, value, f"{what}, from {lo:g} to {hi:g}")
    return float(value)
