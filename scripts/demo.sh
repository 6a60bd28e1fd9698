#!/usr/bin/env bash
# Installs what is missing, builds, and runs the main job on the embedded demo cell.
# Until the whole pipeline (`twin demo`) exists, the main job describes the demo robot.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
scripts/build.sh
build_dir=${TWIN_BUILD_DIR:-build}
"$build_dir"/bin/twin info assets/robots/ht_r6/ht_r6.urdf
