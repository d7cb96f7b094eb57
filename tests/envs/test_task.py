"""The task's rules written once on arrays: the endings' priority and the commands of N gliders."""

from __future__ import annotations

import math

import numpy as np
import pytest

from thermalsoar.envs.actions import ActionLimits, CommandIntegrator
from thermalsoar.envs.errors import ConfigError
from thermalsoar.envs.task import TERMINATIONS, ending_codes


def _names(dynamics, diverged, contact, height, loop, speed, climb, wind):
    codes = ending_codes(dynamics, np.array(diverged), np.array(contact), np.array(height), np.array(loop),
                         np.array(speed), np.array(climb), np.array(wind))
    return [TERMINATIONS[c] for c in codes]


def test_each_env_gets_the_highest_priority_ending():
    #         diverged beats all | crash beats loop | loop beats slow | slow | flying on
    got = _names("paper",
                 [True, False, False, False, False],
                 [True, True, False, False, False],
                 [-5.0, 100.0, 100.0, 100.0, 100.0],
                 [True, True, True, False, False],
                 [0.1, 0.1, 0.1, 2.0, 14.0],
                 [0.0, 0.0, 0.0, 0.0, 0.5],
                 [3.0, 3.0, 3.0, 3.0, 3.0])
    assert got == ["diverged", "crash", "instability", "movement_error", None]
    # the movement error is the published simulator's own: the air-relative formulation flies on
    assert _names("air", [False], [False], [100.0], [False], [2.0], [0.0], [3.0]) == [None]
    # ground speed with the climb included, as the paper's V
    assert _names("paper", [False], [False], [100.0], [False], [2.0], [2.5], [3.0]) == [None]
    # height <= 0 is a crash even without the contact flag
    assert _names("air", [False], [False], [0.0], [False], [14.0], [0.0], [0.0]) == ["crash"]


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
