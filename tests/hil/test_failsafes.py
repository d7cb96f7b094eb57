"""Bridge failsafes against a fake vehicle written with pymavlink, in real time."""

from __future__ import annotations

import math
import threading
import time

import numpy as np
import pytest

from thermalsoar.envs.errors import LinkTimeoutError
from thermalsoar.hil import ardupilot as ap
from thermalsoar.hil.bridge import Bridge, BridgeOptions
from thermalsoar.hil.flightlog import DecisionLog, read_log
from thermalsoar.hil.link import VehicleLink
from thermalsoar.hil.mav import drain, mavlink, open_connection
from thermalsoar.hil.policy import load_agent


class FakeVehicle:
    """Heartbeats and telemetry of a gliding ArduPlane, with switches to break them."""

    def __init__(self, port: int) -> None:
        self.conn = open_connection(f"udpin:127.0.0.1:{port}", 1, 1)
        self.foreign = mavlink.MAVLink(self.conn, srcSystem=2, srcComponent=1)
        self.t0 = time.monotonic()
        self.targets: list[float] = []  # arrival times of SET_ATTITUDE_TARGET
        self.telemetry_on = True
        self.airspeed = 14.0
        self.heartbeat_on = True
        #: parameters it answers (like ArduPilot, it is silent about any other name)
        self.params = {"ROLL_LIMIT_DEG": 55.0, "PTCH_LIM_MAX_DEG": 25.0, "PTCH_LIM_MIN_DEG": -20.0}

    def now(self) -> float:
        return time.monotonic() - self.t0

    def run_for(self, seconds: float, foreign_noise: bool = False) -> None:
        end = self.now() + seconds
        next_tel = next_hb = self.now()
        rng = np.random.default_rng(0)
        while (t := self.now()) < end:
            for msg in drain(self.conn, 0.005):
                if msg.get_type() == "SET_ATTITUDE_TARGET":
                    self.targets.append(t)
                elif msg.get_type() == "COMMAND_LONG":
                    self.conn.mav.command_ack_send(msg.command, mavlink.MAV_RESULT_ACCEPTED)
                elif msg.get_type() == "PARAM_REQUEST_READ" and msg.param_id in self.params:
                    names = list(self.params)
                    self.conn.mav.param_value_send(
                        msg.param_id.encode(),
                        self.params[msg.param_id],
                        mavlink.MAV_PARAM_TYPE_REAL32,
                        len(names),
                        names.index(msg.param_id),
                    )
            if t >= next_hb:
                next_hb += 0.5
                if self.heartbeat_on:
                    self.conn.mav.heartbeat_send(
                        mavlink.MAV_TYPE_FIXED_WING,
                        mavlink.MAV_AUTOPILOT_ARDUPILOTMEGA,
                        1,
                        ap.GUIDED,
                        mavlink.MAV_STATE_ACTIVE,
                    )
                if foreign_noise:  # another vehicle in MANUAL with broken telemetry, and line noise
                    self.foreign.heartbeat_send(
                        mavlink.MAV_TYPE_FIXED_WING,
                        mavlink.MAV_AUTOPILOT_ARDUPILOTMEGA,
                        1,
                        ap.MANUAL,
                        mavlink.MAV_STATE_ACTIVE,
                    )
                    self.foreign.vfr_hud_send(math.nan, 0, 0, 0, 0, math.nan)
                    self.conn.write(bytes(rng.integers(0, 256, size=80, dtype=np.uint8)))
            if t >= next_tel:
                next_tel += 0.05
                if self.telemetry_on:
                    self.send_telemetry(t)

    def send_telemetry(self, t: float) -> None:
        ms = int(t * 1000)
        mav = self.conn.mav
        mav.attitude_send(ms, 0.1, 0.0, 1.0, 0, 0, 0)
        mav.global_position_int_send(ms, -353632610, 1491652300, 1084000, 500000, 1400, 0, 80, 0)
        mav.vfr_hud_send(self.airspeed, 14.0, 57, 0, 1084.0, -0.8)
        mav.wind_send(180.0, 2.0, 0.0)
        mav.aoa_ssa_send(ms * 1000, 6.0, 0.0)


@pytest.mark.slow
def test_stale_non_finite_and_heartbeat_loss_stop_commands(port, tmp_path):
    vehicle = FakeVehicle(port)
    policy, config, _ = load_agent("circling")
    link = VehicleLink(f"udpout:127.0.0.1:{port}", tlog_path=tmp_path / "b.tlog")
    log = DecisionLog(tmp_path / "b.csv", (config.memory + 1) * len(config.observation), len(config.actions))
    bridge = Bridge(link, policy, config, BridgeOptions(connect_timeout_s=10.0), log)
    thread = threading.Thread(target=bridge.run, daemon=True)
    thread.start()
    try:
        vehicle.run_for(3.0, foreign_noise=True)  # healthy, with a foreign vehicle and noise around
        t_stale = vehicle.now()
        vehicle.telemetry_on = False
        vehicle.run_for(3.0)
        vehicle.telemetry_on = True
        t_back = vehicle.now()
        vehicle.run_for(2.0)
        t_nan = vehicle.now()
        vehicle.airspeed = math.nan
        vehicle.run_for(1.5)
        vehicle.airspeed = 14.0
        vehicle.run_for(1.5)
        t_hb = vehicle.now()
        vehicle.heartbeat_on = False
        vehicle.run_for(4.0)
    finally:
        bridge.stop()
        thread.join(5.0)
        link.close()
        log.close()
        vehicle.conn.close()
    targets = np.array(vehicle.targets)
    rows = read_log(tmp_path / "b.csv")
    events = [(r["kind"], r["reason"]) for r in rows if r["kind"] != "decision"]
    failsafes = [reason for kind, reason in events if kind == "failsafe"]
    assert len(failsafes) == 3, events
    assert "telemetry stale" in failsafes[0] and "non-finite observation: airspeed" in failsafes[1]
    assert "heartbeat lost" in failsafes[2]
    assert bridge.summary.ignored_messages > 0  # the foreign vehicle's messages
    # commanded at >= 5 Hz while healthy (the first second includes the stream requests)
    healthy = ((targets > 1.5) & (targets < t_stale)).sum() / (t_stale - 1.5)
    assert healthy >= 5.0
    # nothing sent from 2 s (+ margin) after the telemetry stopped until it came back
    assert not ((targets > t_stale + 2.2) & (targets < t_back)).any()
    assert ((targets > t_back + 0.5) & (targets < t_nan)).sum() >= 5  # resumed
    assert not ((targets > t_nan + 0.2) & (targets < t_nan + 1.5)).any()
    assert ((targets > t_nan + 2.0) & (targets < t_hb)).any()  # resumed again
    assert not (targets > t_hb + 3.7).any()  # last heartbeat <= 0.5 s before t_hb, 3 s timeout


def test_no_heartbeat_raises_link_timeout(port):
    link = VehicleLink(f"udpout:127.0.0.1:{port}")
    t = time.monotonic()
    with pytest.raises(LinkTimeoutError):
        link.wait_vehicle(0.5)
    assert time.monotonic() - t < 2.0
    link.close()
