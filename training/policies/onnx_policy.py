"""A trained policy flown without torch: an exported ONNX actor run by onnxruntime.

``thermalsoar export MODEL.zip --onnx POLICY.onnx`` (:mod:`thermalsoar.training.policies.export`)
writes the deterministic actor of an SB3 model as one ONNX graph, observation in and
action out, with SB3's action clipping or squashing (and any observation normalisation)
inside it, so the graph's output is ``model.predict(obs, deterministic=True)[0]``. The
file's metadata (ONNX ``metadata_props``, each value JSON) says what the policy needs to
be flown: the run's env options, the resolved observation and action specification
(variables, memory, actions, step sizes, limits, dynamics, observed velocity, decision
step), the scales the observation was built with, the algorithm, the source model's
sha256 and the project version. A residual agent's file also names its base controller
and scale (``residual``); :func:`thermalsoar.training.policies.policy.load_policy` then flies
the network on top of that controller.

This module imports neither torch nor Stable-Baselines3, so the MAVLink bridge and
``thermalsoar fly`` can run a policy on a computer that has only onnxruntime (tens of MB
instead of torch's hundreds).
"""

from __future__ import annotations

import json
import math
from pathlib import Path
from typing import Any

import numpy as np

from thermalsoar.envs.config import EnvConfig
from thermalsoar.envs.errors import ConfigError
from thermalsoar.envs.observation import SCALES
from thermalsoar.training.policies.residual import network_input_size

FORMAT = "thermalsoar-policy-onnx"
FORMAT_VERSION = 1
PREFIX = "thermalsoar."
INPUT_NAME = "observation"
OUTPUT_NAME = "action"
#: the EnvConfig fields that decide what the policy sees and what its actions mean; stored
#: resolved, so a policy keeps its meaning if a later version changes a default
SPEC_FIELDS = (
    "plant",
    "glider",
    "dynamics",
    "observed_velocity",
    "observation",
    "memory",
    "actions",
    "bank_step_deg",
    "alpha_step_deg",
    "sideslip_step_deg",
    "bank_limit_deg",
    "alpha_limit_deg",
    "sideslip_limit_deg",
    "decision_s",
)
#: keys every exported policy has (besides the SPEC_FIELDS)
REQUIRED_KEYS = (
    "format",
    "format_version",
    "algorithm",
    "source_sha256",
    "thermalsoar_version",
    "env_options",
    "observation_scales",
    "observation_shape",
    "action_shape",
    "observation_normalization",
    "action_output",
)


def policy_spec(config: EnvConfig) -> dict[str, Any]:
    """The resolved observation and action specification of ``config`` (JSON-ready)."""
    spec = {}
    for name in SPEC_FIELDS:
        value = getattr(config, name)
        spec[name] = list(value) if isinstance(value, tuple) else value
    return spec


def observation_scales(variables: tuple[str, ...] | list[str]) -> dict[str, list[float]]:
    """(centre, half range) of each observed variable, as the observation builder scales it."""
    return {v: [float(SCALES[v][0]), float(SCALES[v][1])] for v in variables}


def encode_metadata(fields: dict[str, Any]) -> dict[str, str]:
    """Metadata fields as ONNX ``metadata_props`` entries: prefixed keys, JSON values."""
    return {PREFIX + key: json.dumps(value, sort_keys=True) for key, value in fields.items()}


def decode_metadata(props: dict[str, str], source: str = "policy") -> dict[str, Any]:
    """The thermalsoar fields of an ONNX file's metadata, checked for format and completeness."""
    fields: dict[str, Any] = {}
    for key, text in props.items():
        if not key.startswith(PREFIX):
            continue
        try:
            fields[key[len(PREFIX) :]] = json.loads(text)
        except ValueError:
            raise ConfigError(f"{source}: metadata {key!r} is not JSON ({text[:60]!r})") from None
    if fields.get("format") != FORMAT:
        raise ConfigError(
            f"{source} is not a thermalsoar policy (no {PREFIX}format = {FORMAT!r} in its metadata); "
            f"export one with 'thermalsoar export MODEL.zip --onnx {Path(source).name}'"
        )
    if fields.get("format_version") != FORMAT_VERSION:
        raise ConfigError(
            f"{source} has policy format version {fields.get('format_version')!r}; this version of thermalsoar "
            f"reads version {FORMAT_VERSION}: export it again"
        )
    missing = [k for k in (*REQUIRED_KEYS, *SPEC_FIELDS) if k not in fields]
    if missing:
        raise ConfigError(f"{source}: metadata lacks {missing}")
    return fields


def check_scales(metadata: dict[str, Any], source: str = "policy") -> None:
    """Refuse a policy exported when the observation was scaled differently from now."""
    stored = metadata["observation_scales"]
    for variable in metadata["observation"]:
        if variable not in SCALES:
            raise ConfigError(f"{source} observes {variable!r}, which this version of thermalsoar does not know")
        want = stored.get(variable)
        have = SCALES[variable]
        if want is None or not all(math.isclose(a, b, rel_tol=1e-12, abs_tol=1e-12) for a, b in zip(want, have)):
            raise ConfigError(
                f"{source} was exported with observation scale {want} for {variable!r}; this version scales it "
                f"{list(have)}: the policy would see other numbers than it was trained on"
            )


def env_options_from_metadata(metadata: dict[str, Any]) -> dict[str, Any]:
    """The env options to fly the policy with: the run's options (as its run config gives
    them), plus every resolved specification field that the current defaults would
    resolve differently."""
    options = dict(metadata["env_options"])
    config = EnvConfig().replace(**options)
    for name in SPEC_FIELDS:
        stored = metadata[name]
        if getattr(config, name) != (tuple(stored) if isinstance(stored, list) else stored):
            options[name] = stored
    return options


class OnnxPolicy:
    """An exported policy: ``action = policy(observation, info)``, like the SB3 and
    scripted policies of :mod:`thermalsoar.training.policies.policy`.

    ``threads`` is onnxruntime's intra-op thread count. One is the default for the reason
    the bridge runs torch on one thread: a decision a second finds a larger pool asleep,
    and waking it costs more than the 200-200 network takes on one core.
    """

    def __init__(self, path: str | Path, threads: int = 1) -> None:
        import onnxruntime

        self.path = Path(path)
        if not self.path.is_file():
            raise ConfigError(f"policy {str(self.path)!r} does not exist")
        if isinstance(threads, bool) or not isinstance(threads, int) or not 1 <= threads <= 64:
            raise ConfigError(f"threads must be an integer in [1, 64], got {threads!r}")
        options = onnxruntime.SessionOptions()
        options.intra_op_num_threads = threads
        options.inter_op_num_threads = 1
        options.log_severity_level = 3  # errors only: the session is small and its warnings are noise
        try:
            self.session = onnxruntime.InferenceSession(
                str(self.path), sess_options=options, providers=["CPUExecutionProvider"]
            )
        except Exception as exc:  # onnxruntime raises its own kinds for a broken file
            raise ConfigError(f"cannot load {str(self.path)!r} as an ONNX model: {exc}") from None
        source = str(self.path)
        self.metadata = decode_metadata(self.session.get_modelmeta().custom_metadata_map, source)
        check_scales(self.metadata, source)
        self.env_options = env_options_from_metadata(self.metadata)
        self.env_config = EnvConfig().replace(**self.env_options)
        self.algorithm = str(self.metadata["algorithm"])
        self.observation_shape = tuple(int(n) for n in self.metadata["observation_shape"])
        self.action_shape = tuple(int(n) for n in self.metadata["action_shape"])
        #: a residual agent's base and scale (training/policies/residual.py), None for a network alone
        self.residual = self.metadata.get("residual")
        expected = (network_input_size(self.env_config, self.residual is not None),)
        if self.observation_shape != expected or self.action_shape != (len(self.env_config.actions),):
            raise ConfigError(
                f"{source}: its network takes {self.observation_shape} and gives {self.action_shape}, but its "
                f"metadata describes observations {expected} and actions {(len(self.env_config.actions),)}"
            )
        inputs = [i.name for i in self.session.get_inputs()]
        outputs = [o.name for o in self.session.get_outputs()]
        if inputs != [INPUT_NAME] or outputs != [OUTPUT_NAME]:
            raise ConfigError(
                f"{source}: expected input {INPUT_NAME!r} and output {OUTPUT_NAME!r}, got {inputs} and {outputs}"
            )
        self._check_output(source)

    def _check_output(self, source: str) -> None:
        """Run the graph once on a neutral observation: an output of another size than its
        metadata says, or a non-finite one (NaN weights), is refused here, with the file
        named, rather than as a reshape error or a NaN command mid-flight."""
        try:
            probe = np.asarray(self.predict_batch(np.zeros((1, *self.observation_shape), np.float32)))
        except Exception as exc:  # onnxruntime's own kinds for a graph that cannot run
            raise ConfigError(
                f"{source}: the graph cannot be run on an observation of shape "
                f"{self.observation_shape} ({' '.join(str(exc).split())[:200]})"
            ) from None
        if probe.shape != (1, *self.action_shape):
            raise ConfigError(
                f"{source}: its graph gives actions of shape {probe.shape[1:]}, its metadata says {self.action_shape}"
            )
        if not np.all(np.isfinite(probe)):
            raise ConfigError(
                f"{source}: its graph gives non-finite (NaN or infinite) actions; the exported "
                "model's weights are broken"
            )

    @property
    def description(self) -> str:
        """One line for logs: algorithm, file and the model it was exported from."""
        sha = str(self.metadata["source_sha256"])[:12]
        return (
            f"ONNX {self.algorithm} policy {self.path.name} (exported from "
            f"{self.metadata.get('source_model', 'a model')} sha256 {sha}, thermalsoar "
            f"{self.metadata['thermalsoar_version']})"
        )

    def predict_batch(self, observations: np.ndarray) -> np.ndarray:
        """Actions for a batch of observations, shape (n, *observation_shape) -> (n, *action_shape)."""
        obs = np.asarray(observations, dtype=np.float32).reshape(-1, *self.observation_shape)
        return self.session.run([OUTPUT_NAME], {INPUT_NAME: obs})[0]

    def __call__(self, observation: np.ndarray, info: dict[str, Any]) -> np.ndarray:
        obs = np.asarray(observation, dtype=np.float32)
        if obs.size != self.observation_shape[0]:
            raise ValueError(f"observation must have {self.observation_shape[0]} values, got shape {obs.shape}")
        return self.session.run([OUTPUT_NAME], {INPUT_NAME: obs.reshape(1, -1)})[0].reshape(-1)
