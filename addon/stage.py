"""A simple stage for a baked task: a camera framing it from the side, a sun, a ground and a sky.

Added only where the scene has no camera yet, so a sample scene's own staging is kept.
"""
import bpy
from mathutils import Vector

from .rig import use_nodes

#: task: (the point looked at, camera distance, camera height, direction from the point to the camera).
#: The planar tasks move in x-z and are seen from the side; the juggler faces +x and is seen from the front
FRAMING = {"swing": ((0.0, 0.0, 1.35), 7.5, 1.6, (0, -1)), "seesaw": ((0.0, 0.0, 0.7), 7.0, 1.4, (0, -1)),
           "juggle": ((0.0, 0.0, 1.3), 4.0, 1.5, (1, 0)), "unicycle": ((2.5, 0.0, 0.9), 9.5, 1.3, (0, -1))}


def ensure(scene, task):
    if scene.camera is not None or any(o.type == "CAMERA" for o in scene.objects):
        return
    target, distance, height, (dx, dy) = FRAMING.get(task, ((0, 0, 1), 7.0, 1.5, (0, -1)))
    cam = bpy.data.objects.new("AM Camera", bpy.data.cameras.new("AM Camera"))
    cam.location = Vector((target[0] + dx * distance, target[1] + dy * distance, height))
    direction = Vector(target) - cam.location
    cam.rotation_euler = direction.to_track_quat("-Z", "Y").to_euler()
    cam.data.lens = 40
    scene.collection.objects.link(cam)
    scene.camera = cam
    sun = bpy.data.objects.new("AM Sun", bpy.data.lights.new("AM Sun", type="SUN"))
    sun.data.energy = 3.0
    sun.rotation_euler = (0.9, 0.2, -0.6)
    scene.collection.objects.link(sun)
    _ground(scene)
    _world(scene)


def _ground(scene):
    mesh = bpy.data.meshes.new("AM Ground")
    s = 12.0
    mesh.from_pydata([(-s, -s, 0), (s, -s, 0), (s, s, 0), (-s, s, 0)], [], [(0, 1, 2, 3)])
    mat = bpy.data.materials.new("AM Ground")
    mat.diffuse_color = (0.35, 0.45, 0.3, 1.0)
    use_nodes(mat)
    bsdf = mat.node_tree.nodes.get("Principled BSDF")
    if bsdf is not None:
        bsdf.inputs["Base Color"].default_value = mat.diffuse_color
    mesh.materials.append(mat)
    scene.collection.objects.link(bpy.data.objects.new("AM Ground", mesh))


def _world(scene):
    if scene.world is None:
        scene.world = bpy.data.worlds.new("AM Sky")
    use_nodes(scene.world)
    bg = scene.world.node_tree.nodes.get("Background")
    if bg is not None:
        bg.inputs["Color"].default_value = (0.55, 0.7, 0.9, 1.0)
        bg.inputs["Strength"].default_value = 0.8

