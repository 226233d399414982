#!/usr/bin/env python3
"""Seed inputs for the scene loader's fuzz target (tests/fuzz/fuzz_scene_loader.cpp).

The fuzz target sees one file alone, so every seed must be self-contained: buffers and images
inside it (a GLB's BIN chunk, or data URIs).

    make_seeds.py --hand OUT        writes the small hand-made seeds (tests/fuzz/seeds/ holds
                                    them, from this command: rerun it after changing them)
    make_seeds.py --glb OUT A.gltf  converts each scene to OUT/A.glb, its external .bin and
                                    images moved into the BIN chunk (scripts/fuzz.sh does this
                                    for scenes/*.gltf at each run)

Standard library only; the same call writes the same bytes every time.
"""

import argparse
import base64
import json
import struct
import sys
import zlib
from pathlib import Path

FLOAT, UNSIGNED_BYTE, UNSIGNED_SHORT, UNSIGNED_INT = 5126, 5121, 5123, 5125
CLAMP, MIRROR, REPEAT = 33071, 33648, 10497


def glb(gltf, binary):
    """The GLB of a JSON document and its BIN chunk (both padded to 4 bytes)."""
    text = json.dumps(gltf, separators=(",", ":")).encode()
    text += b" " * (-len(text) % 4)
    chunks = struct.pack("<II", len(text), 0x4E4F534A) + text
    if binary:
        binary = binary + b"\0" * (-len(binary) % 4)
        chunks += struct.pack("<II", len(binary), 0x004E4942) + binary
    return b"glTF" + struct.pack("<II", 2, 12 + len(chunks)) + chunks


def png(width, height, rgb):
    """An 8-bit RGB PNG from a flat list of (r, g, b) rows, top row first."""
    def chunk(kind, data):
        return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data))
    raw = b"".join(b"\0" + bytes(v for p in rgb[y * width:(y + 1) * width] for v in p) for y in range(height))
    return (b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", width, height, 8, 2, 0, 0, 0)) +
            chunk(b"IDAT", zlib.compress(raw, 9)) + chunk(b"IEND", b""))


def data_uri(mime, data):
    return "data:" + mime + ";base64," + base64.b64encode(data).decode()


class Builder:
    """One buffer's bytes and the bufferViews and accessors into it."""

    def __init__(self):
        self.data = bytearray()
        self.gltf = {"asset": {"version": "2.0", "generator": "tests/fuzz/make_seeds.py"},
                     "accessors": [], "bufferViews": []}

    def view(self, data, stride=None):
        self.data += b"\0" * (-len(self.data) % 4)
        view = {"buffer": 0, "byteOffset": len(self.data), "byteLength": len(data)}
        if stride:
            view["byteStride"] = stride
        self.data += data
        self.gltf["bufferViews"].append(view)
        return len(self.gltf["bufferViews"]) - 1

    def accessor(self, kind, component, values, view=None, offset=0, count=None, normalized=False):
        """An accessor of `values` (a flat list), in a new view unless one is given."""
        code = {FLOAT: "f", UNSIGNED_BYTE: "B", UNSIGNED_SHORT: "H", UNSIGNED_INT: "I"}[component]
        width = {"SCALAR": 1, "VEC2": 2, "VEC3": 3, "VEC4": 4}[kind]
        if view is None:
            view = self.view(struct.pack("<%d%s" % (len(values), code), *values))
        accessor = {"bufferView": view, "componentType": component, "type": kind,
                    "count": count if count is not None else len(values) // width}
        if offset:
            accessor["byteOffset"] = offset
        if normalized:
            accessor["normalized"] = True
        if kind == "VEC3" and component == FLOAT and values:
            accessor["min"] = [min(values[i::3]) for i in range(3)]
            accessor["max"] = [max(values[i::3]) for i in range(3)]
        self.gltf["accessors"].append(accessor)
        return len(self.gltf["accessors"]) - 1

    def as_glb(self):
        gltf = dict(self.gltf, buffers=[{"byteLength": len(self.data)}])
        return glb(gltf, bytes(self.data))

    def as_gltf(self):
        gltf = dict(self.gltf, buffers=[{"byteLength": len(self.data),
                                         "uri": data_uri("application/octet-stream", bytes(self.data))}])
        return (json.dumps(gltf, indent=1) + "\n").encode()


FLOOR = [-1, 0, -1, 1, 0, -1, 1, 0, 1, -1, 0, 1]
LIGHT = [-0.3, 1.5, -0.3, 0.3, 1.5, -0.3, 0, 1.5, 0.3]


def base(builder, indices=UNSIGNED_SHORT, camera=True, emissive_strength=2.0):
    """A floor quad lit by a triangle facing down, and a camera looking at them."""
    b = builder
    floor = {"POSITION": b.accessor("VEC3", FLOAT, FLOOR)}
    light = {"POSITION": b.accessor("VEC3", FLOAT, LIGHT)}
    b.gltf["materials"] = [
        {"name": "floor", "pbrMetallicRoughness": {"baseColorFactor": [0.8, 0.7, 0.6, 1], "metallicFactor": 0}},
        {"name": "light", "emissiveFactor": [1, 1, 1], "pbrMetallicRoughness": {"baseColorFactor": [0, 0, 0, 1], "metallicFactor": 0},
         "extensions": {"KHR_materials_emissive_strength": {"emissiveStrength": emissive_strength}}}]
    b.gltf["extensionsUsed"] = ["KHR_materials_emissive_strength"]
    b.gltf["meshes"] = [
        {"name": "floor", "primitives": [{"attributes": floor, "indices": b.accessor("SCALAR", indices, [0, 2, 1, 0, 3, 2]),
                                          "material": 0, "mode": 4}]},
        {"name": "light", "primitives": [{"attributes": light, "material": 1}]}]
    b.gltf["nodes"] = [{"name": "floor", "mesh": 0}, {"name": "light", "mesh": 1}]
    b.gltf["scenes"] = [{"nodes": [0, 1]}]
    b.gltf["scene"] = 0
    if camera:
        b.gltf["cameras"] = [{"type": "perspective", "perspective": {"yfov": 0.8, "znear": 0.01, "aspectRatio": 1.0}}]
        b.gltf["nodes"].append({"name": "camera", "camera": 0, "translation": [0, 1, 3]})
        b.gltf["scenes"][0]["nodes"].append(2)
    return b


def textured(b, embedded_image):
    """Textures on both materials: a 2x2 PNG on the floor (TEXCOORD_0, float), the same on
    the light's emission (TEXCOORD_1, normalised bytes)."""
    image = png(2, 2, [(255, 0, 0), (0, 255, 0), (0, 0, 255), (255, 255, 255)])
    prim_floor = b.gltf["meshes"][0]["primitives"][0]
    prim_floor["attributes"]["TEXCOORD_0"] = b.accessor("VEC2", FLOAT, [0, 0, 2, 0, 2, 2, 0, 2])
    prim_light = b.gltf["meshes"][1]["primitives"][0]
    prim_light["attributes"]["TEXCOORD_1"] = b.accessor("VEC2", UNSIGNED_BYTE, [0, 0, 255, 0, 0, 255],
                                                        normalized=True)
    if embedded_image:
        b.gltf["images"] = [{"bufferView": b.view(image), "mimeType": "image/png"}]
    else:
        b.gltf["images"] = [{"uri": data_uri("image/png", image)}]
    b.gltf["samplers"] = [{"wrapS": CLAMP, "wrapT": MIRROR, "magFilter": 9728}]
    b.gltf["textures"] = [{"sampler": 0, "source": 0}]
    b.gltf["materials"][0]["pbrMetallicRoughness"]["baseColorTexture"] = {
        "index": 0, "texCoord": 0, "extensions": {"KHR_texture_transform": {"scale": [2, 2]}}}
    b.gltf["materials"][1]["emissiveTexture"] = {"index": 0, "texCoord": 1}
    return b


def animated(b):
    """The light moves (linear), turns (step) and grows (cubic spline) over a shutter the
    camera gives in its extras, and the camera has a thin lens."""
    times = b.accessor("SCALAR", FLOAT, [0, 1])
    move = b.accessor("VEC3", FLOAT, [0, 0, 0, 0.2, 0, 0])
    turn = b.accessor("VEC4", FLOAT, [0, 0, 0, 1, 0, 0.38268343, 0, 0.9238795])
    grow = b.accessor("VEC3", FLOAT, [0, 0, 0, 1, 1, 1, 0, 0, 0, 0, 0, 0, 1.5, 1.5, 1.5, 0, 0, 0])
    b.gltf["animations"] = [{"name": "light", "samplers": [
        {"input": times, "output": move, "interpolation": "LINEAR"},
        {"input": times, "output": turn, "interpolation": "STEP"},
        {"input": times, "output": grow, "interpolation": "CUBICSPLINE"}], "channels": [
        {"sampler": 0, "target": {"node": 1, "path": "translation"}},
        {"sampler": 1, "target": {"node": 1, "path": "rotation"}},
        {"sampler": 2, "target": {"node": 1, "path": "scale"}}]}]
    b.gltf["nodes"][2]["extras"] = {"shutter": [0.0, 0.5], "aperture_radius": 0.05, "focus_distance": 3.0}
    return b


def hierarchy(b):
    """Interleaved positions and normals (byteStride 24), normalized COLOR_0, 32-bit indices with
    a degenerate triangle, a mirrored subtree under a matrix, a lines primitive, alpha modes,
    KHR_materials_ior and ignored material features,
    a second scene chosen by "scene", and no camera (the loader frames the bounds)."""
    interleaved = []
    for i in range(4):
        interleaved += FLOOR[3 * i:3 * i + 3] + [0, 1, 0]
    view = b.view(struct.pack("<24f", *interleaved), stride=24)
    position = b.accessor("VEC3", FLOAT, [], view=view, count=4)
    normal = b.accessor("VEC3", FLOAT, [], view=view, offset=12, count=4)
    b.gltf["accessors"][position].update(min=[-1, 0, -1], max=[1, 0, 1])
    indices = b.accessor("SCALAR", UNSIGNED_INT, [0, 2, 1, 0, 3, 2, 1, 1, 2])
    lines = b.accessor("SCALAR", UNSIGNED_BYTE, [0, 1, 1, 2, 2, 3, 3, 0])
    colours = b.accessor("VEC4", UNSIGNED_BYTE, [255, 128, 0, 255] * 2 + [0, 0, 255, 64] * 2, normalized=True)
    b.gltf["meshes"].append({"name": "interleaved", "primitives": [
        {"attributes": {"POSITION": position, "NORMAL": normal, "COLOR_0": colours}, "indices": indices,
         "material": 0},
        {"attributes": {"POSITION": position}, "indices": lines, "mode": 1}]})
    b.gltf["materials"][0].update(alphaMode="MASK", alphaCutoff=0.5, normalTexture={"index": 0},
                                  occlusionTexture={"index": 0}, doubleSided=True)
    b.gltf["materials"][0]["pbrMetallicRoughness"]["metallicFactor"] = 0.5
    b.gltf["materials"][0]["extensions"] = {"KHR_materials_ior": {"ior": 1.33}}
    b.gltf["materials"].append({"name": "unknown extension", "extensions": {"KHR_materials_clearcoat": {}},
                                "alphaMode": "BLEND", "pbrMetallicRoughness": {"baseColorFactor": [1, 1, 1, 0.4]}})
    b.gltf["textures"] = [{"source": 5}]
    b.gltf["nodes"] += [
        {"name": "mirror", "matrix": [-1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0.5, 0, 1], "children": [3]},
        {"name": "child", "mesh": 2, "scale": [0.5, 0.5, 0.5], "rotation": [0, 0.7071068, 0, 0.7071068]}]
    b.gltf["scenes"] = [{"name": "empty", "nodes": []}, {"name": "hierarchy", "nodes": [0, 1, 2]}]
    b.gltf["scene"] = 1
    return b


def hand_seeds():
    """name -> bytes of each hand-made seed."""
    seeds = {
        "minimal.gltf": base(Builder()).as_gltf(),
        "minimal.glb": base(Builder(), indices=UNSIGNED_BYTE).as_glb(),
        "no-camera.glb": base(Builder(), indices=UNSIGNED_INT, camera=False).as_glb(),
        "textured.glb": textured(base(Builder()), embedded_image=True).as_glb(),
        "textured-data-uri.gltf": textured(base(Builder()), embedded_image=False).as_gltf(),
        "animated.glb": animated(base(Builder())).as_glb(),
        "hierarchy.glb": hierarchy(base(Builder(), camera=False)).as_glb(),
        "hierarchy.gltf": hierarchy(base(Builder(), camera=False)).as_gltf(),
    }
    # A sparse accessor: one substitution, of the floor's first corner by itself.
    b = base(Builder())
    b.gltf["accessors"][0]["sparse"] = {"count": 1, "indices": {"bufferView": 0, "componentType": UNSIGNED_BYTE},
                                        "values": {"bufferView": 0}}
    seeds["sparse.glb"] = b.as_glb()
    return seeds


def to_glb(path):
    """The scene at `path` (.gltf) as one GLB: external buffers and images into its BIN chunk."""
    gltf = json.loads(path.read_text())
    data = bytearray()
    starts = []
    for buffer in gltf.get("buffers", []):
        uri = buffer.get("uri", "")
        if uri.startswith("data:"):
            content = base64.b64decode(uri.split(",", 1)[1])
        else:
            content = (path.parent / uri).read_bytes()
        data += b"\0" * (-len(data) % 4)
        starts.append(len(data))
        data += content
    for view in gltf.get("bufferViews", []):
        view["byteOffset"] = starts[view.get("buffer", 0)] + view.get("byteOffset", 0)
        view["buffer"] = 0
    for image in gltf.get("images", []):
        uri = image.get("uri")
        if uri is None or uri.startswith("data:"):
            continue
        data += b"\0" * (-len(data) % 4)
        content = (path.parent / uri).read_bytes()
        gltf["bufferViews"].append({"buffer": 0, "byteOffset": len(data), "byteLength": len(content)})
        data += content
        del image["uri"]
        image["bufferView"] = len(gltf["bufferViews"]) - 1
        image["mimeType"] = "image/jpeg" if uri.lower().endswith((".jpg", ".jpeg")) else "image/png"
    gltf["buffers"] = [{"byteLength": len(data)}]
    return glb(gltf, bytes(data))


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    group = parser.add_mutually_exclusive_group(required=True)
    group.add_argument("--hand", action="store_true", help="write the hand-made seeds")
    group.add_argument("--glb", action="store_true", help="convert the scenes given to .glb")
    parser.add_argument("out", type=Path, help="the folder to write into")
    parser.add_argument("scenes", type=Path, nargs="*", help="the .gltf files (with --glb)")
    args = parser.parse_args()
    args.out.mkdir(parents=True, exist_ok=True)
    if args.hand:
        written = hand_seeds()
    else:
        written = {scene.stem + ".glb": to_glb(scene) for scene in args.scenes}
    for name, content in written.items():
        (args.out / name).write_bytes(content)
    print(f"make_seeds: {len(written)} seeds in {args.out}", file=sys.stderr)


if __name__ == "__main__":
    main()
