"""``thermalsoar experiment NAME``: one of the paper's experiments, end to end.

Trains every variant with K seeds for a budget each, in simulated seconds (``--sim-s``) or
wall-clock seconds (``--budget-s``) (fanned out on Ray, or a
local process pool), evaluates them on the paper's protocol with fixed seeds, and writes
results.json, results.csv, curves.csv, the figures and README.md (the measured numbers
beside the paper's claims) into the output folder. Rerunning the command skips finished
jobs and resumes killed ones.
"""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import Any

from thermalsoar.envs.errors import ConfigError
from thermalsoar.training.cli.run_options import add_run_arguments
from thermalsoar.training.outputs import RUNS

#: the wall-clock budget per job of an experiment with no simulated-seconds default, s
DEFAULT_BUDGET_S = 300.0


def _handler(args: argparse.Namespace) -> int:
    # lazy: loads numba, which importing this module does not need
    from thermalsoar.training.experiments import catalogue, convergence, registry, runner
    from thermalsoar.training.experiments.registry import shown_path

    if args.list:
        for exp in catalogue.experiments().values():
            print(f"{exp.name:12s} {exp.figure:10s} {len(exp.variants):3d} variants  {exp.title}")
        return 0
    if args.overview:
        # lazy: loads numba, which importing this module does not need
        from thermalsoar.training.experiments import overview

        if args.name is not None:
            raise ConfigError("--overview covers every experiment: give no NAME")
        print(f"written {overview.write(Path(args.out) if args.out else registry.DEFAULT_OUT)}")
        return 0
    if args.name is None:
        raise ConfigError("give an experiment NAME (--list shows them)")
    if args.budget_s is not None and args.budget_s <= 0:
        raise ConfigError(f"--budget-s must be > 0, got {args.budget_s}")
    if args.sim_s is not None and args.sim_s <= 0:
        raise ConfigError(f"--sim-s must be > 0, got {args.sim_s}")
    if args.workers is not None and args.workers < 1:
        raise ConfigError(f"--workers must be >= 1, got {args.workers}")
    exp = catalogue.get(args.name)
    if exp.trains and args.model is not None:
        raise ConfigError(
            f"--model is for the experiments that evaluate one agent without training; {exp.name} "
            "trains its own variants (give no --model)"
        )
    args.model = registry.agent_for(exp, args.plant, args.model)  # on JSBSim, its JSBSim agent
    if args.policies_from is not None and args.fly_on is None:
        raise ConfigError("--policies-from names the policies --fly-on flies: give --fly-on too")
    # never the committed results in training/experiments/ unless --out names them
    out = (
        Path(args.out)
        if args.out
        else RUNS / "experiments" / registry.folder_name(exp.name, args.plant, args.scenario, args.fly_on)
    )
    if exp.run is not None:  # its own protocol (tracks): no variants, seeds or training jobs
        options = {"episodes": args.episodes, "model": args.model, "igc": args.igc, "plant": args.plant}
        results = exp.run(exp, out, **options, address=args.address, workers=args.workers, dry_run=args.dry_run)
        return 0 if results is None else _claims(results)
    if args.igc:
        raise ConfigError(f"--igc is for the experiments that compare with recorded flights (tracks), not {exp.name}")
    variants = [v for v in args.variants.split(",") if v] if args.variants else None
    if variants is not None and len(set(variants)) != len(variants):
        raise ConfigError(f"--variants names a variant twice: {args.variants}")
    sim_s, budget_s = args.sim_s, args.budget_s
    if sim_s is None and budget_s is None:  # the experiment's measured default, else the old wall clock
        sim_s, budget_s = (exp.sim_s, None) if exp.sim_s is not None else (None, DEFAULT_BUDGET_S)

    def make_plan() -> Any:
        return runner.plan(
            exp,
            out,
            seeds=args.seeds,
            budget_s=budget_s,
            sim_s=sim_s,
            scenario=args.scenario,
            episodes=args.episodes,
            variants=variants,
            rate_scale=args.rate_scale,
            model=args.model,
            curve_points=args.curve_points,
            curve_episodes=args.curve_episodes,
            plant=args.plant,
            fly_on=args.fly_on,
            policies_from=None if args.policies_from is None else Path(args.policies_from),
            snapshots=args.snapshots,
        )

    p = make_plan()
    if args.dry_run:
        workers = args.workers or runner.available_cores()
        print(
            f"{exp.name}: {len(p.pending)} job(s) to run, {len(p.finished)} finished; about "
            f"{p.estimate_s(workers) / 60:.1f} min on {workers} slot(s)"
        )
        for job in p.pending:
            print(f"  {job['variant']} seed {job['seed']} -> {job['run_dir']}")
        return 0
    if args.convergence and p.pending and not (args.snapshots or exp.snapshots):
        raise ConfigError(
            f"--convergence flies the policies saved along each run, and the {len(p.pending)} job(s) still to run "
            "would save none: add --snapshots"
        )
    results = runner.run(p, address=args.address, workers=args.workers)
    if args.convergence:
        jobs = convergence.finished_jobs(out)
        if not any(convergence.snapshots(Path(j["run_dir"])) for j in jobs):
            raise ConfigError(
                f"--convergence flies the policies saved along each run, and no run in {shown_path(out)} saved "
                "any: train with --snapshots (a new --out folder, or delete the runs to retrain)"
            )
        print(f"flying every saved policy at u = {', '.join(f'{u:g}' for u in exp.winds)} m/s ...")
        rows = convergence.fly(jobs, exp.winds, args.curve_episodes)
        print(f"wrote {shown_path(convergence.write(rows, out))}")
        # planned anew (every job finished): the report redrawn, keeping how its jobs were run
        results = runner.run(make_plan(), address=args.address, workers=args.workers)
    return _claims(results)


def _claims(results: dict[str, Any]) -> int:
    """Print the claims' verdicts; the exit status (1 when a job failed)."""
    for c in results["claims"]:
        held = {True: "held", False: "NOT held", None: "not measured"}[c["held"]]
        print(f"  [{held}] {c['paper']}: {c['measured']}")
    return 1 if results.get("failed") else 0


def add_parser(subparsers: Any) -> argparse.ArgumentParser:
    p = subparsers.add_parser(
        "experiment",
        help="run one of the paper's experiments (train variants, evaluate, report)",
        description="Train an experiment's variants (K seeds, a wall-clock budget each) on Ray or a local pool, "
        "evaluate them on the paper's protocol and write results and figures beside the paper's claims.",
    )
    p.add_argument(
        "name",
        nargs="?",
        help="rewards, state-u, memory, actions, curriculum, algorithms, robustness, clusters, tracks (--list)",
    )
    p.add_argument("--list", action="store_true", help="list the experiments and exit")
    p.add_argument(
        "--overview",
        action="store_true",
        help="rewrite OUT/README.md (default runs/experiments; the committed page: --out training/experiments) from "
        "every experiment's results.json there and exit",
    )
    p.add_argument(
        "--plant",
        choices=("pointmass", "jsbsim"),
        default="pointmass",
        help="jsbsim: train the variants on the JSBSim glider (its PPO recipe, 8 FDMs per job), or, for the "
        "experiments that evaluate one agent (robustness, tracks), fly the shipped JSBSim agent (jsbsim_vulture; "
        "jsbsim_anchored in an anchored thermal); writes to NAME-jsbsim/ by default",
    )
    p.add_argument(
        "--scenario",
        help="a named physical scenario every job trains and flies in (windy-plume: a ground-rooted thermal "
        "leaning in a sheared wind; on the point mass in the air-relative formulation); writes to "
        "NAME[-jsbsim]-SCENARIO/ by default",
    )
    p.add_argument(
        "--fly-on",
        choices=("pointmass", "jsbsim"),
        help="train nothing: fly the final policies of an earlier run of this experiment (same settings and "
        "scenario) on this plant, and test the claims on those flights (a point-mass run's policies on JSBSim: "
        "--scenario windy-plume --fly-on jsbsim); writes to NAME[-SCENARIO]-on-PLANT/ by default",
    )
    p.add_argument(
        "--policies-from",
        help="--fly-on: the folder whose policies/ are flown (default: that run's default output folder, "
        "runs/experiments/NAME[-SCENARIO]; the committed ones: training/experiments/NAME[-SCENARIO])",
    )
    p.add_argument("--seeds", type=int, default=3, help="training seeds per variant (default 3)")
    p.add_argument(
        "--sim-s",
        type=float,
        help="simulated seconds of training per variant and seed: every job flies exactly that many, whatever "
        "the machine's speed (default: the experiment's converged budget where measured)",
    )
    p.add_argument(
        "--budget-s",
        type=float,
        help=f"wall-clock training seconds per variant and seed; with --sim-s a cap (default {DEFAULT_BUDGET_S:g} "
        "when the experiment has no simulated-seconds default)",
    )
    p.add_argument(
        "--episodes", type=int, help="evaluation episodes per wind speed (tracks: in all; default: the experiment's)"
    )
    p.add_argument(
        "--igc",
        nargs="+",
        action="extend",
        metavar="PATH",
        help="tracks: IGC logs (files or folders) whose thermalling segments the agent is compared with "
        "(default: the vulture figures the paper states)",
    )
    p.add_argument(
        "--out",
        help="output folder (default runs/experiments/NAME; the committed results are in training/experiments/NAME)",
    )
    p.add_argument("--variants", help="comma-separated subset of the variants (default all)")
    p.add_argument("--model", help="experiments without training: the model to evaluate (default: theirs)")
    # lazy: loads numba, which importing this module does not need

    add_run_arguments(p, "jobs")
    p.add_argument(
        "--snapshots",
        action="store_true",
        help="save the policy at every learning-curve point (RUN/snapshots/), to judge convergence "
        "afterwards at every wind speed (--convergence)",
    )
    p.add_argument(
        "--convergence",
        action="store_true",
        help="after the jobs, fly every saved policy (--snapshots) at every wind of the experiment "
        "(--curve-episodes each) and add the per-wind convergence table and figure to the report",
    )
    p.add_argument("--dry-run", action="store_true", help="list the jobs and the time estimate, run nothing")
    p.set_defaults(func=_handler)
    return p
