"""The same agent, wind and start climb the same in the env and through SITL + bridge
(``scripts/bench_mavlink.py``), because both fly the same flight: the SITL gets the
agent's env, the env starts from the vehicle's state when the bridge took over."""

from __future__ import annotations

import math
import re
import subprocess
import sys
from pathlib import Path

import pytest

from thermalsoar.envs.atmosphere import Atmosphere
from thermalsoar.envs.config import EnvConfig
from thermalsoar.envs.errors import ConfigError
from thermalsoar.hil.env_match import env_start, sitl_arguments

from .conftest import SPEEDUP

ROOT = Path(__file__).resolve().parents[2]
#: the climb rates differ by the link's noise only: the bridge decides on telemetry up to
#: a frame old and holds pitch, not AoA, between its commands (60 s: 0.000-0.002 m/s
#: measured for this case, 0.004-0.023 for the point-mass agent)
LINK_NOISE_MPS = 0.1


def option(args: list[str], flag: str) -> str:
    return args[args.index(flag) + 1]


def test_the_sitl_flies_the_agents_env():
    paper = EnvConfig(
        plant="pointmass", dynamics="paper", start_flight_path_deg=5.0, w_star_mps=4.0, thermal_drift="anchored"
    )
    args = sitl_arguments(paper)
    assert (
        option(args, "--dynamics"),
        option(args, "--flight-path-deg"),
        option(args, "--w-star-mps"),
        option(args, "--thermal-drift"),
        option(args, "--glider"),
    ) == ("paper", "5.0", "4.0", "anchored", "nominal")
    vulture = sitl_arguments(EnvConfig(plant="pointmass", glider="vulture", dynamics="air"))
    assert (option(vulture, "--glider"), option(vulture, "--dynamics")) == ("vulture", "air")
    assert "--dynamics" not in sitl_arguments(EnvConfig(plant="jsbsim"))
    with pytest.raises(ConfigError, match="thermals"):
        sitl_arguments(EnvConfig(thermals="field"))


def test_the_env_starts_where_the_bridge_took_over_relative_to_the_drifted_thermal():
    config = EnvConfig(plant="pointmass", dynamics="air")
    row = {
        "time_s": "10.0",
        "north_m": "-10.0",
        "east_m": "-25.0",
        "height_m": "510.0",
        "heading_rad": "-0.5",
        "airspeed_mps": "14.0",
        "gamma_rad": "-0.1",
    }
    start = env_start(config, 2.0, row)
    atmosphere = Atmosphere(config.thermal(), 2.0)
    sitl_centre = atmosphere.centre_ne_m(510.0, 10.0)
    env_centre = atmosphere.centre_ne_m(510.0, 0.0)
    assert sitl_centre[0] - env_centre[0] == pytest.approx(20.0, rel=0.05)  # drifted 10 s at 2 m/s
    assert (start["north_m"] - env_centre[0], start["east_m"] - env_centre[1]) == pytest.approx(
        (-10.0 - sitl_centre[0], -25.0 - sitl_centre[1])
    )
    assert start["heading_rad"] == pytest.approx(2.0 * math.pi - 0.5)
    assert (start["height_m"], start["airspeed_mps"], start["flight_path_rad"]) == (510.0, 14.0, -0.1)


@pytest.mark.slow
def test_a_shipped_agent_climbs_the_same_in_the_env_and_over_mavlink():
    """The shipped JSBSim agent on the point-mass vulture, the case the benchmark got most
    wrong (env -1.2 m/s, MAVLink +0.6: the env flew it from the SITL's start, not from the
    state the bridge took over in)."""
    agent = ROOT / "training" / "agents" / "jsbsim_vulture" / "model.zip"
    run = subprocess.run(
        [
            sys.executable,
            str(ROOT / "scripts" / "bench_mavlink.py"),
            "--agent",
            str(agent),
            "--plant",
            "pointmass",
            "--heading-deg",
            "90",
            "--duration-s",
            "60",
            "--speedup",
            SPEEDUP,
        ],
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert run.returncode == 0, run.stderr
    climbs = re.search(r"climb over MAVLink: ([-+.\d]+) m/s; same controller in the env: ([-+.\d]+) m/s", run.stdout)
    assert climbs, run.stdout
    mavlink_climb, env_climb = (float(x) for x in climbs.groups())
    assert mavlink_climb > 0.2, run.stdout  # it climbs in the thermal
    assert abs(mavlink_climb - env_climb) < LINK_NOISE_MPS, run.stdout
    assert "0 frames clipped at the vehicle" in run.stdout
