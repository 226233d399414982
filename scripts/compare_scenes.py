#!/usr/bin/python3
"""Run `pmjtrace compare` on the scenes that have references, plot them, and tabulate
speed against error.

For each scene (tests/references/references.json gives its reference, resolution and
render flags) it writes DIR/NAME.csv and DIR/compare_<scene>.png (scripts/plot_compare.py),
then prints, per scene and sequence, the spp and the CPU and wall seconds needed to reach
an error: by default the RMSE that random reaches at the largest spp, so that every
sequence gets there. Counts between the measured ones are interpolated log-log. With
--adaptive it also renders adaptively and prints each threshold's RMSE over uniform
sampling's at equal samples and at equal CPU time.

Usage:
  scripts/compare_scenes.py -o results                      # every scene
  scripts/compare_scenes.py -o results --only anchor-cornell --spp 4,16,32,48,64,256 --rmse 0.01
  scripts/compare_scenes.py -o results --only anchor-cornell --sequences pmj02 --adaptive 0.1,0.05
  scripts/compare_scenes.py -o results --tables-only        # re-tabulate DIR/*.csv
"""

import argparse
import math
import subprocess
import sys
from pathlib import Path

from script_support import (REPOSITORY, Failure, add_pmjtrace_argument, int_at_least, interpolate_log_log,
                            load_references, name_list, read_compare_csv, run_compare)

SEQUENCES = "random,halton-owen,sobol-owen,pmj,pmj02"
SPP = "1,2,4,8,16,32,64,128,256"


def time_to_error(rows, target):
    """(spp, cpu seconds, wall seconds) where the RMSE first falls to target, or None."""
    rows = sorted(rows, key=lambda r: r["spp"])
    for a, b in zip(rows, rows[1:]):
        if b["rmse_mean"] <= target < a["rmse_mean"]:
            t = math.log(target / a["rmse_mean"]) / math.log(b["rmse_mean"] / a["rmse_mean"])
            spp = a["spp"] * (b["spp"] / a["spp"]) ** t
            f = (spp - a["spp"]) / (b["spp"] - a["spp"])  # time grows linearly with spp
            return (spp, a["cpu_seconds_mean"] + f * (b["cpu_seconds_mean"] - a["cpu_seconds_mean"]),
                    a["seconds_mean"] + f * (b["seconds_mean"] - a["seconds_mean"]))
    if rows and rows[0]["rmse_mean"] <= target:
        r = rows[0]
        return r["spp"], r["cpu_seconds_mean"], r["seconds_mean"]
    return None


def print_adaptive_table(name, rows):
    """Each adaptive row against its sequence's uniform rows at equal samples and equal CPU time."""
    adaptive = [r for r in rows if "/adaptive=" in r["sequence"]]
    if not adaptive:
        return
    print(f"\n{name}: adaptive against uniform sampling (RMSE ratios; below 1 is better)\n")
    print("| sequence | threshold | mean spp | RMSE | at equal samples | at equal CPU time |")
    print("|---|---|---|---|---|---|")
    for r in adaptive:
        sequence, threshold = r["sequence"].split("/adaptive=")
        uniform = [u for u in rows if u["sequence"] == sequence]
        by_spp = interpolate_log_log([(u["spp"], u["rmse_mean"]) for u in uniform], r["spp"])
        by_time = interpolate_log_log([(u["cpu_seconds_mean"], u["rmse_mean"]) for u in uniform],
                                      r["cpu_seconds_mean"])
        cell = lambda v: "outside the uniform runs" if v is None else f"{r['rmse_mean'] / v:.2f}"
        print(f"| {sequence} | {threshold} | {r['spp']:.1f} | {r['rmse_mean']:.3g} | {cell(by_spp)} | {cell(by_time)} |")


def print_table(name, rows, target):
    by_sequence = {}
    for r in rows:
        if "/adaptive=" not in r["sequence"]:
            by_sequence.setdefault(r["sequence"], []).append(r)
    if target is None:
        random = sorted(by_sequence.get("random", rows), key=lambda r: r["spp"])
        target = random[-1]["rmse_mean"]
    largest = max(r["spp"] for runs in by_sequence.values() for r in runs)
    print(f"\n{name}: time to reach RMSE {target:.3g} (reference's own {rows[0]['reference_rmse']:.2g})\n")
    print(f"| sequence | spp | CPU s | wall s | RMSE at {largest:g} spp | Msamples per CPU-s |")
    print("|---|---|---|---|---|---|")
    for sequence, runs in by_sequence.items():
        last = max(runs, key=lambda r: r["spp"])
        rate = last["samples_per_s"] * last["seconds_mean"] / last["cpu_seconds_mean"] * 1e-6
        reached = time_to_error(runs, target)
        cells = ("not reached", "", "") if reached is None else (f"{reached[0]:.0f}", f"{reached[1]:.2f}",
                                                                 f"{reached[2]:.2f}")
        print(f"| {sequence} | {' | '.join(cells)} | {last['rmse_mean']:.3g} | {rate:.2f} |")


def main(argv):
    references = load_references()
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("-o", "--output-dir", type=Path, required=True)
    parser.add_argument("--only", type=name_list(references, "reference"), default=list(references),
                        help="comma-separated reference names (default: all)")
    parser.add_argument("--sequences", default=SEQUENCES)
    parser.add_argument("--spp", default=SPP)
    parser.add_argument("--seeds", type=int_at_least(1), default=4)
    parser.add_argument("--adaptive", help="adaptive thresholds for compare --adaptive, comma-separated")
    parser.add_argument("--rmse", type=float, help="the error to reach (default: random's at the largest spp)")
    parser.add_argument("--tables-only", action="store_true", help="tabulate the CSVs already in the directory")
    add_pmjtrace_argument(parser)
    args = parser.parse_args(argv)
    args.output_dir.mkdir(parents=True, exist_ok=True)
    for name in args.only:
        csv_path = args.output_dir / f"{name}.csv"
        if not args.tables_only:
            print(f"{name}: comparing ...", flush=True)
            run_compare(args.pmjtrace, REPOSITORY, name, csv_path,
                        ["--sequences", args.sequences, "--spp", args.spp, "--seeds", args.seeds,
                         *(["--adaptive", args.adaptive] if args.adaptive else [])])
            subprocess.run([sys.executable, str(REPOSITORY / "scripts" / "plot_compare.py"), str(csv_path), "-o",
                            str(args.output_dir)], check=True, stdout=subprocess.DEVNULL)
        if not csv_path.exists():
            raise Failure(f"{csv_path}: no such file (run without --tables-only first)")
        rows = read_compare_csv(csv_path)
        print_table(name, rows, args.rmse)
        print_adaptive_table(name, rows)


if __name__ == "__main__":
    try:
        main(sys.argv[1:])
    except Failure as e:
        sys.exit(f"compare_scenes.py: error: {e}")
    except subprocess.CalledProcessError as e:
        sys.exit(f"compare_scenes.py: error: {e}")
