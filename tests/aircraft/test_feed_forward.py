"""The attitude loop's feed-forward follows the aircraft: aircraft/systems/attitude_hold.xml
reads the moment coefficients vulture.xml declares, so a retuned aircraft keeps a
matched inner loop (and g is JSBSim's, not a literal)."""

from __future__ import annotations

import math
import re
import shutil
from pathlib import Path

import jsbsim
import pytest

from thermalsoar.envs.jsbsim_plant import aircraft_root_dir

RETUNED = {"Cm0": 0.03, "Cmalpha-per_rad": -0.9, "Cmde-per_rad": -0.7, "Cmq": -14.0}


def _load(root: Path):
    fdm = jsbsim.FGFDMExec(str(root), None)
    fdm.set_debug_level(0)
    fdm.set_aircraft_path("aircraft")
    fdm.set_systems_path("aircraft/systems")
    assert fdm.load_model("vulture")
    fdm.load_ic("reset00", True)
    fdm.run_ic()
    return fdm


def _retuned_copy(tmp_path: Path) -> Path:
    root = tmp_path / "root"
    shutil.copytree(aircraft_root_dir() / "aircraft", root / "aircraft")
    xml = root / "aircraft" / "vulture" / "vulture.xml"
    text = xml.read_text()
    for name, value in RETUNED.items():
        pattern = rf'<property value="[^"]*">(\s*aero/coefficient/{re.escape(name)}\s*)</property>'
        text, n = re.subn(pattern, rf'<property value="{value}">\1</property>', text)
        assert n == 1, f"vulture.xml does not declare aero/coefficient/{name} once"
    xml.write_text(text)
    return root


def _hold_alpha(fdm, alpha_deg: float, seconds: float = 12.0) -> float:
    fdm["fcs/alpha-cmd-deg"] = alpha_deg
    for _ in range(int(seconds * 120)):
        fdm.run()
    return fdm["aero/alpha-deg"]


def test_elevator_trim_inverts_the_declared_pitch_moment(tmp_path: Path) -> None:
    fdm = _load(_retuned_copy(tmp_path))
    assert fdm["aero/coefficient/Cm0"] == pytest.approx(RETUNED["Cm0"])
    alpha_deg = 10.0
    _hold_alpha(fdm, alpha_deg, seconds=1.0)
    a = math.radians(alpha_deg)
    expected = -(RETUNED["Cm0"] + RETUNED["Cmalpha-per_rad"] * math.sin(a)) / RETUNED["Cmde-per_rad"]
    assert fdm["fcs/elevator-trim-rad"] == pytest.approx(expected, abs=1e-6)


def test_retuned_aircraft_still_holds_alpha_without_integrator_help(tmp_path: Path) -> None:
    fdm = _load(_retuned_copy(tmp_path))
    for target in (6.0, 12.0):
        flown = _hold_alpha(fdm, target)
        assert flown == pytest.approx(target, abs=0.3)
        # the trim is the feed-forward's work: the integrator is far from its 0.1 rad s clip
        assert abs(fdm["fcs/alpha-error-integral-rad_s"]) < 0.05


def test_turn_rates_use_jsbsim_gravity() -> None:
    fdm = _load(aircraft_root_dir())
    fdm["fcs/bank-cmd-deg"] = 30.0
    for _ in range(120 * 8):
        fdm.run()
    g = fdm["accelerations/gravity-ft_sec2"]
    assert 32.0 < g < 32.3
    expected = g * math.sin(fdm["attitude/phi-rad"]) * math.cos(fdm["attitude/theta-rad"]) / fdm["velocities/vt-fps"]
    # the system's value is from the step before the state update, hence the tolerance
    assert fdm["fcs/yaw-rate-coordinated-rad_sec"] == pytest.approx(expected, rel=1e-3)
    text = (aircraft_root_dir() / "aircraft" / "systems" / "attitude_hold.xml").read_text()
    assert "32.174" not in text  # no literal g (ft/s^2) left in the loop
