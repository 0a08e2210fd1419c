"""`render BLEND --frame N --out PNG`: a Cycles still on the CPU."""
import os
import re
import tempfile

from ..controllers.errors import InputError


def parse_size(text):
    m = re.fullmatch(r"\s*(\d+)\s*[xX]\s*(\d+)\s*", str(text))
    if not m or not (16 <= int(m.group(1)) <= 8192 and 16 <= int(m.group(2)) <= 8192):
        raise InputError("--size", text, "WIDTHxHEIGHT in pixels, each 16 to 8192, e.g. 960x540")
    return int(m.group(1)), int(m.group(2))


def render(blend, frame, out, samples, size):
    import bpy

    try:
        bpy.ops.wm.open_mainfile(filepath=blend)
    except RuntimeError as e:
        raise InputError("BLEND", blend, f"not a readable .blend file ({str(e).strip()[:120]})") from None
    scene = bpy.context.scene
    if scene.camera is None:
        raise InputError("BLEND", blend, "the scene has no camera to render from")
    if not scene.frame_start <= frame <= scene.frame_end:
        raise InputError("--frame", frame, f"a frame of the scene, {scene.frame_start} to {scene.frame_end}")
    scene.render.engine = "CYCLES"
    scene.cycles.device = "CPU"
    scene.cycles.samples = samples
    scene.cycles.use_denoising = False
    scene.render.resolution_x, scene.render.resolution_y = size
    scene.render.resolution_percentage = 100
    scene.render.image_settings.file_format = "PNG"
    scene.frame_set(frame)
    fd, tmp = tempfile.mkstemp(suffix=".png", dir=os.path.dirname(os.path.abspath(out)))
    os.close(fd)
    try:
        scene.render.filepath = tmp
        bpy.ops.render.render(write_still=True)
        os.replace(tmp, out)
    finally:
        if os.path.exists(tmp):
            os.unlink(tmp)
