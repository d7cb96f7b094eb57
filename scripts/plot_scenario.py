"""The windy-plume scenario's picture: the thermal's core against height for u = 0..6 m/s.

    python scripts/plot_scenario.py [--out docs/windy_plume.png]

Left: the core line's downwind offset from its ground source (north) against height,
with the core's radius as a band; right: the wind profile u(z) and the core updraft.
"""

from __future__ import annotations

import argparse
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

from thermalsoar.envs.atmosphere import Atmosphere
from thermalsoar.envs.config import EnvConfig
from thermalsoar.envs.scenarios import scenario_options


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", default="docs/windy_plume.png")
    args = parser.parse_args()
    cfg = EnvConfig(**scenario_options("windy-plume"))
    heights = np.linspace(10.0, 1200.0, 120)
    fig, (ax, ax2) = plt.subplots(1, 2, figsize=(10, 4.5), gridspec_kw={"width_ratios": [2, 1]})
    for u in range(7):
        atm = Atmosphere(cfg.thermal(), float(u))
        north = np.array([atm.centre_ne_m(h, 0.0)[0] for h in heights])
        radius = np.array([float(atm.thermal_radius_m(h)) for h in heights])
        (line,) = ax.plot(north, heights, label=f"u = {u} m/s")
        ax.fill_betweenx(heights, north - radius, north + radius, color=line.get_color(), alpha=0.08)
        if u in (3, 6):
            wind = atm.wind_ned_mps(np.zeros_like(heights), np.zeros_like(heights), heights, 0.0)[:, 0]
            ax2.plot(wind, heights, color=line.get_color(), label=f"u(z), u = {u} m/s")
    atm = Atmosphere(cfg.thermal(), 0.0)
    core = atm.wind_ned_mps(np.zeros_like(heights), np.zeros_like(heights), heights, 0.0)[:, 2]
    ax2.plot(-core, heights, "k--", label="core updraft (m/s)")
    ax.axhline(500.0, color="grey", lw=0.8, ls=":")
    ax.set_xlabel("core's distance downwind of its ground source (m); band: radius R(z)")
    ax.set_ylabel("height (m)")
    ax.set_title("windy-plume: a ground-rooted thermal leaning in the wind")
    ax.legend(fontsize=8)
    ax2.set_xlabel("m/s")
    ax2.set_title("wind u(z) and core updraft")
    ax2.legend(fontsize=8)
    fig.tight_layout()
    Path(args.out).parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(args.out, dpi=90)
    print(f"written {args.out}")


if __name__ == "__main__":
    main()
