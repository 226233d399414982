#!/usr/bin/python3
"""The Python module's batched draws beside `pmjtrace bench`'s, in one run.

For each sequence, `pmjtrace bench` measures single-thread 2D draws at random indices below
2^16 from a prepared pattern, one at a time and B = 64 at a time; pmjtrace.sample() is timed
on arrays of 2^20 such indices, as uint32 and as int64 (converted and range-checked on the
way in), and its rate is printed over bench's batched rate. The issue's target is a ratio of
at least 0.8. Not a test: timings belong in benchmarks.

Usage: scripts/bench_python.py [--sequences pmj02,sobol-owen] [--repeats 5]
"""

import argparse
import os
import re
import subprocess
import sys
import time
from pathlib import Path

import numpy as np

from script_support import add_pmjtrace_argument, cpu_description, int_at_least, pmjtrace_module

pmjtrace = pmjtrace_module()


def bench_rates(binary, sequences):
    """{sequence: (draw, batched B = 64)} in M draws per second, from `pmjtrace bench`."""
    text = subprocess.run([str(binary), "bench", "--sequences", ",".join(sequences)], check=True,
                          capture_output=True, text=True).stdout
    batched = text[text.index("batched draws"):]
    rates = {}
    for name in sequences:
        row = re.search(rf"^{re.escape(name)}\s+(\S+)\s+\S+\s+\S+\s+\S+\s+\S+\s+(\S+)", batched, re.M)
        rates[name] = (float(row.group(1)), float(row.group(2)))
    return rates


def module_rate(name, indices, repeats):
    """The best of `repeats` timings of pmjtrace.sample on the indices, in M draws per second."""
    pmjtrace.sample(name, 1, 0, 0, indices[:1024])  # the first call builds the pattern's tables
    best = float("inf")
    for _ in range(repeats):
        start = time.perf_counter()
        pmjtrace.sample(name, 1, 0, 0, indices)
        best = min(best, time.perf_counter() - start)
    return indices.size / best * 1e-6


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--sequences", default="pmj02,sobol-owen")
    parser.add_argument("--repeats", type=int_at_least(1), default=5)
    add_pmjtrace_argument(parser)
    args = parser.parse_args()
    sequences = args.sequences.split(",")
    print(f"CPU: {cpu_description()}; load average before: {os.getloadavg()[0]:.2f}")
    rng = np.random.default_rng(1)
    indices = rng.integers(0, 1 << 16, size=1 << 20)
    rates = bench_rates(args.pmjtrace, sequences)
    print("| sequence | bench draw | bench B = 64 | sample(uint32) | ratio | sample(int64) | ratio |")
    print("|---|---|---|---|---|---|---|")
    for name in sequences:
        draw, batched = rates[name]
        narrow = module_rate(name, indices.astype(np.uint32), args.repeats)
        wide = module_rate(name, indices.astype(np.int64), args.repeats)
        print(f"| {name} | {draw:.1f} | {batched:.1f} | {narrow:.1f} | {narrow / batched:.2f} | {wide:.1f} | "
              f"{wide / batched:.2f} |")
    print(f"M draws per second, one thread; load average after: {os.getloadavg()[0]:.2f}")


if __name__ == "__main__":
    main()
