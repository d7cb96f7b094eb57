"""Step responses of the inner attitude loop (aircraft/systems/attitude_hold.xml), the
figures scripts/step_responses.py prints."""

from __future__ import annotations

import importlib.util
import sys
from pathlib import Path

import pytest

SCRIPT = Path(__file__).resolve().parents[2] / "scripts" / "step_responses.py"


@pytest.fixture(scope="module")
def steps():
    spec = importlib.util.spec_from_file_location("step_responses", SCRIPT)
    module = importlib.util.module_from_spec(spec)
    assert spec.loader is not None
    sys.modules["step_responses"] = module  # dataclasses look their module up
    spec.loader.exec_module(module)
    return module


def test_bank_step_0_to_30(steps) -> None:
    r = steps.bank_step()
    print(r)
    assert r.overshoot_pct < 20.0
    assert r.settling_s <= 3.0
    assert abs(r.final - 30.0) < 2.0


def test_alpha_steps_of_4_deg(steps) -> None:
    for r in steps.alpha_steps():
        print(r)
        assert r.settling_s <= 3.0
        assert abs(r.final - r.target) < 1.0


def test_sideslip_small_in_a_40_deg_turn(steps) -> None:
    beta_max = steps.turn_sideslip(40.0)
    print(f"max |beta| {beta_max:.2f} deg")
    assert beta_max < 3.0
