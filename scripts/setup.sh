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
  python3 python3-dev python3-numpy python3-matplotlib python3-distributed python3-pytest pybind11-dev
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

# `python3 -c "import pmjtrace"` finds the module the build put in build/python: a .pth file
# in the user's site-packages names that folder (docs/python.md; `pip install .` is the other
# way, into a virtual environment).
site_packages=$(/usr/bin/python3 -m site --user-site)
mkdir -p "$site_packages"
echo "$PWD/build/python" > "$site_packages/pmjtrace.pth"
echo "setup: python3 imports pmjtrace from $PWD/build/python (through $site_packages/pmjtrace.pth)"
