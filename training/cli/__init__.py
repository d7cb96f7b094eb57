"""The ``thermalsoar`` command line.

Each subcommand's command line (its flags, checks and printed output) lives in a module
of its own here, ``training/cli/SUBCOMMAND.py``, which registers it with
``add_parser(subparsers)`` and calls the library module that does the work (``sitl`` is
hil's own, thermalsoar.hil.sitl_cli); this file only collects them, so ``thermalsoar
--help`` stays fast (heavy imports happen inside the handlers).
"""

from __future__ import annotations

import argparse
import importlib
import sys
from collections.abc import Sequence
from typing import NoReturn

from thermalsoar.envs.errors import SoaringError

#: modules that contribute subcommands, in the order ``--help`` lists them
COMMAND_MODULES = (
    "thermalsoar.training.cli.fly",
    "thermalsoar.training.cli.metrics",
    "thermalsoar.training.cli.track",
    "thermalsoar.training.cli.view",
    "thermalsoar.training.cli.replay",
    "thermalsoar.training.cli.compare",
    "thermalsoar.training.cli.train",
    "thermalsoar.training.cli.evaluate",
    "thermalsoar.training.cli.experiment",
    "thermalsoar.training.cli.sweep",
    "thermalsoar.training.cli.export",
    "thermalsoar.hil.sitl_cli",
)


class _Parser(argparse.ArgumentParser):
    """An argument error is one line (``thermalsoar CMD: error: ...``), like every other error."""

    def error(self, message: str) -> NoReturn:
        self.exit(2, f"{self.prog}: error: {message} (see {self.prog} --help)\n")


def _one_line(exc: BaseException) -> str:
    return " ".join(str(exc).split()) or type(exc).__name__


def build_parser() -> argparse.ArgumentParser:
    parser = _Parser(
        prog="thermalsoar",
        description="Learn, fly and analyse autonomous thermal soaring in wind.",
    )
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    for name in COMMAND_MODULES:
        try:
            module = importlib.import_module(name)
        except ModuleNotFoundError as exc:
            if exc.name != name:  # a real import error inside the module
                raise
            continue
        module.add_parser(sub)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    if not getattr(args, "func", None):
        parser.print_help()
        return 2
    try:
        return int(args.func(args) or 0)
    except SoaringError as exc:  # every error the project raises on purpose
        print(f"thermalsoar {args.command}: error: {_one_line(exc)}", file=sys.stderr)
        return 2
    except OSError as exc:  # a file or folder that cannot be read or written
        print(f"thermalsoar {args.command}: error: {_one_line(exc)}", file=sys.stderr)
        return 2
    except UnicodeDecodeError as exc:  # a binary file where a text file was expected
        print(f"thermalsoar {args.command}: error: a file is not text ({_one_line(exc)})", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print(f"thermalsoar {args.command}: interrupted", file=sys.stderr)
        return 130
