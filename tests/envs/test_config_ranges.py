"""EnvConfig's ranges are one table (envs/config.py NUMBER_RANGES, PAIR_RANGES): every entry
is a real option, its default lies inside it, and a value just outside either end is refused
with a message naming the option and its range."""

from __future__ import annotations

import dataclasses

import pytest

from thermalsoar.envs.config import NUMBER_RANGES, PAIR_RANGES, EnvConfig
from thermalsoar.envs.errors import ConfigError

FIELDS = {f.name for f in dataclasses.fields(EnvConfig)}


def test_every_range_names_an_option_whose_default_is_inside_it():
    cfg = EnvConfig()
    for name, (low, high, low_open) in NUMBER_RANGES.items():
        assert name in FIELDS, name
        value = getattr(cfg, name)
        assert (low < value if low_open else low <= value) and value <= high, name
    for name, (low, high) in PAIR_RANGES.items():
        assert name in FIELDS, name
        a, b = getattr(cfg, name)
        assert low <= a <= b <= high, name


@pytest.mark.parametrize("name", sorted(NUMBER_RANGES))
def test_a_number_outside_its_range_is_refused_by_name(name):
    low, high, low_open = NUMBER_RANGES[name]
    changes = {name: high + 1.0}
    if name == "decision_s":  # decision_s must also not exceed episode_s
        changes["episode_s"] = 1e4
    with pytest.raises(ConfigError, match=name):
        EnvConfig(**changes)
    with pytest.raises(ConfigError, match=name):
        EnvConfig(**{name: low if low_open else low - 1.0})


@pytest.mark.parametrize("name", sorted(PAIR_RANGES))
def test_a_pair_outside_its_range_or_reversed_is_refused_by_name(name):
    low, high = PAIR_RANGES[name]
    for bad in ((low - 1.0, high), (low, high + 1.0), (high, low)):
        with pytest.raises(ConfigError, match=name):
            EnvConfig(**{name: bad})
