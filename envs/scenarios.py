"""Named scenarios: sets of env options for a physical question, used by name.

``"windy-plume"``: where the wind matters to an air-relative glider. A real thermal does
not drift with the wind as a rigid column (the paper's "moving" thermal, under which an
air-relative glider flies every u as the same flight): it rises from a ground source and
its air is carried downwind while it rises, so the column leans; and the wind grows with
height. The scenario is

- the thermal rooted at the ground (``thermal_drift="mountain"``): its centre line at
  north = k z, east = 0, with the paper's "mountain" slope k = u / (0.4576 w*), a parcel
  rising at the profile's largest core updraft (0.4576 w* at z = 0.21 z*) while the wind
  carries it at u: at u = 3 m/s and w* = 5 m/s the core at 500 m stands 656 m downwind of
  its source;
- a power-law wind profile u(z) = u (z / 500 m)^(1/7) (open land, Hellmann's exponent),
  u the wind at the start height;
- w* and z* as in the paper (5 m/s, 2000 m).

At a fixed height the core stays put over the ground while the air flows through it at
u(z), so a glider must fly against the air to stay in the updraft: u and theta carry
information even in the "air" formulation and on JSBSim, and a constant-command circle,
which drifts with the air, leaves the core (tests/envs/test_scenarios.py). Both plants fly
it (JSBSim's thermal system takes the lean and the profile as properties).
"""

from __future__ import annotations

from typing import Any

from thermalsoar.envs.errors import ConfigError

SCENARIOS: dict[str, dict[str, Any]] = {
    "windy-plume": {
        "thermal_drift": "mountain",
        "wind_profile": "power",
        "wind_profile_exponent": 1.0 / 7.0,
        "wind_ref_height_m": 500.0,
        "w_star_mps": 5.0,
        "z_star_m": 2000.0,
    },
}


def scenario_options(name: str) -> dict[str, Any]:
    """The env options of scenario ``name`` (a copy); ConfigError names the known ones."""
    if name not in SCENARIOS:
        raise ConfigError(f"unknown scenario {name!r}; known: {sorted(SCENARIOS)}")
    return dict(SCENARIOS[name])
