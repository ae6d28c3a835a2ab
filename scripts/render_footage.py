# Films a motion the way a real stereo rig would see it, in Blender Cycles: a shaded, clothed
# body wearing spherical colour markers, soft area light, motion blur and sensor noise, seen by
# both cameras of a huecap rig. Writes left/ and right/ PNG sequences (optionally MP4 videos),
# the rig and the truth marker positions per frame in huecap's world frame.
#
#   blender -b --factory-startup --python scripts/render_footage.py -- --motion MOTION -o OUT/
#           [--marker-set paper15|limbs16|FILE.json] [--rate 30] [--seconds 0] [--start 0]
#           [--frames 0] [--approach 30] [--distance 6] [--marker-radius 0.045]
#           [--rig rig.json | --size 640x480] [--samples 16] [--blur 0] [--noise 1.5]
#           [--shutter 0.0167]
#           [--seed 1] [--video CRF [--no-png]] [--huecap build/huecap]
#
# MOTION is any motion `huecap synth` films (a .bvh, builtin:walk). The take is planned by
# `huecap synth` itself (scale, placement in front of the rig, frames picked at --rate, which
# joint carries each marker), so the markers stand exactly where huecap's own synthetic takes
# put them: balls of the synth's radius centred on the joint centres. The body is built around
# those joints (trunk, girdles, limbs, head, hands, feet) and narrows near each ball, as the
# synth's mannequin does, so a ball shows unless another body part passes in front of it.
# Cloth and skin are coloured close to the marker classes but outside them (skeletons/
# marker_colours.json leaves gaps for skin, azure, spring green and violet).
#
# OUT/ receives left/000001.png ..., right/..., rig.json and truth.json (written into OUT.partial
# and renamed when complete):
#   {"format": "huecap-footage-truth", "version": 1, "rig": "rig.json", "marker_set", "rate",
#    "first_frame": 1, "markers": [names], "marker_radius_m", "mean_depth_m",
#    "frames": [{"frame", "positions_m": [[x, y, z] per marker], "left_visible": [0..1 per marker],
#                "right_visible": [...]}], "render": {settings, seconds_per_frame}, "arguments": [...]}
# Positions are metres in huecap's world (right-handed, Y up); *_visible is the share of each
# ball's disc that camera sees unhidden and inside its image (ray casts at the frame's time). With --video CRF also left.mp4 and right.mp4 (H.264, yuv420p); --no-png then removes
# the PNG folders. Exits 1 with a message on any failure.
#
# Speed: each camera renders the empty studio once, then per frame only the rectangle holding
# the actor and the floor around its feet (Cycles' border render), pasted into the studio image;
# denoising is off (Debian's Blender has no OpenImageDenoise), so --samples sets the noise.
import json
import math
import os
import shutil
import subprocess
import sys
import tempfile
import time
import traceback

import bpy
import mathutils
import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
TOP = os.path.dirname(HERE)

# Colours of what the actor wears (sRGB), each outside every marker class: skin ~587 nm at
# purity 0.35 (between yellow and red), shirt azure 478 nm (between cyan and blue), trousers
# spring green 519 nm at purity 0.2 (green needs 0.35), shoes violet (complementary 565 nm,
# beyond magenta's window), a warm grey floor and backdrop.
SKIN = (205, 150, 120)
SHIRT = (40, 110, 170)
TROUSERS = (30, 110, 75)
SHOES = (90, 70, 120)
FLOOR = (115, 112, 108)
BACKDROP = (190, 186, 178)

# Body segments between marker joints: (from, to, radius at the start, middle, end, depth/width
# ratio of the cross-section, cloth, side line for the cross-section's width). Radii in metres;
# ends stay a thin neck (0.4 of a 45 mm ball) for a ball's radius, so the ball shows whole
# unless another part passes in front of it.
SEGMENTS = [
    ("pelvis", "chest", 0.020, 0.140, 0.020, 0.62, SHIRT, ("l_hip", "r_hip")),
    ("chest", "neck", 0.020, 0.150, 0.020, 0.60, SHIRT, ("l_shoulder", "r_shoulder")),
    ("neck", "l_shoulder", 0.018, 0.050, 0.018, 0.80, SHIRT, None),
    ("neck", "r_shoulder", 0.018, 0.050, 0.018, 0.80, SHIRT, None),
    ("neck", "head", 0.018, 0.040, 0.018, 1.00, SKIN, None),
    ("l_shoulder", "l_elbow", 0.018, 0.052, 0.018, 1.00, SHIRT, None),
    ("r_shoulder", "r_elbow", 0.018, 0.052, 0.018, 1.00, SHIRT, None),
    ("l_elbow", "l_wrist", 0.018, 0.042, 0.018, 1.00, SHIRT, None),
    ("r_elbow", "r_wrist", 0.018, 0.042, 0.018, 1.00, SHIRT, None),
    ("pelvis", "l_hip", 0.020, 0.070, 0.018, 0.80, TROUSERS, None),
    ("pelvis", "r_hip", 0.020, 0.070, 0.018, 0.80, TROUSERS, None),
    ("l_hip", "l_knee", 0.018, 0.078, 0.018, 1.00, TROUSERS, None),
    ("r_hip", "r_knee", 0.018, 0.078, 0.018, 1.00, TROUSERS, None),
    ("l_knee", "l_ankle", 0.018, 0.058, 0.018, 1.00, TROUSERS, None),
    ("r_knee", "r_ankle", 0.018, 0.058, 0.018, 1.00, TROUSERS, None),
]


def fail(message):
    print("render_footage.py: error: " + message, file=sys.stderr)
    sys.exit(1)


def parse_args(argv):
    import argparse

    p = argparse.ArgumentParser(prog="render_footage.py", description="Films a motion with a huecap rig in Blender Cycles.")
    p.add_argument("--motion", required=True, help="a .bvh file or builtin:walk (planned by huecap synth)")
    p.add_argument("-o", "--output", required=True, help="folder for the take")
    p.add_argument("--marker-set", default="paper15", help="paper15, limbs16 or a marker set file: the markers' colours")
    p.add_argument("--rate", type=float, default=30.0, help="frames per second (source frames are picked)")
    p.add_argument("--seconds", type=float, default=0.0, help="at most this much of the motion (0: all)")
    p.add_argument("--start", type=float, default=0.0, help="seconds of the motion skipped before the take starts")
    p.add_argument("--frames", type=int, default=0, help="render only the first N frames (0: all)")
    p.add_argument("--approach", type=float, default=30.0, help="degrees between the actor's path and the rig's axis")
    p.add_argument("--distance", type=float, default=6.0, help="metres from the rig to the middle of the path")
    p.add_argument("--marker-radius", type=float, default=0.045, help="marker ball radius, metres")
    p.add_argument("--rig", help="rig.json to film with, its pose as given (default: the paper's rig, placed)")
    p.add_argument("--size", help="WxH: the paper's rig at another image size (same sensor and lens)")
    p.add_argument("--samples", type=int, default=16, help="Cycles samples per pixel")
    p.add_argument("--blur", type=float, default=0.0, help="optical blur, Gaussian sigma in pixels (0: none)")
    p.add_argument("--noise", type=float, default=1.5, help="sensor noise, standard deviation in 8-bit levels")
    p.add_argument("--shutter", type=float, default=1.0 / 60.0, help="exposure time, seconds (motion blur); 0: none")
    p.add_argument("--seed", type=int, default=1, help="seed of the sensor noise and Cycles' sampling")
    p.add_argument("--video", type=int, default=None, metavar="CRF", help="also write left.mp4 and right.mp4 (x264 CRF)")
    p.add_argument("--no-png", action="store_true", help="with --video: keep only the videos")
    p.add_argument("--huecap", default=os.path.join(TOP, "build", "huecap"), help="the huecap executable")
    a = p.parse_args(argv)
    if a.rig and a.size:
        fail("--rig and --size exclude each other (a rig file states its image size)")
    if a.no_png and a.video is None:
        fail("--no-png needs --video CRF (the take would have no images)")
    if a.samples < 1 or a.rate <= 0 or a.noise < 0 or a.blur < 0 or a.shutter < 0 or a.frames < 0:
        fail("--samples, --rate must be positive; --noise, --blur, --shutter, --frames not negative")
    return a


def run(cmd):
    r = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    if r.returncode != 0:
        fail("'" + " ".join(cmd) + "' failed:\n" + r.stdout)
    return r.stdout


# ---------------------------------------------------------------------------------------------
# The plan: huecap synth places the motion and the markers; we read its rig and truth.


def plan_take(a, scratch):
    if not os.access(a.huecap, os.X_OK):
        fail("no huecap executable at " + a.huecap + " (build it, or pass --huecap)")
    plan = os.path.join(scratch, "plan")
    cmd = [a.huecap, "synth", a.motion, "-o", plan, "--png", "--rate", str(a.rate), "--approach", str(a.approach),
           "--distance", str(a.distance), "--marker-radius", str(a.marker_radius)]
    if a.seconds > 0 or a.start > 0:
        cmd += ["--seconds", str(a.start + a.seconds if a.seconds > 0 else 0)]
    rig = a.rig
    if a.size:
        try:
            w, h = (int(v) for v in a.size.lower().split("x"))
        except ValueError:
            fail("--size: expected WxH, found " + a.size)
        # The synth's own placement of the paper's rig: 1.1 m up, looking at 0.9 m over the
        # middle of the path.
        rig = os.path.join(scratch, "rig.json")
        tilt = math.degrees(math.atan2(1.1 - 0.9, a.distance))
        run([a.huecap, "rig", "new", "--size", "%dx%d" % (w, h), "--height", "1.1", "--tilt", str(tilt), "-o", rig])
    if rig:
        cmd += ["--rig", rig]
    run(cmd)
    run([a.huecap, "convert", os.path.join(plan, "truth_markers.trc"), os.path.join(plan, "truth.csv")])
    return plan


def read_marker_csv(path):
    """huecap's plain marker CSV (include/huecap/io/csv.hpp): names, rate, frames of positions."""
    names, rate, frames = [], None, []
    with open(path) as f:
        for line in f:
            line = line.rstrip("\r\n")
            if line.startswith("# rate="):
                rate = float(line[len("# rate="):])
            if not line or line.startswith("#"):
                continue
            cells = line.split(",")
            if cells[0] == "frame":
                for c in cells[2::3]:
                    if not c.endswith("_x"):
                        fail(path + ": unexpected column " + c)
                    names.append(c[:-2])
                continue
            values = [float(c) if c else float("nan") for c in cells[2:]]
            frames.append([values[3 * m:3 * m + 3] for m in range(len(names))])
    if not names or not frames or rate is None:
        fail(path + ": no markers, frames or rate")
    return names, rate, frames


def marker_colours(set_spec, names):
    """sRGB display colour of each marker: its class in skeletons/marker_colours.json."""
    path = set_spec if set_spec.endswith(".json") else os.path.join(TOP, "skeletons", set_spec + ".json")
    if not os.path.exists(path):
        fail("no marker set " + set_spec + " (looked for " + path + ")")
    with open(path) as f:
        marker_set = json.load(f)
    with open(os.path.join(TOP, "skeletons", "marker_colours.json")) as f:
        classes = {c["name"]: c["display_srgb"] for c in json.load(f)["classes"]}
    colour_of = {m["name"]: m["colour"] for m in marker_set["markers"]}
    out = []
    for n in names:
        if n not in colour_of:
            fail("marker set " + marker_set["name"] + " has no marker " + n)
        if colour_of[n] not in classes:
            fail("marker " + n + ": colour " + colour_of[n] + " is not a class of marker_colours.json")
        out.append(tuple(classes[colour_of[n]]))
    return marker_set["name"], out


# ---------------------------------------------------------------------------------------------
# Frames: huecap's world is Y up, Blender's Z up; Blender (x, y, z) = huecap (x, -z, y).

HUECAP_TO_BLENDER = mathutils.Matrix(((1, 0, 0), (0, 0, -1), (0, 1, 0)))


def to_blender(p):
    return HUECAP_TO_BLENDER @ mathutils.Vector(p)


def rig_cameras(rig):
    """Per camera: (world matrix in Blender, width, height, fx, fy, cx, cy) from a huecap rig."""
    R = mathutils.Matrix(rig["pose"]["rotation"])
    t = mathutils.Vector(rig["pose"]["translation_m"])
    if rig["model"] == "parallel":
        m = rig["parallel"]
        w, h = m["width"], m["height"]
        fx = m["focal_mm"] * w / m["sensor_width_mm"]
        fy = m["focal_mm"] * h / m["sensor_height_mm"]
        b = m["baseline_mm"] / 1000.0
        # rig frame: x right, y down, z forward; cameras at x = -b/2 (left) and +b/2.
        views = [(mathutils.Matrix.Identity(3), mathutils.Vector((-b / 2, 0, 0)), (fx, fy, (w - 1) / 2, (h - 1) / 2)),
                 (mathutils.Matrix.Identity(3), mathutils.Vector((b / 2, 0, 0)), (fx, fy, (w - 1) / 2, (h - 1) / 2))]
    else:
        c = rig["calibrated"]
        w, h = c["width"], c["height"]
        for side in ("left", "right"):
            if any(d != 0 for d in c[side]["distortion"]):
                fail("the rig's cameras have lens distortion; this script films undistorted cameras only")
        Rr = mathutils.Matrix(c["R"])
        T = mathutils.Vector(c["T_m"])
        Kl, Kr = c["left"]["K"], c["right"]["K"]
        # rig frame = left camera frame; right camera: X_r = R X + T, so it sits at -R^T T.
        views = [(mathutils.Matrix.Identity(3), mathutils.Vector((0, 0, 0)), (Kl[0][0], Kl[1][1], Kl[0][2], Kl[1][2])),
                 (Rr.transposed(), -(Rr.transposed() @ T), (Kr[0][0], Kr[1][1], Kr[0][2], Kr[1][2]))]
    out = []
    # A Blender camera looks down its -Z with +Y up: in the camera (OpenCV) frame that is
    # x, -y, -z.
    flip = mathutils.Matrix(((1, 0, 0), (0, -1, 0), (0, 0, -1)))
    for cam_to_rig, centre_in_rig, k in views:
        rot = HUECAP_TO_BLENDER @ R @ cam_to_rig @ flip
        loc = to_blender(R @ centre_in_rig + t)
        world = mathutils.Matrix.Translation(loc) @ rot.to_4x4()
        out.append((world, w, h) + k)
    return out


# ---------------------------------------------------------------------------------------------
# Scene.


def linear(srgb8):
    def one(v):
        s = v / 255.0
        return s / 12.92 if s <= 0.04045 else ((s + 0.055) / 1.055) ** 2.4
    return tuple(one(v) for v in srgb8) + (1.0,)


def material(name, srgb8, roughness, specular):
    m = bpy.data.materials.new(name)
    m.use_nodes = True
    bsdf = m.node_tree.nodes["Principled BSDF"]
    bsdf.inputs["Base Color"].default_value = linear(srgb8)
    bsdf.inputs["Roughness"].default_value = roughness
    bsdf.inputs["Specular"].default_value = specular
    return m


def lathe_mesh(name, r0, rmid, r1, depth_ratio, length, clear0=0.0, clear1=0.0, rings=24, sides=20):
    """A body part along +Z from 0 to 1 (scaled to the segment's length), round or elliptic in
    cross-section: r0 for `clear0` metres from its start (room for a marker ball), then swelling
    to rmid, narrowing to r1 `clear1` metres before its end (radii in metres, `length` the
    segment's usual length)."""
    def smooth(x):
        x = min(max(x, 0.0), 1.0)
        return x * x * (3 - 2 * x)

    ramp = 0.22 * length
    verts, faces = [], []
    for i in range(rings + 1):
        d = length * i / rings
        grow = smooth((d - clear0) / ramp) * smooth((length - clear1 - d) / ramp)
        base = r0 + (r1 - r0) * i / rings
        r = base + (rmid - base) * grow
        for j in range(sides):
            a = 2 * math.pi * j / sides
            verts.append((r * math.cos(a), depth_ratio * r * math.sin(a), i / rings))
    for i in range(rings):
        for j in range(sides):
            k0, k1 = i * sides + j, i * sides + (j + 1) % sides
            faces.append((k0, k1, k1 + sides, k0 + sides))
    verts += [(0, 0, 0), (0, 0, 1)]
    bottom, top = len(verts) - 2, len(verts) - 1
    for j in range(sides):
        faces.append((bottom, (j + 1) % sides, j))
        faces.append((top, rings * sides + j, rings * sides + (j + 1) % sides))
    mesh = bpy.data.meshes.new(name)
    mesh.from_pydata(verts, [], faces)
    mesh.update()
    for poly in mesh.polygons:
        poly.use_smooth = True
    return mesh


def segment_matrix(a, b, side):
    """World matrix putting a lathe mesh's 0..1 along a -> b, its width along `side`."""
    axis = b - a
    length = axis.length
    z = axis / max(length, 1e-9)
    x = side - z * side.dot(z) if side is not None else None
    if x is None or x.length < 1e-6:
        x = z.orthogonal()
    x.normalize()
    y = z.cross(x)
    m = mathutils.Matrix((x, y, z * length)).transposed().to_4x4()
    m.translation = a
    return m


def new_object(name, mesh, mat):
    obj = bpy.data.objects.new(name, mesh)
    obj.data.materials.append(mat)
    bpy.context.scene.collection.objects.link(obj)
    obj.rotation_mode = "QUATERNION"
    return obj


def key_matrix(obj, matrix, frame, last_quat):
    loc, rot, scale = matrix.decompose()
    if last_quat is not None:
        rot.make_compatible(last_quat)
    obj.location, obj.rotation_quaternion, obj.scale = loc, rot, scale
    for path in ("location", "rotation_quaternion", "scale"):
        obj.keyframe_insert(path, frame=frame)
    return rot


def build_scene(names, frames, colours, marker_radius, cameras, rig_pose, distance):
    scene = bpy.context.scene
    for obj in list(bpy.data.objects):
        bpy.data.objects.remove(obj, do_unlink=True)
    idx = {n: i for i, n in enumerate(names)}
    world_pts = [[to_blender(p) for p in fr] for fr in frames]

    mats = {c: material("cloth_%d_%d_%d" % c, c, 0.75, 0.25) for c in (SKIN, SHIRT, TROUSERS, SHOES)}
    # Markers: matte painted balls (a little sheen, as on real marker paint).
    marker_mats = {}
    markers = []
    sphere = bpy.data.meshes.new("marker_ball")
    import bmesh
    bm = bmesh.new()
    bmesh.ops.create_uvsphere(bm, u_segments=32, v_segments=16, radius=marker_radius)
    bm.to_mesh(sphere)
    bm.free()
    for poly in sphere.polygons:
        poly.use_smooth = True
    for n, c in zip(names, colours):
        if c not in marker_mats:
            marker_mats[c] = material("marker_%d_%d_%d" % c, c, 0.55, 0.2)
        markers.append(new_object("marker_" + n, sphere.copy(), marker_mats[c]))

    parts = []  # (object, function frame -> matrix)
    for a, b, r0, rm, r1, depth, cloth, side in SEGMENTS:
        if a not in idx or b not in idx:
            continue
        length = (world_pts[0][idx[b]] - world_pts[0][idx[a]]).length
        clear = 1.1 * marker_radius
        mesh = lathe_mesh("%s_%s" % (a, b), r0, rm, r1, depth, length, clear, clear)
        side_pair = (idx[side[0]], idx[side[1]]) if side and side[0] in idx and side[1] in idx else None

        def at(f, ia=idx[a], ib=idx[b], sp=side_pair):
            p = world_pts[f]
            return segment_matrix(p[ia], p[ib], p[sp[0]] - p[sp[1]] if sp else None)
        parts.append((new_object(mesh.name, mesh, mats[cloth]), at))

    up = mathutils.Vector((0, 0, 1))

    def facing(p):  # the body's forward, from its left-right hip line (left hip on +X when facing +Z)
        if "l_hip" in idx and "r_hip" in idx:
            across = p[idx["l_hip"]] - p[idx["r_hip"]]
            fwd = mathutils.Vector((across.y, -across.x, 0))  # (left - right) x up, in Blender's Z-up
            if fwd.length > 1e-6:
                return fwd.normalized()
        return mathutils.Vector((0, -1, 0))

    # Head: an egg above the head marker, leaving most of the ball free.
    if "neck" in idx and "head" in idx:
        head_mesh = lathe_mesh("head", 0.05, 0.095, 0.04, 0.92, 0.22)

        def head_at(f):
            p = world_pts[f]
            d = (p[idx["head"]] - p[idx["neck"]]).normalized()
            start = p[idx["head"]] + 0.035 * d
            return segment_matrix(start, start + 0.22 * d, facing(p).cross(up))
        parts.append((new_object("head", head_mesh, mats[SKIN]), head_at))
    # Hands and feet beyond the wrist and ankle balls.
    for side_name in ("l", "r"):
        elbow, wrist, knee, ankle = (side_name + "_" + j for j in ("elbow", "wrist", "knee", "ankle"))
        if elbow in idx and wrist in idx:
            hand = lathe_mesh(side_name + "_hand", 0.022, 0.045, 0.02, 0.45, 0.17)

            def hand_at(f, ie=idx[elbow], iw=idx[wrist]):
                p = world_pts[f]
                d = (p[iw] - p[ie]).normalized()
                start = p[iw] + 0.03 * d
                return segment_matrix(start, start + 0.17 * d, facing(p))
            parts.append((new_object(hand.name, hand, mats[SKIN]), hand_at))
        if knee in idx and ankle in idx:
            foot = lathe_mesh(side_name + "_foot", 0.035, 0.05, 0.03, 0.75, 0.26)

            def foot_at(f, ia=idx[ankle]):
                p = world_pts[f]
                fwd = facing(p)
                heel = p[ia] - 0.05 * fwd + mathutils.Vector((0, 0, -0.045))
                toe = p[ia] + 0.2 * fwd + mathutils.Vector((0, 0, -0.07))
                toe.z = max(toe.z, 0.03)
                return segment_matrix(heel, toe, fwd.cross(up))
            parts.append((new_object(foot.name, foot, mats[SHOES]), foot_at))

    for f in range(len(frames)):
        frame = f + 1
        for m, obj in enumerate(markers):
            obj.location = world_pts[f][m]
            obj.keyframe_insert("location", frame=frame)
    for obj, at in parts:
        last = None
        for f in range(len(frames)):
            last = key_matrix(obj, at(f), f + 1, last)
    for obj in markers + [p[0] for p in parts]:
        if obj.animation_data and obj.animation_data.action:
            for fc in obj.animation_data.action.fcurves:
                for kp in fc.keyframe_points:
                    kp.interpolation = "LINEAR"

    # Studio: a floor and a backdrop beyond the actor, both matte warm grey.
    R = mathutils.Matrix(rig_pose["rotation"])
    eye = mathutils.Vector(rig_pose["translation_m"])
    fwd = R @ mathutils.Vector((0, 0, 1))
    fwd.y = 0
    fwd.normalize()
    bpy.ops.mesh.primitive_plane_add(size=60, location=(0, 0, 0))
    floor = bpy.context.active_object
    floor.name = "floor"
    floor.data.materials.append(material("floor", FLOOR, 0.9, 0.1))
    wall_centre = eye + (distance + 6.0) * fwd
    bpy.ops.mesh.primitive_plane_add(size=40, location=to_blender((wall_centre.x, 10.0, wall_centre.z)))
    wall = bpy.context.active_object
    wall.name = "backdrop"
    wall.data.materials.append(material("backdrop", BACKDROP, 0.9, 0.1))
    yaw = math.atan2(-fwd.x, -fwd.z)  # the wall faces the rig
    wall.rotation_euler = (math.pi / 2, 0, yaw)

    # Light: a large soft key to the left and above the rig, a fill to the right, a top light.
    actor = eye + distance * fwd
    actor.y = 1.0
    right = mathutils.Vector((-fwd.z, 0, fwd.x))  # the rig's right, horizontal
    for name, offset, size, power in (("key", -2.5 * right + mathutils.Vector((0, 2.2, 0)) + 1.0 * fwd, 3.0, 450.0),
                                      ("fill", 3.0 * right + mathutils.Vector((0, 1.2, 0)) + 0.5 * fwd, 4.0, 220.0),
                                      ("top", (distance - 0.5) * fwd + mathutils.Vector((0, 3.0, 0)), 3.0, 150.0)):
        light = bpy.data.lights.new(name, "AREA")
        light.size = size
        light.energy = power
        obj = bpy.data.objects.new(name, light)
        scene.collection.objects.link(obj)
        obj.location = to_blender(eye + offset)
        direction = to_blender(actor) - obj.location
        obj.rotation_euler = direction.to_track_quat("-Z", "Y").to_euler()
    world = bpy.data.worlds.new("studio") if scene.world is None else scene.world
    scene.world = world
    world.use_nodes = True
    world.node_tree.nodes["Background"].inputs["Color"].default_value = linear(BACKDROP)
    world.node_tree.nodes["Background"].inputs["Strength"].default_value = 0.25

    cams = []
    for side, (matrix, w, h, fx, fy, cx, cy) in zip(("left", "right"), cameras):
        data = bpy.data.cameras.new(side)
        data.sensor_fit = "HORIZONTAL"
        data.sensor_width = 36.0
        data.lens = fx * data.sensor_width / w
        # OpenCV's principal point (pixel centres at whole numbers) against Blender's centre.
        data.shift_x = -(cx - (w - 1) / 2) / w
        data.shift_y = (cy - (h - 1) / 2) / w
        data.clip_start, data.clip_end = 0.1, 200.0
        if abs(fx - fy) > 1e-6 * fx:
            fail("the rig's pixels are not square (fx %g, fy %g); Blender's cameras have square pixels" % (fx, fy))
        obj = bpy.data.objects.new("camera_" + side, data)
        scene.collection.objects.link(obj)
        obj.matrix_world = matrix
        cams.append(obj)
    return markers, cams


def configure_render(a, w, h, frame_count, rate):
    scene = bpy.context.scene
    scene.render.engine = "CYCLES"
    scene.cycles.device = "CPU"
    scene.cycles.samples = a.samples
    scene.cycles.use_adaptive_sampling = False
    scene.cycles.use_denoising = False
    scene.cycles.seed = a.seed
    scene.cycles.max_bounces = 3
    scene.cycles.diffuse_bounces = 2
    scene.cycles.glossy_bounces = 1
    scene.cycles.transmission_bounces = 0
    scene.cycles.transparent_max_bounces = 0
    scene.cycles.caustics_reflective = False
    scene.cycles.caustics_refractive = False
    scene.render.use_persistent_data = True
    scene.render.resolution_x, scene.render.resolution_y = w, h
    scene.render.resolution_percentage = 100
    scene.render.pixel_aspect_x = scene.render.pixel_aspect_y = 1.0
    scene.render.use_motion_blur = a.shutter > 0
    scene.render.motion_blur_shutter = max(a.shutter * rate, 1e-3)
    scene.render.image_settings.file_format = "PNG"
    scene.render.image_settings.color_mode = "RGB"
    scene.render.image_settings.color_depth = "8"
    scene.render.image_settings.compression = 90
    scene.render.fps = max(1, round(rate))
    scene.render.fps_base = scene.render.fps / rate
    scene.frame_start, scene.frame_end = 1, frame_count
    # What the camera measured, not a film look: the sRGB curve and nothing else.
    scene.view_settings.view_transform = "Standard"
    scene.view_settings.look = "None"
    scene.view_settings.exposure = 0.0
    scene.view_settings.gamma = 1.0
    scene.display_settings.display_device = "sRGB"


def read_png(path):
    """An 8-bit PNG as an H x W x 3 array, top row first."""
    img = bpy.data.images.load(path)
    w, h = img.size
    px = np.empty(w * h * 4, dtype=np.float32)
    img.pixels.foreach_get(px)
    bpy.data.images.remove(img)
    return np.round(px.reshape(h, w, 4)[::-1, :, :3] * 255.0).astype(np.uint8)


def write_png(path, rgb):
    h, w = rgb.shape[:2]
    img = bpy.data.images.new("out", w, h, alpha=False)
    px = np.ones((h, w, 4), dtype=np.float32)
    px[:, :, :3] = rgb[::-1] / 255.0
    img.pixels.foreach_set(px.ravel())
    img.filepath_raw = path
    img.file_format = "PNG"
    img.save()
    bpy.data.images.remove(img)


def optics_blur(rgb, sigma):
    """Gaussian blur of `sigma` pixels, as a lens and the sensor's colour filter soften an image
    (it also smooths Cycles' sampling noise at low sample counts, as a camera never shows it)."""
    if sigma <= 0:
        return rgb
    r = int(math.ceil(3 * sigma))
    x = np.arange(-r, r + 1, dtype=np.float64)
    k = np.exp(-x * x / (2 * sigma * sigma))
    k /= k.sum()
    img = rgb.astype(np.float64)
    for axis in (0, 1):
        pad = [(0, 0)] * 3
        pad[axis] = (r, r)
        padded = np.pad(img, pad, mode="edge")
        n = img.shape[axis]
        img = sum(k[i] * np.take(padded, range(i, i + n), axis=axis) for i in range(2 * r + 1))
    return np.clip(np.round(img), 0, 255).astype(np.uint8)


def add_sensor_noise(rgb, sigma, rng):
    """Rounded Gaussian noise on the 8-bit image, as a sensor adds it (huecap synth's model)."""
    if sigma <= 0:
        return rgb
    levels = rgb.astype(np.int16) + np.round(rng.normal(0.0, sigma, rgb.shape)).astype(np.int16)
    return np.clip(levels, 0, 255).astype(np.uint8)


def actor_rect(scene, cam, positions, w, h):
    """Pixel rectangle (x0, y0, x1, y1; y down, ends excluded) holding the actor and the floor
    around its feet in this camera, with a margin for blur and soft shadow edges."""
    from bpy_extras.object_utils import world_to_camera_view

    pts = [p for p in positions if all(math.isfinite(c) for c in p)]
    lo = [min(p[i] for p in pts) for i in range(3)]
    hi = [max(p[i] for p in pts) for i in range(3)]
    xs, ys = [], []
    for x in (lo[0] - 0.35, hi[0] + 0.35):
        for y in (0.0, hi[1] + 0.3):
            for z in (lo[2] - 0.35, hi[2] + 0.35):
                ndc = world_to_camera_view(scene, cam, to_blender((x, y, z)))
                if ndc.z <= 0:
                    return 0, 0, w, h
                xs.append(ndc.x * w)
                ys.append((1.0 - ndc.y) * h)
    margin = 8
    x0 = max(0, int(math.floor(min(xs))) - margin)
    x1 = min(w, int(math.ceil(max(xs))) + margin)
    y0 = max(0, int(math.floor(min(ys))) - margin)
    y1 = min(h, int(math.ceil(max(ys))) + margin)
    if x1 - x0 < 4 or y1 - y0 < 4:
        return 0, 0, w, h
    return x0, y0, x1, y1


def render_still(path, rect=None, w=0, h=0):
    r = bpy.context.scene.render
    r.use_border = rect is not None
    r.use_crop_to_border = rect is not None
    if rect is not None:
        x0, y0, x1, y1 = rect
        # Blender's border is a fraction of the image, y from the bottom; the small offset
        # keeps its conversion to whole pixels on the intended ones.
        r.border_min_x, r.border_max_x = (x0 + 0.01) / w, (x1 + 0.01) / w
        r.border_min_y, r.border_max_y = (h - y1 + 0.01) / h, (h - y0 + 0.01) / h
    r.filepath = path
    bpy.ops.render.render(write_still=True)
    return read_png(path)


def render_view(scene, cam, actor_objects, frames, folder, blur, noise, rng, scratch):
    """One camera's sequence: the empty studio once, then each frame only where the actor (and
    its shadow) is, put into the studio image; the optics' blur and the sensor's noise on the
    whole image."""
    w, h = scene.render.resolution_x, scene.render.resolution_y
    scene.camera = cam
    for obj in actor_objects:
        obj.hide_render = True
    scene.frame_set(1)
    plate = render_still(os.path.join(scratch, "plate.png"))
    for obj in actor_objects:
        obj.hide_render = False
    covered = 0
    for f, positions in enumerate(frames):
        scene.frame_set(f + 1)
        x0, y0, x1, y1 = actor_rect(scene, cam, positions, w, h)
        crop = render_still(os.path.join(scratch, "crop.png"), (x0, y0, x1, y1), w, h)
        if crop.shape[:2] != (y1 - y0, x1 - x0):
            fail("Blender rendered a %dx%d region for %dx%d asked" % (crop.shape[1], crop.shape[0], x1 - x0, y1 - y0))
        image = plate.copy()
        image[y0:y1, x0:x1] = crop
        covered += (x1 - x0) * (y1 - y0)
        write_png(os.path.join(folder, "%06d.png" % (f + 1)), add_sensor_noise(optics_blur(image, blur), noise, rng))
    return covered / (len(frames) * w * h)


def visibility(scene, cam, ball, centre, radius):
    """Share of a ball's disc as the camera sees it (81 rays over its inner 90 %) that the camera
    sees unhidden and inside its image."""
    from bpy_extras.object_utils import world_to_camera_view

    depsgraph = bpy.context.evaluated_depsgraph_get()
    eye = cam.matrix_world.translation
    view = (centre - eye).normalized()
    u = view.orthogonal().normalized()
    v = view.cross(u)
    seen = total = 0
    steps = 5
    for i in range(-steps, steps + 1):
        for j in range(-steps, steps + 1):
            du, dv = i / steps, j / steps
            if du * du + dv * dv > 1.0:
                continue
            total += 1
            target = centre + 0.9 * radius * (du * u + dv * v)
            ndc = world_to_camera_view(scene, cam, target)
            if not (0 <= ndc.x <= 1 and 0 <= ndc.y <= 1 and ndc.z > 0):
                continue
            direction = (target - eye).normalized()
            hit, _, _, _, obj, _ = scene.ray_cast(depsgraph, eye, direction)
            if hit and obj is not None and obj.name == ball.name:
                seen += 1
    return seen / total if total else 0.0


def make_take(a, argv, out, scratch):
    started = time.time()
    plan = plan_take(a, scratch)
    names, rate, frames = read_marker_csv(os.path.join(plan, "truth.csv"))
    frames = frames[int(round(a.start * rate)):]
    if a.frames:
        frames = frames[:a.frames]
    if not frames:
        fail("--start leaves no frames of the motion")
    with open(os.path.join(plan, "rig.json")) as f:
        rig = json.load(f)
    shutil.copyfile(os.path.join(plan, "rig.json"), os.path.join(out, "rig.json"))
    set_name, colours = marker_colours(a.marker_set, names)
    marker_radius = a.marker_radius
    cameras = rig_cameras(rig)
    w, h = cameras[0][1], cameras[0][2]
    markers, cams = build_scene(names, frames, colours, marker_radius, cameras, rig["pose"], a.distance)
    configure_render(a, w, h, len(frames), rate)
    scene = bpy.context.scene

    # Truth first (positions and what each camera sees at each frame's time).
    truth_frames = []
    R = mathutils.Matrix(rig["pose"]["rotation"])
    t = mathutils.Vector(rig["pose"]["translation_m"])
    depth_sum, depth_n = 0.0, 0
    for f, positions in enumerate(frames):
        scene.frame_set(f + 1)
        entry = {"frame": f + 1, "positions_m": positions}
        for side, cam in zip(("left", "right"), cams):
            entry[side + "_visible"] = [round(visibility(scene, cam, markers[m], to_blender(p), marker_radius), 4)
                                        for m, p in enumerate(positions)]
        truth_frames.append(entry)
        for p in positions:
            depth_sum += (R.transposed() @ (mathutils.Vector(p) - t)).z
            depth_n += 1

    # Render each camera's sequence, then the sensor's noise.
    rng = np.random.default_rng(a.seed)
    render_start = time.time()
    actor_objects = [o for o in scene.objects if o.type == "MESH" and o.name not in ("floor", "backdrop")]
    share = []
    for side, cam in zip(("left", "right"), cams):
        folder = os.path.join(out, side)
        if os.path.isdir(folder):
            shutil.rmtree(folder)
        os.makedirs(folder)
        share.append(render_view(scene, cam, actor_objects, frames, folder, a.blur, a.noise, rng, scratch))
    render_seconds = time.time() - render_start
    if a.video is not None:
        for side in ("left", "right"):
            run(["ffmpeg", "-loglevel", "error", "-y", "-framerate", "%g" % rate, "-i",
                 os.path.join(out, side, "%06d.png"), "-c:v", "libx264", "-preset", "veryslow", "-crf", str(a.video),
                 "-pix_fmt", "yuv420p", os.path.join(out, side + ".mp4")])
            if a.no_png:
                shutil.rmtree(os.path.join(out, side))

    truth = {
        "format": "huecap-footage-truth",
        "version": 1,
        "rig": "rig.json",
        "marker_set": set_name,
        "rate": rate,
        "first_frame": 1,
        "markers": names,
        "marker_radius_m": marker_radius,
        "mean_depth_m": depth_sum / max(depth_n, 1),
        "frames": truth_frames,
        "render": {"blender": bpy.app.version_string, "engine": "CYCLES", "samples": a.samples, "denoise": False,
                   "blur_sigma_px": a.blur, "noise_sigma": a.noise, "shutter_s": a.shutter, "width": w, "height": h, "seed": a.seed,
                   "video_crf": a.video, "seconds_per_frame": render_seconds / len(frames),
                   "share_of_image_rendered_per_frame": round(sum(share) / 2, 3),
                   "seconds_total": time.time() - started},
        "arguments": argv,
    }
    with open(os.path.join(out, "truth.json"), "w") as f:
        json.dump(truth, f, indent=1)
        f.write("\n")
    return "%d frames %dx%d, %.1f s a stereo frame, %.0f s in all" % (
        len(frames), w, h, render_seconds / len(frames), time.time() - started)


def main():
    argv = sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else []
    a = parse_args(argv)
    # Everything is written into OUT.partial and renamed to OUT when complete, so a failed run
    # leaves no half-written take.
    final = os.path.abspath(a.output).rstrip("/")
    out = final + ".partial"
    if os.path.isdir(out):
        shutil.rmtree(out)
    os.makedirs(out)
    scratch = tempfile.mkdtemp(prefix="render_footage_")
    try:
        summary = make_take(a, argv, out, scratch)
        if os.path.isdir(final):
            shutil.rmtree(final)
        os.rename(out, final)
    finally:
        shutil.rmtree(scratch, ignore_errors=True)
        shutil.rmtree(out, ignore_errors=True)
    print("render_footage.py: wrote %s: %s" % (final, summary))




if __name__ == "__main__":
    try:
        main()
    except SystemExit:
        raise
    except Exception:
        traceback.print_exc()
        sys.exit(1)
