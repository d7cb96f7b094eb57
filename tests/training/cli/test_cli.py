import json

from thermalsoar.training.cli import main


def test_metrics_prints_the_paper_bounds(capsys):
    assert main(["metrics", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert -0.78 <= out["v_base_mps"] <= -0.73
    assert 0.69 <= out["v_opt_mps"] <= 0.76
    assert 25.0 < out["best_circle"]["radius_m"] < 30.0


def test_metrics_rejects_bad_thermal_with_a_clear_error(capsys):
    assert main(["metrics", "--w-star-mps", "50"]) == 2
    assert "w_star_mps" in capsys.readouterr().err


def test_fly_writes_plots_and_metrics(tmp_path, capsys):
    out = tmp_path / "fly"
    assert main(["fly", "--wind-mps", "0", "3", "--episodes", "1", "--episode-s", "30", "--out", str(out)]) == 0
    summary = json.loads((out / "metrics_pointmass.json").read_text())
    assert set(summary["per_wind"]) == {"0.0", "3.0"}
    assert len(summary["episodes"]) == 2
    assert summary["episodes"][0]["duration_s"] == 30.0
    assert (out / "trajectory_pointmass_u3.0.png").stat().st_size > 10_000
    assert (out / "metrics_pointmass.csv").read_text().count("\n") == 3


def test_no_command_prints_help(capsys):
    assert main([]) == 2
    assert "fly" in capsys.readouterr().out


def test_a_paper_formulation_agent_flies_on_jsbsim_too(tmp_path, capsys):
    """An agent trained on the point-mass "paper" formulation names its dynamics in its
    config; flown or evaluated on JSBSim (one aircraft, 6-DOF physics) that option falls
    back instead of failing."""
    from thermalsoar.envs.config import EnvConfig, options_on_plant

    moved = options_on_plant({"plant": "pointmass", "dynamics": "paper", "glider": "nominal", "memory": 4}, "jsbsim")
    assert EnvConfig().replace(**moved).plant == "jsbsim" and moved["memory"] == 4
    assert options_on_plant({"plant": "jsbsim", "glider": "vulture"}, "pointmass")["glider"] == "vulture"
    from pathlib import Path

    agent = str(Path(__file__).resolve().parents[3] / "training" / "agents" / "pointmass_paper" / "model.zip")
    assert (
        main(
            [
                "fly",
                "--agent",
                agent,
                "--plant",
                "jsbsim",
                "--wind-mps",
                "3",
                "--episodes",
                "1",
                "--episode-s",
                "30",
                "--out",
                str(tmp_path),
            ]
        )
        == 0
    )
    assert (tmp_path / "metrics_jsbsim.json").is_file()
