"""ArduPlane's attitude limits as the project applies them (no MAVLink, no real time).

The expected values are worked out here from ArduPlane's rules (ModeGuided::update
constrains a forced roll to +-ROLL_LIMIT_DEG * cos(pitch) and a forced pitch to
[PTCH_LIM_MIN_DEG * |cos(roll)|, PTCH_LIM_MAX_DEG], Plane::ahrs_update scaling by the
attitude flown now), not taken from the code under test.
"""

from __future__ import annotations

import math
import types

import pytest

from thermalsoar.envs.attitude import pitch_for_alpha
from thermalsoar.envs.errors import ConfigError
from thermalsoar.hil.connect import DEFAULTS_SOURCE, VehicleLimits
from thermalsoar.hil.limits import AttitudeLimits, plan_target

D = math.radians


def test_defaults_are_arduplanes():
    lim = AttitudeLimits()
    assert lim.degrees() == pytest.approx((45.0, 20.0, -25.0))
    assert lim.describe() == "ROLL_LIMIT_DEG 45, PTCH_LIM_MAX_DEG 20, PTCH_LIM_MIN_DEG -25"


@pytest.mark.parametrize(
    ("field", "value"),
    [("roll_limit_rad", D(91)), ("pitch_max_rad", -0.1), ("pitch_min_rad", 0.1), ("roll_limit_rad", math.nan)],
)
def test_limits_outside_the_documented_ranges_are_refused_by_name(field, value):
    with pytest.raises(ConfigError, match=field):
        AttitudeLimits(**{field: value})


@pytest.mark.parametrize(
    ("target_deg", "now_deg", "held_deg"),
    [
        ((60.0, 30.0), (0.0, 0.0), (45.0, 20.0)),  # level: the plain limits
        ((60.0, 10.0), (10.0, 20.0), (45.0 * math.cos(D(20.0)), 10.0)),  # roll limit x cos(pitch)
        ((-60.0, -40.0), (40.0, 5.0), (-45.0 * math.cos(D(5.0)), -25.0 * math.cos(D(40.0)))),  # pitch min x |cos roll|
        ((30.0, 5.0), (30.0, 5.0), (30.0, 5.0)),  # inside: unchanged
        ((10.0, -30.0), (-120.0, 0.0), (10.0, -25.0 * abs(math.cos(D(-120.0))))),  # |cos| inverted
    ],
)
def test_clip_is_arduplanes_constrain_at_the_attitude_flown_now(target_deg, now_deg, held_deg):
    held = AttitudeLimits().clip(D(target_deg[0]), D(target_deg[1]), D(now_deg[0]), D(now_deg[1]))
    assert held == pytest.approx((D(held_deg[0]), D(held_deg[1])), abs=1e-12)


def test_clip_at_custom_limits_and_unforced_axes():
    lim = AttitudeLimits.from_degrees(60.0, 35.0, -10.0)
    assert lim.clip(D(70), D(40), 0.0, D(30)) == pytest.approx((D(60) * math.cos(D(30)), D(35)))
    assert lim.clip_forced(None, D(-30), D(60), 0.0) == (None, pytest.approx(D(-10) * 0.5))
    assert lim.clip_forced(D(70), None, 0.0, 0.0) == (pytest.approx(D(60)), None)


def test_limits_from_parameters_degrees_first_then_centidegrees():
    assert AttitudeLimits.from_params(
        {
            "ROLL_LIMIT_DEG": 55,
            "PTCH_LIM_MAX_DEG": 25,
            "PTCH_LIM_MIN_DEG": -20,
            "LIM_ROLL_CD": 3000,
            "LIM_PITCH_MAX": 1000,
            "LIM_PITCH_MIN": -1000,
        }
    ).degrees() == pytest.approx((55, 25, -20))
    legacy = AttitudeLimits.from_params({"LIM_ROLL_CD": 3000, "LIM_PITCH_MAX": 1500, "LIM_PITCH_MIN": -2000})
    assert legacy.degrees() == pytest.approx((30, 15, -20))
    assert AttitudeLimits.from_params({"ROLL_LIMIT_DEG": 55, "PTCH_LIM_MAX_DEG": 25}) is None
    with pytest.raises(ConfigError, match="roll_limit_rad"):
        AttitudeLimits.from_params({"ROLL_LIMIT_DEG": 120, "PTCH_LIM_MAX_DEG": 25, "PTCH_LIM_MIN_DEG": -20})


@pytest.mark.parametrize("bank_axis", ["body", "wind"])
@pytest.mark.parametrize(
    ("bank_deg", "alpha_deg", "gamma_deg", "roll_now_deg", "pitch_now_deg"),
    [
        (50.0, 25.0, -6.0, 48.0, 12.0),
        (-50.0, 30.0, 3.0, -40.0, 18.0),
        (20.0, -25.0, -20.0, 15.0, -20.0),
        (10.0, 8.0, -4.0, 10.0, 4.0),
    ],
)
def test_planned_target_stays_inside_the_limits_and_states_the_aoa_left(
    bank_axis, bank_deg, alpha_deg, gamma_deg, roll_now_deg, pitch_now_deg
):
    lim, margin = AttitudeLimits(), D(0.5)
    roll_now, pitch_now, gamma = D(roll_now_deg), D(pitch_now_deg), D(gamma_deg)
    p = plan_target(D(bank_deg), D(alpha_deg), gamma, bank_axis, roll_now, pitch_now, lim, margin)
    roll_lim = D(45) * math.cos(pitch_now) - margin
    pmin, pmax = D(-25) * abs(math.cos(roll_now)) + margin, D(20) - margin
    assert abs(p.roll_rad) <= roll_lim + 1e-12 and pmin - 1e-12 <= p.pitch_rad <= pmax + 1e-12
    # what the vehicle does with it: nothing
    assert lim.clip(p.roll_rad, p.pitch_rad, roll_now, pitch_now) == (p.roll_rad, p.pitch_rad)
    # the AoA range left is the one the pitch limits give at the roll flown now
    assert pitch_for_alpha(roll_now, p.alpha_max_rad, gamma) == pytest.approx(pmax, abs=1e-9)
    assert pitch_for_alpha(roll_now, p.alpha_min_rad, gamma) == pytest.approx(pmin, abs=1e-9)
    inside = abs(p.wanted_roll_rad) <= roll_lim and pmin <= p.wanted_pitch_rad <= pmax
    assert p.clipped == (not inside)
    if inside:
        assert (p.roll_rad, p.pitch_rad) == (p.wanted_roll_rad, p.wanted_pitch_rad)


def test_the_bridge_keeps_its_limits_up_to_date_from_param_values():
    class Link:
        def __init__(self, answers):
            self.answers, self.asked = answers, []

        def read_params(self, names, timeout_s):
            self.asked.append(names)
            return {n: self.answers[n] for n in names if n in self.answers}

    vl = VehicleLimits()
    vl.read(Link({"LIM_ROLL_CD": 3500.0, "LIM_PITCH_MAX": 1200.0, "LIM_PITCH_MIN": -1500.0}), 0.1)
    assert vl.limits.degrees() == pytest.approx((35, 12, -15)) and "LIM_ROLL_CD" in vl.source
    assert math.isnan(vl.speedup)
    link = Link({"ROLL_LIMIT_DEG": 45.0, "PTCH_LIM_MAX_DEG": 20.0, "PTCH_LIM_MIN_DEG": -25.0, "SIM_SPEEDUP": 5.0})
    vl = VehicleLimits()
    vl.read(link, 0.1)
    assert len(link.asked) == 1 and vl.speedup == 5.0  # no centidegree names asked for
    changed = vl.on_param_value(types.SimpleNamespace(param_id="ROLL_LIMIT_DEG", param_value=60.0))
    assert changed and vl.limits.degrees() == pytest.approx((60, 20, -25))
    assert not vl.on_param_value(types.SimpleNamespace(param_id="FBWA_AOA_DEG", param_value=7.0))
    assert not vl.on_param_value(types.SimpleNamespace(param_id="ROLL_LIMIT_DEG", param_value=500.0))  # refused
    assert vl.limits.degrees() == pytest.approx((60, 20, -25))
    silent = VehicleLimits()
    silent.read(Link({}), 0.1)
    assert silent.limits == AttitudeLimits() and silent.source == DEFAULTS_SOURCE
