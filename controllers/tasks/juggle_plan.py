"""Trajectory pieces of the juggler: quintic hand paths and the balls' discrete ballistics.

The hand's path in each state is a quintic polynomial in Cartesian space, fixed by position, velocity and
acceleration at both ends (the paper's "desired position, velocity and acceleration").

The balls fly under MuJoCo's semi-implicit Euler step: v += g dt, then p += v dt. After a time tau that
puts the ball at p + v tau + g (tau^2 + dt tau) / 2, a g dt tau / 2 below the textbook parabola (1.4 mm
after 0.3 s at 1 ms, enough to make a velocity-matched catch bounce, measured_notes.md). Every prediction,
fit and throw here uses that discrete form, so a free ball follows it to round-off.
"""
import math

import numpy as np

G = np.array([0.0, 0.0, -9.81])
GZ = float(G[2])      # the same, a plain float: the per-tick ballistics below run on floats, not numpy scalars


class Quintic:
    """p(t) for t in [t0, t1]: a quintic in each coordinate; outside the interval it holds the end state."""

    def __init__(self, t0, t1, p0, v0, a0, p1, v1, a1):
        self.t0, self.t1 = float(t0), float(t1)
        T = max(self.t1 - self.t0, 1e-6)
        p0, v0, a0, p1, v1, a1 = (np.asarray(x, dtype=float) for x in (p0, v0, a0, p1, v1, a1))
        # per coordinate on plain floats: the same IEEE operations as on the arrays, a tenth of the calls
        high = [_high_terms(T, *x) for x in zip(*(v.tolist() for v in (p0, v0, a0, p1, v1, a1)))]
        self.c = np.array([p0, v0, 0.5 * a0, *zip(*high)])
        self.end = (p1, v1, a1)

    def at(self, t, order=0):
        """Position (order 0), velocity (1) or acceleration (2) at times `t` (scalar or array)."""
        if np.ndim(t) == 0:
            return self.state(t)[order]
        tau = np.clip(np.asarray(t, dtype=float) - self.t0, 0.0, self.t1 - self.t0)
        scalar = tau.ndim == 0
        tau = np.atleast_1d(tau)
        if order == 0:
            basis = np.vander(tau, 6, increasing=True)
        elif order == 1:
            basis = np.vander(tau, 5, increasing=True) * np.arange(1, 6)
            basis = np.column_stack([np.zeros(len(tau)), basis])
        else:
            basis = np.vander(tau, 4, increasing=True) * np.array([2, 6, 12, 20])
            basis = np.column_stack([np.zeros((len(tau), 2)), basis])
        out = basis @ self.c
        if order and np.any(np.asarray(t) > self.t1):
            out[np.atleast_1d(np.asarray(t)) > self.t1] = 0.0 if order == 2 else self.end[1]
        return out[0] if scalar else out

    def poly(self, t):
        """Positions at times `t` (array) on the polynomial itself, not held past the ends."""
        return np.vander(np.asarray(t, dtype=float) - self.t0, 6, increasing=True) @ self.c

    def state(self, t):
        """(position, velocity, acceleration) at one time `t`, from one product of the three bases.

        The powers of tau are formed as numpy's vander forms them (each the last times tau), so the
        values are those of at(t, order) on an array to the bit."""
        t = float(t)
        tau = min(max(t - self.t0, 0.0), self.t1 - self.t0)
        t2 = tau * tau
        t3 = t2 * tau
        t4 = t3 * tau
        basis = np.array([[1.0, tau, t2, t3, t4, t4 * tau],
                          [0.0, 1.0, tau * 2, t2 * 3, t3 * 4, t4 * 5],
                          [0.0, 0.0, 2.0, tau * 6, t2 * 12, t3 * 20]])
        p, v, a = basis @ self.c
        if t > self.t1:
            return p, self.end[1].copy(), np.zeros_like(a)
        return p, v, a


def _high_terms(T, p0, v0, a0, p1, v1, a1):
    """The quintic's t^3, t^4 and t^5 coefficients in one coordinate, on floats."""
    h = p1 - p0
    c3 = (20 * h - (8 * v1 + 12 * v0) * T - (3 * a0 - a1) * T * T) / (2 * T ** 3)
    c4 = (-30 * h + (14 * v1 + 16 * v0) * T + (3 * a0 - 2 * a1) * T * T) / (2 * T ** 4)
    c5 = (12 * h - 6 * (v1 + v0) * T + (a1 - a0) * T * T) / (2 * T ** 5)
    return c3, c4, c5


def flight(p, v, tau, dt):
    """The ball's position after `tau` seconds of free flight from position p and velocity v."""
    tau = np.asarray(tau, dtype=float)[..., None]
    return p + v * tau + 0.5 * G * (tau * tau + dt * tau)


def flight_velocity(v, tau):
    return v + G * np.asarray(tau, dtype=float)[..., None]


def descent_time(z0, vz, z, dt):
    """Seconds until a ball at height z0 rising at vz comes down through z (None if it never gets there)."""
    a, b, c = 0.5 * GZ, vz + 0.5 * GZ * dt, z0 - z
    disc = b * b - 4 * a * c
    if disc < 0:
        return None
    tau = (-b - math.sqrt(disc)) / (2 * a)
    return tau if tau > 0 else None


def flight_point(p, v, tau, dt):
    """flight() for one time, on plain floats (a list)."""
    drop = 0.5 * GZ * (tau * tau + dt * tau)
    return [p[0] + v[0] * tau, p[1] + v[1] * tau, p[2] + v[2] * tau + drop]


def flight_speed(v, tau):
    return [v[0], v[1], v[2] + GZ * tau]


def throw_velocity(p0, p1, duration, dt):
    """The release velocity that carries a ball from p0 to p1 in `duration` seconds of flight."""
    return (np.asarray(p1) - np.asarray(p0)) / duration - 0.5 * G * (duration + dt)


class ParabolaFit:
    """Position and velocity now from the ball's last few positions, least squares on the discrete flight.

    The samples are the ball's positions at the control ticks (every `spacing` s); with gravity known the
    model is linear in the unknown position and velocity, so the fit is one fixed matrix product.
    """

    def __init__(self, samples, spacing, dt):
        tau = -spacing * np.arange(samples)[::-1]
        self.drop = 0.5 * G * (tau * tau + dt * tau)[:, None]
        self.solver = np.linalg.pinv(np.column_stack([np.ones(samples), tau]))
        self.samples = samples

    def __call__(self, positions):
        """[[p], [v]] now (as lists) from `positions` (samples, 3), oldest first."""
        return (self.solver @ (positions - self.drop)).tolist()


class Chain:
    """Quintics end to end, used as one path (the meet that first gets under the ball, then rises to it)."""

    def __init__(self, *segs):
        self.segs = segs
        self.t0, self.t1 = segs[0].t0, segs[-1].t1
        self.end = segs[-1].end

    def _piece(self, t):
        for s in self.segs[:-1]:
            if t < s.t1:
                return s
        return self.segs[-1]

    def at(self, t, order=0):
        if np.ndim(t) == 0:
            return self._piece(float(t)).at(t, order)
        return self._piecewise(t, lambda s, ts: s.at(ts, order))

    def poly(self, t):
        return self._piecewise(t, lambda s, ts: s.poly(ts))

    def _piecewise(self, t, evaluate):
        """evaluate(segment, times) for each time on the segment that covers it."""
        t = np.asarray(t, dtype=float)
        out = evaluate(self.segs[-1], t)
        for s in reversed(self.segs[:-1]):
            early = t < s.t1
            if early.any():
                out[early] = evaluate(s, t[early])
        return out

    def state(self, t):
        return self._piece(float(t)).state(t)


class Axes:
    """One path across (x, y) and another in z, used as one path (the meet lines up under the ball before
    it rises or falls to it)."""

    def __init__(self, across, up):
        self.across, self.up = across, up
        self.t0, self.t1 = min(across.t0, up.t0), max(across.t1, up.t1)
        self.end = tuple(np.concatenate([a[:2], b[2:]]) for a, b in zip(across.end, up.end))

    def at(self, t, order=0):
        a, b = self.across.at(t, order), self.up.at(t, order)
        return np.concatenate([a[..., :2], b[..., 2:]], axis=-1)

    def poly(self, t):
        return np.concatenate([self.across.poly(t)[..., :2], self.up.poly(t)[..., 2:]], axis=-1)

    def state(self, t):
        return tuple(np.concatenate([a[:2], b[2:]]) for a, b in zip(self.across.state(t), self.up.state(t)))
