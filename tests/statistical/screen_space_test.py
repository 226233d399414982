#!/usr/bin/python3
"""Screen-space error distribution, checked on a scene against its reference.

At 1 spp, with pmj02, both `--screen-space blocks` and `blue-noise` must lower the error's
low-frequency power (white noise = 1) and its RMSE after a 1-pixel Gaussian blur below those
of independent pixels, each by more than four standard errors of the difference over the seeds,
while the plain MSE stays the same within four standard errors: the modes move error to high
frequencies, they do not remove it. Prints the table (1, 2, 4, 8, 16 spp, with sobol-owen for
comparison).

Usage: screen_space_test.py PMJTRACE REPOSITORY NAME [--seeds K]
"""

import math
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "scripts"))
from script_support import Failure, compare_on_reference, exit_with_failures, reference_test_parser  # noqa: E402

SPP = [1, 2, 4, 8, 16]
MODES = ["independent", "blocks", "blue-noise"]


def main():
    parser = reference_test_parser(__doc__)
    parser.add_argument("--seeds", type=int, default=16)
    args = parser.parse_args()
    try:
        rows = compare_on_reference(args.pmjtrace, args.repository, args.name,
                                    ["--sequences", "pmj02,sobol-owen", "--screen-spaces", ",".join(MODES),
                                     "--spp", ",".join(map(str, SPP)), "--seeds", str(args.seeds)])
    except Failure as e:
        sys.exit(str(e))

    def figure(mode, column, spp=1):
        """The mean over the seeds and its standard error. The MSE's mean comes from the RMSE's
        mean m and standard deviation s, m^2 + s^2 (K - 1) / K, with the error 2 m s / sqrt(K): per
        pixel the modes leave the variance alone, so it is their MSE that must agree."""
        r = rows[(f"pmj02/screen={mode}", spp)]
        if column == "mse":
            m, s, k = r["rmse_mean"], r["rmse_std"], args.seeds
            return m * m + s * s * (k - 1) / k, 2 * m * s / math.sqrt(k)
        return r[f"{column}_mean"], r[f"{column}_std"] / math.sqrt(args.seeds)

    failures = []
    for mode in ("blocks", "blue-noise"):
        for column, must_fall in (("low_frequency_power", True), ("blurred_rmse", True), ("mse", False)):
            (m, e), (base, base_e) = figure(mode, column), figure("independent", column)
            se = math.hypot(e, base_e)
            print(f"{mode} {column} at 1 spp: {m:.4g} against {base:.4g} (ratio {m / base:.3f}, "
                  f"difference {(base - m) / se:.1f} standard errors)")
            if must_fall and not base - m > 4 * se:
                failures.append(f"{mode} does not lower {column}: {m:.4g} against {base:.4g}")
            if not must_fall and abs(base - m) > 4 * se:
                failures.append(f"{mode} changes the MSE: {m:.4g} against {base:.4g}")
    exit_with_failures(failures)


if __name__ == "__main__":
    main()
