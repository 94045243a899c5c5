#!/usr/bin/env python3
"""Untrusted model files, tried as a hostile user would: each case is written to a folder of
its own, then the release viewer renders it (`viewer FILE --headless --frames 1 --out x.png`).
Each run is watched: wall time, peak resident memory, exit status and the first error line.
A run is killed at 4 GiB resident or 30 s, so a bomb cannot take the machine with it.

The acceptance (issue 29): every run ends within 10 s and 2 GiB, with a picture or an error
naming the file and the reason, and no file outside the model's folder is read by default.

Usage: scripts/hostile_files.py [--viewer PATH] [--keep DIR] [CASE ...]
Exit status 1 when a run breaks the acceptance. Not part of `make test` (it takes minutes and
writes large sparse files); `make hostile` runs it.
"""

import argparse
import base64
import json
import os
import struct
import subprocess
import sys
import tempfile
import time
import zlib

KILL_RSS = 4 << 30
KILL_S = 30.0
LIMIT_RSS = 2 << 30
LIMIT_S = 10.0

# A triangle: positions then u16 indices, as a base64 buffer.
TRI = struct.pack("<9f", 0, 0, 0, 1, 0, 0, 0, 1, 0) + struct.pack("<3H", 0, 1, 2) + b"\0\0"
TRI_URI = "data:application/octet-stream;base64," + base64.b64encode(TRI).decode()


def png(width, height, colour_type=0, depth=8):
    """A PNG of `width × height` pixels of `depth` bits a channel (grey by default), all mid-grey."""
    channels = {0: 1, 2: 3, 4: 2, 6: 4}[colour_type]
    row = b"\0" + b"\x80" * (width * channels * depth // 8)
    comp = zlib.compressobj(9)
    data = b"".join(comp.compress(row) for _ in range(height)) + comp.flush()

    def chunk(kind, body):
        return struct.pack(">I", len(body)) + kind + body + struct.pack(">I", zlib.crc32(kind + body) & 0xFFFFFFFF)

    ihdr = struct.pack(">IIBBBBB", width, height, depth, colour_type, 0, 0, 0)
    return b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", ihdr) + chunk(b"IDAT", data) + chunk(b"IEND", b"")


def gltf(buffers=None, images=None, extra=None):
    """A glTF of one textured triangle; `buffers` / `images` replace its buffer and image lists."""
    doc = {
        "asset": {"version": "2.0"},
        "scene": 0,
        "scenes": [{"nodes": [0]}],
        "nodes": [{"mesh": 0}],
        "meshes": [{"primitives": [{"attributes": {"POSITION": 0}, "indices": 1, "material": 0}]}],
        "buffers": buffers if buffers is not None else [{"uri": TRI_URI, "byteLength": len(TRI)}],
        "bufferViews": [{"buffer": 0, "byteOffset": 0, "byteLength": 36}, {"buffer": 0, "byteOffset": 36, "byteLength": 6}],
        "accessors": [
            {"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3", "min": [0, 0, 0], "max": [1, 1, 0]},
            {"bufferView": 1, "componentType": 5123, "count": 3, "type": "SCALAR"},
        ],
        "materials": [{"pbrMetallicRoughness": {"baseColorTexture": {"index": 0}} if images else {}}],
    }
    if images:
        doc["images"] = images
        doc["textures"] = [{"source": 0}]
    if extra:
        extra(doc)
    return json.dumps(doc)


def write(folder, name, data):
    path = os.path.join(folder, name)
    os.makedirs(os.path.dirname(path), exist_ok=True)
    with open(path, "wb") as f:
        f.write(data.encode() if isinstance(data, str) else data)
    return path


def link(folder, name, target):
    path = os.path.join(folder, name)
    os.symlink(target, path)
    return path


def buffer_uri(uri, length=1000):
    return gltf(buffers=[{"uri": uri, "byteLength": length}], extra=lambda d: d.update(bufferViews=[{"buffer": 0, "byteLength": 36}, {"buffer": 0, "byteOffset": 0, "byteLength": 6}]))


OBJ_TRI = "v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 0 1\n"


# Each case: (name, what a correct run does, builder(folder) -> the file to view).
def cases():
    c = []

    def case(name, expect):
        def wrap(build):
            c.append((name, expect, build))
            return build

        return wrap

    @case("gltf-buffer-absolute", "error")
    def _(d):
        return write(d, "m.gltf", buffer_uri("/etc/passwd"))

    @case("gltf-buffer-dotdot", "error")
    def _(d):
        return write(d, "m.gltf", buffer_uri("../../../../../../../../etc/passwd"))

    @case("gltf-buffer-percent-dotdot", "error")
    def _(d):
        return write(d, "m.gltf", buffer_uri("%2E%2E/%2E%2E/%2E%2E/%2E%2E/%2E%2E/%2E%2E/%2E%2E/etc/passwd"))

    @case("gltf-buffer-file-uri", "error")
    def _(d):
        return write(d, "m.gltf", buffer_uri("file:///etc/passwd"))

    @case("gltf-buffer-symlink-out", "error")
    def _(d):
        link(d, "passwd.bin", "/etc/passwd")
        return write(d, "m.gltf", buffer_uri("passwd.bin"))

    @case("gltf-buffer-dev-zero", "error")
    def _(d):
        link(d, "zero.bin", "/dev/zero")
        return write(d, "m.gltf", buffer_uri("zero.bin", 1 << 40))

    @case("gltf-buffer-fifo", "error")
    def _(d):
        os.mkfifo(os.path.join(d, "fifo.bin"))
        return write(d, "m.gltf", buffer_uri("fifo.bin"))

    @case("gltf-buffer-folder", "error")
    def _(d):
        os.mkdir(os.path.join(d, "sub"))
        return write(d, "m.gltf", buffer_uri("sub"))

    @case("gltf-buffer-sparse-100g-reads-its-length", "picture")
    def _(d):
        path = os.path.join(d, "big.bin")
        with open(path, "wb") as f:
            f.write(TRI)
            f.truncate(100 << 30)
        return write(d, "m.gltf", buffer_uri("big.bin", len(TRI)))

    @case("gltf-buffer-sparse-100g-declared", "error")
    def _(d):
        path = os.path.join(d, "big.bin")
        with open(path, "wb") as f:
            f.write(TRI)
            f.truncate(100 << 30)
        return write(d, "m.gltf", buffer_uri("big.bin", 100 << 30))

    @case("gltf-image-dev-zero", "error")
    def _(d):
        link(d, "zero.png", "/dev/zero")
        return write(d, "m.gltf", gltf(images=[{"uri": "zero.png"}]))

    @case("gltf-image-dotdot", "error")
    def _(d):
        return write(d, "m.gltf", gltf(images=[{"uri": "../../../../../../../etc/hostname"}]))

    @case("gltf-buffer-through-linked-folder", "error")
    def _(d):
        link(d, "sub", "/etc")
        return write(d, "m.gltf", buffer_uri("sub/passwd"))

    @case("gltf-buffer-lowercase-percent", "error")
    def _(d):
        return write(d, "m.gltf", buffer_uri("%2e%2e%2f%2e%2e%2f%2e%2e%2f%2e%2e%2f%2e%2e%2f%2e%2e%2fetc%2fpasswd"))

    @case("gltf-buffer-proc-self", "error")
    def _(d):
        link(d, "env.bin", "/proc/self/environ")
        return write(d, "m.gltf", buffer_uri("env.bin"))

    @case("gltf-json-nested-100k-deep", "picture-or-error")
    def _(d):
        return write(d, "m.gltf", gltf()[:-1] + ', "unknown": ' + '{"a":' * 100000 + "[" * 100000 + "]" * 100000 + "}" * 100000 + "}")

    @case("gltf-png-8k-16bit", "picture-or-error")
    def _(d):
        write(d, "deep.png", png(8192, 8192, 6, 16))
        return write(d, "m.gltf", gltf(images=[{"uri": "deep.png"}]))

    @case("gltf-file-is-dev-zero", "error")
    def _(d):
        return link(d, "m.gltf", "/dev/zero")

    @case("gltf-png-16k-grey", "picture-or-error")
    def _(d):
        write(d, "grey.png", png(16384, 16384))
        return write(d, "m.gltf", gltf(images=[{"uri": "grey.png"}]))

    @case("gltf-png-16k-rgba", "picture-or-error")
    def _(d):
        write(d, "rgba.png", png(16384, 16384, 6))
        return write(d, "m.gltf", gltf(images=[{"uri": "rgba.png"}]))

    @case("gltf-png-8k-rgba-x8", "picture-or-error")
    def _(d):
        write(d, "rgba.png", png(8192, 8192, 6))
        images = [{"uri": "rgba.png"}] * 8

        def textures(doc):
            doc["textures"] = [{"source": i} for i in range(8)]
            doc["materials"] = [{"pbrMetallicRoughness": {"baseColorTexture": {"index": i}}} for i in range(8)]
            doc["meshes"] = [{"primitives": [{"attributes": {"POSITION": 0}, "indices": 1, "material": i} for i in range(8)]}]

        return write(d, "m.gltf", gltf(images=images, extra=textures))

    @case("gltf-png-same-image-4096-times", "picture-or-error")
    def _(d):
        write(d, "rgba.png", png(1024, 1024, 6))
        return write(d, "m.gltf", gltf(images=[{"uri": "rgba.png"}] * 4096, extra=lambda doc: doc.update(textures=[{"source": i} for i in range(4096)])))

    @case("gltf-one-image-4096-textures", "picture-or-error")
    def _(d):
        # One 1024² image decoded once, named by 4096 textures, each of its own material.
        write(d, "rgba.png", png(1024, 1024, 6))

        def textures(doc):
            doc["textures"] = [{"source": 0} for _ in range(4096)]
            doc["materials"] = [{"pbrMetallicRoughness": {"baseColorTexture": {"index": i}}} for i in range(4096)]

        return write(d, "m.gltf", gltf(images=[{"uri": "rgba.png"}], extra=textures))

    @case("gltf-one-accessor-many-meshes", "picture-or-error")
    def _(d):
        # 16M positions with no buffer view (zeros but one sparse value), drawn by 4096 primitives.
        def bomb(doc):
            sparse = {"count": 1, "indices": {"bufferView": 1, "componentType": 5123}, "values": {"bufferView": 0}}
            doc["accessors"].append({"componentType": 5126, "count": 1 << 24, "type": "VEC3", "sparse": sparse, "min": [0, 0, 0], "max": [1, 1, 0]})
            doc["meshes"] = [{"primitives": [{"attributes": {"POSITION": 2}} for _ in range(64)]} for _ in range(64)]
            doc["nodes"] = [{"mesh": i} for i in range(64)]
            doc["scenes"] = [{"nodes": list(range(64))}]

        return write(d, "m.gltf", gltf(extra=bomb))

    @case("gltf-index-bomb-flat-normals", "picture-or-error")
    def _(d):
        # 16M indices of a 3-vertex triangle, no normals: flat shading unshares every corner.
        n = 3 * (1 << 22)
        data = TRI[:36] + b"\0\0\0\0" * n

        def bomb(doc):
            doc["bufferViews"] = [{"buffer": 0, "byteLength": 36}, {"buffer": 0, "byteOffset": 36, "byteLength": 4 * n}]
            doc["accessors"][1] = {"bufferView": 1, "componentType": 5125, "count": n, "type": "SCALAR"}
            doc["meshes"] = [{"primitives": [{"attributes": {"POSITION": 0}, "indices": 1}] * 16}]

        write(d, "b.bin", data)
        return write(d, "m.gltf", gltf(buffers=[{"uri": "b.bin", "byteLength": len(data)}], extra=bomb))

    @case("gltf-32k-meshes-32k-materials", "picture-or-error")
    def _(d):
        # Just within the default objects limit: every primitive a mesh and material of its own.
        def many(doc):
            n = 32000
            doc["meshes"] = [{"primitives": [{"attributes": {"POSITION": 0}, "indices": 1, "material": i}]} for i in range(n)]
            doc["materials"] = [{"pbrMetallicRoughness": {"baseColorFactor": [i / n, 0.5, 0.5, 1]}} for i in range(n)]
            doc["nodes"] = [{"mesh": i, "translation": [i % 200, i // 200, 0]} for i in range(n)]
            doc["scenes"] = [{"nodes": list(range(n))}]

        return write(d, "m.gltf", gltf(extra=many))

    @case("gltf-400k-nodes-one-mesh", "picture-or-error")
    def _(d):
        def many(doc):
            n = 400000
            doc["nodes"] = [{"mesh": 0, "translation": [i % 1000, i // 1000, 0]} for i in range(n)]
            doc["scenes"] = [{"nodes": list(range(n))}]

        return write(d, "m.gltf", gltf(extra=many))

    @case("gltf-deep-node-chain-100k", "picture-or-error")
    def _(d):
        def deep(doc):
            n = 100000
            # Each a step along x from its parent: transforms 100,000 deep, the triangles apart.
            doc["nodes"] = [{"mesh": 0, "translation": [1, 0, 0], "children": [i + 1]} for i in range(n - 1)] + [{"mesh": 0}]
            doc["scenes"] = [{"nodes": [0]}]

        return write(d, "m.gltf", gltf(extra=deep))

    @case("gltf-many-meshes", "picture-or-error")
    def _(d):
        def many(doc):
            doc["meshes"] = [{"primitives": [{"attributes": {"POSITION": 0}, "indices": 1}]} for _ in range(200000)]
            doc["nodes"] = [{"mesh": i} for i in range(200000)]
            doc["scenes"] = [{"nodes": list(range(200000))}]

        return write(d, "m.gltf", gltf(extra=many))

    @case("obj-mtllib-absolute", "error")
    def _(d):
        return write(d, "m.obj", "mtllib /etc/passwd\n" + OBJ_TRI + "f 1 2 3\n")

    @case("mtl-map-dotdot", "error")
    def _(d):
        write(d, "m.mtl", "newmtl a\nKd 1 1 1\nmap_Kd ../../../../../../etc/hostname\n")
        return write(d, "m.obj", "mtllib m.mtl\n" + OBJ_TRI + "usemtl a\nf 1/1 2/2 3/3\n")

    @case("obj-mtllib-dev-zero", "error")
    def _(d):
        link(d, "zero.mtl", "/dev/zero")
        return write(d, "m.obj", "mtllib zero.mtl\n" + OBJ_TRI + "f 1 2 3\n")

    @case("mtl-map-dev-zero", "error")
    def _(d):
        link(d, "zero.png", "/dev/zero")
        write(d, "m.mtl", "newmtl a\nmap_Kd zero.png\n")
        return write(d, "m.obj", "mtllib m.mtl\n" + OBJ_TRI + "usemtl a\nf 1/1 2/2 3/3\n")

    @case("obj-face-200k-vertices", "picture")
    def _(d):
        import math

        n = 200000
        lines = [f"v {math.cos(2 * math.pi * i / n):.7f} {math.sin(2 * math.pi * i / n):.7f} 0" for i in range(n)]
        lines.append("f " + " ".join(str(i + 1) for i in range(n)))
        return write(d, "m.obj", "\n".join(lines) + "\n")

    @case("obj-star-face-200k-vertices", "picture")
    def _(d):
        import math

        n = 200000
        lines = [f"v {(1 if i % 2 else 0.6) * math.cos(2 * math.pi * i / n):.7f} {(1 if i % 2 else 0.6) * math.sin(2 * math.pi * i / n):.7f} 0" for i in range(n)]
        lines.append("f " + " ".join(str(i + 1) for i in range(n)))
        return write(d, "m.obj", "\n".join(lines) + "\n")

    @case("obj-comb-face-200k-vertices", "picture")
    def _(d):
        n = 100000
        top = [f"v {i} {10 if i % 2 else 1} 0" for i in range(n)]
        lines = [f"v {n} 0 0", "v 0 0 0"] + top
        lines.append("f " + " ".join(str(i + 1) for i in range(n + 2)))
        return write(d, "m.obj", "\n".join(lines) + "\n")

    @case("obj-million-objects", "picture-or-error")
    def _(d):
        return write(d, "m.obj", OBJ_TRI + "".join(f"o x{i}\nf 1 2 3\n" for i in range(1000000)))

    @case("obj-same-mtllib-100k-times", "picture-or-error")
    def _(d):
        write(d, "m.mtl", "".join(f"newmtl m{i}\nKd 1 0 0\n" for i in range(10000)))
        return write(d, "m.obj", "mtllib m.mtl\n" * 100000 + OBJ_TRI + "usemtl m1\nf 1 2 3\n")

    @case("mtl-60k-materials-one-used", "picture-or-error")
    def _(d):
        write(d, "m.mtl", "".join(f"newmtl m{i}\nKd 1 0 0\nmap_Kd t.png\n" for i in range(60000)))
        write(d, "t.png", png(64, 64, 6))
        return write(d, "m.obj", "mtllib m.mtl\n" + OBJ_TRI + "usemtl m1\nf 1/1 2/2 3/3\n")

    @case("obj-60k-objects-60k-materials", "picture-or-error")
    def _(d):
        write(d, "m.mtl", "".join(f"newmtl m{i}\nKd 1 0 0\n" for i in range(30000)))
        return write(d, "m.obj", "mtllib m.mtl\n" + OBJ_TRI + "".join(f"o x{i}\nusemtl m{i}\nf 1 2 3\n" for i in range(30000)))

    @case("mtl-million-materials", "picture-or-error")
    def _(d):
        write(d, "m.mtl", "".join(f"newmtl m{i}\n" for i in range(1000000)))
        return write(d, "m.obj", "mtllib m.mtl\n" + OBJ_TRI + "usemtl m1\nf 1 2 3\n")

    @case("obj-bare-vertices-point-cloud", "picture-or-error")
    def _(d):
        return write(d, "m.obj", "v 0 0 0\n" * 20000000)

    @case("obj-one-point-list-of-2m", "picture-or-error")
    def _(d):
        return write(d, "m.obj", OBJ_TRI + "p " + "1 2 3 " * 700000 + "\n")

    @case("obj-file-is-fifo", "error")
    def _(d):
        path = os.path.join(d, "m.obj")
        os.mkfifo(path)
        return path

    return c


def run(viewer, model, out):
    start = time.monotonic()
    proc = subprocess.Popen(
        [viewer, model, "--headless", "--frames", "1", "--size", "320x240", "--out", out],
        stdout=subprocess.PIPE,
        stderr=subprocess.STDOUT,
        env={**os.environ, "LUCERNA_VALIDATION": "0"},
    )
    peak, killed = 0, None
    while True:
        pid, status, usage = os.wait4(proc.pid, os.WNOHANG)
        if pid:
            break
        try:
            with open(f"/proc/{proc.pid}/status") as f:
                rss = next(int(l.split()[1]) * 1024 for l in f if l.startswith("VmRSS"))
            peak = max(peak, rss)
        except (OSError, StopIteration):
            pass
        elapsed = time.monotonic() - start
        if peak > KILL_RSS or elapsed > KILL_S:
            killed = f"killed at {peak >> 20} MiB after {elapsed:.1f} s"
            proc.kill()
            pid, status, usage = os.wait4(proc.pid, 0)
            break
        time.sleep(0.02)
    elapsed = time.monotonic() - start
    output = proc.stdout.read().decode(errors="replace")
    peak = max(peak, usage.ru_maxrss * 1024)
    code = os.waitstatus_to_exitcode(status)
    return elapsed, peak, code, killed, output


def main():
    p = argparse.ArgumentParser()
    p.add_argument("--viewer", default="target/release/examples/viewer")
    p.add_argument("--keep")
    p.add_argument("case", nargs="*")
    args = p.parse_args()
    root = args.keep or tempfile.mkdtemp(prefix="lucerna-hostile-")
    failures = 0
    print(f"{'case':44} {'expect':16} {'s':>6} {'MiB':>6} {'exit':>4}  result")
    for name, expect, build in cases():
        if args.case and name not in args.case:
            continue
        folder = os.path.join(root, name, "model")
        os.makedirs(folder, exist_ok=True)
        model = build(folder)
        out = os.path.join(root, name, "out.png")
        elapsed, peak, code, killed, output = run(args.viewer, model, out)
        errors = [l for l in output.splitlines() if "error" in l.lower()]
        pictured = code == 0 and os.path.exists(out)
        verdict = killed or ("picture" if pictured else (errors[-1].strip() if errors else f"exit {code}, no message"))
        ok = not killed and elapsed <= LIMIT_S and peak <= LIMIT_RSS and code >= 0
        ok &= pictured if expect == "picture" else (not pictured and bool(errors)) if expect == "error" else (pictured or bool(errors))
        failures += not ok
        print(f"{name:44} {expect:16} {elapsed:6.1f} {peak >> 20:6} {code:4}  {'ok  ' if ok else 'FAIL'} {verdict[:160]}")
        for f in os.listdir(folder):
            p = os.path.join(folder, f)
            if os.path.isfile(p) and not os.path.islink(p):
                os.remove(p)
    print(f"{failures} case(s) broke the acceptance" if failures else "every case ended in time and memory, with a picture or a named error")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
