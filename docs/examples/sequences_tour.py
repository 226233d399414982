#!/usr/bin/python3
"""A notebook-style tour of the Python module: pmj02 and pmj02bn points with their classes,
their Fourier power spectra, and how fast each sequence integrates a disk.

Each cell can be pasted into a notebook as it stands. Run as a script it writes its three
figures as PNGs into the folder given (default: the current one):

    python3 docs/examples/sequences_tour.py /tmp/tour
"""

import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import pmjtrace  # noqa: E402

out = Path(sys.argv[1] if len(sys.argv) > 1 else ".")
out.mkdir(parents=True, exist_ok=True)

# %% 1024 points of pmj02 and of its blue-noise variant, coloured by class (A blue, B red).
fig, axes = plt.subplots(1, 2, figsize=(10, 5))
for ax, name in zip(axes, ["pmj02", "pmj02bn"]):
    xy = pmjtrace.points(name, 1024, seed=1)
    cls = pmjtrace.classes(name, 1024, seed=1)
    ax.scatter(xy[:, 0], xy[:, 1], s=3, c=np.where(cls == 0, "tab:blue", "tab:red"))
    ax.set(title=f"{name}: 1024 points", xlim=(0, 1), ylim=(0, 1), aspect="equal")
fig.savefig(out / "tour_points.png", dpi=80)

# %% Their power spectra, |sum_j exp(-2 pi i f.x_j)|^2 / n averaged over 32 patterns (one
# per domain), and the radial averages: blue noise is quiet at low frequencies.
f = np.arange(-48, 49)


def spectrum(name, patterns=32, n=1024):
    power = np.zeros((f.size, f.size))
    for domain in range(patterns):
        xy = pmjtrace.points(name, n, seed=1, domain=domain).astype(np.float64)
        ex, ey = (np.exp(-2j * np.pi * np.outer(f, xy[:, k])) for k in (0, 1))
        power += np.abs(ey @ ex.T) ** 2
    power /= patterns * n
    power[48, 48] = np.nan  # DC
    return power


ring = np.rint(np.hypot(*np.meshgrid(f, f))).astype(int)
fig, axes = plt.subplots(1, 3, figsize=(15, 5))
for ax, name in zip(axes, ["pmj02", "pmj02bn"]):
    power = spectrum(name)
    ax.imshow(power, extent=(f[0], f[-1], f[0], f[-1]), vmin=0, vmax=2, cmap="gray")
    ax.set_title(f"{name} power spectrum")
    radial = [np.nanmean(power[ring == r]) for r in range(1, 48)]
    axes[2].plot(range(1, 48), radial, label=name)
axes[2].axhline(1, color="gray", lw=0.5)
axes[2].set(title="radial average (white noise = 1)", xlabel="frequency", ylim=(0, 2))
axes[2].legend()
fig.savefig(out / "tour_spectra.png", dpi=80)

# %% Convergence: the RMSE over 32 seeds of integrating the indicator of a disk of area 1/2
# (its edge is where stratification is tested), against the number of samples.
counts = 2 ** np.arange(2, 13)
radius = np.sqrt(0.5 / np.pi)
fig, ax = plt.subplots(figsize=(6, 5))
for name in ["random", "sobol-owen", "pmj02"]:
    errors = []
    for n in counts:
        estimates = []
        for seed in range(1, 33):
            xy = pmjtrace.points(name, int(n), seed=seed).astype(np.float64)
            estimates.append(np.mean(np.hypot(xy[:, 0] - 0.5, xy[:, 1] - 0.5) < radius))
        errors.append(np.sqrt(np.mean((np.array(estimates) - 0.5) ** 2)))
    slope = np.polyfit(np.log(counts), np.log(errors), 1)[0]
    ax.loglog(counts, errors, "o-", label=f"{name} (slope {slope:.2f})")
ax.set(xlabel="samples", ylabel="RMSE", title="integrating a disk")
ax.legend()
fig.savefig(out / "tour_convergence.png", dpi=80)
print(f"wrote {out / 'tour_points.png'}, {out / 'tour_spectra.png'}, {out / 'tour_convergence.png'}")
