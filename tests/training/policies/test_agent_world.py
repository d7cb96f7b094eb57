"""An agent flies in its own world (training/policies/agent_world.py) through every command.

The shipped agents name their plant, glider and formulation in their run configs; each
command must fly them there unless told otherwise, say in one line what a command-line
option changed, and print nothing for an option re-stated with the value it already has.
"""

from __future__ import annotations

import json
import shutil
from pathlib import Path

import pytest

from thermalsoar.envs.config import EnvConfig
from thermalsoar.envs.errors import ConfigError
from thermalsoar.training.cli import main
from thermalsoar.training.policies.agent_world import (
    agent_name,
    check_winds,
    parse_env_overrides,
    training_wind_range,
    world_options,
)

AGENTS = Path(__file__).resolve().parents[3] / "training" / "agents"
JSBSIM = str(AGENTS / "jsbsim_vulture" / "model.zip")
PAPER = str(AGENTS / "pointmass_paper" / "model.zip")
RESIDUAL = str(AGENTS / "search_residual" / "model.zip")


def test_the_agents_own_world_is_flown_without_options():
    lines: list[str] = []
    options = world_options(JSBSIM, say=lines.append)
    assert EnvConfig().replace(**options).plant == "jsbsim" and lines == []
    residual = EnvConfig().replace(**world_options(RESIDUAL, say=lines.append))
    assert (residual.glider, residual.dynamics, residual.alpha_limit_deg) == ("vulture", "air", 20.0) and lines == []


def test_restating_the_agents_plant_changes_nothing_and_says_nothing():
    """issue 23 item 2: `evaluate search_residual --plant pointmass` flew the nominal glider."""
    lines: list[str] = []
    same = world_options(RESIDUAL, plant="pointmass", overrides={"glider": "vulture"}, say=lines.append)
    assert EnvConfig().replace(**same) == EnvConfig().replace(**world_options(RESIDUAL, say=print))
    assert lines == []


def test_another_plant_keeps_the_sensor_and_says_what_it_cannot_keep():
    lines: list[str] = []
    config = EnvConfig().replace(**world_options(PAPER, plant="jsbsim", say=lines.append))
    assert (config.plant, config.glider, config.dynamics) == ("jsbsim", "vulture", None)
    assert config.observed_velocity == "ground"  # the sensor it was trained with, which JSBSim also has
    assert config.stability_penalty_per_s == 10.0 and config.start_shape == "square"  # the rest of its world
    (line,) = lines
    assert line.startswith("note: pointmass_paper flies with plant='jsbsim' (its own: 'pointmass')")
    assert "cannot keep its glider='nominal', dynamics='paper'" in line
    lines.clear()
    back = EnvConfig().replace(**world_options(JSBSIM, plant="pointmass", say=lines.append))
    assert (back.glider, back.dynamics, back.observed_velocity) == ("vulture", "air", "air")
    assert len(lines) == 1 and "cannot keep" not in lines[0]


def test_an_override_names_the_agents_own_value():
    lines: list[str] = []
    config = EnvConfig().replace(**world_options(PAPER, overrides={"bank_limit_deg": 40.0}, say=lines.append))
    assert config.bank_limit_deg == 40.0
    assert lines == ["note: pointmass_paper flies with bank_limit_deg=40.0 (its own: 50.0)"]
    with pytest.raises(ConfigError, match="wingspan"):
        world_options(PAPER, overrides={"wingspan": 3})


def test_names_tell_models_of_one_folder_apart(tmp_path):
    run = tmp_path / "myrun"
    run.mkdir()
    shutil.copy(AGENTS / "pointmass_air" / "config.yaml", run / "config.yaml")
    for name in ("model.zip", "best_model.zip"):
        (run / name).write_bytes(b"")
    assert agent_name(str(run / "model.zip")) == "myrun"
    assert agent_name(str(run / "best_model.zip")) == "myrun-best_model"
    assert agent_name("circling") == "circling"
    assert training_wind_range(PAPER) == (0.0, 6.5) and training_wind_range("circling") is None


def test_winds_are_checked_deduplicated_and_warned_about_once():
    lines: list[str] = []
    assert check_winds([3, 3.04], PAPER, say=lines.append) == [3.0, 3.04] and lines == []
    with pytest.raises(ConfigError, match=r"twice \(3 m/s"):
        check_winds([3.0, 3.0])
    with pytest.raises(ConfigError, match=r"\[-15, 15\] m/s"):
        check_winds([30.0])
    check_winds([1.0, 7.0, 8.0], PAPER, say=lines.append)
    assert lines == ["warning: pointmass_paper was trained in winds of 0-6.5 m/s; u = 7, 8 m/s lies outside that range"]


def test_env_overrides_are_yaml_and_bad_yaml_is_one_error():
    assert parse_env_overrides(["start_distance_m=[20,80]", "memory=4"]) == {"start_distance_m": (20, 80), "memory": 4}
    with pytest.raises(ConfigError, match="not a YAML value"):
        parse_env_overrides(["memory=[1"])


@pytest.mark.slow
def test_fly_and_replay_fly_a_jsbsim_agent_on_jsbsim(tmp_path, capsys):
    """issue 23 item 1: the JSBSim agent was flown on the point mass ("diverged", eta -0.01)."""
    out = tmp_path / "fly"
    assert (
        main(
            [
                "fly",
                "--agent",
                JSBSIM,
                "--wind-mps",
                "3",
                "--episodes",
                "1",
                "--episode-s",
                "20",
                "--no-view",
                "--out",
                str(out),
            ]
        )
        == 0
    )
    printed = capsys.readouterr().out
    assert "note:" not in printed  # nothing changed: nothing said
    summary = json.loads((out / "metrics_jsbsim.json").read_text())
    assert summary["plant"] == "jsbsim" and summary["episodes"][0]["termination"] == "time_limit"
    assert not (out / "metrics_pointmass.json").exists()
    assert (
        main(
            [
                "replay",
                "--agent",
                JSBSIM,
                "--wind-mps",
                "3",
                "--episode-s",
                "10",
                "--no-view",
                "--igc",
                str(tmp_path / "f.igc"),
            ]
        )
        == 0
    )
    printed = capsys.readouterr().out
    assert "jsbsim_vulture_jsbsim_u3" in printed and "ended early" not in printed


@pytest.mark.slow
def test_evaluate_restating_the_plant_keeps_the_vulture(tmp_path, capsys):
    out = tmp_path / "ev"
    assert (
        main(
            [
                "evaluate",
                RESIDUAL,
                "--plant",
                "pointmass",
                "--episodes",
                "1",
                "--winds",
                "3",
                "--workers",
                "1",
                "--no-figures",
                "--out",
                str(out),
            ]
        )
        == 0
    )
    assert "note:" not in capsys.readouterr().out
    result = json.loads((out / "evaluation.json").read_text())
    assert result["bounds"]["v_opt_mps"] == pytest.approx(0.774, abs=0.001)  # the vulture's, not the nominal's
    assert EnvConfig().replace(**result["env_options"]).glider == "vulture"


def test_env_overrides_read_scientific_notation_as_numbers():
    """YAML 1.1 leaves 1e-5 (no decimal point) a string; on the command line it is a number."""
    assert parse_env_overrides(["pointmass_tolerance=1e-5", "center_scale_m=5E1", "dynamics=air"]) == {
        "pointmass_tolerance": 1e-5,
        "center_scale_m": 50.0,
        "dynamics": "air",
    }
