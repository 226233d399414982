#!/usr/bin/python3
"""Runs pmjtrace render on every case of scripts/make_gltf_corpus.py: small valid glTF 2.0
files covering what the Khronos sample models use of core glTF, and the unsupported
extensions, required (refused, naming the extension) and optional (rendered, with a warning
naming it).

Usage: gltf_corpus_test.py PMJTRACE REPOSITORY [--only NAME,...] [--keep DIR] [--jobs N]
                           [--timeout SEC] [--memory-limit auto|address-space|sanitizer|none]

Each case renders at 8x8 with 4 spp and must exit as expected, with finite pixels and a
non-zero mean, and print no warning, except, for an optional extension, warnings naming it
(exactly one for a material extension pmjtrace does not model).
The runs, limits and checks are hostile_scenes_test.py's (see there); it prints one line per
case, PASS or FAIL with what happened, then `N passed, M failed`, and exits with status 1 if
any case failed.
"""

import sys

from hostile_scenes_test import run_manifest

if __name__ == "__main__":
    sys.exit(run_manifest(__doc__.split("\n\n")[0], "make_gltf_corpus.py", ["--res", "8x8", "--spp", "4"]))
