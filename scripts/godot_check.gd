# Loads scenes Godot has imported and reports what a game would see, for huecap's tests.
#
#   godot3 --no-window --path PROJECT -s godot_check.gd
#
# Reads res://requests.json: [{"file": "take.glb", "times": [seconds, ...], "joints": [names]}]
# and writes res://results.json: [{"file", "animations": [names], "length", "tracks",
# "key_step" (time of a track's second key), "meshes" (MeshInstance count), "skinned" (meshes
# with a skin or skeleton), "vertices" (of all their surfaces), "positions": [{joint: [x, y, z]} per time]}]. Joints are found as
# Skeleton bones (glTF; Godot renames them in snake case) or as nodes (FBX), positions are global.
extends SceneTree


func find_all(n, cls, out):
	if n.is_class(cls):
		out.append(n)
	for c in n.get_children():
		find_all(c, cls, out)
	return out


# Godot's glTF importer renames bones in snake case ("UpperArm_L" -> "upper_arm_l") and node
# names lose the characters Godot reserves (":" in "mixamorig:Hips"): compare names without
# case, underscores and those characters.
func bone_key(name):
	var key = name.to_lower()
	for c in ["_", ":", ".", "@", "/", "%", "\""]:
		key = key.replace(c, "")
	return key


func joint_positions(inst, joints):
	var found = {}
	for sk in find_all(inst, "Skeleton", []):
		for i in range(sk.get_bone_count()):
			var p = (sk.global_transform * sk.get_bone_global_pose(i)).origin
			found[bone_key(sk.get_bone_name(i))] = [p.x, p.y, p.z]
	var out = {}
	for j in joints:
		var n = inst.find_node(j, true, false) if j.find(":") < 0 else null
		if n and n is Spatial:
			var p = n.global_transform.origin
			out[j] = [p.x, p.y, p.z]
		elif found.has(bone_key(j)):
			out[j] = found[bone_key(j)]
		elif found.has(bone_key(j.split(":")[-1])):
			# Godot's FBX importer drops a namespace ("mixamorig:Hips" -> "Hips").
			out[j] = found[bone_key(j.split(":")[-1])]
	return out


func check(request):
	var result = {"file": request["file"]}
	var scene = load("res://" + request["file"])
	if scene == null:
		result["error"] = "Godot could not load the imported scene"
		return result
	var inst = scene.instance()
	get_root().add_child(inst)
	var players = find_all(inst, "AnimationPlayer", [])
	var meshes = find_all(inst, "MeshInstance", [])
	result["meshes"] = meshes.size()
	var skinned = 0
	var vertices = 0
	for m in meshes:
		if m.mesh != null:
			for s in range(m.mesh.get_surface_count()):
				vertices += m.mesh.surface_get_array_len(s)
		if m.skin != null or str(m.skeleton) != "":
			skinned += 1
	result["skinned"] = skinned
	result["vertices"] = vertices
	result["animations"] = []
	if players.empty():
		return result
	var player = players[0]
	var names = player.get_animation_list()
	result["animations"] = Array(names)
	if names.empty():
		return result
	var anim = player.get_animation(names[0])
	result["length"] = anim.length
	result["tracks"] = anim.get_track_count()
	result["key_step"] = anim.track_get_key_time(0, 1) if anim.track_get_key_count(0) > 1 else 0.0
	player.play(names[0])
	var positions = []
	for t in request["times"]:
		player.seek(t, true)
		positions.append(joint_positions(inst, request["joints"]))
	result["positions"] = positions
	inst.queue_free()
	return result


func _init():
	var f = File.new()
	if f.open("res://requests.json", File.READ) != OK:
		printerr("godot_check: no res://requests.json")
		quit(2)
		return
	var parsed = JSON.parse(f.get_as_text())
	f.close()
	var results = []
	for request in parsed.result:
		results.append(check(request))
	var out = File.new()
	out.open("res://results.json", File.WRITE)
	out.store_string(JSON.print(results))
	out.close()
	print("godot_check: %d scenes checked" % results.size())
	quit(0)
