"""``thermalsoar export MODEL.zip --onnx POLICY.onnx``: a trained agent as a torch-free file.

The command line of :mod:`thermalsoar.training.policies.export`, which traces the actor
and checks the file; this module reads ``--env-config`` and prints what was written.
"""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import Any

from thermalsoar.training.config import ALGORITHMS
from thermalsoar.training.policies.export import env_config_options, export_onnx


def _run(args: argparse.Namespace) -> int:
    env_options, trained = None, None
    if args.env_config:
        env_options, trained = env_config_options(args.env_config)
    info = export_onnx(
        args.model,
        args.onnx,
        env_options=env_options,
        algorithm=args.algorithm,
        vec_normalize=args.vec_normalize,
        training_wind_range_mps=trained,
    )
    size_kb = Path(args.onnx).stat().st_size / 1024
    residual = info.get("residual")
    on_top = "" if residual is None else f" (a residual agent: then its {residual['base']} controller's features)"
    print(
        f"wrote {args.onnx} ({size_kb:.0f} kB): {info['algorithm']} actor, observation "
        f"{info['observation']} x {info['memory'] + 1} frames{on_top}, actions {info['actions']}, "
        f"output {info['action_output']['kind']}"
    )
    print(
        f"check: max |onnx - torch| action difference {info['max_action_difference']:.2e} "
        f"over {info['check_samples']} random observations"
    )
    return 0


def add_parser(subparsers: Any) -> None:
    p = subparsers.add_parser(
        "export",
        help="export a trained agent's deterministic actor as ONNX (flown without torch)",
        description="Write the deterministic actor of an SB3 model as ONNX with its env options in the metadata; "
        "'thermalsoar fly --agent POLICY.onnx' and the MAVLink bridge run it with onnxruntime.",
    )
    p.add_argument("model", help="SB3 model .zip (PPO, SAC, TD3 or DDPG)")
    p.add_argument("--onnx", required=True, metavar="POLICY.onnx", help="where to write the ONNX policy")
    p.add_argument(
        "--algorithm",
        choices=ALGORITHMS,
        default=None,
        help="the algorithm that saved the model (default: from its run config or the zip)",
    )
    p.add_argument(
        "--env-config", default=None, help="run config (JSON/YAML) with the env options, if not beside the model"
    )
    p.add_argument(
        "--vec-normalize",
        default=None,
        metavar="PKL",
        help="a saved VecNormalize whose observation statistics the model expects (training here "
        "normalises rewards only and needs none)",
    )
    p.set_defaults(func=_run)
