#!/usr/bin/env bash
# `pmjtrace render` from the outside: determinism across threads and resumes, interruption,
# and a clear error, a non-zero exit and no output file for every bad input.
# Usage: render_cli_test.sh PMJTRACE SCENE TEXTURED_SCENE
set -uo pipefail
pmjtrace=$1
scene=$2
textured=$3
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
failures=0
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }

render() { "$pmjtrace" render "$scene" --res 48x32 --sequence pmj02 "$@" 2> "$work/log"; }
# The image and class layers of two EXRs agree exactly.
same_pixels() {
  for f in "$1" "$2"; do oiiotool "$f" --ch R,G,B,A.R,A.G,A.B,B.R,B.G,B.B -o "$f.pixels.exr" || return 1; done
  idiff -fail 0 -failpercent 0 "$1.pixels.exr" "$2.pixels.exr" > /dev/null
}

render --spp 64 --threads 1 -o "$work/t1.exr" || fail "render with 1 thread: $(cat "$work/log")"
render --spp 64 --threads 2 -o "$work/t2.exr" || fail "render with 2 threads"
same_pixels "$work/t1.exr" "$work/t2.exr" || fail "1 and 2 threads differ"

render --spp 16 -o "$work/resumed.exr" || fail "render of 16 spp"
"$pmjtrace" render "$scene" --resume "$work/resumed.exr" --spp 64 2> "$work/log" || fail "resume: $(cat "$work/log")"
same_pixels "$work/t1.exr" "$work/resumed.exr" || fail "16 + 48 resumed differs from 64 in one go"
oiiotool --info -v "$work/resumed.exr" | grep -q 'pmjtrace.spp: 64' || fail "resumed file does not record 64 spp"

render --spp 4 --png "$work/preview.png" -o "$work/p.exr" || fail "render with --png"
[ -s "$work/preview.png" ] || fail "no PNG preview"

# Every shipped scene loads and renders without a warning: with its environment map, a
# NAME.hdr beside it, where it has one.
for shipped in "$(dirname "$scene")"/*.gltf; do
  lighting=()
  [ -e "${shipped%.gltf}.hdr" ] && lighting=(--env "${shipped%.gltf}.hdr")
  "$pmjtrace" render "$shipped" "${lighting[@]}" --res 16x12 --spp 1 -o "$work/shipped.exr" 2> "$work/log" \
    || fail "$shipped does not render: $(cat "$work/log")"
  grep -q warning "$work/log" && fail "$shipped warns: $(grep warning "$work/log")"
done

# A PNG emission texture, decoded by OpenImageIO: a quad filling the view whose texture is
# black on the left texel and white on the right. Bilinear filtering between the texel
# centres at u = 1/4 and 3/4, clamped, averages to 1/8 over the left half of the image
# and 7/8 over the right half.
"$pmjtrace" render "$textured" --res 32x32 --spp 16 --max-depth 1 -o "$work/tex.exr" 2> "$work/log" \
  || fail "textured render: $(cat "$work/log")"
grep -q warning "$work/log" && fail "textured render warned: $(cat "$work/log")"
half_mean() { oiiotool "$work/tex.exr" --ch R --cut "16x32+$1+0" --printstats | sed -n 's/.*Stats Avg: \([0-9.e-]*\).*/\1/p'; }
awk -v l="$(half_mean 0)" -v r="$(half_mean 16)" 'BEGIN { exit !(l > 0.12 && l < 0.13 && r > 0.87 && r < 0.88) }' \
  || fail "textured halves average $(half_mean 0) and $(half_mean 16), expected 0.125 and 0.875"

# SIGINT: the pass in flight finishes, the file holds the last full pass, nothing partial.
"$pmjtrace" render "$scene" --res 64x64 --spp 1000000 --pass-spp 2 -o "$work/int.exr" 2> "$work/log" &
pid=$!
for _ in $(seq 100); do [ -f "$work/int.exr" ] && break; sleep 0.1; done
kill -INT $pid
wait $pid
status=$?
[ $status -eq 130 ] || fail "interrupted render exited with $status, expected 130"
spp=$(oiiotool --info -v "$work/int.exr" | sed -n 's/.*pmjtrace.spp: //p')
[ -n "$spp" ] && [ $((spp % 2)) -eq 0 ] || fail "interrupted file holds '$spp' spp, not whole passes of 2"
ls "$work" | grep -q partial && fail "a partial file was left behind"

# compare: a render of pmj02 seed 1 at 16 spp is its own reference (RMSE 0 at 16 spp for
# seed 1); the CSV has a row per sequence and spp.
render --spp 16 --max-depth 3 -o "$work/ref.exr" || fail "reference render"
"$pmjtrace" compare "$scene" --reference "$work/ref.exr" --sequences pmj02,random --spp 4,16 --seeds 1 \
  --max-depth 3 --csv "$work/cmp.csv" > "$work/cmp.txt" 2> "$work/log" || fail "compare: $(cat "$work/log")"
head -1 "$work/cmp.csv" | grep -qx 'scene,sequence,spp,seeds,rmse_mean,rmse_std,seconds_mean,samples_per_s,cpu_seconds_mean,reference_rmse,blurred_rmse_mean,blurred_rmse_std,low_frequency_power_mean,low_frequency_power_std,error_rate,best_allocation_ratio,debiased_allocation_ratio,measured_allocation_ratio,debiased_measured_allocation_ratio' \
  || fail "CSV header: $(head -1 "$work/cmp.csv")"
[ "$(tail -n +2 "$work/cmp.csv" | wc -l)" -eq 4 ] || fail "expected 4 CSV rows"
awk -F, '$2 == "pmj02" && $3 == 16 { exit !($5 == 0) }' "$work/cmp.csv" || fail "pmj02 seed 1 at 16 spp is not its own reference"
awk -F, '$2 == "random" && $3 == 4 { exit !($5 > 0) }' "$work/cmp.csv" || fail "random shows no error"
awk -F, '$2 == "pmj02" && $3 == 16 { exit !($11 == 0) }' "$work/cmp.csv" || fail "pmj02's own reference shows a blurred error"
awk -F, '$2 == "random" && $3 == 4 { exit !($11 > 0 && $11 < $5 && $13 > 0) }' "$work/cmp.csv" || fail "random's blurred error is not below its error"
# compare --adaptive: a row per threshold with a measured error.
"$pmjtrace" compare "$scene" --reference "$work/ref.exr" --sequences pmj02 --spp 4,16 --seeds 2 --max-depth 3 \
  --adaptive 0.1 --min-spp 4 --csv "$work/cmpa.csv" > /dev/null 2> "$work/log" || fail "compare --adaptive: $(cat "$work/log")"
awk -F, '$2 == "pmj02/adaptive=0.1" { found = 1; ok = $5 !~ /nan/ && $5 > 0 && $6 !~ /nan/ && $11 !~ /nan/ && $11 > 0 }
         END { exit !(found && ok) }' "$work/cmpa.csv" || fail "compare --adaptive row: $(grep adaptive "$work/cmpa.csv")"
# Over two seeds, uniform rows carry the variance's rate and the oracle allocations' ratios,
# modelled and measured, which can only be at most 1; adaptive rows and single-seed runs carry
# none.
awk -F, '$2 == "pmj02" { rows++; ok += $15 > 0 && $16 > 0 && $16 <= 1 && $18 > 0 && $18 <= 1 }
         $2 ~ /adaptive/ { na = $16 ~ /nan/ && $18 ~ /nan/ }
         END { exit !(rows == 2 && ok == 2 && na) }' "$work/cmpa.csv" || fail "compare bound columns: $(cat "$work/cmpa.csv")"
awk -F, 'NR > 1 { exit !($16 ~ /nan/ && $18 ~ /nan/) }' "$work/cmp.csv" || fail "a single-seed compare claims a bound"
# The sampling switches compare measures gains with: cosine BSDF sampling leaves a
# Lambertian scene's samples as they were (pmj02 seed 1 is still its own reference).
"$pmjtrace" compare "$scene" --reference "$work/ref.exr" --sequences pmj02 --spp 16 --seeds 1 --max-depth 3 \
  --bsdf-sampling cosine --csv "$work/cmpc.csv" > /dev/null 2> "$work/log" || fail "compare --bsdf-sampling: $(cat "$work/log")"
awk -F, '$2 == "pmj02" && $3 == 16 { exit !($5 == 0) }' "$work/cmpc.csv" || fail "cosine sampling changed a Lambertian scene"
"$pmjtrace" compare "$scene" --reference "$work/ref.exr" --bsdf-sampling ggx > /dev/null 2> "$work/err" &&
  fail "compare --bsdf-sampling ggx succeeded"
grep -q -- "--bsdf-sampling" "$work/err" || fail "compare --bsdf-sampling ggx: $(cat "$work/err")"
"$pmjtrace" compare "$scene" --reference "$work/missing.exr" > /dev/null 2> "$work/err" && fail "compare without reference succeeded"
grep -q "missing.exr: cannot read the reference" "$work/err" || fail "compare: $(cat "$work/err")"

# reference and check: a render reduced to a reference matches itself; a mismatch exits 1,
# an error 2, each with its message.
"$pmjtrace" reference "$work/ref.exr" -o "$work/small.exr" > "$work/out" 2> "$work/log" || fail "reference: $(cat "$work/log")"
grep -q "predicted RMSE" "$work/out" || fail "reference printed no predicted RMSE: $(cat "$work/out")"
"$pmjtrace" check "$work/ref.exr" --reference "$work/small.exr" > "$work/out" || fail "a render does not match itself: $(cat "$work/out")"
"$pmjtrace" render "$scene" --res 48x32 --spp 16 --max-depth 3 --sequence random -o "$work/other.exr" 2> /dev/null
"$pmjtrace" check "$work/other.exr" --reference "$work/tex.exr" > "$work/out" 2> "$work/err"
[ $? -eq 2 ] && grep -q "the image is 48x32 but the reference is 32x32" "$work/err" || fail "check of mismatched sizes: $(cat "$work/err")"
"$pmjtrace" check "$textured" --reference "$work/small.exr" > /dev/null 2> "$work/err"
[ $? -eq 2 ] && grep -q "textured-screen.gltf: cannot read" "$work/err" || fail "check of a non-EXR: $(cat "$work/err")"
"$pmjtrace" render "$scene" --res 48x32 --spp 1 -o "$work/one.exr" 2> /dev/null
"$pmjtrace" reference "$work/one.exr" -o "$work/never.exr" > /dev/null 2> "$work/err" && fail "reference of 1 spp succeeded"
grep -q "class without samples" "$work/err" || fail "reference of 1 spp: $(cat "$work/err")"
[ -e "$work/never.exr" ] && fail "reference of 1 spp left a file"
cp "${scene%.gltf}.bin" "$work/"
sed 's/"emissiveFactor": \[1.0, 1.0, 1.0\]/"emissiveFactor": [1.5, 1.5, 1.5]/' "$scene" > "$work/bright.gltf"
"$pmjtrace" render "$work/bright.gltf" --res 48x32 --spp 64 --max-depth 3 --sequence random \
  -o "$work/bright.exr" 2> /dev/null || fail "render of the brighter scene"
"$pmjtrace" check "$work/bright.exr" --reference "$work/small.exr" --failure-dir "$work/failed" > "$work/out"
[ $? -eq 1 ] && grep -q "^FAIL" "$work/out" || fail "an image 1.5x too bright passed: $(cat "$work/out")"
[ -s "$work/failed/bright.error.exr" ] || fail "check wrote no error image"

# Adaptive: the error layer, per-pixel counts, the count heat map, thread-independence, and a
# resume that needs --adaptive.
render --spp 256 --adaptive 0.05 --threads 1 --png-spp "$work/spp.png" -o "$work/a1.exr" || fail "adaptive render: $(cat "$work/log")"
render --spp 256 --adaptive 0.05 --threads 2 -o "$work/a2.exr" || fail "adaptive render, 2 threads"
same_pixels "$work/a1.exr" "$work/a2.exr" || fail "adaptive renders with 1 and 2 threads differ"
oiiotool --info -v "$work/a1.exr" | grep -q "channel list:.*error" || fail "adaptive EXR has no error layer"
[ -s "$work/spp.png" ] || fail "no sample-count heat map"
# OpenImageIO reads a 32-bit integer channel normalised to [0, 1].
spp_stat() { oiiotool "$work/a1.exr" --ch spp --mulc 4294967295 --printstats | sed -n "s/.*Stats $1: \([0-9]*\).*/\1/p"; }
low=$(spp_stat Min)
high=$(spp_stat Max)
[ "$low" -ge 16 ] && [ "$high" -le 256 ] && [ "$low" -lt "$high" ] || fail "adaptive counts span $low..$high, expected 16 <= min < max <= 256"
"$pmjtrace" render "$scene" --resume "$work/a1.exr" --spp 512 -o "$work/a3.exr" > /dev/null 2> "$work/err" \
  && fail "a uniform resume of an adaptive render succeeded"
grep -q "resume it with --adaptive" "$work/err" || fail "resume without --adaptive: $(cat "$work/err")"
"$pmjtrace" render "$scene" --resume "$work/a1.exr" --adaptive 0.02 --spp 512 -o "$work/a3.exr" 2> "$work/log" \
  || fail "adaptive resume: $(cat "$work/log")"
render --spp 64 --adaptive 0.002 --adaptive-rule least-squares -o "$work/ls.exr" || fail "least-squares render: $(cat "$work/log")"
oiiotool --info -v "$work/ls.exr" | grep -q 'pmjtrace.adaptiveRule: "least-squares"' || fail "the EXR does not record the rule"
"$pmjtrace" render "$scene" --resume "$work/ls.exr" --adaptive 0.001 --spp 128 -o "$work/ls2.exr" 2> "$work/log" \
  || fail "least-squares resume: $(cat "$work/log")"
oiiotool --info -v "$work/ls2.exr" | grep -q 'pmjtrace.adaptiveRule: "least-squares"' || fail "a resume did not keep the rule"

# Pairings, on a scene with a lens: stratified renders agree across threads and resumes, the
# file records the pairing and a resume adopts it, and the pairings give different images.
dof="$(dirname "$scene")/dof.gltf"
dof_render() { "$pmjtrace" render "$dof" --res 48x32 "$@" 2> "$work/log"; }
dof_render --spp 16 --pairing stratified --threads 1 -o "$work/s1.exr" || fail "stratified render: $(cat "$work/log")"
dof_render --spp 16 --pairing stratified --threads 2 -o "$work/s2.exr" || fail "stratified render, 2 threads"
same_pixels "$work/s1.exr" "$work/s2.exr" || fail "stratified renders with 1 and 2 threads differ"
oiiotool --info -v "$work/s1.exr" | grep -q 'pmjtrace.pairing: "stratified"' || fail "the EXR does not record the pairing"
dof_render --spp 4 --pairing stratified -o "$work/s4.exr" || fail "stratified render of 4 spp"
"$pmjtrace" render "$dof" --resume "$work/s4.exr" --spp 16 2> "$work/log" || fail "stratified resume: $(cat "$work/log")"
same_pixels "$work/s1.exr" "$work/s4.exr" || fail "a resume without --pairing did not continue the stratified render"
dof_render --spp 16 --pairing naive -o "$work/n.exr" || fail "naive render: $(cat "$work/log")"
same_pixels "$work/s1.exr" "$work/n.exr" && fail "naive and stratified pairings gave the same image"

# Screen-space modes: the same across threads, recorded, kept by a resume.
for mode in blocks blue-noise; do
  render --spp 8 --screen-space "$mode" --threads 1 -o "$work/$mode-1.exr" || fail "$mode render: $(cat "$work/log")"
  render --spp 8 --screen-space "$mode" --threads 2 -o "$work/$mode-2.exr" || fail "$mode render, 2 threads"
  same_pixels "$work/$mode-1.exr" "$work/$mode-2.exr" || fail "$mode renders with 1 and 2 threads differ"
  oiiotool --info -v "$work/$mode-1.exr" | grep -q "pmjtrace.screenSpace: \"$mode\"" || fail "the EXR does not record $mode"
  render --spp 2 --screen-space "$mode" -o "$work/$mode-r.exr" || fail "$mode render of 2 spp"
  "$pmjtrace" render "$scene" --resume "$work/$mode-r.exr" --spp 8 2> "$work/log" || fail "$mode resume: $(cat "$work/log")"
  same_pixels "$work/$mode-1.exr" "$work/$mode-r.exr" || fail "a resume did not continue the $mode render"
done
same_pixels "$work/blocks-1.exr" "$work/blue-noise-1.exr" && fail "blocks and blue-noise gave the same image"

# Intersection modes: recorded, the same across threads, kept by a resume.
render --spp 8 --intersection watertight --threads 1 -o "$work/wt-1.exr" || fail "watertight render: $(cat "$work/log")"
render --spp 8 --intersection watertight --threads 2 -o "$work/wt-2.exr" || fail "watertight render, 2 threads"
same_pixels "$work/wt-1.exr" "$work/wt-2.exr" || fail "watertight renders with 1 and 2 threads differ"
oiiotool --info -v "$work/wt-1.exr" | grep -q 'pmjtrace.intersection: "watertight"' || fail "the EXR does not record watertight"
oiiotool --info -v "$work/t1.exr" | grep -q 'pmjtrace.intersection: "fast"' || fail "the EXR does not record the default, fast"
render --spp 2 --intersection watertight -o "$work/wt-r.exr" || fail "watertight render of 2 spp"
"$pmjtrace" render "$scene" --resume "$work/wt-r.exr" --spp 8 2> "$work/log" || fail "watertight resume: $(cat "$work/log")"
same_pixels "$work/wt-1.exr" "$work/wt-r.exr" || fail "a resume did not continue the watertight render"

# Bad input: a message naming the problem, a non-zero exit, no EXR.
expect_error() {  # expect_error PATTERN ARGS...
  local pattern=$1; shift
  rm -f "$work/bad.exr"
  if "$pmjtrace" render "$@" -o "$work/bad.exr" > /dev/null 2> "$work/err"; then
    fail "'$*' succeeded"
  elif ! grep -q -- "$pattern" "$work/err"; then
    fail "'$*' did not say '$pattern': $(cat "$work/err")"
  fi
  [ -e "$work/bad.exr" ] && fail "'$*' left an EXR behind"
  return 0
}
expect_error "missing.gltf: no such file" "$work/missing.gltf"
printf '{"asset": {"version": "2.0"' > "$work/broken.gltf"
expect_error "broken.gltf: not a valid glTF file" "$work/broken.gltf"
tr -d '\n' < "$textured" | sed 's/"emissiveFactor": *\[ *1, *1, *1 *\]/"emissiveFactor": [0, 0, 0]/' > "$work/dark.gltf"
cp "$(dirname "$textured")/half-white.png" "$work/"
expect_error "dark.gltf: the scene has no light" "$work/dark.gltf" --no-default-light
# Without --no-default-light a scene with no light renders under a constant white
# environment, with one warning saying so.
"$pmjtrace" render "$work/dark.gltf" --res 16x16 --spp 4 -o "$work/dark.exr" 2> "$work/err" ||
  fail "the unlit scene did not render: $(cat "$work/err")"
[ "$(grep -c "the scene has no light: rendering it under a constant white environment" "$work/err")" = 1 ] ||
  fail "no single warning about the default light: $(cat "$work/err")"
oiiotool --info -v "$work/dark.exr" | grep -q 'pmjtrace.environment: "default constant 1,1,1"' ||
  fail "the default environment is not in the metadata"
tr -d '\n' < "$textured" | sed 's/"material": *0/"material": 0, "mode": 1/' > "$work/lines.gltf"
expect_error "lines.gltf: the scene has no triangles" "$work/lines.gltf"
grep -q "primitive mode 1 is not supported" "$work/err" || fail "no warning naming the primitive mode"
expect_error "--res" "$scene" --res 0x10
expect_error "--res" "$scene" --res big
expect_error "--max-depth" "$scene" --max-depth 0
expect_error "--spp" "$scene" --spp 0
expect_error "unknown sequence" "$scene" --sequence nope
expect_error "--debug-sample" "$scene" --debug-sample 1,2
expect_error "cannot read the render state" "$scene" --resume "$work/missing.exr"
expect_error "differs from the 1 stored" "$scene" --resume "$work/resumed.exr" --seed 2
expect_error "multiple of 4" "$scene" --adaptive 0.1 --min-spp 6
# Environment lighting: a map through OpenImageIO, or a constant; each bad value named.
oiiotool --pattern constant:color=0.5,0.6,0.7 16x8 3 -d float -o "$work/env.exr" || fail "oiiotool made no map"
oiiotool --pattern constant:color=0.5,0.6,0.7 16x8 3 -o "$work/env.png" || fail "oiiotool made no PNG"
render --spp 4 --env "$work/env.exr" --env-rotate 90 --env-scale 2 -o "$work/env-lit.exr" ||
  fail "render under an environment map: $(cat "$work/log")"
oiiotool --info -v "$work/env-lit.exr" | grep -q 'pmjtrace.environment: "map env.exr sha1 [0-9A-Fa-f]* rotate 90 scale 2"' ||
  fail "the map is not in the metadata: $(oiiotool --info -v "$work/env-lit.exr" | grep environment)"
render --spp 4 --env "$work/env.exr" --env-sampling uniform -o "$work/env-uniform.exr" ||
  fail "render with uniform environment samples: $(cat "$work/log")"
oiiotool --info -v "$work/env-uniform.exr" | grep -q 'pmjtrace.environment: "map env.exr sha1 [0-9A-Fa-f]* rotate 0 scale 1, sampled uniformly"' ||
  fail "uniform sampling is not in the metadata: $(oiiotool --info -v "$work/env-uniform.exr" | grep environment)"
expect_error "--env-sampling" "$scene" --env "$work/env.exr" --env-sampling sometimes
expect_error "missing-env.exr: no such file" "$scene" --env "$work/missing-env.exr"
expect_error "env.png: an environment map is an EXR or Radiance HDR file" "$scene" --env "$work/env.png"
expect_error "--env-constant" "$scene" --env-constant 1,2
expect_error "--env-constant" "$scene" --env-constant 1,-2,3
expect_error "--env-constant" "$scene" --env-constant nan,1,1
expect_error "excludes" "$scene" --env "$work/env.exr" --env-constant 1,1,1
expect_error "--env-scale" "$scene" --env-constant 1,1,1 --env-scale nan
expect_error "pmjtrace.environment" "$scene" --resume "$work/resumed.exr" --env-constant 1,1,1
"$pmjtrace" render "$scene" --res 48x32 --spp 8 --env-constant 0.2,0.3,0.4 -o "$work/env-a.exr" 2> /dev/null &&
  "$pmjtrace" render "$scene" --resume "$work/env-a.exr" --spp 16 --env-constant 0.2,0.3,0.4 2> "$work/log" ||
  fail "resume under the same constant environment: $(cat "$work/log")"
expect_error "need --adaptive" "$scene" --min-spp 8
expect_error "exceeds the most samples" "$scene" --adaptive 0.1 --min-spp 64 --spp 32
expect_error "--adaptive" "$scene" --adaptive -1
expect_error "cannot be combined" "$scene" --adaptive 0.1 --even-odd-classes
expect_error "need --adaptive" "$scene" --adaptive-rule least-squares
expect_error "not in" "$scene" --adaptive 0.1 --adaptive-rule quadratic
expect_error "differs from the least-squares stored" "$scene" --resume "$work/ls.exr" --adaptive 0.001 --spp 128 --adaptive-rule relative
expect_error "not in" "$scene" --pairing diagonal
expect_error "cannot be paired" "$scene" --pairing stratified --sequence sobol-rot
expect_error "cannot be paired" "$scene" --pairing naive --sequence random
expect_error "differs from the stratified stored" "$dof" --resume "$work/s4.exr" --pairing naive
expect_error "not in" "$scene" --screen-space sideways
expect_error "loses its strata" "$scene" --screen-space blue-noise --sequence halton-owen
expect_error "not in" "$scene" --intersection leaky
expect_error "differs from the watertight stored" "$scene" --resume "$work/wt-r.exr" --spp 16 --intersection fast

exit $((failures > 0))
