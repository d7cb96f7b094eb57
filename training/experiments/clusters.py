"""Opening the black box (the paper's Fig. 7): clusters of the policy network's activations.

At every decision of a flown episode the outputs of all hidden-layer neurons of the
deterministic actor (its tanh or ReLU outputs, layer after layer) are concatenated into
one vector. k-means on these vectors, with k at the knee of the SSE-against-k curve,
labels every time step with its nearest cluster. The paper finds about four clusters,
labels that follow theta (the angle to the wind, the phase of the circle) more closely as
the agent matures, and one cluster for the short search at the start of an episode.

The agent's "ages" are snapshots saved at the learning-curve points of one training run
(:mod:`.curve`): the first after the start ("young"), the one whose curve eta lies nearest
halfway between the young and the final one ("intermediate"), and the final ("expert").
Each snapshot flies the same seeded episodes and is clustered on its own (its neurons are
its own). How much the labels follow theta is the uncertainty coefficient
I(label; theta bin) / H(label) over 12 bins of 30 degrees: 0 when the label says nothing of
theta's bin, 1 when it is a function of it, whatever k; its standard error comes from a
bootstrap over episodes, paired across the three ages (they met the same starts).

scikit-learn and kneed are imported inside the functions: importing the experiments
package needs neither (``pip install 'thermalsoar[experiments]'``).
"""

from __future__ import annotations

import math
import warnings
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from thermalsoar.envs.errors import ConfigError
from thermalsoar.envs.observation import theta_rad
from thermalsoar.training.episodes import episode_plan, run_episode

AGES = ("young", "intermediate", "expert")
K_MAX = 10
THETA_BINS = 12
#: the first seconds of an episode, where the paper sees the search cluster
SEARCH_S = 20.0
BOOTSTRAP = 200
#: the fallback when the SSE curve has no knee: the smallest k giving this share of the
#: whole drop from SSE(1) to SSE(k_max)
FALLBACK_SHARE = 0.9
#: winds whose first episode per age goes into the result with its labels (the tracks figure)
TRACKS = 2


# -- the network -----------------------------------------------------------------------------------
def _hidden_outputs(layers: Any, x: Any, has_output_layer: bool) -> Any:
    """Run ``layers`` (a torch Sequential) on ``x``, concatenating the outputs of its
    activation modules; with ``has_output_layer`` the last Linear and what follows it are
    the action head, not a hidden layer, and are left out."""
    import torch

    modules = list(layers)
    linear = [i for i, m in enumerate(modules) if isinstance(m, torch.nn.Linear)]
    end = linear[-1] if has_output_layer else len(modules)
    kept = []
    for module in modules[:end]:
        x = module(x)
        if not isinstance(module, torch.nn.Linear):
            kept.append(x)
    if not kept:
        raise ConfigError("the policy network has no hidden layers to cluster")
    return torch.cat(kept, dim=1)


def activations(model: Any, obs: np.ndarray) -> np.ndarray:
    """Hidden-layer activations of an SB3 model's deterministic actor, one row per observation.

    PPO: ``policy.mlp_extractor.policy_net``; SAC: the actor's ``latent_pi``; TD3 and DDPG:
    the actor's ``mu`` without its output layer. The observations are fed as
    ``model.predict`` feeds them (the features extractor's preprocessing); the project's
    models see the env's fixed-range scaled observations, with no observation normaliser
    (their VecNormalize scales rewards only, see :mod:`thermalsoar.training.policies.export`).
    """
    import torch
    from stable_baselines3.common.policies import ActorCriticPolicy, BasePolicy
    from stable_baselines3.sac.policies import SACPolicy
    from stable_baselines3.td3.policies import TD3Policy

    policy = model.policy
    if not isinstance(policy, (ActorCriticPolicy, SACPolicy, TD3Policy)):
        raise ConfigError(f"cannot read the activations of a {type(policy).__name__}: PPO, SAC, TD3 or DDPG only")
    x = torch.as_tensor(np.asarray(obs, dtype=np.float32).reshape(-1, *policy.observation_space.shape))
    with torch.no_grad():
        if isinstance(policy, ActorCriticPolicy):
            features = BasePolicy.extract_features(policy, x, policy.pi_features_extractor)
            return _hidden_outputs(policy.mlp_extractor.policy_net, features, False).numpy()
        actor, sac = policy.actor, isinstance(policy, SACPolicy)
        features = actor.extract_features(x, actor.features_extractor)
        return _hidden_outputs(actor.latent_pi if sac else actor.mu, features, not sac).numpy()


# -- k-means ---------------------------------------------------------------------------------------
def choose_k(sse_by_k: Mapping[int, float]) -> int:
    """k at the knee of the SSE curve (kneed, convex and decreasing, as the paper's method).

    Without a knee (a straight or flat curve, or fewer than three points) the fallback is
    the smallest k that gives :data:`FALLBACK_SHARE` of the whole drop from the first k's
    SSE to the last's (the first k when the SSE does not drop).
    """
    ks = sorted(int(k) for k in sse_by_k)
    if not ks:
        raise ConfigError("choose_k needs the SSE of at least one k")
    sse = [float(sse_by_k[k]) for k in ks]
    if len(ks) >= 3:
        from kneed import KneeLocator

        with warnings.catch_warnings():
            warnings.simplefilter("ignore")  # kneed warns when it finds no knee: the fallback's case
            knee = KneeLocator(ks, sse, curve="convex", direction="decreasing").knee
        if knee is not None:
            return int(knee)
    drop = sse[0] - sse[-1]
    if not drop > 0:
        return ks[0]
    return next(k for k, s in zip(ks, sse) if sse[0] - s >= FALLBACK_SHARE * drop)


@dataclass(frozen=True)
class Clustering:
    k: int
    sse_by_k: dict[int, float]
    labels: np.ndarray
    centres: np.ndarray

    def predict(self, vectors: np.ndarray) -> np.ndarray:
        """The nearest centre of each vector."""
        d = ((np.asarray(vectors)[:, None, :] - self.centres[None, :, :]) ** 2).sum(axis=2)
        return d.argmin(axis=1)


def cluster(vectors: np.ndarray, k_max: int = K_MAX, seed: int = 0, n_init: int = 10, threads: int = 1) -> Clustering:
    """k-means (scikit-learn, ``n_init`` starts) for k = 1..k_max, k chosen by :func:`choose_k`.

    ``threads``: OpenMP threads of k-means; one by default, as an experiment job holds one
    core (more threads than free cores make it slower, not faster).
    """
    from sklearn.cluster import KMeans
    from threadpoolctl import threadpool_limits

    x = np.asarray(vectors, dtype=np.float32)  # the activations' precision; k-means runs faster on it
    if x.ndim != 2 or len(x) == 0:
        raise ConfigError(f"cluster needs a non-empty 2-D array of vectors, got shape {x.shape}")
    if k_max < 1:
        raise ConfigError(f"k_max must be >= 1, got {k_max}")
    top = min(int(k_max), len(np.unique(x, axis=0)))  # no more clusters than distinct vectors
    with threadpool_limits(limits=int(threads)):
        fits = {k: KMeans(n_clusters=k, n_init=n_init, random_state=seed).fit(x) for k in range(1, top + 1)}
    sse = {k: float(f.inertia_) for k, f in fits.items()}
    k = choose_k(sse)
    return Clustering(k, sse, fits[k].labels_.astype(int), fits[k].cluster_centers_)


# -- labels and theta ------------------------------------------------------------------------------
def theta_bin(theta_rad: np.ndarray, bins: int = THETA_BINS) -> np.ndarray:
    """The bin of each theta in ``bins`` equal bins over [-pi, pi)."""
    t = (np.asarray(theta_rad, dtype=np.float64) + math.pi) / (2.0 * math.pi)
    return (np.floor(t * bins).astype(int)) % bins


def theta_association(labels: np.ndarray, theta_rad: np.ndarray, bins: int = THETA_BINS) -> float:
    """I(label; theta bin) / H(label): the share of the label's uncertainty theta's bin removes."""
    from sklearn.metrics import mutual_info_score

    labels = np.asarray(labels)
    p = np.unique(labels, return_counts=True)[1] / max(len(labels), 1)
    h = float(-(p * np.log(p)).sum())
    if h <= 0.0:
        return 0.0
    return float(mutual_info_score(labels, theta_bin(theta_rad, bins)) / h)


def label_histogram(labels: np.ndarray, theta_rad: np.ndarray, k: int, bins: int = THETA_BINS) -> np.ndarray:
    """Time steps per (cluster, theta bin): the distribution of the labels over theta."""
    flat = np.asarray(labels, dtype=int) * bins + theta_bin(theta_rad, bins)
    return np.bincount(flat, minlength=k * bins).reshape(k, bins)


def search_cluster(labels: Sequence[np.ndarray], times_s: Sequence[np.ndarray], k: int) -> dict[str, Any]:
    """The cluster with the largest share of its time steps in the first :data:`SEARCH_S`
    of the episodes, that share, and the fraction of episodes where it appears there."""
    lab, t = np.concatenate(labels), np.concatenate(times_s)
    early = t < SEARCH_S
    share = np.array([early[lab == c].mean() if (lab == c).any() else 0.0 for c in range(k)])
    best = int(share.argmax())
    seen = np.mean([bool(((lb == best) & (ts < SEARCH_S)).any()) for lb, ts in zip(labels, times_s)])
    return {"cluster": best, "start_share": float(share[best]), "episodes_frac": float(seen)}


# -- flying the snapshots --------------------------------------------------------------------------
@dataclass
class ClusterFlight:
    """One episode's decisions: the observation each was made on, theta, time, position."""

    wind_mps: float
    obs: np.ndarray
    theta_rad: np.ndarray
    time_s: np.ndarray
    east_m: np.ndarray
    north_m: np.ndarray


def fly(
    model: Any, options: dict[str, Any], winds: Sequence[float], episodes: int, base_seed: int
) -> list[ClusterFlight]:
    """The seeded episodes of the evaluation protocol (:mod:`thermalsoar.training.episodes`),
    recording every decision. theta is the air-relative heading against the wind, mirrored
    by the turn direction as in the observation, from the env's info (no sensor noise)."""
    # lazy: loads numba, which importing this module does not need
    from thermalsoar.training.evaluation.evaluate import make_env, policy_actor

    env, act = make_env(options), policy_actor(model)
    out = []
    try:
        for u, _, seed in episode_plan(base_seed, winds, episodes):
            rows: list[tuple] = []

            def observe(obs: np.ndarray, info: dict[str, Any], rows: list = rows) -> None:
                wn, we = info["wind_estimate_ne_mps"]
                theta = theta_rad(info["heading_rad"], wn, we, info["bank_rad"])
                rows.append((np.asarray(obs, np.float32), theta, info["time_s"], *info["relative_position_ne_m"]))

            run_episode(env, act, seed, {"wind_mps": u}, observe)
            rows = rows[:-1]  # the last observation ends the episode: no decision follows it
            obs, theta, t, north, east = (np.array(c) for c in zip(*rows))
            out.append(ClusterFlight(u, obs, theta, t, east, north))
    finally:
        env.close()
    return out


def pick_snapshots(rows: Sequence[Mapping[str, Any]], steps: set[int]) -> dict[str, Mapping[str, Any]]:
    """young, intermediate and expert among the learning-curve rows that have a snapshot
    (module docstring); with fewer than three rows some ages share one."""
    rows = [r for r in rows if int(r["step"]) in steps]
    if not rows:
        raise ConfigError("no learning-curve row has a policy snapshot: the run saved none")
    trained = [r for r in rows if int(r["step"]) > 0] or rows
    young, expert = trained[0], trained[-1]
    middle = trained[1:-1] or [trained[len(trained) // 2]]
    half = 0.5 * (_eta(young) + _eta(expert))
    intermediate = min(middle, key=lambda r: abs(_eta(r) - half))
    return {"young": young, "intermediate": intermediate, "expert": expert}


def _eta(row: Mapping[str, Any]) -> float:
    eta = row.get("eta_mean")
    return float(eta) if eta is not None and math.isfinite(float(eta)) else 0.0


def _first_per_wind(
    flights: Sequence[ClusterFlight], labels: Sequence[np.ndarray]
) -> list[tuple[ClusterFlight, np.ndarray]]:
    """The first :data:`TRACKS` winds' first episodes, with their labels (the figure's tracks)."""
    first = [i for i, f in enumerate(flights) if i == 0 or flights[i - 1].wind_mps != f.wind_mps]
    return [(flights[i], labels[i]) for i in first[:TRACKS]]


def _bootstrap(per_age: Sequence[tuple[list, list]], seed: int) -> np.ndarray:
    """Association of each age on ``BOOTSTRAP`` resamplings of the episodes (the same
    resampled episodes for every age); shape (BOOTSTRAP, ages)."""
    rng = np.random.default_rng(seed)
    n = len(per_age[0][0])
    out = np.empty((BOOTSTRAP, len(per_age)))
    for b in range(BOOTSTRAP):
        pick = rng.integers(0, n, n)
        for a, (labels, thetas) in enumerate(per_age):
            out[b, a] = theta_association(
                np.concatenate([labels[i] for i in pick]), np.concatenate([thetas[i] for i in pick])
            )
    return out


def analyse_snapshots(
    snapshots: Mapping[str, str | Path],
    options: dict[str, Any],
    winds: Sequence[float],
    episodes: int,
    base_seed: int = 0,
    k_max: int = K_MAX,
) -> dict[str, Any]:
    """The whole analysis of some snapshots (age -> model path), flown on ``options``."""
    # lazy: load numba, which importing this module does not need
    from thermalsoar.training.experiments.registry import shown_path
    from thermalsoar.training.policies.policy import load_model

    ages, per_age = [], []
    for age, path in snapshots.items():
        model = load_model(path)
        flights = fly(model, options, winds, episodes, base_seed)
        fit = cluster(activations(model, np.concatenate([f.obs for f in flights])), k_max, base_seed)
        labels = np.split(fit.labels, np.cumsum([len(f.obs) for f in flights])[:-1])
        thetas = [f.theta_rad for f in flights]
        per_age.append((labels, thetas))
        theta_all = np.concatenate(thetas)
        ages.append(
            {
                "age": age,
                "model": shown_path(path),
                "episodes": len(flights),
                "decisions": len(fit.labels),
                "k": fit.k,
                "sse_by_k": [[k, round(s, 3)] for k, s in sorted(fit.sse_by_k.items())],
                "theta_association": theta_association(fit.labels, theta_all),
                "theta_histogram": label_histogram(fit.labels, theta_all, fit.k).tolist(),
                "search": search_cluster(labels, [f.time_s for f in flights], fit.k),
                "tracks": [
                    {
                        "wind_mps": f.wind_mps,
                        "east_m": np.round(f.east_m, 1).tolist(),
                        "north_m": np.round(f.north_m, 1).tolist(),
                        "label": lab.tolist(),
                    }
                    for f, lab in _first_per_wind(flights, labels)
                ],
            }
        )
    boot = _bootstrap(per_age, base_seed)
    for a, row in enumerate(ages):
        row["theta_association_se"] = float(boot[:, a].std(ddof=1))
    diff = ages[-1]["theta_association"] - ages[0]["theta_association"]
    return {
        "ages": ages,
        "theta_bins": THETA_BINS,
        "search_s": SEARCH_S,
        "bootstrap": BOOTSTRAP,
        "first_to_last": {"difference": diff, "se": float((boot[:, -1] - boot[:, 0]).std(ddof=1))},
    }


def analyse_job(job: dict[str, Any], run: Path, options: dict[str, Any]) -> dict[str, Any]:
    """The experiment job's analysis (:mod:`.job`): pick the run's snapshots, analyse them."""
    # lazy: load Stable-Baselines3 and numba, which importing this module does not need
    from thermalsoar.training.experiments.curve import SNAPSHOT_DIR, SNAPSHOT_NAME, read_curve
    from thermalsoar.training.experiments.job import CURVE_NAME

    folder = Path(run) / SNAPSHOT_DIR
    steps = {int(p.stem.rsplit("_", 1)[1]) for p in folder.glob(SNAPSHOT_NAME.format(step="*"))}
    picked = pick_snapshots(read_curve(Path(run) / CURVE_NAME), steps)
    paths = {age: folder / SNAPSHOT_NAME.format(step=int(r["step"])) for age, r in picked.items()}
    out = analyse_snapshots(paths, options, job["winds"], int(job["episodes"]), int(job["eval_seed"]))
    for row in out["ages"]:
        curve = picked[row["age"]]
        row.update(step=int(curve["step"]), wall_s=float(curve["wall_s"]), curve_eta=float(curve["eta_mean"]))
    out["table"] = [
        {k: row[k] for k in ("age", "step", "wall_s", "curve_eta", "k", "theta_association", "theta_association_se")}
        | {"search_start_share": row["search"]["start_share"]}
        for row in out["ages"]
    ]
    return out
