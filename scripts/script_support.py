"""Helpers shared by the scripts in this folder.

One-line errors (Failure), atomic file writes, argparse types, and running the pmjtrace
binary. The scripts import this as a plain module: Python puts a script's own folder first
on sys.path, whether the script is executed directly or run as `python3 path/to/script.py`.
"""

import argparse
import csv
import io
import json
import os
import subprocess
import tempfile
from pathlib import Path

DEFAULT_PMJTRACE = Path(__file__).resolve().parent.parent / "build" / "pmjtrace"
# The --help epilog of the scripts that take pmjtrace's sequence names.
SEQUENCES_EPILOG = ("Sequences: random, halton-rot, halton-owen, sobol-rot, sobol-xor, "
                    "sobol-owen, pj, pmj, pmj02, pjbn, pmjbn, pmj02bn.")


class Failure(Exception):
    """An error to report as one line, without a traceback."""


def run_pmjtrace(binary, args, cwd=None):
    """Runs pmjtrace with args (in cwd if given) and returns its stdout; Failure if it cannot run or fails."""
    program = str(Path(binary).resolve()) if cwd else str(binary)  # a relative path would move with cwd
    try:
        result = subprocess.run([program, *args], capture_output=True, text=True, cwd=cwd)
    except OSError as e:
        raise Failure(f"cannot run pmjtrace at {binary}: {e.strerror} "
                      "(build it with scripts/setup.sh or pass --pmjtrace)")
    if result.returncode != 0:
        message = result.stderr.strip().splitlines()
        raise Failure(f"pmjtrace {' '.join(args)} failed (exit {result.returncode}): "
                      f"{message[0] if message else 'no message'}")
    return result.stdout


def compare_flags(render_flags):
    """Of a reference's render flags (references.json), those `pmjtrace compare` takes too."""
    out = [f for f in render_flags if f == "--fixed-pixel"]
    for option in ("--max-depth", "--roulette-depth"):
        if option in render_flags:
            out += [option, render_flags[render_flags.index(option) + 1]]
    return out


def compare_on_reference(binary, repository, name, arguments):
    """Runs `pmjtrace compare` on the scene of reference NAME (tests/references/) with its
    render flags and `arguments`, prints compare's table, and returns the CSV rows keyed by
    (sequence, spp). Failure if compare fails."""
    references = Path(repository) / "tests" / "references"
    record = json.loads((references / "references.json").read_text())[name]
    with tempfile.TemporaryDirectory() as work:
        table = Path(work) / "compare.csv"
        print(run_pmjtrace(binary, ["compare", str(Path(repository) / record["scene"]), "--reference",
                                    str(references / f"{name}.exr"), "--csv", str(table), *arguments,
                                    *compare_flags(record["flags"])]), end="")
        with table.open(newline="") as f:
            return {(r["sequence"], int(r["spp"])): r for r in csv.DictReader(f)}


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


def save_png_atomically(fig, path):
    """Saves the matplotlib figure fig as a PNG at path, with write_atomically."""
    png = io.BytesIO()
    fig.savefig(png, format="png")
    write_atomically(path, png.getvalue())


def draw_reference_slopes(ax, slopes, n_start, y_start, n_max, y_floor):
    """Dashed lines y_start * (n / n_start)^s for each slope s, labelled at their end.

    Each stops at n_max or where it falls below y_floor, so that a steep line does not stretch
    the y axis far below every curve."""
    import numpy as np  # only the plotting scripts need it

    for s in slopes:
        n_end = min(n_max, n_start * (y_floor / y_start) ** (1 / s))
        xs = np.geomspace(n_start, n_end, 50)
        ax.plot(xs, y_start * (xs / n_start) ** s, ls="--", lw=0.9, color="0.6", zorder=1)
        ax.annotate(f"$N^{{{s:g}}}$", (n_end, y_start * (n_end / n_start) ** s), color="0.45",
                    xytext=(3, 0), textcoords="offset points", va="center", fontsize=10)


def int_at_least(minimum):
    """An argparse type: an integer no smaller than minimum."""
    def integer(text):
        value = int(text)
        if value < minimum:
            raise argparse.ArgumentTypeError(f"must be at least {minimum}, got {value}")
        return value
    return integer
