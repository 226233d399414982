#!/usr/bin/python3
"""Plot a sample sequence's prefixes and its Fourier power spectrum.

Top row: the first 4, 16, 64, 256 and 1024 points of one pattern, classes A (blue)
and B (red), over the strata a base-2 (0,2) net of that size must fill. Bottom row:
the power spectrum of 1024-point patterns averaged over K independent patterns, and
its radial average. Prints the low-frequency energy (mean radial power over radii
1..8, white noise = 1), the number used to compare blue-noise sequences.

With --compare, one figure overlays the radial averages of several sequences and the
low-frequency energy of each is printed as a table.

Usage:
  plot_points.py --sequence pmj02 [-o points_pmj02.png]
  plot_points.py --sequence sobol-owen --seed 7 --spectrum-seeds 256 -o /tmp/sobol.png
  plot_points.py --compare pmj02,pmj02bn,pmj,pmjbn [-o spectra.png]
"""

import argparse
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402  (the backend must be chosen first)
import numpy as np  # noqa: E402
from matplotlib.colors import LogNorm  # noqa: E402

from plot_support import save_png_atomically  # noqa: E402
from script_support import SEQUENCES_EPILOG, Failure, add_seed_argument, int_at_least, pmjtrace_module  # noqa: E402

PREFIXES = (4, 16, 64, 256, 1024)
COUNT = PREFIXES[-1]
MAX_FREQUENCY = 64
LOW_RADII = (1, 8)
# Where best-candidate blue noise shows: below the peak at about sqrt(n) = 32 and above the
# radii that the strata of every stratified sequence already keep quiet.
MID_RADII = (9, 24)
# Finer 1D strata than this are closer than a pixel or two at this figure size and
# would draw as a solid band rather than as strata.
MAX_STRIP_TICKS = 64


def load_patterns(sequence, seed, patterns):
    """Returns an array (patterns, COUNT, 3) of x, y, class: the patterns of domains 0, 1, ...
    (pattern 0 is the one the prefixes show)."""
    pmjtrace = pmjtrace_module()
    try:
        return np.stack([np.column_stack([pmjtrace.points(sequence, COUNT, seed=seed, domain=d),
                                          pmjtrace.classes(sequence, COUNT, seed=seed, domain=d)])
                         for d in range(patterns)])
    except ValueError as e:
        raise Failure(str(e))


def power_spectrum(points):
    """Mean of |sum_j exp(-2 pi i f.x_j)|^2 / n over patterns, for f in [-64, 64]^2.

    The exponential is separable in x and y, so each pattern's sums are one product of
    two (frequencies x points) matrices. Dividing by n makes white noise 1 everywhere.
    """
    f = np.arange(-MAX_FREQUENCY, MAX_FREQUENCY + 1)
    power = np.zeros((f.size, f.size))
    for pattern in points:
        ex = np.exp(-2j * np.pi * np.outer(f, pattern[:, 0]))
        ey = np.exp(-2j * np.pi * np.outer(f, pattern[:, 1]))
        power += np.abs(ey @ ex.T) ** 2  # rows are fy, columns fx, as imshow wants
    power /= len(points) * points.shape[1]
    power[MAX_FREQUENCY, MAX_FREQUENCY] = np.nan  # DC is n, not a property of the pattern
    return power


def radial_average(power):
    """Mean power in rings of radius 1..MAX_FREQUENCY (frequency units)."""
    f = np.arange(-MAX_FREQUENCY, MAX_FREQUENCY + 1)
    ring = np.rint(np.hypot(*np.meshgrid(f, f))).astype(int)
    # The corners beyond MAX_FREQUENCY hold only partial rings; DC (ring 0) is NaN.
    inside = (ring >= 1) & (ring <= MAX_FREQUENCY)
    sums = np.bincount(ring[inside], weights=power[inside], minlength=MAX_FREQUENCY + 1)
    counts = np.bincount(ring[inside], minlength=MAX_FREQUENCY + 1)
    return np.arange(1, MAX_FREQUENCY + 1), sums[1:] / counts[1:]


def band_energy(radii, radial, band=LOW_RADII):
    lo, hi = band
    return radial[(radii >= lo) & (radii <= hi)].mean()


def draw_prefix(ax, points, n):
    cells = int(round(np.sqrt(n)))
    for t in np.arange(1, cells) / cells:
        ax.axvline(t, color="0.85", lw=0.6, zorder=0)
        ax.axhline(t, color="0.85", lw=0.6, zorder=0)
    # The 1/n strips, as ticks on all four borders: a grid of them would hide the points.
    strips = np.arange(n + 1) / n if n <= MAX_STRIP_TICKS else []
    ax.set_xticks(strips)
    ax.set_yticks(strips)
    ax.tick_params(direction="in", length=3, width=0.5, color="0.5", top=True, right=True,
                   labelbottom=False, labelleft=False)
    prefix = points[:n]
    size = 120 / np.sqrt(n)
    for cls, color in ((0, "tab:blue"), (1, "tab:red")):
        mine = prefix[prefix[:, 2] == cls]
        ax.scatter(mine[:, 0], mine[:, 1], s=size, color=color, lw=0)
    ax.set_xlim(0, 1)
    ax.set_ylim(0, 1)
    ax.set_aspect("equal")
    ax.set_title(f"n = {n}", fontsize=10)


def plot(sequence, seed, patterns, out_path):
    points = load_patterns(sequence, seed, patterns)
    power = power_spectrum(points[:, :, :2])
    radii, radial = radial_average(power)
    lo, hi = LOW_RADII
    low_energy = band_energy(radii, radial)

    fig = plt.figure(figsize=(16, 7.5), layout="constrained")
    # Separate subfigures, so the bottom row's colorbar and labels do not push the top
    # row's columns apart.
    top, bottom = fig.subfigures(2, 1, height_ratios=(1, 1.15))
    for ax, n in zip(top.subplots(1, len(PREFIXES)), PREFIXES):
        draw_prefix(ax, points[0], n)
    ax, radial_ax = bottom.subplots(1, 2, width_ratios=(1, 1.6))

    extent = (-MAX_FREQUENCY - 0.5, MAX_FREQUENCY + 0.5) * 2
    # A fixed range keeps the images of different sequences comparable by eye.
    image = ax.imshow(power, origin="lower", extent=extent, cmap="magma",
                      norm=LogNorm(vmin=1e-3, vmax=10), interpolation="nearest")
    bottom.colorbar(image, ax=ax, shrink=0.9, extend="both", label="power")
    ax.set_xlabel("$f_x$")
    ax.set_ylabel("$f_y$")
    ax.set_title(f"power spectrum, {COUNT} points, mean of {patterns} patterns", fontsize=10)

    ax = radial_ax
    ax.axvspan(lo - 0.5, hi + 0.5, color="0.92", zorder=0,
               label=f"radii {lo}..{hi}: mean {low_energy:.3g}")
    ax.axhline(1, color="0.5", ls="--", lw=0.9, label="white noise")
    ax.plot(radii, radial, color="black", lw=1.2, label=sequence)
    ax.set_yscale("log")
    # At least 1e-3..3, so white noise is not zoomed into its sampling noise and the
    # plots of different sequences share a scale.
    ax.set_ylim(min(1e-3, radial.min() / 2), max(3, radial.max() * 1.5))
    ax.set_xlim(0, MAX_FREQUENCY)
    ax.set_xlabel("frequency radius")
    ax.set_ylabel("radially averaged power (white noise = 1)")
    ax.set_title("radial average", fontsize=10)
    ax.grid(True, which="major", lw=0.4, alpha=0.5)
    ax.legend(fontsize=9, loc="lower right")

    # A legend beside one panel would upset the row's layout; the title has room.
    top.suptitle(f"{sequence}, seed {seed}: class A blue, class B red")
    save_png_atomically(fig, out_path)
    plt.close(fig)

    print(f"{sequence}: low-frequency energy {low_energy:.4g} (mean radially averaged power "
          f"over radii {lo}..{hi}, {COUNT} points, {patterns} patterns; white noise = 1)")
    sys.stdout.flush()
    print(f"wrote {out_path}", file=sys.stderr)


def compare(sequences, seed, patterns, out_path):
    fig, ax = plt.subplots(figsize=(9, 5.5), layout="constrained")
    lo, hi = LOW_RADII
    ax.axvspan(lo - 0.5, hi + 0.5, color="0.92", zorder=0, label=f"low: radii {lo}..{hi}")
    ax.axvspan(MID_RADII[0] - 0.5, MID_RADII[1] + 0.5, color="0.96", zorder=0,
               label=f"mid: radii {MID_RADII[0]}..{MID_RADII[1]}")
    ax.axhline(1, color="0.5", ls="--", lw=0.9, label="white noise")
    mlo, mhi = MID_RADII
    print(f"mean radially averaged power over radii {lo}..{hi} (low) and {mlo}..{mhi} (mid), "
          f"{COUNT} points, {patterns} patterns; white noise = 1")
    print(f"{'sequence':<12} {'low':>10} {'mid':>10}")
    lowest = 1.0
    for sequence in sequences:
        radii, radial = radial_average(power_spectrum(load_patterns(sequence, seed, patterns)[:, :, :2]))
        energy, mid = band_energy(radii, radial), band_energy(radii, radial, MID_RADII)
        lowest = min(lowest, radial.min())
        print(f"{sequence:<12} {energy:>10.4g} {mid:>10.4g}")
        sys.stdout.flush()
        ax.plot(radii, radial, lw=1.2, label=f"{sequence} ({energy:.3g}, {mid:.3g})")
    ax.set_yscale("log")
    ax.set_ylim(min(1e-3, lowest / 2), 3)
    ax.set_xlim(0, MAX_FREQUENCY)
    ax.set_xlabel("frequency radius")
    ax.set_ylabel("radially averaged power (white noise = 1)")
    ax.set_title(f"radially averaged power spectra, {COUNT} points, mean of {patterns} patterns; "
                 f"legend: low and mid energy", fontsize=10)
    ax.grid(True, which="major", lw=0.4, alpha=0.5)
    ax.legend(fontsize=9, loc="lower right")
    save_png_atomically(fig, out_path)
    plt.close(fig)
    print(f"wrote {out_path}", file=sys.stderr)


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                     epilog=SEQUENCES_EPILOG)
    which = parser.add_mutually_exclusive_group(required=True)
    which.add_argument("--sequence", help="sequence name, e.g. pmj02")
    which.add_argument("--compare", type=lambda text: [s for s in text.split(",") if s],
                       metavar="S1,S2,...", help="overlay the radial spectra of these sequences")
    add_seed_argument(parser)
    parser.add_argument("--spectrum-seeds", type=int_at_least(1), default=64, metavar="K",
                        help="independent patterns averaged in the spectrum (default: 64)")
    parser.add_argument("-o", "--output",
                        help="PNG path (default: points_<sequence>.png, or spectra.png with --compare)")
    args = parser.parse_args()

    try:
        if args.compare:
            compare(args.compare, args.seed, args.spectrum_seeds,
                    Path(args.output or "spectra.png"))
        else:
            plot(args.sequence, args.seed, args.spectrum_seeds,
                 Path(args.output or f"points_{args.sequence}.png"))
    except Failure as e:
        sys.exit(f"{parser.prog}: error: {e}")


if __name__ == "__main__":
    main()
