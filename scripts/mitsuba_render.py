"""Render a pmjtrace glTF scene with Mitsuba 3 and time the render call alone; or score EXR
images against a reference.

scripts/bench_peers.py runs this with the Python of its virtual environment, where mitsuba
is installed, and with DRJIT_LIBLLVM_PATH set for the LLVM variants:

  mitsuba_render.py render SCENE.gltf --spp N --sampler multijitter --threads T --seed S -o out.exr
  mitsuba_render.py rmse REFERENCE.exr IMAGE.exr...

render: converts the scene (below), sets Dr.Jit's thread count and times a render: user+sys
CPU seconds of the whole process (every thread) and wall seconds around the render call and
its evaluation only. When that render had to compile a kernel (Dr.Jit keeps compiled kernels
in memory and on disk, so only the first run of a scene, sampler and spp compiles), it renders
again with the same seed and times that instead. It writes the image to the EXR and prints one
JSON object: cpu_seconds, wall_seconds, warmed_up (whether it rendered twice),
compiled_kernels (by the timed render: 0), sample_count (what the sampler really takes per
pixel: ldsampler rounds up to a power of 4, multijitter to a near-square product), threads,
variant, mitsuba and drjit (their versions).

The scene: what pmjtrace's anchor scenes use of glTF 2.0 (triangle meshes in a node tree,
buffers in data URIs or files beside the scene, a perspective camera looking down -Z of its
node with Y up). baseColorFactor becomes a one-sided `diffuse` BSDF; emissiveFactor, times
KHR_materials_emissive_strength, an `area` emitter, which emits from the front face by
winding as pmjtrace's do. Faces are flat: vertex normals are not read (the anchors' agree
with their faces' winding). A `path` integrator with --max-depth segments and no Russian
roulette, box-filtered 256x256 float RGB film, no background light.

rmse: prints a JSON list, for each image, of the root mean square difference from the
reference over all pixels and the R, G, B channels of linear radiance.
"""

import argparse
import base64
import json
import math
import os
import resource
import sys
import time
from pathlib import Path

import drjit as dr
import mitsuba as mi
import numpy as np

VARIANT = "llvm_ad_rgb"
NO_ROULETTE = 1 << 30  # rr_depth beyond any path length
COMPONENT_TYPES = {5120: np.int8, 5121: np.uint8, 5122: np.int16, 5123: np.uint16,
                   5125: np.uint32, 5126: np.float32}
COMPONENTS = {"SCALAR": 1, "VEC2": 2, "VEC3": 3, "VEC4": 4, "MAT4": 16}
TRIANGLES = 4


# --- glTF ---

def read_gltf(path):
    """The glTF document of path and the bytes of each of its buffers."""
    document = json.loads(Path(path).read_text())
    buffers = []
    for b in document["buffers"]:
        uri = b["uri"]
        buffers.append(base64.b64decode(uri.split(",", 1)[1]) if uri.startswith("data:")
                       else (Path(path).parent / uri).read_bytes())
    return document, buffers


def accessor(document, buffers, index):
    """Accessor index as a (count, components) array."""
    a = document["accessors"][index]
    view = document["bufferViews"][a["bufferView"]]
    dtype = np.dtype(COMPONENT_TYPES[a["componentType"]])
    width = COMPONENTS[a["type"]]
    stride = view.get("byteStride", dtype.itemsize * width)
    start = view.get("byteOffset", 0) + a.get("byteOffset", 0)
    rows = np.lib.stride_tricks.as_strided(
        np.frombuffer(buffers[view["buffer"]], dtype, offset=start,
                      count=(a["count"] - 1) * stride // dtype.itemsize + width),
        shape=(a["count"], width), strides=(stride, dtype.itemsize))
    return np.array(rows)


def quaternion_matrix(x, y, z, w):
    return np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
                     [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
                     [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]])


def local_matrix(node):
    """A node's 4x4 transform: its matrix, or translation * rotation * scale."""
    if "matrix" in node:
        return np.array(node["matrix"], dtype=float).reshape(4, 4).T  # glTF is column-major
    m = np.eye(4)
    m[:3, :3] = quaternion_matrix(*node.get("rotation", (0, 0, 0, 1))) * node.get("scale", (1, 1, 1))
    m[:3, 3] = node.get("translation", (0, 0, 0))
    return m


def world_nodes(document):
    """(node, world matrix) for every node of the default scene, parents first."""
    scene = document["scenes"][document.get("scene", 0)]
    stack = [(i, np.eye(4)) for i in reversed(scene["nodes"])]
    while stack:
        index, parent = stack.pop()
        node = document["nodes"][index]
        world = parent @ local_matrix(node)
        yield node, world
        stack += [(child, world) for child in reversed(node.get("children", []))]


# --- the Mitsuba scene ---

def material_properties(material):
    """The Properties of a mesh of material: its diffuse BSDF and, if it emits, its emitter."""
    props = mi.Properties()
    colour = material.get("pbrMetallicRoughness", {}).get("baseColorFactor", (1, 1, 1, 1))
    props["bsdf"] = mi.load_dict({"type": "diffuse",
                                  "reflectance": {"type": "rgb", "value": list(colour[:3])}})
    strength = material.get("extensions", {}).get("KHR_materials_emissive_strength", {})
    radiance = [c * strength.get("emissiveStrength", 1.0)
                for c in material.get("emissiveFactor", (0, 0, 0))]
    if any(radiance):
        props["emitter"] = mi.load_dict({"type": "area",
                                         "radiance": {"type": "rgb", "value": radiance}})
    return props


def mesh(name, positions, faces, props):
    """A Mitsuba mesh of world-space positions (n, 3) and triangles (m, 3)."""
    shape = mi.Mesh(name, len(positions), len(faces), props=props)
    params = mi.traverse(shape)
    params["vertex_positions"] = mi.Float(positions.astype(np.float32).ravel())
    params["faces"] = mi.UInt32(faces.astype(np.uint32).ravel())
    params.update()
    return shape


def primitive_meshes(document, buffers, node, world):
    """The Mitsuba meshes of a node's mesh primitives, transformed to world space."""
    materials = document.get("materials", [])
    for i, primitive in enumerate(document["meshes"][node["mesh"]]["primitives"]):
        if primitive.get("mode", TRIANGLES) != TRIANGLES:
            raise ValueError(f"mesh {node['mesh']}: only triangle primitives are supported")
        local = accessor(document, buffers, primitive["attributes"]["POSITION"])
        positions = local @ world[:3, :3].T + world[:3, 3]
        faces = (accessor(document, buffers, primitive["indices"]).reshape(-1, 3)
                 if "indices" in primitive else np.arange(len(positions)).reshape(-1, 3))
        material = materials[primitive["material"]] if "material" in primitive else {}
        yield mesh(f"{node.get('name', 'mesh')}-{i}", positions, faces, material_properties(material))


def sensor(camera, world, spp, sampler, resolution):
    """A perspective sensor at a glTF camera node: it looks down the node's -Z, Y up."""
    if camera["type"] != "perspective":
        raise ValueError("only perspective cameras are supported")
    origin = world[:3, 3]
    forward = world[:3, :3] @ (0, 0, -1)
    up = world[:3, :3] @ (0, 1, 0)
    width, height = resolution
    return {"type": "perspective",
            "fov_axis": "y", "fov": math.degrees(camera["perspective"]["yfov"]),
            "to_world": mi.ScalarTransform4f().look_at(origin=origin.tolist(),
                                                       target=(origin + forward).tolist(),
                                                       up=up.tolist()),
            "sampler": {"type": sampler, "sample_count": spp},
            "film": {"type": "hdrfilm", "width": width, "height": height,
                     "pixel_format": "rgb", "component_format": "float32",
                     "rfilter": {"type": "box"}}}


def scene_dict(path, spp, sampler, max_depth, resolution):
    """The mi.load_dict description of the glTF scene at path: its meshes, its first
    camera, and the path integrator."""
    document, buffers = read_gltf(path)
    scene = {"type": "scene",
             "integrator": {"type": "path", "max_depth": max_depth, "rr_depth": NO_ROULETTE}}
    for node, world in world_nodes(document):
        if "mesh" in node:
            for shape in primitive_meshes(document, buffers, node, world):
                scene[f"shape{len(scene)}"] = shape
        if "camera" in node and "sensor" not in scene:
            scene["sensor"] = sensor(document["cameras"][node["camera"]], world, spp, sampler,
                                     resolution)
    if "sensor" not in scene:
        raise ValueError(f"{path}: no camera")
    return scene


# --- commands ---

def cpu_seconds():
    usage = resource.getrusage(resource.RUSAGE_SELF)
    return usage.ru_utime + usage.ru_stime


def render(scene, spp, seed):
    """Renders and evaluates the image (Dr.Jit traces lazily)."""
    image = mi.render(scene, spp=spp, seed=seed)
    dr.eval(image)
    dr.sync_thread()
    return image


def timed_render(scene, spp, seed):
    """The image of a render and what it took, with the kernels it compiled."""
    dr.kernel_history_clear()
    cpu, wall = cpu_seconds(), time.perf_counter()
    image = render(scene, spp, seed)
    cpu, wall = cpu_seconds() - cpu, time.perf_counter() - wall
    compiled = sum(1 for k in dr.kernel_history() if not k.get("cache_hit", True))
    return image, {"cpu_seconds": cpu, "wall_seconds": wall, "compiled_kernels": compiled}


def render_command(args):
    dr.set_thread_count(args.threads)
    mi.set_variant(VARIANT)
    dr.set_flag(dr.JitFlag.KernelHistory, True)
    scene = mi.load_dict(scene_dict(args.scene, args.spp, args.sampler, args.max_depth,
                                    args.res))
    image, timing = timed_render(scene, args.spp, args.seed)
    warmed_up = timing["compiled_kernels"] > 0
    if warmed_up:
        image, timing = timed_render(scene, args.spp, args.seed)
    threads = dr.thread_count()
    dr.set_thread_count(os.cpu_count())  # Mitsuba 3.9.1 hangs writing an EXR with one thread
    mi.Bitmap(image).write(str(args.output))
    print(json.dumps({**timing, "warmed_up": warmed_up,
                      "sample_count": scene.sensors()[0].sampler().sample_count(),
                      "threads": threads, "variant": VARIANT, "mitsuba": mi.__version__,
                      "drjit": dr.__version__}))


def rgb(path):
    """The R, G, B channels of an EXR as an (h, w, 3) float64 array."""
    bitmap = mi.Bitmap(str(path))
    names = [field.name for field in bitmap.struct_()]
    pixels = np.array(bitmap, dtype=np.float64).reshape(bitmap.height(), bitmap.width(), -1)
    return pixels[:, :, [names.index(c) for c in "RGB"]]


def rmse_command(args):
    mi.set_variant("scalar_rgb")
    reference = rgb(args.reference)
    print(json.dumps([float(np.sqrt(np.mean((rgb(image) - reference) ** 2)))
                      for image in args.images]))


def resolution(text):
    width, height = (int(v) for v in text.split("x"))
    return width, height


def main(argv):
    parser = argparse.ArgumentParser(description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    commands = parser.add_subparsers(dest="command", required=True)
    r = commands.add_parser("render", help="render a glTF scene and time the render call")
    r.add_argument("scene", type=Path)
    r.add_argument("--spp", type=int, required=True)
    r.add_argument("--sampler", default="multijitter", help="a Mitsuba sampler plugin")
    r.add_argument("--threads", type=int, required=True)
    r.add_argument("--seed", type=int, default=0)
    r.add_argument("--max-depth", type=int, default=5)
    r.add_argument("--res", type=resolution, default=(256, 256), help="WIDTHxHEIGHT")
    r.add_argument("-o", "--output", type=Path, required=True)
    r.set_defaults(run=render_command)
    s = commands.add_parser("rmse", help="RMSE of images against a reference")
    s.add_argument("reference", type=Path)
    s.add_argument("images", type=Path, nargs="+")
    s.set_defaults(run=rmse_command)
    args = parser.parse_args(argv)
    args.run(args)


if __name__ == "__main__":
    main(sys.argv[1:])
