"""The air of a JSBSim flight: what the plant writes so that JSBSim flies the Atmosphere.

:class:`~thermalsoar.envs.jsbsim_plant.JSBSimPlant` flies the FDM; this module drives the
thermal inside it, through the resolved property nodes (it does not import jsbsim):

* ``thermal_source="xml"`` (the fast path): ``aircraft/systems/thermal.xml`` computes the
  wind from the aircraft's position and JSBSim's clock at every step. :class:`JSBSimAir`
  sets the thermal's parameters at reset and, with gusts, the new wind speed and drift
  offset at each gust change. The drift modes reach the XML as numbers it needs no mode
  logic for: the effective lean (:attr:`Atmosphere.lean`, which is where "mountain"
  differs), a base that moves at ``drift-wind-factor * u + drift-speed`` (see
  :func:`xml_drift`) and the wind profile as an id (:data:`WIND_PROFILE_IDS`). A field of
  thermals runs in ``thermal_field.xml``'s slots, refilled every :data:`FIELD_REFRESH_S`
  of simulated time with the thermals nearest to the aircraft
  (:mod:`thermalsoar.envs.jsbsim_field`).
* ``thermal_source="python"``: before every FDM step :meth:`JSBSimAir.write_wind_python`
  evaluates :meth:`Atmosphere.wind_rates` at the aircraft and writes the wind; it is the
  reference the XML path is tested against and follows any Atmosphere subclass.

The split keeps the FDM's stepping and events (the plant) apart from the air's
bookkeeping (here), which changes whenever the Atmosphere gains a feature.
"""

from __future__ import annotations

import math

import thermalsoar.envs.units as un
from thermalsoar.envs.atmosphere import Atmosphere, ThermalConfig
from thermalsoar.envs.errors import ConfigError
from thermalsoar.envs.jsbsim_field import FIELD_REFRESH_S, FIELD_SLOTS, SLOT_PROPERTIES, slot_values
from thermalsoar.envs.jsbsim_properties import PropertyNodes

THERMAL_SOURCES = ("xml", "python")
#: thermal.xml's thermal/wind-profile-id of each ThermalConfig.wind_profile
WIND_PROFILE_IDS: dict[str, float] = {"uniform": 0.0, "power": 1.0, "log": 2.0}


def xml_drift(config: ThermalConfig) -> tuple[float, float]:
    """thermal.xml's (drift-wind-factor, drift-speed in m/s) for a thermal's drift mode.

    The XML moves the centre line's base at ``factor * u + speed`` along +north, u the
    (gusty) reference-height wind: "wind" drifts with it, "speed" at its own speed, and
    "anchored" and "mountain" stay put (the mountain's lean is written separately).
    """
    if config.drift == "wind":
        return 1.0, 0.0
    if config.drift == "speed":
        return 0.0, config.drift_speed_mps
    if config.drift in ("anchored", "mountain"):
        return 0.0, 0.0
    raise ConfigError(f"thermal drift {config.drift!r} has no thermal.xml equivalent")


class JSBSimAir:
    """One flight's atmosphere, written into one loaded FDM's properties.

    Args:
        props: the plant's resolved catalogue (:data:`jsbsim_properties.PROPERTY_NAMES`).
        field_props: thermal_field.xml's resolved slot properties.
        atmosphere: the flight's Atmosphere.
        thermal_source: "xml" or "python" (see the module docstring).
        fdm_rate_hz: the FDM's rate (to count steps to the next gust change).
        t0: the Atmosphere's time at JSBSim's sim-time 0.
        origin_lat_deg, origin_lon_deg: the thermal frame's origin, for thermal.xml.
    """

    def __init__(
        self,
        props: PropertyNodes,
        field_props: PropertyNodes,
        atmosphere: Atmosphere,
        thermal_source: str,
        fdm_rate_hz: float,
        t0: float,
        origin_lat_deg: float,
        origin_lon_deg: float,
    ) -> None:
        if atmosphere.config.wind_profile not in WIND_PROFILE_IDS:
            raise ConfigError(f"wind profile {atmosphere.config.wind_profile!r} has no thermal.xml equivalent")
        self.props = props
        self.field_props = field_props
        self.atm = atmosphere
        self.thermal_source = thermal_source
        self.fdm_rate_hz = fdm_rate_hz
        self.t0 = t0
        self.origin_lat_deg = origin_lat_deg
        self.origin_lon_deg = origin_lon_deg
        self.drift_wind_factor, self.drift_speed_mps = xml_drift(atmosphere.config)
        self.gusty = atmosphere.config.gust_std_mps > 0.0
        #: whether thermal_field.xml flies the atmosphere's field
        self.xml_field = atmosphere.field is not None and thermal_source == "xml"
        #: simulated time (JSBSim's clock) of the next slot refresh
        self.field_next_s = math.inf
        self._gust_segment = -1

    def start(self, position: tuple[float, float, float]) -> None:
        """Everything thermal.xml needs from sim-time 0 (after JSBSim's reset, which
        restores the systems' properties to their XML defaults): the thermal's
        parameters, the field's slots from the start ``position`` (north, east, height)
        and the first gust segment's wind."""
        self.write_thermal()
        self.field_next_s = math.inf
        if self.xml_field:  # the slots before the plant's refreshing steps, from the start position
            self.write_field_slots(position)
        self._gust_segment = -1
        self.update_gust(0.0)

    def write_thermal(self) -> None:
        """The thermal's parameters for thermal.xml (its time-varying part, the wind speed
        and drift offset, is :meth:`update_gust`'s)."""
        p = self.props
        cfg = self.atm.config
        p.thermal_enabled.set_double_value(1.0 if self.thermal_source == "xml" else 0.0)
        p.w_star_mps.set_double_value(cfg.w_star_mps)
        p.z_star_m.set_double_value(cfg.z_star_m)
        p.centre_north_m.set_double_value(cfg.centre_start_ne_m[0])
        p.centre_east_m.set_double_value(cfg.centre_start_ne_m[1])
        p.lean_m_per_m.set_double_value(self.atm.lean)
        p.drift_wind_factor.set_double_value(self.drift_wind_factor)
        p.drift_speed_mps.set_double_value(self.drift_speed_mps)
        p.wind_profile_id.set_double_value(WIND_PROFILE_IDS[cfg.wind_profile])
        p.wind_ref_height_m.set_double_value(cfg.wind_ref_height_m)
        p.wind_profile_exponent.set_double_value(cfg.wind_profile_exponent)
        p.roughness_length_m.set_double_value(cfg.roughness_length_m)
        p.origin_lat_deg.set_double_value(self.origin_lat_deg)
        p.origin_lon_deg.set_double_value(self.origin_lon_deg)
        self.field_props.field_enabled.set_double_value(1.0 if self.xml_field else 0.0)

    def write_field_slots(self, position: tuple[float, float, float] | None = None) -> None:
        """Fill thermal_field.xml's slots with the thermals nearest to the aircraft (at
        ``position``, north, east, height, or where JSBSim has it) over the next seconds
        (see :mod:`thermalsoar.envs.jsbsim_field`)."""
        p = self.props
        sim_t = p.sim_time_s.get_double_value()
        if position is None:
            position = (p.north_m.get_double_value(), p.east_m.get_double_value(), p.height_m.get_double_value())
        values = slot_values(self.atm, self.t0 + sim_t, *position, self.t0)
        nodes = self.field_props.nodes
        for k in range(FIELD_SLOTS):
            for j, (column, _, _) in enumerate(SLOT_PROPERTIES):
                nodes[f"slot{k}_{column}"].set_double_value(float(values[k, j]))
        self.field_next_s = sim_t + FIELD_REFRESH_S

    def steps_to_gust_change(self, sim_t: float) -> int:
        """FDM steps from JSBSim's time ``sim_t`` to the next gust change (at least 1)."""
        period = self.atm.config.gust_period_s
        t = self.t0 + sim_t
        t_change = (math.floor(t / period + 1e-9) + 1.0) * period
        return max(1, math.ceil((t_change - t) * self.fdm_rate_hz - 1e-6))

    def update_gust(self, sim_t: float) -> None:
        """Hand the current gust segment's wind speed and drift offset to thermal.xml.

        thermal.xml computes X = offset + rate * sim_time with rate = drift-wind-factor *
        u + drift-speed; choosing offset = X(t) - rate * sim_time at the change keeps the
        drift continuous with the Atmosphere's X(t) (sim_time = t - t0).
        """
        atm = self.atm
        t = self.t0 + sim_t
        cfg = atm.config
        seg = math.floor(t / cfg.gust_period_s + 1e-9) if self.gusty else 0
        if seg == self._gust_segment:
            return
        self._gust_segment = seg
        if self.gusty:
            u = atm.horizontal_wind_mps(seg * cfg.gust_period_s)
            t_change = max(seg * cfg.gust_period_s, self.t0)
            rate = self.drift_wind_factor * u + self.drift_speed_mps
            offset = atm.drift_m(t_change) - rate * (t_change - self.t0)
        else:
            u = atm.horizontal_wind_mps(t)
            offset = atm.drift_m(self.t0)
        self.props.wind_speed_mps.set_double_value(u)
        self.props.drift_offset_m.set_double_value(offset)

    def write_wind_python(self, sim_t: float) -> None:
        """Wind at the aircraft from the Atmosphere (Python path; also used at reset)."""
        p = self.props
        u, w, _, _ = self.atm.wind_rates(
            p.north_m.get_double_value(),
            p.east_m.get_double_value(),
            p.height_m.get_double_value(),
            self.t0 + sim_t,
        )
        p.wind_north_fps.set_double_value(u * un.FT_PER_M)
        p.wind_east_fps.set_double_value(0.0)
        p.wind_down_fps.set_double_value(-w * un.FT_PER_M)
