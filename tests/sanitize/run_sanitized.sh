#!/usr/bin/env bash
# Runs tests of the sanitized tree (build/sanitize) with the sanitizers set to stop at the
# first report, and fails if a test fails or if any sanitizer report was written, even by a
# test that passed.
#
# AddressSanitizer (and LeakSanitizer) reports go to files (log_path), not to the test's
# stderr, so that a report from a process whose exit status a test does not look at (a
# command expected to fail, a python script's child) counts too. GCC's UndefinedBehavior-
# Sanitizer ignores log_path when ASan is linked in and always writes to stderr: those reports
# are found in the output of every test, passed or failed, that ctest logs (LastTest.log).
# Either way the process aborts (SIGABRT) at its first report. Every report is printed.
#
# Usage: run_sanitized.sh CTEST TREE CTEST-ARGS...
set -uo pipefail
ctest=$1 tree=$2
shift 2
reports=$tree/sanitizer-reports
rm -rf "$reports"
mkdir -p "$reports"

# halt_on_error and abort_on_error: the first report ends the process with SIGABRT.
# detect_stack_use_after_return, check_initialization_order, strict_init_order: checks ASan
# leaves off by default. detect_leaks: LeakSanitizer at exit, with lsan.supp beside this
# script for the leaks inside uninstrumented system libraries (each entry says which and why;
# none for Embree, TBB or OpenEXR).
export ASAN_OPTIONS="halt_on_error=1:abort_on_error=1:print_stacktrace=1:detect_leaks=1:\
detect_stack_use_after_return=1:check_initialization_order=1:strict_init_order=1:\
log_path=$reports/asan"
export LSAN_OPTIONS="suppressions=$(cd "$(dirname "$0")" && pwd)/lsan.supp:print_suppressions=0"
export UBSAN_OPTIONS="halt_on_error=1:abort_on_error=1:print_stacktrace=1:log_path=$reports/ubsan"

"$ctest" --test-dir "$tree" --output-on-failure "$@"
status=$?

for report in "$reports"/*; do
  [ -e "$report" ] || continue
  echo "==== sanitizer report: $report"
  cat "$report"
  status=1
done
log=$tree/Testing/Temporary/LastTest.log
pattern='runtime error:|^==[0-9]+==ERROR: [A-Za-z]+Sanitizer|^SUMMARY: [A-Za-z]+Sanitizer'
if [ -f "$log" ] && grep -q -E "$pattern" "$log"; then
  echo "==== sanitizer reports in the tests' output ($log):"
  grep -n -E -A 12 "$pattern" "$log" | head -n 200
  status=1
fi
if [ "$status" -eq 0 ]; then echo "sanitize: no test failed and no sanitizer report"; fi
exit "$status"
