"""The plant comparison report: JSBSim and the point-mass "air" and "paper" formulations."""

from __future__ import annotations

import argparse
import json
import math
from pathlib import Path

import pytest

from thermalsoar.envs.atmosphere import Atmosphere, ThermalConfig
from thermalsoar.envs.errors import ConfigError
from thermalsoar.envs.plant import InitialCondition
from thermalsoar.training.analysis.compare import compare_plants
from thermalsoar.training.cli.compare import add_parser


def test_report_for_a_fixed_command_sequence(tmp_path: Path) -> None:
    commands = [(0.0, 0.0, math.radians(8.0)), (5.0, math.radians(30.0), math.radians(12.0))]
    ic = InitialCondition(east_m=-25.0, airspeed_mps=12.0, alpha_rad=math.radians(8.0))
    report = compare_plants(
        commands, tmp_path, ic, Atmosphere(ThermalConfig(), wind_mps=1.0), duration_s=30.0, plants=("air", "jsbsim")
    )
    for name in ("report.json", "report.md", "trajectories.png"):
        assert (tmp_path / name).stat().st_size > 100
    on_disk = json.loads((tmp_path / "report.json").read_text())
    assert set(on_disk["summaries"]) == {"pointmass-air", "jsbsim"}
    pm, js = report["summaries"]["pointmass-air"], report["summaries"]["jsbsim"]
    assert pm["ended_by"] == js["ended_by"] == "time_limit"
    # both circle at similar radius and airspeed: the same glider, the same commands
    assert js["mean_circling_radius_m"] == pytest.approx(pm["mean_circling_radius_m"], rel=0.3)
    assert js["mean_airspeed_mps"] == pytest.approx(pm["mean_airspeed_mps"], rel=0.15)
    assert report["difference"]["mean_airspeed_mps"] == pytest.approx(js["mean_airspeed_mps"] - pm["mean_airspeed_mps"])
    assert len(on_disk["trajectories"]["jsbsim"]) == 31
    assert "| mean_climb_mps |" in (tmp_path / "report.md").read_text()


def test_callable_policy_and_cli(tmp_path: Path, capsys) -> None:
    parser = argparse.ArgumentParser()
    add_parser(parser.add_subparsers())
    args = parser.parse_args(
        [
            "compare",
            "--wind-mps",
            "2",
            "--bank-deg",
            "30",
            "--alpha-deg",
            "12",
            "--duration-s",
            "20",
            "--out",
            str(tmp_path),
            "--seed",
            "1",
        ]
    )
    assert args.func(args) == 0
    assert "jsbsim" in capsys.readouterr().out
    assert (tmp_path / "report.json").exists()
    report = compare_plants(lambda s: (math.radians(20.0), math.radians(10.0)), tmp_path / "b", duration_s=5.0)
    assert report["summaries"]["jsbsim"]["duration_s"] == pytest.approx(5.0)
    with pytest.raises(ConfigError, match="duration_s"):
        compare_plants([(0.0, 0.0, 0.1)], tmp_path, duration_s=0.0)


def test_policy_through_the_env_on_every_plant_from_one_start(tmp_path: Path) -> None:
    from thermalsoar.training.analysis.compare import compare_policy

    report = compare_policy("circling", tmp_path, wind_mps=3.0, duration_s=20.0, seed=3)
    assert set(report["summaries"]) == {"jsbsim", "pointmass-air", "pointmass-paper"}
    pm, js = report["summaries"]["pointmass-air"], report["summaries"]["jsbsim"]
    assert pm["duration_s"] == pytest.approx(20.0) and js["duration_s"] == pytest.approx(20.0)
    first = report["starts"]
    # the same seed gives every plant the same start, the same air-relative velocity included
    for name in ("jsbsim", "pointmass-paper"):
        for key in ("north_m", "east_m", "airspeed_mps", "heading_rad", "flight_path_rad"):
            assert first[name][key] == pytest.approx(first["pointmass-air"][key], abs=1e-3), (name, key)
    assert report["wind_mps"] == 3.0
    assert (tmp_path / "trajectories.png").exists()


def test_three_way_cli_report_and_figure_have_every_plant(tmp_path: Path, capsys, monkeypatch) -> None:
    from thermalsoar.training.evaluation import plots

    figures = []
    monkeypatch.setattr(plots.plt, "close", figures.append)  # keep the figure to read its legends
    parser = argparse.ArgumentParser()
    add_parser(parser.add_subparsers())
    args = parser.parse_args(["compare", "--wind-mps", "3", "--duration-s", "20", "--out", str(tmp_path)])
    assert args.plants == ["jsbsim", "air", "paper"]
    assert args.func(args) == 0
    printed = capsys.readouterr().out
    labels = ("jsbsim", "pointmass-air", "pointmass-paper")
    report = json.loads((tmp_path / "report.json").read_text())
    assert list(report["summaries"]) == list(labels) and report["reference"] == "jsbsim"
    assert set(report["differences"]) == {"pointmass-air - jsbsim", "pointmass-paper - jsbsim"}
    md = (tmp_path / "report.md").read_text()
    for name in labels:
        assert name in printed and name in md
        s = report["summaries"][name]
        assert {"mean_climb_mps", "mean_aero_alpha_deg", "time_in_thermal_frac", "ended_by"} <= set(s)
        assert len(report["series"][name]["aero_alpha_deg"]) == len(report["series"][name]["alpha_cmd_deg"]) == 21
    (fig,) = figures
    legend_text = {t.get_text() for ax in fig.axes if ax.get_legend() for t in ax.get_legend().get_texts()}
    assert set(labels) <= legend_text and "pointmass-paper: wing" in legend_text
    assert any("AoA" in ax.get_title() for ax in fig.axes) and any("bank" in ax.get_title() for ax in fig.axes)


def test_paper_wing_meets_another_aoa_than_commanded_in_wind(tmp_path: Path) -> None:
    """A constant-command circle at u = 3: the "air" wing meets the commanded AoA at
    every sample; the "paper" one (AoA set about the ground velocity) does not."""
    bank, alpha = math.radians(30.0), math.radians(12.0)
    ic = InitialCondition(east_m=-25.0, airspeed_mps=12.0, bank_rad=bank, alpha_rad=alpha)
    report = compare_plants(
        [(0.0, bank, alpha)],
        tmp_path,
        ic,
        Atmosphere(ThermalConfig(), wind_mps=3.0),
        duration_s=20.0,
        settle_s=0.0,
        plants=["air", "paper"],
    )
    air, paper = report["series"]["pointmass-air"], report["series"]["pointmass-paper"]
    assert air["aero_alpha_deg"] == pytest.approx(air["alpha_cmd_deg"], abs=1e-9)
    # (the paper's model may end early: at constant commands it is unstable into the wind)
    assert len(air["alpha_cmd_deg"]) == 21 and len(paper["aero_alpha_deg"]) == len(paper["alpha_cmd_deg"]) >= 5
    assert paper["alpha_cmd_deg"] == pytest.approx([12.0] * len(paper["alpha_cmd_deg"]))
    assert max(abs(a - 12.0) for a in paper["aero_alpha_deg"]) > 2.0
    s = report["summaries"]
    assert s["pointmass-air"]["mean_aero_alpha_deg"] == pytest.approx(12.0, abs=1e-9)
    assert abs(s["pointmass-paper"]["mean_aero_alpha_deg"] - 12.0) > 1.0
    # one physical start: the same air-relative velocity, so the same airspeed at t = 0
    assert report["starts"]["pointmass-paper"]["airspeed_mps"] == pytest.approx(12.0, abs=1e-9)


def test_equivalent_start_of_the_paper_formulation_is_the_ground_velocity() -> None:
    from thermalsoar.training.analysis.compare import equivalent_initial

    atm = Atmosphere(ThermalConfig(), wind_mps=3.0)
    far = InitialCondition(north_m=2000.0, airspeed_mps=12.0, flight_path_rad=0.0, heading_rad=0.0)
    assert equivalent_initial(far, atm, "air") == far and equivalent_initial(far, atm, None) == far
    tail = equivalent_initial(far, atm, "paper")  # out of the thermal: the tailwind only
    assert tail.airspeed_mps == pytest.approx(15.0) and tail.heading_rad == pytest.approx(0.0)
    cross = equivalent_initial(
        InitialCondition(north_m=2000.0, airspeed_mps=4.0, flight_path_rad=0.0, heading_rad=math.pi / 2), atm, "paper"
    )
    assert cross.airspeed_mps == pytest.approx(5.0) and cross.heading_rad == pytest.approx(math.atan2(4.0, 3.0))
    centre = equivalent_initial(InitialCondition(airspeed_mps=12.0, flight_path_rad=0.0), atm, "paper")
    w = float(atm.core_updraft_mps(500.0))
    assert math.sin(centre.flight_path_rad) * centre.airspeed_mps == pytest.approx(w)  # the updraft lifts it
    with pytest.raises(ConfigError, match="plants"):
        compare_plants([(0.0, 0.0, 0.1)], "unused", plants=["pointmass"])
