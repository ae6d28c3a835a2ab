# Reads a take into Blender the way a user would and writes where Blender puts every joint.
#
#   blender -b --factory-startup --python scripts/blender_joints.py -- IN.(bvh|glb|gltf|fbx) OUT.json
#           [--frames 0,10,...] [--fps RATE]
#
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
# OUT.json: {"input", "importer", "rate", "scene_fps", "bones": [names],
#            "frames": [{"frame": k, "blender_frame": b, "heads": {name: [x, y, z]}}]}
# heads are world positions of the pose bones' heads (armature matrix_world @ pose_bone.head) in
# Blender's Z-up world, in Blender units. Exits 1 on any failure.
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
    parser.add_argument("input")
    parser.add_argument("output")
    parser.add_argument("--frames", default="0", help="take frames counted from 0, comma separated")
    parser.add_argument("--fps", type=float, default=None, help="glTF: the take's frame rate")
    args = parser.parse_args(argv)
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


def main():
    args = parse_args(sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else [])
    started = time.time()
    path = os.path.abspath(args.input)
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
        raise RuntimeError("expected a .bvh, .glb, .gltf or .fbx file, got " + args.input)
    imported = time.time()

    scene = bpy.context.scene
    armatures = [o for o in scene.objects if o.type == "ARMATURE"]
    if not armatures:
        raise RuntimeError("no armature after importing " + args.input)
    names = []
    for arma in armatures:
        names += [pb.name for pb in arma.pose.bones]
    if len(set(names)) != len(names):
        raise RuntimeError("bone names repeat across armatures: cannot match by name")

    frames = []
    for k in args.frames:
        whole, sub = to_blender(k)
        scene.frame_set(whole, subframe=sub)
        heads = {}
        for arma in armatures:
            for pb in arma.pose.bones:
                p = arma.matrix_world @ pb.head
                heads[pb.name] = [p.x, p.y, p.z]
        frames.append({"frame": k, "blender_frame": whole + sub, "heads": heads})

    out = {
        "input": args.input,
        "importer": importer,
        "rate": rate,
        "scene_fps": fps,
        "bones": names,
        "frames": frames,
        "seconds": {"import": imported - started, "sample": time.time() - imported},
    }
    tmp = args.output + ".tmp"
    with open(tmp, "w") as f:
        json.dump(out, f)
    os.replace(tmp, args.output)
    print("blender_joints: %d bones, %d frames from %s -> %s" % (len(names), len(frames), args.input, args.output))


try:
    main()
except SystemExit:
    raise
except BaseException:
    traceback.print_exc()
    sys.exit(1)
