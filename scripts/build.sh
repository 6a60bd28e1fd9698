#!/usr/bin/env bash
# Configures and builds HarnessTwin in Release with Ninja into ./build (or $TWIN_BUILD_DIR).
set -euo pipefail
cd "$(dirname "$0")/.."
build_dir=${TWIN_BUILD_DIR:-build}
cmake -S . -B "$build_dir" -G Ninja -DCMAKE_BUILD_TYPE=Release "$@"
cmake --build "$build_dir" --parallel "$(nproc)"
