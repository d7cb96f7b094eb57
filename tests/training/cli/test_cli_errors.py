"""Every bad input to the command line ends in one line on stderr and a non-zero exit, fast.

Each case drives ``thermalsoar.training.cli.main`` in-process (catching argparse's
SystemExit) with bad arguments or bad files: missing, empty, binary, malformed YAML, bad
numbers (nan, inf, negative, zero episodes). A raw exception escaping ``main`` fails the
test with its traceback; a clean error is exactly one line naming the command, and a
config error must leave no run folder behind. The one case that needs a process of its
own is the worker-pool hang of ``evaluate`` on an unloadable model.
"""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys
import time
from pathlib import Path

import pytest

from thermalsoar.training.cli import main

REPO = Path(__file__).resolve().parents[3]
AGENTS = REPO / "training" / "agents"
AGENT = AGENTS / "pointmass_air"
MODEL = str(AGENT / "model.zip")
IN_PROCESS_LIMIT_S = 10.0


@pytest.fixture
def files(tmp_path: Path) -> dict[str, str]:
    """Bad files of every kind, plus a run folder whose checkpoint is damaged in two ways."""
    f = {
        "missing": str(tmp_path / "missing.yaml"),
        "missing_zip": str(tmp_path / "missing.zip"),
        "out": str(tmp_path / "out"),
        "runs": str(tmp_path / "runs"),
    }
    (tmp_path / "empty.yaml").write_text("")
    (tmp_path / "comments.yaml").write_text("# a config with\n# only comments\n")
    (tmp_path / "binary.bin").write_bytes(b"\x89PNG\r\n\x1a\n\x00\x00\xff\xfe" + bytes(range(256)))
    (tmp_path / "bad.yaml").write_text("algorithm: [ddpg, td3\n")
    (tmp_path / "text.zip").write_text("not a zip archive\n")
    (tmp_path / "malformed.igc").write_text("hello\nthis is no IGC file\n")
    for name in ("empty.yaml", "comments.yaml", "binary.bin", "bad.yaml", "text.zip", "malformed.igc"):
        f[name.split(".")[0]] = str(tmp_path / name)
    for name, text in {
        "monitor_seed": "monitor: {seed: -1}\n",
        "monitor_every": "monitor: {every: abc}\n",
        "plant_options": "env: {plant_options: {step: 0.1}}\n",
        "bank_step": "env: {bank_step_deg: 90}\n",
        "observation": "env: {observation: airspeed}\n",
        "not_mapping": "- just\n- a list\n",
    }.items():
        (tmp_path / f"{name}.yaml").write_text(text)
        f[name] = str(tmp_path / f"{name}.yaml")
    agent = tmp_path / "agent"  # an empty model next to a real run config
    agent.mkdir()
    shutil.copy(AGENT / "config.yaml", agent / "config.yaml")
    (agent / "model.zip").write_bytes(b"")
    f["empty_model"] = str(agent / "model.zip")
    for kind, content in (("binary", b"\x00\xff\xfe\x89" * 64), ("empty", b"")):  # a good model, a bad config
        folder = tmp_path / f"{kind}_config"
        folder.mkdir()
        shutil.copy(AGENT / "model.zip", folder / "model.zip")
        (folder / "config.yaml").write_bytes(content)
        f[f"{kind}_config_model"] = str(folder / "model.zip")
    for kind in ("truncated", "no_model", "binary_state", "list_state", "negative", "inconsistent"):
        run = tmp_path / f"run_{kind}"
        (run / "checkpoints").mkdir(parents=True)
        shutil.copy(AGENT / "config.yaml", run / "config.yaml")
        state = {
            "num_timesteps": 150000,
            "model": "model_150000.zip",
            "replay_buffer": None,
            "vec_normalize": None,
            "curriculum": {"index": 0, "stage_start_step": 0},
        }
        text = json.dumps(state, indent=2).encode()
        content = {
            "truncated": text[: len(text) // 2],
            "no_model": text,
            "binary_state": b"\xff\xfe\x00\x89",
            "list_state": b"[1, 2]",
            "negative": json.dumps({**state, "num_timesteps": -5}).encode(),
            "inconsistent": json.dumps({**state, "num_timesteps": 90000}).encode(),
        }[kind]
        (run / "checkpoints" / "state.json").write_bytes(content)
        f[f"run_{kind}"] = str(run)
    import zipfile

    with zipfile.ZipFile(tmp_path / "foreign.zip", "w") as archive:  # a zip whose "data" is another program's
        archive.writestr("data", "[1, 2, 3]")
    f["foreign_zip"] = str(tmp_path / "foreign.zip")
    (tmp_path / "text_cell.csv").write_text("time_s,north_m,east_m,height_m\n0,0,0,100\n1,1,1,high\n2,2,2,98\n")
    f["text_cell"] = str(tmp_path / "text_cell.csv")
    (tmp_path / "corrupt.npz").write_bytes(b"PK\x03\x04" + b"\x00" * 40)
    f["corrupt_npz"] = str(tmp_path / "corrupt.npz")
    for name, text in {
        "ppo_batch1": "algorithm: {name: ppo, batch_size: 1}\n",
        "stage_missing": "curriculum:\n  - {u_min: 0}\n",
    }.items():
        (tmp_path / f"{name}.yaml").write_text(text)
        f[name] = str(tmp_path / f"{name}.yaml")
    overview = tmp_path / "overview" / "rewards"
    overview.mkdir(parents=True)
    (overview / "results.json").write_text('{"claims": [1, 2], "variants": "none"}')
    f["overview"] = str(overview.parent)
    return f


def run_cli(argv: list[str], capsys) -> tuple[int, str, float]:
    start = time.monotonic()
    try:
        code = main(argv)
    except SystemExit as exc:  # argparse
        code = exc.code
    return code, capsys.readouterr().err, time.monotonic() - start


def assert_clean_error(code, err: str, elapsed_s: float, prefix: str) -> None:
    lines = [line for line in err.splitlines() if line.strip()]
    assert code not in (0, None), f"exit code {code!r}, stderr {err!r}"
    assert "Traceback" not in err
    assert len(lines) == 1, f"expected one line on stderr, got {lines}"
    assert lines[0].startswith(prefix), lines[0]
    assert elapsed_s < IN_PROCESS_LIMIT_S, f"took {elapsed_s:.1f} s"


CASES = {
    # fly
    "fly-zero-episodes": ["fly", "--episodes", "0"],
    "fly-negative-episodes": ["fly", "--episodes", "-2"],
    "fly-nan-wind": ["fly", "--wind-mps", "nan"],
    "fly-inf-wind": ["fly", "--wind-mps", "3", "inf"],
    "fly-negative-seed": ["fly", "--seed", "-1"],
    "fly-negative-episode-s": ["fly", "--episode-s", "-5"],
    "fly-nan-episode-s": ["fly", "--episode-s", "nan"],
    "fly-word-episodes": ["fly", "--episodes", "two"],
    "fly-bad-plant": ["fly", "--plant", "xplane"],
    "fly-missing-agent": ["fly", "--agent", "{missing_zip}"],
    "fly-empty-model": ["fly", "--agent", "{empty_model}"],
    "fly-text-model": ["fly", "--agent", "{text}"],
    "fly-binary-agent": ["fly", "--agent", "{binary}"],
    "fly-binary-run-config": ["fly", "--agent", "{binary_config_model}"],
    "fly-log-dir-without-connect": ["fly", "--log-dir", "{out}/logs"],
    "fly-command-rate-without-connect": ["fly", "--command-rate-hz", "20"],
    "fly-env-config-without-connect": ["fly", "--env-config", "{missing}"],
    "fly-env-config-missing": ["fly", "--connect", "udpin:127.0.0.1:0", "--env-config", "{missing}"],
    "fly-wind-twice": ["fly", "--wind-mps", "3", "3"],
    "fly-wind-30": ["fly", "--wind-mps", "30"],
    # evaluate
    "evaluate-nothing": ["evaluate"],
    "evaluate-model-and-controller": ["evaluate", MODEL, "--controller", "circling"],
    "evaluate-wrong-algorithm": ["evaluate", MODEL, "--algorithm", "sac"],
    "evaluate-foreign-zip": ["evaluate", "{foreign_zip}"],
    "evaluate-winds-twice": ["evaluate", "--controller", "circling", "--winds", "3", "3", "--episodes", "1"],
    "evaluate-winds-30": ["evaluate", "--controller", "circling", "--winds", "30", "--episodes", "1"],
    "evaluate-wind-mps-30": ["evaluate", "--controller", "circling", "--wind-mps", "30", "--episodes", "1"],
    "evaluate-search-negative-seed": ["evaluate", "--task", "search", "--baselines", "ardusoar", "--seed", "-1"],
    "evaluate-search-bad-yaml": ["evaluate", "--task", "search", "--baselines", "ardusoar", "--env", "memory=[1"],
    "evaluate-search-wind-check": ["evaluate", "--task", "search", "--baselines", "ardusoar", "--wind-check"],
    "evaluate-search-start": [
        "evaluate",
        "--task",
        "search",
        "--baselines",
        "ardusoar",
        "--env",
        "start_distance_m=[0,10]",
    ],
    "evaluate-missing-model": ["evaluate", "{missing_zip}"],
    "evaluate-empty-model": ["evaluate", "{empty_model}", "--episodes", "1", "--winds", "3", "--workers", "1"],
    "evaluate-text-model": ["evaluate", "{text}", "--algorithm", "ppo"],
    "evaluate-binary-run-config": ["evaluate", "{binary_config_model}"],
    "evaluate-empty-run-config": ["evaluate", "{empty_config_model}"],
    "evaluate-other-observation": [
        "evaluate",
        MODEL,
        "--env",
        "memory=4",
        "--episodes",
        "1",
        "--winds",
        "3",
        "--workers",
        "2",
    ],
    "evaluate-other-observation-1-worker": [
        "evaluate",
        MODEL,
        "--env",
        "memory=4",
        "--episodes",
        "1",
        "--winds",
        "3",
        "--workers",
        "1",
    ],
    "evaluate-nan-wind": ["evaluate", "--controller", "circling", "--winds", "nan", "--episodes", "1"],
    "evaluate-inf-wind": ["evaluate", "--controller", "circling", "--winds", "3", "inf", "--episodes", "1"],
    "evaluate-zero-episodes": ["evaluate", "--controller", "circling", "--episodes", "0"],
    "evaluate-negative-episodes": ["evaluate", "--controller", "circling", "--episodes", "-3"],
    "evaluate-negative-workers": ["evaluate", "--controller", "circling", "--episodes", "1", "--workers", "-1"],
    "evaluate-negative-seed": ["evaluate", "--controller", "circling", "--episodes", "1", "--seed", "-1"],
    "evaluate-bad-controller": ["evaluate", "--controller", "loop"],
    "evaluate-env-no-equals": ["evaluate", "--controller", "circling", "--env", "memory"],
    "evaluate-env-unknown": ["evaluate", "--controller", "circling", "--env", "wingspan=3"],
    "evaluate-env-string-list": ["evaluate", "--controller", "circling", "--env", "observation=airspeed"],
    "evaluate-env-step-90": ["evaluate", "--controller", "circling", "--env", "bank_step_deg=90"],
    "evaluate-env-plant-options": ["evaluate", "--controller", "circling", "--env", "plant_options={{step: 1}}"],
    "evaluate-env-bad-yaml": ["evaluate", "--controller", "circling", "--env", "memory=[1"],
    "evaluate-wind-check-nan": ["evaluate", "--controller", "circling", "--episodes", "1", "--wind-check", "nan"],
    "evaluate-wind-check-negative": ["evaluate", "--controller", "circling", "--episodes", "1", "--wind-check", "-1"],
    # train
    "train-nothing": ["train"],
    "train-missing-config": ["train", "{missing}"],
    "train-empty-config": ["train", "{empty}"],
    "train-comment-only-config": ["train", "{comments}"],
    "train-binary-config": ["train", "{binary}"],
    "train-bad-yaml": ["train", "{bad}"],
    "train-not-a-mapping": ["train", "{not_mapping}"],
    "train-monitor-seed": ["train", "{monitor_seed}"],
    "train-monitor-every": ["train", "{monitor_every}"],
    "train-plant-options": ["train", "{plant_options}"],
    "train-bank-step-90": ["train", "{bank_step}"],
    "train-observation-string": ["train", "{observation}"],
    "train-zero-steps": ["train", str(AGENT / "config.yaml"), "--total-steps", "0"],
    "train-zero-envs": ["train", str(AGENT / "config.yaml"), "--n-envs", "0"],
    "train-negative-steps": ["train", str(AGENT / "config.yaml"), "--total-steps", "-5"],
    "train-zero-threads": ["train", str(AGENT / "config.yaml"), "--threads", "0"],
    "train-negative-seed": ["train", str(AGENT / "config.yaml"), "--seed", "-1"],
    "train-resume-missing": ["train", "--resume", "{missing}"],
    "train-resume-truncated-state": ["train", "--resume", "{run_truncated}"],
    "train-resume-missing-model": ["train", "--resume", "{run_no_model}"],
    "train-resume-binary-state": ["train", "--resume", "{run_binary_state}"],
    "train-resume-list-state": ["train", "--resume", "{run_list_state}"],
    "train-resume-negative-steps": ["train", "--resume", "{run_negative}"],
    "train-resume-inconsistent-steps": ["train", "--resume", "{run_inconsistent}"],
    "train-ppo-batch-1": ["train", "{ppo_batch1}"],
    "train-stage-missing-keys": ["train", "{stage_missing}"],
    # compare
    "compare-zero-duration": ["compare", "--duration-s", "0"],
    "compare-nan-duration": ["compare", "--duration-s", "nan"],
    "compare-nan-wind": ["compare", "--wind-mps", "nan", "--duration-s", "5"],
    "compare-negative-seed": ["compare", "--seed", "-1", "--duration-s", "5"],
    "compare-bank-90": ["compare", "--bank-deg", "90"],
    "compare-nan-alpha": ["compare", "--alpha-deg", "nan"],
    "compare-bad-plants": ["compare", "--plants", "xplane"],
    "compare-missing-agent": ["compare", "--agent", "{missing_zip}", "--duration-s", "5"],
    "compare-empty-model": ["compare", "--agent", "{empty_model}", "--duration-s", "5"],
    "compare-agent-nan-wind": ["compare", "--agent", "circling", "--wind-mps", "nan", "--duration-s", "5"],
    "compare-agent-negative-seed": ["compare", "--agent", "circling", "--seed", "-2", "--duration-s", "5"],
    "compare-agent-with-bank": ["compare", "--agent", "circling", "--bank-deg", "20", "--duration-s", "5"],
    # metrics
    "metrics-nan-w-star": ["metrics", "--w-star-mps", "nan"],
    "metrics-negative-w-star": ["metrics", "--w-star-mps", "-1"],
    "metrics-zero-z-star": ["metrics", "--z-star-m", "0"],
    "metrics-negative-height": ["metrics", "--height-m", "-5"],
    "metrics-nan-bank-limit": ["metrics", "--bank-limit-deg", "nan"],
    "metrics-zero-alpha-limit": ["metrics", "--alpha-limit-deg", "0"],
    "metrics-bad-glider": ["metrics", "--glider", "concorde"],
    "metrics-height-above-z-star": ["metrics", "--height-m", "8000"],
    # track (IGC parsing, training/analysis/tracks.py)
    "track-missing-file": ["track", "{missing}"],
    "track-empty-file": ["track", "{empty}"],
    "track-binary-file": ["track", "{binary}"],
    "track-malformed-file": ["track", "{malformed}"],
    "track-nan-min-duration": ["track", "{malformed}", "--min-duration-s", "nan"],
    "track-zero-min-duration": ["track", "{malformed}", "--min-duration-s", "0"],
    # sitl (hil/)
    "sitl-bogus-listen": ["sitl", "--listen", "bogus://x", "--duration-s", "1"],
    "sitl-zero-speedup": ["sitl", "--speedup", "0", "--duration-s", "1"],
    "sitl-nan-wind": ["sitl", "--wind-mps", "nan", "--duration-s", "1"],
    # other subcommands
    "unknown-command": ["fly-to-the-moon"],
    "replay-missing-file": ["replay", "{missing}", "--igc", "{out}/x.igc"],
    "replay-binary-file": ["replay", "{binary}", "--igc", "{out}/x.igc"],
    "replay-empty-file": ["replay", "{empty}", "--igc", "{out}/x.igc"],
    "replay-text-cell": ["replay", "{text_cell}", "--igc", "{out}/x.igc"],
    "replay-corrupt-npz": ["replay", "{corrupt_npz}", "--igc", "{out}/x.igc"],
    "replay-negative-seed": ["replay", "--agent", "circling", "--seed", "-1", "--igc", "{out}/x.igc"],
    "replay-negative-seed-no-output": ["replay", "--agent", "circling", "--seed", "-1"],
    "replay-wind-30": ["replay", "--agent", "circling", "--wind-mps", "30", "--igc", "{out}/x.igc"],
    "experiment-model-for-training": ["experiment", "rewards", "--model", MODEL, "--dry-run"],
    "experiment-overview-wrong-shape": ["experiment", "--overview", "--out", "{overview}"],
    "sweep-negative-seed": [
        "sweep",
        str(REPO / "training/configs/paper.yaml"),
        "--space",
        str(REPO / "training/configs/sweep_paper.yaml"),
        "--seed",
        "-1",
        "--dry-run",
    ],
    "export-missing-model": ["export", "{missing_zip}", "--onnx", "{out}/x.onnx"],
    "export-empty-model": ["export", "{empty_model}", "--onnx", "{out}/x.onnx"],
    "experiment-unknown": ["experiment", "no-such-experiment"],
}
#: where a command writes unless told, so a failing case cannot litter the working folder
OUT_OPTION = {"fly": "--out", "evaluate": "--out", "compare": "--out", "train": "--out", "track": "--out"}


@pytest.mark.parametrize("case", list(CASES))
def test_bad_input_is_one_clean_line(case, files, capsys):
    argv = [a.format(**files) for a in CASES[case]]
    if argv[0] in OUT_OPTION and "--resume" not in argv:
        argv += [OUT_OPTION[argv[0]], files["runs" if argv[0] == "train" else "out"]]
    if argv[0] == "evaluate" and "--workers" not in argv:
        # in-process, a regression that lets a bad input reach a worker pool could hang it;
        # the pool's own case runs in a process of its own (below)
        argv += ["--workers", "1"]
    code, err, elapsed = run_cli(argv, capsys)
    prefix = "thermalsoar: error: " if case == "unknown-command" else f"thermalsoar {argv[0]}: error: "
    assert_clean_error(code, err, elapsed, prefix)
    if argv[0] == "train":  # a config error is found before any run folder is made
        assert not Path(files["runs"]).exists() or not any(Path(files["runs"]).iterdir())


def test_messages_name_what_is_wrong(files, capsys):
    """The one line says which option or file, not just that something failed."""
    expect = {
        "fly-zero-episodes": "episodes",
        "fly-negative-seed": "seed",
        "fly-nan-wind": "wind",
        "evaluate-empty-model": "could not load",
        "evaluate-other-observation": "shape",
        "evaluate-nan-wind": "wind",
        "train-empty-config": "empty",
        "train-binary-config": "not a text file",
        "train-monitor-seed": "monitor.seed",
        "train-plant-options": "plant_options",
        "train-bank-step-90": "bank_step_deg",
        "train-observation-string": "string 'airspeed'",
        "train-resume-truncated-state": "state.json",
        "train-resume-missing-model": "'model_150000.zip'",
        "metrics-nan-bank-limit": "--bank-limit-deg",
        "fly-log-dir-without-connect": "--log-dir only applies to a flight over MAVLink",
        "fly-env-config-missing": "--env-config",
        "fly-wind-30": "[-15, 15] m/s",
        "evaluate-model-and-controller": "not both",
        "evaluate-wrong-algorithm": "saved by PPO",
        "evaluate-foreign-zip": "--algorithm",
        "evaluate-winds-twice": "twice",
        "evaluate-wind-mps-30": "--wind-mps",  # fly's spelling; --winds is an alias
        "evaluate-search-negative-seed": "--seed",
        "evaluate-search-bad-yaml": "not a YAML value",
        "evaluate-search-wind-check": "--wind-check",
        "evaluate-search-start": "start_distance_m",
        "train-resume-negative-steps": "num_timesteps -5",
        "train-resume-inconsistent-steps": "inconsistent",
        "train-ppo-batch-1": "algorithm.batch_size",
        "train-stage-missing-keys": "curriculum[0] lacks u_max",
        "compare-agent-with-bank": "--bank-deg",
        "metrics-height-above-z-star": "(0, 2000] m",
        "track-zero-min-duration": "--min-duration-s must be in [3, 3600]",
        "replay-text-cell": "row 2",
        "replay-corrupt-npz": "corrupt.npz",
        "replay-negative-seed": "seed",
        "replay-negative-seed-no-output": "--seed must be an integer >= 0",
        "replay-wind-30": "[-15, 15]",
        "experiment-model-for-training": "--model",
        "experiment-overview-wrong-shape": "'claims'",
        "sweep-negative-seed": "--seed",
    }
    for case, words in expect.items():
        argv = [a.format(**files) for a in CASES[case]]
        if argv[0] in OUT_OPTION and "--resume" not in argv:
            argv += [OUT_OPTION[argv[0]], files["out"]]
        _, err, _ = run_cli(argv, capsys)
        assert words in err, (case, err)
        assert "model_150000.zip.zip" not in err


def test_evaluate_of_an_unloadable_model_ends_instead_of_hanging(files):
    """A worker pool whose initialiser fails restarts its workers without end; the
    command must end with the error instead. Own process, with a timeout, so a
    regression cannot hang the suite: a fresh interpreter importing torch and SB3 takes
    seconds on a loaded 2-core machine, the hang never ends."""
    argv = [
        sys.executable,
        "-m",
        "thermalsoar.training.cli",
        "evaluate",
        files["empty_model"],
        "--episodes",
        "1",
        "--winds",
        "3",
        "--workers",
        "2",
        "--out",
        files["out"],
    ]
    start = time.monotonic()
    try:
        done = subprocess.run(
            argv, capture_output=True, text=True, timeout=60, env={**os.environ, "PYTHONWARNINGS": "ignore"}
        )
    except subprocess.TimeoutExpired:
        pytest.fail("evaluate of an empty model.zip hung (the pool's initialiser is restarted without end)")
    assert done.returncode == 2, done.stderr
    lines = [line for line in done.stderr.splitlines() if line.strip()]
    assert len(lines) == 1 and lines[0].startswith("thermalsoar evaluate: error: could not load"), done.stderr
    assert time.monotonic() - start < 30.0
