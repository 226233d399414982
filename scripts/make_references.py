#!/usr/bin/python3
"""Render the reference images the regression tests and `pmjtrace compare` measure against.

Each scene is rendered once at a high sample count with pmj02 (seed 1000, far from the seeds
1..K that compare and the tests use, so that no test image shares a pattern with its
reference) and reduced by `pmjtrace reference` to a small EXR: R, G, B in half floats, the
variance of each value (estimated from the two sample classes) and the variance of one
sample (from the samples' spread, which `pmjtrace check` scales to the spp of the image it
tests). The render settings, spp,
time and the reference's predicted RMSE go to references.json beside the images (the tests
read their settings from there) and to a README table.

Usage:
  scripts/make_references.py                       # every scene, 8192 spp
  scripts/make_references.py --only cornell-box --spp 1024 --output-dir /tmp/refs
"""

import argparse
import json
import re
import sys
import tempfile
import time
from pathlib import Path

from script_support import (REPOSITORY, Failure, add_pmjtrace_argument, int_at_least, name_list,
                            run_pmjtrace, write_atomically)

SEQUENCE, SEED = "pmj02", 1000

# name: scene (relative to the repository), resolution, render flags, what the image is for.
# The anchors use the conventions their Cycles and Mitsuba 3 figures were measured with:
# 5 path segments and no Russian roulette.
ANCHOR_FLAGS = ["--max-depth", "5", "--roulette-depth", "0"]
SCENES = {
    "cornell-box": ("scenes/cornell-box.gltf", "128x128", [], "regression"),
    "teapots-checker": ("scenes/teapots-checker.gltf", "160x120", [], "regression"),
    "teapots-textured": ("scenes/teapots-textured.gltf", "160x120", [], "regression"),
    # Direct light only, with the pixel fixed: only the light's dimensions (and the BSDF
    # sample MIS weighs against them) vary, as in the seed's area-light experiment.
    "teapots-arealight": ("scenes/teapots-arealight.gltf", "160x120", ["--fixed-pixel", "--max-depth", "2"],
                          "regression"),
    "dof": ("scenes/dof.gltf", "160x120", [], "regression"),
    "motion-blur": ("scenes/motion-blur.gltf", "160x120", [], "regression"),
    "teapots-glossy": ("scenes/teapots-glossy.gltf", "160x120", [], "regression"),
    "teapots-sky": ("scenes/teapots-sky.gltf", "160x120", ["--env", "scenes/teapots-sky.hdr"], "regression"),
    "anchor-cornell": ("scenes/anchors/cornell.gltf", "256x256", ANCHOR_FLAGS, "anchor"),
    "anchor-smalllight": ("scenes/anchors/smalllight.gltf", "256x256", ANCHOR_FLAGS, "anchor"),
    "anchor-checker": ("scenes/anchors/checker.gltf", "256x256", ANCHOR_FLAGS, "anchor"),
}


def parse_args(argv):
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--only", type=name_list(SCENES, "scene"), default=list(SCENES),
                        help="comma-separated scene names (default: all): " + ", ".join(SCENES))
    parser.add_argument("--spp", type=int_at_least(4), default=8192, help="samples per pixel (default: 8192)")
    parser.add_argument("--threads", type=int_at_least(0), default=0, help="render threads (default: all cores)")
    parser.add_argument("--output-dir", type=Path, default=REPOSITORY / "tests" / "references")
    parser.add_argument("--keep-renders", type=Path, help="keep the full renders in this directory")
    add_pmjtrace_argument(parser)
    return parser.parse_args(argv)


def render_arguments(name):
    """The scene of reference NAME (relative to the repository, as the EXR records it) and the
    render options that make it, apart from the spp, the threads and the output."""
    scene, resolution, flags, _ = SCENES[name]
    return scene, ["--res", resolution, "--sequence", SEQUENCE, "--seed", str(SEED), *flags]


def reduce_render(args, name, full, seconds):
    """Writes the reference of the render FULL and returns its record."""
    scene, resolution, flags, role = SCENES[name]
    output = args.output_dir / f"{name}.exr"
    printed = run_pmjtrace(args.pmjtrace, ["reference", str(full), "-o", str(output)])
    match = re.search(r"predicted RMSE of .*: (\S+)", printed)
    if not match:
        raise Failure(f"pmjtrace reference printed no predicted RMSE: {printed.strip()}")
    return {"scene": scene, "resolution": resolution, "flags": flags, "role": role, "sequence": SEQUENCE,
            "seed": SEED, "spp": args.spp, "seconds": round(seconds, 1), "threads": args.threads,
            "predicted_rmse": float(match.group(1))}


def make_reference(args, name, work):
    scene, arguments = render_arguments(name)
    full = Path(work) / f"{name}.exr"
    render = ["render", scene, *arguments, "--spp", str(args.spp), "--threads", str(args.threads), "-o", str(full)]
    start = time.monotonic()
    run_pmjtrace(args.pmjtrace, render, cwd=REPOSITORY)
    return reduce_render(args, name, full, time.monotonic() - start)


def readme(records):
    lines = ["# Reference images", "",
             "Written by `scripts/make_references.py`; `references.json` holds the same records and is what",
             "the tests read. Each image is the mean of one render with the stated sequence, seed and spp,",
             "in half floats, with `variance.R/G/B`, the variance of each value estimated from the two",
             "sample classes, and `sample_variance.R/G/B`, the variance of one sample, both in 32-bit floats",
             "(half floats flush the small variances of dim, smooth pixels to zero). The predicted RMSE is",
             "the square root of the mean of `variance`: the reference's own error, which adds in",
             "quadrature to the error of any image measured against it. For pmj02 the classes overstate",
             "the error by a factor of 1.6 to 2 (see docs/adaptive.md), so the",
             "reference's actual error is about half the figure given.", "",
             "| name | scene | resolution | flags | sequence | seed | spp | seconds | predicted RMSE |",
             "|---|---|---|---|---|---|---|---|---|"]
    for name, r in records.items():
        lines.append(f"| {name} | {r['scene']} | {r['resolution']} | {' '.join(r['flags'])} | {r['sequence']} | "
                     f"{r['seed']} | {r['spp']} | {r['seconds']} | {r['predicted_rmse']:.2g} |")
    return "\n".join(lines) + "\n"


def main(argv):
    args = parse_args(argv)
    args.output_dir.mkdir(parents=True, exist_ok=True)
    record_file = args.output_dir / "references.json"
    records = json.loads(record_file.read_text()) if record_file.exists() else {}
    with tempfile.TemporaryDirectory() as temporary:
        work = args.keep_renders or Path(temporary)
        work.mkdir(parents=True, exist_ok=True)
        for name in args.only:
            print(f"{name}: {args.spp} spp ...", flush=True)
            records[name] = make_reference(args, name, work)
            print(f"{name}: {records[name]['seconds']} s, predicted RMSE {records[name]['predicted_rmse']:.3g}",
                  flush=True)
            # Written after every scene, so that an interrupted run keeps what it finished.
            ordered = {n: records[n] for n in SCENES if n in records}
            write_atomically(record_file, (json.dumps(ordered, indent=2) + "\n").encode())
            write_atomically(args.output_dir / "README.md", readme(ordered).encode())


if __name__ == "__main__":
    try:
        main(sys.argv[1:])
    except Failure as e:
        sys.exit(f"make_references.py: error: {e}")
