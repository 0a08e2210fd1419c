"""Seeded variation of the juggler's throws (`--variation`): no two throws alike, as no juggler's are.

The paper's juggler repeats each throw exactly, and its Discussion names that robot-like sameness as
something to move past. Here each throw aims at a point scattered about its planned catch, across and in
depth, and flies a little longer or shorter, drawn once per throw from the seeded generator. Nothing else
is told about it: the catching hand meets the ball where its fitted flight goes, phase correction brings
the next catch back to its phase, and collision avoidance sees the scattered flights. At variation 0 no
number is drawn, and the juggler is exactly the one without the option.
"""
import numpy as np

AIM_SPREAD = 0.01     # m: the standard deviation of the aim, across and in depth, at --variation 1
TIME_SPREAD = 0.005   # the standard deviation of a flight's relative length at --variation 1
CLIP = 2.0            # draws are kept within this many standard deviations (no wild throw)
KEEP = 64             # beats of draws remembered behind the newest


class Scatter:
    """The scatter of each beat's throw, drawn the first time the beat asks for it."""

    def __init__(self, rng, variation):
        self.rng, self.variation = rng, float(variation)
        self.drawn = {}

    def __call__(self, k):
        """(aim offset (m, 3), flight stretch) of the throw on beat k, or None at variation 0."""
        if self.variation <= 0.0:
            return None
        if k not in self.drawn:
            across, depth, length = np.clip(self.rng.normal(0.0, 1.0, 3), -CLIP, CLIP) * self.variation
            self.drawn[k] = (np.array([depth * AIM_SPREAD, across * AIM_SPREAD, 0.0]), 1.0 + length * TIME_SPREAD)
            for old in [j for j in self.drawn if j < k - KEEP]:
                del self.drawn[old]
        return self.drawn[k]
