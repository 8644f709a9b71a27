#!/usr/bin/env python3
"""Writes the hand-made glTF test files of gltf2mog (run from this folder).

features.gltf + features.bin: an interleaved position/normal accessor, a
sparse accessor, triangles, a strip, a fan (u8 indices), points and lines, a
TRS node hierarchy with a matrix child, a mesh used by two nodes, named and
unnamed materials, alpha blending, a camera without aspect ratio.
Box.glb: the public Box.gltf (see LICENSES.md) packed as a binary .glb.
Broken files: a node cycle, a missing buffer, an index out of range, a NaN
position, a truncated .glb.
"""
import base64, json, math, struct

def pad4(b, fill=b"\0"):
    return b + fill * ((4 - len(b) % 4) % 4)

class Buf:
    def __init__(self):
        self.data = b""
        self.views = []
    def view(self, payload, stride=None):
        self.data = pad4(self.data)
        v = {"buffer": 0, "byteOffset": len(self.data), "byteLength": len(payload)}
        if stride:
            v["byteStride"] = stride
        self.data += payload
        self.views.append(v)
        return len(self.views) - 1

f32 = lambda *xs: struct.pack("<%df" % len(xs), *xs)
b = Buf()
acc = []
def accessor(view, ctype, count, typ, offset=0, **kw):
    a = {"bufferView": view, "byteOffset": offset, "componentType": ctype, "count": count, "type": typ}
    a.update(kw)
    acc.append(a)
    return len(acc) - 1

# Quad, interleaved position + normal (stride 24), uv, u16 triangle indices.
quad = [(0, 0, 0), (1, 0, 0), (1, 0, -1), (0, 0, -1)]
inter = b"".join(f32(*p) + f32(0, 1, 0) for p in quad)
vi = b.view(inter, stride=24)
qpos = accessor(vi, 5126, 4, "VEC3", 0, min=[0, 0, -1], max=[1, 0, 0])
qnrm = accessor(vi, 5126, 4, "VEC3", 12)
quv = accessor(b.view(f32(0, 0, 1, 0, 1, 1, 0, 1)), 5126, 4, "VEC2")
qidx = accessor(b.view(struct.pack("<6H", 0, 1, 2, 0, 2, 3)), 5123, 6, "SCALAR")
# Strip of 5 vertices, no indices.
strip = [(0, 0, 0), (0, 1, 0), (1, 0, 0), (1, 1, 0), (2, 0, 0)]
spos = accessor(b.view(f32(*sum(strip, ()))), 5126, 5, "VEC3", min=[0, 0, 0], max=[2, 1, 0])
# Fan of a hexagon around its centre, u8 indices.
fan = [(0, 0, 0)] + [(math.cos(k * math.pi / 3), math.sin(k * math.pi / 3), 0) for k in range(6)]
fpos = accessor(b.view(f32(*sum(fan, ()))), 5126, 7, "VEC3", min=[-1, -1, 0], max=[1, 1, 0])
fidx = accessor(b.view(bytes([0, 1, 2, 3, 4, 5, 6, 1])), 5121, 8, "SCALAR")
# Sparse: a triangle whose vertex 1 is replaced by (0, 2, 0).
base = b.view(f32(0, 0, 0, 1, 0, 0, 0, 1, 0))
si = b.view(struct.pack("<H", 1) + b"\0\0")
sv = b.view(f32(0, 2, 0))
sparse = accessor(base, 5126, 3, "VEC3", min=[0, 0, 0], max=[0, 2, 0],
                  sparse={"count": 1, "indices": {"bufferView": si, "componentType": 5123}, "values": {"bufferView": sv}})
# Points and lines (skipped, counted).
ppos = accessor(b.view(f32(0, 0, 0, 1, 1, 1)), 5126, 2, "VEC3", min=[0, 0, 0], max=[1, 1, 1])

doc = {
    "asset": {"version": "2.0", "generator": "gltf2mog make_gltf.py"},
    "scene": 0,
    "scenes": [{"nodes": [0, 4]}],
    "nodes": [
        {"name": "building", "translation": [10, 0, -5], "rotation": [0, math.sin(math.pi / 4), 0, math.cos(math.pi / 4)],
         "scale": [2, 2, 2], "children": [1, 2]},
        {"name": "floor 1", "mesh": 0},
        {"name": "floor 2", "mesh": 0, "matrix": [1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 3, 0, 1], "children": [3]},
        {"name": "camera", "camera": 0, "translation": [0, 1.5, 5]},
        {"name": "odds", "mesh": 1, "scale": [-1, 1, 1]},
    ],
    "cameras": [{"type": "perspective", "name": "eye level", "perspective": {"yfov": 0.8, "znear": 0.1}}],
    "meshes": [
        {"name": "slab", "primitives": [
            {"attributes": {"POSITION": qpos, "NORMAL": qnrm, "TEXCOORD_0": quv}, "indices": qidx, "material": 0}]},
        {"name": "odds and ends", "primitives": [
            {"attributes": {"POSITION": spos}, "mode": 5, "material": 1},
            {"attributes": {"POSITION": fpos}, "indices": fidx, "mode": 6, "material": 2},
            {"attributes": {"POSITION": sparse}},
            {"attributes": {"POSITION": ppos}, "mode": 0},
            {"attributes": {"POSITION": ppos}, "mode": 1},
        ]},
    ],
    "materials": [
        {"name": "Brushed Steel", "pbrMetallicRoughness": {"baseColorFactor": [0.6, 0.6, 0.62, 1], "metallicFactor": 1, "roughnessFactor": 0.3}},
        {"name": "Glass", "alphaMode": "BLEND", "pbrMetallicRoughness": {"baseColorFactor": [0.9, 0.95, 0.9, 0.25], "metallicFactor": 0, "roughnessFactor": 0.05}},
        {"pbrMetallicRoughness": {"baseColorFactor": [0.2, 0.4, 0.1, 1], "metallicFactor": 0}},
    ],
    "accessors": acc,
    "bufferViews": b.views,
    "buffers": [{"byteLength": len(b.data), "uri": "features.bin"}],
}
open("features.bin", "wb").write(b.data)
open("features.gltf", "w").write(json.dumps(doc, indent=1) + "\n")

# Box.glb from Box.gltf: the same document with its buffer in the BIN chunk.
box = json.load(open("Box.gltf"))
data = base64.b64decode(box["buffers"][0]["uri"].split(",", 1)[1])
del box["buffers"][0]["uri"]
js = pad4(json.dumps(box, separators=(",", ":")).encode(), b" ")
bin_ = pad4(data)
glb = b"glTF" + struct.pack("<II", 2, 12 + 8 + len(js) + 8 + len(bin_))
glb += struct.pack("<I4s", len(js), b"JSON") + js + struct.pack("<I4s", len(bin_), b"BIN\0") + bin_
open("Box.glb", "wb").write(glb)
open("broken_truncated.glb", "wb").write(glb[: len(glb) - 100])

def tiny(extra_nodes=None, positions=(0, 0, 0, 1, 0, 0, 0, 1, 0), indices=(0, 1, 2), uri=None):
    pos = f32(*positions)
    idx = pad4(struct.pack("<%dH" % len(indices), *indices))
    data = pos + idx
    d = {
        "asset": {"version": "2.0"}, "scene": 0, "scenes": [{"nodes": [0]}],
        "nodes": extra_nodes or [{"mesh": 0}],
        "meshes": [{"primitives": [{"attributes": {"POSITION": 0}, "indices": 1}]}],
        "accessors": [
            {"bufferView": 0, "componentType": 5126, "count": len(positions) // 3, "type": "VEC3", "min": [0, 0, 0], "max": [1, 1, 0]},
            {"bufferView": 1, "componentType": 5123, "count": len(indices), "type": "SCALAR"}],
        "bufferViews": [{"buffer": 0, "byteOffset": 0, "byteLength": len(pos)},
                        {"buffer": 0, "byteOffset": len(pos), "byteLength": len(indices) * 2}],
        "buffers": [{"byteLength": len(data), "uri": uri or ("data:application/octet-stream;base64," + base64.b64encode(data).decode())}],
    }
    return json.dumps(d, indent=1) + "\n"

open("broken_cycle.gltf", "w").write(tiny([{"mesh": 0, "children": [1]}, {"children": [2]}, {"children": [1]}]))
open("broken_missing_buffer.gltf", "w").write(tiny(uri="missing.bin"))
open("broken_index.gltf", "w").write(tiny(indices=(0, 1, 7)))
open("broken_nan.gltf", "w").write(tiny(positions=(0, 0, 0, float("nan"), 0, 0, 0, 1, 0)))
