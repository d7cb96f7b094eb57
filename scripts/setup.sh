#!/usr/bin/env bash
# Create or update the project's virtual environment in .venv (idempotent).
# torch is pinned and installed first so pip never pulls a CUDA build.
set -euo pipefail
cd "$(dirname "$0")/.."
PY=${PYTHON:-python3}
if [ ! -x .venv/bin/python ]; then
  "$PY" -m venv .venv
fi
# Debian's chromium, the browser the viewer's tests drive (tests/training/analysis/test_view.py, through
# playwright, which is never let download one): only where it is missing and apt-get can install it.
if ! command -v chromium >/dev/null 2>&1 && command -v apt-get >/dev/null 2>&1 && [ "$(id -u)" = 0 ]; then
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq >/dev/null
  apt-get install -y -qq chromium >/dev/null
fi
# quiet pip: no root-user or new-version notices, warnings only when something is wrong
export PIP_ROOT_USER_ACTION=ignore PIP_DISABLE_PIP_VERSION_CHECK=1 PIP_NO_WARN_SCRIPT_LOCATION=1
stamp=.venv/.thermalsoar-setup
want=$(cat pyproject.toml scripts/setup.sh | sha256sum | cut -d' ' -f1)
if [ "$(cat "$stamp" 2>/dev/null || true)" != "$want" ]; then
  .venv/bin/python -m pip install --quiet --upgrade pip
  .venv/bin/python -m pip install --quiet "torch==2.13.0"
  # setuptools warns on every editable install that a folder named like the package may shadow it
  # (this layout maps the package onto the repository root on purpose): not a fault, so not shown
  PYTHONWARNINGS="ignore:Editable installation" .venv/bin/python -m pip install --quiet -e ".[dev,experiments]"
  # MAVProxy, the router of the interop test (tests/hil/test_mavproxy.py), without its
  # declared dependencies: they are its GUI modules' (vtk, opencv, wx: about 250 MB),
  # which a daemon router does not load; pymavlink is already here.
  .venv/bin/python -m pip install --quiet --no-deps "MAVProxy==1.8.75" "pyserial>=3.5"
  # plotly.js's gl3d partial bundle (scatter and scatter3d, all the viewer draws) from the npm
  # registry, for the viewer's pages: 0.74 MB of page instead of 1.96 MB with plotly's full
  # bundle, and less than half the script to start (training/view_page.py); without npm the
  # pages carry the full bundle from the plotly package
  if command -v npm >/dev/null 2>&1; then
    tmp=$(mktemp -d)
    if (cd "$tmp" && npm pack --silent "plotly.js-gl3d-dist-min@4.1.1" >/dev/null 2>&1 \
        && tar -xzf plotly.js-gl3d-dist-min-4.1.1.tgz package/plotly-gl3d.min.js package/LICENSE); then
      mkdir -p .venv/share/thermalsoar
      cp "$tmp/package/plotly-gl3d.min.js" .venv/share/thermalsoar/plotly-gl3d.min.js
      cp "$tmp/package/LICENSE" .venv/share/thermalsoar/plotly-gl3d.LICENSE
    else
      echo "setup: plotly.js-gl3d-dist-min not fetched from npm: viewer pages carry plotly's full bundle"
    fi
    rm -rf "$tmp"
  fi
  echo "$want" > "$stamp"
  echo "setup: .venv installed ($(.venv/bin/python --version), thermalsoar $(.venv/bin/python -c \
    'import importlib.metadata as m; print(m.version("thermalsoar"))'))"
fi
