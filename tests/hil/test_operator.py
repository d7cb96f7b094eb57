"""What the operator sees of a bridge session, against the SITL vehicle on loopback: a
quiet start, the reason it waits once the start-up is over, a status line every few
seconds, and one line when the vehicle goes away (then exit status 3)."""

from __future__ import annotations

import pytest

from thermalsoar.hil.bridge_config import EXIT_VEHICLE_GONE
from thermalsoar.hil.status import ClockWatch, time_scale_warning

pytestmark = pytest.mark.slow


def bridge_lines(out: str) -> list[str]:
    return [line for line in out.splitlines() if line.startswith("bridge: ")]


def test_a_vehicle_that_goes_away_ends_the_session_in_one_line(sitl_and_bridge):
    flight = sitl_and_bridge(20, bridge_args=("--status-interval-s", "0"))  # no bridge duration: until it goes
    out = flight.finish(90, 30)
    assert flight.bridge.returncode == EXIT_VEHICLE_GONE, out
    lines = bridge_lines(out)
    gone = [i for i, line in enumerate(lines) if "stopping: vehicle gone" in line]
    assert len(gone) == 1, out
    # after the vehicle stopped: the failsafe, the stop, the summary; no re-requests of streams
    failsafe = max(i for i, line in enumerate(lines) if "failsafe: commands stopped" in line)
    assert lines[failsafe + 1 :] == [lines[gone[0]], lines[-1]], out
    assert lines[-1].startswith("bridge: ") and "decisions" in lines[-1]
    assert "not commanding" not in out, out


def test_waiting_is_told_after_the_start_up_and_the_status_line_says_why(sitl_and_bridge):
    """No --allow-mode-switch and a vehicle in FBWA: the connect warns, the status lines say
    what it waits for, and "not commanding" comes once, after the start-up grace."""
    flight = sitl_and_bridge(
        60, bridge_duration_s=30, allow_mode_switch=False, bridge_args=("--status-interval-s", "1")
    )
    out = flight.finish(90, 30, stop_sitl=True)
    assert flight.bridge.returncode == 0, out
    assert "waiting for GUIDED (pass --allow-mode-switch to switch it)" in out
    assert out.count("not commanding: vehicle in FBWA, not GUIDED") == 1, out
    status = [line for line in bridge_lines(out) if line.startswith("bridge: t ")]
    assert len(status) >= 3 and all("FBWA waiting: vehicle in FBWA, not GUIDED" in line for line in status[1:]), out
    assert "decisions" in bridge_lines(out)[-1] and "0 decisions" in bridge_lines(out)[-1]


def test_time_scale_checks():
    assert time_scale_warning(float("nan"), 1.0) is None  # an aircraft has no SIM_SPEEDUP
    assert time_scale_warning(10.0, 10.0) is None
    text = time_scale_warning(10.0, 1.0)
    assert text is not None and "SIM_SPEEDUP is 10" in text and "pass --time-scale 10" in text
    watch = ClockWatch(1.0)
    assert watch.update(0.0, 100.0) is None and watch.update(2.0, 120.0) is None  # too soon to tell
    warning = watch.update(4.0, 140.0)
    assert warning is not None and "10x wall time" in warning and watch.update(8.0, 180.0) is None  # once
    calm = ClockWatch(5.0)
    calm.update(0.0, 0.0)
    assert calm.update(4.0, 21.0) is None and calm.checked  # 5.25x for 5: within the tolerance
