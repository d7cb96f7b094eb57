"""MAVProxy, an independent MAVLink router and ground station, between the SITL vehicle
and the bridge: the bridge flies through it, and when a second ground station behind it
turns the telemetry down the bridge asks for its rates again, without a failsafe. They
start in the order hil/README.md gives: the router (``--daemon``) and the bridge first,
the vehicle with ``--wait-for-gcs`` last, so the router's first packet, which releases the
vehicle's clock, finds the bridge already waiting."""

from __future__ import annotations

import shutil
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

from thermalsoar.hil.flightlog import read_log
from thermalsoar.hil.mav import drain, mavlink, open_connection

from .conftest import (
    START,
    assert_commanded_throughout,
    bridge_csv,
    finish,
    free_udp_port,
    read_sitl,
    start_bridge,
    start_sitl,
    wait_for_decisions,
)

MAVPROXY = shutil.which("mavproxy.py") or str(Path(sys.executable).with_name("mavproxy.py"))


def start_mavproxy(vehicle_port: int, outs: list[int], cwd: Path) -> subprocess.Popen:
    cmd = [
        sys.executable,
        MAVPROXY,
        f"--master=udpout:127.0.0.1:{vehicle_port}",
        *[f"--out=udpin:127.0.0.1:{p}" for p in outs],
        "--daemon",
        "--non-interactive",
        "--default-modules=link",
        f"--state-basedir={cwd}",
    ]
    return subprocess.Popen(
        cmd, cwd=cwd, stdin=subprocess.DEVNULL, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True
    )


def wait_for_output(folder: Path, pattern: str, timeout_s: float) -> None:
    deadline = time.monotonic() + timeout_s
    while not list(folder.glob(pattern)):
        if time.monotonic() > deadline:
            pytest.fail(f"no {pattern} in {folder} within {timeout_s} s")
        time.sleep(0.05)


@pytest.mark.slow
def test_bridge_flies_through_mavproxy_and_reasserts_over_a_second_gcs(port, tmp_path):
    bridge_port, gcs_port = free_udp_port(), free_udp_port()
    router = start_mavproxy(port, [bridge_port, gcs_port], tmp_path)
    bridge = start_bridge(
        bridge_port,
        tmp_path / "logs",
        "--agent",
        "circling",
        "--allow-mode-switch",
        "--time-scale",
        "5",
        "--duration-s",
        "40",
    )
    wait_for_output(tmp_path / "logs", "bridge-*.tlog", 30.0)  # the bridge is up and listening
    sitl = start_sitl(
        port, tmp_path / "sitl.csv", "--plant", "pointmass", "--speedup", "5", "--duration-s", "50", *START
    )
    gcs = open_connection(f"udpout:127.0.0.1:{gcs_port}", 250, 190)
    try:
        wait_for_decisions(tmp_path / "logs", 5, 40)
        gcs.mav.heartbeat_send(mavlink.MAV_TYPE_GCS, mavlink.MAV_AUTOPILOT_INVALID, 0, 0, 0)
        boot_ms: list[int] = []
        asked_at_ms: list[int] = []
        deadline = time.monotonic() + 20.0
        while bridge.poll() is None and time.monotonic() < deadline:
            if boot_ms and not asked_at_ms and boot_ms[-1] - boot_ms[0] > 3000:
                gcs.mav.request_data_stream_send(1, 1, mavlink.MAV_DATA_STREAM_ALL, 2, 1)
                asked_at_ms.append(boot_ms[-1])
            for m in drain(gcs, 0.01):
                if m.get_type() == "ATTITUDE":
                    boot_ms.append(m.time_boot_ms)
        out = finish(bridge, 40)
    finally:
        gcs.close()
        router.terminate()
        finish(router, 10)
    finish(sitl, 30)
    assert bridge.returncode == 0, out
    assert boot_ms, "no telemetry reached the second ground station through MAVProxy"
    rows = read_log(bridge_csv(tmp_path / "logs"))
    decisions = [r for r in rows if r["kind"] == "decision"]
    assert len(decisions) >= 20
    assert not [r for r in rows if r["kind"] == "failsafe"]
    streams = [r for r in rows if r["kind"] == "streams"]
    assert any(not r["healthy"] for r in streams), [r["reason"] for r in streams]
    assert any(r["healthy"] for r in streams[1:]), [r["reason"] for r in streams]
    # after the re-assertion the ATTITUDE stream is back near 10 Hz of vehicle time
    t = np.array(boot_ms) * 1e-3
    t0 = asked_at_ms[0] * 1e-3
    later = t[(t > t0 + 5.0) & (t < t0 + 9.0)]
    assert len(later) >= 0.8 * 10 * 4.0, np.diff(later)
    # the vehicle got attitude targets through the router throughout, from its first seconds on
    assert_commanded_throughout(tmp_path / "sitl.csv")
    veh = read_sitl(tmp_path / "sitl.csv")
    assert veh["time_s"][veh["mode"] == "GUIDED"][0] < 3.0
