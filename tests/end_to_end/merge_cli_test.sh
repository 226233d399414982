#!/usr/bin/env bash
# `render --sample-range` and `merge` from the outside: merged ranges equal one render bit for
# bit (every channel, the exact state included), a merged render resumes, and every mismatch
# is refused naming the file and the field, with a non-zero exit and no output.
# Usage: merge_cli_test.sh PMJTRACE SCENE
set -uo pipefail
pmjtrace=$1
scene=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
failures=0
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }

render() { "$pmjtrace" render "$scene" --res "${res:-24x16}" "$@" 2> "$work/log" || fail "render $*: $(cat "$work/log")"; }
merge() { "$pmjtrace" merge "$@" > "$work/out" 2> "$work/log" || fail "merge $*: $(cat "$work/log")"; }
# Every channel of two EXRs, the state's words included, agrees exactly.
identical() { idiff -a -fail 0 -failpercent 0 -warn 0 "$1" "$2" > /dev/null; }
spp_of() { oiiotool --info -v "$1" | sed -n 's/.*pmjtrace.spp: //p'; }
ranges_of() { oiiotool --info -v "$1" | sed -n 's/.*pmjtrace.sampleRanges: "\(.*\)"/\1/p'; }

for options in "--sequence pmj02" "--sequence sobol-owen --even-odd-classes" "--sequence random --fixed-pixel" \
               "--sequence pmj02 --screen-space blue-noise" "--sequence pmj02"; do
  # shellcheck disable=SC2086
  render $options --spp 20 -o "$work/one.exr"
  # shellcheck disable=SC2086
  for range in 0:7 7:1 8:12 0:1; do render $options --sample-range "$range" -o "$work/part-$range.exr"; done
  merge "$work/part-8:12.exr" "$work/part-7:1.exr" "$work/part-0:7.exr" -o "$work/merged.exr" --spp 20
  identical "$work/one.exr" "$work/merged.exr" || fail "$options: merged 8:12 + 7:1 + 0:7 differs from 20 spp in one render"
  [ "$(ranges_of "$work/merged.exr")" = "0:20" ] || fail "$options: merged ranges are '$(ranges_of "$work/merged.exr")'"
  [ "$(spp_of "$work/merged.exr")" = 20 ] || fail "$options: merged spp is '$(spp_of "$work/merged.exr")'"
done

# The last, pmj02 in its default layout, is the base of what follows.
# A merged render resumes, to the bits of one render.
render --spp 32 -o "$work/one32.exr"
"$pmjtrace" render "$scene" --resume "$work/merged.exr" --spp 32 -o "$work/resumed.exr" 2> "$work/log" \
  || fail "resume of a merged render: $(cat "$work/log")"
identical "$work/one32.exr" "$work/resumed.exr" || fail "merged 20 spp resumed to 32 differs from 32 in one render"
# An adaptive render can start from a merged uniform one (split the uniform part, then adapt).
"$pmjtrace" render "$scene" --resume "$work/merged.exr" --adaptive 0.05 --spp 40 -o "$work/adapted.exr" 2> "$work/log" \
  || fail "adaptive resume of a merged render: $(cat "$work/log")"
oiiotool --info -v "$work/adapted.exr" | grep -q 'pmjtrace.meanSpp' || fail "the adapted render is not adaptive"
# A range render resumes within its range, and a resumed range merges.
render --sample-range 20:4 -o "$work/tail.exr"
"$pmjtrace" render "$scene" --resume "$work/tail.exr" --sample-range 20:12 2> "$work/log" \
  || fail "resume of a range: $(cat "$work/log")"
[ "$(ranges_of "$work/tail.exr")" = "20:12" ] || fail "resumed range holds '$(ranges_of "$work/tail.exr")'"
merge "$work/tail.exr" "$work/merged.exr" -o "$work/merged32.exr"
identical "$work/one32.exr" "$work/merged32.exr" || fail "0:20 + resumed 20:12 differs from 32 in one render"

# Gaps are allowed, with a warning, and spp counts the samples held; --spp refuses them.
merge "$work/part-0:7.exr" "$work/part-8:12.exr" -o "$work/gap.exr"
grep -q "holds samples 0:7,8:12, not a prefix" "$work/log" || fail "no warning about the gap: $(cat "$work/log")"
[ "$(spp_of "$work/gap.exr")" = 19 ] || fail "a merge with a gap holds '$(spp_of "$work/gap.exr")' spp, not 19"

expect_refusal() {  # expect_refusal PATTERN INPUTS... (merged into bad.exr)
  local pattern=$1; shift
  rm -f "$work/bad.exr"
  if "$pmjtrace" merge "$@" -o "$work/bad.exr" > /dev/null 2> "$work/err"; then
    fail "merge $* succeeded"
  elif ! grep -q -- "$pattern" "$work/err"; then
    fail "merge $* did not say '$pattern': $(cat "$work/err")"
  fi
  [ -e "$work/bad.exr" ] && fail "merge $* left an EXR behind"
  return 0
}
base="$work/part-0:7.exr"
other() {  # other NAME OPTIONS...: samples 7:1 of the default render, changed by OPTIONS
  local name=$1; shift
  "$pmjtrace" render "${render_scene:-$scene}" --res "${res:-24x16}" --sample-range 7:1 "$@" -o "$work/$name.exr" \
    2> "$work/log" \
    || fail "render $name: $(cat "$work/log")"
  echo "$work/$name.exr"
}
expect_refusal "other-sequence.exr: pmjtrace.sequence is 'sobol-owen', not the 'pmj02' of $base" \
  "$base" "$(other other-sequence --sequence sobol-owen)"
expect_refusal "pmjtrace.seed is '2', not the '1'" "$base" "$(other seed --seed 2)"
expect_refusal "pmjtrace.pixelSampling is 'centre'" "$base" "$(other pixel --fixed-pixel)"
expect_refusal "pmjtrace.pairing is 'shuffled', not the 'stratified'" "$base" "$(other pairing --pairing shuffled)"
expect_refusal "pmjtrace.screenSpace is 'blocks'" "$base" "$(other screen --screen-space blocks)"
expect_refusal "the image size is '16x16', not the '24x16'" "$base" "$(res=16x16 other size)"
expect_refusal "pmjtrace.maxDepth is '3', not the '5'" "$base" "$(other depth --max-depth 3)"
expect_refusal "pmjtrace.rouletteDepth is '0'" "$base" "$(other roulette --roulette-depth 0)"
expect_refusal "pmjtrace.strategy is 'light', not the 'mis'" "$base" "$(other strategy --strategy light)"
expect_refusal "pmjtrace.classes is 'even-odd', not the 'sequence'" "$base" "$(other classes --even-odd-classes)"
expect_refusal "pmjtrace.camera is 'camera', not the ''" "$base" "$(other camera --camera camera)"
expect_refusal "pmjtrace.shutterClose is '1'" "$base" "$(other shutter --shutter 0,1)"
expect_refusal "pmjtrace.intersection is 'watertight', not the 'fast'" "$base" "$(other intersection --intersection watertight)"
expect_refusal "pmjtrace.environment is 'constant 0.5,0.5,0.5', not the 'none'" "$base" "$(other environment --env-constant 0.5,0.5,0.5)"
# The same scene in another folder is the same scene; a changed byte in its buffer is not.
mkdir -p "$work/moved" "$work/changed"
cp "$scene" "${scene%.gltf}.bin" "$work/moved/"
cp "$scene" "${scene%.gltf}.bin" "$work/changed/"
bin="$work/changed/$(basename "${scene%.gltf}.bin")"
printf '\x01' | dd of="$bin" bs=1 seek=100 conv=notrunc status=none
render_scene="$work/moved/$(basename "$scene")" other moved > /dev/null
merge "$base" "$work/moved.exr" -o "$work/moved-merged.exr"
expect_refusal "changed.exr: pmjtrace.sceneHash (the scene's files) is" "$base" \
  "$(render_scene="$work/changed/$(basename "$scene")" other changed)"
expect_refusal "part-0:7.exr and .*part-0:1.exr both hold samples 0:1 (pmjtrace.sampleRanges): the ranges overlap" \
  "$base" "$work/part-0:1.exr"
"$pmjtrace" render "$scene" --res 24x16 --spp 8 --adaptive 0.5 --min-spp 4 -o "$work/adaptive.exr" 2> /dev/null
expect_refusal "adaptive.exr: an adaptive render" "$base" "$work/adaptive.exr"
expect_refusal "--spp 20: the inputs hold samples 0:7,8:12, not 0:20" --spp 20 "$base" "$work/part-8:12.exr"
expect_refusal "File does not exist: .*missing.exr" "$base" "$work/missing.exr"
printf 'not an exr' > "$work/garbage.exr"
expect_refusal "garbage.exr: cannot read the render state" "$base" "$work/garbage.exr"

# render's own refusals around ranges.
expect_render_error() {  # expect_render_error PATTERN ARGS...
  local pattern=$1; shift
  rm -f "$work/bad.exr"
  if "$pmjtrace" render "$@" -o "$work/bad.exr" > /dev/null 2> "$work/err"; then
    fail "render $* succeeded"
  elif ! grep -q -- "$pattern" "$work/err"; then
    fail "render $* did not say '$pattern': $(cat "$work/err")"
  fi
  [ -e "$work/bad.exr" ] && fail "render $* left an EXR behind"
  return 0
}
for bad in 0:0 4 :4 -1:4 4294967295:2 0:4,8:4 a:b; do
  expect_render_error "--sample-range: expected START:COUNT" "$scene" --sample-range "$bad"
done
expect_render_error "cannot be combined with --spp" "$scene" --sample-range 0:4 --spp 8
expect_render_error "cannot be combined with --adaptive" "$scene" --sample-range 0:4 --adaptive 0.1
expect_render_error "does not continue .*tail.exr, which holds 20:12" "$scene" --resume "$work/tail.exr" --sample-range 0:40
expect_render_error "its files differ from those" "$work/changed/$(basename "$scene")" --resume "$work/merged.exr" --spp 40
expect_render_error "differs from the 5 stored" "$scene" --resume "$work/merged.exr" --spp 40 --max-depth 4
expect_render_error "--shutter 0,1 differs from the 0,0 stored" "$scene" --resume "$work/merged.exr" --spp 40 --shutter 0,1

exit $((failures > 0))
