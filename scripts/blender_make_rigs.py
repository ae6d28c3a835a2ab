# huecap test rigs, made by Blender itself (run headless):
#
#   blender -b --factory-startup --python blender_make_rigs.py -- make OUT_DIR [--what all|motion|character]
#           --bvh TAKE.bvh [--frames N]
#       OUT_DIR/motion.fbx, motion.glb   the BVH take as Blender imports it (CMU units to metres),
#                                        exported as FBX and glTF
#       OUT_DIR/character.fbx, .glb      a small skinned character with Mixamo-style names
#                                        ("mixamorig:Hips", ...), rest pose an A-pose, a short
#                                        animation, three materials with base colours
#       OUT_DIR/truth.json               what Blender reports for both: bone names, world bone heads
#                                        at rest and at several frames
#   blender -b --factory-startup --python blender_make_rigs.py -- rates OUT_DIR NAME:FPS:SCALE:FRAMES:TAKE.bvh ...
#       for each spec, TAKE.bvh imported into a scene at FPS frames per second (BVH frames one to
#       one onto scene frames, lengths times SCALE), cut to FRAMES frames and exported as
#       OUT_DIR/NAME.fbx; OUT_DIR/truth.json holds the report of each, keyed by NAME, with
#       frame_start and frame_end
#   blender -b --factory-startup --python blender_make_rigs.py -- dump OUT.json --fps RATE FILE...
#       imports each FILE (.fbx, .glb/.gltf, .bvh) into an empty scene and writes the same report,
#       keyed by the file's name
#
# Positions are in huecap's convention (metres, Y up, +Z forward): Blender (x, y, z) -> (x, z, -y).
import json
import math
import os
import sys

import bpy
from mathutils import Euler, Vector


def huecap_point(v):
    return [v.x, v.z, -v.y]


def patch_bvh_importer():
    # Blender 3.4's BVH importer opens with mode 'rU', which Python 3.11 refuses.
    import builtins
    import io_anim_bvh.import_bvh as ib
    ib.open = lambda f, mode='r', *a, **k: builtins.open(f, mode.replace('U', ''), *a, **k)


def empty_scene(fps):
    bpy.ops.wm.read_factory_settings(use_empty=True)
    scene = bpy.context.scene
    scene.render.fps = int(round(fps))
    scene.render.fps_base = scene.render.fps / fps
    return scene


def armatures():
    return [o for o in bpy.context.scene.objects if o.type == 'ARMATURE']


def empty_tree_report(scene, frames):
    """A glTF skeleton without a skin imports as empties: report their hierarchy instead."""
    empties = [o for o in scene.objects if o.type == 'EMPTY']
    if not empties:
        return None
    names = []

    def walk(o):
        names.append(o.name)
        for c in sorted(o.children, key=lambda c: c.name):
            if c.type == 'EMPTY':
                walk(c)

    for o in empties:
        if o.parent is None or o.parent.type != 'EMPTY':
            walk(o)
    objs = [scene.objects[n] for n in names]
    poses = {}
    for f in frames:
        scene.frame_set(f)
        poses[str(f)] = [huecap_point(o.matrix_world.translation) for o in objs]
    return {"object": "(empties)", "bones": names,
            "parents": [o.parent.name if o.parent and o.parent.type == 'EMPTY' else "" for o in objs],
            "rest": poses[str(frames[0])], "frames": poses}


def report(scene, frames):
    """Bone names (depth first) and world bone heads at rest and at the given frames."""
    out = {"fps": scene.render.fps / scene.render.fps_base, "armatures": []}
    for arm in armatures():
        names = []

        def walk(bone):
            names.append(bone.name)
            for c in bone.children:
                walk(c)

        for b in arm.data.bones:
            if b.parent is None:
                walk(b)
        rest = [huecap_point(arm.matrix_world @ arm.data.bones[n].head_local) for n in names]
        poses = {}
        for f in frames:
            scene.frame_set(f)
            poses[str(f)] = [huecap_point(arm.matrix_world @ arm.pose.bones[n].head) for n in names]
        out["armatures"].append({"object": arm.name, "bones": names, "parents": [
            arm.data.bones[n].parent.name if arm.data.bones[n].parent else "" for n in names],
            "rest": rest, "frames": poses})
    if not out["armatures"]:
        tree = empty_tree_report(scene, frames)
        if tree:
            out["armatures"].append(tree)
    return out


def report_frames(scene, count=6):
    start, end = scene.frame_start, scene.frame_end
    if end <= start:
        return [start]
    return sorted({int(round(start + i * (end - start) / (count - 1))) for i in range(count)})


def export_both(path_stem, object_types, mesh):
    bpy.ops.export_scene.fbx(filepath=path_stem + ".fbx", object_types=object_types,
                             add_leaf_bones=False, bake_anim=True, bake_anim_use_nla_strips=False,
                             bake_anim_use_all_actions=False, bake_anim_force_startend_keying=True,
                             bake_anim_simplify_factor=0.0, use_armature_deform_only=False)
    bpy.ops.export_scene.gltf(filepath=path_stem + ".glb", export_format='GLB',
                              export_animations=True, export_skins=mesh, export_apply=False,
                              export_force_sampling=True, export_frame_step=1,
                              export_optimize_animation_size=False, export_materials='EXPORT')
    if bpy.app.build_options.collada:
        bpy.ops.wm.collada_export(filepath=path_stem + ".dae", include_animations=True,
                                  sampling_rate=1, include_all_actions=False,
                                  export_animation_type_selection='sample', keep_keyframes=False)


def export_fbx(path):
    bpy.ops.export_scene.fbx(filepath=path, object_types={'ARMATURE'},
                             add_leaf_bones=False, bake_anim=True, bake_anim_use_nla_strips=False,
                             bake_anim_use_all_actions=False, bake_anim_force_startend_keying=True,
                             bake_anim_simplify_factor=0.0, use_armature_deform_only=False)


def make_rates(out_dir, specs):
    truth = {}
    for spec in specs:
        name, fps, scale, frames, bvh = spec.split(":", 4)
        scene = empty_scene(float(fps))
        patch_bvh_importer()
        bpy.ops.import_anim.bvh(filepath=bvh, global_scale=float(scale), update_scene_fps=False,
                                update_scene_duration=True, use_fps_scale=False)
        scene.frame_end = min(scene.frame_end, scene.frame_start + int(frames) - 1)
        export_fbx(os.path.join(out_dir, name + ".fbx"))
        r = report(scene, report_frames(scene))
        r["frame_start"], r["frame_end"] = scene.frame_start, scene.frame_end
        truth[name] = r
    with open(os.path.join(out_dir, "truth.json"), "w") as f:
        json.dump(truth, f)


def make_motion(out_dir, bvh, frames):
    scene = empty_scene(120.0)
    patch_bvh_importer()
    # CMU lengths are 0.45 inch: import at human size, as a user would.
    bpy.ops.import_anim.bvh(filepath=bvh, global_scale=0.0254 / 0.45, update_scene_fps=True,
                            update_scene_duration=True)
    if frames:
        scene.frame_end = min(scene.frame_end, scene.frame_start + frames - 1)
    export_both(os.path.join(out_dir, "motion"), {'ARMATURE'}, mesh=False)
    return report(scene, report_frames(scene))


# The character: (name, parent, head, tail) in Blender coordinates (Z up, facing -Y, left +X).
A = math.radians(45.0)  # arms 45 degrees below horizontal: an A-pose rest


def character_bones():
    bones = [
        ("Hips", None, (0, 0, 1.00), (0, 0, 1.10)),
        ("Spine", "Hips", (0, 0, 1.10), (0, -0.01, 1.22)),
        ("Spine1", "Spine", (0, -0.01, 1.22), (0, -0.01, 1.34)),
        ("Spine2", "Spine1", (0, -0.01, 1.34), (0, 0, 1.46)),
        ("Neck", "Spine2", (0, 0, 1.46), (0, -0.01, 1.56)),
        ("Head", "Neck", (0, -0.01, 1.56), (0, -0.01, 1.76)),
    ]
    for side, s in (("Left", 1.0), ("Right", -1.0)):
        sh = (s * 0.16, 0.0, 1.42)
        elbow = (sh[0] + s * 0.28 * math.cos(A), 0.0, sh[2] - 0.28 * math.sin(A))
        wrist = (elbow[0] + s * 0.26 * math.cos(A), -0.02, elbow[2] - 0.26 * math.sin(A))
        hand = (wrist[0] + s * 0.08 * math.cos(A), -0.02, wrist[2] - 0.08 * math.sin(A))
        bones += [
            (side + "Shoulder", "Spine2", (s * 0.03, 0.0, 1.42), sh),
            (side + "Arm", side + "Shoulder", sh, elbow),
            (side + "ForeArm", side + "Arm", elbow, wrist),
            (side + "Hand", side + "ForeArm", wrist, hand),
            (side + "UpLeg", "Hips", (s * 0.09, 0.0, 0.95), (s * 0.09, -0.01, 0.52)),
            (side + "Leg", side + "UpLeg", (s * 0.09, -0.01, 0.52), (s * 0.09, 0.01, 0.09)),
            (side + "Foot", side + "Leg", (s * 0.09, 0.01, 0.09), (s * 0.09, -0.11, 0.02)),
            (side + "ToeBase", side + "Foot", (s * 0.09, -0.11, 0.02), (s * 0.09, -0.19, 0.02)),
        ]
    return [("mixamorig:" + n, "mixamorig:" + p if p else None, h, t) for n, p, h, t in bones]


def box_around(head, tail, radius):
    """Eight corners of a box around the segment head-tail, and which end each belongs to."""
    h, t = Vector(head), Vector(tail)
    axis = (t - h).normalized()
    side = axis.cross(Vector((0, 0, 1)) if abs(axis.z) < 0.9 else Vector((1, 0, 0))).normalized()
    up = axis.cross(side).normalized()
    corners, ends = [], []
    for end, p in ((0, h), (1, t)):
        for a, b in ((-1, -1), (1, -1), (1, 1), (-1, 1)):
            corners.append(p + radius * (a * side + b * up))
            ends.append(end)
    faces = [(0, 1, 2, 3), (7, 6, 5, 4), (0, 4, 5, 1), (1, 5, 6, 2), (2, 6, 7, 3), (3, 7, 4, 0)]
    return corners, ends, faces


def make_character(out_dir):
    scene = empty_scene(24.0)
    scene.frame_start, scene.frame_end = 1, 25
    arm_data = bpy.data.armatures.new("Armature")
    arm = bpy.data.objects.new("Armature", arm_data)
    scene.collection.objects.link(arm)
    bpy.context.view_layer.objects.active = arm
    bpy.ops.object.mode_set(mode='EDIT')
    spec = character_bones()
    for name, parent, head, tail in spec:
        b = arm_data.edit_bones.new(name)
        b.head, b.tail = head, tail
        if parent:
            b.parent = arm_data.edit_bones[parent]
            b.use_connect = (Vector(arm_data.edit_bones[parent].tail) - Vector(head)).length < 1e-6
    bpy.ops.object.mode_set(mode='OBJECT')

    # Mesh: a box per bone; vertices at a bone's head share their weight with the parent bone.
    materials = []
    for mname, colour in (("Skin", (0.80, 0.60, 0.45, 1.0)), ("Shirt", (0.10, 0.35, 0.80, 1.0)),
                          ("Trousers", (0.15, 0.15, 0.15, 1.0))):
        m = bpy.data.materials.new(mname)
        m.use_nodes = True
        m.node_tree.nodes["Principled BSDF"].inputs["Base Color"].default_value = colour
        materials.append(m)
    verts, faces, face_mat, weights = [], [], [], []
    for name, parent, head, tail in spec:
        radius = 0.03 if "Hand" in name or "Toe" in name else 0.05
        corners, ends, bfaces = box_around(head, tail, radius)
        base = len(verts)
        verts += corners
        faces += [tuple(base + i for i in f) for f in bfaces]
        short = name.split(":")[1]
        mat = 0 if short in ("Head", "Neck") or "Hand" in short else (
            2 if "Leg" in short or "Foot" in short or "Toe" in short or short == "Hips" else 1)
        face_mat += [mat] * len(bfaces)
        for e in ends:
            weights.append({name: 1.0} if e == 1 or not parent else {name: 0.6, parent: 0.4})
    me = bpy.data.meshes.new("Body")
    me.from_pydata([tuple(v) for v in verts], [], faces)
    for m in materials:
        me.materials.append(m)
    for poly, mi in zip(me.polygons, face_mat):
        poly.material_index = mi
    body = bpy.data.objects.new("Body", me)
    scene.collection.objects.link(body)
    body.parent = arm
    mod = body.modifiers.new("Armature", 'ARMATURE')
    mod.object = arm
    for name, _, _, _ in spec:
        body.vertex_groups.new(name=name)
    for vi, w in enumerate(weights):
        for bone, value in w.items():
            body.vertex_groups[bone].add([vi], value, 'REPLACE')

    # A short animation: hips move and turn, spine bends, knees and elbows flex, arms rise.
    pb = arm.pose.bones
    for p in pb:
        p.rotation_mode = 'QUATERNION'
    keys = {
        1: {},
        9: {"Hips": ((0.05, 0.0, -0.08), (0, 0, 20)), "Spine1": (None, (15, 0, 0)),
            "LeftUpLeg": (None, (-40, 0, 0)), "LeftLeg": (None, (70, 0, 0)),
            "RightArm": (None, (0, 0, -40)), "LeftForeArm": (None, (0, 0, 60)),
            "Head": (None, (0, 25, 0))},
        17: {"Hips": ((-0.03, 0.1, 0.02), (5, 0, -30)), "RightUpLeg": (None, (-60, 10, 0)),
             "RightLeg": (None, (90, 0, 0)), "LeftArm": (None, (30, 20, 10)),
             "Spine2": (None, (0, 0, 10))},
        25: {},
    }
    for frame, pose in keys.items():
        for p in pb:
            p.location = (0, 0, 0)
            p.rotation_quaternion = (1, 0, 0, 0)
        for short, (loc, rot) in pose.items():
            p = pb["mixamorig:" + short]
            if loc:
                p.location = loc
            p.rotation_quaternion = Euler([math.radians(a) for a in rot]).to_quaternion()
        for p in pb:
            p.keyframe_insert("location", frame=frame)
            p.keyframe_insert("rotation_quaternion", frame=frame)
    scene.frame_set(1)
    bpy.ops.object.select_all(action='SELECT')
    export_both(os.path.join(out_dir, "character"), {'ARMATURE', 'MESH'}, mesh=True)
    return report(scene, report_frames(scene, 7))


def patch_numpy_bool():
    # Blender 3.4's glTF importer builds meshes with np.bool, which NumPy 1.24 removed.
    import numpy
    if "bool" not in numpy.__dict__:
        numpy.bool = bool


def import_any(path):
    ext = os.path.splitext(path)[1].lower()
    patch_numpy_bool()
    if ext == ".fbx":
        bpy.ops.import_scene.fbx(filepath=path, ignore_leaf_bones=False)
    elif ext in (".glb", ".gltf"):
        bpy.ops.import_scene.gltf(filepath=path)
    elif ext == ".bvh":
        patch_bvh_importer()
        bpy.ops.import_anim.bvh(filepath=path, update_scene_duration=True)
    else:
        raise SystemExit("blender_make_rigs.py: cannot import " + path)


def scene_frame_range(scene):
    lo, hi = None, None
    for a in bpy.data.actions:
        s, e = a.frame_range
        lo = s if lo is None else min(lo, s)
        hi = e if hi is None else max(hi, e)
    if lo is not None:
        scene.frame_start, scene.frame_end = int(round(lo)), int(round(hi))


def main(argv):
    if not argv:
        raise SystemExit(__doc__)
    mode = argv[0]
    if mode == "make":
        out_dir = argv[1]
        what = argv[argv.index("--what") + 1] if "--what" in argv else "all"
        frames = int(argv[argv.index("--frames") + 1]) if "--frames" in argv else 0
        os.makedirs(out_dir, exist_ok=True)
        truth = {}
        if what in ("all", "motion"):
            truth["motion"] = make_motion(out_dir, argv[argv.index("--bvh") + 1], frames)
        if what in ("all", "character"):
            truth["character"] = make_character(out_dir)
        with open(os.path.join(out_dir, "truth.json"), "w") as f:
            json.dump(truth, f)
    elif mode == "rates":
        os.makedirs(argv[1], exist_ok=True)
        make_rates(argv[1], argv[2:])
    elif mode == "dump":
        out = argv[1]
        fps = float(argv[argv.index("--fps") + 1])
        files = [a for a in argv[2:] if a not in ("--fps", str(argv[argv.index("--fps") + 1]))]
        result = {}
        for path in files:
            scene = empty_scene(fps)
            import_any(path)
            scene_frame_range(scene)
            r = report(scene, list(range(scene.frame_start, scene.frame_end + 1)))
            r["frame_start"], r["frame_end"] = scene.frame_start, scene.frame_end
            result[os.path.basename(path)] = r
        with open(out, "w") as f:
            json.dump(result, f)
    else:
        raise SystemExit("blender_make_rigs.py: unknown mode " + mode)


main(sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else [])
