#!/usr/bin/python3
"""Write pmjtrace's test scenes: Utah teapots made to exercise one sampling dimension each.

- teapots-checker: three checkered teapots on a checkerboard (pixel sampling, hard edges).
  The board's tiles are geometry, two materials, so its edges are sharp whatever the
  texture filter; the teapots carry a checker texture through the Bezier patches' own (u, v)
  parameters, its checks 32 texels wide, so that bilinear filtering blurs an edge over 1/32
  of a check. A large soft area light overhead and a fill light behind the camera.
- teapots-textured: the same layout, lights and camera, with a smooth periodic sinusoidal
  colour texture on the teapots and the ground (pixel sampling, smooth integrand).
- teapots-arealight: the teapots in plain colours on a plain floor, lit only by one square
  area light (the light's dimensions: penumbrae).
- dof: one teapot in focus, in front of small bright emitters at depths from 6 to 19, seen
  through a wide thin lens (the lens dimension: bokeh disks).
- motion-blur: a teapot sliding sideways over the shutter [0, 1] and a small light moving
  past behind it (the time dimension: streaks).
- teapots-glossy: the checkerboard layout and lights with glTF metallic-roughness teapots,
  rough gold, a red dielectric with its specular layer and polished silver (the BSDF
  dimensions: glossy reflections of the board and the lights).
- teapots-sky: rough gold, glossy red and a Lambertian blue teapot on a plain ground, lit
  by an environment map alone, teapots-sky.hdr, a sky with a small bright sun (render it
  with --env scenes/teapots-sky.hdr; the light's dimension over an image).

Every scene is glTF 2.0: scenes/NAME.gltf with its buffer NAME.bin, and PNG textures
NAME-*.png where it has any, all referenced by relative URIs. Each teapot is one node over a
mesh in Newell's Z-up coordinates (teapot.py), placed by its translation, rotation and
scale; the teapots of a scene share one set of vertex accessors. Every file is written
atomically (buffers and images before the .gltf that refers to them), and a run writes the
same bytes every time.

Usage:
  scripts/make_scenes.py                        # all seven scenes into scenes/
  scripts/make_scenes.py --only dof,motion-blur --output-dir /tmp/scenes
"""

import argparse
import math
import sys
from pathlib import Path

import numpy as np

from gltf_writer import Document, quads
from script_support import (REPOSITORY, Failure, add_teapot_resolution_argument, in_repository,
                            name_list)
from teapot import tessellate_teapot_with_uvs

DEFAULT_OUTPUT_DIR = REPOSITORY / "scenes"
# Coarser than the default scene's 12, to keep the scenes small; shading normals hide
# the facets.
DEFAULT_TEAPOT_RESOLUTION = 10
GENERATOR = "scripts/make_scenes.py"

ASPECT = 4.0 / 3.0  # the scenes are framed for 400x300
YFOV = math.radians(35.0)
UP = np.array([0.0, 1.0, 0.0])

TEAPOT_WIDTH = 1.0  # spout tip to handle, in scene units
# The teapot's bottom lies in its local z = 0 plane; lifting it this little keeps it from
# being coplanar with the ground.
TEAPOT_FLOOR_GAP = 1e-4

# The three-teapot layout: (x, z, yaw in degrees) of each teapot's body axis. A yaw turns
# the spout (+x in Newell's coordinates) towards -z for positive angles.
TEAPOT_LAYOUT = ((-1.2, -0.45, 35.0), (0.05, 0.4, -30.0), (1.25, -0.35, 160.0))
TEAPOT_TINTS = ((0.85, 0.22, 0.16), (0.95, 0.72, 0.18), (0.22, 0.42, 0.85))
TEAPOTS_CAMERA_EYE = (0.0, 2.1, 4.1)
TEAPOTS_CAMERA_TARGET = (0.0, 0.2, -0.05)
# The ground, as a grid of square tiles: x in [-GROUND_HALF_WIDTH, +], z in GROUND_Z.
GROUND_HALF_WIDTH = 10.0
GROUND_Z = (-16.0, 6.0)
GROUND_TILE = 0.5
GROUND_LIGHT = (0.75, 0.75, 0.75)
GROUND_DARK = (0.12, 0.12, 0.12)
# Checks on the teapots: the texture holds CHECKS_S x CHECKS_T checks of CHECK_TEXELS
# texels each, once per patch (its s runs around the body, four patches to a turn).
CHECK_TEXELS = 32
CHECKS_S, CHECKS_T = 8, 4
CHECK_LIGHT, CHECK_DARK = 1.0, 0.06
# The smooth texture: one period over the texture in each direction.
SMOOTH_TEXELS = 64
# (mean, amplitude) per channel, linear: vivid on the teapots, subdued on the ground.
SMOOTH_TEAPOT = ((0.45, 0.45, 0.45), (0.35, 0.35, 0.35))
SMOOTH_GROUND = ((0.5, 0.45, 0.35), (0.15, 0.12, 0.1))
SMOOTH_GROUND_PERIOD = 2.5  # scene units per texture repeat on the ground

# Lights of the teapot layouts: (centre, half width, half height, radiance, the point the
# quad faces). The key light is large and overhead, out of the camera's view, as is the fill
# light behind the camera.
KEY_LIGHT = ((0.6, 4.5, 0.8), 1.6, 1.6, 3.0, (0.0, 0.0, 0.0))
FILL_LIGHT = ((-2.5, 3.0, 6.5), 1.5, 1.0, 1.2, (0.0, 0.3, 0.0))
# The only light of teapots-arealight, horizontal, facing down, out of the camera's view:
# (centre, half width, half height, radiance). Its size against its height above the
# teapots makes penumbrae a few pixels wide.
AREA_LIGHT = ((0.7, 2.4, -1.9), 0.4, 0.4, 30.0)

DOF_CAMERA_EYE = (0.0, 0.5, 3.6)
DOF_CAMERA_TARGET = (0.0, 0.24, 0.0)
DOF_APERTURE_RADIUS = 0.2
DOF_TEAPOT = (0.0, 0.0, 25.0)  # x, z, yaw
# The ground ends just behind the teapot, before the emitters: lit by them at a grazing
# angle, it would only sparkle with their noise.
DOF_GROUND_Z = (-2.5, 4.0)
DOF_GROUND_ALBEDO = (0.3, 0.3, 0.3)
DOF_KEY_LIGHT = ((1.2, 3.0, 2.6), 0.9, 0.9, 6.0, (0.0, 0.2, 0.0))
# The bokeh emitters: where each appears (sx, sy in [-1, 1] across the frame, right and
# up), its distance along the view axis and its colour (linear, max 1; the emissiveFactor,
# with BOKEH_RADIANCE as the strength). Each is a square facing the camera whose side grows
# with its distance, so that all of them would look equally large (BOKEH_SIZE of the
# distance) if they were in focus.
BOKEH_SIZE = 0.016
BOKEH_EMITTERS = (
    (-0.78, 0.62, 6.0, (1.0, 0.75, 0.45)),
    (-0.42, 0.80, 11.0, (0.55, 0.75, 1.0)),
    (-0.10, 0.55, 16.0, (1.0, 0.55, 0.35)),
    (0.30, 0.78, 8.0, (1.0, 0.95, 0.8)),
    (0.62, 0.50, 13.0, (0.5, 1.0, 0.6)),
    (0.85, 0.82, 19.0, (1.0, 0.6, 0.9)),
    (-0.62, 0.20, 9.0, (1.0, 0.9, 0.6)),
    (0.55, 0.12, 6.5, (0.6, 0.8, 1.0)),
    (0.08, 0.30, 7.0, (1.0, 0.8, 0.55)),
    (-0.92, -0.05, 14.0, (0.7, 0.7, 1.0)),
)
BOKEH_RADIANCE = 30.0

MOTION_CAMERA_EYE = (0.0, 1.3, 3.4)
MOTION_CAMERA_TARGET = (0.0, 0.3, 0.0)
MOTION_SHUTTER = (0.0, 1.0)
MOTION_TEAPOT_PATH = ((-0.2, 0.0), (0.2, 0.0))  # (x, z) at shutter open and close
MOTION_TEAPOT_YAW = -20.0
MOTION_TEAPOT_COLOUR = (0.85, 0.22, 0.16)
MOTION_GROUND_ALBEDO = (0.5, 0.5, 0.5)
MOTION_GROUND_Z = (-20.0, 5.0)
MOTION_GROUND_HALF_WIDTH = 12.0
MOTION_KEY_LIGHT = ((0.8, 3.5, 2.5), 1.5, 1.5, 3.5, (0.0, 0.0, 0.0))
# The moving light: a small square going from one point to the other, facing a point high
# above the camera (MOTION_LIGHT_AIM) so that it shows to the camera but sheds little light
# on the ground, whose rare samples of it would sparkle.
MOTION_LIGHT_PATH = ((-1.3, 0.9, -1.2), (1.1, 1.25, -1.2))
MOTION_LIGHT_AIM = (0.0, 3.8, 3.4)
MOTION_LIGHT_HALF_SIZE = 0.08
MOTION_LIGHT_RADIANCE = 60.0
MOTION_LIGHT_COLOUR = (1.0, 0.8, 0.5)


# --- small geometry helpers ---

def normalised(v):
    v = np.asarray(v, dtype=np.float64)
    return v / np.linalg.norm(v)


def quaternion_from_matrix(m):
    """The unit quaternion [x, y, z, w] of the rotation matrix m (columns: the new axes)."""
    trace = m[0, 0] + m[1, 1] + m[2, 2]
    if trace > 0:
        s = 2.0 * math.sqrt(1.0 + trace)
        q = [(m[2, 1] - m[1, 2]) / s, (m[0, 2] - m[2, 0]) / s, (m[1, 0] - m[0, 1]) / s, s / 4]
    else:
        i = int(np.argmax([m[0, 0], m[1, 1], m[2, 2]]))
        j, k = (i + 1) % 3, (i + 2) % 3
        s = 2.0 * math.sqrt(1.0 + m[i, i] - m[j, j] - m[k, k])
        q = [0.0, 0.0, 0.0, (m[k, j] - m[j, k]) / s]
        q[i] = s / 4
        q[j] = (m[j, i] + m[i, j]) / s
        q[k] = (m[k, i] + m[i, k]) / s
    q = np.array(q)
    return [float(x) for x in q / np.linalg.norm(q)]


def look_at(eye, target):
    """Rotation [x, y, z, w] turning a glTF camera (looking down -z, y up) from eye to target."""
    back = normalised(np.subtract(eye, target))
    right = normalised(np.cross(UP, back))
    up = np.cross(back, right)
    return quaternion_from_matrix(np.stack([right, up, back], axis=1))


def camera_axes(eye, target):
    """The camera's forward, right and up unit vectors."""
    forward = normalised(np.subtract(target, eye))
    right = normalised(np.cross(forward, UP))
    return forward, right, np.cross(right, forward)


def teapot_rotation(yaw_degrees):
    """Newell's Z up to Y up (-90 degrees about x), then a yaw about y: [x, y, z, w]."""
    yaw = math.radians(yaw_degrees)
    cos, sin = math.cos(yaw), math.sin(yaw)
    yaw_matrix = np.array([[cos, 0.0, sin], [0.0, 1.0, 0.0], [-sin, 0.0, cos]])
    z_up_to_y_up = np.array([[1.0, 0.0, 0.0], [0.0, 0.0, 1.0], [0.0, -1.0, 0.0]])
    return quaternion_from_matrix(yaw_matrix @ z_up_to_y_up)


def facing_quad(centre, half_width, half_height, towards):
    """Corners of a rectangle centred at centre whose front faces the point towards.

    Counter-clockwise seen from the front, as quads() wants; its width runs horizontally
    (along x for a horizontal quad).
    """
    n = normalised(np.subtract(towards, centre))
    # Horizontal, unless the quad itself is (nearly) horizontal: then along x.
    x_axis = np.array([1.0, 0.0, 0.0])
    e1 = normalised(np.cross(UP, n) if abs(n[1]) < 0.999 else x_axis - n * n[0])
    e2 = np.cross(n, e1)
    c = np.asarray(centre, dtype=np.float64)
    w, h = half_width * e1, half_height * e2
    return [tuple(c - w - h), tuple(c + w - h), tuple(c + w + h), tuple(c - w + h)]


def ground_grid(half_width, z_range, tile):
    """A ground grid at y = 0 facing up: positions, normals, and the triangles of the two
    checker colours (the tile at the origin's corner is light)."""
    nx = int(round(2 * half_width / tile))
    nz = int(round((z_range[1] - z_range[0]) / tile))
    x = -half_width + tile * np.arange(nx + 1)
    z = z_range[0] + tile * np.arange(nz + 1)
    xx, zz = np.meshgrid(x, z, indexing="ij")
    positions = np.stack([xx.ravel(), np.zeros(xx.size), zz.ravel()], axis=1)
    normals = np.tile([0.0, 1.0, 0.0], (len(positions), 1))
    grid = np.arange(len(positions)).reshape(nx + 1, nz + 1)
    # Seen from above (+y), x to the right and -z up: (x0, z1), (x1, z1), (x1, z0), (x0, z0).
    a, b = grid[:-1, 1:], grid[1:, 1:]
    c, d = grid[1:, :-1], grid[:-1, :-1]
    # Tile (i, j) of the grid is light when its corner's tile coordinates sum to an even number.
    ix = np.rint(x[:-1] / tile).astype(np.int64)
    iz = np.rint(z[:-1] / tile).astype(np.int64)
    light = (ix[:, None] + iz[None, :]) % 2 == 0
    sets = []
    for mask in (light, ~light):
        sets.append(np.concatenate([np.stack([a[mask], b[mask], c[mask]], axis=1),
                                    np.stack([a[mask], c[mask], d[mask]], axis=1)]))
    return positions, normals, sets


def ground_quad(half_width, z_range, uv_period=None):
    """One quad at y = 0 facing up, with texture coordinates repeating every uv_period."""
    z0, z1 = z_range
    positions, normals, triangles = quads([(-half_width, 0, z1), (half_width, 0, z1),
                                           (half_width, 0, z0), (-half_width, 0, z0)])
    uvs = None
    if uv_period:
        uvs = np.stack([positions[:, 0] / uv_period, positions[:, 2] / uv_period], axis=1)
    return positions, normals, uvs, triangles


# --- images ---

def srgb_bytes(linear):
    """8-bit sRGB encoding of linear values in [0, 1]."""
    linear = np.clip(np.asarray(linear, dtype=np.float64), 0.0, 1.0)
    encoded = np.where(linear <= 0.0031308, 12.92 * linear,
                       1.055 * np.power(linear, 1 / 2.4) - 0.055)
    return np.round(255.0 * encoded).astype(np.uint8)


def checker_image():
    """Light and dark checks, CHECKS_S x CHECKS_T of them, each CHECK_TEXELS square."""
    s = np.arange(CHECKS_S * CHECK_TEXELS) // CHECK_TEXELS
    t = np.arange(CHECKS_T * CHECK_TEXELS) // CHECK_TEXELS
    light = (t[:, None] + s[None, :]) % 2 == 0
    value = np.where(light, CHECK_LIGHT, CHECK_DARK)
    return srgb_bytes(np.repeat(value[..., None], 3, axis=2))


def smooth_image(mean, amplitude):
    """A low-frequency colour pattern, one period over the texture in both directions (so
    that it repeats without a seam): sinusoids of amplitude about mean, per channel."""
    n = SMOOTH_TEXELS
    s = (np.arange(n) + 0.5) / n
    ss, tt = np.meshgrid(s, s, indexing="xy")  # ss varies along a row, tt down the rows
    two_pi = 2 * math.pi
    waves = (np.sin(two_pi * ss), np.sin(two_pi * tt + 1.0), np.cos(two_pi * (ss + tt)))
    return srgb_bytes(np.stack([m + a * w for m, a, w in zip(mean, amplitude, waves)],
                               axis=-1))


# --- the scenes ---

class Teapot:
    """The tessellated teapot in Newell's coordinates, and the node scale of TEAPOT_WIDTH."""

    def __init__(self, resolution):
        self.positions, self.normals, self.uvs, self.triangles = \
            tessellate_teapot_with_uvs(resolution)
        self.scale = TEAPOT_WIDTH / float(np.ptp(self.positions[:, 0]))

    def node(self, name, mesh, x, z, yaw):
        return {"name": name, "mesh": mesh,
                "translation": [float(x), TEAPOT_FLOOR_GAP, float(z)],
                "rotation": teapot_rotation(yaw), "scale": [self.scale] * 3}


def add_teapots(doc, teapot, materials, layout, with_uvs):
    """One node per (x, z, yaw) of layout, each with its material, over shared vertices."""
    attributes = doc.geometry(teapot.positions, teapot.normals,
                              teapot.uvs if with_uvs else None)
    indices = doc.indices(teapot.triangles)
    nodes = []
    for k, ((x, z, yaw), material) in enumerate(zip(layout, materials)):
        name = f"Utah teapot {k + 1}"
        mesh = doc.mesh(name, [(attributes, indices, material)])
        nodes.append(doc.node(teapot.node(name, mesh, x, z, yaw)))
    return nodes


def add_lights(doc, lights):
    for k, (centre, half_width, half_height, strength, aim) in enumerate(lights):
        doc.quad_light(f"area light {k + 1}", [facing_quad(centre, half_width, half_height, aim)],
                       (1.0, 1.0, 1.0), strength)


def add_camera(doc, eye, target, extras):
    doc.camera("camera", YFOV, ASPECT, eye, look_at(eye, target), extras)


def teapots_camera(doc):
    forward, _, _ = camera_axes(TEAPOTS_CAMERA_EYE, TEAPOTS_CAMERA_TARGET)
    focus = float(np.dot(np.subtract(TEAPOTS_CAMERA_TARGET, TEAPOTS_CAMERA_EYE), forward))
    add_camera(doc, TEAPOTS_CAMERA_EYE, TEAPOTS_CAMERA_TARGET,
               {"aperture_radius": 0.0, "focus_distance": focus})


def checkerboard_stage(doc):
    """The checkerboard the teapots stand on, its key and fill lights and the camera."""
    positions, normals, (light, dark) = ground_grid(GROUND_HALF_WIDTH, GROUND_Z, GROUND_TILE)
    attributes = doc.geometry(positions, normals)
    doc.node({"name": "checkerboard", "mesh": doc.mesh("checkerboard", [
        (attributes, doc.indices(light), doc.material("light tiles", GROUND_LIGHT)),
        (attributes, doc.indices(dark), doc.material("dark tiles", GROUND_DARK))])})
    add_lights(doc, [KEY_LIGHT, FILL_LIGHT])
    teapots_camera(doc)


def teapots_checker(doc, teapot, prefix):
    texture = doc.texture(f"{prefix}-teapot.png", checker_image())
    materials = [doc.material(f"teapot {k + 1} checker", tint, texture)
                 for k, tint in enumerate(TEAPOT_TINTS)]
    add_teapots(doc, teapot, materials, TEAPOT_LAYOUT, with_uvs=True)
    checkerboard_stage(doc)


def teapots_textured(doc, teapot, prefix):
    texture = doc.texture(f"{prefix}-teapot.png", smooth_image(*SMOOTH_TEAPOT))
    materials = [doc.material(f"teapot {k + 1} textured", (1.0, 1.0, 1.0), texture)
                 for k in range(len(TEAPOT_LAYOUT))]
    add_teapots(doc, teapot, materials, TEAPOT_LAYOUT, with_uvs=True)
    positions, normals, uvs, triangles = ground_quad(GROUND_HALF_WIDTH, GROUND_Z,
                                                     SMOOTH_GROUND_PERIOD)
    ground_texture = doc.texture(f"{prefix}-ground.png", smooth_image(*SMOOTH_GROUND))
    material = doc.material("ground textured", (1.0, 1.0, 1.0), ground_texture)
    doc.mesh_node("ground", material, positions, normals, triangles, uvs)
    add_lights(doc, [KEY_LIGHT, FILL_LIGHT])
    teapots_camera(doc)


def teapots_arealight(doc, teapot, prefix):
    materials = [doc.material(f"teapot {k + 1}", tint) for k, tint in enumerate(TEAPOT_TINTS)]
    add_teapots(doc, teapot, materials, TEAPOT_LAYOUT, with_uvs=False)
    positions, normals, _, triangles = ground_quad(GROUND_HALF_WIDTH, GROUND_Z)
    doc.mesh_node("ground", doc.material("ground", GROUND_LIGHT), positions, normals, triangles)
    centre, half_width, half_height, strength = AREA_LIGHT
    # Horizontal, facing straight down.
    below = np.add(centre, (0.0, -1.0, 0.0))
    doc.quad_light("square area light", [facing_quad(centre, half_width, half_height, below)],
                   (1.0, 1.0, 1.0), strength)
    teapots_camera(doc)


def dof(doc, teapot, prefix):
    x, z, yaw = DOF_TEAPOT
    material = doc.material("teapot", TEAPOT_TINTS[1])
    add_teapots(doc, teapot, [material], [DOF_TEAPOT], with_uvs=False)
    positions, normals, _, triangles = ground_quad(GROUND_HALF_WIDTH, DOF_GROUND_Z)
    doc.mesh_node("ground", doc.material("ground", DOF_GROUND_ALBEDO), positions, normals, triangles)
    add_lights(doc, [DOF_KEY_LIGHT])

    eye = np.array(DOF_CAMERA_EYE)
    forward, right, up = camera_axes(DOF_CAMERA_EYE, DOF_CAMERA_TARGET)
    tan_half = math.tan(0.5 * YFOV)
    for k, (sx, sy, distance, colour) in enumerate(BOKEH_EMITTERS):
        centre = eye + distance * (forward + sx * tan_half * ASPECT * right + sy * tan_half * up)
        half = 0.5 * BOKEH_SIZE * distance
        doc.quad_light(f"bokeh emitter {k + 1}", [facing_quad(centre, half, half, eye)],
                       colour, BOKEH_RADIANCE)

    # Focused on the teapot's body axis, half way up the body.
    focus_point = np.array([x, 0.25 * TEAPOT_WIDTH, z])
    focus = float(np.dot(focus_point - eye, forward))
    add_camera(doc, DOF_CAMERA_EYE, DOF_CAMERA_TARGET,
               {"aperture_radius": DOF_APERTURE_RADIUS, "focus_distance": focus})


def motion_blur(doc, teapot, prefix):
    (x0, z0), (x1, z1) = MOTION_TEAPOT_PATH
    material = doc.material("teapot", MOTION_TEAPOT_COLOUR)
    (node,) = add_teapots(doc, teapot, [material], [(x0, z0, MOTION_TEAPOT_YAW)],
                          with_uvs=False)
    doc.translation_animation("teapot slides sideways", node, MOTION_SHUTTER,
                              [(x0, TEAPOT_FLOOR_GAP, z0), (x1, TEAPOT_FLOOR_GAP, z1)])
    positions, normals, _, triangles = ground_quad(MOTION_GROUND_HALF_WIDTH, MOTION_GROUND_Z)
    doc.mesh_node("ground", doc.material("ground", MOTION_GROUND_ALBEDO), positions, normals,
                  triangles)
    add_lights(doc, [MOTION_KEY_LIGHT])

    # The moving light, modelled around its node's origin, facing MOTION_LIGHT_AIM from the
    # middle of its path.
    start, end = (np.array(p) for p in MOTION_LIGHT_PATH)
    middle = 0.5 * (start + end)
    h = MOTION_LIGHT_HALF_SIZE
    corners = facing_quad(np.zeros(3), h, h, np.subtract(MOTION_LIGHT_AIM, middle))
    light = doc.quad_light("moving light", [corners], MOTION_LIGHT_COLOUR, MOTION_LIGHT_RADIANCE)
    doc.gltf["nodes"][light]["translation"] = [float(v) for v in start]
    doc.translation_animation("light moves sideways", light, MOTION_SHUTTER, [start, end])

    forward, _, _ = camera_axes(MOTION_CAMERA_EYE, MOTION_CAMERA_TARGET)
    focus = float(np.dot(np.subtract(MOTION_CAMERA_TARGET, MOTION_CAMERA_EYE), forward))
    add_camera(doc, MOTION_CAMERA_EYE, MOTION_CAMERA_TARGET,
               {"aperture_radius": 0.0, "focus_distance": focus,
                "shutter": [float(t) for t in MOTION_SHUTTER]})


# teapots-glossy's teapots: (name, base colour, metallic, roughness), in TEAPOT_LAYOUT's order.
GLOSSY_TEAPOTS = (("rough gold", (1.0, 0.77, 0.34), 1.0, 0.35),
                  ("glossy red dielectric", (0.7, 0.08, 0.06), 0.0, 0.25),
                  ("polished silver", (0.95, 0.93, 0.88), 1.0, 0.12))
# teapots-sky's map: equirectangular, its top row up (+y), its centre column toward -z.
SKY_SIZE = (256, 128)
SKY_ZENITH, SKY_HORIZON, SKY_GROUND = (0.1, 0.19, 0.4), (0.38, 0.4, 0.45), (0.05, 0.04, 0.035)
SUN_DIRECTION = (0.55, 0.62, 0.56)  # toward the sun: behind the camera's right shoulder
SUN_ANGULAR_RADIUS = math.radians(3.0)
SUN_RADIANCE = (210.0, 200.0, 180.0)


def sky_map():
    """The sky's radiance per texel (height x width x 3): a gradient from horizon to zenith,
    dark ground below, and a sun disk some 4 texels across, where two thirds of the light
    on an upward surface comes from."""
    width, height = SKY_SIZE
    v = (np.arange(height) + 0.5) / height
    u = (np.arange(width) + 0.5) / width
    theta, phi = np.meshgrid(v * math.pi, (u - 0.5) * 2 * math.pi, indexing="ij")
    directions = np.stack([np.sin(theta) * np.sin(phi), np.cos(theta), -np.sin(theta) * np.cos(phi)], axis=-1)
    up = np.clip(directions[..., 1], 0.0, 1.0)[..., None] ** 0.5
    sky = (1 - up) * np.array(SKY_HORIZON) + up * np.array(SKY_ZENITH)
    rgb = np.where(directions[..., 1:2] > 0, sky, np.array(SKY_GROUND))
    sun = directions @ normalised(SUN_DIRECTION) > math.cos(SUN_ANGULAR_RADIUS)
    rgb[sun] = SUN_RADIANCE
    return rgb


def radiance_hdr(rgb):
    """The bytes of a Radiance HDR file of rgb (rows top first): RGBE texels, each scanline
    run-length encoded as the format's readers expect (literal runs only)."""
    height, width, _ = rgb.shape
    header = f"#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n-Y {height} +X {width}\n".encode()
    largest = rgb.max(axis=-1)
    mantissa, exponent = np.frexp(largest)
    scale = np.where(largest > 1e-32, mantissa * 256.0 / np.maximum(largest, 1e-32), 0.0)
    rgbe = np.zeros((height, width, 4), dtype=np.uint8)
    rgbe[..., :3] = np.clip(rgb * scale[..., None], 0, 255).astype(np.uint8)
    rgbe[..., 3] = np.where(largest > 1e-32, exponent + 128, 0).astype(np.uint8)
    out = bytearray(header)
    for row in rgbe:
        out += bytes([2, 2, width >> 8, width & 255])
        for channel in range(4):
            values = row[:, channel].tobytes()
            for start in range(0, width, 128):
                chunk = values[start:start + 128]
                out += bytes([len(chunk)]) + chunk
    return bytes(out)


def glossy_materials(doc):
    return [doc.material(f"teapot {k + 1} {name}", colour, metallic=metallic, roughness=roughness)
            for k, (name, colour, metallic, roughness) in enumerate(GLOSSY_TEAPOTS)]


def teapots_glossy(doc, teapot, prefix):
    add_teapots(doc, teapot, glossy_materials(doc), TEAPOT_LAYOUT, with_uvs=False)
    checkerboard_stage(doc)


def teapots_sky(doc, teapot, prefix):
    # The polished teapot would focus the sun into caustics on the ground, which paths find
    # only by chance: a Lambertian one stands in for it.
    rough_gold, glossy_red, _ = glossy_materials(doc)
    lambertian = doc.material("teapot 3", TEAPOT_TINTS[2])
    add_teapots(doc, teapot, [rough_gold, glossy_red, lambertian], TEAPOT_LAYOUT, with_uvs=False)
    positions, normals, _, triangles = ground_quad(GROUND_HALF_WIDTH, GROUND_Z)
    doc.mesh_node("ground", doc.material("ground", GROUND_LIGHT), positions, normals, triangles)
    doc.side_files[f"{prefix}.hdr"] = radiance_hdr(sky_map())
    teapots_camera(doc)


SCENES = {
    "teapots-checker": ("Checkered teapots on a checkerboard", teapots_checker),
    "teapots-textured": ("Smoothly textured teapots", teapots_textured),
    "teapots-arealight": ("Teapots lit by one square area light", teapots_arealight),
    "dof": ("A teapot in focus before bokeh emitters", dof),
    "motion-blur": ("A teapot and a light moving over the shutter", motion_blur),
    "teapots-glossy": ("Metal and glossy dielectric teapots on a checkerboard", teapots_glossy),
    "teapots-sky": ("Glossy teapots under a sky with a sun (--env teapots-sky.hdr)", teapots_sky),
}


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--output-dir", type=Path, default=DEFAULT_OUTPUT_DIR,
                        help="the folder to write NAME.gltf, NAME.bin and NAME-*.png into "
                             f"(default: {in_repository(DEFAULT_OUTPUT_DIR)})")
    parser.add_argument("--only", type=name_list(SCENES, "scene"), default=list(SCENES),
                        metavar="A,B,...",
                        help=f"the scenes to write (default: all of {', '.join(SCENES)})")
    add_teapot_resolution_argument(parser, DEFAULT_TEAPOT_RESOLUTION)
    args = parser.parse_args()
    if not args.output_dir.is_dir():
        parser.error(f"--output-dir {args.output_dir} is not a folder")

    teapot = Teapot(args.teapot_resolution)
    for name in args.only:
        title, build = SCENES[name]
        doc = Document(GENERATOR, title)
        build(doc, teapot, name)
        try:
            files = doc.write(args.output_dir / f"{name}.gltf")
        except Failure as e:
            sys.exit(f"{parser.prog}: error: {e}")
        sizes = sum(len(data) for _, data in files)
        print(f"wrote {name}: {', '.join(f for f, _ in files)} ({sizes} bytes, "
              f"{doc.triangle_count()} triangles)")


if __name__ == "__main__":
    main()
