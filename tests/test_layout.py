"""The dependency arrows of the packages run one way: envs <- training <- hil.

envs (plants, atmosphere, env, errors, units, validation) imports neither training nor
hil; training imports hil nowhere except at the command line's two doors to it (the
`sitl` subcommand and `fly --connect`), both by name at call time, so importing
thermalsoar.training never loads pymavlink; hil uses envs and training's policy loading.
Only envs/jsbsim_plant.py imports jsbsim, only hil/ imports pymavlink; envs imports no
learning library (Stable-Baselines3 meets the batched env in training/sb3_vec_env.py)."""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
DOORS_TO_HIL = {"training/cli.py", "training/fly.py"}


def _imports(path: Path) -> set[str]:
    names: set[str] = set()
    for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
        if isinstance(node, ast.Import):
            names.update(a.name for a in node.names)
        elif isinstance(node, ast.ImportFrom) and node.module:
            names.add(node.module)
    return names


def _modules(folder: str) -> list[Path]:
    return sorted(p for p in (ROOT / folder).rglob("*.py") if "agents" not in p.parts)


@pytest.mark.parametrize("path", _modules("envs"), ids=lambda p: p.name)
def test_envs_imports_neither_training_nor_hil(path: Path) -> None:
    bad = {m for m in _imports(path) if m.startswith(("thermalsoar.training", "thermalsoar.hil"))}
    assert not bad, f"{path.relative_to(ROOT)} imports {bad}"


@pytest.mark.parametrize("path", _modules("envs"), ids=lambda p: p.name)
def test_envs_imports_no_stable_baselines3(path: Path) -> None:
    bad = {m for m in _imports(path) if m == "stable_baselines3" or m.startswith("stable_baselines3.")}
    assert not bad, f"{path.relative_to(ROOT)} imports {bad}"


@pytest.mark.parametrize("path", _modules("training"), ids=lambda p: p.name)
def test_training_reaches_hil_only_through_the_command_line(path: Path) -> None:
    rel = path.relative_to(ROOT).as_posix()
    bad = {m for m in _imports(path) if m.startswith("thermalsoar.hil") or m.startswith("pymavlink")}
    if rel in DOORS_TO_HIL:
        source = path.read_text(encoding="utf-8")
        top = {m for m in _imports_top_level(source) if m.startswith("thermalsoar.hil")}
        assert not top, f"{rel} imports {top} at module level"
        return
    assert not bad, f"{rel} imports {bad}"


def _imports_top_level(source: str) -> set[str]:
    tree = ast.parse(source)
    names: set[str] = set()
    for node in tree.body:
        if isinstance(node, ast.Import):
            names.update(a.name for a in node.names)
        elif isinstance(node, ast.ImportFrom) and node.module:
            names.add(node.module)
    return names


def test_only_the_jsbsim_plant_imports_jsbsim_and_only_hil_imports_pymavlink() -> None:
    for folder in ("envs", "training", "hil"):
        for path in _modules(folder):
            rel = path.relative_to(ROOT).as_posix()
            mods = _imports(path)
            if any(m == "jsbsim" or m.startswith("jsbsim.") for m in mods):
                assert rel == "envs/jsbsim_plant.py", rel
            if any(m.startswith("pymavlink") for m in mods):
                assert folder == "hil", rel
