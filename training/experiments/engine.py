"""Where the jobs of an experiment, a sweep or a tracks study run: Ray Tune trials or a local pool.

:func:`fan_out` runs one function on many items, one CPU each, and hands every result
back to the driver as it arrives:

- **Ray Tune** (the default when Ray is installed): every item is one Tune trial, on a
  local Ray instance with one slot per available core, or on an existing cluster
  (``address``; every node needs this package installed, and resuming needs the output
  folder on a filesystem all nodes see). A trial reports each learning-curve point as a
  Tune result while it trains (:func:`emit`, called by :mod:`.curve`), so Tune's status
  table shows per trial how far it is and how well it flies, and its own logs (CSV, JSON,
  TensorBoard) sit in the trial folders under ``storage``. The final result goes back to
  the driver as the trial's Tune checkpoint: ``result.json`` plus any bytes the job
  returns (its exported policy), so a trial on another node returns its policy too.
- **A local process pool** (``address="local"``, or without Ray): the same jobs in
  spawned interpreters, results as the futures finish.

Neither keeps training state: a job checkpoints and resumes through the project's own
run folders, and a finished job (``result.json`` in its run folder) is not handed to
this module again, so Tune's own experiment restore is not used.
"""

from __future__ import annotations

import json
import os
import shutil
import tempfile
import threading
import time
import traceback
from collections.abc import Callable, Iterable
from concurrent.futures import ProcessPoolExecutor, as_completed
from pathlib import Path
from typing import Any

from thermalsoar.envs.errors import ConfigError
from thermalsoar.training import json_io

#: what a trial's checkpoint holds: its result, and its bytes-valued entries as files
RESULT_FILE = "result.json"
BYTES_DIR = "bytes"
VALUE_KEY = "__value__"
#: the Tune trials' logs of a command, below its output folder's ``runs/`` (not kept in git)
TUNE_DIR = Path("runs") / "tune"
_sink: Callable[[dict[str, Any]], None] | None = None


def available_cores() -> int:
    try:
        return len(os.sched_getaffinity(0))
    except AttributeError:  # not on Linux
        return os.cpu_count() or 1


def ray_available() -> bool:
    try:
        import ray.tune  # noqa: F401  (ray without the tune extra cannot run trials)
    except ImportError:
        return False
    return True


def emit(row: dict[str, Any]) -> None:
    """Report a progress row (a learning-curve point) for the running trial: a Tune result
    under Tune, nothing elsewhere. Only numbers are reported."""
    if _sink is not None:
        _sink({k: v for k, v in row.items() if isinstance(v, (int, float)) and not isinstance(v, bool)})


def tune_storage(out: Path) -> Path:
    """Where the Tune trials of a command writing to ``out`` keep their logs."""
    return Path(out) / TUNE_DIR


def default_label(item: Any, index: int) -> str:
    """A trial's name: ``VARIANT-sSEED`` for an experiment's job, else its index."""
    if isinstance(item, dict) and "variant" in item and "seed" in item:
        return f"{item['variant']}-s{item['seed']}"
    if isinstance(item, dict) and "run_dir" in item:
        return Path(item["run_dir"]).name
    return f"item{index:03d}"


def fan_out(
    func: Callable[[Any], Any],
    items: Iterable[Any],
    *,
    address: str | None = None,
    workers: int | None = None,
    on_result: Callable[[Any, Any], None] | None = None,
    on_error: Callable[[Any, str], None] | None = None,
    storage: Path | None = None,
    name: str = "jobs",
    label: Callable[[Any, int], str] = default_label,
) -> str:
    """Run ``func`` on every item, one CPU each, calling ``on_result(item, result)`` as
    each finishes (``on_error(item, traceback)`` when one fails; the others go on).

    ``address``: None for a local Ray instance with ``workers`` slots (default: the
    available cores), a Ray address ("auto", "ray://host:10001") to join a cluster,
    "local" for a process pool. Without Ray Tune installed the pool is used. ``storage``:
    the folder of the Tune trials' logs (default: a temporary one, deleted afterwards);
    ``name``: the Tune experiment's name (a time stamp is appended). Returns the backend
    used ("ray", "local", or "none" for no items).
    """
    items = list(items)
    workers = workers or available_cores()
    on_result = on_result or (lambda item, result: None)
    on_error = on_error or (lambda item, tb: None)
    if not items:
        return "none"
    if address != "local" and ray_available():
        _fan_out_tune(func, items, address, workers, on_result, on_error, storage, name, label)
        return "ray"
    if address not in (None, "local"):
        raise ConfigError(
            f"--address {address!r} needs Ray Tune: pip install 'thermalsoar[experiments]' (or use --address local)"
        )
    with ProcessPoolExecutor(
        max_workers=min(workers, len(items)), mp_context=_spawn(), initializer=exit_with_parent, initargs=(os.getpid(),)
    ) as pool:
        futures = {pool.submit(func, item): item for item in items}
        for future in as_completed(futures):
            try:
                result = future.result()
            except Exception:  # a failed job is reported and the others go on
                on_error(futures[future], traceback.format_exc())
                continue
            on_result(futures[future], result)
    return "local"


#: how often a pool worker checks that the command that started it is still there, s
PARENT_CHECK_S = 2.0


def exit_with_parent(parent_pid: int, period_s: float = PARENT_CHECK_S) -> None:
    """A pool worker's initialiser: a daemon thread that ends the worker when the command
    that started it is gone (killed, or its terminal closed), so a killed command leaves no
    job training on in its folder beside the next command's."""

    def watch() -> None:
        while True:
            time.sleep(period_s)
            if os.getppid() != parent_pid:
                os._exit(1)

    threading.Thread(target=watch, name="exit-with-parent", daemon=True).start()


def _spawn():
    import multiprocessing as mp

    return mp.get_context("spawn")  # fresh interpreters: no forked torch or numba state


# -- Ray Tune --------------------------------------------------------------------------------------
def _trial(config: dict[str, Any], func: Callable[[Any], Any], items: list[Any]) -> None:
    """One Tune trial: ``func`` on its item, progress rows reported as it goes, the result
    saved as the trial's checkpoint."""
    global _sink
    from ray import tune

    _sink = tune.report
    try:
        result = func(items[config["index"]])
    finally:
        _sink = None
    with tempfile.TemporaryDirectory() as tmp:
        write_checkpoint(result, Path(tmp))
        tune.report({"finished": 1}, checkpoint=tune.Checkpoint.from_directory(tmp))


def write_checkpoint(result: Any, folder: Path) -> None:
    """A job's result into a checkpoint folder: JSON, with a mapping's bytes-valued
    entries as files (a policy); any other JSON value is kept whole."""
    if not isinstance(result, dict):
        (folder / RESULT_FILE).write_text(json_io.dumps({VALUE_KEY: result}))
        return
    plain = {}
    for key, value in result.items():
        if isinstance(value, bytes):
            (folder / BYTES_DIR).mkdir(exist_ok=True)
            (folder / BYTES_DIR / key).write_bytes(value)
        else:
            plain[key] = value
    (folder / RESULT_FILE).write_text(json_io.dumps(plain))


def read_checkpoint(folder: str | Path) -> Any:
    """A job's result from its checkpoint folder (the inverse of :func:`write_checkpoint`)."""
    folder = Path(folder)
    result = json.loads((folder / RESULT_FILE).read_text())
    if set(result) == {VALUE_KEY}:
        return result[VALUE_KEY]
    if (folder / BYTES_DIR).is_dir():
        for f in sorted((folder / BYTES_DIR).iterdir()):
            result[f.name] = f.read_bytes()
    return result


def _callback(items: list[Any], on_result, on_error):
    from ray import tune

    class Deliver(tune.Callback):
        """Hands each trial's result (or error) to the driver's callbacks as it ends."""

        def on_trial_complete(self, iteration, trials, trial, **info) -> None:
            item = items[trial.config["index"]]
            checkpoint = trial.checkpoint
            if checkpoint is None:
                on_error(item, "the trial ended without its result checkpoint")
                return
            with checkpoint.as_directory() as folder:
                result = read_checkpoint(folder)
            on_result(item, result)

        def on_trial_error(self, iteration, trials, trial, **info) -> None:
            text = "the trial failed"
            if trial.error_file and Path(trial.error_file).is_file():
                text = Path(trial.error_file).read_text()
            on_error(items[trial.config["index"]], text)

    return Deliver()


def _fan_out_tune(func, items, address, workers, on_result, on_error, storage, name, label) -> None:
    import ray
    from ray import tune

    env = {"RAY_CHDIR_TO_TRIAL_DIR": "0"}  # jobs show paths relative to the command's folder
    started = not ray.is_initialized()
    if started:
        common = {"include_dashboard": False, "configure_logging": False, "runtime_env": {"env_vars": env}}
        if address is None:
            ray.init(num_cpus=workers, object_store_memory=256 * 2**20, log_to_driver=True, **common)
        else:
            ray.init(address=address, **common)
    temporary = storage is None
    root = Path(tempfile.mkdtemp(prefix="thermalsoar-tune-")) if temporary else Path(storage).resolve()
    root.mkdir(parents=True, exist_ok=True)
    labels = [label(item, i) for i, item in enumerate(items)]
    try:
        trainable = tune.with_resources(tune.with_parameters(_trial, func=func, items=items), {"cpu": 1})
        tuner = tune.Tuner(
            trainable,
            param_space={"index": tune.grid_search(list(range(len(items))))},
            tune_config=tune.TuneConfig(
                max_concurrent_trials=workers if address is None else None,
                trial_name_creator=lambda t: labels[t.config["index"]],
                trial_dirname_creator=lambda t: labels[t.config["index"]],
            ),
            run_config=tune.RunConfig(
                name=f"{name}-{time.strftime('%Y%m%d-%H%M%S')}",
                storage_path=str(root),
                callbacks=[_callback(items, on_result, on_error)],
                failure_config=tune.FailureConfig(max_failures=0),
                verbose=1,
            ),
        )
        tuner.fit()
    finally:
        if started:
            ray.shutdown()
        if temporary:
            shutil.rmtree(root, ignore_errors=True)
