"""The paper's training experiments (Flato et al. 2024, Figs. 4 and 5 and the text).

Every experiment starts from :func:`~.registry.paper_base`: ``paper.yaml`` (the paper's
point-mass formulation and reset, reward v_z + P_center + P_stab + crash, wind curriculum)
with the project's CPU-tuned PPO learner. Each variant changes only what its name says;
the tests check that every override does change the config as claimed.
"""

from __future__ import annotations

from thermalsoar.envs.observation import NOMINAL_VARIABLES
from thermalsoar.training.experiments import claims as c
from thermalsoar.training.experiments.registry import Claim, Experiment, Variant, learner, merge, paper_base

ALL_WINDS = (0.0, 1.0, 2.0, 3.0, 4.0, 5.0, 6.0)
PPO_NOTE = (
    "Learner: PPO, the fast recipe of quickstart.yaml (64-64 networks starting at an action spread of 0.14, "
    "128 batched gliders, minibatch 4,096, 5 epochs; registry.paper_base says why not the paper's 200-200, "
    "which did not soar within 8e5 s where this one soars within 1e6 s); the paper used DDPG (the "
    "`algorithms` experiment compares learners)."
)
STAB_NOTE = "P_stab is 10 per second left (the paper: 1), as in every shipped config (configs/README.md)."
BUDGET_NOTE = (
    "Budgets are simulated seconds per variant and seed (--sim-s; the paper flew about 1e7 per agent); "
    "the 'Converged?' table says whether each variant's learning curve was still changing at the end."
)


def _single_stage(u_min: float, u_max: float):
    """A base with u uniform in [u_min, u_max] throughout (no curriculum)."""

    def base() -> dict:
        return merge(paper_base(), {"curriculum": [{"u_min": u_min, "u_max": u_max, "steps": 10_000_000}]})

    return base


# -- Fig. 4: reward shaping ------------------------------------------------------------------------
# reward terms as in configs/vz_only.yaml, vz_stab.yaml, vz_center.yaml and all.yaml
REWARD_VARIANTS = (
    Variant("vz", "v_z", {"env": {"reward_terms": ["climb"]}}),
    Variant("vz_stab", "v_z + P_stab", {"env": {"reward_terms": ["climb", "stability"]}}),
    Variant("vz_center", "v_z + P_center", {"env": {"reward_terms": ["climb", "center", "crash"]}}),
    Variant("vz_stab_center", "v_z + P_stab + P_center"),  # the base's: climb, center, stability, crash
)
REWARDS = Experiment(
    name="rewards",
    title="Reward shaping: the learning bottlenecks",
    figure="Fig. 4",
    summary=(
        "Four reward functions, trained with u uniform in [2.5, 3.5] m/s and no curriculum; learning curves "
        "of episode length, time within 80 m of the centre and eta (seeded episodes at u = 3 m/s), and the "
        "final policies evaluated at u = 3 m/s."
    ),
    variants=REWARD_VARIANTS,
    winds=(3.0,),
    base=_single_stage(2.5, 3.5),
    figures=("learning_curves",),
    claims=(
        Claim(
            "v_z alone does not stabilise: the agent crashes early",
            "episodes end before 90 % of the 200 s on average",
            lambda m: c.each(m, ["vz"], "length", "<", 0.9),
        ),
        Claim(
            "v_z + P_center does not overcome the stabilisation bottleneck",
            "episodes end before 90 % of the 200 s on average",
            lambda m: c.each(m, ["vz_center"], "length", "<", 0.9),
        ),
        Claim(
            "v_z + P_stab flies stably but does not stay near the thermal",
            "episodes last >= 90 % of the 200 s, and < 50 % of the time flown is within 80 m",
            lambda m: c.both(
                c.each(m, ["vz_stab"], "length", ">=", 0.9), c.each(m, ["vz_stab"], "in_thermal", "<", 0.5)
            ),
        ),
        Claim(
            "v_z + P_stab + P_center flies stably, near the centre, and soars",
            "episodes last >= 90 % of the 200 s, >= 80 % of the time within 80 m, eta > 0",
            lambda m: c.both(
                c.each(m, ["vz_stab_center"], "length", ">=", 0.9),
                c.each(m, ["vz_stab_center"], "in_thermal", ">=", 0.8),
                c.each(m, ["vz_stab_center"], "eta", ">", 0.0),
            ),
        ),
        Claim(
            "only the full shaping soars efficiently",
            "eta of v_z + P_stab + P_center significantly above each other reward's",
            lambda m: c.both(*(c.greater(m, "vz_stab_center", o) for o in ("vz", "vz_stab", "vz_center"))),
        ),
    ),
    notes=(
        "u uniform in [2.5, 3.5] m/s from the start, as in the paper's protocol for Fig. 4.",
        "Fig. 4a of the paper plots the fraction of stable flight time; here the episode length over 200 s.",
        PPO_NOTE,
        STAB_NOTE,
        BUDGET_NOTE,
    ),
)

# -- Fig. 5a: u in the state -----------------------------------------------------------------------
WITHOUT_U = tuple(v for v in NOMINAL_VARIABLES if v != "wind")
STATE_U = Experiment(
    name="state-u",
    title="The horizontal wind u in the state",
    figure="Fig. 5a",
    summary=(
        "The nominal agent against one whose observation lacks u ({V, v_z, sigma, alpha, theta}), both with "
        "8 frames of memory and the nominal wind curriculum; eta at u = 0..6 m/s."
    ),
    variants=(
        Variant("with_u", "u in the state"),
        Variant("without_u", "without u", {"env": {"observation": list(WITHOUT_U)}}),
    ),
    winds=ALL_WINDS,
    base=paper_base,
    # measured (version 0.2.5, 3 seeds, --snapshots --convergence): at 1e7 s the nominal variant's eta
    # changes by at most 0.016 +- 0.015 over the last fifth at every u = 0, 3, 5, 6 m/s: converged. At u = 6
    # it stays at -1.18 until the curriculum reaches 6 m/s (4e6 s) and climbs to 0.55 by 8e6 s, so the
    # 4e6 s measured before (flat at u = 3, where the learning curve is flown) had not converged in strong wind
    sim_s=1e7,
    figures=("eta_vs_wind", "learning_curves"),
    claims=(
        Claim(
            "without u in the state the agent is significantly less efficient",
            "eta over u = 0..6 m/s with u significantly above eta without",
            lambda m: c.greater(m, "with_u", "without_u"),
        ),
        Claim(
            "the nominal agent soars at every u = 0..6 m/s",
            "eta > 0 at each u",
            lambda m: c.both(*(c.each(m, ["with_u"], "eta", ">", 0.0, [u]) for u in ALL_WINDS)),
        ),
    ),
    notes=(
        "Curriculum of paper.yaml: u_max 2 -> 4 -> 6 -> 8 m/s (the paper: 2 -> 4 -> 6), stage lengths "
        "scaled to the budget.",
        PPO_NOTE,
        STAB_NOTE,
        BUDGET_NOTE,
    ),
)

# -- Fig. 5b: memory -------------------------------------------------------------------------------
MEMORIES = tuple(range(1, 10))
MEMORY = Experiment(
    name="memory",
    title="Memory of previous states",
    figure="Fig. 5b",
    summary=(
        "Agents with 1 to 9 previous frames in the state (nominal: 8), trained with u uniform in [1, 3] m/s, "
        "evaluated at u = 2 m/s: eta and the time within 80 m."
    ),
    # memory 8 is the nominal (the base's), so its variant changes nothing
    variants=tuple(
        Variant(f"memory_{k}", f"memory {k}", {"env": {"memory": k}} if k != 8 else {}, params={"memory": k})
        for k in MEMORIES
    ),
    winds=(2.0,),
    base=_single_stage(1.0, 3.0),
    # measured (version 0.2.1, 3 seeds): the nominal variant (memory 8) changes by +0.005 +- 0.005 in eta
    # over the last fifth (1.6e6-2e6 s), every memory within 0.013: converged
    sim_s=2e6,
    curve_wind_mps=2.0,
    figures=("memory", "learning_curves"),
    claims=(
        Claim(
            "a memory of >= 2 previous steps (3 s) is enough to stay mostly in the thermal",
            ">= 80 % of the time within 80 m for every memory >= 2 that was run",
            lambda m: c.each(m, m.present([f"memory_{k}" for k in MEMORIES if k >= 2]), "in_thermal", ">=", 0.8),
        ),
        Claim(
            "soaring efficiently needs a memory of >= 5 steps",
            "mean eta over memories 5-9 significantly above the mean over memories 1-4 (those run)",
            lambda m: c.pooled_greater(
                m,
                m.present([f"memory_{k}" for k in MEMORIES if k >= 5]),
                m.present([f"memory_{k}" for k in MEMORIES if k < 5]),
            ),
        ),
    ),
    notes=(
        "No curriculum: u uniform in [1, 3] m/s throughout, as the paper's memory study.",
        PPO_NOTE,
        STAB_NOTE,
        BUDGET_NOTE,
    ),
)

# -- actions ---------------------------------------------------------------------------------------
ACTIONS = Experiment(
    name="actions",
    title="Which attitude angles the agent controls",
    figure="text (Actions)",
    summary=(
        "Bank only against bank + angle of attack (nominal) and bank + AoA + sideslip, with the nominal "
        "curriculum; eta at u = 0..6 m/s."
    ),
    variants=(
        Variant("bank", "bank", {"env": {"actions": ["bank"]}}),
        Variant("bank_alpha", "bank + AoA"),
        Variant("bank_alpha_sideslip", "bank + AoA + sideslip", {"env": {"actions": ["bank", "alpha", "sideslip"]}}),
    ),
    winds=ALL_WINDS,
    base=paper_base,
    # the nominal variant (bank + AoA) is state-u's nominal agent, converged at every wind at 1e7 s
    # (version 0.2.5; at 4e6 s it was flat at u = 3 only)
    sim_s=1e7,
    figures=("eta_vs_wind", "learning_curves"),
    claims=(
        Claim(
            "controlling the angle of attack is crucial: bank alone does not soar efficiently in wind",
            "eta over u = 0..6 m/s with bank + AoA significantly above bank only",
            lambda m: c.greater(m, "bank_alpha", "bank"),
        ),
        Claim(
            "adding sideslip gives no gain and slows convergence",
            "at equal budget, eta with sideslip not significantly above bank + AoA",
            lambda m: c.not_greater(m, "bank_alpha_sideslip", "bank_alpha"),
        ),
    ),
    notes=("With bank only, the angle of attack stays at its start value (6 deg).", PPO_NOTE, STAB_NOTE, BUDGET_NOTE),
)

# -- curriculum ------------------------------------------------------------------------------------
CURRICULUM = Experiment(
    name="curriculum",
    title="The wind curriculum",
    figure="text (Thermal soaring under horizontal wind)",
    summary=(
        "The nominal wind curriculum (u_max 2 -> 4 -> 6 -> 8 m/s) against u uniform in its last range "
        "[0, 8] m/s from the start; eta at u = 0..6 m/s."
    ),
    variants=(
        Variant("curriculum", "curriculum"),
        Variant("no_curriculum", "no curriculum", {"curriculum": [{"u_min": 0.0, "u_max": 8.0, "steps": 10_000_000}]}),
    ),
    winds=ALL_WINDS,
    base=paper_base,
    # the nominal variant is state-u's, flown identically: converged at every wind at 1e7 s (version 0.2.5)
    sim_s=1e7,
    figures=("eta_vs_wind", "learning_curves"),
    claims=(
        Claim(
            "the curriculum is crucial for soaring at different wind speeds",
            "eta over u = 0..6 m/s with the curriculum significantly above without",
            lambda m: c.greater(m, "curriculum", "no_curriculum"),
        ),
        Claim(
            "(the gain is in strong wind)",
            "eta over u = 4..6 m/s with the curriculum significantly above without",
            lambda m: c.greater(m, "curriculum", "no_curriculum", winds=[4.0, 5.0, 6.0]),
        ),
    ),
    notes=(
        "The curriculum's stage lengths keep paper.yaml's proportions (2:2:4:2), scaled to the expected "
        "steps of the budget.",
        PPO_NOTE,
        STAB_NOTE,
        BUDGET_NOTE,
    ),
)


# -- algorithms ------------------------------------------------------------------------------------
def _ddpg(m: c.Measured) -> list[str]:
    """The DDPG variant a claim tests: the batched one where it ran (the paper's learner at
    the paper's budget), else the single-env one."""
    return m.present(["ddpg_batched", "ddpg"])[:1]


ALGORITHMS = Experiment(
    name="algorithms",
    title="Learning algorithms at equal budget",
    figure="Methods (Training algorithm)",
    summary=(
        "DDPG (the paper's, with nominal.yaml's settings: one env, a gradient step per decision), DDPG on 64 "
        "batched envs (ddpg_batched.yaml: a gradient step per 32 decisions), PPO (the project's CPU recipe, "
        "ppo.yaml), SAC (sac_fast.yaml) and TD3 (td3_fast.yaml) on the nominal problem and curriculum, each "
        "for the same budget (wall clock with --budget-s, simulated seconds with --sim-s); eta at u = 0..6 m/s."
    ),
    variants=(
        Variant("ddpg", "DDPG", learner("nominal")),
        Variant("ddpg_batched", "DDPG, 64 batched envs", learner("ddpg_batched")),
        Variant("ppo", "PPO", learner("ppo")),
        Variant("sac", "SAC", learner("sac_fast")),
        Variant("td3", "TD3", learner("td3_fast")),
    ),
    winds=ALL_WINDS,
    base=paper_base,
    figures=("eta_vs_wind", "learning_curves"),
    jsbsim_training=(
        "it compares learners, and on JSBSim every job flies jsbsim_ppo.yaml's PPO; the off-policy learners "
        "would manage about 50 simulated s per wall-clock second there"
    ),
    claims=(
        Claim(
            "DDPG learns to soar",
            "eta over u = 0..6 m/s > 0 (DDPG on batched envs where it ran, else DDPG)",
            lambda m: c.each(m, _ddpg(m), "eta", ">", 0.0),
        ),
        Claim("PPO also learns to soar", "eta over u = 0..6 m/s > 0", lambda m: c.each(m, ["ppo"], "eta", ">", 0.0)),
        Claim(
            "PPO learns more slowly than DDPG",
            "at equal budget (wall clock, or simulated seconds with --sim-s), eta of DDPG significantly above PPO's",
            lambda m: c.greater(m, (_ddpg(m) or ["ddpg"])[0], "ppo"),
        ),
    ),
    notes=(
        "Each learner keeps its own recipe's settings (envs, network, rates); only the problem is shared.",
        "The off-policy learners on one env fly about 100 simulated seconds per wall-clock second on one core, "
        "DDPG on 64 batched envs about 2,700 (CPU time, scripts/bench_train.py), PPO about 10,000, so with a "
        "wall-clock budget the curriculum's stages are sized per learner (registry.reference_rate).",
        STAB_NOTE,
        BUDGET_NOTE,
    ),
)

EXPERIMENTS = (REWARDS, STATE_U, MEMORY, ACTIONS, CURRICULUM, ALGORITHMS)
