"""Rig building: one armature per character (one bone per MuJoCo body, named as the body, its head at the
body's origin), meshes of the model's shapes parented to their bones, and props as objects named after
their bodies; everything in one collection per task.
"""
import bpy
import numpy as np
from mathutils import Matrix

from . import shapes as shape_mesh

#: base colours by the shapes' material names; the juggling balls (juggle_model: ball_0 to ball_4, the next
#: ball taking the first's colour again) each have their own, so the eye can follow one through the pattern
MATERIALS = {"skin": (0.87, 0.62, 0.49), "wood": (0.45, 0.28, 0.14), "rope": (0.75, 0.72, 0.65),
             "cloth": (0.16, 0.32, 0.62), "metal": (0.6, 0.6, 0.65),
             "ball_0": (0.85, 0.12, 0.08), "ball_1": (0.95, 0.72, 0.05), "ball_2": (0.08, 0.32, 0.85),
             "ball_3": (0.12, 0.62, 0.18), "ball_4": (0.55, 0.18, 0.70)}


def bone_offset(rig, body):
    """The fixed rotation from a body's frame to its bone's frame: the bone's y along the body's long axis."""
    axis = rig.shapes[body][0].axis if rig.shapes.get(body) else (0.0, 0.0, 1.0)
    y = np.asarray(axis, dtype=float)
    y /= np.linalg.norm(y)
    x = np.cross(y, [0.0, 1.0, 0.0]) if abs(y[1]) < 0.9 else np.cross([0.0, 0.0, 1.0], y)
    x /= np.linalg.norm(x)
    return np.column_stack([x, y, np.cross(x, y)])


def bone_length(rig, body):
    sizes = [2 * s.size[-1] for s in rig.shapes.get(body, []) if s.kind in ("cone", "cylinder")]
    sizes += [2 * max(s.size) for s in rig.shapes.get(body, []) if s.kind == "ellipsoid"]
    return max(sizes) if sizes else 0.1


def material(name):
    mat = bpy.data.materials.get(f"AM {name}")
    if mat is None:
        mat = bpy.data.materials.new(f"AM {name}")
        mat.diffuse_color = (*MATERIALS.get(name, (0.7, 0.7, 0.7)), 1.0)
        use_nodes(mat)
        bsdf = mat.node_tree.nodes.get("Principled BSDF")
        if bsdf is not None:
            bsdf.inputs["Base Color"].default_value = mat.diffuse_color
            bsdf.inputs["Roughness"].default_value = 0.6
    return mat


def mesh_for(name, shape_list, transform):
    """A mesh of `shape_list` (body frame), vertices mapped by the 3x3 `transform`, one material a shape."""
    mesh = bpy.data.meshes.new(name)
    parts = [shape_mesh.shape_mesh(s) for s in shape_list]
    verts, faces = shape_mesh.merge(parts)
    mesh.from_pydata((verts @ transform.T).tolist(), [], faces)
    mats = []
    for s in shape_list:
        if s.material not in mats:
            mats.append(s.material)
            mesh.materials.append(material(s.material))
    index = [mats.index(s.material) for s, (_, f) in zip(shape_list, parts) for _ in f]
    mesh.polygons.foreach_set("material_index", index)
    mesh.update()
    return mesh


def collection_for(task, scene):
    name = f"Active Motion {task.capitalize()}"
    coll = bpy.data.collections.get(name)
    if coll is None:
        coll = bpy.data.collections.new(name)
    if coll.name not in scene.collection.children:
        scene.collection.children.link(coll)
    return coll


def clear(coll):
    """Remove what an earlier bake put in `coll`: objects, their meshes and armatures, their actions."""
    for ob in list(coll.objects):
        data, action = ob.data, ob.animation_data.action if ob.animation_data else None
        bpy.data.objects.remove(ob)
        if action is not None and action.users == 0:
            bpy.data.actions.remove(action)
        if data is not None and data.users == 0:
            (bpy.data.armatures if isinstance(data, bpy.types.Armature) else bpy.data.meshes).remove(data)


def build_armature(coll, name, rig, bones, parents, rest):
    """An armature with a bone per body in `bones`; `rest[body]` is the body's 4x4 world frame at rest."""
    arm = bpy.data.armatures.new(name)
    ob = bpy.data.objects.new(name, arm)
    coll.objects.link(ob)
    view_layer = bpy.context.view_layer
    view_layer.objects.active = ob
    bpy.ops.object.mode_set(mode="EDIT")
    for body in bones:
        eb = arm.edit_bones.new(body)
        eb.head, eb.tail = (0, 0, 0), (0, bone_length(rig, body), 0)
        eb.matrix = Matrix(rest_bone(rig, body, rest).tolist())
        if parents.get(body) in bones:
            eb.parent = arm.edit_bones[parents[body]]
    bpy.ops.object.mode_set(mode="OBJECT")
    for pb in ob.pose.bones:
        pb.rotation_mode = "QUATERNION"
    for body in bones:
        if rig.shapes.get(body):
            _bone_mesh(coll, ob, rig, body)
    return ob


def rest_bone(rig, body, rest):
    out = rest[body].copy()
    out[:3, :3] = rest[body][:3, :3] @ bone_offset(rig, body)
    return out


def _bone_mesh(coll, arm_ob, rig, body):
    c = bone_offset(rig, body)
    mesh = mesh_for(f"{arm_ob.name} {body}", rig.shapes[body], c.T)
    ob = bpy.data.objects.new(f"{arm_ob.name} {body}", mesh)
    coll.objects.link(ob)
    ob.parent = arm_ob
    ob.parent_type = "BONE"
    ob.parent_bone = body
    ob.matrix_parent_inverse = Matrix.Identity(4)
    ob.location = (0.0, -arm_ob.data.bones[body].length, 0.0)  # bone children sit at the bone's tail
    ob.hide_select = True


def build_prop(coll, rig, body):
    mesh = mesh_for(body, rig.shapes.get(body, []), np.eye(3)) if rig.shapes.get(body) else None
    ob = bpy.data.objects.new(body, mesh)
    coll.objects.link(ob)
    ob.rotation_mode = "QUATERNION"
    return ob


def use_nodes(idblock):
    """Blender before 5.0 needs node trees switched on; from 5.0 they always are (and the flag is deprecated)."""
    if bpy.app.version < (5, 0, 0):
        idblock.use_nodes = True
