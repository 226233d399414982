"""Helpers shared by the scripts in this folder and the tests that run pmjtrace on references.

One-line errors (Failure), atomic file writes, the arguments several scripts take, running
the pmjtrace binary or importing its Python module, and `pmjtrace compare` on a reference (tests/references/). The scripts
import this as a plain module: Python puts a script's own folder first on sys.path, whether
the script is executed directly or run as `python3 path/to/script.py`; the tests put this
folder on sys.path themselves.
"""

import argparse
import csv
import json
import math
import os
import subprocess
import sys
import tempfile
from pathlib import Path

REPOSITORY = Path(__file__).resolve().parent.parent
DEFAULT_PMJTRACE = REPOSITORY / "build" / "pmjtrace"
# The --help epilog of the scripts that take pmjtrace's sequence names.
SEQUENCES_EPILOG = ("Sequences: random, halton-rot, halton-owen, sobol-rot, sobol-xor, "
                    "sobol-owen, pj, pmj, pmj02, pjbn, pmjbn, pmj02bn.")


class Failure(Exception):
    """An error to report as one line, without a traceback."""


# --- the machine ---

def cpu_description():
    """The CPU as speed figures name it: /proc/cpuinfo's model name, family and model (virtual
    machines often give the name alone, "AMD EPYC", for CPUs generations apart) and the widest
    vector instructions it has."""
    fields = {}
    try:
        with open("/proc/cpuinfo") as f:
            for line in f:
                key, _, value = line.partition(":")
                fields.setdefault(key.strip(), value.strip())
    except OSError:
        return "unknown"
    flags = set(fields.get("flags", "").split())
    vectors = "AVX-512" if "avx512f" in flags else "AVX2" if "avx2" in flags else "no AVX2"
    return (f"{fields.get('model name', 'unknown')} (family {fields.get('cpu family', '?')}, "
            f"model {fields.get('model', '?')}, {vectors})")


# --- running pmjtrace ---

def _run(binary, args, cwd, exits):
    """Runs pmjtrace with args (in cwd if given); Failure if it cannot run or its exit status
    is not one of exits."""
    args = [str(a) for a in args]
    program = str(Path(binary).resolve()) if cwd else str(binary)  # a relative path would move with cwd
    try:
        result = subprocess.run([program, *args], capture_output=True, text=True, cwd=cwd)
    except OSError as e:
        raise Failure(f"cannot run pmjtrace at {binary}: {e.strerror} "
                      "(build it with scripts/setup.sh or pass --pmjtrace)")
    if result.returncode not in exits:
        message = result.stderr.strip().splitlines()
        raise Failure(f"pmjtrace {' '.join(args)} failed (exit {result.returncode}): "
                      f"{message[0] if message else 'no message'}")
    return result


def run_pmjtrace(binary, args, cwd=None):
    """Runs pmjtrace with args (in cwd if given) and returns its stdout; Failure if it cannot
    run or fails."""
    return _run(binary, args, cwd, exits=(0,)).stdout


def pmjtrace_module():
    """The Python module pmjtrace of this repository's build (build/python, ahead of any
    other on the path); Failure if it is not built."""
    folder = str(REPOSITORY / "build" / "python")
    if folder not in sys.path:
        sys.path.insert(0, folder)
    try:
        import pmjtrace
    except ImportError as e:
        raise Failure(f"cannot import the module pmjtrace: {e} (build it with scripts/setup.sh)")
    return pmjtrace


def check_image(binary, image, reference, arguments=()):
    """Runs `pmjtrace check` of image against reference with arguments; returns whether the
    two match and what check printed. Failure only if check cannot run or errs (exit 2):
    exit 1 means the images differ."""
    result = _run(binary, ["check", image, "--reference", reference, *arguments], None,
                  exits=(0, 1))
    return result.returncode == 0, result.stdout


# --- references (tests/references/) and `pmjtrace compare` on them ---

def _references_folder(repository):
    return Path(repository) / "tests" / "references"


def load_references(repository=REPOSITORY):
    """The records of references.json, by reference name: scene, resolution, render flags."""
    return json.loads((_references_folder(repository) / "references.json").read_text())


def reference_image(repository, name):
    """The reference image of reference NAME."""
    return _references_folder(repository) / f"{name}.exr"


def reference_record(repository, name):
    """The record of reference NAME; Failure if there is none."""
    records = load_references(repository)
    if name not in records:
        raise Failure(f"no reference named {name} (known: {', '.join(records)})")
    return records[name]


def compare_flags(render_flags):
    """Of a reference's render flags (references.json), those `pmjtrace compare` takes too."""
    out = [f for f in render_flags if f == "--fixed-pixel"]
    for option in ("--max-depth", "--roulette-depth", "--env", "--env-rotate", "--env-scale", "--env-constant"):
        if option in render_flags:
            out += [option, render_flags[render_flags.index(option) + 1]]
    return out


def run_compare(binary, repository, name, csv_path, arguments):
    """Runs `pmjtrace compare` on the scene of reference NAME against it, with its render
    flags and arguments, writing the CSV csv_path; returns what compare printed."""
    record = reference_record(repository, name)
    return run_pmjtrace(binary, ["compare", Path(repository) / record["scene"],
                                 "--reference", reference_image(repository, name),
                                 "--csv", Path(csv_path).resolve(), *arguments, *compare_flags(record["flags"])],
                        cwd=repository)  # the flags name files (an --env map) as the repository does


def read_compare_csv(path):
    """The rows of a CSV `pmjtrace compare --csv` wrote, every column a number but the scene
    and the sequence."""
    with open(path, newline="") as f:
        return [{k: (v if k in ("scene", "sequence") else float(v)) for k, v in row.items()}
                for row in csv.DictReader(f)]


def compare_on_reference(binary, repository, name, arguments):
    """Runs `pmjtrace compare` on reference NAME (run_compare), prints compare's table, and
    returns the CSV rows keyed by (sequence, spp). Failure if compare fails."""
    with tempfile.TemporaryDirectory() as work:
        table = Path(work) / "compare.csv"
        print(run_compare(binary, repository, name, table, arguments), end="")
        return {(r["sequence"], int(r["spp"])): r for r in read_compare_csv(table)}


def interpolate_log_log(points, x):
    """y at x, log-log between the bracketing (x, y) points, or None outside them."""
    points = sorted(points)
    for (x0, y0), (x1, y1) in zip(points, points[1:]):
        if x0 <= x <= x1:
            return y0 * (y1 / y0) ** (math.log(x / x0) / math.log(x1 / x0))
    return None


# --- the tests on references ---

def reference_test_parser(description):
    """The argument parser of a test on a reference: PMJTRACE REPOSITORY NAME."""
    parser = argparse.ArgumentParser(description=description,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("pmjtrace", type=Path)
    parser.add_argument("repository", type=Path)
    parser.add_argument("name")
    return parser


def exit_with_failures(failures):
    """Prints each failure and exits, with status 1 if there are any."""
    for f in failures:
        print("FAIL:", f)
    sys.exit(1 if failures else 0)


# --- files ---

def write_atomically(path, data):
    """Replaces path with the bytes data in one step; Failure if it cannot.

    A reader (or a crashed run) never sees a half-written file under the final name.
    """
    path = Path(path)
    tmp = None
    try:
        fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
        with os.fdopen(fd, "wb") as f:
            f.write(data)
        # mkstemp makes the file private; give it the permissions a plain open() would.
        umask = os.umask(0)
        os.umask(umask)
        os.chmod(tmp, 0o666 & ~umask)
        os.replace(tmp, path)
    except OSError as e:
        raise Failure(f"cannot write {path}: {e.strerror}")
    finally:
        if tmp is not None and os.path.exists(tmp):
            os.unlink(tmp)


# --- arguments ---

def in_repository(path):
    """How --help names a default path in the repository: relative to it, which holds on any
    machine."""
    return f"{Path(path).relative_to(REPOSITORY)} in the repository"


def int_at_least(minimum):
    """An argparse type: an integer no smaller than minimum."""
    def integer(text):
        value = int(text)
        if value < minimum:
            raise argparse.ArgumentTypeError(f"must be at least {minimum}, got {value}")
        return value
    return integer


def name_list(known, what):
    """An argparse type: comma-separated names, each one of known (what names one of them)."""
    def names(text):
        chosen = [name for name in text.split(",") if name]
        unknown = [name for name in chosen if name not in known]
        if unknown:
            raise argparse.ArgumentTypeError(
                f"unknown {what} '{unknown[0]}' (known: {', '.join(known)})")
        return chosen
    return names


def add_pmjtrace_argument(parser):
    parser.add_argument("--pmjtrace", type=Path, default=DEFAULT_PMJTRACE,
                        help=f"pmjtrace binary (default: {DEFAULT_PMJTRACE})")


def add_seed_argument(parser):
    # pmjtrace reads the seed as unsigned and would silently wrap a negative one.
    parser.add_argument("--seed", type=int_at_least(0), default=1,
                        help="pmjtrace seed (default: 1)")


def add_teapot_resolution_argument(parser, default):
    # Coarser grids cut across the spout's tip, leaving triangles that face against their
    # vertex normals.
    parser.add_argument("--teapot-resolution", type=int_at_least(4),
                        default=default, metavar="N",
                        help="each Bezier patch is evaluated on an N x N grid of points "
                             f"(default: {default})")


def corpus_main(doc, write_corpus, program):
    """The command line of a corpus generator: OUTDIR in; its files and cases.json out."""
    parser = argparse.ArgumentParser(description=doc.split("\n\n")[0],
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("outdir", type=Path, help="folder to write the files and cases.json into")
    args = parser.parse_args()
    try:
        cases = write_corpus(args.outdir)
    except Failure as e:
        sys.exit(f"{program}: {e}")
    print(f"{len(cases)} cases in {args.outdir / 'cases.json'}")
