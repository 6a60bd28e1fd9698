#!/usr/bin/env bash
# Installs the Debian packages HarnessTwin builds against (LIBRARY_NOTES.md), only those missing.
# Used by the README commands and .ci/run. Runs apt-get as root, or through sudo otherwise.
set -euo pipefail

packages=(
  build-essential cmake ninja-build pkg-config
  liburdfdom-dev libtinyxml-dev libassimp-dev libfcl-dev liboctomap-dev
  libbullet-dev libbullet-extras-dev libeigen3-dev libpcl-dev libcgal-dev libembree-dev
  libnanoflann-dev libtbb-dev libyaml-cpp-dev libcli11-dev nlohmann-json3-dev libspdlog-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  # check_urdf (a test loads the exported twin URDF with ROS's own checker) and headless Chromium
  # (a test renders the interference report page).
  liburdfdom-tools chromium
  # The sanitizer job and the fuzz targets (scripts/test-sanitizers.sh, fuzz/): clang 14, its
  # sanitizer and libFuzzer runtimes, llvm-symbolizer for readable reports.
  clang-14 libclang-rt-14-dev llvm-14
)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages present"
  exit 0
fi

sudo_cmd=()
if [ "$(id -u)" -ne 0 ]; then sudo_cmd=(sudo); fi
echo "install-deps: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
"${sudo_cmd[@]}" apt-get update -q
"${sudo_cmd[@]}" apt-get install -y -q --no-install-recommends "${missing[@]}"
