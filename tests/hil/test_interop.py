"""The SITL vehicle against an independent MAVLink implementation: MAVSDK's native
binding (a dev dependency), on loopback, at 5x speed-up.

MAVSDK sees a fixed-wing ArduPilot autopilot, reads its telemetry and parameters
(refused sets come back as MAVSDK's own READ_ONLY, unknown names as DOES_NOT_EXIST at
once), arms it and has a disarm in flight refused, and flies it with offboard
attitude setpoints: offboard start selects GUIDED and the vehicle holds the Euler
attitude asked for, within ArduPlane's limits (ROLL_LIMIT_DEG read through MAVSDK: a 50 deg
roll is held at 45 deg x cos(pitch) until MAVSDK raises the limit to 70); when the
setpoints stop, ArduPlane's 3 s lapse returns it to wings level in GUIDED.
"""

from __future__ import annotations

import math
import time

import numpy as np
import pytest
from mavsdk import Autopilot, ComponentType, Configuration, ConnectionResult, Mavsdk, Vehicle
from mavsdk.logging import log_subscribe
from mavsdk.plugins.action import Action, ActionError, ActionResult
from mavsdk.plugins.offboard import Attitude, Offboard
from mavsdk.plugins.param import Param, ParamError, ParamResult
from mavsdk.plugins.telemetry import FlightMode, LandedState, Telemetry

from thermalsoar.envs.units import DEFAULT_ORIGIN
from thermalsoar.hil import ardupilot as ap

from .conftest import finish, read_sitl, start_sitl

pytestmark = pytest.mark.slow
SPEEDUP = 5.0


def wait_for(predicate, timeout_s: float, what: str) -> None:
    deadline = time.monotonic() + timeout_s
    while not predicate():
        if time.monotonic() > deadline:
            pytest.fail(f"MAVSDK: no {what} within {timeout_s} s")
        time.sleep(0.05)


@pytest.fixture
def quiet_mavsdk():
    log_subscribe(lambda level, message, file, line: True)  # keep MAVSDK's console log out of the test output


def test_mavsdk_reads_commands_and_flies_the_sitl(port, tmp_path, quiet_mavsdk):
    sitl = start_sitl(
        port,
        tmp_path / "sitl.csv",
        "--plant",
        "pointmass",
        "--speedup",
        str(SPEEDUP),
        "--mode",
        "MANUAL",
        "--duration-s",
        "300",
    )
    mav = Mavsdk(Configuration.create_with_component_type(ComponentType.GROUND_STATION))
    try:
        assert mav.add_any_connection(f"udpout://127.0.0.1:{port}") == ConnectionResult.SUCCESS
        system = mav.first_autopilot(10.0)
        assert system is not None, "MAVSDK found no autopilot"
        assert (system.autopilot_type(), system.vehicle_type()) == (Autopilot.ARDUPILOT, Vehicle.FIXED_WING)

        tel = Telemetry(system)
        wait_for(
            lambda: (
                tel.landed_state() == LandedState.IN_AIR and math.isfinite(tel.position().latitude_deg) and tel.armed()
            ),
            10.0,
            "telemetry",
        )
        pos = tel.position()
        assert pos.latitude_deg == pytest.approx(DEFAULT_ORIGIN[0], abs=0.01)
        assert pos.relative_altitude_m == pytest.approx(500.0, abs=20.0)
        assert tel.armed() and tel.in_air() and tel.flight_mode() == FlightMode.MANUAL

        par = Param(system)
        assert par.get_param_float("FBWA_AOA_DEG") == 6.0
        par.set_param_float("FBWA_AOA_DEG", 7.0)
        assert par.get_param_float("FBWA_AOA_DEG") == 7.0
        with pytest.raises(ParamError) as refused:
            par.set_param_float("SIM_SPEEDUP", 50.0)
        assert refused.value.result == ParamResult.READ_ONLY
        t0 = time.monotonic()
        with pytest.raises(ParamError) as unknown:
            par.get_param_float("NO_SUCH_PARAM")
        assert unknown.value.result == ParamResult.DOES_NOT_EXIST and time.monotonic() - t0 < 1.0
        assert len(par.get_all_params().float_params) == 10
        assert (
            par.get_param_float("ROLL_LIMIT_DEG"),
            par.get_param_float("PTCH_LIM_MAX_DEG"),
            par.get_param_float("PTCH_LIM_MIN_DEG"),
        ) == (45.0, 20.0, -25.0)
        with pytest.raises(ParamError) as out_of_range:
            par.set_param_float("PTCH_LIM_MAX_DEG", 120.0)  # documented range 0..90
        assert out_of_range.value.result != ParamResult.SUCCESS

        action = Action(system)
        action.arm()
        with pytest.raises(ActionError) as disarm:
            action.disarm()
        assert disarm.value.result == ActionResult.FAILED and tel.armed()

        offboard = Offboard(system)
        offboard.set_attitude(Attitude(30.0, 5.0, 0.0, 0.0))
        offboard.start()  # MAVSDK selects GUIDED on ArduPlane
        wait_for(
            lambda: abs(tel.attitude_euler().roll_deg - 30.0) < 0.5 and abs(tel.attitude_euler().pitch_deg - 5.0) < 0.5,
            5.0,
            "attitude held",
        )
        # beyond the stock roll limit: held at 45 deg x cos(5 deg), until the limit is raised
        offboard.set_attitude(Attitude(50.0, 5.0, 0.0, 0.0))
        clipped_roll = 45.0 * math.cos(math.radians(5.0))
        wait_for(lambda: abs(tel.attitude_euler().roll_deg - clipped_roll) < 0.5, 5.0, "roll held at the limit")
        time.sleep(2.0 / SPEEDUP)
        assert abs(tel.attitude_euler().roll_deg - clipped_roll) < 0.5
        par.set_param_float("ROLL_LIMIT_DEG", 70.0)
        assert par.get_param_float("ROLL_LIMIT_DEG") == 70.0
        wait_for(lambda: abs(tel.attitude_euler().roll_deg - 50.0) < 0.5, 5.0, "50 deg of roll")
        time.sleep(3.0 / SPEEDUP)  # 3 s more of offboard flight
    finally:
        mav.destroy()  # the setpoint stream ends here
    time.sleep((ap.GUIDED_AXIS_TIMEOUT_S + 3.0) / SPEEDUP)
    sitl.terminate()
    finish(sitl, 20)
    veh = read_sitl(tmp_path / "sitl.csv")
    t_last = np.nanmax(veh["last_target_rx_s"])
    held = (veh["time_s"] > t_last - 2.0) & (veh["time_s"] <= t_last)
    assert np.all(np.abs(np.degrees(veh["roll_rad"][held]) - 50.0) < 0.5)
    at_limit = (veh["mode"] == "GUIDED") & (veh["target_clipped"] == 1)
    assert at_limit.any() and np.all(np.degrees(veh["roll_target_rad"][at_limit]) < 45.0 + 1e-9)
    assert np.all(veh["roll_forced"][held] == 1) and np.all(veh["pitch_forced"][held] == 1)
    after = veh["time_s"] >= t_last + ap.GUIDED_AXIS_TIMEOUT_S + 0.1
    assert after.sum() >= 10
    assert np.all(np.abs(veh["roll_rad"][after]) < 1e-3) and not veh["roll_forced"][after].any()
    assert np.all(veh["mode"][after] == "GUIDED")
