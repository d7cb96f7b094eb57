"""ArduPlane conventions shared by the bridge and the SITL vehicle."""

from __future__ import annotations

import math

import pytest

from thermalsoar.envs.units import wrap_pi
from thermalsoar.hil import ardupilot as ap


@pytest.mark.parametrize("rpy", [(0.0, 0.0, 0.0), (0.5, 0.2, -2.0), (-0.87, -0.3, 3.0), (0.1, 1.2, 1.0)])
def test_quaternion_round_trip(rpy):
    back = ap.quaternion_to_euler(ap.euler_to_quaternion(*rpy))
    for a, b in zip(rpy, back):
        assert math.isclose(wrap_pi(a - b), 0.0, abs_tol=1e-9)


def test_quaternion_rejects_zero():
    with pytest.raises(ValueError):
        ap.quaternion_to_euler([0.0, 0.0, 0.0, 0.0])


def test_type_mask_as_arduplane_reads_it():
    # the bridge's mask: roll and pitch forced; yaw (a rudder command) and throttle not
    axes = ap.attitude_target_axes(ap.ROLL_PITCH_TYPE_MASK)
    assert (axes.roll, axes.pitch, axes.yaw, axes.throttle) == (True, True, False, False)
    # attitude in use: ArduPlane forces every angle, yaw included
    all_angles = ap.attitude_target_axes(0x44)
    assert (all_angles.roll, all_angles.pitch, all_angles.yaw) == (True, True, True)
    # attitude ignored: the rate bits select axes
    roll_only = ap.attitude_target_axes(0x80 | 0x02 | 0x04 | 0x40)
    assert (roll_only.roll, roll_only.pitch, roll_only.yaw) == (True, False, False)
    pitch_only = ap.attitude_target_axes(0x80 | 0x01 | 0x04)
    assert (pitch_only.roll, pitch_only.pitch, pitch_only.throttle) == (False, True, True)
    nothing = ap.attitude_target_axes(0xFF)
    assert not (nothing.roll or nothing.pitch or nothing.yaw or nothing.throttle)


def test_wind_direction_is_where_it_comes_from():
    # air moving towards +north comes from the south
    assert math.isclose(ap.wind_from_direction_deg(3.0, 0.0), 180.0)
    assert math.isclose(ap.wind_from_direction_deg(0.0, -2.0), 90.0)
    n, e = ap.wind_ne_from_direction(ap.wind_from_direction_deg(1.5, -2.5), math.hypot(1.5, 2.5))
    assert math.isclose(n, 1.5, abs_tol=1e-12) and math.isclose(e, -2.5, abs_tol=1e-12)


def test_mode_names():
    assert ap.mode_name(15) == "GUIDED" and ap.mode_name(99) == "MODE_99"
