#!/usr/bin/env bash
# The main job: installs, builds (Release) and runs the main case (the carotid stenosis, one cardiac cycle of LBM +
# Windkessel; the SPH-coupled variant is cases/carotid_stenosis_calibrated.json, see the README). Outputs go to
# out/<case name>/.
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/build.sh
case_file="${1:-cases/carotid_stenosis.json}"
./build/apps/hemo-solve "$case_file" --force --threads "${HEMO_THREADS:-$(nproc)}"
