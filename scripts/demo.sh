#!/usr/bin/env bash
# Set up .venv if needed, then run the main job: fly on both plants, write plots and metrics to out/.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
.venv/bin/thermalsoar metrics
exec .venv/bin/thermalsoar fly --plant both --wind-mps 0 3 --episodes 2 --out out/fly "$@"
