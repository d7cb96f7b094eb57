"""A 6-DOF JSBSim glider behind the :class:`~thermalsoar.envs.plant.Plant` interface.

The aircraft is ``aircraft/<name>/<name>.xml`` (the vulture-like glider by default) with
two JSBSim systems: ``attitude_hold.xml``, the inner loop that holds the commanded bank,
angle of attack and sideslip at the FDM rate, and ``thermal.xml``, the drifting thermal
of :mod:`thermalsoar.envs.atmosphere` written as JSBSim functions. The env writes
commands once per decision and :meth:`JSBSimPlant.advance` runs the FDM; everything per
FDM step happens in C++.

The thermal reaches JSBSim's wind properties (NED, ft/s) through
:class:`~thermalsoar.envs.jsbsim_thermal.JSBSimAir`: computed by ``thermal.xml`` inside
JSBSim (``thermal_source="xml"``, the default and fast path) or written from the
Atmosphere before every step (``thermal_source="python"``, the reference).

Speed: a decision is 120 ``FGFDMExec.run()`` calls, and JSBSim's own step is nearly all
of its cost; the Python between them is kept to a bare loop of bound calls with the
event checks every ``check_every_steps`` (see :meth:`JSBSimPlant.advance`).

Frames: the thermal frame's origin is at (``origin_lat_deg``, ``origin_lon_deg``) on the
ground; north/east come from JSBSim's geodetic position with the WGS-84 radii of
curvature at the origin (thermal.xml and envs/units.py, the project's one Earth model, use
the same formula). Feet and knots appear only here, at the JSBSim edge.
"""

from __future__ import annotations

import math
import os
from pathlib import Path
from typing import Any

import jsbsim

import thermalsoar.envs.units as un
from thermalsoar.envs.atmosphere import Atmosphere
from thermalsoar.envs.attitude import axes_from_air_path, euler_of_axes
from thermalsoar.envs.errors import AircraftLoadError, ConfigError, PlantDivergedError
from thermalsoar.envs.jsbsim_field import field_property_names
from thermalsoar.envs.jsbsim_properties import PropertyNodes, resolve_properties
from thermalsoar.envs.jsbsim_thermal import THERMAL_SOURCES, WIND_PROFILE_IDS, JSBSimAir, xml_drift
from thermalsoar.envs.plant import InitialCondition, Plant, PlantState

__all__ = [
    "THERMAL_SOURCES",
    "WIND_PROFILE_IDS",
    "JSBSimPlant",
    "aircraft_root_dir",
    "attitude_for",
    "available_aircraft",
    "xml_drift",
]

_MAX_AIRSPEED_FPS = un.m_to_ft(200.0)
_MAX_BODY_RATE_RAD_S = 30.0
_TWO_PI = 2.0 * math.pi


def aircraft_root_dir() -> Path:
    """JSBSim's root directory: the folder holding ``aircraft/`` (vulture/, systems/)."""
    import thermalsoar.aircraft as pkg

    for entry in pkg.__path__:
        path = Path(entry)
        if (path / "systems" / "attitude_hold.xml").is_file():
            return path.parent
    raise AircraftLoadError("cannot find the thermalsoar aircraft folder (aircraft/systems)")


def available_aircraft() -> list[str]:
    """Names of the aircraft in aircraft/ (folders holding ``<name>/<name>.xml``)."""
    base = aircraft_root_dir() / "aircraft"
    return sorted(p.name for p in base.iterdir() if (p / f"{p.name}.xml").is_file())


def attitude_for(
    heading_rad: float, flight_path_rad: float, bank_rad: float, alpha_rad: float
) -> tuple[tuple[tuple[float, ...], ...], tuple[float, float, float]]:
    """Body axes (rows: x, y, z in NED) and Euler angles (phi, theta, psi) of an aircraft
    whose air-relative velocity has the given course and flight-path angle, banked by
    ``bank_rad`` about that velocity, at angle of attack ``alpha_rad`` and no sideslip."""
    axes = axes_from_air_path(heading_rad, flight_path_rad, bank_rad, alpha_rad)
    return axes, euler_of_axes(*axes)


def _dot(a: tuple[float, ...], b: tuple[float, ...]) -> float:
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


class JSBSimPlant(Plant):
    """The JSBSim vulture glider with its inner attitude loop, in a drifting thermal.

    Args:
        aircraft: folder/file name in aircraft/ ("vulture").
        fdm_rate_hz: JSBSim integration rate, Hz (JSBSim's default 120).
        thermal_source: "xml" (default; fastest, the thermal runs in JSBSim) or "python"
            (the plant writes the wind from the Atmosphere before every step).
        origin_lat_deg, origin_lon_deg: where the thermal frame's origin is on Earth.
        check_every_steps: how often (FDM steps) the plant looks for ground contact, a
            pitch loop and divergence. 12 steps at 120 Hz stops within 0.1 s of the event
            while keeping Python out of most steps.
        quiet: silence JSBSim's console banner and load messages.
    """

    name = "jsbsim"

    def __init__(
        self,
        aircraft: str = "vulture",
        fdm_rate_hz: float = 120.0,
        thermal_source: str = "xml",
        origin_lat_deg: float = un.DEFAULT_ORIGIN[0],
        origin_lon_deg: float = un.DEFAULT_ORIGIN[1],
        check_every_steps: int = 12,
        quiet: bool = True,
    ) -> None:
        if not isinstance(aircraft, str) or not aircraft:
            raise ConfigError(f"aircraft must be a non-empty name, got {aircraft!r}")
        if not isinstance(fdm_rate_hz, (int, float)) or not 20.0 <= fdm_rate_hz <= 2000.0:
            raise ConfigError(f"fdm_rate_hz must be in [20, 2000] Hz, got {fdm_rate_hz!r}")
        if thermal_source not in THERMAL_SOURCES:
            raise ConfigError(f"thermal_source must be one of {THERMAL_SOURCES}, got {thermal_source!r}")
        if not isinstance(origin_lat_deg, (int, float)) or not -80.0 <= origin_lat_deg <= 80.0:
            raise ConfigError(f"origin_lat_deg must be in [-80, 80], got {origin_lat_deg!r}")
        if not isinstance(origin_lon_deg, (int, float)) or not -180.0 <= origin_lon_deg <= 180.0:
            raise ConfigError(f"origin_lon_deg must be in [-180, 180], got {origin_lon_deg!r}")
        if not isinstance(check_every_steps, int) or not 1 <= check_every_steps <= 120:
            raise ConfigError(f"check_every_steps must be in [1, 120], got {check_every_steps!r}")
        self.aircraft = aircraft
        self.fdm_rate_hz = float(fdm_rate_hz)
        self.dt_s = 1.0 / self.fdm_rate_hz
        self.thermal_source = thermal_source
        self.origin_lat_deg = float(origin_lat_deg)
        self.origin_lon_deg = float(origin_lon_deg)
        self.check_every_steps = check_every_steps
        self.quiet = quiet
        self._m_per_rad_lat, self._m_per_rad_lon = un.local_radii_m(self.origin_lat_deg)
        self._fdm: Any = None
        self._p: PropertyNodes | None = None
        self._atm: Atmosphere | None = None
        self._t0 = 0.0
        self._state: PlantState | None = None
        self._diverged = False
        self._fp: PropertyNodes | None = None  # thermal_field.xml's properties
        self._air_driver: JSBSimAir | None = None
        self._load()

    # -- loading -----------------------------------------------------------------------
    def _load(self) -> None:
        """(Re)create the FDM and load the aircraft; resolve the property catalogue."""
        self.close()
        if self.quiet:
            os.environ.setdefault("JSBSIM_DEBUG", "0")
        root = aircraft_root_dir()
        if not (root / "aircraft" / self.aircraft / f"{self.aircraft}.xml").is_file():
            raise AircraftLoadError(
                f"no aircraft {self.aircraft!r} in {root / 'aircraft'}; available: {available_aircraft()}"
            )
        try:
            fdm = jsbsim.FGFDMExec(str(root))
            if self.quiet:
                fdm.set_debug_level(0)
            fdm.set_aircraft_path("aircraft")
            fdm.set_systems_path("aircraft/systems")
            ok = fdm.load_model(self.aircraft)
        except Exception as exc:  # JSBSim raises its own exception types
            raise AircraftLoadError(f"JSBSim failed to load {self.aircraft!r}: {exc}") from exc
        if not ok:
            raise AircraftLoadError(f"JSBSim failed to load aircraft {self.aircraft!r}")
        fdm.set_dt(self.dt_s)
        self._fdm = fdm
        self._p = resolve_properties(fdm)
        self._fp = resolve_properties(fdm, field_property_names())
        self._diverged = False

    def close(self) -> None:
        self._fdm = None
        self._p = None

    @property
    def _props(self) -> PropertyNodes:
        """The resolved property nodes (only after the FDM is loaded)."""
        if self._p is None:
            raise RuntimeError("reset() the JSBSim plant before using it")
        return self._p

    @property
    def fdm(self) -> Any:
        """The underlying ``jsbsim.FGFDMExec`` (diagnostics and tests; the plant owns it)."""
        return self._fdm

    # -- interface ---------------------------------------------------------------------
    def reset(self, initial: InitialCondition, atmosphere: Atmosphere) -> PlantState:
        # A fresh FDM for every episode (loading takes under 2 ms): JSBSim's reset keeps
        # traces of the previous episode at the 1e-11 level, which would make episodes
        # with the same seed differ depending on what was flown before.
        self._load()
        return self._reset_once(initial, atmosphere)

    def _reset_once(self, initial: InitialCondition, atmosphere: Atmosphere) -> PlantState:
        p = self._props
        self._atm = atmosphere
        self._t0 = float(initial.time_s)

        # Initial attitude and velocities: the air-relative velocity is given; JSBSim's
        # initial body velocities are Earth-relative, so the wind at the start is added.
        axes, (phi, theta, psi) = attitude_for(
            initial.heading_rad, initial.flight_path_rad, initial.bank_rad, initial.alpha_rad
        )
        wn, _we, wd = (
            float(c)
            for c in atmosphere.wind_ned_mps(initial.north_m, initial.east_m, initial.height_m, self._t0).reshape(3)
        )
        v = initial.airspeed_mps
        cg = math.cos(initial.flight_path_rad)
        ground = (
            v * cg * math.cos(initial.heading_rad) + wn,
            v * cg * math.sin(initial.heading_rad),
            -v * math.sin(initial.flight_path_rad) + wd,
        )
        # Rates of a steady turn at the initial bank, so a circling start is in trim.
        turn = un.m_to_ft(9.81) * math.tan(initial.bank_rad) / max(un.m_to_ft(v), 1.0)
        omega = (0.0, 0.0, turn)
        lat = math.radians(self.origin_lat_deg) + initial.north_m / self._m_per_rad_lat
        lon = math.radians(self.origin_lon_deg) + initial.east_m / self._m_per_rad_lon
        p.ic_lat_geod_rad.set_double_value(lat)
        p.ic_lon_rad.set_double_value(lon)
        p.ic_h_agl_ft.set_double_value(un.m_to_ft(initial.height_m))
        p.ic_phi_rad.set_double_value(phi)
        p.ic_theta_rad.set_double_value(theta)
        p.ic_psi_rad.set_double_value(psi)
        p.ic_u_fps.set_double_value(un.m_to_ft(_dot(axes[0], ground)))
        p.ic_v_fps.set_double_value(un.m_to_ft(_dot(axes[1], ground)))
        p.ic_w_fps.set_double_value(un.m_to_ft(_dot(axes[2], ground)))
        p.ic_p_rad_s.set_double_value(_dot(axes[0], omega))
        p.ic_q_rad_s.set_double_value(_dot(axes[1], omega))
        p.ic_r_rad_s.set_double_value(_dot(axes[2], omega))
        self._cmd = (initial.bank_rad, initial.alpha_rad, 0.0)
        # thermal.xml's form of the drift and profile (raised here, not as a failed start)
        air = self._air_driver = JSBSimAir(
            p,
            self._field_props,
            atmosphere,
            self.thermal_source,
            self.fdm_rate_hz,
            self._t0,
            self.origin_lat_deg,
            self.origin_lon_deg,
        )
        try:
            # Resets the clock to 0, the attitude loop's integrators and the systems'
            # interface properties (to their XML defaults), and sets the wind to the IC's
            # (horizontal only). So the thermal, the commands and the true wind are
            # written afterwards and the derived values refreshed with one step of
            # suspended integration.
            self._fdm.reset_to_initial_conditions(0)
            air.start((initial.north_m, initial.east_m, initial.height_m))
            self._write_commands()
            air.write_wind_python(0.0)
            self._fdm.suspend_integration()
            self._fdm.run()
            self._fdm.resume_integration()
            air.write_wind_python(0.0)
            self._fdm.suspend_integration()
            self._fdm.run()
            self._fdm.resume_integration()
        except Exception as exc:
            self._diverged = True
            raise PlantDivergedError(f"JSBSim failed to initialise: {exc}") from exc
        self._pitch_prev = math.atan2(math.sin(theta), math.cos(theta) * math.cos(phi))
        self._pitch_ext0 = self._pitch_ext = self._pitch_prev
        self._state = self._make_state()
        return self._state

    def set_commands(self, bank_rad: float, alpha_rad: float, sideslip_rad: float = 0.0) -> None:
        self._cmd = self.finite_commands(bank_rad, alpha_rad, sideslip_rad)
        if self._p is not None:
            self._write_commands()

    def advance(self, duration_s: float) -> PlantState:
        """Fly ``duration_s`` at the commands last set, in chunks of ``check_every_steps``
        FDM steps, looking for events after each chunk.

        JSBSim's Python API runs one step per ``run()`` call (nothing runs several), so the
        chunk is a bare loop over the bound method; the clock, the gust and field
        handovers and the event checks happen between chunks. All of this is the same
        arithmetic in the same order as stepping one FDM step at a time: the trajectory
        is JSBSim's alone.
        """
        air = self._air_driver
        if self._atm is None or self._diverged or self._fdm is None or air is None:
            raise RuntimeError("reset() the plant before advancing it")
        if not math.isfinite(duration_s) or duration_s < 0.0:
            raise ValueError(f"duration_s must be finite and >= 0, got {duration_s}")
        n_total = round(duration_s * self.fdm_rate_hz)
        run = self._fdm.run
        clock = self._props.sim_time_s.get_double_value
        python_wind = self.thermal_source == "python"
        gusty = air.gusty
        k = self.check_every_steps
        done = 0
        while done < n_total:
            if clock() >= air.field_next_s - 1e-9:
                air.write_field_slots()
            n = min(k, n_total - done)
            if gusty:  # end the chunk at the next gust change, to hand it over in time
                n = min(n, air.steps_to_gust_change(clock()))
            if python_wind:
                wind = air.write_wind_python
                for _ in range(n):
                    wind(clock())
                    run()
            else:
                for _ in range(n):
                    run()
            done += n
            if gusty:
                air.update_gust(clock())
            if self._check_events():
                break
        self._state = self._make_state()
        return self._state

    # -- internals ---------------------------------------------------------------------
    @property
    def _field_props(self) -> PropertyNodes:
        if self._fp is None:
            raise RuntimeError("reset() the JSBSim plant before using it")
        return self._fp

    def _write_commands(self) -> None:
        p = self._props
        bank, alpha, beta = self._cmd
        p.bank_cmd_deg.set_double_value(math.degrees(bank))
        p.alpha_cmd_deg.set_double_value(math.degrees(alpha))
        p.beta_cmd_deg.set_double_value(math.degrees(beta))

    def _check_events(self) -> bool:
        """Divergence (raises), ground contact and pitch loop (return True to stop)."""
        p = self._props
        vt = p.vt_fps.get_double_value()
        pr = p.p_rad_s.get_double_value()
        qr = p.q_rad_s.get_double_value()
        rr = p.r_rad_s.get_double_value()
        theta = p.theta_rad.get_double_value()
        phi = p.phi_rad.get_double_value()
        height = p.height_m.get_double_value()
        # One sum carries any NaN or infinity into a single finiteness test.
        if (
            not math.isfinite(vt + pr + qr + rr + theta + phi + height)
            or vt > _MAX_AIRSPEED_FPS
            or abs(pr) > _MAX_BODY_RATE_RAD_S
            or abs(qr) > _MAX_BODY_RATE_RAD_S
            or abs(rr) > _MAX_BODY_RATE_RAD_S
        ):
            self._diverged = True
            t = self._t0 + p.sim_time_s.get_double_value()
            raise PlantDivergedError(
                f"JSBSim state left its domain at t = {t:.2f} s: vt = {vt:.4g} ft/s, "
                f"body rates = ({pr:.4g}, {qr:.4g}, {rr:.4g}) rad/s, height = {height:.4g} m"
            )
        self._track_pitch(theta, phi)
        return height <= 0.0 or self._touching() or abs(self._pitch_ext - self._pitch_ext0) >= _TWO_PI

    def _touching(self) -> bool:
        """Any contact point on the ground: the structure contacts of a glider do not
        set JSBSim's weight-on-wheels, so the ground-reaction forces tell."""
        p = self._props
        return (
            p.wow.get_double_value() > 0.5
            or p.gear_fx_lbs.get_double_value() != 0.0
            or p.gear_fz_lbs.get_double_value() != 0.0
        )

    def _track_pitch(self, theta: float, phi: float) -> None:
        """Accumulate pitch rotation through loops.

        Euler pitch only spans +-90 deg: over the top of a loop theta turns back while
        roll jumps by 180 deg. The angle atan2(sin(theta), cos(theta) cos(phi)) of the
        nose in the aircraft's plane of symmetry runs on continuously instead (it is
        theta when wings level, 180 deg - theta when inverted, and passes the vertical
        smoothly at any roll), so its unwrapped change counts loops. Circling keeps it
        near theta; an aileron roll returns it to where it began.
        """
        ext = math.atan2(math.sin(theta), math.cos(theta) * math.cos(phi))
        self._pitch_ext += un.wrap_pi(ext - self._pitch_prev)
        self._pitch_prev = ext

    def _make_state(self) -> PlantState:
        p = self._props
        ft = un.M_PER_FT
        vn, ve, vd = (
            p.v_north_fps.get_double_value() * ft,
            p.v_east_fps.get_double_value() * ft,
            p.v_down_fps.get_double_value() * ft,
        )
        wn, we, wd = (
            p.total_wind_north_fps.get_double_value() * ft,
            p.total_wind_east_fps.get_double_value() * ft,
            p.total_wind_down_fps.get_double_value() * ft,
        )
        an, ae, ad = vn - wn, ve - we, vd - wd
        height = p.height_m.get_double_value()
        values = (vn, ve, vd, wn, we, wd, height)
        if not all(math.isfinite(x) for x in values):
            self._diverged = True
            raise PlantDivergedError(f"JSBSim returned non-finite velocities or winds: {values}")
        return PlantState(
            time_s=self._t0 + p.sim_time_s.get_double_value(),
            airspeed_mps=p.vt_fps.get_double_value() * ft,
            climb_mps=-vd,
            bank_rad=p.phi_rad.get_double_value(),
            alpha_rad=p.alpha_rad.get_double_value(),
            beta_rad=p.beta_rad.get_double_value(),
            pitch_rad=p.theta_rad.get_double_value(),
            heading_rad=math.atan2(ae, an) % _TWO_PI,
            flight_path_rad=math.atan2(-ad, math.hypot(an, ae)),
            north_m=p.north_m.get_double_value(),
            east_m=p.east_m.get_double_value(),
            height_m=height,
            vel_north_mps=vn,
            vel_east_mps=ve,
            wind_north_mps=wn,
            wind_east_mps=we,
            wind_down_mps=wd,
            ground_contact=height <= 0.0 or self._touching(),
            pitch_loop=abs(self._pitch_ext - self._pitch_ext0) >= _TWO_PI,
        )
