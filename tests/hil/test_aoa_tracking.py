"""The AoA a policy commands is the AoA the JSBSim glider flies, through ArduPlane's
Euler attitude hold: the bridge's pitch target (from the telemetry) against the SITL's
attitude hold (from the plant's true air-relative flight path), in still air and in the
thermal core, at bank 0-50 deg. Stepped by hand, with the telemetry packed and parsed
as on the wire at 10 Hz, so a 40 s flight takes well under a second."""

from __future__ import annotations

import math

import numpy as np
import pytest

from thermalsoar.envs.atmosphere import Atmosphere, ThermalConfig
from thermalsoar.envs.attitude import attitude_target
from thermalsoar.envs.jsbsim_plant import JSBSimPlant
from thermalsoar.envs.observation import theta_rad
from thermalsoar.envs.plant import InitialCondition
from thermalsoar.hil import ardupilot as ap
from thermalsoar.hil import sitl_messages as sm
from thermalsoar.hil.mav import mavlink
from thermalsoar.hil.sitl import SitlOptions, SitlVehicle
from thermalsoar.hil.telemetry import TELEMETRY_MESSAGES, TelemetryCache

pytestmark = pytest.mark.slow
CORE_UPDRAFT_MPS = 1.8  # the core of the default thermal at 500 m (2.3 m/s at the centre)
AIRSPEED_MPS = 12.0
#: the attitude hold is measured with ArduPlane's limits out of the way (50 deg of bank and
#: 20 deg of AoA need more than its stock 45 deg roll limit)
RAISED_LIMITS = {"roll_limit_deg": 60.0, "pitch_max_deg": 45.0, "pitch_min_deg": -45.0}


def old_pitch_target(bank: float, alpha: float, tel: TelemetryCache) -> tuple[float, float]:
    """The bridge's former mapping: pitch = AoA + asin(climb / airspeed)."""
    return bank, alpha + math.asin(max(-1.0, min(1.0, tel.climb_mps() / tel.airspeed_mps())))


class Rig:
    """A JSBSim SITL vehicle in GUIDED and a bridge-side telemetry cache, 10 Hz each way."""

    def __init__(self, port: int, bank_deg: float, alpha_deg: float, core: bool, wind_mps: float = 0.0) -> None:
        bank = math.radians(bank_deg)
        radius = AIRSPEED_MPS**2 / (9.81 * math.tan(bank)) if bank_deg else 0.0
        # turning: a circle about the thermal's centre; straight: a pass through it
        start = (radius, 0.0, math.pi / 2) if bank_deg else (-40.0, 0.0, 0.0)
        initial = InitialCondition(
            north_m=start[0],
            east_m=start[1],
            heading_rad=start[2],
            height_m=500.0,
            airspeed_mps=AIRSPEED_MPS,
            flight_path_rad=math.radians(-4.0),
            bank_rad=bank,
            alpha_rad=math.radians(alpha_deg),
        )
        atmosphere = Atmosphere(ThermalConfig(w_star_mps=5.0 if core else 0.0), wind_mps)
        self.vehicle = SitlVehicle(
            JSBSimPlant(),
            atmosphere,
            initial,
            f"udpin:127.0.0.1:{port}",
            SitlOptions(initial_mode=ap.GUIDED, **RAISED_LIMITS),
        )
        self.companion = mavlink.MAVLink(None, srcSystem=1, srcComponent=191)
        self.parser = mavlink.MAVLink(None)
        self.telemetry = TelemetryCache()
        self.commands = (bank, math.radians(alpha_deg))

    def _wire(self, msg, mav):
        return self.parser.decode(bytearray(msg.pack(mav)))

    def fly(self, seconds: float, target=None, settle_s: float = 8.0) -> dict[str, np.ndarray]:
        """Fly, re-targeting at 10 Hz; per-frame records after ``settle_s``."""
        v = self.vehicle
        out: dict[str, list[float]] = {
            "alpha_err_deg": [],
            "updraft_mps": [],
            "bank_deg": [],
            "course_err_deg": [],
            "theta_err_deg": [],
            "yaw_minus_course_deg": [],
        }
        next_send = 0.0
        for _ in range(round(seconds / v.options.frame_s)):
            t = v.sim_time_s
            if t + 1e-9 >= next_send:
                next_send += 0.1
                for name in TELEMETRY_MESSAGES:
                    self.telemetry.update(self._wire(sm.encode(v, name), v.mav), t)
                bank, alpha = self.commands
                if target is None:
                    roll, pitch = attitude_target(
                        bank, alpha, self.telemetry.flight_path_rad(), "body", roll_now_rad=self.telemetry.roll_rad()
                    )  # as the bridge does
                else:
                    roll, pitch = target(bank, alpha, self.telemetry)
                q = ap.euler_to_quaternion(roll, pitch, 0.0)
                v.handle(
                    self._wire(
                        self.companion.set_attitude_target_encode(0, 1, 1, ap.ROLL_PITCH_TYPE_MASK, q, 0, 0, 0, 0),
                        self.companion,
                    )
                )
                sample = self.telemetry.sample("air")
                s = v.state  # the telemetry of this instant
                if t >= settle_s:
                    out["course_err_deg"].append(
                        math.degrees(math.remainder(sample.heading_rad - s.heading_rad, 2 * math.pi))
                    )
                    want = theta_rad(s.heading_rad, s.wind_north_mps, s.wind_east_mps, s.bank_rad)
                    got = theta_rad(sample.heading_rad, sample.wind_north_mps, sample.wind_east_mps, sample.bank_rad)
                    out["theta_err_deg"].append(math.degrees(math.remainder(got - want, 2 * math.pi)))
                    out["yaw_minus_course_deg"].append(
                        math.degrees(math.remainder(self.telemetry.yaw_rad() - s.heading_rad, 2 * math.pi))
                    )
            v.step()
            if v.sim_time_s >= settle_s:
                out["alpha_err_deg"].append(math.degrees(v.state.alpha_rad - self.commands[1]))
                out["updraft_mps"].append(v.state.updraft_mps)
                out["bank_deg"].append(math.degrees(v.state.bank_rad))
        v.close()
        return {k: np.array(x) for k, x in out.items()}


CASES = [(0, 12), (25, 12), (50, 12), (50, 20)]


@pytest.mark.parametrize("core", [False, True], ids=["still_air", "thermal_core"])
@pytest.mark.parametrize(("bank_deg", "alpha_deg"), CASES)
def test_flown_aoa_is_the_commanded_aoa(port, bank_deg, alpha_deg, core):
    rig = Rig(port, bank_deg, alpha_deg, core)
    # straight, the pass through the core is short: measure from 2 s, while in the core
    d = rig.fly(30.0, settle_s=2.0 if core and bank_deg == 0 else 8.0)
    sel = d["updraft_mps"] > CORE_UPDRAFT_MPS if core else np.ones(len(d["updraft_mps"]), bool)
    assert sel.sum() >= 40, "too little time in the measured air"
    err = d["alpha_err_deg"][sel]
    assert np.max(np.abs(err)) < 1.5, (bank_deg, alpha_deg, core, np.max(np.abs(err)))
    assert np.all(np.abs(d["bank_deg"][sel] - bank_deg) < 2.0)  # JSBSim's roll loop settles slowly


def test_the_former_pitch_mapping_misses_the_aoa_by_far(port):
    """A control: pitch = AoA + asin(climb / airspeed) at bank 50 in the core flies about
    18 deg more AoA than asked (the SITL does not undo the bridge's formula)."""
    d = Rig(port, 50, 12, core=True).fly(25.0, target=old_pitch_target)
    assert np.mean(d["alpha_err_deg"][d["updraft_mps"] > CORE_UPDRAFT_MPS]) > 5.0


def test_policy_theta_is_the_air_relative_course_in_a_banked_turn(port):
    """In a 50 deg turn at 20 deg AoA in a 3 m/s wind the nose is about 15 deg inside the
    air path; the course and theta the bridge hands the policy are the air path's."""
    d = Rig(port, 50, 20, core=False, wind_mps=3.0).fly(20.0, settle_s=5.0)
    assert np.all(np.abs(d["yaw_minus_course_deg"]) > 10.0)  # ATTITUDE.yaw is not the course
    assert np.max(np.abs(d["course_err_deg"])) < 0.05
    assert np.max(np.abs(d["theta_err_deg"])) < 0.05
