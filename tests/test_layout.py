"""The dependency arrows of the packages run one way: envs <- training <- hil.

envs (plants, atmosphere, env, errors, units, validation) imports neither training nor
hil; training imports hil nowhere except in its command line (training/cli/, whose two
doors to it are the `sitl` subcommand and `fly --connect`), by name at call time, so
importing thermalsoar.training never loads pymavlink; hil uses envs and training's policy
loading. The command line thus sits above both. Only envs/jsbsim_plant.py imports jsbsim,
only hil/ imports pymavlink; envs imports no learning library (Stable-Baselines3 meets the
batched env in training/learn/sb3_vec_env.py).

Inside training, the sub-packages are layers too (module-level imports; a function may
reach up to keep a heavy library off a module's import, as batch_eval does for the SB3
view of the batched env):

- training/*.py, the shared base (config: the run config; episodes: the one episode
  runner; json_io, outputs; view_data and view_page: the viewer page every command
  writes) imports no sub-package;
- policies (policy loading, ONNX, residual and scripted controllers, an agent's world,
  export) imports the base only: policies never import learn;
- evaluation (evaluate, batched and search evaluation, wind check, figures, agent tables)
  may import policies;
- learn (train, config-driven curriculum, callbacks, resume, the SB3 vec envs) and
  analysis (flight files, IGC tracks, replay, the viewer's sources, plant comparison) may
  import evaluation and policies, and not each other;
- experiments may import all of those; cli (the ``thermalsoar`` command and its
  subcommand modules) may import everything, and nothing imports it.

No import circle: the module-level import graph of envs, training and hil has no cycle
(imports under ``if TYPE_CHECKING:`` left out: they never run), and no function-local import
of a thermalsoar module is there to break one (moved to the top, none would close a circle);
a function imports a module only to keep a heavy library (torch, Stable-Baselines3, JSBSim,
matplotlib, pymavlink, numba) off its own module's import, and says so.
``python tests/test_layout.py`` prints the figures: cycles, function-local imports, and the
arrows between training's sub-packages."""

from __future__ import annotations

import ast
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
#: the command line: the only part of training that may import hil (inside functions)
COMMAND_LINE = "training/cli/"
PACKAGES = {"envs": "thermalsoar.envs", "training": "thermalsoar.training", "hil": "thermalsoar.hil"}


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
    if rel.startswith(COMMAND_LINE):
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


# -- the import graph among thermalsoar modules ------------------------------------------------
def _module_paths() -> dict[str, Path]:
    """Every module of envs, training and hil by its dotted name."""
    found = {}
    for folder, package in PACKAGES.items():
        for path in _modules(folder):
            parts = [p for p in path.relative_to(ROOT / folder).with_suffix("").parts if p != "__init__"]
            found[".".join([package, *parts])] = path
    return found


MODULES = _module_paths()


def _targets(node: ast.Import | ast.ImportFrom, module: str, is_package: bool) -> set[str]:
    """The thermalsoar modules an import statement runs (``from P import m``: P.m if a module)."""
    found = set()
    if isinstance(node, ast.Import):
        for alias in node.names:
            parts = alias.name.split(".")
            prefixes = (".".join(parts[:i]) for i in range(len(parts), 0, -1))
            found.update(next(([p] for p in prefixes if p in MODULES), []))
        return found
    base = node.module or ""
    if node.level:  # relative: from the module's package
        package = module.split(".") if is_package else module.split(".")[:-1]
        base = ".".join(package[: len(package) - node.level + 1] + ([node.module] if node.module else []))
    for alias in node.names:
        if f"{base}.{alias.name}" in MODULES:
            found.add(f"{base}.{alias.name}")
        elif base in MODULES:
            found.add(base)
    return found


def _is_type_checking(test: ast.expr) -> bool:
    return (isinstance(test, ast.Name) and test.id == "TYPE_CHECKING") or (
        isinstance(test, ast.Attribute) and test.attr == "TYPE_CHECKING"
    )


def _scan(module: str) -> dict[str, list[tuple[int, set[str]]]]:
    """A module's thermalsoar imports (line, targets): at module level ("top", also inside
    module-level if/try/with and class bodies), under ``if TYPE_CHECKING:`` ("typing"), and
    inside functions ("local")."""
    path = MODULES[module]
    is_package = path.name == "__init__.py"
    found: dict[str, list[tuple[int, set[str]]]] = {"top": [], "typing": [], "local": []}

    def walk(body: list[ast.stmt], kind: str) -> None:
        for node in body:
            if isinstance(node, (ast.Import, ast.ImportFrom)):
                targets = _targets(node, module, is_package) - {module}
                if targets:
                    found[kind].append((node.lineno, targets))
            elif isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef)):
                for inner in ast.walk(node):
                    if isinstance(inner, (ast.Import, ast.ImportFrom)):
                        targets = _targets(inner, module, is_package) - {module}
                        if targets:
                            found["local"].append((inner.lineno, targets))
            elif isinstance(node, ast.If) and _is_type_checking(node.test):
                walk(node.body, "typing")
                walk(node.orelse, kind)
            elif isinstance(node, ast.ClassDef):
                walk(node.body, kind)
            elif isinstance(node, (ast.If, ast.Try, ast.With, ast.For, ast.While)):
                for block in (node.body, getattr(node, "orelse", []), getattr(node, "finalbody", [])):
                    walk(block, kind)
                for handler in getattr(node, "handlers", []):
                    walk(handler.body, kind)

    walk(ast.parse(path.read_text(encoding="utf-8")).body, "top")
    return found


def import_graph(typing: bool = False) -> dict[str, set[str]]:
    """module -> the thermalsoar modules its import runs (``typing``: with the
    ``if TYPE_CHECKING:`` imports, which never run)."""
    graph = {}
    for module in MODULES:
        scanned = _scan(module)
        edges = scanned["top"] + (scanned["typing"] if typing else [])
        graph[module] = set().union(*(targets for _, targets in edges))
    return graph


def strongly_connected(graph: dict[str, set[str]]) -> list[list[str]]:
    """The components of more than one module in which every module reaches every other
    (Tarjan's algorithm, iterative), each sorted."""
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    on_stack: set[str] = set()
    components = []
    for root in sorted(graph):
        if root in index:
            continue
        work = [(root, iter(sorted(graph[root])))]
        index[root] = low[root] = len(index)
        stack.append(root)
        on_stack.add(root)
        while work:
            node, children = work[-1]
            child = next(children, None)
            if child is not None:
                if child not in index:
                    index[child] = low[child] = len(index)
                    stack.append(child)
                    on_stack.add(child)
                    work.append((child, iter(sorted(graph[child]))))
                elif child in on_stack:
                    low[node] = min(low[node], index[child])
                continue
            work.pop()
            if work:
                low[work[-1][0]] = min(low[work[-1][0]], low[node])
            if low[node] == index[node]:
                component = []
                while True:
                    member = stack.pop()
                    on_stack.discard(member)
                    component.append(member)
                    if member == node:
                        break
                if len(component) > 1:
                    components.append(sorted(component))
    return components


def path_between(graph: dict[str, set[str]], start: str, goal: str) -> list[str] | None:
    """The shortest import chain start -> ... -> goal, or None."""
    previous: dict[str, str | None] = {start: None}
    queue = [start]
    for node in queue:
        for child in sorted(graph[node]):
            if child == goal:
                chain = [goal, node]
                while previous[chain[-1]] is not None:
                    chain.append(previous[chain[-1]])  # type: ignore[arg-type]
                return chain[::-1]
            if child not in previous:
                previous[child] = node
                queue.append(child)
    return None


def _short(chain: list[str]) -> str:
    return " -> ".join(m.removeprefix("thermalsoar.") for m in chain)


def test_the_module_level_import_graph_has_no_cycle() -> None:
    graph = import_graph()
    cycles = []
    for component in strongly_connected(graph):
        first = component[0]
        chain = next(path_between(graph, t, first) for t in sorted(graph[first]) if t in component)
        cycles.append(_short([first, *chain]))  # type: ignore[misc]
    assert not cycles, "import cycles: " + "; ".join(cycles)


def function_local_imports() -> list[tuple[str, int, set[str]]]:
    """(module, line, targets) of every import of a thermalsoar module inside a function."""
    return [(m, line, targets) for m in MODULES for line, targets in _scan(m)["local"]]


def circle_breakers(graph: dict[str, set[str]]) -> list[tuple[str, int, list[str]]]:
    """The function-local imports that, moved to the top, would close a circle: with the chain."""
    found = []
    for module, line, targets in function_local_imports():
        for target in sorted(targets):
            chain = path_between(graph, target, module) if target != module else [module]
            if chain is not None:
                found.append((module, line, [module, *chain]))
                break
    return found


def test_no_function_local_import_only_breaks_an_import_circle() -> None:
    found = circle_breakers(import_graph())
    shown = [f"{MODULES[m].relative_to(ROOT)}:{line} ({_short(chain)})" for m, line, chain in found]
    assert not shown, "function-local imports that break a circle (move the code, not the import): " + "; ".join(shown)


# -- the layers inside training ----------------------------------------------------------------
#: training's sub-packages ("base": the modules directly in training/) and the ones each may
#: import at module level
LAYERS = {
    "base": set(),
    "policies": {"base"},
    "evaluation": {"base", "policies"},
    "learn": {"base", "policies", "evaluation"},
    "analysis": {"base", "policies", "evaluation"},
    "experiments": {"base", "policies", "evaluation", "learn", "analysis"},
    "cli": {"base", "policies", "evaluation", "learn", "analysis", "experiments"},
}


def layer(module: str) -> str | None:
    """The sub-package of a thermalsoar.training module ("base" for training/*.py), else None."""
    parts = module.split(".")
    if parts[:2] != ["thermalsoar", "training"] or len(parts) < 3:
        return None
    return parts[2] if len(parts) > 3 or MODULES[module].name == "__init__.py" else "base"


def layer_arrows() -> dict[tuple[str, str], list[tuple[str, str]]]:
    """(from layer, to layer) -> the module-level imports (module, target) between two layers."""
    arrows: dict[tuple[str, str], list[tuple[str, str]]] = {}
    for module, targets in import_graph().items():
        source = layer(module)
        for target in sorted(targets):
            goal = layer(target)
            if source is not None and goal is not None and goal != source:
                arrows.setdefault((source, goal), []).append((module, target))
    return arrows


def test_every_training_module_is_in_a_known_layer() -> None:
    unknown = sorted({layer(m) for m in MODULES} - set(LAYERS) - {None})
    assert not unknown, f"sub-packages of training with no place in LAYERS: {unknown}"


def test_the_sub_packages_of_training_import_downwards_only() -> None:
    bad = [
        f"{_short([m, t])} ({source} may import {sorted(LAYERS[source]) or 'no sub-package'})"
        for (source, goal), edges in sorted(layer_arrows().items())
        if goal not in LAYERS[source]
        for m, t in edges
    ]
    assert not bad, "imports against training's layers: " + "; ".join(bad)


def _report() -> None:
    graph = import_graph()
    print(f"{len(MODULES)} modules under envs/, training/, hil/")
    for label, g in (("module-level", graph), ("module-level with TYPE_CHECKING", import_graph(typing=True))):
        components = strongly_connected(g)
        print(f"cycles ({label}): {len(components)} strongly connected component(s)")
        for component in components:
            print("  " + ", ".join(m.removeprefix("thermalsoar.") for m in component))
    local = function_local_imports()
    print(f"function-local imports of thermalsoar modules: {len(local)}")
    print(f"  of which would close a circle if moved to the top: {len(circle_breakers(graph))}")
    everything = {m: graph[m] | set().union(*(t for _, t in _scan(m)["local"])) for m in graph}
    print(f"  on a cycle once every one of them is at the top: {len(circle_breakers(everything))}")
    print("module-level imports between training's sub-packages (from -> to: count):")
    for (source, goal), edges in sorted(layer_arrows().items()):
        print(f"  {source} -> {goal}: {len(edges)}{'' if goal in LAYERS[source] else '  AGAINST THE LAYERS'}")


if __name__ == "__main__":
    _report()
    sys.exit(0)
