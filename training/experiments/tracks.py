"""The agent's thermalling against recorded tracks (the paper's Figs. 8 and 9): no training.

The paper compares its agent (vulture-like mass, 100 random trials) with 243 thermalling
segments of >= 100 s from GPS tracks of free-ranging vultures: the distributions of the
circling radius (Fig. 8a, b: both average about 30 m, the agent's narrower) and of theta
(Fig. 8c, d: both peak around 180 deg, flying with the wind), and the mean and spread of
V, radius, v_z and bank sigma (Fig. 9: comparable). Here:

- the agent (the shipped ``paper_scratch``, or ``--model``) flies seeded episodes at the
  winds of the reference segments (their quantiles, so the winds are spread as the
  reference's; u = 1..5 m/s without a reference), in jobs of :data:`CHUNK` episodes fanned
  out as the other experiments' jobs are (finished jobs are reused when they flew the same
  model, winds and seeds);
- its recorded trajectories become :class:`~thermalsoar.training.analysis.tracks.Track` s and go
  through the same analysis as the reference logs (``thermalsoar track``: thermalling
  segments, wind from drift, radius by the ABA/BAB triangles, bank from radial
  acceleration), and every segment gives the same figures on both sides;
- the reference is thermalling segments of IGC logs (``--igc``), or, without logs (none
  ship with the project), the figures the paper states in its text (:data:`PAPER`).

V and theta are the paper's: the ground velocity's speed and its angle with the wind
(Methods: "overall ground speed V", "the angle between the glider velocity and the wind").
The analysis' airspeed and air-relative theta (ground velocity minus the segment's drift)
are reported beside them.
"""

from __future__ import annotations

import json
import time
from collections import Counter
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any

from thermalsoar.envs.errors import ConfigError
from thermalsoar.training.experiments import track_segments as ts
from thermalsoar.training.experiments.claims import Verdict
from thermalsoar.training.experiments.job import RESULT_NAME, eval_env_options
from thermalsoar.training.experiments.registry import Claim, Experiment, Variant, shown_path
from thermalsoar.training.policies.policy import env_options_for

AGENT = Path(__file__).resolve().parent.parent / "agents" / "paper_scratch" / "model.zip"
CHUNK = 20
RADIUS_TOLERANCE = 0.25
THETA_PEAK_TOLERANCE_DEG = 45.0
#: Fig. 9: the agent's mean may differ from the reference's by these factors
FIG9_FACTORS = {"speed_mps": 1.5, "radius_m": 1.5, "climb_mps": 3.0, "bank_deg": 1.5}


# -- claims, tested on the results of :func:`run` (its "agent" and "reference") ------------------------
def _mean(side: dict[str, Any], key: str) -> float | None:
    return side["stats"][key]["mean"]


def _pm(side: dict[str, Any], key: str, unit: str) -> str:
    s = side["stats"][key]
    if s["mean"] is None:
        return "n/a"
    spread = "" if s["std"] is None else f" ± {s['std']:.1f}"
    where = "paper" if side["source"] == "paper" else f"{s['n']} segments"
    return f"{s['mean']:.1f}{spread} {unit} ({where})"


def radius_claim(r: dict[str, Any]) -> Verdict:
    """Fig. 8a, b: the mean segment radii within RADIUS_TOLERANCE of the reference's."""
    agent, ref = r["agent"], r["reference"]
    a, b = _mean(agent, "radius_m"), _mean(ref, "radius_m")
    if a is None:
        return Verdict(False, "the agent flew no thermalling segment of >= 100 s")
    text = f"agent {_pm(agent, 'radius_m', 'm')}, reference {_pm(ref, 'radius_m', 'm')}; difference {a - b:+.1f} m"
    return Verdict(abs(a - b) <= RADIUS_TOLERANCE * b, f"{text} (allowed ± {RADIUS_TOLERANCE * b:.1f} m)")


def narrower_claim(r: dict[str, Any]) -> Verdict:
    """Fig. 8a, b: the agent's radii spread less (not measured against the paper's text)."""
    a, b = r["agent"]["stats"]["radius_m"]["std"], r["reference"]["stats"]["radius_m"]["std"]
    if b is None:
        return Verdict(None, "not measured: the paper's text states no spread (give --igc)")
    if a is None:
        return Verdict(False, "the agent flew fewer than two thermalling segments")
    return Verdict(a < b, f"std of the segment radii: agent {a:.1f} m, reference {b:.1f} m")


def theta_claim(r: dict[str, Any]) -> Verdict:
    """Fig. 8c, d: both theta histograms (ground velocity) peak within the tolerance of 180 deg."""
    peaks = {"agent": r["agent"]["theta_peak_deg"], "reference": r["reference"]["theta_peak_deg"]}
    if peaks["agent"] is None:
        return Verdict(False, "the agent flew no thermalling segment of >= 100 s")
    off = {k: 180.0 - abs(p) for k, p in peaks.items()}
    paper = " (paper)" if r["reference"]["source"] == "paper" else ""
    text = ", ".join(
        f"{k} {p:+.0f} deg ({off[k]:.0f} from 180){paper if k == 'reference' else ''}" for k, p in peaks.items()
    )
    return Verdict(all(o <= THETA_PEAK_TOLERANCE_DEG for o in off.values()), f"peak of theta: {text}")


def fig9_claim(r: dict[str, Any]) -> Verdict:
    """Fig. 9: each mean within its factor of the reference's (not measured against the paper's text)."""
    agent, ref = r["agent"], r["reference"]
    if ref["source"] == "paper":
        return Verdict(None, "not measured: the paper's text gives no values for V, v_z and sigma (give --igc)")
    parts, held = [], True
    for key, factor in FIG9_FACTORS.items():
        a, b = _mean(agent, key), _mean(ref, key)
        if a is None or b is None or a <= 0.0 or b <= 0.0:
            held = False
            parts.append(f"{key} agent {a}, reference {b}: not both positive")
            continue
        inside = 1.0 / factor <= a / b <= factor
        held &= inside
        parts.append(f"{key} {a:.2f} / {b:.2f} = {a / b:.2f} ({'within' if inside else 'outside'} {factor:g}x)")
    return Verdict(held, "; ".join(parts))


# -- the protocol ------------------------------------------------------------------------------------
def _finished(run_dir: Path, spec: dict[str, Any]) -> dict[str, Any] | None:
    """A job's stored result when it flew exactly ``spec`` (model, winds and seeds)."""
    path = run_dir / RESULT_NAME
    if not path.is_file():
        return None
    result = json.loads(path.read_text())
    return result if result.get("spec") == spec else None


def run(
    experiment: Experiment,
    out: Path,
    *,
    episodes: int | None = None,
    model: str | None = None,
    igc: Sequence[str] | None = None,
    plant: str = "pointmass",
    address: str | None = None,
    workers: int | None = None,
    dry_run: bool = False,
    log: Callable[[str], None] = print,
) -> dict[str, Any] | None:
    """Fly the agent, analyse its tracks and the reference's, write the report; returns the
    results (None for a dry run, which lists the jobs and writes nothing). ``plant``
    "jsbsim" asks for a JSBSim agent (the CLI's ``--plant jsbsim`` passes one as ``model``)."""
    # lazy: load Stable-Baselines3, which importing this module does not need
    from thermalsoar.training.experiments import engine, runner, tracks_report
    from thermalsoar.training.learn.callbacks import write_atomic

    n = experiment.episodes if episodes is None else int(episodes)
    if n < 1:
        raise ConfigError(f"--episodes must be >= 1, got {n}")
    model_path = Path(model or experiment.model).resolve()
    if not model_path.is_file():
        raise ConfigError(f"model {shown_path(model_path)!r} does not exist")
    reference = ts.reference_from_igc(igc, log) if igc else None
    winds = [r["wind_mps"] for r in reference["segments"]] if reference else list(experiment.winds)
    plan = ts.episode_winds(winds, n)
    options = eval_env_options(env_options_for(model_path), {})
    if plant == "jsbsim" and options.get("plant") != "jsbsim":
        raise ConfigError(f"--plant jsbsim flies a JSBSim agent; {shown_path(model_path)} was not trained on JSBSim")
    out = Path(out).resolve()
    jobs, finished = [], []
    for k in range(0, n, CHUNK):
        spec = {"model": shown_path(model_path), "episodes": [list(e) for e in plan[k : k + CHUNK]]}
        run_dir = out / "runs" / "agent" / f"chunk_{k // CHUNK:03d}"
        stored = _finished(run_dir, spec)
        if stored is not None:
            finished.append(stored)
        else:
            jobs.append({"spec": spec, "model": str(model_path), "env_options": options, "run_dir": str(run_dir)})
    workers = workers or runner.available_cores()
    episode_s = float(options.get("episode_s", 200.0))
    step_s = runner.EVAL_S_PER_STEP + (runner.JSBSIM_S_PER_STEP if options.get("plant") == "jsbsim" else 0.0)
    estimate_s = -(-len(jobs) // max(1, workers)) * (CHUNK * episode_s * step_s + runner.JOB_START_S)
    found = f"{len(reference['segments'])} reference segments" if reference else "the paper's figures"
    log(
        f"experiment {experiment.name}: {n} episodes at u = {_winds_text(plan)} m/s against {found}; "
        f"{len(jobs)} job(s) to run, {len(finished)} finished; about {estimate_s / 60:.1f} min on {workers} slot(s)"
    )
    if dry_run:
        return None
    t0 = time.monotonic()
    failures: list[str] = []

    def done(job: dict[str, Any], result: dict[str, Any]) -> None:
        path = Path(job["run_dir"]) / RESULT_NAME  # also written by the job; again for a remote worker's
        path.parent.mkdir(parents=True, exist_ok=True)
        write_atomic(path, lambda f: f.write_text(json.dumps(result, indent=1)))
        finished.append(result)
        log(f"  {Path(job['run_dir']).name}: {len(result['segments'])} segments in {result['wall_s']:.0f} s")

    def failed(job: dict[str, Any], tb: str) -> None:
        failures.append(Path(job["run_dir"]).name)
        log(f"  {Path(job['run_dir']).name} FAILED:\n{tb}")

    backend = engine.fan_out(
        ts.fly_chunk,
        jobs,
        address=address,
        workers=workers,
        on_result=done,
        on_error=failed,
        storage=engine.tune_storage(out),
        name=experiment.name,
    )
    flown = sorted((e for r in finished for e in r["episodes"]), key=lambda e: (e["wind_mps"], e["index"]))
    agent = {
        "source": "agent",
        "model": shown_path(model_path),
        "episodes": flown,
        "terminations": dict(Counter(e["termination"] for e in flown)),
        "episodes_with_segments": sum(e["segments"] > 0 for e in flown),
        **ts.pooled(finished),
    }
    meta = {
        "episodes": n,
        "plant": options.get("plant", "pointmass"),
        "winds": sorted({e[0] for e in plan}),
        "backend": backend,
        "workers": workers,
        "command_wall_s": round(time.monotonic() - t0, 1),
        "failed": failures,
    }
    results = tracks_report.write(experiment, out, ts.summarize(agent), _reference(reference), meta)
    log(f"written to {out} ({len(failures)} failed)" if failures else f"written to {out}")
    return results


def _reference(reference: dict[str, Any] | None) -> dict[str, Any]:
    return ts.paper_reference() if reference is None else ts.summarize(reference)


def _winds_text(plan: Sequence[tuple[float, int, int]]) -> str:
    counts = Counter(u for u, _, _ in plan)
    return ", ".join(f"{u:g}" + (f" (x{c})" if c > 1 else "") for u, c in sorted(counts.items()))


TRACKS = Experiment(
    name="tracks",
    title="The agent's thermalling against recorded tracks: radius, theta, V, v_z, bank",
    figure="Figs. 8-9",
    summary=(
        "One trained agent, no further training, flown in seeded episodes at the winds of the reference "
        "thermals. Its trajectories and the reference logs go through the same track analysis (thermalling "
        "segments of >= 100 s, wind from drift, radius by the paper's ABA/BAB triangles, bank from radial "
        "acceleration), and the distributions of radius and theta and the means of V, radius, v_z and bank "
        "are compared."
    ),
    variants=(Variant("agent", "agent"),),
    winds=(1.0, 2.0, 3.0, 4.0, 5.0),
    base=dict,
    trains=False,
    model=str(AGENT),
    episodes=100,
    figures=("radius_hist", "theta_hist", "track_means"),
    claims=(
        Claim(
            "the circling radii of the vultures and the agent have a similar average, about 30 m (Fig. 8a, b)",
            f"agent's mean segment radius within {RADIUS_TOLERANCE:.0%} of the reference's",
            radius_claim,
        ),
        Claim(
            "the agent's radius distribution is narrower than the vultures' (Fig. 8a, b)",
            "std of the agent's segment radii below the reference's",
            narrower_claim,
        ),
        Claim(
            "both theta distributions peak around 180 deg, flying along the wind (Fig. 8c, d)",
            f"peak of each theta histogram (10 deg bins, 1-2-1 running mean) within "
            f"{THETA_PEAK_TOLERANCE_DEG:g} deg of 180",
            theta_claim,
        ),
        Claim(
            "the mean V, radius, v_z and bank sigma of vultures and agent are comparable (Fig. 9)",
            "agent's mean / reference's within a factor of "
            + ", ".join(f"{f:g} ({k})" for k, f in FIG9_FACTORS.items())
            + "; v_z of both above 0",
            fig9_claim,
        ),
    ),
    notes=(
        "The agent is the shipped training/agents/paper_scratch (PPO, the paper's formulation as 0.2 corrects "
        "it, the point-mass "
        "plant's nominal glider: 5 kg, 0.39 m^2), not the paper's agent of vulture-like mass trained in thermals "
        "matched to the vultures; --model training/agents/jsbsim_vulture/model.zip flies the vulture-like JSBSim "
        "glider (7.75 kg, 0.87 m^2).",
        "--episodes counts episodes in all (the paper: 100 random trials), their winds the midpoint quantiles of "
        "the reference segments' winds in 0.1 m/s steps; without a reference u = 1..5 m/s in equal shares.",
        "V and theta are taken from the ground velocity, as the paper defines them; the airspeed and the theta of "
        "the track analysis (the segment's drift removed) are reported beside them (dashed in the theta figure).",
        f"Reference segments in wind above {ts.MAX_WIND_MPS:g} m/s, and those whose fixes are too far apart for "
        "radius and bank (more than 2 s), are left out and counted.",
        "Statistics are over segments, one value each (as Fig. 9's bars: mean and standard deviation); for the "
        "agent the estimated bank is checked against the bank it flew.",
        "Without --igc the reference is what the paper's text states: its vulture data is not public here and no "
        "flight logs ship with the project.",
    ),
    run=run,
)

EXPERIMENTS = (TRACKS,)
