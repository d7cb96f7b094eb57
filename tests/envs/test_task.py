"""The task's rules written once for floats and arrays: the endings' priority, the reward
terms and the commands of N gliders."""

from __future__ import annotations

import math

import numpy as np
import pytest

from thermalsoar.envs.actions import ActionLimits, CommandIntegrator
from thermalsoar.envs.config import EnvConfig
from thermalsoar.envs.errors import ConfigError
from thermalsoar.envs.observation import theta_rad
from thermalsoar.envs.reward import reward_terms, total_reward
from thermalsoar.envs.task import TERMINATIONS, UNSTABLE_CODES, ending_codes


def _names(dynamics, diverged, contact, height, loop, speed, climb, wind):
    codes = ending_codes(
        dynamics,
        np.array(diverged),
        np.array(contact),
        np.array(height),
        np.array(loop),
        np.array(speed),
        np.array(climb),
        np.array(wind),
    )
    return [TERMINATIONS[c] for c in codes]


def test_each_env_gets_the_highest_priority_ending():
    #         diverged beats all | crash beats loop | loop beats slow | slow | flying on
    got = _names(
        "paper",
        [True, False, False, False, False],
        [True, True, False, False, False],
        [-5.0, 100.0, 100.0, 100.0, 100.0],
        [True, True, True, False, False],
        [0.1, 0.1, 0.1, 2.0, 14.0],
        [0.0, 0.0, 0.0, 0.0, 0.5],
        [3.0, 3.0, 3.0, 3.0, 3.0],
    )
    assert got == ["diverged", "crash", "instability", "movement_error", None]
    # the movement error is the published simulator's own: the air-relative formulation flies on
    assert _names("air", [False], [False], [100.0], [False], [2.0], [0.0], [3.0]) == [None]
    # ground speed with the climb included, as the paper's V
    assert _names("paper", [False], [False], [100.0], [False], [2.0], [2.5], [3.0]) == [None]
    # height <= 0 is a crash even without the contact flag
    assert _names("air", [False], [False], [0.0], [False], [14.0], [0.0], [0.0]) == ["crash"]


def test_one_gliders_floats_get_what_its_row_of_the_arrays_gets():
    """The scalar env passes floats, the batched env arrays: the same expressions must agree."""
    rng = np.random.default_rng(7)
    n = 400
    diverged = rng.random(n) < 0.1
    contact = rng.random(n) < 0.1
    height = rng.choice([-1.0, 0.0, 50.0, 400.0], n)
    loop = rng.random(n) < 0.1
    speed, climb, wind = rng.uniform(0.0, 8.0, n), rng.uniform(-3.0, 3.0, n), rng.uniform(0.0, 6.0, n)
    codes = ending_codes("paper", diverged, contact, height, loop, speed, climb, wind)
    assert set(codes.tolist()) == {0, 1, 2, 3, 5}  # every ending drawn
    one = [
        ending_codes(
            "paper",
            bool(diverged[i]),
            bool(contact[i]),
            float(height[i]),
            bool(loop[i]),
            float(speed[i]),
            float(climb[i]),
            float(wind[i]),
        )
        for i in range(n)
    ]
    assert all(type(c) is int for c in one)
    assert one == codes.tolist()

    cfg = EnvConfig(reward_terms=("climb", "center", "stability", "crash"))
    distance, left = rng.uniform(0.0, 300.0, n), rng.uniform(-5.0, 200.0, n)
    unstable, crashed = np.isin(codes, UNSTABLE_CODES), codes == 1
    terms = reward_terms(cfg, climb, distance, unstable, crashed, left)
    total = total_reward(terms)
    for i in range(n):
        row = reward_terms(
            cfg, float(climb[i]), float(distance[i]), bool(unstable[i]), bool(crashed[i]), float(left[i])
        )
        assert {k: float(v) for k, v in row.items()} == {k: float(v[i]) for k, v in terms.items()}
        assert float(total_reward(row)) == float(total[i])
        assert all(math.copysign(1.0, v) > 0 for k, v in row.items() if v == 0.0)  # no "-0.0" in the logs
    penalty = -cfg.stability_penalty_per_s * np.maximum(left[unstable], 0.0)
    np.testing.assert_allclose(terms["stability"][unstable], penalty)
    assert np.all(terms["stability"][~unstable] == 0.0) and np.all(terms["crash"][~crashed] == 0.0)

    heading, bank = rng.uniform(-7.0, 7.0, n), rng.uniform(-1.0, 1.0, n)
    wind_n = np.where(rng.random(n) < 0.2, rng.choice([0.0, -0.0], n), rng.uniform(-6.0, 6.0, n))
    wind_e = np.where(wind_n == 0.0, rng.choice([0.0, -0.0], n), rng.uniform(-6.0, 6.0, n))
    theta = theta_rad(heading, wind_n, wind_e, bank)
    assert [
        float(theta_rad(float(h), float(a), float(b), float(c))) for h, a, b, c in zip(heading, wind_n, wind_e, bank)
    ] == theta.tolist()
    calm = (wind_n == 0.0) & (wind_e == 0.0)
    assert calm.any()  # calm air, signed zeros included: the course is measured from north
    want = np.mod(heading[calm], 2.0 * math.pi) - math.pi
    np.testing.assert_array_equal(theta[calm], np.where(bank[calm] < 0.0, -want, want))


def test_the_commands_of_n_gliders_are_each_what_one_glider_gets():
    limits = ActionLimits()
    rng = np.random.default_rng(3)
    batch = CommandIntegrator(("bank", "alpha", "sideslip"), limits, n_envs=4)
    singles = [CommandIntegrator(("bank", "alpha", "sideslip"), limits) for _ in range(4)]
    starts = rng.uniform(-1.2, 1.2, size=(4, 2))  # some beyond the limits: clipped
    batch.reset(starts[:, 0], starts[:, 1], 0.0)
    for one, (bank, alpha) in zip(singles, starts):
        one.reset(bank, alpha)
    for _ in range(30):
        actions = rng.uniform(-2.0, 2.0, size=(4, 3))  # beyond [-1, 1]: clipped
        got = batch.apply_batch(actions)
        for i, one in enumerate(singles):
            assert tuple(got[:, i]) == one.apply(actions[i])
    assert np.all(np.abs(batch.rad[0]) <= limits.bank_limit_rad)
    # a reset of some rows leaves the others
    before = batch.rad.copy()
    batch.reset(np.array([0.1]), np.array([0.2]), 0.0, rows=np.array([2]))
    assert batch.rad[:, 2].tolist() == [0.1, 0.2, 0.0]
    np.testing.assert_array_equal(np.delete(batch.rad, 2, axis=1), np.delete(before, 2, axis=1))


def test_bad_actions_name_the_gliders_and_change_nothing():
    cmd = CommandIntegrator(("bank",), n_envs=3)
    cmd.apply_batch(np.array([0.5, 0.5, 0.5]))  # one action: shape (n,) is accepted
    before = cmd.rad.copy()
    with pytest.raises(ValueError, match=r"env\(s\) \[1\] are not"):
        cmd.apply_batch(np.array([[0.1], [math.nan], [0.2]]))
    with pytest.raises(ValueError, match=r"shape \(3, 1\)"):
        cmd.apply_batch(np.zeros((3, 2)))
    np.testing.assert_array_equal(cmd.rad, before)
    with pytest.raises(ValueError, match="use apply_batch"):
        cmd.apply([0.1])
    with pytest.raises(ValueError, match="are arrays"):
        _ = cmd.bank_rad
    with pytest.raises(ConfigError, match="n_envs"):
        CommandIntegrator(("bank",), n_envs=0)
