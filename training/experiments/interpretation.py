"""The paper's interpretation experiment (Fig. 7): the policy network's functional modes.

One nominal agent is trained with u uniform in [1, 2] m/s; its policy is saved at every
learning-curve point, and three of those snapshots ("young", "intermediate", "expert")
are analysed by :mod:`.clusters` after training: hidden-layer activations along seeded
episodes, k-means with k at the SSE knee, the labels over theta. The analysis runs in the
job, after the usual evaluation of the final policy, and its result goes into the job's
``result.json`` (``analysis``), which the claims below and the figures read.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from thermalsoar.training.experiments import claims as c
from thermalsoar.training.experiments.clusters import SEARCH_S, THETA_BINS
from thermalsoar.training.experiments.paper import BUDGET_NOTE, PPO_NOTE, STAB_NOTE
from thermalsoar.training.experiments.registry import Claim, Experiment, Variant, merge, paper_base

VARIANT = "nominal"
#: "about four clusters": the expert's k at the knee within these bounds
K_RANGE = (3, 5)
#: a search cluster: at least this share of its time steps in the first SEARCH_S of the
#: episodes, and present there in at least this fraction of the episodes
SEARCH_SHARE = 0.5
SEARCH_EPISODES = 0.5


def _base() -> dict[str, Any]:
    """The paper's nominal problem with u uniform in [1, 2] m/s throughout (no curriculum)."""
    return merge(paper_base(), {"curriculum": [{"u_min": 1.0, "u_max": 2.0, "steps": 10_000_000}]})


def _runs(m: c.Measured) -> list[tuple[int, dict[str, Any]]]:
    """(seed, analysis) of every analysed job of the nominal variant."""
    return [(int(j["seed"]), j["analysis"]) for j in m.jobs.get(VARIANT, []) if j.get("analysis")]


def _ages(analysis: dict[str, Any]) -> dict[str, dict[str, Any]]:
    return {row["age"]: row for row in analysis["ages"]}


def about_four(m: c.Measured) -> c.Verdict:
    runs = _runs(m)
    if not runs:
        return c.MISSING
    ks = [(seed, {age: row["k"] for age, row in _ages(a).items()}) for seed, a in runs]
    held = all(K_RANGE[0] <= k["expert"] <= K_RANGE[1] for _, k in ks)
    text = "; ".join(f"seed {s}: k " + ", ".join(f"{age} {k}" for age, k in by.items()) for s, by in ks)
    return c.Verdict(held, text)


def more_theta_with_age(m: c.Measured) -> c.Verdict:
    """The expert's theta association significantly above the young agent's: over seed
    means with >= 2 seeds, else with the paired bootstrap over episodes of the one seed."""
    runs = _runs(m)
    if not runs:
        return c.MISSING
    diffs = np.array([a["first_to_last"]["difference"] for _, a in runs])
    if len(diffs) >= 2:
        d, se = float(diffs.mean()), float(diffs.std(ddof=1) / math.sqrt(len(diffs)))
    else:
        d, se = float(diffs[0]), float(runs[0][1]["first_to_last"]["se"])
    per_age: dict[str, list[float]] = {}
    for _, a in runs:
        for age, row in _ages(a).items():
            per_age.setdefault(age, []).append(row["theta_association"])
    text = (
        "theta association "
        + ", ".join(f"{age} {np.mean(v):.3f}" for age, v in per_age.items())
        + f"; expert - young {d:+.3f} ± {se:.3f} ({len(runs)} seed(s))"
    )
    return c.Verdict(bool(d > c.SIGNIFICANT_SE * se), text)


def search_at_start(m: c.Measured) -> c.Verdict:
    runs = _runs(m)
    if not runs:
        return c.MISSING
    found = [(seed, _ages(a)["expert"]["search"]) for seed, a in runs]
    held = all(s["start_share"] >= SEARCH_SHARE and s["episodes_frac"] >= SEARCH_EPISODES for _, s in found)
    text = "; ".join(
        f"seed {seed}: cluster {s['cluster']}, {100 * s['start_share']:.0f} % of its steps in the first "
        f"{SEARCH_S:g} s, there in {100 * s['episodes_frac']:.0f} % of the episodes"
        for seed, s in found
    )
    return c.Verdict(held, text)


NOTES = (
    "Ages: snapshots at the learning-curve points (seeded episodes at u = 1.5 m/s); young is the first "
    "after the start, intermediate the one whose curve eta is nearest halfway between young and final, "
    "expert the final policy.",
    "Each age flies the evaluation's seeded episodes (20 per u = 1 and 2 m/s by default) and is clustered "
    "on its own activations: the 200 + 200 tanh outputs of PPO's policy network (the paper's DDPG actor "
    "used ReLU).",
    "k-means (scikit-learn, 10 starts) for k = 1..10, k at the knee of the SSE curve (kneed); without a "
    "knee, the smallest k giving 90 % of the SSE drop.",
    f"Theta association: I(label; theta bin) / H(label), {THETA_BINS} bins of {360 // THETA_BINS} deg "
    "(0: the label tells nothing of theta, 1: a function of it); its error is a bootstrap over "
    "episodes, paired across the ages.",
    "theta here is the air-relative heading against the wind, mirrored by the turn direction as in the "
    "observation, from the env's state (no sensor noise).",
    PPO_NOTE,
    STAB_NOTE,
    BUDGET_NOTE,
)


CLUSTERS = Experiment(
    name="clusters",
    title="Opening the black box: clusters of the policy network's activations",
    figure="Fig. 7",
    summary=(
        "A nominal agent trained with u uniform in [1, 2] m/s, analysed at three ages (young, intermediate, "
        "expert): k-means on its hidden-layer activations along seeded episodes, each decision labelled "
        "with its nearest cluster, and the labels' distribution over theta, the angle to the wind."
    ),
    variants=(Variant(VARIANT, "nominal, u in [1, 2] m/s"),),
    winds=(1.0, 2.0),
    base=_base,
    episodes=20,
    curve_wind_mps=1.5,
    # the ages are learning-curve points of a run of this many simulated seconds, the same
    # on any machine (the 0.2.3 runs' 300 s of wall clock flew about 4.5e6 s each)
    sim_s=4.5e6,
    figures=("learning_curves", "cluster_sse", "cluster_tracks", "cluster_theta"),
    claims=(
        Claim(
            "the hidden-layer activations divide into about four clusters",
            f"the expert's k at the SSE knee in {K_RANGE[0]}..{K_RANGE[1]} (every seed)",
            about_four,
        ),
        Claim(
            "with the agent's age the cluster labels become more correlated with theta (its phase in the circle)",
            "theta association of the expert significantly above the young agent's",
            more_theta_with_age,
        ),
        Claim(
            "one cluster marks the short thermal search at the start of each trajectory",
            f"in the expert, a cluster with >= {100 * SEARCH_SHARE:.0f} % of its time steps in the first "
            f"{SEARCH_S:g} s, there in >= {100 * SEARCH_EPISODES:.0f} % of the episodes (every seed)",
            search_at_start,
        ),
    ),
    notes=NOTES,
    snapshots=True,
    analysis="thermalsoar.training.experiments.clusters:analyse_job",
)

EXPERIMENTS = (CLUSTERS,)
