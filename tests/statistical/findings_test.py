#!/usr/bin/python3
"""The seed's findings, checked on a scene against its reference with `pmjtrace compare`.

At powers of two, pmj02 and sobol-owen are the same (0,2)-sequence up to randomisation, so
their RMSE must agree within 5%; both must lie far below random's (at least 2x at 256 spp:
their error falls about as N^-0.75 on discontinuous images, random's as N^-0.5, so the gap
grows by 4x over 1 to 256 spp); halton-owen must lie between pmj02 (less 5%) and random.
Every tolerance is widened by three standard errors of the compared means over the seeds.
pmj02 must also improve at every step of 32, 48, 64, 100, 128, 256 spp: counts between
powers of two must not degrade it.

Prints the table it tested, and the ratios.

Usage: findings_test.py PMJTRACE REPOSITORY NAME [--seeds K]
"""

import math
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "scripts"))
from script_support import Failure, compare_on_reference, exit_with_failures, reference_test_parser  # noqa: E402

SEQUENCES = ["random", "halton-owen", "sobol-owen", "pmj02"]
SPP = [32, 48, 64, 100, 128, 256]


def main():
    parser = reference_test_parser(__doc__)
    parser.add_argument("--seeds", type=int, default=4)
    args = parser.parse_args()
    try:
        rows = compare_on_reference(args.pmjtrace, args.repository, args.name,
                                    ["--sequences", ",".join(SEQUENCES), "--spp", ",".join(map(str, SPP)),
                                     "--seeds", str(args.seeds)])
    except Failure as e:
        sys.exit(str(e))

    def mean_and_error(sequence, spp):
        r = rows[(sequence, spp)]
        return r["rmse_mean"], r["rmse_std"] / math.sqrt(args.seeds)

    def ratio(a, b, spp):
        """a's RMSE over b's, and the standard error of the ratio."""
        (ma, ea), (mb, eb) = mean_and_error(a, spp), mean_and_error(b, spp)
        return ma / mb, ma / mb * math.hypot(ea / ma, eb / mb)

    failures = []
    for spp in (64, 128, 256):
        r, e = ratio("pmj02", "sobol-owen", spp)
        print(f"{spp} spp: pmj02 / sobol-owen = {r:.3f} +- {e:.3f}")
        if abs(r - 1) > 0.05 + 3 * e:
            failures.append(f"pmj02 / sobol-owen at {spp} spp is {r:.3f}, not within 5%")
    for sequence in ("pmj02", "sobol-owen"):
        r, e = ratio("random", sequence, 256)
        print(f"256 spp: random / {sequence} = {r:.2f} +- {e:.2f}")
        if r + 3 * e < 2:
            failures.append(f"random / {sequence} at 256 spp is {r:.2f}, not 2 or more")
    r_low, e_low = ratio("halton-owen", "pmj02", 256)
    r_high, e_high = ratio("halton-owen", "random", 256)
    print(f"256 spp: halton-owen / pmj02 = {r_low:.3f} +- {e_low:.3f}, halton-owen / random = {r_high:.3f}")
    if r_low + 3 * e_low < 0.95 or r_high - 3 * e_high > 1:
        failures.append("halton-owen does not lie between pmj02 and random at 256 spp")
    pmj02 = [mean_and_error("pmj02", spp)[0] for spp in SPP]
    between = [pmj02[i] / math.sqrt(pmj02[i - 1] * pmj02[i + 1]) for i in (1, 3)]
    print(f"pmj02 at 48 and 100 spp over the geometric mean of their neighbours: "
          f"{between[0]:.3f}, {between[1]:.3f}")
    if any(b >= a for a, b in zip(pmj02, pmj02[1:])):
        failures.append(f"pmj02's RMSE does not fall at every step of {SPP}: {pmj02}")
    exit_with_failures(failures)


if __name__ == "__main__":
    main()
