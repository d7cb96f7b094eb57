"""The bridge's link speaks as a component of the vehicle it flies, and its decision log
survives a kill."""

from __future__ import annotations

import time

import numpy as np
import pytest

from thermalsoar.envs.errors import LinkTimeoutError
from thermalsoar.envs.observation import SensorSample
from thermalsoar.hil.flightlog import DecisionLog, read_log
from thermalsoar.hil.link import ONBOARD_COMPUTER_COMPID, VehicleLink
from thermalsoar.hil.mav import drain, mavlink, open_connection


def heartbeats_from_link(vehicle, link, seconds=1.5):
    """(sysid, compid) of the link's heartbeats as the vehicle receives them."""
    seen = set()
    end = time.monotonic() + seconds
    while time.monotonic() < end:
        link._last_own_heartbeat = -1e9  # one now
        link.heartbeat_tick()
        for m in drain(vehicle, 0.05):
            if m.get_type() == "HEARTBEAT":
                seen.add((m.get_srcSystem(), m.get_srcComponent()))
        link.poll(0.0)
    return seen


@pytest.mark.parametrize("override", [None, 200])
def test_link_takes_the_vehicles_system_id_once_it_is_seen(port, override):
    vehicle = open_connection(f"udpin:127.0.0.1:{port}", 42, 1)
    link = VehicleLink(f"udpout:127.0.0.1:{port}", source_system=override)
    try:
        assert heartbeats_from_link(vehicle, link, 0.3) == {(override or 255, ONBOARD_COMPUTER_COMPID)}
        deadline = time.monotonic() + 5.0
        while link.target_system is None and time.monotonic() < deadline:
            vehicle.mav.heartbeat_send(mavlink.MAV_TYPE_FIXED_WING, mavlink.MAV_AUTOPILOT_ARDUPILOTMEGA, 1, 15, 4)
            try:
                link.wait_vehicle(0.2)
            except LinkTimeoutError:
                continue
        assert link.target_system == 42
        drain(vehicle, 0.1)
        assert heartbeats_from_link(vehicle, link, 0.3) == {(override or 42, ONBOARD_COMPUTER_COMPID)}
        link.send_attitude_target(0.1, 0.05)
        targets = [m for m in drain(vehicle, 0.3) if m.get_type() == "SET_ATTITUDE_TARGET"]
        assert targets and targets[-1].get_srcSystem() == (override or 42)
        assert targets[-1].type_mask == 0xC4  # roll and pitch only
    finally:
        link.close()
        vehicle.close()


def test_every_decision_is_on_disk_as_soon_as_it_is_made(tmp_path):
    """Read back while the log is still open, as after a SIGKILL (nothing flushed at exit)."""
    log = DecisionLog(tmp_path / "b.csv", n_obs=3, n_actions=2)
    sample = SensorSample(14.0, -0.8, 0.5, 0.2, 1.0, 2.0, 0.0)
    for step in range(3):
        log.decision(
            mono_s=float(step),
            vehicle_time_s=float(step),
            mode="GUIDED",
            step=step,
            obs_reset=step == 0,
            sample=sample,
            height_m=500.0,
            gamma_rad=-0.05,
            prev_commands=(0.0, 0.1, 0.0),
            action=np.array([0.5, -0.5]),
            commands=(0.1, 0.2, 0.0),
            roll_target_rad=0.1,
            pitch_target_rad=0.15,
            latency_ms=0.4,
            observation=np.zeros(3),
        )
        rows = read_log(tmp_path / "b.csv")
        assert [r["step"] for r in rows] == list(range(step + 1))
    log.close()


def test_messages_that_come_with_an_ack_are_kept_with_their_arrival_time(port):
    """The bridge's first decision once used telemetry a second old (vehicle time): the
    messages that came in the same batch as a COMMAND_ACK were dropped. They are kept, in
    order, stamped with when they arrived, not when the control loop got to them."""
    vehicle = open_connection(f"udpin:127.0.0.1:{port}", 1, 1)
    link = VehicleLink(f"udpout:127.0.0.1:{port}")
    try:
        deadline = time.monotonic() + 5.0
        while link.target_system is None and time.monotonic() < deadline:
            drain(vehicle, 0.05)  # learns where the link is from its heartbeat
            vehicle.mav.heartbeat_send(mavlink.MAV_TYPE_FIXED_WING, mavlink.MAV_AUTOPILOT_ARDUPILOTMEGA, 1, 15, 4)
            try:
                link.wait_vehicle(0.2)
            except LinkTimeoutError:
                link._last_own_heartbeat = -1e9  # another heartbeat now
        drain(vehicle, 0.1)
        link.poll(0.1)
        vehicle.mav.command_ack_send(mavlink.MAV_CMD_DO_SET_MODE, mavlink.MAV_RESULT_ACCEPTED)
        for ms in (100, 200, 300):  # right behind the ack: one batch on the socket
            vehicle.mav.vfr_hud_send(15.0 + ms / 1000.0, 14.0, 0, 0, 500.0, -1.0)
        time.sleep(0.05)
        arrived_by = time.monotonic()
        assert link.command_long(mavlink.MAV_CMD_DO_SET_MODE, [1, 15]) == mavlink.MAV_RESULT_ACCEPTED
        time.sleep(0.1)
        kept = [m for m in link.poll(0.0) if m.get_type() == "VFR_HUD"]
        assert [round(m.airspeed, 3) for m in kept] == [15.1, 15.2, 15.3]
        assert all(m.arrival_s <= arrived_by + 0.05 for m in kept)
    finally:
        link.close()
        vehicle.close()
