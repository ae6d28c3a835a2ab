# Reads a take into Blender the way a user would and writes where Blender puts every joint.
#
#   blender -b --factory-startup --python scripts/blender_joints.py -- IN.(bvh|glb|gltf|fbx) [IN2 ...] OUT.json
#           [--frames 0,10,...] [--fps RATE] [--meshes]
#
# Several inputs are read one after the other into an emptied scene, in one Blender process;
# OUT.json then holds {"reports": [one report per input, in order]}.
# --frames lists take frames counted from 0 (the first frame of the file is 0; default: 0).
# BVH goes through Blender's BVH importer with its defaults (global_scale 1, frame_start 1,
# forward -Z, up Y), so take frame k is Blender frame 1 + k. glTF goes through Blender's glTF
# importer, which turns key times into frames at the scene's frame rate: the scene's rate is set
# to the take's first (--fps, else the animation's extras.frame_rate, else (keys - 1) / last key
# time), and take frame k is Blender frame k / rate * fps.
#
# FBX goes through Blender's FBX importer with its defaults; it takes the rate from the file's
# time mode, and take frame k is Blender frame 1 + k / rate * fps.
#
# OUT.json: {"input", "importer", "rate", "scene_fps", "bones": [names], "frame_range": [first, last],
#            "frames": [{"frame": k, "blender_frame": b, "heads": {name: [x, y, z]}}]}
# heads are world positions of the pose bones' heads (armature matrix_world @ pose_bone.head) in
# Blender's Z-up world, in Blender units. With --meshes the report adds "meshes": per mesh
# object {"name", "vertices": [[x, y, z]] (world, undeformed: the rest surface), "polygons",
# "materials": [{"name", "colour": [r, g, b, a], "texture": base colour image file name or null}], "polygon_materials": [index per polygon],
# "uv_layers", "uvs": [[u, v] per polygon loop, the first UV layer], "weights": [{group: weight} per vertex], "armature": the deforming armature's name},
# and each frame "deformed": {mesh name: [[x, y, z]] per vertex, world, as the armature poses it}.
# Exits 1 on any failure.
import json
import math
import os
import struct
import sys
import time
import traceback

import bpy


def parse_args(argv):
    import argparse

    parser = argparse.ArgumentParser(prog="blender_joints.py")
    parser.add_argument("paths", nargs="+", help="inputs, then the output")
    parser.add_argument("--frames", default="0", help="take frames counted from 0, comma separated")
    parser.add_argument("--fps", type=float, default=None, help="glTF: the take's frame rate")
    parser.add_argument("--meshes", action="store_true", help="report mesh objects too")
    args = parser.parse_args(argv)
    if len(args.paths) < 2:
        parser.error("expected at least one input and the output")
    args.inputs, args.output = args.paths[:-1], args.paths[-1]
    try:
        args.frames = [int(f) for f in args.frames.split(",") if f.strip()]
    except ValueError:
        parser.error("--frames expects whole numbers separated by commas, got " + args.frames)
    if not args.frames or min(args.frames) < 0:
        parser.error("--frames expects frame numbers >= 0")
    return args


def gltf_json(path):
    with open(path, "rb") as f:
        data = f.read()
    if data[:4] == b"glTF":
        length, kind = struct.unpack_from("<II", data, 12)
        if kind != 0x4E4F534A:
            raise RuntimeError(path + ": first GLB chunk is not JSON")
        return json.loads(data[20:20 + length].decode("utf-8"))
    return json.loads(data.decode("utf-8"))


def gltf_rate(path):
    doc = gltf_json(path)
    animations = doc.get("animations") or []
    if not animations:
        return None
    extras = animations[0].get("extras") or {}
    if "frame_rate" in extras:
        return float(extras["frame_rate"])
    times = doc["accessors"][animations[0]["samplers"][0]["input"]]
    if times["count"] < 2 or not times["max"][0] > 0:
        return None
    return (times["count"] - 1) / times["max"][0]


def bvh_rate(path):
    with open(path, "r") as f:
        for line in f:
            if line.strip().lower().startswith("frame time:"):
                return 1.0 / float(line.split(":", 1)[1])
    return None


def import_bvh(path):
    # Blender 3.4's BVH importer opens files with mode 'rU', which Python 3.11 refuses.
    import builtins
    import io_anim_bvh.import_bvh as ib

    ib.open = lambda f, mode="r", *a, **k: builtins.open(f, mode.replace("U", ""), *a, **k)
    result = bpy.ops.import_anim.bvh(filepath=path)
    if "FINISHED" not in result:
        raise RuntimeError("Blender's BVH importer failed on " + path)
    rate = bvh_rate(path)
    return rate, bpy.context.scene.render.fps, lambda k: (1 + k, 0.0)


def patch_numpy_bool():
    # Blender 3.4's glTF importer builds meshes with np.bool, which NumPy 1.24 (Debian 12's
    # python3-numpy is 1.24) removed: without this every mesh import fails.
    import numpy

    if "bool" not in numpy.__dict__:
        numpy.bool = bool


def import_gltf(path, fps_override):
    patch_numpy_bool()
    rate = fps_override or gltf_rate(path)
    scene = bpy.context.scene
    if rate:
        # The importer multiplies key times by render.fps (an integer) and ignores fps_base.
        scene.render.fps = max(1, int(round(rate)))
        scene.render.fps_base = 1.0
    result = bpy.ops.import_scene.gltf(filepath=path)
    if "FINISHED" not in result:
        raise RuntimeError("Blender's glTF importer failed on " + path)
    fps = scene.render.fps

    def to_blender(k):
        t = k / rate * fps if rate else float(k)
        whole = math.floor(t + 1e-9)
        return whole, max(0.0, t - whole)

    return rate, fps, to_blender


def import_fbx(path):
    # Blender's FBX importer sets the scene's rate from the file's time mode (fps rounded, the
    # rest in fps_base) and puts a key at time t on frame 1 + t * fps.
    result = bpy.ops.import_scene.fbx(filepath=path)
    if "FINISHED" not in result:
        raise RuntimeError("Blender's FBX importer failed on " + path)
    render = bpy.context.scene.render
    fps = render.fps
    rate = fps / render.fps_base

    def to_blender(k):
        t = 1 + k / rate * fps
        whole = math.floor(t + 1e-9)
        return whole, max(0.0, t - whole)

    return rate, fps, to_blender


def material_colour(material):
    if material is None:
        return None
    if material.use_nodes and material.node_tree:
        bsdf = material.node_tree.nodes.get("Principled BSDF")
        if bsdf:
            return list(bsdf.inputs["Base Color"].default_value)
    return list(material.diffuse_color)


def material_texture(material):
    """File name of the image feeding the material's base colour, or None."""
    if material is None or not material.use_nodes or not material.node_tree:
        return None
    bsdf = material.node_tree.nodes.get("Principled BSDF")
    if not bsdf or not bsdf.inputs["Base Color"].links:
        return None
    node = bsdf.inputs["Base Color"].links[0].from_node
    if node.type != "TEX_IMAGE" or node.image is None:
        return None
    return bpy.path.basename(node.image.filepath)


def mesh_report(obj):
    me = obj.data
    world = obj.matrix_world
    groups = [g.name for g in obj.vertex_groups]
    armature = None
    for mod in obj.modifiers:
        if mod.type == "ARMATURE" and mod.object:
            armature = mod.object.name
    return {
        "name": obj.name,
        "vertices": [list(world @ v.co) for v in me.vertices],
        "polygons": len(me.polygons),
        "materials": [{"name": m.name if m else "", "colour": material_colour(m), "texture": material_texture(m)}
                      for m in me.materials],
        "polygon_materials": [p.material_index for p in me.polygons],
        "uv_layers": len(me.uv_layers),
        "uvs": [list(d.uv) for d in me.uv_layers[0].data] if me.uv_layers else [],
        "weights": [{groups[g.group]: g.weight for g in v.groups if g.weight > 0} for v in me.vertices],
        "armature": armature,
    }


def read_one(path, args):
    started = time.time()
    path = os.path.abspath(path)
    ext = os.path.splitext(path)[1].lower()
    if ext == ".bvh":
        importer = "bvh"
        rate, fps, to_blender = import_bvh(path)
    elif ext in (".glb", ".gltf"):
        importer = "gltf"
        rate, fps, to_blender = import_gltf(path, args.fps)
    elif ext == ".fbx":
        importer = "fbx"
        rate, fps, to_blender = import_fbx(path)
    else:
        raise RuntimeError("expected a .bvh, .glb, .gltf or .fbx file, got " + path)
    imported = time.time()

    scene = bpy.context.scene
    armatures = [o for o in scene.objects if o.type == "ARMATURE"]
    if not armatures:
        raise RuntimeError("no armature after importing " + path)
    names = []
    for arma in armatures:
        names += [pb.name for pb in arma.pose.bones]
    if len(set(names)) != len(names):
        raise RuntimeError("bone names repeat across armatures: cannot match by name")

    # The imported action's frame range (first and last keyed Blender frame), for frame counts.
    frame_range = None
    for arma in armatures:
        action = arma.animation_data.action if arma.animation_data else None
        if action:
            r = [float(action.frame_range[0]), float(action.frame_range[1])]
            frame_range = r if frame_range is None else [min(frame_range[0], r[0]), max(frame_range[1], r[1])]

    frames = []
    for k in args.frames:
        whole, sub = to_blender(k)
        scene.frame_set(whole, subframe=sub)
        heads = {}
        for arma in armatures:
            for pb in arma.pose.bones:
                p = arma.matrix_world @ pb.head
                heads[pb.name] = [p.x, p.y, p.z]
        frame = {"frame": k, "blender_frame": whole + sub, "heads": heads}
        if args.meshes:
            # Each mesh as the armature deforms it at this frame, world space.
            depsgraph = bpy.context.evaluated_depsgraph_get()
            frame["deformed"] = {}
            for o in scene.objects:
                if o.type == "MESH":
                    evaluated = o.evaluated_get(depsgraph)
                    me = evaluated.to_mesh()
                    frame["deformed"][o.name] = [list(evaluated.matrix_world @ v.co) for v in me.vertices]
                    evaluated.to_mesh_clear()
        frames.append(frame)

    out = {
        "input": path,
        "importer": importer,
        "rate": rate,
        "scene_fps": fps,
        "bones": names,
        "frame_range": frame_range,
        "frames": frames,
        "seconds": {"import": imported - started, "sample": time.time() - imported},
    }
    if args.meshes:
        out["meshes"] = [mesh_report(o) for o in scene.objects if o.type == "MESH"]
    print("blender_joints: %d bones, %d frames from %s" % (len(names), len(frames), path))
    return out


def main():
    args = parse_args(sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else [])
    reports = []
    for path in args.inputs:
        # An empty scene for each input: no factory cube among the meshes, nothing of the last file.
        bpy.ops.wm.read_factory_settings(use_empty=True)
        reports.append(read_one(path, args))
    out = reports[0] if len(reports) == 1 else {"reports": reports}
    tmp = args.output + ".tmp"
    with open(tmp, "w") as f:
        json.dump(out, f)
    os.replace(tmp, args.output)
    print("blender_joints: wrote " + args.output)


try:
    main()
except SystemExit:
    raise
except BaseException:
    traceback.print_exc()
    sys.exit(1)
