"""``aircraft/systems/thermal.xml``, written from Python, and the XML of the thermal's
formulas that it shares with ``thermal_field.xml``.

JSBSim reads its systems as XML and cannot call Python, so the paper's thermal
(:mod:`thermalsoar.envs.thermal_shape`) is stated again in JSBSim's language, twice:
by thermal.xml for the single drifting thermal (with the flat-earth position and the
horizontal wind profile) and by thermal_field.xml (:mod:`thermalsoar.envs.jsbsim_field`)
for each slot of a field. What both compute — the core profile w_core/w* =
(z/z*)^(1/3) (1 - 1.1 z/z*), the radial shape exp(-q) (1 - q), the drift X(t), the gate
at the ground and the hand-over to ``atmosphere/wind-down-fps`` — is built here once, so
the two files cannot come to disagree (R(z) too: thermal.xml computes it, the field
reads ``thermal/radius-m``). A fragment is a small element tree (:func:`el`; leaves are
text such as :func:`xml_property`'s) that each file lays out in its own style: one
element a line (:func:`block`) or several (:func:`inline`, or :func:`block` with a
depth). The numbers come from where the project keeps them: the defaults from
:class:`~thermalsoar.envs.atmosphere.ThermalConfig`, the Earth model and the feet from
:mod:`thermalsoar.envs.units`.

:func:`thermal_xml` returns the file's text (``python -m
thermalsoar.envs.jsbsim_thermal_xml`` rewrites the file); a test checks the file is its
output, as for thermal_field.xml. This module does not import jsbsim.
"""

from __future__ import annotations

import sys
from dataclasses import dataclass
from pathlib import Path

from thermalsoar.envs.atmosphere import ThermalConfig
from thermalsoar.envs.units import DEFAULT_ORIGIN, FT_PER_M, M_PER_FT, WGS84_A_M, WGS84_E2

#: feet per metre as the XML writes it (to the micrometre per foot)
FT_PER_M_XML = round(FT_PER_M, 9)


# -- element trees ------------------------------------------------------------------------------
@dataclass(frozen=True)
class Element:
    """An XML element; its children are elements or leaves (text already written)."""

    tag: str
    children: tuple[Node, ...]


Node = str | Element


def el(tag: str, *children: Node) -> Element:
    return Element(tag, children)


def xml_property(name: str) -> str:
    return f"<property>{name}</property>"


def xml_value(x: float) -> str:
    return f"<value> {x} </value>"


def inline(node: Node) -> str:
    """The node on one line, ``<tag> child child </tag>``."""
    if isinstance(node, str):
        return node
    return f"<{node.tag}> {' '.join(inline(c) for c in node.children)} </{node.tag}>"


def block(node: Node, indent: int, depth: int = 99) -> str:
    """The node at column ``indent``, one child a line for ``depth`` levels and inline
    below; the first line comes without its indent, for an f-string template."""
    if isinstance(node, str) or depth <= 0:
        return inline(node)
    pad = " " * (indent + 2)
    inner = "".join(f"\n{pad}{block(c, indent + 2, depth - 1)}" for c in node.children)
    return f"<{node.tag}>{inner}\n{' ' * indent}</{node.tag}>"


_p, _v = xml_property, xml_value


# -- the formulas both files state ------------------------------------------------------------
def above_ground() -> Element:
    """1 above the ground and 0 at and below it: the updraft's gate."""
    return el("gt", _p("thermal/height-m"), _v(0.0))


def _one_minus_zeta(c: float) -> Element:
    return el("difference", _v(1.0), el("product", _v(c), _p("thermal/zeta-norm")))


def core_profile_terms() -> tuple[Node, ...]:
    """The factors of w_core / w* = (z/z*)^(1/3) (1 - 1.1 z/z*) (thermal_shape's core)."""
    return _p("thermal/zeta-cbrt-norm"), _one_minus_zeta(1.1)


def radius_terms() -> tuple[Node, ...]:
    """The factors of R = 0.08 (z/z*)^(1/3) (1 - 0.25 z/z*) z*."""
    return _v(0.08), _p("thermal/z-star-m"), _p("thermal/zeta-cbrt-norm"), _one_minus_zeta(0.25)


def radial_shape_terms(q_property: str) -> tuple[Node, ...]:
    """The factors exp(-q) and (1 - q) of the radial shape, q = (r/R)^2 the property's."""
    return el("exp", el("product", _v(-1.0), _p(q_property))), el("difference", _v(1.0), _p(q_property))


def drift_terms() -> tuple[Node, ...]:
    """The terms of X(t) = drift-offset + drift-rate t, t JSBSim's clock."""
    rate_t = el("product", _p("thermal/drift-rate-mps"), _p("simulation/sim-time-sec"))
    return _p("thermal/drift-offset-m"), rate_t


def pure_gain(name: str, input_property: str, gain: float, output: str | None = None) -> str:
    """A ``<pure_gain>`` at column 4 (its first line without the indent)."""
    out = f"\n      <output>{output}</output>" if output else ""
    return f"""<pure_gain name="{name}">
      <input>{input_property}</input>
      <gain> {gain} </gain>{out}
    </pure_gain>"""


def wind_down_gain(name: str, updraft_property: str) -> str:
    """The updraft (m/s, up) written to JSBSim's ``atmosphere/wind-down-fps``."""
    return pure_gain(name, updraft_property, -FT_PER_M_XML, "atmosphere/wind-down-fps")


# -- thermal.xml ----------------------------------------------------------------------------------
_HEADER = """\
  The drifting thermal of thermalsoar (paper Eq. 3-4, thermalsoar.envs.atmosphere) inside
  JSBSim, so that the same air is flown by the Python plant, by the JSBSim command-line
  program and by an autopilot SITL built on this aircraft.
  Written by thermalsoar.envs.jsbsim_thermal_xml (python -m
  thermalsoar.envs.jsbsim_thermal_xml): edit that, not this file.

  Frame: local north/east from an origin on the ground (thermal/origin-lat-deg and
  thermal/origin-lon-deg), flat-earth with the WGS-84 radii of curvature at the origin;
  height z is above the ground. The horizontal wind blows along +north and is u
  (thermal/wind-speed-mps) at the reference height z_ref. The thermal's centre line
  starts at (centre-north, centre-east) on the ground; its base drifts by X(t) and the
  line leans downwind by lean metres per metre of height:

      north_c(t, z) = centre-north + X(t) + lean z,   east_c = centre-east
      X(t)          = drift-offset + (drift-wind-factor u + drift-speed) t
      w(r, z)       = w_core(z) exp(-(r/R)^2) (1 - (r/R)^2)
      w_core(z)     = w* (z/z*)^(1/3) (1 - 1.1 z/z*)
      R(z)          = 0.08 (z/z*)^(1/3) (1 - 0.25 z/z*) z*
      u(z)          = u f(z), by thermal/wind-profile-id:
                        0 uniform  f = 1
                        1 power    f = (z/z_ref)^p           (0 at and below the ground)
                        2 log      f = ln(z/z0) / ln(z_ref/z0)  (0 at and below z0)

  The defaults are a thermal that drifts with a uniform wind (drift-wind-factor 1,
  drift-speed 0, profile 0). The Python plant maps thermalsoar's drift modes onto these
  numbers: "wind" (factor 1, speed 0), "anchored" (0, 0), "speed" (0, its speed) and
  "mountain" (0, 0, with the effective lean u_mean / (0.4576 w*) written to
  thermal/lean-m_per_m).

  t is JSBSim's simulation/sim-time-sec. With gusts the wind speed is piecewise constant:
  whoever drives the simulation sets thermal/wind-speed-mps and thermal/drift-offset-m at
  each gust change (drift-offset = X at the change - drift rate * t at the change), and
  this system does the rest at every FDM step.

  The position channel always runs (the Python plant reads thermal/north-m etc.); the
  wind channel runs while thermal/enabled is 1 and writes atmosphere/wind-north-fps and
  atmosphere/wind-down-fps. With thermal/enabled = 0 the wind properties are left to an
  outside program."""


def _num(x: float) -> str:
    """x to 15 significant digits, written as a float (5.0, 0.142857142857143)."""
    return repr(float(f"{x:.15g}"))


def _defaults() -> tuple[tuple[str, str], ...]:
    """(property, default) of the thermal's inputs: thermalsoar's default thermal over
    the default origin (its drift "wind" and profile "uniform" as jsbsim_thermal maps
    them: drift-wind-factor 1, drift-speed 0, profile id 0)."""
    cfg = ThermalConfig()
    north_m, east_m = cfg.centre_start_ne_m
    lat_deg, lon_deg, _ = DEFAULT_ORIGIN
    return (
        ("thermal/enabled", "1"),
        ("thermal/w-star-mps", _num(cfg.w_star_mps)),
        ("thermal/z-star-m", _num(cfg.z_star_m)),
        ("thermal/wind-speed-mps", _num(0.0)),
        ("thermal/drift-offset-m", _num(0.0)),
        ("thermal/centre-north-m", _num(north_m)),
        ("thermal/centre-east-m", _num(east_m)),
        ("thermal/lean-m_per_m", _num(cfg.lean_m_per_m)),
        ("thermal/drift-wind-factor-norm", _num(1.0)),
        ("thermal/drift-speed-mps", _num(cfg.drift_speed_mps)),
        ("thermal/wind-profile-id", "0"),
        ("thermal/wind-ref-height-m", _num(cfg.wind_ref_height_m)),
        ("thermal/wind-profile-exponent-norm", _num(cfg.wind_profile_exponent)),
        ("thermal/roughness-length-m", _num(cfg.roughness_length_m)),
        ("thermal/origin-lat-deg", _num(lat_deg)),
        ("thermal/origin-lon-deg", _num(lon_deg)),
    )


def fcs_function(name: str, body: Node, description: str | None = None, output: str | None = None) -> str:
    """An ``<fcs_function>`` at column 4 (its first line without the indent)."""
    lines = [f'<fcs_function name="{name}">']
    if description:
        lines.append(f"  <description>{description}</description>")
    lines += ["  <function>", f"    {block(body, 8)}", "  </function>"]
    if output:
        lines.append(f"  <output>{output}</output>")
    return "\n    ".join([*lines, "</fcs_function>"])


def _rad(deg_property: str) -> str:
    return f"<toradians>{_p(deg_property)}</toradians>"


def _squared(node: Node) -> Element:
    return el("pow", node, _v(2.0))


def _height_floor(floor: Node) -> Element:
    return el("max", _p("thermal/height-m"), floor)


def _position_channel() -> list[str]:
    """The aircraft's north, east (flat-earth about the origin) and height in metres."""
    lat0, lon0 = _rad("thermal/origin-lat-deg"), _rad("thermal/origin-lon-deg")
    factor = _p("thermal/radius-factor-norm")
    meridian = el("quotient", _v(round(WGS84_A_M * (1.0 - WGS84_E2), 3)), el("pow", factor, _v(1.5)))
    parallel = el("quotient", el("product", _v(WGS84_A_M), el("cos", lat0)), el("pow", factor, _v(0.5)))
    return [
        fcs_function(
            "thermal/radius-factor-norm",
            el("difference", _v(1.0), el("product", _v(WGS84_E2), _squared(el("sin", lat0)))),
            f"1 - e^2 sin^2(lat0), WGS-84 e^2 = {WGS84_E2}",
        ),
        fcs_function(
            "thermal/north-m",
            el("product", el("difference", _p("position/lat-geod-rad"), lat0), meridian),
            "(lat - lat0) times the meridian radius a (1 - e^2) / (1 - e^2 sin^2)^1.5",
        ),
        fcs_function(
            "thermal/east-m",
            el("product", el("difference", _p("position/long-gc-rad"), lon0), parallel),
            "(lon - lon0) times the parallel's radius a cos(lat0) / (1 - e^2 sin^2)^0.5",
        ),
        pure_gain("thermal/height-m", "position/h-agl-ft", M_PER_FT),
    ]


def _wind_profile() -> Element:
    """u(z) / u: 1 (id 0), (z/z_ref)^p above the ground (id 1), ln(z/z0) / ln(z_ref/z0)
    above z0 (id 2)."""
    profile_id, z_ref = _p("thermal/wind-profile-id"), _p("thermal/wind-ref-height-m")
    p, z0 = _p("thermal/wind-profile-exponent-norm"), _p("thermal/roughness-length-m")
    power = el("product", el("pow", el("quotient", _height_floor(_v(0.001)), z_ref), p), above_ground())
    log = el(
        "product",
        el("quotient", el("ln", el("quotient", _height_floor(z0), z0)), el("ln", el("quotient", z_ref, z0))),
        el("gt", _p("thermal/height-m"), z0),
    )
    by_id = el("ifthen", el("lt", profile_id, _v(1.5)), power, log)
    return el("ifthen", el("lt", profile_id, _v(0.5)), _v(1.0), by_id)


def _wind_channel() -> list[str]:
    """The thermal's updraft and the horizontal wind at the aircraft, into JSBSim's wind."""
    q = "thermal/radius-ratio-sq-norm"
    north_offset = el("difference", _p("thermal/north-m"), _p("thermal/centre-north-now-m"))
    east_offset = el("difference", _p("thermal/east-m"), _p("thermal/centre-east-m"))
    drift_rate = el(
        "sum",
        el("product", _p("thermal/drift-wind-factor-norm"), _p("thermal/wind-speed-mps")),
        _p("thermal/drift-speed-mps"),
    )
    lean_z = el("product", _p("thermal/lean-m_per_m"), _p("thermal/height-m"))
    return [
        fcs_function(
            "thermal/zeta-norm",
            el("quotient", _height_floor(_v(0.001)), _p("thermal/z-star-m")),
            "z / z*, kept positive so the cube root stays real below the ground",
        ),
        fcs_function("thermal/zeta-cbrt-norm", el("pow", _p("thermal/zeta-norm"), _v(round(1.0 / 3.0, 15)))),
        fcs_function(
            "thermal/core-updraft-mps",
            el("product", _p("thermal/w-star-mps"), *core_profile_terms()),
            "w_core = w* (z/z*)^(1/3) (1 - 1.1 z/z*)",
        ),
        fcs_function("thermal/radius-m", el("product", *radius_terms()), "R = 0.08 (z/z*)^(1/3) (1 - 0.25 z/z*) z*"),
        fcs_function("thermal/drift-rate-mps", drift_rate, "dX/dt = drift-wind-factor u + drift-speed"),
        fcs_function(
            "thermal/centre-north-now-m",
            el("sum", _p("thermal/centre-north-m"), *drift_terms(), lean_z),
            "centre-north + drift-offset + drift-rate t + lean z",
        ),
        fcs_function(
            q,
            el("quotient", el("sum", _squared(north_offset), _squared(east_offset)), _squared(_p("thermal/radius-m"))),
            "(r/R)^2 with r the horizontal distance to the centre line",
        ),
        fcs_function(
            "thermal/updraft-mps",
            el("product", _p("thermal/core-updraft-mps"), *radial_shape_terms(q), above_ground()),
            "w_core exp(-q) (1 - q), zero at and below the ground",
        ),
        fcs_function(
            "thermal/wind-profile-norm",
            _wind_profile(),
            "u(z) / u of the wind profile selected by thermal/wind-profile-id",
        ),
        fcs_function(
            "thermal/wind-north-fps",
            el("product", _p("thermal/wind-speed-mps"), _p("thermal/wind-profile-norm"), _v(FT_PER_M_XML)),
            "u(z) = u f(z), in ft/s",
            output="atmosphere/wind-north-fps",
        ),
        wind_down_gain("thermal/wind-down-fps", "thermal/updraft-mps"),
    ]


def thermal_xml() -> str:
    """The text of ``aircraft/systems/thermal.xml``."""
    props = "\n".join(f'  <property value="{value}">{name}</property>' for name, value in _defaults())
    position, wind = ("\n    ".join(channel()) for channel in (_position_channel, _wind_channel))
    return f"""<?xml version="1.0"?>
<!--
{_HEADER}
-->
<system name="thermal">

{props}

  <channel name="thermal position">
    {position}
  </channel>

  <channel name="thermal wind" execute="thermal/enabled">
    {wind}
  </channel>

</system>
"""


def systems_xml_path(name: str) -> Path:
    """Where aircraft/systems/``name`` of the installed package lives."""
    import thermalsoar.aircraft as pkg

    for entry in pkg.__path__:
        if (Path(entry) / "systems").is_dir():
            return Path(entry) / "systems" / name
    raise FileNotFoundError("cannot find the thermalsoar aircraft folder (aircraft/systems)")


if __name__ == "__main__":  # rewrite the XML from this module
    path = Path(sys.argv[1]) if len(sys.argv) > 1 else systems_xml_path("thermal.xml")
    path.write_text(thermal_xml())
    print(f"wrote {path}")
