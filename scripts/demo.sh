#!/usr/bin/env bash
# Installs what is missing, builds, and runs the main job on the embedded demo cell: the virtual
# laser scanner scans scenarios/demo/cell.yaml into out/demo (PTX scans, ground truth, a cell for
# the pipeline), then `twin info` describes the scanned cell. The fit, segmentation, reconstruction
# and interference stages join this job (`twin demo`) as they land.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
scripts/build.sh
build_dir=${TWIN_BUILD_DIR:-build}
"$build_dir"/bin/twin synth scenarios/demo/cell.yaml --out out/demo
"$build_dir"/bin/twin info out/demo/cell.yaml
