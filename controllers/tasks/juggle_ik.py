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

    `side` is 0 for the left arm, 1 for the right. Written on coordinate arrays (one numpy call per
    component) because it runs on every planned trajectory.
    """
    p = np.asarray(palm, dtype=float).reshape(-1, 3)
    sx, sy, sz = geo.shoulder
    rx, ry, rz = p[:, 0] - sx, (-p[:, 1] if side == 0 else p[:, 1]) - sy, p[:, 2] - sz
    flat = np.sqrt(rx * rx + ry * ry)
    wx, wy, wz = rx - geo.palm_reach * rx / flat, ry - geo.palm_reach * ry / flat, rz - geo.palm_lift
    d = np.sqrt(wx * wx + wy * wy + wz * wz)
    nx, ny, nz = wx / d, wy / d, wz / d
    d = np.maximum(d, abs(geo.upper - geo.fore) + 1e-3)
    # out of reach the wrist stops short, but smoothly: a hard stop puts a kink in the joint path, whose
    # planned acceleration then saturates the shoulder (a hand that drops low after a pass)
    knee = _knee(geo)
    d = np.where(d > knee, knee + REACH_SOFT * np.tanh((d - knee) / REACH_SOFT), d)
    a = (d * d + geo.upper ** 2 - geo.fore ** 2) / (2 * d)
    rho = np.sqrt(np.maximum(geo.upper ** 2 - a * a, 0.0))
    # e: the unit vector normal to n in the vertical plane through n, pointing up
    ex, ey, ez = -nz * nx, -nz * ny, 1.0 - nz * nz
    en = np.sqrt(ex * ex + ey * ey + ez * ez)
    ex, ey, ez = ex / en, ey / en, ez / en
    # upper arm u (shoulder to elbow) and forearm f (elbow to wrist), both unit
    ux, uy, uz = (a * nx - rho * ex) / geo.upper, (a * ny - rho * ey) / geo.upper, (a * nz - rho * ez) / geo.upper
    fx, fy, fz = (d * nx - a * nx + rho * ex) / geo.fore, (d * ny - a * ny + rho * ey) / geo.fore, \
        (d * nz - a * nz + rho * ez) / geo.fore
    cos_e = np.clip(ux * fx + uy * fy + uz * fz, -1.0, 1.0)
    sin_e = np.sqrt(1.0 - cos_e * cos_e)
    q_elbow = np.arccos(cos_e)
    # the upper arm's frame: z = -u, x = f's part normal to u, y = z cross x
    xx, xy, xz = (fx - cos_e * ux) / sin_e, (fy - cos_e * uy) / sin_e, (fz - cos_e * uz) / sin_e
    zx, zy, zz = -ux, -uy, -uz
    yy = zz * xx - zx * xz
    # R = Ry(a) Rx(b) Rz(c) with a = -flex, b = -abd, c = rot (the right arm's axes -y, -x, +z)
    b = np.arcsin(np.clip(-zy, -1.0, 1.0))
    a_ = np.arctan2(zx, zz)
    c = np.arctan2(xy, yy)
    # forearm frame R_ua Ry(-q_elbow): its x and z axes' heights set the wrist angle that levels the palm
    q_wrist = np.arctan2(-sin_e * xz + cos_e * zz, cos_e * xz + sin_e * zz)
    return np.column_stack([-a_, -b, c, q_elbow, q_wrist])
