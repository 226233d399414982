#!/usr/bin/python3
"""Adaptive sampling's two claims, on a scene against its reference (tests/references/).

calibration: the two classes' predicted RMSE over the measured one, from `pmjtrace check`
  for renders at 16, 64 and 256 spp. With random (independent classes) it must lie in
  0.7..1.4 over the image; with pmj02 in 1.2..2.5 (a stratified union is better than two
  independent halves would be, so the classes overstate its error by a stable factor); both
  across every 4x4 region too, widened to 0.6..1.6 and 1.0..3.0. sobol-owen is printed, not
  held: the class rule fits pmj02's order, not Sobol's. Index parity (even/odd) is printed
  beside each for comparison.
benefit: at equal samples, adaptive pmj02 (thresholds 0.2 and 0.1, up to 1024 spp) must
  reach at most 0.75 of uniform pmj02's RMSE, uniform being interpolated log-log between
  its powers of two; lower thresholds are printed.

Usage: adaptive_test.py PMJTRACE REPOSITORY NAME calibration|benefit
"""

import re
import sys
import tempfile
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "scripts"))
from script_support import (Failure, check_image, compare_on_reference, exit_with_failures,  # noqa: E402
                            interpolate_log_log, reference_image, reference_record, reference_test_parser,
                            run_pmjtrace)

BANDS = {"random": ((0.7, 1.4), (0.6, 1.6)), "pmj02": ((1.2, 2.5), (1.0, 3.0))}
HELD_THRESHOLDS = (0.2, 0.1)
PRINTED_THRESHOLDS = (0.05, 0.03, 0.02)


def calibration(pmjtrace, repository, name):
    record = reference_record(repository, name)
    scene, reference = repository / record["scene"], reference_image(repository, name)
    failures = []
    with tempfile.TemporaryDirectory() as work:
        image = Path(work) / "calibration.exr"
        for sequence in ("random", "pmj02", "sobol-owen"):
            for spp in (16, 64, 256):
                line = f"{sequence:10} {spp:4} spp:"
                for split in ([], ["--even-odd-classes"]):
                    run_pmjtrace(pmjtrace, ["render", scene, "--res", record["resolution"], "--spp", spp,
                                            "--sequence", sequence, "--seed", 3, "-o", image, *record["flags"], *split])
                    _, out = check_image(pmjtrace, image, reference)
                    m = re.search(r"ratio (\S+); over 4x4 regions (\S+) to (\S+)", out)
                    ratio, low, high = map(float, m.groups())
                    line += f"  {'even/odd' if split else 'classes'} {ratio:.2f} (regions {low:.2f}..{high:.2f})"
                    if not split and sequence in BANDS:
                        (g0, g1), (r0, r1) = BANDS[sequence]
                        if not (g0 <= ratio <= g1 and r0 <= low and high <= r1):
                            failures.append(f"{sequence} at {spp} spp: ratio {ratio:.2f}, "
                                            f"regions {low:.2f}..{high:.2f}")
                print(line)
    return failures


def benefit(pmjtrace, repository, name):
    rows = compare_on_reference(pmjtrace, repository, name,
                                ["--sequences", "pmj02", "--spp", "4,8,16,32,64,128,256,512,1024", "--seeds", 2,
                                 "--adaptive", ",".join(map(str, HELD_THRESHOLDS + PRINTED_THRESHOLDS))]).values()
    uniform = sorted((r["spp"], r["rmse_mean"]) for r in rows if r["sequence"] == "pmj02")
    failures = []
    for r in rows:
        if "/adaptive=" not in r["sequence"]:
            continue
        threshold, spp, rmse = float(r["sequence"].split("=")[1]), r["spp"], r["rmse_mean"]
        at_equal = interpolate_log_log(uniform, spp)
        if at_equal is None:
            failures.append(f"threshold {threshold:g}: {spp:.1f} spp lies outside the uniform runs")
            continue
        ratio = rmse / at_equal
        held = threshold in HELD_THRESHOLDS
        print(f"threshold {threshold:g}: {spp:.1f} spp, RMSE {rmse:.4g}; uniform at equal samples {at_equal:.4g}; "
              f"ratio {ratio:.3f}{'' if held else ' (printed, not held)'}")
        if held and ratio > 0.75:
            failures.append(f"threshold {threshold:g}: adaptive/uniform at equal samples is {ratio:.3f}, above 0.75")
    return failures


def main():
    parser = reference_test_parser(__doc__)
    parser.add_argument("test", choices=["calibration", "benefit"])
    args = parser.parse_args()
    test = {"calibration": calibration, "benefit": benefit}[args.test]
    try:
        failures = test(args.pmjtrace, args.repository, args.name)
    except Failure as e:
        sys.exit(str(e))
    exit_with_failures(failures)


if __name__ == "__main__":
    main()
