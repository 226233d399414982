#!/usr/bin/python3
"""Writes a corpus of hostile scene files and command lines, and the manifest of what pmjtrace
must do with each: refuse it with a clear message, or render it with finite pixels; never
crash, hang, or allocate without bound.

Usage: make_hostile_scenes.py OUTDIR

Every file is derived from one valid tiny scene (a grey triangle at z = 0, an emissive quad
above the view lighting it, a camera at z = 3 looking down -z), with one defect. The cases:
out-of-range offsets and lengths (near 2^64, 2^63, 2^30), malformed GLB containers, huge
counts and image sizes, node graphs that are not trees, deeply nested JSON, non-finite and
huge transforms, positions, emission and camera parameters, image views out of range, output
paths that are not plain files, bad option values, unsupported formats, and two correctness
checks (a grey+alpha texture, a very large triangle).

OUTDIR/cases.json lists the cases; tests/end_to_end/hostile_scenes_test.py runs them. The
fields of a case:
  name      the case's name
  file      the scene, relative to OUTDIR
  args      render options beyond the test's defaults (--res 8x8 --spp 1); an option given
            here replaces the default
  output    the -o target relative to OUTDIR, or "/dev/null" (default: a fresh file)
  expect    "refuse": exit status 2 and a message; "render": exit status 0 and an EXR with
            finite pixels; "either": one or the other
  message   substrings a refusal must contain, each a string or a list of alternatives (any
            one of them)
  warning   substrings some warning line must contain if it renders (same form)
  checks    further checks: "grey" (the image's R, G and B means agree), "lit" (a non-zero
            mean, or a warning saying why not), "message<1000" (the refusal is shorter than
            1000 characters), "symlink-kept" (the -o symlink and its target are unchanged)
  unchanged {path: sha256} of files that must be unchanged afterwards
  note      what the case reproduces
"""

import hashlib
import json
import os
import struct
import zlib
from pathlib import Path

import numpy as np

from gltf_writer import quads, to_json
from make_gltf_corpus import (CAMERA_Z, LIGHT_CORNERS, TRIANGLE, YFOV, Scene, data_uri, emitter, glb_bytes,
                              grey)
from script_support import Failure, corpus_main, write_atomically

GENERATOR = "scripts/make_hostile_scenes.py"
FLT_MAX = float(np.finfo(np.float32).max)
NAN_BITS = 0x7FC00000  # a quiet NaN
TWO_64 = 2 ** 64


# --- the tiny scene ---

def tiny(positions=TRIANGLE, uvs=None, texture=None, light_strength=20.0, camera=None, triangle_node=None):
    """The valid tiny scene: node 0 the triangle, node 1 the light, node 2 the camera.
    Accessors (and their views): 0 POSITION, 1 NORMAL, [TEXCOORD_0], the triangle's indices,
    then the light's POSITION, NORMAL and indices. camera and triangle_node update those
    nodes' fields; texture (a texture index maker) is called on the scene."""
    s = Scene(GENERATOR, "hostile")
    positions = np.asarray(positions, dtype=np.float64)
    tex = texture(s) if texture else None
    material = grey(s, texture=tex)
    attributes = {"POSITION": s.accessor(positions, "VEC3", "float", bounds=True),
                  "NORMAL": s.accessor(np.tile([0.0, 0.0, 1.0], (3, 1)), "VEC3", "float")}
    if uvs is not None:
        attributes["TEXCOORD_0"] = uvs(s) if callable(uvs) else s.accessor(np.asarray(uvs), "VEC2", "float")
    mesh = s.primitive_mesh("triangle", [{"attributes": attributes, "indices": s.indices([0, 1, 2]),
                                          "material": material, "mode": 4}])
    s.add_node({"name": "triangle", "mesh": mesh, **(triangle_node or {})})
    light_material = emitter(s, strength=light_strength)
    lp, ln, lt = quads(*LIGHT_CORNERS)
    light = s.mesh("light", [(s.geometry(lp, ln), s.indices(lt), light_material)])
    s.add_node({"name": "light", "mesh": light})
    s.gltf["cameras"].append({"name": "camera", "type": "perspective",
                              "perspective": {"yfov": YFOV, "aspectRatio": 1.0, "znear": 0.01, "zfar": 100.0}})
    node = {"name": "camera", "camera": 0, "translation": [0.0, 0.0, CAMERA_Z]}
    node.update(camera or {})
    s.add_node(node)
    return s


def triangle_accessor(gltf, attribute):
    return gltf["meshes"][0]["primitives"][0]["attributes"][attribute]


def view_of(gltf, accessor):
    return gltf["accessors"][accessor]["bufferView"]


def write_json(out, name, gltf, text=None):
    write_atomically(out / name, (text if text is not None else to_json(gltf)).encode())


# --- the manifest ---

CASES = []


def hostile(name, expect, message=(), warning=(), args=(), checks=(), note="", file_suffix=".gltf", file=None):
    """Registers the function below as the maker of case name: it is called with (out, file),
    writes the file, and may return more manifest fields. A refusal must name the file, unless
    the case is about the command line (file given: the shared scene)."""
    file_name = file or name.replace("^", "p") + file_suffix
    message = ([] if file else [file_name]) + list(message)

    def register(make):
        CASES.append((make, {"name": name, "file": file_name,
                             "args": list(args), "expect": expect, "message": message,
                             "warning": list(warning), "checks": list(checks), "note": note}))
        return make
    return register


def refuse(name, message, note, **fields):
    return hostile(name, "refuse", message=message, note=note, **fields)


def either(name, note, alternatives=("camera", "node"), **fields):
    return hostile(name, "either", message=[list(alternatives)], note=note, **fields)


# --- offsets and lengths out of range ---

@refuse("accessor-offset-2^64-8", ["accessor 1"],
        "the NORMAL accessor's byteOffset is 2^64-8: offset + stride * (count-1) + element wraps to 28")
def _(out, file):
    gltf, _, _ = tiny().finish("embedded")
    gltf["accessors"][triangle_accessor(gltf, "NORMAL")]["byteOffset"] = TWO_64 - 8
    write_json(out, file, gltf)


@refuse("position-offset-2^64-12", ["accessor 0"],
        "the POSITION accessor of the 3-vertex triangle has byteOffset 2^64-12: the end wraps to 24 "
        "and the data pointer to 12 bytes before the buffer")
def _(out, file):
    gltf, _, _ = tiny().finish("embedded")
    gltf["accessors"][triangle_accessor(gltf, "POSITION")]["byteOffset"] = TWO_64 - 12
    write_json(out, file, gltf)


@refuse("view-length-2^64-8", ["bufferView 1"],
        "bufferView 1 (NORMAL, byteOffset 36) has byteLength 2^64-8: offset + length wraps to 28")
def _(out, file):
    gltf, _, _ = tiny().finish("embedded")
    gltf["bufferViews"][view_of(gltf, triangle_accessor(gltf, "NORMAL"))]["byteLength"] = TWO_64 - 8
    write_json(out, file, gltf)


@refuse("view-length-2^64-8-accessor-offset-2^32", [["bufferView 1", "accessor 1"]],
        "as view-length-2^64-8, and the NORMAL accessor's byteOffset 2^32 lies inside that length")
def _(out, file):
    gltf, _, _ = tiny().finish("embedded")
    normal = triangle_accessor(gltf, "NORMAL")
    gltf["bufferViews"][view_of(gltf, normal)]["byteLength"] = TWO_64 - 8
    gltf["accessors"][normal]["byteOffset"] = 2 ** 32
    write_json(out, file, gltf)


@refuse("view-offset-2^30", ["bufferView 1"],
        "bufferView 1 has byteOffset 2^30 in a buffer of 4 KB")
def _(out, file):
    s = tiny()
    s.view(bytes(4096 - s.offset))  # pads the buffer to 4 KB
    gltf, _, _ = s.finish("embedded")
    gltf["bufferViews"][view_of(gltf, triangle_accessor(gltf, "NORMAL"))]["byteOffset"] = 2 ** 30
    write_json(out, file, gltf)


@refuse("accessor-view-minus-1-view-offset-2^63", [["accessor 1", "bufferView 1"]],
        "the NORMAL accessor's bufferView is -1, and bufferView 1 has byteOffset 2^63")
def _(out, file):
    gltf, _, _ = tiny().finish("embedded")
    normal = triangle_accessor(gltf, "NORMAL")
    gltf["bufferViews"][view_of(gltf, normal)]["byteOffset"] = 2 ** 63
    gltf["accessors"][normal]["bufferView"] = -1
    write_json(out, file, gltf)


# --- GLB containers ---

@refuse("glb-self-child-buffer-length-1", [["node 0", "buffer", "BIN", "chunk"]],
        "a GLB whose node 0 lists itself as a child, buffers[0].byteLength 1, and a BIN chunk of 8 bytes "
        "(4 more than the declared length padded)", file_suffix=".glb")
def _(out, file):
    gltf, data, _ = tiny().finish("glb")
    gltf["nodes"][0]["children"] = [0]
    gltf["buffers"][0]["byteLength"] = 1
    write_atomically(out / file, glb_bytes(gltf, data[:8]))


@refuse("glb-node-self-child", ["node 0"],
        "a valid GLB but for node 0 listing itself as a child", file_suffix=".glb")
def _(out, file):
    gltf, data, _ = tiny().finish("glb")
    gltf["nodes"][0]["children"] = [0]
    write_atomically(out / file, glb_bytes(gltf, data))


@refuse("glb-bin-chunk-past-end", [["BIN", "chunk"]],
        "a GLB whose BIN chunk length claims 8 bytes more than the file holds (the header's total "
        "length is the file's)", file_suffix=".glb")
def _(out, file):
    gltf, data, _ = tiny().finish("glb")
    padded = len(data) + (-len(data)) % 4
    write_atomically(out / file, glb_bytes(gltf, data, bin_length=padded + 8))


@refuse("glb-empty", [], "an empty .glb (0 bytes)", file_suffix=".glb")
def _(out, file):
    write_atomically(out / file, b"")


@refuse("glb-header-only", [], "a .glb of its 12-byte header alone (total length 12)", file_suffix=".glb")
def _(out, file):
    write_atomically(out / file, struct.pack("<III", 0x46546C67, 2, 12))


@refuse("zero-length-buffer", ["buffer"],
        "buffers[0] has byteLength 0 (an empty data URI) while the views use it")
def _(out, file):
    gltf, _, _ = tiny().finish("embedded")
    gltf["buffers"][0] = {"byteLength": 0, "uri": "data:application/octet-stream;base64,"}
    write_json(out, file, gltf)


# --- sizes that would allocate without bound ---

@refuse("accessor-count-2^31", ["accessor 0"],
        "the POSITION accessor claims 2^31 elements (24 GiB): refused before anything is allocated "
        "(the test runs it under a memory limit)")
def _(out, file):
    gltf, _, _ = tiny().finish("embedded")
    gltf["accessors"][triangle_accessor(gltf, "POSITION")]["count"] = 2 ** 31
    write_json(out, file, gltf)


def huge_png():
    """A PNG signature and IHDR of 65535 x 65535 RGB pixels, then a truncated IDAT."""
    def chunk(kind, payload):
        return struct.pack(">I", len(payload)) + kind + payload + struct.pack(">I", zlib.crc32(kind + payload))
    rows = zlib.compress(b"\x00" + bytes(3 * 65535), 9)[:200]  # the first row's start only
    return (b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", 65535, 65535, 8, 2, 0, 0, 0)) +
            chunk(b"IDAT", rows))


@hostile("png-65535x65535", "either", message=[["image 0", "huge.png"]], warning=[["image 0", "huge.png"]],
         note="baseColorTexture is a PNG whose IHDR claims 65535 x 65535 pixels (48 GiB as float RGB), its "
              "data truncated: refused or warned about, naming the image, never decoded in full")
def _(out, file):
    def texture(s):
        return s.plain_texture(s.image_file("huge.png", huge_png()))
    s = tiny(uvs=[(0.0, 0.0), (1.0, 0.0), (0.5, 1.0)], texture=texture)
    s.write(out / file)


# --- node graphs that are not trees ---

def dag(k):
    @refuse(f"dag-{k}", ["node"],
            f"a chain of {k} nodes each listing its child twice (2^{k - 1} paths to the triangle); glTF "
            "forbids a node with two parents: refused in well under the 20 s timeout")
    def _(out, file):
        gltf, _, _ = tiny().finish("embedded")
        triangle = gltf["nodes"][0]
        chain = [{"name": f"link {i}", "children": [i + 1, i + 1]} for i in range(k - 1)]
        # Nodes 0..k-2 the chain, k-1 the triangle, then the light and the camera.
        gltf["nodes"] = chain + [triangle] + gltf["nodes"][1:]
        gltf["scenes"][0]["nodes"] = [0, k, k + 1]
        write_json(out, file, gltf)


for depth in (22, 26, 40):
    dag(depth)


@refuse("deep-json", [["nest", "depth", "deep"]],
        "30,000 nested arrays (60 KB) in the triangle node's extras: refused for its depth, no stack "
        "overflow")
def _(out, file):
    gltf, _, _ = tiny().finish("embedded")
    gltf["nodes"][0]["extras"] = {"a": "@DEEP@"}
    text = to_json(gltf).replace('"@DEEP@"', "[" * 30000 + "]" * 30000)
    write_json(out, file, gltf, text)


# --- non-finite or huge rays ---

@either("camera-scale-0", "camera node with scale [0, 0, 0]: no frame to take its rotation from")
def _(out, file):
    tiny(camera={"scale": [0.0, 0.0, 0.0]}).write(out / file, form="embedded")


@either("camera-scale-1e-30", "camera node with scale 1e-30: its axes' squared lengths underflow")
def _(out, file):
    tiny(camera={"scale": [1e-30, 1e-30, 1e-30]}).write(out / file, form="embedded")


@either("camera-matrix-zero", "camera node whose matrix is all zeros")
def _(out, file):
    gltf, _, _ = tiny().finish("embedded")
    camera = gltf["nodes"][2]
    del camera["translation"]
    camera["matrix"] = [0.0] * 16
    write_json(out, file, gltf)


@either("camera-at-2e18", "camera at translation z = 2e18 (beyond Embree's ray origin range 1.844e18)")
def _(out, file):
    tiny(camera={"translation": [0.0, 0.0, 2e18]}).write(out / file, form="embedded")


@either("aperture-1e30", "camera node extras.aperture_radius 1e30 (focus_distance 3): lens points at 1e30",
        alternatives=("camera", "node", "aperture"))
def _(out, file):
    tiny(camera={"extras": {"aperture_radius": 1e30, "focus_distance": 3.0}}).write(out / file, form="embedded")


@either("geometry-at-1.8e18", "the triangle scaled by 2e17 and moved to z = -1.8e18, in view: its vertices "
        "just inside Embree's range (1.844e18), the hits and the rays leaving them at 1.8e18",
        alternatives=("node", "mesh", "accessor", "POSITION"))
def _(out, file):
    tiny(triangle_node={"translation": [0.0, 0.0, -1.8e18], "scale": [2e17, 2e17, 1.0]}).write(
        out / file, form="embedded")


@either("geometry-at-4e18", "the triangle scaled by 2e18 and moved to z = -4e18, in view: beyond Embree's "
        "range", alternatives=("node", "mesh", "accessor", "POSITION"))
def _(out, file):
    tiny(triangle_node={"translation": [0.0, 0.0, -4e18], "scale": [2e18, 2e18, 2e18]}).write(
        out / file, form="embedded")


@either("vertex-flt-max-glb", "a GLB whose triangle's vertex data holds FLT_MAX (+-3.4028235e38)",
        alternatives=("accessor", "POSITION", "mesh"), file_suffix=".glb")
def _(out, file):
    m = FLT_MAX
    tiny(positions=[(-m, -m, 0.0), (m, -m, 0.0), (0.0, m, 0.0)]).write(out / file, form="glb")


@either("positions-3.4e38", "the triangle's positions +-3.4e38", alternatives=("accessor", "POSITION", "mesh"))
def _(out, file):
    tiny(positions=[(-3.4e38, -3.4e38, 0.0), (3.4e38, -3.4e38, 0.0), (0.0, 3.4e38, 0.0)]).write(
        out / file, form="embedded")


@either("positions-1e30", "the triangle's positions +-1e30", alternatives=("accessor", "POSITION", "mesh"))
def _(out, file):
    tiny(positions=[(-1e30, -1e30, 0.0), (1e30, -1e30, 0.0), (0.0, 1e30, 0.0)]).write(
        out / file, form="embedded")


@either("emission-3e38", "the light's emissiveStrength 3e38 (emissiveFactor 1)",
        alternatives=("material", "emissive"))
def _(out, file):
    tiny(light_strength=3e38).write(out / file, form="embedded")


@refuse("yfov-0", [["yfov", "camera"]], "camera yfov 0")
def _(out, file):
    gltf, _, _ = tiny().finish("embedded")
    gltf["cameras"][0]["perspective"]["yfov"] = 0.0
    write_json(out, file, gltf)


@refuse("yfov-negative", [["yfov", "camera"]], "camera yfov -0.5")
def _(out, file):
    gltf, _, _ = tiny().finish("embedded")
    gltf["cameras"][0]["perspective"]["yfov"] = -0.5
    write_json(out, file, gltf)


@either("aspect-ratio-0", "camera aspectRatio 0 (the schema asks for > 0)", alternatives=("aspectRatio", "camera"))
def _(out, file):
    gltf, _, _ = tiny().finish("embedded")
    gltf["cameras"][0]["perspective"]["aspectRatio"] = 0.0
    write_json(out, file, gltf)


@either("camera-rotation-zero-quaternion", "camera node rotation [0, 0, 0, 0]")
def _(out, file):
    tiny(camera={"rotation": [0.0, 0.0, 0.0, 0.0]}).write(out / file, form="embedded")


@either("node-matrix-1e38", "the triangle node's matrix has all 16 entries 1e38",
        alternatives=("node", "mesh", "transform"))
def _(out, file):
    tiny(triangle_node={"matrix": [1e38] * 16}).write(out / file, form="embedded")


@either("nan-texcoords", "TEXCOORD_0 of the textured triangle holds NaN bit patterns (quiet and signalling)",
        alternatives=("TEXCOORD_0", "accessor"))
def _(out, file):
    def uvs(s):
        bits = np.array([[NAN_BITS, NAN_BITS], [0x7F800001, 0], [0, 0x3F800000]], dtype="<u4")
        return s.raw_accessor(s.view(bits.tobytes(), 34962), 5126, 3, "VEC2")

    def texture(s):
        return s.texture("checker.png", np.array([[[200, 30, 30], [30, 200, 30]]], np.uint8))
    tiny(uvs=uvs, texture=texture).write(out / file, form="embedded")


# --- image views in a GLB ---

def textured_glb():
    def texture(s):
        return s.texture("checker.png", np.array([[[200, 30, 30], [30, 200, 30]]], np.uint8))
    return tiny(uvs=[(0.0, 0.0), (1.0, 0.0), (0.5, 1.0)], texture=texture).finish("glb")


@hostile("glb-image-view-offset-2^63", "either", message=[["image 0", "bufferView"]],
         warning=[["image 0", "bufferView"]], file_suffix=".glb",
         note="a GLB whose embedded PNG's bufferView has byteOffset 2^63: refused, or warned about "
              "naming the image")
def _(out, file):
    gltf, data, _ = textured_glb()
    gltf["bufferViews"][gltf["images"][0]["bufferView"]]["byteOffset"] = 2 ** 63
    write_atomically(out / file, glb_bytes(gltf, data))


@refuse("glb-image-buffer-length-1", [["buffer", "image 0"]],
        "a GLB with an embedded image and buffers[0].byteLength 1", file_suffix=".glb")
def _(out, file):
    gltf, data, _ = textured_glb()
    gltf["buffers"][0]["byteLength"] = 1
    write_atomically(out / file, glb_bytes(gltf, data))


# --- output paths ---

VICTIM = b"a file the render must not replace\n"


@refuse("output-symlink", ["link.exr"], checks=["symlink-kept"], file="base.gltf",
        note="-o names a symlink to a file elsewhere in the folder: refused, the link and its target kept")
def _(out, file):
    tiny().write(out / file, form="embedded")
    folder = out / "outputs"
    (folder / "elsewhere").mkdir(parents=True, exist_ok=True)
    write_atomically(folder / "elsewhere" / "victim.exr", VICTIM)
    link = folder / "link.exr"
    if link.is_symlink() or link.exists():
        link.unlink()
    os.symlink(Path("elsewhere") / "victim.exr", link)
    return {"output": "outputs/link.exr",
            "unchanged": {"outputs/elsewhere/victim.exr": hashlib.sha256(VICTIM).hexdigest()}}


@refuse("output-dev-null", ["null"], file="base.gltf",
        note="-o /dev/null: refused, naming the output (as root the test uses a character device of "
             "its own with /dev/null's numbers: the atomic rename would otherwise replace /dev/null)")
def _(out, file):
    tiny().write(out / file, form="embedded")
    return {"output": "/dev/null"}


# --- options ---

def option_case(name, args, message, note):
    @refuse(name, message, note, args=args, file="base.gltf")
    def _(out, file):
        tiny().write(out / file, form="embedded")


option_case("res-16384x16384", ["--res", "16384x16384"], ["--res", ["memory", "GiB", "GB"]],
            "--res 16384x16384: refused up front with a message about the memory it needs, not std::bad_alloc")
option_case("exposure-nan", ["--exposure", "nan"], ["--exposure"], "--exposure nan (CLI11's range check passes NaN)")
option_case("adaptive-nan", ["--adaptive", "nan"], ["--adaptive"], "--adaptive nan (CLI11's range check passes NaN)")
option_case("unknown-option", ["--no-such-option"], ["--no-such-option"],
            "an unknown option: exit status 2, not CLI11's 109")
option_case("spp-not-a-number", ["--spp", "abc"], ["--spp"], "--spp abc: exit status 2, not CLI11's 105")
option_case("spp-0", ["--spp", "0"], ["--spp"], "--spp 0, out of range: exit status 2, not CLI11's 105")
option_case("repeated-option", ["--seed", "1", "--seed", "2"], ["--seed"],
            "an option given twice: exit status 2, not CLI11's 114")
option_case("unknown-sequence", ["--sequence", "no-such-sequence"], ["--sequence"],
            "--sequence no-such-sequence: exit status 2")
option_case("res-malformed", ["--res", "8x"], ["--res"], "--res 8x")


# --- messages ---

@refuse("gltf-1.0", ["glTF 1.0"], "a glTF 1.0 file (objects keyed by id, asset.version 1.0): the message "
        "must say glTF 1.0 is not supported")
def _(out, file):
    s = tiny()
    data = b"".join(s.chunks)
    g = s.gltf
    gltf = {
        "asset": {"version": "1.0", "generator": GENERATOR},
        "scene": "defaultScene",
        "scenes": {"defaultScene": {"nodes": ["triangle", "camera"]}},
        "nodes": {"triangle": {"meshes": ["triangle"], "children": []},
                  "camera": {"camera": "camera", "translation": [0.0, 0.0, CAMERA_Z]}},
        "cameras": {"camera": {"type": "perspective", "perspective": {"yfov": YFOV, "aspectRatio": 1.0,
                                                                      "znear": 0.01, "zfar": 100.0}}},
        "meshes": {"triangle": {"primitives": [{"attributes": {"POSITION": "position", "NORMAL": "normal"},
                                                "indices": "indices", "material": "grey", "mode": 4}]}},
        "materials": {"grey": {"values": {"diffuse": [0.8, 0.8, 0.8, 1.0], "emission": [1.0, 1.0, 1.0, 1.0]}}},
        "accessors": {name: {**g["accessors"][k], "bufferView": f"view{k}", "byteOffset": 0,
                             "byteStride": 0}
                      for name, k in (("position", 0), ("normal", 1), ("indices", 2))},
        "bufferViews": {f"view{k}": {**g["bufferViews"][k], "buffer": "buffer"} for k in range(3)},
        "buffers": {"buffer": {"byteLength": len(data), "type": "arraybuffer", "uri": data_uri(data)}},
    }
    write_json(out, file, gltf)


@refuse("draco-required", ["KHR_draco_mesh_compression"],
        "KHR_draco_mesh_compression in extensionsRequired and on the triangle's primitive (its accessors "
        "without bufferView)")
def _(out, file):
    s = tiny()
    compressed = s.view(b"DRACO" + bytes(27))
    gltf, _, _ = s.finish("embedded")
    gltf["extensionsUsed"].append("KHR_draco_mesh_compression")
    gltf["extensionsRequired"] = ["KHR_draco_mesh_compression"]
    primitive = gltf["meshes"][0]["primitives"][0]
    for accessor in (*primitive["attributes"].values(), primitive["indices"]):
        del gltf["accessors"][accessor]["bufferView"]
    primitive["extensions"] = {"KHR_draco_mesh_compression": {"bufferView": compressed,
                                                              "attributes": {"POSITION": 0, "NORMAL": 1}}}
    write_json(out, file, gltf)


@refuse("bad-data-uri", ["buffer"], checks=["message<1000"],
        note="buffers[0] is a 195 KB data URI of invalid base64: the message stays under 1000 characters")
def _(out, file):
    gltf, _, _ = tiny().finish("embedded")
    gltf["buffers"][0]["uri"] = "data:application/octet-stream;base64," + "*!~%" * 48750
    write_json(out, file, gltf)


@refuse("scene-is-directory", ["a-directory.gltf", "directory"],
        note="the scene given is a directory (named a-directory.gltf)", file="a-directory.gltf")
def _(out, file):
    (out / file).mkdir(parents=True, exist_ok=True)


# --- correctness ---

def grey_alpha_png():
    """A 2x2 8-bit grey+alpha PNG (colour type 4): black, alpha 255."""
    def chunk(kind, payload):
        return struct.pack(">I", len(payload)) + kind + payload + struct.pack(">I", zlib.crc32(kind + payload))
    raw = b"".join(b"\x00" + b"\x00\xff" * 2 for _ in range(2))
    return (b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", 2, 2, 8, 4, 0, 0, 0)) +
            chunk(b"IDAT", zlib.compress(raw, 9)) + chunk(b"IEND", b""))


@hostile("grey-alpha-png", "render", args=["--spp", "16"], checks=["grey"],
         note="baseColorTexture is a black grey+alpha PNG (alpha 255): the surface must render grey (R = G = B), "
              "not cyan (alpha read as green and blue)")
def _(out, file):
    def texture(s):
        return s.plain_texture(s.image_file("grey-alpha.png", grey_alpha_png()))
    tiny(uvs=[(0.0, 0.0), (1.0, 0.0), (0.5, 1.0)], texture=texture).write(out / file)


@hostile("huge-triangle-1e10", "render", checks=["lit"], args=["--spp", "16"],
         note="one lit triangle 1e10 units across filling the view: must not render black without a warning")
def _(out, file):
    tiny(positions=np.array(TRIANGLE) * 1e10).write(out / file, form="embedded")


# --- writing ---

def write_corpus(out):
    """Writes every case into the folder out and the manifest out/cases.json; returns the cases."""
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    cases = []
    for make, fields in CASES:
        entry = dict(fields)
        entry.update(make(out, entry["file"]) or {})
        cases.append(entry)
    names = [c["name"] for c in cases]
    if len(set(names)) != len(names):
        raise Failure("two cases share a name")
    write_atomically(out / "cases.json", (json.dumps({"cases": cases}, indent=1) + "\n").encode())
    return cases


def main():
    corpus_main(__doc__, write_corpus, "make_hostile_scenes.py")


if __name__ == "__main__":
    main()
