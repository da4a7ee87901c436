#!/usr/bin/env bash
# The main job: installs the dependencies, builds hemo-solve alone (Release) and runs the main case, the carotid
# stenosis over one cardiac cycle with two-way compliant walls (LBM + calibrated Windkessel + compliant_wall;
# docs/compliance.md). Outputs go to out/<case name>/. Another case: scripts/run-main.sh cases/<name>.json
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/install-deps.sh
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release
cmake --build build --target hemo-solve -j"$(nproc)"
case_file="${1:-cases/carotid_stenosis_compliant.json}"
./build/apps/hemo-solve "$case_file" --force --threads "${HEMO_THREADS:-$(nproc)}"
