"""Bad values on the MAVLink side are refused where they are given, and a bridge that
waits for a vehicle stops on SIGTERM: each case failed (hung or was accepted) before."""

from __future__ import annotations

import math
import signal
import subprocess
import sys
import time

import pytest

from thermalsoar.envs.errors import ConfigError
from thermalsoar.hil.bridge_config import BridgeOptions
from thermalsoar.hil.link import VehicleLink
from thermalsoar.hil.mav import open_connection
from thermalsoar.hil.sitl import SitlOptions

from .conftest import finish, free_udp_port, start_bridge


@pytest.mark.parametrize(
    "options, field",
    [
        ({"duration_s": math.nan}, "duration_s"),
        ({"duration_s": -1.0}, "duration_s"),
        ({"origin": (100.0, 0.0, 0.0)}, "origin latitude"),
        ({"origin": (0.0, 181.0, 0.0)}, "origin longitude"),
        ({"gcs_sysid": -1}, "gcs_sysid"),
        ({"gcs_sysid": 256}, "gcs_sysid"),
        ({"sysid": 0}, "sysid"),
    ],
)
def test_sitl_options_refuse_values_out_of_range(options, field):
    with pytest.raises(ConfigError, match=field):
        SitlOptions(**options)


@pytest.mark.parametrize("value", [math.nan, math.inf, 0.0, -5.0])
def test_bridge_refuses_a_connect_timeout_that_never_or_instantly_ends(value):
    with pytest.raises(ConfigError, match="connect_timeout_s"):
        BridgeOptions(connect_timeout_s=value)


def test_bridge_refuses_a_target_system_out_of_range():
    with pytest.raises(ConfigError, match="target_system"):
        BridgeOptions(target_system=300)


@pytest.mark.parametrize("url", ["udpin:127.0.0.1:70000", "udpout:127.0.0.1:0", "tcp:localhost", "udp:host:x"])
def test_connections_refuse_ports_out_of_range(url):
    with pytest.raises(ConfigError, match="port"):
        open_connection(url, 1, 1)


def test_waiting_for_a_vehicle_ends_when_asked_to_stop():
    link = VehicleLink(f"udpin:127.0.0.1:{free_udp_port()}")
    try:
        asked = time.monotonic() + 0.3
        start = time.monotonic()
        assert link.wait_vehicle(30.0, stop=lambda: time.monotonic() > asked) is None
        assert time.monotonic() - start < 5.0
    finally:
        link.close()


def test_the_sitl_command_refuses_a_duration_of_nan():
    out = subprocess.run(
        [
            sys.executable,
            "-m",
            "thermalsoar.hil.sitl_cli",
            "--plant",
            "pointmass",
            "--duration-s",
            "nan",
            "--listen",
            f"udpin:127.0.0.1:{free_udp_port()}",
        ],
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert out.returncode == 2 and "duration_s" in out.stderr, out.stderr


def test_a_bridge_waiting_for_its_vehicle_stops_on_sigterm(tmp_path):
    """No vehicle answers; SIGTERM ends the wait (before: only SIGKILL stopped it)."""
    proc = start_bridge(free_udp_port(), tmp_path, "--agent", "circling", "--connect-timeout-s", "600")
    try:
        deadline = time.monotonic() + 60.0
        while not list(tmp_path.glob("bridge-*.csv")) and time.monotonic() < deadline:  # set up, waiting
            time.sleep(0.2)
        time.sleep(1.0)
        proc.send_signal(signal.SIGTERM)
        out = finish(proc, 20.0)
    finally:
        if proc.poll() is None:
            proc.kill()
    assert proc.returncode == 0, out
    assert "stopped before the vehicle answered" in out, out
