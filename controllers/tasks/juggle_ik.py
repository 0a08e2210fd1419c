"""Analytic inverse kinematics of the juggler's arm: palm centre in the world to five joint angles.

The palm is kept level (facing up) and pointing away from the shoulder, and the elbow hangs in the
vertical plane through shoulder and wrist, below the shoulder-wrist line. With that choice of the arm's
swivel the elbow axis is horizontal, so the wrist can level the palm exactly and the wrist sits a fixed
distance behind the palm centre along the shoulder's azimuth: every step is closed form, and one numpy
pass solves a whole planned trajectory at once. The left arm mirrors the right (its joint axes are the
mirror images), so a left target is solved as the right one with y negated.
"""
import numpy as np

#: keep the elbow at least this bent (rad): a straight arm has no elbow plane
MIN_BEND = 0.15
REACH_SOFT = 0.03     # m below full reach where the wrist starts to fall short of its target
Z = np.array([0.0, 0.0, 1.0])


def lowest(geo, x, y, side):
    """The lowest palm centre height at (x, y) with the arm still bent: the wrist at the distance from the
    shoulder where `solve` starts to fall short (the soft reach). Lower down the arm is nearly straight, and
    pushing up from there the elbow swings the palm forward or back before it rises."""
    sx, sy, sz = geo.shoulder
    rx, ry = x - sx, (-y if side == 0 else y) - sy
    flat = np.hypot(rx, ry) - geo.palm_reach
    knee = _knee(geo)
    return sz + geo.palm_lift - np.sqrt(max(knee * knee - flat * flat, 0.0))


def _knee(geo):
    """The shoulder-to-wrist distance where the wrist starts to fall short of its target (REACH_SOFT)."""
    return (geo.upper + geo.fore) * np.cos(0.5 * MIN_BEND) - REACH_SOFT


def solve(geo, palm, side):
    """Joint angles (N, 5): shoulder flex, abduction, rotation, elbow, wrist, for palm centres (N, 3).

    `side` is 0 for the left arm, 1 for the right. Written on (3, N) coordinate arrays, a vector's three
    components in one numpy call, because it runs on every planned trajectory: each component goes through
    the same IEEE operations, in the same order, as written out one coordinate at a time.
    """
    p = np.array(np.asarray(palm, dtype=float).reshape(-1, 3).T, order="C")   # a copy, mirrored in place
    if side == 0:
        p[1] = -p[1]
    r = p - np.asarray(geo.shoulder, dtype=float)[:, None]
    rr = r * r
    flat = np.sqrt(rr[0] + rr[1])
    w = np.empty_like(r)
    w[:2] = r[:2] - geo.palm_reach * r[:2] / flat
    w[2] = r[2] - geo.palm_lift
    ww = w * w
    d = np.sqrt(ww[0] + ww[1] + ww[2])
    n = w / d
    d = np.maximum(d, abs(geo.upper - geo.fore) + 1e-3)
    # out of reach the wrist stops short, but smoothly: a hard stop puts a kink in the joint path, whose
    # planned acceleration then saturates the shoulder (a hand that drops low after a pass)
    knee = _knee(geo)
    d = np.where(d > knee, knee + REACH_SOFT * np.tanh((d - knee) / REACH_SOFT), d)
    a = (d * d + geo.upper ** 2 - geo.fore ** 2) / (2 * d)
    rho = np.sqrt(np.maximum(geo.upper ** 2 - a * a, 0.0))
    # e: the unit vector normal to n in the vertical plane through n, pointing up
    e = np.empty_like(n)
    e[:2] = -n[2] * n[:2]
    e[2] = 1.0 - n[2] * n[2]
    ee = e * e
    e /= np.sqrt(ee[0] + ee[1] + ee[2])
    # upper arm u (shoulder to elbow) and forearm f (elbow to wrist), both unit
    an, re = a * n, rho * e
    u = (an - re) / geo.upper
    f = (d * n - an + re) / geo.fore
    uf = u * f
    cos_e = np.clip(uf[0] + uf[1] + uf[2], -1.0, 1.0)
    sin_e = np.sqrt(1.0 - cos_e * cos_e)
    q_elbow = np.arccos(cos_e)
    # the upper arm's frame: z = -u, x = f's part normal to u, y = z cross x
    x = (f - cos_e * u) / sin_e
    z = -u
    yy = z[2] * x[0] - z[0] * x[2]
    # R = Ry(a) Rx(b) Rz(c) with a = -flex, b = -abd, c = rot (the right arm's axes -y, -x, +z)
    out = np.empty((len(cos_e), 5))
    out[:, 0] = -np.arctan2(z[0], z[2])
    out[:, 1] = -np.arcsin(np.clip(-z[1], -1.0, 1.0))
    out[:, 2] = np.arctan2(x[1], yy)
    out[:, 3] = q_elbow
    # forearm frame R_ua Ry(-q_elbow): its x and z axes' heights set the wrist angle that levels the palm
    out[:, 4] = np.arctan2(-sin_e * x[2] + cos_e * z[2], cos_e * x[2] + sin_e * z[2])
    return out
