"""The point-mass vs JSBSim comparison report."""

from __future__ import annotations

import argparse
import json
import math
from pathlib import Path

import pytest

from thermalsoar.envs.atmosphere import Atmosphere, ThermalConfig
from thermalsoar.envs.errors import ConfigError
from thermalsoar.envs.plant import InitialCondition
from thermalsoar.training.compare import add_parser, compare_plants


def test_report_for_a_fixed_command_sequence(tmp_path: Path) -> None:
    commands = [(0.0, 0.0, math.radians(8.0)), (5.0, math.radians(30.0), math.radians(12.0))]
    ic = InitialCondition(east_m=-25.0, airspeed_mps=12.0, alpha_rad=math.radians(8.0))
    report = compare_plants(commands, tmp_path, ic, Atmosphere(ThermalConfig(), wind_mps=1.0),
                            duration_s=30.0)
    for name in ("report.json", "report.md", "trajectories.png"):
        assert (tmp_path / name).stat().st_size > 100
    on_disk = json.loads((tmp_path / "report.json").read_text())
    assert set(on_disk["summaries"]) == {"pointmass", "jsbsim"}
    pm, js = report["summaries"]["pointmass"], report["summaries"]["jsbsim"]
    assert pm["ended_by"] == js["ended_by"] == "duration"
    # both circle at similar radius and airspeed: the same glider, the same commands
    assert js["mean_circling_radius_m"] == pytest.approx(pm["mean_circling_radius_m"], rel=0.3)
    assert js["mean_airspeed_mps"] == pytest.approx(pm["mean_airspeed_mps"], rel=0.15)
    assert report["difference"]["mean_airspeed_mps"] == pytest.approx(
        js["mean_airspeed_mps"] - pm["mean_airspeed_mps"])
    assert len(on_disk["trajectories"]["jsbsim"]) == 31
    assert "| mean_climb_mps |" in (tmp_path / "report.md").read_text()


def test_callable_policy_and_cli(tmp_path: Path, capsys) -> None:
    parser = argparse.ArgumentParser()
    add_parser(parser.add_subparsers())
    args = parser.parse_args(["compare", "--wind-mps", "2", "--bank-deg", "30", "--alpha-deg",
                              "12", "--duration-s", "20", "--out", str(tmp_path), "--seed", "1"])
    assert args.func(args) == 0
    assert "jsbsim" in capsys.readouterr().out
    assert (tmp_path / "report.json").exists()
    report = compare_plants(lambda s: (math.radians(20.0), math.radians(10.0)), tmp_path / "b",
                            duration_s=5.0)
    assert report["summaries"]["jsbsim"]["duration_s"] == pytest.approx(5.0)
    with pytest.raises(ConfigError, match="duration_s"):
        compare_plants([(0.0, 0.0, 0.1)], tmp_path, duration_s=0.0)


def test_policy_through_the_env_on_both_plants(tmp_path: Path) -> None:
    from thermalsoar.training.compare import compare_policy

    report = compare_policy("circling", tmp_path, wind_mps=3.0, duration_s=20.0, seed=3)
    pm, js = report["summaries"]["pointmass"], report["summaries"]["jsbsim"]
    assert pm["duration_s"] == pytest.approx(20.0) and js["duration_s"] == pytest.approx(20.0)
    first = {n: report["trajectories"][n][0] for n in ("pointmass", "jsbsim")}
    # the same seed gives both plants the same start
    assert first["jsbsim"]["north_m"] == pytest.approx(first["pointmass"]["north_m"], abs=0.5)
    assert first["jsbsim"]["east_m"] == pytest.approx(first["pointmass"]["east_m"], abs=0.5)
    assert report["wind_mps"] == 3.0
    assert (tmp_path / "trajectories.png").exists()
