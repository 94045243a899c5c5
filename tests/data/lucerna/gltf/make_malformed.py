#!/usr/bin/env python3
"""Writes the malformed glTF files next to this script, each breaking one rule, from a
triangle written here (not from the sample files). Rerun after changing a rule:
`python3 tests/data/lucerna/gltf/make_malformed.py`."""
import base64, copy, json, os, struct

HERE = os.path.dirname(os.path.abspath(__file__))

def triangle():
    indices = struct.pack("<3H", 0, 1, 2) + b"\0\0"
    positions = struct.pack("<9f", 0, 0, 0, 1, 0, 0, 0, 1, 0)
    data = indices + positions
    return {
        "asset": {"version": "2.0"},
        "scenes": [{"nodes": [0]}],
        "nodes": [{"mesh": 0}],
        "meshes": [{"primitives": [{"attributes": {"POSITION": 1}, "indices": 0}]}],
        "buffers": [{"byteLength": len(data), "uri": "data:application/octet-stream;base64," + base64.b64encode(data).decode()}],
        "bufferViews": [
            {"buffer": 0, "byteOffset": 0, "byteLength": 6},
            {"buffer": 0, "byteOffset": 8, "byteLength": 36},
        ],
        "accessors": [
            {"bufferView": 0, "componentType": 5123, "count": 3, "type": "SCALAR"},
            {"bufferView": 1, "componentType": 5126, "count": 3, "type": "VEC3", "min": [0, 0, 0], "max": [1, 1, 0]},
        ],
    }

def index_out_of_range(g):
    data = struct.pack("<3H", 0, 1, 7) + b"\0\0" + struct.pack("<9f", 0, 0, 0, 1, 0, 0, 0, 1, 0)
    g["buffers"][0]["uri"] = "data:application/octet-stream;base64," + base64.b64encode(data).decode()

def view_past_buffer(g):
    g["bufferViews"][1]["byteLength"] = 400

def accessor_past_view(g):
    g["accessors"][1]["byteOffset"] = 12

def absurd_vertex_count(g):
    g["accessors"][1]["count"] = 1_000_000_000

def cyclic_nodes(g):
    g["nodes"] = [{"mesh": 0}, {"children": [2]}, {"children": [1]}]

def missing_buffer_file(g):
    g["buffers"][0]["uri"] = "not_here.bin"

def bad_base64(g):
    g["buffers"][0]["uri"] = "data:application/octet-stream;base64,AAAB*AAC"

def unknown_required_extension(g):
    g["extensionsUsed"] = ["EXT_made_up"]
    g["extensionsRequired"] = ["EXT_made_up"]

def position_wrong_type(g):
    g["accessors"][1]["componentType"] = 5121

def no_position(g):
    g["meshes"][0]["primitives"][0]["attributes"] = {"NORMAL": 1}

def dangling_accessor_index(g):
    g["meshes"][0]["primitives"][0]["attributes"]["POSITION"] = 9

def short_buffer(g):
    g["buffers"][0]["byteLength"] = 4000

for rule in [index_out_of_range, view_past_buffer, accessor_past_view, absurd_vertex_count, cyclic_nodes, missing_buffer_file,
             bad_base64, unknown_required_extension, position_wrong_type, no_position, dangling_accessor_index, short_buffer]:
    g = triangle()
    rule(g)
    with open(os.path.join(HERE, rule.__name__ + ".gltf"), "w") as f:
        json.dump(g, f, indent=1)
        f.write("\n")

# A GLB whose JSON chunk claims more bytes than the file has.
body = json.dumps(triangle()).encode()
body += b" " * (-len(body) % 4)
glb = struct.pack("<4sII", b"glTF", 2, 12 + 8 + len(body)) + struct.pack("<I4s", len(body) + 64, b"JSON") + body
with open(os.path.join(HERE, "truncated_chunk.glb"), "wb") as f:
    f.write(glb)

# A well-formed GLB: the triangle with its buffer in the binary chunk (the loader's GLB path).
g = triangle()
data = struct.pack("<3H", 0, 1, 2) + b"\0\0" + struct.pack("<9f", 0, 0, 0, 1, 0, 0, 0, 1, 0)
del g["buffers"][0]["uri"]
body = json.dumps(g).encode()
body += b" " * (-len(body) % 4)
glb = struct.pack("<4sII", b"glTF", 2, 12 + 8 + len(body) + 8 + len(data))
glb += struct.pack("<I4s", len(body), b"JSON") + body + struct.pack("<I4s", len(data), b"BIN\0") + data
with open(os.path.join(HERE, "triangle.glb"), "wb") as f:
    f.write(glb)
