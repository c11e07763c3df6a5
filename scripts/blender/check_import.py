"""Imports fuzzyface's glb files into Blender (bpy) and checks what a
Blender user gets: names, units, shape keys, the jaw bone and the animation.

    python check_import.py STILL.glb ANIMATED.glb FRAMES

Prints what it found and exits non-zero with a message on a mismatch."""

import sys

import bpy

still, animated, frames = sys.argv[1], sys.argv[2], int(sys.argv[3])
problems = []


def check(ok, message):
    print(("ok   " if ok else "FAIL ") + message)
    if not ok:
        problems.append(message)


def load(path):
    bpy.ops.wm.read_factory_settings(use_empty=True)
    before = set(bpy.data.objects)
    bpy.ops.import_scene.gltf(filepath=path)
    return [o for o in bpy.data.objects if o not in before]


def fcurves(action):
    """The action's F-curves (Blender 4.4+ keeps them in layered channel bags)."""
    if hasattr(action, "fcurves") and len(action.fcurves):
        return list(action.fcurves)
    out = []
    for layer in getattr(action, "layers", []):
        for strip in layer.strips:
            for bag in getattr(strip, "channelbags", []):
                out += list(bag.fcurves)
    return out


for path, animated_file in [(still, False), (animated, True)]:
    print(f"== {path}")
    objects = load(path)
    # The importer adds a shape to draw the bones with; it is not the face.
    shapes = {b.custom_shape for o in objects if o.type == "ARMATURE" for b in o.pose.bones}
    objects = [o for o in objects if o not in shapes]
    by_type = {}
    for o in objects:
        by_type.setdefault(o.type, []).append(o)
    meshes, rigs = by_type.get("MESH", []), by_type.get("ARMATURE", [])
    check(len(meshes) == 1 and len(rigs) == 1, f"one mesh and one armature (found {', '.join(o.name + ' ' + o.type for o in objects)})")
    if not meshes or not rigs:
        continue
    mesh, rig = meshes[0], rigs[0]
    want = "fuzzyface_head_mesh" if animated_file else "fuzzyface_head"
    check(mesh.name == want, f"the mesh object is `{want}` (found `{mesh.name}`)")
    check(rig.name == "fuzzyface_rig", f"the armature is `fuzzyface_rig` (found `{rig.name}`)")
    bones = sorted(b.name for b in rig.data.bones)
    check(bones == ["body", "eye_left", "eye_right", "head", "jaw"], f"bones body, head, jaw, eye_left, eye_right (found {bones})")
    check(mesh.parent == rig, "the mesh is parented to the armature")
    height = mesh.dimensions.z
    check(0.2 < height < 0.5, f"the head and bust are {height:.3f} m tall (glTF metres)")
    keys = mesh.data.shape_keys.key_blocks if mesh.data.shape_keys else []
    check(len(keys) == 39, f"39 shape keys (Basis, 34 muscles, 2 blinks, 2 lid follows; found {len(keys)})")
    names = [k.name for k in keys]
    check("zygomatic_major_left" in names and "orbicularis_oculi_orbitalis_right" in names, "shape keys named by muscle and side")
    if not animated_file:
        smile = keys["zygomatic_major_left"].value if "zygomatic_major_left" in names else 0
        check(smile > 0.5, f"the still pose's weights are set (zygomatic_major_left {smile:.3f})")
        continue
    anim = mesh.data.shape_keys.animation_data
    action = anim.action if anim else None
    curves = fcurves(action) if action else []
    key_curves = [c for c in curves if c.data_path.startswith("key_blocks[")]
    check(len(key_curves) == 38, f"38 shape-key curves (34 muscles, 2 blinks, 2 lid follows; found {len(key_curves)})")
    if key_curves:
        counts = {len(c.keyframe_points) for c in key_curves}
        check(counts == {frames}, f"{frames} keyframes on each (found {sorted(counts)})")
    jaw = rig.animation_data.action if rig.animation_data else None
    jaw_curves = [c for c in fcurves(jaw) if "jaw" in c.data_path] if jaw else []
    check(len(jaw_curves) >= 4, f"the jaw bone's rotation is animated ({len(jaw_curves)} curves)")
    # Somewhere in the timeline the smile is on and later off again.
    scene = bpy.context.scene
    values = []
    for f in range(scene.frame_start, scene.frame_end + 1, 5):
        scene.frame_set(f)
        values.append(keys["zygomatic_major_left"].value)
    check(max(values) > 0.5 and values[-1] < max(values) - 0.3, f"zygomatic_major_left over time rises to {max(values):.2f} and falls to {values[-1]:.2f}")

if problems:
    print(f"{len(problems)} problem(s)")
    sys.exit(1)
print("blender import: ok")
