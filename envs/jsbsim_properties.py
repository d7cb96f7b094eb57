"""The one catalogue of JSBSim properties the JSBSim plant reads and writes.

JSBSim creates a property silently when an unknown name is *written*, so a typo in a
name would fly a glider that ignores its commands. Every name the plant uses is listed
here and resolved once, right after the model is loaded, with the property manager's
``hasNode``; a missing one raises :class:`~thermalsoar.envs.errors.PropertyError`. The
resolved nodes are then read and written directly, which is also the cheapest way to
talk to JSBSim from Python (no name lookup per access).

This module does not import jsbsim: it works on the loaded ``FGFDMExec`` it is given.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from thermalsoar.envs.errors import PropertyError

#: attribute name -> JSBSim property name. Units are in the names (JSBSim's convention).
PROPERTY_NAMES: dict[str, str] = {
    # simulation
    "sim_time_s": "simulation/sim-time-sec",
    # kinematics (JSBSim's own outputs)
    "vt_fps": "velocities/vt-fps",
    "v_north_fps": "velocities/v-north-fps",
    "v_east_fps": "velocities/v-east-fps",
    "v_down_fps": "velocities/v-down-fps",
    "p_rad_s": "velocities/p-rad_sec",
    "q_rad_s": "velocities/q-rad_sec",
    "r_rad_s": "velocities/r-rad_sec",
    "phi_rad": "attitude/phi-rad",
    "theta_rad": "attitude/theta-rad",
    "psi_rad": "attitude/psi-rad",
    "alpha_rad": "aero/alpha-rad",
    "beta_rad": "aero/beta-rad",
    "wow": "gear/wow",
    "gear_fx_lbs": "forces/fbx-gear-lbs",
    "gear_fz_lbs": "forces/fbz-gear-lbs",
    # wind: the set values (written by the thermal system or by Python) and the totals
    "wind_north_fps": "atmosphere/wind-north-fps",
    "wind_east_fps": "atmosphere/wind-east-fps",
    "wind_down_fps": "atmosphere/wind-down-fps",
    "total_wind_north_fps": "atmosphere/total-wind-north-fps",
    "total_wind_east_fps": "atmosphere/total-wind-east-fps",
    "total_wind_down_fps": "atmosphere/total-wind-down-fps",
    # initial conditions
    "ic_lat_geod_rad": "ic/lat-geod-rad",
    "ic_lon_rad": "ic/long-gc-rad",
    "ic_h_agl_ft": "ic/h-agl-ft",
    "ic_u_fps": "ic/u-fps",
    "ic_v_fps": "ic/v-fps",
    "ic_w_fps": "ic/w-fps",
    "ic_p_rad_s": "ic/p-rad_sec",
    "ic_q_rad_s": "ic/q-rad_sec",
    "ic_r_rad_s": "ic/r-rad_sec",
    "ic_phi_rad": "ic/phi-rad",
    "ic_theta_rad": "ic/theta-rad",
    "ic_psi_rad": "ic/psi-true-rad",
    # inner attitude loop (aircraft/systems/attitude_hold.xml)
    "bank_cmd_deg": "fcs/bank-cmd-deg",
    "alpha_cmd_deg": "fcs/alpha-cmd-deg",
    "beta_cmd_deg": "fcs/beta-cmd-deg",
    "aileron_rad": "fcs/left-aileron-pos-rad",
    "elevator_rad": "fcs/elevator-pos-rad",
    "rudder_rad": "fcs/rudder-pos-rad",
    # thermal (aircraft/systems/thermal.xml)
    "thermal_enabled": "thermal/enabled",
    "w_star_mps": "thermal/w-star-mps",
    "z_star_m": "thermal/z-star-m",
    "wind_speed_mps": "thermal/wind-speed-mps",
    "drift_offset_m": "thermal/drift-offset-m",
    "centre_north_m": "thermal/centre-north-m",
    "centre_east_m": "thermal/centre-east-m",
    "lean_m_per_m": "thermal/lean-m_per_m",
    "drift_wind_factor": "thermal/drift-wind-factor-norm",
    "drift_speed_mps": "thermal/drift-speed-mps",
    "wind_profile_id": "thermal/wind-profile-id",
    "wind_ref_height_m": "thermal/wind-ref-height-m",
    "wind_profile_exponent": "thermal/wind-profile-exponent-norm",
    "roughness_length_m": "thermal/roughness-length-m",
    "origin_lat_deg": "thermal/origin-lat-deg",
    "origin_lon_deg": "thermal/origin-lon-deg",
    "north_m": "thermal/north-m",
    "east_m": "thermal/east-m",
    "height_m": "thermal/height-m",
    "updraft_mps": "thermal/updraft-mps",
}


@dataclass(frozen=True)
class PropertyNodes:
    """Resolved property nodes of one loaded FDM, by attribute name.

    ``nodes.vt_fps.get_double_value()`` reads, ``.set_double_value(x)`` writes.
    """

    nodes: dict[str, Any]

    def __post_init__(self) -> None:
        # Each node also becomes an instance attribute, so ``nodes.vt_fps`` is one dict
        # lookup: through ``__getattr__`` alone every access first failed the ordinary
        # lookup (an AttributeError raised and caught inside Python), about 0.7 us, which
        # was most of the plant's per-decision Python time.
        for key, node in self.nodes.items():
            object.__setattr__(self, key, node)

    def __getattr__(self, name: str) -> Any:
        # only reached for names that are not in the catalogue
        raise AttributeError(f"no JSBSim property {name!r} in the catalogue")


def resolve_properties(fdm: Any, names: dict[str, str] | None = None) -> PropertyNodes:
    """Look every catalogued property up in a loaded FDM; raise PropertyError naming all
    the missing ones (a typo here or a system file that failed to load)."""
    names = PROPERTY_NAMES if names is None else names
    manager = fdm.get_property_manager()
    missing = [prop for prop in names.values() if not manager.hasNode(prop)]
    if missing:
        raise PropertyError(
            "JSBSim properties not found in the loaded model (typo, or a system file "
            f"that did not load): {', '.join(sorted(missing))}"
        )
    return PropertyNodes({key: manager.get_node(prop, False) for key, prop in names.items()})
