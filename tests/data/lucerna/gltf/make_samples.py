#!/usr/bin/env python3
"""Writes lucerna's own glTF sample files (embedded buffers and images) next to this script:
metallic-roughness spheres, alpha modes, and a normal-mapped plane with and without tangents.
The Khronos samples in tests/data/gltf have no such files small enough to embed, so these are
written here. Rerun after changing one: `python3 tests/data/lucerna/gltf/make_samples.py`."""
import base64, json, math, os, struct, zlib

HERE = os.path.dirname(os.path.abspath(__file__))

def png(width, height, pixel):
    """An RGBA8 PNG of pixel(x, y) -> (r, g, b, a)."""
    rows = b"".join(b"\0" + bytes(c for x in range(width) for c in pixel(x, y)) for y in range(height))
    def chunk(kind, data):
        return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data) & 0xFFFFFFFF)
    return b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", width, height, 8, 6, 0, 0, 0)) + chunk(b"IDAT", zlib.compress(rows, 9)) + chunk(b"IEND", b"")

class Builder:
    def __init__(self):
        self.bin = bytearray()
        self.g = {"asset": {"version": "2.0", "generator": "lucerna make_samples.py"}, "scenes": [{"nodes": []}], "scene": 0,
                  "nodes": [], "meshes": [], "materials": [], "accessors": [], "bufferViews": [], "buffers": []}

    def view(self, data, stride=None):
        while len(self.bin) % 4:
            self.bin.append(0)
        v = {"buffer": 0, "byteOffset": len(self.bin), "byteLength": len(data)}
        if stride:
            v["byteStride"] = stride
        self.bin += data
        self.g["bufferViews"].append(v)
        return len(self.g["bufferViews"]) - 1

    def accessor(self, values, kind, component=5126):
        n = {"SCALAR": 1, "VEC2": 2, "VEC3": 3, "VEC4": 4}[kind]
        fmt = {5126: "f", 5125: "I", 5123: "H"}[component]
        flat = [c for v in values for c in (v if n > 1 else (v,))]
        a = {"bufferView": self.view(struct.pack("<%d%s" % (len(flat), fmt), *flat)), "componentType": component, "count": len(values), "type": kind}
        if kind == "VEC3" and component == 5126:
            a["min"] = [min(v[i] for v in values) for i in range(3)]
            a["max"] = [max(v[i] for v in values) for i in range(3)]
        self.g["accessors"].append(a)
        return len(self.g["accessors"]) - 1

    def image(self, data):
        self.g.setdefault("images", []).append({"bufferView": self.view(data), "mimeType": "image/png"})
        self.g.setdefault("textures", []).append({"source": len(self.g["images"]) - 1})
        return len(self.g["textures"]) - 1

    def geometry(self, positions, normals, uvs, indices, tangents=None):
        """Accessors for a mesh's data, which several meshes may share."""
        attributes = {"POSITION": self.accessor(positions, "VEC3"), "NORMAL": self.accessor(normals, "VEC3"), "TEXCOORD_0": self.accessor(uvs, "VEC2")}
        if tangents:
            attributes["TANGENT"] = self.accessor(tangents, "VEC4")
        return attributes, self.accessor(indices, "SCALAR", 5125)

    def mesh(self, name, geometry, material):
        attributes, indices = geometry
        self.g["meshes"].append({"name": name, "primitives": [{"attributes": dict(attributes), "indices": indices, "material": material}]})
        return len(self.g["meshes"]) - 1

    def node(self, name, mesh, translation):
        self.g["nodes"].append({"name": name, "mesh": mesh, "translation": translation})
        self.g["scenes"][0]["nodes"].append(len(self.g["nodes"]) - 1)

    def write(self, name):
        self.g["buffers"] = [{"byteLength": len(self.bin), "uri": "data:application/octet-stream;base64," + base64.b64encode(bytes(self.bin)).decode()}]
        with open(os.path.join(HERE, name), "w") as f:
            json.dump(self.g, f, indent=1)
            f.write("\n")

def sphere(rings=16, segments=24):
    p, n, uv, idx = [], [], [], []
    for r in range(rings + 1):
        theta = math.pi * r / rings
        for s in range(segments + 1):
            phi = 2 * math.pi * s / segments
            d = (math.sin(theta) * math.cos(phi), math.cos(theta), -math.sin(theta) * math.sin(phi))
            p.append(tuple(0.45 * c for c in d)); n.append(d); uv.append((s / segments, r / rings))
    for r in range(rings):
        for s in range(segments):
            a, b = r * (segments + 1) + s, (r + 1) * (segments + 1) + s
            idx += [a, b, a + 1, a + 1, b, b + 1]
    return p, n, uv, idx

def quad(half=0.5):
    return ([(-half, -half, 0), (half, -half, 0), (half, half, 0), (-half, half, 0)], [(0, 0, 1)] * 4, [(0, 1), (1, 1), (1, 0), (0, 0)], [0, 1, 2, 0, 2, 3])

# 5 x 5 spheres: metalness 0 to 1 bottom to top, roughness 0 to 1 left to right.
b = Builder()
ball = b.geometry(*sphere())
for row in range(5):
    for col in range(5):
        metallic, roughness = row / 4, col / 4
        b.g["materials"].append({"name": f"m{metallic:.2f} r{roughness:.2f}", "pbrMetallicRoughness": {"baseColorFactor": [0.9, 0.5, 0.2, 1.0], "metallicFactor": metallic, "roughnessFactor": roughness}})
        mesh = b.mesh(f"sphere {row} {col}", ball, len(b.g["materials"]) - 1)
        b.node(f"metallic {row} roughness {col}", mesh, [col - 2.0, row - 2.0, 0.0])
b.write("metal_rough_spheres.gltf")

# Alpha modes: an opaque backdrop; a MASK quad (cutoff 0.5) and a BLEND quad in front, both with
# a horizontal alpha ramp; the mask quad also double-sided.
b = Builder()
ramp = b.image(png(32, 32, lambda x, y: (255, 255, 255, int(255 * x / 31))))
b.g["materials"] = [
    {"name": "backdrop", "pbrMetallicRoughness": {"baseColorFactor": [0.2, 0.3, 0.8, 1.0], "metallicFactor": 0.0}},
    {"name": "mask", "alphaMode": "MASK", "alphaCutoff": 0.5, "doubleSided": True, "pbrMetallicRoughness": {"baseColorFactor": [1.0, 0.3, 0.1, 1.0], "baseColorTexture": {"index": ramp}, "metallicFactor": 0.0}},
    {"name": "blend", "alphaMode": "BLEND", "pbrMetallicRoughness": {"baseColorFactor": [0.1, 1.0, 0.2, 1.0], "baseColorTexture": {"index": ramp}, "metallicFactor": 0.0}},
]
qp, qn, quv, qi = quad()
back = b.mesh("backdrop", b.geometry([(x * 4, y * 2.4, -0.5) for x, y, z in qp], qn, quv, qi), 0)
b.node("backdrop", back, [0, 0, 0])
square = b.geometry(qp, qn, quv, qi)
b.node("mask quad", b.mesh("mask quad", square, 1), [-0.6, 0, 0])
b.node("blend quad", b.mesh("blend quad", square, 2), [0.6, 0, 0])
b.write("alpha_modes.gltf")

# A normal-mapped plane: rows of bumps in a tangent-space map (OpenGL convention, green up);
# the left plane has no TANGENT (MikkTSpace makes them), the right one gives them.
b = Builder()
def bump(x, y):
    u, v = (x + 0.5) / 64 * 4 * math.pi, (y + 0.5) / 64 * 4 * math.pi
    dx, dy = 0.6 * math.cos(u) * math.sin(v), -0.6 * math.sin(u) * math.cos(v)
    nx, ny, nz = -dx, dy, 1.0
    l = math.sqrt(nx * nx + ny * ny + nz * nz)
    return tuple(int(round((c / l * 0.5 + 0.5) * 255)) for c in (nx, ny, nz)) + (255,)
normal = b.image(png(64, 64, bump))
b.g["materials"] = [{"name": "bumps", "normalTexture": {"index": normal, "scale": 1.0}, "pbrMetallicRoughness": {"baseColorFactor": [0.8, 0.8, 0.8, 1.0], "metallicFactor": 0.0, "roughnessFactor": 0.4}}]
qp, qn, quv, qi = quad(0.9)
b.node("generated tangents", b.mesh("plane", b.geometry(qp, qn, quv, qi), 0), [-1.0, 0, 0])
b.node("file tangents", b.mesh("plane with tangents", b.geometry(qp, qn, quv, qi, tangents=[(1, 0, 0, 1)] * 4), 0), [1.0, 0, 0])
b.write("normal_mapped_planes.gltf")
