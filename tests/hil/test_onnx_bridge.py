"""The bridge flies an exported ONNX policy against the SITL vehicle, without torch."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from thermalsoar.hil.flightlog import decision_arrays, read_log
from thermalsoar.hil.policy import load_agent, replay_actions
from thermalsoar.training.policies.export import export_onnx

from .conftest import finish, start_sitl

pytestmark = pytest.mark.slow
AGENT = Path(__file__).resolve().parents[2] / "training" / "agents" / "pointmass_air" / "model.zip"
#: runs the bridge's own entry point, then says whether torch was ever imported
BRIDGE = (
    "import sys\n"
    "from thermalsoar.hil.bridge_cli import main\n"
    "rc = main(sys.argv[1:])\n"
    "print('torch imported:', 'torch' in sys.modules, 'sb3 imported:', 'stable_baselines3' in sys.modules)\n"
    "sys.exit(rc)\n"
)


def test_bridge_flies_an_onnx_policy_without_torch(port, tmp_path):
    policy_file = tmp_path / "pointmass_air.onnx"
    export_onnx(AGENT, policy_file)
    vehicle = "--plant pointmass --speedup 5 --duration-s 30 --start-north-m -30 --start-east-m -25 --heading-deg 0"
    sitl = start_sitl(port, tmp_path / "sitl.csv", *vehicle.split(), "--wind-mps", "2")
    link = ["--connect", f"udpout:127.0.0.1:{port}", "--log-dir", str(tmp_path / "logs"), "--connect-timeout-s", "20"]
    flight = ["--agent", str(policy_file), "--allow-mode-switch", "--time-scale", "5", "--duration-s", "15"]
    bridge = subprocess.Popen(
        [sys.executable, "-c", BRIDGE, *link, *flight], stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True
    )
    out = finish(bridge, 60)
    finish(sitl, 30)
    assert bridge.returncode == 0, out
    assert "flying ONNX PPO policy pointmass_air.onnx" in out, out
    assert "torch imported: False sb3 imported: False" in out, out
    d = decision_arrays(read_log(sorted((tmp_path / "logs").glob("bridge-*.csv"))[-1]))
    assert len(d["obs"]) >= 10, out
    # every action it sent is the torch model's on the logged observation
    torch_policy, _, _ = load_agent(str(AGENT))
    np.testing.assert_allclose(replay_actions(torch_policy, d["obs"], d["prev_commands"]), d["action"], atol=1e-5)
    assert np.abs(d["action"]).max() > 0.1  # it flew, not held still
