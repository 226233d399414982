#!/usr/bin/python3
"""Plot image error against sample count and render time from `pmjtrace compare` CSVs.

Reads the files `pmjtrace compare --csv` writes and draws one PNG per scene. Left: the
RMSE against spp on log-log axes, one line per sequence with error bars of one standard
deviation over the seeds, and reference slopes N^-0.5 and N^-0.75; each legend entry
carries the slope fitted over the powers of two. Right: the RMSE against the render time,
which ranks the sequences by the error they reach in a given time rather than per sample.
Prints each sequence's slope and its RMSE and time at its largest spp as a table.

Usage:
  plot_compare.py arealight.csv
  plot_compare.py cornell.csv teapots-arealight.csv -o plots

Rows of one scene from several files are drawn together. -o names an existing directory
that receives compare_<scene>.png for each scene, <scene> being the stem of the scene file
(default: the current directory).
"""

import argparse
import csv
import math
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402  (the backend must be chosen first)
import numpy as np  # noqa: E402

from plot_support import draw_reference_slopes, fit_slope, powers_of_two, save_png_atomically  # noqa: E402
from script_support import Failure  # noqa: E402

HEADER = "scene,sequence,spp,seeds,rmse_mean,rmse_std,seconds_mean,samples_per_s"
# The columns the plots use; any others, samples_per_s included, are ignored.
COLUMNS = ("scene", "sequence", "spp", "seeds", "rmse_mean", "rmse_std", "seconds_mean")
REFERENCE_SLOPES = (-0.5, -0.75)


def positive_int(text):
    value = int(text)
    if value < 1:
        raise ValueError
    return value


def finite(text, smallest_ok):
    value = float(text)
    if not math.isfinite(value) or not smallest_ok(value):
        raise ValueError
    return value


# Per numeric column: the parser, and what it wants, for the error message. The RMSE and
# the time go on log axes, so they must be positive; a standard deviation may be 0.
FIELDS = {
    "spp": (lambda t: finite(t, lambda v: v > 0), "a positive number"),  # adaptive rows: a mean
    "seeds": (positive_int, "a positive integer"),
    "rmse_mean": (lambda t: finite(t, lambda v: v > 0), "a positive number"),
    "rmse_std": (lambda t: finite(t, lambda v: v >= 0), "a non-negative number"),
    "seconds_mean": (lambda t: finite(t, lambda v: v > 0), "a positive number"),
}


def read_rows(path):
    """Returns a list of (where, {column: value}) for the data rows of the CSV at path.

    where is "path:line", for messages. Failure names the file and line of the first problem.
    """
    try:
        # utf-8-sig: a file re-saved by a spreadsheet may start with a byte order mark.
        with open(path, newline="", encoding="utf-8-sig") as f:
            reader = csv.reader(f)
            # csv.reader gives [] for a blank line; a trailing one is common and harmless.
            lines = [(reader.line_num, row) for row in reader if row]
    except OSError as e:
        raise Failure(f"cannot read {path}: {e.strerror}")
    except UnicodeDecodeError as e:
        raise Failure(f"{path}: not UTF-8 text (byte {e.start})")
    except csv.Error as e:
        raise Failure(f"{path}:{reader.line_num}: {e}")

    if not lines:
        raise Failure(f"{path}:1: empty file; expected the header {HEADER}")
    header_line, header = lines[0]
    header = [name.strip() for name in header]
    missing = [c for c in COLUMNS if c not in header]
    if missing:
        raise Failure(f"{path}:{header_line}: missing column{'s' if len(missing) > 1 else ''} "
                      f"{', '.join(missing)}; expected the header {HEADER}")
    if len(lines) == 1:
        raise Failure(f"{path}:{header_line + 1}: no rows after the header")

    index = {c: header.index(c) for c in COLUMNS}
    rows = []
    for line, fields in lines[1:]:
        where = f"{path}:{line}"
        if len(fields) != len(header):
            raise Failure(f"{where}: {len(fields)} fields, the header has {len(header)}")
        row = {}
        for column in COLUMNS:
            text = fields[index[column]].strip()
            if column in FIELDS:
                parse, wanted = FIELDS[column]
                try:
                    row[column] = parse(text)
                except ValueError:
                    raise Failure(f"{where}: {column} must be {wanted}, got {text!r}")
            elif not text:
                raise Failure(f"{where}: {column} is empty")
            else:
                row[column] = text
        rows.append((where, row))
    return rows


def group_by_scene(paths):
    """Returns {stem: (seeds, {sequence: rows sorted by spp})} over the files in paths.

    seeds is the set of the rows' seed counts. Failure on a repeated (scene, sequence, spp),
    which would be two measurements of one point, or on two scenes with the same stem, which
    would write the same PNG.
    """
    scenes, first_seen, stems = {}, {}, {}
    for path in paths:
        for where, row in read_rows(path):
            key = (row["scene"], row["sequence"], row["spp"])
            if key in first_seen:
                raise Failure(f"{where}: a second row for {key[0]}, {key[1]}, spp {key[2]} "
                              f"(the first is at {first_seen[key]})")
            first_seen[key] = where
            stem = Path(row["scene"]).stem
            if stems.setdefault(stem, row["scene"]) != row["scene"]:
                raise Failure(f"{where}: scenes {stems[stem]} and {row['scene']} would both "
                              f"be drawn to compare_{stem}.png")
            seeds, runs = scenes.setdefault(stem, (set(), {}))
            seeds.add(row["seeds"])
            # The adaptive rows of a sequence, one per threshold, make one curve ("NAME/adaptive"),
            # apart from its uniform rows; other labels ("NAME/pairing=P") are curves of their own.
            runs.setdefault(row["sequence"].split("/adaptive=")[0] + ("/adaptive" if "/adaptive=" in row["sequence"] else ""),
                            []).append(row)
    for _, runs in scenes.values():
        for rows in runs.values():
            rows.sort(key=lambda row: row["spp"])
    return scenes


def compare_slope(spp, rmse):
    """The slope of log RMSE against log spp over the powers of two, or NaN.

    With four or more, the largest is left out: the reference is itself a finite render, so
    near its sample count the RMSE measures the reference's own noise as much as the render's
    and the curve flattens. Fewer than two powers of two still make a plot worth seeing, so
    that gives NaN (shown as n/a) rather than an error.
    """
    keep = powers_of_two(spp)
    if keep.sum() >= 4:
        keep &= spp < spp[keep].max()
    return fit_slope(spp, rmse, keep)


def plot_scene(stem, seeds, runs, out_path):
    """Draws one scene's two panels to out_path; returns its table rows."""
    fig, (ax_spp, ax_time) = plt.subplots(1, 2, figsize=(13, 5.5), layout="constrained")
    table = []
    start_errors, n_min, n_max, y_floor = [], np.inf, 0, np.inf
    for i, (sequence, rows) in enumerate(runs.items()):
        spp = np.array([row["spp"] for row in rows])
        rmse = np.array([row["rmse_mean"] for row in rows])
        rmse_std = np.array([row["rmse_std"] for row in rows])
        seconds = np.array([row["seconds_mean"] for row in rows])
        slope = compare_slope(spp, rmse)
        table.append((sequence, slope, spp[-1], rmse[-1], seconds[-1]))
        color = f"C{i}"  # the same colour for a sequence in both panels
        slope_text = "n/a" if np.isnan(slope) else f"{slope:.2f}"
        ax_spp.errorbar(spp, rmse, yerr=rmse_std, color=color, marker="o", ms=3.5, lw=1.2,
                        capsize=2.5, label=f"{sequence} (slope {slope_text})")
        ax_time.plot(seconds, rmse, color=color, marker="o", ms=3.5, lw=1.2, label=sequence)
        start_errors.append((spp[0], rmse[0]))
        n_min, n_max, y_floor = min(n_min, spp[0]), max(n_max, spp[-1]), min(y_floor, rmse.min())

    # Start the references at the worst error at the smallest spp, so they fan out from the
    # top of the curves, and stop each where it leaves the data's range so that a long run
    # of counts does not stretch the y axis far below every curve.
    y0 = max(e for n, e in start_errors if n == n_min)
    draw_reference_slopes(ax_spp, REFERENCE_SLOPES, n_min, y0, n_max, y_floor)

    # Rows merged from several runs may have used different seed counts.
    over = f"{next(iter(seeds))} seeds" if len(seeds) == 1 else "seeds"
    ax_spp.set_xscale("log", base=2)
    ax_spp.set_xlim(n_min / 1.3, n_max * 1.8)  # room on the right for the reference labels
    ax_spp.set_xlabel("samples per pixel")
    ax_spp.set_title("error against samples")
    ax_time.set_xscale("log")
    ax_time.set_xlabel(f"render time (s, mean over {over})")
    ax_time.set_title("error against time")
    for ax in (ax_spp, ax_time):
        ax.set_yscale("log")
        ax.set_ylabel(f"RMSE against the reference (mean over {over})")
        ax.grid(True, which="major", lw=0.4, alpha=0.5)
        ax.legend(fontsize=9, loc="lower left")
    fig.suptitle(stem)
    save_png_atomically(fig, out_path)
    plt.close(fig)
    return table


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("csv", nargs="+", type=Path, help="CSV written by pmjtrace compare --csv")
    parser.add_argument("-o", "--output", type=Path, default=Path("."), metavar="DIR",
                        help="directory for compare_<scene>.png (default: the current one)")
    args = parser.parse_args()
    if not args.output.is_dir():
        parser.error(f"-o {args.output}: not a directory")
    # Otherwise every row would be reported as a second measurement of itself.
    if len({path.resolve() for path in args.csv}) < len(args.csv):
        parser.error("a CSV file is given twice")

    try:
        scenes = group_by_scene(args.csv)
        width = max(len("scene"), *(len(stem) for stem in scenes))
        for i, (stem, (seeds, runs)) in enumerate(scenes.items()):
            out_path = args.output / f"compare_{stem}.png"
            table = plot_scene(stem, seeds, runs, out_path)
            # The header waits for the first PNG, so a run that cannot write prints no table.
            if i == 0:
                print(f"{'scene':<{width}} {'sequence':<22} {'slope':>7} {'max_spp':>8} "
                      f"{'rmse_at_max_spp':>16} {'seconds_at_max_spp':>19}")
            for sequence, slope, spp, rmse, seconds in table:
                slope_text = "n/a" if np.isnan(slope) else f"{slope:.3f}"
                print(f"{stem:<{width}} {sequence:<22} {slope_text:>7} {spp:>8.6g} "
                      f"{rmse:>16.4e} {seconds:>19.3f}")
            sys.stdout.flush()
            print(f"wrote {out_path}", file=sys.stderr)
    except Failure as e:
        sys.exit(f"{parser.prog}: error: {e}")


if __name__ == "__main__":
    main()
