"""SITL vehicle and bridge in separate processes, over loopback UDP, at 5x speed-up (conftest.SPEEDUP)."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from thermalsoar.envs.config import EnvConfig
from thermalsoar.envs.observation import ObservationBuilder
from thermalsoar.hil import ardupilot as ap
from thermalsoar.hil.flightlog import decision_arrays, read_log, sample_from_row
from thermalsoar.hil.mav import mavlink, mavutil
from thermalsoar.hil.policy import load_agent, replay_actions

from .conftest import bridge_csv, ground_station, read_sitl, wait_for_decisions

pytestmark = pytest.mark.slow


def test_bridge_flies_circling_and_climbs_like_the_env(sitl_and_bridge, tmp_path):
    flight = sitl_and_bridge(95, bridge_duration_s=85)
    out = flight.finish(120, 30)
    assert flight.bridge.returncode == 0, out
    rows = read_log(bridge_csv(tmp_path / "logs"))
    d = decision_arrays(rows)
    assert len(d["obs"]) >= 80, out
    veh = read_sitl(tmp_path / "sitl.csv")
    guided = veh["mode"] == "GUIDED"
    assert guided.any()
    # it climbs in the thermal
    t_guided = veh["time_s"][guided][0]
    climb = (veh["height_m"][-1] - veh["height_m"][guided][0]) / (veh["time_s"][-1] - t_guided)
    assert climb > 0.3, climb
    # the vehicle saw >= 5 Hz of attitude targets (simulated time) while commanded
    span = veh["time_s"][guided][-1] - t_guided
    assert veh["targets_rx"][-1] / span >= 5.0
    # the decisions are the policy's on the logged observations
    policy, config, _ = load_agent("circling")
    np.testing.assert_allclose(replay_actions(policy, d["obs"], d["prev_commands"]), d["action"], atol=1e-6)
    # and the observations are the env's builder applied to the logged samples
    builder = ObservationBuilder(config.observation, config.memory)
    for i in range(len(d["obs"])):
        s = sample_from_row(d, i)
        obs = builder.reset(s) if d["obs_reset"][i] else builder.push(s)
        np.testing.assert_allclose(obs, d["obs"][i], atol=1e-6)
    # the samples decode the vehicle's true state at that sim time; a message of a frame
    # before may still be the newest of its kind (they arrive one by one)
    idx = np.clip(np.searchsorted(veh["time_s"], d["vehicle_time_s"] - 2e-3), 2, len(veh["time_s"]) - 1)
    for name, tol in (("airspeed_mps", 1e-4), ("climb_mps", 1e-4), ("bank_rad", 1e-6), ("alpha_rad", 1e-6)):
        err = np.min([np.abs(d[name] - veh[name][idx - k]) for k in range(3)], axis=0)
        assert np.mean(err < tol) > 0.6 and err.max() < 0.1, (name, err)
    np.testing.assert_allclose(d["wind_north_mps"], 2.0, atol=1e-4)
    # the same controller in the env from the same start climbs at about the same rate
    from thermalsoar.envs.controllers import circling_controller
    from thermalsoar.envs.soaring_env import ThermalSoaringEnv

    # The env's clock starts at 0 where the vehicle's GUIDED starts at t_guided (later under
    # load): by then the vehicle's thermal has drifted with the 2 m/s wind, so the env starts
    # at the same place relative to the core, and at the same height.
    env = ThermalSoaringEnv(config=EnvConfig(episode_s=span, dynamics="air"))  # the SITL's formulation
    obs, info = env.reset(
        seed=0,
        options={
            "wind_mps": 2.0,
            "start": {
                "north_m": veh["north_m"][guided][0] - 2.0 * t_guided,
                "east_m": veh["east_m"][guided][0],
                "height_m": veh["height_m"][guided][0],
                "heading_rad": veh["heading_rad"][guided][0],
            },
        },
    )
    h0, c, done = info["height_m"], circling_controller(), False
    while not done:
        obs, _, term, trunc, info = env.step(c(obs, info))
        done = term or trunc
    env_climb = (info["height_m"] - h0) / info["time_s"]
    assert abs(climb - env_climb) < 0.2, (climb, env_climb)


def test_killed_bridge_leaves_the_vehicle_wings_level(sitl_and_bridge, tmp_path):
    flight = sitl_and_bridge(35)  # no bridge duration: it flies until killed
    wait_for_decisions(tmp_path / "logs", 12, 20)
    flight.bridge.kill()
    flight.finish(10, 30)
    veh = read_sitl(tmp_path / "sitl.csv")
    t_last = np.nanmax(veh["last_target_rx_s"])
    before = (veh["time_s"] > t_last - 2.0) & (veh["time_s"] <= t_last)
    assert np.all(np.abs(veh["bank_rad"][before]) > math.radians(20.0))  # it was circling
    after = veh["time_s"] >= t_last + ap.GUIDED_AXIS_TIMEOUT_S + 1.0  # + one decision
    assert after.sum() > 20
    assert np.all(np.abs(veh["bank_rad"][after]) < 1e-9) and not veh["roll_forced"][after].any()
    assert np.all(veh["mode"][after] == "GUIDED")


def test_leaving_guided_stops_the_commands(sitl_and_bridge, port, tmp_path):
    flight = sitl_and_bridge(40, bridge_duration_s=30)
    wait_for_decisions(tmp_path / "logs", 10, 20)
    with ground_station(port, 250) as pilot:
        pilot.mav.heartbeat_send(mavlink.MAV_TYPE_GCS, mavlink.MAV_AUTOPILOT_INVALID, 0, 0, 0)
        pilot.mav.set_mode_send(1, mavlink.MAV_MODE_FLAG_CUSTOM_MODE_ENABLED, ap.FBWA)
        out = flight.finish(60, 30)
    rows = read_log(bridge_csv(tmp_path / "logs"))
    kinds = [r["kind"] for r in rows]
    stop = next(i for i, r in enumerate(rows) if r["kind"] == "failsafe")
    assert "not GUIDED" in rows[stop]["reason"], out
    assert "decision" not in kinds[stop:]  # never resumed: the pilot keeps control
    # in the raw log, no attitude target went out after the FBWA heartbeat came in
    tlog = mavutil.mavlink_connection(str(sorted((tmp_path / "logs").glob("*.tlog"))[-1]))
    seen_guided, seen_fbwa, after = False, False, 0
    while (m := tlog.recv_match()) is not None:
        if m.get_type() == "HEARTBEAT" and m.get_srcSystem() == 1:
            seen_guided = seen_guided or m.custom_mode == ap.GUIDED
            seen_fbwa = seen_fbwa or (seen_guided and m.custom_mode == ap.FBWA)
        elif m.get_type() == "SET_ATTITUDE_TARGET" and seen_fbwa:
            after += 1
    assert seen_guided and seen_fbwa and after == 0
    veh = read_sitl(tmp_path / "sitl.csv")
    assert veh["mode"][-1] == "FBWA" and math.isfinite(veh["height_m"][-1])


def test_shipped_agent_flies_over_mavlink_and_climbs(sitl_and_bridge, tmp_path):
    """The shipped point-mass agent, loaded by the bridge from its zip (and flown with its
    run's env options), climbs in the SITL's thermal, and every decision it sent is the
    policy's action on the logged observation."""
    agent = Path(__file__).resolve().parents[2] / "training" / "agents" / "pointmass_air" / "model.zip"
    flight = sitl_and_bridge(95, bridge_duration_s=85, agent=str(agent))
    out = flight.finish(120, 30)
    assert flight.bridge.returncode == 0, out
    d = decision_arrays(read_log(bridge_csv(tmp_path / "logs")))
    assert len(d["obs"]) >= 80, out
    veh = read_sitl(tmp_path / "sitl.csv")
    guided = veh["mode"] == "GUIDED"
    climb = (veh["height_m"][-1] - veh["height_m"][guided][0]) / (veh["time_s"][-1] - veh["time_s"][guided][0])
    assert climb > 0.1, climb
    # on a stock ArduPlane's limits: the policy asks for more at times, the bridge plans
    # within them, so the vehicle has (next to) nothing to clip
    assert d["clipped"].sum() > 0 and "clipped to the vehicle's limits" in out
    forced = (veh["roll_forced"] == 1) | (veh["pitch_forced"] == 1)
    assert np.mean(veh["target_clipped"][forced]) < 0.005, np.sum(veh["target_clipped"][forced])
    policy, _, _ = load_agent(str(agent))
    np.testing.assert_allclose(replay_actions(policy, d["obs"], d["prev_commands"]), d["action"], atol=1e-5)
