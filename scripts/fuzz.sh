#!/usr/bin/env bash
# Fuzzes the scene loader (tests/fuzz/fuzz_scene_loader.cpp) for SECONDS seconds.
#
# Configures and builds build/fuzz with clang (libFuzzer, AddressSanitizer and
# UndefinedBehaviorSanitizer: PMJTRACE_FUZZ), then fuzzes from the corpus build/fuzz/corpus,
# seeded from tests/fuzz/seeds/, scenes/*.gltf|glb and the scenes converted to self-contained
# .glb files, with the dictionary tests/fuzz/gltf.dict. The corpus grows from run to run.
#
# libFuzzer runs in fork mode and goes on after a finding, so that one run reports every
# crash it meets: each input that crashed, leaked, hung (over 10 s) or allocated too much
# (over 1 GiB in one allocation, or 2 GiB resident) is written to build/fuzz/crashes/. At the
# end the script prints the executions and coverage (cov: edges, ft: features), then replays
# every new finding once and prints its kind and the top of its stack. It exits non-zero when
# the run wrote any crash, leak, timeout or out-of-memory input.
#
# Usage: scripts/fuzz.sh SECONDS
# Environment: PMJTRACE_FUZZ_TREE (the build tree, default build/fuzz), PMJTRACE_FUZZ_JOBS
# (fuzzing processes at a time, default 1).
set -euo pipefail
cd "$(dirname "$0")/.."

seconds=${1:?usage: scripts/fuzz.sh SECONDS}
tree=${PMJTRACE_FUZZ_TREE:-build/fuzz}
jobs=${PMJTRACE_FUZZ_JOBS:-1}
corpus=$tree/corpus
crashes=$tree/crashes
fuzzer=$tree/fuzz_scene_loader

echo "fuzz: building $tree"
mkdir -p "$tree"
CC=clang CXX=clang++ cmake -S . -B "$tree" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DPMJTRACE_FUZZ=ON \
  > "$tree/configure.log" 2>&1 || { cat "$tree/configure.log"; exit 1; }
cmake --build "$tree" --target fuzz_scene_loader

mkdir -p "$corpus" "$crashes"
# Each fuzzing process makes a folder for its inputs in TMPDIR; one that crashed leaves it.
export TMPDIR=$tree/tmp
rm -rf "$TMPDIR"
mkdir -p "$TMPDIR"
shopt -s nullglob
cp tests/fuzz/seeds/* scenes/*.gltf scenes/*.glb "$corpus/"
python3 tests/fuzz/make_seeds.py --glb "$corpus" scenes/*.gltf

# Reports in libFuzzer's output (stderr), with a stack; leaks are part of the findings, but
# for those inside uninstrumented system libraries that tests/sanitize/lsan.supp lists.
export ASAN_OPTIONS="detect_leaks=1:print_stacktrace=1:abort_on_error=0:symbolize=1"
export LSAN_OPTIONS="suppressions=$PWD/tests/sanitize/lsan.supp:print_suppressions=0"
export UBSAN_OPTIONS="halt_on_error=1:print_stacktrace=1:symbolize=1"

before=$(mktemp)
trap 'rm -f "$before"' EXIT
ls "$crashes" > "$before"
log=$tree/fuzz.log
echo "fuzz: fuzzing for $seconds s in $jobs processes (log: $log)"
status=0
"$fuzzer" "$corpus" -fork="$jobs" -ignore_crashes=1 -ignore_timeouts=1 -ignore_ooms=1 \
  -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -malloc_limit_mb=1024 \
  -dict=tests/fuzz/gltf.dict -artifact_prefix="$crashes/" -print_funcs=0 > "$log" 2>&1 || status=$?
grep -E '^#[0-9]+' "$log" | tail -n 3 || true
if ! grep -q -E '^#[0-9]+' "$log"; then
  tail -n 40 "$log"
  echo "fuzz: the fuzzer did not run (exit status $status)"
  exit 1
fi

# The findings this run wrote: each one's file, and (for the first 30) the kind and the top of
# the stack when it is replayed alone; then the distinct kinds, with how many inputs had each.
new=()
for f in "$crashes"/*; do
  grep -qxF "${f##*/}" "$before" || new+=("$f")
done
findings=0
declare -A kinds=()
for f in "${new[@]}"; do
  case ${f##*/} in
    crash-* | leak-* | timeout-* | oom-*) findings=$((findings + 1)) ;;
    *) continue ;;  # slow-unit-*: slow, below the timeout; not a finding
  esac
  echo "---- $f ($(stat -c %s "$f") bytes)"
  if ((findings > 30)); then continue; fi
  replay=$(timeout 60 "$fuzzer" -timeout=10 -rss_limit_mb=2048 -malloc_limit_mb=1024 "$f" 2>&1 || true)
  # The stack's frames below the allocator, the C++ library and the fuzzer itself.
  frames=$(grep -E '^ +#[0-9]+ ' <<< "$replay" |
    grep -v -E 'libFuzzer|fuzzer::|__sanitizer|/compiler-rt/|libc\.so|__libc_start|_start |operator new|malloc|/include/c\+\+/' |
    sed -E 's/ \(BuildId: [0-9a-f]+\)//' | head -n 6 || true)
  kind=$(grep -m 1 -o -E 'SUMMARY: .*|ERROR: libFuzzer: [a-z-]+|runtime error: .*' <<< "$replay" ||
    echo "did not reproduce alone")
  top=$(head -n 1 <<< "$frames" | sed -E 's/^ +#[0-9]+ 0x[0-9a-f]+ in //')
  echo "$kind"
  [ -n "$frames" ] && echo "$frames"
  kinds["$kind @ $top"]=$((${kinds["$kind @ $top"]:-0} + 1))
done
if ((${#kinds[@]})); then
  echo "fuzz: distinct findings (inputs: kind @ top frame):"
  for k in "${!kinds[@]}"; do echo "  ${kinds[$k]}: $k"; done | sort -rn
fi
echo "fuzz: $findings new findings in $crashes ($(ls "$crashes" | wc -l) files kept there)"
((findings == 0))
