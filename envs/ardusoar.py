"""A rule-based soaring controller in the spirit of ArduPilot's (ArduSoar).

The baseline a learned searching agent has to beat: what a resource-constrained
autopilot does today (Tabor, Guilliard and Kolobov, "ArduSoar: an open-source
thermalling controller for resource-constrained autopilots", 2018; ArduPilot's
"Soaring" documentation). Written here from that design, not from its code:

- **Variometer.** The netto climb rate, the air's own vertical motion, from what the
  aircraft measures over the last decision step: total-energy climb (height plus
  V^2 / 2g, so a pull-up does not look like lift) plus the glider's still-air sink at
  its airspeed and bank, from its polar (:func:`still_air_sink_mps`).
- **Detection.** Netto above ``thermal_vspeed_mps`` for ``trigger_samples`` samples
  in a row switches from searching to thermalling (ArduPilot: SOAR_VSPEED).
- **Estimation.** An extended Kalman filter (:class:`~thermalsoar.envs.thermal_estimator.ThermalEKF`)
  of strength W, radius R and centre (x, y) relative to the aircraft, measuring netto =
  W exp(-r^2/R^2) at each step; it starts ``dist_ahead_m`` ahead on the track.
  Positions are in the air mass: the aircraft's displacement is its GPS displacement
  minus the wind estimate times the time, which compensates the centre for drift.
- **Circling.** Bank steers a circle of ``circle radius`` around the estimated centre
  (a vector field: the desired course turns from the tangent towards the centre as the
  distance exceeds the radius), at the thermalling AoA.
- **Leaving.** After ``min_thermal_s``, when the filter's expected climb on the circle
  (W exp(-r_c^2/R^2) minus the circling sink) falls below ``exit_climb_mps``; then a
  straight glide of ``leave_s`` without detection (ArduPilot: SOAR_MIN_THML_S,
  SOAR_MIN_CRSE_S).
- **Searching.** Best-glide AoA, straight out for ``search_start_radius_m``, then an
  expanding spiral in the air mass (its radius grows by ``search_spacing_m`` per turn, so
  the swept rings overlap the detection range) up to ``search_max_radius_m``, then out
  again from there.

It flies through the policy interface (``action = controller(observation, info)``) and
reads only the env's sensor entries of ``info`` (``SENSOR_INFO_KEYS`` of
:mod:`thermalsoar.envs.soaring_env`: GPS position and ground velocity, airspeed, climb
rate, bank, heading, the wind estimate, the held commands); never the distance to the
thermal. A new episode is recognised by the clock going back (or jumping).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from thermalsoar.envs.actions import ActionLimits
from thermalsoar.envs.aero import G_MPS2, RHO_KGPM3, GliderParams, glider_preset, nominal_glider
from thermalsoar.envs.errors import ConfigError
from thermalsoar.envs.metrics import best_glide, steady_turn
from thermalsoar.envs.thermal_estimator import EKFParams, ThermalEKF
from thermalsoar.envs.validation import check_number

SEARCH, THERMAL, LEAVE = "search", "thermal", "leave"
#: the info entries it reads (a subset of the env's SENSOR_INFO_KEYS; the wind estimate and
#: heading are used when present)
REQUIRED_INFO = (
    "time_s",
    "position_ned_m",
    "ground_velocity_ned_mps",
    "airspeed_mps",
    "climb_mps",
    "bank_rad",
    "commands_rad",
)


def still_air_sink_mps(glider: GliderParams, airspeed_mps: float, bank_rad: float) -> float:
    """The glider's still-air sink rate (positive) at an airspeed and bank, from its
    polar: the lift coefficient that carries the weight in the steady turn (C_L =
    m g cos(gamma) / (q S cos(bank))), its drag, and tan(gamma) = (C_D / C_L) / cos(bank);
    sink = V sin(-gamma)."""
    v = max(float(airspeed_mps), 3.0)
    cb = max(math.cos(bank_rad), 0.2)
    gp = glider.kernel_params()
    weight_cl = glider.mass_kg * G_MPS2 / (0.5 * RHO_KGPM3 * glider.wing_area_m2 * v * v * cb)
    gamma = 0.0
    for _ in range(3):  # converges in two: gamma is a few degrees
        cl = weight_cl * math.cos(gamma)
        cd = gp[3] + 0.05 * (cl - 0.4) ** 2 + cl * cl / gp[4]
        gamma = math.atan(cd / (cl * cb))
    return v * math.sin(gamma)


def netto_mps(
    glider: GliderParams, dt_s: float, dh_m: float, v0_mps: float, v1_mps: float, bank0_rad: float, bank1_rad: float
) -> float:
    """Netto over one step: the total-energy climb (dh + (V1^2 - V0^2) / 2g) / dt plus
    the still-air sink at the step's mean airspeed and bank."""
    te = (dh_m + (v1_mps * v1_mps - v0_mps * v0_mps) / (2.0 * G_MPS2)) / dt_s
    return te + still_air_sink_mps(glider, 0.5 * (v0_mps + v1_mps), 0.5 * (bank0_rad + bank1_rad))


def _wrap(a: float) -> float:
    return (a + math.pi) % (2.0 * math.pi) - math.pi


@dataclass(frozen=True)
class ArduSoarParams:
    """The controller's settings (ArduPilot's names in brackets where there is one).

    Angles in degrees, as typed. 0 for ``thermal_alpha_deg``, ``cruise_alpha_deg`` or
    ``circle_radius_m`` means: from the glider's polar (best glide AoA; 12 deg or the AoA
    limit less 2 deg; the radius of a ``circle_bank_deg`` turn at the thermalling AoA).
    """

    thermal_vspeed_mps: float = 0.6  # [SOAR_VSPEED]
    trigger_samples: int = 1
    exit_climb_mps: float = 0.0
    min_thermal_s: float = 20.0  # [SOAR_MIN_THML_S]
    leave_s: float = 25.0  # [SOAR_MIN_CRSE_S]
    dist_ahead_m: float = 15.0  # [SOAR_DIST_AHEAD]
    circle_bank_deg: float = 30.0
    circle_radius_m: float = 0.0
    thermal_alpha_deg: float = 0.0
    cruise_alpha_deg: float = 0.0
    bank_limit_deg: float = 35.0
    heading_gain: float = 0.5  # rad of bank per rad of course error
    field_gain: float = 1.0  # how sharply the desired course turns inwards off the circle
    search_start_radius_m: float = 60.0
    search_spacing_m: float = 130.0
    search_max_radius_m: float = 900.0
    #: airspeed hold on the AoA (what a pitch loop does for an autopilot, here on AoA
    #: commands): AoA added per m/s above the target AoA's steady airspeed, rad per m/s,
    #: and per m/s^2 of airspeed change (damps the phugoid), rad per m/s^2. Without it a
    #: glider at constant AoA can zoom into a stall in wind in the paper's formulation.
    speed_gain: float = 0.0
    phugoid_damping: float = 0.0
    #: AoA taken off per rad of flight-path angle over the ground (GPS climb over ground
    #: speed): damps the phugoid and keeps a glider whose attitude is referenced to its
    #: ground velocity (the paper's point-mass formulation) from pitching up into a zoom
    #: in a headwind, where each degree of climb adds about u / (V + u) deg of AoA
    path_gain: float = 0.34
    #: largest change of the commanded bank and AoA per decision, deg (smooth
    #: transitions excite the phugoid less than the action's full step)
    bank_rate_deg: float = 15.0
    alpha_rate_deg: float = 2.0
    #: how far back the netto samples reach that place the filter's first centre, s
    history_s: float = 8.0
    #: height gained in a thermal above which leaving it starts a new search elsewhere
    #: (below it, the search pattern resumes where it was), m
    used_gain_m: float = 30.0
    ekf: EKFParams = field(default_factory=EKFParams)

    def __post_init__(self) -> None:
        check_number("thermal_vspeed_mps", self.thermal_vspeed_mps, -5.0, 10.0)
        if (
            isinstance(self.trigger_samples, bool)
            or not isinstance(self.trigger_samples, int)
            or not 1 <= self.trigger_samples <= 20
        ):
            raise ConfigError(f"trigger_samples must be an integer in [1, 20], got {self.trigger_samples!r}")
        check_number("exit_climb_mps", self.exit_climb_mps, -5.0, 10.0)
        check_number("min_thermal_s", self.min_thermal_s, 0.0, 3600.0)
        check_number("leave_s", self.leave_s, 0.0, 3600.0)
        check_number("dist_ahead_m", self.dist_ahead_m, 0.0, 500.0)
        check_number("circle_bank_deg", self.circle_bank_deg, 5.0, 60.0)
        check_number("circle_radius_m", self.circle_radius_m, 0.0, 1000.0)
        check_number("thermal_alpha_deg", self.thermal_alpha_deg, 0.0, 40.0)
        check_number("cruise_alpha_deg", self.cruise_alpha_deg, 0.0, 40.0)
        check_number("bank_limit_deg", self.bank_limit_deg, 5.0, 80.0)
        check_number("heading_gain", self.heading_gain, 0.0, 10.0, low_open=True)
        check_number("field_gain", self.field_gain, 0.0, 20.0, low_open=True)
        check_number("search_start_radius_m", self.search_start_radius_m, 10.0, 5000.0)
        check_number("search_spacing_m", self.search_spacing_m, 10.0, 5000.0)
        check_number("search_max_radius_m", self.search_max_radius_m, self.search_start_radius_m, 1e5)
        check_number("speed_gain", self.speed_gain, 0.0, 1.0)
        check_number("phugoid_damping", self.phugoid_damping, 0.0, 1.0)
        check_number("path_gain", self.path_gain, 0.0, 5.0)
        check_number("bank_rate_deg", self.bank_rate_deg, 0.1, 90.0)
        check_number("alpha_rate_deg", self.alpha_rate_deg, 0.1, 90.0)
        check_number("history_s", self.history_s, 0.0, 120.0)
        check_number("used_gain_m", self.used_gain_m, 0.0, 1e4)


class ArduSoarController:
    """The controller as a policy: ``action = controller(observation, info)``.

    Args:
        params: its settings.
        n_actions: size of the env's action (2: bank, AoA; 3 adds sideslip, held at 0).
        limits: the env's per-step and absolute command limits.
        glider: the aircraft's polar (the nominal glider if not given; :meth:`configure`
            takes the env's).
    """

    # the flight's state, set by _start() and the state machine (annotations only: no class attributes)
    _air: tuple[float, float]
    _alpha_base: float
    _t_enter: float
    _h_enter: float
    _turn: float

    def __init__(
        self,
        params: ArduSoarParams | None = None,
        n_actions: int = 2,
        limits: ActionLimits | None = None,
        glider: GliderParams | None = None,
    ) -> None:
        self.params = params if params is not None else ArduSoarParams()
        self.n_actions = n_actions
        self.limits = limits if limits is not None else ActionLimits()
        self.ekf = ThermalEKF(self.params.ekf)
        self.set_glider(glider if glider is not None else nominal_glider())
        self._prev: dict[str, Any] | None = None
        self.mode = SEARCH
        #: one row per decision: (time, mode, netto, estimated centre north/east over the
        #: ground or NaN) for analysis and plots
        self.log: list[tuple[float, str, float, float, float]] = []

    # -- set-up ------------------------------------------------------------------------------
    def configure(self, config: Any) -> None:
        """Take an env config's glider and action limits (the aircraft knows its polar)."""
        self.limits = config.action_limits()
        self.n_actions = len(config.actions)
        self.set_glider(glider_preset(config.glider))

    def set_glider(self, glider: GliderParams) -> None:
        p, lim = self.params, self.limits
        self.glider = glider
        alpha_limit = lim.alpha_limit_rad
        self.cruise_alpha_rad = (
            math.radians(p.cruise_alpha_deg) if p.cruise_alpha_deg > 0 else best_glide(glider, alpha_limit).alpha_rad
        )
        self.thermal_alpha_rad = (
            math.radians(p.thermal_alpha_deg)
            if p.thermal_alpha_deg > 0
            else min(math.radians(12.0), alpha_limit - math.radians(2.0))
        )
        bank = math.radians(p.circle_bank_deg)
        v, _, _, radius = steady_turn(glider, bank, self.thermal_alpha_rad)
        self.circle_radius_m = p.circle_radius_m if p.circle_radius_m > 0 else float(radius)
        self.circle_sink_mps = still_air_sink_mps(glider, float(v), bank)

    def _steady_speed(self, alpha_rad: float, bank_rad: float) -> float:
        """The still-air steady airspeed at an AoA and bank (the speed the AoA is meant to fly)."""
        v, _, _, _ = steady_turn(self.glider, bank_rad, alpha_rad)
        return float(v) if np.isfinite(v) else 0.0

    def reset(self) -> None:
        """Forget the flight (a new episode)."""
        self._prev = None
        self.mode = SEARCH
        self.log = []

    # -- the policy ----------------------------------------------------------------------------
    def __call__(self, observation: np.ndarray, info: dict[str, Any]) -> np.ndarray:
        bank_cmd, alpha_cmd = self.decide(info)
        bank, alpha, beta = info["commands_rad"]
        p = self.params
        step_b = math.radians(p.bank_rate_deg)
        bank_cmd = min(max(bank_cmd, bank - step_b), bank + step_b)
        lim = self.limits
        action = [
            (bank_cmd - bank) / lim.bank_step_rad,
            (alpha_cmd - alpha) / lim.alpha_step_rad,
            -beta / lim.sideslip_step_rad,
        ][: self.n_actions]
        return np.clip(np.array(action, dtype=np.float32), -1.0, 1.0)

    def decide(self, info: dict[str, Any]) -> tuple[float, float]:
        """Commanded (bank, AoA) from the sensor entries of one step's info."""
        missing = [k for k in REQUIRED_INFO if k not in info]
        if missing:
            raise ConfigError(
                f"the ardusoar controller needs the sensor entries {missing} in info "
                f"(GPS position and velocity, airspeed, climb, bank, the held commands)"
            )
        t = float(info["time_s"])
        north, east, down = (float(c) for c in info["position_ned_m"])
        vn, ve = (float(c) for c in info["ground_velocity_ned_mps"][:2])
        wn, we = (float(c) for c in info.get("wind_estimate_ne_mps", (0.0, 0.0)))
        v = float(info["airspeed_mps"])
        bank = float(info["bank_rad"])
        height = -down
        prev = self._prev
        if prev is None or t <= prev["t"] or t - prev["t"] > 10.0:
            self._start(t, north, east)
            prev = self._prev
            if prev is None:  # _start() has just set it
                raise RuntimeError("the ardusoar controller's flight did not start")
        dt = t - prev["t"]
        netto = math.nan
        moved = (0.0, 0.0)
        if dt > 0.0:
            moved = (north - prev["north"] - wn * dt, east - prev["east"] - we * dt)
            self._air = (self._air[0] + moved[0], self._air[1] + moved[1])
            # the bank held over the step: the one now (the point-mass glider banks at once,
            # JSBSim's loop within a fraction of the step)
            netto = netto_mps(self.glider, dt, height - prev["height"], prev["v"], v, bank, bank)
        an, ae = vn - wn, ve - we
        course = math.atan2(ae, an) if math.hypot(an, ae) > 1.0 else float(info.get("heading_rad", 0.0))
        dv_dt = (v - prev["v"]) / dt if dt > 0.0 and prev["v"] > 0.0 else 0.0
        self._prev = {"t": t, "north": north, "east": east, "height": height, "v": v, "bank": bank}
        if math.isfinite(netto):
            self._history.append((t, self._air, netto))
            while self._history and self._history[0][0] < t - self.params.history_s - 1e-9:
                self._history.pop(0)
        self._height = height
        bank_cmd, alpha_target = self._step(t, dt, netto, moved, v, bank, course)
        # the mode's AoA reached smoothly; the airspeed hold on top acts at once
        step = math.radians(self.params.alpha_rate_deg)
        base = self._alpha_base if math.isfinite(self._alpha_base) else alpha_target
        self._alpha_base = base = min(max(alpha_target, base - step), base + step)
        gamma = math.atan2(float(info["climb_mps"]), max(math.hypot(vn, ve), 1.0))
        alpha_cmd = (
            base
            + self.params.speed_gain * (v - self._steady_speed(base, bank_cmd))
            + self.params.phugoid_damping * dv_dt
            - self.params.path_gain * gamma
        )
        cmd = (bank_cmd, min(max(alpha_cmd, -self.limits.alpha_limit_rad), self.limits.alpha_limit_rad))
        centre = (math.nan, math.nan)
        if self.mode == THERMAL:
            c = self.ekf.centre_ne_m  # back to the ground frame at this instant, for the log
            centre = (north + c[0], east + c[1])
        self.log.append((t, self.mode, netto, *centre))
        return cmd

    # -- the state machine ---------------------------------------------------------------------
    def _start(self, t: float, north: float, east: float) -> None:
        self.reset()
        self._prev = {"t": t, "north": north, "east": east, "height": 0.0, "v": 0.0, "bank": 0.0}
        self._air = (0.0, 0.0)  # position in the air mass, from the start
        self._history: list[tuple[float, tuple[float, float], float]] = []  # (t, air position, netto)
        self._alpha_base = math.nan
        self._above = 0
        self._enter_search(t)

    def _enter_search(self, t: float) -> None:
        self.mode = SEARCH
        self._search_centre = self._air
        self._search_radius = self.params.search_start_radius_m
        self._spiralling = False
        self._bearing = math.nan
        self._above = 0

    def _step(
        self, t: float, dt: float, netto: float, moved: tuple[float, float], v: float, bank: float, course: float
    ) -> tuple[float, float]:
        p = self.params
        if self.mode == THERMAL:
            half = (0.5 * moved[0], 0.5 * moved[1])
            self.ekf.predict(half, 0.5 * dt)
            if math.isfinite(netto):  # the step's mean, met half-way along it; the Gaussian has no
                self.ekf.update(max(netto, 0.0))  # ring of sink, so sink is fed as no lift
            self.ekf.predict(half, 0.5 * dt)
            expected = self.ekf.netto_at_mps(self.circle_radius_m) - self.circle_sink_mps
            if t - self._t_enter >= p.min_thermal_s and expected < p.exit_climb_mps:
                if self._height - self._h_enter > p.used_gain_m:  # a thermal used: glide away
                    self.mode, self._t_leave = LEAVE, t
                else:  # a false alarm or a thermal not found: back to the search pattern
                    self.mode = SEARCH
                    self._above = 0
            else:
                c = self.ekf.centre_ne_m
                centre = (self._air[0] + c[0], self._air[1] + c[1])
                return self._circle(centre, self.circle_radius_m, self._turn, v, course), self.thermal_alpha_rad
        if self.mode == LEAVE:
            if t - self._t_leave < p.leave_s:
                return 0.0, self.cruise_alpha_rad
            self._enter_search(t)
        # searching: detection first
        self._above = self._above + 1 if math.isfinite(netto) and netto > p.thermal_vspeed_mps else 0
        if self._above >= p.trigger_samples:
            self.mode, self._t_enter, self._h_enter = THERMAL, t, self._height
            self._turn = -1.0 if bank < -math.radians(10.0) else 1.0
            centre = self._first_centre(course)
            self.ekf.reset(netto, (centre[0] - self._air[0], centre[1] - self._air[1]))
            return self._circle(centre, self.circle_radius_m, self._turn, v, course), self.thermal_alpha_rad
        return self._search(v, course), self.cruise_alpha_rad

    def _first_centre(self, course: float) -> tuple[float, float]:
        """Where the filter starts (air-mass frame): ``dist_ahead_m`` ahead while the lift
        still grows (the newest sample is the strongest), else at the strongest sample of
        the last ``history_s`` seconds (the glider has passed the core)."""
        p = self.params
        t_best, best, _ = max(self._history, key=lambda h: h[2])
        if t_best >= self._history[-1][0]:
            return (best[0] + p.dist_ahead_m * math.cos(course), best[1] + p.dist_ahead_m * math.sin(course))
        return best

    def _search(self, v: float, course: float) -> float:
        p = self.params
        sc = self._search_centre
        dn, de = self._air[0] - sc[0], self._air[1] - sc[1]
        d = math.hypot(dn, de)
        if not self._spiralling:
            if d < self._search_radius:
                return 0.0
            self._spiralling = True
            self._bearing = math.atan2(de, dn)
        bearing = math.atan2(de, dn)
        turned = abs(_wrap(bearing - self._bearing))
        self._bearing = bearing
        self._search_radius += p.search_spacing_m * turned / (2.0 * math.pi)
        if self._search_radius > p.search_max_radius_m:  # start again from here
            self._search_centre = self._air
            self._search_radius = p.search_start_radius_m
            self._spiralling = False
            return 0.0
        return self._circle(sc, self._search_radius, 1.0, v, course)

    def _circle(self, centre: tuple[float, float], radius: float, turn: float, v: float, course: float) -> float:
        """Bank that steers onto a circle of ``radius`` about ``centre`` (air-mass frame),
        clockwise for turn = 1, anticlockwise for -1."""
        p = self.params
        dn, de = self._air[0] - centre[0], self._air[1] - centre[1]
        d = math.hypot(dn, de)
        bearing = math.atan2(de, dn)
        desired = bearing + turn * (0.5 * math.pi + math.atan(p.field_gain * (d - radius) / radius))
        error = _wrap(desired - course)
        near = min(max(2.0 - d / radius, 0.0), 1.0)
        feed = turn * math.atan(v * v / (G_MPS2 * radius)) * near
        limit = min(math.radians(p.bank_limit_deg), self.limits.bank_limit_rad)
        return min(max(feed + p.heading_gain * error, -limit), limit)


def ardusoar_controller(n_actions: int = 2, **params: Any) -> ArduSoarController:
    """The ArduSoar-style controller with default settings (``params``: ArduSoarParams fields)."""
    return ArduSoarController(ArduSoarParams(**params), n_actions=n_actions)
