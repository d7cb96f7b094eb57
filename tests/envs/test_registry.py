"""One registry per kind: plants (envs/config.py PLANT_REGISTRY), learners
(training/config.py SB3_CLASSES) and controllers (training/policies/policy.py CONTROLLERS). Every
other list of names is derived from them."""

from __future__ import annotations

import inspect

import pytest

from thermalsoar.envs.config import PLANT_REGISTRY, PLANTS, EnvConfig
from thermalsoar.envs.plant import Plant
from thermalsoar.envs.soaring_env import make_plant
from thermalsoar.training.cli import build_parser
from thermalsoar.training.config import ALGORITHMS, SB3_CLASSES


@pytest.mark.parametrize("name", PLANTS)
def test_every_registered_plant_builds_and_names_real_arguments(name: str) -> None:
    entry = PLANT_REGISTRY[name]
    cls = entry.plant_class()
    assert issubclass(cls, Plant)
    params = inspect.signature(cls.__init__).parameters
    assert set(entry.env_set_args) <= set(params)
    assert set(entry.env_kwargs(EnvConfig(plant=name))) == set(entry.env_set_args)
    plant = make_plant(EnvConfig(plant=name))
    assert isinstance(plant, cls)


def test_learners_are_sb3_classes() -> None:
    import stable_baselines3

    assert tuple(SB3_CLASSES) == ALGORITHMS
    for class_name in SB3_CLASSES.values():
        assert hasattr(stable_baselines3, class_name)


def _choices(command: str, option: str) -> list[str]:
    parser = build_parser()
    sub = next(a for a in parser._actions if a.dest == "command").choices[command]
    return list(next(a for a in sub._actions if option in a.option_strings).choices)


def test_command_line_choices_come_from_the_registries() -> None:
    from thermalsoar.training.policies.policy import CONTROLLERS

    assert _choices("evaluate", "--plant") == list(PLANTS)
    assert _choices("sitl", "--plant") == list(PLANTS)
    assert _choices("evaluate", "--algorithm") == list(ALGORITHMS)
    assert _choices("export", "--algorithm") == list(ALGORITHMS)
    assert _choices("evaluate", "--controller") == sorted(CONTROLLERS)
