"""A field of thermals inside JSBSim: ``aircraft/systems/thermal_field.xml`` and its slots.

JSBSim functions cannot draw thermals, so the field (:mod:`thermalsoar.envs.thermal_field`)
reaches the FDM as :data:`FIELD_SLOTS` fixed slots, each one thermal's parameters as
properties (the columns of :data:`thermal_field.ROW`: base position relative to the
field's origin, w*, lean, birth time on JSBSim's clock and the three phase durations).
The XML computes each slot's updraft at every FDM step, life-cycle envelope included
(so a thermal grows and decays smoothly between the plant's writes), and writes the sum
to ``atmosphere/wind-down-fps`` after ``thermal.xml`` (which it overrides while
``thermal/field/enabled`` is 1; the horizontal wind and the drift X(t) stay
``thermal.xml``'s). The Python plant fills the slots every :data:`FIELD_REFRESH_S` of
simulated time with the thermals nearest to the aircraft alive over the next
:data:`FIELD_WINDOW_S` (a thermal born within it is already in its slot and grows from
nothing at its birth time), each at its copy of the tiled field nearest to the aircraft.
Thermals beyond the nearest eight are hundreds of metres away, where the updraft is
nil (exp(-q) of q > 10).

With ``thermal/field/enabled`` at its default 0 nothing of this runs: the JSBSim
program and a SITL fly ``thermal.xml``'s single thermal as before.

The XML is written by :func:`thermal_field_xml` (``python -m
thermalsoar.envs.jsbsim_field`` rewrites the file), with the thermal's formulas that
thermal.xml states too (core profile, radial shape, drift X(t), the ground gate and the
hand-over to wind-down-fps) taken from :mod:`thermalsoar.envs.jsbsim_thermal_xml`, which
writes thermal.xml; a test checks each file is its generator's output.
This module does not import jsbsim.
"""

from __future__ import annotations

import sys
from pathlib import Path
from typing import Any

import numpy as np

from thermalsoar.envs.jsbsim_thermal_xml import (
    above_ground,
    block,
    core_profile_terms,
    drift_terms,
    el,
    inline,
    radial_shape_terms,
    systems_xml_path,
    wind_down_gain,
)
from thermalsoar.envs.jsbsim_thermal_xml import xml_property as _p
from thermalsoar.envs.jsbsim_thermal_xml import xml_value as _v
from thermalsoar.envs.thermal_field import DECAY, EAST, GROWTH, LEAN, NORTH, ROW

#: thermals the XML holds at once
FIELD_SLOTS = 8
#: how often the plant rewrites the slots, and how far ahead (in simulated time) they hold
FIELD_REFRESH_S = 1.0
FIELD_WINDOW_S = 2.5
#: (ROW column, property suffix, XML default) of a slot's properties, in ROW's order
_SUFFIXES = {
    "north_m": "north-m",
    "east_m": "east-m",
    "w_star_mps": "w-star-mps",
    "lean_m_per_m": "lean-m_per_m",
    "birth_s": "birth-s",
    "growth_s": "growth-s",
    "mature_s": "mature-s",
    "decay_s": "decay-s",
}
SLOT_PROPERTIES = tuple((c, _SUFFIXES[c], 1.0 if c in ("growth_s", "decay_s") else 0.0) for c in ROW)
ENABLED_PROPERTY = "thermal/field/enabled"


def slot_property(slot: int, suffix: str) -> str:
    return f"thermal/field/slot-{slot}/{suffix}"


def field_property_names() -> dict[str, str]:
    """attribute -> JSBSim property of everything the plant writes (for resolve_properties)."""
    names = {"field_enabled": ENABLED_PROPERTY, "field_updraft_mps": "thermal/field/updraft-mps"}
    for k in range(FIELD_SLOTS):
        for column, suffix, _ in SLOT_PROPERTIES:
            names[f"slot{k}_{column}"] = slot_property(k, suffix)
    return names


def slot_values(
    atmosphere: Any,
    t_s: float,
    north_m: float,
    east_m: float,
    height_m: float,
    clock_offset_s: float,
    window_s: float = FIELD_WINDOW_S,
) -> np.ndarray:
    """The :data:`FIELD_SLOTS` rows to write: the field's thermals alive over
    [t, t + window] nearest to the aircraft, each at its copy nearest to it, birth times
    on JSBSim's clock (``t - clock_offset_s``); empty slots have w* = 0."""
    rows, _ = atmosphere.field_rows(t_s, t_s + window_s)
    size = atmosphere.field_size_m
    n0, e0 = atmosphere.config.centre_start_ne_m
    dn = (north_m - n0) - (rows[:, NORTH] + atmosphere.drift_m(t_s) + rows[:, LEAN] * height_m)
    de = (east_m - e0) - rows[:, EAST]
    shift_n, shift_e = np.floor(dn / size + 0.5), np.floor(de / size + 0.5)
    rows[:, NORTH] += size * shift_n
    rows[:, EAST] += size * shift_e
    dist = np.hypot(dn - size * shift_n, de - size * shift_e)
    chosen = rows[np.argsort(dist, kind="stable")[:FIELD_SLOTS]]
    chosen[:, ROW.index("birth_s")] -= clock_offset_s
    out = np.zeros((FIELD_SLOTS, len(ROW)))
    out[:, GROWTH] = out[:, DECAY] = 1.0
    out[: len(chosen)] = chosen
    return out


# -- the XML ----------------------------------------------------------------------------------
def _slot_xml(k: int) -> str:
    def s(suffix: str) -> str:
        return _p(slot_property(k, suffix))

    base = f"thermal/field/slot-{k}"
    updraft = el(
        "product",
        s("w-star-mps"),
        _p(base + "/envelope-norm"),
        _p("thermal/field/core-factor-norm"),
        *radial_shape_terms(base + "/radius-ratio-sq-norm"),
    )
    return f"""
    <fcs_function name="{base}/radius-ratio-sq-norm">
      <description>(r/R)^2 of slot {k}: centre line at origin + slot position + X(t) + lean z</description>
      <function>
        <product>
          <sum>
            <pow>
              <difference>
                {_p("thermal/north-m")}
                <sum>
                  {_p("thermal/centre-north-m")}
                  {s("north-m")}
                  {_p("thermal/field/drift-m")}
                  <product> {s("lean-m_per_m")} {_p("thermal/height-m")} </product>
                </sum>
              </difference>
              {_v(2.0)}
            </pow>
            <pow>
              <difference>
                {_p("thermal/east-m")}
                <sum> {_p("thermal/centre-east-m")} {s("east-m")} </sum>
              </difference>
              {_v(2.0)}
            </pow>
          </sum>
          {_p("thermal/field/inv-radius-sq")}
        </product>
      </function>
    </fcs_function>
    <fcs_function name="{base}/envelope-norm">
      <description>life cycle: clip(min((t - birth)/growth, (end - t)/decay), 0, 1)</description>
      <function>
        <max>
          {_v(0.0)}
          <min>
            {_v(1.0)}
            <quotient>
              <difference> {_p("simulation/sim-time-sec")} {s("birth-s")} </difference>
              {s("growth-s")}
            </quotient>
            <quotient>
              <difference>
                <sum> {s("birth-s")} {s("growth-s")} {s("mature-s")} {s("decay-s")} </sum>
                {_p("simulation/sim-time-sec")}
              </difference>
              {s("decay-s")}
            </quotient>
          </min>
        </max>
      </function>
    </fcs_function>
    <fcs_function name="{base}/updraft-mps">
      <description>w* s(t) w_core/w* exp(-q) (1 - q)</description>
      <function>
        {block(updraft, 8, depth=1)}
      </function>
    </fcs_function>"""


def thermal_field_xml(slots: int = FIELD_SLOTS) -> str:
    """The text of ``aircraft/systems/thermal_field.xml`` for ``slots`` slots."""
    props = [f'  <property value="0">{ENABLED_PROPERTY}</property>']
    for k in range(slots):
        for _, suffix, default in SLOT_PROPERTIES:
            props.append(f'  <property value="{default:g}">{slot_property(k, suffix)}</property>')
    slot_sum = "\n".join(f"            {_p(f'thermal/field/slot-{k}/updraft-mps')}" for k in range(slots))
    return f"""<?xml version="1.0"?>
<!--
  A field of thermals for thermalsoar (thermalsoar.envs.thermal_field), as {slots} slots.
  Written by thermalsoar.envs.jsbsim_field (python -m thermalsoar.envs.jsbsim_field):
  edit that, not this file.

  Loaded after thermal.xml, whose position, zeta, radius and drift properties it reads.
  While thermal/field/enabled is 1 it writes the summed updraft of its slots to
  atmosphere/wind-down-fps, after thermal.xml's single thermal (so it takes its place);
  the horizontal wind stays thermal.xml's. Slot k's thermal: centre line at
  (centre-north + north + X(t) + lean z, centre-east + east), X(t) = drift-offset +
  drift-rate t, and

      w_k = w* s_k(t) (z/z*)^(1/3) (1 - 1.1 z/z*) exp(-(r/R)^2) (1 - (r/R)^2)
      s_k(t) = clip(min((t - birth)/growth, (birth + growth + mature + decay - t)/decay), 0, 1)

  with t JSBSim's simulation/sim-time-sec. A slot with w* = 0 adds nothing. The Python
  plant fills the slots with the thermals nearest to the aircraft; with the field
  disabled (default) nothing here runs.
-->
<system name="thermal field">

{chr(10).join(props)}

  <channel name="thermal field" execute="{ENABLED_PROPERTY}">
    <fcs_function name="thermal/field/drift-m">
      <description>X(t) = drift-offset + drift-rate t (thermal.xml's drift)</description>
      <function>
        {block(el("sum", *drift_terms()), 8, depth=1)}
      </function>
    </fcs_function>
    <fcs_function name="thermal/field/core-factor-norm">
      <description>w_core / w* = (z/z*)^(1/3) (1 - 1.1 z/z*)</description>
      <function>
        {block(el("product", *core_profile_terms()), 8, depth=1)}
      </function>
    </fcs_function>
    <fcs_function name="thermal/field/inv-radius-sq">
      <description>1 / R^2</description>
      <function>
        <quotient> {_v(1.0)} <pow> {_p("thermal/radius-m")} {_v(2.0)} </pow> </quotient>
      </function>
    </fcs_function>
{"".join(_slot_xml(k) for k in range(slots))}
    <fcs_function name="thermal/field/updraft-mps">
      <description>the slots' updrafts summed, zero at and below the ground</description>
      <function>
        <product>
          <sum>
{slot_sum}
          </sum>
          {inline(above_ground())}
        </product>
      </function>
    </fcs_function>
    {wind_down_gain("thermal/field/wind-down-fps", "thermal/field/updraft-mps")}
  </channel>

</system>
"""


def xml_path(name: str = "thermal_field.xml") -> Path:
    """Where aircraft/systems/``name`` (this module's file unless told) of the installed
    package lives."""
    return systems_xml_path(name)


if __name__ == "__main__":  # rewrite the XML from this module
    path = Path(sys.argv[1]) if len(sys.argv) > 1 else xml_path()
    path.write_text(thermal_field_xml())
    print(f"wrote {path}")
