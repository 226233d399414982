#!/usr/bin/python3
"""Writes a corpus of small valid glTF 2.0 files covering what the Khronos sample models use of
core glTF 2.0, and the unsupported extensions, with a manifest of what pmjtrace must do.

Usage: make_gltf_corpus.py OUTDIR

Each case is one small scene with a camera and a light (an emissive surface, or a
KHR_lights_punctual light), so that it renders. The features covered: interleaved vertex attributes (byteStride), sparse accessors, normalized
integer texture coordinates and colours, two texture coordinate sets, node hierarchies (TRS and
matrices), animations (LINEAR and STEP, with a camera shutter), data URI buffers, separate
.bin files, binary .glb, file names with spaces, KHR_materials_emissive_strength, samplers and
wrap modes, several scenes with a default one, indices of all three component types,
non-indexed primitives, several primitives per mesh, instancing, cameras with and without
aspectRatio; COLOR_0 multiplying the base colour; KHR_materials_ior; KHR_lights_punctual
point, spot and directional lights, one on an animated node;
KHR_texture_transform; normalTexture; metallic-roughness with its texture and
KHR_materials_specular; alphaMode MASK (by factor and by texture alpha) and BLEND;
doubleSided false and true seen from the back. Then the material extensions pmjtrace does not
model (transmission, clearcoat, sheen, volume), each rendered with one warning naming it, and
each unsupported extension (KHR_draco_mesh_compression, KHR_texture_basisu,
EXT_meshopt_compression, KHR_mesh_quantization, EXT_texture_webp) twice: required (pmjtrace
must refuse the file, naming the extension) and optional with a core fallback (pmjtrace must
render it and warn, naming the extension).

OUTDIR/cases.json lists the cases; tests/end_to_end/gltf_corpus_test.py runs them. The fields
of a case:
  name     the case's name
  file     the scene, relative to OUTDIR
  args     render options beyond the test's defaults (--res 8x8 --spp 4)
  expect   "render" (exit 0, finite pixels, a non-zero mean) or "refuse" (exit 2)
  message  substrings the refusal must contain (a list of alternatives: any one of them)
  warning  substrings some warning line must contain, when it renders
  warnings "none": no warning line at all; "named": every warning line contains each
           string of `warning`; "one": so does the one warning line there is
  checks   "nonzero-mean": the image's mean is above zero
  same_as  a case whose picture this one draws too: their R, G, B means must agree within 10%
  note     what the case covers

The Scene class here (a gltf_writer.Document that also takes raw buffer views, any component
type, and writes .gltf with a .bin, .gltf with data URIs, or .glb) is shared with
make_hostile_scenes.py.
"""

import base64
import json
import math
import struct
import urllib.parse
from pathlib import Path

import numpy as np

from gltf_writer import (ARRAY_BUFFER, ELEMENT_ARRAY_BUFFER, FLOAT, LINEAR_FILTER, REPEAT, TRIANGLES,
                         UNSIGNED_INT, UNSIGNED_SHORT, Document, png_bytes, quads, to_json)
from script_support import Failure, corpus_main, write_atomically

BYTE = 5120
UNSIGNED_BYTE = 5121
SHORT = 5122
NEAREST_FILTER = 9728
LINEAR_MIPMAP_LINEAR = 9987
CLAMP_TO_EDGE = 33071
MIRRORED_REPEAT = 33648

# numpy type of each component type.
DTYPES = {BYTE: "<i1", UNSIGNED_BYTE: "<u1", SHORT: "<i2", UNSIGNED_SHORT: "<u2",
          UNSIGNED_INT: "<u4", FLOAT: "<f4"}

GLB_MAGIC = 0x46546C67  # "glTF"
GLB_JSON = 0x4E4F534A
GLB_BIN = 0x004E4942

# A 2x2 lossy WebP of one colour (made with oiiotool from a PNG), for EXT_texture_webp.
WEBP_2X2 = base64.b64decode("UklGRkIAAABXRUJQVlA4IDYAAABQAgCdASoCAAIAAAAAJaACdLoB+AH6AfwAB5AA/v2B"
                            "kP/2Z5t/8mX/2Z7//lxwwjmEf/5a0AA=")
# A 4x4 baseline JPEG of checker() below (made with oiiotool from its PNG: quality 100, no
# chroma subsampling, so that it decodes to within 1 of the PNG), for the JPEG textures most
# of the sample models have.
JPEG_4X4 = base64.b64decode(
    "/9j/4AAQSkZJRgABAQAAAQABAAD/4QAWRXhpZgAASUkqAAgAAAAAAAAAAAD/2wBDAAEBAQEBAQEBAQEBAQEBAQEBAQEB"
    "AQEBAQEBAQEBAQEBAQEBAQEBAQEBAQEBAQEBAQEBAQEBAQEBAQEBAQEBAQH/2wBDAQEBAQEBAQEBAQEBAQEBAQEBAQEB"
    "AQEBAQEBAQEBAQEBAQEBAQEBAQEBAQEBAQEBAQEBAQEBAQEBAQEBAQEBAQH/wAARCAAEAAQDAREAAhEBAxEB/8QAHwAA"
    "AQUBAQEBAQEAAAAAAAAAAAECAwQFBgcICQoL/8QAtRAAAgEDAwIEAwUFBAQAAAF9AQIDAAQRBRIhMUEGE1FhByJxFDKB"
    "kaEII0KxwRVS0fAkM2JyggkKFhcYGRolJicoKSo0NTY3ODk6Q0RFRkdISUpTVFVWV1hZWmNkZWZnaGlqc3R1dnd4eXqD"
    "hIWGh4iJipKTlJWWl5iZmqKjpKWmp6ipqrKztLW2t7i5usLDxMXGx8jJytLT1NXW19jZ2uHi4+Tl5ufo6erx8vP09fb3"
    "+Pn6/8QAHwEAAwEBAQEBAQEBAQAAAAAAAAECAwQFBgcICQoL/8QAtREAAgECBAQDBAcFBAQAAQJ3AAECAxEEBSExBhJB"
    "UQdhcRMiMoEIFEKRobHBCSMzUvAVYnLRChYkNOEl8RcYGRomJygpKjU2Nzg5OkNERUZHSElKU1RVVldYWVpjZGVmZ2hp"
    "anN0dXZ3eHl6goOEhYaHiImKkpOUlZaXmJmaoqOkpaanqKmqsrO0tba3uLm6wsPExcbHyMnK0tPU1dbX2Nna4uPk5ebn"
    "6Onq8vP09fb3+Pn6/9oADAMBAAIRAxEAPwD3T9k39k3wB+2F4A1H4ifETUf7M1jTP+FUeRB/wqj9mf4v7v8Ahb/7M/wI"
    "/al8Q/8AFQ/tS/Aj9oHx1bfZvHX7QPi7T/8AiX+LrL/hLvsX/C0Pij/wn/7Rnj/43fG74rfn2Ox1XAVVSpLmjL2937fG"
    "Yf8A3fGYnBQ9zBYnC0nelhab1pv2d/Y0fZYSlhsNQ+8wWCpY6k6tV2kvY2XscJX/AI+Ew2Mn7+Mw2JqK1TFTWk1z29tW"
    "9riquIxFb//Z")
# The identifier and an empty header of a KTX2 file: a KTX2 image no reader must decode (it
# stands for Basis Universal data, which pmjtrace does not read).
KTX2_STUB = b"\xabKTX 20\xbb\r\n\x1a\n" + bytes(68)


class Scene(Document):
    """A glTF document built piece by piece (gltf_writer.Document), with raw buffer views and
    accessors of any component type besides, written in any of glTF's three forms."""

    def __init__(self, generator, name="scene"):
        super().__init__(generator, name)

    # --- the buffer ---

    def view(self, data, target=None, stride=None):
        """A bufferView over the bytes data, 4-byte aligned in the buffer."""
        data = bytes(data)
        view = {"buffer": 0, "byteOffset": self.offset, "byteLength": len(data)}
        if stride is not None:
            view["byteStride"] = stride
        if target is not None:
            view["target"] = target
        self.gltf["bufferViews"].append(view)
        padding = (-len(data)) % 4
        self.chunks.append(data + b"\0" * padding)
        self.offset += len(data) + padding
        return len(self.gltf["bufferViews"]) - 1

    def raw_accessor(self, view, component, count, accessor_type, byte_offset=0, normalized=False,
                     bounds=None):
        """An accessor over a bufferView already written; bounds is (min, max) if given."""
        accessor = {"componentType": component, "count": count, "type": accessor_type}
        if view is not None:
            accessor["bufferView"] = view
        if byte_offset:
            accessor["byteOffset"] = byte_offset
        if normalized:
            accessor["normalized"] = True
        if bounds is not None:
            accessor["min"], accessor["max"] = [list(map(float, b)) for b in bounds]
        self.gltf["accessors"].append(accessor)
        return len(self.gltf["accessors"]) - 1

    def typed(self, array, component, accessor_type, normalized=False, target=ARRAY_BUFFER,
              stride=None, bounds=False):
        """An accessor over array stored as component values, in a view of its own; with a
        stride, each element padded to it (vertex attributes must be 4-byte aligned)."""
        values = np.asarray(array).astype(DTYPES[component]).reshape(len(array), -1)
        data = values.tobytes()
        if stride is not None:
            element = values.shape[1] * values.itemsize
            data = b"".join(row.tobytes() + b"\0" * (stride - element) for row in values)
        view = self.view(data, target, stride)
        minmax = (values.min(axis=0), values.max(axis=0)) if bounds else None
        return self.raw_accessor(view, component, len(values), accessor_type, normalized=normalized,
                                 bounds=minmax)

    # --- the document's other parts ---

    def primitive_mesh(self, name, primitives):
        """A mesh of primitives given as dicts (attributes, and indices, material, mode, ... if
        any), written as given."""
        self.gltf["meshes"].append({"name": name, "primitives": primitives})
        return len(self.gltf["meshes"]) - 1

    def add_node(self, node, root=True):
        """A node, a root of the scene unless root is False."""
        if root:
            return self.node(node)
        self.gltf["nodes"].append(node)
        return len(self.gltf["nodes"]) - 1

    def image_file(self, uri, data, mime="image/png"):
        """An image stored beside the scene as uri (written as it stands in the JSON)."""
        self.images[uri] = data
        self.gltf["images"].append({"uri": uri, "mimeType": mime})
        return len(self.gltf["images"]) - 1

    def sampler(self, **fields):
        self.gltf["samplers"].append(fields)
        return len(self.gltf["samplers"]) - 1

    def plain_texture(self, source, sampler=None, **extra):
        texture = {"source": source} if source is not None else {}
        if sampler is not None:
            texture["sampler"] = sampler
        texture.update(extra)
        self.gltf["textures"].append(texture)
        return len(self.gltf["textures"]) - 1

    def use_extension(self, name, required=False):
        used = self.gltf.setdefault("extensionsUsed", [])
        if name not in used:
            used.append(name)
        if required:
            self.gltf.setdefault("extensionsRequired", []).append(name)

    # --- writing ---

    def finish(self, form, bin_uri=None):
        """The JSON document, the buffer's bytes and the files to write beside it ({uri: bytes})
        for form "gltf" (a .bin named bin_uri), "embedded" (data URIs) or "glb" (images moved
        into buffer views: for good, the scene is then a GLB's). A percent-encoded uri names a
        file with spaces."""
        if form == "glb":
            for image in self.gltf["images"]:
                if image.get("uri") in self.images:
                    image["bufferView"] = self.view(self.images.pop(image.pop("uri")))
        gltf = json.loads(json.dumps(self.gltf))
        files = {}
        data = b"".join(self.chunks)
        if form == "gltf":
            gltf["buffers"] = [{"byteLength": len(data), "uri": bin_uri}]
            files[bin_uri] = data
            for uri, image in self.images.items():
                files[uri] = image
        elif form == "embedded":
            gltf["buffers"] = [{"byteLength": len(data), "uri": data_uri(data)}]
            for image in gltf.get("images", []):
                if image.get("uri") in self.images:
                    image["uri"] = data_uri(self.images[image["uri"]], image.get("mimeType", "image/png"))
        elif form == "glb":
            gltf["buffers"] = [{"byteLength": len(data)}]
        else:
            raise ValueError(form)
        gltf = {key: value for key, value in gltf.items() if value != []}
        return gltf, data, files

    def write(self, path, form="gltf", bin_uri=None):
        """Writes the scene as path in the form given, with its .bin (bin_uri; by default the
        scene's name with .bin) and images beside it."""
        path = Path(path)
        bin_uri = bin_uri or urllib.parse.quote(path.with_suffix(".bin").name)
        gltf, data, files = self.finish(form, bin_uri)
        write_beside(path, files)
        if form == "glb":
            write_atomically(path, glb_bytes(gltf, data))
        else:
            write_atomically(path, to_json(gltf).encode())


def data_uri(data, mime="application/octet-stream"):
    return f"data:{mime};base64," + base64.b64encode(data).decode()


def glb_bytes(gltf, data, bin_length=None):
    """A binary glTF of the JSON gltf and the buffer data (no BIN chunk if None); the length
    the BIN chunk records can be given (the true one otherwise)."""
    text = json.dumps(gltf, separators=(",", ":")).encode()
    text += b" " * ((-len(text)) % 4)
    body = struct.pack("<II", len(text), GLB_JSON) + text
    if data is not None:
        padded = data + b"\0" * ((-len(data)) % 4)
        body += struct.pack("<II", len(padded) if bin_length is None else bin_length, GLB_BIN) + padded
    return struct.pack("<III", GLB_MAGIC, 2, 12 + len(body)) + body


# --- the pieces of every scene ---

CAMERA_Z = 3.0
YFOV = 0.8


def add_camera(s, aspect_ratio=1.0, translation=(0.0, 0.0, CAMERA_Z), extras=None, root=True):
    """A perspective camera looking down -z and its node (named "camera")."""
    s.gltf["cameras"].append({"name": "camera", "type": "perspective",
                              "perspective": {"yfov": YFOV, "znear": 0.01, "zfar": 100.0}})
    if aspect_ratio is not None:
        s.gltf["cameras"][-1]["perspective"]["aspectRatio"] = aspect_ratio
    node = {"name": "camera", "camera": len(s.gltf["cameras"]) - 1,
            "translation": [float(x) for x in translation]}
    if extras:
        node["extras"] = extras
    return s.add_node(node, root)


def grey(s, name="grey", colour=(0.8, 0.8, 0.8), texture=None, tex_coord=0):
    material = s.material(name, colour, texture)
    if texture is not None and tex_coord:
        s.gltf["materials"][material]["pbrMetallicRoughness"]["baseColorTexture"]["texCoord"] = tex_coord
    return material


def emitter(s, name="light", colour=(1.0, 1.0, 1.0), strength=20.0):
    return s.material(name, None, emission=(colour, strength))


# Above the view, facing -z: it lights the surfaces at z = 0 and the camera sees only its
# edge-on surroundings (the view's half height at z = 1.5 is 0.63).
LIGHT_CORNERS = [(-0.4, 1.0, 1.5), (-0.4, 1.4, 1.5), (0.4, 1.4, 1.5), (0.4, 1.0, 1.5)]
# A quad filling most of the view at z = 0, facing the camera.
SCREEN_CORNERS = [(-1.0, -1.0, 0.0), (1.0, -1.0, 0.0), (1.0, 1.0, 0.0), (-1.0, 1.0, 0.0)]
QUAD_UVS = [(0.0, 1.0), (1.0, 1.0), (1.0, 0.0), (0.0, 0.0)]
TRIANGLE = [(-1.0, -1.0, 0.0), (1.0, -1.0, 0.0), (0.0, 1.0, 0.0)]


def add_light(s, corners=LIGHT_CORNERS, strength=20.0, root=True):
    """An emissive quad (its own mesh and node)."""
    material = emitter(s, strength=strength)
    positions, normals, triangles = quads(*corners)
    mesh = s.mesh("light", [(s.geometry(positions, normals), s.indices(triangles), material)])
    return s.add_node({"name": "light", "mesh": mesh}, root)


def checker(n=4, dark=(40, 40, 40), light=(220, 200, 180)):
    """An n x n checkerboard image (RGB uint8)."""
    y, x = np.mgrid[0:n, 0:n]
    return np.where(((x + y) % 2 == 0)[..., None], np.array(light, np.uint8),
                    np.array(dark, np.uint8)).astype(np.uint8)


def screen_mesh(s, material, corners=SCREEN_CORNERS, uvs=QUAD_UVS, name="screen"):
    positions, normals, triangles = quads(*corners)
    return s.mesh(name, [(s.geometry(positions, normals, None if uvs is None else uvs),
                          s.indices(triangles), material)])


def basic(generator, name, textured=False):
    """The usual scene: a camera, the light, a grey (or checkered) screen."""
    s = Scene(generator, name)
    add_camera(s)
    add_light(s)
    texture = s.texture("checker.png", checker()) if textured else None
    s.add_node({"name": "screen", "mesh": screen_mesh(s, grey(s, texture=texture))})
    return s


GENERATOR = "scripts/make_gltf_corpus.py"


# --- the cases ---

def interleaved(out):
    """POSITION, NORMAL and TEXCOORD_0 interleaved in one bufferView (byteStride 32)."""
    s = Scene(GENERATOR, "interleaved")
    add_camera(s)
    add_light(s)
    positions, normals, triangles = quads(*SCREEN_CORNERS)
    vertices = np.concatenate([positions, normals, np.array(QUAD_UVS)], axis=1).astype("<f4")
    view = s.view(vertices.tobytes(), ARRAY_BUFFER, stride=32)
    attributes = {"POSITION": s.raw_accessor(view, FLOAT, 4, "VEC3",
                                             bounds=(positions.min(0), positions.max(0))),
                  "NORMAL": s.raw_accessor(view, FLOAT, 4, "VEC3", byte_offset=12),
                  "TEXCOORD_0": s.raw_accessor(view, FLOAT, 4, "VEC2", byte_offset=24)}
    material = grey(s, texture=s.texture("checker.png", checker()))
    mesh = s.primitive_mesh("screen", [{"attributes": attributes, "indices": s.indices(triangles),
                                        "material": material, "mode": TRIANGLES}])
    s.add_node({"name": "screen", "mesh": mesh})
    s.write(out / "interleaved.gltf")
    return case("interleaved", "interleaved.gltf", "interleaved vertex attributes (byteStride 32)")


def sparse(out):
    """Sparse accessors: the screen's POSITION over a base view whose last two vertices are
    zero (only the sparse values make it a quad), and the light's POSITION with no bufferView
    at all (zeros, every vertex replaced by the sparse values)."""
    s = Scene(GENERATOR, "sparse")
    add_camera(s)
    positions, normals, triangles = quads(*SCREEN_CORNERS)
    base = positions.copy()
    base[2:] = 0.0
    base_view = s.view(base.astype("<f4").tobytes(), ARRAY_BUFFER)
    position = s.raw_accessor(base_view, FLOAT, 4, "VEC3", bounds=(positions.min(0), positions.max(0)))
    s.gltf["accessors"][position]["sparse"] = {
        "count": 2,
        "indices": {"bufferView": s.view(np.array([2, 3], "<u2").tobytes()), "componentType": UNSIGNED_SHORT},
        "values": {"bufferView": s.view(positions[2:].astype("<f4").tobytes())}}
    attributes = {"POSITION": position,
                  "NORMAL": s.accessor(normals, "VEC3", "float")}
    mesh = s.primitive_mesh("screen", [{"attributes": attributes, "indices": s.indices(triangles),
                                        "material": grey(s), "mode": TRIANGLES}])
    s.add_node({"name": "screen", "mesh": mesh})
    light_positions, light_normals, light_triangles = quads(*LIGHT_CORNERS)
    light = s.raw_accessor(None, FLOAT, 4, "VEC3", bounds=(light_positions.min(0), light_positions.max(0)))
    s.gltf["accessors"][light]["sparse"] = {
        "count": 4,
        "indices": {"bufferView": s.view(np.arange(4, dtype="<u1").tobytes()), "componentType": UNSIGNED_BYTE},
        "values": {"bufferView": s.view(light_positions.astype("<f4").tobytes())}}
    light_mesh = s.primitive_mesh("light", [{"attributes": {"POSITION": light,
                                                            "NORMAL": s.accessor(light_normals, "VEC3", "float")},
                                             "indices": s.indices(light_triangles),
                                             "material": emitter(s), "mode": TRIANGLES}])
    s.add_node({"name": "light", "mesh": light_mesh})
    s.write(out / "sparse.gltf")
    return case("sparse", "sparse.gltf",
                "sparse accessors, over a bufferView and over zeros (core glTF 2.0)")


def normalized_attributes(out):
    """TEXCOORD_0 as normalized UNSIGNED_BYTE and UNSIGNED_SHORT (strides padded to 4 bytes),
    COLOR_0 as normalized UNSIGNED_BYTE VEC4 and UNSIGNED_SHORT VEC4, on two textured quads."""
    s = Scene(GENERATOR, "normalized-attributes")
    add_camera(s)
    add_light(s)
    material = grey(s, texture=s.texture("checker.png", checker()))
    uvs = np.array(QUAD_UVS)
    primitives = []
    for x0, uv_type, colour_type in ((-1.0, UNSIGNED_BYTE, UNSIGNED_BYTE), (0.0, UNSIGNED_SHORT, UNSIGNED_SHORT)):
        corners = [(x0, -1, 0), (x0 + 1, -1, 0), (x0 + 1, 1, 0), (x0, 1, 0)]
        positions, normals, triangles = quads(*corners)
        top = 255 if uv_type == UNSIGNED_BYTE else 65535
        uv_stride = 4 if uv_type == UNSIGNED_BYTE else None  # 2 bytes of padding per element
        colours = np.tile(np.array([[0.5, 0.5, 0.5, 1.0]]), (4, 1)) * top  # halves the base colour
        primitives.append({
            "attributes": {"POSITION": s.accessor(positions, "VEC3", "float", bounds=True),
                           "NORMAL": s.accessor(normals, "VEC3", "float"),
                           "TEXCOORD_0": s.typed(np.round(uvs * top), uv_type, "VEC2", normalized=True,
                                                 stride=uv_stride),
                           "COLOR_0": s.typed(np.round(colours), colour_type, "VEC4", normalized=True)},
            "indices": s.indices(triangles), "material": material, "mode": TRIANGLES})
    s.add_node({"name": "screen", "mesh": s.primitive_mesh("screen", primitives)})
    s.write(out / "normalized-attributes.gltf")
    return case("normalized-attributes", "normalized-attributes.gltf",
                "normalized UNSIGNED_BYTE/UNSIGNED_SHORT TEXCOORD_0 and COLOR_0")


def two_uv_sets(out):
    """A screen whose baseColorTexture reads TEXCOORD_0 and whose emissiveTexture reads
    TEXCOORD_1 (with KHR_materials_emissive_strength): it is its own light."""
    s = Scene(GENERATOR, "texcoord-1")
    add_camera(s)
    base = s.texture("checker.png", checker())
    glow = s.texture("glow.png", checker(2, (255, 255, 255), (128, 128, 255)))
    material = grey(s, texture=base)
    m = s.gltf["materials"][material]
    m["emissiveFactor"] = [1.0, 1.0, 1.0]
    m["emissiveTexture"] = {"index": glow, "texCoord": 1}
    m["extensions"] = {"KHR_materials_emissive_strength": {"emissiveStrength": 2.0}}
    positions, normals, triangles = quads(*SCREEN_CORNERS)
    attributes = s.geometry(positions, normals, QUAD_UVS)
    attributes["TEXCOORD_1"] = s.accessor(np.array(QUAD_UVS) * 3.0, "VEC2", "float")
    mesh = s.primitive_mesh("screen", [{"attributes": attributes, "indices": s.indices(triangles),
                                        "material": material, "mode": TRIANGLES}])
    s.add_node({"name": "screen", "mesh": mesh})
    s.write(out / "texcoord-1.gltf")
    return case("texcoord-1", "texcoord-1.gltf", "TEXCOORD_1 read by emissiveTexture (texCoord 1)")


def hierarchy(out):
    """A root with translation, rotation and scale over a child given by a matrix over the
    screen; the camera and the light are children of transformed nodes too."""
    s = Scene(GENERATOR, "hierarchy")
    half = math.sqrt(0.5)
    # The rig rolls the camera by 30 degrees about its axis and scales it, which the camera's
    # frame ignores: the camera ends at z = 1 + 2 * 1.
    rig = s.add_node({"name": "camera rig", "translation": [0.0, 0.0, 1.0],
                      "rotation": [0.0, 0.0, math.sin(math.pi / 12), math.cos(math.pi / 12)],
                      "scale": [2.0, 2.0, 2.0]})
    camera = add_camera(s, translation=(0.0, 0.0, (CAMERA_Z - 1.0) / 2), root=False)
    s.gltf["nodes"][rig]["children"] = [camera]
    # The root turns its subtree by 90 degrees about z and halves it; the matrix child undoes
    # that (a 90 degree turn back, scale 2, a shift in z), so the screen ends at z = 0.
    root = s.add_node({"name": "root", "translation": [0.0, 0.0, -0.5],
                       "rotation": [0.0, 0.0, half, half], "scale": [0.5, 0.5, 0.5]})
    child_matrix = [0.0, -2.0, 0.0, 0.0,
                    2.0, 0.0, 0.0, 0.0,
                    0.0, 0.0, 2.0, 0.0,
                    0.0, 0.0, 1.0, 1.0]
    child = s.add_node({"name": "matrix child", "matrix": child_matrix}, root=False)
    screen = s.add_node({"name": "screen", "mesh": screen_mesh(s, grey(s, texture=s.texture(
        "checker.png", checker())))}, root=False)
    light = add_light(s, root=False)
    s.gltf["nodes"][root]["children"] = [child]
    s.gltf["nodes"][child]["children"] = [screen, light]
    s.write(out / "hierarchy.gltf")
    return case("hierarchy", "hierarchy.gltf", "node hierarchy: translation/rotation/scale and matrices")


def animations(out):
    """Translation (LINEAR), rotation (STEP) and scale (LINEAR) channels over a shutter
    [0, 1] given in the camera node's extras."""
    s = Scene(GENERATOR, "animations")
    add_camera(s, extras={"shutter": [0.0, 1.0]})
    add_light(s)
    screen = s.add_node({"name": "screen", "mesh": screen_mesh(s, grey(s, texture=s.texture(
        "checker.png", checker())))})
    times = s.accessor(np.array([0.0, 0.5, 1.0]), "SCALAR", "keys", bounds=True)
    translations = s.accessor(np.array([[-0.1, 0, 0], [0, 0, 0], [0.1, 0, 0]]), "VEC3", "keys")
    angle = 0.05
    rotations = s.accessor(np.array([[0, 0, 0, 1], [0, 0, math.sin(angle), math.cos(angle)],
                                     [0, 0, math.sin(2 * angle), math.cos(2 * angle)]]), "VEC4", "keys")
    scales = s.accessor(np.array([[1, 1, 1], [1.05, 1.05, 1], [1.1, 1.1, 1]]), "VEC3", "keys")
    s.gltf["animations"].append({
        "name": "wobble",
        "samplers": [{"input": times, "output": translations, "interpolation": "LINEAR"},
                     {"input": times, "output": rotations, "interpolation": "STEP"},
                     {"input": times, "output": scales, "interpolation": "LINEAR"}],
        "channels": [{"sampler": 0, "target": {"node": screen, "path": "translation"}},
                     {"sampler": 1, "target": {"node": screen, "path": "rotation"}},
                     {"sampler": 2, "target": {"node": screen, "path": "scale"}}]})
    s.write(out / "animations.gltf")
    return case("animations", "animations.gltf",
                "animations: translation/rotation/scale, LINEAR and STEP, extras.shutter")


def embedded(out):
    """A single .gltf: the buffer and the texture as base64 data URIs."""
    basic(GENERATOR, "embedded", textured=True).write(out / "embedded.gltf", form="embedded")
    return case("embedded", "embedded.gltf", "data URI buffer and image")


def separate_bin(out):
    basic(GENERATOR, "separate-bin", textured=True).write(out / "separate-bin.gltf")
    return case("separate-bin", "separate-bin.gltf", ".gltf with a separate .bin and .png")


def binary(out):
    basic(GENERATOR, "binary", textured=True).write(out / "binary.glb", form="glb")
    return case("glb", "binary.glb", "binary .glb, the texture in a bufferView")


def spaces(out):
    """File names with spaces: the .gltf, its .bin and its texture, the URIs percent-encoded
    as RFC 3986 asks (as Khronos's "Box With Spaces" sample has them)."""
    s = Scene(GENERATOR, "spaces")
    add_camera(s)
    add_light(s)
    texture = s.texture("checker%20with%20spaces.png", checker())
    s.add_node({"name": "screen", "mesh": screen_mesh(s, grey(s, texture=texture))})
    s.write(out / "scene with spaces.gltf", bin_uri="buffer%20with%20spaces.bin")
    return case("spaces-percent-encoded", "scene with spaces.gltf",
                "file names with spaces (.gltf, .bin, .png), URIs percent-encoded")


def spaces_raw(out):
    """The same with the spaces left raw in the URIs, as many exporters write them."""
    s = Scene(GENERATOR, "spaces raw")
    add_camera(s)
    add_light(s)
    texture = s.texture("raw checker.png", checker())
    s.add_node({"name": "screen", "mesh": screen_mesh(s, grey(s, texture=texture))})
    s.write(out / "raw spaces.gltf", bin_uri="raw spaces buffer.bin")
    return case("spaces-raw", "raw spaces.gltf",
                "file names with spaces (.gltf, .bin, .png), the spaces unencoded in the URIs")


def subfolders(out):
    """The .bin and the texture in subfolders of the scene's folder ("buffers/", "textures/")."""
    s = Scene(GENERATOR, "subfolders")
    add_camera(s)
    add_light(s)
    texture = s.plain_texture(s.image_file("textures/checker.png", png_bytes(checker())))
    s.add_node({"name": "screen", "mesh": screen_mesh(s, grey(s, texture=texture))})
    s.write(out / "subfolders.gltf", bin_uri="buffers/subfolders.bin")
    return case("subfolders", "subfolders.gltf", "relative URIs into subfolders (buffers/, textures/)")


def jpeg(out):
    """A JPEG baseColorTexture, as most sample models have."""
    s = Scene(GENERATOR, "jpeg")
    add_camera(s)
    add_light(s)
    texture = s.plain_texture(s.image_file("checker.jpg", JPEG_4X4, "image/jpeg"))
    s.add_node({"name": "screen", "mesh": screen_mesh(s, grey(s, texture=texture))})
    s.write(out / "jpeg.gltf")
    return case("jpeg-texture", "jpeg.gltf", "a JPEG texture")


def no_material(out):
    """The screen's primitive has no material: glTF's default material (white, Lambertian here)."""
    s = Scene(GENERATOR, "no-material")
    add_camera(s)
    add_light(s)
    positions, normals, triangles = quads(*SCREEN_CORNERS)
    mesh = s.primitive_mesh("screen", [{"attributes": s.geometry(positions, normals),
                                        "indices": s.indices(triangles)}])
    s.add_node({"name": "screen", "mesh": mesh})
    s.write(out / "no-material.gltf")
    return case("no-material", "no-material.gltf", "a primitive without material (the default material)")


def two_buffers(out):
    """The light's data in one .bin, the screen's in another."""
    s = Scene(GENERATOR, "two-buffers")
    add_camera(s)
    add_light(s)
    first_screen_view = len(s.gltf["bufferViews"])
    s.add_node({"name": "screen", "mesh": screen_mesh(s, grey(s))})
    gltf, data, _ = s.finish("gltf", "two-buffers-light.bin")
    split = gltf["bufferViews"][first_screen_view]["byteOffset"]
    gltf["buffers"] = [{"byteLength": split, "uri": "two-buffers-light.bin"},
                       {"byteLength": len(data) - split, "uri": "two-buffers-screen.bin"}]
    for view in gltf["bufferViews"][first_screen_view:]:
        view["buffer"], view["byteOffset"] = 1, view["byteOffset"] - split
    write_files(out, "two-buffers.gltf", gltf, {"two-buffers-light.bin": data[:split],
                                                "two-buffers-screen.bin": data[split:]})
    return case("two-buffers", "two-buffers.gltf", "two buffers in two .bin files")


def emissive_strength(out):
    s = Scene(GENERATOR, "emissive-strength")
    add_camera(s)
    material = s.material("hot", None, emission=((1.0, 0.6, 0.3), 7.5))
    s.add_node({"name": "screen", "mesh": screen_mesh(s, material, uvs=None)})
    s.write(out / "emissive-strength.gltf")
    return case("emissive-strength", "emissive-strength.gltf",
                "KHR_materials_emissive_strength on an emissive screen")


def samplers(out):
    """Three textured quads side by side, UVs in [-1, 2], with samplers CLAMP_TO_EDGE,
    MIRRORED_REPEAT and REPEAT (and NEAREST / mipmapped filters), and one texture with no
    sampler (repeat by default)."""
    s = Scene(GENERATOR, "samplers")
    add_camera(s)
    add_light(s)
    image = s.image_file("checker.png", png_bytes(checker()))
    modes = [s.sampler(magFilter=NEAREST_FILTER, minFilter=LINEAR_MIPMAP_LINEAR,
                       wrapS=CLAMP_TO_EDGE, wrapT=CLAMP_TO_EDGE),
             s.sampler(magFilter=LINEAR_FILTER, minFilter=LINEAR_FILTER,
                       wrapS=MIRRORED_REPEAT, wrapT=MIRRORED_REPEAT),
             s.sampler(wrapS=REPEAT, wrapT=MIRRORED_REPEAT),
             None]
    for k, sampler in enumerate(modes):
        x0 = -1.0 + 0.5 * k
        corners = [(x0, -1, 0), (x0 + 0.5, -1, 0), (x0 + 0.5, 1, 0), (x0, 1, 0)]
        material = grey(s, f"wrap {k}", texture=s.plain_texture(image, sampler))
        uvs = np.array(QUAD_UVS) * 3.0 - 1.0
        s.add_node({"name": f"quad {k}", "mesh": screen_mesh(s, material, corners, uvs, f"quad {k}")})
    s.write(out / "samplers.gltf")
    return case("samplers", "samplers.gltf", "samplers: wrap modes and filters, a texture without sampler")


def scenes(out):
    """Two scenes, "scene": 1. Scene 0 has no light (a loader that took it would warn that it
    lights it with the default environment); scene 1 is the usual one."""
    s = Scene(GENERATOR, "scenes")
    camera = add_camera(s)
    light = add_light(s)
    screen = s.add_node({"name": "screen", "mesh": screen_mesh(s, grey(s))})
    s.gltf["scenes"] = [{"name": "unlit", "nodes": [camera, screen]},
                        {"name": "lit", "nodes": [camera, light, screen]}]
    s.gltf["scene"] = 1
    s.write(out / "scenes.gltf")
    return case("default-scene", "scenes.gltf", "several scenes, the default one (scene 1) rendered")


def indices_of(component):
    name = {UNSIGNED_BYTE: "u8", UNSIGNED_SHORT: "u16", UNSIGNED_INT: "u32"}[component]

    def make(out):
        s = Scene(GENERATOR, f"indices-{name}")
        add_camera(s)
        add_light(s)
        positions, normals, triangles = quads(*SCREEN_CORNERS)
        indices = s.typed(triangles.reshape(-1, 1), component, "SCALAR", target=ELEMENT_ARRAY_BUFFER)
        mesh = s.primitive_mesh("screen", [{"attributes": s.geometry(positions, normals),
                                            "indices": indices, "material": grey(s), "mode": TRIANGLES}])
        s.add_node({"name": "screen", "mesh": mesh})
        s.write(out / f"indices-{name}.gltf")
        return case(f"indices-{name}", f"indices-{name}.gltf",
                    f"indices of component type {component}")
    return make


def non_indexed(out):
    s = Scene(GENERATOR, "non-indexed")
    add_camera(s)
    positions, normals, triangles = quads(*SCREEN_CORNERS)
    flat = triangles.ravel()
    screen = {"attributes": s.geometry(positions[flat], normals[flat]), "material": grey(s)}
    lp, ln, lt = quads(*LIGHT_CORNERS)
    light = {"attributes": s.geometry(lp[lt.ravel()], ln[lt.ravel()]), "material": emitter(s)}
    s.add_node({"name": "screen", "mesh": s.primitive_mesh("screen", [screen])})
    s.add_node({"name": "light", "mesh": s.primitive_mesh("light", [light])})
    s.write(out / "non-indexed.gltf")
    return case("non-indexed", "non-indexed.gltf", "primitives without indices (and no mode: triangles)")


def multi_primitive(out):
    """One mesh of three primitives: the screen's two halves in two materials, and the light."""
    s = Scene(GENERATOR, "multi-primitive")
    add_camera(s)
    primitives = []
    for x0, colour in ((-1.0, (0.8, 0.3, 0.2)), (0.0, (0.2, 0.3, 0.8))):
        positions, normals, triangles = quads((x0, -1, 0), (x0 + 1, -1, 0), (x0 + 1, 1, 0), (x0, 1, 0))
        primitives.append((s.geometry(positions, normals), s.indices(triangles), grey(s, f"half {x0}", colour)))
    lp, ln, lt = quads(*LIGHT_CORNERS)
    primitives.append((s.geometry(lp, ln), s.indices(lt), emitter(s)))
    s.add_node({"name": "everything", "mesh": s.mesh("everything", primitives)})
    s.write(out / "multi-primitive.gltf")
    return case("multi-primitive", "multi-primitive.gltf", "a mesh of several primitives and materials")


def instancing(out):
    """A mesh used by two nodes (and the light mesh by two more)."""
    s = Scene(GENERATOR, "instancing")
    add_camera(s)
    mesh = screen_mesh(s, grey(s), [(-0.45, -0.9, 0), (0.45, -0.9, 0), (0.45, 0.9, 0), (-0.45, 0.9, 0)])
    s.add_node({"name": "left", "mesh": mesh, "translation": [-0.5, 0.0, 0.0]})
    s.add_node({"name": "right", "mesh": mesh, "translation": [0.5, 0.0, 0.0]})
    light = add_light(s, strength=10.0)
    light_mesh = s.gltf["nodes"][light]["mesh"]
    s.gltf["nodes"][light]["translation"] = [-0.5, 0.0, 0.0]
    s.add_node({"name": "light 2", "mesh": light_mesh, "translation": [0.5, 0.0, 0.0]})
    s.write(out / "instancing.gltf")
    return case("instancing", "instancing.gltf", "one mesh under two nodes (instancing)")


def camera_aspect(aspect_ratio, name):
    def make(out):
        s = Scene(GENERATOR, name)
        add_camera(s, aspect_ratio=aspect_ratio)
        add_light(s)
        s.add_node({"name": "screen", "mesh": screen_mesh(s, grey(s))})
        s.write(out / f"{name}.gltf")
        return case(name, f"{name}.gltf",
                    f"a camera with aspectRatio {aspect_ratio}" if aspect_ratio else "a camera without aspectRatio")
    return make


# --- the unsupported extensions ---

def draco(required):
    """KHR_draco_mesh_compression on the screen's primitive. Required: its accessors have no
    bufferView (the data exists only compressed). Optional: the uncompressed accessors are
    there as the fallback."""
    def make(out):
        tag = "required" if required else "optional"
        s = Scene(GENERATOR, f"draco-{tag}")
        add_camera(s)
        add_light(s)
        s.use_extension("KHR_draco_mesh_compression", required)
        positions, normals, triangles = quads(*SCREEN_CORNERS)
        compressed = s.view(b"DRACO" + bytes(59))  # stands for the compressed mesh
        if required:
            attributes = {"POSITION": s.raw_accessor(None, FLOAT, 4, "VEC3",
                                                     bounds=(positions.min(0), positions.max(0))),
                          "NORMAL": s.raw_accessor(None, FLOAT, 4, "VEC3")}
            indices = s.raw_accessor(None, UNSIGNED_SHORT, 6, "SCALAR")
        else:
            attributes = s.geometry(positions, normals)
            indices = s.indices(triangles)
        primitive = {"attributes": attributes, "indices": indices, "material": grey(s), "mode": TRIANGLES,
                     "extensions": {"KHR_draco_mesh_compression": {
                         "bufferView": compressed, "attributes": {"POSITION": 0, "NORMAL": 1}}}}
        s.add_node({"name": "screen", "mesh": s.primitive_mesh("screen", [primitive])})
        s.write(out / f"draco-{tag}.gltf")
        return extension_case("KHR_draco_mesh_compression", f"draco-{tag}", required)
    return make


def texture_extension(extension, tag_name, source_file, source_bytes, mime):
    """A texture whose source is in `extension` (KHR_texture_basisu: KTX2; EXT_texture_webp:
    WebP); optional: a PNG as the texture's core source."""
    def for_requirement(required):
        def make(out):
            tag = f"{tag_name}-{'required' if required else 'optional'}"
            s = Scene(GENERATOR, tag)
            add_camera(s)
            add_light(s)
            s.use_extension(extension, required)
            image = s.image_file(f"{tag}.{source_file}", source_bytes, mime)
            fallback = None if required else s.image_file(f"{tag}.png", png_bytes(checker()))
            texture = s.plain_texture(fallback, extensions={extension: {"source": image}})
            s.add_node({"name": "screen", "mesh": screen_mesh(s, grey(s, texture=texture))})
            s.write(out / f"{tag}.gltf")
            return extension_case(extension, tag, required)
        return make
    return for_requirement


basisu = texture_extension("KHR_texture_basisu", "basisu", "ktx2", KTX2_STUB, "image/ktx2")
webp = texture_extension("EXT_texture_webp", "webp", "webp", WEBP_2X2, "image/webp")


def meshopt(required):
    """EXT_meshopt_compression on the screen's bufferViews. Required: buffer 0 is the
    uncompressed layout with no data ("fallback": true, no uri), buffer 1 the compressed bytes.
    Optional: buffer 0 holds the uncompressed data too."""
    def make(out):
        tag = "required" if required else "optional"
        s = Scene(GENERATOR, f"meshopt-{tag}")
        add_camera(s)
        add_light(s)
        s.use_extension("EXT_meshopt_compression", required)
        first_view = len(s.gltf["bufferViews"])
        s.add_node({"name": "screen", "mesh": screen_mesh(s, grey(s), uvs=None)})
        gltf, data, files = s.finish("gltf", f"meshopt-{tag}.bin")
        compressed = b"\xa0" + bytes(63)  # stands for the compressed streams
        gltf["buffers"].append({"byteLength": len(compressed), "uri": f"meshopt-{tag}-compressed.bin"})
        files[f"meshopt-{tag}-compressed.bin"] = compressed
        for view in gltf["bufferViews"][first_view:]:
            stride = 12 if view.get("target") == ARRAY_BUFFER else 2
            view["extensions"] = {"EXT_meshopt_compression": {
                "buffer": 1, "byteOffset": 0, "byteLength": len(compressed), "byteStride": stride,
                "count": view["byteLength"] // stride,
                "mode": "ATTRIBUTES" if stride == 12 else "TRIANGLES"}}
        if required:
            # Only the views of the compressed screen may point at the fallback buffer, which
            # is then a buffer with no data: move the light's views to a buffer of their own.
            light_bytes = data[:gltf["bufferViews"][first_view]["byteOffset"]]
            gltf["buffers"][0] = {"byteLength": len(data),
                                  "extensions": {"EXT_meshopt_compression": {"fallback": True}}}
            gltf["buffers"].append({"byteLength": len(light_bytes), "uri": f"meshopt-{tag}-light.bin"})
            files = {f"meshopt-{tag}-light.bin": light_bytes, f"meshopt-{tag}-compressed.bin": compressed}
            for view in gltf["bufferViews"][:first_view]:
                view["buffer"] = 2
        write_files(out, f"meshopt-{tag}.gltf", gltf, files)
        return extension_case("EXT_meshopt_compression", f"meshopt-{tag}", required)
    return make


def quantization(required):
    """KHR_mesh_quantization. Required: the screen's POSITION as SHORT (not normalized) scaled
    by the node, NORMAL as normalized BYTE (padded to 4 bytes). Optional (only in
    extensionsUsed): plain float attributes, as a file may list the extension without using
    it; the Khronos validator calls that an error (the extension cannot be optional), but the
    file reads as core glTF, so it must render, with a warning."""
    def make(out):
        tag = "required" if required else "optional"
        s = Scene(GENERATOR, f"quantization-{tag}")
        add_camera(s)
        add_light(s)
        s.use_extension("KHR_mesh_quantization", required)
        positions, normals, triangles = quads(*SCREEN_CORNERS)
        if required:
            attributes = {"POSITION": s.typed(positions * 1000, SHORT, "VEC3", stride=8, bounds=True),
                          "NORMAL": s.typed(np.round(normals * 127), BYTE, "VEC3", normalized=True, stride=4)}
            node = {"name": "screen", "scale": [0.001, 0.001, 0.001]}
        else:
            attributes = s.geometry(positions, normals)
            node = {"name": "screen"}
        node["mesh"] = s.primitive_mesh("screen", [{"attributes": attributes, "indices": s.indices(triangles),
                                                    "material": grey(s), "mode": TRIANGLES}])
        s.add_node(node)
        s.write(out / f"quantization-{tag}.gltf")
        return extension_case("KHR_mesh_quantization", f"quantization-{tag}", required)
    return make


# --- lights, materials and their textures: what the sample models use beyond core glTF ---

def half_base(out):
    """The usual textured scene, its base colour factor halved: the picture a vertex colour of
    0.5 draws."""
    s = basic(GENERATOR, "half-base", textured=True)
    s.gltf["materials"][-1]["pbrMetallicRoughness"]["baseColorFactor"][:3] = [0.4, 0.4, 0.4]
    s.write(out / "half-base.gltf")
    return case("half-base", "half-base.gltf", "the usual textured scene at half its base colour")


def vertex_colours(out):
    """COLOR_0 as float VEC3, 0.5 at every vertex: it multiplies the base colour."""
    s = Scene(GENERATOR, "vertex-colours")
    add_camera(s)
    add_light(s)
    positions, normals, triangles = quads(*SCREEN_CORNERS)
    attributes = s.geometry(positions, normals, QUAD_UVS)
    attributes["COLOR_0"] = s.accessor(np.full((4, 3), 0.5), "VEC3", "float")
    material = grey(s, texture=s.texture("checker.png", checker()))
    s.add_node({"name": "screen", "mesh": s.primitive_mesh("screen", [
        {"attributes": attributes, "indices": s.indices(triangles), "material": material, "mode": TRIANGLES}])})
    s.write(out / "vertex-colours.gltf")
    return case("vertex-colours", "vertex-colours.gltf", "COLOR_0 (float VEC3) multiplying the base colour")


def dielectric(name, ior=None):
    def make(out):
        """The usual textured scene, its screen glTF's dielectric (specular layer on), with
        KHR_materials_ior's index when given."""
        s = basic(GENERATOR, name, textured=True)
        material = s.gltf["materials"][-1]
        material.pop("extensions")  # the writer's Lambertian: specularFactor 0
        material["pbrMetallicRoughness"]["roughnessFactor"] = 0.5
        if ior is not None:
            s.use_extension("KHR_materials_ior")
            material["extensions"] = {"KHR_materials_ior": {"ior": ior}}
        s.write(out / f"{name}.gltf")
        return case(name, f"{name}.gltf", "glTF's dielectric, roughness 0.5" +
                    ("" if ior is None else f", KHR_materials_ior {ior}"))
    return make

def add_punctual(s, light, **node):
    """A KHR_lights_punctual light on a root node of its own (shining down its -z)."""
    s.use_extension("KHR_lights_punctual")
    lights = s.gltf.setdefault("extensions", {}).setdefault("KHR_lights_punctual", {"lights": []})["lights"]
    lights.append(light)
    return s.add_node({"name": light["name"], **node,
                       "extensions": {"KHR_lights_punctual": {"light": len(lights) - 1}}})


def screen_only(name, textured=True):
    """The camera and the (checkered) screen, and no light."""
    s = Scene(GENERATOR, name)
    add_camera(s)
    texture = s.texture("checker.png", checker()) if textured else None
    s.add_node({"name": "screen", "mesh": screen_mesh(s, grey(s, texture=texture))})
    return s


PUNCTUAL = {
    "point": ({"type": "point", "intensity": 4.0, "color": [1.0, 0.9, 0.8]}, {"translation": [0.3, 0.5, 1.5]}),
    "spot": ({"type": "spot", "intensity": 8.0, "range": 10.0,
              "spot": {"innerConeAngle": 0.3, "outerConeAngle": 0.7}}, {"translation": [0.0, 0.0, 2.0]}),
    "directional": ({"type": "directional", "intensity": 2.0},
                    {"rotation": [0.0, 0.2588190451, 0.0, 0.9659258263]}),  # 30 degrees about +y
}


def punctual(kind):
    def make(out):
        """A screen lit by one KHR_lights_punctual light alone, no emissive surface."""
        s = screen_only(f"light-{kind}")
        light, node = PUNCTUAL[kind]
        add_punctual(s, {"name": kind, **light}, **node)
        s.write(out / f"light-{kind}.gltf")
        return case(f"light-{kind}", f"light-{kind}.gltf", f"a KHR_lights_punctual {kind} light, the only light")
    return make


def animated_light(out):
    """A point light whose node moves over the shutter (extras.shutter on the camera)."""
    s = Scene(GENERATOR, "light-animated")
    add_camera(s, extras={"shutter": [0.0, 1.0]})
    s.add_node({"name": "screen", "mesh": screen_mesh(s, grey(s, texture=s.texture("checker.png", checker())))})
    light = add_punctual(s, {"name": "moving", "type": "point", "intensity": 4.0}, translation=[-0.5, 0.0, 1.5])
    times = s.accessor(np.array([0.0, 1.0]), "SCALAR", "keys", bounds=True)
    path = s.accessor(np.array([[-0.5, 0.0, 1.5], [0.5, 0.0, 1.5]]), "VEC3", "keys")
    s.gltf["animations"].append({"name": "sweep",
                                 "samplers": [{"input": times, "output": path, "interpolation": "LINEAR"}],
                                 "channels": [{"sampler": 0, "target": {"node": light, "path": "translation"}}]})
    s.write(out / "light-animated.gltf")
    return case("light-animated", "light-animated.gltf", "a KHR_lights_punctual point light on an animated node")


def texture_transform(name, transform, note, **fields):
    def make(out):
        """The usual textured scene, its base colour texture through KHR_texture_transform."""
        s = basic(GENERATOR, name, textured=True)
        s.use_extension("KHR_texture_transform")
        s.gltf["materials"][-1]["pbrMetallicRoughness"]["baseColorTexture"]["extensions"] = {
            "KHR_texture_transform": transform}
        s.write(out / f"{name}.gltf")
        return case(name, f"{name}.gltf", note, **fields)
    return make


def bumps(n=8):
    """A tangent-space normal map of n x n little pyramids (RGB uint8, 2 x - 1 encoded)."""
    y, x = (np.mgrid[0:n, 0:n] + 0.5) / n * 4 % 1 - 0.5
    normals = np.stack([np.sign(x) * 0.4, np.sign(y) * 0.4, np.ones_like(x)], axis=-1)
    normals /= np.linalg.norm(normals, axis=-1, keepdims=True)
    return np.round((normals * 0.5 + 0.5) * 255).astype(np.uint8)


def normal_map(out):
    """normalTexture with its scale, no TANGENT attribute: the tangents come from the
    texture coordinates."""
    s = basic(GENERATOR, "normal-map", textured=True)
    bump = s.texture("bumps.png", bumps())
    s.gltf["materials"][-1]["normalTexture"] = {"index": bump, "scale": 0.8}
    s.write(out / "normal-map.gltf")
    return case("normal-map", "normal-map.gltf", "normalTexture (tangents from the texture coordinates)")


def metallic_roughness(out):
    """glTF's metallic-roughness material with its texture (B metallic, G roughness) and
    KHR_materials_specular's factors on the dielectric."""
    s = basic(GENERATOR, "metallic-roughness", textured=True)
    material = s.gltf["materials"][-1]
    material.pop("extensions")  # the writer's Lambertian: specularFactor 0
    pbr = material["pbrMetallicRoughness"]
    pbr.update(metallicFactor=1.0, roughnessFactor=0.8)
    ramp = np.zeros((4, 4, 3), np.uint8)
    ramp[..., 1] = np.linspace(60, 255, 4).astype(np.uint8)[None, :]
    ramp[..., 2] = np.linspace(0, 255, 4).astype(np.uint8)[:, None]
    pbr["metallicRoughnessTexture"] = {"index": s.texture("metal-rough.png", ramp)}
    s.use_extension("KHR_materials_specular")
    material["extensions"] = {"KHR_materials_specular": {"specularFactor": 0.7,
                                                          "specularColorFactor": [1.0, 0.9, 0.8]}}
    s.write(out / "metallic-roughness.gltf")
    return case("metallic-roughness", "metallic-roughness.gltf",
                "metallic-roughness factors and texture, KHR_materials_specular factors")


# In front of the screen, at z = 1, a quad covering the view, between the camera and the
# screen but out of the light's way to it (LIGHT_CORNERS: rays from the light cross z = 1
# above y = 0.47 on their way to the screen).
VEIL_CORNERS = [(-1.0, -1.0, 1.0), (1.0, -1.0, 1.0), (1.0, 0.4, 1.0), (-1.0, 0.4, 1.0)]


def veiled(name, material_fields, alpha=1.0, alpha_texture=False, facing_camera=True):
    """The usual textured scene with a black veil in front of its screen, of base colour alpha
    `alpha`; a veil that is not there (cut out, or seen from the back of a single-sided one)
    leaves the usual picture."""
    s = basic(GENERATOR, name, textured=True)
    material = s.material("veil", (0.0, 0.0, 0.0))
    s.gltf["materials"][material].update(material_fields)
    s.gltf["materials"][material]["pbrMetallicRoughness"]["baseColorFactor"][3] = alpha
    if alpha_texture:  # checks alternately opaque and cut out
        rgba = np.zeros((4, 4, 4), np.uint8)
        rgba[..., 3] = np.where(checker()[..., 0] > 100, 255, 0)
        s.gltf["materials"][material]["pbrMetallicRoughness"]["baseColorTexture"] = {
            "index": s.texture("veil.png", rgba)}
    corners = VEIL_CORNERS if facing_camera else [VEIL_CORNERS[i] for i in (1, 0, 3, 2)]
    s.add_node({"name": "veil", "mesh": screen_mesh(s, material, corners=corners, name="veil")})
    return s


def alpha_case(name, material_fields, note, **options):
    def make(out):
        veiled(name, material_fields, **options).write(out / f"{name}.gltf")
        return case(name, f"{name}.gltf", note)
    return make


def unsupported_material(extension, fields):
    def make(out):
        """The usual textured scene, its screen's material with an extension pmjtrace does not
        model: rendered without it, with one warning naming it."""
        s = basic(GENERATOR, extension.lower(), textured=True)
        s.use_extension(extension)
        s.gltf["materials"][-1].setdefault("extensions", {})[extension] = fields
        name = extension.lower()
        s.write(out / f"{name}.gltf")
        return case(name, f"{name}.gltf", f"{extension} (unsupported): rendered without it, with one warning",
                    warning=[extension], warnings="one")
    return make


UNSUPPORTED_MATERIALS = {
    "KHR_materials_transmission": {"transmissionFactor": 0.5},
    "KHR_materials_clearcoat": {"clearcoatFactor": 1.0, "clearcoatRoughnessFactor": 0.1},
    "KHR_materials_sheen": {"sheenColorFactor": [0.5, 0.5, 0.5], "sheenRoughnessFactor": 0.5},
    "KHR_materials_volume": {"thicknessFactor": 0.1, "attenuationColor": [0.9, 0.5, 0.5]},
}


def write_beside(path, files):
    """Writes the files {uri: bytes} a scene at path refers to, in subfolders as the URIs say."""
    for uri, content in files.items():
        target = Path(path).parent / urllib.parse.unquote(uri)
        target.parent.mkdir(parents=True, exist_ok=True)
        write_atomically(target, content)


def write_files(out, name, gltf, files):
    """Writes the JSON gltf as out/name and the files {uri: bytes} beside it."""
    write_beside(out / name, files)
    write_atomically(out / name, to_json(gltf).encode())


# --- the manifest ---

def case(name, file, note, **fields):
    return {"name": name, "file": file, "args": [], "expect": "render", "message": [], "warning": [],
            "warnings": "none", "checks": ["nonzero-mean"], "note": note, **fields}


def extension_case(extension, name, required):
    if required:
        return case(f"{name}", f"{name}.gltf",
                    f"{extension} in extensionsRequired: refused, naming it",
                    expect="refuse", message=[extension, f"{name}.gltf"], checks=[])
    return case(f"{name}", f"{name}.gltf",
                f"{extension} in extensionsUsed only, with a core fallback: rendered with a warning naming it",
                warning=[extension], warnings="named")


CASES = [interleaved, sparse, normalized_attributes, two_uv_sets, hierarchy, animations, embedded,
         separate_bin, binary, spaces, spaces_raw, subfolders, jpeg, no_material, two_buffers, emissive_strength,
         samplers, scenes,
         indices_of(UNSIGNED_BYTE), indices_of(UNSIGNED_SHORT), indices_of(UNSIGNED_INT), non_indexed,
         multi_primitive, instancing, camera_aspect(1.5, "camera-aspect"), camera_aspect(None, "camera-no-aspect"),
         *(make(required) for make in (draco, basisu, meshopt, quantization, webp) for required in (True, False)),
         half_base, vertex_colours, dielectric("dielectric"), dielectric("ior-default", 1.5),
         dielectric("ior-water", 1.33),
         punctual("point"), punctual("spot"), punctual("directional"), animated_light,
         texture_transform("texture-transform-shift", {"offset": [1.0, -2.0]},
                           "KHR_texture_transform: a shift by whole periods of a repeating texture"),
         texture_transform("texture-transform", {"offset": [0.1, 0.2], "rotation": 0.5, "scale": [2.0, 1.5]},
                           "KHR_texture_transform: offset, rotation and scale"),
         normal_map, metallic_roughness,
         alpha_case("alpha-mask", {"alphaMode": "MASK", "alphaCutoff": 0.5},
                    "alphaMode MASK by a texture's alpha: a checkered veil", alpha_texture=True),
         alpha_case("alpha-mask-cut", {"alphaMode": "MASK", "alphaCutoff": 0.6},
                    "alphaMode MASK, baseColorFactor alpha below the cutoff: the veil is not there", alpha=0.5),
         alpha_case("alpha-blend", {"alphaMode": "BLEND"},
                    "alphaMode BLEND (as MASK at 0.5), alpha 0.3: the veil is not there", alpha=0.3),
         alpha_case("single-sided", {"doubleSided": False},
                    "doubleSided false, seen from its back: the veil is not there", facing_camera=False),
         alpha_case("double-sided", {}, "doubleSided true, seen from its back: the veil is there",
                    facing_camera=False),
         *(unsupported_material(extension, fields) for extension, fields in UNSUPPORTED_MATERIALS.items())]


# Cases that draw the same picture as a reference case (the same camera, light and screen, the
# same texture or none), stored another way: their R, G, B means must agree with the
# reference's. A misread attribute or texture moves them far (the checker's texels are 40 and
# 220 of 255); sampling noise and the JPEG's loss move them by a few percent at most.
SAME_PICTURE = {
    "half-base": ["normalized-attributes", "vertex-colours"],
    "dielectric": ["ior-default"],
    "separate-bin": ["interleaved", "embedded", "glb", "spaces-percent-encoded",
                     "spaces-raw", "subfolders", "jpeg-texture", "basisu-optional", "webp-optional",
                     "texture-transform-shift", "alpha-mask-cut", "alpha-blend", "single-sided",
                     *(extension.lower() for extension in UNSUPPORTED_MATERIALS)],
    "indices-u16": ["sparse", "indices-u8", "indices-u32", "non-indexed", "default-scene", "two-buffers",
                    "camera-no-aspect", "draco-optional", "meshopt-optional", "quantization-optional"],
}


def write_corpus(out):
    """Writes every case into the folder out and the manifest out/cases.json; returns the cases."""
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    cases = [make(out) for make in CASES]
    by_name = {c["name"]: c for c in cases}
    for reference, names in SAME_PICTURE.items():
        for name in names:
            by_name[name]["same_as"] = reference
    write_atomically(out / "cases.json", (json.dumps({"cases": cases}, indent=1) + "\n").encode())
    return cases


def main():
    corpus_main(__doc__, write_corpus, "make_gltf_corpus.py")


if __name__ == "__main__":
    main()
