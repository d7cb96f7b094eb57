"""A second ground station turns the telemetry down; the bridge notices and asks again."""

from __future__ import annotations

import time
from types import SimpleNamespace

import numpy as np
import pytest

from thermalsoar.hil.flightlog import read_log
from thermalsoar.hil.mav import drain, mavlink
from thermalsoar.hil.streams import MAX_RETRY_S, StreamWatch
from thermalsoar.hil.telemetry import TELEMETRY_MESSAGES, TelemetryCache

from .conftest import SPEEDUP, assert_commanded_throughout, bridge_csv, finish, ground_station, wait_for_decisions


def feed(cache: TelemetryCache, t0: float, t1: float, rate_hz: float) -> None:
    for t in np.arange(t0, t1, 1.0 / rate_hz):
        for name in TELEMETRY_MESSAGES:
            cache.update(SimpleNamespace(get_type=lambda n=name: n), float(t))


def test_watch_reasserts_on_a_drop_backs_off_and_reports_recovery():
    cache = TelemetryCache()
    watch = StreamWatch(10.0, TELEMETRY_MESSAGES, time_scale=1.0, window_s=2.0)
    watch.requested(0.0)
    feed(cache, 0.0, 5.0, 10.0)
    assert watch.check(cache, 4.99) is None  # healthy
    feed(cache, 5.0, 9.0, 4.0)  # another station asked for 4 Hz at t = 5
    event = watch.check(cache, 9.0)
    assert event is not None and event.kind == "low" and event.rates_hz["ATTITUDE"] == pytest.approx(4.0, abs=0.6)
    watch.requested(9.0)
    assert watch.check(cache, 10.0) is None  # holds off for a window after asking
    feed(cache, 9.0, 30.0, 4.0)  # the request did not help (a slow radio): ask less and less often
    asked = [9.0]
    for t in np.arange(9.0, 30.0, 0.05):
        e = watch.check(cache, float(t))
        if e is not None:
            assert e.kind == "low"
            watch.requested(float(t))
            asked.append(float(t))
    gaps = np.diff(asked)
    assert len(gaps) >= 3 and np.all(np.diff(gaps) > 0) and gaps[-1] >= 8.0 - 0.1, gaps
    feed(cache, 30.0, 34.0, 10.0)
    back = watch.check(cache, 34.0)
    assert back is not None and back.kind == "restored" and not watch.low
    assert watch.requests == len(asked) and MAX_RETRY_S >= 8.0


@pytest.mark.slow
def test_bridge_reasserts_its_rates_over_a_second_ground_station(sitl_and_bridge, port, tmp_path):
    """A ground station asks for every stream at 4 Hz, as MAVProxy does on connect and
    every 15 s after; the bridge's rate comes back to 10 Hz, it keeps commanding and no
    failsafe trips."""
    flight = sitl_and_bridge(60, bridge_duration_s=50)
    bridge = flight.bridge
    with ground_station(port, 255) as gcs:
        wait_for_decisions(tmp_path / "logs", 5, 30)
        gcs.mav.heartbeat_send(mavlink.MAV_TYPE_GCS, mavlink.MAV_AUTOPILOT_INVALID, 0, 0, 0)
        boot_ms: list[int] = []
        overrides: list[int] = []
        next_request = time.monotonic()
        deadline = time.monotonic() + 60.0
        while bridge.poll() is None and time.monotonic() < deadline:
            if time.monotonic() >= next_request and len(overrides) < 2:  # 15 s of vehicle time apart
                next_request += 15.0 / float(SPEEDUP)
                gcs.mav.request_data_stream_send(1, 1, mavlink.MAV_DATA_STREAM_ALL, 4, 1)
                overrides.append(boot_ms[-1] if boot_ms else -1)
            for m in drain(gcs, 0.01):
                if m.get_type() == "ATTITUDE":
                    boot_ms.append(m.time_boot_ms)
        out = finish(bridge, 60)
    finish(flight.sitl, 30)
    assert bridge.returncode == 0, out
    rows = read_log(bridge_csv(tmp_path / "logs"))
    streams = [r for r in rows if r["kind"] == "streams"]
    low = [r["vehicle_time_s"] for r in streams if not r["healthy"]]
    restored = [r["vehicle_time_s"] for r in streams if r["healthy"]]
    assert len(low) >= 2 and len(restored) >= 2, [r["reason"] for r in streams]
    assert not [r for r in rows if r["kind"] == "failsafe"]
    # the ATTITUDE rate the ground station saw: 10 Hz, 4 Hz after each override, 10 Hz again
    t = np.array(boot_ms) * 1e-3
    for start_ms in overrides[1:]:
        t0 = start_ms * 1e-3
        noticed = [x for x in low if x >= t0]
        assert noticed and noticed[0] - t0 < 4.0, (t0, low)  # noticed within about a window
        later = t[(t > t0 + 6.0) & (t < t0 + 10.0)]
        assert len(later) >= 0.9 * 10 * 4.0, np.diff(later)
    # commanding went on throughout
    assert_commanded_throughout(tmp_path / "sitl.csv")
