"""The final policies of an experiment's trained jobs, committed beside its results.

A run folder (``runs/VARIANT/seed_K/``) is git-ignored: its checkpoints, replay buffer
and ``model.zip`` (policy plus optimiser state) are large and only needed to resume. So
that every number in a report can be re-checked, each trained job also exports its final
policy, and the policy only, with the project's ONNX export
(:func:`thermalsoar.training.policies.export.export_onnx`: the deterministic actor, the run's env
options and the resolved observation/action specification in the metadata, its actions
checked against torch's before the file is written) as ``RUN/policy.onnx``; the report
copies it to ``OUT/policies/VARIANT-sSEED.onnx``, outside ``runs/``, where::

    thermalsoar evaluate OUT/policies/VARIANT-sSEED.onnx --winds 3 --episodes 100 --out runs/recheck

flies it on the experiment's protocol without torch (same base seed 0, so the same starts).

The job exports on the worker, where its model is; a worker on another machine (a Ray
cluster without a shared filesystem) sends the file's bytes back with its result
(:data:`PAYLOAD_KEY`, taken out by :func:`receive` before the result is stored). Jobs
finished before their run exported anything are exported by the report when their
``model.zip`` is there.
"""

from __future__ import annotations

import hashlib
import shutil
from pathlib import Path
from typing import Any

POLICY_NAME = "policy.onnx"
FOLDER = "policies"
#: result key of the exported policy's bytes on their way from a worker to the driver
PAYLOAD_KEY = "policy_onnx"


def file_name(variant: str, seed: int) -> str:
    return f"{variant}-s{int(seed)}.onnx"


def run_folder(out: Path, variant: str, seed: int) -> Path:
    """A trained job's run folder below an experiment's output folder (the runner's layout)."""
    return Path(out) / "runs" / variant / f"seed_{int(seed)}"


def export_run(run: Path) -> Path:
    """Export ``RUN/model.zip`` (trained with ``RUN/config.yaml``) to ``RUN/policy.onnx``.

    Raises ConfigError if the model does not fit its config and SoaringError if the ONNX
    actions differ from the model's (nothing is written then).
    """
    # lazy: load numba, which importing this module does not need
    from thermalsoar.training.config import load_config
    from thermalsoar.training.learn.train import CONFIG_NAME
    from thermalsoar.training.policies.export import export_onnx

    cfg = load_config(run / CONFIG_NAME)
    target = run / POLICY_NAME
    export_onnx(run / "model.zip", target, env_options=cfg.env_options(), algorithm=cfg.algorithm.name)
    return target


def attach(result: dict[str, Any], run: Path) -> dict[str, Any]:
    """``result`` with the run's exported policy as bytes, for the trip back to the driver."""
    policy = run / POLICY_NAME
    return {**result, PAYLOAD_KEY: policy.read_bytes()} if policy.is_file() else result


def receive(result: dict[str, Any], run: Path) -> None:
    """Take the policy bytes out of a job's result and, where the run folder lacks the
    file (the job ran on another machine), write them there."""
    data = result.pop(PAYLOAD_KEY, None)
    target = run / POLICY_NAME
    if data is not None and not target.is_file():
        # lazy: loads Stable-Baselines3, which importing this module does not need
        from thermalsoar.training.learn.callbacks import write_atomic

        target.parent.mkdir(parents=True, exist_ok=True)
        write_atomic(target, lambda p: p.write_bytes(data))


def _sha256(path: Path) -> str:
    return hashlib.sha256(path.read_bytes()).hexdigest()


def place(jobs: list[dict[str, Any]], out: Path) -> list[dict[str, Any]]:
    """Copy each trained job's policy to ``OUT/policies/`` (exporting it first if only its
    model is there); returns one entry per trained job: variant, seed, the file (relative
    to ``out``, None when neither the policy nor the model is on this machine), sha256."""
    out = Path(out)
    placed = []
    for job in sorted(jobs, key=lambda j: (j["variant"], j["seed"])):
        if not job.get("training"):
            continue
        run = run_folder(out, job["variant"], job["seed"])
        source = run / POLICY_NAME
        if not source.is_file() and (run / "model.zip").is_file():
            export_run(run)
        entry: dict[str, Any] = {"variant": job["variant"], "seed": int(job["seed"]), "path": None, "sha256": None}
        if source.is_file():
            target = out / FOLDER / file_name(job["variant"], job["seed"])
            sha = _sha256(source)
            if not target.is_file() or _sha256(target) != sha:
                target.parent.mkdir(parents=True, exist_ok=True)
                shutil.copyfile(source, target)
            entry.update(path=f"{FOLDER}/{target.name}", sha256=sha)
        placed.append(entry)
    return placed
