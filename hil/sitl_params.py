"""The SITL vehicle's parameters: facts about the simulation and ArduPlane's tunables.

What a ground station or the bridge can read (PARAM_REQUEST_READ / _LIST) and set
(PARAM_SET): SYSID_THISMAV, SIM_SPEEDUP (the speed-up, as ArduPilot's SITL publishes it,
so a companion can check its own time scale), the wind and thermal of the run
(read-only), FBWA_AOA_DEG (the AoA held with no target) and ArduPlane's attitude limits
ROLL_LIMIT_DEG, PTCH_LIM_MAX_DEG, PTCH_LIM_MIN_DEG in degrees (or, presenting itself as
ArduPlane 4.4 and older, LIM_ROLL_CD, LIM_PITCH_MAX, LIM_PITCH_MIN in centidegrees),
writable within their documented ranges (:mod:`thermalsoar.hil.limits`).
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from thermalsoar.envs.atmosphere import Atmosphere
from thermalsoar.envs.errors import ConfigError
from thermalsoar.envs.units import deg_to_rad, rad_to_cdeg
from thermalsoar.hil import ardupilot as ap
from thermalsoar.hil.limits import LEGACY_LIMIT_PARAMS, LIMIT_PARAMS, PARAM_RANGES, AttitudeLimits
from thermalsoar.hil.params import Param, ParamTable

if TYPE_CHECKING:
    from thermalsoar.hil.sitl import SitlOptions

#: SitlOptions fields holding the limits, in the order of LIMIT_PARAMS
LIMIT_OPTIONS = ("roll_limit_deg", "pitch_max_deg", "pitch_min_deg")


def check_limit_options(options: SitlOptions) -> None:
    """ConfigError naming the option when a limit is outside ArduPlane's documented range."""
    for name, param in zip(LIMIT_OPTIONS, LIMIT_PARAMS):
        low, high = PARAM_RANGES[param]
        value = getattr(options, name)
        if not (low <= value <= high):
            raise ConfigError(f"{name} must be in [{low:g}, {high:g}] (ArduPlane's {param}), got {value}")


def limit_names(options: SitlOptions) -> tuple[str, ...]:
    return LEGACY_LIMIT_PARAMS if options.legacy_limit_params else LIMIT_PARAMS


def vehicle_params(options: SitlOptions, atmosphere: Atmosphere) -> ParamTable:
    """The vehicle's parameter table, in ArduPilot's units."""
    degrees = [float(getattr(options, n)) for n in LIMIT_OPTIONS]
    values = [float(rad_to_cdeg(deg_to_rad(d))) for d in degrees] if options.legacy_limit_params else degrees
    limits = [
        Param(n, v, writable=True, low=PARAM_RANGES[n][0], high=PARAM_RANGES[n][1])
        for n, v in zip(limit_names(options), values)
    ]
    return ParamTable(
        [
            Param("SYSID_THISMAV", float(options.sysid)),
            Param("SIM_SPEEDUP", float(options.speedup)),
            Param("SIM_WIND_SPD", float(atmosphere.mean_wind_mps)),
            Param("SIM_WIND_DIR", ap.wind_from_direction_deg(atmosphere.mean_wind_mps, 0.0)),
            Param("THML_W_STAR", float(atmosphere.config.w_star_mps)),
            Param("THML_Z_STAR", float(atmosphere.config.z_star_m)),
            Param("FBWA_AOA_DEG", float(options.fallback_alpha_deg), writable=True, low=-5.0, high=20.0),
            *limits,
        ]
    )


def limits_of(table: ParamTable, options: SitlOptions) -> AttitudeLimits:
    """ArduPlane's attitude limits as the table holds them now."""
    limits = AttitudeLimits.from_params({n: table[n] for n in limit_names(options)})
    if limits is None:  # pragma: no cover - the table always holds one complete set
        raise ConfigError("the vehicle's parameters hold no complete set of attitude limits")
    return limits
