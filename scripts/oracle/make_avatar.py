"""A third-party-style avatar for the retargeting test, written with
pygltflib (not fuzzyface): a small face mesh whose morph targets carry
ARKit names spelled as other tools spell them, a target named nothing
ARKit knows, a second mesh without targets, a material and a node tree.

    python make_avatar.py OUT.glb [--gltf] [--suffix .001] [--second-buffer] [--vrm 1.0|0.x]

`--suffix S` appends S to every target name (Blender names duplicates
`jawOpen.001`); `--second-buffer` keeps the morph targets in a second
buffer (a data URI), as some exporters split their data. `--vrm 1.0` makes
it a VRM 1.0 avatar (`VRMC_vrm`: a bare humanoid skeleton, the presets
`happy`, `aa` and `blink`, and its three ARKit-named and one other target
as custom expressions); `--vrm 0.x` a VRM 0.x one (`VRM`: the groups
`Joy`, `A` and `Blink` with their presets, and `Fun_Custom`)."""

import struct
import sys

import pygltflib as g

# A 3 x 3 grid of vertices: the "face".
positions = [(x * 0.1, y * 0.1, 0.0) for y in range(3) for x in range(3)]
indices = []
for y in range(2):
    for x in range(2):
        a = y * 3 + x
        indices += [a, a + 1, a + 4, a, a + 4, a + 3]
import base64

names = ["blendShape1.jawOpen", "MouthSmile_L", "mouthSmileRight", "Custom_Frown", "eyeBlink_L"]
if "--suffix" in sys.argv:
    names = [n + sys.argv[sys.argv.index("--suffix") + 1] for n in names]
second = "--second-buffer" in sys.argv
# Each target moves one vertex up.
targets = [[(0.0, 0.02 if v == k else 0.0, 0.0) for v in range(9)] for k in range(len(names))]

blobs = [b"", b""]
views, accessors = [], []


def add(data, fmt, count, kind, ctype, target=None, bounds=None, buffer=0):
    blob = blobs[buffer]
    while len(blob) % 4:
        blob += b"\0"
    offset = len(blob)
    blob += b"".join(struct.pack(fmt, *d) if isinstance(d, tuple) else struct.pack(fmt, d) for d in data)
    blobs[buffer] = blob
    views.append(g.BufferView(buffer=buffer, byteOffset=offset, byteLength=len(blob) - offset, target=target))
    acc = g.Accessor(bufferView=len(views) - 1, componentType=ctype, count=count, type=kind)
    if bounds:
        acc.min, acc.max = bounds
    accessors.append(acc)
    return len(accessors) - 1


pos = add(positions, "<3f", 9, g.VEC3, g.FLOAT, g.ARRAY_BUFFER, ([0, 0, 0], [0.2, 0.2, 0]))
idx = add(indices, "<H", len(indices), g.SCALAR, g.UNSIGNED_SHORT, g.ELEMENT_ARRAY_BUFFER)
tgt = [add(t, "<3f", 9, g.VEC3, g.FLOAT, None, ([0, 0, 0], [0, 0.02, 0]), 1 if second else 0) for t in targets]
eye_pos = add(positions[:3], "<3f", 3, g.VEC3, g.FLOAT, g.ARRAY_BUFFER, ([0, 0, 0], [0.2, 0, 0]))

gltf = g.GLTF2(
    asset=g.Asset(generator="an avatar tool", version="2.0"),
    scene=0,
    scenes=[g.Scene(name="Avatar", nodes=[0])],
    nodes=[
        g.Node(name="AvatarRoot", children=[1, 2], translation=[0, 1.6, 0]),
        g.Node(name="Head", mesh=0),
        g.Node(name="Eyes", mesh=1),
    ],
    materials=[g.Material(name="Skin", pbrMetallicRoughness=g.PbrMetallicRoughness(baseColorFactor=[0.9, 0.7, 0.6, 1]))],
    meshes=[
        g.Mesh(
            name="Face",
            primitives=[g.Primitive(attributes=g.Attributes(POSITION=pos), indices=idx, material=0,
                                    targets=[{"POSITION": t} for t in tgt])],
            weights=[0.0] * len(names),
            extras={"targetNames": names},
        ),
        g.Mesh(name="EyeLine", primitives=[g.Primitive(attributes=g.Attributes(POSITION=eye_pos), mode=g.LINE_STRIP)]),
    ],
    accessors=accessors,
    bufferViews=views,
    buffers=[g.Buffer(byteLength=len(blobs[0]))]
    + ([g.Buffer(byteLength=len(blobs[1]), uri="data:application/octet-stream;base64," + base64.b64encode(blobs[1]).decode())] if second else []),
    extras={"made by": "scripts/oracle/make_avatar.py"},
)
vrm = sys.argv[sys.argv.index("--vrm") + 1] if "--vrm" in sys.argv else None
if vrm:
    # The humanoid bones VRM requires, as bare nodes under the root, in a
    # T-pose: (name, parent, position).
    bones = [("hips", None, (0, 1.0, 0)), ("spine", "hips", (0, 1.1, 0)), ("head", "spine", (0, 1.5, 0))]
    for side, x in (("left", 1), ("right", -1)):
        bones += [(f"{side}UpperLeg", "hips", (0.1 * x, 0.95, 0)), (f"{side}LowerLeg", f"{side}UpperLeg", (0.1 * x, 0.5, 0)),
                  (f"{side}Foot", f"{side}LowerLeg", (0.1 * x, 0.08, 0)), (f"{side}UpperArm", "spine", (0.2 * x, 1.4, 0)),
                  (f"{side}LowerArm", f"{side}UpperArm", (0.45 * x, 1.4, 0)), (f"{side}Hand", f"{side}LowerArm", (0.7 * x, 1.4, 0))]
    first = len(gltf.nodes)
    at = {name: first + k for k, (name, _, _) in enumerate(bones)}
    where = {name: pos for name, _, pos in bones}
    for name, parent, pos in bones:
        local = [p - q for p, q in zip(pos, where[parent])] if parent else list(pos)
        gltf.nodes.append(g.Node(name=name.capitalize(), translation=local,
                                 children=[at[c] for c, p, _ in bones if p == name] or None))
    gltf.scenes[0].nodes.append(at["hips"])
    gltf.extensionsUsed = ["VRMC_vrm" if vrm == "1.0" else "VRM"]
    bind = lambda k, w: {"node": 1, "index": k, "weight": w}
    if vrm == "1.0":
        expression = lambda *binds: {"morphTargetBinds": list(binds)}
        gltf.extensions = {"VRMC_vrm": {
            "specVersion": "1.0",
            "meta": {"name": "test avatar", "authors": ["make_avatar.py"], "licenseUrl": "https://vrm.dev/licenses/1.0/"},
            "humanoid": {"humanBones": {name: {"node": at[name]} for name, _, _ in bones}},
            "expressions": {
                "preset": {"happy": expression(bind(1, 1.0), bind(2, 1.0)), "aa": expression(bind(0, 1.0)),
                           "blink": expression(bind(4, 1.0))},
                "custom": {names[k]: expression(bind(k, 1.0)) for k in (1, 2, 3)},
            },
        }}
    else:
        group = lambda name, preset, *binds: {"name": name, "presetName": preset, "isBinary": False,
                                              "binds": [{"mesh": 0, "index": k, "weight": 100 * w} for k, w in binds]}
        gltf.extensions = {"VRM": {
            "exporterVersion": "make_avatar.py", "specVersion": "0.0",
            "meta": {"title": "test avatar", "version": "1", "author": "make_avatar.py"},
            "humanoid": {"humanBones": [{"bone": name, "node": at[name], "useDefaultValues": True} for name, _, _ in bones]},
            "blendShapeMaster": {"blendShapeGroups": [
                group("Joy", "joy", (1, 1.0), (2, 1.0)), group("A", "a", (0, 1.0)), group("Blink", "blink", (4, 1.0)),
                group("Fun_Custom", "unknown", (3, 1.0)),
            ]},
        }}
gltf.set_binary_blob(blobs[0])
gltf.save_binary(sys.argv[1])
# Also as .gltf: `python make_avatar.py OUT.glb --gltf` writes OUT.gltf with
# the buffer in a data URI, and OUT-bin.gltf with it in a .bin file beside
# it (pygltflib names it 0.bin).
if "--gltf" in sys.argv:
    base = sys.argv[1][: -len(".glb")]
    embedded = g.GLTF2.load_binary(sys.argv[1])
    embedded.convert_buffers(g.BufferFormat.DATAURI)
    embedded.save_json(base + ".gltf")
    external = g.GLTF2.load_binary(sys.argv[1])
    external.convert_buffers(g.BufferFormat.BINFILE)
    external.save_json(base + "-bin.gltf")
