"""Helpers for the MAVLink tests: free loopback ports, the two processes (the SITL vehicle
and the bridge) and what they log.

The two-process tests all fly the same set-up: the point-mass SITL vehicle at START,
waiting for a ground station on a free loopback port, and the bridge connecting to it;
``sitl_and_bridge`` starts that pair and always stops it, and ``ground_station`` is a
second MAVLink station on the vehicle's port (a pilot or another GCS).
"""

from __future__ import annotations

import contextlib
import csv
import socket
import subprocess
import sys
import time
from collections.abc import Callable, Iterator, Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pytest

from thermalsoar.hil import ardupilot as ap
from thermalsoar.hil.mav import open_connection

#: the speed-up of the SITL vehicle in the two-process tests, and the bridge's time scale:
#: one a loaded two-core machine keeps (at 10x a stall of 0.2 s of wall time already reads
#: as stale telemetry; at 5x it takes 0.4 s)
SPEEDUP = "5"
#: where the two-process tests start the vehicle: south-west of the SITL's thermal, in a
#: 2 m/s north wind
START = ("--start-north-m", "-30", "--start-east-m", "-25", "--heading-deg", "0", "--wind-mps", "2")


def free_udp_port() -> int:
    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def start_sitl(port: int, log: Path, *args: str) -> subprocess.Popen:
    cmd = [
        sys.executable,
        "-m",
        "thermalsoar.hil.sitl_cli",
        "--listen",
        f"udpin:127.0.0.1:{port}",
        "--log",
        str(log),
        "--log-hz",
        "20",
        "--wait-for-gcs",
        *args,
    ]
    return subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)


def start_bridge(port: int, log_dir: Path, *args: str) -> subprocess.Popen:
    cmd = [
        sys.executable,
        "-m",
        "thermalsoar.hil.bridge_cli",
        "--connect",
        f"udpout:127.0.0.1:{port}",
        "--log-dir",
        str(log_dir),
        "--connect-timeout-s",
        "20",
        *args,
    ]
    return subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)


def finish(proc: subprocess.Popen, timeout_s: float) -> str:
    """Wait for a process (killing it on timeout) and return its output."""
    try:
        out, _ = proc.communicate(timeout=timeout_s)
    except subprocess.TimeoutExpired:
        proc.kill()
        out, _ = proc.communicate()
        pytest.fail(f"process did not finish in {timeout_s} s:\n{out}")
    return out


def stop(proc: subprocess.Popen) -> None:
    """Kill a process that is still running and reap it (a no-op once it has finished)."""
    if proc.poll() is None:
        proc.kill()
    proc.communicate()


def read_sitl(path: Path) -> dict[str, np.ndarray]:
    """The SITL vehicle's CSV log as columns (floats, and the mode names)."""
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    out = {k: np.array([float(r[k]) for r in rows]) for k in rows[0] if k != "mode"}
    out["mode"] = np.array([r["mode"] for r in rows])
    return out


def bridge_csv(log_dir: Path) -> Path:
    """The newest bridge session log in log_dir."""
    found = sorted(log_dir.glob("bridge-*.csv"))
    assert found, f"no bridge log in {log_dir}"
    return found[-1]


def wait_for_decisions(log_dir: Path, n: int, timeout_s: float) -> None:
    """Wait (in wall time) until the bridge has logged n decisions: it is connected and
    commanding."""
    deadline = time.monotonic() + timeout_s
    while time.monotonic() < deadline:
        files = sorted(log_dir.glob("bridge-*.csv"))
        if files and files[-1].read_text().count("\ndecision,") >= n:
            return
        time.sleep(0.05)
    pytest.fail(f"fewer than {n} decisions within {timeout_s} s")


def targets_per_vehicle_second(sitl_log: Path) -> np.ndarray:
    """Attitude targets the vehicle received in each second of vehicle time while GUIDED,
    up to the last one."""
    veh = read_sitl(sitl_log)
    guided = (veh["mode"] == "GUIDED") & (veh["time_s"] <= np.nanmax(veh["last_target_rx_s"]))
    tg, rx = veh["time_s"][guided], veh["targets_rx"][guided]
    return np.diff(np.interp(np.arange(tg[0] + 1.0, tg[-1], 1.0), tg, rx))


def assert_commanded_throughout(sitl_log: Path) -> None:
    """The vehicle got attitude targets at about the 10 Hz sent (vehicle time) and never
    went near ArduPlane's 3 s lapse of a forced axis: a stall of a loaded machine (a few
    tenths of a wall second) may thin one second out, it must not starve the axes."""
    per_s = targets_per_vehicle_second(sitl_log)
    assert per_s.mean() >= 8.0, per_s
    veh = read_sitl(sitl_log)
    guided = (veh["mode"] == "GUIDED") & (veh["time_s"] <= np.nanmax(veh["last_target_rx_s"]))
    since_target = veh["time_s"][guided] - veh["last_target_rx_s"][guided]
    assert np.nanmax(since_target) < 0.5 * ap.GUIDED_AXIS_TIMEOUT_S, np.nanmax(since_target)


@contextlib.contextmanager
def ground_station(port: int, source_system: int) -> Iterator:
    """A second MAVLink station (a pilot's or another GCS) talking to the vehicle on its
    loopback port, closed when the block ends, however it ends."""
    gcs = open_connection(f"udpout:127.0.0.1:{port}", source_system, 190)
    try:
        yield gcs
    finally:
        gcs.close()


@dataclass
class Flight:
    """A running SITL vehicle and the bridge flying it, and where each logs."""

    sitl: subprocess.Popen
    bridge: subprocess.Popen
    port: int
    sitl_log: Path
    log_dir: Path

    def finish(self, bridge_timeout_s: float, sitl_timeout_s: float, *, stop_sitl: bool = False) -> str:
        """Wait for the bridge, then for the vehicle (sent SIGTERM first with stop_sitl,
        for a vehicle flying longer than the test needs); return the bridge's output."""
        out = finish(self.bridge, bridge_timeout_s)
        if stop_sitl:
            self.sitl.terminate()
        finish(self.sitl, sitl_timeout_s)
        return out


@pytest.fixture
def port() -> int:
    return free_udp_port()


@pytest.fixture
def sitl_and_bridge(port: int, tmp_path: Path) -> Iterator[Callable[..., Flight]]:
    """Start the pair most two-process tests fly: the point-mass SITL vehicle at START for
    vehicle_duration_s, on the test's free loopback port (logging to tmp_path/sitl.csv),
    and the bridge flying `agent` against it (logging to tmp_path/logs).

    The factory's keywords are the few things the tests vary: the vehicle's speed-up and
    extra options, the bridge's time scale, its duration (None: until the vehicle goes),
    whether it may switch the vehicle to GUIDED, and extra bridge options. Both processes
    are killed and reaped at teardown if still running, so a failed assertion or wait
    leaves no process behind holding the port or flying on.
    """
    procs: list[subprocess.Popen] = []

    def start(
        vehicle_duration_s: float,
        *,
        bridge_duration_s: float | None = None,
        agent: str = "circling",
        allow_mode_switch: bool = True,
        speedup: str = SPEEDUP,
        time_scale: str = SPEEDUP,
        sitl_args: Sequence[str] = (),
        bridge_args: Sequence[str] = (),
    ) -> Flight:
        sitl_log, log_dir = tmp_path / "sitl.csv", tmp_path / "logs"
        vehicle = ("--plant", "pointmass", "--speedup", speedup, "--duration-s", f"{vehicle_duration_s:g}")
        sitl = start_sitl(port, sitl_log, *vehicle, *sitl_args, *START)
        procs.append(sitl)
        flight = ["--agent", agent, *(["--allow-mode-switch"] if allow_mode_switch else []), "--time-scale", time_scale]
        if bridge_duration_s is not None:
            flight += ["--duration-s", f"{bridge_duration_s:g}"]
        bridge = start_bridge(port, log_dir, *flight, *bridge_args)
        procs.append(bridge)
        return Flight(sitl, bridge, port, sitl_log, log_dir)

    yield start
    for proc in reversed(procs):
        stop(proc)
