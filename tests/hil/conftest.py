"""Helpers for the MAVLink tests: free loopback ports and the two processes."""

from __future__ import annotations

import socket
import subprocess
import sys
from pathlib import Path

import pytest

#: the speed-up of the SITL vehicle in the two-process tests, and the bridge's time scale:
#: one a loaded two-core machine keeps (at 10x a stall of 0.2 s of wall time already reads
#: as stale telemetry; at 5x it takes 0.4 s)
SPEEDUP = "5"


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


@pytest.fixture
def port() -> int:
    return free_udp_port()
