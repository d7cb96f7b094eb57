"""``thermalsoar experiment --overview``: the table of every claim of every experiment.

``training/experiments/README.md`` is generated here from each registered experiment's
``results.json``: one row per claim, whether it held in each setting of :data:`SETTINGS`
(the paper's formulation in ``NAME/``; the physical scenario on the point mass in
``NAME-windy-plume/`` and, its policies flown on JSBSim, in ``NAME-windy-plume-on-jsbsim/``;
trained on JSBSim in ``NAME-jsbsim/``), then what was measured in each, and the seeds,
budgets and episodes behind each experiment's numbers. An experiment, or a
claim, without results reads "not run", so the page always lists everything registered.
Rerun the command after any experiment to bring the page up to date; edit this module,
not the page.

Where a claim does not hold, ``misses.yaml`` beside the page says why, with the evidence
(a learning curve still rising, a formulation difference, a threshold the paper states
loosely): folder -> claim (its text in the registry) -> reason. The page shows the reason
beside the miss, or says that none is recorded; an entry naming a folder or claim that does
not exist is an error, so a renamed claim cannot keep a stale reason.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import yaml

from thermalsoar.envs.errors import ConfigError
from thermalsoar.training.experiments.catalogue import experiments as registered
from thermalsoar.training.experiments.registry import DEFAULT_OUT, Experiment, folder_name

#: the named scenario of the overview's physical columns (thermalsoar.envs.scenarios)
PHYSICAL_SCENARIO = "windy-plume"
NOT_RUN = "not run"
HELD = {True: "held", False: "not held", None: NOT_RUN}
INTRO = (
    "# The paper's experiments: measured results",
    "",
    "Each folder holds one experiment's `README.md`, with the paper's claims beside the measured numbers and "
    "whether each held, plus `results.json`/`.csv`, `curves.csv`, figures and, for the experiments that train, "
    "the final policies (`policies/*.onnx`, flown by `thermalsoar evaluate`). `thermalsoar experiment NAME` "
    "writes them (with `--plant jsbsim`, into `NAME-jsbsim/`: a training experiment's variants trained and flown "
    "on the JSBSim glider, or an evaluation-only experiment flown with a shipped JSBSim agent; with `--scenario "
    "windy-plume`, into `NAME-windy-plume/`, trained and flown in the physical scenario; adding `--fly-on jsbsim`, "
    "into `NAME-windy-plume-on-jsbsim/`, those policies flown on JSBSim without retraining); the README at "
    "the top of the project tells how to run them. This page "
    "is generated from their `results.json` files by `thermalsoar experiment --overview`.",
    "",
    "**Version:** the Runs table names the version each experiment was measured with. Those of version 0.1.0 "
    'predate the "paper" formulation becoming the published simulator (no 1/cos(gamma) in dchi/dt, flying '
    "on through loops, the movement-error ending) and early endings scoring as the aircraft lost (CHANGELOG.md, "
    "0.2.0), on wall-clock budgets of 240 s (2-3e6 simulated s) per job: rerun them with `--sim-s` to replace "
    "their rows.",
)
OUTRO = (
    "Rerun with more seeds and budget (`--seeds 5 --sim-s 4e6`, simulated seconds per job, or a Ray cluster via "
    "`--address`); "
    "finished jobs are skipped. Then `thermalsoar experiment --overview` rewrites this page."
)


def load(folder: Path) -> dict[str, Any] | None:
    """An experiment's results (None when it has not been run there)."""
    path = Path(folder) / "results.json"
    if not path.is_file():
        return None
    try:
        results = json.loads(path.read_text(encoding="utf-8"))
    except (ValueError, UnicodeDecodeError) as exc:
        raise ConfigError(f"{path} is not valid JSON ({exc}); rerun its experiment to rewrite it") from None
    check_shape(results, path)
    return results


def check_shape(results: Any, path: Path) -> None:
    """Refuse a results file that is JSON but not an experiment's results: a mapping whose
    ``claims`` and ``variants`` (where present) are lists of mappings."""
    if not isinstance(results, dict):
        raise ConfigError(
            f"{path}: expected an experiment's results (a JSON object), got {type(results).__name__}; "
            "rerun its experiment to rewrite it"
        )
    for key in ("claims", "variants"):
        value = results.get(key)
        if value is not None and not (isinstance(value, list) and all(isinstance(v, dict) for v in value)):
            raise ConfigError(
                f"{path}: {key!r} must be a list of objects, got {str(value)[:60]!r}; rerun its "
                "experiment to rewrite it"
            )


def _claim(results: dict[str, Any] | None, paper: str) -> dict[str, Any] | None:
    for c in (results or {}).get("claims") or ():
        if c.get("paper") == paper:
            return c
    return None


def _cell(text: Any) -> str:
    """Table-safe text: one line, no column breaks."""
    return " ".join(str(text).split()).replace("|", "\\|")


def _measured(claim: dict[str, Any] | None) -> tuple[str, str]:
    if claim is None:
        return NOT_RUN, NOT_RUN
    held = claim.get("held")
    measured = claim.get("measured")
    return (_cell(measured) if held is not None and measured else NOT_RUN), HELD[held]


def runs(results: dict[str, Any] | None) -> str:
    """What an experiment's numbers rest on: seeds and training budget, or the agent
    evaluated, and the evaluation episodes."""
    if results is None:
        return NOT_RUN
    episodes = results.get("episodes")
    per_u = f"{episodes} episodes per u" if episodes is not None else "episodes n/a"
    trained = any(v.get("training") for v in results.get("variants") or ())
    if results.get("fly_on"):
        seeds = results.get("seeds")
        return (
            f"the policies of {seeds} seed{'' if seeds == 1 else 's'} per variant from "
            f"`{results.get('policies_from')}`, flown untrained, {per_u}, {_version(results)}"
        )
    if trained:
        # lazy: loads Stable-Baselines3, which importing this module does not need
        from thermalsoar.training.experiments.report_readme import budget_text

        seeds = results.get("seeds")
        count = f"{seeds} seed{'' if seeds == 1 else 's'}" if seeds is not None else "n/a seeds"
        return f"{count} x {budget_text(results)} of training per variant, {per_u}, {_version(results)}"
    model = results.get("model")
    agent = f"`{Path(model).parent.name or model}`" if model else "one agent"
    return f"{agent}, evaluated only, {per_u}, {_version(results)}"


def _version(results: dict[str, Any]) -> str:
    """The version the results were measured with (0.1.0 wrote none)."""
    return f"version {results.get('version') or '0.1.0'}"


#: the settings an experiment is measured in: a column heading, a section title and the
#: folder name of each (registry.folder_name's arguments after the experiment's name)
SETTINGS: tuple[tuple[str, str, dict[str, Any]], ...] = (
    ("paper formulation", "The paper's formulation (point mass, its moving thermal)", {}),
    (
        "physical: point mass",
        f'Physical: point mass "air", vulture, {PHYSICAL_SCENARIO}',
        {"scenario": PHYSICAL_SCENARIO},
    ),
    (
        "physical: JSBSim",
        f"Physical: JSBSim, {PHYSICAL_SCENARIO} (the point-mass policies flown untrained)",
        {"scenario": PHYSICAL_SCENARIO, "fly_on": "jsbsim"},
    ),
    ("trained on JSBSim", "Trained on JSBSim (the paper's moving thermal)", {"plant": "jsbsim"}),
)


MISSES_NAME = "misses.yaml"
NO_REASON = "no reason recorded yet"


def misses(out: Path, experiments: list[Experiment]) -> dict[tuple[str, str], str]:
    """The reasons of ``OUT/misses.yaml`` (the committed page's are in training/experiments/;
    a page of other runs has none until its own file says why): (folder, claim) -> why it
    does not hold there.
    A folder that no setting of a registered experiment writes, or a claim that
    experiment does not make, is a ConfigError naming it."""
    path = Path(out) / MISSES_NAME
    if not path.is_file():  # reasons belong to the numbers beside them: none for another folder's
        return {}
    raw = yaml.safe_load(path.read_text()) or {}
    if not isinstance(raw, dict):
        raise ConfigError(f"{path}: expected a mapping of folder -> claim -> reason")
    claims: dict[str, set[str]] = {}
    for exp in experiments:
        for _, _, where in SETTINGS:
            claims[folder_name(exp.name, **where)] = {c.paper for c in exp.claims or ()}
    out_map: dict[tuple[str, str], str] = {}
    for folder, entries in raw.items():
        if folder not in claims:
            raise ConfigError(f"{path}: no experiment writes the folder {folder!r} (known: {sorted(claims)})")
        if not isinstance(entries, dict):
            raise ConfigError(f"{path}: {folder}: expected a mapping of claim -> reason")
        for claim, reason in entries.items():
            if claim not in claims[folder]:
                raise ConfigError(f"{path}: {folder}: no such claim {claim!r} (its claims: {sorted(claims[folder])})")
            if not isinstance(reason, str) or not reason.strip():
                raise ConfigError(f"{path}: {folder}: {claim!r}: the reason must be a non-empty text")
            out_map[(str(folder), str(claim))] = " ".join(reason.split())
    return out_map


def render(experiments: list[Experiment], out: Path) -> str:
    out = Path(out)
    why = misses(out, experiments)
    heads = [h for h, _, _ in SETTINGS]
    lines = [
        *INTRO,
        "",
        "## Claims",
        "",
        "| experiment | paper | claim | " + " | ".join(heads) + " |",
        "|---|---|---|" + "---|" * len(heads),
    ]
    found: dict[str, list[dict[str, Any] | None]] = {}
    for exp in experiments:
        found[exp.name] = [load(out / folder_name(exp.name, **where)) for _, _, where in SETTINGS]
        point = found[exp.name][0]
        name = f"[`{exp.name}`]({exp.name}/README.md)" if point is not None else f"`{exp.name}`"
        for claim in exp.claims or ():
            held = [_measured(_claim(res, claim.paper))[1] for res in found[exp.name]]
            lines.append(f"| {name} | {exp.figure} | {_cell(claim.paper)} | " + " | ".join(held) + " |")
        if not exp.claims:
            lines.append(f"| {name} | {exp.figure} | (no claims: {_cell(exp.title)}) |" + " |" * len(heads))
    lines += [
        "",
        "'held' and 'not held' are the claims' tests on the measured numbers (each experiment's README gives the "
        "test and its thresholds; the numbers are below); 'not run': no results for that experiment, setting or "
        "claim's variants yet. The physical settings are the question of which of the paper's principles hold "
        f"for an air-relative glider where wind truly matters: the {PHYSICAL_SCENARIO} scenario "
        '(thermalsoar.envs.scenarios), flown on the point mass\'s "air" formulation and, with the same '
        "policies, on JSBSim.",
        "",
        "## Measured",
        "",
        f"Where a claim does not hold, 'why not' gives the reason and its evidence (`{MISSES_NAME}` beside this page).",
    ]
    for k, (_, title, where) in enumerate(SETTINGS):
        rows = []
        for exp in experiments:
            res = found[exp.name][k]
            for claim in exp.claims or ():
                measured, held = _measured(_claim(res, claim.paper))
                if held != NOT_RUN:
                    folder = folder_name(exp.name, **where)
                    reason = why.get((folder, claim.paper), NO_REASON) if held == HELD[False] else ""
                    rows.append(f"| `{folder}` | {_cell(claim.paper)} | {measured} | {held} | {_cell(reason)} |")
        lines += ["", f"### {title}", ""]
        head = ["| folder | claim | measured | held | why not |", "|---|---|---|---|---|"]
        lines += [*head, *rows] if rows else ["Not run yet."]
    lines += [
        "",
        "## Runs",
        "",
        "| experiment | paper | " + " | ".join(heads) + " |",
        "|---|---|" + "---|" * len(heads),
    ]
    for exp in experiments:
        lines.append(f"| `{exp.name}` | {exp.figure} | " + " | ".join(runs(res) for res in found[exp.name]) + " |")
    lines += ["", OUTRO, ""]
    return "\n".join(lines)


def write(out: Path = DEFAULT_OUT, experiments: list[Experiment] | None = None) -> Path:
    """Write ``OUT/README.md`` for ``experiments`` (default: every registered one)."""
    if experiments is None:
        experiments = list(registered().values())
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    path = out / "README.md"
    path.write_text(render(experiments, out))
    return path
