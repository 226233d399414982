"""Helpers shared by the plotting scripts (plot_compare.py, plot_convergence.py,
plot_points.py): pmjtrace's printed tables as arrays, the slope of an error curve, the
reference slopes drawn beside it, and saving a figure.

Apart from script_support.py because these need numpy, which the scripts and tests that
only run pmjtrace do not.
"""

import io

import numpy as np

from script_support import Failure, run_pmjtrace, write_atomically


def pmjtrace_table(binary, args):
    """Runs pmjtrace with args and returns what it printed as a 2D array of numbers: one row
    a line, blank lines and '#' comments skipped. Failure if it is not such a table."""
    try:
        return np.loadtxt(run_pmjtrace(binary, args).splitlines(), ndmin=2)
    except ValueError as e:
        raise Failure(f"unexpected output from pmjtrace {args[0]}: {e}")


def powers_of_two(n):
    """Where the array n holds whole powers of two.

    There the sequences complete their nets, and the error between them wobbles, so slopes
    are fitted over these counts alone.
    """
    whole = n.astype(np.int64)
    return (whole == n) & (whole > 0) & ((whole & (whole - 1)) == 0)


def fit_slope(n, error, keep):
    """Least-squares slope of log error against log n over the points keep selects, or NaN
    where it selects fewer than two."""
    if keep.sum() < 2:
        return np.nan
    return np.polyfit(np.log(n[keep]), np.log(error[keep]), 1)[0]


def draw_reference_slopes(ax, slopes, n_start, y_start, n_max, y_floor):
    """Dashed lines y_start * (n / n_start)^s for each slope s, labelled at their end.

    Each stops at n_max or where it falls below y_floor, so that a steep line does not stretch
    the y axis far below every curve."""
    for s in slopes:
        n_end = min(n_max, n_start * (y_floor / y_start) ** (1 / s))
        xs = np.geomspace(n_start, n_end, 50)
        ax.plot(xs, y_start * (xs / n_start) ** s, ls="--", lw=0.9, color="0.6", zorder=1)
        ax.annotate(f"$N^{{{s:g}}}$", (n_end, y_start * (n_end / n_start) ** s), color="0.45",
                    xytext=(3, 0), textcoords="offset points", va="center", fontsize=10)


def save_png_atomically(fig, path):
    """Saves the matplotlib figure fig as a PNG at path, with write_atomically."""
    png = io.BytesIO()
    fig.savefig(png, format="png")
    write_atomically(path, png.getvalue())
