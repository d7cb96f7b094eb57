"""Robustness of one trained agent (the paper's Fig. 6): no training, evaluations only.

The shipped ``paper_scratch`` agent (or ``--model``) is flown at u = 3 m/s, 20 seeded
episodes per condition as in the paper, with one change to its env at a time:

- the thermal's strength w* and height z* (Fig. 6a: 15 combinations; eta is measured
  against each thermal's own v_opt and v_base);
- Gaussian noise on one sensor at a time, in multiples of the paper's spread of that
  variable (Fig. 6b: std(V) 2.3 m/s, std(v_z) 2.6 m/s, std(theta) 116.4 deg, std(sigma)
  11.9 deg, std(alpha) 5.9 deg);
- noise on the u sensor against physical gusts (u redrawn every 20 s) of the same size
  (Fig. 6c).
"""

from __future__ import annotations

import math
from pathlib import Path

from thermalsoar.training.experiments import claims as c
from thermalsoar.training.experiments.registry import Claim, Experiment, Variant

AGENT = Path(__file__).resolve().parent.parent / "agents" / "paper_scratch" / "model.zip"
W_STARS = (3.0, 5.0, 7.0)
Z_STARS = (1000.0, 1500.0, 2000.0, 2500.0, 3000.0)
#: the paper's spread of each sensor's readout (Fig. 6b caption), SI units
SENSOR_STD = {
    "airspeed": 2.3,
    "climb": 2.6,
    "theta": math.radians(116.4),
    "bank": math.radians(11.9),
    "alpha": math.radians(5.9),
}
SENSOR_LABEL = {"airspeed": "V", "climb": "v_z", "theta": "theta", "bank": "sigma", "alpha": "alpha"}
NOISE_LEVELS = (0.25, 0.5, 0.65, 1.0, 1.7, 2.5)
U_NOISE_MPS = (1.0, 2.0, 3.0, 5.0, 7.0, 9.0)
GUSTS_MPS = (0.5, 1.0, 2.0, 3.0, 4.0, 5.0)
NEAR_BASELINE_ETA = 0.1


def _thermal(w: float, z: float) -> Variant:
    return Variant(
        f"thermal_w{w:g}_z{z:g}",
        f"w* {w:g}, z* {z:g}",
        eval_env={"w_star_mps": w, "z_star_m": z},
        params={"group": "thermal", "w_star_mps": w, "z_star_m": z},
    )


def _noise(sensor: str, level: float) -> Variant:
    return Variant(
        f"noise_{sensor}_{level:g}",
        f"{SENSOR_LABEL[sensor]} noise {level:g} std",
        eval_env={"sensor_noise_std": {sensor: level * SENSOR_STD[sensor]}},
        params={"group": "sensor", "sensor": sensor, "level": level},
    )


VARIANTS = (
    Variant("nominal", "nominal", params={"group": "nominal"}),
    *(_thermal(w, z) for w in W_STARS for z in Z_STARS),
    *(_noise(s, k) for s in SENSOR_STD for k in NOISE_LEVELS),
    *(
        Variant(
            f"u_sensor_{s:g}",
            f"u sensor noise {s:g} m/s",
            eval_env={"sensor_noise_std": {"wind": s}},
            params={"group": "u_sensor", "std_mps": s},
        )
        for s in U_NOISE_MPS
    ),
    *(
        Variant(
            f"gusts_{s:g}",
            f"gusts {s:g} m/s",
            eval_env={"gust_std_mps": s, "gust_period_s": 20.0},
            params={"group": "gusts", "std_mps": s},
        )
        for s in GUSTS_MPS
    ),
)
_STRONG = [f"thermal_w{w:g}_z{z:g}" for w in W_STARS if w >= 5 for z in Z_STARS]
_WEAK = [f"thermal_w{w:g}_z{z:g}" for w in W_STARS if w < 5 for z in Z_STARS]
_AT_ONE_STD = [f"noise_{s}_1" for s in SENSOR_STD]

ROBUSTNESS = Experiment(
    name="robustness",
    title="Robustness of a trained agent: thermals, sensor noise, gusts",
    figure="Fig. 6",
    summary=(
        "One trained agent, no further training, at u = 3 m/s: other thermals (w*, z*), Gaussian noise on "
        "one sensor at a time, and noise on the u sensor against physical gusts."
    ),
    variants=VARIANTS,
    winds=(3.0,),
    base=dict,
    trains=False,
    model=str(AGENT),
    episodes=20,
    figures=("thermal_grid", "sensor_noise", "wind_noise"),
    claims=(
        Claim(
            "the agent generalises to every w* >= 5 m/s and every z*, with efficiency > 70 %",
            "eta > 0.7 in each such thermal",
            lambda m: c.each(m, _STRONG, "eta", ">", 0.7),
        ),
        Claim(
            "in weak thermals (w* = 3 m/s) it performs quite poorly",
            "eta < 0.5 in each w* = 3 m/s thermal",
            lambda m: c.each(m, _WEAK, "eta", "<", 0.5),
        ),
        Claim(
            "theta is the most sensitive sensor",
            "lowest climb rate of the five sensors at 1 std of noise",
            lambda m: c.lowest(m, "noise_theta_1", _AT_ONE_STD),
        ),
        Claim(
            "V is the least sensitive sensor",
            "highest climb rate of the five sensors at 1 std of noise",
            lambda m: c.lowest(m, "noise_airspeed_1", _AT_ONE_STD, highest=True),
        ),
        Claim(
            "theta noise of about 0.65 std brings the climb rate down to the baseline",
            f"eta <= {NEAR_BASELINE_ETA} at 0.65 std",
            lambda m: c.each(m, ["noise_theta_0.65"], "eta", "<=", NEAR_BASELINE_ETA),
        ),
        Claim(
            "V needs about 1.7 std of noise for the same loss",
            f"eta <= {NEAR_BASELINE_ETA} at 1.7 std",
            lambda m: c.each(m, ["noise_airspeed_1.7"], "eta", "<=", NEAR_BASELINE_ETA),
        ),
        Claim(
            "u-sensor noise reaches the baseline only at about 7 m/s (the agent averages u over its memory)",
            f"eta > {NEAR_BASELINE_ETA} with 3 m/s of noise, <= {NEAR_BASELINE_ETA} with 7 m/s",
            lambda m: c.both(
                c.each(m, ["u_sensor_3"], "eta", ">", NEAR_BASELINE_ETA),
                c.each(m, ["u_sensor_7"], "eta", "<=", NEAR_BASELINE_ETA),
            ),
        ),
        Claim(
            "gusts degrade the climb monotonically, to the baseline at about 3 m/s",
            f"climb rate falls with the gusts' std, eta <= {NEAR_BASELINE_ETA} at 3 m/s",
            lambda m: c.both(
                c.decreasing(m, ["nominal", *(f"gusts_{s:g}" for s in GUSTS_MPS)]),
                c.each(m, ["gusts_3"], "eta", "<=", NEAR_BASELINE_ETA),
            ),
        ),
        Claim(
            "physical gusts hurt more than the same noise on the u sensor",
            "climb rate with 3 m/s of u-sensor noise significantly above that with 3 m/s gusts",
            lambda m: c.greater(m, "u_sensor_3", "gusts_3", "climb"),
        ),
    ),
    notes=(
        "The agent is the shipped training/agents/paper_scratch (PPO, trained from scratch on the paper's "
        "formulation as 0.2 corrects it, any heading, u up to 8 m/s), not the paper's DDPG agent; --model "
        "evaluates another.",
        "Noise levels are multiples of the paper's spreads (Fig. 6b caption), not of this agent's own.",
        f"'The baseline' is read as eta <= {NEAR_BASELINE_ETA} (eta = 0 is gliding straight).",
    ),
)

EXPERIMENTS = (ROBUSTNESS,)
