"""A third-party-style avatar for the retargeting test, written with
pygltflib (not fuzzyface): a small face mesh whose morph targets carry
ARKit names spelled as other tools spell them, a target named nothing
ARKit knows, a second mesh without targets, a material and a node tree.

    python make_avatar.py OUT.glb [--gltf] [--suffix .001] [--second-buffer]

`--suffix S` appends S to every target name (Blender names duplicates
`jawOpen.001`); `--second-buffer` keeps the morph targets in a second
buffer (a data URI), as some exporters split their data."""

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
