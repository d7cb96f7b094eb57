"""Attitude geometry: Euler attitude, aerodynamic angles and the air-relative flight path."""

from __future__ import annotations

import math

import numpy as np
import pytest

from thermalsoar.envs import attitude as att

rad = math.radians


def envelope(n: int, seed: int = 0):
    """Random attitudes within a glider's envelope (|roll| <= 60, |pitch| <= 34 deg, AoA -6..31 deg)."""
    rng = np.random.default_rng(seed)
    for _ in range(n):
        yield (
            float(rng.uniform(-1.05, 1.05)),
            float(rng.uniform(-0.6, 0.6)),
            float(rng.uniform(-3.1, 3.1)),
            float(rng.uniform(-0.1, 0.55)),
            float(rng.uniform(-0.2, 0.2)),
        )


def test_rotations_invert_each_other_exactly():
    for roll, pitch, yaw, alpha, beta in envelope(2000):
        path = att.air_path(roll, pitch, yaw, alpha, beta)
        back = att.euler_from_air_path(path.course_rad, path.gamma_rad, path.bank_rad, alpha, beta)
        diff = [math.remainder(a - b, 2 * math.pi) for a, b in zip(back, (roll, pitch, yaw))]
        assert np.allclose(diff, 0.0, atol=1e-12)
        assert att.pitch_for_alpha(roll, alpha, path.gamma_rad, beta) == pytest.approx(pitch, abs=1e-12)
        assert att.alpha_for_pitch(roll, pitch, path.gamma_rad, beta) == pytest.approx(alpha, abs=1e-12)
        assert math.remainder(
            att.yaw_for_course(roll, pitch, alpha, beta, path.course_rad) - yaw, 2 * math.pi
        ) == pytest.approx(0.0, abs=1e-12)


def test_wings_level_reduces_to_pitch_is_aoa_plus_gamma():
    assert att.pitch_for_alpha(0.0, rad(8.0), rad(-4.0)) == pytest.approx(rad(4.0), abs=1e-12)
    assert att.alpha_for_pitch(0.0, rad(4.0), rad(-4.0)) == pytest.approx(rad(8.0), abs=1e-12)
    path = att.air_path(0.0, rad(4.0), 0.3, rad(8.0))
    assert (path.gamma_rad, path.course_rad, path.bank_rad) == pytest.approx((rad(-4.0), 0.3, 0.0), abs=1e-12)


def test_pitch_aoa_plus_gamma_in_a_steep_turn_flies_far_more_aoa():
    """The former mapping: at 50 deg bank and 20 deg AoA on an 8 deg glide the wing would
    meet about 30 deg (the vulture stalls past 32); the exact pitch is 5 deg, not 12."""
    gamma = rad(-8.0)
    assert math.degrees(att.alpha_for_pitch(rad(50.0), rad(20.0) + gamma, gamma)) == pytest.approx(30.4, abs=0.1)
    roll, pitch = att.attitude_target(rad(50.0), rad(20.0), gamma, "body")
    assert roll == rad(50.0) and math.degrees(pitch) == pytest.approx(4.88, abs=0.01)
    assert att.alpha_for_pitch(roll, pitch, gamma) == pytest.approx(rad(20.0), abs=1e-12)


def test_wind_axis_bank_and_measured_roll():
    gamma, alpha = rad(-10.0), rad(20.0)
    roll, pitch = att.attitude_target(rad(45.0), alpha, gamma, "wind")  # the point-mass model's bank
    assert att.air_path(roll, pitch, 0.0, alpha).bank_rad == pytest.approx(rad(45.0), abs=1e-12)
    assert att.air_path(roll, pitch, 0.0, alpha).gamma_rad == pytest.approx(gamma, abs=1e-12)
    assert abs(roll - rad(45.0)) > rad(0.5)
    # while rolling (here 20 deg of a 50 deg target), the pitch keeps the AoA at the roll flown now
    roll_t, pitch_now = att.attitude_target(rad(50.0), alpha, gamma, "body", roll_now_rad=rad(20.0))
    assert roll_t == rad(50.0)
    assert att.alpha_for_pitch(rad(20.0), pitch_now, gamma) == pytest.approx(alpha, abs=1e-12)
    with pytest.raises(ValueError, match="bank_axis"):
        att.attitude_target(0.0, alpha, gamma, "stability")


def test_body_rates_of_a_steady_turn():
    """A level turn at 40 deg bank, 10 deg/s: q = psidot sin(roll), r = psidot cos(roll)."""
    p, q, r = att.body_rates(rad(40.0), 0.0, 0.0, 0.0, rad(10.0))
    assert (p, q, r) == pytest.approx((0.0, rad(10.0) * math.sin(rad(40.0)), rad(10.0) * math.cos(rad(40.0))))
