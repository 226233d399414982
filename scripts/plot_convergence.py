#!/usr/bin/python3
"""Plot integration error against sample count for several sample sequences.

Runs `pmjtrace integrate` once per sequence and draws the mean absolute error
against n on log-log axes, with reference slopes N^-0.5, N^-0.75 and N^-1.5.
Each legend entry carries the slope fitted over the powers of two from 16 to
count/2; the same slopes, and the error at the largest n, are printed as a table.

Usage:
  plot_convergence.py --function quarterdisk [-o convergence_quarterdisk.png]
  plot_convergence.py --functions quarterdisk,fullgaussian,stepx [-o OUTDIR]
  plot_convergence.py --function edge --sequences random,pmj02 --count 8192 --trials 200

With --function, -o names the PNG (default convergence_<function>.png); with
--functions, -o names an existing directory that receives convergence_<function>.png
for each function (default: the current directory).
"""

import argparse
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402  (the backend must be chosen first)
import numpy as np  # noqa: E402

from plot_support import (draw_reference_slopes, fit_slope, pmjtrace_table,  # noqa: E402
                          powers_of_two, save_png_atomically)
from script_support import (SEQUENCES_EPILOG, Failure, add_pmjtrace_argument,  # noqa: E402
                            add_seed_argument, int_at_least)

DEFAULT_SEQUENCES = "random,halton-owen,sobol-owen,pj,pmj,pmj02"
REFERENCE_SLOPES = (-0.5, -0.75, -1.5)
FIT_LO = 16  # below this even good sequences have not settled into their asymptotic rate


def measure(binary, function, sequence, count, trials, seed):
    """Returns (n, mean error) arrays from `pmjtrace integrate`."""
    table = pmjtrace_table(binary, ["integrate", "--function", function, "--sequence", sequence,
                                    "--count", str(count), "--trials", str(trials),
                                    "--seed", str(seed)])
    if table.shape[0] == 0 or table.shape[1] != 2:
        raise Failure("pmjtrace integrate printed no 'n error' lines")
    return table[:, 0], table[:, 1]


def convergence_slope(n, error):
    """The slope of log error against log n over the powers of two 16..max_n/2.

    The range matches the '# slope' line pmjtrace prints, so the two can be checked against
    each other.
    """
    keep = powers_of_two(n) & (n >= FIT_LO) & (n <= n.max() / 2) & (error > 0)
    slope = fit_slope(n, error, keep)
    if np.isnan(slope):
        raise Failure(f"need at least two powers of two between {FIT_LO} and count/2 "
                      "to fit a slope; use --count 64 or more")
    return slope


def plot_function(binary, function, sequences, count, trials, seed, out_path):
    fig, ax = plt.subplots(figsize=(7.5, 5.5), layout="constrained")
    rows = []
    start_errors, all_errors, n_min, n_max = [], [], np.inf, 0
    for sequence in sequences:
        n, error = measure(binary, function, sequence, count, trials, seed)
        slope = convergence_slope(n, error)
        rows.append((sequence, slope, error[-1]))
        ax.plot(n, error, lw=1.2, label=f"{sequence} (slope {slope:.2f})")
        start_errors.append(np.interp(FIT_LO, n, error))
        all_errors.append(error[error > 0])
        n_min, n_max = min(n_min, n.min()), max(n_max, n.max())

    # Start the references at the worst error at n = 16, so they fan out from the top of
    # the curves, and stop each one where it leaves the data's range so that the steep
    # N^-1.5 line does not stretch the y axis far below every curve.
    y0 = max(start_errors)
    y_floor = min(e.min() for e in all_errors)
    draw_reference_slopes(ax, REFERENCE_SLOPES, FIT_LO, y0, n_max, y_floor)

    ax.set_xscale("log", base=2)
    ax.set_xlim(n_min, n_max * 1.8)  # room on the right for the reference labels
    ax.set_yscale("log")
    ax.set_xlabel("samples n")
    ax.set_ylabel(f"mean absolute error ({trials} trials)")
    ax.set_title(function)
    ax.grid(True, which="major", lw=0.4, alpha=0.5)
    ax.legend(fontsize=9, loc="lower left")
    save_png_atomically(fig, out_path)
    plt.close(fig)

    print(f"# {function}")
    print(f"{'sequence':<12} {'slope':>7} {'error_at_max_n':>15}")
    for sequence, slope, last in rows:
        print(f"{sequence:<12} {slope:>7.3f} {last:>15.4e}")
    sys.stdout.flush()
    print(f"wrote {out_path}", file=sys.stderr)


def comma_list(text):
    items = [item.strip() for item in text.split(",") if item.strip()]
    if not items:
        raise argparse.ArgumentTypeError("empty list")
    return items


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                     epilog=SEQUENCES_EPILOG)
    which = parser.add_mutually_exclusive_group(required=True)
    which.add_argument("--function", help="integrand to plot, e.g. quarterdisk")
    which.add_argument("--functions", type=comma_list, metavar="F1,F2,...",
                       help="several integrands, one PNG each")
    parser.add_argument("--sequences", type=comma_list, default=comma_list(DEFAULT_SEQUENCES),
                        metavar="S1,S2,...", help=f"default: {DEFAULT_SEQUENCES}")
    parser.add_argument("--count", type=int_at_least(1), default=4096,
                        help="largest sample count (default: 4096)")
    parser.add_argument("--trials", type=int_at_least(1), default=100,
                        help="independent patterns averaged per point (default: 100)")
    add_seed_argument(parser)
    parser.add_argument("-o", "--output",
                        help="PNG path with --function, directory with --functions")
    add_pmjtrace_argument(parser)
    args = parser.parse_args()

    if args.function:
        jobs = [(args.function, Path(args.output or f"convergence_{args.function}.png"))]
    else:
        out_dir = Path(args.output or ".")
        if not out_dir.is_dir():
            parser.error(f"-o {out_dir}: not a directory (with --functions, -o names one)")
        jobs = [(f, out_dir / f"convergence_{f}.png") for f in args.functions]

    try:
        for function, out_path in jobs:
            plot_function(args.pmjtrace, function, args.sequences, args.count, args.trials,
                          args.seed, out_path)
    except Failure as e:
        sys.exit(f"{parser.prog}: error: {e}")


if __name__ == "__main__":
    main()
