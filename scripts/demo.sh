#!/usr/bin/env bash
# Installs what is missing, builds, and runs the main job on the embedded demo cell: `twin demo`
# scans scenarios/demo/cell.yaml with the virtual laser scanner, builds the twin from those scans
# (fit, segmentation, harness reconstruction, export, rope calibration), checks the taught program
# for interference and scores the twin against the scanner's truth, all into out/demo. It prints
# the path of the report (out/demo/check/report.html) and a three-line summary.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
scripts/build.sh
build_dir=${TWIN_BUILD_DIR:-build}
"$build_dir"/bin/twin demo --out out/demo
