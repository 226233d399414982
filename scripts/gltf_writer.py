"""The glTF 2.0 writer of the scene generators (make_default_scene.py, make_scenes.py).

A Document is built up piece by piece (accessors, textures, materials, meshes, nodes, a
camera, animations) and written as a JSON NAME.gltf beside its one binary buffer NAME.bin
and its PNG textures, all referenced by relative URIs. The same calls write the same bytes
every time.
"""

import json
import re
import struct
import zlib
from pathlib import Path

import numpy as np

from script_support import write_atomically

# glTF constants.
UNSIGNED_SHORT = 5123
UNSIGNED_INT = 5125
FLOAT = 5126
ARRAY_BUFFER = 34962
ELEMENT_ARRAY_BUFFER = 34963
TRIANGLES = 4
LINEAR_FILTER = 9729
REPEAT = 10497

# The document's lists in the order the JSON holds them; empty ones are left out.
SECTIONS = ("nodes", "cameras", "meshes", "materials", "textures", "images", "samplers",
            "animations", "accessors", "bufferViews", "buffers")


def quads(*corners):
    """A mesh of flat quads, each given by four corners counter-clockwise seen from its front:
    positions, normals and triangles.

    The normals are computed from that winding, so the two cannot disagree.
    """
    positions = np.array(corners, dtype=np.float64).reshape(-1, 4, 3)
    normal = np.cross(positions[:, 1] - positions[:, 0], positions[:, 2] - positions[:, 0])
    normal /= np.linalg.norm(normal, axis=1, keepdims=True)
    normals = np.repeat(normal, 4, axis=0)
    first = 4 * np.arange(len(positions))[:, None]
    triangles = np.concatenate([first + [0, 1, 2], first + [0, 2, 3]], axis=1).reshape(-1, 3)
    return positions.reshape(-1, 3), normals, triangles


def png_bytes(rgb):
    """An 8-bit RGB or RGBA PNG of the array rgb (height, width, 3 or 4) of uint8, row 0 at
    the top."""
    height, width, channels = rgb.shape
    colour_type = {3: 2, 4: 6}[channels]

    def chunk(kind, data):
        return (struct.pack(">I", len(data)) + kind + data +
                struct.pack(">I", zlib.crc32(kind + data) & 0xffffffff))

    # Filter type 0 (none) on every row.
    raw = b"".join(b"\x00" + rgb[y].tobytes() for y in range(height))
    return (b"\x89PNG\r\n\x1a\n" +
            chunk(b"IHDR", struct.pack(">IIBBBBB", width, height, 8, colour_type, 0, 0, 0)) +
            chunk(b"IDAT", zlib.compress(raw, 9)) + chunk(b"IEND", b""))


def to_json(gltf):
    """Indented JSON, but with each list of numbers on one line (a vector reads as one)."""
    text = json.dumps(gltf, indent=2)
    return re.sub(r"\[([-+.\deE,\s]*)\]",
                  lambda m: "[" + ", ".join(x.strip() for x in m.group(1).split(",")) + "]",
                  text) + "\n"


class Document:
    """A glTF document of one scene and its single binary buffer, built up piece by piece.

    sections orders the document's lists (a permutation of SECTIONS). With narrow_indices,
    indices that fit in 16 bits are stored in 16 bits, else always in 32.
    """

    def __init__(self, generator, scene_name, sections=SECTIONS, narrow_indices=True):
        self.gltf = {
            "asset": {"version": "2.0", "generator": generator},
            "extensionsUsed": ["KHR_materials_emissive_strength", "KHR_materials_specular"],
            "scene": 0,
            "scenes": [{"name": scene_name, "nodes": []}],
            **{section: [] for section in sections},
        }
        self.narrow_indices = narrow_indices
        self.chunks = []
        self.offset = 0
        self.images = {}  # uri -> PNG bytes
        self.side_files = {}  # file name -> bytes: files the scene is rendered with, beside it

    def accessor(self, array, accessor_type, kind, bounds=False):
        """Appends array as float32 (kind "float"), uint16 or uint32 ("index") data, or as
        float32 animation data ("keys")."""
        g = self.gltf
        array = np.asarray(array)
        if kind == "float":
            data, component, target = array.astype("<f4"), FLOAT, ARRAY_BUFFER
        elif kind == "index" and self.narrow_indices and array.max() < 65535:
            data, component, target = array.astype("<u2"), UNSIGNED_SHORT, ELEMENT_ARRAY_BUFFER
        elif kind == "index":
            data, component, target = array.astype("<u4"), UNSIGNED_INT, ELEMENT_ARRAY_BUFFER
        else:  # "keys": a bufferView without a target
            data, component, target = array.astype("<f4"), FLOAT, None
        view = {"buffer": 0, "byteOffset": self.offset, "byteLength": data.nbytes}
        if target is not None:
            view["target"] = target
        g["bufferViews"].append(view)
        accessor = {"bufferView": len(g["bufferViews"]) - 1, "componentType": component,
                    "count": len(data), "type": accessor_type}
        if bounds:
            # The stored values themselves, as the bounds must match the data.
            flat = data.reshape(len(data), -1)
            accessor["min"] = [float(x) for x in flat.min(axis=0)]
            accessor["max"] = [float(x) for x in flat.max(axis=0)]
        g["accessors"].append(accessor)
        padding = (-data.nbytes) % 4  # keeps every view 4-byte aligned
        self.chunks.append(data.tobytes() + b"\0" * padding)
        self.offset += data.nbytes + padding
        return len(g["accessors"]) - 1

    def geometry(self, positions, normals, uvs=None):
        """The attributes of a vertex set, to be shared by primitives."""
        attributes = {"POSITION": self.accessor(positions, "VEC3", "float", bounds=True),
                      "NORMAL": self.accessor(normals, "VEC3", "float")}
        if uvs is not None:
            attributes["TEXCOORD_0"] = self.accessor(uvs, "VEC2", "float")
        return attributes

    def indices(self, triangles):
        return self.accessor(np.asarray(triangles).ravel(), "SCALAR", "index")

    def texture(self, uri, rgb):
        """A repeating, bilinearly filtered texture of the image rgb stored as uri."""
        g = self.gltf
        if not g["samplers"]:
            g["samplers"].append({"magFilter": LINEAR_FILTER, "minFilter": LINEAR_FILTER,
                                  "wrapS": REPEAT, "wrapT": REPEAT})
        self.images[uri] = png_bytes(rgb)
        g["images"].append({"uri": uri, "mimeType": "image/png"})
        g["textures"].append({"sampler": 0, "source": len(g["images"]) - 1})
        return len(g["textures"]) - 1

    def material(self, name, colour, texture=None, emission=None, metallic=None, roughness=1.0):
        """A Lambertian material (glTF's dielectric without its specular layer:
        KHR_materials_specular's specularFactor 0); with metallic (0 to 1), glTF's
        metallic-roughness material of that roughness, specular layer included; with emission
        (colour, strength), a black emitter: it reflects nothing. Double-sided: both faces
        reflect (an emitter's light leaves its front face only)."""
        base = colour if emission is None else (0.0, 0.0, 0.0)
        material = {"name": name,
                    "pbrMetallicRoughness": {"baseColorFactor": [*base, 1.0],
                                             "metallicFactor": float(metallic or 0.0),
                                             "roughnessFactor": float(roughness)},
                    "doubleSided": True}
        extensions = {}
        if metallic is None:
            extensions["KHR_materials_specular"] = {"specularFactor": 0.0}
        if texture is not None:
            material["pbrMetallicRoughness"]["baseColorTexture"] = {"index": texture}
        if emission is not None:
            factor, strength = emission
            material["emissiveFactor"] = [float(x) for x in factor]
            extensions["KHR_materials_emissive_strength"] = {"emissiveStrength": float(strength)}
        if extensions:
            material["extensions"] = extensions
        self.gltf["materials"].append(material)
        return len(self.gltf["materials"]) - 1

    def mesh(self, name, primitives):
        """A mesh of primitives given as (attributes, indices accessor, material)."""
        self.gltf["meshes"].append({"name": name, "primitives": [
            {"attributes": attributes, "indices": indices, "material": material,
             "mode": TRIANGLES} for attributes, indices, material in primitives]})
        return len(self.gltf["meshes"]) - 1

    def node(self, node):
        """A root node of the scene."""
        self.gltf["nodes"].append(node)
        self.gltf["scenes"][0]["nodes"].append(len(self.gltf["nodes"]) - 1)
        return len(self.gltf["nodes"]) - 1

    def mesh_node(self, name, material, positions, normals, triangles, uvs=None):
        """A root node over a mesh of one primitive on vertices of its own."""
        mesh = self.mesh(name, [(self.geometry(positions, normals, uvs),
                                 self.indices(triangles), material)])
        return self.node({"name": name, "mesh": mesh})

    def quad_light(self, name, corners, colour, strength):
        """An emissive quad (or several), one-sided, its front given by the winding."""
        material = self.material(name, None, emission=(colour, strength))
        return self.mesh_node(name, material, *quads(*corners))

    def camera(self, name, yfov, aspect_ratio, translation, rotation, extras):
        """A perspective camera and its node (named "camera"); extras hold what glTF has no
        field for (the lens, the shutter)."""
        self.gltf["cameras"].append({"name": name, "type": "perspective",
                                     "perspective": {"yfov": yfov, "aspectRatio": aspect_ratio,
                                                     "znear": 0.01, "zfar": 1000.0}})
        return self.node({"name": "camera", "camera": len(self.gltf["cameras"]) - 1,
                          "translation": [float(x) for x in translation],
                          "rotation": [float(x) for x in rotation], "extras": extras})

    def translation_animation(self, name, node, times, translations):
        """A LINEAR translation channel of node through the keys (times, translations)."""
        inputs = self.accessor(np.asarray(times, dtype=np.float64), "SCALAR", "keys",
                               bounds=True)
        outputs = self.accessor(np.asarray(translations, dtype=np.float64), "VEC3", "keys")
        self.gltf["animations"].append({"name": name,
                                        "samplers": [{"input": inputs, "output": outputs,
                                                      "interpolation": "LINEAR"}],
                                        "channels": [{"sampler": 0,
                                                      "target": {"node": node,
                                                                 "path": "translation"}}]})

    def triangle_count(self):
        """The triangles the scene's nodes draw, a mesh counting once for each node over it."""
        g = self.gltf
        return sum(g["accessors"][p["indices"]]["count"] // 3
                   for node in g["nodes"] if "mesh" in node
                   for p in g["meshes"][node["mesh"]]["primitives"])

    def write(self, gltf_path):
        """Writes the scene as gltf_path, its buffer beside it with the suffix .bin, and its
        textures beside it; returns the (file name, bytes) written. Failure if one cannot be.

        Each file is replaced atomically, the images and the buffer before the .gltf, so that
        the new .gltf never refers to old ones.
        """
        gltf_path = Path(gltf_path)
        bin_name = gltf_path.with_suffix(".bin").name
        self.gltf["buffers"].append({"byteLength": self.offset, "uri": bin_name})
        gltf = {key: value for key, value in self.gltf.items() if value != []}
        files = [*self.images.items(), *self.side_files.items(), (bin_name, b"".join(self.chunks)),
                 (gltf_path.name, to_json(gltf).encode())]
        for name, data in files:
            write_atomically(gltf_path.parent / name, data)
        return files
