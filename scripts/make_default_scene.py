#!/usr/bin/python3
"""Write pmjtrace's default scene: a Cornell box lit by a square area light, and a Utah teapot.

The room, light and camera follow cornell.gltf, the anchor scene of the comparisons with
Cycles and Mitsuba: a 2x2x2 room spanning x in [-1, 1], y in [0, 2], z in [-1, 1], open at
+z, with white floor, ceiling and back wall, a red left wall (x = -1) and a green right wall
(x = +1), all Lambertian; a 0.5x0.5 emissive quad of radiance 15 just below the ceiling,
facing down; and a pinhole camera at (0, 1, 3.9) looking down -z. In place of the anchor's
two boxes stands a Utah teapot, tessellated from Martin Newell's Bezier patches (teapot.py).

The scene is glTF 2.0: a JSON .gltf next to the binary buffer it references by the relative
URI NAME.bin. Both files are replaced atomically, and a run writes the same bytes every time.

Usage:
  scripts/make_default_scene.py                  # scenes/cornell-box.gltf and cornell-box.bin
  scripts/make_default_scene.py --teapot-resolution 24 --output /tmp/fine.gltf
"""

import argparse
import math
import sys
from pathlib import Path

import numpy as np

from gltf_writer import Document, quads
from script_support import REPOSITORY, Failure, add_teapot_resolution_argument, in_repository
from teapot import tessellate_teapot

DEFAULT_OUTPUT = REPOSITORY / "scenes" / "cornell-box.gltf"
DEFAULT_TEAPOT_RESOLUTION = 12

WHITE = (0.73, 0.73, 0.73)
RED = (0.63, 0.065, 0.05)
GREEN = (0.14, 0.45, 0.091)
TEAPOT_COLOUR = (0.6, 0.65, 0.75)
LIGHT_HALF_SIZE = 0.25
LIGHT_STRENGTH = 15.0
# Below the ceiling rather than in its plane, so that the two never overlap.
LIGHT_Y = 2.0 - 1e-3

CAMERA_POSITION = (0.0, 1.0, 3.9)
CAMERA_YFOV = 0.6806784082777885  # 39 degrees, as in the anchor scene
CAMERA_FOCUS_DISTANCE = 3.9

TEAPOT_WIDTH = 0.8  # spout tip to handle, in scene units
# The body's axis stands slightly left of centre, leaving room for the spout on the right;
# turning the spout 30 degrees towards the camera shows it in three-quarter view.
TEAPOT_AXIS_X = -0.12
TEAPOT_AXIS_Z = 0.0
TEAPOT_YAW = math.radians(-30.0)
# The teapot's bottom would lie exactly in the floor's plane; a gap this small cannot be
# seen but keeps the two surfaces from being coplanar.
TEAPOT_FLOOR_GAP = 1e-4

# cornell-box.gltf lists its cameras after its materials and keeps every index in 32 bits, as
# it did before the generators shared one writer; regenerating it must not change a byte.
SECTIONS = ("nodes", "meshes", "materials", "cameras", "textures", "images", "samplers",
            "animations", "accessors", "bufferViews", "buffers")


def place_teapot(positions, normals):
    """Moves the teapot from Newell's Z-up coordinates onto the box's floor (Y up)."""
    # A rotation by -90 degrees about x takes Z up to Y up: (x, y, z) -> (x, z, -y).
    z_up_to_y_up = np.array([[1.0, 0.0, 0.0], [0.0, 0.0, 1.0], [0.0, -1.0, 0.0]])
    cos, sin = math.cos(TEAPOT_YAW), math.sin(TEAPOT_YAW)
    yaw = np.array([[cos, 0.0, sin], [0.0, 1.0, 0.0], [-sin, 0.0, cos]])
    rotation = yaw @ z_up_to_y_up
    scale = TEAPOT_WIDTH / np.ptp(positions[:, 0])
    positions = positions @ rotation.T * scale
    # The body's axis is Newell's z axis, through the origin.
    positions += [TEAPOT_AXIS_X, TEAPOT_FLOOR_GAP - positions[:, 1].min(), TEAPOT_AXIS_Z]
    return positions, normals @ rotation.T


def build_scene(doc, resolution):
    """Adds the box's walls, its light, the teapot and the camera to doc; returns the
    teapot's triangle count."""
    y = LIGHT_Y
    h = LIGHT_HALF_SIZE
    positions, normals, triangles = tessellate_teapot(resolution)
    doc.mesh_node("floor, ceiling and back wall", doc.material("white diffuse", WHITE),
                  *quads([(-1, 0, 1), (1, 0, 1), (1, 0, -1), (-1, 0, -1)],
                         [(-1, 2, -1), (1, 2, -1), (1, 2, 1), (-1, 2, 1)],
                         [(-1, 0, -1), (1, 0, -1), (1, 2, -1), (-1, 2, -1)]))
    doc.mesh_node("left wall (red)", doc.material("red diffuse", RED),
                  *quads([(-1, 0, 1), (-1, 0, -1), (-1, 2, -1), (-1, 2, 1)]))
    doc.mesh_node("right wall (green)", doc.material("green diffuse", GREEN),
                  *quads([(1, 0, -1), (1, 0, 1), (1, 2, 1), (1, 2, -1)]))
    # Black, as in the anchor scene: the light emits and reflects nothing.
    light = doc.material("ceiling light emitter", None,
                         emission=((1.0, 1.0, 1.0), LIGHT_STRENGTH))
    # Wound like the ceiling, so that it faces down into the room.
    doc.mesh_node("ceiling light", light,
                  *quads([(-h, y, -h), (h, y, -h), (h, y, h), (-h, y, h)]))
    doc.mesh_node("Utah teapot", doc.material("teapot grey-blue diffuse", TEAPOT_COLOUR),
                  *place_teapot(positions, normals), triangles)
    doc.camera("pinhole camera", CAMERA_YFOV, 1.0, CAMERA_POSITION,
               [0.0, 0.0, 0.0, 1.0],  # glTF cameras look down -z
               # No depth of field: a pinhole, focused (were it a lens) on the box's middle.
               {"aperture_radius": 0.0, "focus_distance": CAMERA_FOCUS_DISTANCE})
    return len(triangles)


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--output", type=Path, default=DEFAULT_OUTPUT,
                        help="the .gltf to write; its buffer goes next to it, with the suffix "
                             f".bin (default: {in_repository(DEFAULT_OUTPUT)})")
    add_teapot_resolution_argument(parser, DEFAULT_TEAPOT_RESOLUTION)
    args = parser.parse_args()
    if args.output.suffix != ".gltf":
        parser.error(f"--output must end in .gltf, got {args.output}")

    doc = Document("scripts/make_default_scene.py", "Cornell box with a Utah teapot", SECTIONS,
                   narrow_indices=False)
    teapot_triangles = build_scene(doc, args.teapot_resolution)
    try:
        doc.write(args.output)
    except Failure as e:
        sys.exit(f"{parser.prog}: error: {e}")
    print(f"wrote {args.output} and {args.output.with_suffix('.bin').name}: "
          f"{doc.triangle_count()} triangles "
          f"({teapot_triangles} in the teapot)")


if __name__ == "__main__":
    main()
