"""Rigid transforms in bulk (numpy only): MuJoCo quaternions to matrices and back, rigid inverses.

The bake turns every body's world frames at every frame into bone-local channels; doing it in arrays
instead of one call per frame keeps the bake close to the speed of writing the keys themselves.
"""
import numpy as np


def quat_to_mat(q):
    """(N, 4) unit quaternions (w, x, y, z) to (N, 3, 3) rotation matrices."""
    w, x, y, z = q[:, 0], q[:, 1], q[:, 2], q[:, 3]
    out = np.empty((len(q), 3, 3))
    out[:, 0, 0] = 1 - 2 * (y * y + z * z)
    out[:, 0, 1] = 2 * (x * y - w * z)
    out[:, 0, 2] = 2 * (x * z + w * y)
    out[:, 1, 0] = 2 * (x * y + w * z)
    out[:, 1, 1] = 1 - 2 * (x * x + z * z)
    out[:, 1, 2] = 2 * (y * z - w * x)
    out[:, 2, 0] = 2 * (x * z - w * y)
    out[:, 2, 1] = 2 * (y * z + w * x)
    out[:, 2, 2] = 1 - 2 * (x * x + y * y)
    return out


def mat_to_quat(m):
    """(N, 3, 3) rotation matrices to (N, 4) quaternions (w, x, y, z), by the largest-component method."""
    n = len(m)
    tr = m[:, 0, 0] + m[:, 1, 1] + m[:, 2, 2]
    cand = np.stack([tr, m[:, 0, 0], m[:, 1, 1], m[:, 2, 2]], axis=1)
    pick = np.argmax(cand, axis=1)
    q = np.empty((n, 4))
    for k in range(4):
        sel = pick == k
        if not sel.any():
            continue
        r = m[sel]
        if k == 0:
            s = np.sqrt(1.0 + tr[sel]) * 2
            q[sel] = np.stack([0.25 * s, (r[:, 2, 1] - r[:, 1, 2]) / s, (r[:, 0, 2] - r[:, 2, 0]) / s,
                               (r[:, 1, 0] - r[:, 0, 1]) / s], axis=1)
            continue
        i, j, l = k - 1, k % 3, (k + 1) % 3
        s = np.sqrt(1.0 + r[:, i, i] - r[:, j, j] - r[:, l, l]) * 2
        v = np.empty((len(r), 4))
        v[:, 0] = (r[:, l, j] - r[:, j, l]) / s
        v[:, 1 + i] = 0.25 * s
        v[:, 1 + j] = (r[:, j, i] + r[:, i, j]) / s
        v[:, 1 + l] = (r[:, l, i] + r[:, i, l]) / s
        q[sel] = v
    return q / np.linalg.norm(q, axis=1, keepdims=True)


def matrices(pos, quat):
    """(N, 4, 4) from positions (N, 3) and quaternions (N, 4)."""
    out = np.zeros((len(pos), 4, 4))
    out[:, :3, :3] = quat_to_mat(quat)
    out[:, :3, 3] = pos
    out[:, 3, 3] = 1.0
    return out


def rigid_inverse(m):
    """Inverse of rigid 4x4 transforms, (..., 4, 4)."""
    out = np.zeros_like(m)
    rt = np.swapaxes(m[..., :3, :3], -1, -2)
    out[..., :3, :3] = rt
    out[..., :3, 3] = -np.einsum("...ij,...j->...i", rt, m[..., :3, 3])
    out[..., 3, 3] = 1.0
    return out
