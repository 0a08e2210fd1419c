"""Mesh data (vertices, faces) for the paper's shapes: cylinders, truncated cones, ellipsoids, boxes.

Plain numpy, no bpy: the rig builder turns these into Blender meshes.
"""
import numpy as np

SEGMENTS = 16


def _frame(axis):
    """Rotation whose third column is `axis`."""
    z = np.asarray(axis, dtype=float)
    z = z / np.linalg.norm(z)
    x = np.cross([0.0, 1.0, 0.0], z) if abs(z[1]) < 0.9 else np.cross(z, [1.0, 0.0, 0.0])
    x /= np.linalg.norm(x)
    return np.column_stack([x, np.cross(z, x), z])


def cone(r0, r1, half, n=SEGMENTS):
    """A truncated cone along z from -half (radius r0) to +half (radius r1); r0 == r1 is a cylinder."""
    a = np.linspace(0, 2 * np.pi, n, endpoint=False)
    ring = np.column_stack([np.cos(a), np.sin(a)])
    verts = np.vstack([np.column_stack([ring * r0, np.full(n, -half)]),
                       np.column_stack([ring * r1, np.full(n, half)])])
    sides = [(i, (i + 1) % n, n + (i + 1) % n, n + i) for i in range(n)]
    caps = [tuple(range(n - 1, -1, -1)), tuple(range(n, 2 * n))]
    return verts, sides + caps


def ellipsoid(rx, ry, rz, n=SEGMENTS):
    rings = n // 2
    verts = [(0.0, 0.0, -rz)]
    for i in range(1, rings):
        th = np.pi * i / rings - np.pi / 2
        for j in range(n):
            ph = 2 * np.pi * j / n
            verts.append((rx * np.cos(th) * np.cos(ph), ry * np.cos(th) * np.sin(ph), rz * np.sin(th)))
    verts.append((0.0, 0.0, rz))
    top = len(verts) - 1
    faces = [(0, 1 + (j + 1) % n, 1 + j) for j in range(n)]
    for i in range(rings - 2):
        a, b = 1 + i * n, 1 + (i + 1) * n
        faces += [(a + j, a + (j + 1) % n, b + (j + 1) % n, b + j) for j in range(n)]
    last = 1 + (rings - 2) * n
    faces += [(last + j, last + (j + 1) % n, top) for j in range(n)]
    return np.array(verts), faces


def box(sx, sy, sz):
    corners = np.array([[x, y, z] for x in (-sx, sx) for y in (-sy, sy) for z in (-sz, sz)])
    faces = [(0, 1, 3, 2), (4, 6, 7, 5), (0, 4, 5, 1), (2, 3, 7, 6), (0, 2, 6, 4), (1, 5, 7, 3)]
    return corners, faces


def shape_mesh(shape):
    """(vertices in the body frame, faces) for a core `Shape`."""
    kind, size = shape.kind, shape.size
    if kind == "cylinder":
        verts, faces = cone(size[0], size[0], size[1])
        verts = verts @ _frame(shape.axis).T
    elif kind == "cone":
        verts, faces = cone(size[0], size[1], size[2])
        verts = verts @ _frame(shape.axis).T
    elif kind == "ellipsoid":
        verts, faces = ellipsoid(*size)
    elif kind == "sphere":
        verts, faces = ellipsoid(size[0], size[0], size[0])
    else:
        verts, faces = box(*size)
    return verts + np.asarray(shape.pos), faces


def merge(meshes):
    verts, faces, offset = [], [], 0
    for v, f in meshes:
        verts.append(v)
        faces += [tuple(i + offset for i in face) for face in f]
        offset += len(v)
    return (np.vstack(verts) if verts else np.zeros((0, 3))), faces
