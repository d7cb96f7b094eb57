#!/usr/bin/env bash
# Set up .venv if needed, then run the main job: v_base / v_opt, then the shipped agent
# and the circling baseline flown on both plants; plots and metrics go to out/.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
.venv/bin/thermalsoar metrics
for agent in training/agents/*/model.zip; do
  name=$(basename "$(dirname "$agent")")
  .venv/bin/thermalsoar fly --agent "$agent" --plant both --wind-mps 0 3 5 --episodes 2 --out "out/fly/$name"
done
.venv/bin/thermalsoar fly --agent circling --plant both --wind-mps 0 3 5 --episodes 2 --out out/fly/circling
.venv/bin/thermalsoar compare --wind-mps 3 --out out/compare
echo "main job done: see out/fly/*/ and out/compare/"
