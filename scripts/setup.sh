#!/usr/bin/env bash
# Installs every Debian package pmjtrace needs (build, tests, scripts), then configures and
# builds in ./build. Idempotent: when everything is present it skips apt entirely.
# clang, its runtimes (libclang-rt-dev: libFuzzer, ASan, UBSan) and llvm (llvm-symbolizer,
# for the stacks in their reports) are for the fuzz target (build/fuzz, scripts/fuzz.sh); the
# sanitized tree (build/sanitize, tests/sanitize/) uses GCC's. Neither tree is built here:
# the tests labelled sanitize and fuzz build them.
set -euo pipefail
cd "$(dirname "$0")/.."

packages=(
  build-essential cmake ninja-build pkg-config
  libgtest-dev libbenchmark-dev libcli11-dev
  libembree-dev libtbb-dev libopenimageio-dev openimageio-tools libopenexr-dev
  libtinygltf-dev libglm-dev libhwy-dev
  python3 python3-numpy python3-matplotlib python3-distributed
  clang libclang-rt-dev llvm
)

missing=()
for p in "${packages[@]}"; do
  status=$(dpkg-query -W -f='${Status}' "$p" 2>/dev/null || true)
  [[ "$status" == "install ok installed" ]] || missing+=("$p")
done

if ((${#missing[@]})); then
  echo "setup: installing ${missing[*]}"
  sudo_cmd=()
  ((EUID == 0)) || sudo_cmd=(sudo)
  "${sudo_cmd[@]}" apt-get update
  # Without --no-install-recommends the same set pulls in ~150 unrelated packages.
  "${sudo_cmd[@]}" env DEBIAN_FRONTEND=noninteractive \
    apt-get install -y --no-install-recommends "${missing[@]}"
fi

cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE="${BUILD_TYPE:-Release}"
cmake --build build
