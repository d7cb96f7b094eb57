"""aircraft/systems/thermal_field.xml: the generator's output (and thermal.xml its own
generator's), off by default (the JSBSim program flies thermal.xml's single thermal),
and, filled by the plant, the same field of thermals as the Python atmosphere."""

from __future__ import annotations

import math

import jsbsim
import numpy as np
import pytest

from thermalsoar.envs.atmosphere import Atmosphere, ThermalConfig
from thermalsoar.envs.jsbsim_field import FIELD_SLOTS, thermal_field_xml, xml_path
from thermalsoar.envs.jsbsim_plant import JSBSimPlant, aircraft_root_dir
from thermalsoar.envs.jsbsim_thermal_xml import thermal_xml
from thermalsoar.envs.plant import InitialCondition
from thermalsoar.envs.thermal_field import FieldConfig

#: short lives on a small square: thermals are born and die during the flight, and nine
#: of them are more than the XML's eight slots
FAST = FieldConfig(
    density_per_km2=9.0, size_m=1000.0, min_spacing_m=120.0, growth_s=20.0, mature_s=(10.0, 30.0), decay_s=15.0
)


def test_the_files_are_the_generators_output() -> None:
    # both XML files of the thermal are written from Python (python -m
    # thermalsoar.envs.jsbsim_field, python -m thermalsoar.envs.jsbsim_thermal_xml)
    assert xml_path().read_text() == thermal_field_xml()
    assert thermal_field_xml().count('/updraft-mps">') == FIELD_SLOTS + 1
    assert xml_path("thermal.xml").read_text() == thermal_xml()


def test_the_standalone_program_flies_the_single_thermal() -> None:
    # what `jsbsim --aircraft=vulture --initfile=reset00` does: the field's system is
    # loaded but off, and the wind is thermal.xml's
    fdm = jsbsim.FGFDMExec(str(aircraft_root_dir()))
    fdm.set_debug_level(0)
    fdm.set_aircraft_path("aircraft")
    fdm.set_systems_path("aircraft/systems")
    assert fdm.load_model("vulture")
    fdm.load_ic("reset00", True)
    assert fdm.run_ic()
    for _ in range(240):
        fdm.run()
    assert fdm["thermal/field/enabled"] == 0.0
    assert abs(fdm["thermal/updraft-mps"]) > 0.2
    assert fdm["atmosphere/wind-down-fps"] == pytest.approx(-fdm["thermal/updraft-mps"] * 3.280839895, rel=1e-9)


def start_near(atm: Atmosphere, offset_east_m: float = -30.0) -> InitialCondition:
    cn, ce = atm.centre_ne_m(500.0, 0.0)
    return InitialCondition(
        north_m=cn,
        east_m=ce + offset_east_m,
        height_m=500.0,
        airspeed_mps=12.0,
        heading_rad=0.0,
        bank_rad=math.radians(30.0),
        alpha_rad=math.radians(12.0),
    )


@pytest.mark.parametrize("drift", ["wind", "mountain"])
def test_jsbsim_flies_the_field_of_the_atmosphere(drift: str) -> None:
    flights = {}
    for source in ("xml", "python"):
        atm = Atmosphere(ThermalConfig(field=FAST, drift=drift), 3.0, rng=np.random.default_rng(5))
        plant = JSBSimPlant(thermal_source=source)
        plant.reset(start_near(atm), atm)
        plant.set_commands(math.radians(20.0), math.radians(10.0))
        rows, updrafts, worst = [], [], 0.0
        for _ in range(120):
            s = plant.advance(0.5)
            fdm = plant.fdm
            if source == "xml":
                # the XML's updraft at the aircraft, this step, against the Python field's
                ref = atm.wind_rates(fdm["thermal/north-m"], fdm["thermal/east-m"], fdm["thermal/height-m"], s.time_s)[
                    1
                ]
                worst = max(worst, abs(fdm["thermal/field/updraft-mps"] - ref))
            rows.append((s.north_m, s.east_m, s.height_m, s.wind_down_mps))
            updrafts.append(-s.wind_down_mps)
        flights[source] = np.array(rows)
        if source == "xml":
            assert worst < 1e-6, worst
            assert max(updrafts) > 1.0  # it flew in lift
        seen = {atm.nearest_centre(r[0], r[1], r[2], 0.5 * (k + 1))[3] for k, r in enumerate(rows)}
        assert len(seen) > 1  # and past more than one thermal, born or dying on the way
    # both sources put the same wind into JSBSim at every step
    diff = np.abs(flights["xml"] - flights["python"]).max(axis=0)
    assert diff[:3].max() < 1e-5 and diff[3] < 1e-6, diff


def test_a_single_thermal_leaves_the_field_off() -> None:
    plant = JSBSimPlant()
    atm = Atmosphere(ThermalConfig(), 3.0)
    plant.reset(start_near(atm), atm)
    plant.advance(2.0)
    assert plant.fdm["thermal/field/enabled"] == 0.0
    assert plant.fdm["atmosphere/wind-down-fps"] == pytest.approx(-plant.fdm["thermal/updraft-mps"] * 3.280839895)
