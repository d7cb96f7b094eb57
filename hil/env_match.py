"""Flying the same agent in the env and over MAVLink, like for like.

A comparison of the climb in the env with the climb through SITL + bridge means only
something when both fly the same aircraft in the same air from the same state. Three
things made ``scripts/bench_mavlink.py`` compare different flights:

* the SITL vehicle was started with its own defaults, not the agent's env: a point-mass
  agent trained in the "paper" formulation (ground-relative bank and AoA) flew an "air"
  point mass, started at -5 deg of flight path where its env starts at +5, and a vulture
  agent flew the nominal glider;
* a policy flown on the other plant (a JSBSim agent on the point mass) commands a
  wind-axis bank in the env but an Euler roll through the bridge, which follows the
  agent's own plant;
* the env started at the SITL's start, while the bridge takes over a moment later, when
  the glider has moved on (its flight path swinging after the start) and the thermal has
  drifted.

:func:`sitl_arguments` gives the SITL the env's aircraft, formulation, thermal, wind
profile and start; :func:`env_start` is the env's start in the SITL's state at the frame
the bridge made its first decision on (its command acts from the next frame), placed the
same way relative to the thermal's centre. What cannot be
matched (a thermal field, a wind profile's reference height) is refused by name.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from typing import Any

from thermalsoar.envs.atmosphere import Atmosphere
from thermalsoar.envs.config import EnvConfig
from thermalsoar.envs.errors import ConfigError
from thermalsoar.envs.units import rad_to_deg

#: EnvConfig options the SITL vehicle's command line has, and its flag for each
_SITL_FLAGS = {
    "w_star_mps": "--w-star-mps",
    "z_star_m": "--z-star-m",
    "lean_m_per_m": "--lean-m-per-m",
    "gust_std_mps": "--gust-std-mps",
    "thermal_drift": "--thermal-drift",
    "wind_profile": "--wind-profile",
    "start_height_m": "--start-height-m",
    "start_airspeed_mps": "--airspeed-mps",
    "start_flight_path_deg": "--flight-path-deg",
    "start_alpha_deg": "--fallback-alpha-deg",
}
#: options that change the air or the aircraft and that the SITL cannot take: refused
#: unless at their defaults
_UNMATCHED = (
    "thermals",
    "drift_speed_mps",
    "wind_ref_height_m",
    "wind_profile_exponent",
    "roughness_length_m",
    "plant_options",
)


def sitl_arguments(config: EnvConfig) -> list[str]:
    """``thermalsoar sitl`` options that fly the env of ``config`` (plant, glider,
    formulation, thermal, wind profile, start); ConfigError for what it cannot match."""
    default = EnvConfig(plant=config.plant)
    unmatched = [n for n in _UNMATCHED if getattr(config, n) != getattr(default, n)]
    if unmatched:
        raise ConfigError(f"the SITL vehicle cannot fly env options {unmatched} as the env does")
    args = ["--plant", config.plant]
    if config.plant == "pointmass":
        args += ["--glider", config.glider, "--dynamics", str(config.dynamics)]
    for name, flag in _SITL_FLAGS.items():
        args += [flag, str(getattr(config, name))]
    return args


def env_start(config: EnvConfig, wind_mps: float, row: Mapping[str, Any]) -> dict[str, float]:
    """The env's reset ``start`` for the SITL's state ``row`` (a row of its state log, at
    the bridge's first decision), at the same place relative to the thermal's centre
    (the env's thermal is at its t = 0 position, the SITL's has drifted for ``time_s``)."""
    t, height = float(row["time_s"]), float(row["height_m"])
    atmosphere = Atmosphere(config.thermal(), wind_mps)
    cn_sitl, ce_sitl = atmosphere.centre_ne_m(height, t)
    cn_env, ce_env = atmosphere.centre_ne_m(height, 0.0)
    return {
        "north_m": float(row["north_m"]) - cn_sitl + cn_env,
        "east_m": float(row["east_m"]) - ce_sitl + ce_env,
        "height_m": height,
        "heading_rad": float(row["heading_rad"]) % (2.0 * math.pi),
        "airspeed_mps": float(row["airspeed_mps"]),
        "flight_path_rad": float(row["gamma_rad"]),
    }


def describe_start(start: Mapping[str, float]) -> str:
    return (
        f"north {start['north_m']:.1f} m, east {start['east_m']:.1f} m, height {start['height_m']:.1f} m, "
        f"course {rad_to_deg(start['heading_rad']):.0f} deg, airspeed {start['airspeed_mps']:.1f} m/s, "
        f"flight path {rad_to_deg(start['flight_path_rad']):+.1f} deg"
    )
