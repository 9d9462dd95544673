#!/usr/bin/env bash
# The renderer's frame time on the CPU (Mesa llvmpipe through the surfaceless platform) and, if
# the machine has one, on a GPU (the EGL device platform), side by side, at 2x1080x1200 (the
# Rift CV1's panels) and 2x1344x1600 (its recommended render target).
#   bench/render_bench.sh [BUILD_DIR]   (default build/release)
set -uo pipefail
cd "$(dirname "$0")/.."
bench=${1:-build/release}/bin/stereo_render_bench
[ -x "$bench" ] || { echo "build first: cmake --build --preset release" >&2; exit 1; }
echo "== CPU: llvmpipe, $(nproc) cores, light station"
"$bench" --platform surfaceless --detail light
echo "== GPU: EGL device, full station"
if ! "$bench" --platform device --detail full; then
  echo "(no hardware EGL device on this machine)"
fi
