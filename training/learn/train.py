"""``thermalsoar train``: run folder, model, callbacks, checkpoint and resume.

A run folder holds everything needed to understand and continue a run::

    RUN/config.yaml           the resolved config (CLI overrides applied)
    RUN/tb/                   TensorBoard logs (episode figures, curriculum stage, losses)
    RUN/learning_curve.csv    periodic seeded evaluation at one wind speed (and .png)
    RUN/checkpoints/          latest policy, replay buffer and state.json (counters)
    RUN/model.zip             the final policy (no replay buffer: small)
    RUN/best_model.zip        the policy with the best learning-curve climb rate (+ .json)
    RUN/summary.json          simulated seconds, wall-clock time, curriculum history

``thermalsoar train --resume RUN`` reloads the latest checkpoint and continues the same
counters, curriculum stage and learning curve, so a killed run loses at most one
checkpoint interval; what that interval wrote (learning-curve rows, a best model,
temporary files) is removed first (:mod:`thermalsoar.training.learn.resume`).
"""

from __future__ import annotations

import contextlib
import gc
import signal
import threading
import time
from collections.abc import Sequence
from datetime import datetime
from pathlib import Path
from typing import Any

from thermalsoar.envs.errors import ConfigError
from thermalsoar.training.config import OFF_POLICY, TrainConfig
from thermalsoar.training.json_io import dumps
from thermalsoar.training.learn.build import algorithm_class, build_model, build_vec_env, load_initial_weights
from thermalsoar.training.learn.run_lock import RunLock
from thermalsoar.training.policies.policy import saved_objects
from thermalsoar.training.policies.residual import zero_last_layer

CONFIG_NAME = "config.yaml"


def new_run_folder(out: Path, name: str) -> Path:
    stamp = datetime.now().strftime("%Y%m%d-%H%M%S")
    run = out / f"{name}-{stamp}"
    i = 1
    while run.exists():
        run = out / f"{name}-{stamp}-{i}"
        i += 1
    run.mkdir(parents=True)
    return run


def wall_clock_limit(seconds: float):
    """An SB3 callback that stops learning once ``seconds`` of wall-clock time have passed
    (benchmarks compare recipes at equal wall-clock time, not at equal steps)."""
    from stable_baselines3.common.callbacks import BaseCallback

    class WallClockLimit(BaseCallback):
        def _on_training_start(self) -> None:
            self.deadline = time.monotonic() + seconds

        def _on_step(self) -> bool:
            return time.monotonic() < self.deadline

    return WallClockLimit()


@contextlib.contextmanager
def stop_on_signals(stop: Any, signals: Sequence[int] = (signal.SIGINT, signal.SIGTERM)):
    """While the block runs, SIGINT (Ctrl-C) and SIGTERM ask ``stop`` (a StopRequest) to end
    learning at the next step instead of killing the process, so the run saves its model
    and a resumable checkpoint first. A second signal of the same kind acts as usual. Only
    the main thread can install handlers: elsewhere the block runs unchanged."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    previous = {}

    def handler(signum, frame):
        name = signal.Signals(signum).name
        if stop.reason is not None:  # asked twice: give up saving
            signal.signal(signum, previous[signum])
            signal.raise_signal(signum)
            return
        stop.request(name)
        print(
            f"\n{name}: stopping after this step, saving the model and a checkpoint (send it again to stop at once)",
            flush=True,
        )

    for sig in signals:
        previous[sig] = signal.signal(sig, handler)
    try:
        yield
    finally:
        for sig, old in previous.items():
            signal.signal(sig, old)


def train(
    cfg: TrainConfig,
    run: Path,
    *,
    resume: bool = False,
    progress: bool = True,
    threads: int = 1,
    max_wall_s: float | None = None,
    extra_callbacks: Sequence[Any] = (),
    lock: bool = True,
) -> dict[str, Any]:
    """Train (or continue) the run in folder ``run``; returns the summary dict. ``lock``:
    hold the run folder's lock (:mod:`thermalsoar.training.learn.run_lock`) while training, so
    a second process on the same folder is refused instead of mixing its rows and
    checkpoints in (False where the caller already holds it). The rest: :func:`_train`."""
    if lock:
        Path(run).mkdir(parents=True, exist_ok=True)
    with RunLock(run) if lock else contextlib.nullcontext():
        return _train(
            cfg,
            run,
            resume=resume,
            progress=progress,
            threads=threads,
            max_wall_s=max_wall_s,
            extra_callbacks=extra_callbacks,
        )


def _train(
    cfg: TrainConfig,
    run: Path,
    *,
    resume: bool = False,
    progress: bool = True,
    threads: int = 1,
    max_wall_s: float | None = None,
    extra_callbacks: Sequence[Any] = (),
) -> dict[str, Any]:
    """Train (or continue) the run in folder ``run``; returns the summary dict.

    ``threads``: torch threads of the learner. ``max_wall_s``: stop after this much
    wall-clock time (then checkpoint, model and summary are written as at the budget's end).
    ``extra_callbacks``: SB3 callbacks run after the run's own (the experiments' learning
    curves record what a study needs without changing what every run writes).
    SIGINT and SIGTERM end learning the same way (the summary's ``stopped_by`` names the
    signal), and the first checkpoint comes within a minute or 1 % of the run.
    """
    import torch

    # lazy: load Stable-Baselines3, which importing this module does not need
    from thermalsoar.training.learn.callbacks import (
        CheckpointCallback,
        EpisodeStatsCallback,
        MonitorCallback,
        ProgressCallback,
        StopRequest,
        write_atomic,
    )
    from thermalsoar.training.learn.curriculum import Curriculum, CurriculumCallback

    torch.set_num_threads(threads)
    ckpt_dir = run / "checkpoints"
    curriculum = Curriculum(cfg.curriculum)
    state: dict[str, Any] = {}
    last_row: dict[str, Any] | None = None
    if resume:
        # lazy: loads Stable-Baselines3, which importing this module does not need
        from thermalsoar.training.learn.resume import read_learning_curve, read_state, tidy_resumed_run

        state = read_state(ckpt_dir)  # a truncated state or a missing file is a ConfigError
        try:
            curriculum.load_state_dict(state["curriculum"])
        except (KeyError, TypeError, ValueError) as exc:
            raise ConfigError(f"resume: checkpoints/state.json has a damaged curriculum state ({exc!r})") from None
        for note in tidy_resumed_run(run, ckpt_dir, state):  # drop what the lost interval left
            print(f"resume: {note}")
        last_row = (read_learning_curve(run / "learning_curve.csv") or [None])[-1]
    done = int(state.get("num_timesteps", 0))
    normalizer = ckpt_dir / state["vec_normalize"] if state.get("vec_normalize") else None
    env = build_vec_env(cfg, seed=cfg.seed + done, normalizer=normalizer)
    tb = str(run / "tb")
    try:
        if resume:
            try:
                saved = ckpt_dir / state["model"]
                model = algorithm_class(cfg.algorithm.name).load(
                    saved, env=env, device=cfg.algorithm.device, tensorboard_log=tb, custom_objects=saved_objects(saved)
                )
            except Exception as exc:  # SB3 raises many kinds on a damaged zip
                raise ConfigError(
                    f"resume: cannot load checkpoints/{state['model']} as a {cfg.algorithm.name} model ({exc})"
                ) from None
            if state.get("replay_buffer"):
                model.load_replay_buffer(ckpt_dir / state["replay_buffer"])
        else:
            model = build_model(cfg, env, tb)
            if cfg.init_from is not None:
                load_initial_weights(model, cfg)
            elif cfg.residual is not None:  # the untrained residual agent flies as its base
                zero_last_layer(model, cfg.residual.action_std)
        wall_before = float(state.get("wall_s", 0.0))
        t0 = time.monotonic()
        stats = EpisodeStatsCallback()
        stats.n_episodes = int(state.get("episodes", 0))

        def extra_state() -> dict[str, Any]:
            return {
                "curriculum": curriculum.state_dict(),
                "episodes": stats.n_episodes,
                "wall_s": round(wall_before + time.monotonic() - t0, 1),
                "seed": cfg.seed,
            }

        # the monitor runs before the checkpoint of the same step, so the checkpoint keeps its best
        monitor = None
        if cfg.monitor is not None:
            m = cfg.monitor
            monitor = MonitorCallback(
                cfg.env_options(),
                run / "learning_curve.csv",
                m.every,
                m.episodes,
                m.wind_mps,
                m.seed,
                lambda: curriculum.index,
                wall_before,
                residual=cfg.residual,
            )
            if last_row is not None:
                monitor.last = dict(last_row)
        checkpoint = CheckpointCallback(
            ckpt_dir,
            cfg.checkpoint_every,
            extra_state,
            None if monitor is None else monitor.best_path,
            first_steps=max(1, cfg.budget // 100),
        )
        stop = StopRequest()
        callbacks = [CurriculumCallback(curriculum), stats, *([monitor] if monitor else []), checkpoint, stop]
        if progress:
            callbacks.append(
                ProgressCallback(
                    cfg.budget, lambda: f"{curriculum.index + 1}/{len(cfg.curriculum)}", stats.recent_climb
                )
            )
        if max_wall_s is not None:
            callbacks.append(wall_clock_limit(max_wall_s))
        callbacks.extend(extra_callbacks)
        remaining = cfg.budget - done
        if remaining > 0:
            # Everything built so far (libraries, model, envs) lives through learning: frozen,
            # the garbage collector stops walking it at every collection, which a batched env's
            # thousand info dicts a step trigger (measured: 4 of 16 ms a step at N = 1024).
            # Unfrozen after, so a process that trains job after job (an experiment's pool
            # worker) can still free each finished job's model and envs.
            gc.freeze()
            try:
                with stop_on_signals(stop):
                    model.learn(
                        total_timesteps=remaining,
                        callback=callbacks,
                        reset_num_timesteps=not resume,
                        tb_log_name="run",
                        log_interval=1 if cfg.algorithm.name == "ppo" else 10,
                    )
            finally:
                gc.unfreeze()
        else:  # a finished run resumed (killed while writing its last files): nothing to learn
            from stable_baselines3.common.logger import Logger

            model.set_logger(Logger(None, []))
            for cb in (monitor, checkpoint):
                if cb is not None:
                    cb.init_callback(model)
                    cb.num_timesteps = model.num_timesteps
        final_row = monitor is not None and monitor.last.get("step") != model.num_timesteps
        if final_row:
            monitor.evaluate_now()
        if final_row or state.get("num_timesteps") != model.num_timesteps:
            checkpoint.save()  # after the last row, so the checkpoint keeps the final best
        if (run / "learning_curve.csv").is_file():
            # lazy: loads matplotlib, which importing this module does not need
            from thermalsoar.training.evaluation.plots import learning_curve_figure

            learning_curve_figure(run / "learning_curve.csv", run / "learning_curve.png")
        write_atomic(
            run / "model.zip", lambda p: p.write_bytes((ckpt_dir / f"model_{model.num_timesteps}.zip").read_bytes())
        )
        summary = {
            "name": cfg.name,
            "algorithm": cfg.algorithm.name,
            "plant": cfg.plant,
            "simulated_s": int(model.num_timesteps) * cfg.env_config().decision_s,
            "num_timesteps": int(model.num_timesteps),
            **extra_state(),
            "wall_min": round((wall_before + time.monotonic() - t0) / 60.0, 2),
            "stopped_by": stop.reason,
        }
        (run / "summary.json").write_text(dumps(summary, indent=2))  # strict JSON: null, never NaN
        return summary
    finally:
        env.close()


#: simulated seconds per wall-clock second below which ``train`` warns (an off-policy learner
#: on one env makes a gradient step per decision: about 100 sim-s/s on this kind of CPU)
SLOW_RATE_SIM_S = 1_000.0


def speed_warnings(cfg: TrainConfig) -> list[str]:
    """What a user should know before a slow run starts."""
    a = cfg.algorithm
    out = []
    if a.name in OFF_POLICY and cfg.plant == "pointmass":
        per_update = cfg.n_envs * a.train_freq / max(a.gradient_steps, 1)
        if per_update < 10:
            out.append(
                f"{a.name} makes a gradient step per {per_update:g} decision(s) here ({cfg.n_envs} env(s), train_freq "
                f"{a.train_freq}, gradient_steps {a.gradient_steps}): about 100 simulated s per wall-clock s, under "
                f"{SLOW_RATE_SIM_S:g}; {cfg.budget:.3g} s would take about {cfg.budget / 100 / 3600:.1f} h. Fly many "
                "envs per step (n_envs 64, vec_env batched: training/configs/ddpg_batched.yaml) to go faster"
            )
    return out
