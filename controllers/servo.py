"""Proportional-derivative servos, tau = kp (theta_d - theta) - kv theta_dot.

The servo arithmetic lives in MuJoCo's own position actuators (gain kp, bias -kp theta - kv theta_dot), so
the physics step evaluates it and Python only changes set points and gains when a state changes.
"""
import math
from dataclasses import dataclass


def gains(inertia, wn, zeta=1.0):
    """kp = I wn^2 and kv = 2 zeta sqrt(kp I), for a link of `inertia` kg m^2 about its joint."""
    if inertia <= 0 or wn <= 0 or zeta < 0:
        raise ValueError(f"gains need inertia > 0, wn > 0, zeta >= 0 (got {inertia}, {wn}, {zeta})")
    kp = inertia * wn ** 2
    return kp, 2.0 * zeta * math.sqrt(kp * inertia)


@dataclass(frozen=True)
class Gains:
    kp: float
    kv: float


class ServoBank:
    """The position actuators of a model, addressed by name: set points and gains written in place."""

    def __init__(self, model, data, names):
        self.model, self.data = model, data
        self.ids = {name: model.actuator(name).id for name in names}

    def set_gains(self, name, g):
        i = self.ids[name]
        self.model.actuator_gainprm[i, 0] = g.kp
        self.model.actuator_biasprm[i, 1] = -g.kp
        self.model.actuator_biasprm[i, 2] = -g.kv

    def set_point(self, name, theta):
        self.data.ctrl[self.ids[name]] = theta

    def apply(self, setpoints, gains_by_name=None):
        for name, theta in setpoints.items():
            self.set_point(name, theta)
        for name, g in (gains_by_name or {}).items():
            self.set_gains(name, g)
