"""Render a rainstain `dirt.glb` in Blender with a material driven by its dirt masks.

Run headless with Blender's Python module (`pip install bpy`, Python 3.11, Blender 5):

    python3.11 examples/blender/render_dirt.py OUT_DIR/dirt.glb docs/blender_facade.png

or inside Blender: `blender -b -P examples/blender/render_dirt.py -- OUT_DIR/dirt.glb out.png`.

What it does, as an artist would set it up by hand:
1. imports the `.glb` (every object on its own topology, its UVs, smooth normals);
2. reads the masks the file embeds: each material names them in
   `extras.rainstain_masks` (`{"<channel>": <texture index>}`) and their full scales in
   `extras.rainstain_mask_full_scale_kg_m2`; the linear 16-bit masks are loaded as Non-Color
   data (mask = kg/m2 / full scale, as `<object>_masks.json` says too);
3. replaces each material by a Principled BSDF whose base colour and roughness mix from a clean
   surface to dark dirt by the `insoluble` mask, through the same logarithmic response as the
   built-in renderer (`factor = ln(1 + a / v) / ln(1 + S / v)` for a density `a`, the mask's
   full scale `S` from the file (or `<object>_masks.json` beside it), and `--visible-kg-m2 v`), so the
   streaks of a few g/m2 under sills show next to the sills' dust; then to a warm stain by the
   `soluble` mask;
4. frames the objects with a camera, a sun and a sky, and renders with Cycles on the CPU.
"""

import argparse
import json
import math
import os
import struct
import sys
import tempfile

import bpy
from mathutils import Vector

# Colours are linear RGB. Clean render, grey dust, dark soot-like streaks.
CLEAN = (0.55, 0.50, 0.43)
DIRTY = {"insoluble": (0.10, 0.09, 0.08), "soluble": (0.20, 0.12, 0.06)}
ROUGH = {"clean": 0.55, "insoluble": 0.95, "soluble": 0.75}
# How strongly each mask darkens: factor = clamp(gain * mask). The masks are normalised to the
# channel's full scale, so a gain above 1 saturates the thickest dirt.
GAIN = {"insoluble": 1.4, "soluble": 2.0}
# Full scale assumed when no `<object>_masks.json` lies beside the file, kg/m2.
DEFAULT_FULL_SCALE_KG_M2 = 0.1


def parse_args():
    argv = sys.argv[sys.argv.index("--") + 1 :] if "--" in sys.argv else sys.argv[1:]
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("glb", help="dirt.glb written by `rainstain run`")
    p.add_argument("png", help="the render to write")
    p.add_argument("--samples", type=int, default=32)
    p.add_argument("--size", type=int, nargs=2, default=(960, 720), metavar=("W", "H"))
    p.add_argument("--view", choices=("three_quarter", "front"), default="three_quarter")
    p.add_argument(
        "--visible-kg-m2",
        type=float,
        default=5e-4,
        help="insoluble density from which dirt shows (the log response's v; default 5e-4, "
        "1 %% of the default scenes' dust on an up face, as the built-in renderer)",
    )
    return p.parse_args(argv)


def glb_masks(path):
    """{material name: {channel: (PNG bytes, full scale kg/m2 or None)}} from the GLB's JSON
    and binary chunks."""
    with open(path, "rb") as f:
        data = f.read()
    magic, _version, _length = struct.unpack_from("<4sII", data, 0)
    if magic != b"glTF":
        sys.exit(f"{path}: not a binary glTF file")
    off, doc, blob = 12, None, b""
    while off < len(data):
        size, kind = struct.unpack_from("<I4s", data, off)
        chunk = data[off + 8 : off + 8 + size]
        if kind == b"JSON":
            doc = json.loads(chunk)
        elif kind == b"BIN\0":
            blob = chunk
        off += 8 + size
    out = {}
    for mat in doc.get("materials", []):
        extras = mat.get("extras", {})
        scales = extras.get("rainstain_mask_full_scale_kg_m2", {})
        for channel, tex in extras.get("rainstain_masks", {}).items():
            view = doc["bufferViews"][doc["images"][doc["textures"][tex]["source"]]["bufferView"]]
            start = view.get("byteOffset", 0)
            png = blob[start : start + view["byteLength"]]
            out.setdefault(mat["name"], {})[channel] = (png, scales.get(channel))
    return out


def load_mask(name, png_bytes, tmp):
    path = os.path.join(tmp, name.replace(" ", "_") + ".png")
    with open(path, "wb") as f:
        f.write(png_bytes)
    img = bpy.data.images.load(path)
    img.colorspace_settings.name = "Non-Color"  # linear data, not a colour
    img.pack()  # keep it in the .blend if one is saved
    return img


def full_scale_kg_m2(glb, material, channel):
    """The mask's full scale from `<object>_masks.json` beside the file, for a GLB that does
    not carry it (the material is named `<object> dirt`; the default if absent)."""
    name = material[: -len(" dirt")] if material.endswith(" dirt") else material
    path = os.path.join(os.path.dirname(os.path.abspath(glb)), f"{name}_masks.json")
    try:
        with open(path) as f:
            return float(json.load(f)["channels"][channel]["full_scale_kg_m2"])
    except (OSError, KeyError, ValueError):
        return DEFAULT_FULL_SCALE_KG_M2


def log_response(nt, mask_out, k):
    """Node chain ln(1 + k * mask) / ln(1 + k): the mask in 0..1 to a factor in 0..1."""
    scaled = nt.nodes.new("ShaderNodeMath")
    scaled.operation = "MULTIPLY_ADD"
    nt.links.new(mask_out, scaled.inputs[0])
    scaled.inputs[1].default_value = k
    scaled.inputs[2].default_value = 1.0
    log = nt.nodes.new("ShaderNodeMath")
    log.operation = "LOGARITHM"
    nt.links.new(scaled.outputs[0], log.inputs[0])
    log.inputs[1].default_value = math.e
    norm = nt.nodes.new("ShaderNodeMath")
    norm.operation = "DIVIDE"
    nt.links.new(log.outputs[0], norm.inputs[0])
    norm.inputs[1].default_value = math.log1p(k)
    return norm.outputs[0]


def dirt_material(mat, masks, tmp, glb, visible_kg_m2):
    """Rebuilds `mat` as clean -> dirt -> stain, each mixed by its mask."""
    mat.use_nodes = True
    nt = mat.node_tree
    nt.nodes.clear()
    out = nt.nodes.new("ShaderNodeOutputMaterial")
    bsdf = nt.nodes.new("ShaderNodeBsdfPrincipled")
    nt.links.new(bsdf.outputs["BSDF"], out.inputs["Surface"])
    colour = nt.nodes.new("ShaderNodeRGB")
    colour.outputs[0].default_value = (*CLEAN, 1.0)
    colour_out = colour.outputs[0]
    rough = nt.nodes.new("ShaderNodeValue")
    rough.outputs[0].default_value = ROUGH["clean"]
    rough_out = rough.outputs[0]
    for channel in ("insoluble", "soluble"):
        if channel not in masks:
            continue
        png, scale = masks[channel]
        tex = nt.nodes.new("ShaderNodeTexImage")
        tex.image = load_mask(f"{mat.name} {channel}", png, tmp)
        tex.interpolation = "Cubic"
        mask_out = tex.outputs["Color"]
        if channel == "insoluble":
            if scale is None:
                scale = full_scale_kg_m2(glb, mat.name, channel)
            print(f"{mat.name}: {channel} mask full scale {scale} kg/m2")
            k = scale / max(visible_kg_m2, 1e-12)
            mask_out = log_response(nt, mask_out, k)
        gain = nt.nodes.new("ShaderNodeMath")
        gain.operation = "MULTIPLY"
        gain.use_clamp = True
        gain.inputs[1].default_value = GAIN[channel]
        nt.links.new(mask_out, gain.inputs[0])
        mix = nt.nodes.new("ShaderNodeMix")
        mix.data_type = "RGBA"
        nt.links.new(gain.outputs[0], mix.inputs["Factor"])
        nt.links.new(colour_out, mix.inputs["A"])
        mix.inputs["B"].default_value = (*DIRTY[channel], 1.0)
        colour_out = mix.outputs["Result"]
        rmix = nt.nodes.new("ShaderNodeMix")
        rmix.data_type = "FLOAT"
        nt.links.new(gain.outputs[0], rmix.inputs["Factor"])
        nt.links.new(rough_out, rmix.inputs["A"])
        rmix.inputs["B"].default_value = ROUGH[channel]
        rough_out = rmix.outputs["Result"]
    nt.links.new(colour_out, bsdf.inputs["Base Color"])
    nt.links.new(rough_out, bsdf.inputs["Roughness"])


def frame(view):
    """Camera on the objects' bounds (the facade faces +z in glTF = -y in Blender)."""
    lo = Vector((math.inf,) * 3)
    hi = -lo
    for ob in bpy.context.scene.objects:
        if ob.type == "MESH" and ob.name != "ground":
            for c in ob.bound_box:
                w = ob.matrix_world @ Vector(c)
                lo = Vector(map(min, lo, w))
                hi = Vector(map(max, hi, w))
    centre, size = (lo + hi) / 2, (hi - lo).length
    direction = Vector((0.0, -1.0, 0.15)) if view == "front" else Vector((0.8, -1.0, 0.35))
    cam = bpy.data.objects.new("camera", bpy.data.cameras.new("camera"))
    cam.data.lens = 50
    cam.location = centre + direction.normalized() * size * 1.6
    cam.rotation_euler = (centre - cam.location).to_track_quat("-Z", "Y").to_euler()
    bpy.context.scene.collection.objects.link(cam)
    bpy.context.scene.camera = cam
    sun = bpy.data.objects.new("sun", bpy.data.lights.new("sun", "SUN"))
    sun.data.energy = 3.0
    sun.data.angle = math.radians(3.0)
    sun.rotation_euler = (math.radians(50), 0.0, math.radians(35))
    bpy.context.scene.collection.objects.link(sun)
    world = bpy.data.worlds.new("sky")
    world.use_nodes = True
    world.node_tree.nodes["Background"].inputs["Color"].default_value = (0.6, 0.7, 0.85, 1.0)
    world.node_tree.nodes["Background"].inputs["Strength"].default_value = 0.6
    bpy.context.scene.world = world


def main():
    args = parse_args()
    if not os.path.isfile(args.glb):
        sys.exit(f"{args.glb}: no such file")
    bpy.ops.wm.read_factory_settings(use_empty=True)
    bpy.ops.import_scene.gltf(filepath=os.path.abspath(args.glb))
    masks = glb_masks(args.glb)
    with tempfile.TemporaryDirectory() as tmp:
        for mat in bpy.data.materials:
            if mat.name in masks:
                dirt_material(mat, masks[mat.name], tmp, args.glb, args.visible_kg_m2)
        missing = set(masks) - {m.name for m in bpy.data.materials}
        if missing:
            sys.exit(f"{args.glb}: materials {sorted(missing)} were not imported")
        frame(args.view)
        scene = bpy.context.scene
        scene.render.engine = "CYCLES"
        scene.cycles.device = "CPU"
        scene.cycles.samples = args.samples
        scene.cycles.use_denoising = True
        scene.render.resolution_x, scene.render.resolution_y = args.size
        scene.render.resolution_percentage = 100
        scene.view_settings.view_transform = "AgX"
        scene.render.filepath = os.path.abspath(args.png)
        bpy.ops.render.render(write_still=True)
    print(f"wrote {args.png}")


if __name__ == "__main__":
    main()
