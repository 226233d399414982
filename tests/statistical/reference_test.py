#!/usr/bin/python3
"""Regression test of one scene against its reference image (tests/references/).

Renders the scene with the settings its reference was made with (references.json), at
256 spp with the random sequence, and runs `pmjtrace check`, which must pass. Its z-tests
predict each pixel's variance as s^2/n, from the reference's per-sample variance s^2: with
independent samples that is exact, so the tests hold at their stated significance (a
stratified sequence's error is far smaller, which would leave a wrong image room to pass).

With --bad, the scene is first changed the way a bug would change it, and the check must
fail: `light` makes every emitter 10% brighter, `camera` moves the camera sideways by two
pixels, `roughness` makes every glossy surface 20% smoother. This tests the comparator
itself.

When the check fails, the image, the reference and the error image are left in
--failure-dir.

Usage: reference_test.py PMJTRACE REPOSITORY NAME [--bad light|camera|roughness] [--failure-dir DIR]
"""

import json
import math
import shutil
import sys
import tempfile
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "scripts"))
from script_support import (Failure, check_image, reference_image, reference_record,  # noqa: E402
                            reference_test_parser, run_pmjtrace)

SPP, SEQUENCE, SEED = 256, "random", 1


def break_scene(scene, how, height):
    """Rewrites the glTF file `scene`, rendered `height` pixels high, with the given defect."""
    gltf = json.loads(scene.read_text())
    if how == "light":
        for material in gltf.get("materials", []):
            if "emissiveFactor" in material:
                material["emissiveFactor"] = [1.1 * c for c in material["emissiveFactor"]]
    elif how == "roughness":
        for material in gltf.get("materials", []):
            pbr = material.get("pbrMetallicRoughness", {})
            if "KHR_materials_specular" not in material.get("extensions", {}):
                pbr["roughnessFactor"] = 0.8 * pbr.get("roughnessFactor", 1.0)
    else:
        node = next(n for n in gltf["nodes"] if "camera" in n)
        camera = gltf["cameras"][node["camera"]]["perspective"]
        distance = node["extras"]["focus_distance"]
        # Two pixels at the focus distance, along the camera's x (its rotation is a yaw or none).
        pixel = 2 * math.tan(camera["yfov"] / 2) * distance / height
        x, y, z, w = node.get("rotation", [0, 0, 0, 1])
        right = [1 - 2 * (y * y + z * z), 2 * (x * y + w * z), 2 * (x * z - w * y)]
        node["translation"] = [t + 2 * pixel * r for t, r in zip(node["translation"], right)]
    scene.write_text(json.dumps(gltf))


def render_and_check(args, work):
    """Renders the scene (broken first with --bad) as its reference was and checks the image
    against the reference: returns whether it passed, and what check printed."""
    record = reference_record(args.repository, args.name)
    scene = args.repository / record["scene"]
    if args.bad:
        copy = work / "scene"
        shutil.copytree(scene.parent, copy)
        scene = copy / scene.name
        break_scene(scene, args.bad, int(record["resolution"].split("x")[1]))
    image = work / f"{args.name}{'-' + args.bad if args.bad else ''}.exr"
    run_pmjtrace(args.pmjtrace, ["render", scene, "--res", record["resolution"], "--spp", SPP,
                                 "--sequence", SEQUENCE, "--seed", SEED, "-o", image, *record["flags"]],
                 cwd=args.repository)  # the flags name files (an --env map) as the repository does
    return check_image(args.pmjtrace, image, reference_image(args.repository, args.name),
                       ["--failure-dir", args.failure_dir])


def main():
    parser = reference_test_parser(__doc__)
    parser.add_argument("--bad", choices=["light", "camera", "roughness"])
    parser.add_argument("--failure-dir", type=Path, default=Path("reference-failures"))
    args = parser.parse_args()
    with tempfile.TemporaryDirectory() as work:
        try:
            passed, printed = render_and_check(args, Path(work))
        except Failure as e:
            sys.exit(str(e))
    print(printed, end="")
    if args.bad and passed:
        sys.exit(f"the {args.bad} defect passed the check: the comparator cannot see it")
    if not args.bad and not passed:
        sys.exit(f"{args.name} does not match its reference; images in {args.failure_dir}")
    print(f"{'defect detected' if args.bad else 'matches its reference'}")


if __name__ == "__main__":
    main()
