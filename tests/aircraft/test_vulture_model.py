"""The vulture aircraft definition: it loads cleanly and its glide polar is the
point-mass vulture's."""

from __future__ import annotations

import math
import os
import re
import subprocess
import sys

import pytest

from thermalsoar.envs.aero import G_MPS2, RHO_KGPM3, vulture_glider
from thermalsoar.envs.atmosphere import Atmosphere, ThermalConfig
from thermalsoar.envs.jsbsim_plant import JSBSimPlant, aircraft_root_dir
from thermalsoar.envs.plant import InitialCondition

STILL_AIR = ThermalConfig(centre_start_ne_m=(1e5, 1e5))

LOAD_SCRIPT = """
import jsbsim, sys
fdm = jsbsim.FGFDMExec(sys.argv[1])
fdm.set_aircraft_path("aircraft")
fdm.set_systems_path("aircraft/systems")
assert fdm.load_model("vulture")
fdm.load_ic("reset00", True)
fdm.run_ic()
for _ in range(120):
    fdm.run()
print("LOADED-OK", fdm["fcs/alpha-cmd-deg"], fdm["thermal/height-m"])
"""


def test_loads_with_stock_jsbsim_without_warnings() -> None:
    env = {k: v for k, v in os.environ.items() if k != "JSBSIM_DEBUG"}
    out = subprocess.run(
        [sys.executable, "-c", LOAD_SCRIPT, str(aircraft_root_dir())],
        capture_output=True,
        text=True,
        env=env,
        timeout=60,
        check=False,
    )
    text = out.stdout + out.stderr
    assert out.returncode == 0, text
    assert "LOADED-OK" in text
    # the full console output of a default-verbosity load: no complaint of any kind
    # (as words, not as parts of property names such as fcs/bank-error-rad)
    for word in ("not found", "unknown", "warning", "error", "could not", "alpha release"):
        pattern = rf"(?<![\w/-]){word}(?![\w/-])"
        hits = [line for line in text.splitlines() if re.search(pattern, line, re.IGNORECASE)]
        assert not hits, f"{word!r} in JSBSim's output: {hits}"
    # the system files were read: the commands and the thermal's frame exist
    assert "LOADED-OK 6.0 " in text


def point_mass_glide(alpha_rad: float) -> tuple[float, float]:
    """Steady still-air glide of the point-mass vulture: (airspeed, sink), m/s."""
    g = vulture_glider()
    cl, cd, _ = g.coefficients(alpha_rad)
    gamma = math.atan(cd / cl)
    v = math.sqrt(2.0 * g.mass_kg * G_MPS2 * math.cos(gamma) / (RHO_KGPM3 * g.wing_area_m2 * cl))
    return v, v * math.sin(gamma)


def jsbsim_glide(plant: JSBSimPlant, alpha_rad: float) -> tuple[float, float]:
    v0, sink0 = point_mass_glide(alpha_rad)
    ic = InitialCondition(height_m=300.0, airspeed_mps=v0, flight_path_rad=-math.asin(sink0 / v0), alpha_rad=alpha_rad)
    plant.reset(ic, Atmosphere(STILL_AIR))
    plant.advance(20.0)
    vs, sinks = [], []
    for _ in range(40):  # average over several phugoid periods
        s = plant.advance(0.5)
        vs.append(s.airspeed_mps)
        sinks.append(-s.climb_mps)
    return sum(vs) / len(vs), sum(sinks) / len(sinks)


def test_glide_polar_matches_point_mass_within_10_percent() -> None:
    plant = JSBSimPlant()
    worst_v = worst_sink = 0.0
    for alpha_deg in range(0, 15, 2):
        a = math.radians(alpha_deg)
        v_pm, sink_pm = point_mass_glide(a)
        v_js, sink_js = jsbsim_glide(plant, a)
        err_v = abs(v_js - v_pm) / v_pm
        err_sink = abs(sink_js - sink_pm) / sink_pm
        worst_v, worst_sink = max(worst_v, err_v), max(worst_sink, err_sink)
        assert err_v < 0.10, (alpha_deg, v_js, v_pm)
        assert err_sink < 0.10, (alpha_deg, sink_js, sink_pm)
    print(f"polar: max error V {100 * worst_v:.1f} %, sink {100 * worst_sink:.1f} %")


@pytest.mark.parametrize(("bank_deg", "alpha_deg"), [(50.0, 8.0), (0.0, 30.0), (50.0, 30.0)])
def test_control_power_holds_limits(bank_deg: float, alpha_deg: float) -> None:
    plant = JSBSimPlant()
    ic = InitialCondition(height_m=1500.0, airspeed_mps=13.0, alpha_rad=math.radians(8.0))
    plant.reset(ic, Atmosphere(STILL_AIR))
    plant.set_commands(math.radians(bank_deg), math.radians(alpha_deg))
    plant.advance(10.0)
    for _ in range(10):
        s = plant.advance(0.5)
        assert math.degrees(s.bank_rad) == pytest.approx(bank_deg, abs=3.0)
        assert math.degrees(s.alpha_rad) == pytest.approx(alpha_deg, abs=1.0)
    # not saturated: the surfaces keep some authority in reserve
    fdm = plant.fdm
    assert abs(fdm["fcs/left-aileron-pos-rad"]) < 0.39
    assert abs(fdm["fcs/elevator-pos-rad"]) < 0.49
