#!/usr/bin/env bash
# Installs the Debian 12 packages Lifeline needs, and only those that are missing.
set -euo pipefail
packages=(
  build-essential cmake ninja-build pkg-config git
  libeigen3-dev libsundials-dev cyclonedds-dev cyclonedds-tools
  libgtest-dev libgmock-dev libbenchmark-dev
  libyaml-cpp-dev libpugixml-dev libzip-dev libcli11-dev libspdlog-dev libfmt-dev
  zip unzip
  libegl-dev libopengl-dev libgl-dev libegl-mesa0 libgl1-mesa-dri libstb-dev ffmpeg
  libx11-dev xvfb
  clang-tidy  # tools/lint
)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "setup: all ${#packages[@]} packages present"
  exit 0
fi
echo "setup: installing ${missing[*]}"
sudo_cmd=()
[ "$(id -u)" = 0 ] || sudo_cmd=(sudo)
export DEBIAN_FRONTEND=noninteractive
"${sudo_cmd[@]}" apt-get update -qq
"${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
