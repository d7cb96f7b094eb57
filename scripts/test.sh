#!/usr/bin/env bash
# Set up .venv if needed, then run the whole test suite (slow tests included).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
.venv/bin/ruff check .
.venv/bin/ruff format --check .  # the formatter is enforced (one commit reformatted the tree)
.venv/bin/mypy  # the type checker on envs/ ([tool.mypy] in pyproject.toml)
exec .venv/bin/python -m pytest -q "$@"
