#!/usr/bin/env bash
# Command-line behaviour: the points -> integrate round trip, and clear errors on bad input.
# Usage: cli_test.sh PMJTRACE
set -uo pipefail
pmjtrace=$1
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
failures=0
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }

# integrate's trials are the patterns of domains 0..T-1, which is what points prints: scoring
# the printed points must give the same table, digit for digit.
"$pmjtrace" points --sequence pmj02 --count 64 --patterns 8 --seed 5 > "$work/points.txt"
"$pmjtrace" integrate --sequence pmj02 --count 64 --trials 8 --seed 5 --function fulldisk \
  | grep -v '^#' > "$work/direct.txt"
"$pmjtrace" integrate --points "$work/points.txt" --function fulldisk \
  | grep -v '^#' > "$work/from_file.txt"
cmp -s "$work/direct.txt" "$work/from_file.txt" || fail "points -> integrate --points differs"
[ "$(wc -l < "$work/direct.txt")" -eq 16 ] || fail "expected 16 rows (n = 4, 8, ..., 64)"

# Each bad input: non-zero exit and a message naming what is wrong.
expect_error() {  # expect_error PATTERN ARGS...
  local pattern=$1; shift
  if "$pmjtrace" "$@" > "$work/out" 2> "$work/err"; then
    fail "'$*' succeeded"
  elif ! grep -q -- "$pattern" "$work/err"; then
    fail "'$*' did not say '$pattern': $(cat "$work/err")"
  fi
}
expect_error "unknown sequence 'sobol'" points --sequence sobol --count 4
expect_error "--count" points --count 0
expect_error "--count" integrate --count -5
expect_error "seed must be" integrate --seed -1
expect_error "--function" integrate --function disk
expect_error "no-such-file: cannot open" integrate --points "$work/no-such-file"
printf '0.5 0.5\n0.25 oops\n' > "$work/bad.txt"
expect_error "bad.txt:2: expected 'x y'" integrate --points "$work/bad.txt"
printf '0.5 1.0\n' > "$work/range.txt"
expect_error "range.txt:1:" integrate --points "$work/range.txt"
printf '0.5 0.5\n0.1 0.2\n\n0.3 0.3\n' > "$work/ragged.txt"
expect_error "point set 2 has 1 points" integrate --points "$work/ragged.txt" --step 1
expect_error "A subcommand is required" 

exit $((failures > 0))
